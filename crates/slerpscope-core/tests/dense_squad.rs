#![cfg(feature = "simd")]
//! Dense squad / MSquad (`dense::DenseSquad`) against the core's scalar squad
//! (`Curve::eval_segment`, the closed forms): every space, N from 2 to 10⁶, f64 within
//! `1e-13·max(1, |q|∞)` and f32 within `2e-7·max(1, |q|∞)`, every sample a valid point, the end
//! samples the keys, the same bits from every instruction set; hard regimes by proptest
//! (near-antipodal keys, tiny segments, keys at distance up to 6 on H₀² and split
//! quaternions, huge and tiny scales); and `sample` of a squad, which uses the kernel.

use proptest::prelude::*;
use slerpscope_core::dense::{self, DenseSquad, Isa, Precision};
use slerpscope_core::{sample, Coords, Curve, Point, SamplePlan, Space, Squad, Variant};

const F64_BOUND: f64 = 1e-13;
const F32_BOUND: f64 = 2e-7;

fn scale(r: &Coords) -> f64 {
    r.iter().fold(1.0f64, |m, v| m.max(v.abs()))
}

fn err<T: Copy + Into<f64>>(r: &Coords, q: &[T; 4]) -> f64 {
    (0..4)
        .map(|i| (q[i].into() - r[i]).abs())
        .fold(0.0, f64::max)
        / scale(r)
}

fn isas() -> Vec<Isa> {
    Isa::ALL
        .into_iter()
        .filter(|&i| i <= Isa::supported())
        .collect()
}

/// Samples `k` of a run of `n` to compare: all of them up to 4000, else a stride that hits
/// both ends, the piece boundaries' neighbourhoods and the middle.
fn picks(n: usize) -> Vec<usize> {
    if n <= 4000 {
        return (0..=n).collect();
    }
    let mut v: Vec<usize> = (0..=n).step_by(n / 1500).collect();
    for c in [0, n / 4, n / 2, 3 * n / 4, n] {
        v.extend(c.saturating_sub(20)..(c + 20).min(n + 1));
    }
    v
}

/// Checks one segment sampled `n` times with `isa`; returns (f64 error, f32 error).
fn check_segment(name: &str, sq: &Squad, seg: usize, n: usize, isa: Isa) -> (f64, f64) {
    let space = sq.space();
    let mut o64 = vec![[0.0f64; 4]; n + 1];
    let mut o32 = vec![[0.0f32; 4]; n + 1];
    dense::squad_with(isa, sq, seg, n, &mut o64).unwrap();
    dense::squad_with(isa, sq, seg, n, &mut o32).unwrap();
    // the ends are the keys themselves
    let arc = sq.key_arcs()[seg];
    assert_eq!(o64[0], arc.q0(), "{name} seg {seg} N={n}: first sample");
    assert_eq!(o64[n], arc.q1(), "{name} seg {seg} N={n}: last sample");
    assert_eq!(o32[n], arc.q1().map(|v| v as f32));
    // every f64 sample is a valid point of the space
    for (k, q) in o64.iter().enumerate() {
        if let Err(e) = space.check_sample(q) {
            panic!("{name} seg {seg} N={n} k={k}: {q:?} is not a valid point: {e:?}");
        }
    }
    let (mut w64, mut w32) = (0.0f64, 0.0f64);
    for k in picks(n) {
        let r = sq.eval_segment(seg, k as f64 / n as f64).unwrap();
        let (e64, e32) = (err(&r, &o64[k]), err(&r, &o32[k]));
        assert!(
            e64 <= F64_BOUND,
            "{name} seg {seg} N={n} k={k} {isa:?}: f64 error {e64:e}"
        );
        assert!(
            e32 <= F32_BOUND,
            "{name} seg {seg} N={n} k={k} {isa:?}: f32 error {e32:e}"
        );
        w64 = w64.max(e64);
        w32 = w32.max(e32);
    }
    (w64, w32)
}

fn squad(space: Space, keys: &[Vec<f64>]) -> Squad {
    Squad::new(
        &Point::parse_keys(space, keys, true).unwrap(),
        Variant::DeMoivre,
    )
    .unwrap()
}

fn hyperbolic(r: f64, t: f64) -> Vec<f64> {
    vec![r.cosh(), r.sinh() * t.cos(), r.sinh() * t.sin()]
}

/// A unit split quaternion `(cosh b (cos a, sin a), sinh b (cos t, sin t))`.
fn split(a: f64, b: f64, t: f64) -> Vec<f64> {
    let (ch, sh) = (b.cosh(), b.sinh());
    vec![ch * a.cos(), ch * a.sin(), sh * t.cos(), sh * t.sin()]
}

fn de_sitter(x: f64, b: f64) -> Vec<f64> {
    let r = (1.0f64 + x * x).sqrt();
    vec![x, r * b.cos(), r * b.sin()]
}

fn cases() -> Vec<(&'static str, Squad)> {
    vec![
        (
            "S³",
            squad(
                Space::Quaternion,
                &[
                    vec![0.9, 0.1, -0.3, 0.3],
                    vec![0.2, 0.7, 0.5, -0.45],
                    vec![0.5, 0.5, 0.5, 0.5],
                    vec![0.1, 0.9, 0.3, -0.3],
                ],
            ),
        ),
        (
            "S²",
            squad(
                Space::Sphere,
                &[
                    vec![0.6403, -0.7631, -0.0872],
                    vec![0.7849, -0.366, 0.5],
                    vec![0.4698, 0.671, 0.5736],
                    vec![0.6645, 0.6645, -0.342],
                ],
            ),
        ),
        (
            "H₀²",
            squad(
                Space::Hyperbolic,
                &[
                    hyperbolic(1.0, -0.75),
                    hyperbolic(0.55, 0.2),
                    hyperbolic(1.1, 0.95),
                    hyperbolic(0.85, 1.9),
                ],
            ),
        ),
        (
            "H₀² at distance 2",
            squad(
                Space::Hyperbolic,
                &[
                    hyperbolic(2.0, 0.0),
                    hyperbolic(2.0, 2.0),
                    hyperbolic(2.0, 4.0),
                    hyperbolic(2.0, 5.5),
                ],
            ),
        ),
        (
            "split",
            squad(
                Space::Split,
                &[
                    split(0.1, 0.3, 0.2),
                    split(0.5, 0.8, 1.0),
                    split(0.9, 0.4, 2.0),
                    split(1.2, 1.0, 2.5),
                ],
            ),
        ),
        (
            "S₁²",
            squad(
                Space::Lorentzian,
                &[
                    de_sitter(0.0, 0.0),
                    de_sitter(0.3, 0.8),
                    de_sitter(0.5, 1.5),
                    de_sitter(0.2, 2.4),
                ],
            ),
        ),
    ]
}

#[test]
fn dense_squad_is_within_its_bounds_on_every_space_for_n_from_2_to_1e6() {
    let isa = Isa::detect();
    for (name, sq) in cases() {
        let (mut w64, mut w32) = (0.0f64, 0.0f64);
        for n in [2usize, 3, 10, 79, 80, 100, 1000, 4096, 10_000, 100_000] {
            for seg in 0..sq.segment_count() {
                let (a, b) = check_segment(name, &sq, seg, n, isa);
                w64 = w64.max(a);
                w32 = w32.max(b);
            }
        }
        let (a, b) = check_segment(name, &sq, 1, 1_000_000, isa);
        eprintln!(
            "{name}: worst f64 {:.1e}, f32 {:.1e}",
            w64.max(a),
            w32.max(b)
        );
    }
}

#[test]
fn the_polynomial_pieces_are_what_is_measured() {
    // the well-conditioned cases are fitted (one piece or a few), not evaluated exactly, so
    // the accuracy test above measures the polynomial path
    for (name, sq) in cases() {
        for seg in 0..sq.segment_count() {
            for p in [Precision::F64, Precision::F32] {
                let ds = DenseSquad::new(&sq, seg, 10_000, p);
                assert!(
                    !ds.is_exact() && (1..=8).contains(&ds.pieces()),
                    "{name} seg {seg} {p:?}: exact {} with {} pieces",
                    ds.is_exact(),
                    ds.pieces()
                );
            }
        }
    }
    // short runs are evaluated exactly
    let (_, sq) = &cases()[0];
    assert!(DenseSquad::new(sq, 0, 10, Precision::F64).is_exact());
}

#[test]
fn every_instruction_set_gives_the_same_bits() {
    for (name, sq) in cases() {
        let run = |isa| {
            let mut o = vec![[0.0f64; 4]; 5001];
            let mut o32 = vec![[0.0f32; 4]; 5001];
            dense::squad_with(isa, &sq, 1, 5000, &mut o).unwrap();
            dense::squad_with(isa, &sq, 1, 5000, &mut o32).unwrap();
            (o, o32)
        };
        let base = run(Isa::Baseline);
        for isa in isas().into_iter().skip(1) {
            assert!(
                run(isa) == base,
                "{name}: {isa:?} differs from the baseline"
            );
        }
    }
}

#[test]
fn runs_that_start_inside_the_segment_match_the_whole() {
    let (_, sq) = &cases()[0];
    let n = 7000;
    let ds = DenseSquad::new(sq, 1, n, Precision::F64);
    let mut whole = vec![[0.0f64; 4]; n + 1];
    ds.sample_with(Isa::detect(), 0, &mut whole).unwrap();
    for (k0, len) in [(1, 100), (3333, 17), (n - 500, 501)] {
        let mut part = vec![[0.0f64; 4]; len];
        ds.sample_with(Isa::detect(), k0, &mut part).unwrap();
        assert_eq!(&part[..], &whole[k0..k0 + len], "from k0 = {k0}");
    }
}

#[test]
fn sampling_a_squad_uses_the_kernel_within_the_bound() {
    for (name, sq) in cases() {
        let (t, pts) =
            sample(&sq, &SamplePlan::uniform(sq.segment_count(), 3000).unwrap()).unwrap();
        for (tk, p) in t.iter().zip(&pts) {
            let r = sq.eval(*tk).unwrap();
            assert!(err(&r, p) <= F64_BOUND, "{name} t={tk}: {:e}", err(&r, p));
        }
        // the ends of the segments are the keys
        for (i, key) in sq.keys().iter().enumerate() {
            assert_eq!(&pts[i * 3000], key, "{name}: key {i}");
        }
    }
}

/// Keys in the hard regimes; `None` where squad itself refuses them.
fn hard_squad(space: Space, keys: Vec<Vec<f64>>) -> Option<Squad> {
    let pts = Point::parse_keys(space, &keys, true).ok()?;
    Squad::new(&pts, Variant::DeMoivre).ok()
}

fn check_all(sq: &Squad, n: usize) -> std::result::Result<(), TestCaseError> {
    for seg in 0..sq.segment_count() {
        let mut o64 = vec![[0.0f64; 4]; n + 1];
        let mut o32 = vec![[0.0f32; 4]; n + 1];
        let r64 = dense::squad_with(Isa::detect(), sq, seg, n, &mut o64);
        let r32 = dense::squad_with(Isa::detect(), sq, seg, n, &mut o32);
        // where the definition refuses a sample, so does the kernel
        let exact: Vec<_> = picks(n)
            .into_iter()
            .map(|k| (k, sq.eval_segment(seg, k as f64 / n as f64)))
            .collect();
        if exact.iter().any(|(_, r)| r.is_err()) {
            prop_assert!(r64.is_err() || r32.is_err() || n < 2);
            continue;
        }
        prop_assert!(r64.is_ok() && r32.is_ok());
        prop_assert_eq!(o64[n], sq.key_arcs()[seg].q1());
        for (k, r) in exact {
            let r = r.unwrap();
            prop_assert!(
                sq.space().check_sample(&o64[k]).is_ok(),
                "k={} {:?}",
                k,
                o64[k]
            );
            let (e64, e32) = (err(&r, &o64[k]), err(&r, &o32[k]));
            prop_assert!(
                e64 <= F64_BOUND,
                "seg {} N={} k={}: f64 {:e}",
                seg,
                n,
                k,
                e64
            );
            prop_assert!(
                e32 <= F32_BOUND,
                "seg {} N={} k={}: f32 {:e}",
                seg,
                n,
                k,
                e32
            );
        }
    }
    Ok(())
}

fn unit4(v: [f64; 4]) -> Vec<f64> {
    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    v.iter().map(|x| x / n).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Consecutive keys up to 1e-3 from antipodal (after the sign fix: rotations by nearly π).
    #[test]
    fn near_antipodal_keys(
        a in prop::array::uniform4(-1.0f64..1.0),
        gap in 1e-3f64..0.5,
        axis in prop::array::uniform3(-1.0f64..1.0),
        n in 200usize..3000,
    ) {
        let q0 = unit4(a);
        prop_assume!(q0.iter().all(|v| v.is_finite()));
        let ax = unit4([0.0, axis[0], axis[1], axis[2]]);
        prop_assume!(ax.iter().all(|v| v.is_finite()));
        // rotate by an angle π − gap about ax (left multiplication by a unit quaternion)
        let (c, s) = ((std::f64::consts::FRAC_PI_2 - gap / 2.0).cos(), (std::f64::consts::FRAC_PI_2 - gap / 2.0).sin());
        let mul = |p: &[f64], q: &[f64]| vec![
            p[0]*q[0] - p[1]*q[1] - p[2]*q[2] - p[3]*q[3],
            p[0]*q[1] + p[1]*q[0] + p[2]*q[3] - p[3]*q[2],
            p[0]*q[2] - p[1]*q[3] + p[2]*q[0] + p[3]*q[1],
            p[0]*q[3] + p[1]*q[2] - p[2]*q[1] + p[3]*q[0],
        ];
        let r = vec![c, s * ax[1], s * ax[2], s * ax[3]];
        let q1 = mul(&r, &q0);
        let q2 = mul(&r, &q1);
        let q3 = mul(&r, &q2);
        if let Some(sq) = hard_squad(Space::Quaternion, vec![q0.clone(), q1, q2, q3]) {
            check_all(&sq, n)?;
        }
        // the same on S²: points near antipodal on a great circle
        let p = |t: f64| vec![t.cos() * ax[1] - t.sin() * ax[2], t.sin() * ax[1] + t.cos() * ax[2], ax[3]];
        let step = std::f64::consts::PI - gap;
        if let Some(sq) = hard_squad(Space::Sphere, vec![p(0.0), p(step), p(2.0 * step), p(3.0 * step)].into_iter().map(|v| unit4([0.0, v[0], v[1], v[2]])[1..].to_vec()).collect()) {
            check_all(&sq, n)?;
        }
    }

    /// Segments of about 1e-8 rad (and keys that differ in the last bits).
    #[test]
    fn tiny_segments(
        a in prop::array::uniform4(-1.0f64..1.0),
        d in prop::array::uniform4(-1.0f64..1.0),
        size in 1e-9f64..1e-7,
        n in 2usize..3000,
    ) {
        let q0 = unit4(a);
        prop_assume!(q0.iter().all(|v| v.is_finite()));
        let key = |i: f64| unit4(std::array::from_fn(|c| q0[c] + size * i * d[c] + size * i * i * 0.3 * d[(c + 1) % 4]));
        if let Some(sq) = hard_squad(Space::Quaternion, vec![key(0.0), key(1.0), key(2.0), key(3.0)]) {
            check_all(&sq, n)?;
        }
    }

    /// Keys far from the origin on H₀² and split quaternions (distance / rapidity up to 6).
    #[test]
    fn keys_far_from_the_origin(
        r in prop::array::uniform4(0.0f64..6.0),
        t in prop::array::uniform4(-3.0f64..3.0),
        a in prop::array::uniform4(-3.0f64..3.0),
        n in 100usize..3000,
    ) {
        let h: Vec<Vec<f64>> = (0..4).map(|i| hyperbolic(r[i], t[i])).collect();
        if let Some(sq) = hard_squad(Space::Hyperbolic, h) {
            check_all(&sq, n)?;
        }
        let s: Vec<Vec<f64>> = (0..4).map(|i| split(a[i], r[i], t[i])).collect();
        if let Some(sq) = hard_squad(Space::Split, s) {
            check_all(&sq, n)?;
        }
    }

    /// Split quaternions of huge scale (rapidity up to 14, coordinates ~6e5: evaluated
    /// exactly beyond `dense::FAR`) and of tiny boosts (within 1e-6 of the rotations).
    #[test]
    fn split_quaternions_of_huge_and_tiny_scale(
        b in prop::array::uniform4(0.0f64..1.0),
        a in prop::array::uniform4(-3.0f64..3.0),
        t in prop::array::uniform4(-3.0f64..3.0),
        huge in prop::bool::ANY,
        n in 100usize..2000,
    ) {
        let k = if huge { 14.0 } else { 1e-6 };
        let s: Vec<Vec<f64>> = (0..4).map(|i| split(a[i], k * b[i], t[i])).collect();
        if let Some(sq) = hard_squad(Space::Split, s) {
            check_all(&sq, n)?;
        }
    }
}
