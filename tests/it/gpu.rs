//! The compute shader against the CPU: every space, method and regime, degenerate keys,
//! N up to 10⁶, many curves in one dispatch; the measured error stays inside the bound that
//! crates/slerpscope-render/src/eval.rs states (2e-6 relative to the f64 result), and the CPU mirror of the
//! shader agrees with it. And a GPU-drawn curve looks like the CPU-drawn one.

use crate::common;

use slerpscope::render::eval::{gpu_estimate, EvalCurve, Tables, GPU_BOUND};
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

/// `curve` by `plan` for the evaluator, traced from (0, 0, 1) in white.
fn eval_curve<'a>(curve: &'a slerpscope::AnyCurve, plan: &'a SamplePlan) -> EvalCurve<'a> {
    EvalCurve {
        curve,
        plan,
        reference: glam::DVec3::Z,
        stereographic: false,
        color: [1.0; 4],
    }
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
    let p = common::lock(common::default_painter());
    let ev = p.evaluator();
    let mut report = Vec::new();
    for (name, space, method, keys, n) in cases() {
        let pts = Point::parse_keys(space, &keys, true).unwrap();
        let curve = build_curve(method, &pts, Variant::Sine).unwrap();
        let plan = SamplePlan::uniform(pts.len() - 1, n).unwrap();
        let (_, cpu) = sample(&curve, &plan).unwrap();
        let ec = eval_curve(&curve, &plan);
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
    let p = common::lock(common::default_painter());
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
        ("split", "squad", "hyperbolic", "[[1,0,0,0],[1.2,0,0.66,0],[1.5,0.3,0.9,0.6]]"),
        ("hyperbolic", "bezier", "hyperbolic", "[[1,0,0],[1.5430806348152437,1.1752011936438014,0],[1.5,0.2,1.1],[2,1.5,0.7]]"),
    ] {
        let toml = |backend: &str| format!("backend = \"{backend}\"\n[[surface]]\nkind = \"{surf}\"\nheight = 2.0\n[[curve]]\nspace = \"{space}\"\nmethod = \"{method}\"\nkeys = {keys}\nnormalize = true\nkey_labels = false\nsamples = 200\nradius = 0.03\n");
        let (a, built_cpu) = common::render(&toml("cpu"), 256);
        let (b, built_gpu) = common::render(&toml("gpu"), 256);
        // the route: a scene falls back to the CPU silently where the GPU refuses, so the
        // comparison means something only where the curve really went to the compute shader
        let route = |b: &slerpscope::render::scene::Built| match &b.list.tubes[..] {
            [(slerpscope::render::draw::CurveSource::Job(_), ..)] => "gpu",
            [(slerpscope::render::draw::CurveSource::Cpu(_), ..)] => "cpu",
            _ => "other",
        };
        assert_eq!(route(&built_cpu), "cpu", "{space} {method}: the CPU scene's route");
        assert_eq!(route(&built_gpu), "gpu", "{space} {method}: the GPU scene's route");
        let m = common::flip_mean(&a, &b, 256, 256);
        eprintln!("{space} {method}: GPU-drawn vs CPU-drawn mean FLIP {m}");
        assert!(m < common::FLIP_THRESHOLD, "{space} {method}: GPU-drawn vs CPU-drawn mean FLIP {m}");
    }
}

// ---------------------------------------------------------------------------------------
// Far from the origin: the bound on a grid of distances × N × space × method

/// Four keys of `space` at up to distance `d` from the origin (H₀²: from (1,0,0); S₁²:
/// timelike distance from the waist; split: rapidity; S³ and S²: the rotation angle, which
/// wraps). `lorentzian-space` is four keys at distance `d` joined by spacelike arcs.
fn far_keys(space: &str, d: f64) -> Vec<Vec<f64>> {
    let s = [0.55f64, 1.0, 0.85, 1.0];
    let a = [-0.75f64, 0.2, 0.95, 1.9];
    let b = [0.0f64, 0.3, 0.5, 0.8];
    (0..4)
        .map(|i| {
            let r = d * s[i];
            match space {
                "quaternion" => {
                    let (ax, w) = (lonlat(a[i].to_degrees(), b[i].to_degrees()), 0.5 * r);
                    vec![w.cos(), w.sin() * ax[0], w.sin() * ax[1], w.sin() * ax[2]]
                }
                "sphere" => lonlat((r * 40.0) + a[i] * 10.0, b[i] * 30.0),
                "split" => vec![
                    r.cosh() * b[i].cos(),
                    r.cosh() * b[i].sin(),
                    r.sinh() * a[i].cos(),
                    r.sinh() * a[i].sin(),
                ],
                "hyperbolic" => hyp(r, a[i]),
                // timelike distance r from the waist, angles close enough (∝ e^{−d}) that
                // every pair is joined by a geodesic
                "lorentzian" => {
                    let bb = i as f64 * 0.5 * (-d).exp();
                    vec![r.sinh(), r.cosh() * bb.cos(), r.cosh() * bb.sin()]
                }
                "lorentzian-space" => {
                    let bb = i as f64 * 0.6 / d.cosh();
                    vec![d.sinh(), d.cosh() * bb.cos(), d.cosh() * bb.sin()]
                }
                _ => unreachable!(),
            }
        })
        .collect()
}

const FAR_SPACES: [(&str, Space); 6] = [
    ("quaternion", Space::Quaternion),
    ("sphere", Space::Sphere),
    ("split", Space::Split),
    ("hyperbolic", Space::Hyperbolic),
    ("lorentzian", Space::Lorentzian),
    ("lorentzian-space", Space::Lorentzian),
];

/// What the GPU did with a curve: its worst error against the CPU, or why it did not answer
/// (the refusal's message), with the a-priori estimate of its error.
enum Far {
    Err(f64, f64),
    Refused(String, f64),
    NoCurve,
}

/// The GPU against the CPU on the far keys of `space` at distance `d`, `n` samples per
/// segment.
fn far_case(
    ev: &slerpscope::render::eval::Evaluator,
    gpu: &slerpscope::render::Gpu,
    (name, space): (&str, Space),
    method: Method,
    d: f64,
    n: usize,
) -> Far {
    // the grid's keys are all within the core's range
    let pts = Point::parse_keys(space, &far_keys(name, d), true).unwrap();
    let Ok(curve) = build_curve(method, &pts, Variant::Sine) else {
        // the only curve the grid has no keys for: the chapter-4 method on the groups
        assert!(
            method == Method::Bezier && space.is_group(),
            "{name} {method:?} d={d}: no curve"
        );
        return Far::NoCurve;
    };
    let plan = SamplePlan::uniform(pts.len() - 1, n).unwrap();
    let ec = eval_curve(&curve, &plan);
    let cpu = match sample(&curve, &plan) {
        Ok((_, cpu)) => cpu,
        Err(e) => {
            // what the CPU refuses the GPU refuses
            let gpu = ev.coords(gpu, std::slice::from_ref(&ec));
            assert!(
                gpu.is_err(),
                "{name} {method:?} d={d} n={n}: the CPU refuses ({e}), the GPU answers"
            );
            return Far::Refused(
                gpu.err().map_or_else(String::new, |e| e.to_string()),
                gpu_estimate(&curve).error,
            );
        }
    };
    let estimate = gpu_estimate(&curve).error;
    match ev.coords(gpu, std::slice::from_ref(&ec)) {
        Ok(g) => Far::Err(
            g.iter()
                .zip(&cpu)
                .map(|(g, c)| rel_err(g, c))
                .fold(0.0, f64::max),
            estimate,
        ),
        Err(e) => Far::Refused(e.to_string(), estimate),
    }
}

const FAR_D: [f64; 8] = [0.1, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0];
const FAR_N: [usize; 6] = [3, 33, 333, 3_333, 33_333, 333_333];

/// The measurement table of the README's "Supported ranges and accuracy": every space and
/// method, distances 0.1 … 8, N = 10 … 10⁶ (samples per segment × 3 + 1), the worst error over
/// N. `cargo test --release --test it gpu::far_table -- --ignored --nocapture`
#[test]
#[ignore = "a measurement (about a minute): prints the table"]
fn far_table() {
    let p = common::lock(common::default_painter());
    let ev = p.evaluator();
    println!(
        "| space | method | {} |",
        FAR_D.map(|d| format!("d={d}")).join(" | ")
    );
    for sp in FAR_SPACES {
        // lerp and the spline have no GPU kernel (refused by their method)
        for method in Method::ALL
            .into_iter()
            .filter(|&m| !matches!(m, Method::Spline | Method::Lerp))
        {
            let mut row = Vec::new();
            for d in FAR_D {
                let mut worst: Option<f64> = None;
                let mut cell = String::new();
                for n in FAR_N {
                    match far_case(ev, &p.gpu, sp, method, d, n) {
                        Far::Err(e, _) => worst = Some(worst.map_or(e, |w| w.max(e))),
                        Far::Refused(..) => cell = "refused".into(),
                        Far::NoCurve => cell = "–".into(),
                    }
                }
                row.push(worst.map_or(cell, |w| format!("{w:.1e}")));
            }
            println!("| {} | {method:?} | {} |", sp.0, row.join(" | "));
        }
    }
}

/// The bound wherever the GPU answers, on the grid of distances 0.1 … 8 × every space and
/// method × N = 10 … 10⁶ (large N sparsely), and refusal exactly where the a-priori estimate
/// exceeds the bound — never for keys up to distance 4 (2 for the chapter-4 Bézier curve); the estimate is never below the
/// measured error.
#[test]
fn far_from_the_origin_the_gpu_keeps_its_bound_or_refuses() {
    assert_eq!(GPU_BOUND, BOUND);
    let p = common::lock(common::default_painter());
    let ev = p.evaluator();
    let (mut answered, mut refused) = (0, 0);
    for sp in FAR_SPACES {
        // lerp and the spline have no GPU kernel (refused by their method)
        for method in Method::ALL
            .into_iter()
            .filter(|&m| !matches!(m, Method::Spline | Method::Lerp))
        {
            for d in FAR_D {
                let ns: &[usize] = match d {
                    4.0 => &FAR_N,
                    2.0 | 6.0 => &FAR_N[..5],
                    _ => &FAR_N[..4],
                };
                for &n in ns {
                    let at = format!("{} {method:?} d={d} n={n}", sp.0);
                    match far_case(ev, &p.gpu, sp, method, d, n) {
                        Far::Err(e, est) => {
                            answered += 1;
                            assert!(e <= BOUND, "{at}: GPU error {e:e} > {BOUND:e}");
                            assert!(e <= est, "{at}: GPU error {e:e} above its estimate {est:e}");
                            assert!(est <= GPU_BOUND, "{at}: answered with estimate {est:e}");
                        }
                        Far::Refused(why, est) => {
                            refused += 1;
                            // the chapter-4 Bézier curve sums large plane coordinates
                            // in f32 and lifts them by a square root: its estimate
                            // allows less (README: from distance 3 on H₀²)
                            let near = if method == Method::Bezier { 2.0 } else { 4.0 };
                            assert!(d > near, "{at}: refused within distance {near}: {why}");
                            assert!(
                                est > GPU_BOUND,
                                "{at}: refused with estimate {est:e}: {why}"
                            );
                            assert!(why.contains("evaluate it on the CPU"), "{at}: {why}");
                        }
                        Far::NoCurve => {}
                    }
                }
            }
        }
    }
    eprintln!("{answered} answered, {refused} refused");
    assert!(
        answered > 300 && refused > 0,
        "{answered} answered, {refused} refused"
    );
}

/// The refusals name what is too far or too close to antipodal, with the numbers.
#[test]
fn the_refusals_say_why() {
    let p = common::lock(common::default_painter());
    let ev = p.evaluator();
    let far =
        |name: &str, space, method, d| match far_case(ev, &p.gpu, (name, space), method, d, 33) {
            Far::Refused(why, _) => why,
            Far::Err(e, est) => {
                panic!("{name} {method:?} d={d}: answered, error {e:e}, estimate {est:e}")
            }
            Far::NoCurve => panic!("{name} {method:?} d={d}: no curve"),
        };
    // spacelike arcs at distance 14 on S₁²: the f64 set-ups differ by ε₆₄·K² ≈ 7e-5
    let why = far("lorentzian-space", Space::Lorentzian, Method::Slerp, 14.0);
    assert!(
        why.contains("key 0 has a coordinate of 601302.1 (distance 14 from the origin)")
            && why.contains("the limit is"),
        "{why}"
    );
    // squad's inner quadrangle points lie farther out than its keys
    // (where its outer slerp also cancels, that is the larger term and is named instead)
    let why = far("hyperbolic", Space::Hyperbolic, Method::Squad, 8.0);
    assert!(
        why.contains("the inner quadrangle point s_") || why.contains("its sums cancel: points"),
        "{why}"
    );
    // an outer slerp next to antipodal ends on S²
    let why = far("sphere", Space::Sphere, Method::Squad, 8.0);
    assert!(
        why.contains("outer slerp of squad between keys 0 and 1 comes within"),
        "{why}"
    );
}

/// The spline has no GPU kernel: the tables refuse it with its reason, and a GPU scene draws
/// it from the CPU — the same picture as the CPU backend. Timed squad goes to the GPU as any
/// squad (its inner points carry the times) and agrees with the CPU.
#[test]
fn spline_is_refused_by_the_gpu_and_drawn_from_the_cpu() {
    let p = common::lock(common::default_painter());
    let ev = p.evaluator();
    let keys = [
        vec![1.0, 0.0, 0.0],
        vec![0.0, 1.0, 0.0],
        vec![0.0, 0.6, 0.8],
    ];
    let pts = Point::parse_keys(Space::Sphere, &keys, true).unwrap();
    let times = slerpscope::KeyTimes::new(vec![0.0, 0.4, 2.0]).unwrap();
    let plan = SamplePlan::uniform(2, 40).unwrap();
    let ec = |c| eval_curve(c, &plan);
    let spline =
        slerpscope::build_curve_timed(Method::Spline, &pts, Variant::DeMoivre, Some(&times))
            .unwrap();
    let e = Tables::new(&[ec(&spline)]).unwrap_err().to_string();
    assert!(e.contains("spline") && e.contains("CPU"), "{e}");
    let squad = slerpscope::build_curve_timed(Method::Squad, &pts, Variant::DeMoivre, Some(&times))
        .unwrap();
    let gpu = ev.coords(&p.gpu, &[ec(&squad)]).unwrap();
    let (_, cpu) = sample(&squad, &plan).unwrap();
    for (g, c) in gpu.iter().zip(&cpu) {
        assert!(rel_err(g, c) <= BOUND);
    }
    drop(p);
    let toml = |backend: &str| {
        format!("backend = \"{backend}\"\n[[surface]]\nkind = \"sphere\"\n[[curve]]\nspace = \"sphere\"\nmethod = \"spline\"\nkeys = [[1,0,0],[0,1,0],[0,0.6,0.8]]\ntimes = [0, 0.4, 2]\nkey_labels = false\n")
    };
    let (a, _) = common::render(&toml("cpu"), 128);
    let (b, _) = common::render(&toml("gpu"), 128);
    let m = common::flip_mean(&a, &b, 128, 128);
    assert!(
        m < common::FLIP_THRESHOLD,
        "GPU scene vs CPU scene: mean FLIP {m}"
    );
}

/// A small deterministic generator for the random GPU cases (xorshift64*), seeded from
/// `PROPTEST_RNG_SEED` as the property tests are (CI fixes it), else from the clock; the
/// seed is printed so that a failure can be replayed.
struct Rng(u64);

impl Rng {
    fn seeded(what: &str) -> Rng {
        let seed = std::env::var("PROPTEST_RNG_SEED")
            .ok()
            .and_then(|s| s.parse::<u64>().ok())
            .unwrap_or_else(|| {
                std::time::SystemTime::now()
                    .duration_since(std::time::UNIX_EPOCH)
                    .map_or(1, |d| d.as_nanos() as u64)
            });
        eprintln!("{what}: PROPTEST_RNG_SEED={seed}");
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in [a, b).
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A random key of `space` at most at distance `d` from the origin (angle `d` on the
/// spheres): the regions the GPU must answer within its bound or refuse.
fn random_key(rng: &mut Rng, space: Space, d: f64) -> Vec<f64> {
    let r = rng.range(0.0, d);
    let (a, b) = (rng.range(0.0, std::f64::consts::TAU), rng.range(-1.5, 1.5));
    match space {
        Space::Quaternion => {
            let ax = lonlat(a.to_degrees(), b.to_degrees());
            vec![r.cos(), r.sin() * ax[0], r.sin() * ax[1], r.sin() * ax[2]]
        }
        Space::Sphere => lonlat(a.to_degrees() * r.min(1.0) * 2.0, b.to_degrees()),
        Space::Split => vec![
            r.cosh() * b.cos(),
            r.cosh() * b.sin(),
            r.sinh() * a.cos(),
            r.sinh() * a.sin(),
        ],
        Space::Hyperbolic => hyp(r, a),
        Space::Lorentzian => ds(r.sinh() * b.signum(), a * 0.1),
    }
}

/// GPU against CPU over random keys far out (distances up to 12), every method with a
/// kernel on every space, 1 to 400 samples per segment: wherever the GPU answers it keeps
/// the bound and its estimate; wherever the CPU refuses a sample (a Bézier curve that
/// leaves its chart) the GPU refuses too; and a fair share of the cases is answered.
#[test]
fn random_far_keys_the_gpu_keeps_its_bound_or_refuses() {
    let p = common::lock(common::default_painter());
    let ev = p.evaluator();
    let mut rng = Rng::seeded("random_far_keys");
    for space in Space::ALL {
        for method in [Method::Slerp, Method::Squad, Method::Bezier] {
            if method == Method::Bezier && space.is_group() {
                continue;
            }
            let (mut answered, mut refused, mut cpu_refused, mut built) = (0, 0, 0, 0);
            let mut worst: f64 = 0.0;
            for case in 0..150 {
                let d = if case % 3 == 0 {
                    rng.range(0.0, 12.0)
                } else {
                    rng.range(0.0, 4.0)
                };
                let k = 2 + (rng.next() % 4) as usize;
                let keys: Vec<Vec<f64>> = (0..k).map(|_| random_key(&mut rng, space, d)).collect();
                let n = 1 + (rng.next() % 400) as usize;
                let at = format!("{space:?} {method:?} keys {keys:?} n={n}");
                let Ok(pts) = Point::parse_keys(space, &keys, true) else {
                    continue; // keys the core refuses (beyond its range): no curve to compare
                };
                let Ok(curve) = build_curve(method, &pts, Variant::Sine) else {
                    continue; // no curve through them (no geodesic, no chart): CPU and GPU alike
                };
                built += 1;
                let plan = SamplePlan::uniform(pts.len() - 1, n).unwrap();
                let ec = eval_curve(&curve, &plan);
                let estimate = gpu_estimate(&curve).error;
                let gpu = ev.coords(&p.gpu, std::slice::from_ref(&ec));
                match sample(&curve, &plan) {
                    Err(e) => {
                        cpu_refused += 1;
                        assert!(
                            gpu.is_err(),
                            "{at}: the CPU refuses ({e}) but the GPU answers"
                        );
                    }
                    Ok((_, cpu)) => match gpu {
                        Ok(g) => {
                            answered += 1;
                            assert_eq!(g.len(), cpu.len(), "{at}");
                            let e = g
                                .iter()
                                .zip(&cpu)
                                .map(|(g, c)| rel_err(g, c))
                                .fold(0.0, f64::max);
                            worst = worst.max(e / estimate);
                            assert!(
                                e <= BOUND,
                                "{at}: GPU error {e:e} > {BOUND:e} (its estimate {estimate:e})"
                            );
                            assert!(
                                e <= estimate,
                                "{at}: GPU error {e:e} above its estimate {estimate:e}"
                            );
                        }
                        Err(why) => {
                            refused += 1;
                            assert!(
                                estimate > GPU_BOUND,
                                "{at}: refused with estimate {estimate:e}: {why}"
                            );
                        }
                    },
                }
            }
            eprintln!(
                "{space:?} {method:?}: {built} built, {answered} answered, {refused} refused, {cpu_refused} refused by the CPU; worst error/estimate {worst:.3}"
            );
            // the keys the core refuses (no curve through them) are few: most cases compare
            assert!(
                built >= 100,
                "{space:?} {method:?}: only {built} of 150 cases had a curve"
            );
            assert!(
                answered * 3 >= built,
                "{space:?} {method:?}: only {answered} of {built} answered"
            );
        }
    }
}
