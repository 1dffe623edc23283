//! The integration tests of the application, linked into one test binary: each linked the
//! whole wgpu stack on its own when they were eleven (`cargo test --test it gpu::` runs one
//! file's tests; the test names carry their module, e.g. `window::`).

#[path = "../common/mod.rs"]
mod common;

mod animate;
mod cli;
mod cli_render;
mod faults;
mod gpu;
mod hostile;
mod outputs;
mod readme;
mod render;
mod scenes;
mod shaders;
mod svg;
mod web;
mod window;
