//! The one error type of the library. Every message is one line that names what was wrong
//! (which key, which value) and what was expected.

use thiserror::Error;

/// What a front end may suggest after an error, in its own words: the core names no
/// command-line flag or scene key. The CLI turns [`Advice::Normalize`] into "pass
/// --normalize", a scene into "set normalize = true".
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Advice {
    /// The key is off its quadric: normalisation would project it there.
    Normalize,
    /// No geodesic joins the keys: the chapter-4 projection method (`bezier`) smooths them.
    ProjectionMethod,
}

/// What went wrong. `Display` gives a one-line message fit for `error: …` on a terminal; it
/// names no flag ([`Error::advice`] says what the front end may suggest).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// A key could not be used: `index` is 0-based, `coords` is the key as given, `reason`
    /// continues the sentence ("is not a unit quaternion: …").
    #[error("key {index} ({}) {reason}", crate::format_coords(.coords))]
    Key {
        index: usize,
        coords: Vec<f64>,
        reason: crate::KeyProblem,
    },
    /// Coordinates that are not a point of their space (see [`crate::Point::new`]): `coords`
    /// as given, `reason` continues the sentence. [`Error::at_key`] names the key.
    #[error("point ({}) {reason}", crate::format_coords(.coords))]
    Point {
        coords: Vec<f64>,
        reason: crate::KeyProblem,
    },
    /// Two keys that no curve of the requested kind can join.
    #[error("keys {first} and {second} {reason}")]
    KeyPair {
        first: usize,
        second: usize,
        reason: String,
        advice: Option<Advice>,
    },
    /// An operation of an algebra that is undefined for its argument (inverse of a lightlike
    /// split quaternion, log of −1, …).
    #[error("{0}")]
    Algebra(#[from] AlgebraError),
    /// The chapter-4 projection method found no chart, or its curve left the chart.
    #[error("{0}")]
    Chart(#[from] ChartError),
    /// The chapter-4 projection method asked for on a space that is not a surface.
    #[error("the projection method (bezier) works on the surfaces sphere, hyperbolic and lorentzian, not on {space}")]
    NotASurface { space: crate::Space },
    /// A number of samples per segment that is zero, or a total over [`crate::MAX_SAMPLES`].
    #[error("{}", samples_message(*.per_segment, *.segments))]
    Samples { per_segment: u64, segments: usize },
    /// A name (of a space, method, variant or metric) that is not one of the known ones.
    #[error("unknown {what} '{value}'; expected {}", one_of(expected))]
    UnknownName {
        /// What was named: `space`, `method`, `variant`, `metric`.
        what: &'static str,
        /// The name as given.
        value: String,
        /// The names that would have been accepted.
        expected: &'static [&'static str],
    },
    /// Fewer than two keys for a curve.
    #[error("{got} key{} given; a curve needs at least two", if *.got == 1 { "" } else { "s" })]
    TooFewKeys { got: usize },
    /// Key `index` lies in another space than key 0.
    #[error("key {index} is a {space} point but key 0 is a {first} point")]
    MixedSpaces {
        index: usize,
        space: crate::Space,
        first: crate::Space,
    },
    /// A point of one space where a point of another was expected (a typed point from a
    /// [`crate::Point`]).
    #[error("a {got} point is not a {expected} point")]
    WrongSpace {
        expected: crate::Space,
        got: crate::Space,
    },
    /// A parameter that must be finite is not.
    #[error("{name} = {} is not finite", fmt_num(*.value))]
    NotFinite { name: &'static str, value: f64 },
    /// A sample at global parameter `t` that is not a valid point of `space` (see
    /// [`crate::Space::check_sample`]); `reason` continues the sentence.
    #[error("the curve cannot be evaluated in f64 at t = {}: its point ({}) {reason}", fmt_num(*.t), point_text(*.space, .point))]
    Sample {
        t: f64,
        space: crate::Space,
        point: crate::Coords,
        reason: crate::SampleProblem,
    },
    /// Squad's inner quadrangle point `s_index` is not a valid point; `reason` continues the
    /// sentence.
    #[error("the inner quadrangle point s_{index} {reason}")]
    InnerPoint {
        index: usize,
        reason: crate::SampleProblem,
    },
    /// No geodesic joins the inner quadrangle points `s_first` and `s_second`.
    #[error("the inner quadrangle points s_{first} and s_{second} {reason}")]
    InnerPair {
        first: usize,
        second: usize,
        reason: String,
    },
    /// Squad's outer slerp of `segment` at local parameter `h` between points no arc joins.
    #[error("squad segment {segment} at h = {h}: the points of slerp(q_i,q_i+1,h) and slerp(s_i,s_i+1,h) {reason}")]
    SquadOuter {
        segment: usize,
        h: f64,
        reason: String,
    },
    /// Key times that are not usable, or a time outside them.
    #[error("{0}")]
    Times(#[from] crate::TimesError),
    /// The interpolating spline's angular rates did not converge (see [`crate::KeySpline`]).
    #[error("the spline's rates at the keys did not converge in f64 after {iterations} iteration{} (last change {}): the key times' intervals are too uneven, or the keys turn too far for them", if *.iterations == 1 { "" } else { "s" }, fmt_num(*.change))]
    SplineRates { iterations: usize, change: f64 },
    /// The interpolating spline's rates are determined by f64 only to `error` of the largest
    /// rate, worse than `bound` (see [`crate::KeySpline`]).
    #[error("the spline's rates at the keys are ill-conditioned: f64 determines them only to {} of the largest rate (at most {} is accepted): the keys are too far from the origin, or turn too fast, for their intervals", fmt_num(*.error), fmt_num(*.bound))]
    SplineConditioning { error: f64, bound: f64 },
    /// Keys `first` and `second` whose chord `(1−h)p + hq` leaves the region of `space` or
    /// comes within [`crate::LERP_TOLERANCE`] of its edge (see [`crate::Lerp`]): `form` is
    /// `⟨p,q⟩`, the chord's smallest form is `κ(κ + ⟨p,q⟩)/2`.
    #[error("keys {first} and {second} cannot be joined by lerp: {}", lerp_reason(*.space, *.form))]
    LerpChord {
        first: usize,
        second: usize,
        space: crate::Space,
        form: f64,
    },
    /// An error of a caller's sink (see [`crate::sample_chunked`]), passed through as its text.
    #[error("{0}")]
    Sink(String),
}

/// An operation of an algebra that is undefined for its argument; every variant carries the
/// argument.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AlgebraError {
    /// [`crate::Quaternion::normalize`] of a zero or non-finite quaternion.
    #[error("cannot normalise the quaternion {q:?}: its norm is {norm}")]
    NotNormalizable { q: crate::Quaternion, norm: f64 },
    /// [`crate::Quaternion::inverse`] of zero (or of a non-finite quaternion).
    #[error("the quaternion {q:?} has no inverse (N = {norm_squared})")]
    NoInverse {
        q: crate::Quaternion,
        norm_squared: f64,
    },
    /// [`crate::Quaternion::log`] of zero (or of a non-finite quaternion).
    #[error("log of the quaternion {q:?} is undefined (|q| = {norm})")]
    NoLog { q: crate::Quaternion, norm: f64 },
    /// The log of the negative real quaternion `w`: every axis is one.
    #[error("log of the negative real quaternion {w} has no unique axis")]
    NegativeRealLog { w: f64 },
    /// [`crate::Quaternion::from_axis_angle`] with a zero or non-finite axis or angle.
    #[error("rotation axis {axis:?} / angle {angle} is not usable: the axis must be finite and non-zero")]
    RotationAxis { axis: glam::DVec3, angle: f64 },
    /// [`crate::SplitQuaternion::inverse`] of a lightlike split quaternion.
    #[error(
        "the split quaternion {q:?} is lightlike (N = w²+x²−y²−z² = {norm}) and has no inverse"
    )]
    SplitNoInverse {
        q: crate::SplitQuaternion,
        norm: f64,
    },
    /// [`crate::SplitQuaternion::log`] of a split quaternion that is not timelike.
    #[error("log of the split quaternion {q:?} is undefined: it is not timelike (N = {norm})")]
    SplitNotTimelike {
        q: crate::SplitQuaternion,
        norm: f64,
    },
    /// A unit split quaternion with `w < 0` and a spacelike or lightlike (`lightlike`) vector
    /// part: `−q` has a logarithm, `q` has none.
    #[error("the split quaternion {q:?} has no logarithm (w < 0 with a {} vector part); −q has one", if *.lightlike { "lightlike or zero" } else { "spacelike" })]
    SplitNoLog {
        q: crate::SplitQuaternion,
        lightlike: bool,
    },
    /// [`crate::SplitQuaternion::polar`] of a lightlike split quaternion (`N` zero within the
    /// tolerance asked for; `norm` is NaN when `q` is not finite).
    #[error("a lightlike or non-finite split quaternion has no polar form; {q:?} has N = {norm}")]
    NoPolarForm {
        q: crate::SplitQuaternion,
        norm: f64,
    },
    /// [`crate::SplitQuaternion::from_boost`] about an axis that is not spacelike (its
    /// Lorentz square `form = −x²+y²+z²`).
    #[error("boost axis {axis:?} must be spacelike (−x²+y²+z² > 0), got {form}")]
    BoostAxis { axis: glam::DVec3, form: f64 },
    /// [`crate::SplitQuaternion::from_timelike_rotation`] about an axis that is not timelike.
    #[error("rotation axis {axis:?} must be timelike (−x²+y²+z² < 0), got {form}")]
    TimelikeAxis { axis: glam::DVec3, form: f64 },
    /// The quotient `q₀⁻¹q₁` (as `[w, x, y, z]`) has no logarithm: `w ≤ 0` with a zero or
    /// lightlike (`lightlike`) or spacelike vector part.
    #[error("the quotient ({}) has no logarithm (w ≤ 0 with a {} vector part)", crate::format_coords(.quotient), if *.lightlike { "zero or lightlike" } else { "spacelike" })]
    QuotientNoLog {
        quotient: crate::Coords,
        lightlike: bool,
    },
}

/// Why the chapter-4 projection method has no chart for its keys.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ChartError {
    /// The keys of the sphere do not lie in one open hemisphere.
    #[error("no chart of the sphere holds all keys: they do not lie in one open hemisphere")]
    NoSphereChart,
    /// No spacelike axis of the de Sitter sphere has every key on its positive side.
    #[error("no chart of the Lorentzian sphere holds all keys: no spacelike axis (0, cos α, sin α) has every key on its positive side ⟨a,p⟩_L > 0")]
    NoLorentzianChart,
    /// Every chart of the de Sitter sphere that holds the keys loses part of the curve.
    #[error("the smoothed curve leaves every chart of the Lorentzian sphere that holds the keys (1 + x² − s² < 0 somewhere): no one-to-one projection works for these keys")]
    CurveLeavesCharts,
    /// The smoothed curve leaves `chart` (as described) at global parameter `t`, where the
    /// lift's radicand is `radicand < 0`.
    #[error("the smoothed curve leaves the chart ({chart}) at t = {t}: the lift's radicand is {radicand}")]
    LeavesChart {
        chart: String,
        t: f64,
        radicand: f64,
    },
}

/// The coordinates of a point of `space` as messages print them.
fn point_text(space: crate::Space, p: &crate::Coords) -> String {
    crate::format_coords(&p[4 - space.dim()..])
}

/// `a or b`, or `one of a, b, c`.
fn one_of(names: &[&str]) -> String {
    if names.len() == 2 {
        format!("{} or {}", names[0], names[1])
    } else {
        format!("one of {}", names.join(", "))
    }
}

fn samples_message(n: u64, segments: usize) -> String {
    if n == 0 {
        "0 samples per segment; each segment needs at least one sample".into()
    } else {
        format!(
            "{n} samples per segment with {segments} segment{} asks for {} samples; at most {} are allowed",
            if segments == 1 { "" } else { "s" },
            (segments as u128) * (n as u128) + 1,
            crate::MAX_SAMPLES
        )
    }
}

impl Error {
    /// This error's sentence followed by its advice, if it has one, the switch that takes
    /// the advice named in the caller's words by `how`: the sentences are the core's, the
    /// front end names only its switch ("pass --normalize" on a command line, "set
    /// normalize = true" in a scene file).
    ///
    /// ```
    /// use slerpscope_core::{Advice, Error, Point, Space};
    /// let e = Point::new(Space::Sphere, &[0.0, 2.0, 0.0]).unwrap_err();
    /// let how = |a| match a {
    ///     Advice::Normalize => "pass --normalize",
    ///     Advice::ProjectionMethod => "--method bezier",
    /// };
    /// assert!(e.with_advice(how).ends_with(" (pass --normalize to project keys onto the quadric)"));
    /// ```
    #[must_use]
    pub fn with_advice(&self, how: impl FnOnce(Advice) -> &'static str) -> String {
        match self.advice() {
            Some(a @ Advice::Normalize) => {
                format!("{self} ({} to project keys onto the quadric)", how(a))
            }
            Some(a @ Advice::ProjectionMethod) => {
                format!(
                    "{self} (use {}, the projection method of thesis ch. 4)",
                    how(a)
                )
            }
            None => self.to_string(),
        }
    }

    /// What the front end may suggest after this error.
    #[must_use]
    pub fn advice(&self) -> Option<Advice> {
        match self {
            Error::KeyPair { advice, .. } => *advice,
            Error::LerpChord {
                space: crate::Space::Lorentzian,
                ..
            } => Some(Advice::ProjectionMethod),
            Error::Key { reason, .. } | Error::Point { reason, .. } => reason.advice(),
            _ => None,
        }
    }
}

impl Error {
    /// The error as one about key `index`: an [`Error::Point`] becomes the [`Error::Key`] of
    /// that index; every other error is returned as it is.
    #[must_use]
    pub fn at_key(self, index: usize) -> Error {
        match self {
            Error::Point { coords, reason } => Error::Key {
                index,
                coords,
                reason,
            },
            e => e,
        }
    }
}

fn lerp_reason(space: crate::Space, form: f64) -> String {
    let k = space.kappa();
    let closest = k * (k + form) / 2.0;
    if space == crate::Space::Lorentzian {
        format!(
            "their chord (1−h)p + hq {} the light cone (⟨p,q⟩_L = {}; lerp needs ⟨p,q⟩_L > −1, with a margin of {})",
            if closest <= 0.0 { "reaches" } else { "comes too close to" },
            fmt_num(form),
            fmt_num(2.0 * crate::LERP_TOLERANCE)
        )
    } else {
        format!(
            "their chord (1−h)p + hq passes {} 0, where it has no direction (⟨p,q⟩ = {}: the keys are {}antipodal)",
            if closest <= 0.0 { "through" } else { "next to" },
            fmt_num(form),
            if closest <= 0.0 { "" } else { "nearly " }
        )
    }
}

/// Result alias of the library.
pub type Result<T> = std::result::Result<T, Error>;

/// A number as messages print it: the shortest text that reads back as the same `f64`, in
/// plain decimal for magnitudes in `[1e-5, 1e16)` (`0.25`, `-3`, `1234.5`) and in scientific
/// notation otherwise (`1e308`, `2.5e-10`), so that no message carries a 300-digit decimal.
/// Non-finite values print as `NaN`, `inf` and `-inf`.
#[must_use]
pub fn fmt_num(v: f64) -> String {
    let a = v.abs();
    if !v.is_finite() || a == 0.0 || (1e-5..1e16).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::fmt_num;

    #[test]
    fn numbers_in_messages_are_short_and_exact() {
        for (v, s) in [
            (0.25, "0.25"),
            (-3.0, "-3"),
            (1e308, "1e308"),
            (2.5e-10, "2.5e-10"),
            (1e16, "1e16"),
            (123456.789, "123456.789"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
            (0.0, "0"),
        ] {
            assert_eq!(fmt_num(v), s);
        }
        for v in [
            1e-300,
            3.0e200,
            -7.123456789012345e-7,
            f64::MAX,
            f64::MIN_POSITIVE,
        ] {
            assert_eq!(fmt_num(v).parse::<f64>().unwrap(), v);
            assert!(fmt_num(v).len() < 26);
        }
    }
}
