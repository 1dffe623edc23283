//! The thesis's Tables 2.1 and 3.1, measured: the five slerp methods on S³ (quaternion) and
//! the five MSlerp methods on H₀² (hyperbolic), N samples between two keys, with glam's
//! per-sample `Quat::slerp` / `DQuat::slerp` as the baseline in the same run.
//!
//! `cargo bench --bench slerp` (add `-- --quick` for a fast pass).

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use glam::{DQuat, DVec3, Quat, Vec3};
use slerpscope::sample_arc;
use slerpscope::{Arc, Coords, Space, Variant};
use std::time::Duration;

const SIZES: [usize; 4] = [10, 100, 10_000, 1_000_000];

fn keys(space: Space) -> (Coords, Coords) {
    match space {
        Space::Quaternion => {
            let a = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 0.5).normalize(), 0.7);
            let b = DQuat::from_axis_angle(DVec3::new(-0.3, 0.1, 1.0).normalize(), 2.1);
            ([a.w, a.x, a.y, a.z], [b.w, b.x, b.y, b.z])
        }
        _ => {
            let (r0, r1) = (0.4f64, 2.2f64);
            (
                [0.0, r0.cosh(), r0.sinh() * 0.6, r0.sinh() * 0.8],
                [0.0, r1.cosh(), -r1.sinh() * 0.28, r1.sinh() * 0.96],
            )
        }
    }
}

fn variants(c: &mut Criterion) {
    for (space, table) in [
        (Space::Quaternion, "table-2.1-slerp-S3"),
        (Space::Hyperbolic, "table-3.1-mslerp-H2"),
    ] {
        let (a, b) = keys(space);
        let arc = Arc::new(space, a, b).unwrap();
        let mut g = c.benchmark_group(table);
        for &n in &SIZES {
            g.throughput(Throughput::Elements(n as u64));
            if n >= 10_000 {
                g.sample_size(10).measurement_time(Duration::from_secs(3));
            } else {
                g.sample_size(50).measurement_time(Duration::from_secs(1));
            }
            g.warm_up_time(Duration::from_millis(300));
            let mut out: Vec<Coords> = Vec::with_capacity(n + 1);
            for v in Variant::ALL {
                g.bench_with_input(BenchmarkId::new(v.name(), n), &n, |bch, &n| {
                    bch.iter(|| {
                        out.clear();
                        sample_arc(black_box(&arc), v, n, 0..n, &mut out);
                        black_box(out.len())
                    })
                });
            }
            // glam baselines: one slerp call per sample, same keys (S³ keys for both tables)
            let (qa, qb) = keys(Space::Quaternion);
            let da = DQuat::from_xyzw(qa[1], qa[2], qa[3], qa[0]);
            let db = DQuat::from_xyzw(qb[1], qb[2], qb[3], qb[0]);
            let mut dout: Vec<DQuat> = Vec::with_capacity(n);
            g.bench_with_input(BenchmarkId::new("glam-dslerp", n), &n, |bch, &n| {
                bch.iter(|| {
                    dout.clear();
                    let inv = 1.0 / n as f64;
                    dout.extend((0..n).map(|k| black_box(da).slerp(black_box(db), k as f64 * inv)));
                    black_box(dout.len())
                })
            });
            let fa = Quat::from_axis_angle(Vec3::new(1.0, 2.0, 0.5).normalize(), 0.7);
            let fb = Quat::from_axis_angle(Vec3::new(-0.3, 0.1, 1.0).normalize(), 2.1);
            let mut fout: Vec<Quat> = Vec::with_capacity(n);
            g.bench_with_input(BenchmarkId::new("glam-slerp", n), &n, |bch, &n| {
                bch.iter(|| {
                    fout.clear();
                    let inv = 1.0 / n as f32;
                    fout.extend((0..n).map(|k| black_box(fa).slerp(black_box(fb), k as f32 * inv)));
                    black_box(fout.len())
                })
            });
        }
        g.finish();
    }
}

criterion_group!(benches, variants);
criterion_main!(benches);
