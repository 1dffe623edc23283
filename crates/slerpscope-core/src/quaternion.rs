//! Hamilton quaternions H (thesis ch. 1.1): `i² = j² = k² = −1`, `ij = k = −ji`,
//! `jk = i = −kj`, `ki = j = −ik` (Tanım 1.1.6 misprints `kj = −jk = i`).

use crate::error::{AlgebraError, Result};
use crate::num::{cos_sq, sinc_sq};
use glam::{DMat3, DQuat, DVec3, Quat};
use std::ops::Mul;

/// A Hamilton quaternion `w + x i + y j + z k` in f64.
///
/// Unit quaternions are rotations of R³: `[cos θ, n sin θ]` rotates by `2θ` about `n`
/// (Thm 2.1.3), see [`Quaternion::rotate`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Quaternion {
    pub w: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Quaternion {
    /// The identity rotation `1`.
    pub const IDENTITY: Self = Self::new(1.0, 0.0, 0.0, 0.0);
    /// The zero quaternion.
    pub const ZERO: Self = Self::new(0.0, 0.0, 0.0, 0.0);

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

    /// The pure quaternion `v`.
    #[must_use]
    pub fn pure(v: DVec3) -> Self {
        Self::from_scalar_vector(0.0, v)
    }

    /// The scalar part `S = w`.
    #[must_use]
    pub fn scalar(self) -> f64 {
        self.w
    }

    /// The vector part `V = (x, y, z)`.
    #[must_use]
    pub fn vector(self) -> DVec3 {
        DVec3::new(self.x, self.y, self.z)
    }

    /// The conjugate `q̄ = S − V`.
    #[must_use]
    pub fn conjugate(self) -> Self {
        Self::new(self.w, -self.x, -self.y, -self.z)
    }

    /// The Euclidean inner product `w w' + x x' + y y' + z z'` of R⁴.
    #[must_use]
    pub fn dot(self, o: Self) -> f64 {
        self.w * o.w + self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// The norm `N(q) = q q̄ = w² + x² + y² + z²` (the thesis's "norm" is this square).
    #[must_use]
    pub fn norm_squared(self) -> f64 {
        self.dot(self)
    }

    /// `|q| = √N(q)`.
    #[must_use]
    pub fn norm(self) -> f64 {
        self.norm_squared().sqrt()
    }

    /// `q / |q|`.
    ///
    /// # Errors
    /// [`AlgebraError::NotNormalizable`] for the zero quaternion or a non-finite one.
    pub fn normalize(self) -> Result<Self> {
        let n = self.norm();
        if !(n > 0.0 && n.is_finite()) {
            return Err(AlgebraError::NotNormalizable { q: self, norm: n }.into());
        }
        Ok(self * (1.0 / n))
    }

    /// `q⁻¹ = q̄ / N(q)`.
    ///
    /// # Errors
    /// [`AlgebraError::NoInverse`] for `q = 0` (or a non-finite `q`).
    pub fn inverse(self) -> Result<Self> {
        let n = self.norm_squared();
        if n == 0.0 || !n.is_finite() {
            return Err(AlgebraError::NoInverse {
                q: self,
                norm_squared: n,
            }
            .into());
        }
        Ok(self.conjugate() * (1.0 / n))
    }

    /// `exp(q) = e^S (cos|V| + V sin|V|/|V|)`, continuous at `V = 0`.
    #[must_use]
    pub fn exp(self) -> Self {
        let v = self.vector();
        let s = -v.length_squared();
        let e = self.w.exp();
        Self::from_scalar_vector(e * cos_sq(s), v * (e * sinc_sq(s)))
    }

    /// The principal logarithm `log q = ln|q| + V/|V| · atan2(|V|, S)`.
    ///
    /// # Errors
    /// [`AlgebraError::NoLog`] for `q = 0` (no logarithm), [`AlgebraError::NegativeRealLog`]
    /// for a negative real `q` (every axis is a logarithm).
    pub fn log(self) -> Result<Self> {
        let n = self.norm();
        if n == 0.0 || !n.is_finite() {
            return Err(AlgebraError::NoLog { q: self, norm: n }.into());
        }
        let mut l = (self * (1.0 / n)).log_unit()?;
        l.w = n.ln();
        Ok(l)
    }

    /// The logarithm of a quaternion taken to be of norm 1 (its norm is not recomputed):
    /// `V/|V| · atan2(|V|, S)`, a pure quaternion.
    ///
    /// # Errors
    /// [`AlgebraError::NegativeRealLog`] for a negative real `q`.
    pub fn log_unit(self) -> Result<Self> {
        let v = self.vector();
        let vn = v.length();
        if vn == 0.0 {
            if self.w < 0.0 {
                return Err(AlgebraError::NegativeRealLog { w: self.w }.into());
            }
            return Ok(Self::ZERO);
        }
        let angle = vn.atan2(self.w);
        Ok(Self::pure(v * (angle / vn)))
    }

    /// `q^h = exp(h log q)` (2.9).
    ///
    /// # Errors
    /// As [`Quaternion::log`].
    pub fn powf(self, h: f64) -> Result<Self> {
        Ok((self.log()? * h).exp())
    }

    /// The unit quaternion `[cos(angle/2), n sin(angle/2)]` that rotates R³ by `angle`
    /// (radians, right-handed) about `axis` (any non-zero length).
    ///
    /// # Errors
    /// [`AlgebraError::RotationAxis`] for a zero or non-finite axis or a non-finite angle.
    pub fn from_axis_angle(axis: DVec3, angle: f64) -> Result<Self> {
        let l = axis.length();
        if !(l > 0.0 && l.is_finite() && angle.is_finite()) {
            return Err(AlgebraError::RotationAxis { axis, angle }.into());
        }
        let (s, c) = (0.5 * angle).sin_cos();
        Ok(Self::from_scalar_vector(c, axis * (s / l)))
    }

    /// The rotation `v ↦ q v q⁻¹` of R³ (Thm 2.1.3). For a non-unit `q` this is the rotation
    /// of `q/|q|`; for `q = 0` the result is NaN.
    #[must_use]
    pub fn rotate(self, v: DVec3) -> DVec3 {
        (self * Self::pure(v) * self.conjugate()).vector() / self.norm_squared()
    }

    /// The matrix of [`Quaternion::rotate`].
    #[must_use]
    pub fn to_rotation_matrix(self) -> DMat3 {
        DMat3::from_cols(
            self.rotate(DVec3::X),
            self.rotate(DVec3::Y),
            self.rotate(DVec3::Z),
        )
    }
}

crate::four::four_component_ops!(Quaternion);

impl Mul for Quaternion {
    type Output = Self;
    /// The Hamilton product
    /// `q p = S_q S_p − ⟨V_q,V_p⟩ + S_q V_p + S_p V_q + V_q × V_p`.
    fn mul(self, p: Self) -> Self {
        let (a, b) = (self.vector(), p.vector());
        Self::from_scalar_vector(self.w * p.w - a.dot(b), b * self.w + a * p.w + a.cross(b))
    }
}

impl From<DQuat> for Quaternion {
    fn from(q: DQuat) -> Self {
        Self::new(q.w, q.x, q.y, q.z)
    }
}

impl From<Quaternion> for DQuat {
    fn from(q: Quaternion) -> Self {
        DQuat::from_xyzw(q.x, q.y, q.z, q.w)
    }
}

impl From<Quat> for Quaternion {
    fn from(q: Quat) -> Self {
        Self::new(q.w as f64, q.x as f64, q.y as f64, q.z as f64)
    }
}

impl From<Quaternion> for Quat {
    fn from(q: Quaternion) -> Self {
        Quat::from_xyzw(q.x as f32, q.y as f32, q.z as f32, q.w as f32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Quaternion, b: Quaternion, tol: f64) -> bool {
        (a - b).norm() <= tol
    }

    #[test]
    fn hamilton_rules() {
        let (one, i, j, k) = (
            Quaternion::IDENTITY,
            Quaternion::new(0., 1., 0., 0.),
            Quaternion::new(0., 0., 1., 0.),
            Quaternion::new(0., 0., 0., 1.),
        );
        assert_eq!(i * i, -one);
        assert_eq!(j * j, -one);
        assert_eq!(k * k, -one);
        assert_eq!(i * j, k);
        assert_eq!(j * i, -k);
        assert_eq!(j * k, i);
        assert_eq!(k * j, -i);
        assert_eq!(k * i, j);
        assert_eq!(i * k, -j);
    }

    #[test]
    fn products_agree_with_glam() {
        let a = Quaternion::new(0.3, -0.2, 0.9, 0.1);
        let b = Quaternion::new(-0.5, 0.4, 0.2, -0.7);
        let g = DQuat::from(a) * DQuat::from(b);
        assert!(close(a * b, g.into(), 1e-15));
        let r = Quaternion::from_axis_angle(DVec3::new(1.0, 2.0, -0.5), 1.1).unwrap();
        let v = DVec3::new(0.2, -1.0, 3.0);
        assert!((r.rotate(v) - DQuat::from(r) * v).length() < 1e-14);
    }

    #[test]
    fn exp_log_round_trip() {
        let q = Quaternion::new(-0.4, 0.1, 0.8, -0.3);
        assert!(close(q.log().unwrap().exp(), q, 1e-15));
        let tiny = Quaternion::new(1.0, 1e-13, 0.0, 0.0);
        assert!(close(
            tiny.log().unwrap(),
            Quaternion::new(0.0, 1e-13, 0.0, 0.0),
            1e-28
        ));
        assert!(Quaternion::new(-1.0, 0.0, 0.0, 0.0).log().is_err());
        assert!(Quaternion::ZERO.log().is_err());
        assert!(Quaternion::ZERO.inverse().is_err());
    }

    #[test]
    fn axis_angle_rotates_by_the_angle() {
        let q = Quaternion::from_axis_angle(DVec3::Z, std::f64::consts::FRAC_PI_2).unwrap();
        assert!((q.rotate(DVec3::X) - DVec3::Y).length() < 1e-15);
        assert!(Quaternion::from_axis_angle(DVec3::ZERO, 1.0).is_err());
    }
}
