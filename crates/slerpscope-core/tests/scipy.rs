//! The spline and slerp with key times against scipy's `RotationSpline(times, rotations)` and
//! `Slerp(times, rotations)`: values generated once by `tests/data/scipy_reference.py` (which
//! says how) and committed in `tests/data/scipy_reference.txt`. Quaternions there are scalar
//! first, like ours; `q` and `−q` are one rotation, so each point is compared with both signs.

use slerpscope_core::{
    build_curve_timed, Curve, KeySpline, KeyTimes, Method, Point, Space, Variant,
};

struct Case {
    name: String,
    times: Vec<f64>,
    keys: Vec<Vec<f64>>,
    iterations: usize,
    /// (kind, tau, values)
    values: Vec<(String, f64, Vec<f64>)>,
}

fn cases() -> Vec<Case> {
    let text = include_str!("data/scipy_reference.txt");
    let mut out: Vec<Case> = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let mut w = line.split_whitespace();
        let kind = w.next().unwrap();
        let nums = || -> Vec<f64> {
            line.split_whitespace()
                .skip(1)
                .map(|x| x.parse().unwrap())
                .collect()
        };
        match kind {
            "case" => out.push(Case {
                name: w.next().unwrap().into(),
                times: vec![],
                keys: vec![],
                iterations: 0,
                values: vec![],
            }),
            "times" => out.last_mut().unwrap().times = nums(),
            "key" => out.last_mut().unwrap().keys.push(nums()),
            "iterations" => out.last_mut().unwrap().iterations = nums()[0] as usize,
            _ => {
                let n = nums();
                out.last_mut()
                    .unwrap()
                    .values
                    .push((kind.into(), n[0], n[1..].to_vec()));
            }
        }
    }
    assert_eq!(out.len(), 6);
    out
}

fn up_to_sign(a: &[f64; 4], b: &[f64]) -> f64 {
    let d = |s: f64| (0..4).map(|j| (a[j] - s * b[j]).abs()).fold(0.0, f64::max);
    d(1.0).min(d(-1.0))
}

#[test]
fn spline_and_slerp_agree_with_scipy_to_1e_9() {
    for c in cases() {
        let keys = Point::parse_keys(Space::Quaternion, &c.keys, true).unwrap();
        let times = KeyTimes::new(c.times.clone()).unwrap();
        let spline = KeySpline::new(&keys, Some(times.clone())).unwrap();
        let slerp =
            build_curve_timed(Method::Slerp, &keys, Variant::default(), Some(&times)).unwrap();
        let any =
            build_curve_timed(Method::Spline, &keys, Variant::default(), Some(&times)).unwrap();
        // The same iteration as scipy's, with a unit-free stopping test and run on to the
        // fixed point: the step counts differ, so only the values are compared (scipy's count
        // is kept in the reference file).
        let _ = c.iterations;
        let mut worst = [0.0f64; 4];
        for (kind, tau, want) in &c.values {
            let err = match kind.as_str() {
                "slerp" => up_to_sign(&slerp.eval_time(*tau).unwrap(), want),
                "spline" => {
                    let p = spline.eval_time(*tau).unwrap();
                    assert_eq!(p, any.eval_time(*tau).unwrap());
                    up_to_sign(&p, want)
                }
                "rate" | "acc" => {
                    let (i, h) = spline.locate(*tau).unwrap();
                    let r = spline.rates(i, h)[usize::from(kind == "acc")];
                    let scale = want.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                    (0..3).map(|j| (r[j] - want[j]).abs()).fold(0.0, f64::max) / scale
                }
                k => panic!("unknown record {k}"),
            };
            let slot = ["slerp", "spline", "rate", "acc"]
                .iter()
                .position(|k| k == kind)
                .unwrap();
            worst[slot] = worst[slot].max(err);
        }
        eprintln!("{}: worst slerp/spline/rate/acc {worst:?}", c.name);
        assert!(worst[0] <= 1e-12, "{}: slerp {worst:?}", c.name);
        // scipy stops once the rates change by less than 1e-9·(1 + |ω|); this spline goes on
        // to the fixed point (until the rates have settled three orders beyond), so the two
        // agree to scipy's own convergence error: 1e-9 (measured: at most 4.3e-10).
        let bound = 1e-9;
        assert!(worst[1] <= bound, "{}: spline {worst:?}", c.name);
        // the rates and accelerations carry scipy's convergence error less damped than the
        // positions (measured: at most 1.4e-9 in the acceleration, "offset")
        assert!(
            worst[2] <= 10.0 * bound && worst[3] <= 10.0 * bound,
            "{}: rates {worst:?}",
            c.name
        );
    }
}
