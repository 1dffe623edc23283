//! The fast dense kernels (src/dense.rs) against glam's per-sample slerp and the
//! `definition` method in the same run: S³ and H₀², f32 and f64 output, N = 10⁴ … 10⁶ (and
//! 10⁷, out of cache), dense squad on S³, S², H₀² and split quaternions (f64 and f32, with
//! its ratio to dense slerp measured in the same process, printed at the end), and a batch of
//! curves on 1 and 2 threads.
//!
//! `cargo bench --bench dense`

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use slerpscope::dense::{self, DenseArc, Isa};
use slerpscope::{sample_arc, Variant};
use slerpscope::{Arc, Point, Space, Squad};
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let nrm = |q: [f64; 4]| {
        let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        q.map(|v| v / n)
    };
    let (qa, qb) = (nrm([0.9, 0.1, -0.3, 0.3]), nrm([0.2, 0.7, 0.5, -0.45]));
    let s3 = Arc::new(Space::Quaternion, qa, qb).unwrap();
    let h = |r: f64, a: f64| [0.0, r.cosh(), r.sinh() * a.cos(), r.sinh() * a.sin()];
    let h2 = Arc::new(Space::Hyperbolic, h(0.3, 0.0), h(2.0, 0.9)).unwrap();
    slerpscope::env::apply_isa_cap().expect("SLERPSCOPE_ISA");
    let isa = Isa::detect();
    eprintln!("isa: {isa:?}");
    let fa = glam::Quat::from_xyzw(qa[1] as f32, qa[2] as f32, qa[3] as f32, qa[0] as f32);
    let fb = glam::Quat::from_xyzw(qb[1] as f32, qb[2] as f32, qb[3] as f32, qb[0] as f32);
    let mut g = c.benchmark_group("dense");
    g.sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    for n in [10_000usize, 100_000, 1_000_000, 10_000_000] {
        g.throughput(Throughput::Elements(n as u64 + 1));
        for (name, arc) in [("S3", &s3), ("H2", &h2)] {
            let da = DenseArc::new(arc, n);
            let mut o32 = vec![[0.0f32; 4]; n + 1];
            g.bench_with_input(
                BenchmarkId::new(format!("{name}-dense-f32"), n),
                &n,
                |b, _| b.iter(|| dense::slerp_with(isa, black_box(&da), 0, &mut o32)),
            );
            let mut o64 = vec![[0.0f64; 4]; n + 1];
            g.bench_with_input(
                BenchmarkId::new(format!("{name}-dense-f64"), n),
                &n,
                |b, _| b.iter(|| dense::slerp_with(isa, black_box(&da), 0, &mut o64)),
            );
            if n <= 100_000 {
                let mut out = Vec::with_capacity(n + 1);
                g.bench_with_input(
                    BenchmarkId::new(format!("{name}-definition"), n),
                    &n,
                    |b, _| {
                        b.iter(|| {
                            out.clear();
                            sample_arc(black_box(arc), Variant::Definition, n, 0..n + 1, &mut out)
                        })
                    },
                );
            }
        }
        let mut gv: Vec<glam::Quat> = Vec::with_capacity(n + 1);
        g.bench_with_input(BenchmarkId::new("glam-slerp", n), &n, |b, _| {
            b.iter(|| {
                gv.clear();
                let inv = 1.0 / n as f32;
                gv.extend((0..=n).map(|k| black_box(fa).slerp(black_box(fb), k as f32 * inv)));
            })
        });
    }
    // squad through four keys on S³, S², H₀² and split quaternions: one segment of N samples
    // (set-up included), f64 and f32, with dense slerp between its first two keys in the
    // same process; the ratios are printed at the end
    let squads = squad_cases();
    for n in [10_000usize, 100_000] {
        g.throughput(Throughput::Elements(n as u64 + 1));
        for (name, sq) in &squads {
            let mut o64 = vec![[0.0f64; 4]; n + 1];
            g.bench_with_input(
                BenchmarkId::new(format!("{name}-squad-dense-f64"), n),
                &n,
                |b, _| b.iter(|| dense::squad_with(isa, black_box(sq), 1, n, &mut o64)),
            );
            let mut o32 = vec![[0.0f32; 4]; n + 1];
            g.bench_with_input(
                BenchmarkId::new(format!("{name}-squad-dense-f32"), n),
                &n,
                |b, _| b.iter(|| dense::squad_with(isa, black_box(sq), 1, n, &mut o32)),
            );
        }
    }
    // a batch of 256 curves of 10⁴ samples on 1 and 2 threads
    let arcs: Vec<Arc> = (0..256).map(|i| if i % 2 == 0 { s3 } else { h2 }).collect();
    g.throughput(Throughput::Elements(256 * 10_001));
    for threads in [1usize, 2] {
        let mut outs: Vec<Vec<[f32; 4]>> = vec![vec![[0.0; 4]; 10_001]; 256];
        g.bench_with_input(
            BenchmarkId::new("batch-256x10k-f32-threads", threads),
            &threads,
            |b, &t| b.iter(|| dense::slerp_batch(black_box(&arcs), 10_000, &mut outs, t)),
        );
    }
    g.finish();
    squad_ratios(isa, &squads);
}

fn squad_cases() -> Vec<(&'static str, Squad)> {
    let h = |r: f64, t: f64| vec![r.cosh(), r.sinh() * t.cos(), r.sinh() * t.sin()];
    let sp = |a: f64, b: f64, t: f64| {
        let (ch, sh) = (f64::cosh(b), f64::sinh(b));
        vec![
            ch * f64::cos(a),
            ch * f64::sin(a),
            sh * f64::cos(t),
            sh * f64::sin(t),
        ]
    };
    let cases: [(&str, Space, Vec<Vec<f64>>); 4] = [
        (
            "S3",
            Space::Quaternion,
            vec![
                vec![0.9, 0.1, -0.3, 0.3],
                vec![0.2, 0.7, 0.5, -0.45],
                vec![0.5, 0.5, 0.5, 0.5],
                vec![0.1, 0.9, 0.3, -0.3],
            ],
        ),
        (
            "S2",
            Space::Sphere,
            vec![
                vec![0.6403, -0.7631, -0.0872],
                vec![0.7849, -0.366, 0.5],
                vec![0.4698, 0.671, 0.5736],
                vec![0.6645, 0.6645, -0.342],
            ],
        ),
        (
            "H2",
            Space::Hyperbolic,
            vec![h(1.0, -0.75), h(0.55, 0.2), h(1.1, 0.95), h(0.85, 1.9)],
        ),
        (
            "split",
            Space::Split,
            vec![
                sp(0.1, 0.3, 0.2),
                sp(0.5, 0.8, 1.0),
                sp(0.9, 0.4, 2.0),
                sp(1.2, 1.0, 2.5),
            ],
        ),
    ];
    cases
        .into_iter()
        .map(|(name, space, keys)| {
            let pts = Point::parse_keys(space, &keys, true).unwrap();
            (name, Squad::new(&pts, Variant::DeMoivre).unwrap())
        })
        .collect()
}

/// The fastest of repeated runs of `f` (≥ 200 ms), in ns per sample.
fn best_ns(samples: usize, mut f: impl FnMut()) -> f64 {
    f();
    let mut best = f64::INFINITY;
    let start = std::time::Instant::now();
    while start.elapsed() < Duration::from_millis(200) {
        let t = std::time::Instant::now();
        f();
        best = best.min(t.elapsed().as_secs_f64());
    }
    best * 1e9 / samples as f64
}

/// Dense squad (one segment of N samples, set-up included) against dense slerp between the
/// same segment's keys, in this process: ns per sample and the ratio.
fn squad_ratios(isa: Isa, squads: &[(&str, Squad)]) {
    eprintln!("dense squad ÷ dense slerp per sample ({isa:?}):");
    for n in [10_000usize, 100_000, 1_000_000] {
        for (name, sq) in squads {
            let da = DenseArc::new(&sq.key_arcs()[1], n);
            let mut s64 = vec![[0.0f64; 4]; n + 1];
            let mut s32 = vec![[0.0f32; 4]; n + 1];
            let l64 = best_ns(n + 1, || {
                dense::slerp_with(isa, black_box(&da), 0, &mut s64)
            });
            let l32 = best_ns(n + 1, || {
                dense::slerp_with(isa, black_box(&da), 0, &mut s32)
            });
            let q64 = best_ns(n + 1, || {
                dense::squad_with(isa, black_box(sq), 1, n, &mut s64).unwrap()
            });
            let q32 = best_ns(n + 1, || {
                dense::squad_with(isa, black_box(sq), 1, n, &mut s32).unwrap()
            });
            eprintln!(
                "  {name:5} N={n:>7}: f64 {q64:6.2} ns ÷ {l64:5.2} = {:4.1}×   f32 {q32:6.2} ns ÷ {l32:5.2} = {:4.1}×",
                q64 / l64,
                q32 / l32
            );
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
