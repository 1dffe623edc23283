//! What is wrong with a scene: the key of the file (`curve[2].radius`), what is wrong with
//! its value, and — once the scene's text is known — the line the key is on.

use std::fmt;

/// A scene that cannot be parsed, validated or built.
///
/// Its text is one line: `curve[2].radius: -1 is not possible; expected a number above 0 and
/// at most 1000000 (line 14)`.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneError {
    key: Option<String>,
    kind: SceneErrorKind,
    line: Option<usize>,
}

/// What is wrong, without the key.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SceneErrorKind {
    /// The TOML does not parse into a scene (syntax, unknown key, wrong type, unknown word).
    Parse {
        /// 1-based line and column of the offending text, if known.
        at: Option<(usize, usize)>,
        message: String,
    },
    /// A number out of its range: `{value} is not possible; expected {expected}`.
    Range { value: String, expected: String },
    /// A value the core refused (a key off its quadric, a method on the wrong space), in the
    /// words of a scene file.
    Core(slerpscope_core::Error),
    /// A request beyond the renderer's limits ([`crate::limits`]), named in the scene's words
    /// by `subject` (`size = [12000, 12000]`) or, without one, by itself.
    Limit {
        subject: Option<String>,
        error: crate::limits::LimitError,
    },
    /// Anything else, as one sentence.
    Invalid(String),
}

impl SceneError {
    /// An error of the key path `key` (`camera.eye`, `curve[0].keys`).
    pub fn at(key: impl Into<String>, kind: SceneErrorKind) -> Self {
        Self {
            key: Some(key.into()),
            kind,
            line: None,
        }
    }

    /// An error of the scene as a whole.
    #[must_use]
    pub fn whole(kind: SceneErrorKind) -> Self {
        Self {
            key: None,
            kind,
            line: None,
        }
    }

    /// `key: message`.
    pub fn invalid(key: impl Into<String>, message: impl fmt::Display) -> Self {
        Self::at(key, SceneErrorKind::Invalid(message.to_string()))
    }

    /// `key: {value} is not possible; expected {expected}`.
    pub fn range(
        key: impl Into<String>,
        value: impl fmt::Display,
        expected: impl fmt::Display,
    ) -> Self {
        Self::at(
            key,
            SceneErrorKind::Range {
                value: value.to_string(),
                expected: expected.to_string(),
            },
        )
    }

    /// `key: ` a limit error, its request named `subject` ([`crate::limits::LimitError::message`]).
    pub fn limit(
        key: impl Into<String>,
        subject: impl Into<String>,
        error: crate::limits::LimitError,
    ) -> Self {
        Self::at(
            key,
            SceneErrorKind::Limit {
                subject: Some(subject.into()),
                error,
            },
        )
    }

    /// `key: ` a core error in the words of a scene file.
    pub fn core(key: impl Into<String>, e: slerpscope_core::Error) -> Self {
        Self::at(key, SceneErrorKind::Core(e))
    }

    /// The key path this error is about, if it is about one.
    #[must_use]
    pub fn key(&self) -> Option<&str> {
        self.key.as_deref()
    }

    /// What is wrong.
    #[must_use]
    pub fn kind(&self) -> &SceneErrorKind {
        &self.kind
    }

    /// The line of the scene text the key is on, once [`SceneError::locate`] found it (a
    /// parse error carries its own line and column).
    #[must_use]
    pub fn line(&self) -> Option<usize> {
        self.line
    }

    /// The same error with the line of its key in the scene `text`, if the key is there.
    #[must_use]
    pub fn locate(mut self, text: &str) -> Self {
        if let Some(k) = &self.key {
            self.line = super::lines::line_of(text, k);
        }
        self
    }
}

impl fmt::Display for SceneErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneErrorKind::Parse {
                at: Some((line, col)),
                message,
            } => write!(f, "line {line}, column {col}: {message}"),
            SceneErrorKind::Parse { at: None, message } => f.write_str(message),
            SceneErrorKind::Range { value, expected } => {
                write!(f, "{value} is not possible; expected {expected}")
            }
            SceneErrorKind::Core(e) => f.write_str(&in_scene_words(e)),
            SceneErrorKind::Limit {
                subject: Some(s),
                error,
            } => f.write_str(&error.message(s)),
            SceneErrorKind::Limit {
                subject: None,
                error,
            } => write!(f, "{error}"),
            SceneErrorKind::Invalid(m) => f.write_str(m),
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(k) = &self.key {
            write!(f, "{k}: ")?;
        }
        write!(f, "{}", self.kind)?;
        if let Some(l) = self.line {
            write!(f, " (line {l})")?;
        }
        Ok(())
    }
}

impl std::error::Error for SceneError {}

impl From<SceneError> for String {
    fn from(e: SceneError) -> String {
        e.to_string()
    }
}

/// A core error with its advice in the words of a scene file (`normalize = true`,
/// `method = "bezier"`); the command line renames them for curves given as flags.
#[must_use]
pub fn in_scene_words(e: &slerpscope_core::Error) -> String {
    use slerpscope_core::Advice;
    e.with_advice(|a| match a {
        Advice::Normalize => "set normalize = true",
        Advice::ProjectionMethod => "method = \"bezier\"",
    })
}
