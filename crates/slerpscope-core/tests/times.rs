//! Key times: squad C¹ in time, the spline C² at every key, on every space; refusals.
//!
//! The smoothness checks are one-sided finite differences at each inner key, in key time,
//! on the curve's coordinates. With step δ the second-order one-sided first difference
//! `(−3f₀ + 4f₁ − f₂)/(2δ)` is off by at most `δ²M₃/3 + 8e/(2δ)` and the one-sided second
//! difference `(2f₀ − 5f₁ + 4f₂ − f₃)/δ²` by at most `11δ²M₄/12 + 12e/δ²`, where `M_k`
//! bounds the k-th time derivative next to the key and `e` the error of one evaluated
//! coordinate (taken as 64 ulps of 1). Two one-sided values of a C¹ (C²) curve therefore
//! agree within twice that; `M_k` is estimated by a k-th difference over an eighth of the
//! shorter neighbouring interval, times a safety factor 8. A curve with a jump fails.

use slerpscope_core::{
    build_curve_timed, Curve, Error, KeySpline, KeyTimes, Method, Point, Space, Squad, TimesError,
    Variant,
};

const TIMES: [f64; 5] = [0.0, 0.3, 1.5, 2.0, 4.0];
const E: f64 = 64.0 * f64::EPSILON;

fn cases() -> Vec<(Space, Vec<Vec<f64>>)> {
    vec![
        (
            Space::Quaternion,
            vec![
                vec![1.0, 0.0, 0.0, 0.0],
                vec![0.9, 0.3, -0.2, 0.1],
                vec![0.5, 0.5, 0.5, -0.4],
                vec![-0.2, 0.7, 0.1, 0.6],
                vec![0.3, -0.4, 0.8, 0.2],
            ],
        ),
        (
            Space::Split,
            vec![
                vec![1.0, 0.0, 0.0, 0.0],
                vec![1.0, 0.3, 0.2, 0.1],
                vec![1.2, -0.2, 0.5, 0.1],
                vec![0.9, 0.4, -0.3, 0.2],
                vec![1.0, 0.1, 0.1, -0.4],
            ],
        ),
        (
            Space::Sphere,
            vec![
                vec![1.0, 0.0, 0.0],
                vec![0.6, 0.8, 0.0],
                vec![0.0, 0.6, 0.8],
                vec![0.3, -0.2, 0.9],
                vec![-0.5, 0.5, 0.7],
            ],
        ),
        (
            Space::Hyperbolic,
            vec![
                vec![1.0, 0.0, 0.0],
                vec![1.2, 0.5, 0.1],
                vec![1.5, -0.3, 0.9],
                vec![2.0, 1.0, 1.2],
                vec![1.1, 0.2, -0.4],
            ],
        ),
        (
            Space::Lorentzian,
            vec![
                vec![0.0, 1.0, 0.0],
                vec![0.3, 1.0, 0.4],
                vec![0.5, 0.2, 1.2],
                vec![-0.2, 0.9, 0.9],
                vec![0.4, -0.3, 1.1],
            ],
        ),
    ]
}

fn points(space: Space, raw: &[Vec<f64>]) -> Vec<Point> {
    Point::parse_keys(space, raw, true).unwrap()
}

/// `f(T_i + side·k·δ)` for k = 0..n, evaluated in segment i (side +1) or i−1 (side −1).
fn side(c: &dyn Curve, t: &[f64], i: usize, right: bool, delta: f64, n: usize) -> Vec<[f64; 4]> {
    (0..n)
        .map(|k| {
            let s = k as f64 * delta;
            if right {
                c.eval_segment(i, s / (t[i + 1] - t[i])).unwrap()
            } else {
                c.eval_segment(i - 1, 1.0 - s / (t[i] - t[i - 1])).unwrap()
            }
        })
        .collect()
}

fn comb(f: &[[f64; 4]], w: &[f64], scale: f64) -> [f64; 4] {
    [0, 1, 2, 3].map(|j| w.iter().zip(f).map(|(w, p)| w * p[j]).sum::<f64>() / scale)
}

fn sup(a: [f64; 4]) -> f64 {
    a.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Estimate of the sup of the k-th time derivative next to key i (both sides), ×8.
fn m_k(c: &dyn Curve, t: &[f64], i: usize, k: usize) -> f64 {
    let h = (t[i] - t[i - 1]).min(t[i + 1] - t[i]) / 8.0;
    let w: &[f64] = if k == 3 {
        &[-1.0, 3.0, -3.0, 1.0]
    } else {
        &[1.0, -4.0, 6.0, -4.0, 1.0]
    };
    let mut m = 0.0f64;
    for right in [false, true] {
        let f = side(c, t, i, right, h, k + 1);
        m = m.max(sup(comb(&f, w, h.powi(k as i32))));
    }
    8.0 * m.max(1.0)
}

/// |one-sided first derivatives' difference| and its bound at key i.
fn c1_jump(c: &dyn Curve, t: &[f64], i: usize) -> (f64, f64) {
    let d = 1e-4;
    let r = comb(&side(c, t, i, true, d, 3), &[-3.0, 4.0, -1.0], 2.0 * d);
    let l = comb(&side(c, t, i, false, d, 3), &[-3.0, 4.0, -1.0], -2.0 * d);
    let bound = 2.0 * (d * d * m_k(c, t, i, 3) / 3.0 + 8.0 * E / (2.0 * d));
    (sup([0, 1, 2, 3].map(|j| r[j] - l[j])), bound)
}

/// |one-sided second derivatives' difference| and its bound at key i.
fn c2_jump(c: &dyn Curve, t: &[f64], i: usize) -> (f64, f64) {
    let d = 4e-4;
    let w = [2.0, -5.0, 4.0, -1.0];
    let r = comb(&side(c, t, i, true, d, 4), &w, d * d);
    let l = comb(&side(c, t, i, false, d, 4), &w, d * d);
    let bound = 2.0 * (11.0 * d * d * m_k(c, t, i, 4) / 12.0 + 12.0 * E / (d * d));
    (sup([0, 1, 2, 3].map(|j| r[j] - l[j])), bound)
}

fn timed() -> KeyTimes {
    KeyTimes::new(TIMES.to_vec()).unwrap()
}

#[test]
fn squad_with_times_is_c1_in_time_and_the_uniform_inner_points_are_not() {
    for (space, raw) in cases() {
        let keys = points(space, &raw);
        let c = Squad::with_times(&keys, Variant::default(), Some(timed())).unwrap();
        let plain = Squad::new(&keys, Variant::default()).unwrap();
        let mut worst_plain = 0.0f64;
        for i in 1..TIMES.len() - 1 {
            let (jump, bound) = c1_jump(&c, &TIMES, i);
            assert!(
                jump <= bound,
                "{space} key {i}: dq/dτ jumps by {jump:e} > {bound:e}"
            );
            let (jp, bp) = c1_jump(&plain, &TIMES, i);
            worst_plain = worst_plain.max(jp / bp);
        }
        // The thesis's inner points under uneven times: the velocity jumps (the test has teeth).
        assert!(worst_plain > 100.0, "{space}: {worst_plain}");
    }
}

#[test]
fn squad_with_even_times_is_todays_squad_bit_for_bit() {
    for (space, raw) in cases() {
        let keys = points(space, &raw);
        let plain = Squad::new(&keys, Variant::default()).unwrap();
        for times in [
            vec![0.0, 1.0, 2.0, 3.0, 4.0],
            vec![-4.0, -2.0, 0.0, 2.0, 4.0],
        ] {
            let t = KeyTimes::new(times).unwrap();
            let c = Squad::with_times(&keys, Variant::default(), Some(t.clone())).unwrap();
            assert_eq!(c.inner_points(), plain.inner_points(), "{space}");
            let b = build_curve_timed(Method::Squad, &keys, Variant::default(), Some(&t)).unwrap();
            for k in 0..=40 {
                let h = k as f64 / 40.0;
                for i in 0..4 {
                    assert_eq!(
                        b.eval_segment(i, h).unwrap(),
                        plain.eval_segment(i, h).unwrap()
                    );
                }
            }
        }
    }
}

#[test]
fn spline_is_c2_at_every_key_and_passes_through_them_on_every_space() {
    for (space, raw) in cases() {
        let keys = points(space, &raw);
        for times in [TIMES.to_vec(), vec![0.0, 1.0, 2.0, 3.0, 4.0]] {
            let t = KeyTimes::new(times.clone()).unwrap();
            let c = KeySpline::new(&keys, Some(t.clone())).unwrap();
            let sq = Squad::with_times(&keys, Variant::default(), Some(t.clone())).unwrap();
            let mut squad_jumps = 0.0f64;
            for i in 1..times.len() - 1 {
                let (jump, bound) = c2_jump(&c, &times, i);
                eprintln!("{space} {i}: C2 jump {jump:e} bound {bound:e}");
                assert!(
                    jump <= bound,
                    "{space} key {i}: d²q/dτ² jumps by {jump:e} > {bound:e}"
                );
                assert!(bound < 1e-3, "{space} key {i}: bound {bound:e}");
                let (jump, bound) = c1_jump(&c, &times, i);
                assert!(
                    jump <= bound,
                    "{space} key {i}: dq/dτ jumps by {jump:e} > {bound:e}"
                );
                let (js, bs) = c2_jump(&sq, &times, i);
                squad_jumps = squad_jumps.max(js / bs);
            }
            // Squad is C¹ only: its second derivative jumps where the spline's does not.
            assert!(squad_jumps > 100.0, "{space}: {squad_jumps}");
            // Through every key, from both sides, and every sample a valid point.
            for (i, k) in c.keys().iter().enumerate() {
                let p = c.eval_time(times[i]).unwrap();
                assert_eq!(&p, k);
                for s in [-1.0, 1.0] {
                    let tau = times[i] + s * 1e-9;
                    if let Ok(q) = c.eval_time(tau) {
                        assert!(sup([0, 1, 2, 3].map(|j| q[j] - k[j])) < 1e-7, "{space} {i}");
                    }
                }
            }
            for k in 0..=400 {
                let tau = times[0] + (times[4] - times[0]) * k as f64 / 400.0;
                let p = c.eval_time(tau).unwrap();
                space.check_sample(&p).unwrap();
                let q = space.form(&p, &p);
                assert!(
                    (q - space.kappa()).abs() < 1e-12 * sup(p).powi(2),
                    "{space} {p:?}"
                );
            }
        }
    }
}

#[test]
fn spline_refuses_keys_without_a_logarithm_and_times_that_do_not_fit() {
    let s = points(
        Space::Sphere,
        &[
            vec![1.0, 0.0, 0.0],
            vec![-1.0, 0.0, 0.0],
            vec![0.0, 1.0, 0.0],
        ],
    );
    let e = KeySpline::new(&s, None).unwrap_err();
    assert!(
        matches!(
            e,
            Error::KeyPair {
                first: 0,
                second: 1,
                ..
            }
        ),
        "{e}"
    );
    // de Sitter neighbours with ⟨p,q⟩_L < −1: no geodesic and no logarithm.
    let r = 1.3f64;
    let l = points(
        Space::Lorentzian,
        &[vec![0.0, 1.0, 0.0], vec![r.sinh(), -r.cosh(), 0.0]],
    );
    let e = KeySpline::new(&l, None).unwrap_err();
    assert!(
        matches!(
            e,
            Error::KeyPair {
                first: 0,
                second: 1,
                ..
            }
        ),
        "{e}"
    );
    let q = points(
        Space::Quaternion,
        &[vec![1.0, 0.0, 0.0, 0.0], vec![0.0, 1.0, 0.0, 0.0]],
    );
    let t = KeyTimes::new(vec![0.0, 1.0, 2.0]).unwrap();
    for m in Method::ALL {
        let e = build_curve_timed(m, &q, Variant::default(), Some(&t)).unwrap_err();
        assert_eq!(
            e,
            Error::Times(TimesError::Count { times: 3, keys: 2 }),
            "{m}"
        );
    }
}

#[test]
fn every_method_takes_times_and_evaluates_in_them() {
    for (space, raw) in cases() {
        let keys = points(space, &raw);
        let t = timed();
        for m in Method::ALL {
            let Ok(c) = build_curve_timed(m, &keys, Variant::default(), Some(&t)) else {
                continue;
            };
            assert_eq!(c.key_times(), Some(&t), "{space} {m}");
            assert!(matches!(
                c.eval_time(4.5),
                Err(Error::Times(TimesError::Outside { time, .. })) if time == 4.5
            ));
            assert!((c.time_at(1, 0.5) - 0.9).abs() < 1e-15);
            // Slerp and the projection method are the untimed curve, reparametrised.
            if matches!(m, Method::Slerp | Method::Bezier) {
                let u = build_curve_timed(m, &keys, Variant::default(), None).unwrap();
                for (tau, t) in [(0.9, 1.5), (3.0, 3.5), (0.0, 0.0), (4.0, 4.0)] {
                    let (a, b) = (c.eval_time(tau).unwrap(), u.eval(t).unwrap());
                    assert!(
                        sup([0, 1, 2, 3].map(|j| a[j] - b[j])) < 1e-14,
                        "{space} {m}"
                    );
                }
            }
        }
    }
}

/// Keys of every space over a wide range: rotations of any angle, split quaternions with
/// boosts up to rapidity 3, H₀² points to distance 4, de Sitter points to height 3.
fn far_point(space: Space, a: f64, b: f64, c: f64, d: f64) -> Vec<f64> {
    let n = |p: &[f64]| p.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-3);
    match space {
        Space::Quaternion => {
            let p = [a + 0.31, b - 0.17, c + 0.05, d + 0.11];
            p.iter().map(|v| v / n(&p)).collect()
        }
        Space::Sphere => {
            let p = [a + 0.31, b - 0.17, c + 0.05];
            p.iter().map(|v| v / n(&p)).collect()
        }
        Space::Split => {
            // exp of a pure split quaternion (x timelike part, y, z spacelike)
            let v = [1.5 * a, 1.5 * b, 1.5 * c];
            let s = v[0] * v[0] - v[1] * v[1] - v[2] * v[2];
            let (w, k) = if s > 0.0 {
                (s.sqrt().cos(), s.sqrt().sin() / s.sqrt())
            } else if s < 0.0 {
                ((-s).sqrt().cosh(), (-s).sqrt().sinh() / (-s).sqrt())
            } else {
                (1.0, 1.0)
            };
            vec![w, k * v[0], k * v[1], k * v[2]]
        }
        Space::Hyperbolic => {
            let (r, al) = (2.0 * (a + 1.0), 3.2 * b);
            vec![r.cosh(), r.sinh() * al.cos(), r.sinh() * al.sin()]
        }
        Space::Lorentzian => {
            let (x, al) = (1.5 * (a + d), 3.2 * b);
            let r = (1.0 + x * x).sqrt();
            vec![x, r * al.cos(), r * al.sin()]
        }
    }
}

fn spaces() -> impl Strategy<Value = Space> {
    prop_oneof![
        Just(Space::Quaternion),
        Just(Space::Sphere),
        Just(Space::Split),
        Just(Space::Hyperbolic),
        Just(Space::Lorentzian)
    ]
}

use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Any keys at any times: the spline (and timed squad) is sampled to valid points that
    /// pass through the keys, or refused with a named reason; never a panic or a bad point.
    #[test]
    fn timed_curves_are_right_or_refused(
        space in spaces(),
        raw in prop::collection::vec(prop::array::uniform4(-1.0f64..1.0), 3..7),
        gaps in prop::collection::vec(-8.0f64..8.0, 6),
        offset in -1e6f64..1e6,
    ) {
        let keys: Vec<Vec<f64>> = raw.iter().map(|r| far_point(space, r[0], r[1], r[2], r[3])).collect();
        let pts = match Point::parse_keys(space, &keys, true) {
            Ok(pts) => pts,
            Err(e) => {
                // keys the core refuses are refused as keys, naming the one at fault
                prop_assert!(matches!(e, Error::Key { .. }), "{space}: {e}");
                return Ok(());
            }
        };
        let mut t = vec![offset];
        for g in gaps.iter().take(pts.len() - 1) {
            let last = *t.last().unwrap();
            t.push(last + g.exp());
        }
        let times = KeyTimes::new(t.clone()).expect("increasing finite times");
        for m in [Method::Squad, Method::Spline] {
            let c = match build_curve_timed(m, &pts, Variant::default(), Some(&times)) {
                Ok(c) => c,
                Err(e) => {
                    prop_assert!(
                        matches!(e, Error::KeyPair { .. } | Error::InnerPoint { .. } | Error::InnerPair { .. } | Error::SplineRates { .. } | Error::SplineConditioning { .. }),
                        "{space} {m}: {e}"
                    );
                    continue;
                }
            };
            let plan = slerpscope_core::SamplePlan::uniform(pts.len() - 1, 8).unwrap();
            match slerpscope_core::sample(&c, &plan) {
                Ok((ts, ps)) => {
                    for (k, p) in ps.iter().enumerate() {
                        // README's bound: |Q(p) − κ| ≤ 1e-12·Σpᵢ²
                        let sum2: f64 = p.iter().map(|v| v * v).sum();
                        prop_assert!(
                            (space.form(p, p) - space.kappa()).abs() <= 1e-12 * sum2,
                            "{space} {m} t={}: {p:?}", ts[k]
                        );
                    }
                    for i in 0..pts.len() {
                        prop_assert_eq!(ts[8 * i], t[i]);
                        prop_assert_eq!(ps[8 * i], c.keys()[i]);
                    }
                }
                Err(e) => prop_assert!(matches!(e, Error::Sample { .. } | Error::SquadOuter { .. }), "{space} {m}: {e}"),
            }
        }
    }

    /// The spline does not depend on the unit of time: keys splined in one unit are splined
    /// in every other (2^k up to 2^±40, and 3), and give the same points within
    /// `(1e-10 + (e₁ + e₂)(1 + θ))·max(1, |p|)`: `eᵢ` the two splines' estimated relative
    /// errors of their rates (`rate_error`, at most 1e-9), θ the largest turn of a segment at
    /// its key rates (a rate error δω moves `r(s)` by up to about `δω·Δ` through the cubic's
    /// Hermite basis, and the point by as much times its size), 1e-10 the evaluation's own
    /// rounding at these sizes (observed up to 6e-12). Every quantity of the construction
    /// scales with the unit and the decision to refuse is taken on the unit-free estimate,
    /// so only rounding differs between units.
    #[test]
    fn the_spline_does_not_depend_on_the_unit_of_time(
        space in spaces(),
        raw in prop::collection::vec(prop::array::uniform4(-1.0f64..1.0), 3..6),
        gaps in prop::collection::vec(-2.0f64..2.0, 5),
        k in -40i32..40,
    ) {
        let keys: Vec<Vec<f64>> = raw.iter().map(|r| far_point(space, r[0], r[1], r[2], r[3])).collect();
        let pts = match Point::parse_keys(space, &keys, true) {
            Ok(pts) => pts,
            Err(e) => {
                // keys the core refuses are refused as keys, naming the one at fault
                prop_assert!(matches!(e, Error::Key { .. }), "{space}: {e}");
                return Ok(());
            }
        };
        let mut t = vec![0.0];
        for g in gaps.iter().take(pts.len() - 1) {
            let last = *t.last().unwrap();
            t.push(last + g.exp());
        }
        let base = KeySpline::new(&pts, Some(KeyTimes::new(t.clone()).unwrap()));
        let two = KeySpline::new(&pts, Some(KeyTimes::new(t.iter().map(|x| x * 2f64.powi(k)).collect()).unwrap()));
        let three = KeySpline::new(&pts, Some(KeyTimes::new(t.iter().map(|x| x * 3.0).collect()).unwrap()));
        // refused in one unit, refused in every unit (the decision is unit-free)
        let (base, two, three) = match (base, two, three) {
            (Ok(a), Ok(b), Ok(c)) => (a, b, c),
            (a, b, c) => {
                prop_assert!(a.is_err() && b.is_err() && c.is_err(), "{space}: splined in some units only: unit 1 {:?}, 2^{k} {:?}, 3 {:?}", a.err(), b.err(), c.err());
                return Ok(());
            }
        };
        // the largest turn of a segment at its key rates, unit-free
        let turn = (0..pts.len() - 1).map(|i| {
            let w = base.rates(i, 0.0)[0].iter().chain(&base.rates(i, 1.0)[0]).fold(0.0f64, |m, v| m.max(v.abs()));
            w * (t[i + 1] - t[i])
        }).fold(0.0f64, f64::max);
        let rel = (base.rate_error() + three.rate_error()) * (1.0 + turn);
        for i in 0..pts.len() - 1 {
            for j in 0..=10 {
                let h = j as f64 / 10.0;
                let (a, b, c) = (base.eval_segment(i, h), two.eval_segment(i, h), three.eval_segment(i, h));
                let (Ok(a), Ok(b), Ok(c)) = (a.clone(), b.clone(), c.clone()) else {
                    // a point one unit cannot evaluate, no unit can
                    prop_assert!(a.is_err() && b.is_err() && c.is_err(), "{space} h={h}: {a:?} {b:?} {c:?}");
                    continue;
                };
                let big = a.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                prop_assert!(sup([0, 1, 2, 3].map(|j| a[j] - b[j])) <= (1e-10 + rel) * big, "{space} 2^{k}: {a:?} {b:?}");
                prop_assert!(sup([0, 1, 2, 3].map(|j| a[j] - c[j])) <= (1e-10 + rel) * big, "{space} ×3: {a:?} {c:?}");
            }
        }
    }
}

#[test]
fn near_antipodal_neighbours_and_tiny_steps_are_splined() {
    // rotations by π − 1e-6 between neighbours, and by 1e-9
    for angle in [std::f64::consts::PI - 1e-6, 1e-9] {
        let (s, c) = (0.5 * angle).sin_cos();
        let q = [
            vec![1.0, 0.0, 0.0, 0.0],
            vec![c, s, 0.0, 0.0],
            vec![c * c, s * c, s * c, s * s],
            vec![
                c * c * c - s * s * s,
                s * c * c + s * s * c,
                s * c * c - s * s * c,
                s * s * c + s * c * c,
            ],
        ];
        let keys = points(Space::Quaternion, &q);
        let t = KeyTimes::new(vec![0.0, 0.7, 1.0, 2.5]).unwrap();
        let sp = KeySpline::new(&keys, Some(t)).unwrap();
        for i in 0..3 {
            for j in 0..=16 {
                let p = sp.eval_segment(i, j as f64 / 16.0).unwrap();
                Space::Quaternion.check_sample(&p).unwrap();
                assert!((Space::Quaternion.form(&p, &p) - 1.0).abs() < 1e-14);
            }
            let (jump, bound) = c2_jump(&sp, &[0.0, 0.7, 1.0, 2.5], i.max(1));
            assert!(jump <= bound, "{angle}: {jump:e} > {bound:e}");
        }
    }
}

/// Fast keys near the light cone on S₁² (a rotation vector of Euclidean size 130 whose
/// Lorentzian square is 9.2): the rates' system is so ill-conditioned there that f64
/// determines the inner rate only to ~1e-6 of itself, 2.4e-8 of the largest rate (the
/// estimate is a bound; two units of time were seen to differ by 2.5e-9 in that rate and
/// 1e-7 in the points), and the spline is refused with that estimate, in every unit of time,
/// rather than drawn.
#[test]
fn ill_conditioned_rates_are_refused_with_their_error() {
    let raw: [[f64; 2]; 3] = [
        [
            0.09975460267943267 + 0.9503694230513561,
            0.39654438161192473,
        ],
        [0.9695732384115449 + 0.1478684711023906, 0.05224360060365752],
        [-0.7739578556864138, -0.40646187110988535],
    ];
    let keys: Vec<Vec<f64>> = raw
        .iter()
        .map(|&[a, b]| {
            let (x, al) = (1.5 * a, 3.2 * b);
            let r = (1.0 + x * x).sqrt();
            vec![x, r * al.cos(), r * al.sin()]
        })
        .collect();
    let pts = Point::parse_keys(Space::Lorentzian, &keys, true).unwrap();
    let t0 = (-0.9415952065977082f64).exp();
    let t = [0.0, t0, t0 + (-0.016514347939210756f64).exp()];
    for unit in [1.0, 3.0, 1e-6] {
        let times = KeyTimes::new(t.iter().map(|x| x * unit).collect()).unwrap();
        match KeySpline::new(&pts, Some(times)) {
            Err(e @ Error::SplineConditioning { error, bound }) => {
                assert!(error > 1e-8 && error < 1e-6 && bound == 1e-9, "{e}");
                let text = e.to_string();
                assert!(
                    text.contains("ill-conditioned") && text.contains("at most 1e-9"),
                    "{text}"
                );
            }
            other => panic!("{unit}: {other:?}"),
        }
    }
}

/// Keys that go out and come back (q₀, q₁, q₀) have an inner rate of exactly 0 at even times
/// (the curve reversed in time is itself): splined, through the keys, in every space and at
/// uneven times too.
#[test]
fn out_and_back_keys_are_splined() {
    let cases: [(Space, Vec<f64>, Vec<f64>); 5] = [
        (
            Space::Quaternion,
            vec![1.0, 0.0, 0.0, 0.0],
            vec![0.8, 0.6, 0.0, 0.0],
        ),
        (Space::Sphere, vec![1.0, 0.0, 0.0], vec![0.0, 0.6, 0.8]),
        (
            Space::Split,
            vec![1.0, 0.0, 0.0, 0.0],
            vec![1.25, 0.0, 0.75, 0.0],
        ),
        (
            Space::Hyperbolic,
            vec![1.0, 0.0, 0.0],
            vec![1.25, 0.75, 0.0],
        ),
        (
            Space::Lorentzian,
            vec![0.0, 1.0, 0.0],
            vec![0.75, 1.25, 0.0],
        ),
    ];
    for (space, a, b) in cases {
        let keys = points(space, &[a.clone(), b.clone(), a.clone()]);
        for t in [None, Some(vec![0.0, 1.0, 2.0]), Some(vec![0.0, 0.3, 2.0])] {
            let sp = KeySpline::new(&keys, t.map(|t| KeyTimes::new(t).unwrap()))
                .unwrap_or_else(|e| panic!("{space}: {e}"));
            assert!(sp.rate_error() <= 1e-9, "{space}");
            let end = sp.eval_segment(1, 1.0).unwrap();
            let mid = sp.eval_segment(0, 1.0).unwrap();
            for (k, v) in end[4 - space.dim()..].iter().enumerate() {
                assert!((v - a[k]).abs() <= 1e-15, "{space}: {end:?}");
            }
            for (k, v) in mid[4 - space.dim()..].iter().enumerate() {
                assert!((v - b[k]).abs() <= 1e-15, "{space}: {mid:?}");
            }
            for j in 1..8 {
                space
                    .check_sample(&sp.eval_segment(0, j as f64 / 8.0).unwrap())
                    .unwrap();
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Key times over the whole range of f64 — units from subnormal (2⁻¹⁰⁷⁴) to 2¹⁰⁰⁰, offsets
    /// up to 2⁶³ units, where the steps vanish in the offset — for every method: each curve is built or
    /// refused with a named reason; sampled, its times are finite, strictly increasing and
    /// exactly the key times at the keys, where its points are the keys; or the sampling is
    /// refused because f64 cannot tell the samples' times apart. A spline splined at unit
    /// times is splined at every power-of-two unit (the unit no longer underflows).
    #[test]
    fn key_times_over_the_whole_f64_range_are_right_or_refused(
        space in spaces(),
        raw in prop::collection::vec(prop::array::uniform4(-1.0f64..1.0), 3..6),
        gaps in prop::collection::vec(-3.0f64..3.0, 5),
        k in -1074i32..1000,
        offset in prop_oneof![Just(0.0), -1.0f64..1.0],
        far in 0i32..64,
        n in 1usize..12,
    ) {
        let keys: Vec<Vec<f64>> = raw.iter().map(|r| far_point(space, r[0], r[1], r[2], r[3])).collect();
        let pts = match Point::parse_keys(space, &keys, true) {
            Ok(pts) => pts,
            Err(e) => {
                // keys the core refuses are refused as keys, naming the one at fault
                prop_assert!(matches!(e, Error::Key { .. }), "{space}: {e}");
                return Ok(());
            }
        };
        // 2^k exactly, also where 2^k is subnormal
        let unit = 2f64.powi(k / 2) * 2f64.powi(k - k / 2);
        prop_assert!(unit > 0.0 && unit.is_finite());
        let mut u = vec![0.0];
        for g in gaps.iter().take(pts.len() - 1) {
            let last = *u.last().unwrap();
            u.push(last + (g.exp() * 16.0).round().max(1.0));
        }
        // an offset of up to 2^63 units: the steps of a few units vanish in it from 2^53 on
        let start = offset * unit * 2f64.powi(far);
        let t: Vec<f64> = u.iter().map(|x| start + x * unit).collect();
        let times = match KeyTimes::new(t.clone()) {
            Ok(times) => times,
            Err(e) => {
                // an offset so large that the steps vanish in it, or times (or their
                // differences) beyond f64: what the generator made, refused by name
                prop_assert!(matches!(e, TimesError::NotIncreasing { .. } | TimesError::Overflow { .. } | TimesError::NotFinite { .. }), "{e}");
                return Ok(());
            }
        };
        for m in Method::ALL {
            let c = match build_curve_timed(m, &pts, Variant::default(), Some(&times)) {
                Ok(c) => c,
                Err(e) => {
                    prop_assert!(
                        matches!(e, Error::KeyPair { .. } | Error::InnerPoint { .. } | Error::InnerPair { .. } | Error::SplineRates { .. } | Error::SplineConditioning { .. } | Error::NotASurface { .. } | Error::Chart(_) | Error::LerpChord { .. }),
                        "{space} {m} times {t:?}: {e}"
                    );
                    if m == Method::Spline && offset == 0.0 {
                        // the same keys at the unit-1 times are refused too
                        let plain = KeyTimes::new(u.clone()).unwrap();
                        prop_assert!(
                            KeySpline::new(&pts, Some(plain)).is_err(),
                            "{space}: splined at unit 1, refused at unit 2^{k}: {e}"
                        );
                    }
                    continue;
                }
            };
            let plan = slerpscope_core::SamplePlan::uniform(pts.len() - 1, n).unwrap();
            match slerpscope_core::sample(&c, &plan) {
                Ok((ts, ps)) => {
                    prop_assert_eq!(ts.len(), n * (pts.len() - 1) + 1);
                    for w in ts.windows(2) {
                        prop_assert!(w[0].is_finite() && w[0] < w[1], "{space} {m}: times {w:?} of {t:?}");
                    }
                    for (p, tau) in ps.iter().zip(&ts) {
                        // README's bound: |Q(p) − κ| ≤ 1e-12·Σpᵢ²
                        let sum2: f64 = p.iter().map(|v| v * v).sum();
                        prop_assert!(
                            (space.form(p, p) - space.kappa()).abs() <= 1e-12 * sum2,
                            "{space} {m} t={tau}: {p:?}"
                        );
                    }
                    for i in 0..pts.len() {
                        prop_assert_eq!(ts[n * i], t[i]);
                        // the chapter-4 curve approximates its inner keys
                        if m != Method::Bezier || i == 0 || i + 1 == pts.len() {
                            prop_assert_eq!(ps[n * i], c.keys()[i], "{} {}: key {}", space, m, i);
                        }
                    }
                }
                Err(e) => prop_assert!(
                    matches!(e, Error::Times(TimesError::Indistinct { .. }) | Error::Sample { .. } | Error::SquadOuter { .. } | Error::Chart(_)),
                    "{space} {m} times {t:?}: {e}"
                ),
            }
        }
    }
}

/// The examples: times whose samples f64 cannot tell apart are refused, naming them;
/// a subnormal unit and a span of nearly 2·f64::MAX are splined like any other.
#[test]
fn indistinct_sample_times_are_refused_and_extreme_units_are_splined() {
    let pts = Point::parse_keys(
        Space::Sphere,
        &[
            vec![1.0, 0.0, 0.0],
            vec![0.0, 1.0, 0.0],
            vec![0.0, 0.0, 1.0],
        ],
        false,
    )
    .unwrap();
    let t = KeyTimes::new(vec![1e16, 10000000000000002.0, 10000000000000004.0]).unwrap();
    for m in Method::ALL.into_iter().filter(|&m| m != Method::Bezier) {
        let c = build_curve_timed(m, &pts, Variant::default(), Some(&t)).unwrap();
        let plan = slerpscope_core::SamplePlan::uniform(2, 4).unwrap();
        let e = slerpscope_core::sample(&c, &plan).unwrap_err();
        assert!(
            matches!(
                e,
                Error::Times(TimesError::Indistinct {
                    segment: 0,
                    samples: 4,
                    ..
                })
            ),
            "{m}: {e}"
        );
        assert!(
            e.to_string().contains("key time 0 = 1e16 and key time 1 ="),
            "{e}"
        );
        // two samples per segment are distinct: 1e16, 1e16 + 1 (rounded to even: 1e16)…
        let plan = slerpscope_core::SamplePlan::uniform(2, 1).unwrap();
        assert!(slerpscope_core::sample(&c, &plan).is_ok(), "{m}");
    }
    for times in [
        vec![0.0, 1e-308, 2e-308],
        vec![0.0, 5e-324, 1e-323],
        vec![-f64::MAX, 0.0, f64::MAX],
    ] {
        let t = KeyTimes::new(times.clone()).unwrap();
        let s = KeySpline::new(&pts, Some(t)).unwrap_or_else(|e| panic!("{times:?}: {e}"));
        let plain =
            KeySpline::new(&pts, Some(KeyTimes::new(vec![0.0, 1.0, 2.0]).unwrap())).unwrap();
        for j in 0..=8 {
            let h = j as f64 / 8.0;
            let (a, b) = (
                s.eval_segment(0, h).unwrap(),
                plain.eval_segment(0, h).unwrap(),
            );
            assert!(
                sup([0, 1, 2, 3].map(|i| a[i] - b[i])) < 1e-12,
                "{times:?} h={h}: {a:?} {b:?}"
            );
        }
    }
}

/// The share of timed curves (squad and the spline) that are built and sampled, per space,
/// over inputs drawn as `timed_curves_are_right_or_refused` draws them: a property that
/// refused nearly everything would check nothing.
#[test]
fn timed_curves_are_mostly_accepted_on_every_space() {
    let mut seed = 0x2013_u64;
    let mut uni = |a: f64, b: f64| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        a + (b - a) * (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for gap in GAPS {
        for space in Space::ALL {
            for m in [Method::Squad, Method::Spline] {
                let (mut built, mut sampled, mut tried) = (0, 0, 0);
                for _ in 0..300 {
                    let k = 3 + (uni(0.0, 4.0) as usize);
                    let keys: Vec<Vec<f64>> = (0..k)
                        .map(|_| {
                            far_point(
                                space,
                                uni(-1.0, 1.0),
                                uni(-1.0, 1.0),
                                uni(-1.0, 1.0),
                                uni(-1.0, 1.0),
                            )
                        })
                        .collect();
                    let Ok(pts) = Point::parse_keys(space, &keys, true) else {
                        continue;
                    };
                    tried += 1;
                    let mut t = vec![uni(-1e6, 1e6)];
                    for _ in 1..pts.len() {
                        let last = *t.last().unwrap();
                        t.push(last + uni(gap.0, gap.1).exp());
                    }
                    let times = KeyTimes::new(t).unwrap();
                    let Ok(c) = build_curve_timed(m, &pts, Variant::default(), Some(&times)) else {
                        continue;
                    };
                    built += 1;
                    let plan = slerpscope_core::SamplePlan::uniform(pts.len() - 1, 8).unwrap();
                    if slerpscope_core::sample(&c, &plan).is_ok() {
                        sampled += 1;
                    }
                }
                eprintln!(
                    "ln Δ in {gap:?}: {space} {m}: {sampled} of {tried} sampled ({built} built)"
                );
                assert!(
                sampled * 100 >= tried * MIN_ACCEPTED_PERCENT,
                "ln Δ in {gap:?}: {space} {m}: only {sampled} of {tried} timed curves sampled (at least {MIN_ACCEPTED_PERCENT}%)"
            );
            }
        }
    }
}

/// The ranges of `ln Δ` drawn: the property's own (intervals up to e¹⁶ apart, where the
/// spline's overshoot leaves the supported range often) and even ones.
const GAPS: [(f64, f64); 2] = [(-8.0, 8.0), (-2.0, 2.0)];
/// The least share of timed curves accepted per space, method and range (measured: 16% for
/// the H₀² spline at uneven intervals and 18% for de Sitter squad, whose keys are often
/// joined by no geodesic; 77–100% elsewhere).
const MIN_ACCEPTED_PERCENT: usize = 12;
