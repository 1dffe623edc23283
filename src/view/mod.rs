//! The interactive viewer: a scene drawn with the same renderer as `render`, an orbit camera,
//! playback of the model along the curve, and an egui panel to edit the curve live — one
//! viewer for a native window (feature `window`) and for the browser's canvas (feature
//! `web`, on wasm32).
//!
//! - `state`: the scene as given, the panel's edit, the camera and the playback;
//! - `input`: window events as camera and playback actions;
//! - `panel`: the egui panel and the key labels;
//! - `passes`: the GPU objects of a window and the passes that draw into it;
//! - `frame`: one frame: the panel, the 3-D view and the edits they gave;
//! - `error`: why a scene cannot be shown ([`ViewError`]);
//! - `shell`: winit's loop, and each platform's part of it (`native`, `web`).

mod error;
mod frame;
mod input;
mod panel;
mod passes;
mod shell;
mod state;

pub use error::ViewError;
#[cfg(not(target_arch = "wasm32"))]
pub use shell::native::{has_display, run};
#[cfg(target_arch = "wasm32")]
pub use shell::web::{gpu_check, start};
pub use state::{example_keys, Edit, Options};
