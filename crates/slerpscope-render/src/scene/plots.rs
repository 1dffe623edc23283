//! `[plot]`: the angular velocity V(q_i) of one of the scene's curves, laid under the
//! picture.

use super::spec::PlotSpec;
use super::validate::{bad, fmt32};
use super::{BuiltCurve, SceneError};
use crate::plot::{Plot, Series};
use slerpscope_core::angular_velocity;

/// The plot of `p` for a picture of `size`.
///
/// # Errors
/// A curve index the scene does not have, a height outside 0.1..2.
pub(super) fn build(
    p: &PlotSpec,
    curves: &[BuiltCurve],
    size: (u32, u32),
) -> Result<Plot, SceneError> {
    let ci = p.curve.unwrap_or(0);
    let c = curves
        .get(ci)
        .ok_or_else(|| bad("plot.curve", format!("there is no curve {ci}")))?;
    let metric = p
        .metric
        .map_or(slerpscope_core::Metric::default_for(c.space), Into::into);
    let frac = p.height.unwrap_or(0.45);
    if !(0.1..=2.0).contains(&frac) {
        return Err(bad(
            "plot.height",
            format!("{} is outside 0.1..2", fmt32(frac)),
        ));
    }
    let v = angular_velocity(c.space, &c.points, metric);
    Ok(Plot {
        title: p.title.clone().unwrap_or_else(|| "angular velocity".into()),
        x_label: "t".into(),
        y_label: "V(q_i)".into(),
        series: vec![Series {
            label: c.label.clone().unwrap_or_default(),
            color: c.color,
            points: c.t.iter().copied().zip(v).collect(),
        }],
        keys: (0..c.keys_drawn.len()).map(|k| k as f64).collect(),
        size: (size.0, ((size.1 as f32 * frac) as u32).max(64)),
    })
}
