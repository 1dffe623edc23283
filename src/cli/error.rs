//! The command line's one error type: every way a subcommand fails, typed, and printed by
//! [`super::run`] as one `error:` line (exit status 2).
//!
//! The libraries' errors arrive by `?` (`#[from]`) and keep their own text, except where the
//! command line words them itself: a core error about the curve flags names the flags
//! ([`slerpscope::words::flag_words`]), and a scene error is placed in its file (and line) or,
//! for the scene made from curve flags, named as the flags
//! ([`slerpscope::words::scene_flag_words`]).

use slerpscope::outfile::OutputError;
#[cfg(feature = "render")]
use slerpscope::render::{
    limits::InputError, scene::SceneError, EvalError, GpuError, PaintError, RenderError,
};
use std::path::PathBuf;

/// Why a subcommand failed.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A flag, an argument or a combination of them that the command line refuses, in its
    /// own words (`--frames 0: give at least one frame`).
    #[error("{0}")]
    Message(String),
    /// A core error about the curve of the flags, in the flags' words.
    #[error("{}", slerpscope::words::flag_words(.0))]
    Core(#[from] slerpscope::Error),
    /// A sample the core's check refused (not finite, off its quadric), or a sink that
    /// failed, in the core's own words.
    #[error("{0}")]
    Sample(slerpscope::Error),
    /// An error of a scene: in the file `file` (`scene.toml: curve[0].keys: … (line 7)`), or,
    /// without one, of the scene made from the curve flags, in the flags' words.
    #[cfg(feature = "render")]
    #[error("{}", scene_words(.file, .error))]
    Scene {
        /// The scene file; `None` for curve flags.
        file: Option<PathBuf>,
        /// What is wrong, located in the file's text when there is one.
        error: Box<SceneError>,
    },
    /// An output that cannot be written (or whose place cannot be).
    #[error(transparent)]
    Output(#[from] OutputError),
    /// `SLERPSCOPE_ISA` names no instruction set.
    #[error(transparent)]
    Isa(#[from] slerpscope::env::IsaError),
    /// What the environment asked for of the GPU (`SLERPSCOPE_GPU`, `SLERPSCOPE_AA`).
    #[cfg(feature = "render")]
    #[error(transparent)]
    Env(#[from] slerpscope::env::EnvError),
    /// The GPU could not be opened or used.
    #[cfg(feature = "render")]
    #[error(transparent)]
    Gpu(#[from] GpuError),
    /// A picture larger than the device's textures, asked for by `--size`.
    #[cfg(feature = "render")]
    #[error("{}", .0.message("--size"))]
    Texture(slerpscope::render::TextureLimit),
    /// A picture that cannot be rendered.
    #[cfg(feature = "render")]
    #[error(transparent)]
    Render(#[from] RenderError),
    /// A picture that cannot be painted or encoded.
    #[cfg(feature = "render")]
    #[error(transparent)]
    Paint(#[from] PaintError),
    /// The compute shader's samples that cannot be had.
    #[cfg(feature = "render")]
    #[error(transparent)]
    Eval(#[from] EvalError),
    /// A vector picture that cannot be drawn.
    #[cfg(feature = "render")]
    #[error(transparent)]
    Svg(#[from] slerpscope::render::svg::SvgError),
    /// A plot that cannot be drawn.
    #[cfg(feature = "render")]
    #[error(transparent)]
    Plot(#[from] slerpscope::render::plot::PlotError),
    /// A figure of the thesis that cannot be built.
    #[cfg(feature = "render")]
    #[error(transparent)]
    Figure(#[from] slerpscope::figures::FigureError),
    /// An animation or a figure file that cannot be written.
    #[cfg(feature = "render")]
    #[error(transparent)]
    Export(#[from] slerpscope::export::ExportError),
    /// An input file (a scene) that cannot be read.
    #[cfg(feature = "render")]
    #[error(transparent)]
    Input(#[from] InputError),
}

#[cfg(feature = "render")]
fn scene_words(file: &Option<PathBuf>, e: &SceneError) -> String {
    match file {
        Some(p) => format!("{}: {e}", p.display()),
        None => slerpscope::words::scene_flag_words(e),
    }
}

#[cfg(feature = "render")]
impl From<slerpscope::render::TextureLimit> for CliError {
    fn from(e: slerpscope::render::TextureLimit) -> Self {
        CliError::Texture(e)
    }
}

impl From<String> for CliError {
    fn from(s: String) -> Self {
        CliError::Message(s)
    }
}

impl From<&str> for CliError {
    fn from(s: &str) -> Self {
        CliError::Message(s.to_string())
    }
}

/// A subcommand's result.
pub type CliResult<T = ()> = Result<T, CliError>;
