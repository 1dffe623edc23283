//! The geodesic between two points of one space: one closed form that covers all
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

use crate::num::two_prod;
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
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Regime::Elliptic => "elliptic",
            Regime::Parabolic => "parabolic",
            Regime::Hyperbolic => "hyperbolic",
        }
    }

    /// `ι²` of the generalised complex numbers `a + ι b` of the regime: `−1` (complex),
    /// `0` (dual) or `+1` (split-complex, 3.19–3.25). The one encoding of the regime as a
    /// number: the De Moivre step [`Regime::mul`] and the dense kernels read it from here.
    #[inline]
    #[must_use]
    pub const fn iota_squared(self) -> f64 {
        match self {
            Regime::Elliptic => -1.0,
            Regime::Parabolic => 0.0,
            Regime::Hyperbolic => 1.0,
        }
    }

    /// The regime's code in the GPU tables: `0` elliptic, `1` parabolic, `2` hyperbolic
    /// (`ι² + 1`).
    #[inline]
    #[must_use]
    pub const fn code(self) -> u32 {
        match self {
            Regime::Elliptic => 0,
            Regime::Parabolic => 1,
            Regime::Hyperbolic => 2,
        }
    }

    /// The generalised `(cos x, sin x)`: `(cos, sin)`, `(1, x)` (dual numbers) or
    /// `(cosh, sinh)`.
    #[inline]
    #[must_use]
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
    #[must_use]
    pub fn mul(self, a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
        let sq = self.iota_squared();
        (a.0 * b.0 + sq * a.1 * b.1, a.0 * b.1 + a.1 * b.0)
    }
}

/// Why two points of `space` cannot be joined. `Display` continues the sentence "keys i and
/// j …" ("are antipodal on the sphere: …").
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ArcError {
    /// `c < 0` and `u ≈ 0`: antipodal points (sphere) or `q₁ = −q₀` without a sign flip.
    #[error("{}", describe(self))]
    Antipodal { space: Space, c: f64 },
    /// `c ≤ −1` on an indefinite form: no geodesic joins the points (de Sitter sphere, or
    /// split quaternions whose quotient has no logarithm).
    #[error("{}", describe(self))]
    NoGeodesic { space: Space, c: f64 },
}

fn describe(e: &ArcError) -> String {
    match *e {
        ArcError::Antipodal {
            space: Space::Sphere,
            ..
        } => "are antipodal on the sphere: no unique great arc joins them".into(),
        ArcError::Antipodal { .. } => "are negatives of each other: no unique arc joins them".into(),
        ArcError::NoGeodesic {
            space: Space::Lorentzian,
            c,
        } => format!(
            "have ⟨p,q⟩_L = {} ≤ −1 on the de Sitter sphere: no geodesic joins them",
            crate::error::fmt_num(c)
        ),
        ArcError::NoGeodesic { c, .. } => format!(
            "have ⟨p,q⟩ = {} ≤ −1: p⁻¹q has no logarithm, so no MSlerp joins them without a sign flip",
            crate::error::fmt_num(c)
        ),
    }
}

impl ArcError {
    /// What a front end may suggest: the projection method of chapter 4 where no geodesic of
    /// the de Sitter sphere joins the keys.
    #[must_use]
    pub fn advice(&self) -> Option<crate::error::Advice> {
        matches!(
            self,
            ArcError::NoGeodesic {
                space: Space::Lorentzian,
                ..
            }
        )
        .then_some(crate::error::Advice::ProjectionMethod)
    }

    /// The error as one about the keys `first` and `second`.
    #[must_use]
    pub fn at_keys(&self, first: usize, second: usize) -> crate::Error {
        crate::Error::KeyPair {
            first,
            second,
            reason: self.to_string(),
            advice: self.advice(),
        }
    }
}

/// The set-up of the geodesic from `q0` to `q1`: everything a sample needs but `h`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arc {
    /// The space of both points.
    space: Space,
    /// Start point.
    q0: Coords,
    /// End point, after the shortest-path sign flip where one was made.
    q1: Coords,
    /// `c = ⟨q₀,q₁⟩/κ` (after the flip), rounded from the double-length value used inside.
    c: f64,
    /// The tangent `u = q₁ − c q₀`.
    u: Coords,
    /// `‖u‖ = √|⟨u,u⟩|`.
    norm_u: f64,
    /// The regime, by the sign of `κ⟨u,u⟩` as computed.
    regime: Regime,
    /// `θ` (elliptic), `φ` (hyperbolic) or `1` (parabolic: the dual-number "angle" for which
    /// [`Regime::trig`] gives `(1, h)`).
    angle: f64,
    /// Whether `q1` was negated (groups only, when `c < 0`).
    flipped: bool,
    /// The unit tangent `u/‖u‖` (elliptic), `u` (parabolic), unused (hyperbolic).
    e1: Coords,
    /// `(cos θ, sin θ)`, `(cosh φ, sinh φ)` or `(1, 1)`: [`Regime::trig`] of the angle.
    t1: (f64, f64),
    /// `t1.1`.
    s1: f64,
    /// `(e^φ, e^{−φ})` for hyperbolic arcs with `φ > 1`, where powers are kept in the light-cone
    /// basis (see [`Power::Cone`]).
    cone: Option<(f64, f64)>,
}

/// A power `Zᵏ` of the generalised complex number of an arc, i.e. the pair
/// `(C(x), S(x))` = `(cos x, sin x)`, `(1, x)` or `(cosh x, sinh x)` at `x = kθ/N`, as a
/// variant computes it (directly or by De Moivre's recurrence).
///
/// Hyperbolic arcs longer than `φ = 1` keep their powers in the light-cone (idempotent)
/// basis `(1 ± j)/2` of the split-complex numbers, `Cone(eˣ, e⁻ˣ)`: there the product is
/// componentwise, and the sample `(sinh((1−h)φ) q₀ + sinh(hφ) q₁)/sinh φ` is formed from
/// exponentials with no cancellation, while `sinh φ cosh x − cosh φ sinh x` would cancel
/// catastrophically.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Power {
    /// `(C(x), S(x))`.
    Trig(f64, f64),
    /// `(eˣ, e⁻ˣ)` (hyperbolic arcs with `φ > 1`).
    Cone(f64, f64),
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
/// Both are formed in twice the working precision; what limits them is the rounding of the
/// keys themselves, whose forms are `κ(1 ± ε·|q|²)`. From `u` the error is then about
/// `ε(|q₁|² + c²|q₀|²)`: exact in relative terms on the definite spaces and for close keys,
/// where `1 − c²` loses everything. On the indefinite forms a large `u` can have a small
/// Lorentz norm (points far out on H₀² or S₁²), and then `(1 − c)(1 + c)`, with error about
/// `2|c|·ε|q₀||q₁|`, is the accurate one.
fn tangent_norm_squared(space: Space, q0: &Coords, q1: &Coords, u: &Coords, c: (f64, f64)) -> f64 {
    let from_u = space.kappa() * space.form_accurate(u, u);
    if matches!(space, Space::Quaternion | Space::Sphere) {
        return from_u;
    }
    let (n0, n1) = (euclid_norm_squared(q0), euclid_norm_squared(q1));
    let cc = c.0 + c.1;
    let err_u = n1 + cc * cc * n0;
    let err_c = 2.0 * cc.abs() * (n0 * n1).sqrt() + 1.0;
    if err_c < err_u {
        // (1 − c)(1 + c) with c = c_hi + c_lo; 1 − c_hi is exact near c = 1 (Sterbenz)
        ((1.0 - c.0) - c.1) * ((1.0 + c.0) + c.1)
    } else {
        from_u
    }
}

/// `(a_hi + a_lo)/(b_hi + b_lo)` as a double-length value (one Newton correction).
#[inline]
fn div2(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let q1 = a.0 / b.0;
    let (p, e) = two_prod(q1, b.0);
    let r = ((a.0 - p) - e) + a.1 - q1 * b.1;
    let q2 = r / b.0;
    let s = q1 + q2;
    (s, q2 - (s - q1))
}

impl Arc {
    /// The shortest arc: on `quaternion` and `split`, `q1` is replaced by `−q1` when `c < 0`
    /// (same rotation).
    ///
    /// # Errors
    /// [`ArcError::Antipodal`] for antipodal points of the sphere,
    /// [`ArcError::NoGeodesic`] for `c ≤ −1` on the de Sitter sphere.
    pub fn new(space: Space, q0: Coords, q1: Coords) -> Result<Arc, ArcError> {
        Self::build(space, q0, q1, space.is_group())
    }

    /// The arc from `q0` to `q1` as given, with no sign flip (the slerps inside squad).
    ///
    /// # Errors
    /// As [`Arc::new`], and also `q1 = −q0` on `quaternion` and `c ≤ −1` on `split`.
    pub fn unflipped(space: Space, q0: Coords, q1: Coords) -> Result<Arc, ArcError> {
        Self::build(space, q0, q1, false)
    }

    fn build(space: Space, q0: Coords, q1: Coords, flip: bool) -> Result<Arc, ArcError> {
        let kappa = space.kappa();
        // c = ⟨q₀,q₁⟩/κ and u = q₁ − c q₀ in twice the working precision: far from the
        // origin (and for nearly antipodal keys) the plain forms lose everything.
        // c = ⟨q₀,q₁⟩/κ, the generalised cosine, in twice the working precision: far from the
        // origin (and for nearly antipodal keys) the plain form loses everything.
        let (mut c, mut c_lo) = space.form2(&q0, &q1);
        if kappa < 0.0 {
            c = -c;
            c_lo = -c_lo;
        }
        // The tangent u = q₁ − g q₀ uses the Gram–Schmidt coefficient g = ⟨q₀,q₁⟩/⟨q₀,q₀⟩,
        // which makes u orthogonal to q₀ to double length even where the keys' own rounding
        // (⟨q₀,q₀⟩ = κ(1 ± ε)) is larger than ‖u‖², as for nearly antipodal keys. (g and c
        // differ by that rounding; c, not g, is the accurate cosine far from the origin.)
        let (mut g, mut g_lo) = div2(space.form2(&q0, &q1), space.form2(&q0, &q0));
        let mut q1 = q1;
        let mut flipped = false;
        if flip && c < 0.0 {
            q1 = q1.map(|v| -v);
            c = -c;
            c_lo = -c_lo;
            g = -g;
            g_lo = -g_lo;
            flipped = true;
        }
        let u: Coords = std::array::from_fn(|i| {
            let (p, e) = two_prod(g, q0[i]);
            (q1[i] - p) - (e + g_lo * q0[i])
        });
        let sq = tangent_norm_squared(space, &q0, &q1, &u, (c, c_lo));
        let c = c + c_lo;
        let norm_u = sq.abs().sqrt();
        if c < 0.0 && sq <= 0.0 {
            return Err(if u.iter().all(|&v| v == 0.0) {
                ArcError::Antipodal { space, c }
            } else {
                ArcError::NoGeodesic { space, c }
            });
        }
        if c < 0.0 && norm_u <= ANTIPODAL_TOLERANCE {
            return Err(ArcError::Antipodal { space, c });
        }
        let (regime, angle) = if sq > 0.0 {
            (Regime::Elliptic, norm_u.atan2(c))
        } else if sq < 0.0 {
            (Regime::Hyperbolic, norm_u.asinh())
        } else {
            (Regime::Parabolic, 1.0)
        };
        let t1 = regime.trig(angle);
        let s1 = t1.1;
        let e1 = match regime {
            Regime::Elliptic => u.map(|v| v / norm_u),
            _ => u,
        };
        let cone =
            (regime == Regime::Hyperbolic && angle > 1.0).then(|| (angle.exp(), (-angle).exp()));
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
            e1,
            t1,
            s1,
            cone,
        })
    }

    /// The space of both points.
    #[inline]
    #[must_use]
    pub fn space(&self) -> Space {
        self.space
    }

    /// The start point `q₀`.
    #[inline]
    #[must_use]
    pub fn q0(&self) -> Coords {
        self.q0
    }

    /// The end point `q₁`, after the shortest-path sign flip where one was made.
    #[inline]
    #[must_use]
    pub fn q1(&self) -> Coords {
        self.q1
    }

    /// `c = ⟨q₀,q₁⟩/κ` (after the flip), rounded from the double-length value used inside.
    #[inline]
    #[must_use]
    pub fn c(&self) -> f64 {
        self.c
    }

    /// The tangent `u = q₁ − c q₀`.
    #[inline]
    #[must_use]
    pub fn u(&self) -> Coords {
        self.u
    }

    /// `‖u‖ = √|⟨u,u⟩|`.
    #[inline]
    #[must_use]
    pub fn norm_u(&self) -> f64 {
        self.norm_u
    }

    /// The regime, by the sign of `κ⟨u,u⟩` as computed.
    #[inline]
    #[must_use]
    pub fn regime(&self) -> Regime {
        self.regime
    }

    /// `θ` (elliptic), `φ` (hyperbolic) or `1` (parabolic: the dual-number "angle" for which
    /// [`Regime::trig`] gives `(1, h)`).
    #[inline]
    #[must_use]
    pub fn angle(&self) -> f64 {
        self.angle
    }

    /// `S(θ)`: `sin θ`, `sinh φ` or `1` (parabolic), the divisor of the tangent in the closed
    /// form `q(h) = C(hθ) q₀ + S(hθ)/S(θ) u`.
    #[inline]
    #[must_use]
    pub fn sin_angle(&self) -> f64 {
        self.s1
    }

    /// Whether `q1` was negated (groups only, when `c < 0`).
    #[inline]
    #[must_use]
    pub fn flipped(&self) -> bool {
        self.flipped
    }

    /// `dq/dh` in closed form: with `(C, S)` the generalised cosine and sine of the regime
    /// (`C′ = ι² S`, `S′ = C`), `q′(h) = θ (ι² S(hθ) q₀ + C(hθ) u/S(θ))` — the derivative of
    /// (2.10)/(3.11); `u` itself for a parabolic arc.
    ///
    /// ```
    /// use slerpscope_core::{Arc, Space};
    /// let a = Arc::new(Space::Sphere, [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]).unwrap();
    /// let d = a.derivative(0.0);
    /// assert!((d[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-15 && d[1] == 0.0);
    /// ```
    #[must_use]
    pub fn derivative(&self, h: f64) -> Coords {
        let (ch, sh) = self.regime.trig(h * self.angle);
        let k = self.angle;
        axpy(
            k * self.regime.iota_squared() * sh,
            &self.q0,
            k * ch / self.s1,
            &self.u,
        )
    }

    /// The length of the arc in the metric of the space: `θ`, `φ`, or 0 for a null arc.
    #[must_use]
    pub fn length(&self) -> f64 {
        match self.regime {
            Regime::Parabolic => 0.0,
            _ => self.angle,
        }
    }

    /// `(a, b)` with `q(h) = a q₀ + b u`: `(cos hθ, sin hθ / sin θ)`, `(1, h)` or
    /// `(cosh hφ, sinh hφ / sinh φ)` — the closed form as the thesis writes it, (2.10)/(3.11)
    /// rearranged. [`Arc::eval`] evaluates the same curve in a better-conditioned basis.
    #[inline]
    #[must_use]
    pub fn coefficients(&self, h: f64) -> (f64, f64) {
        let (ch, sh) = self.regime.trig(h * self.angle);
        (ch, sh / self.s1)
    }

    /// The power `Z^x` computed directly: `(cos x, sin x)`, `(1, x)`, `(cosh x, sinh x)` or,
    /// for hyperbolic arcs with `φ > 1`, `(eˣ, e⁻ˣ)`.
    #[inline]
    #[must_use]
    pub fn power(&self, x: f64) -> Power {
        if self.cone.is_some() {
            Power::Cone(x.exp(), (-x).exp())
        } else {
            let (c, s) = self.regime.trig(x);
            Power::Trig(c, s)
        }
    }

    /// `a b` for two powers of this arc (one De Moivre step).
    #[inline]
    #[must_use]
    pub fn power_mul(&self, a: Power, b: Power) -> Power {
        match (a, b) {
            (Power::Cone(a0, a1), Power::Cone(b0, b1)) => Power::Cone(a0 * b0, a1 * b1),
            (Power::Trig(a0, a1), Power::Trig(b0, b1)) => {
                let (c, s) = self.regime.mul((a0, a1), (b0, b1));
                Power::Trig(c, s)
            }
            _ => unreachable!("powers of one arc share their basis"),
        }
    }

    /// The point whose power is `z = Z^x` (`x = hθ`), in the basis that is well conditioned
    /// for the regime:
    /// - elliptic: `C(x) q₀ + S(x) u/‖u‖` — the coefficients are bounded by 1, and the unit
    ///   tangent is accurate even for nearly antipodal keys because `u` is computed in twice
    ///   the working precision;
    /// - parabolic: `q₀ + x u`;
    /// - hyperbolic: `(sinh(φ − x) q₀ + sinh(x) q₁)/sinh φ`, whose coefficients lie in
    ///   `[0, 1]`; the tangent form `cosh x q₀ + sinh x u/‖u‖` would cancel by `e^{2r}` for
    ///   keys at distance `r` from the origin.
    #[inline]
    #[must_use]
    pub fn point(&self, z: Power) -> Coords {
        let (a, b) = self.chord_coefficients(z);
        match self.regime {
            Regime::Hyperbolic => axpy(a, &self.q0, b, &self.q1),
            _ => axpy(a, &self.q0, b, &self.e1),
        }
    }

    /// The point `N − k` of a run of `N` samples whose point `k` has power `z` (Leeney's
    /// symmetry, 2.26–2.34): one power serves two samples.
    #[inline]
    #[must_use]
    pub fn mirrored_point(&self, z: Power) -> Coords {
        match self.regime {
            Regime::Hyperbolic => {
                let (a, b) = self.chord_coefficients(z);
                axpy(b, &self.q0, a, &self.q1)
            }
            Regime::Elliptic => {
                let Power::Trig(c, s) = z else { unreachable!() };
                let (ct, st) = self.t1;
                // cos(θ − x) = cos θ cos x + sin θ sin x, sin(θ − x) = sin θ cos x − cos θ sin x
                axpy(ct * c + st * s, &self.q0, st * c - ct * s, &self.e1)
            }
            Regime::Parabolic => {
                let Power::Trig(_, s) = z else { unreachable!() };
                axpy(1.0, &self.q0, 1.0 - s, &self.e1)
            }
        }
    }

    /// The coefficients of [`Arc::point`] in its basis.
    #[inline]
    fn chord_coefficients(&self, z: Power) -> (f64, f64) {
        match (z, self.cone) {
            (Power::Cone(e, f), Some((g, hinv))) => {
                // sinh(φ−x)/sinh φ = (e^φ e^{−x} − e^{−φ} eˣ)/(e^φ − e^{−φ}), sinh x/sinh φ
                let d = g - hinv;
                ((g * f - hinv * e) / d, (e - f) / d)
            }
            (Power::Trig(c, s), _) if self.regime == Regime::Hyperbolic => {
                // sinh x/sinh φ, and sinh(φ−x)/sinh φ = cosh x − cosh φ·sinh x/sinh φ
                let b = s / self.s1;
                (c - self.t1.0 * b, b)
            }
            (Power::Trig(c, s), _) => (c, s),
            (Power::Cone(..), None) => unreachable!("cone powers belong to long hyperbolic arcs"),
        }
    }

    /// The point at `h` (exact at `h = 0`, the end key itself at `h = 1`).
    #[inline]
    #[must_use]
    pub fn eval(&self, h: f64) -> Coords {
        if h == 1.0 {
            return self.q1;
        }
        self.point(self.power(h * self.angle))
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
