//! Curve evaluation in the WGSL compute shader `shaders/eval.wgsl`, and its CPU mirror.
//!
//! The CPU does, in f64, all the per-segment set-up (arcs, inner quadrangle points, signs,
//! the chart and Bézier spans of chapter 4) and, for every block of at most 64 samples, the
//! power `Z^k₀` of the De Moivre recurrence at the block's first sample. A GPU thread then
//! only multiplies that seed by `Z^(k−k₀)`, which it evaluates by a polynomial on
//! `|δ| ≤ 1/2` (blocks are shortened so that `(count−1)·step ≤ 1/2`). Squad's outer slerp,
//! whose end points change at every sample, uses polynomial `atan2`, `asinh`, `cos/sin` on
//! `|x| ≤ π/2` and `exp`. No WGSL built-in with a loose error bound is used, so the result is
//! the same on every backend.
//!
//! **Error bound** (f32 on the GPU against the f64 CPU result, measured by
//! `tests/gpu.rs` over every space, method and regime, degenerate keys and N up to 10⁶):
//! `|q_gpu − q_cpu|∞ ≤ 2e-6 · max(1, |q_cpu|∞)`.
//!
//! The functions below with the names of the shader's functions are its CPU mirror, in f32,
//! written in the same shape; `tests/gpu.rs` checks them against the GPU and against f64.

use super::gpu::Gpu;
use super::scene_shader::CurvePoint;
use bytemuck::{Pod, Zeroable};
use glam::{DVec3, Vec3, Vec4};
use slerpscope_core::{AnyCurve, Arc, Bezier, Chart, Coords, Regime, SamplePlan, Space};
use std::sync::Arc as Shared;
use wgpu::util::DeviceExt;

/// The WGSL source.
pub const SOURCE: &str = include_str!("../../../shaders/eval.wgsl");

/// Samples per block (the workgroup size).
pub const BLOCK: u32 = 64;

/// The largest `|δ| = (k − k₀)·step` a block may reach.
pub const MAX_DELTA: f64 = 0.5;

// ---------------------------------------------------------------------------------------
// Buffer layouts (the WGSL structs)

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ArcGpu {
    pub q0: [f32; 4],
    pub u: [f32; 4],
    /// x: regime (0 elliptic, 1 parabolic, 2 hyperbolic), y: step, z: 1/sin θ.
    pub p: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SegmentGpu {
    pub key: ArcGpu,
    pub inner: ArcGpu,
    /// x: samples n, y: segment index, z: curve index.
    pub info: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct CurveGpu {
    /// x: space, y: method, z: view, w: first span.
    pub kind: [u32; 4],
    /// x: spans, y: segments.
    pub spans: [u32; 4],
    pub reference: [f32; 4],
    pub color: [f32; 4],
    pub axis: [f32; 4],
    pub b0: [f32; 4],
    pub b1: [f32; 4],
    pub sigma: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct BlockGpu {
    pub seg: u32,
    pub k0: u32,
    pub count: u32,
    pub out: u32,
    pub seed_key: [f32; 2],
    pub seed_inner: [f32; 2],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SpanGpu {
    pub p01: [f32; 4],
    pub p23: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
struct ParamsGpu {
    nblocks: u32,
    out_base: u32,
    out_count: u32,
    pad: u32,
}

// ---------------------------------------------------------------------------------------
// The CPU mirror of the shader (f32, same names)

const PI: f32 = std::f32::consts::PI;
const HALF_PI: f32 = std::f32::consts::FRAC_PI_2;
const LN2: f32 = std::f32::consts::LN_2;

/// `c₀ + z(c₁ + z(c₂ + …))`: the nested polynomials of the shader, in the same order of
/// operations.
#[inline(always)]
fn horner(z: f32, c: &[f32]) -> f32 {
    let mut h = c[c.len() - 1];
    for &k in c[..c.len() - 1].iter().rev() {
        h = k + z * h;
    }
    h
}

/// `(cos x, sin x)` for `|x| ≤ π/2`.
pub fn cos_sin_poly(x: f32) -> (f32, f32) {
    const C: [f32; 9] = [
        1.0,
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40320.0,
        -1.0 / 3628800.0,
        1.0 / 479001600.0,
        -1.0 / 87178291200.0,
        1.0 / 20922789888000.0,
    ];
    const S: [f32; 9] = [
        1.0,
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362880.0,
        -1.0 / 39916800.0,
        1.0 / 6227020800.0,
        -1.0 / 1307674368000.0,
        1.0 / 355687428096000.0,
    ];
    let z = x * x;
    (horner(z, &C), x * horner(z, &S))
}

/// `e^x` by `x = k ln 2 + r`.
pub fn exp_poly(x: f32) -> f32 {
    const E: [f32; 11] = [
        1.0,
        1.0,
        1.0 / 2.0,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5040.0,
        1.0 / 40320.0,
        1.0 / 362880.0,
        1.0 / 3628800.0,
    ];
    let k = (x / LN2).round();
    let r = x - k * LN2;
    horner(r, &E) * 2f32.powi(k as i32)
}

/// `(cosh x, sinh x)`.
pub fn cosh_sinh(x: f32) -> (f32, f32) {
    const C: [f32; 7] = [
        1.0,
        1.0 / 2.0,
        1.0 / 24.0,
        1.0 / 720.0,
        1.0 / 40320.0,
        1.0 / 3628800.0,
        1.0 / 479001600.0,
    ];
    const S: [f32; 7] = [
        1.0,
        1.0 / 6.0,
        1.0 / 120.0,
        1.0 / 5040.0,
        1.0 / 362880.0,
        1.0 / 39916800.0,
        1.0 / 6227020800.0,
    ];
    if x.abs() < 0.5 {
        let z = x * x;
        return (horner(z, &C), x * horner(z, &S));
    }
    let e = exp_poly(x);
    let ei = 1.0 / e;
    (0.5 * (e + ei), 0.5 * (e - ei))
}

/// The generalised `(cos, sin)` of the regime.
pub fn gtrig(regime: f32, x: f32) -> (f32, f32) {
    if regime < 0.5 {
        cos_sin_poly(x)
    } else if regime < 1.5 {
        (1.0, x)
    } else {
        cosh_sinh(x)
    }
}

/// `(a + ιb)(c + ιd)` with `ι² = regime − 1`.
pub fn gmul(regime: f32, a: (f32, f32), b: (f32, f32)) -> (f32, f32) {
    let sq = regime - 1.0;
    (a.0 * b.0 + sq * a.1 * b.1, a.0 * b.1 + a.1 * b.0)
}

/// `atan t` for `t ∈ [0, 1]`.
pub fn atan_unit(t: f32) -> f32 {
    const A: [f32; 10] = [
        1.0,
        -1.0 / 3.0,
        1.0 / 5.0,
        -1.0 / 7.0,
        1.0 / 9.0,
        -1.0 / 11.0,
        1.0 / 13.0,
        -1.0 / 15.0,
        1.0 / 17.0,
        -1.0 / 19.0,
    ];
    let (w, base) = if t > 0.41421356 {
        ((t - 1.0) / (t + 1.0), std::f32::consts::FRAC_PI_4)
    } else {
        (t, 0.0)
    };
    base + w * horner(w * w, &A)
}

/// `atan2(y, x)` for `y ≥ 0`.
pub fn atan2_pos(y: f32, x: f32) -> f32 {
    if y == 0.0 && x >= 0.0 {
        return 0.0;
    }
    let ax = x.abs();
    let mut a = if y <= ax {
        atan_unit(y / ax)
    } else {
        HALF_PI - atan_unit(ax / y)
    };
    if x < 0.0 {
        a = PI - a;
    }
    a
}

/// `ln(1 + y)` for `y ≥ 0`.
pub fn log1p_pos(y: f32) -> f32 {
    let (s, e) = if y < 1.0 {
        (y / (2.0 + y), 0.0)
    } else {
        let m = 1.0 + y;
        let bits = m.to_bits();
        let ex = ((bits >> 23) & 0xff) as i32 - 127;
        let mut mm = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000); // in [1, 2)
        let mut e = ex as f32;
        if mm > std::f32::consts::SQRT_2 {
            mm *= 0.5;
            e += 1.0;
        }
        ((mm - 1.0) / (mm + 1.0), e)
    };
    const L: [f32; 9] = [
        1.0,
        1.0 / 3.0,
        1.0 / 5.0,
        1.0 / 7.0,
        1.0 / 9.0,
        1.0 / 11.0,
        1.0 / 13.0,
        1.0 / 15.0,
        1.0 / 17.0,
    ];
    e * LN2 + 2.0 * s * horner(s * s, &L)
}

/// `asinh x` for `x ≥ 0`.
pub fn asinh_pos(x: f32) -> f32 {
    log1p_pos(x + x * x / (1.0 + (1.0 + x * x).sqrt()))
}

/// The form of the space (`space` as in [`space_code`]).
pub fn form(space: u32, a: Vec4, b: Vec4) -> f32 {
    match space {
        0 | 1 => a.dot(b),
        2 => a.x * b.x + a.y * b.y - a.z * b.z - a.w * b.w,
        _ => -a.y * b.y + a.z * b.z + a.w * b.w,
    }
}

pub fn kappa(space: u32) -> f32 {
    if space == 3 {
        -1.0
    } else {
        1.0
    }
}

fn v4(a: [f32; 4]) -> Vec4 {
    Vec4::from_array(a)
}

/// Sample `q0 + dk` of an arc from its block seed.
pub fn arc_sample(arc: &ArcGpu, seed: (f32, f32), dk: u32) -> Vec4 {
    let z = gmul(arc.p[0], seed, gtrig(arc.p[0], dk as f32 * arc.p[1]));
    z.0 * v4(arc.q0) + (z.1 * arc.p[2]) * v4(arc.u)
}

/// Squad's outer slerp `slerp(a, b, τ)`.
pub fn outer_slerp(space: u32, a: Vec4, b: Vec4, tau: f32) -> Vec4 {
    let k = kappa(space);
    let c = form(space, a, b) / k;
    let u = b - c * a;
    let sq = k * form(space, u, u);
    let nu = sq.abs().sqrt();
    let (co, s1) = if sq > 0.0 {
        let th = atan2_pos(nu, c);
        (cos_sin_poly(tau * th), nu / (c * c + nu * nu).sqrt())
    } else if sq < 0.0 {
        let ph = asinh_pos(nu);
        (cosh_sinh(tau * ph), nu)
    } else {
        ((1.0, tau), 1.0)
    };
    if s1 == 0.0 {
        return a;
    }
    co.0 * a + (co.1 / s1) * u
}

/// A chapter-4 sample.
pub fn bezier_sample(curve: &CurveGpu, seg: &SegmentGpu, spans: &[SpanGpu], k: u32) -> Vec4 {
    let n = seg.info[0] as f32;
    let t = seg.info[1] as f32 + k as f32 / n;
    let ns = curve.spans[0];
    let uu = t / curve.spans[1] as f32 * ns as f32;
    let j = (uu.floor() as u32).min(ns - 1);
    let s = uu - j as f32;
    let sp = spans[(curve.kind[3] + j) as usize];
    let r = 1.0 - s;
    let p = |i: usize| {
        glam::Vec2::new(
            if i < 2 {
                sp.p01[2 * i]
            } else {
                sp.p23[2 * (i - 2)]
            },
            if i < 2 {
                sp.p01[2 * i + 1]
            } else {
                sp.p23[2 * (i - 2) + 1]
            },
        )
    };
    let v = r * r * r * p(0) + 3.0 * s * r * r * p(1) + 3.0 * s * s * r * p(2) + s * s * s * p(3);
    let rad = 1.0 + curve.sigma[0] * v.x * v.x + curve.sigma[1] * v.y * v.y;
    let q = Vec3::from_slice(&curve.b0[..3]) * v.x
        + Vec3::from_slice(&curve.b1[..3]) * v.y
        + Vec3::from_slice(&curve.axis[..3]) * rad.max(0.0).sqrt();
    Vec4::new(0.0, q.x, q.y, q.z)
}

/// The sample `k` of block `b` (`eval_sample` of the shader).
pub fn eval_sample(
    b: &BlockGpu,
    k: u32,
    segments: &[SegmentGpu],
    curves: &[CurveGpu],
    spans: &[SpanGpu],
) -> Vec4 {
    let seg = &segments[b.seg as usize];
    let curve = &curves[seg.info[2] as usize];
    let method = curve.kind[1];
    let dk = k - b.k0;
    if method == 2 {
        return bezier_sample(curve, seg, spans, k);
    }
    let mut q = arc_sample(&seg.key, (b.seed_key[0], b.seed_key[1]), dk);
    if method == 1 {
        let s = arc_sample(&seg.inner, (b.seed_inner[0], b.seed_inner[1]), dk);
        let h = k as f32 / seg.info[0] as f32;
        q = outer_slerp(curve.kind[0], q, s, 2.0 * h * (1.0 - h));
    }
    if curve.kind[0] == 1 || curve.kind[0] >= 3 {
        q.x = 0.0;
    }
    q
}

// ---------------------------------------------------------------------------------------
// Set-up on the CPU (f64)

/// The shader's code of a space.
pub fn space_code(s: Space) -> u32 {
    match s {
        Space::Quaternion => 0,
        Space::Sphere => 1,
        Space::Split => 2,
        Space::Hyperbolic => 3,
        Space::Lorentzian => 4,
    }
}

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
/// `tests/gpu.rs` checks the f32 bound `2e-6·max(1, |q|)`.
pub const GPU_MINKOWSKI_LIMIT: f64 = 10.5;

/// The same for squad, whose outer slerp amplifies the error of its inner ones, over its keys
/// and inner quadrangle points: cosh 1.5 ≈ 2.35. (Measured for MSquad on H₀² with keys up to
/// distance d: 5e-7 at d = 1, 3e-5 at 2, 0.1 at 4 — the error grows like e^{4d}.)
pub const GPU_MINKOWSKI_SQUAD_LIMIT: f64 = 2.4;

/// Why the GPU cannot evaluate `curve` within its stated bound, or `None` when it can: a curve
/// on `split`, `hyperbolic` or `lorentzian` whose keys (for squad also its inner quadrangle
/// points) lie beyond [`GPU_MINKOWSKI_LIMIT`] ([`GPU_MINKOWSKI_SQUAD_LIMIT`]). The renderer
/// draws such curves from the CPU; `sample --backend gpu` refuses them.
pub fn gpu_range_error(curve: &AnyCurve) -> Option<String> {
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
    (big > limit).then(|| {
        format!(
            "the GPU evaluates in f32 and keeps its error bound only for {space} curves of this kind whose points have coordinates up to {}; this curve reaches {}: evaluate it on the CPU backend",
            slerpscope_core::fmt_num(limit),
            slerpscope_core::fmt_num(big)
        )
    })
}

/// A curve to evaluate on the GPU.
pub struct EvalCurve<'a> {
    pub curve: &'a AnyCurve,
    pub plan: &'a SamplePlan,
    /// The reference point of a group space's trace (for [`Output::Points`]).
    pub reference: DVec3,
    pub stereographic: bool,
    /// Linear RGBA written into the points.
    pub color: [f32; 4],
}

/// The tables the shader reads, for a set of curves.
#[derive(Clone, Debug, Default)]
pub struct Tables {
    pub segments: Vec<SegmentGpu>,
    pub curves: Vec<CurveGpu>,
    pub spans: Vec<SpanGpu>,
    /// Per segment: its first output index, samples written (n, or n+1 on a curve's last
    /// segment), block limit and the arcs (for seeds).
    seg_out: Vec<(u64, u32, u32)>,
    seg_arcs: Vec<(Option<Arc>, Option<Arc>, usize)>,
    /// Total samples.
    pub total: u64,
    /// Per curve: first output index and sample count.
    pub curve_ranges: Vec<(u64, u64)>,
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
    pub fn new(curves: &[EvalCurve]) -> Result<Tables, String> {
        let mut t = Tables::default();
        for (ci, ec) in curves.iter().enumerate() {
            let space = ec.curve.space();
            if let Some(why) = gpu_range_error(ec.curve) {
                return Err(why);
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
                return Err(format!(
                    "the plan has {m} segments but the curve {}",
                    ec.curve.segment_count()
                ));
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

// ---------------------------------------------------------------------------------------
// The GPU side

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
    pub fn new(gpu: &Gpu) -> Evaluator {
        let module = gpu
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("eval.wgsl"),
                source: wgpu::ShaderSource::Wgsl(SOURCE.into()),
            });
        let make = |entry: &str| {
            gpu.device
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
    pub fn chunk_samples(gpu: &Gpu, out: Output) -> u64 {
        let lim = gpu.device.limits();
        let bind = lim.max_storage_buffer_binding_size.min(lim.max_buffer_size);
        // the block table of a chunk (32 bytes per block of ≥ 1 sample) must fit too
        (bind / out.size()).min(bind / 32).min(u32::MAX as u64 / 2)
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
        let device = &gpu.device;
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
    pub fn coords_chunked(
        &self,
        gpu: &Gpu,
        curves: &[EvalCurve],
        mut sink: impl FnMut(u64, &[[f32; 4]]) -> Result<(), String>,
    ) -> Result<(), String> {
        let t = Tables::new(curves)?;
        let chunk = Self::chunk_samples(gpu, Output::Coords).max(1);
        let cap = chunk.min(t.total.max(1));
        let out = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("coords"),
            size: cap * 16,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let staging = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("coords readback"),
            size: cap * 16,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut g0 = 0;
        while g0 < t.total {
            let g1 = (g0 + chunk).min(t.total);
            let cmd = self.dispatch(gpu, &t, Output::Coords, g0, g1, &out, 0);
            let mut enc = gpu.device.create_command_encoder(&Default::default());
            enc.copy_buffer_to_buffer(&out, 0, &staging, 0, (g1 - g0) * 16);
            let idx = gpu.queue.submit([cmd, enc.finish()]);
            let slice = staging.slice(..(g1 - g0) * 16);
            let (tx, rx) = std::sync::mpsc::channel();
            slice.map_async(wgpu::MapMode::Read, move |r| {
                let _ = tx.send(r);
            });
            let _ = gpu.device.poll(wgpu::PollType::Wait {
                submission_index: Some(idx),
                timeout: None,
            });
            rx.recv()
                .map_err(|e| e.to_string())?
                .map_err(|e| format!("reading back the GPU samples failed: {e}"))?;
            gpu.check("evaluating the curves on the GPU")?;
            let res = {
                let view = slice
                    .get_mapped_range()
                    .map_err(|e| format!("reading back the GPU samples failed: {e}"))?;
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
    pub fn coords(&self, gpu: &Gpu, curves: &[EvalCurve]) -> Result<Vec<[f32; 4]>, String> {
        let mut all = Vec::new();
        self.coords_chunked(gpu, curves, |_, d| {
            all.extend_from_slice(d);
            Ok(())
        })?;
        Ok(all)
    }

    /// Evaluates one curve into GPU buffers of [`CurvePoint`]s for the renderer: one buffer
    /// per chunk, consecutive chunks sharing their boundary point so that the tubes join.
    /// Errors when the buffers would exceed [`MAX_POINT_BYTES`].
    pub fn points(
        &self,
        gpu: &Gpu,
        curve: &EvalCurve,
    ) -> Result<Vec<(Shared<wgpu::Buffer>, u32)>, String> {
        let t = Tables::new(std::slice::from_ref(curve))?;
        let need = t.total * Output::Points.size();
        if need > MAX_POINT_BYTES {
            return Err(format!(
                "drawing {} GPU samples needs {} MiB of GPU memory; at most {} MiB are allowed (use fewer samples)",
                t.total,
                need >> 20,
                MAX_POINT_BYTES >> 20
            ));
        }
        let chunk = Self::chunk_samples(gpu, Output::Points).max(2);
        let mut out = Vec::new();
        let mut cmds = Vec::new();
        let mut g0 = 0;
        loop {
            let g1 = (g0 + chunk).min(t.total);
            let buf = gpu.device.create_buffer(&wgpu::BufferDescriptor {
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
        gpu.queue.submit(cmds);
        gpu.check("evaluating the curves on the GPU")?;
        Ok(out)
    }
}

#[cfg(test)]
mod layout_tests {
    use super::*;
    use std::mem::{offset_of, size_of};

    /// The WGSL struct `name` as naga lays it out: its members' names and offsets, and its size.
    fn wgsl_layout(module: &naga::Module, name: &str) -> (Vec<(String, u32)>, u32) {
        let (_, ty) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("eval.wgsl has no struct {name}"));
        match &ty.inner {
            naga::TypeInner::Struct { members, span } => (
                members
                    .iter()
                    .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
                    .collect(),
                *span,
            ),
            other => panic!("{name} is not a struct: {other:?}"),
        }
    }

    /// Every buffer layout of `shaders/eval.wgsl` against its Rust mirror, member by member:
    /// same names in the same order, same offsets, same size.
    #[test]
    fn buffer_layouts_match_the_wgsl_structs() {
        let module = naga::front::wgsl::parse_str(SOURCE).expect("eval.wgsl parses");
        macro_rules! check {
            ($wgsl:literal, $rust:ty, [$($field:ident),*]) => {{
                let (members, span) = wgsl_layout(&module, $wgsl);
                let rust: Vec<(String, u32)> =
                    vec![$((stringify!($field).to_string(), offset_of!($rust, $field) as u32)),*];
                assert_eq!(members, rust, "{} vs {}", $wgsl, stringify!($rust));
                assert_eq!(span as usize, size_of::<$rust>(), "size of {}", $wgsl);
            }};
        }
        check!("ArcGpu", ArcGpu, [q0, u, p]);
        check!("SegmentGpu", SegmentGpu, [key, inner, info]);
        check!(
            "CurveGpu",
            CurveGpu,
            [kind, spans, reference, color, axis, b0, b1, sigma]
        );
        check!(
            "Block",
            BlockGpu,
            [seg, k0, count, out, seed_key, seed_inner]
        );
        check!("Span", SpanGpu, [p01, p23]);
        check!("Params", ParamsGpu, [nblocks, out_base, out_count, pad]);
        check!("CurvePoint", CurvePoint, [pos, nref, color]);
    }
}
