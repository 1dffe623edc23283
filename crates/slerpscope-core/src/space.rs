//! The five spaces and their validated points ("keys").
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

use crate::error::{fmt_num, Advice, Error, Result};
use crate::num::dot2;
use std::fmt;
use std::str::FromStr;

/// Four coordinates `[w, x, y, z]`; `w = 0` on the point spaces.
pub type Coords = [f64; 4];

/// Relative tolerance of [`Point::new`]: a key is accepted when it is within
/// `KEY_TOLERANCE·|p|∞` of the quadric (for keys near the origin,
/// `|Q(p) − κ| ≲ 2·KEY_TOLERANCE·Σ coordinates²`).
pub const KEY_TOLERANCE: f64 = 1e-9;

/// The largest coordinate, in absolute value, of a key or a sample on the Minkowski spaces
/// (`split`, `hyperbolic`, `lorentzian`): 2²⁴ ≈ 1.68e7. On H₀² that is the distance
/// `acosh 2²⁴ ≈ 17.3` from `(1,0,0)`. Beyond it a point and the light cone are less than a few
/// units in the last place apart (`x − √(y²+z²) ≈ 1/(2x)`), so f64 can no longer keep the
/// samples of a curve on the right side of the cone; such keys are refused, and a curve that
/// would leave the range ends in an error.
pub const MINKOWSKI_LIMIT: f64 = 16_777_216.0;

/// Why coordinates are not a point of their space ([`Point::new`]); `Display` continues the
/// sentence "key i (…) …". Every variant carries the values at fault; `form` is the value of
/// the quadric's form as printed (it may lie beyond the range of f64).
#[derive(Clone, Debug, PartialEq)]
pub enum KeyProblem {
    /// `got` coordinates where `space` has [`Space::dim`].
    Dimension { space: Space, got: usize },
    /// The coordinate `name` is `value`, which is not finite.
    NotFinite { name: &'static str, value: f64 },
    /// All coordinates are zero.
    Zero { space: Space },
    /// A hyperbolic key on the lower sheet (`x ≤ 0`).
    LowerSheet { x: f64 },
    /// A Minkowski key whose causal character f64 cannot decide: its form is within rounding
    /// of 0 for coordinates as large as `largest`.
    LightCone {
        space: Space,
        form: String,
        largest: f64,
    },
    /// A Minkowski key of the wrong causal character (no scaling puts it on the quadric).
    Character { space: Space, form: String },
    /// A key of a Minkowski space whose largest coordinate on the quadric, `largest`, is
    /// beyond [`MINKOWSKI_LIMIT`].
    TooFar { space: Space, largest: f64 },
    /// A key off the quadric (normalisation would project it there).
    OffQuadric { space: Space, form: String },
}

impl KeyProblem {
    /// What a front end may suggest: normalisation for a key off its quadric.
    #[must_use]
    pub fn advice(&self) -> Option<Advice> {
        matches!(self, KeyProblem::OffQuadric { .. }).then_some(Advice::Normalize)
    }
}

impl fmt::Display for KeyProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KeyProblem::Dimension { space, got } => write!(
                f,
                "has {got} coordinate{}; {space} keys have {} ({})",
                if *got == 1 { "" } else { "s" },
                space.dim(),
                space.coordinate_names().join(",")
            ),
            KeyProblem::NotFinite { name, value } => {
                write!(f, "has {name} = {}; coordinates must be finite", fmt_num(*value))
            }
            KeyProblem::Zero { space } => write!(f, "is zero; expected {}", space.describe()),
            KeyProblem::LowerSheet { x } => write!(
                f,
                "has x = {} ≤ 0: it is not on the upper sheet H₀²⁺ (x > 0) of the hyperbolic sphere",
                fmt_num(*x)
            ),
            KeyProblem::LightCone {
                space,
                form,
                largest,
            } => write!(
                f,
                "cannot be told from the light cone in f64: {} = {form}, which for coordinates as large as {} is within rounding of 0; {space} points are supported up to {} in every coordinate ({})",
                space.quadric_lhs(),
                fmt_num(*largest),
                fmt_num(MINKOWSKI_LIMIT),
                space.limit_meaning()
            ),
            KeyProblem::Character { space, form } => {
                let lhs = space.quadric_lhs();
                match space {
                    Space::Split => write!(
                        f,
                        "is not timelike: {lhs} = {form} (split keys must have {lhs} > 0; no scaling fixes this)"
                    ),
                    Space::Hyperbolic => write!(
                        f,
                        "is not timelike: {lhs} = {form} (hyperbolic points have {lhs} = −1; no scaling fixes this)"
                    ),
                    _ => write!(
                        f,
                        "is not spacelike: {lhs} = {form} (Lorentzian-sphere points have {lhs} = 1; no scaling fixes this)"
                    ),
                }
            }
            KeyProblem::TooFar { space, largest } => write!(
                f,
                "is too far from the origin: its largest coordinate is {} on the quadric; {} points are supported up to {} in every coordinate ({}), beyond which f64 cannot tell the samples of a curve from the light cone",
                fmt_num(*largest),
                space,
                fmt_num(MINKOWSKI_LIMIT),
                space.limit_meaning()
            ),
            KeyProblem::OffQuadric { space, form } => write!(
                f,
                "is not {}: {} = {form}, expected {}",
                space.describe(),
                space.quadric_lhs(),
                fmt_num(space.kappa())
            ),
        }
    }
}

fn key_error(reason: KeyProblem, c: &[f64]) -> Error {
    Error::Point {
        coords: c.to_vec(),
        reason,
    }
}

/// `k` with `2ᵏ ≤ a < 2ᵏ⁺¹` for finite `a > 0` (subnormals included).
pub(crate) fn binary_exponent(a: f64) -> i32 {
    let bits = a.to_bits();
    let e = ((bits >> 52) & 0x7ff) as i32;
    if e == 0 {
        // subnormal: a = m·2⁻¹⁰⁷⁴ with m < 2⁵²
        let m = bits & ((1u64 << 52) - 1);
        63 - m.leading_zeros() as i32 - 1074
    } else {
        e - 1023
    }
}

/// `v·2ᵏ`, exact unless the result overflows or underflows (two steps, so that `k` may be as
/// large as ±2098).
pub(crate) fn scale_pow2(v: f64, k: i32) -> f64 {
    let pow = |e: i32| f64::from_bits(((e + 1023) as u64) << 52);
    let k1 = (k / 2).clamp(-1022, 1023);
    let k2 = (k - k1).clamp(-1022, 1023);
    v * pow(k1) * pow(k2)
}

/// `m·2ᵏ` as text, also where it overflows f64 (`≈ 4e400`).
fn fmt_scaled(m: f64, k: i32) -> String {
    let v = scale_pow2(m, k);
    if v.is_finite() && (v != 0.0 || m == 0.0) {
        return fmt_num(v);
    }
    let l = m.abs().log10() + k as f64 * std::f64::consts::LOG10_2;
    let e = l.floor();
    let sign = if m < 0.0 { "-" } else { "" };
    let mant = format!("{:.3}", 10f64.powf(l - e));
    let mant = mant.trim_end_matches('0').trim_end_matches('.');
    format!("{sign}{mant}e{} (approximately)", e as i64)
}

/// One of the five spaces.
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
    /// All five, in the order of the README's table of conventions.
    pub const ALL: [Space; 5] = [
        Space::Quaternion,
        Space::Sphere,
        Space::Split,
        Space::Hyperbolic,
        Space::Lorentzian,
    ];

    /// The CLI name.
    #[must_use]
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
    #[must_use]
    pub fn dim(self) -> usize {
        if self.is_group() {
            4
        } else {
            3
        }
    }

    /// `quaternion` and `split` are groups (a point is a rotation); the others are surfaces.
    #[must_use]
    pub fn is_group(self) -> bool {
        matches!(self, Space::Quaternion | Space::Split)
    }

    /// Whether the space lives in Minkowski space (uses split quaternions).
    #[must_use]
    pub fn is_minkowski(self) -> bool {
        matches!(self, Space::Split | Space::Hyperbolic | Space::Lorentzian)
    }

    /// Names of the coordinates, in input order.
    #[must_use]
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
    #[must_use]
    pub fn form(self, a: &Coords, b: &Coords) -> f64 {
        match self {
            Space::Quaternion | Space::Sphere => {
                a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
            }
            Space::Split => a[0] * b[0] + a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            Space::Hyperbolic | Space::Lorentzian => -a[1] * b[1] + a[2] * b[2] + a[3] * b[3],
        }
    }

    /// The signs `sᵢ` of the form: `⟨a,b⟩ = Σ sᵢ aᵢ bᵢ`.
    #[inline]
    #[must_use]
    pub fn signature(self) -> [f64; 4] {
        match self {
            Space::Quaternion | Space::Sphere => [1.0, 1.0, 1.0, 1.0],
            Space::Split => [1.0, 1.0, -1.0, -1.0],
            Space::Hyperbolic | Space::Lorentzian => [0.0, -1.0, 1.0, 1.0],
        }
    }

    /// [`Space::form`] as an unevaluated sum `hi + lo` in twice the working precision
    /// (error about `ε²·Σ|aᵢbᵢ|`): exact enough to decide signs and to subtract `κ` far from
    /// the origin, where the plain form cancels.
    #[inline]
    #[must_use]
    pub fn form2(self, a: &Coords, b: &Coords) -> (f64, f64) {
        let s = self.signature();
        dot2(&[
            (s[0] * a[0], b[0]),
            (s[1] * a[1], b[1]),
            (s[2] * a[2], b[2]),
            (s[3] * a[3], b[3]),
        ])
    }

    /// [`Space::form2`] rounded to one f64.
    #[inline]
    #[must_use]
    pub fn form_accurate(self, a: &Coords, b: &Coords) -> f64 {
        let (hi, lo) = self.form2(a, b);
        hi + lo
    }

    /// The nearest point of the quadric to `p`, in the well-conditioned form of each space:
    /// - `quaternion`, `sphere`: `p/|p|`;
    /// - `hyperbolic`: `x = √(1 + y² + z²)` (the lift along the timelike axis, which also puts
    ///   the point on the upper sheet);
    /// - `lorentzian`: `(y, z)` scaled to length `√(1 + x²)`;
    /// - `split`: `(w, x)` scaled to length `√(1 + y² + z²)`.
    ///
    /// Far from the origin these move a point by about its distance from the quadric, while
    /// scaling the whole vector would move it along a ray that meets the quadric at a shallow
    /// angle. A point with no such projection (`(y,z) = 0` on `lorentzian`, `(w,x) = 0` on
    /// `split`, the zero vector) is returned unchanged; [`Space::check_sample`] refuses it.
    /// `p` must be finite and its squares must not overflow.
    #[inline]
    #[must_use]
    pub fn project(self, p: &Coords) -> Coords {
        let h2 = |a: f64, b: f64| a * a + b * b;
        let scaled = |a: f64, b: f64, target: f64| {
            let r = h2(a, b).sqrt();
            if r > 0.0 {
                (a * (target / r), b * (target / r))
            } else {
                (a, b)
            }
        };
        match self {
            Space::Quaternion | Space::Sphere => {
                let n = p.iter().map(|v| v * v).sum::<f64>().sqrt();
                if n > 0.0 {
                    p.map(|v| v / n)
                } else {
                    *p
                }
            }
            Space::Hyperbolic => [0.0, (1.0 + h2(p[2], p[3])).sqrt(), p[2], p[3]],
            Space::Lorentzian => {
                let (y, z) = scaled(p[2], p[3], (1.0 + p[1] * p[1]).sqrt());
                [0.0, p[1], y, z]
            }
            Space::Split => {
                let (w, x) = scaled(p[0], p[1], (1.0 + h2(p[2], p[3])).sqrt());
                [w, x, p[2], p[3]]
            }
        }
    }

    /// Checks a computed point of the space: finite, on the right side of the light cone
    /// (strictly, as f64 sees it: `x > √(y²+z²)` on `hyperbolic`, `√(y²+z²) > |x|` on
    /// `lorentzian`, `√(w²+x²) > √(y²+z²)` on `split`), non-zero, and on the Minkowski
    /// spaces within [`MINKOWSKI_LIMIT`].
    ///
    /// # Errors
    /// A [`SampleProblem`] naming the value that fails; its text continues the sentence
    /// "its point (…) …".
    pub fn check_sample(self, p: &Coords) -> std::result::Result<(), SampleProblem> {
        if let Some(v) = p.iter().find(|v| !v.is_finite()) {
            return Err(SampleProblem::NotFinite { value: *v });
        }
        let big = p.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if self.is_minkowski() && big > MINKOWSKI_LIMIT {
            return Err(SampleProblem::TooFar {
                space: self,
                coordinate: big,
            });
        }
        let h = |a: f64, b: f64| (a * a + b * b).sqrt();
        let ok = match self {
            Space::Quaternion | Space::Sphere => p.iter().map(|v| v * v).sum::<f64>() > 0.25,
            Space::Hyperbolic => p[1] > h(p[2], p[3]),
            Space::Lorentzian => h(p[2], p[3]) > p[1].abs(),
            Space::Split => h(p[0], p[1]) > h(p[2], p[3]),
        };
        if ok {
            Ok(())
        } else {
            Err(SampleProblem::WrongSide {
                space: self,
                form: self.form(p, p),
            })
        }
    }

    /// What [`MINKOWSKI_LIMIT`] means on this space, for messages.
    fn limit_meaning(self) -> &'static str {
        match self {
            Space::Hyperbolic => "distance ≈ 17.3 from (1,0,0)",
            Space::Lorentzian => "timelike distance ≈ 17.3 from the waist x = 0",
            Space::Split => "boosts of rapidity up to ≈ 34.6",
            _ => "no limit",
        }
    }

    /// `κ = ⟨p,p⟩` on the space: `−1` on `hyperbolic`, `+1` elsewhere.
    #[inline]
    #[must_use]
    pub fn kappa(self) -> f64 {
        if self == Space::Hyperbolic {
            -1.0
        } else {
            1.0
        }
    }

    /// The quadric as text, for messages.
    #[must_use]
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
    #[must_use]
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
            .ok_or_else(|| Error::UnknownName {
                what: "space",
                value: s.into(),
                expected: &["quaternion", "sphere", "split", "hyperbolic", "lorentzian"],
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
#[must_use]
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
    /// # Errors
    /// [`Error::Point`]: which rule failed, with the value found and the one expected; it has
    /// no key index (see [`Point::parse_keys`] and [`Error::at_key`]).
    pub fn new(space: Space, c: &[f64]) -> Result<Point> {
        Self::build(space, c, false).map_err(|r| key_error(r, c))
    }

    /// Like [`Point::new`] but a key off the quadric is first projected onto it by scaling
    /// (`c / √|Q(c)/κ|`, exact for huge and tiny keys too); a key already on the quadric within
    /// the tolerance of [`Point::new`] is treated as there. This never crosses a sheet or a sign of the norm: a split
    /// quaternion that is not timelike, a Lorentzian-sphere point with `−x²+y²+z² ≤ 0`, a
    /// hyperbolic point with `−x²+y²+z² ≥ 0` or `x ≤ 0`, and the zero vector stay errors.
    ///
    /// # Errors
    /// As [`Point::new`].
    pub fn normalized(space: Space, c: &[f64]) -> Result<Point> {
        Self::build(space, c, true).map_err(|r| key_error(r, c))
    }

    /// [`Point::normalized`] if `normalize`, else [`Point::new`].
    ///
    /// # Errors
    /// As [`Point::new`].
    pub fn new_or_normalized(space: Space, c: &[f64], normalize: bool) -> Result<Point> {
        Self::build(space, c, normalize).map_err(|r| key_error(r, c))
    }

    fn build(space: Space, c: &[f64], normalize: bool) -> std::result::Result<Point, KeyProblem> {
        let d = space.dim();
        if c.len() != d {
            return Err(KeyProblem::Dimension {
                space,
                got: c.len(),
            });
        }
        for (v, n) in c.iter().zip(space.coordinate_names()) {
            if !v.is_finite() {
                return Err(KeyProblem::NotFinite { name: n, value: *v });
            }
        }
        let mut p: Coords = [0.0; 4];
        p[4 - d..].copy_from_slice(c);
        let big = p.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if big == 0.0 {
            return Err(KeyProblem::Zero { space });
        }
        if space == Space::Hyperbolic && p[1] <= 0.0 {
            return Err(KeyProblem::LowerSheet { x: p[1] });
        }
        // Work with p̂ = p·2⁻ᵏ, whose largest coordinate is in [1, 2): an exact scaling, so
        // that neither huge nor tiny keys overflow or underflow, and the form of p̂ in twice
        // the working precision, so that its sign (the causal character) is decided exactly
        // even when the key is close to the light cone.
        let k = binary_exponent(big);
        let ph = p.map(|v| scale_pow2(v, -k));
        let eh: f64 = ph.iter().map(|v| v * v).sum();
        let qh = space.form_accurate(&ph, &ph);
        let kappa = space.kappa();
        // Q(p) = qh·4ᵏ, printed without overflowing.
        let q_text = || fmt_scaled(qh, 2 * k);
        if space.is_minkowski() && qh * kappa <= 4.0 * f64::EPSILON * f64::EPSILON * eh {
            let value = if qh.abs() <= 4.0 * f64::EPSILON * f64::EPSILON * eh {
                "0 to f64 precision (the key is lightlike)".to_string()
            } else {
                q_text()
            };
            if !normalize && qh.abs() <= 2.0 * KEY_TOLERANCE * eh && big > 0.5 * MINKOWSKI_LIMIT {
                return Err(KeyProblem::LightCone {
                    space,
                    form: value,
                    largest: big,
                });
            }
            return Err(KeyProblem::Character { space, form: value });
        }
        if space.is_minkowski() && !normalize && big > 2.0 * MINKOWSKI_LIMIT {
            // On the right side of the light cone but far outside the range: a point of the
            // quadric there has |Q|/Σcᵢ² ≈ 0 — say it is too far rather than report the
            // rounding of its form. Otherwise it is simply not on the quadric.
            if qh.abs() <= 2.0 * KEY_TOLERANCE * eh {
                return Err(KeyProblem::TooFar {
                    space,
                    largest: big,
                });
            }
            return Err(KeyProblem::OffQuadric {
                space,
                form: q_text(),
            });
        }
        // The nearest point of the quadric (see `Space::project`), or with `normalize` the
        // point on the ray through p: p̂/√(qh/κ), exact to rounding at any scale.
        // A key on the quadric to KEY_TOLERANCE relative to its size,
        // |p − π(p)|∞ ≤ KEY_TOLERANCE·|p|∞ (near the origin: |Q(p) − κ| ≲ 2·KEY_TOLERANCE·Σcᵢ²),
        // is taken to its nearest point π(p) (see `Space::project`), with or without
        // normalisation: far from the origin, scaling such a key onto the quadric would move it
        // along a ray that meets the quadric at a shallow angle, by far more than its rounding.
        // Every point of the five quadrics has a coordinate of at least 1/√2, and keys far
        // beyond the supported range are refused below: outside these sizes p is off the
        // quadric, and inside them its squares neither overflow nor underflow.
        let fits = (0.25..=1e15).contains(&big) && {
            let proj = space.project(&p);
            let off = p
                .iter()
                .zip(&proj)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            proj.iter().all(|v| v.is_finite()) && off <= KEY_TOLERANCE * big
        };
        let on = if fits {
            space.project(&p)
        } else if normalize {
            // the point on the ray through p: p̂/√(qh/κ), exact to rounding at any scale
            let r = (qh / kappa).sqrt();
            space.project(&ph.map(|v| v / r))
        } else {
            return Err(KeyProblem::OffQuadric {
                space,
                form: q_text(),
            });
        };
        let far = on.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if space.is_minkowski() && (far > MINKOWSKI_LIMIT || far.is_nan()) {
            return Err(KeyProblem::TooFar {
                space,
                largest: far,
            });
        }
        Ok(Point { space, coords: on })
    }

    /// Wrap coordinates that are already on the quadric (no check). Used for samples of a
    /// curve, which stay on the quadric by construction.
    #[must_use]
    pub fn from_coords_unchecked(space: Space, coords: Coords) -> Point {
        Point { space, coords }
    }

    /// Validate a list of keys, naming the failing key (0-based) in the error.
    ///
    /// # Errors
    /// [`Error::Key`] for the first key that [`Point::new_or_normalized`] refuses.
    pub fn parse_keys(space: Space, keys: &[Vec<f64>], normalize: bool) -> Result<Vec<Point>> {
        keys.iter()
            .enumerate()
            .map(|(i, k)| Self::new_or_normalized(space, k, normalize).map_err(|e| e.at_key(i)))
            .collect()
    }

    /// The space of the point.
    #[must_use]
    pub fn space(&self) -> Space {
        self.space
    }

    /// `[w, x, y, z]` (`w = 0` on the point spaces).
    #[must_use]
    pub fn coords(&self) -> Coords {
        self.coords
    }

    /// The coordinates in input order: 4 for the groups, `x, y, z` for the point spaces.
    #[must_use]
    pub fn components(&self) -> &[f64] {
        &self.coords[4 - self.space.dim()..]
    }
}

/// Why a computed point is not a valid point of its space ([`Space::check_sample`]); the text
/// continues the sentence "its point (…) …".
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum SampleProblem {
    /// A coordinate is NaN or infinite.
    #[error("has a non-finite coordinate ({})", fmt_num(*.value))]
    NotFinite { value: f64 },
    /// A coordinate beyond [`MINKOWSKI_LIMIT`] on a Minkowski space.
    #[error("has a coordinate of {}, beyond the supported {} ({})", fmt_num(*.coordinate), fmt_num(MINKOWSKI_LIMIT), .space.limit_meaning())]
    TooFar { space: Space, coordinate: f64 },
    /// On the wrong side of the light cone (or zero), as f64 sees it; `form` is ⟨p,p⟩.
    #[error("is not {} to f64 precision ({} = {})", .space.describe(), .space.quadric_lhs(), fmt_num(*.form))]
    WrongSide { space: Space, form: f64 },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refusals_carry_their_values() {
        let e = Point::parse_keys(
            Space::Sphere,
            &[vec![1.0, 0.0, 0.0], vec![1.0, 1.0, 0.0]],
            false,
        )
        .unwrap_err();
        assert_eq!(
            e,
            Error::Key {
                index: 1,
                coords: vec![1.0, 1.0, 0.0],
                reason: KeyProblem::OffQuadric {
                    space: Space::Sphere,
                    form: "2".into()
                },
            }
        );
        assert_eq!(e.advice(), Some(Advice::Normalize));
        assert_eq!(
            e.to_string(),
            "key 1 (1,1,0) is not a point of the unit sphere S²: x²+y²+z² = 2, expected 1"
        );
        let e = Point::new(Space::Hyperbolic, &[-1.0, 0.0, 0.0]).unwrap_err();
        assert!(matches!(
            e,
            Error::Point {
                reason: KeyProblem::LowerSheet { x },
                ..
            } if x == -1.0
        ));
        assert_eq!(e.advice(), None);
    }

    #[test]
    fn validation_rules() {
        assert!(Point::new(Space::Quaternion, &[1.0, 0.0, 0.0, 0.0]).is_ok());
        let e = Point::new(Space::Quaternion, &[1.0, 1.0, 0.0, 0.0])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("w²+x²+y²+z² = 2") && !e.contains("--normalize"),
            "{e}"
        );
        let n = Point::normalized(Space::Quaternion, &[1.0, 1.0, 0.0, 0.0]).unwrap();
        assert!((n.coords()[0] - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15);
        let e = Point::new(Space::Sphere, &[1.0, 0.0, 0.0, 0.0])
            .unwrap_err()
            .to_string();
        assert!(e.contains("has 4 coordinates; sphere keys have 3"), "{e}");
        let e = Point::new(Space::Sphere, &[f64::NAN, 0.0, 1.0])
            .unwrap_err()
            .to_string();
        assert!(e.contains("has x = NaN"), "{e}");
        let e = Point::new(Space::Hyperbolic, &[-1.0, 0.0, 0.0])
            .unwrap_err()
            .to_string();
        assert!(e.contains("upper sheet"), "{e}");
        let e = Point::normalized(Space::Split, &[0.0, 0.0, 1.0, 0.0])
            .unwrap_err()
            .to_string();
        assert!(e.contains("not timelike"), "{e}");
        let e = Point::normalized(Space::Lorentzian, &[1.0, 0.5, 0.0])
            .unwrap_err()
            .to_string();
        assert!(e.contains("not spacelike"), "{e}");
        let h = Point::normalized(Space::Hyperbolic, &[2.0, 1.0, 0.0]).unwrap();
        let c = h.coords();
        assert!((Space::Hyperbolic.form(&c, &c) + 1.0).abs() < 1e-15);
        assert!(Point::new(Space::Sphere, &[0.0, 0.0, 0.0])
            .unwrap_err()
            .to_string()
            .contains("zero"));
        // far out on H₀²: accepted within the supported range, refused beyond it (at distance
        // 40, cosh and sinh are the same f64: the key is on the light cone)
        let r = 15.0f64;
        let p = Point::new(Space::Hyperbolic, &[r.cosh(), r.sinh(), 0.0]).unwrap();
        assert!(p.coords()[1] > p.coords()[2]);
        let e = Point::new(Space::Hyperbolic, &[40f64.cosh(), 40f64.sinh(), 0.0])
            .unwrap_err()
            .to_string();
        assert!(e.contains("lightlike") && e.contains("16777216"), "{e}");
        let r = 17.5f64;
        let e = Point::new(Space::Hyperbolic, &[r.cosh(), r.sinh(), 0.0])
            .unwrap_err()
            .to_string();
        assert!(e.contains("too far") && e.contains("16777216"), "{e}");
        // huge and tiny keys: exact with normalisation, refused without; no overflow
        for s in [1e308, 1e-160, 1e-310, 3e-320] {
            let e = Point::new(Space::Sphere, &[s, 0.0, 0.0])
                .unwrap_err()
                .to_string();
            assert!(e.contains("is not a point of the unit sphere"), "{e}");
            let n = Point::normalized(Space::Sphere, &[s, s, 0.0])
                .unwrap()
                .coords();
            assert_eq!(n[1], std::f64::consts::FRAC_1_SQRT_2, "{s}");
            assert_eq!(n[2], n[1]);
            let h = Point::normalized(Space::Hyperbolic, &[s, 0.5 * s, 0.0])
                .unwrap()
                .coords();
            assert!(
                (Space::Hyperbolic.form(&h, &h) + 1.0).abs() < 1e-15,
                "{s} {h:?}"
            );
        }
        let e = Point::new(Space::Sphere, &[1e300, 1e300, 0.0])
            .unwrap_err()
            .to_string();
        assert!(e.contains("= 2e600 (approximately)"), "{e}");
        // the sign character is decided exactly, also near the light cone and at any scale
        for s in [1.0, 1e6, 1e200, 1e-200] {
            let e = Point::normalized(Space::Hyperbolic, &[s, s, 0.0])
                .unwrap_err()
                .to_string();
            assert!(e.contains("lightlike"), "{s}: {e}");
            let x = s * (1.0 + 4.0 * f64::EPSILON);
            let e = Point::normalized(Space::Lorentzian, &[x, s, 0.0])
                .unwrap_err()
                .to_string();
            assert!(e.contains("not spacelike"), "{s}: {e}");
            let e = Point::normalized(Space::Split, &[s, 0.0, x, 0.0])
                .unwrap_err()
                .to_string();
            assert!(e.contains("not timelike"), "{s}: {e}");
        }
        let e = Point::new(Space::Hyperbolic, &[1e6, 1e6, 0.0])
            .unwrap_err()
            .to_string();
        assert!(e.contains("lightlike"), "{e}");
    }

    #[test]
    fn names_round_trip() {
        for s in Space::ALL {
            assert_eq!(s.name().parse::<Space>().unwrap(), s);
        }
        assert!("euclid".parse::<Space>().is_err());
    }
}
