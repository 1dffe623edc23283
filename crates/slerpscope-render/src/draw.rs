//! What a picture contains, in world coordinates: the [`DrawList`] a scene is built into
//! and the renderer uploads, and where the points of each curve come from
//! ([`CurveSource`]: the CPU, a GPU buffer, or a [`GpuJob`] still to be evaluated).
//!
//! The scene model builds these and the renderer draws them; neither names the other.

use super::color::Color;
use super::gpu::Gpu;
use super::mesh::Mesh;
use crate::render_error::RenderError;
use crate::shaders::scene::CurvePoint;
use glam::{DVec3, Mat4, Vec3};
use slerpscope_core::{Method, Point, SamplePlan, Variant};
use std::sync::Arc;

/// A curve to be evaluated by the compute shader at paint time.
#[derive(Clone, Debug)]
pub struct GpuJob {
    pub keys: Vec<Point>,
    pub method: Method,
    pub variant: Variant,
    pub plan: SamplePlan,
    pub reference: DVec3,
    pub stereographic: bool,
    pub color: Color,
    /// A coarse CPU sampling of where the curve is drawn (for bounds and the camera).
    pub preview: Vec<Vec3>,
}

/// Where the points of a curve come from: the CPU, or a GPU buffer of [`CurvePoint`]s that a
/// compute shader wrote (drawn with no read-back).
#[derive(Clone, Debug)]
pub enum CurveSource {
    /// Points computed on the CPU, uploaded with the scene.
    Cpu(Vec<CurvePoint>),
    /// `count` points at `offset` of a buffer the compute shader wrote.
    Gpu {
        buffer: Arc<wgpu::Buffer>,
        offset: u64,
        count: u32,
    },
    /// A curve still to be evaluated by the compute shader when the scene is painted.
    Job(Box<GpuJob>),
}

impl CurveSource {
    /// The number of points of the curve (a job's: the samples of its plan).
    #[must_use]
    pub fn len(&self) -> usize {
        match self {
            CurveSource::Cpu(p) => p.len(),
            CurveSource::Gpu { count, .. } => *count as usize,
            CurveSource::Job(j) => j.plan.total(),
        }
    }

    /// Whether the curve has no points.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The exact shape of a surface of a [`DrawList`]: the quadric (or plane) its mesh samples,
/// with the patch drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SurfaceShape {
    /// The unit sphere S², `x² + y² + z² = 1`.
    Sphere,
    /// H₀², `−x² + y² + z² = −1`, the upper sheet `1 ≤ x ≤ height` (and the lower one with
    /// `lower`).
    Hyperbolic { height: f64, lower: bool },
    /// S₁², `−x² + y² + z² = 1`, `|x| ≤ height`.
    Lorentzian { height: f64 },
    /// The light cone `−x² + y² + z² = 0`, `|x| ≤ height`.
    LightCone { height: f64 },
    /// The square `center + u·s + v·t`, `|s|, |t| ≤ half`, grid lines every `step`.
    Plane {
        center: DVec3,
        u: DVec3,
        v: DVec3,
        half: f64,
        step: f64,
    },
}

/// Everything a picture contains, in world coordinates.
#[derive(Clone, Debug, Default)]
pub struct DrawList {
    /// Opaque lit meshes with vertex colours.
    pub meshes: Vec<Mesh>,
    /// Surfaces: colour with opacity, optional grid colour (with its opacity).
    pub surfaces: Vec<(Mesh, Color, Option<Color>)>,
    /// The analytic shape of each surface, in the order of `surfaces` (what the vector
    /// renderer, `svg.rs`, computes visibility and outlines from; the GPU draws the meshes).
    pub shapes: Vec<SurfaceShape>,
    /// Curves as lit tubes: points, radius, sides, a uniform colour (else per point).
    pub tubes: Vec<(CurveSource, f32, u32, Option<Color>)>,
    /// Curves as thin lines: points, uniform colour (else per point).
    pub lines: Vec<(CurveSource, Option<Color>)>,
    /// Meshes drawn with a model matrix that can change per frame (animated models).
    pub models: Vec<(Mesh, Mat4)>,
    /// Lights in world coordinates (direction towards the light, colour, intensity), at most
    /// three; empty: the default rig fixed to the camera (key, fill and rim light).
    pub lights: Vec<(Vec3, Color, f32)>,
}

impl DrawList {
    /// A bounding sphere (centre of the bounds, largest distance from it) of everything drawn
    /// from the CPU.
    #[must_use]
    pub fn bounding_sphere(&self) -> Option<(glam::DVec3, f64)> {
        let (lo, hi) = self.bounds()?;
        let c = 0.5 * (lo + hi);
        let mut r = 0.0f32;
        self.for_each_point(|p| r = r.max((p - c).length()));
        Some((c.as_dvec3(), r as f64))
    }

    /// Calls `f` with every point drawn from the CPU.
    pub fn for_each_point(&self, mut f: impl FnMut(Vec3)) {
        for m in self.meshes.iter().chain(self.surfaces.iter().map(|s| &s.0)) {
            for v in &m.vertices {
                f(Vec3::from(v.pos));
            }
        }
        for (m, t) in &self.models {
            for v in &m.vertices {
                f(t.transform_point3(Vec3::from(v.pos)));
            }
        }
        for src in self
            .tubes
            .iter()
            .map(|t| &t.0)
            .chain(self.lines.iter().map(|l| &l.0))
        {
            match src {
                CurveSource::Cpu(p) => {
                    for c in p {
                        f(Vec3::from_slice(&c.pos[..3]));
                    }
                }
                CurveSource::Job(j) => j.preview.iter().copied().for_each(&mut f),
                CurveSource::Gpu { .. } => {}
            }
        }
    }

    /// Checks that every curve drawn from the CPU fits one storage binding of the device
    /// (the renderer binds a curve's points whole).
    ///
    /// # Errors
    /// [`RenderError::CurveTooLong`]: a curve with more points than the device can bind,
    /// carrying both numbers.
    pub fn check_fits(&self, gpu: &Gpu) -> Result<(), RenderError> {
        let lim = gpu.device().limits();
        let bind = lim.max_storage_buffer_binding_size.min(lim.max_buffer_size);
        let max = bind / std::mem::size_of::<CurvePoint>() as u64;
        for src in self
            .tubes
            .iter()
            .map(|t| &t.0)
            .chain(self.lines.iter().map(|l| &l.0))
        {
            if let CurveSource::Cpu(p) = src {
                if p.len() as u64 > max {
                    return Err(RenderError::CurveTooLong {
                        points: p.len(),
                        max,
                    });
                }
            }
        }
        Ok(())
    }

    /// Bounds of everything drawn from the CPU.
    #[must_use]
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        let mut any = false;
        self.for_each_point(|p| {
            lo = lo.min(p);
            hi = hi.max(p);
            any = true;
        });
        any.then_some((lo, hi))
    }
}
