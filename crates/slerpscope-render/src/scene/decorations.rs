//! What a scene draws besides its surfaces and curves: polylines, points, arrows, the
//! coordinate axes and the lights.

use super::curves::curve_points;
use super::spec::{ArrowSpec, AxesSpec, LightSpec, PointSpec, PolylineSpec, Style};
use super::validate::bad;
use super::{color_or, Label, Parts, SceneError};
use crate::color::Color;
use crate::draw::CurveSource;
use crate::mesh;
use glam::DVec3;

/// Adds polyline `i`.
pub(super) fn polyline(parts: &mut Parts, i: usize, p: &PolylineSpec) -> Result<(), SceneError> {
    let key = |k: &str| format!("polyline[{i}].{k}");
    let color = color_or(&key("color"), &p.color, Color::rgb(0.3, 0.3, 0.3))?;
    let pos: Vec<DVec3> = p.points.iter().map(|x| DVec3::from(*x)).collect();
    if pos.len() < 2 {
        return Err(bad(&key("points"), "a polyline needs at least two points"));
    }
    let cp = curve_points(&pos, &[color], DVec3::Z);
    match p.style.unwrap_or(Style::Tube) {
        Style::Tube => parts.list.tubes.push((
            CurveSource::Cpu(cp),
            p.radius.unwrap_or(0.01),
            10,
            Some(color),
        )),
        Style::Line => parts.list.lines.push((CurveSource::Cpu(cp), Some(color))),
    }
    if let Some(l) = &p.label {
        parts.legend.push((color, l.clone()));
    }
    Ok(())
}

/// Adds point `i`: a ball, and its label.
pub(super) fn point(parts: &mut Parts, i: usize, p: &PointSpec) -> Result<(), SceneError> {
    let color = color_or(
        &format!("point[{i}].color"),
        &p.color,
        Color::rgb(0.1, 0.1, 0.1),
    )?;
    let at = DVec3::from(p.at);
    let r = p.radius.unwrap_or(0.035) as f64;
    parts.list.meshes.push(mesh::ball(at, r, color));
    parts.markers.push((at, r));
    if let Some(l) = &p.label {
        parts.labels.push(Label {
            at,
            text: l.clone(),
            color,
        });
    }
    Ok(())
}

/// Adds arrow `i`, labelled at its tip.
pub(super) fn arrow(parts: &mut Parts, i: usize, a: &ArrowSpec) -> Result<(), SceneError> {
    let color = color_or(
        &format!("arrow[{i}].color"),
        &a.color,
        Color::rgb(0.15, 0.15, 0.15),
    )?;
    let (from, to) = (DVec3::from(a.from), DVec3::from(a.to));
    if (to - from).length() < 1e-12 {
        return Err(bad(&format!("arrow[{i}].to"), "the arrow has zero length"));
    }
    parts.list.meshes.push(mesh::arrow(
        from,
        to,
        a.radius.unwrap_or(0.012) as f64,
        color,
    ));
    if let Some(l) = &a.label {
        parts.labels.push(Label {
            at: to,
            text: l.clone(),
            color,
        });
    }
    Ok(())
}

/// The colours of the x, y and z axes.
const AXIS_COLORS: [Color; 3] = [
    Color::from_u8(0xc0, 0x30, 0x30),
    Color::from_u8(0x30, 0x90, 0x30),
    Color::from_u8(0x30, 0x50, 0xc0),
];

/// Adds the three coordinate axes (x named the time axis in Minkowski scenes).
pub(super) fn axes(parts: &mut Parts, ax: &AxesSpec) {
    let minkowski = parts.minkowski;
    let l = ax.length.unwrap_or(if minkowski { 2.0 } else { 1.4 });
    let names: [&str; 3] = if minkowski {
        ["x (time)", "y", "z"]
    } else {
        ["x", "y", "z"]
    };
    for (k, axis) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
        parts.list.meshes.push(mesh::arrow(
            DVec3::ZERO,
            axis * l,
            0.008 * l,
            AXIS_COLORS[k],
        ));
        if ax.labels.unwrap_or(true) {
            parts.labels.push(Label {
                at: axis * l * 1.06,
                text: names[k].to_string(),
                color: AXIS_COLORS[k],
            });
        }
    }
}

/// Adds the scene's lights (at most three).
pub(super) fn lights(parts: &mut Parts, lights: &[LightSpec]) -> Result<(), SceneError> {
    for (i, l) in lights.iter().enumerate() {
        if i >= 3 {
            return Err(bad("light", "at most three lights"));
        }
        let d = DVec3::from(l.direction);
        if !(d.length() > 0.0 && d.is_finite()) {
            return Err(bad(
                &format!("light[{i}].direction"),
                "must be a non-zero direction",
            ));
        }
        let c = color_or(
            &format!("light[{i}].color"),
            &l.color,
            Color::rgb(1.0, 1.0, 1.0),
        )?;
        parts
            .list
            .lights
            .push((d.as_vec3(), c, l.intensity.unwrap_or(0.8)));
    }
    Ok(())
}
