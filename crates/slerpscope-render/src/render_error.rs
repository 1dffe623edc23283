//! Why a picture could not be made: the one error of the renderer and of the draw lists it
//! takes.

use crate::gpu::GpuError;

/// Why a picture could not be made.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum RenderError {
    /// A curve drawn from the CPU with more `points` than the device binds (`max`).
    #[error(
        "a curve drawn from the CPU has {points} points; this GPU binds at most {max} points per curve (use fewer samples, or the gpu backend)"
    )]
    CurveTooLong { points: usize, max: u64 },
    /// A picture side of 0 or beyond the adapter's texture limit `max`.
    #[error(
        "image size {width}x{height} is not possible: each side must be between 1 and {max} (the adapter's texture limit)"
    )]
    Size { width: u32, height: u32, max: u32 },
    /// No memory for the pixels of a `width × height` picture.
    #[error("not enough memory for a {width}x{height} picture")]
    NoMemory { width: u32, height: u32 },
    /// Reading the picture back failed (wgpu's words, or no answer).
    #[error("cannot read the picture back from the GPU: {0}")]
    ReadBack(String),
    /// The read-back gave `bytes` bytes, not the picture's.
    #[error("the GPU gave back {bytes} bytes for a {width}x{height} picture")]
    ShortRead {
        bytes: usize,
        width: u32,
        height: u32,
    },
    /// The device reported an error.
    #[error(transparent)]
    Gpu(#[from] GpuError),
}

impl From<RenderError> for String {
    fn from(e: RenderError) -> String {
        e.to_string()
    }
}
