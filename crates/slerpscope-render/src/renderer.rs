//! The wgpu renderer: uploads a [`DrawList`] once and draws it with a camera into a texture
//! (headless, read back to an image) or into a window's surface.
//!
//! Pass order, in one render pass with 4x MSAA and a depth buffer: opaque meshes, tubes and
//! lines (depth written); opaque surfaces; then the translucent surfaces, farthest first,
//! back faces before front faces, depth-tested against the opaque objects but not written.
//! A curve behind a translucent surface is therefore tinted by the faces in front of it and
//! reads as behind, and a curve on a surface never z-fights with it (the surface does not
//! write depth, and the tube stands out of it by its radius).

use crate::camera::Camera;
use crate::color::Color;
use crate::draw::{CurveSource, DrawList};
use crate::gpu::Gpu;
use crate::mesh::{Mesh, Vertex};
pub use crate::render_error::RenderError;
use crate::shaders::scene::{self as shader, CurvePoint, Draw, Globals, Light};
use crate::shaders::scene::{FLAG_GRID, FLAG_VERTEX_COLOR};
use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

/// The offscreen colour format (sRGB, so shading happens in linear light).
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The draw (model matrix `id`) of a tube or line of `points` points: one colour, or (without one) the colours
/// of its points; the point count in `params[2]`, and the full count in `grid[3]` for
/// `set_curve_fraction`.
fn curve_draw(id: Mat4, color: Option<Color>, points: usize) -> Draw {
    let mut d = Draw::new(
        id,
        color.map_or([1.0; 4], |c| c.linear()),
        if color.is_none() {
            FLAG_VERTEX_COLOR
        } else {
            0
        },
    );
    d.params[2] = points as f32;
    d.grid[3] = points as f32;
    d
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Mesh,
    Model,
    SurfaceOpaque,
    SurfaceTranslucent,
    Tube,
    Line,
}

struct Item {
    kind: Kind,
    vertices: Option<wgpu::Buffer>,
    indices: Option<(wgpu::Buffer, u32)>,
    uniform: wgpu::Buffer,
    bind: wgpu::BindGroup,
    draw: Draw,
    centre: Vec3,
}

/// A [`DrawList`] on the GPU.
pub struct GpuScene {
    globals: wgpu::Buffer,
    globals_bind: wgpu::BindGroup,
    items: Vec<Item>,
    pub background: Color,
    lights: Vec<(Vec3, Color, f32)>,
}

impl GpuScene {
    /// Changes the model matrix of animated model `index` (in [`DrawList::models`] order).
    pub fn set_model(&mut self, queue: &wgpu::Queue, index: usize, model: Mat4) {
        if let Some(item) = self
            .items
            .iter_mut()
            .filter(|i| i.kind == Kind::Model)
            .nth(index)
        {
            let color = item.draw.color;
            let flags = item.draw.params[3] as u32;
            item.draw = Draw::new(model, color, flags);
            queue.write_buffer(&item.uniform, 0, bytemuck::bytes_of(&item.draw));
        }
    }

    /// Limits the drawn part of every CPU tube and line to its first `fraction` (0..1) of
    /// points (the animation draws the curve up to the current t).
    pub fn set_curve_fraction(&mut self, queue: &wgpu::Queue, fraction: f32) {
        for item in &mut self.items {
            if matches!(item.kind, Kind::Tube | Kind::Line) {
                let full = item.draw.grid[3];
                let n = ((full - 1.0) * fraction.clamp(0.0, 1.0)).round() + 1.0;
                item.draw.params[2] = n.max(1.0);
                queue.write_buffer(&item.uniform, 0, bytemuck::bytes_of(&item.draw));
            }
        }
    }
}

/// Pipelines for one colour format and sample count (fixed when it is made: the pipelines
/// are built for them, so they are read through [`Renderer::format`] and
/// [`Renderer::samples`]).
pub struct Renderer {
    format: wgpu::TextureFormat,
    samples: u32,
    globals_layout: wgpu::BindGroupLayout,
    draw_layout: wgpu::BindGroupLayout,
    mesh: wgpu::RenderPipeline,
    surface_opaque: wgpu::RenderPipeline,
    surface_back: wgpu::RenderPipeline,
    surface_front: wgpu::RenderPipeline,
    tube: wgpu::RenderPipeline,
    line: wgpu::RenderPipeline,
    empty_points: wgpu::Buffer,
    /// Whether the vertex shaders can read storage buffers (not on WebGL2): without, tubes
    /// and lines are made on the CPU by the mirror of `vs_tube` and drawn from vertex buffers.
    vertex_storage: bool,
}

fn vertex_layout() -> wgpu::VertexBufferLayout<'static> {
    const ATTRS: [wgpu::VertexAttribute; 4] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2, 3 => Float32x4];
    wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<Vertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &ATTRS,
    }
}

struct PipelineSpec<'a> {
    vs: &'a str,
    fs: &'a str,
    topology: wgpu::PrimitiveTopology,
    cull: Option<wgpu::Face>,
    depth_write: bool,
    blend: bool,
    vertex_buffer: bool,
}

impl Renderer {
    /// The colour format the pipelines draw into.
    #[must_use]
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// The MSAA sample count the pipelines were built for (1 or 4, see [`Gpu::msaa_for`]).
    #[must_use]
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// Builds the pipelines for `format` (the offscreen format, or a window surface's).
    #[must_use]
    pub fn new(gpu: &Gpu, format: wgpu::TextureFormat) -> Renderer {
        Self::with_vertex_storage(gpu, format, gpu.has_vertex_storage())
    }

    /// [`Renderer::new`], drawing tubes and lines from storage buffers or (with
    /// `vertex_storage` false, as on WebGL2) from vertex buffers made on the CPU; the two
    /// draw the same picture.
    #[must_use]
    pub fn with_vertex_storage(
        gpu: &Gpu,
        format: wgpu::TextureFormat,
        vertex_storage: bool,
    ) -> Renderer {
        let device = gpu.device();
        let samples = gpu.msaa_for(format);
        // binding `b` of a group: a buffer of `ty`, seen by the `stages`
        let entry = |b, stages, ty| wgpu::BindGroupLayoutEntry {
            binding: b,
            visibility: stages,
            ty: wgpu::BindingType::Buffer {
                ty,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let uniform = wgpu::BufferBindingType::Uniform;
        let both = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let globals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[entry(0, both, uniform)],
        });
        // the draw's uniforms, and the curve's points (where vertex shaders read storage)
        let entries = [
            entry(0, both, uniform),
            entry(
                1,
                wgpu::ShaderStages::VERTEX,
                wgpu::BufferBindingType::Storage { read_only: true },
            ),
        ];
        let draw_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("draw"),
            entries: &entries[..if vertex_storage { 2 } else { 1 }],
        });
        Self::build(
            gpu,
            format,
            samples,
            globals_layout,
            draw_layout,
            vertex_storage,
        )
    }

    /// The same pipelines without MSAA, sharing this renderer's bind group layouts, so that
    /// a [`GpuScene`] uploaded by either draws with both (the viewer draws with it while the
    /// view moves).
    #[must_use]
    pub fn single_sampled(&self, gpu: &Gpu) -> Renderer {
        Self::build(
            gpu,
            self.format,
            1,
            self.globals_layout.clone(),
            self.draw_layout.clone(),
            self.vertex_storage,
        )
    }

    fn build(
        gpu: &Gpu,
        format: wgpu::TextureFormat,
        samples: u32,
        globals_layout: wgpu::BindGroupLayout,
        draw_layout: wgpu::BindGroupLayout,
        vertex_storage: bool,
    ) -> Renderer {
        let device = gpu.device();
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(shader::SOURCE.into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&globals_layout), Some(&draw_layout)],
            immediate_size: 0,
        });
        let make = |s: PipelineSpec| {
            let vbufs = [Some(vertex_layout())];
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(s.vs),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some(s.vs),
                    compilation_options: Default::default(),
                    buffers: if s.vertex_buffer { &vbufs } else { &[] },
                },
                primitive: wgpu::PrimitiveState {
                    topology: s.topology,
                    cull_mode: s.cull,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(s.depth_write),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: samples,
                    mask: !0,
                    alpha_to_coverage_enabled: false,
                },
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(s.fs),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: Some(if s.blend {
                            wgpu::BlendState::ALPHA_BLENDING
                        } else {
                            wgpu::BlendState::REPLACE
                        }),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let tri = wgpu::PrimitiveTopology::TriangleList;
        let specs = [
            // mesh
            PipelineSpec {
                vs: "vs_mesh",
                fs: "fs_lit",
                topology: tri,
                cull: None,
                depth_write: true,
                blend: false,
                vertex_buffer: true,
            },
            // surface_opaque
            PipelineSpec {
                vs: "vs_mesh",
                fs: "fs_surface",
                topology: tri,
                cull: None,
                depth_write: true,
                blend: false,
                vertex_buffer: true,
            },
            // surface_back
            PipelineSpec {
                vs: "vs_mesh",
                fs: "fs_surface",
                topology: tri,
                cull: Some(wgpu::Face::Front),
                depth_write: false,
                blend: true,
                vertex_buffer: true,
            },
            // surface_front
            PipelineSpec {
                vs: "vs_mesh",
                fs: "fs_surface",
                topology: tri,
                cull: Some(wgpu::Face::Back),
                depth_write: false,
                blend: true,
                vertex_buffer: true,
            },
            // tube (from a vertex buffer of the tube's triangles without vertex storage)
            PipelineSpec {
                vs: if vertex_storage { "vs_tube" } else { "vs_mesh" },
                fs: "fs_lit",
                topology: tri,
                cull: None,
                depth_write: true,
                blend: false,
                vertex_buffer: !vertex_storage,
            },
            // line
            PipelineSpec {
                vs: if vertex_storage { "vs_line" } else { "vs_mesh" },
                fs: "fs_flat",
                topology: wgpu::PrimitiveTopology::LineStrip,
                cull: None,
                depth_write: true,
                blend: false,
                vertex_buffer: !vertex_storage,
            },
        ];
        let [p0, p1, p2, p3, p4, p5] = specs;
        // in a browser, one after the other (no threads)
        #[cfg(target_arch = "wasm32")]
        let ([mesh, surface_opaque, surface_back], [surface_front, tube, line]) =
            ([p0, p1, p2].map(&make), [p3, p4, p5].map(&make));
        // compiled on two threads (a software rasteriser compiles each with LLVM, ~3 ms)
        #[cfg(not(target_arch = "wasm32"))]
        let ([mesh, surface_opaque, surface_back], [surface_front, tube, line]) =
            std::thread::scope(|s| {
                let other = s.spawn(|| [p3, p4, p5].map(&make));
                let mine = [p0, p1, p2].map(&make);
                (
                    mine,
                    other
                        .join()
                        .unwrap_or_else(|e| std::panic::resume_unwind(e)),
                )
            });
        let empty_points = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("no points"),
            contents: bytemuck::bytes_of(&CurvePoint::default()),
            usage: if vertex_storage {
                wgpu::BufferUsages::STORAGE
            } else {
                wgpu::BufferUsages::VERTEX
            },
        });
        Renderer {
            format,
            samples,
            globals_layout,
            draw_layout,
            mesh,
            surface_opaque,
            surface_back,
            surface_front,
            tube,
            line,
            empty_points,
            vertex_storage,
        }
    }

    /// The vertices of a tube (`sides > 0`, the triangles `vs_tube` makes, in its order) or
    /// a line strip through `points`, for devices without vertex storage.
    fn curve_vertices(points: &[CurvePoint], radius: f32, sides: u32) -> Vec<Vertex> {
        let vertex = |p: Vec3, n: Vec3, c: [f32; 4]| Vertex {
            pos: p.to_array(),
            normal: n.to_array(),
            uv: [0.0; 2],
            color: c,
        };
        if sides == 0 {
            return points
                .iter()
                .map(|p| vertex(Vec3::from_slice(&p.pos[..3]), Vec3::ZERO, p.color))
                .collect();
        }
        (0..shader::tube_vertex_count(points.len() as u32, sides))
            .map(|vi| {
                let (ring, _) = shader::tube_corner(points.len() as u32, sides, vi);
                let (p, n) = shader::tube_vertex(points, radius, sides, vi);
                vertex(p, n, points[ring].color)
            })
            .collect()
    }

    fn item(
        &self,
        gpu: &Gpu,
        kind: Kind,
        draw: Draw,
        mesh: Option<&Mesh>,
        points: Option<&CurveSource>,
    ) -> Option<Item> {
        let device = gpu.device();
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("draw"),
            contents: bytemuck::bytes_of(&draw),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let mut owned = None;
        let mut curve_vertices = None;
        if !self.vertex_storage {
            if let Some(src) = points {
                // the CPU's points as triangles or a line strip (no compute without storage)
                let CurveSource::Cpu(p) = src else {
                    return None;
                };
                let sides = if kind == Kind::Tube {
                    draw.params[1] as u32
                } else {
                    0
                };
                let v = Self::curve_vertices(p, draw.params[0], sides);
                curve_vertices = Some(device.create_buffer_init(
                    &wgpu::util::BufferInitDescriptor {
                        label: Some("curve vertices"),
                        contents: bytemuck::cast_slice(&v),
                        usage: wgpu::BufferUsages::VERTEX,
                    },
                ));
            }
        }
        let points_binding = match points {
            _ if !self.vertex_storage => self.empty_points.as_entire_binding(),
            Some(CurveSource::Cpu(p)) => {
                owned = Some(
                    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("curve points"),
                        contents: bytemuck::cast_slice(p),
                        usage: wgpu::BufferUsages::STORAGE,
                    }),
                );
                owned.as_ref().unwrap().as_entire_binding()
            }
            Some(CurveSource::Gpu {
                buffer,
                offset,
                count,
            }) => wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer,
                offset: *offset,
                size: wgpu::BufferSize::new(
                    *count as u64 * std::mem::size_of::<CurvePoint>() as u64,
                ),
            }),
            Some(CurveSource::Job(_)) | None => self.empty_points.as_entire_binding(),
        };
        let entries = [
            wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: points_binding,
            },
        ];
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("draw"),
            layout: &self.draw_layout,
            entries: &entries[..if self.vertex_storage { 2 } else { 1 }],
        });
        drop(owned);
        let (vertices, indices, centre) = match mesh {
            Some(m) if !m.indices.is_empty() => {
                let (lo, hi) = m.bounds();
                (
                    Some(
                        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                            label: Some("vertices"),
                            contents: bytemuck::cast_slice(&m.vertices),
                            usage: wgpu::BufferUsages::VERTEX,
                        }),
                    ),
                    Some((
                        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                            label: Some("indices"),
                            contents: bytemuck::cast_slice(&m.indices),
                            usage: wgpu::BufferUsages::INDEX,
                        }),
                        m.indices.len() as u32,
                    )),
                    0.5 * (lo + hi),
                )
            }
            Some(_) => return None,
            None => (curve_vertices, None, Vec3::ZERO),
        };
        Some(Item {
            kind,
            vertices,
            indices,
            uniform,
            bind,
            draw,
            centre,
        })
    }

    /// Uploads a draw list.
    #[must_use]
    pub fn upload(&self, gpu: &Gpu, list: &DrawList, background: Color) -> GpuScene {
        let globals = gpu.device().create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let globals_bind = gpu.device().create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &self.globals_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let mut items = Vec::new();
        let id = Mat4::IDENTITY;
        for m in &list.meshes {
            items.extend(self.item(
                gpu,
                Kind::Mesh,
                Draw::new(id, [1.0; 4], FLAG_VERTEX_COLOR),
                Some(m),
                None,
            ));
        }
        for (m, model) in &list.models {
            items.extend(self.item(
                gpu,
                Kind::Model,
                Draw::new(*model, [1.0; 4], FLAG_VERTEX_COLOR),
                Some(m),
                None,
            ));
        }
        for (m, color, grid) in &list.surfaces {
            let mut d = Draw::new(
                id,
                color.linear(),
                if grid.is_some() { FLAG_GRID } else { 0 },
            );
            if let Some(g) = grid {
                d.grid = g.linear();
            }
            let kind = if color.a >= 0.999 {
                Kind::SurfaceOpaque
            } else {
                Kind::SurfaceTranslucent
            };
            items.extend(self.item(gpu, kind, d, Some(m), None));
        }
        for (src, radius, sides, color) in &list.tubes {
            if src.len() < 2 {
                continue;
            }
            let mut d = curve_draw(id, *color, src.len());
            d.params[0] = *radius;
            d.params[1] = (*sides).max(3) as f32;
            items.extend(self.item(gpu, Kind::Tube, d, None, Some(src)));
        }
        for (src, color) in &list.lines {
            if src.len() < 2 {
                continue;
            }
            let d = curve_draw(id, *color, src.len());
            items.extend(self.item(gpu, Kind::Line, d, None, Some(src)));
        }
        GpuScene {
            lights: list.lights.clone(),
            globals,
            globals_bind,
            items,
            background,
        }
    }

    /// The lights and camera uniforms for `camera` at `aspect`: a key light from the upper
    /// left, a fill light from the right and a rim light from behind, fixed to the camera.
    #[must_use]
    pub fn globals(camera: &Camera, aspect: f32) -> Globals {
        let f = camera.direction();
        let up0 = camera.up.as_vec3();
        let right = f.cross(up0).normalize_or(Vec3::X);
        let up = right.cross(f);
        let dir = |v: Vec3, k: f32| {
            let d = v.normalize();
            [d.x, d.y, d.z, k]
        };
        let white = [1.0, 1.0, 1.0, 1.0];
        Globals {
            view_proj: camera.view_proj(aspect).to_cols_array_2d(),
            eye: [
                camera.eye.x as f32,
                camera.eye.y as f32,
                camera.eye.z as f32,
                if camera.is_orthographic() { 1.0 } else { 0.0 },
            ],
            view_dir: [f.x, f.y, f.z, 0.0],
            lights: [
                Light {
                    dir: dir(-f * 1.0 + up * 0.9 - right * 0.6, 0.75),
                    color: white,
                },
                Light {
                    dir: dir(-f * 0.8 + right * 1.0 - up * 0.2, 0.3),
                    color: [0.95, 0.97, 1.0, 1.0],
                },
                Light {
                    dir: dir(f * 1.0 + up * 0.8, 0.25),
                    color: white,
                },
            ],
            ambient: [0.28, 0.28, 0.30, 0.35],
        }
    }

    /// Records the drawing of `scene` with `camera` into `color` (an MSAA texture resolved into
    /// `resolve` when the renderer uses MSAA) with the depth buffer `depth`.
    #[allow(clippy::too_many_arguments)]
    pub fn encode(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        scene: &GpuScene,
        camera: &Camera,
        color: &wgpu::TextureView,
        resolve: Option<&wgpu::TextureView>,
        depth: &wgpu::TextureView,
        size: (u32, u32),
    ) {
        self.encode_in(
            gpu, encoder, scene, camera, color, resolve, depth, size, None,
        )
    }

    /// [`Renderer::encode`] into the part `viewport = (x, y, width, height)` of the target
    /// (the rest is cleared to the background).
    #[allow(clippy::too_many_arguments)]
    pub fn encode_in(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        scene: &GpuScene,
        camera: &Camera,
        color: &wgpu::TextureView,
        resolve: Option<&wgpu::TextureView>,
        depth: &wgpu::TextureView,
        size: (u32, u32),
        viewport: Option<(f32, f32, f32, f32)>,
    ) {
        let vp = viewport.unwrap_or((0.0, 0.0, size.0 as f32, size.1 as f32));
        let mut g = Self::globals(camera, vp.2 / vp.3.max(1.0));
        if !scene.lights.is_empty() {
            for (i, l) in g.lights.iter_mut().enumerate() {
                *l = match scene.lights.get(i) {
                    Some((d, c, k)) => {
                        let d = d.normalize_or(Vec3::Z);
                        let c = c.linear();
                        Light {
                            dir: [d.x, d.y, d.z, *k],
                            color: [c[0], c[1], c[2], 1.0],
                        }
                    }
                    None => Light {
                        dir: [0.0, 0.0, 1.0, 0.0],
                        color: [0.0; 4],
                    },
                };
            }
        }
        gpu.queue()
            .write_buffer(&scene.globals, 0, bytemuck::bytes_of(&g));
        let bg = scene.background.linear();
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: color,
                depth_slice: None,
                resolve_target: resolve,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: bg[0] as f64,
                        g: bg[1] as f64,
                        b: bg[2] as f64,
                        a: 1.0,
                    }),
                    store: if resolve.is_some() {
                        wgpu::StoreOp::Discard
                    } else {
                        wgpu::StoreOp::Store
                    },
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &scene.globals_bind, &[]);
        if viewport.is_some() {
            pass.set_viewport(vp.0, vp.1, vp.2, vp.3, 0.0, 1.0);
        }
        let draw_item =
            |pass: &mut wgpu::RenderPass, it: &Item, pipeline: &wgpu::RenderPipeline| {
                pass.set_pipeline(pipeline);
                pass.set_bind_group(1, &it.bind, &[]);
                if matches!(it.kind, Kind::Tube | Kind::Line) {
                    if let Some(v) = &it.vertices {
                        pass.set_vertex_buffer(0, v.slice(..));
                    }
                }
                match it.kind {
                    Kind::Tube => {
                        let n = it.draw.params[2] as u32;
                        let sides = it.draw.params[1] as u32;
                        pass.draw(0..shader::tube_vertex_count(n, sides), 0..1);
                    }
                    Kind::Line => {
                        pass.draw(0..it.draw.params[2] as u32, 0..1);
                    }
                    _ => {
                        if let (Some(v), Some((i, n))) = (&it.vertices, &it.indices) {
                            pass.set_vertex_buffer(0, v.slice(..));
                            pass.set_index_buffer(i.slice(..), wgpu::IndexFormat::Uint32);
                            pass.draw_indexed(0..*n, 0, 0..1);
                        }
                    }
                }
            };
        for it in &scene.items {
            match it.kind {
                Kind::Mesh | Kind::Model => draw_item(&mut pass, it, &self.mesh),
                Kind::Tube => draw_item(&mut pass, it, &self.tube),
                Kind::Line => draw_item(&mut pass, it, &self.line),
                Kind::SurfaceOpaque => draw_item(&mut pass, it, &self.surface_opaque),
                Kind::SurfaceTranslucent => {}
            }
        }
        let eye = camera.eye.as_vec3();
        let mut translucent: Vec<&Item> = scene
            .items
            .iter()
            .filter(|i| i.kind == Kind::SurfaceTranslucent)
            .collect();
        translucent.sort_by(|a, b| {
            (b.centre - eye)
                .length()
                .total_cmp(&(a.centre - eye).length())
        });
        for it in &translucent {
            draw_item(&mut pass, it, &self.surface_back);
        }
        for it in &translucent {
            draw_item(&mut pass, it, &self.surface_front);
        }
    }
}

/// Offscreen render targets of one size, reusable across frames.
pub struct Offscreen {
    pub size: (u32, u32),
    color: wgpu::Texture,
    resolve: Option<wgpu::Texture>,
    depth: wgpu::Texture,
    readback: wgpu::Buffer,
    padded_row: u32,
}

impl Offscreen {
    /// Targets of `width × height` for `renderer`.
    ///
    /// # Errors
    /// A size of 0 or beyond the device's texture limit ([`RenderError::Size`]), or the
    /// device failed to make the targets.
    pub fn new(
        gpu: &Gpu,
        renderer: &Renderer,
        width: u32,
        height: u32,
    ) -> Result<Offscreen, RenderError> {
        let max = gpu.max_texture_side();
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::Size { width, height, max });
        }
        let tex = |samples: u32, format: wgpu::TextureFormat, usage: wgpu::TextureUsages| {
            gpu.texture_2d("offscreen", (width, height), samples, format, usage)
        };
        let s = renderer.samples;
        let color = tex(
            s,
            renderer.format,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | if s == 1 {
                    wgpu::TextureUsages::COPY_SRC
                } else {
                    wgpu::TextureUsages::empty()
                },
        );
        let resolve = (s > 1).then(|| {
            tex(
                1,
                renderer.format,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            )
        });
        let depth = tex(s, DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT);
        let padded_row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = gpu.device().create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: padded_row as u64 * height as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        gpu.check(&format!("creating a {width}x{height} picture"))?;
        Ok(Offscreen {
            size: (width, height),
            color,
            resolve,
            depth,
            readback,
            padded_row,
        })
    }

    /// Renders `scene` and reads the picture back as tightly packed RGBA8 (sRGB) rows; an
    /// empty vector when the device failed (see [`Offscreen::try_render`]).
    #[must_use]
    #[cfg(not(target_arch = "wasm32"))]
    pub fn render(
        &self,
        gpu: &Gpu,
        renderer: &Renderer,
        scene: &GpuScene,
        camera: &Camera,
    ) -> Vec<u8> {
        self.try_render(gpu, renderer, scene, camera)
            .unwrap_or_default()
    }

    /// Renders `scene` and reads the picture back as tightly packed RGBA8 (sRGB) rows.
    ///
    /// # Errors
    /// The device reported an error (out of memory, validation) or the read-back failed.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn try_render(
        &self,
        gpu: &Gpu,
        renderer: &Renderer,
        scene: &GpuScene,
        camera: &Camera,
    ) -> Result<Vec<u8>, RenderError> {
        pollster::block_on(self.render_async(gpu, renderer, scene, camera))
    }

    /// [`Offscreen::try_render`] without blocking (in a browser, the read-back completes in
    /// a later task).
    ///
    /// # Errors
    /// As [`Offscreen::try_render`].
    pub async fn render_async(
        &self,
        gpu: &Gpu,
        renderer: &Renderer,
        scene: &GpuScene,
        camera: &Camera,
    ) -> Result<Vec<u8>, RenderError> {
        gpu.check("rendering")?;
        let cv = self.color.create_view(&Default::default());
        let rv = self
            .resolve
            .as_ref()
            .map(|t| t.create_view(&Default::default()));
        let dv = self.depth.create_view(&Default::default());
        let mut enc = gpu.device().create_command_encoder(&Default::default());
        renderer.encode(
            gpu,
            &mut enc,
            scene,
            camera,
            &cv,
            rv.as_ref(),
            &dv,
            self.size,
        );
        let src = self.resolve.as_ref().unwrap_or(&self.color);
        let (w, h) = self.size;
        enc.copy_texture_to_buffer(
            src.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        let idx = gpu.queue().submit(Some(enc.finish()));
        let mapped = crate::gpu::map_read(gpu, self.readback.slice(..), idx).await;
        gpu.check("rendering")?;
        let row = w as usize * 4;
        let mut pixels = Vec::new();
        pixels
            .try_reserve_exact(row * h as usize)
            .map_err(|_| RenderError::NoMemory {
                width: w,
                height: h,
            })?;
        mapped.map_err(|e| RenderError::ReadBack(e.to_string()))?;
        match self.readback.slice(..).get_mapped_range() {
            Ok(data) => {
                for r in data.chunks(self.padded_row as usize).take(h as usize) {
                    pixels.extend_from_slice(&r[..row]);
                }
            }
            Err(e) => {
                self.readback.unmap();
                return Err(RenderError::ReadBack(e.to_string()));
            }
        }
        self.readback.unmap();
        gpu.check("rendering")?;
        if pixels.len() != row * h as usize {
            return Err(RenderError::ShortRead {
                bytes: pixels.len(),
                width: w,
                height: h,
            });
        }
        Ok(pixels)
    }
}
