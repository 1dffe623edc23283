//! The application's words for the errors of the libraries: what the command line prints
//! after `error: ` and what the Python package raises. The libraries' errors are typed and
//! say what is wrong; the words that name a flag (`--normalize`, `--samples`) or a Python
//! argument (`times`) are all here. (A scene file's own words, `normalize = true`, are the
//! renderer's: `scene::in_scene_words`.)

use crate::{Advice, Error, TimesError};

/// A core error in the command line's words: its advice and its sample counts as flags
/// (`--normalize`, `--method bezier`, `--samples`). The Python package raises the same line.
///
/// ```
/// let e = slerpscope::Error::Samples { per_segment: 0, segments: 1 };
/// assert_eq!(slerpscope::words::cli_words(&e), "--samples is 0; each segment needs at least one sample");
/// ```
#[must_use]
pub fn cli_words(e: &Error) -> String {
    match e {
        Error::Samples { per_segment: 0, .. } => {
            "--samples is 0; each segment needs at least one sample".into()
        }
        Error::Samples {
            per_segment,
            segments,
        } => format!(
            "--samples {per_segment} with {segments} segment{} asks for {} samples; at most {} are allowed",
            if *segments == 1 { "" } else { "s" },
            (*segments as u128) * (*per_segment as u128) + 1,
            crate::MAX_SAMPLES
        ),
        Error::NotASurface { space } => format!(
            "--method bezier works on the surfaces sphere, hyperbolic and lorentzian, not on {space}"
        ),
        _ => with_flag_advice(e),
    }
}

/// A core error about the curve flags: [`cli_words`], and a key-times error named as
/// `--times`.
#[must_use]
pub fn flag_words(e: &Error) -> String {
    match e {
        Error::Times(t) => format!("--times: {t}"),
        e => cli_words(e),
    }
}

/// The error's sentence with its advice as the flag that follows it.
fn with_flag_advice(e: &Error) -> String {
    e.with_advice(|a| match a {
        Advice::Normalize => "pass --normalize",
        Advice::ProjectionMethod => "--method bezier",
    })
}

/// An error of the scene the command line made from curve flags, in the flags' words: the
/// scene keys the flags set named as the flags (`curve[0].keys` as `--key`), a core error's
/// advice as the flag that follows it.
#[cfg(any(feature = "render", feature = "viewer"))]
#[must_use]
pub fn scene_flag_words(e: &crate::render::scene::SceneError) -> String {
    use crate::render::scene::SceneErrorKind;
    let what = match e.kind() {
        SceneErrorKind::Core(c) => with_flag_advice(c),
        k => k.to_string(),
    };
    let key = e.key().map(|k| match k {
        "curve[0].samples" => "--samples",
        "curve[0].keys" => "--key",
        "size" => "--size",
        k => k,
    });
    match (key, e.line()) {
        (Some(k), Some(l)) => format!("{k}: {what} (line {l})"),
        (Some(k), None) => format!("{k}: {what}"),
        (None, Some(l)) => format!("{what} (line {l})"),
        (None, None) => what,
    }
}

/// The core's key-times error in Python's words: `times[i]` for key time i.
#[must_use]
pub fn times_words(e: &TimesError) -> String {
    match e {
        TimesError::Empty => "times is empty; give one time per key".into(),
        TimesError::Count { times, keys } => format!(
            "times has {times} value{} for {keys} keys; give one time per key",
            if *times == 1 { "" } else { "s" }
        ),
        TimesError::NotFinite { index, value } => {
            format!("times[{index}] = {} is not finite", crate::fmt_num(*value))
        }
        TimesError::NotIncreasing {
            index,
            value,
            previous,
        } => format!(
            "times[{index}] = {} is not after times[{}] = {}; key times must be strictly increasing",
            crate::fmt_num(*value),
            index - 1,
            crate::fmt_num(*previous)
        ),
        TimesError::Overflow {
            index,
            value,
            previous,
        } => format!(
            "times[{index}] − times[{}] = {} − {} overflows",
            index - 1,
            crate::fmt_num(*value),
            crate::fmt_num(*previous)
        ),
        e => e.to_string(),
    }
}
