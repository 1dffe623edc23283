//! The viewer's drawing: the GPU objects of one window or canvas, the 3-D view at full
//! quality or (while it moves) at half resolution, and the egui panel over it, cached.

use crate::render::camera::Camera;
use crate::render::eval::Evaluator;
use crate::render::gpu::Gpu;
use crate::render::renderer::{GpuScene, Renderer};
use crate::render::scene::Built;
use std::sync::Arc;
use winit::window::Window;

/// The scene on the GPU for one window.
pub(super) struct Gfx {
    pub window: Arc<Window>,
    pub gpu: Gpu,
    pub surface: wgpu::Surface<'static>,
    pub config: wgpu::SurfaceConfiguration,
    /// The format the views of the surface's frames draw in (sRGB; WebGPU's surfaces are
    /// linear and drawn through an sRGB view).
    pub view_format: wgpu::TextureFormat,
    pub renderer: Renderer,
    /// The compute pipelines (`None` where the device has no compute shaders: WebGL2).
    pub evaluator: Option<Evaluator>,
    /// The frame's targets. Where the frames are drawn through a view of another format
    /// (WebGPU's canvas, linear, drawn through an sRGB view), MSAA resolves into a picture
    /// of its own that is drawn onto the frame: resolved straight into that view, Chromium's
    /// WebGPU on SwiftShader gave a darker picture (mean FLIP 0.17–0.19 against the native
    /// one; with the blit, as WebGL2's).
    pub targets: Targets,
    pub scene: Option<(Built, GpuScene)>,
    pub egui_ctx: egui::Context,
    pub egui_state: egui_winit::State,
    pub egui_renderer: egui_wgpu::Renderer,
    /// The 3-D view while the camera moves (made on the first moving frame).
    pub moving: Option<Moving>,
    /// The panel as last drawn, copied onto frames while it stays the same (`None` where
    /// the window's surface cannot be copied to).
    pub panel: Option<PanelCache>,
}

/// egui paints its panel on lavapipe at ~13 ms a frame (sRGB texturing and blending of every
/// pixel of it), more than the 3-D view at half resolution. While the panel's primitives stay
/// the same (orbiting, zooming: only the key labels over the view move), the picture it
/// gave last is copied onto the frame instead, and egui paints only what lies outside the
/// panel.
pub(super) struct PanelCache {
    /// A hash of the panel's primitives and textures when `texture` was painted (`None`:
    /// nothing painted yet).
    pub key: Option<u64>,
    /// The window size `texture` was made for.
    size: (u32, u32),
    texture: wgpu::Texture,
}

impl PanelCache {
    pub fn new(gpu: &Gpu, config: &wgpu::SurfaceConfiguration) -> PanelCache {
        let texture = gpu.texture_2d(
            "panel",
            (config.width, config.height),
            1,
            config.format,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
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
    pub fn take(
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
pub(super) fn color_pass<'e>(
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
pub(super) struct Moving {
    renderer: Renderer,
    pub size: (u32, u32),
    color: wgpu::Texture,
    depth: wgpu::Texture,
    bind: wgpu::BindGroup,
    blit: Blit,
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

/// A texture drawn onto a target of `format` (scaled, bilinear): the half-resolution view
/// onto the window while it moves, and the resolved picture onto WebGPU's canvas.
pub(super) struct Blit {
    pipeline: wgpu::RenderPipeline,
    sampler: wgpu::Sampler,
}

impl Blit {
    fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Blit {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("blit"),
            source: wgpu::ShaderSource::Wgsl(BLIT_WGSL.into()),
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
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
                targets: &[Some(format.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        Blit { pipeline, sampler }
    }

    /// The bind group that draws `texture`.
    fn bind(&self, device: &wgpu::Device, texture: &wgpu::Texture) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("blit"),
            layout: &self.pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(
                        &texture.create_view(&Default::default()),
                    ),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        })
    }

    /// Draws `bind`'s texture over `target` (within `scissor`, if given: x, y, width,
    /// height), clearing the rest.
    pub fn draw(
        &self,
        enc: &mut wgpu::CommandEncoder,
        bind: &wgpu::BindGroup,
        target: &wgpu::TextureView,
        scissor: Option<(u32, u32, u32, u32)>,
    ) {
        let mut pass = color_pass(enc, "blit", target, wgpu::LoadOp::Clear(wgpu::Color::BLACK));
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, bind, &[]);
        if let Some((x, y, w, h)) = scissor {
            pass.set_scissor_rect(x, y, w, h);
        }
        pass.draw(0..3, 0..1);
    }
}

impl Moving {
    /// For `full`'s scene in a window configured as `config`, scaled onto frame views of
    /// `target_format`.
    pub fn new(
        gpu: &Gpu,
        full: &Renderer,
        config: &wgpu::SurfaceConfiguration,
        target_format: wgpu::TextureFormat,
    ) -> Moving {
        let device = gpu.device();
        let renderer = full.single_sampled(gpu);
        let size = (
            config.width.div_ceil(2).max(1),
            config.height.div_ceil(2).max(1),
        );
        let tex = |format, usage| gpu.texture_2d("view (moving)", size, 1, format, usage);
        let color = tex(
            full.format(),
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let depth = tex(
            wgpu::TextureFormat::Depth32Float,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let blit = Blit::new(device, target_format);
        let bind = blit.bind(device, &color);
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
    pub fn encode(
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
        // the view only: the panel is painted over the rest
        let (x, y) = (vp.0.max(0.0) as u32, vp.1.max(0.0) as u32);
        let scissor = (x < window.0 && y < window.1).then(|| {
            // to the far edges of the view's pixels (a fractional panel edge included)
            let x1 = ((vp.0 + vp.2).ceil().max(0.0) as u32).clamp(x + 1, window.0);
            let y1 = ((vp.1 + vp.3).ceil().max(0.0) as u32).clamp(y + 1, window.1);
            (x, y, x1 - x, y1 - y)
        });
        self.blit.draw(enc, &self.bind, target, scissor);
    }
}

/// The frame's targets for `r` on frame views of `view_format` in a window configured as
/// `config`: the multisampled colour (with MSAA), the depth, and — where the frames are
/// drawn through a view of another format (WebGPU's canvas: see [`Gfx::targets`]) — the
/// picture MSAA resolves to and the blit that draws it onto the frame.
pub(super) fn targets(
    gpu: &Gpu,
    r: &Renderer,
    config: &wgpu::SurfaceConfiguration,
    view_format: wgpu::TextureFormat,
) -> Targets {
    let size = (config.width, config.height);
    let tex = |format, samples, usage| gpu.texture_2d("view", size, samples, format, usage);
    let target = wgpu::TextureUsages::RENDER_ATTACHMENT;
    let msaa = r.samples() > 1;
    let resolve = (msaa && view_format != config.format).then(|| {
        let t = tex(r.format(), 1, target | wgpu::TextureUsages::TEXTURE_BINDING);
        let blit = Blit::new(gpu.device(), view_format);
        let bind = blit.bind(gpu.device(), &t);
        (t, blit, bind)
    });
    Targets {
        color: msaa.then(|| tex(r.format(), r.samples(), target)),
        resolve,
        depth: tex(wgpu::TextureFormat::Depth32Float, r.samples(), target),
    }
}

/// See [`targets`].
pub(super) struct Targets {
    pub color: Option<wgpu::Texture>,
    pub resolve: Option<(wgpu::Texture, Blit, wgpu::BindGroup)>,
    pub depth: wgpu::Texture,
}
