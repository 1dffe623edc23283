//! The CPU mirror of `shaders/eval.wgsl`, the compute kernel that evaluates curves: its
//! buffer layouts, the codes it reads, and its functions in f32, with the shader's names and in
//! the same shape (`tests/it/gpu.rs` checks them against the GPU and against f64).
//!
//! The CPU does, in f64, all the per-segment set-up (arcs, inner quadrangle points, signs,
//! the chart and Bézier spans of chapter 4) and, for every block of at most [`BLOCK`] samples,
//! each arc's point `P = q(x₀)` at the block's first sample and its unit tangent `T = dq/dx`
//! there, in the bases of the core that do not cancel ([`Tables`](crate::eval::Tables)). A GPU
//! thread forms `q(x₀ + δ) = C(δ) P + S(δ) T` with `(C, S)` the generalised cosine and sine of
//! the regime, by polynomials on `|δ| ≤ 1/2` (blocks are shortened so that
//! `(count−1)·step ≤ 1/2`, [`MAX_DELTA`]): two terms no larger than the sample, at any
//! distance from the origin — the segment's `q₀, u` basis would cancel by `e^{2r}` at distance
//! `r`. Squad's outer slerp, whose end points change at every sample, uses polynomial `atan2`,
//! `asinh`, `cos/sin` on `|x| ≤ π/2` and `exp`; on the Minkowski spaces it takes its cosine
//! `⟨q, s⟩/κ` from the block's Gram matrix of `(P, T)` against the inner arc's `(P′, T′)`
//! ([`outer_slerp_far`]), since from the f32 ends it would carry an error of `ε·|q|²`. No WGSL
//! built-in with a loose error bound is used, so the result is the same on every backend. The
//! polynomials' coefficients are the core's tables ([`slerpscope_core::poly`]); a test here
//! checks the shader's literals against them.
//!
//! **Error bound** (f32 on the GPU against the f64 CPU result, measured by `tests/it/gpu.rs`
//! over every space, method and regime, degenerate keys, keys up to distance 8 from the
//! origin and N up to 10⁶): `|q_gpu − q_cpu|∞ ≤ 2e-6 · max(1, |q_cpu|∞)` wherever the GPU
//! answers; where the a-priori estimate [`gpu_estimate`](crate::eval::gpu_estimate) exceeds
//! it, the tables are refused ([`RangeError`](crate::eval::RangeError)).

use bytemuck::{Pod, Zeroable};
use glam::{DVec3, Vec3, Vec4, Vec4Swizzles};
use slerpscope_core::poly;
use slerpscope_core::{Coords, Quaternion, Space, SplitQuaternion};

/// The WGSL source.
pub const SOURCE: &str = include_str!("../../shaders/eval.wgsl");

/// Samples per block (the workgroup size).
pub const BLOCK: u32 = 64;

/// The largest `|δ| = (k − k₀)·step` a block may reach.
pub const MAX_DELTA: f64 = 0.5;

// ---------------------------------------------------------------------------------------
// Buffer layouts (the WGSL structs)

/// `struct ArcGpu`: what a segment's arc shares over its blocks, its regime and step.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ArcGpu {
    /// x: regime ([`Regime::code`](slerpscope_core::Regime::code): 0 elliptic, 1 parabolic,
    /// 2 hyperbolic), y: step `θ/n` (`1/n` parabolic), z, w: unused.
    pub p: [f32; 4],
}

/// `struct SegmentGpu`: a segment, its key arc and (squad) the arc of its inner quadrangle
/// points.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SegmentGpu {
    pub key: ArcGpu,
    pub inner: ArcGpu,
    /// x: samples n, y: segment index, z: curve index.
    pub info: [u32; 4],
}

/// `struct CurveGpu`: what is shared by a curve's segments (space, method, view, colour, the
/// chapter-4 chart).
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

/// `struct Block`: at most [`BLOCK`] samples of one segment, from each arc's point `P = q(k₀)`
/// at the block's first sample and its unit tangent `T = dq/dx` there (f64, rounded once): the
/// sample `k` is `C(δ) P + S(δ) T`, `δ = (k − k₀)·θ/n`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct BlockGpu {
    pub seg: u32,
    pub k0: u32,
    pub count: u32,
    pub out: u32,
    pub key_p: [f32; 4],
    pub key_t: [f32; 4],
    /// Squad: the arc of the inner quadrangle points.
    pub inner_p: [f32; 4],
    pub inner_t: [f32; 4],
    /// Squad on the Minkowski spaces: `⟨P,P′⟩/κ, ⟨P,T′⟩/κ, ⟨T,P′⟩/κ, ⟨T,T′⟩/κ` of the key
    /// arc's `(P, T)` and the inner arc's `(P′, T′)`, from which the outer slerp's cosine is
    /// formed (0 elsewhere).
    pub gram: [f32; 4],
}

/// `struct Span`: the Bézier control points of one span of a chapter-4 spline in its chart.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SpanGpu {
    pub p01: [f32; 4],
    pub p23: [f32; 4],
}

/// `struct Params` (the uniform): the blocks and the output range of one dispatch.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub(crate) struct ParamsGpu {
    pub(crate) nblocks: u32,
    pub(crate) out_base: u32,
    pub(crate) out_count: u32,
    pub(crate) pad: u32,
}

// ---------------------------------------------------------------------------------------
// The functions of the shader (f32, same names)

const PI: f32 = std::f32::consts::PI;
const HALF_PI: f32 = std::f32::consts::FRAC_PI_2;
const LN2: f32 = std::f32::consts::LN_2;

/// How many terms of each table of [`slerpscope_core::poly`] the shader's polynomials use.
struct Terms {
    cos: usize,
    sin: usize,
    exp: usize,
    cosh: usize,
    sinh: usize,
    atan: usize,
    atanh: usize,
}

/// The terms of `cos_sin_poly`, `exp_poly`, `cosh_sinh`, `atan_unit` and `log1p_pos`.
const TERMS: Terms = Terms {
    cos: 9,
    sin: 9,
    exp: 11,
    cosh: 7,
    sinh: 7,
    atan: 10,
    atanh: 9,
};

/// The first `N` coefficients of a table of [`slerpscope_core::poly`], rounded to f32 as the
/// shader's literals are (naga evaluates `1.0 / 24.0` in f64 and rounds the quotient).
const fn f32s<const N: usize>(c: &[f64]) -> [f32; N] {
    let mut out = [0.0; N];
    let mut i = 0;
    while i < N {
        out[i] = c[i] as f32;
        i += 1;
    }
    out
}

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
pub(crate) fn cos_sin_poly(x: f32) -> (f32, f32) {
    const C: [f32; TERMS.cos] = f32s(&poly::COS);
    const S: [f32; TERMS.sin] = f32s(&poly::SIN);
    let z = x * x;
    (horner(z, &C), x * horner(z, &S))
}

/// `e^x` by `x = k ln 2 + r`.
pub(crate) fn exp_poly(x: f32) -> f32 {
    const E: [f32; TERMS.exp] = f32s(&poly::EXP);
    let k = (x / LN2).round();
    let r = x - k * LN2;
    horner(r, &E) * 2f32.powi(k as i32)
}

/// `(cosh x, sinh x)`.
pub(crate) fn cosh_sinh(x: f32) -> (f32, f32) {
    const C: [f32; TERMS.cosh] = f32s(&poly::COSH);
    const S: [f32; TERMS.sinh] = f32s(&poly::SINH);
    if x.abs() < 0.5 {
        let z = x * x;
        return (horner(z, &C), x * horner(z, &S));
    }
    let e = exp_poly(x);
    let ei = 1.0 / e;
    (0.5 * (e + ei), 0.5 * (e - ei))
}

/// The generalised `(cos, sin)` of the regime.
#[must_use]
pub fn gtrig(regime: f32, x: f32) -> (f32, f32) {
    if regime < 0.5 {
        cos_sin_poly(x)
    } else if regime < 1.5 {
        (1.0, x)
    } else {
        cosh_sinh(x)
    }
}

/// `atan t` for `t ∈ [0, 1]`.
pub(crate) fn atan_unit(t: f32) -> f32 {
    const A: [f32; TERMS.atan] = f32s(&poly::ATAN);
    let (w, base) = if t > 0.41421356 {
        ((t - 1.0) / (t + 1.0), std::f32::consts::FRAC_PI_4)
    } else {
        (t, 0.0)
    };
    base + w * horner(w * w, &A)
}

/// `atan2(y, x)` for `y ≥ 0`.
pub(crate) fn atan2_pos(y: f32, x: f32) -> f32 {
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
pub(crate) fn log1p_pos(y: f32) -> f32 {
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
    const L: [f32; TERMS.atanh] = f32s(&poly::ATANH);
    e * LN2 + 2.0 * s * horner(s * s, &L)
}

/// `asinh x` for `x ≥ 0`.
pub(crate) fn asinh_pos(x: f32) -> f32 {
    log1p_pos(x + x * x / (1.0 + (1.0 + x * x).sqrt()))
}

/// The form of the space (`space` as in [`space_code`]).
#[must_use]
pub fn form(space: u32, a: Vec4, b: Vec4) -> f32 {
    match space {
        0 | 1 => a.dot(b),
        2 => a.x * b.x + a.y * b.y - a.z * b.z - a.w * b.w,
        _ => -a.y * b.y + a.z * b.z + a.w * b.w,
    }
}

/// `κ` of the space: −1 on H₀², else 1.
#[must_use]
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

/// `(C(δ), S(δ))` of an arc at `δ = dk·θ/n` from its block's first sample.
#[must_use]
pub fn arc_trig(arc: &ArcGpu, dk: u32) -> (f32, f32) {
    gtrig(arc.p[0], dk as f32 * arc.p[1])
}

/// The sample `C(δ) P + S(δ) T` of an arc from its block's point and unit tangent.
#[must_use]
pub fn arc_point(z: (f32, f32), p: [f32; 4], t: [f32; 4]) -> Vec4 {
    z.0 * v4(p) + z.1 * v4(t)
}

/// Squad's outer slerp `slerp(a, b, τ)`.
#[must_use]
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

/// Squad's outer slerp on the Minkowski spaces from its cosine `c = ⟨a, b⟩/κ`:
/// `(S((1−τ)α) a + S(τα) b)/S(α)`, `α = acosh c` or `acos c`, `(1−τ) a + τ b` at `c = 1`.
#[must_use]
pub fn outer_slerp_far(a: Vec4, b: Vec4, c: f32, tau: f32) -> Vec4 {
    let x = c - 1.0;
    let nu = (x * (x + 2.0)).abs().sqrt();
    let (mut wa, mut wb) = (1.0 - tau, tau);
    if x > 0.0 {
        let ph = log1p_pos(x + nu);
        wa = cosh_sinh((1.0 - tau) * ph).1 / nu;
        wb = cosh_sinh(tau * ph).1 / nu;
    } else if x < 0.0 && x > -2.0 {
        let th = atan2_pos(nu, c);
        let mut y = (1.0 - tau) * th;
        if y > HALF_PI {
            y = PI - y;
        }
        wa = cos_sin_poly(y).1 / nu;
        wb = cos_sin_poly(tau * th).1 / nu;
    }
    wa * a + wb * b
}

/// A chapter-4 sample.
#[must_use]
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
#[must_use]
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
    let zk = arc_trig(&seg.key, dk);
    let mut q = arc_point(zk, b.key_p, b.key_t);
    if method == 1 {
        let zi = arc_trig(&seg.inner, dk);
        let s = arc_point(zi, b.inner_p, b.inner_t);
        let h = k as f32 / seg.info[0] as f32;
        let tau = 2.0 * h * (1.0 - h);
        if curve.kind[0] <= 1 {
            q = outer_slerp(curve.kind[0], q, s, tau);
        } else {
            let g = b.gram;
            let c = zk.0 * (zi.0 * g[0] + zi.1 * g[1]) + zk.1 * (zi.0 * g[2] + zi.1 * g[3]);
            q = outer_slerp_far(q, s, c, tau);
        }
    }
    if curve.kind[0] == 1 || curve.kind[0] >= 3 {
        q.x = 0.0;
    }
    q
}

// ---------------------------------------------------------------------------------------
// The codes the shader reads, and where a sample is drawn

/// The shader's code of a space (`CurveGpu.kind.x`).
#[must_use]
pub fn space_code(s: Space) -> u32 {
    match s {
        Space::Quaternion => 0,
        Space::Sphere => 1,
        Space::Split => 2,
        Space::Hyperbolic => 3,
        Space::Lorentzian => 4,
    }
}

fn hamilton(a: Vec4, b: Vec4) -> Vec4 {
    let (va, vb) = (a.yzw(), b.yzw());
    let v = a.x * vb + b.x * va + va.cross(vb);
    Vec4::new(a.x * b.x - va.dot(vb), v.x, v.y, v.z)
}

fn split_mul(a: Vec4, b: Vec4) -> Vec4 {
    let (va, vb) = (a.yzw(), b.yzw());
    let ld = -va.x * vb.x + va.y * vb.y + va.z * vb.z;
    let lc = Vec3::new(
        -(va.y * vb.z - va.z * vb.y),
        va.z * vb.x - va.x * vb.z,
        va.x * vb.y - va.y * vb.x,
    );
    let v = a.x * vb + b.x * va + lc;
    Vec4::new(a.x * b.x + ld, v.x, v.y, v.z)
}

fn conj(q: Vec4) -> Vec4 {
    Vec4::new(q.x, -q.y, -q.z, -q.w)
}

/// The shader's `position`: where the sample `q` of `curve` is drawn, in f32 ([`position_of`]
/// in f64).
#[must_use]
pub fn position(curve: &CurveGpu, q: Vec4) -> Vec3 {
    let space = curve.kind[0];
    let r = curve.reference;
    let v = Vec4::new(0.0, r[0], r[1], r[2]);
    if space == 0 {
        if curve.kind[2] == 1 {
            return q.yzw() / (1.0 + q.x).max(1e-9);
        }
        return hamilton(hamilton(q, v), conj(q)).yzw() / q.dot(q);
    }
    if space == 2 {
        let n = q.x * q.x + q.y * q.y - q.z * q.z - q.w * q.w;
        return split_mul(split_mul(q, v), conj(q)).yzw() / n;
    }
    q.yzw()
}

/// The shader's `surface_normal`: the tube frame's reference at `p`, the Euclidean normal of
/// the surface the point lies on.
#[must_use]
pub fn surface_normal(curve: &CurveGpu, p: Vec3) -> Vec3 {
    if curve.kind[0] >= 2 {
        Vec3::new(-p.x, p.y, p.z)
    } else {
        p
    }
}

/// Where a point `q` of a curve is drawn, in f64: the shader's `position`. Points of the
/// surfaces as they are (`q.yzw`); rotations as the trace `q v q⁻¹` of the reference point `v`
/// (`q v q̄ / |q|²` on S³, the split conjugation `q v q̄ / n(q)` on the split quaternions), or
/// stereographically from −1 (`q.yzw / (1 + q.w)`, S³ → R³).
#[must_use]
pub fn position_of(space: Space, q: &Coords, reference: DVec3, stereographic: bool) -> DVec3 {
    match space {
        Space::Quaternion if stereographic => {
            let d = 1.0 + q[0];
            DVec3::new(q[1], q[2], q[3]) / d.max(1e-9)
        }
        Space::Quaternion => Quaternion::from_array(*q).rotate(reference),
        Space::Split => SplitQuaternion::from_array(*q).transform(reference),
        _ => DVec3::new(q[1], q[2], q[3]),
    }
}

/// The tube frame's reference at a drawn point `p`, in f64: the shader's `surface_normal`, the
/// Euclidean normal of the surface `p` lies on (`(−x, y, z)` on the Minkowski spaces, `p` on
/// the spheres).
#[must_use]
pub fn surface_normal_of(space: Space, p: DVec3) -> DVec3 {
    if space.is_minkowski() {
        DVec3::new(-p.x, p.y, p.z)
    } else {
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shaders::scene::CurvePoint;

    /// Every buffer layout of `shaders/eval.wgsl` against its Rust mirror, member by member.
    #[test]
    fn buffer_layouts_match_the_wgsl_structs() {
        let module = naga::front::wgsl::parse_str(SOURCE).expect("eval.wgsl parses");
        crate::shaders::assert_layout!(module, "ArcGpu", ArcGpu, [p]);
        crate::shaders::assert_layout!(module, "SegmentGpu", SegmentGpu, [key, inner, info]);
        crate::shaders::assert_layout!(
            module,
            "CurveGpu",
            CurveGpu,
            [kind, spans, reference, color, axis, b0, b1, sigma]
        );
        crate::shaders::assert_layout!(
            module,
            "Block",
            BlockGpu,
            [seg, k0, count, out, key_p, key_t, inner_p, inner_t, gram]
        );
        crate::shaders::assert_layout!(module, "Span", SpanGpu, [p01, p23]);
        crate::shaders::assert_layout!(
            module,
            "Params",
            ParamsGpu,
            [nblocks, out_base, out_count, pad]
        );
        crate::shaders::assert_layout!(module, "CurvePoint", CurvePoint, [pos, nref, color]);
    }

    /// The coefficients of the polynomial that follows the comment `// coefficients: NAME[..N]`
    /// in the shader, in order: every `a` or `a / b` (signs included) that is not a factor of
    /// a product, evaluated as naga evaluates a constant expression (in f64) and rounded to f32.
    fn wgsl_coefficients(source: &str, marker: &str) -> Vec<f32> {
        let at = source
            .find(marker)
            .unwrap_or_else(|| panic!("eval.wgsl has no comment {marker:?}"));
        let rest = &source[at..];
        let start = rest.find('\n').expect("a line after the marker") + 1;
        let expr = &rest[start..start + rest[start..].find(';').expect("a statement")];
        let expr = &expr[expr.find('=').expect("a let statement") + 1..];
        // tokens: numbers, identifiers and single characters
        let mut tokens: Vec<String> = Vec::new();
        let mut chars = expr.chars().peekable();
        while let Some(&c) = chars.peek() {
            if c.is_ascii_digit() || c == '.' {
                let mut t = String::new();
                while let Some(&d) = chars.peek() {
                    if d.is_ascii_alphanumeric() || d == '.' {
                        t.push(d);
                        chars.next();
                    } else {
                        break;
                    }
                }
                tokens.push(t);
            } else if c.is_alphabetic() || c == '_' {
                let mut t = String::new();
                while let Some(&d) = chars.peek() {
                    if d.is_alphanumeric() || d == '_' {
                        t.push(d);
                        chars.next();
                    } else {
                        break;
                    }
                }
                tokens.push(t);
            } else {
                if !c.is_whitespace() {
                    tokens.push(c.to_string());
                }
                chars.next();
            }
        }
        let num = |t: &str| t.parse::<f64>().ok();
        let mut out = Vec::new();
        let mut i = 0;
        while i < tokens.len() {
            let neg = tokens[i] == "-" && i + 1 < tokens.len() && num(&tokens[i + 1]).is_some();
            let j = if neg { i + 1 } else { i };
            let Some(a) = num(&tokens[j]) else {
                i += 1;
                continue;
            };
            let (value, end) = if tokens.get(j + 1).map(String::as_str) == Some("/") {
                let b = num(&tokens[j + 2]).expect("a literal divisor");
                (a / b, j + 3)
            } else {
                (a, j + 1)
            };
            let factor = i.checked_sub(1).is_some_and(|b| tokens[b] == "*")
                || tokens.get(end).map(String::as_str) == Some("*");
            if !factor {
                out.push((if neg { -value } else { value }) as f32);
            }
            i = end;
        }
        out
    }

    /// One home for the coefficients: every polynomial of `shaders/eval.wgsl` has the
    /// literals of its table in `slerpscope_core::poly`, rounded to f32, and so does the mirror.
    #[test]
    fn wgsl_polynomials_are_the_core_tables() {
        let tables: [(&str, &[f64], usize); 7] = [
            ("COS", &poly::COS, TERMS.cos),
            ("SIN", &poly::SIN, TERMS.sin),
            ("EXP", &poly::EXP, TERMS.exp),
            ("COSH", &poly::COSH, TERMS.cosh),
            ("SINH", &poly::SINH, TERMS.sinh),
            ("ATAN", &poly::ATAN, TERMS.atan),
            ("ATANH", &poly::ATANH, TERMS.atanh),
        ];
        let mut seen = 0;
        for (name, table, n) in tables {
            let marker = format!("// coefficients: {name}[..{n}]");
            let wgsl = wgsl_coefficients(SOURCE, &marker);
            let ours: Vec<f32> = table[..n].iter().map(|&c| c as f32).collect();
            assert_eq!(wgsl, ours, "eval.wgsl {marker}");
            seen += 1;
        }
        assert_eq!(SOURCE.matches("// coefficients: ").count(), seen);
        // 1/14! rounded from f64, as naga does (1.0f32 / 87178291200.0f32, the mirror's value
        // before, is one ulp larger)
        assert_eq!(f32s::<9>(&poly::COS)[7], -1.147_074_5e-11);
    }

    /// The shader's `position` (in f32) draws a sample where [`position_of`] (in f64) does.
    #[test]
    fn position_is_position_of() {
        let reference = DVec3::new(0.3, -0.4, 0.5);
        let keys: [(Space, Coords); 4] = [
            (Space::Quaternion, [0.5, 0.5, -0.5, 0.5]),
            (Space::Quaternion, [0.8, 0.0, 0.6, 0.0]),
            (Space::Split, [1.25, 0.5, 0.5, 0.25]),
            (Space::Hyperbolic, [0.0, 1.5, 0.5, 1.0]),
        ];
        for (space, q) in keys {
            for stereographic in [false, true] {
                let curve = CurveGpu {
                    kind: [space_code(space), 0, stereographic as u32, 0],
                    reference: [
                        reference.x as f32,
                        reference.y as f32,
                        reference.z as f32,
                        0.0,
                    ],
                    ..Default::default()
                };
                let q32 = Vec4::from_array(q.map(|v| v as f32));
                let p = position(&curve, q32).as_dvec3();
                let n = surface_normal(&curve, p.as_vec3()).as_dvec3();
                let want = position_of(
                    space,
                    &q,
                    reference,
                    stereographic && space == Space::Quaternion,
                );
                let nwant = surface_normal_of(space, want);
                assert!((n - nwant).abs().max_element() < 1e-6 * (1.0 + nwant.length()));
                assert!(
                    (p - want).abs().max_element() < 1e-6 * (1.0 + want.length()),
                    "{space:?} {q:?}: {p} vs {want}"
                );
            }
        }
    }

    #[test]
    fn the_mirror_functions_are_within_their_bounds() {
        for i in 0..=1000 {
            let t = i as f32 / 1000.0;
            let x = t * std::f32::consts::FRAC_PI_2;
            let (c, s) = cos_sin_poly(x);
            assert!((c as f64 - (x as f64).cos()).abs() < 3e-7, "cos {x}");
            assert!((s as f64 - (x as f64).sin()).abs() < 3e-7, "sin {x}");
            assert!(
                (atan_unit(t) as f64 - (t as f64).atan()).abs() < 3e-7,
                "atan {t}"
            );
            let y = 4.0 * t;
            let l = log1p_pos(y) as f64;
            assert!(
                (l - (y as f64).ln_1p()).abs() < 3e-7 * (1.0 + l),
                "log1p {y}"
            );
            let e = exp_poly(y) as f64;
            assert!((e / (y as f64).exp() - 1.0).abs() < 3e-7, "exp {y}");
        }
    }
}
