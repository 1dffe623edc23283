//! `[[curve]]`: a curve request sampled and drawn as a tube or line, with its keys, samples
//! and squad's inner points; and the geometry of where a curve's points are drawn.

use super::spec::{ColorBy, CurveSpec, Style, View};
use super::validate::{bad, fmt32};
use super::{color_or, BuiltCurve, Label, Parts, SceneError, PALETTE};
use crate::color::{viridis, Color};
use crate::draw::{CurveSource, GpuJob};
use crate::mesh;
use crate::shaders::eval::{position_of, surface_normal_of};
use crate::shaders::scene::CurvePoint;
use glam::{DVec3, Vec3};
use slerpscope_core::{angular_velocity, sample, Curve, Method, Metric, SamplePlan, Space, Squad};

/// Adds curve `ci` of the scene (drawn by the compute shader when `gpu` and the f32 kernel
/// can evaluate it within its bound).
pub(super) fn add(
    parts: &mut Parts,
    ci: usize,
    c: &CurveSpec,
    gpu: bool,
) -> Result<(), SceneError> {
    let key = |k: &str| format!("curve[{ci}].{k}");
    let whole = format!("curve[{ci}]");
    let req = c.request();
    let space = req.space;
    parts.minkowski |= space.is_minkowski();
    let (method, variant) = (req.method, req.variant);
    let keys = req.points().map_err(|e| SceneError::core(key("keys"), e))?;
    let curve = req
        .curve(&keys)
        .map_err(|e| SceneError::core(whole.clone(), e))?;
    let plan = req.plan(&keys).map_err(|e| bad(&key("samples"), e))?;
    let color_by = c.color_by.unwrap_or(ColorBy::None);
    let uniform = color_by == ColorBy::None;
    // Curves the f32 kernel cannot evaluate within its bound, or has no kernel for (lerp, the
    // spline), are drawn from the CPU.
    let on_gpu = gpu
        && uniform
        && !matches!(method, Method::Lerp | Method::Spline)
        && crate::eval::gpu_range_error(&curve).is_none();
    // On the GPU the CPU keeps a coarse sampling only (camera, models, labels).
    let cpu_plan = if on_gpu && plan.counts().iter().any(|&n| n > 64) {
        SamplePlan::uniform(keys.len() - 1, 64).map_err(|e| bad(&key("samples"), e))?
    } else {
        plan.clone()
    };
    let (t, pts) = sample(&curve, &cpu_plan).map_err(|e| bad(&whole, e))?;
    let reference = match c.reference {
        Some(r) => DVec3::from(r),
        None => default_reference(space),
    };
    let stereo = match c.view.unwrap_or(View::Trace) {
        View::Trace => false,
        View::Stereographic if space == Space::Quaternion => true,
        View::Stereographic => return Err(bad(
            &key("view"),
            "'stereographic' is not a view; expected trace, or stereographic for quaternion curves",
        )),
    };
    let positions: Vec<DVec3> = pts
        .iter()
        .map(|q| position_of(space, q, reference, stereo))
        .collect();
    // A coarse sampling, the same whichever backend draws the curve: the camera is fitted
    // to it, so that CPU- and GPU-drawn pictures of a scene are framed alike.
    let coarse: Vec<DVec3> = {
        let cp = SamplePlan::uniform(keys.len() - 1, 32).map_err(|e| bad(&key("samples"), e))?;
        let (_, q) = sample(&curve, &cp).map_err(|e| bad(&whole, e))?;
        q.iter()
            .map(|q| position_of(space, q, reference, stereo))
            .collect()
    };
    let color = color_or(&key("color"), &c.color, PALETTE[ci % PALETTE.len()])?;
    let radius = c.radius.unwrap_or(default_radius(space));
    if !(radius > 0.0 && radius.is_finite()) {
        return Err(bad(
            &key("radius"),
            format!("{} must be positive", fmt32(radius)),
        ));
    }
    let upto = c.upto.unwrap_or(f64::INFINITY);
    let shown = t.iter().take_while(|&&x| x <= upto + 1e-12).count().max(1);
    let colors: Vec<Color> = match color_by {
        ColorBy::None => vec![color],
        ColorBy::Velocity => {
            let v = angular_velocity(space, &pts, Metric::Euclidean);
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            v.iter()
                .map(|x| {
                    viridis(if hi > lo {
                        ((x - lo) / (hi - lo)) as f32
                    } else {
                        0.5
                    })
                })
                .collect()
        }
        ColorBy::Segment => t
            .iter()
            .map(|x| PALETTE[(x.floor() as usize).min(keys.len() - 2) % PALETTE.len()])
            .collect(),
    };
    let src = if on_gpu && upto.is_infinite() {
        CurveSource::Job(Box::new(GpuJob {
            keys: keys.clone(),
            method,
            variant,
            plan: plan.clone(),
            reference,
            stereographic: stereo,
            color,
            preview: coarse.iter().map(|p| p.as_vec3()).collect(),
        }))
    } else if stereo {
        CurveSource::Cpu(curve_points(
            &positions[..shown],
            &colors,
            surface_normal_of(space, positions[0]),
        ))
    } else {
        CurveSource::Cpu(surface_curve_points(space, &positions[..shown], &colors))
    };
    let list = &mut parts.list;
    if !c.hide_curve.unwrap_or(false) {
        match c.style.unwrap_or(Style::Tube) {
            Style::Tube => list.tubes.push((src, radius, 12, uniform.then_some(color))),
            Style::Line => list.lines.push((src, uniform.then_some(color))),
        }
    }
    if let Some(l) = &c.label {
        parts.legend.push((color, l.clone()));
    }
    let key_pos: Vec<DVec3> = curve
        .keys()
        .iter()
        .map(|q| position_of(space, q, reference, stereo))
        .collect();
    if c.show_keys.unwrap_or(true) {
        let kc = color_or(
            &key("key_color"),
            &c.key_color,
            Color::from_u8(0x22, 0x22, 0x22),
        )?;
        let kr = c.key_radius.unwrap_or(radius * 2.4) as f64;
        for (i, p) in key_pos.iter().enumerate() {
            list.meshes.push(mesh::ball(*p, kr, kc));
            parts.markers.push((*p, kr));
            if c.key_labels.unwrap_or(true) {
                parts.labels.push(Label {
                    at: *p,
                    text: format!("q{}", subscript(i)),
                    color: kc,
                });
            }
        }
    }
    if c.show_samples.unwrap_or(false) {
        let sc = color_or(&key("sample_color"), &c.sample_color, color)?;
        for p in &positions[..shown] {
            list.meshes.push(mesh::ball(*p, (radius * 1.6) as f64, sc));
            parts.markers.push((*p, (radius * 1.6) as f64));
        }
    }
    if c.show_inner.unwrap_or(false) {
        if method != Method::Squad {
            return Err(bad(
                &key("show_inner"),
                "inner quadrangle points exist only for method = \"squad\"",
            ));
        }
        let sq = Squad::new(&keys, variant).map_err(|e| bad(&whole, e))?;
        let ic = Color::from_u8(0xff, 0x7f, 0x0e);
        let inner = sq.inner_points();
        let mut ipos = Vec::new();
        for seg in 0..inner.len() - 1 {
            for k in 0..=64 {
                ipos.push(position_of(
                    space,
                    &sq.inner_curve(seg, k as f64 / 64.0),
                    reference,
                    stereo,
                ));
            }
        }
        list.tubes.push((
            CurveSource::Cpu(surface_curve_points(space, &ipos, &[ic])),
            radius * 0.6,
            10,
            Some(ic),
        ));
        // a legend that names the curve names what is drawn with it
        if c.label.is_some() && !c.hide_curve.unwrap_or(false) {
            let geo = if space.is_minkowski() {
                "MSlerp"
            } else {
                "slerp"
            };
            parts
                .legend
                .push((ic, format!("inner quadrangle points s_i and their {geo}")));
        }
        for (i, s) in inner
            .iter()
            .enumerate()
            .skip(1)
            .take(inner.len().saturating_sub(2))
        {
            let p = position_of(space, s, reference, stereo);
            list.meshes.push(mesh::ball(p, (radius * 2.0) as f64, ic));
            parts.markers.push((p, (radius * 2.0) as f64));
            parts.labels.push(Label {
                at: p,
                text: format!("s{}", subscript(i)),
                color: ic,
            });
        }
    }
    parts.camera_points.extend(coarse);
    parts.curves.push(BuiltCurve {
        space,
        t,
        points: pts,
        positions,
        keys_drawn: key_pos,
        key_times: match &req.times {
            Some(t) => t.as_slice().to_vec(),
            None => (0..keys.len()).map(|i| i as f64).collect(),
        },
        color,
        label: c.label.clone(),
        reference,
    });
    Ok(())
}

/// Subscript digits for key labels.
#[must_use]
pub fn subscript(i: usize) -> String {
    i.to_string()
        .chars()
        .map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap()).unwrap())
        .collect()
}

/// Parallel-transport frame normals along a polyline, seeded by `seed` at the first point.
#[must_use]
pub fn transport_frames(pos: &[Vec3], seed: Vec3) -> Vec<Vec3> {
    let n = pos.len();
    let mut out = Vec::with_capacity(n);
    if n == 0 {
        return out;
    }
    let tangent = |i: usize| {
        let a = pos[i.saturating_sub(1)];
        let b = pos[(i + 1).min(n - 1)];
        (b - a).normalize_or(Vec3::Z)
    };
    let mut t0 = tangent(0);
    let mut r = (seed - seed.dot(t0) * t0).normalize_or(t0.any_orthonormal_vector());
    out.push(r);
    for i in 1..n {
        let t1 = tangent(i);
        let axis = t0.cross(t1);
        if axis.length_squared() > 1e-16 {
            let ang = t0.dot(t1).clamp(-1.0, 1.0).acos();
            r = glam::Quat::from_axis_angle(axis.normalize(), ang) * r;
        }
        r = (r - r.dot(t1) * t1).normalize_or(t1.any_orthonormal_vector());
        out.push(r);
        t0 = t1;
    }
    out
}

/// Curve points of a curve on a surface: the tube frame's reference is the surface normal
/// (exactly what the compute shader writes, so CPU and GPU tubes are built alike).
#[must_use]
pub fn surface_curve_points(space: Space, pos: &[DVec3], colors: &[Color]) -> Vec<CurvePoint> {
    pos.iter()
        .zip(colors.iter().cycle())
        .map(|(p, c)| {
            let p = p.as_vec3();
            let n = surface_normal_of(space, p.as_dvec3()).as_vec3();
            CurvePoint {
                pos: [p.x, p.y, p.z, 1.0],
                nref: [n.x, n.y, n.z, 0.0],
                color: c.linear(),
            }
        })
        .collect()
}

/// Curve points for the renderer: positions with transported frames and colours.
#[must_use]
pub fn curve_points(pos: &[DVec3], colors: &[Color], seed: DVec3) -> Vec<CurvePoint> {
    let p32: Vec<Vec3> = pos.iter().map(|p| p.as_vec3()).collect();
    let frames = transport_frames(&p32, seed.as_vec3());
    p32.iter()
        .zip(&frames)
        .zip(colors.iter().cycle())
        .map(|((p, f), c)| CurvePoint {
            pos: [p.x, p.y, p.z, 1.0],
            nref: [f.x, f.y, f.z, 0.0],
            color: c.linear(),
        })
        .collect()
}

/// Default reference point of the group spaces.
#[must_use]
pub fn default_reference(space: Space) -> DVec3 {
    match space {
        Space::Split => DVec3::X,
        _ => DVec3::new(0.0, 0.0, 1.0),
    }
}

fn default_radius(space: Space) -> f32 {
    if space.is_minkowski() {
        0.028
    } else {
        0.016
    }
}
