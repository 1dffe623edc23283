//! The five spaces of SPEC §1 and their validated points ("keys").
//!
//! | space | a point | coordinates | quadric |
//! |---|---|---|---|
//! | `quaternion` | unit quaternion (rotation of R³) | `w,x,y,z` | `w²+x²+y²+z² = 1` |
//! | `sphere` | direction of R³ | `x,y,z` | `x²+y²+z² = 1` |
//! | `split` | unit timelike split quaternion (Lorentz rotation of E₁³) | `w,x,y,z` | `w²+x²−y²−z² = 1` |
//! | `hyperbolic` | point of H₀²⁺ | `x,y,z` | `−x²+y²+z² = −1`, `x > 0` |
//! | `lorentzian` | point of the de Sitter sphere S₁² | `x,y,z` | `−x²+y²+z² = +1` |
//!
//! Every point is stored as `[w, x, y, z]`; the point spaces keep `w = 0` (pure quaternions).

use crate::error::{Error, Result};
use std::fmt;
use std::str::FromStr;

/// Four coordinates `[w, x, y, z]`; `w = 0` on the point spaces.
pub type Coords = [f64; 4];

/// Relative tolerance of [`Point::new`]: `|Q(p) − κ| ≤ KEY_TOLERANCE · Σ coordinates²`.
pub const KEY_TOLERANCE: f64 = 1e-9;

/// One of the five spaces of SPEC §1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Space {
    /// Unit quaternions S³ ⊂ H (rotations of R³).
    Quaternion,
    /// The unit sphere S² ⊂ R³ (pure unit quaternions).
    Sphere,
    /// Unit timelike split quaternions (Lorentz rotations of E₁³, ≅ SL(2,R)).
    Split,
    /// The hyperbolic sphere H₀²⁺ ⊂ E₁³ (upper sheet).
    Hyperbolic,
    /// The Lorentzian (de Sitter) sphere S₁² ⊂ E₁³.
    Lorentzian,
}

impl Space {
    /// All five, in the order of SPEC §1.
    pub const ALL: [Space; 5] = [
        Space::Quaternion,
        Space::Sphere,
        Space::Split,
        Space::Hyperbolic,
        Space::Lorentzian,
    ];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Space::Quaternion => "quaternion",
            Space::Sphere => "sphere",
            Space::Split => "split",
            Space::Hyperbolic => "hyperbolic",
            Space::Lorentzian => "lorentzian",
        }
    }

    /// Number of coordinates a key has: 4 for the groups, 3 for the point spaces.
    pub fn dim(self) -> usize {
        if self.is_group() {
            4
        } else {
            3
        }
    }

    /// `quaternion` and `split` are groups (a point is a rotation); the others are surfaces.
    pub fn is_group(self) -> bool {
        matches!(self, Space::Quaternion | Space::Split)
    }

    /// Whether the space lives in Minkowski space (uses split quaternions).
    pub fn is_minkowski(self) -> bool {
        matches!(self, Space::Split | Space::Hyperbolic | Space::Lorentzian)
    }

    /// Names of the coordinates, in input order.
    pub fn coordinate_names(self) -> &'static [&'static str] {
        if self.is_group() {
            &["w", "x", "y", "z"]
        } else {
            &["x", "y", "z"]
        }
    }

    /// The symmetric bilinear form whose quadric `⟨p,p⟩ = κ` is the space:
    /// Euclidean on `quaternion`/`sphere`, `+ + − −` on `split`, and the Lorentz form
    /// `−x x' + y y' + z z'` on `hyperbolic`/`lorentzian`.
    #[inline]
    pub fn form(self, a: &Coords, b: &Coords) -> f64 {
        match self {
            Space::Quaternion | Space::Sphere => {
                a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
            }
            Space::Split => a[0] * b[0] + a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            Space::Hyperbolic | Space::Lorentzian => -a[1] * b[1] + a[2] * b[2] + a[3] * b[3],
        }
    }

    /// `κ = ⟨p,p⟩` on the space: `−1` on `hyperbolic`, `+1` elsewhere.
    #[inline]
    pub fn kappa(self) -> f64 {
        if self == Space::Hyperbolic {
            -1.0
        } else {
            1.0
        }
    }

    /// The quadric as text, for messages.
    pub fn quadric(self) -> &'static str {
        match self {
            Space::Quaternion => "w²+x²+y²+z² = 1",
            Space::Sphere => "x²+y²+z² = 1",
            Space::Split => "w²+x²−y²−z² = 1",
            Space::Hyperbolic => "−x²+y²+z² = −1 with x > 0",
            Space::Lorentzian => "−x²+y²+z² = 1",
        }
    }

    /// The left-hand side of the quadric as text (`w²+x²+y²+z²` …).
    fn quadric_lhs(self) -> &'static str {
        match self {
            Space::Quaternion => "w²+x²+y²+z²",
            Space::Sphere => "x²+y²+z²",
            Space::Split => "w²+x²−y²−z²",
            Space::Hyperbolic | Space::Lorentzian => "−x²+y²+z²",
        }
    }

    /// What a point of the space is, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            Space::Quaternion => "a unit quaternion",
            Space::Sphere => "a point of the unit sphere S²",
            Space::Split => "a unit timelike split quaternion",
            Space::Hyperbolic => "a point of the hyperbolic sphere H₀²⁺",
            Space::Lorentzian => "a point of the Lorentzian sphere S₁²",
        }
    }
}

impl fmt::Display for Space {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Space {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Space::ALL
            .into_iter()
            .find(|sp| sp.name() == s)
            .ok_or_else(|| {
                Error::Request(format!(
                    "unknown space '{s}'; expected one of quaternion, sphere, split, hyperbolic, lorentzian"
                ))
            })
    }
}

/// A validated point of one of the spaces: it lies on the quadric to rounding error (see
/// [`Point::new`]); its coordinates are stored as [`Coords`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    space: Space,
    coords: Coords,
}

/// Formats coordinates as given, `a,b,c`, for messages.
pub fn format_coords(c: &[f64]) -> String {
    c.iter()
        .map(|v| crate::error::fmt_num(*v))
        .collect::<Vec<_>>()
        .join(",")
}

impl Point {
    /// Validate `c` (in the coordinate order of [`Space::coordinate_names`]) as a point of
    /// `space`. Accepted: finite, of the right dimension, on the quadric within the relative
    /// tolerance [`KEY_TOLERANCE`] (relative to the sum of the squared coordinates), and for
    /// `hyperbolic` on the upper sheet `x > 0`. The accepted point is then scaled exactly onto
    /// the quadric, so that rounding in the input does not propagate.
    ///
    /// The error says which rule failed, with the value found and the one expected; it has
    /// no key index (see [`Point::parse_keys`]).
    pub fn new(space: Space, c: &[f64]) -> std::result::Result<Point, String> {
        Self::build(space, c, false)
    }

    /// Like [`Point::new`] but first projects `c` onto the quadric by scaling
    /// (`c / √|Q(c)/κ|`). This never crosses a sheet or a sign of the norm: a split
    /// quaternion that is not timelike, a Lorentzian-sphere point with `−x²+y²+z² ≤ 0`, a
    /// hyperbolic point with `−x²+y²+z² ≥ 0` or `x ≤ 0`, and the zero vector stay errors.
    pub fn normalized(space: Space, c: &[f64]) -> std::result::Result<Point, String> {
        Self::build(space, c, true)
    }

    fn build(space: Space, c: &[f64], normalize: bool) -> std::result::Result<Point, String> {
        let d = space.dim();
        if c.len() != d {
            return Err(format!(
                "has {} coordinate{}; {} keys have {} ({})",
                c.len(),
                if c.len() == 1 { "" } else { "s" },
                space,
                d,
                space.coordinate_names().join(",")
            ));
        }
        for (v, n) in c.iter().zip(space.coordinate_names()) {
            if !v.is_finite() {
                return Err(format!("has {n} = {v}; coordinates must be finite"));
            }
        }
        let mut p: Coords = [0.0; 4];
        p[4 - d..].copy_from_slice(c);
        let q = space.form(&p, &p);
        let e: f64 = p.iter().map(|v| v * v).sum();
        let kappa = space.kappa();
        if e == 0.0 {
            return Err(format!("is zero; expected {}", space.describe()));
        }
        if space == Space::Hyperbolic && p[1] <= 0.0 {
            return Err(format!(
                "has x = {} ≤ 0: it is not on the upper sheet H₀²⁺ (x > 0) of the hyperbolic sphere",
                p[1]
            ));
        }
        let on_quadric = (q - kappa).abs() <= KEY_TOLERANCE * e;
        if !on_quadric {
            let lhs = space.quadric_lhs();
            if !normalize || q * kappa <= KEY_TOLERANCE * e {
                let why = match space {
                    Space::Split if q <= 0.0 => format!(
                        "is not timelike: {lhs} = {q} ≤ 0 (split keys must have {lhs} > 0; no scaling fixes this)"
                    ),
                    Space::Hyperbolic if q >= 0.0 => format!(
                        "is not timelike: {lhs} = {q} ≥ 0 (hyperbolic points have {lhs} = −1; no scaling fixes this)"
                    ),
                    Space::Lorentzian if q <= 0.0 => format!(
                        "is not spacelike: {lhs} = {q} ≤ 0 (Lorentzian-sphere points have {lhs} = 1; no scaling fixes this)"
                    ),
                    _ => format!(
                        "is not {}: {lhs} = {q}, expected {} (pass --normalize to project keys onto the quadric)",
                        space.describe(),
                        kappa
                    ),
                };
                return Err(why);
            }
        }
        // Scale exactly onto the quadric (within rounding).
        let s = 1.0 / (q / kappa).sqrt();
        for v in &mut p {
            *v *= s;
        }
        Ok(Point { space, coords: p })
    }

    /// Wrap coordinates that are already on the quadric (no check). Used for samples of a
    /// curve, which stay on the quadric by construction.
    pub fn from_coords_unchecked(space: Space, coords: Coords) -> Point {
        Point { space, coords }
    }

    /// Validate a list of keys, naming the failing key (0-based) in the error.
    pub fn parse_keys(space: Space, keys: &[Vec<f64>], normalize: bool) -> Result<Vec<Point>> {
        keys.iter()
            .enumerate()
            .map(|(i, k)| {
                Self::build(space, k, normalize).map_err(|reason| Error::Key {
                    index: i,
                    coords: format_coords(k),
                    reason,
                })
            })
            .collect()
    }

    /// The space of the point.
    pub fn space(&self) -> Space {
        self.space
    }

    /// `[w, x, y, z]` (`w = 0` on the point spaces).
    pub fn coords(&self) -> Coords {
        self.coords
    }

    /// The coordinates in input order: 4 for the groups, `x, y, z` for the point spaces.
    pub fn components(&self) -> &[f64] {
        &self.coords[4 - self.space.dim()..]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_rules() {
        assert!(Point::new(Space::Quaternion, &[1.0, 0.0, 0.0, 0.0]).is_ok());
        let e = Point::new(Space::Quaternion, &[1.0, 1.0, 0.0, 0.0]).unwrap_err();
        assert!(
            e.contains("w²+x²+y²+z² = 2") && e.contains("--normalize"),
            "{e}"
        );
        let n = Point::normalized(Space::Quaternion, &[1.0, 1.0, 0.0, 0.0]).unwrap();
        assert!((n.coords()[0] - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15);
        let e = Point::new(Space::Sphere, &[1.0, 0.0, 0.0, 0.0]).unwrap_err();
        assert!(e.contains("has 4 coordinates; sphere keys have 3"), "{e}");
        let e = Point::new(Space::Sphere, &[f64::NAN, 0.0, 1.0]).unwrap_err();
        assert!(e.contains("has x = NaN"), "{e}");
        let e = Point::new(Space::Hyperbolic, &[-1.0, 0.0, 0.0]).unwrap_err();
        assert!(e.contains("upper sheet"), "{e}");
        let e = Point::normalized(Space::Split, &[0.0, 0.0, 1.0, 0.0]).unwrap_err();
        assert!(e.contains("not timelike"), "{e}");
        let e = Point::normalized(Space::Lorentzian, &[1.0, 0.5, 0.0]).unwrap_err();
        assert!(e.contains("not spacelike"), "{e}");
        let h = Point::normalized(Space::Hyperbolic, &[2.0, 1.0, 0.0]).unwrap();
        let c = h.coords();
        assert!((Space::Hyperbolic.form(&c, &c) + 1.0).abs() < 1e-15);
        assert!(Point::new(Space::Sphere, &[0.0, 0.0, 0.0])
            .unwrap_err()
            .contains("zero"));
        // far out on H₀²: relative tolerance
        let r = 40.0f64;
        assert!(Point::new(Space::Hyperbolic, &[r.cosh(), r.sinh(), 0.0]).is_ok());
    }

    #[test]
    fn names_round_trip() {
        for s in Space::ALL {
            assert_eq!(s.name().parse::<Space>().unwrap(), s);
        }
        assert!("euclid".parse::<Space>().is_err());
    }
}
