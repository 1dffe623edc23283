//! Split quaternions H′ (thesis ch. 1.1 and 3): `i² = −1`, `j² = k² = +1`,
//! `ij = k = −ji`, `jk = −i`, `kj = +i`, `ki = j = −ik` (Tanım 1.1.14 prints
//! `kj = −jk = −i`; the product formula (1.1.15) gives the signs used here).
//!
//! A faithful real 2×2 matrix model: `1 ↦ I`, `i ↦ [[0,1],[−1,0]]`, `j ↦ [[1,0],[0,−1]]`,
//! `k ↦ [[0,−1],[−1,0]]`; `N(q)` is the determinant. The unit timelike split quaternions
//! (`N = 1`) form a group isomorphic to SL(2,R) that acts on E₁³ by Lorentz rotations.

use crate::error::{AlgebraError, Result};
use crate::minkowski::{lorentz_cross, lorentz_dot, Character};
use crate::num::{asinhc, cos_sq, sinc_sq};
use glam::{DMat3, DVec3};
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A split quaternion `w + x i + y j + z k` in f64; the vector part lives in E₁³ with the
/// timelike first coordinate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SplitQuaternion {
    pub w: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// The polar form of a unit timelike split quaternion (Tanım 1.1.20), `q = sign·(…)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Polar {
    /// `q = ±1` (the vector part is zero).
    Real { sign: f64 },
    /// Vector part timelike: `q = ±(cos φ + ε sin φ)`, `ε² = −1`; `v ↦ q v q⁻¹` is a rotation
    /// by `2φ` about the timelike axis `ε` (Thm 3.1.2). `sign` is `+1` when `w ≥ 0`.
    Elliptic { sign: f64, angle: f64, axis: DVec3 },
    /// Vector part lightlike: `q = ±(1 + ν)`, `ν² = 0`, `exp ν = 1 + ν`.
    Parabolic { sign: f64, nilpotent: DVec3 },
    /// Vector part spacelike: `q = ±(cosh φ + ε sinh φ)`, `ε² = +1`; `v ↦ q v q⁻¹` is a
    /// hyperbolic rotation (boost) by `2φ` about the spacelike axis `ε` (Thm 3.1.1).
    Hyperbolic {
        sign: f64,
        rapidity: f64,
        axis: DVec3,
    },
}

impl SplitQuaternion {
    /// The identity `1`.
    pub const IDENTITY: Self = Self::new(1.0, 0.0, 0.0, 0.0);
    /// `0`.
    pub const ZERO: Self = Self::new(0.0, 0.0, 0.0, 0.0);
    /// The unit `i` (`i² = −1`, the timelike direction of E₁³).
    pub const I: Self = Self::new(0.0, 1.0, 0.0, 0.0);
    /// The unit `j` (`j² = +1`).
    pub const J: Self = Self::new(0.0, 0.0, 1.0, 0.0);
    /// The unit `k = ij` (`k² = +1`).
    pub const K: Self = Self::new(0.0, 0.0, 0.0, 1.0);

    /// `w + x i + y j + z k`.
    pub const fn new(w: f64, x: f64, y: f64, z: f64) -> Self {
        Self { w, x, y, z }
    }

    /// From `[w, x, y, z]`.
    pub const fn from_array(a: [f64; 4]) -> Self {
        Self::new(a[0], a[1], a[2], a[3])
    }

    /// As `[w, x, y, z]`.
    pub const fn to_array(self) -> [f64; 4] {
        [self.w, self.x, self.y, self.z]
    }

    /// `S + V`.
    pub fn from_scalar_vector(s: f64, v: DVec3) -> Self {
        Self::new(s, v.x, v.y, v.z)
    }

    /// The pure split quaternion `v` (a vector of E₁³).
    pub fn pure(v: DVec3) -> Self {
        Self::from_scalar_vector(0.0, v)
    }

    /// The scalar part `S = w`.
    pub fn scalar(self) -> f64 {
        self.w
    }

    /// The vector part `V = (x, y, z)` in E₁³.
    pub fn vector(self) -> DVec3 {
        DVec3::new(self.x, self.y, self.z)
    }

    /// The conjugate `q̄ = S − V`.
    pub fn conjugate(self) -> Self {
        Self::new(self.w, -self.x, -self.y, -self.z)
    }

    /// The symmetric form `⟨p,q⟩ = p_w q_w + p_x q_x − p_y q_y − p_z q_z = Re(p̄ q)`
    /// (signature + + − −).
    pub fn dot(self, o: Self) -> f64 {
        self.w * o.w + self.x * o.x - self.y * o.y - self.z * o.z
    }

    /// `N(q) = q q̄ = w² + x² − y² − z²` (the determinant of the matrix model). A square,
    /// of either sign: the same as [`SplitQuaternion::norm_squared`].
    pub fn norm(self) -> f64 {
        self.dot(self)
    }

    /// The split norm `N(q) = q q̄ = w² + x² − y² − z²`, named as glam names `length_squared`:
    /// positive for timelike, negative for spacelike, zero for lightlike `q`;
    /// `N(pq) = N(p) N(q)`.
    pub fn norm_squared(self) -> f64 {
        self.dot(self)
    }

    /// Whether every component is finite.
    pub fn is_finite(self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }

    /// Whether every component of `self − o` is at most `max_abs_diff` in absolute value.
    pub fn abs_diff_eq(self, o: Self, max_abs_diff: f64) -> bool {
        let d = (self - o).to_array();
        d.iter().all(|v| v.abs() <= max_abs_diff)
    }

    /// The real 2×2 matrix of the faithful model (rows): `1 ↦ I`, `i ↦ [[0,1],[−1,0]]`,
    /// `j ↦ [[1,0],[0,−1]]`, `k ↦ [[0,−1],[−1,0]]`; products map to products and `N(q)` is
    /// the determinant.
    pub fn to_matrix2(self) -> [[f64; 2]; 2] {
        let (w, x, y, z) = (self.w, self.x, self.y, self.z);
        [[w + y, x - z], [-x - z, w - y]]
    }

    /// Causal character by the sign of `N` (1.1.20): timelike `N > 0`, spacelike `N < 0`,
    /// lightlike `|N| ≤ rel_tol·(w²+x²+y²+z²)`.
    pub fn character(self, rel_tol: f64) -> Character {
        let n = self.norm();
        let e = self.w * self.w + self.x * self.x + self.y * self.y + self.z * self.z;
        if n.abs() <= rel_tol * e {
            Character::Lightlike
        } else if n > 0.0 {
            Character::Timelike
        } else {
            Character::Spacelike
        }
    }

    /// `q⁻¹ = q̄ / N(q)`.
    ///
    /// # Errors
    /// [`AlgebraError::SplitNoInverse`] for a lightlike `q` (`N = 0`), which has no inverse.
    pub fn inverse(self) -> Result<Self> {
        let n = self.norm();
        if n == 0.0 || !n.is_finite() {
            return Err(AlgebraError::SplitNoInverse { q: self, norm: n }.into());
        }
        Ok(self.conjugate() * (1.0 / n))
    }

    /// `exp(q) = e^S exp(V)`, `exp(V) = C(V²) + V S(V²)` with `V² = ⟨V,V⟩_L` real: cos/sin
    /// for timelike `V`, `1 + V` for lightlike, cosh/sinh for spacelike, one continuous formula.
    pub fn exp(self) -> Self {
        let v = self.vector();
        let s = lorentz_dot(v, v);
        let e = self.w.exp();
        Self::from_scalar_vector(e * cos_sq(s), v * (e * sinc_sq(s)))
    }

    /// The logarithm of a timelike split quaternion, `log q = ½ ln N + log(q/√N)`, with
    /// `log(cos φ + ε sin φ) = φε`, `log(1 + ν) = ν`, `log(cosh φ + ε sinh φ) = φε`.
    ///
    /// # Errors
    /// [`AlgebraError::SplitNotTimelike`] for `N ≤ 0` (spacelike or lightlike), and
    /// [`AlgebraError::SplitNoLog`] for unit `q` with no real logarithm: a vector part that is
    /// spacelike or lightlike together with `w < 0` (then `−q` has one), and `q = −1` (every
    /// timelike axis is a logarithm).
    pub fn log(self) -> Result<Self> {
        let n = self.norm();
        if !(n > 0.0 && n.is_finite()) {
            return Err(AlgebraError::SplitNotTimelike { q: self, norm: n }.into());
        }
        let mut l = (self * (1.0 / n.sqrt())).log_unit()?;
        l.w = 0.5 * n.ln();
        Ok(l)
    }

    /// The logarithm of a split quaternion taken to be unit timelike (`N = 1`; `N` is not
    /// recomputed: for a large boost `w² + x² − y² − z²` is all rounding). A pure split
    /// quaternion.
    ///
    /// # Errors
    /// [`AlgebraError::SplitNoLog`], as [`SplitQuaternion::log`] for the unit case.
    pub fn log_unit(self) -> Result<Self> {
        let (w, v) = (self.w, self.vector());
        let s = lorentz_dot(v, v);
        let ratio = if s < 0.0 {
            // elliptic: w = cos φ, |V| = sin φ
            let m = (-s).sqrt();
            m.atan2(w) / m
        } else {
            if w < 0.0 || (s == 0.0 && w <= 0.0) {
                return Err(AlgebraError::SplitNoLog {
                    q: self,
                    lightlike: s == 0.0,
                }
                .into());
            }
            // hyperbolic: |V|_L = sinh φ; parabolic: ratio 1
            asinhc(s.sqrt())
        };
        Ok(Self::pure(v * ratio))
    }

    /// `q^h = exp(h log q)` (3.10).
    ///
    /// # Errors
    /// As [`SplitQuaternion::log`].
    pub fn powf(self, h: f64) -> Result<Self> {
        Ok((self.log()? * h).exp())
    }

    /// The polar form of a unit timelike split quaternion (`q` is scaled to `N = 1` first).
    /// `rel_tol` decides when the vector part counts as lightlike.
    ///
    /// # Errors
    /// [`AlgebraError::NoPolarForm`] for `N ≤ 0`.
    pub fn polar(self, rel_tol: f64) -> Result<Polar> {
        let n = self.norm();
        if !(n > 0.0 && n.is_finite()) {
            return Err(AlgebraError::NoPolarForm { q: self, norm: n }.into());
        }
        let r = n.sqrt();
        let (w, v) = (self.w / r, self.vector() / r);
        let sign = if w >= 0.0 { 1.0 } else { -1.0 };
        if v == DVec3::ZERO {
            return Ok(Polar::Real { sign });
        }
        let (w, v) = (w * sign, v * sign);
        Ok(match Character::of_vector(v, rel_tol) {
            Character::Timelike => {
                let m = (-lorentz_dot(v, v)).sqrt();
                Polar::Elliptic {
                    sign,
                    angle: m.atan2(w),
                    axis: v / m,
                }
            }
            Character::Lightlike => Polar::Parabolic { sign, nilpotent: v },
            Character::Spacelike => {
                let m = lorentz_dot(v, v).sqrt();
                Polar::Hyperbolic {
                    sign,
                    rapidity: m.asinh(),
                    axis: v / m,
                }
            }
        })
    }

    /// The unit split quaternion `cosh(r/2) + ε sinh(r/2)` whose action is the boost
    /// (hyperbolic rotation) by rapidity `r` about the spacelike `axis` (Thm 3.1.1).
    ///
    /// # Errors
    /// [`AlgebraError::BoostAxis`] unless `axis` is spacelike and finite (and `rapidity`
    /// finite).
    pub fn from_boost(axis: DVec3, rapidity: f64) -> Result<Self> {
        let l2 = lorentz_dot(axis, axis);
        if !(l2 > 0.0 && l2.is_finite() && rapidity.is_finite()) {
            return Err(AlgebraError::BoostAxis { axis, form: l2 }.into());
        }
        let e = axis / l2.sqrt();
        let h = 0.5 * rapidity;
        Ok(Self::from_scalar_vector(h.cosh(), e * h.sinh()))
    }

    /// The unit split quaternion `cos(a/2) + ε sin(a/2)` whose action is the rotation by
    /// `angle` about the timelike `axis` (Thm 3.1.2).
    ///
    /// # Errors
    /// [`AlgebraError::TimelikeAxis`] unless `axis` is timelike and finite (and `angle`
    /// finite).
    pub fn from_timelike_rotation(axis: DVec3, angle: f64) -> Result<Self> {
        let l2 = -lorentz_dot(axis, axis);
        if !(l2 > 0.0 && l2.is_finite() && angle.is_finite()) {
            return Err(AlgebraError::TimelikeAxis { axis, form: -l2 }.into());
        }
        let e = axis / l2.sqrt();
        let (s, c) = (0.5 * angle).sin_cos();
        Ok(Self::from_scalar_vector(c, e * s))
    }

    /// The Lorentz transformation `v ↦ q v q⁻¹` of E₁³. For a timelike `q` it preserves
    /// `⟨·,·⟩_L`, the hyperbolic sphere H₀²⁺ (sheet included) and the de Sitter sphere S₁².
    /// For a lightlike `q` the result is NaN.
    pub fn transform(self, v: DVec3) -> DVec3 {
        (self * Self::pure(v) * self.conjugate()).vector() / self.norm()
    }

    /// The matrix of [`SplitQuaternion::transform`] (acting on column vectors `(x, y, z)`).
    pub fn to_lorentz_matrix(self) -> DMat3 {
        DMat3::from_cols(
            self.transform(DVec3::X),
            self.transform(DVec3::Y),
            self.transform(DVec3::Z),
        )
    }
}

impl Mul for SplitQuaternion {
    type Output = Self;
    /// The split-quaternion product (1.1.15–1.1.16)
    /// `q p = S_q S_p + ⟨V_q,V_p⟩_L + S_q V_p + S_p V_q + V_q ∧_L V_p`.
    fn mul(self, p: Self) -> Self {
        let (a, b) = (self.vector(), p.vector());
        Self::from_scalar_vector(
            self.w * p.w + lorentz_dot(a, b),
            b * self.w + a * p.w + lorentz_cross(a, b),
        )
    }
}

impl Mul<f64> for SplitQuaternion {
    type Output = Self;
    fn mul(self, s: f64) -> Self {
        Self::new(self.w * s, self.x * s, self.y * s, self.z * s)
    }
}

impl Mul<SplitQuaternion> for f64 {
    type Output = SplitQuaternion;
    fn mul(self, q: SplitQuaternion) -> SplitQuaternion {
        q * self
    }
}

impl Div<f64> for SplitQuaternion {
    type Output = Self;
    fn div(self, s: f64) -> Self {
        Self::new(self.w / s, self.x / s, self.y / s, self.z / s)
    }
}

impl MulAssign for SplitQuaternion {
    fn mul_assign(&mut self, o: Self) {
        *self = *self * o;
    }
}

impl MulAssign<f64> for SplitQuaternion {
    fn mul_assign(&mut self, s: f64) {
        *self = *self * s;
    }
}

impl AddAssign for SplitQuaternion {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

impl SubAssign for SplitQuaternion {
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}

impl From<[f64; 4]> for SplitQuaternion {
    /// From `[w, x, y, z]`.
    fn from(a: [f64; 4]) -> Self {
        Self::from_array(a)
    }
}

impl From<SplitQuaternion> for [f64; 4] {
    /// As `[w, x, y, z]`.
    fn from(q: SplitQuaternion) -> [f64; 4] {
        q.to_array()
    }
}

impl Add for SplitQuaternion {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::new(self.w + o.w, self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl Sub for SplitQuaternion {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::new(self.w - o.w, self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl Neg for SplitQuaternion {
    type Output = Self;
    fn neg(self) -> Self {
        Self::new(-self.w, -self.x, -self.y, -self.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: SplitQuaternion, b: SplitQuaternion, tol: f64) -> bool {
        let d = a - b;
        d.w.abs().max(d.x.abs()).max(d.y.abs()).max(d.z.abs()) <= tol
    }

    #[test]
    fn operations_follow_the_2x2_matrix_model() {
        let m = |q: SplitQuaternion| q.to_matrix2();
        let mm = |a: [[f64; 2]; 2], b: [[f64; 2]; 2]| {
            [0, 1].map(|i| [0, 1].map(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j]))
        };
        let a = SplitQuaternion::new(0.5, -1.25, 2.0, 0.75);
        let b = SplitQuaternion::new(-1.5, 0.25, 0.5, -2.0);
        assert_eq!(m(a * b), mm(m(a), m(b)));
        let sum = m(a + b);
        let (ma, mb) = (m(a), m(b));
        assert_eq!(sum, [0, 1].map(|i| [0, 1].map(|j| ma[i][j] + mb[i][j])));
        assert_eq!(m(-a), ma.map(|r| r.map(|v| -v)));
        assert_eq!(m(2.0 * a), ma.map(|r| r.map(|v| 2.0 * v)));
        let det = ma[0][0] * ma[1][1] - ma[0][1] * ma[1][0];
        assert_eq!(a.norm_squared(), det);
        // the inverse is the inverse matrix; a lightlike q has none
        let p = mm(m(a), m(a.inverse().unwrap()));
        assert!(p
            .iter()
            .flatten()
            .zip([1.0, 0.0, 0.0, 1.0])
            .all(|(x, y)| (x - y).abs() < 1e-15));
        assert!((SplitQuaternion::I + SplitQuaternion::J).inverse().is_err());
        assert_eq!(SplitQuaternion::I * SplitQuaternion::J, SplitQuaternion::K);
        let mut c = a;
        c *= b;
        c += a;
        c -= b;
        assert_eq!(c, a * b + a - b);
        assert_eq!(SplitQuaternion::from(a.to_array()), a);
        assert!(((a * 4.0) / 4.0).abs_diff_eq(a, 0.0));
    }

    #[test]
    fn multiplication_table() {
        let one = SplitQuaternion::IDENTITY;
        let i = SplitQuaternion::new(0., 1., 0., 0.);
        let j = SplitQuaternion::new(0., 0., 1., 0.);
        let k = SplitQuaternion::new(0., 0., 0., 1.);
        assert_eq!(i * i, -one);
        assert_eq!(j * j, one);
        assert_eq!(k * k, one);
        assert_eq!(i * j, k);
        assert_eq!(j * i, -k);
        assert_eq!(j * k, -i);
        assert_eq!(k * j, i);
        assert_eq!(k * i, j);
        assert_eq!(i * k, -j);
    }

    #[test]
    fn norm_is_multiplicative() {
        let a = SplitQuaternion::new(1.2, 0.3, -0.5, 0.8);
        let b = SplitQuaternion::new(-0.4, 1.1, 0.9, 0.2);
        assert!(((a * b).norm() - a.norm() * b.norm()).abs() < 1e-14);
    }

    #[test]
    fn log_exp_in_all_three_regimes() {
        for q in [
            SplitQuaternion::from_timelike_rotation(DVec3::new(1.0, 0.2, -0.3), 2.5).unwrap(),
            SplitQuaternion::from_boost(DVec3::new(0.1, 1.0, 0.4), 3.0).unwrap(),
            SplitQuaternion::new(1.0, 0.6, 0.6, 0.0),
            SplitQuaternion::new(2.0, 0.5, 1.0, -0.4),
        ] {
            let l = q.log().unwrap();
            assert!(close(l.exp(), q, 1e-14), "{q:?}");
        }
        assert!(SplitQuaternion::new(-2.0, 0.0, 1.7320508075688772, 0.0)
            .log()
            .is_err());
        assert!(SplitQuaternion::new(-1.0, 0.0, 0.0, 0.0).log().is_err());
        assert!(SplitQuaternion::new(1.0, 0.0, 1.0, 0.0).inverse().is_err());
    }

    #[test]
    fn polar_forms() {
        let b = SplitQuaternion::from_boost(DVec3::Z, 1.4).unwrap();
        match b.polar(1e-12).unwrap() {
            Polar::Hyperbolic { rapidity, axis, .. } => {
                assert!((rapidity - 0.7).abs() < 1e-15);
                assert!((axis - DVec3::Z).length() < 1e-15);
            }
            p => panic!("{p:?}"),
        }
        let r = -SplitQuaternion::from_timelike_rotation(DVec3::X, 1.0).unwrap();
        assert!(matches!(r.polar(1e-12).unwrap(), Polar::Elliptic { sign, .. } if sign == -1.0));
        let p = SplitQuaternion::new(1.0, 0.0, 0.3, 0.0) * SplitQuaternion::IDENTITY;
        assert!(matches!(
            SplitQuaternion::new(1.0, 0.3, 0.3, 0.0)
                .polar(1e-12)
                .unwrap(),
            Polar::Parabolic { .. }
        ));
        assert!(p.polar(1e-12).is_ok());
    }

    #[test]
    fn boost_squeezes_and_rotation_turns() {
        // A boost by r about k mixes the timelike x with y: (1,0,0) ↦ (cosh r, ±sinh r, 0).
        let r = 0.9f64;
        let b = SplitQuaternion::from_boost(DVec3::Z, r).unwrap();
        let v = b.transform(DVec3::X);
        assert!((v.x - r.cosh()).abs() < 1e-14 && (v.y.abs() - r.sinh()).abs() < 1e-14);
        assert!(v.z.abs() < 1e-15);
        // A rotation by a about the timelike i turns the (y,z) plane by a.
        let a = 0.6f64;
        let t = SplitQuaternion::from_timelike_rotation(DVec3::X, a).unwrap();
        let w = t.transform(DVec3::Y);
        assert!((w.y - a.cos()).abs() < 1e-15 && (w.z.abs() - a.sin()).abs() < 1e-15);
    }
}
