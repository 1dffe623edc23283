//! The interactive viewer (feature `window`): a winit window drawing a scene with the same
//! renderer as `render`, an orbit camera, playback of the model along the curve, and an egui
//! panel to edit the curve live.

use crate::env::ensure_runtime_dir;
use crate::render::camera::Camera;
use crate::render::gpu::{Api, Gpu};
use crate::render::orbit::{Action, Button, Input, Key, OrbitCamera, Playback};
use crate::render::picture::{annotate_frame, png_bytes, resolve_jobs};
use crate::render::renderer::{GpuScene, Offscreen, Renderer, OFFSCREEN_FORMAT};
use crate::render::scene::{
    self, Backend, Built, CurveSpec, ModelSpec, SceneFile, SurfaceKind, SurfaceSpec,
};
use crate::render::{eval::Evaluator, text};
use crate::{angular_velocity, CurveRequest, KeyTimes, Method, Metric, Space, Variant};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, OwnedDisplayHandle};
use winit::keyboard::{Key as WKey, NamedKey};
use winit::window::{Window, WindowId};

/// How the viewer runs.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Render this many frames, save the last one to `screenshot`, and exit.
    pub frames: Option<u64>,
    pub screenshot: Option<PathBuf>,
    /// Turn the camera by this many degrees per frame (scripted orbit, for tests).
    pub orbit_per_frame: f64,
    /// Start with the playback running.
    pub play: bool,
    pub size: (u32, u32),
}

/// The editable state of the panel: the first curve of the scene and the display toggles.
#[derive(Clone, Debug, PartialEq)]
pub struct Edit {
    /// The curve being edited, with the defaults every curve request shares.
    pub curve: CurveRequest,
    pub show_surface: bool,
    pub show_grid: bool,
    pub show_cone: bool,
    pub show_inner: bool,
    pub show_model: bool,
    /// The key times as edited (`None`: `0, 1, …, K−1`); checked when the scene is rebuilt.
    pub times: Option<Vec<f64>>,
    /// The message of the last edit that could not be drawn (the last good curve stays).
    pub error: Option<String>,
}

/// Example keys for a space (the panel's "example keys").
pub fn example_keys(space: Space) -> Vec<Vec<f64>> {
    match space {
        Space::Quaternion => vec![
            vec![1.0, 0.0, 0.0, 0.0],
            vec![0.7, 0.7, 0.0, 0.0],
            vec![0.5, 0.5, 0.5, 0.5],
            vec![0.7, 0.0, 0.7, 0.0],
        ],
        Space::Sphere => vec![
            vec![0.6403, -0.7631, -0.0872],
            vec![0.7849, -0.366, 0.5],
            vec![0.4698, 0.671, 0.5736],
            vec![0.6645, 0.6645, -0.342],
        ],
        Space::Split => vec![
            vec![1.0, 0.0, 0.0, 0.0],
            vec![1.1276, 0.0, 0.5211, 0.0],
            vec![1.1276, 0.3, 0.0, 0.5],
            vec![1.0, 0.2, 0.2, 0.0],
        ],
        Space::Hyperbolic => vec![
            vec![1.5431, 0.9, -0.8511],
            vec![1.1545, 0.5674, 0.1150],
            vec![1.6685, 0.7753, 1.0921],
            vec![1.3836, -0.3115, 0.9068],
        ],
        Space::Lorentzian => vec![
            vec![-0.7, 1.1469, -0.4180],
            vec![0.35, 1.0, 0.3620],
            vec![1.0, 0.8216, 1.1534],
            vec![0.15, -0.1801, 1.0003],
        ],
    }
}

impl Edit {
    /// From the first curve of a scene (or an example when it has none).
    pub fn from_scene(f: &SceneFile) -> Edit {
        let c = f.curve.first().cloned().unwrap_or_else(|| {
            let mut req =
                CurveRequest::new(Space::Sphere, Method::Squad, example_keys(Space::Sphere));
            req.normalize = true;
            CurveSpec::new(req)
        });
        let curve = c.request();
        Edit {
            show_surface: !f.surface.is_empty() || f.curve.is_empty(),
            show_grid: f
                .surface
                .iter()
                .filter(|s| s.kind != SurfaceKind::LightCone)
                .all(|s| s.grid.unwrap_or(true)),
            show_cone: f.surface.iter().any(|s| s.kind == SurfaceKind::LightCone),
            show_inner: c.show_inner.unwrap_or(false),
            show_model: f.model.is_some() || curve.space.is_group(),
            times: curve.times.as_ref().map(|t| t.as_slice().to_vec()),
            curve,
            error: None,
        }
    }

    /// The scene: `base` with its first curve replaced by the edited one, the toggles applied,
    /// and one model copy (moved by the playback).
    pub fn to_scene(&self, base: &SceneFile) -> SceneFile {
        let mut f = base.clone();
        let r = &self.curve;
        let mut c = match f.curve.first() {
            Some(c) => c.clone(),
            None => CurveSpec::new(r.clone()),
        };
        c.space = r.space;
        c.method = r.method;
        c.variant = Some(r.variant);
        c.samples = Some(r.samples);
        c.reparam = Some(r.reparam);
        c.normalize = Some(r.normalize);
        c.keys = r.keys.clone();
        // Invalid times never reach a scene: `App::rebuild` refuses the edit first.
        c.times = self.times.clone().and_then(|t| KeyTimes::new(t).ok());
        c.show_inner = Some(self.show_inner && r.method == Method::Squad);
        if f.curve.is_empty() {
            f.curve.push(c);
        } else {
            f.curve[0] = c;
        }
        let kind = SurfaceKind::of(r.space);
        f.surface.retain(|s| s.kind != SurfaceKind::LightCone);
        if f.surface.is_empty() || !f.surface.iter().any(|s| s.kind == kind) {
            f.surface.retain(|s| {
                !matches!(
                    s.kind,
                    SurfaceKind::Sphere | SurfaceKind::Hyperbolic | SurfaceKind::Lorentzian
                )
            });
            f.surface.push(SurfaceSpec::new(kind));
        }
        if !self.show_surface {
            f.surface.clear();
        }
        if self.show_cone && r.space.is_minkowski() {
            f.surface.push(SurfaceSpec {
                grid: Some(false),
                ..SurfaceSpec::new(SurfaceKind::LightCone)
            });
        }
        for s in &mut f.surface {
            s.grid = Some(self.show_grid && s.kind != SurfaceKind::LightCone);
        }
        f.model = if self.show_model {
            let mut m = f.model.clone().unwrap_or(ModelSpec {
                curve: Some(0),
                ..Default::default()
            });
            m.at = None; // copies along the curve for the camera fit; the viewer keeps one
            Some(m)
        } else {
            None
        };
        f
    }
}

/// The scene on the GPU for one window.
struct Gfx {
    window: Arc<Window>,
    gpu: Gpu,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
    evaluator: Evaluator,
    color: Option<wgpu::Texture>,
    depth: wgpu::Texture,
    scene: Option<(Built, GpuScene)>,
    egui_ctx: egui::Context,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    /// The 3-D view while the camera moves (made on the first moving frame).
    moving: Option<Moving>,
    /// The panel as last drawn, copied onto frames while it stays the same (`None` where
    /// the window's surface cannot be copied to).
    panel: Option<PanelCache>,
}

/// egui paints its panel on lavapipe at ~13 ms a frame (sRGB texturing and blending of every
/// pixel of it), more than the 3-D view at half resolution. While the panel's primitives stay
/// the same (orbiting, zooming: only the key labels over the view move), the picture it
/// gave last is copied onto the frame instead, and egui paints only what lies outside the
/// panel.
struct PanelCache {
    /// A hash of the panel's primitives and textures when `texture` was painted (`None`:
    /// nothing painted yet).
    key: Option<u64>,
    /// The window size `texture` was made for.
    size: (u32, u32),
    texture: wgpu::Texture,
}

impl PanelCache {
    fn new(gpu: &Gpu, config: &wgpu::SurfaceConfiguration) -> PanelCache {
        let texture = gpu.device().create_texture(&wgpu::TextureDescriptor {
            label: Some("panel"),
            size: wgpu::Extent3d {
                width: config.width,
                height: config.height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: config.format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        PanelCache {
            key: None,
            size: (config.width, config.height),
            texture,
        }
    }
}

impl PanelCache {
    /// What egui still has to paint on the frame: `jobs` less their leading run inside the
    /// panel's `width` columns (egui paints the panel first, the labels over the view after
    /// it, so the order of painting is kept), which comes from the cache instead — painted
    /// anew when it changed — by a copy onto `frame` that `enc` records. All of `jobs` where
    /// they cannot be cached (a paint callback).
    #[allow(clippy::too_many_arguments)]
    fn take(
        &mut self,
        gpu: &Gpu,
        egui: &mut egui_wgpu::Renderer,
        mut jobs: Vec<egui::ClippedPrimitive>,
        width: u32,
        screen: &egui_wgpu::ScreenDescriptor,
        enc: &mut wgpu::CommandEncoder,
        frame: &wgpu::Texture,
    ) -> Vec<egui::ClippedPrimitive> {
        let lead = jobs
            .iter()
            .take_while(|j| j.clip_rect.max.x * screen.pixels_per_point <= width as f32)
            .count();
        let outside = jobs.split_off(lead);
        let Some(key) = primitives_key(&jobs, width, screen) else {
            self.key = None;
            jobs.extend(outside);
            return jobs;
        };
        if self.key != Some(key) {
            // its own submission: egui's buffers are written anew for the frame's painting
            let mut pe = gpu.device().create_command_encoder(&Default::default());
            let extra = egui.update_buffers(gpu.device(), gpu.queue(), &mut pe, &jobs, screen);
            {
                let cv = self.texture.create_view(&Default::default());
                let mut pass = color_pass(
                    &mut pe,
                    "panel (cached)",
                    &cv,
                    wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                )
                .forget_lifetime();
                egui.render(&mut pass, &jobs, screen);
            }
            gpu.queue().submit(extra.into_iter().chain([pe.finish()]));
            self.key = Some(key);
        }
        enc.copy_texture_to_texture(
            self.texture.as_image_copy(),
            frame.as_image_copy(),
            wgpu::Extent3d {
                width: width.min(self.size.0).min(frame.width()),
                height: self.size.1.min(frame.height()),
                depth_or_array_layers: 1,
            },
        );
        outside
    }
}

/// A render pass drawing into `view` alone, loading it as `load` says.
fn color_pass<'e>(
    enc: &'e mut wgpu::CommandEncoder,
    label: &str,
    view: &wgpu::TextureView,
    load: wgpu::LoadOp<wgpu::Color>,
) -> wgpu::RenderPass<'e> {
    enc.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load,
                store: wgpu::StoreOp::Store,
            },
        })],
        ..Default::default()
    })
}

/// A hash of egui primitives (their clip rectangles, meshes and textures) and of the screen
/// they are painted on, or `None` if one is no mesh (a paint callback can draw anything).
fn primitives_key(
    jobs: &[egui::ClippedPrimitive],
    width: u32,
    screen: &egui_wgpu::ScreenDescriptor,
) -> Option<u64> {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (
        width,
        screen.size_in_pixels,
        screen.pixels_per_point.to_bits(),
    )
        .hash(&mut h);
    for j in jobs {
        for v in [
            j.clip_rect.min.x,
            j.clip_rect.min.y,
            j.clip_rect.max.x,
            j.clip_rect.max.y,
        ] {
            v.to_bits().hash(&mut h);
        }
        match &j.primitive {
            egui::epaint::Primitive::Mesh(m) => {
                m.texture_id.hash(&mut h);
                m.indices.hash(&mut h);
                for v in &m.vertices {
                    for f in [v.pos.x, v.pos.y, v.uv.x, v.uv.y] {
                        f.to_bits().hash(&mut h);
                    }
                    v.color.to_array().hash(&mut h);
                }
            }
            _ => return None,
        }
    }
    Some(h.finish())
}

/// While the view moves (the camera turns, pans or zooms, or the model plays), the 3-D view
/// is drawn at half the window's width and height without MSAA, then scaled up onto the
/// window: a sixteenth of the samples that lavapipe shades and blends at full quality, which
/// is what keeps orbiting fluid without a GPU. The first frame after the view stops is drawn
/// at full quality again.
struct Moving {
    renderer: Renderer,
    size: (u32, u32),
    color: wgpu::Texture,
    depth: wgpu::Texture,
    bind: wgpu::BindGroup,
    blit: wgpu::RenderPipeline,
}

/// Scales a texture up onto the whole target (one triangle over the viewport, bilinear).
const BLIT_WGSL: &str = r"
@group(0) @binding(0) var src: texture_2d<f32>;
@group(0) @binding(1) var smp: sampler;
struct V { @builtin(position) pos: vec4<f32>, @location(0) uv: vec2<f32> };
@vertex fn vs(@builtin(vertex_index) i: u32) -> V {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    var o: V;
    o.pos = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
    o.uv = uv;
    return o;
}
@fragment fn fs(v: V) -> @location(0) vec4<f32> { return textureSample(src, smp, v.uv); }
";

impl Moving {
    fn new(gpu: &Gpu, full: &Renderer, config: &wgpu::SurfaceConfiguration) -> Moving {
        let device = gpu.device();
        let renderer = full.single_sampled(gpu);
        let size = (
            config.width.div_ceil(2).max(1),
            config.height.div_ceil(2).max(1),
        );
        let ext = wgpu::Extent3d {
            width: size.0,
            height: size.1,
            depth_or_array_layers: 1,
        };
        let tex = |format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some("view (moving)"),
                size: ext,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color = tex(
            config.format,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let depth = tex(
            wgpu::TextureFormat::Depth32Float,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("blit"),
            source: wgpu::ShaderSource::Wgsl(BLIT_WGSL.into()),
        });
        let blit = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("blit"),
            layout: None,
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs"),
                compilation_options: Default::default(),
                targets: &[Some(config.format.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("blit"),
            layout: &blit.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(
                        &color.create_view(&Default::default()),
                    ),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
            ],
        });
        Moving {
            renderer,
            size,
            color,
            depth,
            bind,
            blit,
        }
    }

    /// Draws the scene at half resolution into `vp` (the window's viewport, in window
    /// pixels) and scales it onto `target`.
    #[allow(clippy::too_many_arguments)]
    fn encode(
        &self,
        gpu: &Gpu,
        enc: &mut wgpu::CommandEncoder,
        scene: &GpuScene,
        cam: &Camera,
        window: (u32, u32),
        vp: (f32, f32, f32, f32),
        target: &wgpu::TextureView,
    ) {
        let sx = self.size.0 as f32 / window.0.max(1) as f32;
        let sy = self.size.1 as f32 / window.1.max(1) as f32;
        let low = (
            vp.0 * sx,
            vp.1 * sy,
            (vp.2 * sx).max(1.0),
            (vp.3 * sy).max(1.0),
        );
        let cv = self.color.create_view(&Default::default());
        let dv = self.depth.create_view(&Default::default());
        self.renderer
            .encode_in(gpu, enc, scene, cam, &cv, None, &dv, self.size, Some(low));
        let mut pass = color_pass(enc, "blit", target, wgpu::LoadOp::Clear(wgpu::Color::BLACK));
        pass.set_pipeline(&self.blit);
        pass.set_bind_group(0, &self.bind, &[]);
        // the view only: the panel is painted over the rest
        let (x, y) = (vp.0.max(0.0) as u32, vp.1.max(0.0) as u32);
        if x < window.0 && y < window.1 {
            // to the far edges of the view's pixels (a fractional panel edge included)
            let x1 = ((vp.0 + vp.2).ceil().max(0.0) as u32).clamp(x + 1, window.0);
            let y1 = ((vp.1 + vp.3).ceil().max(0.0) as u32).clamp(y + 1, window.1);
            pass.set_scissor_rect(x, y, x1 - x, y1 - y);
        }
        pass.draw(0..3, 0..1);
    }
}

fn targets(
    gpu: &Gpu,
    r: &Renderer,
    config: &wgpu::SurfaceConfiguration,
) -> (Option<wgpu::Texture>, wgpu::Texture) {
    let size = wgpu::Extent3d {
        width: config.width,
        height: config.height,
        depth_or_array_layers: 1,
    };
    let tex = |format, samples| {
        gpu.device().create_texture(&wgpu::TextureDescriptor {
            label: Some("view"),
            size,
            mip_level_count: 1,
            sample_count: samples,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
    };
    let color = (r.samples() > 1).then(|| tex(config.format, r.samples()));
    (color, tex(wgpu::TextureFormat::Depth32Float, r.samples()))
}

/// The viewer.
struct App {
    display: OwnedDisplayHandle,
    base: SceneFile,
    edit: Edit,
    opts: Options,
    gfx: Option<Gfx>,
    orbit: Option<OrbitCamera>,
    input: Input,
    play: Playback,
    start: Instant,
    last_frame: Instant,
    frames: u64,
    /// When the first frame was drawn (for the frame rate `--frames` reports).
    first_frame: Option<Instant>,
    /// The camera and playback time of the last frame drawn (a change means the view moves).
    last_view: Option<(Camera, f64)>,
    error: Option<String>,
    status: String,
}

impl App {
    /// (Re)builds the scene from the edit; on error keeps the last good one.
    fn rebuild(&mut self) {
        let Some(g) = self.gfx.as_mut() else { return };
        if let Some(Err(e)) = self.edit.times.clone().map(KeyTimes::new) {
            self.edit.error = Some(format!("key times: {e}"));
            return;
        }
        let mut f = self.edit.to_scene(&self.base);
        f.size = Some([g.config.width, g.config.height]);
        f.backend = Some(Backend::Gpu);
        match scene::build(&f)
            .map_err(String::from)
            .map(crate::render::animation::one_model)
            .and_then(|b| {
                let list = resolve_jobs(&g.gpu, || &g.evaluator, &b.list)?;
                let gs = g.renderer.upload(&g.gpu, &list, b.background);
                Ok((b, gs))
            }) {
            Ok((b, gs)) => {
                let end = b
                    .curves
                    .first()
                    .and_then(|c| c.t.last().copied())
                    .unwrap_or(0.0);
                if self.orbit.is_none() {
                    self.orbit = Some(OrbitCamera::from_camera(&b.camera));
                }
                if (self.play.end - end).abs() > 1e-12 {
                    let playing = self.play.playing;
                    self.play = Playback::new(end);
                    self.play.playing = playing;
                }
                g.scene = Some((b, gs));
                self.edit.error = None;
            }
            Err(e) => self.edit.error = Some(e),
        }
    }

    fn camera(&self) -> Option<Camera> {
        self.orbit.map(|o| o.camera())
    }

    fn apply(&mut self, a: Action, el: &ActiveEventLoop) {
        let h = self.gfx.as_ref().map_or(600.0, |g| g.config.height as f64);
        match a {
            Action::Quit => el.exit(),
            Action::Screenshot => {
                let path = PathBuf::from(format!("slerpscope-{}.png", chrono_stamp()));
                self.status = match self.save_screenshot(&path) {
                    Ok(()) => format!("saved {}", path.display()),
                    Err(e) => format!("screenshot failed: {e}"),
                };
            }
            _ => {}
        }
        if let Some(o) = self.orbit.as_mut() {
            match a {
                Action::Rotate(dx, dy) => o.rotate(dx, dy),
                Action::Pan(dx, dy) => o.pan(dx, dy, h),
                Action::Zoom(l) => o.zoom(l),
                Action::Reset => o.reset(),
                _ => {}
            }
        }
        self.play.apply(a);
    }

    /// Model and curve of the current playback time.
    fn update_scene(&mut self) {
        let t = self.play.t;
        let Some(g) = self.gfx.as_mut() else { return };
        let Some((b, gs)) = g.scene.as_mut() else {
            return;
        };
        if let (Some(m), Some(c)) = (&b.model, b.curves.first()) {
            gs.set_model(g.gpu.queue(), 0, m.matrix_at(c, t));
        }
    }

    /// The scene as the window shows it (without the panel), rendered offscreen, with its
    /// labels, written as PNG.
    fn save_screenshot(&self, path: &std::path::Path) -> Result<(), String> {
        let g = self.gfx.as_ref().ok_or("no window")?;
        let (b, _) = g.scene.as_ref().ok_or("nothing to draw")?;
        let cam = self.camera().ok_or("no camera")?;
        let (w, h) = (g.config.width, g.config.height);
        let r = Renderer::new(&g.gpu, OFFSCREEN_FORMAT);
        let target = Offscreen::new(&g.gpu, &r, w, h)?;
        let list = resolve_jobs(&g.gpu, || &g.evaluator, &b.list)?;
        let mut gs = r.upload(&g.gpu, &list, b.background);
        let model = match (&b.model, b.curves.first()) {
            (Some(m), Some(c)) => Some(m.matrix_at(c, self.play.t)),
            _ => None,
        };
        if let Some(m) = model {
            gs.set_model(g.gpu.queue(), 0, m);
        }
        let mut px = target.render(&g.gpu, &r, &gs, &cam);
        if g.gpu.antialias == crate::render::Antialias::Fxaa {
            crate::render::fxaa::fxaa(&mut px, w, h);
        }
        annotate_frame(&mut px, b, &cam, model);
        let png = png_bytes(&px, w, h)?;
        // all or nothing, through links and devices, and removed on a signal (crate::outfile)
        crate::outfile::write_file(path, ".png", |w| {
            w.write_all(&png)
                .map_err(|e| format!("cannot write '{}': {e}", path.display()))
        })
    }

    fn draw(&mut self) {
        self.update_scene();
        let cam = self.camera();
        let info = self.info();
        let Some(g) = self.gfx.as_mut() else { return };
        let frame = match g.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => return,
            wgpu::CurrentSurfaceTexture::Outdated
            | wgpu::CurrentSurfaceTexture::Lost
            | wgpu::CurrentSurfaceTexture::Validation => {
                // recover: reconfigure and try again next frame
                g.surface.configure(g.gpu.device(), &g.config);
                g.window.request_redraw();
                return;
            }
        };
        let view = frame.texture.create_view(&Default::default());
        let mut enc = g.gpu.device().create_command_encoder(&Default::default());
        // the panel first, to know how much of the window it takes
        let raw = g.egui_state.take_egui_input(&g.window);
        let mut edit = self.edit.clone();
        let mut play = self.play;
        let mut changed = false;
        let mut panel_width = 0.0f32;
        let labels: Vec<(glam::DVec3, String, [u8; 4])> = g
            .scene
            .as_ref()
            .map(|(b, _)| {
                b.labels
                    .iter()
                    .map(|l| (l.at, l.text.clone(), l.color.to_u8()))
                    .collect()
            })
            .unwrap_or_default();
        let (ww, wh) = (g.config.width as f32, g.config.height as f32);
        let mut out = g.egui_ctx.run_ui(raw, |ui| {
            let (c, w) = panel(ui, &mut edit, &mut play, &info);
            changed = c;
            panel_width = w;
            // the key labels over the 3-D view, where the camera projects the keys
            if let Some(cam) = cam {
                let ppp = ui.ctx().pixels_per_point();
                let x0 = w * ppp;
                let painter = ui.ctx().layer_painter(egui::LayerId::new(
                    egui::Order::Foreground,
                    egui::Id::unique("labels"),
                ));
                for (at, text, c) in &labels {
                    if let Some((x, y, z)) = cam.project(*at, (ww - x0).max(1.0) as u32, wh as u32)
                    {
                        if (0.0..=1.0).contains(&z) {
                            let pos = egui::pos2((x0 + x) / ppp + 8.0, y / ppp - 10.0);
                            painter.text(
                                pos,
                                egui::Align2::LEFT_CENTER,
                                text,
                                egui::FontId::proportional(15.0),
                                egui::Color32::from_rgb(c[0], c[1], c[2]),
                            );
                        }
                    }
                }
            }
        });
        let x0 = (panel_width * out.pixels_per_point)
            .min(g.config.width as f32 - 1.0)
            .max(0.0);
        let vp = Some((x0, 0.0, g.config.width as f32 - x0, g.config.height as f32));
        let view_now = cam.map(|c| (c, self.play.t));
        let moving = view_now.is_some() && view_now != self.last_view;
        self.last_view = view_now;
        if moving && g.renderer.samples() > 1 {
            // one more frame when the view stops: drawn at full quality
            g.window.request_redraw();
        }
        if let (Some((_, gs)), Some(cam)) = (g.scene.as_ref(), cam) {
            let dv = g.depth.create_view(&Default::default());
            let size = (g.config.width, g.config.height);
            if moving && g.renderer.samples() > 1 {
                let stale = g.moving.as_ref().is_none_or(|m| {
                    m.size != (size.0.div_ceil(2).max(1), size.1.div_ceil(2).max(1))
                });
                if stale {
                    g.moving = Some(Moving::new(&g.gpu, &g.renderer, &g.config));
                }
                if let (Some(m), Some(vp)) = (&g.moving, vp) {
                    m.encode(&g.gpu, &mut enc, gs, &cam, size, vp, &view);
                }
            } else {
                match &g.color {
                    Some(c) => {
                        let cv = c.create_view(&Default::default());
                        g.renderer.encode_in(
                            &g.gpu,
                            &mut enc,
                            gs,
                            &cam,
                            &cv,
                            Some(&view),
                            &dv,
                            size,
                            vp,
                        );
                    }
                    None => g
                        .renderer
                        .encode_in(&g.gpu, &mut enc, gs, &cam, &view, None, &dv, size, vp),
                }
            }
        }
        g.egui_state
            .handle_platform_output(&g.window, std::mem::take(&mut out.platform_output));
        let jobs = g
            .egui_ctx
            .tessellate(std::mem::take(&mut out.shapes), out.pixels_per_point);
        let mut td = std::mem::take(&mut out.textures_delta);
        // a texture changed in place would leave the cached panel stale
        let textures_changed = !td.set.is_empty();
        for (id, deltas) in td.set.drain() {
            for d in &deltas {
                g.egui_renderer
                    .update_texture(g.gpu.device(), g.gpu.queue(), id, d);
            }
        }
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [g.config.width, g.config.height],
            pixels_per_point: out.pixels_per_point,
        };
        // the panel's columns (its antialiased edge included) from the cache where they are
        // as they were; the rest (key labels, pop-ups) painted on the frame
        let panel_px = (x0.ceil() as u32).min(g.config.width);
        let jobs = match g.panel.as_mut() {
            Some(cache) if panel_px > 0 && !textures_changed => cache.take(
                &g.gpu,
                &mut g.egui_renderer,
                jobs,
                panel_px,
                &screen,
                &mut enc,
                &frame.texture,
            ),
            Some(cache) => {
                cache.key = None;
                jobs
            }
            None => jobs,
        };
        let extra =
            g.egui_renderer
                .update_buffers(g.gpu.device(), g.gpu.queue(), &mut enc, &jobs, &screen);
        {
            let mut pass =
                color_pass(&mut enc, "panel", &view, wgpu::LoadOp::Load).forget_lifetime();
            g.egui_renderer.render(&mut pass, &jobs, &screen);
        }
        g.gpu
            .queue()
            .submit(extra.into_iter().chain([enc.finish()]));
        for id in td.free.drain() {
            g.egui_renderer.free_texture(&id);
        }
        g.window.pre_present_notify();
        g.gpu.queue().present(frame);
        self.play = play;
        if changed {
            self.edit = edit;
            self.rebuild();
        }
    }

    /// t, q(t) and the angular velocity at t.
    fn info(&self) -> String {
        let Some((b, _)) = self.gfx.as_ref().and_then(|g| g.scene.as_ref()) else {
            return String::new();
        };
        let Some(c) = b.curves.first() else {
            return String::new();
        };
        let i =
            c.t.partition_point(|&x| x < self.play.t - 1e-12)
                .min(c.t.len() - 1);
        let q = &c.points[i][4 - c.space.dim()..];
        let v = angular_velocity(
            c.space,
            &c.points[i.saturating_sub(1)..(i + 2).min(c.points.len())],
            Metric::Intrinsic,
        );
        let vi = if i == 0 { v[0] } else { v[1.min(v.len() - 1)] };
        format!(
            "t = {:.3}\nq(t) = ({})\nangular velocity ≈ {:.4} per sample\n{}",
            c.t[i],
            q.iter()
                .map(|x| format!("{x:.4}"))
                .collect::<Vec<_>>()
                .join(", "),
            vi,
            self.status
        )
    }
}

fn chrono_stamp() -> String {
    let s = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    format!("{s}")
}

/// The panel; returns whether the curve was edited, and the panel's width in points.
fn panel(ui: &mut egui::Ui, e: &mut Edit, play: &mut Playback, info: &str) -> (bool, f32) {
    let before = e.clone();
    let r = egui::Panel::left("controls").show(ui, |ui| {
        ui.heading("slerpscope");
        egui::ComboBox::from_label("space").selected_text(e.curve.space.name()).show_ui(ui, |ui| {
            for s in Space::ALL {
                ui.selectable_value(&mut e.curve.space, s, s.name());
            }
        });
        egui::ComboBox::from_label("method").selected_text(e.curve.method.name()).show_ui(ui, |ui| {
            for m in Method::ALL {
                ui.selectable_value(&mut e.curve.method, m, m.name());
            }
        });
        egui::ComboBox::from_label("variant").selected_text(e.curve.variant.name()).show_ui(ui, |ui| {
            for v in Variant::ALL {
                ui.selectable_value(&mut e.curve.variant, v, v.name());
            }
        });
        ui.add(egui::Slider::new(&mut e.curve.samples, 2..=2000).text("samples").logarithmic(true));
        ui.checkbox(&mut e.curve.reparam, "reparametrise by angle");
        ui.checkbox(&mut e.curve.normalize, "normalize keys");
        ui.separator();
        let mut timed = e.times.is_some();
        if ui.checkbox(&mut timed, "key times (else 0, 1, …)").changed() {
            e.times = timed.then(|| (0..e.curve.keys.len()).map(|i| i as f64).collect());
        }
        ui.label(format!(
            "keys ({}{})",
            if timed { "time; " } else { "" },
            e.curve.space.coordinate_names().join(", ")
        ));
        let mut remove = None;
        for (i, k) in e.curve.keys.iter_mut().enumerate() {
            ui.horizontal(|ui| {
                ui.label(format!("q{}", scene::subscript(i)));
                if let Some(t) = e.times.as_mut().and_then(|t| t.get_mut(i)) {
                    ui.add(egui::DragValue::new(t).speed(0.01).max_decimals(4).prefix("t "));
                }
                for v in k.iter_mut() {
                    ui.add(egui::DragValue::new(v).speed(0.01).max_decimals(4));
                }
                if ui.small_button("✕").clicked() {
                    remove = Some(i);
                }
            });
        }
        if let Some(i) = remove {
            e.curve.keys.remove(i);
            if let Some(t) = e.times.as_mut().filter(|t| i < t.len()) {
                t.remove(i);
            }
        }
        ui.horizontal(|ui| {
            if ui.button("add key").clicked() {
                let mut k = e.curve.keys.last().cloned().unwrap_or_else(|| example_keys(e.curve.space)[0].clone());
                if let Some(v) = k.last_mut() {
                    *v += 0.2;
                }
                e.curve.keys.push(k);
                e.curve.normalize = true;
                if let Some(t) = e.times.as_mut() {
                    t.push(t.last().map_or(0.0, |l| l + 1.0));
                }
            }
            if ui.button("example keys").clicked() {
                e.curve.keys = example_keys(e.curve.space);
                e.curve.normalize = true;
                if let Some(t) = e.times.as_mut() {
                    *t = (0..e.curve.keys.len()).map(|i| i as f64).collect();
                }
            }
        });
        ui.separator();
        ui.checkbox(&mut e.show_surface, "surface");
        ui.checkbox(&mut e.show_grid, "grid");
        ui.checkbox(&mut e.show_cone, "light cone");
        ui.checkbox(&mut e.show_inner, "inner quadrangle points");
        ui.checkbox(&mut e.show_model, "model");
        ui.separator();
        ui.horizontal(|ui| {
            if ui.button(if play.playing { "pause" } else { "play" }).clicked() {
                play.playing = !play.playing;
            }
            ui.add(egui::Slider::new(&mut play.speed, 0.05..=5.0).text("speed").logarithmic(true));
        });
        ui.add(egui::Slider::new(&mut play.t, 0.0..=play.end.max(1e-9)).text("t"));
        ui.label(info);
        if let Some(err) = &e.error {
            ui.colored_label(egui::Color32::from_rgb(200, 40, 40), err);
        }
        ui.small("drag: turn · right/shift-drag: pan · wheel: zoom · R or double-click: reset · space: play · ←/→: step · S: screenshot · Esc: quit");
    });
    (*e != before, r.response.rect.width())
}

impl ApplicationHandler for App {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.gfx.is_some() {
            return;
        }
        match self.open(el) {
            Ok(g) => {
                self.gfx = Some(g);
                self.rebuild();
                if let Some(e) = self.edit.error.clone() {
                    self.error = Some(e);
                    el.exit();
                }
            }
            Err(e) => {
                self.error = Some(e);
                el.exit();
            }
        }
    }

    fn window_event(&mut self, el: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let consumed = match self.gfx.as_mut() {
            Some(g) => {
                let r = g.egui_state.on_window_event(&g.window, &event);
                if r.repaint {
                    g.window.request_redraw();
                }
                r.consumed
            }
            None => return,
        };
        let now = self.start.elapsed().as_secs_f64();
        let action = match &event {
            WindowEvent::CloseRequested => Some(Action::Quit),
            WindowEvent::Resized(s) => {
                if let Some(g) = self.gfx.as_mut() {
                    if s.width > 0 && s.height > 0 {
                        g.config.width = s.width;
                        g.config.height = s.height;
                        g.surface.configure(g.gpu.device(), &g.config);
                        (g.color, g.depth) = targets(&g.gpu, &g.renderer, &g.config);
                        if g.panel.is_some() {
                            g.panel = Some(PanelCache::new(&g.gpu, &g.config));
                        }
                    }
                }
                None
            }
            WindowEvent::ModifiersChanged(m) => {
                self.input.set_shift(m.state().shift_key());
                None
            }
            WindowEvent::CursorMoved { position, .. } if !consumed => {
                self.input.moved(position.x, position.y)
            }
            WindowEvent::MouseInput { state, button, .. } if !consumed => {
                let b = match button {
                    MouseButton::Left => Some(Button::Left),
                    MouseButton::Right => Some(Button::Right),
                    MouseButton::Middle => Some(Button::Middle),
                    _ => None,
                };
                b.and_then(|b| self.input.button(b, *state == ElementState::Pressed, now))
            }
            WindowEvent::MouseWheel { delta, .. } if !consumed => self.input.wheel(match delta {
                MouseScrollDelta::LineDelta(_, y) => *y as f64,
                MouseScrollDelta::PixelDelta(p) => p.y / 50.0,
            }),
            WindowEvent::KeyboardInput { event: k, .. }
                if !consumed && k.state == ElementState::Pressed =>
            {
                let key = match &k.logical_key {
                    WKey::Named(NamedKey::Space) => Key::Space,
                    WKey::Named(NamedKey::ArrowLeft) => Key::Left,
                    WKey::Named(NamedKey::ArrowRight) => Key::Right,
                    WKey::Named(NamedKey::Escape) => Key::Escape,
                    WKey::Character(s) => s.chars().next().map_or(Key::Other, Key::Char),
                    _ => Key::Other,
                };
                self.input.key(key)
            }
            WindowEvent::RedrawRequested => {
                let dt = self.last_frame.elapsed().as_secs_f64();
                self.last_frame = Instant::now();
                self.play.advance(dt);
                if let Some(o) = self.orbit.as_mut() {
                    o.orbit(self.opts.orbit_per_frame);
                }
                self.draw();
                self.frames += 1;
                let first = *self.first_frame.get_or_insert_with(Instant::now);
                if self.opts.frames.is_some_and(|n| self.frames >= n) {
                    // the rate over the frames after the first (which opens the window and
                    // compiles the pipelines)
                    let secs = first.elapsed().as_secs_f64();
                    if self.frames > 1 && secs > 0.0 {
                        eprintln!(
                            "{} frames in {secs:.2} s after the first: {:.1} frames/s",
                            self.frames - 1,
                            (self.frames - 1) as f64 / secs
                        );
                    }
                    if let Some(p) = self.opts.screenshot.clone() {
                        if let Err(e) = self.save_screenshot(&p) {
                            self.error = Some(e);
                        }
                    }
                    el.exit();
                }
                None
            }
            _ => None,
        };
        if let Some(a) = action {
            self.apply(a, el);
            if let Some(g) = &self.gfx {
                g.window.request_redraw();
            }
        }
    }

    fn about_to_wait(&mut self, _el: &ActiveEventLoop) {
        if let Some(g) = &self.gfx {
            if self.play.playing || self.opts.frames.is_some() || self.opts.orbit_per_frame != 0.0 {
                g.window.request_redraw();
            }
        }
    }
}

impl App {
    fn open(&mut self, el: &ActiveEventLoop) -> Result<Gfx, String> {
        let attrs = Window::default_attributes()
            .with_title("slerpscope")
            .with_inner_size(winit::dpi::PhysicalSize::new(
                self.opts.size.0,
                self.opts.size.1,
            ));
        let window = Arc::new(
            el.create_window(attrs)
                .map_err(|e| format!("cannot open a window: {e}"))?,
        );
        let api = crate::env::gpu_api()?;
        let order: &[wgpu::Backends] = match api {
            Api::Auto => &[wgpu::Backends::VULKAN, wgpu::Backends::GL],
            Api::Vulkan => &[wgpu::Backends::VULKAN],
            Api::Gl => &[wgpu::Backends::GL],
        };
        let mut last = String::from(crate::render::gpu::NO_ADAPTER);
        for &b in order {
            let mut desc =
                wgpu::InstanceDescriptor::new_with_display_handle(Box::new(self.display.clone()));
            desc.backends = b;
            desc.flags = wgpu::InstanceFlags::empty();
            let instance = wgpu::Instance::new(desc);
            let Ok(surface) = instance.create_surface(window.clone()) else {
                continue;
            };
            let adapter =
                match pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                    compatible_surface: Some(&surface),
                    ..Default::default()
                })) {
                    Ok(a) => a,
                    Err(e) => {
                        last = format!("no adapter for the window on {b:?}: {e}");
                        continue;
                    }
                };
            let caps = surface.get_capabilities(&adapter);
            let mut gpu = Gpu::open(instance, adapter)?;
            // the window is drawn with MSAA unless the environment says otherwise (FXAA
            // works on pictures read back: the viewer's screenshots)
            gpu.antialias = crate::env::antialias()
                .map_err(String::from)?
                .unwrap_or(crate::render::Antialias::Msaa);
            let format = caps
                .formats
                .iter()
                .copied()
                .find(|f| f.is_srgb())
                .unwrap_or(caps.formats[0]);
            let size = window.inner_size();
            // the panel is copied onto frames where the surface allows it (PanelCache)
            let copy_panel = caps.usages.contains(wgpu::TextureUsages::COPY_DST);
            let config = wgpu::SurfaceConfiguration {
                usage: if copy_panel {
                    wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_DST
                } else {
                    wgpu::TextureUsages::RENDER_ATTACHMENT
                },
                format,
                color_space: Default::default(),
                width: size.width.max(1),
                height: size.height.max(1),
                present_mode: wgpu::PresentMode::AutoVsync,
                desired_maximum_frame_latency: 2,
                alpha_mode: caps.alpha_modes[0],
                view_formats: vec![],
            };
            surface.configure(gpu.device(), &config);
            let renderer = Renderer::new(&gpu, format);
            let evaluator = Evaluator::new(&gpu);
            let (color, depth) = targets(&gpu, &renderer, &config);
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
                Some(gpu.device().limits().max_texture_dimension_2d as usize),
            );
            let egui_renderer = egui_wgpu::Renderer::new(
                gpu.device(),
                format,
                egui_wgpu::RendererOptions::default(),
            );
            let panel = copy_panel.then(|| PanelCache::new(&gpu, &config));
            return Ok(Gfx {
                window,
                gpu,
                surface,
                config,
                renderer,
                evaluator,
                color,
                depth,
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
}

/// Whether a display is there to open a window on: an X display, or a Wayland one where
/// the build has the feature `wayland` (without it, Wayland sessions go through XWayland,
/// which sets `DISPLAY`).
pub fn has_display() -> bool {
    let set = |v: &str| std::env::var_os(v).is_some_and(|d| !d.is_empty());
    set("DISPLAY") || (cfg!(feature = "wayland") && set("WAYLAND_DISPLAY"))
}

/// Opens the viewer on `scene` and runs it until the window is closed.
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
    let el = EventLoop::new().map_err(|e| format!("cannot connect to the display: {e}; use `slerpscope render` or `slerpscope animate` instead"))?;
    el.set_control_flow(ControlFlow::Poll);
    let edit = Edit::from_scene(&scene);
    let mut app = App {
        display: el.owned_display_handle(),
        base: scene,
        edit,
        play: Playback::new(0.0),
        opts: opts.clone(),
        gfx: None,
        orbit: None,
        input: Input::default(),
        start: Instant::now(),
        last_frame: Instant::now(),
        frames: 0,
        first_frame: None,
        last_view: None,
        error: None,
        status: String::new(),
    };
    app.play.playing = opts.play;
    el.run_app(&mut app)
        .map_err(|e| format!("the window's event loop failed: {e}"))?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edits_become_scenes() {
        let f = scene::parse("[[surface]]\nkind = \"sphere\"\n[[curve]]\nspace = \"sphere\"\nmethod = \"slerp\"\nkeys = [[1,0,0],[0,1,0]]\n").unwrap();
        let mut e = Edit::from_scene(&f);
        assert_eq!(
            (e.curve.space, e.curve.method, e.curve.keys.len()),
            (Space::Sphere, Method::Slerp, 2)
        );
        e.curve.space = Space::Hyperbolic;
        e.curve.keys = example_keys(Space::Hyperbolic);
        e.curve.normalize = true;
        e.show_cone = true;
        let s = e.to_scene(&f);
        assert!(
            s.surface.iter().any(|s| s.kind == SurfaceKind::Hyperbolic)
                && s.surface.iter().any(|s| s.kind == SurfaceKind::LightCone)
        );
        assert!(scene::build(&s).is_ok());
        // key times travel into the scene and out of it
        e.times = Some(vec![0.0, 0.25, 1.0, 3.0]);
        let s = e.to_scene(&f);
        assert_eq!(
            s.curve[0].times.as_ref().map(|t| t.as_slice().to_vec()),
            e.times
        );
        assert_eq!(Edit::from_scene(&s).times, e.times);
        assert!(scene::build(&s).is_ok());
        e.times = None;
        // a bad edit is an error of the scene, which the viewer shows and survives
        e.curve.keys[1] = vec![1.0, 2.0];
        assert!(scene::build(&e.to_scene(&f))
            .unwrap_err()
            .to_string()
            .contains("key 1"));
    }
}
