//! The geodesic between two points of one space: the closed form of SPEC §3 that covers all
//! five spaces, computed once per segment.
//!
//! With `κ = ⟨q₀,q₀⟩`, `c = ⟨q₀,q₁⟩/κ`, the tangent `u = q₁ − c q₀` and `‖u‖ = √|⟨u,u⟩|`
//! (`κ⟨u,u⟩ = 1 − c²`, so `c` alone picks the regime):
//! - elliptic (`|c| < 1`): `q(h) = q₀ cos(hθ) + u sin(hθ)/sin θ`, `θ = atan2(‖u‖, c)`;
//! - hyperbolic (`c > 1`): `q(h) = q₀ cosh(hφ) + u sinh(hφ)/sinh φ`, `φ = asinh ‖u‖`;
//! - parabolic (`c = 1`, `u` null): `q(h) = q₀ + h u`.
//!
//! These are (2.10)/(3.11) rearranged. `‖u‖` is computed from `u` itself, never from
//! `√(1 − c²)`, which loses all precision for close keys. The regime is picked by the sign
//! of `κ⟨u,u⟩` as computed; the three formulas agree in the limit, so a nearly parabolic pair
//! is evaluated continuously whichever side of zero rounding puts it.

use crate::space::{Coords, Space};

/// Keys closer than this (in `‖u‖`, i.e. radians) to antipodal are refused: the arc between
/// them is not determined by the data.
pub const ANTIPODAL_TOLERANCE: f64 = 1e-10;

/// Which of the three closed forms an arc uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Regime {
    /// `|c| < 1`: cos/sin (rotations, great circles, spacelike geodesics of S₁²).
    Elliptic,
    /// `c = 1` with a null tangent (or equal keys): linear in `h`.
    Parabolic,
    /// `c > 1`: cosh/sinh (boosts, geodesics of H₀², timelike geodesics of S₁²).
    Hyperbolic,
}

impl Regime {
    /// `elliptic`, `parabolic` or `hyperbolic`.
    pub fn name(self) -> &'static str {
        match self {
            Regime::Elliptic => "elliptic",
            Regime::Parabolic => "parabolic",
            Regime::Hyperbolic => "hyperbolic",
        }
    }

    /// The generalised `(cos x, sin x)`: `(cos, sin)`, `(1, x)` (dual numbers) or
    /// `(cosh, sinh)`.
    #[inline]
    pub fn trig(self, x: f64) -> (f64, f64) {
        match self {
            Regime::Elliptic => {
                let (s, c) = x.sin_cos();
                (c, s)
            }
            Regime::Parabolic => (1.0, x),
            Regime::Hyperbolic => (x.cosh(), x.sinh()),
        }
    }

    /// The product of two generalised complex numbers `a + ι b` with `ι² = −1` (complex),
    /// `0` (dual) or `+1` (split-complex, 3.19–3.25). With unit factors this is the De Moivre
    /// step `Zᵏ⁺¹ = Zᵏ Z`.
    #[inline]
    pub fn mul(self, a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
        let sq = match self {
            Regime::Elliptic => -1.0,
            Regime::Parabolic => 0.0,
            Regime::Hyperbolic => 1.0,
        };
        (a.0 * b.0 + sq * a.1 * b.1, a.0 * b.1 + a.1 * b.0)
    }
}

/// Why two points cannot be joined.
#[derive(Clone, Debug, PartialEq)]
pub enum ArcError {
    /// `c < 0` and `u ≈ 0`: antipodal points (sphere) or `q₁ = −q₀` without a sign flip.
    Antipodal { c: f64 },
    /// `c ≤ −1` on an indefinite form: no geodesic joins the points (de Sitter sphere, or
    /// split quaternions whose quotient has no logarithm).
    NoGeodesic { c: f64 },
}

impl ArcError {
    /// The one-line reason for a message about `space`.
    pub fn describe(&self, space: Space) -> String {
        match (self, space) {
            (ArcError::Antipodal { .. }, Space::Sphere) => {
                "are antipodal on the sphere: no unique great arc joins them".into()
            }
            (ArcError::Antipodal { .. }, _) => {
                "are negatives of each other: no unique arc joins them".into()
            }
            (ArcError::NoGeodesic { c }, Space::Lorentzian) => format!(
                "have ⟨p,q⟩_L = {c} ≤ −1 on the de Sitter sphere: no geodesic joins them (use --method bezier, the projection method of thesis ch. 4)"
            ),
            (ArcError::NoGeodesic { c }, _) => format!(
                "have ⟨p,q⟩ = {c} ≤ −1: p⁻¹q has no logarithm, so no MSlerp joins them without a sign flip"
            ),
        }
    }
}

/// The set-up of the geodesic from `q0` to `q1`: everything a sample needs but `h`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arc {
    /// The space of both points.
    pub space: Space,
    /// Start point.
    pub q0: Coords,
    /// End point, after the shortest-path sign flip where one was made.
    pub q1: Coords,
    /// `c = ⟨q₀,q₁⟩/κ` (after the flip).
    pub c: f64,
    /// The tangent `u = q₁ − c q₀`.
    pub u: Coords,
    /// `‖u‖ = √|⟨u,u⟩|`.
    pub norm_u: f64,
    /// The regime, by the sign of `κ⟨u,u⟩` as computed.
    pub regime: Regime,
    /// `θ` (elliptic), `φ` (hyperbolic) or `1` (parabolic: the dual-number "angle" for which
    /// [`Regime::trig`] gives `(1, h)`).
    pub angle: f64,
    /// Whether `q1` was negated (groups only, when `c < 0`).
    pub flipped: bool,
}

#[inline]
pub(crate) fn axpy(a: f64, x: &Coords, b: f64, y: &Coords) -> Coords {
    [
        a * x[0] + b * y[0],
        a * x[1] + b * y[1],
        a * x[2] + b * y[2],
        a * x[3] + b * y[3],
    ]
}

fn euclid_norm_squared(p: &Coords) -> f64 {
    p.iter().map(|v| v * v).sum()
}

/// `κ⟨u,u⟩` (`= 1 − c²` for points on the quadric), computed the more accurate of two ways.
///
/// From `u` itself the absolute error is about `ε|u|²` (Euclidean): exact in relative terms on
/// the definite spaces and for close keys, where `1 − c²` loses everything (SPEC §3). On the
/// indefinite forms a large `u` can have a small Lorentz norm (points far out on H₀² or S₁²),
/// and then `(1 − c)(1 + c)`, with error about `2|c|·ε|q₀||q₁|`, is the accurate one.
fn tangent_norm_squared(space: Space, q0: &Coords, q1: &Coords, u: &Coords, c: f64) -> f64 {
    let from_u = space.kappa() * space.form(u, u);
    if matches!(space, Space::Quaternion | Space::Sphere) {
        return from_u;
    }
    let err_u = euclid_norm_squared(u);
    let err_c = 2.0 * c.abs() * (euclid_norm_squared(q0) * euclid_norm_squared(q1)).sqrt() + 1.0;
    if err_c < err_u {
        (1.0 - c) * (1.0 + c)
    } else {
        from_u
    }
}

impl Arc {
    /// The shortest arc: on `quaternion` and `split`, `q1` is replaced by `−q1` when `c < 0`
    /// (same rotation). Errors: antipodal points of the sphere; `c ≤ −1` on the de Sitter
    /// sphere.
    pub fn new(space: Space, q0: Coords, q1: Coords) -> Result<Arc, ArcError> {
        Self::build(space, q0, q1, space.is_group())
    }

    /// The arc from `q0` to `q1` as given, with no sign flip (the slerps inside squad, SPEC
    /// §5). Errors as [`Arc::new`], and also `q1 = −q0` on `quaternion` and `c ≤ −1` on
    /// `split`.
    pub fn unflipped(space: Space, q0: Coords, q1: Coords) -> Result<Arc, ArcError> {
        Self::build(space, q0, q1, false)
    }

    fn build(space: Space, q0: Coords, q1: Coords, flip: bool) -> Result<Arc, ArcError> {
        let kappa = space.kappa();
        let mut c = space.form(&q0, &q1) / kappa;
        let mut q1 = q1;
        let mut flipped = false;
        if flip && c < 0.0 {
            q1 = q1.map(|v| -v);
            c = -c;
            flipped = true;
        }
        let u = axpy(1.0, &q1, -c, &q0);
        let sq = tangent_norm_squared(space, &q0, &q1, &u, c);
        let norm_u = sq.abs().sqrt();
        if c < 0.0 && sq <= 0.0 {
            return Err(
                if space.form(&u, &u) == 0.0 && u.iter().all(|&v| v == 0.0) {
                    ArcError::Antipodal { c }
                } else {
                    ArcError::NoGeodesic { c }
                },
            );
        }
        if c < 0.0 && norm_u <= ANTIPODAL_TOLERANCE {
            return Err(ArcError::Antipodal { c });
        }
        let (regime, angle) = if sq > 0.0 {
            (Regime::Elliptic, norm_u.atan2(c))
        } else if sq < 0.0 {
            (Regime::Hyperbolic, norm_u.asinh())
        } else {
            (Regime::Parabolic, 1.0)
        };
        Ok(Arc {
            space,
            q0,
            q1,
            c,
            u,
            norm_u,
            regime,
            angle,
            flipped,
        })
    }

    /// The length of the arc in the metric of the space: `θ`, `φ`, or 0 for a null arc.
    pub fn length(&self) -> f64 {
        match self.regime {
            Regime::Parabolic => 0.0,
            _ => self.angle,
        }
    }

    /// `(a, b)` with `q(h) = a q₀ + b u`: `(cos hθ, sin hθ / sin θ)`, `(1, h)` or
    /// `(cosh hφ, sinh hφ / sinh φ)`.
    #[inline]
    pub fn coefficients(&self, h: f64) -> (f64, f64) {
        let (ch, sh) = self.regime.trig(h * self.angle);
        let s1 = self.regime.trig(self.angle).1;
        (ch, sh / s1)
    }

    /// The point at `h` by the closed form (exact at `h = 0`; `q1` to rounding at `h = 1`).
    #[inline]
    pub fn eval(&self, h: f64) -> Coords {
        let (a, b) = self.coefficients(h);
        axpy(a, &self.q0, b, &self.u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regimes_by_c() {
        let s = Space::Lorentzian;
        let p = [0.0, 0.0, 1.0, 0.0];
        // spacelike geodesic
        let q = [0.0, 0.0, 0.0, 1.0];
        assert_eq!(Arc::new(s, p, q).unwrap().regime, Regime::Elliptic);
        // timelike geodesic: (sinh r, cosh r, 0)
        let r = 0.8f64;
        let q = [0.0, r.sinh(), r.cosh(), 0.0];
        let a = Arc::new(s, p, q).unwrap();
        assert_eq!(a.regime, Regime::Hyperbolic);
        assert!((a.angle - r).abs() < 1e-15);
        // null geodesic: p + t(1,0,1)
        let q = [0.0, 0.5, 1.0, 0.5];
        assert_eq!(Arc::new(s, p, q).unwrap().regime, Regime::Parabolic);
        // no geodesic: c = −cosh r
        let q = [0.0, r.sinh(), -r.cosh(), 0.0];
        assert!(matches!(
            Arc::new(s, p, q),
            Err(ArcError::NoGeodesic { .. })
        ));
        let q = [0.0, 0.0, -1.0, 0.0];
        assert!(Arc::new(s, p, q).is_err());
        // sphere antipodal
        assert!(matches!(
            Arc::new(Space::Sphere, p, [0.0, 0.0, -1.0, 0.0]),
            Err(ArcError::Antipodal { .. })
        ));
        // quaternion: flipped, constant
        let one = [1.0, 0.0, 0.0, 0.0];
        let a = Arc::new(Space::Quaternion, one, [-1.0, 0.0, 0.0, 0.0]).unwrap();
        assert!(a.flipped && a.eval(0.5) == one);
        assert!(Arc::unflipped(Space::Quaternion, one, [-1.0, 0.0, 0.0, 0.0]).is_err());
    }
}
