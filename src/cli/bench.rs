//! `slerpscope bench`: the thesis-shaped tables (2.1 Euclidean, 3.1 Minkowski) measured here.

use super::output::{write_atomically, Destination};
use clap::Args;
use slerpscope::dense::{self, Isa};
use slerpscope::{build_curve, Arc, Coords, Method, Point, Space, Squad};
use slerpscope::{eval_arc, sample_arc, Variant};
use std::fmt::Write as _;
use std::hint::black_box;
use std::time::{Duration, Instant};

pub const BENCH_EXAMPLES: &str = "Examples:
  # both tables, N = 10000 samples between two keys
  slerpscope bench
  # the thesis's protocol: N = 10, mean ± std of 10 repetitions
  slerpscope bench --samples 10 --repeat 10
  # output out of cache
  slerpscope bench --samples 1000000
  slerpscope bench --json > bench.json";

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Samples per curve (N)
    #[arg(long, value_name = "N", default_value_t = 10_000)]
    pub samples: usize,
    /// One JSON object {"euclidean": [...], "minkowski": [...]} instead of the tables
    #[arg(long)]
    pub json: bool,
    /// The thesis's protocol for the five variants: R timed repetitions (each of at least 20 ms
    /// of runs), reported as mean ± standard deviation (the thesis used 10). Without it each
    /// row is the fastest of repeated runs
    #[arg(long, value_name = "R")]
    pub repeat: Option<usize>,
}

/// The rows of Tables 2.1 (Euclidean) and 3.1 (Minkowski): the thesis's name of each column,
/// the variant that is its method, and its mean time as a multiple of fast De Moivre
/// (Leeney's "HDeMoiver"): 6.08/3.48, 6.25/3.48, 14.5/3.48 and 4.20/1.47, 4.25/1.47, 9.71/1.47
/// ms, N = 10, 10 repetitions, Core Duo 2 GHz.
const THESIS: [(&str, &str, &str, f64, f64); 4] = [
    (
        "DeMoivre",
        "MDeMoivre",
        "de-moivre",
        6.08 / 3.48,
        4.20 / 1.47,
    ),
    (
        "HSlerp",
        "MHSlerp",
        "gram-schmidt",
        6.25 / 3.48,
        4.25 / 1.47,
    ),
    ("Slerp", "MSlerp", "sine", 14.5 / 3.48, 9.71 / 1.47),
    ("HDeMoivre", "MHDeMoivre", "fast-de-moivre", 1.0, 1.0),
];

/// The mean and the standard deviation of `repeat` timings of `f` (each a batch of runs of at
/// least 20 ms), in ns per sample.
fn time_repeated(n: usize, repeat: usize, mut f: impl FnMut()) -> (f64, f64) {
    f();
    let t = Instant::now();
    let mut runs = 0u32;
    while t.elapsed() < Duration::from_millis(20) {
        f();
        runs += 1;
    }
    let v: Vec<f64> = (0..repeat)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..runs {
                f();
            }
            t.elapsed().as_secs_f64() * 1e9 / (runs as f64 * n as f64)
        })
        .collect();
    let mean = v.iter().sum::<f64>() / repeat as f64;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (repeat.max(2) - 1) as f64;
    (mean, var.sqrt())
}

/// `println!` into a `String`.
macro_rules! outln {
    ($o:expr, $($t:tt)*) => {{
        let _ = writeln!($o, $($t)*);
    }};
}

struct Row {
    method: String,
    ns: f64,
    err: f64,
}

/// The fastest of repeated runs of `f` (≥ 120 ms of runs), in ns per sample.
fn time(n: usize, mut f: impl FnMut()) -> f64 {
    f();
    let mut best = f64::INFINITY;
    let start = Instant::now();
    let mut runs = 0;
    while start.elapsed() < Duration::from_millis(120) || runs < 3 {
        let t = Instant::now();
        f();
        best = best.min(t.elapsed().as_secs_f64());
        runs += 1;
    }
    best * 1e9 / n as f64
}

fn keys(space: Space) -> (Coords, Coords) {
    let nrm = |q: [f64; 4]| {
        let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        q.map(|v| v / n)
    };
    match space {
        Space::Quaternion => (nrm([0.9, 0.1, -0.3, 0.3]), nrm([0.2, 0.7, 0.5, -0.45])),
        _ => {
            let (r0, r1) = (0.3f64, 2.0f64);
            (
                [0.0, r0.cosh(), r0.sinh(), 0.0],
                [0.0, r1.cosh(), r1.sinh() * 0.6, r1.sinh() * 0.8],
            )
        }
    }
}

/// Largest error of `got[k]` against the f64 definition, relative to max(1, |q|).
fn max_err<T: Copy + Into<f64>>(arc: &Arc, n: usize, got: &[[T; 4]]) -> f64 {
    let step = (n / 4000).max(1);
    (0..got.len())
        .step_by(step)
        .chain(std::iter::once(got.len() - 1))
        .map(|k| {
            let r = eval_arc(arc, Variant::Definition, k as f64 / n as f64);
            let s = r.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            (0..4)
                .map(|i| (got[k][i].into() - r[i]).abs())
                .fold(0.0, f64::max)
                / s
        })
        .fold(0.0, f64::max)
}

/// Dense squad through the four keys of `squad`, `per` samples in each of its segments (set-up
/// included); the error against the scalar squad, relative to max(1, |q|∞).
fn squad_row<T: dense::Component + Into<f64>>(squad: &Squad, per: usize, name: &str) -> Row {
    use slerpscope::Curve;
    let isa = Isa::detect();
    let segs = squad.segment_count();
    let mut o = vec![[T::default(); 4]; per + 1];
    let ns = time(segs * per, || {
        for i in 0..segs {
            dense::squad_with(isa, black_box(squad), i, per, &mut o[..per]).unwrap();
        }
    });
    let mut err = 0.0f64;
    for i in 0..segs {
        dense::squad_with(isa, squad, i, per, &mut o).unwrap();
        for k in (0..=per).step_by((per / 2000).max(1)).chain([per]) {
            let r = squad.eval_segment(i, k as f64 / per as f64).unwrap();
            let s = r.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            let e = (0..4)
                .map(|c| (o[k][c].into() - r[c]).abs())
                .fold(0.0, f64::max);
            err = err.max(e / s);
        }
    }
    Row {
        method: name.into(),
        ns,
        err,
    }
}

/// The rows of one table, and the standard deviation of each variant's time with `repeat`.
fn table(space: Space, n: usize, repeat: Option<usize>) -> (Vec<Row>, Vec<(String, f64)>) {
    let (a, b) = keys(space);
    let arc = Arc::new(space, a, b).unwrap();
    let mut rows = Vec::new();
    let mut spread = Vec::new();
    let mut out: Vec<Coords> = Vec::with_capacity(n + 1);
    for v in Variant::ALL {
        let mut run = || {
            out.clear();
            sample_arc(black_box(&arc), v, n, 0..n + 1, &mut out);
        };
        let ns = match repeat {
            Some(r) => {
                let (mean, std) = time_repeated(n + 1, r, &mut run);
                spread.push((v.name().to_string(), std));
                mean
            }
            None => time(n + 1, run),
        };
        rows.push(Row {
            method: v.name().into(),
            ns,
            err: max_err(&arc, n, &out),
        });
    }
    let isa = Isa::detect();
    let da = dense::DenseArc::new(&arc, n);
    let mut o64 = vec![[0.0f64; 4]; n + 1];
    let ns = time(n + 1, || {
        dense::slerp_with(isa, black_box(&da), 0, &mut o64)
    });
    rows.push(Row {
        method: "dense-f64".into(),
        ns,
        err: max_err(&arc, n, &o64),
    });
    let mut o32 = vec![[0.0f32; 4]; n + 1];
    let ns = time(n + 1, || {
        dense::slerp_with(isa, black_box(&da), 0, &mut o32)
    });
    rows.push(Row {
        method: "dense-f32".into(),
        ns,
        err: max_err(&arc, n, &o32),
    });
    // squad through four keys, one segment's worth of samples per segment
    let sq_keys: Vec<Vec<f64>> = if space == Space::Quaternion {
        vec![
            a.to_vec(),
            b.to_vec(),
            vec![0.5, 0.5, 0.5, 0.5],
            vec![0.1, 0.9, 0.3, -0.3],
        ]
    } else {
        let h = |r: f64, t: f64| vec![r.cosh(), r.sinh() * t.cos(), r.sinh() * t.sin()];
        vec![h(1.0, -0.75), h(0.55, 0.2), h(1.1, 0.95), h(0.85, 1.9)]
    };
    let pts = Point::parse_keys(space, &sq_keys, true).unwrap();
    let squad = Squad::new(&pts, Variant::DeMoivre).unwrap();
    let per = n.div_ceil(3).max(1);
    rows.push(squad_row::<f64>(&squad, per, "dense-f64-squad"));
    rows.push(squad_row::<f32>(&squad, per, "dense-f32-squad"));
    if space != Space::Quaternion {
        use slerpscope::Curve;
        let c = build_curve(Method::Squad, &pts, Variant::DeMoivre).unwrap();
        let mut o = Vec::with_capacity(per);
        let ns = time(3 * per, || {
            for i in 0..3 {
                o.clear();
                c.sample_range(i, per, 0..per, &mut o).unwrap();
            }
        });
        let _ = squad.segment_count();
        rows.push(Row {
            method: "squad (msquad, f64)".into(),
            ns,
            err: 0.0,
        });
    }
    // glam: one slerp call per sample between the S³ keys
    let (qa, qb) = keys(Space::Quaternion);
    let s3 = Arc::new(Space::Quaternion, qa, qb).unwrap();
    let fa = glam::Quat::from_xyzw(qa[1] as f32, qa[2] as f32, qa[3] as f32, qa[0] as f32);
    let fb = glam::Quat::from_xyzw(qb[1] as f32, qb[2] as f32, qb[3] as f32, qb[0] as f32);
    let mut gv: Vec<glam::Quat> = Vec::with_capacity(n + 1);
    let ns = time(n + 1, || {
        gv.clear();
        let inv = 1.0 / n as f32;
        gv.extend((0..=n).map(|k| black_box(fa).slerp(black_box(fb), k as f32 * inv)));
    });
    let g32: Vec<[f32; 4]> = gv.iter().map(|q| [q.w, q.x, q.y, q.z]).collect();
    rows.push(Row {
        method: "glam-slerp".into(),
        ns,
        err: max_err(&s3, n, &g32),
    });
    let da64 = glam::DQuat::from_xyzw(qa[1], qa[2], qa[3], qa[0]);
    let db64 = glam::DQuat::from_xyzw(qb[1], qb[2], qb[3], qb[0]);
    let mut dv: Vec<glam::DQuat> = Vec::with_capacity(n + 1);
    let ns = time(n + 1, || {
        dv.clear();
        let inv = 1.0 / n as f64;
        dv.extend((0..=n).map(|k| black_box(da64).slerp(black_box(db64), k as f64 * inv)));
    });
    let g64: Vec<[f64; 4]> = dv.iter().map(|q| [q.w, q.x, q.y, q.z]).collect();
    rows.push(Row {
        method: "glam-dslerp".into(),
        ns,
        err: max_err(&s3, n, &g64),
    });
    (rows, spread)
}

/// `ns` of the row named `method`.
fn ns_of(rows: &[Row], method: &str) -> Option<f64> {
    rows.iter().find(|r| r.method == method).map(|r| r.ns)
}

/// The thesis's comparison: each variant's time as a multiple of fast De Moivre, next to the
/// thesis's own multiple.
fn print_thesis_table(
    o: &mut String,
    table: &str,
    minkowski: bool,
    n: usize,
    repeat: Option<usize>,
    rows: &[Row],
    spread: &[(String, f64)],
) {
    let fast = ns_of(rows, "fast-de-moivre").unwrap_or(f64::NAN);
    let protocol = match repeat {
        Some(r) => format!("mean ± std of {r} repetitions"),
        None => "fastest of repeated runs (--repeat R for mean ± std)".into(),
    };
    outln!(
        o,
        "Table {table} as in the thesis: time as a multiple of fast De Moivre (Leeney), N = {n}, {protocol}"
    );
    outln!(
        o,
        "(the thesis: N = 10, mean of 10 repetitions, Intel Core Duo 2 GHz; only the multiples compare)"
    );
    outln!(
        o,
        "{:<12} {:<16} {:>22} {:>8} {:>8}",
        "thesis",
        "variant",
        "ns/sample",
        "here",
        "thesis"
    );
    for (e, m, v, te, tm) in THESIS {
        let ns = ns_of(rows, v).unwrap_or(f64::NAN);
        let time = match spread.iter().find(|(name, _)| name == v) {
            Some((_, s)) => format!("{ns:.3} ± {s:.3}"),
            None => format!("{ns:.3}"),
        };
        outln!(
            o,
            "{:<12} {:<16} {:>22} {:>7.2}× {:>7.2}×",
            if minkowski { m } else { e },
            v,
            time,
            ns / fast,
            if minkowski { tm } else { te }
        );
    }
    o.push('\n');
}

pub fn run_bench(a: &BenchArgs) -> super::CliResult {
    if a.samples < 2 || a.samples > 20_000_000 {
        return Err(format!("--samples {} is outside 2..20000000", a.samples).into());
    }
    if a.repeat.is_some_and(|r| !(2..=1000).contains(&r)) {
        return Err(format!("--repeat {} is outside 2..1000", a.repeat.unwrap_or(0)).into());
    }
    let n = a.samples;
    let (e, e_spread) = table(Space::Quaternion, n, a.repeat);
    let (m, m_spread) = table(Space::Hyperbolic, n, a.repeat);
    let def = |rows: &[Row]| {
        rows.iter()
            .find(|r| r.method == "definition")
            .map_or(1.0, |r| r.ns)
    };
    if a.json {
        let js = |rows: &[Row], spread: &[(String, f64)], minkowski: bool| {
            let d = def(rows);
            let fast = ns_of(rows, "fast-de-moivre").unwrap_or(f64::NAN);
            serde_json::Value::Array(
                rows.iter()
                    .map(|r| {
                        let mut o = serde_json::json!({
                            "method": r.method,
                            "ns_per_sample": r.ns,
                            "samples_per_s": 1e9 / r.ns,
                            "ratio_to_definition": d / r.ns,
                            "max_error": r.err,
                            "multiple_of_fast_de_moivre": r.ns / fast,
                        });
                        if let Some((_, s)) = spread.iter().find(|(v, _)| *v == r.method) {
                            o["ns_per_sample_std"] = (*s).into();
                        }
                        if let Some((e, m, _, te, tm)) = THESIS.iter().find(|t| t.2 == r.method) {
                            o["thesis_name"] = (if minkowski { *m } else { *e }).into();
                            o["thesis_multiple"] = (if minkowski { *tm } else { *te }).into();
                        }
                        o
                    })
                    .collect(),
            )
        };
        let v = serde_json::json!({
            "samples": n,
            "isa": format!("{:?}", Isa::detect()),
            "repeat": a.repeat,
            "euclidean": js(&e, &e_spread, false),
            "minkowski": js(&m, &m_spread, true),
        });
        let mut o = String::new();
        outln!(o, "{v}");
        return print(&o);
    }
    let mut o = String::new();
    for (title, table, minkowski, rows, spread) in [
        (
            "Euclidean: slerp on S³ (Table 2.1)",
            "2.1",
            false,
            &e,
            &e_spread,
        ),
        (
            "Minkowski: MSlerp on H₀² (Table 3.1)",
            "3.1",
            true,
            &m,
            &m_spread,
        ),
    ] {
        print_thesis_table(&mut o, table, minkowski, n, a.repeat, rows, spread);
        let d = def(rows);
        outln!(
            o,
            "{title}, every method measured here, N = {n}, {:?}",
            Isa::detect()
        );
        outln!(
            o,
            "{:<22} {:>12} {:>14} {:>10} {:>11}",
            "method",
            "ns/sample",
            "samples/s",
            "÷ def.",
            "max error"
        );
        for r in rows.iter() {
            outln!(
                o,
                "{:<22} {:>12.3} {:>14.3e} {:>9.1}× {:>11.1e}",
                r.method,
                r.ns,
                1e9 / r.ns,
                d / r.ns,
                r.err
            );
        }
        o.push('\n');
    }
    outln!(o,
"(glam rows: glam's per-sample slerp between the S³ keys, in both tables; errors against the f64 definition; the Minkowski squad row is the f64 path)");
    print(&o)
}

/// Standard output as every command writes it (a closed pipe ends the run quietly).
fn print(text: &str) -> super::CliResult {
    write_atomically(&Destination::Stdout, |w| {
        w.write_all(text.as_bytes())
            .map_err(|e| format!("cannot write the output: {e}").into())
    })
}
