//! The viewer's shell: winit's application loop, the same on a native window and on the
//! browser's canvas. What differs — opening the GPU (blocking natively, in a later task in a
//! browser), quitting, screenshots (a file, a download), reporting (stderr, the page's
//! title) — is the platform module's (`native`, `web`).

use super::input::action;
use super::passes::{targets, Gfx, PanelCache};
use super::state::App;
use crate::render::gpu::Gpu;
use crate::render::orbit::Action;
use crate::render::renderer::Renderer;
use crate::render::{eval::Evaluator, text};
use std::sync::Arc;
use web_time::Instant;
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoopProxy};
use winit::window::{Window, WindowId};

#[cfg(not(target_arch = "wasm32"))]
pub mod native;
#[cfg(not(target_arch = "wasm32"))]
use native as platform;
#[cfg(target_arch = "wasm32")]
pub mod web;
#[cfg(target_arch = "wasm32")]
use web as platform;

/// What reaches the loop from outside its events.
pub(super) enum UserEvent {
    /// The GPU of the window, opened (in a browser it comes in a later task).
    Opened(Box<Result<Gfx, String>>),
    /// A scene to show, by its name and text (a file dropped on the page, the menu).
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    Scene(String, String),
    /// A screenshot was saved or failed (the message for the panel).
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    Status(String),
}

/// The viewer and its platform's handles.
pub(super) struct Shell {
    pub app: App,
    pub proxy: EventLoopProxy<UserEvent>,
    pub platform: platform::Platform,
}

impl ApplicationHandler<UserEvent> for Shell {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.app.gfx.is_some() || self.platform.opening {
            return;
        }
        let window = match el.create_window(platform::window_attributes(&self.app.opts)) {
            Ok(w) => Arc::new(w),
            Err(e) => return self.fail(el, format!("cannot open a window: {e}")),
        };
        self.platform.opening = true;
        platform::open(self, window);
    }

    fn user_event(&mut self, el: &ActiveEventLoop, event: UserEvent) {
        match event {
            UserEvent::Opened(r) => match *r {
                Ok(g) => {
                    g.window.request_redraw();
                    self.app.gfx = Some(g);
                    self.app.rebuild();
                    if let Some(e) = self.app.edit.error.clone() {
                        self.fail(el, e.to_string());
                    }
                }
                Err(e) => self.fail(el, e),
            },
            UserEvent::Scene(name, text) => platform::load_scene(self, &name, &text),
            UserEvent::Status(s) => {
                self.app.status = s;
                self.redraw();
            }
        }
    }

    fn window_event(&mut self, el: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let consumed = match self.app.gfx.as_mut() {
            Some(g) => {
                let r = g.egui_state.on_window_event(&g.window, &event);
                if r.repaint {
                    g.window.request_redraw();
                }
                r.consumed
            }
            None => return,
        };
        let now = self.app.start.elapsed().as_secs_f64();
        match &event {
            WindowEvent::Resized(s) => self.resize(s.width, s.height),
            WindowEvent::RedrawRequested => self.frame(el),
            _ => {}
        }
        if let Some(a) = action(&mut self.app.input, &event, consumed, now) {
            match a {
                Action::Quit => platform::quit(el),
                Action::Screenshot => platform::screenshot(self),
                _ => {}
            }
            self.app.apply(a);
            self.redraw();
        }
    }

    fn about_to_wait(&mut self, _el: &ActiveEventLoop) {
        let a = &self.app;
        if a.play.playing || a.opts.frames.is_some() || a.opts.orbit_per_frame != 0.0 {
            self.redraw();
        }
    }
}

impl Shell {
    fn redraw(&self) {
        if let Some(g) = &self.app.gfx {
            g.window.request_redraw();
        }
    }

    /// Reports an error that leaves nothing to show (natively: the run fails with it).
    fn fail(&mut self, el: &ActiveEventLoop, e: String) {
        platform::fail(self, el, e);
    }

    fn resize(&mut self, width: u32, height: u32) {
        let Some(g) = self.app.gfx.as_mut() else {
            return;
        };
        if width == 0 || height == 0 {
            return;
        }
        let max = g.gpu.max_texture_side();
        g.config.width = width.min(max);
        g.config.height = height.min(max);
        g.surface.configure(g.gpu.device(), &g.config);
        g.targets = targets(&g.gpu, &g.renderer, &g.config, g.view_format);
        if g.panel.is_some() {
            g.panel = Some(PanelCache::new(&g.gpu, &g.config));
        }
    }

    fn frame(&mut self, el: &ActiveEventLoop) {
        let app = &mut self.app;
        let dt = app.last_frame.elapsed().as_secs_f64();
        app.last_frame = Instant::now();
        app.play.advance(dt);
        if let Some(o) = app.orbit.as_mut() {
            o.orbit(app.opts.orbit_per_frame);
        }
        app.draw();
        app.frames += 1;
        if app.frames == 1 {
            app.first_frame = Some(Instant::now());
        }
        platform::drawn(self, el);
    }
}

/// Opens the GPU for `window` on the first of `backends` that gives an adapter for it: the
/// device, the surface in an sRGB format (or a linear one drawn through an sRGB view), the
/// renderer, the compute pipelines where the device has compute shaders, and egui. `size`
/// is the window's where it has none yet (a canvas not yet laid out).
pub(super) async fn open_gfx(
    window: Arc<Window>,
    size: (u32, u32),
    backends: Vec<wgpu::Backends>,
    instance_for: impl Fn(wgpu::Backends) -> wgpu::Instance,
    antialias: crate::render::Antialias,
) -> Result<Gfx, String> {
    let mut last = String::from(crate::render::gpu::NO_ADAPTER);
    for b in backends {
        let instance = instance_for(b);
        let Ok(surface) = instance.create_surface(window.clone()) else {
            continue;
        };
        let adapter = match instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                compatible_surface: Some(&surface),
                ..Default::default()
            })
            .await
        {
            Ok(a) => a,
            Err(e) => {
                last = format!("no adapter for the window on {b:?}: {e}");
                continue;
            }
        };
        let caps = surface.get_capabilities(&adapter);
        let Some(&first) = caps.formats.first() else {
            last = format!("the window's surface has no format on {b:?}");
            continue;
        };
        let mut gpu = Gpu::open_async(instance, adapter)
            .await
            .map_err(|e| e.to_string())?;
        gpu.antialias = antialias;
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| f.is_srgb())
            .unwrap_or(first);
        // a browser's canvas takes only linear formats (WebGPU draws sRGB through a view
        // of one); elsewhere the sRGB format itself
        #[cfg(target_arch = "wasm32")]
        let format = if b == wgpu::Backends::BROWSER_WEBGPU {
            format.remove_srgb_suffix()
        } else {
            format
        };
        let view_format = format.add_srgb_suffix();
        let inner = window.inner_size();
        let size = if inner.width == 0 || inner.height == 0 {
            winit::dpi::PhysicalSize::new(size.0, size.1)
        } else {
            inner
        };
        // the panel is copied onto frames where the surface allows it (PanelCache)
        let copy_panel =
            caps.usages.contains(wgpu::TextureUsages::COPY_DST) && view_format == format;
        let max = gpu.max_texture_side();
        let config = wgpu::SurfaceConfiguration {
            usage: if copy_panel {
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_DST
            } else {
                wgpu::TextureUsages::RENDER_ATTACHMENT
            },
            format,
            color_space: Default::default(),
            width: size.width.clamp(1, max),
            height: size.height.clamp(1, max),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            // opaque where it can be: a page would show through a translucent surface's
            // alpha on a canvas composited with the page
            alpha_mode: if caps.alpha_modes.contains(&wgpu::CompositeAlphaMode::Opaque) {
                wgpu::CompositeAlphaMode::Opaque
            } else {
                caps.alpha_modes[0]
            },
            view_formats: if view_format == format {
                vec![]
            } else {
                vec![view_format]
            },
        };
        surface.configure(gpu.device(), &config);
        let renderer = Renderer::new(&gpu, view_format);
        let evaluator = gpu.has_compute().then(|| Evaluator::new(&gpu));
        let targets = targets(&gpu, &renderer, &config, view_format);
        let egui_ctx = egui::Context::default();
        let mut fonts = egui::FontDefinitions::empty();
        fonts.font_data.insert(
            "dejavu".into(),
            Arc::new(egui::FontData::from_static(text::FONT_BYTES)),
        );
        for fam in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
            fonts.families.entry(fam).or_default().push("dejavu".into());
        }
        egui_ctx.set_fonts(fonts);
        let egui_state = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            window.theme(),
            Some(max as usize),
        );
        let egui_renderer = egui_wgpu::Renderer::new(
            gpu.device(),
            view_format,
            egui_wgpu::RendererOptions::default(),
        );
        let panel = copy_panel.then(|| PanelCache::new(&gpu, &config));
        return Ok(Gfx {
            window,
            gpu,
            surface,
            config,
            view_format,
            renderer,
            evaluator,
            targets,
            scene: None,
            egui_ctx,
            egui_state,
            egui_renderer,
            moving: None,
            panel,
        });
    }
    Err(last)
}
