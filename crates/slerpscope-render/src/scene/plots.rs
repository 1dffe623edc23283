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
    let which = match (&p.curves, p.curve) {
        (Some(_), Some(_)) => {
            return Err(bad(
                "plot.curves",
                "give curve or curves, not both".to_string(),
            ))
        }
        (Some(cs), None) => cs.clone(),
        (None, c) => vec![c.unwrap_or(0)],
    };
    let mut chosen = Vec::with_capacity(which.len());
    for &ci in &which {
        chosen.push(
            curves
                .get(ci)
                .ok_or_else(|| bad("plot.curve", format!("there is no curve {ci}")))?,
        );
    }
    let Some(&first) = chosen.first() else {
        return Err(bad("plot.curves", "is empty; name at least one curve"));
    };
    let metric = p.metric.map_or(
        slerpscope_core::Metric::default_for(first.space),
        Into::into,
    );
    let frac = p.height.unwrap_or(0.45);
    if !(0.1..=2.0).contains(&frac) {
        return Err(bad(
            "plot.height",
            format!("{} is outside 0.1..2", fmt32(frac)),
        ));
    }
    let rate = p.rate.unwrap_or(false);
    let series = chosen
        .iter()
        .map(|c| {
            let mut v = angular_velocity(c.space, &c.points, metric);
            if rate {
                per_unit_time(&mut v, &c.t);
            }
            Series {
                label: c.label.clone().unwrap_or_default(),
                color: c.color,
                points: c.t.iter().copied().zip(v).collect(),
                marks: None,
            }
        })
        .collect();
    Ok(Plot {
        title: p.title.clone().unwrap_or_else(|| "angular velocity".into()),
        x_label: "t".into(),
        y_label: if rate { "|ω| per unit t" } else { "V(q_i)" }.into(),
        series,
        keys: if first.keys_drawn.is_empty() {
            Vec::new()
        } else {
            first.key_times.clone()
        },
        size: (size.0, ((size.1 as f32 * frac) as u32).max(64)),
    })
}

/// `V(q_i) = (d_{i−1} + d_i)/2` per sample into the rate `(d_{i−1} + d_i)/(t_{i+1} − t_{i−1})`
/// (one-sided at the ends: `d/Δt`).
fn per_unit_time(v: &mut [f64], t: &[f64]) {
    let n = t.len();
    if n < 2 {
        return;
    }
    for (i, x) in v.iter_mut().enumerate() {
        let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
        let span = if i == 0 || i == n - 1 {
            t[b] - t[a]
        } else {
            0.5 * (t[b] - t[a])
        };
        if span > 0.0 {
            *x /= span;
        }
    }
}
