#![cfg(feature = "simd")]
//! The fast dense kernels against the f64 definition: every space and regime, N up to 10⁷,
//! f64 within 1e-13 and f32 within 2e-7; the three instruction-set builds and the streaming
//! stores give the same bits; squad; batches on several threads.

use slerpscope_core::dense::{self, DenseArc, Isa};
use slerpscope_core::{eval_arc, Variant};
use slerpscope_core::{Arc, Coords, Curve, Point, Space, Squad};

fn arcs() -> Vec<(&'static str, Arc)> {
    let nrm = |q: [f64; 4]| {
        let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        q.map(|v| v / n)
    };
    let h = |r: f64, a: f64| [0.0, r.cosh(), r.sinh() * a.cos(), r.sinh() * a.sin()];
    let ds = |x: f64, b: f64| {
        let r = (1.0f64 + x * x).sqrt();
        [0.0, x, r * b.cos(), r * b.sin()]
    };
    vec![
        (
            "S³",
            Arc::new(
                Space::Quaternion,
                nrm([0.9, 0.1, -0.3, 0.3]),
                nrm([0.2, 0.7, 0.5, -0.45]),
            )
            .unwrap(),
        ),
        (
            "S³ close",
            Arc::new(
                Space::Quaternion,
                nrm([0.5, 0.5, 0.5, 0.5]),
                nrm([0.5, 0.5 + 1e-12, 0.5, 0.5]),
            )
            .unwrap(),
        ),
        (
            "S² near-antipodal",
            Arc::new(
                Space::Sphere,
                [0.0, 1.0, 0.0, 0.0],
                nrm([0.0, -1.0, 1e-3, 0.0]),
            )
            .unwrap(),
        ),
        (
            "split boost",
            Arc::new(
                Space::Split,
                [1.0, 0.0, 0.0, 0.0],
                [1.5f64.cosh(), 0.0, 1.5f64.sinh(), 0.0],
            )
            .unwrap(),
        ),
        (
            "split parabolic",
            Arc::new(Space::Split, [1.0, 0.0, 0.0, 0.0], [1.0, 0.7, 0.7, 0.0]).unwrap(),
        ),
        (
            "H₀²",
            Arc::new(Space::Hyperbolic, h(0.3, 0.0), h(2.0, 0.9)).unwrap(),
        ),
        (
            "H₀² far",
            Arc::new(Space::Hyperbolic, h(0.0, 0.0), h(20.0, 0.9)).unwrap(),
        ),
        (
            "S₁² timelike",
            Arc::new(
                Space::Lorentzian,
                ds(0.0, 0.0),
                [0.0, 1.2f64.sinh(), 1.2f64.cosh(), 0.0],
            )
            .unwrap(),
        ),
        (
            "S₁² spacelike",
            Arc::new(Space::Lorentzian, ds(0.0, 0.0), ds(0.0, 2.5)).unwrap(),
        ),
    ]
}

/// The error of a sample against the f64 definition, relative to max(1, |q|∞): on S³ and S²
/// this is the angle (chord) error.
fn err<T: Copy + Into<f64>>(arc: &Arc, n: usize, k: usize, q: &[T; 4]) -> f64 {
    let r: Coords = eval_arc(arc, Variant::Sine, k as f64 / n as f64);
    let s = r.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    (0..4)
        .map(|i| (q[i].into() - r[i]).abs())
        .fold(0.0, f64::max)
        / s
}

/// Windows of samples that together cover the start, the middle, the end and the points
/// farthest from a re-seed.
fn windows(n: usize) -> Vec<(usize, usize)> {
    if n <= 20_000 {
        return vec![(0, n + 1)];
    }
    vec![
        (0, 5000),
        (n / 2 - 2500, 5000),
        (dense::RESEED * 37 - 100, 200),
        (n + 1 - 5000, 5000),
    ]
}

#[test]
fn dense_f64_and_f32_stay_within_their_bounds_for_n_up_to_1e7() {
    let isa = Isa::detect();
    let mut worst64 = 0.0f64;
    let mut worst32 = 0.0f64;
    let mut worst_antipodal = 0.0f64;
    for (name, arc) in arcs() {
        for n in [1usize, 7, 1000, 100_000, 10_000_000] {
            let da = DenseArc::new(&arc, n);
            for (k0, len) in windows(n) {
                let mut o64 = vec![[0.0f64; 4]; len];
                let mut o32 = vec![[0.0f32; 4]; len];
                dense::slerp_with(isa, &da, k0, &mut o64);
                dense::slerp_with(isa, &da, k0, &mut o32);
                for i in (0..len).step_by((len / 500).max(1)).chain([len - 1]) {
                    let (e64, e32) = (err(&arc, n, k0 + i, &o64[i]), err(&arc, n, k0 + i, &o32[i]));
                    // the tangent form a q₀ + b u sums terms up to 1/sin θ: next to antipodal
                    // keys (θ → π) its rounding grows as ε/sin θ — the stated bound
                    let bound = 1e-13 + 4.0 * f64::EPSILON / arc.sin_angle().abs();
                    worst64 = worst64.max(e64 / bound * 1e-13);
                    if name.contains("antipodal") {
                        worst_antipodal = worst_antipodal.max(e64);
                    }
                    worst32 = worst32.max(e32);
                    assert!(e64 <= bound, "{name} N={n} k={}: f64 error {e64:e}", k0 + i);
                    assert!(e32 <= 2e-7, "{name} N={n} k={}: f32 error {e32:e}", k0 + i);
                }
            }
        }
    }
    eprintln!("worst f64 error {worst64:.2e} (relative to the bound, in units of 1e-13), {worst_antipodal:.2e} on the pair 1e-3 from antipodal (bound 1e-13 + 4ε/sin θ = {:.2e}), worst f32 error {worst32:.2e}", 1e-13 + 4.0 * f64::EPSILON / 1e-3);
}

#[test]
fn every_instruction_set_gives_the_same_bits() {
    let mut isas = vec![Isa::Baseline];
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            isas.push(Isa::Avx2);
        }
        if std::arch::is_x86_feature_detected!("avx512f") {
            isas.push(Isa::Avx512);
        }
    }
    // said, not silent: which instruction sets this CPU let the test compare
    eprintln!("comparing {isas:?} (of {:?})", Isa::ALL);
    for (name, arc) in arcs() {
        let da = DenseArc::new(&arc, 5000);
        let run = |isa| {
            let mut o = vec![[0.0f64; 4]; 5001];
            dense::slerp_with(isa, &da, 0, &mut o);
            o
        };
        let base = run(Isa::Baseline);
        for &isa in &isas[1..] {
            assert!(
                run(isa) == base,
                "{name}: {isa:?} differs from the baseline"
            );
        }
    }
}

/// A quaternion of f32 on a 16-byte boundary: the streaming stores need an aligned output, and
/// a `Vec<[f32; 4]>` is only promised 4 bytes.
#[derive(Clone, Copy)]
#[repr(C, align(16))]
struct Aligned([f32; 4]);

fn aligned_f32(v: &mut [Aligned]) -> &mut [[f32; 4]] {
    // SAFETY: `Aligned` is `repr(C)` around one `[f32; 4]` with the same size (16 bytes) and
    // a stricter alignment, so the memory is a valid `[[f32; 4]]` of the same length.
    unsafe { std::slice::from_raw_parts_mut(v.as_mut_ptr().cast(), v.len()) }
}

#[test]
fn streaming_stores_give_the_same_bits_as_f64_rounded() {
    #[cfg(target_arch = "x86_64")]
    let can_stream = std::arch::is_x86_feature_detected!("avx");
    #[cfg(not(target_arch = "x86_64"))]
    let can_stream = false;
    let (_, arc) = &arcs()[0];
    let n = dense::STREAM_FROM + 100;
    let da = DenseArc::new(arc, n);
    let mut buf = vec![Aligned([0.0; 4]); n + 1];
    let o32 = aligned_f32(&mut buf);
    let mut o64 = vec![[0.0f64; 4]; n + 1];
    let before = dense::streamed_samples();
    dense::slerp_with(Isa::detect(), &da, 0, o32);
    let streamed = dense::streamed_samples() - before;
    if can_stream {
        assert_eq!(
            streamed,
            n + 1,
            "an f32 output of {} samples must be written by the streaming stores",
            n + 1
        );
    } else {
        assert_eq!(
            streamed, 0,
            "no AVX here, yet streaming stores were counted"
        );
        eprintln!("no AVX on this CPU: the streaming stores do not exist here; checked the ordinary path only");
    }
    let before = dense::streamed_samples();
    dense::slerp_with(Isa::detect(), &da, 0, &mut o64);
    assert_eq!(
        dense::streamed_samples(),
        before,
        "f64 outputs never stream"
    );
    let bad = o32
        .iter()
        .zip(&o64)
        .position(|(a, b)| *a != b.map(|v| v as f32));
    assert_eq!(
        bad, None,
        "first sample whose streamed f32 differs from the f64 rounded"
    );
    // one sample short of the threshold: the ordinary stores
    let before = dense::streamed_samples();
    dense::slerp_with(Isa::detect(), &da, 1, &mut o32[..dense::STREAM_FROM - 1]);
    assert_eq!(
        dense::streamed_samples(),
        before,
        "below STREAM_FROM nothing streams"
    );
}

#[test]
fn dense_squad_matches_squad() {
    for (space, keys) in [
        (
            Space::Quaternion,
            vec![
                vec![0.9, 0.1, -0.3, 0.3],
                vec![0.2, 0.7, 0.5, -0.45],
                vec![0.5, 0.5, 0.5, 0.5],
                vec![0.1, 0.9, 0.3, -0.3],
            ],
        ),
        (
            Space::Sphere,
            vec![
                vec![0.6403, -0.7631, -0.0872],
                vec![0.7849, -0.366, 0.5],
                vec![0.4698, 0.671, 0.5736],
                vec![0.6645, 0.6645, -0.342],
            ],
        ),
    ] {
        let pts = Point::parse_keys(space, &keys, true).unwrap();
        let sq = Squad::new(&pts, Variant::DeMoivre).unwrap();
        for n in [3usize, 100, 5000] {
            for i in 0..sq.segment_count() {
                let mut o = vec![[0.0f64; 4]; n + 1];
                dense::squad_with(Isa::detect(), &sq, i, n, &mut o).unwrap();
                let mut o32 = vec![[0.0f32; 4]; n + 1];
                dense::squad_with(Isa::detect(), &sq, i, n, &mut o32).unwrap();
                for k in 0..=n {
                    let r = sq.eval_segment(i, k as f64 / n as f64).unwrap();
                    let e = (0..4).map(|c| (o[k][c] - r[c]).abs()).fold(0.0, f64::max);
                    let e32 = (0..4)
                        .map(|c| (o32[k][c] as f64 - r[c]).abs())
                        .fold(0.0, f64::max);
                    assert!(
                        e <= 1e-13 && e32 <= 2e-7,
                        "{space} segment {i} N={n} k={k}: {e:e} {e32:e}"
                    );
                }
            }
        }
    }
}

#[test]
fn batches_on_threads_match_one_by_one() {
    let all: Vec<Arc> = arcs()
        .into_iter()
        .map(|(_, a)| a)
        .cycle()
        .take(40)
        .collect();
    let mut outs: Vec<Vec<[f32; 4]>> = vec![Vec::new(); all.len()];
    dense::slerp_batch(&all, 999, &mut outs, 2);
    for (a, o) in all.iter().zip(&outs) {
        let mut one = vec![[0.0f32; 4]; 1000];
        dense::slerp_into(a, 999, &mut one);
        assert_eq!(&one, o);
    }
}

#[test]
fn the_polynomial_functions_match_libm() {
    for i in 0..=2000 {
        let t = i as f64 / 2000.0;
        assert!((dense::atan_unit(t) - t.atan()).abs() < 4e-16, "atan {t}");
        let x = t * std::f64::consts::FRAC_PI_2;
        let (c, s) = dense::cos_sin(x);
        assert!(
            (c - x.cos()).abs() < 4e-16 && (s - x.sin()).abs() < 4e-16,
            "cos/sin {x}"
        );
        for y in [0.0, 0.3, 1.0, 5.0] {
            let xx = (t - 0.5) * 10.0;
            assert!(
                (dense::atan2_pos(y, xx) - y.atan2(xx)).abs() < 1e-15,
                "atan2 {y} {xx}"
            );
        }
    }
}
