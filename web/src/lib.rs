//! The web page's entry point: wasm-bindgen's start function opens the viewer's web shell
//! (`slerpscope::view`, feature `web`) on the page. `web/build` compiles this crate to
//! wasm32 and writes the static site to `web/dist/`.

/// Runs when the page has loaded the module.
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen(start)]
pub fn start() {
    slerpscope::view::start();
}

/// The compute shader against the core on the page's WebGPU (JSON; the browser tests call
/// it): see `slerpscope::view::gpu_check`.
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen]
pub async fn gpu_check() -> String {
    slerpscope::view::gpu_check().await
}
