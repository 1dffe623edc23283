// Curve evaluation on the GPU: slerp / MSlerp in the elliptic, parabolic and hyperbolic
// regimes on all five spaces, squad / MSquad, and the chapter-4 Bézier curves, in f32.
//
// CPU mirror: crates/slerpscope-render/src/shaders/eval.rs (same names, same structure, the
// buffer layouts); the f64 set-up is tables.rs and the dispatch eval.rs. The CPU computes, in
// f64, everything per segment (the arc set-up q0, u, the step angle, 1/sin θ) and per block of at
// most 64 samples (the power Z^k0 of the De Moivre recurrence at the block's first sample);
// a thread only multiplies the seed by Z^(k−k0), evaluated by a polynomial on |δ| ≤ 1/2.
// No WGSL built-in with a loose error bound (sin, cos, exp, log, atan2) is used: the
// elementary functions below are polynomials in +, −, ×, ÷, sqrt, ldexp and frexp, whose
// coefficients are the tables of slerpscope_core::poly (named in a comment before each; the
// mirror's tests check every literal against them).

struct ArcGpu {
    q0: vec4<f32>,
    u: vec4<f32>,
    // x: regime (0 elliptic, 1 parabolic, 2 hyperbolic), y: step angle θ/n, z: 1/sin θ
    // (1/sinh φ, 1 parabolic), w: unused
    p: vec4<f32>,
};

struct SegmentGpu {
    key: ArcGpu,
    // squad: the arc between the inner quadrangle points s_i, s_{i+1}
    inner: ArcGpu,
    // x: samples n of the segment, y: segment index i, z: curve index, w: unused
    info: vec4<u32>,
};

struct CurveGpu {
    // x: space (0 quaternion, 1 sphere, 2 split, 3 hyperbolic, 4 lorentzian),
    // y: method (0 slerp, 1 squad, 2 bezier), z: view (0 trace / point, 1 stereographic),
    // w: first span (bezier)
    kind: vec4<u32>,
    // x: number of spans, y: number of segments (K − 1)
    spans: vec4<u32>,
    // the reference point of a group space's trace
    reference: vec4<f32>,
    color: vec4<f32>,
    // chapter-4 chart: lift p = b0 v0 + b1 v1 + axis √(1 + σ0 v0² + σ1 v1²), σ in sigma.xy
    axis: vec4<f32>,
    b0: vec4<f32>,
    b1: vec4<f32>,
    sigma: vec4<f32>,
};

struct Block {
    seg: u32,
    k0: u32,
    count: u32,
    // index of the block's first sample in the output
    out: u32,
    seed_key: vec2<f32>,
    seed_inner: vec2<f32>,
};

struct Span {
    p01: vec4<f32>,
    p23: vec4<f32>,
};

struct Params {
    nblocks: u32,
    // the output index of this dispatch's first sample
    out_base: u32,
    out_count: u32,
    pad: u32,
};

struct CurvePoint {
    pos: vec4<f32>,
    nref: vec4<f32>,
    color: vec4<f32>,
};

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> blocks: array<Block>;
@group(0) @binding(2) var<storage, read> segments: array<SegmentGpu>;
@group(0) @binding(3) var<storage, read> curves: array<CurveGpu>;
@group(0) @binding(4) var<storage, read> spans: array<Span>;
@group(0) @binding(5) var<storage, read_write> out_coords: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> out_points: array<CurvePoint>;

const PI: f32 = 3.14159265358979;
const HALF_PI: f32 = 1.57079632679490;
const LN2: f32 = 0.693147180559945;

// ---------------------------------------------------------------------------------------
// Elementary functions with known bounds (f32, a few ulp)

// (cos x, sin x) for |x| ≤ π/2: Taylor to x¹⁶ / x¹⁷, truncation < 1e-12.
fn cos_sin_poly(x: f32) -> vec2<f32> {
    let z = x * x;
    // coefficients: COS[..9]
    let c = 1.0 + z * (-1.0 / 2.0 + z * (1.0 / 24.0 + z * (-1.0 / 720.0 + z * (1.0 / 40320.0
        + z * (-1.0 / 3628800.0 + z * (1.0 / 479001600.0 + z * (-1.0 / 87178291200.0 + z * (1.0 / 20922789888000.0))))))));
    // coefficients: SIN[..9]
    let s = x * (1.0 + z * (-1.0 / 6.0 + z * (1.0 / 120.0 + z * (-1.0 / 5040.0 + z * (1.0 / 362880.0
        + z * (-1.0 / 39916800.0 + z * (1.0 / 6227020800.0 + z * (-1.0 / 1307674368000.0 + z * (1.0 / 355687428096000.0)))))))));
    return vec2<f32>(c, s);
}

// e^x: x = k ln 2 + r, |r| ≤ ln2/2, Taylor of e^r to r¹⁰ (truncation < 3e-13).
fn exp_poly(x: f32) -> f32 {
    let k = round(x / LN2);
    let r = x - k * LN2;
    // coefficients: EXP[..11]
    let e = 1.0 + r * (1.0 + r * (1.0 / 2.0 + r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0
        + r * (1.0 / 720.0 + r * (1.0 / 5040.0 + r * (1.0 / 40320.0 + r * (1.0 / 362880.0 + r * (1.0 / 3628800.0))))))))));
    return ldexp(e, i32(k));
}

// (cosh x, sinh x): Taylor for |x| < 1/2 (truncation < 1e-12), else from e^x.
fn cosh_sinh(x: f32) -> vec2<f32> {
    if abs(x) < 0.5 {
        let z = x * x;
        // coefficients: COSH[..7]
        let c = 1.0 + z * (1.0 / 2.0 + z * (1.0 / 24.0 + z * (1.0 / 720.0 + z * (1.0 / 40320.0 + z * (1.0 / 3628800.0 + z * (1.0 / 479001600.0))))));
        // coefficients: SINH[..7]
        let s = x * (1.0 + z * (1.0 / 6.0 + z * (1.0 / 120.0 + z * (1.0 / 5040.0 + z * (1.0 / 362880.0 + z * (1.0 / 39916800.0 + z * (1.0 / 6227020800.0)))))));
        return vec2<f32>(c, s);
    }
    let e = exp_poly(x);
    let ei = 1.0 / e;
    return vec2<f32>(0.5 * (e + ei), 0.5 * (e - ei));
}

// The generalised (cos, sin) of the regime: elliptic |x| ≤ π/2, dual (1, x), hyperbolic.
fn gtrig(regime: f32, x: f32) -> vec2<f32> {
    if regime < 0.5 {
        return cos_sin_poly(x);
    }
    if regime < 1.5 {
        return vec2<f32>(1.0, x);
    }
    return cosh_sinh(x);
}

// (a + ιb)(c + ιd) with ι² = −1, 0, +1.
fn gmul(regime: f32, a: vec2<f32>, b: vec2<f32>) -> vec2<f32> {
    let sq = regime - 1.0;
    return vec2<f32>(a.x * b.x + sq * a.y * b.y, a.x * b.y + a.y * b.x);
}

// atan t for t ∈ [0, 1]: reduced to |w| ≤ tan(π/8) by atan t = π/4 + atan((t−1)/(t+1)),
// Taylor to w¹⁹ (truncation < 3e-9).
fn atan_unit(t: f32) -> f32 {
    var w = t;
    var base = 0.0;
    if t > 0.41421356 {
        w = (t - 1.0) / (t + 1.0);
        base = 0.78539816339745;
    }
    let z = w * w;
    // coefficients: ATAN[..10]
    let p = w * (1.0 + z * (-1.0 / 3.0 + z * (1.0 / 5.0 + z * (-1.0 / 7.0 + z * (1.0 / 9.0 + z * (-1.0 / 11.0
        + z * (1.0 / 13.0 + z * (-1.0 / 15.0 + z * (1.0 / 17.0 + z * (-1.0 / 19.0))))))))));
    return base + p;
}

// atan2(y, x) for y ≥ 0.
fn atan2_pos(y: f32, x: f32) -> f32 {
    if y == 0.0 && x >= 0.0 {
        return 0.0;
    }
    let ax = abs(x);
    var a: f32;
    if y <= ax {
        a = atan_unit(y / ax);
    } else {
        a = HALF_PI - atan_unit(ax / y);
    }
    if x < 0.0 {
        a = PI - a;
    }
    return a;
}

// ln(1 + y) for y ≥ 0: 2 atanh(y/(2+y)) for y < 1 (|s| ≤ 1/3, Taylor to s¹⁷), else frexp.
fn log1p_pos(y: f32) -> f32 {
    var m = 1.0 + y;
    var e = 0.0;
    var s: f32;
    if y < 1.0 {
        s = y / (2.0 + y);
    } else {
        let f = frexp(m);
        m = f.fract * 2.0; // in [1, 2)
        e = f32(f.exp - 1);
        if m > 1.41421356 {
            m = 0.5 * m;
            e = e + 1.0;
        }
        s = (m - 1.0) / (m + 1.0);
    }
    let z = s * s;
    // coefficients: ATANH[..9]
    let l = 2.0 * s * (1.0 + z * (1.0 / 3.0 + z * (1.0 / 5.0 + z * (1.0 / 7.0 + z * (1.0 / 9.0 + z * (1.0 / 11.0 + z * (1.0 / 13.0 + z * (1.0 / 15.0 + z * (1.0 / 17.0)))))))));
    return e * LN2 + l;
}

// asinh x for x ≥ 0 = log1p(x + x²/(1 + √(1 + x²))), no cancellation.
fn asinh_pos(x: f32) -> f32 {
    return log1p_pos(x + x * x / (1.0 + sqrt(1.0 + x * x)));
}

// ---------------------------------------------------------------------------------------
// The forms of the spaces

fn form(space: u32, a: vec4<f32>, b: vec4<f32>) -> f32 {
    if space <= 1u {
        return dot(a, b);
    }
    if space == 2u {
        return a.x * b.x + a.y * b.y - a.z * b.z - a.w * b.w;
    }
    return -a.y * b.y + a.z * b.z + a.w * b.w;
}

fn kappa(space: u32) -> f32 {
    if space == 3u {
        return -1.0;
    }
    return 1.0;
}

// Sample k of a segment's arc from the block seed Z^k0: q = a q0 + b u with
// (a, b·sin θ) = Z^k0 · Z^(k−k0).
fn arc_sample(arc: ArcGpu, seed: vec2<f32>, dk: u32) -> vec4<f32> {
    let z = gmul(arc.p.x, seed, gtrig(arc.p.x, f32(dk) * arc.p.y));
    return z.x * arc.q0 + (z.y * arc.p.z) * arc.u;
}

// The outer slerp of squad, slerp(a, b, τ) without sign flips, evaluated pointwise.
fn outer_slerp(space: u32, a: vec4<f32>, b: vec4<f32>, tau: f32) -> vec4<f32> {
    let k = kappa(space);
    let c = form(space, a, b) / k;
    let u = b - c * a;
    let sq = k * form(space, u, u);
    let nu = sqrt(abs(sq));
    var co: vec2<f32>;
    var s1: f32;
    if sq > 0.0 {
        // τ ≤ 1/2 and θ ≤ π, so τθ is inside the polynomial's range
        let th = atan2_pos(nu, c);
        co = cos_sin_poly(tau * th);
        s1 = nu / sqrt(c * c + nu * nu);
    } else if sq < 0.0 {
        let ph = asinh_pos(nu);
        co = cosh_sinh(tau * ph);
        s1 = nu;
    } else {
        co = vec2<f32>(1.0, tau);
        s1 = 1.0;
    }
    if s1 == 0.0 {
        return a;
    }
    return co.x * a + (co.y / s1) * u;
}

fn bezier_sample(curve: CurveGpu, seg: SegmentGpu, k: u32) -> vec4<f32> {
    let n = f32(seg.info.x);
    let t = f32(seg.info.y) + f32(k) / n;
    let ns = curve.spans.x;
    let uu = t / f32(curve.spans.y) * f32(ns);
    let j = min(u32(floor(uu)), ns - 1u);
    let s = uu - f32(j);
    let sp = spans[curve.kind.w + j];
    let r = 1.0 - s;
    let v = r * r * r * sp.p01.xy + 3.0 * s * r * r * sp.p01.zw + 3.0 * s * s * r * sp.p23.xy + s * s * s * sp.p23.zw;
    let rad = 1.0 + curve.sigma.x * v.x * v.x + curve.sigma.y * v.y * v.y;
    let p = curve.b0.xyz * v.x + curve.b1.xyz * v.y + curve.axis.xyz * sqrt(max(rad, 0.0));
    return vec4<f32>(0.0, p);
}

// The sample `k` of segment `seg` in block `b`: [w, x, y, z] (w = 0 on the point spaces).
fn eval_sample(b: Block, k: u32) -> vec4<f32> {
    let seg = segments[b.seg];
    let curve = curves[seg.info.z];
    let method = curve.kind.y;
    let dk = k - b.k0;
    if method == 2u {
        return bezier_sample(curve, seg, k);
    }
    var q = arc_sample(seg.key, b.seed_key, dk);
    if method == 1u {
        let s = arc_sample(seg.inner, b.seed_inner, dk);
        let h = f32(k) / f32(seg.info.x);
        q = outer_slerp(curve.kind.x, q, s, 2.0 * h * (1.0 - h));
    }
    if curve.kind.x == 1u || curve.kind.x >= 3u {
        q.x = 0.0;
    }
    return q;
}

// ---------------------------------------------------------------------------------------
// Where a sample is drawn (CPU mirror in f64: shaders/eval.rs, position_of)

fn hamilton(a: vec4<f32>, b: vec4<f32>) -> vec4<f32> {
    let va = a.yzw;
    let vb = b.yzw;
    return vec4<f32>(a.x * b.x - dot(va, vb), a.x * vb + b.x * va + cross(va, vb));
}

fn split_mul(a: vec4<f32>, b: vec4<f32>) -> vec4<f32> {
    let va = a.yzw;
    let vb = b.yzw;
    let ld = -va.x * vb.x + va.y * vb.y + va.z * vb.z;
    let lc = vec3<f32>(-(va.y * vb.z - va.z * vb.y), va.z * vb.x - va.x * vb.z, va.x * vb.y - va.y * vb.x);
    return vec4<f32>(a.x * b.x + ld, a.x * vb + b.x * va + lc);
}

fn conj(q: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(q.x, -q.yzw);
}

fn position(curve: CurveGpu, q: vec4<f32>) -> vec3<f32> {
    let space = curve.kind.x;
    let v = vec4<f32>(0.0, curve.reference.xyz);
    if space == 0u {
        if curve.kind.z == 1u {
            return q.yzw / max(1.0 + q.x, 1e-9);
        }
        return hamilton(hamilton(q, v), conj(q)).yzw / dot(q, q);
    }
    if space == 2u {
        let n = q.x * q.x + q.y * q.y - q.z * q.z - q.w * q.w;
        return split_mul(split_mul(q, v), conj(q)).yzw / n;
    }
    return q.yzw;
}

// The tube frame's reference: the Euclidean normal of the surface the point lies on.
fn surface_normal(curve: CurveGpu, p: vec3<f32>) -> vec3<f32> {
    let space = curve.kind.x;
    if space >= 2u {
        return vec3<f32>(-p.x, p.y, p.z);
    }
    return p;
}

fn block_index(wid: vec3<u32>) -> u32 {
    return wid.x + wid.y * 65535u;
}

@compute @workgroup_size(64)
fn main_coords(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) li: u32) {
    let bi = block_index(wid);
    if bi >= params.nblocks {
        return;
    }
    let b = blocks[bi];
    if li >= b.count {
        return;
    }
    let o = b.out + li - params.out_base;
    if o >= params.out_count {
        return;
    }
    out_coords[o] = eval_sample(b, b.k0 + li);
}

@compute @workgroup_size(64)
fn main_points(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) li: u32) {
    let bi = block_index(wid);
    if bi >= params.nblocks {
        return;
    }
    let b = blocks[bi];
    if li >= b.count {
        return;
    }
    let o = b.out + li - params.out_base;
    if o >= params.out_count {
        return;
    }
    let q = eval_sample(b, b.k0 + li);
    let curve = curves[segments[b.seg].info.z];
    let p = position(curve, q);
    var pt: CurvePoint;
    pt.pos = vec4<f32>(p, 1.0);
    pt.nref = vec4<f32>(surface_normal(curve, p), 0.0);
    pt.color = curve.color;
    out_points[o] = pt;
}
