//! The one error type of the library. Every message is one line that names what was wrong
//! (which key, which value) and what was expected.

use thiserror::Error;

/// What went wrong. `Display` gives a one-line message fit for `error: …` on a terminal.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// A key could not be used: `index` is 0-based, `coords` is the key as given, `reason`
    /// continues the sentence ("is not a unit quaternion: …").
    #[error("key {index} ({coords}) {reason}")]
    Key {
        index: usize,
        coords: String,
        reason: String,
    },
    /// Two keys that no curve of the requested kind can join.
    #[error("keys {first} and {second} {reason}")]
    KeyPair {
        first: usize,
        second: usize,
        reason: String,
    },
    /// An operation of an algebra that is undefined for its argument (inverse of a lightlike
    /// split quaternion, log of −1, …).
    #[error("{0}")]
    Algebra(String),
    /// The chapter-4 projection method found no chart, or its curve left the chart.
    #[error("{0}")]
    Chart(String),
    /// A request that is malformed as a whole (too few keys, zero samples, too large …).
    #[error("{0}")]
    Request(String),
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
