//! Curve evaluation on the GPU: the compute pipelines of `shaders/eval.wgsl`, their dispatch
//! over chunks of samples within the device's binding limits, and the read-back.
//!
//! The tables the kernel reads are built in f64 by [`Tables`] (`tables.rs`); the kernel's
//! buffer layouts and its f32 CPU mirror are [`crate::shaders::eval`], whose names are
//! re-exported here.
//!
//! **Error bound** (f32 on the GPU against the f64 CPU result): wherever the GPU answers,
//! `|q_gpu − q_cpu|∞ ≤ 2e-6 · max(1, |q_cpu|∞)` ([`GPU_BOUND`]). The kernel forms every sample
//! from the f64 point and unit tangent of its block, so its own rounding is a few units of
//! `ε₃₂` at any distance from the origin (measured by `tests/it/gpu.rs` over every space, method
//! and regime, degenerate keys, keys at distance 0.1 … 8 from the origin and N = 10 … 10⁶:
//! at most 1e-6). Before anything is dispatched, [`gpu_estimate`] bounds the error a priori
//! from the keys: `ε₃₂·(b + 2A) + ε₆₄·K²`, with `A` the amplification of squad's outer slerp
//! next to antipodal ends and `K` the largest coordinate of the points the arcs join (the f64
//! set-up of the CPU and of the GPU's tables differ by up to `ε₆₄·K²`). Where it exceeds the
//! bound, [`Tables::new`] refuses the curve with a [`RangeError`] that names the key (or inner
//! quadrangle point) and its distance from the origin, or the segment and how close to
//! antipodal its outer slerp comes: on H₀², S₁² and the split quaternions keys up to
//! coordinates of about 6·10⁴ (distance ≈ 11.8), and squad up to inner quadrangle points of
//! that size (keys up to distance ≈ 6–7). The renderer draws such curves from the CPU.

use crate::gpu::{Gpu, GpuError};
use crate::shaders::eval::ParamsGpu;
use crate::shaders::scene::CurvePoint;
use std::sync::Arc as Shared;
use wgpu::util::DeviceExt;

pub use crate::shaders::eval::{
    space_code, ArcGpu, BlockGpu, CurveGpu, SegmentGpu, SpanGpu, BLOCK, MAX_DELTA, SOURCE,
};
pub use crate::tables::{
    bezier_estimate, coordinate_limit, gpu_estimate, gpu_range_error, BezierWorst, Estimate,
    EvalCurve, FarPoint, RangeError, TableError, Tables, GPU_BOUND,
};

/// Why the GPU could not evaluate curves.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    /// The curves' tables could not be built: a curve beyond the range of the f32 error
    /// bound, or a plan that does not fit its curve.
    #[error(transparent)]
    Table(#[from] TableError),
    /// Drawing `samples` points would hold `need` bytes of GPU memory, more than
    /// [`MAX_POINT_BYTES`].
    #[error(
        "drawing {samples} GPU samples needs {} MiB of GPU memory; at most {} MiB are allowed (use fewer samples)",
        need >> 20,
        MAX_POINT_BYTES >> 20
    )]
    PointMemory { samples: u64, need: u64 },
    /// Mapping the samples for reading failed (wgpu's words).
    #[error("reading back the GPU samples failed: {0}")]
    ReadBack(String),
    /// The device reported an error.
    #[error(transparent)]
    Gpu(#[from] GpuError),
}

impl From<EvalError> for String {
    fn from(e: EvalError) -> String {
        e.to_string()
    }
}

/// What the kernel writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    /// `[w, x, y, z]` per sample (read back by `sample` and `velocity`).
    Coords,
    /// A [`CurvePoint`] per sample, drawn by the renderer straight from the buffer.
    Points,
}

impl Output {
    fn size(self) -> u64 {
        match self {
            Output::Coords => 16,
            Output::Points => std::mem::size_of::<CurvePoint>() as u64,
        }
    }
}

/// The most GPU memory one evaluation for rendering may hold (all its point buffers).
pub const MAX_POINT_BYTES: u64 = 2 << 30;

/// The compute pipelines.
pub struct Evaluator {
    coords: wgpu::ComputePipeline,
    points: wgpu::ComputePipeline,
}

impl Evaluator {
    /// Compiles the kernel's two entry points on `gpu`.
    #[must_use]
    pub fn new(gpu: &Gpu) -> Evaluator {
        let module = gpu
            .device()
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("eval.wgsl"),
                source: wgpu::ShaderSource::Wgsl(SOURCE.into()),
            });
        let make = |entry: &str| {
            gpu.device()
                .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(entry),
                    layout: None,
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    cache: None,
                })
        };
        Evaluator {
            coords: make("main_coords"),
            points: make("main_points"),
        }
    }

    /// Samples per dispatch for `out`, within the device's binding limit.
    #[must_use]
    pub fn chunk_samples(gpu: &Gpu, out: Output) -> u64 {
        let lim = gpu.device().limits();
        let bind = lim.max_storage_buffer_binding_size.min(lim.max_buffer_size);
        // the block table of a chunk (one BlockGpu per block of ≥ 1 sample) must fit too
        let block = std::mem::size_of::<BlockGpu>() as u64;
        (bind / out.size())
            .min(bind / block)
            .min(u32::MAX as u64 / 2)
    }

    /// Encodes the evaluation of samples `[g0, g1)` into `target` (at byte `offset`).
    #[allow(clippy::too_many_arguments)]
    fn dispatch(
        &self,
        gpu: &Gpu,
        t: &Tables,
        out: Output,
        g0: u64,
        g1: u64,
        target: &wgpu::Buffer,
        offset: u64,
    ) -> wgpu::CommandBuffer {
        let device = gpu.device();
        let blocks = t.blocks(g0, g1);
        let nb = blocks.len() as u32;
        let storage = |label: &str, bytes: &[u8]| {
            let contents: &[u8] = if bytes.is_empty() { &[0u8; 32] } else { bytes };
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage: wgpu::BufferUsages::STORAGE,
            })
        };
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("params"),
            contents: bytemuck::bytes_of(&ParamsGpu {
                nblocks: nb,
                out_base: g0 as u32,
                out_count: (g1 - g0) as u32,
                pad: 0,
            }),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let bblocks = storage("blocks", bytemuck::cast_slice(&blocks));
        let bseg = storage("segments", bytemuck::cast_slice(&t.segments));
        let bcur = storage("curves", bytemuck::cast_slice(&t.curves));
        let bspan = storage("spans", bytemuck::cast_slice(&t.spans));
        let pipeline = match out {
            Output::Coords => &self.coords,
            Output::Points => &self.points,
        };
        let layout = pipeline.get_bind_group_layout(0);
        let size = wgpu::BufferSize::new((g1 - g0) * out.size());
        let out_binding = wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer: target,
            offset,
            size,
        });
        let mut entries = vec![
            wgpu::BindGroupEntry {
                binding: 0,
                resource: params.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: bblocks.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: bseg.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 3,
                resource: bcur.as_entire_binding(),
            },
        ];
        entries.push(wgpu::BindGroupEntry {
            binding: 4,
            resource: bspan.as_entire_binding(),
        });
        // the auto layout holds only the output binding the entry point uses
        entries.push(wgpu::BindGroupEntry {
            binding: if out == Output::Coords { 5 } else { 6 },
            resource: out_binding,
        });
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("eval"),
            layout: &layout,
            entries: &entries,
        });
        let mut enc = device.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("eval"),
                timestamp_writes: None,
            });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &bind, &[]);
            if nb > 0 {
                pass.dispatch_workgroups(nb.min(65535), nb.div_ceil(65535), 1);
            }
        }
        enc.finish()
    }

    /// Evaluates every sample of `curves` on the GPU and reads them back in chunks, calling
    /// `sink(first_index, samples)` in order.
    ///
    /// # Errors
    /// The tables cannot be built ([`Tables::new`]), the device failed or the read-back
    /// failed (an [`EvalError`]), or `sink` failed (its error, returned as it is).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn coords_chunked<E: From<EvalError>>(
        &self,
        gpu: &Gpu,
        curves: &[EvalCurve],
        sink: impl FnMut(u64, &[[f32; 4]]) -> Result<(), E>,
    ) -> Result<(), E> {
        pollster::block_on(self.coords_chunked_async(gpu, curves, sink))
    }

    /// [`Evaluator::coords_chunked`] without blocking (in a browser, each read-back
    /// completes in a later task).
    ///
    /// # Errors
    /// As [`Evaluator::coords_chunked`].
    pub async fn coords_chunked_async<E: From<EvalError>>(
        &self,
        gpu: &Gpu,
        curves: &[EvalCurve<'_>],
        mut sink: impl FnMut(u64, &[[f32; 4]]) -> Result<(), E>,
    ) -> Result<(), E> {
        let t = Tables::new(curves).map_err(EvalError::from)?;
        let chunk = Self::chunk_samples(gpu, Output::Coords).max(1);
        let cap = chunk.min(t.total.max(1));
        let out = gpu.device().create_buffer(&wgpu::BufferDescriptor {
            label: Some("coords"),
            size: cap * 16,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let staging = gpu.device().create_buffer(&wgpu::BufferDescriptor {
            label: Some("coords readback"),
            size: cap * 16,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut g0 = 0;
        while g0 < t.total {
            let g1 = (g0 + chunk).min(t.total);
            let cmd = self.dispatch(gpu, &t, Output::Coords, g0, g1, &out, 0);
            let mut enc = gpu.device().create_command_encoder(&Default::default());
            enc.copy_buffer_to_buffer(&out, 0, &staging, 0, (g1 - g0) * 16);
            let idx = gpu.queue().submit([cmd, enc.finish()]);
            let slice = staging.slice(..(g1 - g0) * 16);
            crate::gpu::map_read(gpu, slice, idx)
                .await
                .map_err(|e| EvalError::ReadBack(e.to_string()))?;
            gpu.check("evaluating the curves on the GPU")
                .map_err(EvalError::from)?;
            let res = {
                let view = slice
                    .get_mapped_range()
                    .map_err(|e| EvalError::ReadBack(e.to_string()))?;
                let data: &[[f32; 4]] = bytemuck::cast_slice(&view);
                sink(g0, data)
            };
            staging.unmap();
            res?;
            g0 = g1;
        }
        Ok(())
    }

    /// All samples of `curves`, read back.
    ///
    /// # Errors
    /// As [`Evaluator::coords_chunked`].
    #[cfg(not(target_arch = "wasm32"))]
    pub fn coords(&self, gpu: &Gpu, curves: &[EvalCurve]) -> Result<Vec<[f32; 4]>, EvalError> {
        pollster::block_on(self.coords_async(gpu, curves))
    }

    /// [`Evaluator::coords`] without blocking.
    ///
    /// # Errors
    /// As [`Evaluator::coords_chunked`].
    pub async fn coords_async(
        &self,
        gpu: &Gpu,
        curves: &[EvalCurve<'_>],
    ) -> Result<Vec<[f32; 4]>, EvalError> {
        let mut all = Vec::new();
        self.coords_chunked_async(gpu, curves, |_, d| {
            all.extend_from_slice(d);
            Ok::<(), EvalError>(())
        })
        .await?;
        Ok(all)
    }

    /// Evaluates one curve into GPU buffers of [`CurvePoint`]s for the renderer: one buffer
    /// per chunk, consecutive chunks sharing their boundary point so that the tubes join.
    ///
    /// # Errors
    /// The tables cannot be built ([`Tables::new`]), the buffers would exceed
    /// [`MAX_POINT_BYTES`] ([`EvalError::PointMemory`]), or the device failed.
    pub fn points(
        &self,
        gpu: &Gpu,
        curve: &EvalCurve,
    ) -> Result<Vec<(Shared<wgpu::Buffer>, u32)>, EvalError> {
        let t = Tables::new(std::slice::from_ref(curve))?;
        let need = t.total * Output::Points.size();
        if need > MAX_POINT_BYTES {
            return Err(EvalError::PointMemory {
                samples: t.total,
                need,
            });
        }
        let chunk = Self::chunk_samples(gpu, Output::Points).max(2);
        let mut out = Vec::new();
        let mut cmds = Vec::new();
        let mut g0 = 0;
        loop {
            let g1 = (g0 + chunk).min(t.total);
            let buf = gpu.device().create_buffer(&wgpu::BufferDescriptor {
                label: Some("curve points"),
                size: (g1 - g0) * Output::Points.size(),
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            });
            cmds.push(self.dispatch(gpu, &t, Output::Points, g0, g1, &buf, 0));
            out.push((Shared::new(buf), (g1 - g0) as u32));
            if g1 >= t.total {
                break;
            }
            g0 = g1 - 1;
        }
        gpu.queue().submit(cmds);
        gpu.check("evaluating the curves on the GPU")?;
        Ok(out)
    }
}
