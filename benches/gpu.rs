//! The compute path against the CPU path: samples per second for one curve of N = 10³ … 10⁷
//! samples and for many curves in one dispatch, in one run. On lavapipe the "GPU" is Mesa's
//! CPU emulation, so this measures that; the same benchmark on a real GPU gives the figures
//! in README.
//!
//! `cargo bench --bench gpu`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use slerpscope::render::eval::{EvalCurve, Evaluator};
use slerpscope::sample_chunked;

use slerpscope::{build_curve, Method, Point, SamplePlan, Space, Variant};
use std::time::Duration;

/// The rows `cpu-f64/NAME` and `gpu-f32-readback/NAME` of a batch of curves, the same samples
/// on both.
fn batch(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    gpu: &slerpscope::render::Gpu,
    ev: &Evaluator,
    name: &str,
    curves: &[(slerpscope::AnyCurve, SamplePlan)],
) {
    let total: usize = curves.iter().map(|(_, p)| p.total()).sum();
    g.throughput(Throughput::Elements(total as u64));
    g.bench_function(format!("cpu-f64/{name}"), |b| {
        b.iter(|| {
            curves
                .iter()
                .map(|(c, p)| {
                    let mut n = 0;
                    sample_chunked(c, p, 1 << 16, |_, x| {
                        n += x.len();
                        Ok(())
                    })
                    .unwrap();
                    n
                })
                .sum::<usize>()
        })
    });
    let ecs: Vec<EvalCurve> = curves
        .iter()
        .map(|(c, p)| EvalCurve {
            curve: c,
            plan: p,
            reference: glam::DVec3::Z,
            stereographic: false,
            color: [1.0; 4],
        })
        .collect();
    g.bench_function(format!("gpu-f32-readback/{name}"), |b| {
        b.iter(|| ev.coords(gpu, &ecs).unwrap().len())
    });
}

fn bench(c: &mut Criterion) {
    let gpu = slerpscope::env::gpu().unwrap();
    eprintln!("adapter: {}", gpu.describe());
    let ev = Evaluator::new(&gpu);
    let keys = Point::parse_keys(
        Space::Quaternion,
        &[vec![1.0, 0.0, 0.0, 0.0], vec![0.3, 0.5, -0.6, 0.55]],
        true,
    )
    .unwrap();
    let curve = build_curve(Method::Slerp, &keys, Variant::DeMoivre).unwrap();
    let mut g = c.benchmark_group("eval");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4));
    for n in [1_000usize, 10_000, 100_000, 1_000_000, 10_000_000] {
        let plan = SamplePlan::uniform(1, n).unwrap();
        g.throughput(Throughput::Elements(plan.total() as u64));
        g.bench_with_input(BenchmarkId::new("cpu-f64", n), &n, |b, _| {
            b.iter(|| {
                let mut count = 0;
                sample_chunked(&curve, &plan, 1 << 16, |_, p| {
                    count += p.len();
                    Ok(())
                })
                .unwrap();
                count
            })
        });
        let ec = EvalCurve {
            curve: &curve,
            plan: &plan,
            reference: glam::DVec3::Z,
            stereographic: false,
            color: [1.0; 4],
        };
        g.bench_with_input(BenchmarkId::new("gpu-f32-readback", n), &n, |b, _| {
            b.iter(|| {
                let mut count = 0;
                ev.coords_chunked(&gpu, std::slice::from_ref(&ec), |_, d| {
                    count += d.len();
                    Ok::<(), slerpscope::render::EvalError>(())
                })
                .unwrap();
                count
            })
        });
        g.bench_with_input(
            BenchmarkId::new("gpu-f32-points-for-drawing", n),
            &n,
            |b, _| {
                b.iter(|| {
                    let bufs = ev.points(&gpu, &ec).unwrap();
                    let _ = gpu.device().poll(wgpu::PollType::wait_indefinitely());
                    bufs.len()
                })
            },
        );
    }
    // many curves: 1000 squad curves of 4 keys and 250 samples per segment
    let squads: Vec<_> = (0..1000)
        .map(|i| {
            let a = i as f64 * 0.01;
            let k = Point::parse_keys(
                Space::Sphere,
                &[
                    vec![1.0, a, 0.0],
                    vec![0.0, 1.0, a],
                    vec![a, 0.0, 1.0],
                    vec![1.0, 1.0, a],
                ],
                true,
            )
            .unwrap();
            (
                build_curve(Method::Squad, &k, Variant::DeMoivre).unwrap(),
                SamplePlan::uniform(3, 250).unwrap(),
            )
        })
        .collect();
    batch(&mut g, &gpu, &ev, "1000-squads", &squads);
    // 1000 MSquad curves on H₀² of 4 keys at distance up to 1 (the outer slerp from the
    // blocks' Gram matrices) and 250 samples per segment
    let msquads: Vec<_> = (0..1000)
        .map(|i| {
            let a = i as f64 * 0.001;
            let hyp = |r: f64, b: f64| vec![r.cosh(), r.sinh() * b.cos(), r.sinh() * b.sin()];
            let k = Point::parse_keys(
                Space::Hyperbolic,
                &[
                    hyp(1.0, -0.75 + a),
                    hyp(0.55, 0.2),
                    hyp(1.0, 0.95 - a),
                    hyp(0.85, 1.9),
                ],
                true,
            )
            .unwrap();
            (
                build_curve(Method::Squad, &k, Variant::DeMoivre).unwrap(),
                SamplePlan::uniform(3, 250).unwrap(),
            )
        })
        .collect();
    batch(&mut g, &gpu, &ev, "1000-msquads-h2", &msquads);
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
