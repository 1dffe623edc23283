//! The application's words for the core's errors: what the command line prints after
//! `error: ` and what the Python package raises, from one function.

use crate::{Advice, Error};

/// A core error in the command line's words: its advice and its sample counts as flags
/// (`--normalize`, `--method bezier`, `--samples`). The Python package raises the same line.
///
/// ```
/// let e = slerpscope::Error::Samples { per_segment: 0, segments: 1 };
/// assert_eq!(slerpscope::words::cli_words(&e), "--samples is 0; each segment needs at least one sample");
/// ```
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
        _ => match e.advice() {
            Some(Advice::Normalize) => {
                format!("{e} (pass --normalize to project keys onto the quadric)")
            }
            Some(Advice::ProjectionMethod) => {
                format!("{e} (use --method bezier, the projection method of thesis ch. 4)")
            }
            None => e.to_string(),
        },
    }
}
