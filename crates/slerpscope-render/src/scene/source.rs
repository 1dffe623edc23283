//! The scene's text parsed into its model.

use super::error::{SceneError, SceneErrorKind};
use super::spec::SceneFile;

/// Parses scene TOML; the error is one line naming the place.
///
/// # Errors
/// The TOML's error with the line and column of the offending text: a syntax error, an
/// unknown key, a value of the wrong type, a word that is not one of its names.
pub fn parse(text: &str) -> Result<SceneFile, SceneError> {
    toml::from_str::<SceneFile>(text).map_err(|e| {
        let (line, col) = e
            .span()
            .map(|s| {
                let before = &text[..s.start.min(text.len())];
                (
                    before.matches('\n').count() + 1,
                    before.len() - before.rfind('\n').map_or(0, |p| p + 1) + 1,
                )
            })
            .unwrap_or((0, 0));
        let message = e.message().replace('\n', " ");
        SceneError::whole(SceneErrorKind::Parse {
            at: (line > 0).then_some((line, col)),
            message,
        })
    })
}
