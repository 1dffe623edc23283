//! The algebra of a space on raw coordinates: Hamilton quaternions for `quaternion` and
//! `sphere` (points as pure quaternions), split quaternions for `split`, `hyperbolic` and
//! `lorentzian`. Used by the `definition` method and by squad's inner quadrangle points.

use crate::error::Result;
use crate::quaternion::Quaternion;
use crate::space::{Coords, Space};
use crate::split::SplitQuaternion;

/// `a b` in the algebra of `space`.
#[inline]
pub fn mul(space: Space, a: &Coords, b: &Coords) -> Coords {
    if space.is_minkowski() {
        (SplitQuaternion::from_array(*a) * SplitQuaternion::from_array(*b)).to_array()
    } else {
        (Quaternion::from_array(*a) * Quaternion::from_array(*b)).to_array()
    }
}

/// `a⁻¹`: on the point spaces `−p` (S², H₀²) or `p` (S₁²), SPEC §5.
pub fn inverse(space: Space, a: &Coords) -> Result<Coords> {
    if space.is_minkowski() {
        SplitQuaternion::from_array(*a)
            .inverse()
            .map(|q| q.to_array())
    } else {
        Quaternion::from_array(*a).inverse().map(|q| q.to_array())
    }
}

/// `log a` (principal; errors where none exists).
pub fn log(space: Space, a: &Coords) -> Result<Coords> {
    if space.is_minkowski() {
        SplitQuaternion::from_array(*a).log().map(|q| q.to_array())
    } else {
        Quaternion::from_array(*a).log().map(|q| q.to_array())
    }
}

/// `exp a`.
#[inline]
pub fn exp(space: Space, a: &Coords) -> Coords {
    if space.is_minkowski() {
        SplitQuaternion::from_array(*a).exp().to_array()
    } else {
        Quaternion::from_array(*a).exp().to_array()
    }
}

/// `a⁻¹` for a point of `space` (on its quadric), without recomputing the norm: `ā` on the
/// groups, `−p` on S² and H₀², `p` on S₁².
#[inline]
pub fn unit_inverse(space: Space, a: &Coords) -> Coords {
    let n = if space == Space::Lorentzian {
        -1.0
    } else {
        1.0
    };
    [a[0] * n, -a[1] * n, -a[2] * n, -a[3] * n]
}

/// `log(a⁻¹ b)` for two points of `space`, the "difference" of two points. The quotient is
/// taken to be of norm 1 (as it is for points of the space): recomputing its norm from
/// coordinates would lose all precision for points far out on H₀² or S₁².
pub fn log_quotient(space: Space, a: &Coords, b: &Coords) -> Result<Coords> {
    let q = mul(space, &unit_inverse(space, a), b);
    if space.is_minkowski() {
        SplitQuaternion::from_array(q)
            .log_unit()
            .map(|q| q.to_array())
    } else {
        Quaternion::from_array(q).log_unit().map(|q| q.to_array())
    }
}
