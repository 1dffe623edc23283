//! Property tests over random keys of every space, degenerate pairs included: equal keys,
//! keys 1e-12 apart, antipodal and near-antipodal, near-null (parabolic) pairs, hyperbolic
//! distances up to 50.

use proptest::prelude::*;
use slerpscope_core::sample_arc;
use slerpscope_core::Squad;
use slerpscope_core::{
    build_curve, Arc, Bezier, Coords, Curve, Method, Point, SamplePlan, Space, SplitQuaternion,
    Variant,
};

fn norm_e(p: &Coords) -> f64 {
    p.iter().map(|v| v * v).sum::<f64>().sqrt()
}

fn max_diff(a: &Coords, b: &Coords) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn on_quadric(space: Space, p: &Coords) -> bool {
    on_quadric_within(space, p, 1e-12 * norm_e(p).powi(2).max(1.0))
}

/// On the quadric within an absolute tolerance of `⟨p,p⟩ − κ`.
fn on_quadric_within(space: Space, p: &Coords, tol: f64) -> bool {
    (space.form(p, p) - space.kappa()).abs() <= tol
        && (space != Space::Hyperbolic || p[1] > 0.0)
        && (space.is_group() || p[0] == 0.0)
}

/// Re-project onto the quadric (as `Point::normalized` does).
fn project(space: Space, p: Coords) -> Coords {
    let q = space.form(&p, &p) / space.kappa();
    p.map(|v| v / q.sqrt())
}

fn point(space: Space, a: f64, b: f64, c: f64, d: f64) -> Coords {
    match space {
        Space::Quaternion => {
            let p = [a + 0.31, b - 0.17, c + 0.05, d + 0.11];
            let n = norm_e(&p).max(1e-3);
            p.map(|v| v / n)
        }
        Space::Sphere => {
            let p = [0.0, a + 0.31, b - 0.17, c + 0.05];
            let n = norm_e(&p).max(1e-3);
            p.map(|v| v / n)
        }
        Space::Split => {
            // a rotation about a timelike axis times a boost about a spacelike one, either sign
            let t = glam::DVec3::new(1.0, 0.6 * b.tanh(), 0.6 * c.tanh());
            let s = glam::DVec3::new(
                c,
                (1.0 + c * c).sqrt() * (3.0 * a).cos(),
                (1.0 + c * c).sqrt() * (3.0 * a).sin(),
            );
            let q = SplitQuaternion::from_timelike_rotation(t, 3.0 * a).unwrap()
                * SplitQuaternion::from_boost(s, 1.5 * d).unwrap();
            let q = if b < 0.0 { -q } else { q };
            q.to_array()
        }
        Space::Hyperbolic => {
            let r = 1.5 * (a + 1.0);
            let al = 3.2 * b;
            [0.0, r.cosh(), r.sinh() * al.cos(), r.sinh() * al.sin()]
        }
        Space::Lorentzian => {
            let x = 2.0 * a;
            let al = 3.2 * b;
            let r = (1.0 + x * x).sqrt();
            [0.0, x, r * al.cos(), r * al.sin()]
        }
    }
}

/// A point whose parameters are those of `base` moved by `spread · offset`.
fn near_point(space: Space, base: &[f64], offset: &[f64], spread: f64) -> Coords {
    let p: Vec<f64> = (0..4).map(|i| base[i] + spread * offset[i]).collect();
    point(space, p[0], p[1], p[2], p[3])
}

#[derive(Clone, Copy, Debug)]
enum Mode {
    Random,
    Equal,
    Close,
    NearAntipodal,
    Antipodal,
    NearNull,
    Far,
}

fn space_strategy() -> impl Strategy<Value = Space> {
    prop_oneof![
        Just(Space::Quaternion),
        Just(Space::Sphere),
        Just(Space::Split),
        Just(Space::Hyperbolic),
        Just(Space::Lorentzian)
    ]
}

fn mode_strategy() -> impl Strategy<Value = Mode> {
    prop_oneof![
        4 => Just(Mode::Random),
        1 => Just(Mode::Equal),
        1 => Just(Mode::Close),
        1 => Just(Mode::NearAntipodal),
        1 => Just(Mode::Antipodal),
        2 => Just(Mode::NearNull),
        1 => Just(Mode::Far),
    ]
}

/// A tangent-ish perturbation direction.
fn nudge(p: &Coords, e: [f64; 4], eps: f64, space: Space) -> Coords {
    let mut q = *p;
    let s = norm_e(p);
    for i in 0..4 {
        q[i] += eps * s * e[i];
    }
    if !space.is_group() {
        q[0] = 0.0;
    }
    project(space, q)
}

/// A pair of keys for the mode, or None where the mode does not apply to the space.
fn pair(space: Space, mode: Mode, r: [f64; 8]) -> Option<(Coords, Coords)> {
    let p0 = point(space, r[0], r[1], r[2], r[3]);
    let p1 = point(space, r[4], r[5], r[6], r[7]);
    let e = [r[7], r[6], r[5], r[4]];
    Some(match mode {
        Mode::Random => (p0, p1),
        Mode::Equal => (p0, p0),
        Mode::Close => (p0, nudge(&p0, e, 1e-12, space)),
        Mode::NearAntipodal => match space {
            Space::Quaternion | Space::Sphere | Space::Split => {
                (p0, nudge(&p0.map(|v| -v), e, 1e-6, space))
            }
            _ => return None,
        },
        Mode::Antipodal => match space {
            Space::Quaternion | Space::Sphere | Space::Split | Space::Lorentzian => {
                (p0, p0.map(|v| -v))
            }
            Space::Hyperbolic => return None,
        },
        Mode::NearNull => {
            // p1 = p0 + null vector orthogonal to p0, then nudged by ±1e-9 or not at all.
            let kick = [0.0, 1e-9, -1e-9][((r[0].abs() * 7.0) as usize) % 3];
            match space {
                Space::Lorentzian => {
                    // n = ⟨a,a⟩ combination: in the plane ⟂ p0 pick timelike t and spacelike s
                    // of equal size; n = t + s is null and ⟂ p0.
                    let p = glam::DVec3::new(p0[1], p0[2], p0[3]);
                    let t = glam::DVec3::new(p.y * p.y + p.z * p.z, p.x * p.y, p.x * p.z);
                    // t ⟂_L p: −t.x p.x + t.y p.y + t.z p.z = 0; ⟨t,t⟩_L = −(y²+z²) < 0
                    let s = glam::DVec3::new(0.0, -p.z, p.y);
                    let lt = (t.x * t.x - t.y * t.y - t.z * t.z).abs().sqrt();
                    let ls = (s.y * s.y + s.z * s.z).sqrt();
                    let n = t / lt + s / ls;
                    let a = 0.5 + r[4].abs();
                    let q = [0.0, p.x + a * n.x, p.y + a * n.y, p.z + a * n.z];
                    (p0, nudge(&q, e, kick, space))
                }
                Space::Split => {
                    let nu = SplitQuaternion::new(
                        1.0,
                        0.8 * r[5],
                        0.8 * r[5] * r[6].cos(),
                        0.8 * r[5] * r[6].sin(),
                    );
                    let q = SplitQuaternion::from_array(p0) * nu;
                    (p0, nudge(&q.to_array(), e, kick, space))
                }
                _ => return None,
            }
        }
        Mode::Far => match space {
            Space::Hyperbolic => {
                // distance 8–17 from a point near the apex, along a tangent (the supported
                // range ends at ≈ 17.3; `keys_beyond_the_supported_range_are_refused` covers
                // what lies beyond)
                let r0 = 0.3 * r[0].abs();
                let q0 = [0.0, r0.cosh(), r0.sinh(), 0.0];
                let d = 8.0 + 8.5 * r[1].abs();
                let tang = [0.0, r0.sinh(), r0.cosh(), 0.0]; // unit, ⟂_L q0
                let b = r[2] * 3.0;
                // rotate the tangent in the plane ⟂ q0: mix with z
                let t = [0.0, tang[1] * b.cos(), tang[2] * b.cos(), b.sin()];
                let q1 = [
                    0.0,
                    q0[1] * d.cosh() + t[1] * d.sinh(),
                    q0[2] * d.cosh() + t[2] * d.sinh(),
                    t[3] * d.sinh(),
                ];
                (q0, project(space, q1))
            }
            Space::Lorentzian => {
                // timelike distance 8–17 from the waist, either half
                let d = (8.0 + 8.5 * r[1].abs()) * r[3].signum();
                let (a0, a1) = (3.2 * r[2], 3.2 * r[4]);
                let x0 = 0.5 * r[5];
                let q0 = [
                    0.0,
                    x0,
                    (1.0 + x0 * x0).sqrt() * a0.cos(),
                    (1.0 + x0 * x0).sqrt() * a0.sin(),
                ];
                (
                    q0,
                    [0.0, d.sinh(), d.cosh() * a1.cos(), d.cosh() * a1.sin()],
                )
            }
            _ => return None,
        },
    })
}

/// The tolerance scale of sample `h` of `arc`: the size of the terms of the closed form, and
/// for the `definition` variant, whose products of group elements are the size of
/// `|q₀|·|q₁|`, that product. (Nearly antipodal pairs need no factor `1/sin θ`: the tangent is
/// formed in double length.)
fn scale(arc: &Arc, h: f64) -> f64 {
    let (a, b) = arc.coefficients(h);
    let s = norm_e(&arc.q0()) * a.abs()
        + norm_e(&arc.u()) * b.abs()
        + norm_e(&arc.q0())
        + norm_e(&arc.q1()) * b.abs();
    s.max(norm_e(&arc.q0()) * norm_e(&arc.q1()))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 600, ..ProptestConfig::default() })]

    #[test]
    fn slerp_variants_agree_and_stay_on_the_quadric(
        space in space_strategy(),
        mode in mode_strategy(),
        r in prop::array::uniform8(-1.0f64..1.0),
        n in prop_oneof![Just(1usize), Just(2), Just(7), Just(64), Just(1000)],
    ) {
        let pair = pair(space, mode, r);
        prop_assume!(pair.is_some(), "the mode does not apply to the space");
        let (p0, p1) = pair.unwrap();
        let arc = match Arc::new(space, p0, p1) {
            Ok(a) => a,
            Err(_) => {
                // Only the documented failures: antipodal sphere points; de Sitter c ≤ −1.
                let c = space.form(&p0, &p1) / space.kappa();
                prop_assert!(matches!(space, Space::Sphere | Space::Lorentzian), "{space} {mode:?}");
                if space == Space::Sphere { prop_assert!(c < -1.0 + 1e-12); } else { prop_assert!(c <= -1.0 + 1e-9); }
                return Ok(());
            }
        };
        let all: Vec<Vec<Coords>> = Variant::ALL.iter().map(|&v| {
            let mut out = Vec::new();
            sample_arc(&arc, v, n, 0..n + 1, &mut out);
            out
        }).collect();
        for (vi, s) in all.iter().enumerate() {
            let v = Variant::ALL[vi];
            prop_assert_eq!(s.len(), n + 1);
            prop_assert!(max_diff(&s[0], &arc.q0()) <= 1e-15 * norm_e(&arc.q0()), "{} start", v);
            prop_assert!(max_diff(&s[n], &arc.q1()) <= 1e-12 * scale(&arc, 1.0), "{} end {:?} {:?}", v, s[n], arc.q1());
            for (k, p) in s.iter().enumerate() {
                prop_assert!(p.iter().all(|x| x.is_finite()));
                let h = k as f64 / n as f64;
                let tol = 1e-12 * norm_e(p).powi(2).max(1.0);
                prop_assert!(on_quadric_within(space, p, tol), "{} {} {:?} {:?} k={}", v, space, mode, p, k);
                // README's bound: `definition` multiplies two key-sized group elements, so it
                // agrees with the sums of key-sized terms within 1e-12·K², K the larger key norm
                // (a de Sitter pair at distance 8 with c = 0.36 differs by 1.2e-7 at K = 1490)
                let k_norm = norm_e(&arc.q0()).max(norm_e(&arc.q1())).max(1.0);
                let d = max_diff(p, &all[0][k]);
                prop_assert!(d <= 1e-12 * k_norm * k_norm, "{} vs definition: {} at k={} ({:?} {:?}, scale {})", v, d, k, space, mode, scale(&arc, h));
                // the sums of key-sized terms agree with `sine` within the sums' own bound
                if v != Variant::Definition {
                    let d = max_diff(p, &all[1][k]);
                    prop_assert!(d <= 1e-12 * k_norm, "{} vs sine: {} at k={} ({:?} {:?}, scale {})", v, d, k, space, mode, scale(&arc, h));
                }
            }
        }
    }

    #[test]
    fn slerp_has_constant_speed(
        space in space_strategy(),
        r in prop::array::uniform8(-1.0f64..1.0),
        h in 0.05f64..0.95,
    ) {
        // d²/dh² q = −θ² q (elliptic, 2.6), +φ² q (hyperbolic, 3.6), 0 (parabolic, 3.7), with θ, φ
        // from c = ⟨q₀,q₁⟩/κ alone.
        let (p0, p1) = pair(space, Mode::Random, r).unwrap();
        let arc = match Arc::new(space, p0, p1) {
            Ok(a) => a,
            Err(e) => {
                // only de Sitter pairs with ⟨p,q⟩_L ≤ −1 have no geodesic
                prop_assert!(space == Space::Lorentzian && space.form(&p0, &p1) <= -1.0 + 1e-9, "{space}: {e:?}");
                return Ok(());
            }
        };
        let c = space.form(&arc.q0(), &arc.q1()) / space.kappa();
        let (sigma, a2) = if c < 1.0 { (-1.0, c.acos().powi(2)) } else { (1.0, c.acosh().powi(2)) };
        let q = |h: f64| slerpscope_core::eval_arc(&arc, Variant::Definition, h);
        let dh = 1e-3;
        let (qm, q0, qp) = (q(h - dh), q(h), q(h + dh));
        let tol = (1e-6 + a2 * a2 * dh * dh) * norm_e(&q0) + 1e-9 * norm_e(&q0) * a2.max(1.0);
        for i in 0..4 {
            let d2 = (qm[i] - 2.0 * q0[i] + qp[i]) / (dh * dh);
            prop_assert!((d2 - sigma * a2 * q0[i]).abs() <= tol * 10.0, "{space} {d2} vs {}", sigma * a2 * q0[i]);
        }
    }

    #[test]
    fn squad_passes_through_the_keys_and_is_c1_there(
        space in space_strategy(),
        k in 3usize..6,
        r in prop::collection::vec(-1.0f64..1.0, 24),
    ) {
        // de Sitter keys in small steps, so that consecutive keys are joined by geodesics
        let spread = if space == Space::Lorentzian { 0.15 } else { 1.0 };
        let keys: Vec<Coords> = (0..k).map(|i| near_point(space, &r[0..4], &r[4 * i..4 * i + 4], spread)).collect();
        let pts: Vec<Point> = keys.iter().map(|c| Point::new(space, &c[4 - space.dim()..]).unwrap()).collect();
        let squad = match Squad::new(&pts, Variant::DeMoivre) {
            Ok(s) => s,
            Err(e) => {
                // Only the documented refusals: on the de Sitter sphere and the split
                // quaternions a log or a geodesic that does not exist; antipodal sphere keys.
                prop_assert!(documented_squad_refusal(space, &e.to_string()), "{space}: {e}");
                return Ok(());
            }
        };
        let fixed = squad.keys().to_vec();
        // Rounding is relative to the largest coordinates involved (far points of H₀² and S₁²
        // are large vectors); the inner quadrangle points can be farther out than the keys.
        let big = fixed.iter().chain(squad.inner_points()).map(norm_e).fold(1.0, f64::max);
        let mut broken = vec![false; k - 1];
        for i in 0..k - 1 {
            let a = squad.eval_segment(i, 0.0);
            let b = squad.eval_segment(i, 1.0);
            prop_assert!(a.is_ok() && b.is_ok(), "{space}: squad fails at a key: {a:?} {b:?}");
            let (a, b) = (a.unwrap(), b.unwrap());
            let s = norm_e(&fixed[i]).max(norm_e(&fixed[i + 1]));
            prop_assert!(max_diff(&a, &fixed[i]) <= 1e-12 * s);
            prop_assert!(max_diff(&b, &fixed[i + 1]) <= 1e-11 * s * s, "{space} end of {i}: {b:?} {:?}", fixed[i + 1]);
            for j in 0..=8 {
                match squad.eval_segment(i, j as f64 / 8.0) {
                    Ok(p) => prop_assert!(on_quadric_within(space, &p, 1e-12 * big * big), "{space} {p:?}"),
                    Err(e) => {
                        // the outer slerp between the inner curves may have no geodesic there
                        prop_assert!(documented_squad_refusal(space, &e.to_string()) && space != Space::Sphere, "{space}: {e}");
                        broken[i] = true;
                    }
                }
            }
        }
        // C¹: one-sided derivatives agree at inner keys.
        for (i, key) in fixed.iter().enumerate().take(k - 1).skip(1) {
            let d = one_sided_derivatives(&squad, i);
            prop_assert!(d.is_some() || broken[i - 1] || broken[i], "{space}: squad fails next to key {i}");
            let Some((left, right)) = d else { continue };
            let mag = left.iter().chain(&right).map(|v| v.abs()).fold(norm_e(key), f64::max);
            for c in 0..4 {
                prop_assert!((right[c] - left[c]).abs() <= 1e-4 * mag, "{space} key {i} coord {c}: {left:?} vs {right:?}");
            }
        }
    }

    #[test]
    fn lorentz_action_preserves_the_form_and_the_sheet(
        r in prop::array::uniform8(-1.0f64..1.0),
    ) {
        let q = SplitQuaternion::from_array(point(Space::Split, r[0], r[1], r[2], r[3]));
        let m = q.to_lorentz_matrix();
        for sp in [Space::Hyperbolic, Space::Lorentzian] {
            let p = point(sp, r[4], r[5], r[6], r[7]);
            let v = glam::DVec3::new(p[1], p[2], p[3]);
            let w = q.transform(v);
            let lor = |a: glam::DVec3| -a.x * a.x + a.y * a.y + a.z * a.z;
            let e = w.length_squared().max(1.0);
            prop_assert!((lor(w) - lor(v)).abs() <= 1e-12 * e);
            prop_assert!((m * v - w).length() <= 1e-12 * e.sqrt());
            if sp == Space::Hyperbolic { prop_assert!(w.x > 0.0); }
        }
    }

    #[test]
    fn bezier_stays_on_the_surface_and_ends_at_the_end_keys(
        space in prop_oneof![Just(Space::Sphere), Just(Space::Hyperbolic), Just(Space::Lorentzian)],
        k in 2usize..7,
        r in prop::collection::vec(-1.0f64..1.0, 28),
    ) {
        let keys: Vec<Point> = (0..k).map(|i| {
            let o = &r[4 * i + 4..4 * i + 8];
            let c = if space == Space::Sphere {
                // within a cap of about 60° around a random axis: always inside a hemisphere
                let a = point(space, r[0], r[1], r[2], r[3]);
                project(space, [0.0, a[1] + 0.5 * o[0], a[2] + 0.5 * o[1], a[3] + 0.5 * o[2]])
            } else {
                near_point(space, &r[0..4], o, 0.3)
            };
            Point::new(space, &c[1..]).unwrap()
        }).collect();
        let curve = match Bezier::new(&keys, Variant::Sine) {
            Ok(c) => c,
            Err(e) => {
                // only the de Sitter sphere has keys no chart holds (or whose smoothed curve
                // leaves every chart); the sphere keys lie in a cap and H₀² has one global chart
                prop_assert!(space == Space::Lorentzian && e.to_string().contains("chart"), "{e}");
                return Ok(());
            }
        };
        let (_, pts) = slerpscope_core::sample(&curve, &SamplePlan::uniform(k - 1, 16).unwrap()).unwrap();
        for p in &pts { prop_assert!(on_quadric(space, p), "{p:?}"); }
        let s = norm_e(&keys[k - 1].coords());
        prop_assert!(max_diff(&pts[0], &keys[0].coords()) <= 1e-12 * norm_e(&keys[0].coords()));
        prop_assert!(max_diff(&pts[pts.len() - 1], &keys[k - 1].coords()) <= 1e-12 * s);
    }
}

/// Whether a squad error is one of the documented refusals of `space`.
fn documented_squad_refusal(space: Space, e: &str) -> bool {
    match space {
        Space::Lorentzian | Space::Split => ["logarithm", "no geodesic", "no MSlerp"]
            .iter()
            .any(|m| e.contains(m)),
        Space::Sphere => e.contains("antipodal"),
        _ => false,
    }
}

/// The derivatives d/dh at key `i` from segment `i − 1` (left) and segment `i` (right),
/// by Richardson-extrapolated one-sided differences (error O(d²)).
fn one_sided_derivatives(curve: &dyn Curve, i: usize) -> Option<(Coords, Coords)> {
    let d = 1e-4;
    let q = curve.eval_segment(i, 0.0).ok()?;
    let (r1, r2) = (
        curve.eval_segment(i, d).ok()?,
        curve.eval_segment(i, 2.0 * d).ok()?,
    );
    let (l1, l2) = (
        curve.eval_segment(i - 1, 1.0 - d).ok()?,
        curve.eval_segment(i - 1, 1.0 - 2.0 * d).ok()?,
    );
    let right = [0, 1, 2, 3].map(|c| 2.0 * (r1[c] - q[c]) / d - (r2[c] - q[c]) / (2.0 * d));
    let left = [0, 1, 2, 3].map(|c| 2.0 * (q[c] - l1[c]) / d - (q[c] - l2[c]) / (2.0 * d));
    Some((left, right))
}

#[test]
fn the_c1_check_sees_the_corners_of_piecewise_slerp() {
    // The check used for squad must fail where the curve is not C¹.
    let keys = Point::parse_keys(
        Space::Quaternion,
        &[
            vec![1.0, 0.0, 0.0, 0.0],
            vec![0.7, 0.7, 0.1, 0.0],
            vec![0.5, 0.1, 0.8, 0.3],
        ],
        true,
    )
    .unwrap();
    let slerp = build_curve(Method::Slerp, &keys, Variant::DeMoivre).unwrap();
    let (l, r) = one_sided_derivatives(&slerp, 1).unwrap();
    assert!((0..4).map(|c| (l[c] - r[c]).abs()).fold(0.0, f64::max) > 0.1);
    let squad = build_curve(Method::Squad, &keys, Variant::DeMoivre).unwrap();
    let (l, r) = one_sided_derivatives(&squad, 1).unwrap();
    assert!((0..4).map(|c| (l[c] - r[c]).abs()).fold(0.0, f64::max) < 1e-6);
}

#[test]
fn every_method_samples_every_space() {
    for space in Space::ALL {
        let keys: Vec<Point> = (0..4)
            .map(|i| {
                let c = point(
                    space,
                    0.1 * i as f64,
                    0.2 + 0.1 * i as f64,
                    0.05 * i as f64,
                    0.3,
                );
                Point::new(space, &c[4 - space.dim()..]).unwrap()
            })
            .collect();
        for m in Method::ALL {
            let c = build_curve(m, &keys, Variant::default());
            if m == Method::Bezier && space.is_group() {
                assert!(c.is_err());
                continue;
            }
            let c = c.unwrap_or_else(|e| panic!("{space} {m}: {e}"));
            let (t, p) = slerpscope_core::sample(&c, &SamplePlan::uniform(3, 10).unwrap()).unwrap();
            assert_eq!(t.len(), 31);
            assert!(p.iter().all(|q| on_quadric(space, q)), "{space} {m}");
        }
    }
}

/// A point of the closed-form geodesic of each space at parameter `t` (independent of the
/// library): through the apex of H₀² at rapidity `t` along the y or z axis; the timelike
/// geodesic of S₁² through the waist; the one-parameter subgroup `exp(t ε)` of the split
/// quaternions (a boost about `ε = j` or `k`); a great circle of S² and S³ in a coordinate
/// plane.
fn geodesic(space: Space, t: f64, axis: usize) -> Coords {
    let (a, b) = match space {
        Space::Hyperbolic => (t.cosh(), t.sinh()),
        Space::Lorentzian => (t.sinh(), t.cosh()),
        Space::Split => (t.cosh(), t.sinh()),
        _ => (t.cos(), t.sin()),
    };
    let mut p = [0.0; 4];
    match space {
        Space::Split | Space::Quaternion => {
            p[0] = a;
            p[2 + axis] = b;
        }
        _ => {
            p[1] = a;
            p[2 + axis] = b;
        }
    }
    p
}

/// `cosh(m ln 2)` and `sinh(m ln 2)`, exact in f64 for |m| ≤ 26: `(2^m ± 2^−m)/2`.
fn exact_cosh_sinh(m: i32) -> (f64, f64) {
    let (p, q) = (2f64.powi(m), 2f64.powi(-m));
    (0.5 * (p + q), 0.5 * (p - q))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    /// Far from the origin and near antipodal, every variant follows the closed-form geodesic
    /// through two keys on it, within a few units in the last place of the keys' size (of their
    /// product for the `definition` variant, whose group products are that large).
    ///
    /// The keys are exact points of their quadric, so that the reference does not inherit
    /// their rounding: on the Minkowski spaces `t = m ln 2` with integer `m` up to ±24 (distance
    /// up to 16.6, coordinates up to 2²³), where `cosh t = (2^m + 2^−m)/2` is exact; on S² and
    /// S³ arcs in a coordinate plane up to 1e-9 from antipodal, whose reference angle is taken
    /// from the stored key itself.
    #[test]
    fn far_and_near_antipodal_slerps_follow_the_closed_form(
        space in space_strategy(),
        m0 in -24i32..=24,
        m1 in -24i32..=24,
        delta_exp in -9.0f64..0.0,
        axis in 0usize..2,
        n in prop_oneof![Just(1usize), Just(2), Just(5), Just(64), Just(333)],
    ) {
        let ln2 = std::f64::consts::LN_2;
        let (k0, k1, t0, t1) = if space.is_minkowski() {
            let key = |m: i32| {
                let (c, s) = exact_cosh_sinh(m);
                let (a, b) = if space == Space::Lorentzian { (s, c) } else { (c, s) };
                let mut p = [0.0; 4];
                let i = if space == Space::Split { 0 } else { 1 };
                p[i] = a;
                p[2 + axis] = b;
                p
            };
            prop_assume!(m0 != m1);
            (key(m0), key(m1), m0 as f64 * ln2, m1 as f64 * ln2)
        } else {
            let d = 10f64.powf(delta_exp);
            let mut k1 = geodesic(space, std::f64::consts::PI - d, axis);
            // the stored key's own angle is the reference end point
            let i = if space == Space::Quaternion { 0 } else { 1 };
            let t1 = k1[2 + axis].atan2(k1[i]);
            k1 = geodesic(space, t1, axis);
            (geodesic(space, 0.0, axis), k1, 0.0, t1)
        };
        let keys = Point::parse_keys(space, &[k0[4 - space.dim()..].to_vec(), k1[4 - space.dim()..].to_vec()], true).unwrap();
        let (q0, q1) = (keys[0].coords(), keys[1].coords());
        prop_assert!(max_diff(&q0, &k0) <= 2.0 * f64::EPSILON * norm_e(&k0));
        let size = norm_e(&q0) + norm_e(&q1);
        // the group curves are the shortest arcs: on S³, q₁ → −q₁ (angle t₁ − π) when ⟨q₀,q₁⟩ < 0
        let t1 = if space == Space::Quaternion && t1.cos() < 0.0 { t1 - std::f64::consts::PI } else { t1 };
        for v in Variant::ALL {
            let curve = build_curve(Method::Slerp, &keys, v).unwrap();
            let (ts, pts) = slerpscope_core::sample(&curve, &SamplePlan::uniform(1, n).unwrap()).unwrap();
            for (t, p) in ts.iter().zip(&pts) {
                let exact = geodesic(space, t0 + t * (t1 - t0), axis);
                let tol = if v == Variant::Definition {
                    64.0 * f64::EPSILON * norm_e(&q0).max(1.0) * norm_e(&q1).max(1.0)
                } else {
                    64.0 * f64::EPSILON * size
                };
                // the reference is exact to a few ulps of its own coordinates times |t|
                let tol = tol + 8.0 * f64::EPSILON * (1.0 + t0.abs().max(t1.abs())) * norm_e(&exact);
                let d = max_diff(p, &exact);
                prop_assert!(d <= tol, "{space} {v} n={n} t={t}: {p:?} vs {exact:?}: {d:e} > {tol:e}");
            }
        }
    }

    /// Keys beyond the supported range of the Minkowski spaces, or on the light cone to f64
    /// precision, are refused with a message that names the limit; keys inside it are taken.
    #[test]
    fn keys_beyond_the_supported_range_are_refused(
        space in prop_oneof![Just(Space::Split), Just(Space::Hyperbolic), Just(Space::Lorentzian)],
        t in 0.0f64..50.0,
        axis in 0usize..2,
        normalize in any::<bool>(),
    ) {
        let k = geodesic(space, t, axis);
        let size = k.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        match Point::new_or_normalized(space, &k[4 - space.dim()..], normalize).map_err(|e| e.to_string()) {
            Ok(p) => {
                prop_assert!(size <= 1.01 * slerpscope_core::MINKOWSKI_LIMIT, "{space} t={t} accepted");
                let c = p.coords();
                prop_assert!(max_diff(&c, &k) <= 1e-9 * size, "{space} t={t}: {c:?} vs {k:?}");
            }
            Err(e) => {
                prop_assert!(size > 0.99 * slerpscope_core::MINKOWSKI_LIMIT, "{space} t={t} refused: {e}");
                // beyond 2²⁶ the f64 values of cosh t and sinh t may round to either side of
                // each other: the key as given is then on the wrong side of the light cone
                let wrong_side = size > 67_108_864.0 && e.contains("is not");
                prop_assert!(e.contains("16777216") || e.contains("lightlike") || wrong_side, "{e}");
            }
        }
    }
}
