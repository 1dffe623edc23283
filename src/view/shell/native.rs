//! The native shell: a winit window on X11 (or Wayland with the feature `wayland`), the GPU
//! opened blocking, screenshots written as files, errors returned to the command line.

use super::{open_gfx, Shell, UserEvent};
use crate::env::ensure_runtime_dir;
use crate::render::gpu::Api;
use crate::render::scene::SceneFile;
use crate::view::state::{App, Options};
use std::path::PathBuf;
use std::sync::Arc;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, OwnedDisplayHandle};
use winit::window::{Window, WindowAttributes};

/// The native platform's handles.
pub struct Platform {
    display: OwnedDisplayHandle,
    /// Whether the window is being opened (set on the first `resumed`).
    pub opening: bool,
}

pub(super) fn window_attributes(opts: &Options) -> WindowAttributes {
    Window::default_attributes()
        .with_title("slerpscope")
        .with_inner_size(winit::dpi::PhysicalSize::new(opts.size.0, opts.size.1))
}

/// Opens the GPU for `window`, blocking: Vulkan, then GL (or the one `SLERPSCOPE_GPU` names).
pub(super) fn open(shell: &mut Shell, window: Arc<Window>) {
    let display = shell.platform.display.clone();
    let size = shell.app.opts.size;
    let r = (|| {
        let order = match crate::env::gpu_api()? {
            Api::Auto => vec![wgpu::Backends::VULKAN, wgpu::Backends::GL],
            Api::Vulkan => vec![wgpu::Backends::VULKAN],
            Api::Gl => vec![wgpu::Backends::GL],
        };
        // the window is drawn with MSAA unless the environment says otherwise (FXAA works
        // on pictures read back: the viewer's screenshots)
        let aa = crate::env::antialias()
            .map_err(String::from)?
            .unwrap_or(crate::render::Antialias::Msaa);
        let instance_for = |b| {
            let mut desc =
                wgpu::InstanceDescriptor::new_with_display_handle(Box::new(display.clone()));
            desc.backends = b;
            desc.flags = wgpu::InstanceFlags::empty();
            wgpu::Instance::new(desc)
        };
        pollster::block_on(open_gfx(window, size, order, instance_for, aa))
    })();
    let _ = shell.proxy.send_event(UserEvent::Opened(Box::new(r)));
}

pub(super) fn quit(el: &ActiveEventLoop) {
    el.exit();
}

pub(super) fn fail(shell: &mut Shell, el: &ActiveEventLoop, e: String) {
    shell.app.error = Some(e);
    el.exit();
}

pub(super) fn load_scene(_shell: &mut Shell, _name: &str, _text: &str) {}

/// Saves the view as `slerpscope-<seconds>.png` in the working directory.
pub(super) fn screenshot(shell: &mut Shell) {
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let path = PathBuf::from(format!("slerpscope-{stamp}.png"));
    shell.app.status = match save(&shell.app, &path) {
        Ok(()) => format!("saved {}", path.display()),
        Err(e) => format!("screenshot failed: {e}"),
    };
}

/// Writes the screenshot all or nothing, through links and devices, removed on a signal
/// ([`crate::outfile`]).
fn save(app: &App, path: &std::path::Path) -> Result<(), String> {
    let png = pollster::block_on(app.screenshot_png()?)?;
    crate::outfile::write_file(path, ".png", |w| {
        w.write_all(&png)
            .map_err(|e| format!("cannot write '{}': {e}", path.display()))
    })
}

/// After a frame: with `--frames`, the rate, the screenshot and the end of the run.
pub(super) fn drawn(shell: &mut Shell, el: &ActiveEventLoop) {
    let app = &mut shell.app;
    if app.opts.frames.is_none_or(|n| app.frames < n) {
        return;
    }
    // the rate over the frames after the first (which opens the window and compiles the
    // pipelines)
    if let Some(first) = app.first_frame {
        let secs = first.elapsed().as_secs_f64();
        if app.frames > 1 && secs > 0.0 {
            eprintln!(
                "{} frames in {secs:.2} s after the first: {:.1} frames/s",
                app.frames - 1,
                (app.frames - 1) as f64 / secs
            );
        }
    }
    if let Some(p) = app.opts.screenshot.clone() {
        if let Err(e) = save(app, &p) {
            app.error = Some(e);
        }
    }
    el.exit();
}

/// Whether a display is there to open a window on: an X display, or a Wayland one where
/// the build has the feature `wayland` (without it, Wayland sessions go through XWayland,
/// which sets `DISPLAY`).
#[must_use]
pub fn has_display() -> bool {
    let set = |v: &str| std::env::var_os(v).is_some_and(|d| !d.is_empty());
    set("DISPLAY") || (cfg!(feature = "wayland") && set("WAYLAND_DISPLAY"))
}

/// Opens the viewer on `scene` and runs it until the window is closed.
///
/// # Errors
/// No display, no GPU for the window, a scene that cannot be drawn, or a screenshot that
/// cannot be written: the message, in the command line's words.
pub fn run(scene: SceneFile, opts: Options) -> Result<(), String> {
    if !has_display() {
        let why = if cfg!(feature = "wayland") {
            "neither DISPLAY nor WAYLAND_DISPLAY is set"
        } else {
            "DISPLAY is not set; this build reaches Wayland through XWayland only, `--features wayland` builds a native Wayland client"
        };
        return Err(format!("no display to open a window on ({why}); use `slerpscope render` for a picture or `slerpscope animate` for an animation"));
    }
    ensure_runtime_dir();
    let el = EventLoop::<UserEvent>::with_user_event().build().map_err(|e| format!("cannot connect to the display: {e}; use `slerpscope render` or `slerpscope animate` instead"))?;
    el.set_control_flow(ControlFlow::Poll);
    let mut shell = Shell {
        app: App::new(scene, None, opts),
        proxy: el.create_proxy(),
        platform: Platform {
            display: el.owned_display_handle(),
            opening: false,
        },
    };
    el.run_app(&mut shell)
        .map_err(|e| format!("the window's event loop failed: {e}"))?;
    match shell.app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}
