//! The algebra of a space on raw coordinates: Hamilton quaternions for `quaternion` and
//! `sphere` (points as pure quaternions), split quaternions for `split`, `hyperbolic` and
//! `lorentzian`. Used by the `definition` method and by squad's inner quadrangle points.

use crate::error::{AlgebraError, Result};
use crate::num::{asinhc, dot2};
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

/// `a b` in the algebra of `space` with every component summed in twice the working
/// precision (`dot2`) and rounded once: for nearly antipodal keys and for points far from the
/// origin the plain product loses the small quotient `a⁻¹b − c` to cancellation.
pub fn mul_accurate(space: Space, a: &Coords, b: &Coords) -> Coords {
    let r = |t: [(f64, f64); 4]| {
        let (hi, lo) = dot2(&t);
        hi + lo
    };
    // Hamilton: i² = j² = k² = −1; split: i² = −1, j² = k² = +1, jk = −i, kj = +i (1.1.15).
    let (sw, sx) = if space.is_minkowski() {
        (1.0, -1.0)
    } else {
        (-1.0, 1.0)
    };
    [
        r([
            (a[0], b[0]),
            (-a[1], b[1]),
            (sw * a[2], b[2]),
            (sw * a[3], b[3]),
        ]),
        r([
            (a[0], b[1]),
            (a[1], b[0]),
            (sx * a[2], b[3]),
            (-sx * a[3], b[2]),
        ]),
        r([(a[0], b[2]), (a[2], b[0]), (a[3], b[1]), (-a[1], b[3])]),
        r([(a[0], b[3]), (a[3], b[0]), (a[1], b[2]), (-a[2], b[1])]),
    ]
}

/// `log(a⁻¹ b)` for two points of `space`, the "difference" of two points. The quotient is
/// taken to be of norm 1 (as it is for points of the space): recomputing its norm from
/// coordinates would lose all precision for points far out on H₀² or S₁². The quotient and the
/// square of its vector part are formed in twice the working precision.
///
/// # Errors
/// [`crate::Error::Algebra`] ([`AlgebraError::QuotientNoLog`]) where the quotient has no logarithm: a negative real Hamilton
/// quaternion, or a split quaternion with `w < 0` and a spacelike or lightlike vector part.
pub fn log_quotient(space: Space, a: &Coords, b: &Coords) -> Result<Coords> {
    let q = mul_accurate(space, &unit_inverse(space, a), b);
    let (w, v) = (q[0], [0.0, q[1], q[2], q[3]]);
    // V² in the algebra: −|V|² (Hamilton), ⟨V,V⟩_L (split).
    let sq = if space.is_minkowski() {
        Space::Lorentzian.form_accurate(&v, &v)
    } else {
        -Space::Sphere.form_accurate(&v, &v)
    };
    let ratio = if sq < 0.0 {
        let m = (-sq).sqrt();
        m.atan2(w) / m
    } else if w > 0.0 {
        asinhc(sq.sqrt())
    } else {
        return Err(AlgebraError::QuotientNoLog {
            quotient: q,
            lightlike: sq == 0.0,
        }
        .into());
    };
    Ok(v.map(|c| c * ratio))
}

/// [`log_quotient`] for two points that an [`crate::Arc`] joins, where the logarithm exists;
/// zero where it does not (unreachable for arcs made by `Arc::new`/`Arc::unflipped`).
pub fn log_quotient_accurate(space: Space, a: &Coords, b: &Coords) -> Coords {
    log_quotient(space, a, b).unwrap_or([0.0; 4])
}
