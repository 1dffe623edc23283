// Curve evaluation on the GPU: slerp / MSlerp in the elliptic, parabolic and hyperbolic
// regimes on all five spaces, squad / MSquad, and the chapter-4 Bézier curves, in f32.
//
// CPU mirror: crates/slerpscope-render/src/shaders/eval.rs (same names, same structure, the
// buffer layouts); the f64 set-up is tables.rs and the dispatch eval.rs. The CPU computes, in
// f64, everything per segment (the regime and step angle θ/n of each arc) and per block of at
// most 64 samples: the point P = q(k0) of each arc at the block's first sample and the unit
// tangent T there, rounded to f32 once, so that a thread forms q(k) = C(δ) P + S(δ) T with
// δ = (k − k0)·θ/n, |δ| ≤ 1/2, and (C, S) the generalised cosine and sine of the regime — a
// sum of two terms no larger than the sample itself, however far from the origin (the
// segment's q0, u basis would cancel by e^{2r} at distance r). For squad on the Minkowski
// spaces the block also carries the Gram matrix of (P, T) against (P', T') of the inner arc
// (in twice f64 precision), so that the outer slerp's cosine ⟨q, s⟩/κ comes from it with an
// error of a few ulps rather than from the f32 samples (an error of ε·|q|²).
// No WGSL built-in with a loose error bound (sin, cos, exp, log, atan2) is used: the
// elementary functions below are polynomials in +, −, ×, ÷, sqrt, ldexp and frexp, whose
// coefficients are the tables of slerpscope_core::poly (named in a comment before each; the
// mirror's tests check every literal against them).

struct ArcGpu {
    // x: regime (0 elliptic, 1 parabolic, 2 hyperbolic), y: step angle θ/n (1/n parabolic),
    // z, w: unused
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
    // the key arc's point at k0 and its unit tangent there (dq/dx)
    key_p: vec4<f32>,
    key_t: vec4<f32>,
    // squad: the same for the arc of the inner quadrangle points
    inner_p: vec4<f32>,
    inner_t: vec4<f32>,
    // squad on the Minkowski spaces: ⟨P,P'⟩/κ, ⟨P,T'⟩/κ, ⟨T,P'⟩/κ, ⟨T,T'⟩/κ of the key
    // arc's (P, T) and the inner arc's (P', T')
    gram: vec4<f32>,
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

// (C(δ), S(δ)) of an arc at δ = dk·θ/n from the block's first sample.
fn arc_trig(arc: ArcGpu, dk: u32) -> vec2<f32> {
    return gtrig(arc.p.x, f32(dk) * arc.p.y);
}

// The sample C(δ) P + S(δ) T of an arc from its block's point P and unit tangent T.
fn arc_point(z: vec2<f32>, p: vec4<f32>, t: vec4<f32>) -> vec4<f32> {
    return z.x * p + z.y * t;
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

// The outer slerp of squad on the Minkowski spaces, from its cosine c = ⟨a, b⟩/κ computed
// elsewhere (accurately): (S((1−τ)α) a + S(τα) b)/S(α) with α = acosh c (c > 1, hyperbolic),
// acos c (c < 1, elliptic), and the limit (1−τ) a + τ b at c = 1 (parabolic). With x = c − 1
// exact near c = 1, S(α) = √|x(x + 2)| and α come without cancellation; the weights depend on
// x smoothly, so an error Δc moves the result by about |q|·Δc/4.
fn outer_slerp_far(a: vec4<f32>, b: vec4<f32>, c: f32, tau: f32) -> vec4<f32> {
    let x = c - 1.0;
    let nu = sqrt(abs(x * (x + 2.0)));
    var wa = 1.0 - tau;
    var wb = tau;
    if x > 0.0 {
        // c − 1 + sinh α = e^α − 1
        let ph = log1p_pos(x + nu);
        wa = cosh_sinh((1.0 - tau) * ph).y / nu;
        wb = cosh_sinh(tau * ph).y / nu;
    } else if x < 0.0 && x > -2.0 {
        let th = atan2_pos(nu, c);
        // sin y = sin(π − y), so that the argument is within [0, π/2]
        var y = (1.0 - tau) * th;
        if y > HALF_PI {
            y = PI - y;
        }
        wa = cos_sin_poly(y).y / nu;
        wb = cos_sin_poly(tau * th).y / nu;
    }
    return wa * a + wb * b;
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
    let zk = arc_trig(seg.key, dk);
    var q = arc_point(zk, b.key_p, b.key_t);
    if method == 1u {
        let zi = arc_trig(seg.inner, dk);
        let s = arc_point(zi, b.inner_p, b.inner_t);
        let h = f32(k) / f32(seg.info.x);
        let tau = 2.0 * h * (1.0 - h);
        if curve.kind.x <= 1u {
            q = outer_slerp(curve.kind.x, q, s, tau);
        } else {
            // ⟨q, s⟩/κ from the block's Gram matrix
            let g = b.gram;
            let c = zk.x * (zi.x * g.x + zi.y * g.y) + zk.y * (zi.x * g.z + zi.y * g.w);
            q = outer_slerp_far(q, s, c, tau);
        }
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
