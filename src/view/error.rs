//! Why the viewer cannot show a scene: the panel shows it under the keys, the web page in its
//! title and at its foot, the native window as the run's `error:` line.

use crate::render::picture::PaintError;
use crate::render::scene::SceneError;
use crate::TimesError;
use std::sync::Arc;

/// A scene the viewer cannot draw; the last good one stays on screen.
#[derive(Clone, Debug, thiserror::Error)]
pub enum ViewError {
    /// The scene named `name` (a file, an example, a dropped file) does not parse or build:
    /// its error placed as the command line places it (`name: curve[0].keys: … (line 7)`).
    #[error("{name}: {error}")]
    Scene {
        name: String,
        error: Box<SceneError>,
    },
    /// The scene as edited in the panel does not build (it has no file to place the error in).
    #[error("{0}")]
    Edit(Box<SceneError>),
    /// The key times as edited are refused.
    #[error("key times: {0}")]
    Times(TimesError),
    /// The device could not evaluate its curves (the compute shader's samples).
    #[error(transparent)]
    Draw(Arc<PaintError>),
}

/// Two errors are the same when they say the same (the panel redraws on a change).
impl PartialEq for ViewError {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (
                ViewError::Scene { name, error },
                ViewError::Scene {
                    name: n2,
                    error: e2,
                },
            ) => name == n2 && error == e2,
            (ViewError::Edit(a), ViewError::Edit(b)) => a == b,
            (ViewError::Times(a), ViewError::Times(b)) => a == b,
            (ViewError::Draw(a), ViewError::Draw(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}
