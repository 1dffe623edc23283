//! # slerpscope-render
//!
//! The GPU renderer of slerpscope: meshes of the three spheres and the light cone, curves as
//! lit tubes evaluated on the CPU or in a WGSL compute shader, models turned by q(t), TOML
//! scenes, plots and vector figures — a scene in, an RGBA image out, headlessly (Vulkan,
//! or Mesa's lavapipe and GL on machines without a GPU).
//!
//! It sits on the math core (`slerpscope-core`) and knows nothing of command-line flags,
//! environment variables, output files or windows: the `slerpscope` application passes those
//! in as values ([`gpu::Api`], [`gpu::Gpu::antialias`]) and writes what comes out.

pub mod animation;
pub mod camera;
pub mod color;
pub mod draw;
pub mod eval;
pub mod fxaa;
pub mod gpu;
pub mod layout;
pub mod limits;
pub mod mesh;
pub mod models;
pub mod orbit;
pub mod picture;
pub mod plot;
mod render_error;
pub mod renderer;
pub mod scene;
pub mod shaders;
pub mod svg;
mod tables;
pub mod text;

pub use camera::{Camera, Projection};
pub use color::Color;
pub use draw::{CurveSource, DrawList, GpuJob, SurfaceShape};
pub use eval::EvalError;
pub use gpu::{Antialias, Api, Gpu, GpuError, TextureLimit};
pub use limits::{InputError, LimitError};
pub use picture::{PaintError, Painter};
pub use renderer::{GpuScene, Offscreen, RenderError, Renderer};
pub use scene::{Built, SceneError, SceneFile};

/// The crate README's example, compiled and run as a doctest so that it cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
