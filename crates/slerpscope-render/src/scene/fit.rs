//! The camera of a scene: the file's, with what it leaves out fitted to what is drawn.

use super::spec::{CameraSpec, ProjectionKind};
use super::validate::{bad, fmt3, fmt32};
use super::SceneError;
use crate::camera::{Camera, Projection};
use crate::draw::DrawList;
use glam::DVec3;

/// The distance from `target` along `dir` at which every point of `list` is inside the
/// perspective view (with a margin for the caption and legend).
#[must_use]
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

/// The margin kept free inside the subject's window, in normalised device units (2% of the
/// picture on each side).
const MARGIN: f64 = 0.04;

/// Fits a perspective view along `-dir` (`dir` points from the target to the eye), of the
/// half-angle tangents `(tan_x, tan_y)`, so that the screen bounds of `points` fill the window `win` = `[x0, x1, y0, y1]` (normalised device
/// coordinates, y up) as tightly as they can: the smallest distance at which both extents fit,
/// then the target moved across the view so that the bounds are centred in the window (when
/// `shift`). Returns the target and the distance.
fn fit_window(
    points: &[DVec3],
    target: DVec3,
    dir: DVec3,
    up: DVec3,
    (tx, ty): (f64, f64),
    win: [f64; 4],
    shift: bool,
) -> Option<(DVec3, f64)> {
    if points.is_empty() {
        return None;
    }
    let f = -dir;
    let right = f.cross(up).normalize_or(f.any_orthonormal_vector());
    let upv = right.cross(f);
    // Only hull points can bound the view: a point's screen x is a/((d − c)·tan_x) with
    // a = v·right, c = v·dir, the slope from (d, 0) to (c, a), and both extreme slopes from a
    // point beyond every c touch the convex hull of the (c, a); likewise y with (c, b). The
    // target moves across the view only, which translates these sets and keeps their hulls.
    // (Exactly so in exact arithmetic; in floating point a point within rounding of a hull
    // edge could bound the view by an ulp more: every figure's camera came out the same.)
    let hull_points: Vec<DVec3> = {
        let v: Vec<(f64, f64, f64)> = points
            .iter()
            .map(|p| {
                let v = *p - target;
                (v.dot(dir), v.dot(right), v.dot(upv))
            })
            .collect();
        let mut keep = vec![false; points.len()];
        for i in hull_2d(&v.iter().map(|&(c, a, _)| (c, a)).collect::<Vec<_>>()) {
            keep[i] = true;
        }
        for i in hull_2d(&v.iter().map(|&(c, _, b)| (c, b)).collect::<Vec<_>>()) {
            keep[i] = true;
        }
        points
            .iter()
            .zip(keep)
            .filter_map(|(p, k)| k.then_some(*p))
            .collect()
    };
    let points = &hull_points[..];
    let (ww, wh) = (win[1] - win[0], win[3] - win[2]);
    let (wx, wy) = (0.5 * (win[0] + win[1]), 0.5 * (win[2] + win[3]));
    // the screen bounds [x0, x1, y0, y1] from distance d, or None with a point behind the eye
    let bounds = |t: DVec3, d: f64| -> Option<[f64; 4]> {
        let mut b = [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for p in points {
            let v = *p - t;
            let depth = d - v.dot(dir);
            if depth <= 1e-9 * d.abs().max(1.0) {
                return None;
            }
            let (x, y) = (v.dot(right) / (depth * tx), v.dot(upv) / (depth * ty));
            b = [b[0].min(x), b[1].max(x), b[2].min(y), b[3].max(y)];
        }
        Some(b)
    };
    let fits =
        |t: DVec3, d: f64| bounds(t, d).is_some_and(|b| b[1] - b[0] <= ww && b[3] - b[2] <= wh);
    let mut t = target;
    let mut d = 0.0;
    for _ in 0..6 {
        let near = points
            .iter()
            .map(|p| (*p - t).dot(dir))
            .fold(f64::NEG_INFINITY, f64::max);
        let mut lo = near.max(0.0) + 1e-9;
        let mut hi = lo * 2.0 + 1.0;
        let mut grow = 0;
        while !fits(t, hi) {
            hi *= 2.0;
            grow += 1;
            if grow > 60 {
                return None;
            }
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if fits(t, mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        d = hi;
        if !shift {
            break;
        }
        let b = bounds(t, d)?;
        let (cx, cy) = (0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]));
        if (cx - wx).abs() < 1e-4 && (cy - wy).abs() < 1e-4 {
            break;
        }
        t += right * ((cx - wx) * d * tx) + upv * ((cy - wy) * d * ty);
    }
    Some((t, d))
}

/// The indices of the vertices of the convex hull of `p` (Andrew's monotone chain; collinear
/// points on an edge left out, duplicates once).
fn hull_2d(p: &[(f64, f64)]) -> Vec<usize> {
    if p.is_empty() {
        return Vec::new();
    }
    let cross_at = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    // Akl–Toussaint: the points extreme along x, y and the diagonals span an octagon inside
    // the hull (counter-clockwise); points strictly inside it are no hull vertices
    let keys: [&dyn Fn((f64, f64)) -> f64; 8] = [
        &|q| q.0,
        &|q| q.0 + q.1,
        &|q| q.1,
        &|q| q.1 - q.0,
        &|q| -q.0,
        &|q| -q.0 - q.1,
        &|q| -q.1,
        &|q| q.0 - q.1,
    ];
    let oct: Vec<(f64, f64)> = keys
        .iter()
        .map(|k| {
            p[(0..p.len())
                .max_by(|&i, &j| k(p[i]).total_cmp(&k(p[j])))
                .unwrap_or(0)]
        })
        .collect();
    let inside = |q: (f64, f64)| {
        (0..8).all(|e| {
            let (a, b) = (oct[e], oct[(e + 1) % 8]);
            a == b || cross_at(a, b, q) > 0.0
        }) && (0..8).any(|e| oct[e] != oct[(e + 1) % 8])
    };
    let mut idx: Vec<usize> = (0..p.len()).filter(|&i| !inside(p[i])).collect();
    idx.sort_unstable_by(|&i, &j| p[i].0.total_cmp(&p[j].0).then(p[i].1.total_cmp(&p[j].1)));
    idx.dedup_by(|a, b| p[*a] == p[*b]);
    if idx.len() < 3 {
        return idx;
    }
    let cross = |o: usize, a: usize, b: usize| {
        (p[a].0 - p[o].0) * (p[b].1 - p[o].1) - (p[a].1 - p[o].1) * (p[b].0 - p[o].0)
    };
    let mut hull: Vec<usize> = Vec::with_capacity(2 * idx.len());
    for pass in 0..2 {
        let start = hull.len();
        let order: Box<dyn Iterator<Item = &usize>> = if pass == 0 {
            Box::new(idx.iter())
        } else {
            Box::new(idx.iter().rev())
        };
        for &i in order {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], i) <= 0.0
            {
                hull.pop();
            }
            hull.push(i);
        }
        hull.pop();
    }
    hull
}

/// The camera of a scene: the file's `spec`, with what it leaves out fitted to `list`. A
/// fitted perspective camera frames everything drawn in the rows `band` (pixels from the
/// top: the legend's bottom to the caption's top) of a picture of `size`, as large as it
/// fits. Minkowski scenes have the timelike x axis up; a scene on the hyperbolic sphere
/// (`bowl`) is seen from 52° above its rim, so that its curves lie on the bowl's inside, not
/// on its outline.
#[allow(clippy::too_many_arguments)]
pub(super) fn camera_for(
    spec: Option<&CameraSpec>,
    list: &DrawList,
    minkowski: bool,
    size: (u32, u32),
    curve_mean: DVec3,
    curve_normal: DVec3,
    band: (f32, f32),
    bowl: bool,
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
    let mut target = spec.target.map(DVec3::from).unwrap_or(centre);
    let aspect = size.0 as f64 / size.1 as f64;
    let eye = match spec.eye {
        Some(e) => DVec3::from(e),
        None => {
            let m = curve_mean - target;
            let dir = match spec.direction {
                Some(d) => DVec3::from(d).normalize_or(DVec3::X),
                None if minkowski => {
                    // timelike x up: look from the side the curves are on, from above
                    let h = DVec3::new(0.0, m.y, m.z);
                    let h = if h.length() > 0.2 {
                        h.normalize()
                    } else {
                        DVec3::new(0.0, 0.85, 0.53)
                    };
                    if bowl {
                        let e = 52f64.to_radians();
                        (h * e.cos() + DVec3::X * e.sin()).normalize()
                    } else {
                        (h + DVec3::X * 0.32).normalize()
                    }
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
            let h = size.1 as f64;
            let win = [
                -1.0 + MARGIN,
                1.0 - MARGIN,
                1.0 - 2.0 * band.1 as f64 / h + MARGIN,
                1.0 - 2.0 * band.0 as f64 / h - MARGIN,
            ];
            let mut points = Vec::new();
            list.for_each_point(|p| points.push(p.as_dvec3()));
            match fit_window(
                &points,
                target,
                dir,
                up,
                {
                    let ty = ((fov as f64).to_radians() * 0.5).tan();
                    (ty * aspect, ty)
                },
                win,
                spec.target.is_none(),
            ) {
                Some((t, d)) => {
                    target = t;
                    t + dir * d
                }
                None => target + dir * radius * 4.0,
            }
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

#[cfg(test)]
mod tests {
    use super::hull_2d;

    /// The hull keeps every point that bounds a view: for points beyond every `c`, the
    /// largest and smallest `a/(d − c)` over the hull's vertices are those over all points
    /// (bit for bit: the same products), on a cloud with duplicates and collinear runs.
    #[test]
    fn the_hull_keeps_the_extreme_slopes() {
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut p: Vec<(f64, f64)> = (0..5000).map(|_| (rnd(), rnd() * 3.0)).collect();
        p.extend((0..50).map(|i| (0.25, i as f64 * 0.01)));
        let dup: Vec<(f64, f64)> = p[..100].to_vec();
        p.extend(dup);
        let hull = hull_2d(&p);
        assert!(hull.len() < 200, "{}", hull.len());
        for d in [1.0 + 1e-9, 1.01, 1.5, 3.0, 40.0] {
            let slope = |&(c, a): &(f64, f64)| a / (d - c);
            let all = p.iter().map(slope);
            let some = hull.iter().map(|&i| slope(&p[i]));
            let max = |it: &mut dyn Iterator<Item = f64>| it.fold(f64::NEG_INFINITY, f64::max);
            let min = |it: &mut dyn Iterator<Item = f64>| it.fold(f64::INFINITY, f64::min);
            assert_eq!(max(&mut all.clone()), max(&mut some.clone()), "{d}");
            assert_eq!(min(&mut all.clone()), min(&mut some.clone()), "{d}");
        }
    }
}
