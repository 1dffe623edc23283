//! The camera of a scene: the file's, with what it leaves out fitted to what is drawn.

use super::spec::{CameraSpec, ProjectionKind};
use super::validate::{bad, fmt3, fmt32};
use super::SceneError;
use crate::camera::{Camera, Projection};
use crate::draw::DrawList;
use glam::DVec3;

/// The distance from `target` along `dir` at which every point of `list` is inside the
/// perspective view (with a margin for the caption and legend).
pub fn fit_distance(
    list: &DrawList,
    target: DVec3,
    dir: DVec3,
    up: DVec3,
    fov_deg: f64,
    aspect: f64,
) -> Option<f64> {
    let f = -dir;
    let right = f.cross(up).normalize_or(f.any_orthonormal_vector());
    let upv = right.cross(f);
    let ty = (fov_deg.to_radians() * 0.5).tan() / 1.16;
    let tx = ty * aspect;
    let mut d: f64 = 0.0;
    let mut any = false;
    list.for_each_point(|p| {
        let v = p.as_dvec3() - target;
        let c = v.dot(dir); // towards the camera
        let a = v.dot(right).abs();
        let b = v.dot(upv).abs();
        d = d.max(c + a / tx).max(c + b / ty);
        any = true;
    });
    any.then_some(d * 1.02)
}

pub(super) fn camera_for(
    spec: Option<&CameraSpec>,
    list: &DrawList,
    minkowski: bool,
    size: (u32, u32),
    curve_mean: DVec3,
    curve_normal: DVec3,
) -> Result<Camera, SceneError> {
    let (centre, radius) = list.bounding_sphere().unwrap_or((DVec3::ZERO, 1.0));
    let radius = radius.max(0.5);
    let spec = spec.cloned().unwrap_or_default();
    let up = DVec3::from(spec.up.unwrap_or(if minkowski {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    }));
    if up.length() < 1e-12 {
        return Err(bad("camera.up", "the up direction is zero"));
    }
    let fov = spec.fov.unwrap_or(30.0);
    if !(1.0..=170.0).contains(&fov) {
        return Err(bad(
            "camera.fov",
            format!("{} degrees is outside 1..170", fmt32(fov)),
        ));
    }
    let target = spec.target.map(DVec3::from).unwrap_or(centre);
    let aspect = size.0 as f64 / size.1 as f64;
    let eye = match spec.eye {
        Some(e) => DVec3::from(e),
        None => {
            let m = curve_mean - target;
            let dir = match spec.direction {
                Some(d) => DVec3::from(d).normalize_or(DVec3::X),
                None if minkowski => {
                    // timelike x up: look from the side the curves are on, from a little above
                    let h = DVec3::new(0.0, m.y, m.z);
                    let h = if h.length() > 0.2 {
                        h.normalize()
                    } else {
                        DVec3::new(0.0, 0.85, 0.53)
                    };
                    (h + DVec3::X * 0.32).normalize()
                }
                None => {
                    let d = DVec3::new(1.0, 0.72, 0.55).normalize();
                    if m.length() > 0.2 {
                        let mut n = curve_normal.normalize_or_zero();
                        if n.dot(up) < 0.0 {
                            n = -n;
                        }
                        let n = n - n.dot(m.normalize()) * m.normalize();
                        let auto =
                            (m.normalize() * 0.8 + n * 0.55 + up.normalize() * 0.15).normalize();
                        // never look along the up direction (a degenerate view)
                        if auto.cross(up.normalize()).length() > 1e-3 {
                            auto
                        } else {
                            d
                        }
                    } else {
                        d
                    }
                }
            };
            target
                + dir
                    * fit_distance(list, target, dir, up, fov as f64, aspect)
                        .unwrap_or(radius * 4.0)
        }
    };
    if (eye - target).length() < 1e-9 {
        return Err(bad("camera.eye", "the eye is at the target"));
    }
    let view = (target - eye).normalize();
    if !view.is_finite() {
        return Err(bad(
            "camera.eye",
            "the view direction is not finite; expected eye and target within the scene",
        ));
    }
    if view.cross(up.normalize()).length() < 1e-6 {
        let (k, what) = if spec.eye.is_some() || spec.direction.is_none() {
            ("camera.up", "the line from the eye to the target")
        } else {
            ("camera.direction", "the view direction")
        };
        return Err(bad(
            k,
            format!(
                "{what} is parallel to the up direction {}; expected an up direction across the view",
                fmt3(&up.to_array())
            ),
        ));
    }
    let mut cam = Camera::perspective(eye, target, up, fov);
    match spec.projection.unwrap_or(ProjectionKind::Perspective) {
        ProjectionKind::Perspective => {}
        ProjectionKind::Orthographic => {
            cam.projection = Projection::Orthographic {
                height: spec.height.unwrap_or((2.2 * radius) as f32),
            };
        }
    }
    Ok(cam)
}
