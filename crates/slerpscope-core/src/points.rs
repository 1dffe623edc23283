//! Points of the spaces as types of their own: [`SpherePoint`] (S²), [`HyperbolicPoint`]
//! (the upper sheet H₀²⁺), [`DeSitterPoint`] (the Lorentzian sphere S₁²) and
//! [`UnitSplitQuaternion`] (the group of unit timelike split quaternions). Rotations (S³) are
//! glam's [`glam::DQuat`], with [`crate::slerp`] and [`crate::SquadCurve`].
//!
//! Each type holds a point that [`Point::new`] accepted, so its value always lies on its
//! quadric; [`SpacePoint`] is what they share: the typed slerp (2.10)/(3.11) and curves
//! through typed keys. A [`Point`] (the space as a run-time value) is one `into()` away.

use crate::any_curve::{build_curve, AnyCurve, Method};
use crate::error::{Error, Result};
use crate::slerp::{arcs_between, eval_arc, Variant};
use crate::space::{Coords, Point, Space};
use crate::split::SplitQuaternion;
use glam::DVec3;

mod sealed {
    pub trait Sealed {}
}

/// What the typed points share: validated on construction, the typed slerp (2.10)/(3.11)
/// and curves through typed keys. Sealed: [`SpherePoint`], [`HyperbolicPoint`],
/// [`DeSitterPoint`] and [`UnitSplitQuaternion`] are all there are.
///
/// ```
/// use glam::DVec3;
/// use slerpscope_core::{Curve, HyperbolicPoint, Method, Point, SpacePoint, Variant};
/// let a = HyperbolicPoint::try_new(DVec3::new(1.0, 0.0, 0.0))?;
/// let r = 0.5f64;
/// let b = HyperbolicPoint::try_new(DVec3::new(r.cosh(), r.sinh(), 0.0))?;
/// let m = a.slerp(b, 0.5)?; // the geodesic's midpoint, at distance r/2 from both
/// assert!((m.coords().y - (0.5 * r).sinh()).abs() < 1e-15);
/// let p: Point = m.into();
/// assert_eq!(HyperbolicPoint::try_from(p)?, m);
/// let curve = HyperbolicPoint::curve(&[a, b, m], Method::Squad, Variant::default())?;
/// assert_eq!(curve.segment_count(), 2);
/// # Ok::<(), slerpscope_core::Error>(())
/// ```
pub trait SpacePoint: sealed::Sealed + Copy + Into<Point> + TryFrom<Point, Error = Error> {
    /// The space of the type.
    const SPACE: Space;

    /// `[w, x, y, z]` (`w = 0` on the point spaces), as [`Point::coords`].
    fn to_coords(self) -> Coords {
        self.into().coords()
    }

    /// The point at `t` of the geodesic from `self` to `other` (slerp (2.10), MSlerp (3.11)),
    /// as piecewise slerp through the two evaluates it: the shortest arc on the group, the
    /// variant [`Variant::default`]; `t` outside `[0, 1]` extrapolates along the geodesic.
    ///
    /// # Errors
    /// [`Error::KeyPair`] where no geodesic joins the points (antipodal on the sphere,
    /// `⟨p,q⟩_L ≤ −1` on the de Sitter sphere), [`Error::NotFinite`] for a non-finite `t`.
    fn slerp(self, other: Self, t: f64) -> Result<Self> {
        self.slerp_variant(other, t, Variant::default())
    }

    /// [`SpacePoint::slerp`] by one of the five variants.
    ///
    /// # Errors
    /// As [`SpacePoint::slerp`].
    fn slerp_variant(self, other: Self, t: f64, variant: Variant) -> Result<Self> {
        if !t.is_finite() {
            return Err(Error::NotFinite {
                name: "t",
                value: t,
            });
        }
        let keys = crate::slerp::fix_signs(Self::SPACE, &[self.to_coords(), other.to_coords()]);
        let arc = arcs_between(Self::SPACE, &keys, false)?[0];
        Ok(Self::from_sample(eval_arc(&arc, variant, t)))
    }

    /// The curve of `method` through typed keys ([`build_curve`]).
    ///
    /// # Errors
    /// As [`build_curve`].
    fn curve(keys: &[Self], method: Method, variant: Variant) -> Result<AnyCurve> {
        let pts: Vec<Point> = keys.iter().map(|&k| k.into()).collect();
        build_curve(method, &pts, variant)
    }

    /// A sample of a curve of this space as the typed point (no check: samples stay on the
    /// quadric by construction, and [`crate::sample`] checks them).
    #[doc(hidden)]
    fn from_sample(c: Coords) -> Self;
}

fn wrong_space(p: &Point, want: Space) -> Error {
    Error::WrongSpace {
        expected: want,
        got: p.space(),
    }
}

macro_rules! vector_point {
    ($(#[$doc:meta])* $name:ident, $space:expr) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct $name(DVec3);

        impl $name {
            /// Validates `v` as a point of the space, exactly as [`Point::new`] does (the
            /// accepted point is scaled exactly onto the quadric).
            ///
            /// # Errors
            /// [`Error::Point`], naming the rule that failed.
            pub fn try_new(v: DVec3) -> Result<Self> {
                Point::new($space, &v.to_array()).map(|p| Self::from_sample(p.coords()))
            }

            /// Like [`Self::try_new`], but a point off the quadric is first projected onto it
            /// by scaling ([`Point::normalized`]).
            ///
            /// # Errors
            /// As [`Point::normalized`].
            pub fn normalized(v: DVec3) -> Result<Self> {
                Point::normalized($space, &v.to_array()).map(|p| Self::from_sample(p.coords()))
            }

            /// The coordinates `(x, y, z)`.
            pub fn coords(self) -> DVec3 {
                self.0
            }
        }

        impl sealed::Sealed for $name {}

        impl SpacePoint for $name {
            const SPACE: Space = $space;
            fn from_sample(c: Coords) -> Self {
                Self(DVec3::new(c[1], c[2], c[3]))
            }
        }

        impl From<$name> for Point {
            fn from(p: $name) -> Point {
                let v = p.0;
                Point::from_coords_unchecked($space, [0.0, v.x, v.y, v.z])
            }
        }

        impl TryFrom<Point> for $name {
            type Error = Error;
            /// # Errors
            /// [`Error::WrongSpace`] for a point of another space.
            fn try_from(p: Point) -> Result<Self> {
                if p.space() == $space {
                    Ok(Self::from_sample(p.coords()))
                } else {
                    Err(wrong_space(&p, $space))
                }
            }
        }

        impl From<$name> for DVec3 {
            fn from(p: $name) -> DVec3 {
                p.0
            }
        }
    };
}

vector_point!(
    /// A point of the unit sphere S² (`x² + y² + z² = 1`).
    SpherePoint,
    Space::Sphere
);
vector_point!(
    /// A point of the upper sheet H₀²⁺ of the hyperbolic sphere (`−x² + y² + z² = −1`,
    /// `x > 0`).
    HyperbolicPoint,
    Space::Hyperbolic
);
vector_point!(
    /// A point of the Lorentzian (de Sitter) sphere S₁² (`−x² + y² + z² = 1`).
    DeSitterPoint,
    Space::Lorentzian
);

/// A unit timelike split quaternion (`N = w² + x² − y² − z² = 1`): the group in which MSlerp
/// and MSquad interpolate Lorentz transformations (ch. 3).
///
/// ```
/// use glam::DVec3;
/// use slerpscope_core::{SpacePoint, SplitQuaternion, UnitSplitQuaternion};
/// let a = UnitSplitQuaternion::IDENTITY;
/// let b = UnitSplitQuaternion::try_new(SplitQuaternion::from_boost(DVec3::Y, 1.0)?)?;
/// let m = a.slerp(b, 0.5)?; // half the boost
/// let half = SplitQuaternion::from_boost(DVec3::Y, 0.5)?;
/// assert!((m.get().to_array()[0] - half.to_array()[0]).abs() < 1e-15);
/// assert!(((m * m).get().to_array()[2] - b.get().to_array()[2]).abs() < 1e-15);
/// # Ok::<(), slerpscope_core::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitSplitQuaternion(SplitQuaternion);

impl UnitSplitQuaternion {
    /// `1`.
    pub const IDENTITY: Self = Self(SplitQuaternion::IDENTITY);

    /// Validates `q` as a unit timelike split quaternion, exactly as [`Point::new`] does.
    ///
    /// # Errors
    /// [`Error::Point`], naming the rule that failed.
    pub fn try_new(q: SplitQuaternion) -> Result<Self> {
        Point::new(Space::Split, &q.to_array()).map(|p| Self::from_sample(p.coords()))
    }

    /// Like [`Self::try_new`], but a timelike `q` off `N = 1` is first scaled onto it.
    ///
    /// # Errors
    /// As [`Point::normalized`] (a spacelike or lightlike `q` stays an error).
    pub fn normalized(q: SplitQuaternion) -> Result<Self> {
        Point::normalized(Space::Split, &q.to_array()).map(|p| Self::from_sample(p.coords()))
    }

    /// The split quaternion.
    #[must_use]
    pub fn get(self) -> SplitQuaternion {
        self.0
    }

    /// The inverse, `q̄` (no division: `N = 1`).
    #[must_use]
    pub fn inverse(self) -> Self {
        Self(self.0.conjugate())
    }
}

impl std::ops::Mul for UnitSplitQuaternion {
    type Output = Self;
    /// The product of two unit split quaternions is one (`N(ab) = N(a) N(b)`).
    fn mul(self, o: Self) -> Self {
        Self(self.0 * o.0)
    }
}

impl sealed::Sealed for UnitSplitQuaternion {}

impl SpacePoint for UnitSplitQuaternion {
    const SPACE: Space = Space::Split;
    fn from_sample(c: Coords) -> Self {
        Self(SplitQuaternion::from_array(c))
    }
}

impl From<UnitSplitQuaternion> for Point {
    fn from(q: UnitSplitQuaternion) -> Point {
        Point::from_coords_unchecked(Space::Split, q.0.to_array())
    }
}

impl From<UnitSplitQuaternion> for SplitQuaternion {
    fn from(q: UnitSplitQuaternion) -> SplitQuaternion {
        q.0
    }
}

impl TryFrom<Point> for UnitSplitQuaternion {
    type Error = Error;
    /// # Errors
    /// [`Error::WrongSpace`] for a point of another space.
    fn try_from(p: Point) -> Result<Self> {
        if p.space() == Space::Split {
            Ok(Self::from_sample(p.coords()))
        } else {
            Err(wrong_space(&p, Space::Split))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::Curve;

    #[test]
    fn typed_points_round_trip_through_point() {
        let s = SpherePoint::try_new(DVec3::new(0.6, 0.8, 0.0)).unwrap();
        let p: Point = s.into();
        assert_eq!(p.space(), Space::Sphere);
        assert_eq!(SpherePoint::try_from(p).unwrap(), s);
        assert!(matches!(
            HyperbolicPoint::try_from(p),
            Err(Error::WrongSpace { .. })
        ));
        let d = DeSitterPoint::try_new(DVec3::new(0.0, 0.0, 1.0)).unwrap();
        assert_eq!(DeSitterPoint::try_from(Point::from(d)).unwrap(), d);
        // the same validation (and the same words) as Point::new
        let bad = DVec3::new(1.0, 1.0, 0.0);
        assert_eq!(
            SpherePoint::try_new(bad).unwrap_err(),
            Point::new(Space::Sphere, &bad.to_array()).unwrap_err()
        );
        assert!(HyperbolicPoint::try_new(DVec3::new(-1.0, 0.0, 0.0)).is_err());
        assert!(SpherePoint::normalized(bad).is_ok());
    }

    fn check_slerp<P: SpacePoint + std::fmt::Debug + PartialEq>(a: P, b: P) {
        for v in Variant::ALL {
            let curve = P::curve(&[a, b], Method::Slerp, v).unwrap();
            for k in 0..=16 {
                let t = k as f64 / 16.0;
                let typed = a.slerp_variant(b, t, v).unwrap();
                let by_point = Curve::eval(&curve, t).unwrap();
                assert_eq!(typed.to_coords(), by_point, "{v} t={t}");
            }
        }
    }

    #[test]
    fn typed_slerp_is_the_point_path_bit_for_bit() {
        let r = 0.9f64;
        check_slerp(
            SpherePoint::try_new(DVec3::X).unwrap(),
            SpherePoint::normalized(DVec3::new(0.3, -1.0, 2.0)).unwrap(),
        );
        check_slerp(
            HyperbolicPoint::try_new(DVec3::X).unwrap(),
            HyperbolicPoint::try_new(DVec3::new(r.cosh(), 0.0, r.sinh())).unwrap(),
        );
        check_slerp(
            DeSitterPoint::try_new(DVec3::Z).unwrap(),
            DeSitterPoint::try_new(DVec3::new(r.sinh(), 0.0, r.cosh())).unwrap(),
        );
        check_slerp(
            UnitSplitQuaternion::IDENTITY,
            UnitSplitQuaternion::try_new(SplitQuaternion::from_boost(DVec3::Z, 0.7).unwrap())
                .unwrap(),
        );
        // no geodesic: the error names the pair
        let p = DeSitterPoint::try_new(DVec3::Z).unwrap();
        let q = DeSitterPoint::try_new(DVec3::new(r.sinh(), 0.0, -r.cosh())).unwrap();
        assert!(matches!(p.slerp(q, 0.5), Err(Error::KeyPair { .. })));
        assert!(p.slerp(p, f64::NAN).is_err());
    }
}
