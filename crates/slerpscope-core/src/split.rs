//! Split quaternions H′ (thesis ch. 1.1 and 3): `i² = −1`, `j² = k² = +1`,
//! `ij = k = −ji`, `jk = −i`, `kj = +i`, `ki = j = −ik` (Tanım 1.1.14 prints
//! `kj = −jk = −i`; the product formula (1.1.15) gives the signs used here).
//!
//! A faithful real 2×2 matrix model: `1 ↦ I`, `i ↦ [[0,1],[−1,0]]`, `j ↦ [[1,0],[0,−1]]`,
//! `k ↦ [[0,−1],[−1,0]]`; `N(q)` is the determinant. The unit timelike split quaternions
//! (`N = 1`) form a group isomorphic to SL(2,R) that acts on E₁³ by Lorentz rotations.

use crate::error::{AlgebraError, Result};
use crate::minkowski::{lorentz_cross, lorentz_dot, Character};
use crate::num::{asinhc, cos_sq, dot2, sinc_sq};
use crate::space::{binary_exponent, scale_pow2};
use glam::{DMat3, DVec3};
use std::ops::Mul;

/// A split quaternion `w + x i + y j + z k` in f64; the vector part lives in E₁³ with the
/// timelike first coordinate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SplitQuaternion {
    pub w: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// The polar form of a split quaternion that is not lightlike (Tanım 1.1.20), one variant per
/// causal character of `q` and of its vector part. `modulus` is `m = √|N_q|`; `sign` is `+1`
/// when `w ≥ 0` and `−1` otherwise (for timelike `q`, `q` and `−q` are the same Lorentz
/// rotation). [`Polar::to_split`] puts `q` back together.
///
/// The thesis writes all three cases as `q = N_q(…)` with `cos φ = q₁/N_q`, …: right for unit
/// `q` with `N_q = +1` only. For a spacelike `q` (`N_q < 0`) its `cosh φ = √(−q₂²+q₃²+q₄²)/N_q`
/// would be negative; the modulus is `√|N_q|` (for a unit spacelike `q`, 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Polar {
    /// `q = sign·m` (the vector part is zero).
    Real { sign: f64, modulus: f64 },
    /// `N > 0`, vector part timelike (Tanım 1.1.20 (3)): `q = sign·m(cos φ + ε sin φ)`,
    /// `ε² = −1`, `φ ∈ [0, π/2]`; `v ↦ q v q⁻¹` is a rotation by `2φ` about the timelike axis
    /// `ε` (Thm 3.1.2).
    Elliptic {
        sign: f64,
        modulus: f64,
        angle: f64,
        axis: DVec3,
    },
    /// `N > 0`, vector part lightlike: `q = sign·m(1 + ν)`, `ν² = 0`, `exp ν = 1 + ν`.
    Parabolic {
        sign: f64,
        modulus: f64,
        nilpotent: DVec3,
    },
    /// `N > 0`, vector part spacelike (Tanım 1.1.20 (2)): `q = sign·m(cosh φ + ε sinh φ)`,
    /// `ε² = +1`, `φ ≥ 0`; `v ↦ q v q⁻¹` is a hyperbolic rotation (boost) by `2φ` about the
    /// spacelike axis `ε` (Thm 3.1.1).
    Hyperbolic {
        sign: f64,
        modulus: f64,
        rapidity: f64,
        axis: DVec3,
    },
    /// `N < 0`, a spacelike split quaternion (Tanım 1.1.20 (1), with `√|N_q|` where the
    /// thesis prints `N_q`): `q = m(sinh φ + ε cosh φ)`, `sinh φ = w/m`,
    /// `cosh φ = √⟨V,V⟩_L / m`, `ε = V/√⟨V,V⟩_L` a spacelike unit vector, `φ ∈ ℝ`. Its vector
    /// part is always spacelike (`⟨V,V⟩_L = w² + |N| > 0`). Equivalently `q = m·ε·exp(φε)`.
    Spacelike {
        modulus: f64,
        rapidity: f64,
        axis: DVec3,
    },
}

impl Polar {
    /// `m = √|N_q|`.
    #[must_use]
    pub fn modulus(&self) -> f64 {
        match *self {
            Polar::Real { modulus, .. }
            | Polar::Elliptic { modulus, .. }
            | Polar::Parabolic { modulus, .. }
            | Polar::Hyperbolic { modulus, .. }
            | Polar::Spacelike { modulus, .. } => modulus,
        }
    }

    /// The causal character of `q`: spacelike for [`Polar::Spacelike`], timelike otherwise.
    #[must_use]
    pub fn character(&self) -> Character {
        match self {
            Polar::Spacelike { .. } => Character::Spacelike,
            _ => Character::Timelike,
        }
    }

    /// The split quaternion of this polar form (the formulas of each variant).
    #[must_use]
    pub fn to_split(&self) -> SplitQuaternion {
        let f = |s: f64, a: f64, b: f64, axis: DVec3| {
            SplitQuaternion::from_scalar_vector(s * a, axis * (s * b))
        };
        match *self {
            Polar::Real { sign, modulus } => SplitQuaternion::new(sign * modulus, 0.0, 0.0, 0.0),
            Polar::Elliptic {
                sign,
                modulus,
                angle,
                axis,
            } => f(sign * modulus, angle.cos(), angle.sin(), axis),
            Polar::Parabolic {
                sign,
                modulus,
                nilpotent,
            } => f(sign * modulus, 1.0, 1.0, nilpotent),
            Polar::Hyperbolic {
                sign,
                modulus,
                rapidity,
                axis,
            } => f(sign * modulus, rapidity.cosh(), rapidity.sinh(), axis),
            Polar::Spacelike {
                modulus,
                rapidity,
                axis,
            } => f(modulus, rapidity.sinh(), rapidity.cosh(), axis),
        }
    }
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
    #[must_use]
    pub const fn new(w: f64, x: f64, y: f64, z: f64) -> Self {
        Self { w, x, y, z }
    }

    /// From `[w, x, y, z]`.
    #[must_use]
    pub const fn from_array(a: [f64; 4]) -> Self {
        Self::new(a[0], a[1], a[2], a[3])
    }

    /// As `[w, x, y, z]`.
    #[must_use]
    pub const fn to_array(self) -> [f64; 4] {
        [self.w, self.x, self.y, self.z]
    }

    /// `S + V`.
    #[must_use]
    pub fn from_scalar_vector(s: f64, v: DVec3) -> Self {
        Self::new(s, v.x, v.y, v.z)
    }

    /// The pure split quaternion `v` (a vector of E₁³).
    #[must_use]
    pub fn pure(v: DVec3) -> Self {
        Self::from_scalar_vector(0.0, v)
    }

    /// The scalar part `S = w`.
    #[must_use]
    pub fn scalar(self) -> f64 {
        self.w
    }

    /// The vector part `V = (x, y, z)` in E₁³.
    #[must_use]
    pub fn vector(self) -> DVec3 {
        DVec3::new(self.x, self.y, self.z)
    }

    /// The conjugate `q̄ = S − V`.
    #[must_use]
    pub fn conjugate(self) -> Self {
        Self::new(self.w, -self.x, -self.y, -self.z)
    }

    /// The symmetric form `⟨p,q⟩ = p_w q_w + p_x q_x − p_y q_y − p_z q_z = Re(p̄ q)`
    /// (signature + + − −).
    #[must_use]
    pub fn dot(self, o: Self) -> f64 {
        self.w * o.w + self.x * o.x - self.y * o.y - self.z * o.z
    }

    /// `N(q) = q q̄ = w² + x² − y² − z²` (the determinant of the matrix model). A square,
    /// of either sign: the same as [`SplitQuaternion::norm_squared`].
    #[must_use]
    pub fn norm(self) -> f64 {
        self.dot(self)
    }

    /// The split norm `N(q) = q q̄ = w² + x² − y² − z²`, named as glam names `length_squared`:
    /// positive for timelike, negative for spacelike, zero for lightlike `q`;
    /// `N(pq) = N(p) N(q)`.
    #[must_use]
    pub fn norm_squared(self) -> f64 {
        self.dot(self)
    }

    /// Whether every component is finite.
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }

    /// Whether every component of `self − o` is at most `max_abs_diff` in absolute value.
    #[must_use]
    pub fn abs_diff_eq(self, o: Self, max_abs_diff: f64) -> bool {
        let d = (self - o).to_array();
        d.iter().all(|v| v.abs() <= max_abs_diff)
    }

    /// The real 2×2 matrix of the faithful model (rows): `1 ↦ I`, `i ↦ [[0,1],[−1,0]]`,
    /// `j ↦ [[1,0],[0,−1]]`, `k ↦ [[0,−1],[−1,0]]`; products map to products and `N(q)` is
    /// the determinant.
    #[must_use]
    pub fn to_matrix2(self) -> [[f64; 2]; 2] {
        let (w, x, y, z) = (self.w, self.x, self.y, self.z);
        [[w + y, x - z], [-x - z, w - y]]
    }

    /// Causal character by the sign of `N` (1.1.20): timelike `N > 0`, spacelike `N < 0`,
    /// lightlike `|N| ≤ rel_tol·(w²+x²+y²+z²)`.
    #[must_use]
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
    #[must_use]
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

    /// The polar form (Tanım 1.1.20) of a split quaternion of any size that is not lightlike:
    /// `q = sign·m(cos φ + ε sin φ)`, `sign·m(1 + ν)` or `sign·m(cosh φ + ε sinh φ)` for
    /// timelike `q` by the character of its vector part, `m(sinh φ + ε cosh φ)` for spacelike
    /// `q`, with `m = √|N_q|` (see [`Polar`]). `N_q` and `⟨V,V⟩_L` are evaluated on `q·2⁻ᵏ`
    /// (an exact scaling that puts the largest coordinate in [1, 2)) in twice the working
    /// precision, so nothing overflows or underflows for coordinates anywhere in f64's range,
    /// and the causal characters are decided from forms that do not cancel.
    ///
    /// `rel_tol` is the tolerance, relative to the squared Euclidean norm, below which `N_q`
    /// counts as 0 (then `q` is lightlike) and, for timelike `q`, `⟨V,V⟩_L` counts as 0 (then
    /// the form is parabolic, exact to about `rel_tol` relative); with `rel_tol = 0` only
    /// exactly null forms count. Every quantity is accurate to a few ulps; put back together
    /// by [`Polar::to_split`], `q` comes back within about `4ε(1 + φ)` of its largest
    /// coordinate (the rounding of `sinh φ`, `cosh φ` for rapidity `φ`), plus a few units of
    /// the subnormal range where `m` is subnormal.
    ///
    /// # Errors
    /// [`AlgebraError::NoPolarForm`] for a lightlike `q` (`|N_q| ≤ rel_tol·|q|²`, the zero
    /// split quaternion included), which has no polar form, and for a `q` that is not finite.
    pub fn polar(self, rel_tol: f64) -> Result<Polar> {
        let c = self.to_array();
        let big = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let no_polar = |norm: f64| AlgebraError::NoPolarForm { q: self, norm }.into();
        if !big.is_finite() {
            return Err(no_polar(f64::NAN));
        }
        if big == 0.0 {
            return Err(no_polar(0.0));
        }
        let k = binary_exponent(big);
        let [w, x, y, z] = c.map(|v| scale_pow2(v, -k));
        let (nh, nl) = dot2(&[(w, w), (x, x), (-y, y), (-z, z)]);
        let n = nh + nl;
        let e = w * w + x * x + y * y + z * z;
        if n == 0.0 || n.abs() <= rel_tol * e {
            return Err(no_polar(scale_pow2(n, 2 * k)));
        }
        let (vh, vl) = dot2(&[(-x, x), (y, y), (z, z)]);
        let vv = vh + vl;
        let v = DVec3::new(x, y, z);
        let mh = n.abs().sqrt();
        let modulus = scale_pow2(mh, k);
        if n < 0.0 {
            let vn = vv.sqrt();
            return Ok(Polar::Spacelike {
                modulus,
                rapidity: (w / mh).asinh(),
                axis: v / vn,
            });
        }
        let sign = if w >= 0.0 { 1.0 } else { -1.0 };
        if v == DVec3::ZERO {
            return Ok(Polar::Real { sign, modulus });
        }
        let v = v * sign;
        Ok(if vv.abs() <= rel_tol * v.length_squared() || vv == 0.0 {
            Polar::Parabolic {
                sign,
                modulus,
                nilpotent: v / mh,
            }
        } else if vv < 0.0 {
            let vn = (-vv).sqrt();
            Polar::Elliptic {
                sign,
                modulus,
                angle: vn.atan2(w.abs()),
                axis: v / vn,
            }
        } else {
            let vn = vv.sqrt();
            Polar::Hyperbolic {
                sign,
                modulus,
                rapidity: (vn / mh).asinh(),
                axis: v / vn,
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
    #[must_use]
    pub fn transform(self, v: DVec3) -> DVec3 {
        (self * Self::pure(v) * self.conjugate()).vector() / self.norm()
    }

    /// The matrix of [`SplitQuaternion::transform`] (acting on column vectors `(x, y, z)`).
    #[must_use]
    pub fn to_lorentz_matrix(self) -> DMat3 {
        DMat3::from_cols(
            self.transform(DVec3::X),
            self.transform(DVec3::Y),
            self.transform(DVec3::Z),
        )
    }
}

crate::four::four_component_ops!(SplitQuaternion);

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
            Polar::Hyperbolic {
                rapidity,
                axis,
                modulus,
                ..
            } => {
                assert!((rapidity - 0.7).abs() < 1e-15);
                assert!((axis - DVec3::Z).length() < 1e-15);
                assert_eq!(modulus, 1.0);
            }
            p => panic!("{p:?}"),
        }
        let r = -SplitQuaternion::from_timelike_rotation(DVec3::X, 1.0).unwrap();
        assert!(matches!(r.polar(1e-12).unwrap(), Polar::Elliptic { sign, .. } if sign == -1.0));
        assert!(matches!(
            SplitQuaternion::new(1.0, 0.3, 0.3, 0.0)
                .polar(1e-12)
                .unwrap(),
            Polar::Parabolic { .. }
        ));
        assert_eq!(
            SplitQuaternion::new(-4.0, 0.0, 0.0, 0.0)
                .polar(0.0)
                .unwrap(),
            Polar::Real {
                sign: -1.0,
                modulus: 4.0
            }
        );
        // Tanım 1.1.20 (1): q = j (N = −1) is sinh 0 + j cosh 0; q = 3(sinh 1 + k cosh 1).
        let j = SplitQuaternion::J.polar(0.0).unwrap();
        assert_eq!(
            j,
            Polar::Spacelike {
                modulus: 1.0,
                rapidity: 0.0,
                axis: DVec3::Y
            }
        );
        let q = SplitQuaternion::new(3.0 * 1f64.sinh(), 0.0, 0.0, 3.0 * 1f64.cosh());
        match q.polar(0.0).unwrap() {
            Polar::Spacelike {
                modulus,
                rapidity,
                axis,
            } => {
                assert!((modulus - 3.0).abs() < 4e-16 * 3.0, "{modulus}");
                assert!((rapidity - 1.0).abs() < 4e-16, "{rapidity}");
                assert_eq!(axis, DVec3::Z);
            }
            p => panic!("{p:?}"),
        }
    }

    /// Erratum, Tanım 1.1.20 (1): the thesis divides by `N_q`, which is negative for a
    /// spacelike `q`, so its `cosh φ = √(−q₂²+q₃²+q₄²)/N_q` would be negative; with
    /// `√|N_q|` the form exists and gives `q` back.
    #[test]
    fn spacelike_polar_form_divides_by_the_root_of_minus_n() {
        let q = SplitQuaternion::new(0.5, 0.2, 1.1, -0.7); // N = 0.29 − 1.7 = −1.41
        let n = q.norm();
        assert!(n < 0.0);
        let thesis_cosh = (-q.x * q.x + q.y * q.y + q.z * q.z).sqrt() / n;
        assert!(thesis_cosh < 0.0, "no real φ has cosh φ = {thesis_cosh}");
        let p = q.polar(0.0).unwrap();
        let Polar::Spacelike { rapidity, .. } = p else {
            panic!("{p:?}")
        };
        assert!((p.modulus() - (-n).sqrt()).abs() < 1e-15);
        assert!(
            (rapidity.cosh() * p.modulus() - (q.vector().y.powi(2) + q.z * q.z - q.x * q.x).sqrt())
                .abs()
                < 1e-15
        );
        assert!(close(p.to_split(), q, 4e-16));
        assert_eq!(p.character(), Character::Spacelike);
    }

    /// `exp(A)` of a real 2×2 matrix by scaling and squaring a Taylor series, independent of
    /// the algebra's closed forms.
    fn expm(a: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
        let mm = |a: [[f64; 2]; 2], b: [[f64; 2]; 2]| {
            [0, 1].map(|i| [0, 1].map(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j]))
        };
        let s = 6;
        let a = a.map(|r| r.map(|v| v / 64.0));
        let mut term = [[1.0, 0.0], [0.0, 1.0]];
        let mut sum = term;
        for k in 1..30 {
            term = mm(term, a).map(|r| r.map(|v| v / k as f64));
            sum = [0, 1].map(|i| [0, 1].map(|j| sum[i][j] + term[i][j]));
        }
        (0..s).fold(sum, |m, _| mm(m, m))
    }

    /// Split quaternions of every character at every scale, near-null ones included.
    fn polar_cases() -> Vec<SplitQuaternion> {
        let mut v = Vec::new();
        for scale in [
            1.0,
            3.5,
            1e-300,
            2f64.powi(-1060),
            1e300,
            2f64.powi(1000) * 1.7,
        ] {
            for (i, u) in [
                SplitQuaternion::from_boost(DVec3::new(0.3, 1.0, -0.4), 2.4).unwrap(),
                -SplitQuaternion::from_boost(DVec3::new(0.0, 0.6, 0.8), 0.01).unwrap(),
                SplitQuaternion::from_timelike_rotation(DVec3::new(1.0, 0.5, 0.1), 2.9).unwrap(),
                -SplitQuaternion::from_timelike_rotation(DVec3::X, 0.3).unwrap(),
                SplitQuaternion::new(1.0, 0.3, 0.3, 0.0),
                SplitQuaternion::new(0.5, 0.2, 1.1, -0.7),
                SplitQuaternion::new(-2.0, 1.0, -0.5, 3.0),
                SplitQuaternion::new(0.0, 0.0, 0.0, 1.0),
                // near-null: N = ∓2e-8·(…) against |q|² ≈ 2
                SplitQuaternion::new(1.0, 0.0, 1.0 + 1e-8, 0.0),
                SplitQuaternion::new(1.0 + 1e-8, 0.0, 1.0, 0.0),
                SplitQuaternion::new(0.6, 0.8, 0.0, 1.0 + 1e-12),
                // timelike q whose vector part is nearly null
                SplitQuaternion::new(1.0, 1.0, 1.0 + 1e-9, 0.0),
                SplitQuaternion::new(1.0, 1.0 + 1e-9, 1.0, 0.0),
            ]
            .into_iter()
            .enumerate()
            {
                // a subnormal scale keeps about 14 bits: the near-null cases would round to null
                if scale < 1e-307 && i >= 8 {
                    continue;
                }
                v.push(u * scale);
            }
        }
        v
    }

    #[test]
    fn polar_forms_put_q_back_together_at_every_scale() {
        for q in polar_cases() {
            let p = q.polar(0.0).unwrap_or_else(|e| panic!("{q:?}: {e}"));
            let big = q.to_array().iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let phi = match p {
                Polar::Hyperbolic { rapidity, .. } | Polar::Spacelike { rapidity, .. } => {
                    rapidity.abs()
                }
                _ => 0.0,
            };
            let back = p.to_split();
            let err = (back - q)
                .to_array()
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()));
            // (plus a few units of the subnormal range, where m itself has fewer bits)
            assert!(
                err <= 4.0 * f64::EPSILON * (1.0 + phi) * big + 4.0 * 5e-324,
                "{q:?} → {p:?} → {back:?}: {err:e}"
            );
            // the causal character is that of N in the matrix model (det), scaled to 1
            let m = (q / big).to_matrix2();
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            assert_eq!(p.character() == Character::Spacelike, det < 0.0, "{q:?}");
        }
        // tiny N relative to |q|²: lightlike within a tolerance, a polar form with 0
        let q = SplitQuaternion::new(1.0, 0.0, 1.0 + 1e-13, 0.0);
        assert!(q.polar(0.0).is_ok());
        assert!(q.polar(1e-12).is_err());
    }

    #[test]
    fn polar_forms_follow_the_2x2_matrix_model() {
        // q/m = sign·exp(φε) (timelike) and ε·exp(φε) (spacelike), with exp the matrix
        // exponential of the model
        let mm = |a: [[f64; 2]; 2], b: [[f64; 2]; 2]| {
            [0, 1].map(|i| [0, 1].map(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j]))
        };
        for q in polar_cases().into_iter().take(13) {
            let p = q.polar(0.0).unwrap();
            let (s, phi_eps, lead) = match p {
                Polar::Elliptic {
                    sign, angle, axis, ..
                } => (
                    sign,
                    SplitQuaternion::pure(axis * angle),
                    SplitQuaternion::IDENTITY,
                ),
                Polar::Hyperbolic {
                    sign,
                    rapidity,
                    axis,
                    ..
                } => (
                    sign,
                    SplitQuaternion::pure(axis * rapidity),
                    SplitQuaternion::IDENTITY,
                ),
                Polar::Parabolic {
                    sign, nilpotent, ..
                } => (
                    sign,
                    SplitQuaternion::pure(nilpotent),
                    SplitQuaternion::IDENTITY,
                ),
                Polar::Spacelike { rapidity, axis, .. } => (
                    1.0,
                    SplitQuaternion::pure(axis * rapidity),
                    SplitQuaternion::pure(axis),
                ),
                Polar::Real { .. } => panic!("{q:?}"),
            };
            let want = mm(lead.to_matrix2(), expm(phi_eps.to_matrix2()))
                .map(|r| r.map(|v| v * s * p.modulus()));
            let got = q.to_matrix2();
            let big = q.to_array().iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..2 {
                for j in 0..2 {
                    assert!(
                        (got[i][j] - want[i][j]).abs() <= 1e-12 * big,
                        "{q:?}: {got:?} vs {want:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn lightlike_and_non_finite_split_quaternions_have_no_polar_form() {
        for q in [
            SplitQuaternion::I + SplitQuaternion::J,
            SplitQuaternion::ZERO,
            SplitQuaternion::new(1e300, 0.0, 1e300, 0.0),
            SplitQuaternion::new(3e-310, 4e-310, 0.0, 5e-310),
            SplitQuaternion::new(f64::NAN, 0.0, 0.0, 0.0),
            SplitQuaternion::new(f64::INFINITY, 0.0, 0.0, 0.0),
        ] {
            let e = q.polar(0.0).unwrap_err();
            assert!(e.to_string().contains("no polar form"), "{e}");
        }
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
