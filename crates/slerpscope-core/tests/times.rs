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
