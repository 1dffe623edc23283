//! The GPU renderer (feature `render`): meshes of the three spheres and the light cone,
//! curves as lit tubes, models turned by q(t), TOML scenes, plots and the thesis's figures.
//! It sits on top of the math core and is the only part that needs wgpu.

pub mod animation;
pub mod camera;
pub mod color;
pub mod eval;
pub mod figures;
pub mod gpu;
pub mod limits;
pub mod mesh;
pub mod models;
pub mod orbit;
pub mod picture;
pub mod plot;
pub mod renderer;
pub mod scene;
pub mod scene_shader;
pub mod text;

pub use camera::{Camera, Projection};
pub use color::Color;
pub use gpu::{Api, Gpu};
pub use picture::Painter;
pub use renderer::{CurveSource, DrawList, GpuScene, Offscreen, Renderer};
pub use scene::{Built, SceneFile};
