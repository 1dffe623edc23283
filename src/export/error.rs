//! Why an export (an animation, a figure's panels, the interactive figure file) could not be
//! written. Nothing is left behind when one fails ([`crate::outfile`]).

use crate::outfile::OutputError;
use crate::render::animation::FrameError;
use crate::render::{PaintError, RenderError};
use std::path::PathBuf;

/// Why an export failed; its text is one line that names the file or the step.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExportError {
    /// The directory of numbered frames (`anim.png` → `anim/`) is there already.
    #[error("the frame directory '{}' already exists; remove it or choose another --output", .0.display())]
    FrameDirExists(PathBuf),
    /// An MP4 was asked for and no `ffmpeg` runs.
    #[error("writing .mp4 needs an ffmpeg binary on the PATH (apt-get install ffmpeg), or use --output anim.gif")]
    NoFfmpeg,
    /// An animation's file name names no format.
    #[error("the output '{}' must end in .gif, .png (a directory of numbered frames) or .mp4", .0.display())]
    Extension(PathBuf),
    /// A picture size the format cannot hold (`why`).
    #[error("the size {width}x{height} cannot be written as {format}: {why}")]
    Size {
        width: u32,
        height: u32,
        format: &'static str,
        why: &'static str,
    },
    /// The output (or a temporary beside it) cannot be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A figure's panel cannot be built, rendered or drawn.
    #[error(transparent)]
    Figure(Box<crate::figures::FigureError>),
    /// A frame or a panel cannot be rendered.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// A picture cannot be painted or encoded as PNG.
    #[error(transparent)]
    Paint(#[from] PaintError),
    /// A step that reads or writes failed: `what` names the step and its file.
    #[error("{what}: {source}")]
    Io {
        what: String,
        #[source]
        source: std::io::Error,
    },
    /// ffmpeg could not be fed its frames.
    #[error("cannot talk to ffmpeg")]
    FfmpegPipe,
    /// ffmpeg failed, with the first line it printed.
    #[error("ffmpeg failed: {0}")]
    Ffmpeg(String),
    /// ffmpeg exited without a whole MP4 (what is missing).
    #[error("ffmpeg wrote an incomplete MP4 ({0}); is the disk full?")]
    IncompleteMp4(Mp4Defect),
    /// The GIF encoder failed.
    #[error("cannot encode the GIF: {0}")]
    Gif(#[from] gif::EncodingError),
    /// The encoder thread stopped without saying why.
    #[error("the encoder stopped")]
    EncoderStopped,
    /// `SLERPSCOPE_WEB_DIST` names a folder without the web bundle.
    #[error("SLERPSCOPE_WEB_DIST={}: no web bundle there (expected slerpscope_web_bg.wasm, slerpscope_web.js and index.html); build it with web/build", .0.display())]
    NoBundleAt(PathBuf),
    /// The web bundle is not built.
    #[error("an .html figure needs the web bundle (slerpscope_web_bg.wasm, slerpscope_web.js and index.html in web/dist/), which is not built; build it with web/build in the source tree (or set SLERPSCOPE_WEB_DIST to its folder)")]
    NoBundle,
    /// A file of the web bundle is not UTF-8 text.
    #[error("the web bundle's {0} is not UTF-8 text")]
    BundleNotText(&'static str),
    /// The bundle's page is not the one `web/build` writes.
    #[error("the web bundle's index.html is not the page web/build writes (no `{0}`); build it again with web/build")]
    BundlePage(&'static str),
}

impl ExportError {
    /// An I/O failure of the step `what`.
    pub fn io(what: impl Into<String>) -> impl FnOnce(std::io::Error) -> ExportError {
        let what = what.into();
        move |source| ExportError::Io { what, source }
    }
}

impl From<crate::figures::FigureError> for ExportError {
    fn from(e: crate::figures::FigureError) -> Self {
        ExportError::Figure(Box::new(e))
    }
}

impl From<FrameError<ExportError>> for ExportError {
    fn from(e: FrameError<ExportError>) -> Self {
        match e {
            FrameError::Render(e) => ExportError::Render(e),
            FrameError::Scene(e) => ExportError::Paint(e),
            FrameError::Sink(e) => e,
        }
    }
}

/// What an MP4 that is not whole lacks, as far as its top-level boxes tell.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Mp4Defect {
    /// The file cannot be read back.
    #[error("cannot read it: {0}")]
    Unreadable(#[source] std::io::Error),
    /// Fewer than the 8 bytes of a box header at its end.
    #[error("{0} stray bytes at its end")]
    StrayBytes(u64),
    /// A 64-bit box size cut short.
    #[error("a box header is cut short")]
    HeaderCut,
    /// A box longer than what is left of the file.
    #[error("the box '{kind}' at byte {at} is cut short")]
    BoxCut { kind: String, at: u64 },
    /// A box every MP4 has.
    #[error("no '{0}' box")]
    Missing(&'static str),
}
