//! `[model]`: a model turned by q(t) along a group curve, or carried along a surface curve by
//! its moving frame.

use super::spec::{ModelKind, ModelSpec};
use super::validate::bad;
use super::{BuiltCurve, Parts, SceneError};
use crate::mesh::Mesh;
use crate::shaders::eval::surface_normal_of;
use glam::{DMat3, DMat4, DVec3, Mat4};
use slerpscope_core::{Coords, Quaternion, Space, SplitQuaternion};

/// A model to be placed along a curve.
#[derive(Clone, Debug)]
pub struct BuiltModel {
    pub mesh: Mesh,
    pub curve: usize,
    pub scale: f64,
    pub position: Option<DVec3>,
}

impl BuiltModel {
    /// The model matrix of the model at the sample nearest to global parameter `t`: turned by
    /// q(t) on the group spaces; on the surfaces, carried along by the curve's moving frame
    /// (x along the tangent, z along the surface normal).
    #[must_use]
    pub fn matrix_at(&self, curve: &BuiltCurve, t: f64) -> Mat4 {
        let i = nearest(&curve.t, t);
        let pos = self.position.unwrap_or(curve.positions[i]);
        if curve.space.is_group() {
            return model_matrix(curve.space, &curve.points[i], pos, self.scale);
        }
        let p = &curve.positions;
        let (a, b) = (p[i.saturating_sub(1)], p[(i + 1).min(p.len() - 1)]);
        let n = surface_normal_of(curve.space, curve.positions[i]).normalize_or(DVec3::Z);
        let x = (b - a).normalize_or(n.any_orthonormal_vector());
        let x = (x - x.dot(n) * n).normalize_or(n.any_orthonormal_vector());
        let y = n.cross(x);
        let m = DMat3::from_cols(x, y, n) * self.scale;
        (DMat4::from_translation(pos) * DMat4::from_mat3(m)).as_mat4()
    }
}

/// The index of the parameter of `ts` (sorted) nearest to `t`.
fn nearest(ts: &[f64], t: f64) -> usize {
    let i = ts.partition_point(|&x| x < t).min(ts.len() - 1);
    if i > 0 && (t - ts[i - 1]).abs() < (ts[i] - t).abs() {
        i - 1
    } else {
        i
    }
}

/// `translate(pos) · R(q) · scale`: `R` the rotation (Hamilton) or Lorentz transformation
/// (split) of `q`.
#[must_use]
pub fn model_matrix(space: Space, q: &Coords, pos: DVec3, scale: f64) -> Mat4 {
    let m: DMat3 = match space {
        Space::Split => SplitQuaternion::from_array(*q).to_lorentz_matrix(),
        _ => Quaternion::from_array(*q).to_rotation_matrix(),
    };
    let m4 = DMat4::from_translation(pos) * DMat4::from_mat3(m * scale);
    m4.as_mat4()
}

/// The model of `m` on its curve (of `curves`).
///
/// # Errors
/// A curve index the scene does not have, an OBJ model without `path` or that cannot be read.
pub fn build_model(m: &ModelSpec, curves: &[BuiltCurve]) -> Result<BuiltModel, SceneError> {
    let ci = m.curve.unwrap_or(0);
    let curve = curves.get(ci).ok_or_else(|| {
        bad(
            "model.curve",
            format!("there is no curve {ci} (the scene has {})", curves.len()),
        )
    })?;
    let mesh = match m.kind.unwrap_or(ModelKind::Airplane) {
        ModelKind::Airplane => crate::models::airplane(),
        ModelKind::Triad => crate::models::triad(),
        ModelKind::Obj => {
            let p = m
                .path
                .as_deref()
                .ok_or_else(|| bad("model.path", "kind = \"obj\" needs path = \"file.obj\""))?;
            crate::models::load_obj(std::path::Path::new(p)).map_err(|e| bad("model.path", e))?
        }
    };
    let scale = m.scale.unwrap_or(if curve.space.is_minkowski() {
        0.35
    } else {
        0.22
    });
    let mut mesh = mesh;
    if m.trace_axes.unwrap_or(false) && curve.space.is_group() && scale > 0.0 {
        // the model's axes, of unit length in the world: their tips lie on the quadric
        for (axis, c) in AXES {
            mesh.append(&crate::mesh::arrow(
                DVec3::ZERO,
                axis / scale,
                0.02 / scale,
                c,
            ));
        }
    }
    Ok(BuiltModel {
        mesh,
        curve: ci,
        scale,
        position: m.position.map(DVec3::from),
    })
}

/// The model's axes and their colours (those of [`crate::models::triad`]).
const AXES: [(DVec3, crate::color::Color); 3] = [
    (DVec3::X, crate::color::Color::from_u8(0xd6, 0x27, 0x28)),
    (DVec3::Y, crate::color::Color::from_u8(0x2c, 0xa0, 0x2c)),
    (DVec3::Z, crate::color::Color::from_u8(0x1f, 0x77, 0xb4)),
];

/// The trace of the tip of axis `e` of a model turned along `curve`: R(q(t))·e at every
/// sample (the rotation, or for split quaternions the Lorentz transformation, of q(t)).
#[must_use]
pub fn axis_trace(curve: &BuiltCurve, e: DVec3) -> Vec<DVec3> {
    curve
        .points
        .iter()
        .map(|q| {
            let m: DMat3 = match curve.space {
                Space::Split => SplitQuaternion::from_array(*q).to_lorentz_matrix(),
                _ => Quaternion::from_array(*q).to_rotation_matrix(),
            };
            m * e
        })
        .collect()
}

/// The direction to look from at a split-quaternion model with its axes: horizontal across
/// the plane in which the curve carries the timelike axis (the largest horizontal part of
/// R(q(t))·x), 15° above it, so that the squeeze of a boost lies in the picture.
#[must_use]
pub fn across_the_boosts(curve: &BuiltCurve) -> DVec3 {
    let h = axis_trace(curve, DVec3::X)
        .into_iter()
        .map(|t| DVec3::new(0.0, t.y, t.z))
        .filter(|v| v.is_finite())
        .max_by(|a, b| a.length().total_cmp(&b.length()))
        .unwrap_or(DVec3::ZERO);
    let across = if h.length() > 1e-6 {
        DVec3::new(0.0, -h.z, h.y).normalize()
    } else {
        DVec3::new(0.0, 0.85, 0.53).normalize()
    };
    let e = 15f64.to_radians();
    across * e.cos() + DVec3::X * e.sin()
}

/// Builds the scene's model and places its copies (default: 5 evenly spaced in t).
pub(super) fn place(
    parts: &mut Parts,
    spec: Option<&ModelSpec>,
) -> Result<Option<BuiltModel>, SceneError> {
    let Some(spec) = spec else {
        return Ok(None);
    };
    let m = build_model(spec, &parts.curves)?;
    let curve = &parts.curves[m.curve];
    if spec.trace_axes.unwrap_or(false) && curve.space.is_group() {
        let radius = if curve.space.is_minkowski() {
            0.016
        } else {
            0.01
        };
        for (axis, c) in AXES {
            // the axis the curve itself traces is drawn by the curve
            if (curve.reference - axis).length() < 1e-12 {
                continue;
            }
            let pos = axis_trace(curve, axis);
            let pts = super::curves::curve_points(&pos, &[c], axis.any_orthonormal_vector());
            parts
                .list
                .tubes
                .push((crate::draw::CurveSource::Cpu(pts), radius, 10, Some(c)));
            parts.camera_points.extend(pos.iter().step_by(8).copied());
        }
    }
    let at = spec.at.clone().unwrap_or_else(|| {
        // From the first key's time to the last (0 to K−1 without key times).
        let start = curve.t.first().copied().unwrap_or(0.0);
        let end = curve.t.last().copied().unwrap_or(1.0);
        (0..5)
            .map(|i| start + (end - start) * i as f64 / 4.0)
            .collect()
    });
    for t in at {
        parts
            .list
            .models
            .push((m.mesh.clone(), m.matrix_at(curve, t)));
    }
    Ok(Some(m))
}
