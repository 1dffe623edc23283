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
    #[error("key {index} ({coords}) {reason}")]
    Key {
        index: usize,
        coords: String,
        reason: String,
        advice: Option<Advice>,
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
    Algebra(String),
    /// The chapter-4 projection method found no chart, or its curve left the chart.
    #[error("{0}")]
    Chart(String),
    /// The chapter-4 projection method asked for on a space that is not a surface.
    #[error("the projection method (bezier) works on the surfaces sphere, hyperbolic and lorentzian, not on {space}")]
    NotASurface { space: crate::Space },
    /// A number of samples per segment that is zero, or a total over [`crate::curve::MAX_SAMPLES`].
    #[error("{}", samples_message(*.per_segment, *.segments))]
    Samples { per_segment: u64, segments: usize },
    /// A request that is malformed as a whole (too few keys, …).
    #[error("{0}")]
    Request(String),
}

fn samples_message(n: u64, segments: usize) -> String {
    if n == 0 {
        "0 samples per segment; each segment needs at least one sample".into()
    } else {
        format!(
            "{n} samples per segment with {segments} segment{} asks for {} samples; at most {} are allowed",
            if segments == 1 { "" } else { "s" },
            (segments as u128) * (n as u128) + 1,
            crate::curve::MAX_SAMPLES
        )
    }
}

impl Error {
    /// What the front end may suggest after this error.
    pub fn advice(&self) -> Option<Advice> {
        match self {
            Error::Key { advice, .. } | Error::KeyPair { advice, .. } => *advice,
            _ => None,
        }
    }
}

/// Result alias of the library.
pub type Result<T> = std::result::Result<T, Error>;

/// A number as messages print it: the shortest text that reads back as the same `f64`, in
/// plain decimal for magnitudes in `[1e-5, 1e16)` (`0.25`, `-3`, `1234.5`) and in scientific
/// notation otherwise (`1e308`, `2.5e-10`), so that no message carries a 300-digit decimal.
/// Non-finite values print as `NaN`, `inf` and `-inf`.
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
