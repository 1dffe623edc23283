//! The algebras and curves against independent models: split quaternions as real
//! 2×2 matrices, Hamilton quaternions as real 4×4 left-multiplication matrices and
//! glam's `DQuat`, matrix exponentials by scaling and squaring, and closed forms of the
//! geodesics (great circles, hyperbolas in the plane of the keys).

use glam::{DQuat, DVec3};
use slerpscope_core::sample;
use slerpscope_core::{
    build_curve, Method, Point, Quaternion, SamplePlan, Space, SplitQuaternion, Variant,
};

type M2 = [[f64; 2]; 2];

fn m2_mul(a: M2, b: M2) -> M2 {
    let mut c = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    c
}

fn m2_add(a: M2, b: M2, s: f64) -> M2 {
    [
        [a[0][0] + s * b[0][0], a[0][1] + s * b[0][1]],
        [a[1][0] + s * b[1][0], a[1][1] + s * b[1][1]],
    ]
}

/// 1 ↦ I, i ↦ [[0,1],[−1,0]], j ↦ [[1,0],[0,−1]], k ↦ [[0,−1],[−1,0]].
fn split_matrix(q: SplitQuaternion) -> M2 {
    [[q.w + q.y, q.x - q.z], [-q.x - q.z, q.w - q.y]]
}

fn m2_det(a: M2) -> f64 {
    a[0][0] * a[1][1] - a[0][1] * a[1][0]
}

fn m2_inv(a: M2) -> M2 {
    let d = m2_det(a);
    [[a[1][1] / d, -a[0][1] / d], [-a[1][0] / d, a[0][0] / d]]
}

/// Matrix exponential: Taylor series after scaling by 2^-s, then squaring.
fn m2_exp(a: M2) -> M2 {
    let norm = a.iter().flatten().map(|v| v.abs()).sum::<f64>();
    let s = (norm.max(1.0).log2().ceil() as i32 + 4).max(0);
    let scale = 0.5f64.powi(s);
    let a = [
        [a[0][0] * scale, a[0][1] * scale],
        [a[1][0] * scale, a[1][1] * scale],
    ];
    let mut term = [[1.0, 0.0], [0.0, 1.0]];
    let mut sum = term;
    for k in 1..30 {
        term = m2_mul(term, a);
        term = [
            [term[0][0] / k as f64, term[0][1] / k as f64],
            [term[1][0] / k as f64, term[1][1] / k as f64],
        ];
        sum = m2_add(sum, term, 1.0);
    }
    for _ in 0..s {
        sum = m2_mul(sum, sum);
    }
    sum
}

fn m2_close(a: M2, b: M2, tol: f64) -> bool {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .all(|(x, y)| (x - y).abs() <= tol)
}

type M4 = [[f64; 4]; 4];

/// The matrix of p ↦ q p on R⁴ = (w,x,y,z).
fn left_matrix(q: Quaternion) -> M4 {
    let (w, x, y, z) = (q.w, q.x, q.y, q.z);
    [[w, -x, -y, -z], [x, w, -z, y], [y, z, w, -x], [z, -y, x, w]]
}

fn m4_mul(a: &M4, b: &M4) -> M4 {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn m4_exp(a: &M4) -> M4 {
    let norm = a.iter().flatten().map(|v| v.abs()).sum::<f64>();
    let s = (norm.max(1.0).log2().ceil() as i32 + 4).max(0);
    let scale = 0.5f64.powi(s);
    let a: M4 = a.map(|r| r.map(|v| v * scale));
    let mut term: M4 = [[0.0; 4]; 4];
    for (i, r) in term.iter_mut().enumerate() {
        r[i] = 1.0;
    }
    let mut sum = term;
    for k in 1..30 {
        term = m4_mul(&term, &a).map(|r| r.map(|v| v / k as f64));
        for i in 0..4 {
            for j in 0..4 {
                sum[i][j] += term[i][j];
            }
        }
    }
    for _ in 0..s {
        sum = m4_mul(&sum, &sum);
    }
    sum
}

fn samples_split() -> Vec<SplitQuaternion> {
    vec![
        SplitQuaternion::new(0.9, -0.3, 0.4, 0.2),
        SplitQuaternion::new(1.5, 0.2, 1.0, -0.6),
        SplitQuaternion::new(-0.2, 1.3, 0.1, 0.7),
        SplitQuaternion::new(1.0, 0.5, 0.5, 0.0),
        SplitQuaternion::new(0.0, 0.3, -2.0, 1.1),
    ]
}

#[test]
fn split_product_norm_and_exp_match_the_matrix_model() {
    let qs = samples_split();
    for &a in &qs {
        assert!((a.norm() - m2_det(split_matrix(a))).abs() < 1e-14);
        for &b in &qs {
            assert!(m2_close(
                split_matrix(a * b),
                m2_mul(split_matrix(a), split_matrix(b)),
                1e-14
            ));
        }
        // exp of the vector part alone (every regime) and of the whole
        for q in [a, SplitQuaternion::from_scalar_vector(0.0, a.vector())] {
            assert!(
                m2_close(split_matrix(q.exp()), m2_exp(split_matrix(q)), 1e-12),
                "exp {q:?}"
            );
        }
        if a.norm() > 0.0 {
            assert!(m2_close(
                split_matrix(a.inverse().unwrap()),
                m2_inv(split_matrix(a)),
                1e-13
            ));
            if let Ok(l) = a.log() {
                assert!(
                    m2_close(m2_exp(split_matrix(l)), split_matrix(a), 1e-12),
                    "log {a:?}"
                );
            }
        }
    }
}

#[test]
fn hamilton_product_and_exp_match_matrices_and_glam() {
    let qs = [
        Quaternion::new(0.3, -0.2, 0.9, 0.1),
        Quaternion::new(-1.5, 0.4, 0.2, -0.7),
        Quaternion::new(0.0, 2.0, -1.0, 0.5),
    ];
    for &a in &qs {
        for &b in &qs {
            let g: Quaternion = (DQuat::from(a) * DQuat::from(b)).into();
            assert!((a * b - g).norm() < 1e-14);
            let m = m4_mul(&left_matrix(a), &left_matrix(b));
            assert!(m
                .iter()
                .flatten()
                .zip(left_matrix(a * b).iter().flatten())
                .all(|(x, y)| (x - y).abs() < 1e-14));
        }
        let e = m4_exp(&left_matrix(a));
        assert!(e
            .iter()
            .flatten()
            .zip(left_matrix(a.exp()).iter().flatten())
            .all(|(x, y)| (x - y).abs() < 1e-12));
        let l = a.log().unwrap();
        assert!((l.exp() - a).norm() < 1e-14);
    }
}

fn curve_points(space: Space, keys: &[Vec<f64>], variant: Variant, n: usize) -> Vec<[f64; 4]> {
    let keys = Point::parse_keys(space, keys, true).unwrap();
    let c = build_curve(Method::Slerp, &keys, variant).unwrap();
    sample(&c, &SamplePlan::uniform(keys.len() - 1, n).unwrap())
        .unwrap()
        .1
}

#[test]
fn mslerp_is_a_one_parameter_subgroup_in_the_matrix_model() {
    // (q₀⁻¹ q(1/4))⁴ = q₀⁻¹ q₁ and (q₀⁻¹ q(1/4))² = q₀⁻¹ q(1/2), with 2×2 matrices.
    let pairs = [
        (
            SplitQuaternion::from_boost(DVec3::new(0.2, 1.0, 0.3), 1.2).unwrap(),
            SplitQuaternion::from_timelike_rotation(DVec3::new(1.0, 0.1, -0.2), 2.0).unwrap(),
        ),
        (
            SplitQuaternion::IDENTITY,
            SplitQuaternion::from_boost(DVec3::new(0.0, 0.6, 0.8), 5.0).unwrap(),
        ),
        (
            SplitQuaternion::from_timelike_rotation(DVec3::X, 0.4).unwrap(),
            SplitQuaternion::from_timelike_rotation(DVec3::X, 0.4).unwrap()
                * SplitQuaternion::new(1.0, 0.7, 0.7, 0.0),
        ),
    ];
    for (a, b) in pairs {
        for v in Variant::ALL {
            let p = curve_points(
                Space::Split,
                &[a.to_array().to_vec(), b.to_array().to_vec()],
                v,
                4,
            );
            let m0 = m2_inv(split_matrix(SplitQuaternion::from_array(p[0])));
            let x = m2_mul(m0, split_matrix(SplitQuaternion::from_array(p[1])));
            let x2 = m2_mul(x, x);
            let half = m2_mul(m0, split_matrix(SplitQuaternion::from_array(p[2])));
            let whole = m2_mul(m0, split_matrix(SplitQuaternion::from_array(p[4])));
            let scale = whole.iter().flatten().map(|v| v.abs()).fold(1.0, f64::max);
            assert!(m2_close(x2, half, 1e-12 * scale), "{v} {a:?} {b:?}");
            assert!(m2_close(m2_mul(x2, x2), whole, 1e-12 * scale), "{v}");
        }
    }
}

#[test]
fn slerp_on_s3_is_a_one_parameter_subgroup_with_glam() {
    let a = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 0.5).normalize(), 0.7);
    let b = DQuat::from_axis_angle(DVec3::new(-0.3, 0.1, 1.0).normalize(), 2.9);
    let qa: Quaternion = a.into();
    let qb: Quaternion = b.into();
    for v in Variant::ALL {
        let p = curve_points(
            Space::Quaternion,
            &[qa.to_array().to_vec(), qb.to_array().to_vec()],
            v,
            4,
        );
        let x = DQuat::from(Quaternion::from_array(p[0])).inverse()
            * DQuat::from(Quaternion::from_array(p[1]));
        let whole = DQuat::from(Quaternion::from_array(p[0])).inverse()
            * DQuat::from(Quaternion::from_array(p[4]));
        let x4 = x * x * x * x;
        assert!((x4 - whole).length() < 1e-13, "{v}");
        // glam's own slerp (shortest path) agrees
        for (k, q) in p.iter().enumerate() {
            let g = a.slerp(b, k as f64 / 4.0);
            let q = DQuat::from(Quaternion::from_array(*q));
            assert!(
                (g - q).length() < 1e-12 || (g + q).length() < 1e-12,
                "{v} {k}"
            );
        }
    }
}

#[test]
fn mslerp_on_h2_is_the_hyperbola_in_the_plane_of_the_keys() {
    // Closed form: q(h) = (sinh((1−h)φ) p₀ + sinh(hφ) p₁)/sinh φ, cosh φ = −⟨p₀,p₁⟩_L, and
    // the distance from p₀ grows as hφ (constant speed, 3.6).
    let r0 = 0.4f64;
    let p0 = [r0.cosh(), r0.sinh() * 0.6, r0.sinh() * 0.8];
    let r1 = 2.5f64;
    let p1 = [r1.cosh(), r1.sinh() * -0.28, r1.sinh() * 0.96];
    let lor = |a: &[f64], b: &[f64]| -a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let phi = (-lor(&p0, &p1)).acosh();
    for v in Variant::ALL {
        let pts = curve_points(Space::Hyperbolic, &[p0.to_vec(), p1.to_vec()], v, 10);
        for (k, p) in pts.iter().enumerate() {
            let h = k as f64 / 10.0;
            let q = &p[1..];
            for c in 0..3 {
                let want = ((1.0 - h) * phi).sinh() / phi.sinh() * p0[c]
                    + (h * phi).sinh() / phi.sinh() * p1[c];
                assert!(
                    (q[c] - want).abs() < 1e-12 * want.abs().max(1.0),
                    "{v} {k} {c}"
                );
            }
            assert!(((-lor(&p0, q)).max(1.0).acosh() - h * phi).abs() < 1e-7);
        }
    }
}

#[test]
fn slerp_on_s2_is_the_great_circle_at_constant_speed() {
    let p0 = [0.0f64, 0.6, 0.8];
    let p1 = [-0.48, 0.64, -0.6];
    let theta = (p0[0] * p1[0] + p0[1] * p1[1] + p0[2] * p1[2]).acos();
    for v in Variant::ALL {
        let pts = curve_points(Space::Sphere, &[p0.to_vec(), p1.to_vec()], v, 16);
        for (k, p) in pts.iter().enumerate() {
            let h = k as f64 / 16.0;
            let q = &p[1..];
            let a = (p0[0] * q[0] + p0[1] * q[1] + p0[2] * q[2])
                .clamp(-1.0, 1.0)
                .acos();
            assert!((a - h * theta).abs() < 1e-7, "{v}: angle {a} at h={h}");
            // in the plane of the keys: det(p0, p1, q) = 0
            let det = p0[0] * (p1[1] * q[2] - p1[2] * q[1]) - p0[1] * (p1[0] * q[2] - p1[2] * q[0])
                + p0[2] * (p1[0] * q[1] - p1[1] * q[0]);
            assert!(det.abs() < 1e-14);
        }
    }
}

#[test]
fn de_sitter_geodesics_in_three_regimes_match_closed_forms() {
    let lor = |a: &[f64], b: &[f64]| -a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let p0 = [0.0, 1.0, 0.0];
    // spacelike: a great ellipse, (0, cos a, sin a)
    let pts = curve_points(
        Space::Lorentzian,
        &[p0.to_vec(), vec![0.0, 0.0, 1.0]],
        Variant::Sine,
        4,
    );
    let a = std::f64::consts::FRAC_PI_8;
    assert!((pts[1][2] - a.cos()).abs() < 1e-15 && (pts[1][3] - a.sin()).abs() < 1e-15);
    // timelike: (sinh r, cosh r, 0)
    let r = 1.3f64;
    let pts = curve_points(
        Space::Lorentzian,
        &[p0.to_vec(), vec![r.sinh(), r.cosh(), 0.0]],
        Variant::FastDeMoivre,
        4,
    );
    let s = r / 4.0;
    assert!((pts[1][1] - s.sinh()).abs() < 1e-15 && (pts[1][2] - s.cosh()).abs() < 1e-15);
    // null: the straight line p0 + h (1, 0, 1) lies on S₁²
    let pts = curve_points(
        Space::Lorentzian,
        &[p0.to_vec(), vec![2.0, 1.0, 2.0]],
        Variant::DeMoivre,
        4,
    );
    for (k, p) in pts.iter().enumerate() {
        let h = k as f64 / 4.0;
        assert!(
            (p[1] - 2.0 * h).abs() < 1e-15
                && (p[2] - 1.0).abs() < 1e-15
                && (p[3] - 2.0 * h).abs() < 1e-15
        );
        assert!((lor(&p[1..], &p[1..]) - 1.0).abs() < 1e-14);
    }
}

/// Both algebras have the one operator set (defined once for the two): componentwise sums,
/// negation, scaling and conversion, and each its own product.
#[test]
fn both_algebras_share_one_operator_set() {
    use slerpscope_core::{Quaternion, SplitQuaternion};
    use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};
    fn check<T>(a: [f64; 4], b: [f64; 4]) -> ([f64; 4], [f64; 4])
    where
        T: Copy
            + Add<Output = T>
            + Sub<Output = T>
            + Neg<Output = T>
            + Mul<Output = T>
            + Mul<f64, Output = T>
            + Div<f64, Output = T>
            + AddAssign
            + SubAssign
            + MulAssign
            + MulAssign<f64>
            + DivAssign<f64>
            + From<[f64; 4]>
            + Into<[f64; 4]>,
        f64: Mul<T, Output = T>,
    {
        let (p, q) = (T::from(a), T::from(b));
        let mut r = p;
        r += q;
        r -= q * 2.0;
        r *= 3.0;
        r /= 2.0;
        // (p + q − 2q)·3/2 = 1.5 (p − q), and as sums of terms
        let s: [f64; 4] = (2.0 * (-(q - p)) * 0.75 + p / 4.0 - p / 4.0).into();
        (r.into(), s)
    }
    let (a, b) = ([1.0, 2.0, -3.0, 0.5], [0.25, -1.0, 4.0, 2.0]);
    let want = [0, 1, 2, 3].map(|i| 1.5 * (a[i] - b[i]));
    for (r, s) in [check::<Quaternion>(a, b), check::<SplitQuaternion>(a, b)] {
        assert_eq!(r, want);
        assert_eq!(s, want);
    }
    // the products differ: i·i = −1 in both, j·j = −1 for quaternions and +1 for split ones
    let j = [0.0, 0.0, 1.0, 0.0];
    let qj: [f64; 4] = (Quaternion::from(j) * Quaternion::from(j)).into();
    let sj: [f64; 4] = (SplitQuaternion::from(j) * SplitQuaternion::from(j)).into();
    assert_eq!((qj[0], sj[0]), (-1.0, 1.0));
}
