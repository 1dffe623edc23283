//! The compute shader against the CPU: every space, method and regime, degenerate keys,
//! N up to 10⁶, many curves in one dispatch; the measured error stays inside the bound that
//! src/render/eval.rs states (2e-6 relative to the f64 result), and the CPU mirror of the
//! shader agrees with it. And a GPU-drawn curve looks like the CPU-drawn one.

use crate::common;

use slerpscope::render::eval::{EvalCurve, Tables};
use slerpscope::{build_curve, sample, Method, Point, SamplePlan, Space, Variant};

const BOUND: f64 = 2e-6;

fn lonlat(lon: f64, lat: f64) -> Vec<f64> {
    let (a, b) = (lon.to_radians(), lat.to_radians());
    vec![b.cos() * a.cos(), b.cos() * a.sin(), b.sin()]
}

fn hyp(r: f64, a: f64) -> Vec<f64> {
    vec![r.cosh(), r.sinh() * a.cos(), r.sinh() * a.sin()]
}

fn ds(x: f64, b: f64) -> Vec<f64> {
    let r = (1.0 + x * x).sqrt();
    vec![x, r * b.cos(), r * b.sin()]
}

/// (name, space, method, keys, samples per segment)
type Case = (&'static str, Space, Method, Vec<Vec<f64>>, usize);

fn cases() -> Vec<Case> {
    let q = |w: f64, x: f64, y: f64, z: f64| vec![w, x, y, z];
    let (r, a) = (0.8f64, 1.1f64);
    vec![
        (
            "quaternion slerp",
            Space::Quaternion,
            Method::Slerp,
            vec![
                q(1.0, 0.0, 0.0, 0.0),
                q(0.3, 0.5, -0.6, 0.55),
                q(-0.2, 0.1, 0.9, 0.3),
            ],
            100,
        ),
        (
            "quaternion squad",
            Space::Quaternion,
            Method::Squad,
            vec![
                q(1.0, 0.0, 0.0, 0.0),
                q(0.7, 0.7, 0.1, 0.0),
                q(0.5, 0.5, 0.5, 0.5),
                q(0.2, 0.1, 0.3, 0.9),
            ],
            100,
        ),
        (
            "quaternion equal keys",
            Space::Quaternion,
            Method::Slerp,
            vec![q(0.5, 0.5, 0.5, 0.5), q(0.5, 0.5, 0.5, 0.5)],
            16,
        ),
        (
            "quaternion 1e-12 apart",
            Space::Quaternion,
            Method::Slerp,
            vec![q(0.5, 0.5, 0.5, 0.5), q(0.5, 0.5 + 1e-12, 0.5, 0.5)],
            16,
        ),
        (
            "sphere slerp N=10⁶",
            Space::Sphere,
            Method::Slerp,
            vec![lonlat(0.0, 0.0), lonlat(120.0, 30.0)],
            1_000_000,
        ),
        (
            "sphere slerp few samples",
            Space::Sphere,
            Method::Slerp,
            vec![lonlat(0.0, 0.0), lonlat(170.0, 5.0)],
            3,
        ),
        (
            "sphere near-antipodal",
            Space::Sphere,
            Method::Slerp,
            vec![lonlat(0.0, 0.0), lonlat(179.9, 0.05)],
            64,
        ),
        (
            "sphere squad",
            Space::Sphere,
            Method::Squad,
            vec![
                lonlat(-50.0, -5.0),
                lonlat(-25.0, 30.0),
                lonlat(55.0, 35.0),
                lonlat(45.0, -20.0),
            ],
            200,
        ),
        (
            "sphere bezier",
            Space::Sphere,
            Method::Bezier,
            vec![
                lonlat(-50.0, -5.0),
                lonlat(-25.0, 30.0),
                lonlat(55.0, 35.0),
                lonlat(45.0, -20.0),
                lonlat(60.0, -40.0),
            ],
            100,
        ),
        (
            "split elliptic",
            Space::Split,
            Method::Slerp,
            vec![
                q(1.0, 0.0, 0.0, 0.0),
                q(0.6f64.cos(), 0.6f64.sin(), 0.0, 0.0),
            ],
            100,
        ),
        (
            "split hyperbolic",
            Space::Split,
            Method::Slerp,
            vec![
                q(1.0, 0.0, 0.0, 0.0),
                q(1.5f64.cosh(), 0.0, 1.5f64.sinh() * 0.6, 1.5f64.sinh() * 0.8),
            ],
            100,
        ),
        (
            "split parabolic",
            Space::Split,
            Method::Slerp,
            vec![q(1.0, 0.0, 0.0, 0.0), q(1.0, 0.7, 0.7, 0.0)],
            100,
        ),
        (
            "split squad",
            Space::Split,
            Method::Squad,
            vec![
                q(1.0, 0.0, 0.0, 0.0),
                q(1.2, 0.3, 0.6, 0.2),
                q(0.9, -0.4, 0.2, 0.1),
                q(1.1, 0.2, -0.3, 0.4),
            ],
            100,
        ),
        (
            "hyperbolic slerp",
            Space::Hyperbolic,
            Method::Slerp,
            vec![hyp(0.3, 0.0), hyp(3.0, 2.0)],
            500,
        ),
        (
            "hyperbolic 1e-12 apart",
            Space::Hyperbolic,
            Method::Slerp,
            vec![hyp(r, a), hyp(r + 1e-12, a)],
            16,
        ),
        (
            "hyperbolic squad",
            Space::Hyperbolic,
            Method::Squad,
            vec![
                hyp(1.0, -0.75),
                hyp(0.55, 0.2),
                hyp(1.1, 0.95),
                hyp(0.85, 1.9),
            ],
            200,
        ),
        (
            "hyperbolic bezier",
            Space::Hyperbolic,
            Method::Bezier,
            vec![
                hyp(1.0, -0.75),
                hyp(0.55, 0.2),
                hyp(1.1, 0.95),
                hyp(0.85, 1.9),
            ],
            100,
        ),
        (
            "de Sitter spacelike",
            Space::Lorentzian,
            Method::Slerp,
            vec![ds(0.0, 0.0), ds(0.0, 2.5)],
            100,
        ),
        (
            "de Sitter timelike",
            Space::Lorentzian,
            Method::Slerp,
            vec![ds(0.0, 0.0), vec![1.2f64.sinh(), 1.2f64.cosh(), 0.0]],
            100,
        ),
        (
            "de Sitter null",
            Space::Lorentzian,
            Method::Slerp,
            vec![vec![0.0, 1.0, 0.0], vec![2.0, 1.0, 2.0]],
            100,
        ),
        (
            "de Sitter squad",
            Space::Lorentzian,
            Method::Squad,
            vec![ds(-0.2, 0.0), ds(0.1, 0.3), ds(0.3, 0.5), ds(0.1, 0.8)],
            100,
        ),
        (
            "de Sitter bezier",
            Space::Lorentzian,
            Method::Bezier,
            vec![
                ds(-0.7, -0.35),
                ds(0.35, 0.35),
                ds(1.0, 0.95),
                ds(0.15, 1.75),
            ],
            100,
        ),
    ]
}

fn rel_err(a: &[f32; 4], b: &[f64; 4]) -> f64 {
    let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (*x as f64 - y).abs())
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn gpu_agrees_with_the_cpu_in_every_space_method_and_regime() {
    let p = common::default_painter().lock().unwrap();
    let ev = p.evaluator();
    let mut report = Vec::new();
    for (name, space, method, keys, n) in cases() {
        let pts = Point::parse_keys(space, &keys, true).unwrap();
        let curve = build_curve(method, &pts, Variant::Sine).unwrap();
        let plan = SamplePlan::uniform(pts.len() - 1, n).unwrap();
        let (_, cpu) = sample(&curve, &plan).unwrap();
        let ec = EvalCurve {
            curve: &curve,
            plan: &plan,
            reference: glam::DVec3::Z,
            stereographic: false,
            color: [1.0; 4],
        };
        let gpu = ev.coords(&p.gpu, std::slice::from_ref(&ec)).unwrap();
        assert_eq!(gpu.len(), cpu.len(), "{name}");
        let worst = gpu
            .iter()
            .zip(&cpu)
            .map(|(g, c)| rel_err(g, c))
            .fold(0.0, f64::max);
        report.push(format!("{name}: {worst:.2e}"));
        assert!(worst <= BOUND, "{name}: GPU error {worst:e} > {BOUND:e}");
        // the CPU mirror of the shader computes the same thing
        if n <= 1000 {
            let t = Tables::new(std::slice::from_ref(&ec)).unwrap();
            let mirror = t.mirror(0, t.total);
            let m = mirror
                .iter()
                .zip(&gpu)
                .map(|(a, b)| rel_err(b, &a.map(f64::from)))
                .fold(0.0, f64::max);
            assert!(m <= 1e-6, "{name}: GPU vs its CPU mirror {m:e}");
        }
    }
    eprintln!("max relative error per case:\n  {}", report.join("\n  "));
}

#[test]
fn many_curves_in_one_dispatch() {
    let p = common::default_painter().lock().unwrap();
    let ev = p.evaluator();
    let all = cases();
    let mut built = Vec::new();
    for i in 0..60 {
        let (_, space, method, keys, _) = &all[i % all.len()];
        let pts = Point::parse_keys(*space, keys, true).unwrap();
        let curve = build_curve(*method, &pts, Variant::DeMoivre).unwrap();
        let plan = SamplePlan::uniform(pts.len() - 1, 17 + i).unwrap();
        built.push((curve, plan));
    }
    let ecs: Vec<EvalCurve> = built
        .iter()
        .map(|(c, p)| EvalCurve {
            curve: c,
            plan: p,
            reference: glam::DVec3::Z,
            stereographic: false,
            color: [1.0; 4],
        })
        .collect();
    let gpu = ev.coords(&p.gpu, &ecs).unwrap();
    let mut off = 0;
    for (c, plan) in &built {
        let (_, cpu) = sample(c, plan).unwrap();
        for (i, q) in cpu.iter().enumerate() {
            let e = rel_err(&gpu[off + i], q);
            assert!(e <= BOUND, "curve at {off}, sample {i}: {e:e}");
        }
        off += cpu.len();
    }
    assert_eq!(off, gpu.len());
}

#[test]
fn a_gpu_drawn_curve_looks_like_the_cpu_drawn_one() {
    for (space, method, surf, keys) in [
        ("sphere", "squad", "sphere", "[[0.6403,-0.7631,-0.0872],[0.7849,-0.366,0.5],[0.4698,0.671,0.5736],[0.6645,0.6645,-0.342]]"),
        ("hyperbolic", "slerp", "hyperbolic", "[[1,0,0],[1.5430806348152437,1.1752011936438014,0]]"),
        ("quaternion", "squad", "sphere", "[[1,0,0,0],[0.7071,0.7071,0,0],[0.5,0.5,0.5,0.5]]"),
        ("lorentzian", "bezier", "lorentzian", "[[-0.7, 1.1469, -0.4180], [0.35, 1.0, 0.3620], [1.0, 0.8216, 1.1534], [0.15, -0.1801, 1.0003]]"),
    ] {
        let toml = |backend: &str| format!("backend = \"{backend}\"\n[[surface]]\nkind = \"{surf}\"\nheight = 2.0\n[[curve]]\nspace = \"{space}\"\nmethod = \"{method}\"\nkeys = {keys}\nnormalize = true\nkey_labels = false\nsamples = 200\nradius = 0.03\n");
        let (a, _) = common::render(&toml("cpu"), 256);
        let (b, _) = common::render(&toml("gpu"), 256);
        let m = common::flip_mean(&a, &b, 256, 256);
        eprintln!("{space} {method}: GPU-drawn vs CPU-drawn mean FLIP {m}");
        assert!(m < common::FLIP_THRESHOLD, "{space} {method}: GPU-drawn vs CPU-drawn mean FLIP {m}");
    }
}
