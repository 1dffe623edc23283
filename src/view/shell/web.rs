//! The web shell: the viewer on a canvas of the page, driven by its address.
//!
//! `index.html?scene=squad-sphere` opens `examples/squad-sphere.toml` (any example by its
//! stem), `#scene=` a scene in the address itself (its TOML, raw-deflated, base64url),
//! `&backend=webgpu|webgl2` picks the backend, `&panel=off` hides the panel, `&size=WxH`
//! sizes the canvas. A `.toml` file dropped on the page replaces the scene. The page's
//! title begins with `ready` and names the backend once the first frame is on screen, and
//! is `error: …` — the command line's error line — when the scene cannot be drawn.

use super::{open_gfx, Shell, UserEvent};
use crate::render::limits::MAX_SCENE_BYTES;
use crate::view::state::{checked_scene, App, Options, EXAMPLES};
use base64::Engine;
use std::sync::Arc;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::platform::web::{EventLoopExtWebSys, WindowAttributesExtWebSys, WindowExtWebSys};
use winit::window::{Window, WindowAttributes};

/// The backend the page asked for or got.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Backend {
    WebGpu,
    WebGl2,
}

impl Backend {
    fn name(self) -> &'static str {
        match self {
            Backend::WebGpu => "webgpu",
            Backend::WebGl2 => "webgl2",
        }
    }
}

/// The web platform's state.
pub struct Platform {
    /// Whether the GPU is being opened (set on the first `resumed`).
    pub opening: bool,
    backend: Backend,
    /// Whether the title says `ready` for the scene on screen.
    ready: bool,
    /// The error line shown in the page (the panel's), as last written.
    shown: Option<String>,
}

fn document() -> Option<web_sys::Document> {
    web_sys::window()?.document()
}

fn set_title(s: &str) {
    if let Some(d) = document() {
        d.set_title(s);
    }
}

/// Writes `text` into the page's element `id` (the error line, the frame counts).
fn set_text(id: &str, text: &str) {
    if let Some(e) = document().and_then(|d| d.get_element_by_id(id)) {
        e.set_text_content(Some(text));
    }
}

/// The first error of a page that cannot show anything: the title, and the page's text.
fn fatal(e: &str) {
    let line = format!("error: {e}");
    web_sys::console::error_1(&line.as_str().into());
    set_title(&line);
    set_text("error", &line);
}

/// What the address asks for.
struct Params {
    backend: Backend,
    panel: bool,
    size: (u32, u32),
    /// The scene's name (for its errors) and text.
    scene: (String, String),
}

fn params() -> Result<Params, String> {
    let w = web_sys::window().ok_or("no window")?;
    let loc = w.location();
    let search = loc.search().unwrap_or_default();
    let q = web_sys::UrlSearchParams::new_with_str(&search)
        .map_err(|_| "the address's query cannot be read")?;
    let gpu = js_sys::Reflect::get(&w.navigator(), &"gpu".into())
        .map(|g| !g.is_undefined())
        .unwrap_or(false);
    let backend = match q.get("backend").as_deref() {
        None | Some("") => {
            if gpu {
                Backend::WebGpu
            } else {
                Backend::WebGl2
            }
        }
        Some("webgpu") => Backend::WebGpu,
        Some("webgl2") => Backend::WebGl2,
        Some(b) => return Err(format!("backend={b}: expected webgpu or webgl2")),
    };
    let panel = match q.get("panel").as_deref() {
        None | Some("") | Some("on") => true,
        Some("off") => false,
        Some(p) => return Err(format!("panel={p}: expected on or off")),
    };
    let size = match q.get("size") {
        None => {
            let iw = w
                .inner_width()
                .ok()
                .and_then(|v| v.as_f64())
                .unwrap_or(1280.0);
            let ih = w
                .inner_height()
                .ok()
                .and_then(|v| v.as_f64())
                .unwrap_or(720.0);
            (iw.max(1.0) as u32, ih.max(1.0) as u32)
        }
        Some(s) => s
            .split_once('x')
            .and_then(|(a, b)| Some((a.parse::<u32>().ok()?, b.parse::<u32>().ok()?)))
            .filter(|&(a, b)| (1..=8192).contains(&a) && (1..=8192).contains(&b))
            .ok_or(format!(
                "size={s}: expected WIDTHxHEIGHT, each 1 to 8192 pixels, like 1280x720"
            ))?,
    };
    let hash = loc.hash().unwrap_or_default();
    let embedded = js_sys::Reflect::get(&w, &"SLERPSCOPE_SCENE".into())
        .ok()
        .and_then(|v| v.as_string());
    let scene = if let Some(code) = hash.strip_prefix("#scene=") {
        ("scene.toml".to_string(), decode_scene(code)?)
    } else if let Some(name) = q.get("scene") {
        let (stem, text) = EXAMPLES.iter().find(|(n, _)| *n == name).ok_or_else(|| {
            let names: Vec<&str> = EXAMPLES.iter().map(|(n, _)| *n).collect();
            format!(
                "scene={name}: no example of that name; expected one of {}",
                names.join(", ")
            )
        })?;
        (format!("{stem}.toml"), text.to_string())
    } else if let Some(text) = embedded {
        let name = js_sys::Reflect::get(&w, &"SLERPSCOPE_SCENE_NAME".into())
            .ok()
            .and_then(|v| v.as_string())
            .unwrap_or_else(|| "scene.toml".into());
        (name, text)
    } else {
        let (stem, text) = EXAMPLES[0];
        (format!("{stem}.toml"), text.to_string())
    };
    Ok(Params {
        backend,
        panel,
        size,
        scene,
    })
}

/// A scene from the address: raw DEFLATE, base64url without padding, at most
/// [`MAX_SCENE_BYTES`] inflated.
fn decode_scene(code: &str) -> Result<String, String> {
    let bad = |why: &str| {
        format!("#scene=: {why}; expected the scene's TOML, raw-deflated and base64url-encoded")
    };
    let raw = base64::engine::general_purpose::URL_SAFE_NO_PAD
        .decode(code.trim_end_matches('='))
        .map_err(|e| bad(&format!("not base64url ({e})")))?;
    let text = miniz_oxide::inflate::decompress_to_vec_with_limit(&raw, MAX_SCENE_BYTES as usize)
        .map_err(|e| {
        bad(&format!(
            "not a raw DEFLATE stream of at most {MAX_SCENE_BYTES} bytes ({e:?})"
        ))
    })?;
    String::from_utf8(text).map_err(|_| bad("not UTF-8 text"))
}

pub(super) fn window_attributes(opts: &Options) -> WindowAttributes {
    Window::default_attributes()
        .with_title("slerpscope")
        .with_inner_size(winit::dpi::PhysicalSize::new(opts.size.0, opts.size.1))
        .with_append(true)
        .with_prevent_default(true)
}

pub(super) fn open(shell: &mut Shell, window: Arc<Window>) {
    if let Some(c) = window.canvas() {
        c.set_id("slerpscope");
    }
    let proxy = shell.proxy.clone();
    let size = shell.app.opts.size;
    let backend = match shell.platform.backend {
        Backend::WebGpu => wgpu::Backends::BROWSER_WEBGPU,
        Backend::WebGl2 => wgpu::Backends::GL,
    };
    wasm_bindgen_futures::spawn_local(async move {
        let instance_for = |b| {
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
            desc.backends = b;
            desc.flags = wgpu::InstanceFlags::empty();
            wgpu::Instance::new(desc)
        };
        let r = open_gfx(
            window,
            size,
            vec![backend],
            instance_for,
            crate::render::Antialias::Msaa,
        )
        .await;
        let _ = proxy.send_event(UserEvent::Opened(Box::new(r)));
    });
}

pub(super) fn quit(_el: &ActiveEventLoop) {}

pub(super) fn fail(shell: &mut Shell, _el: &ActiveEventLoop, e: String) {
    shell.platform.ready = false;
    fatal(&e);
}

/// A scene dropped on the page: shown, or its error line in the page and the title while
/// the last good scene stays.
pub(super) fn load_scene(shell: &mut Shell, name: &str, text: &str) {
    match shell.app.load(name, text) {
        Ok(()) => shell.platform.ready = false,
        Err(e) => set_title(&format!("error: {e}")),
    }
    shell.redraw();
}

/// The view as a PNG download, `slerpscope.png`.
pub(super) fn screenshot(shell: &mut Shell) {
    let proxy = shell.proxy.clone();
    match shell.app.screenshot_png() {
        Ok(png) => wasm_bindgen_futures::spawn_local(async move {
            let s = match png.await.and_then(|b| download(&b, "slerpscope.png")) {
                Ok(()) => "saved slerpscope.png (a download)".to_string(),
                Err(e) => format!("screenshot failed: {e}"),
            };
            let _ = proxy.send_event(UserEvent::Status(s));
        }),
        Err(e) => shell.app.status = format!("screenshot failed: {e}"),
    }
}

fn download(bytes: &[u8], name: &str) -> Result<(), String> {
    let fail = |_| "the browser refused the download".to_string();
    let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
    let opts = web_sys::BlobPropertyBag::new();
    opts.set_type("image/png");
    let blob =
        web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &opts).map_err(fail)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(fail)?;
    let d = document().ok_or("no document")?;
    let a: web_sys::HtmlAnchorElement = d.create_element("a").map_err(fail)?.unchecked_into();
    a.set_href(&url);
    a.set_download(name);
    a.click();
    let _ = web_sys::Url::revoke_object_url(&url);
    Ok(())
}

/// After a frame: the title says `ready` once a scene is on screen; the page shows the
/// panel's error line and the frame count (for the tests and the benchmark).
pub(super) fn drawn(shell: &mut Shell, _el: &ActiveEventLoop) {
    let app = &shell.app;
    let p = &mut shell.platform;
    let drawn = app.gfx.as_ref().is_some_and(|g| g.scene.is_some());
    if drawn && !p.ready {
        p.ready = true;
        let compute = if app.gfx.as_ref().is_some_and(|g| g.evaluator.is_some()) {
            "curves by the compute shader"
        } else {
            "curves by the CPU"
        };
        set_title(&format!("ready {} · {compute}", p.backend.name()));
    }
    let shown = app.edit.error.as_ref().map(ToString::to_string);
    if p.shown != shown {
        p.shown = shown;
        set_text(
            "error",
            p.shown
                .as_deref()
                .map(|e| format!("error: {e}"))
                .as_deref()
                .unwrap_or(""),
        );
    }
    set_text("frames", &app.frames.to_string());
}

/// Starts the viewer on the page (wasm-bindgen's start function calls it).
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        fatal(&format!("the viewer panicked: {info}"));
    }));
    let p = match params() {
        Ok(p) => p,
        Err(e) => return fatal(&e),
    };
    let (name, text) = &p.scene;
    let scene = match checked_scene(name, text) {
        Ok(f) => f,
        Err(e) => return fatal(&e.to_string()),
    };
    let el = match EventLoop::<UserEvent>::with_user_event().build() {
        Ok(el) => el,
        Err(e) => return fatal(&format!("cannot start the page's event loop: {e}")),
    };
    let opts = Options {
        size: p.size,
        panel: p.panel,
        ..Default::default()
    };
    let proxy = el.create_proxy();
    listen_for_drops(proxy.clone());
    let shell = Shell {
        app: App::new(scene, Some(p.scene.clone()), opts),
        proxy,
        platform: Platform {
            opening: false,
            backend: p.backend,
            ready: false,
            shown: None,
        },
    };
    el.spawn_app(shell);
}

/// A `.toml` file dropped anywhere on the page becomes the scene.
fn listen_for_drops(proxy: winit::event_loop::EventLoopProxy<UserEvent>) {
    let Some(d) = document() else { return };
    let over = Closure::<dyn FnMut(web_sys::DragEvent)>::new(|e: web_sys::DragEvent| {
        e.prevent_default();
    });
    let drop = Closure::<dyn FnMut(web_sys::DragEvent)>::new(move |e: web_sys::DragEvent| {
        e.prevent_default();
        let Some(file) = e
            .data_transfer()
            .and_then(|t| t.files())
            .and_then(|f| f.get(0))
        else {
            return;
        };
        let proxy = proxy.clone();
        wasm_bindgen_futures::spawn_local(async move {
            let name = file.name();
            if file.size() > MAX_SCENE_BYTES as f64 {
                let e = format!("{name}: the scene is larger than {MAX_SCENE_BYTES} bytes");
                set_title(&format!("error: {e}"));
                let _ = proxy.send_event(UserEvent::Status(e));
                return;
            }
            let text = wasm_bindgen_futures::JsFuture::from(file.text())
                .await
                .ok()
                .and_then(|v| v.as_string())
                .unwrap_or_default();
            let _ = proxy.send_event(UserEvent::Scene(name, text));
        });
    });
    let _ = d.add_event_listener_with_callback("dragover", over.as_ref().unchecked_ref());
    let _ = d.add_event_listener_with_callback("drop", drop.as_ref().unchecked_ref());
    over.forget();
    drop.forget();
}

/// The compute shader against the core, in the page (the browser tests call it through the
/// module's `gpu_check`): every curve of every example evaluated by `shaders/eval.wgsl` on a
/// WebGPU device of its own and by the core on the CPU. JSON: for each curve its samples
/// and the largest error relative to `max(1, |q|∞)` — or the GPU's refusal — and the bound
/// the GPU keeps where it answers.
pub async fn gpu_check() -> String {
    match gpu_check_inner().await {
        Ok(s) => s,
        Err(e) => serde_json::json!({ "error": e }).to_string(),
    }
}

async fn gpu_check_inner() -> Result<String, String> {
    use crate::render::eval::{EvalCurve, Evaluator, GPU_BOUND};
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::BROWSER_WEBGPU;
    let instance = wgpu::Instance::new(desc);
    let adapter = instance
        .request_adapter(&Default::default())
        .await
        .map_err(|e| format!("no WebGPU adapter: {e}"))?;
    let gpu = crate::render::Gpu::open_async(instance, adapter)
        .await
        .map_err(|e| e.to_string())?;
    let ev = Evaluator::new(&gpu);
    let mut curves = Vec::new();
    for (stem, text) in EXAMPLES {
        let f = checked_scene(stem, text).map_err(|e| e.to_string())?;
        for (i, c) in f.curve.iter().enumerate() {
            let name = format!("{stem}: curve[{i}]");
            let b = c.request().build().map_err(|e| format!("{name}: {e}"))?;
            let (_, cpu) = crate::sample(&b.curve, &b.plan).map_err(|e| format!("{name}: {e}"))?;
            let ec = EvalCurve {
                curve: &b.curve,
                plan: &b.plan,
                reference: glam::DVec3::Z,
                stereographic: false,
                color: [1.0; 4],
            };
            let entry = match ev.coords_async(&gpu, std::slice::from_ref(&ec)).await {
                Ok(g) if g.len() == cpu.len() => {
                    let worst = g
                        .iter()
                        .zip(&cpu)
                        .map(|(a, c)| {
                            let scale = c.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                            a.iter()
                                .zip(c)
                                .map(|(x, y)| (f64::from(*x) - y).abs())
                                .fold(0.0, f64::max)
                                / scale
                        })
                        .fold(0.0, f64::max);
                    serde_json::json!({ "curve": name, "samples": g.len(), "worst": worst })
                }
                Ok(g) => {
                    serde_json::json!({ "curve": name, "error": format!("{} samples, expected {}", g.len(), cpu.len()) })
                }
                Err(e) => serde_json::json!({ "curve": name, "refused": e.to_string() }),
            };
            curves.push(entry);
        }
    }
    Ok(serde_json::json!({ "bound": GPU_BOUND, "curves": curves }).to_string())
}
