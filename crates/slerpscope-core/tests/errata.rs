//! The thesis's misprints that slerpscope corrects, one test each where no other test shows
//! the correction (ERRATA.md lists them all, with the tests elsewhere). Each test checks the
//! corrected reading against an independent computation and, where it means something, that
//! the printed reading fails.

use glam::DVec3;
use slerpscope_core::{
    lorentz_dot, sample_arc, Arc, Coords, Curve, Point, Quaternion, Space, SplitQuaternion, Squad,
    Variant,
};

fn max_diff(a: &Coords, b: &Coords) -> f64 {
    (0..4).map(|j| (a[j] - b[j]).abs()).fold(0.0, f64::max)
}

/// Tanım 1.1.6 prints `kj = −jk = i` (so `jk = −i`); Hamilton's rule is `jk = i`. Tanım 1.1.14
/// prints `kj = −jk = −i` (so `jk = i`); the split product (1.1.15) and the 2×2 matrix model
/// give `jk = −i`, `kj = i`.
#[test]
fn jk_is_i_for_hamilton_and_minus_i_for_split_quaternions() {
    let (i, j, k) = (
        Quaternion::new(0.0, 1.0, 0.0, 0.0),
        Quaternion::new(0.0, 0.0, 1.0, 0.0),
        Quaternion::new(0.0, 0.0, 0.0, 1.0),
    );
    assert_eq!(j * k, i);
    assert_eq!(k * j, -i);
    let (si, sj, sk) = (SplitQuaternion::I, SplitQuaternion::J, SplitQuaternion::K);
    assert_eq!(sj * sk, -si);
    assert_eq!(sk * sj, si);
    // the same in the matrix model, independent of the product formula
    let mm = |a: [[f64; 2]; 2], b: [[f64; 2]; 2]| {
        [0, 1].map(|r| [0, 1].map(|c| a[r][0] * b[0][c] + a[r][1] * b[1][c]))
    };
    assert_eq!(mm(sj.to_matrix2(), sk.to_matrix2()), (-si).to_matrix2());
}

/// Tanım 1.1.1 writes the Lorentz form with the third coordinate timelike; the split-quaternion
/// chapters (i² = −1, H₀² through (1,0,0)) need the first. slerpscope uses the first.
#[test]
fn the_first_coordinate_of_e13_is_timelike() {
    assert_eq!(lorentz_dot(DVec3::X, DVec3::X), -1.0);
    assert_eq!(lorentz_dot(DVec3::Z, DVec3::Z), 1.0);
    assert_eq!(
        SplitQuaternion::I * SplitQuaternion::I,
        -SplitQuaternion::IDENTITY
    );
    assert!(Point::new(Space::Hyperbolic, &[1.0, 0.0, 0.0]).is_ok());
    assert!(Point::new(Space::Hyperbolic, &[0.0, 0.0, 1.0]).is_err());
}

/// (2.16)/(3.17) drop the normalisation of `q_r = q₁ − c q₀` that (2.14)/(3.15) have: printed
/// as is, Gram–Schmidt slerp leaves the sphere; with it, it is (2.10).
#[test]
fn gram_schmidt_needs_the_normalised_tangent() {
    let th = 1.1f64;
    let (q0, q1) = ([1.0, 0.0, 0.0, 0.0], [th.cos(), th.sin(), 0.0, 0.0]);
    let arc = Arc::new(Space::Quaternion, q0, q1).unwrap();
    let n = 10;
    let mut gs = Vec::new();
    let mut sine = Vec::new();
    sample_arc(&arc, Variant::GramSchmidt, n, 0..n + 1, &mut gs);
    sample_arc(&arc, Variant::Sine, n, 0..n + 1, &mut sine);
    for k in 0..=n {
        assert!(max_diff(&gs[k], &sine[k]) < 1e-15, "{k}");
        // as printed: q₀ cos(k k_θ) + (q₁ − c q₀) sin(k k_θ)
        let a = k as f64 * th / n as f64;
        let printed = [a.cos() + 0.0, th.sin() * a.sin(), 0.0, 0.0];
        let norm = printed.iter().map(|v| v * v).sum::<f64>();
        if k > 0 {
            assert!((norm - 1.0).abs() > 1e-3, "{k}: {norm}");
        }
    }
}

/// (3.18) prints `k_θ = −cosh⁻¹(q₀·q₁)/k`: with the Lorentz product `⟨q₀,q₁⟩_L ≤ −1` that is
/// no real number, with the Euclidean one a step backwards. The step is `k_φ = φ/k` with
/// `cosh φ = −⟨q₀,q₁⟩_L`.
#[test]
fn the_mslerp_step_is_the_rapidity_over_k() {
    let phi = 1.7f64;
    let (q0, q1) = ([0.0, 1.0, 0.0, 0.0], [0.0, phi.cosh(), phi.sinh(), 0.0]);
    let l = -q0[1] * q1[1] + q0[2] * q1[2] + q0[3] * q1[3];
    assert!(l.acosh().is_nan());
    let arc = Arc::new(Space::Hyperbolic, q0, q1).unwrap();
    let n = 8;
    let mut out = Vec::new();
    sample_arc(&arc, Variant::GramSchmidt, n, 0..n + 1, &mut out);
    for (k, p) in out.iter().enumerate() {
        let a = k as f64 * (-l).acosh() / n as f64;
        let want = [0.0, a.cosh(), a.sinh(), 0.0];
        assert!(max_diff(p, &want) < 1e-14, "{k}: {p:?}");
    }
}

/// (2.24)/(3.24) print `cos(nθ) + i sin(nθ)` and `cosh(nφ) + j sinh(nφ)`, and (3.29) the base
/// `cosh φ + j sinh φ`; the powers are of the step: `Zⁿ = cosh(n k_φ) + j sinh(n k_φ)` with
/// `Z = cosh k_φ + j sinh k_φ` (and `cos(n k_θ) + i sin(n k_θ)`).
#[test]
fn de_moivre_takes_powers_of_the_step() {
    let (phi, n) = (2.0f64, 8usize);
    let k = phi / n as f64;
    // split-complex numbers a + jb, j² = +1
    let mul = |(a, b): (f64, f64), (c, d): (f64, f64)| (a * c + b * d, a * d + b * c);
    let z = (k.cosh(), k.sinh());
    let mut p = (1.0, 0.0);
    for m in 1..=n {
        p = mul(p, z);
        let want = ((m as f64 * k).cosh(), (m as f64 * k).sinh());
        assert!((p.0 - want.0).abs() < 1e-14 && (p.1 - want.1).abs() < 1e-14);
    }
    // the printed base (cosh φ + j sinh φ)^m reaches cosh(mφ), far past the key
    let printed = (1..=n).fold((1.0, 0.0), |p, _| mul(p, (phi.cosh(), phi.sinh())));
    assert!(printed.0 > 1e6);
    // and the De Moivre variant gives the step's powers on H₀² and S³
    let th = 1.2f64; // below π/2: no sign flip on S³
    for (space, q1, k) in [
        (Space::Hyperbolic, [0.0, phi.cosh(), 0.0, phi.sinh()], k),
        (
            Space::Quaternion,
            [th.cos(), 0.0, th.sin(), 0.0],
            th / n as f64,
        ),
    ] {
        let q0 = if space == Space::Hyperbolic {
            [0.0, 1.0, 0.0, 0.0]
        } else {
            [1.0, 0.0, 0.0, 0.0]
        };
        let arc = Arc::new(space, q0, q1).unwrap();
        let mut out = Vec::new();
        sample_arc(&arc, Variant::DeMoivre, n, 0..n + 1, &mut out);
        for (m, p) in out.iter().enumerate() {
            let a = m as f64 * k;
            let want = if space == Space::Hyperbolic {
                [0.0, a.cosh(), 0.0, a.sinh()]
            } else {
                [a.cos(), 0.0, a.sin(), 0.0]
            };
            assert!(max_diff(p, &want) < 1e-14, "{space} {m}: {p:?}");
        }
    }
}

/// Thesis l. 721–723 (the proof of (3.6)): `log(q₀⁻¹q₁)² = [0, hφw]² = [h²φ², 0]` carries a
/// stray `h`: `d²/dh² MSlerp = φ² MSlerp` with `c = φ²`, the same for every `h`.
#[test]
fn mslerp_second_derivative_is_phi_squared_for_every_h() {
    let phi = 1.3f64;
    let arc = Arc::new(
        Space::Hyperbolic,
        [0.0, 1.0, 0.0, 0.0],
        [0.0, phi.cosh(), 0.6 * phi.sinh(), 0.8 * phi.sinh()],
    )
    .unwrap();
    let d = 1e-4;
    for h in [0.1, 0.5, 0.9] {
        let (a, b, c) = (arc.eval(h - d), arc.eval(h), arc.eval(h + d));
        for j in 1..4 {
            let second = (a[j] - 2.0 * b[j] + c[j]) / (d * d);
            assert!((second - phi * phi * b[j]).abs() < 1e-5, "h={h}: {second}");
            if h != 1.0 && b[j].abs() > 0.1 {
                assert!((second - h * h * phi * phi * b[j]).abs() > 0.01);
            }
        }
    }
}

/// Teorem 3.1.6's proof says `cosh α ∈ [0, ∞)`; `cosh α ≥ 1`, and on H₀² the hyperbolic angle
/// between `q₀` and `q_½` has `cosh α = −⟨q₀, q_½⟩_L` (the Lorentz product itself is ≤ −1):
/// `cosh(φ/2)`.
#[test]
fn mslerp_half_way_is_half_the_rapidity() {
    for phi in [0.01f64, 1.0, 5.0] {
        let q0 = [0.0, 1.0, 0.0, 0.0];
        let arc = Arc::new(Space::Hyperbolic, q0, [0.0, phi.cosh(), 0.0, phi.sinh()]).unwrap();
        let m = arc.eval(0.5);
        let l = Space::Hyperbolic.form(&q0, &m);
        assert!(l <= -1.0);
        assert!((-l - (phi / 2.0).cosh()).abs() < 1e-14 * (phi / 2.0).cosh());
    }
}

/// Teorem 3.1.2 calls `v ↦ q v q⁻¹` for `q = cos φ + ε sin φ`, `ε` timelike, a "hiperbolik
/// dönme"; it is an ordinary rotation by `2φ` about `ε` (trace `1 + 2 cos 2φ`, bounded powers),
/// the boost being Teorem 3.1.1's spacelike case (trace `1 + 2 cosh 2φ`).
#[test]
fn a_timelike_axis_gives_an_ordinary_rotation() {
    let phi = 0.4f64;
    let q = SplitQuaternion::from_timelike_rotation(DVec3::X, 2.0 * phi).unwrap();
    let m = q.to_lorentz_matrix();
    let trace = m.x_axis.x + m.y_axis.y + m.z_axis.z;
    assert!((trace - (1.0 + 2.0 * (2.0 * phi).cos())).abs() < 1e-15);
    let v = DVec3::new(0.3, 1.0, -0.2);
    let mut w = v;
    for _ in 0..1000 {
        w = q.transform(w);
    }
    assert!((w.length() - v.length()).abs() < 1e-12 && (w.x - v.x).abs() < 1e-12);
    let b = SplitQuaternion::from_boost(DVec3::Z, 2.0 * phi).unwrap();
    let m = b.to_lorentz_matrix();
    let trace = m.x_axis.x + m.y_axis.y + m.z_axis.z;
    assert!((trace - (1.0 + 2.0 * (2.0 * phi).cosh())).abs() < 1e-14);
}

fn squad_s3() -> (Vec<Quaternion>, Squad) {
    let raw = [
        [1.0, 0.0, 0.0, 0.0],
        [0.8, 0.6, 0.0, 0.0],
        [0.6, 0.0, 0.8, 0.0],
        [0.0, 0.6, 0.0, 0.8],
    ];
    let pts: Vec<Point> = raw
        .iter()
        .map(|c| Point::new(Space::Quaternion, c).unwrap())
        .collect();
    let s = Squad::new(&pts, Variant::Definition).unwrap();
    let q = s
        .keys()
        .iter()
        .map(|c| Quaternion::from_array(*c))
        .collect();
    (q, s)
}

fn log_of(a: Quaternion, b: Quaternion) -> Quaternion {
    (a.inverse().unwrap() * b).log().unwrap()
}

/// The thesis prints the inner quadrangle points as `q_i exp(−(log(q_i, q_{i−1}⁻¹) +
/// log(q_i⁻¹, q_{i+1}))/4)`; they are Shoemake's `q_i exp(−(log(q_i⁻¹q_{i−1}) +
/// log(q_i⁻¹q_{i+1}))/4)`.
#[test]
fn the_inner_quadrangle_points_are_shoemakes() {
    let (q, s) = squad_s3();
    for i in 1..3 {
        let want = q[i] * ((log_of(q[i], q[i - 1]) + log_of(q[i], q[i + 1])) * -0.25).exp();
        assert!(
            max_diff(&s.inner_points()[i], &want.to_array()) < 1e-15,
            "s_{i}"
        );
        // the printed first log read literally, log(q_i q_{i−1}⁻¹), gives another point
        let printed = q[i]
            * (((q[i] * q[i - 1].inverse().unwrap()).log().unwrap() + log_of(q[i], q[i + 1]))
                * -0.25)
                .exp();
        assert!(max_diff(&s.inner_points()[i], &printed.to_array()) > 1e-2);
    }
}

/// `(3f(x) − 4f(x − d) + f(x − 2d))/(2d)` and its mirror: second-order one-sided derivatives.
fn one_sided(f: impl Fn(f64) -> Coords, x: f64, d: f64, left: bool) -> Coords {
    let s = if left { -1.0 } else { 1.0 };
    let (a, b, c) = (f(x), f(x + s * d), f(x + 2.0 * s * d));
    std::array::from_fn(|j| s * (-3.0 * a[j] + 4.0 * b[j] - c[j]) / (2.0 * d))
}

/// Thesis l. 989: the end derivative of segment i−1 is printed with `log(q_{i−1}⁻¹ s_i)`; it is
/// `q_i (log(q_{i−1}⁻¹ q_i) − 2 log(q_i⁻¹ s_i))`, equal to the start derivative of segment i,
/// `q_i (log(q_i⁻¹ q_{i+1}) + 2 log(q_i⁻¹ s_i))` — which is why squad is C¹.
#[test]
fn the_squad_derivative_at_a_key_uses_log_of_qi_inverse_si() {
    let (q, s) = squad_s3();
    let si = Quaternion::from_array(s.inner_points()[1]);
    let end = one_sided(|h| s.eval_segment(0, h).unwrap(), 1.0, 1e-4, true);
    let start = one_sided(|h| s.eval_segment(1, h).unwrap(), 0.0, 1e-4, false);
    let right = q[1] * (log_of(q[0], q[1]) - log_of(q[1], si) * 2.0);
    let right2 = q[1] * (log_of(q[1], q[2]) + log_of(q[1], si) * 2.0);
    let printed = q[1] * (log_of(q[0], q[1]) - log_of(q[0], si) * 2.0);
    assert!(
        max_diff(&end, &right.to_array()) < 1e-6,
        "{end:?} {right:?}"
    );
    assert!(
        max_diff(&start, &right2.to_array()) < 1e-6,
        "{start:?} {right2:?}"
    );
    assert!(max_diff(&end, &printed.to_array()) > 1e-2);
}

/// The thesis claims C² continuity for squad (l. 582) and MSquad (l. 951); it proves, and
/// squad achieves, C¹: the second derivative jumps at the keys.
#[test]
fn squad_is_c1_but_not_c2_at_the_keys() {
    let (_, s) = squad_s3();
    let d = 1e-3;
    let f0 = |h: f64| s.eval_segment(0, h).unwrap();
    let f1 = |h: f64| s.eval_segment(1, h).unwrap();
    let second = |f: &dyn Fn(f64) -> Coords, x: f64, sg: f64| -> Coords {
        let (a, b, c) = (f(x), f(x + sg * d), f(x + 2.0 * sg * d));
        std::array::from_fn(|j| (a[j] - 2.0 * b[j] + c[j]) / (d * d))
    };
    let left = second(&f0, 1.0, -1.0);
    let right = second(&f1, 0.0, 1.0);
    assert!(max_diff(&left, &right) > 0.1, "{left:?} {right:?}");
    let (l1, r1) = (
        one_sided(f0, 1.0, 1e-4, true),
        one_sided(f1, 0.0, 1e-4, false),
    );
    assert!(max_diff(&l1, &r1) < 1e-6);
}
