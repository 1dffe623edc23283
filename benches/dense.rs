//! The fast dense kernels (src/dense.rs) against glam's per-sample slerp and the
//! `definition` method in the same run: S³ and H₀², f32 and f64 output, N = 10⁴ … 10⁶ (and
//! 10⁷, out of cache), squad, and a batch of curves on 1 and 2 threads.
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
    // squad through four keys, one segment of N samples
    let keys = vec![
        qa.to_vec(),
        qb.to_vec(),
        vec![0.5, 0.5, 0.5, 0.5],
        vec![0.1, 0.9, 0.3, -0.3],
    ];
    let sq = Squad::new(
        &Point::parse_keys(Space::Quaternion, &keys, true).unwrap(),
        Variant::DeMoivre,
    )
    .unwrap();
    for n in [10_000usize, 100_000] {
        g.throughput(Throughput::Elements(n as u64));
        let mut o = vec![[0.0f32; 4]; n];
        g.bench_with_input(BenchmarkId::new("S3-squad-dense-f32", n), &n, |b, _| {
            b.iter(|| dense::squad_with(isa, black_box(&sq), 1, n, &mut o))
        });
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
}

criterion_group!(benches, bench);
criterion_main!(benches);
