//! The f64 set-up of the GPU evaluation: from curves and their sample plans, the tables that
//! `shaders/eval.wgsl` reads (one [`SegmentGpu`] per segment, one [`CurveGpu`] per curve, the
//! Bézier spans of chapter-4 curves) and, for any range of output samples, the blocks of at
//! most [`BLOCK`] samples with the seeds `Z^k₀` of their De Moivre recurrences.
//!
//! Per segment the arc's `q₀`, `u`, step angle `θ/n` and `1/sin θ` are rounded to f32 once; a
//! block is shortened so that its last sample lies within [`MAX_DELTA`] of its seed.

use crate::shaders::eval::{
    eval_sample, space_code, ArcGpu, BlockGpu, CurveGpu, SegmentGpu, SpanGpu, BLOCK, MAX_DELTA,
};
use glam::DVec3;
use slerpscope_core::{
    fmt_num, AnyCurve, Arc, Bezier, Chart, Coords, Curve, Regime, SamplePlan, Space,
};

fn f4(c: &Coords) -> [f32; 4] {
    c.map(|v| v as f32)
}

fn pack_arc(arc: &Arc, n: usize) -> ArcGpu {
    let s1 = arc.sin_angle();
    ArcGpu {
        q0: f4(&arc.q0()),
        u: f4(&arc.u()),
        p: [
            arc.regime().code() as f32,
            (arc.angle() / n as f64) as f32,
            (1.0 / s1) as f32,
            0.0,
        ],
    }
}

fn seed(arc: &Arc, n: usize, k0: u32) -> [f32; 2] {
    let (c, s) = arc.regime().trig(k0 as f64 * arc.angle() / n as f64);
    [c as f32, s as f32]
}

/// How many samples a block of `arc` sampled `n` times may hold.
fn block_limit(arc: &Arc, n: usize) -> u32 {
    if arc.regime() == Regime::Parabolic {
        return BLOCK;
    }
    let step = arc.angle() / n as f64;
    if step <= 0.0 {
        BLOCK
    } else {
        ((MAX_DELTA / step).floor() as u64 + 1).min(BLOCK as u64) as u32
    }
}

/// What a curve is made of, for the GPU.
enum Parts<'a> {
    Slerp(&'a [Arc]),
    Squad(&'a [Arc], &'a [Arc]),
    Bezier(&'a Bezier),
}

fn parts(curve: &AnyCurve) -> Parts<'_> {
    match curve {
        AnyCurve::Slerp(c) => Parts::Slerp(c.arcs()),
        AnyCurve::Squad(c) => Parts::Squad(c.key_arcs(), c.inner_arcs()),
        AnyCurve::Bezier(c) => Parts::Bezier(c),
    }
}

/// The largest coordinate, in absolute value, of the keys of a Minkowski slerp or chapter-4
/// curve that the GPU evaluates: cosh 3 ≈ 10.07 is distance 3 from the origin of H₀², as far as
/// `tests/it/gpu.rs` checks the f32 bound `2e-6·max(1, |q|)`.
pub const GPU_MINKOWSKI_LIMIT: f64 = 10.5;

/// The same for squad, whose outer slerp amplifies the error of its inner ones, over its keys
/// and inner quadrangle points: cosh 1.5 ≈ 2.35. (Measured for MSquad on H₀² with keys up to
/// distance d: 5e-7 at d = 1, 3e-5 at 2, 0.1 at 4 — the error grows like e^{4d}.)
pub const GPU_MINKOWSKI_SQUAD_LIMIT: f64 = 2.4;

/// Why the tables of a set of curves could not be built.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// A curve beyond the range of the f32 error bound.
    #[error(transparent)]
    Range(#[from] RangeError),
    /// A sample plan with `plan` segments for a curve of `curve` segments.
    #[error("the plan has {plan} segments but the curve {curve}")]
    PlanMismatch { plan: usize, curve: usize },
}

/// A curve beyond the range where the GPU keeps its f32 error bound: its space, the limit on
/// the coordinates of its points ([`GPU_MINKOWSKI_LIMIT`] or [`GPU_MINKOWSKI_SQUAD_LIMIT`])
/// and the largest coordinate it reaches.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error(
    "the GPU evaluates in f32 and keeps its error bound only for {space} curves of this kind whose points have coordinates up to {}; this curve reaches {}: evaluate it on the CPU backend",
    fmt_num(*.limit),
    fmt_num(*.reached)
)]
pub struct RangeError {
    pub space: Space,
    pub limit: f64,
    pub reached: f64,
}

/// Why the GPU cannot evaluate `curve` within its stated bound, or `None` when it can: a curve
/// on `split`, `hyperbolic` or `lorentzian` whose keys (for squad also its inner quadrangle
/// points) lie beyond [`GPU_MINKOWSKI_LIMIT`] ([`GPU_MINKOWSKI_SQUAD_LIMIT`]). The renderer
/// draws such curves from the CPU; `sample --backend gpu` refuses them.
pub fn gpu_range_error(curve: &AnyCurve) -> Option<RangeError> {
    let space = curve.space();
    if !space.is_minkowski() {
        return None;
    }
    let mut big = curve
        .keys()
        .iter()
        .flat_map(|k| k.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let limit = if let Parts::Squad(_, inner) = parts(curve) {
        for a in inner {
            big = a
                .q0()
                .iter()
                .chain(&a.q1())
                .fold(big, |m, v| m.max(v.abs()));
        }
        GPU_MINKOWSKI_SQUAD_LIMIT
    } else {
        GPU_MINKOWSKI_LIMIT
    };
    (big > limit).then_some(RangeError {
        space,
        limit,
        reached: big,
    })
}

/// A curve to evaluate on the GPU.
pub struct EvalCurve<'a> {
    pub curve: &'a AnyCurve,
    pub plan: &'a SamplePlan,
    /// The reference point of a group space's trace (for [`Output::Points`](crate::eval::Output::Points)).
    pub reference: DVec3,
    pub stereographic: bool,
    /// Linear RGBA written into the points.
    pub color: [f32; 4],
}

/// The tables the shader reads, for a set of curves.
#[derive(Clone, Debug, Default)]
pub struct Tables {
    pub(crate) segments: Vec<SegmentGpu>,
    pub(crate) curves: Vec<CurveGpu>,
    pub(crate) spans: Vec<SpanGpu>,
    /// Per segment: its first output index, samples written (n, or n+1 on a curve's last
    /// segment), block limit and the arcs (for seeds).
    seg_out: Vec<(u64, u32, u32)>,
    seg_arcs: Vec<(Option<Arc>, Option<Arc>, usize)>,
    /// Total samples.
    pub total: u64,
    /// Per curve: first output index and sample count.
    curve_ranges: Vec<(u64, u64)>,
}

fn chart_gpu(c: &mut CurveGpu, chart: Chart) {
    let (b0, b1) = chart.plane_basis();
    let axis = chart.axis();
    let sig = match chart {
        Chart::Hyperbolic => [1.0, 1.0],
        Chart::Sphere { .. } => [-1.0, -1.0],
        Chart::Lorentzian { .. } => [1.0, -1.0],
    };
    c.axis = [axis.x as f32, axis.y as f32, axis.z as f32, 0.0];
    c.b0 = [b0.x as f32, b0.y as f32, b0.z as f32, 0.0];
    c.b1 = [b1.x as f32, b1.y as f32, b1.z as f32, 0.0];
    c.sigma = [sig[0], sig[1], 0.0, 0.0];
}

/// The Bézier form of each span of the chapter-4 spline (exact for cubics: from its values at
/// 0, 1/3, 2/3, 1 of the span).
fn bezier_spans(b: &Bezier) -> Vec<SpanGpu> {
    let sp = b.spline();
    let ns = sp.spans();
    (0..ns)
        .map(|j| {
            let u = |f: f64| sp.eval((j as f64 + f) / ns as f64);
            let (p0, b1, b2, p3) = (u(0.0), u(1.0 / 3.0), u(2.0 / 3.0), u(1.0));
            let mut p1 = [0.0; 2];
            let mut p2 = [0.0; 2];
            for k in 0..2 {
                let r1 = 27.0 * b1[k] - 8.0 * p0[k] - p3[k];
                let r2 = 27.0 * b2[k] - p0[k] - 8.0 * p3[k];
                p1[k] = (2.0 * r1 - r2) / 18.0;
                p2[k] = (2.0 * r2 - r1) / 18.0;
            }
            SpanGpu {
                p01: [p0[0] as f32, p0[1] as f32, p1[0] as f32, p1[1] as f32],
                p23: [p2[0] as f32, p2[1] as f32, p3[0] as f32, p3[1] as f32],
            }
        })
        .collect()
}

impl Tables {
    /// Builds the tables for `curves`.
    ///
    /// # Errors
    /// A curve beyond the GPU's range ([`TableError::Range`], see [`gpu_range_error`]), or a
    /// plan whose segments are not the curve's ([`TableError::PlanMismatch`]).
    pub fn new(curves: &[EvalCurve]) -> Result<Tables, TableError> {
        let mut t = Tables::default();
        for (ci, ec) in curves.iter().enumerate() {
            let space = ec.curve.space();
            if let Some(why) = gpu_range_error(ec.curve) {
                return Err(TableError::Range(why));
            }
            let p = parts(ec.curve);
            let method = match p {
                Parts::Slerp(_) => 0,
                Parts::Squad(..) => 1,
                Parts::Bezier(_) => 2,
            };
            let mut cg = CurveGpu {
                kind: [
                    space_code(space),
                    method,
                    ec.stereographic as u32,
                    t.spans.len() as u32,
                ],
                spans: [0, ec.curve.segment_count() as u32, 0, 0],
                reference: [
                    ec.reference.x as f32,
                    ec.reference.y as f32,
                    ec.reference.z as f32,
                    0.0,
                ],
                color: ec.color,
                ..Default::default()
            };
            if let Parts::Bezier(b) = p {
                let spans = bezier_spans(b);
                cg.spans[0] = spans.len() as u32;
                t.spans.extend(spans);
                chart_gpu(&mut cg, b.chart());
            }
            t.curves.push(cg);
            let start = t.total;
            let m = ec.plan.counts().len();
            if m != ec.curve.segment_count() {
                return Err(TableError::PlanMismatch {
                    plan: m,
                    curve: ec.curve.segment_count(),
                });
            }
            for (i, &n) in ec.plan.counts().iter().enumerate() {
                let written = if i + 1 == m { n + 1 } else { n };
                let (key, inner) = match p {
                    Parts::Slerp(a) => (Some(a[i]), None),
                    Parts::Squad(a, b) => (Some(a[i]), Some(b[i])),
                    Parts::Bezier(_) => (None, None),
                };
                let limit = key
                    .map_or(BLOCK, |a| block_limit(&a, n))
                    .min(inner.map_or(BLOCK, |a| block_limit(&a, n)));
                t.segments.push(SegmentGpu {
                    key: key.map_or_else(ArcGpu::default, |a| pack_arc(&a, n)),
                    inner: inner.map_or_else(ArcGpu::default, |a| pack_arc(&a, n)),
                    info: [n as u32, i as u32, ci as u32, 0],
                });
                t.seg_out.push((t.total, written as u32, limit));
                t.seg_arcs.push((key, inner, n));
                t.total += written as u64;
            }
            t.curve_ranges.push((start, t.total - start));
        }
        Ok(t)
    }

    /// One [`SegmentGpu`] per segment of every curve, in order.
    pub fn segments(&self) -> &[SegmentGpu] {
        &self.segments
    }

    /// One [`CurveGpu`] per curve.
    pub fn curves(&self) -> &[CurveGpu] {
        &self.curves
    }

    /// The Bézier spans of the chapter-4 curves (a curve's first is `CurveGpu.kind[3]`).
    pub fn spans(&self) -> &[SpanGpu] {
        &self.spans
    }

    /// Per curve: the output index of its first sample and its number of samples.
    pub fn curve_ranges(&self) -> &[(u64, u64)] {
        &self.curve_ranges
    }

    /// The blocks that cover output samples `[g0, g1)`.
    pub fn blocks(&self, g0: u64, g1: u64) -> Vec<BlockGpu> {
        let mut out = Vec::new();
        for (si, &(first, written, limit)) in self.seg_out.iter().enumerate() {
            let (lo, hi) = (first.max(g0), (first + written as u64).min(g1));
            if lo >= hi {
                continue;
            }
            let (key, inner, n) = &self.seg_arcs[si];
            let mut k = (lo - first) as u32;
            let kend = (hi - first) as u32;
            while k < kend {
                let count = limit.min(kend - k);
                out.push(BlockGpu {
                    seg: si as u32,
                    k0: k,
                    count,
                    out: (first + k as u64) as u32,
                    seed_key: key.as_ref().map_or([1.0, 0.0], |a| seed(a, *n, k)),
                    seed_inner: inner.as_ref().map_or([1.0, 0.0], |a| seed(a, *n, k)),
                });
                k += count;
            }
        }
        out
    }

    /// Evaluates output samples `[g0, g1)` with the CPU mirror (f32).
    pub fn mirror(&self, g0: u64, g1: u64) -> Vec<[f32; 4]> {
        let mut out = vec![[0.0; 4]; (g1 - g0) as usize];
        for b in self.blocks(g0, g1) {
            for l in 0..b.count {
                out[(b.out as u64 + l as u64 - g0) as usize] =
                    eval_sample(&b, b.k0 + l, &self.segments, &self.curves, &self.spans).to_array();
            }
        }
        out
    }
}
