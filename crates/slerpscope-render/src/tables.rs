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
    ArcGpu {
        p: [
            arc.regime().code() as f32,
            (arc.angle() / n as f64) as f32,
            0.0,
            0.0,
        ],
    }
}

fn axpy(a: f64, x: &Coords, b: f64, y: &Coords) -> Coords {
    std::array::from_fn(|i| a * x[i] + b * y[i])
}

/// The point `P = q(x)` of `arc` at its sample `k` of `n` (`x = kθ/n`) and the unit tangent
/// `T = dq/dx` there, in f64 and in the bases of the core that do not cancel: elliptic
/// `P = cos x q₀ + sin x e₁`, `T = −sin x q₀ + cos x e₁` (`e₁ = u/‖u‖`); parabolic
/// `P = q₀ + x u`, `T = u`; hyperbolic `P = (sinh(φ−x) q₀ + sinh x q₁)/sinh φ`,
/// `T = (−cosh(φ−x) q₀ + cosh x q₁)/sinh φ`, whose coefficients are at most `coth φ` — where
/// `cosh x q₀ + sinh x u/‖u‖` would cancel by `e^{2r}` at distance `r` from the origin. Then
/// `q(x + δ) = C(δ) P + S(δ) T` exactly.
fn frame(arc: &Arc, n: usize, k: u32) -> (Coords, Coords) {
    let x = k as f64 * arc.angle() / n as f64;
    let p = if k as usize == n {
        arc.q1()
    } else {
        arc.point(arc.power(x))
    };
    (p, tangent(arc, x))
}

/// The unit tangent `T = dq/dx` of `arc` at `x`, in the bases of [`frame`].
fn tangent(arc: &Arc, x: f64) -> Coords {
    let (q0, q1) = (arc.q0(), arc.q1());
    match arc.regime() {
        Regime::Elliptic => {
            let (s, c) = x.sin_cos();
            let e1 = arc.u().map(|v| v / arc.norm_u());
            axpy(-s, &q0, c, &e1)
        }
        Regime::Parabolic => arc.u(),
        Regime::Hyperbolic => {
            let s1 = arc.sin_angle();
            axpy(-(arc.angle() - x).cosh() / s1, &q0, x.cosh() / s1, &q1)
        }
    }
}

/// `⟨a, b⟩/κ` in twice the working precision, rounded to f32.
fn cosine(space: Space, a: &Coords, b: &Coords) -> f32 {
    (space.form_accurate(a, b) / space.kappa()) as f32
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
    /// A curve the shader has no kernel for (lerp, the spline): drawn from the CPU.
    Cpu,
}

fn parts(curve: &AnyCurve) -> Parts<'_> {
    match curve {
        AnyCurve::Slerp(c) => Parts::Slerp(c.arcs()),
        AnyCurve::Squad(c) => Parts::Squad(c.key_arcs(), c.inner_arcs()),
        AnyCurve::Bezier(c) => Parts::Bezier(c),
        AnyCurve::Spline(_) => Parts::Cpu,
        AnyCurve::Lerp(_) => Parts::Cpu,
    }
}

/// The bound the GPU keeps wherever it answers: `|q_gpu − q_cpu|∞ ≤ GPU_BOUND·max(1, |q_cpu|∞)`.
pub const GPU_BOUND: f64 = 2e-6;

/// The f32 unit the estimate counts in (`f32::EPSILON`, 2⁻²³).
const EPS32: f64 = f32::EPSILON as f64;
/// The f64 unit (`f64::EPSILON`, 2⁻⁵²).
const EPS64: f64 = f64::EPSILON;

/// Points of the grid on which the outer slerp of squad is checked, per segment.
const OUTER_GRID: usize = 128;

/// The a-priori estimate of the GPU's error for a curve, relative to `max(1, |q|)`, and what
/// dominates it. The shader forms every sample as a sum of two terms no larger than the
/// sample (`C(δ) P + S(δ) T`, and for squad `w_a q + w_b s`), so its f32 rounding is a few
/// units of `ε₃₂` (the constants below are at least the largest error measured by
/// `tests/it/gpu.rs` over its grid, in those units); what it cannot make up for is
/// - the outer slerp of squad next to antipodal ends (`c = cos θ → −1`), whose weights
///   `sin((1−τ)θ)/sin θ`, `sin τθ/sin θ` amplify the f32 errors of its ends by
///   `A = 1/√(2(1 + c))` (`≈ 1/(π − θ)`): `2A·ε₃₂`;
/// - far out on the Minkowski spaces, the f64 set-up itself: the CPU and the GPU's f64 tables
///   round the arcs through points of size `K` (the largest coordinate of the keys and, for
///   squad, the inner quadrangle points) differently by up to `ε₆₄·K²` (keys at distance 12
///   joined by a spacelike arc on S₁², `K ≈ 8·10⁴`, differ by 1.4e-6);
/// - far out on the Minkowski spaces, sums whose terms are far larger than the point they
///   make (a factor `R` on `b`: `cancellation`).
///
/// So `E = ε₃₂·(b·R + 2A) + ε₆₄·K²`, with `b` = 4 (slerp on S³, S²), 2 (squad on S³, S²),
/// 14 (slerp on the Minkowski spaces), 8 (squad on the Minkowski spaces). The chapter-4
/// Bézier curve has an estimate of its own ([`bezier_estimate`]): its shader sums the
/// Bernstein form of each span in f32 and lifts the plane point by a square root, so its
/// error grows with the size of the span's control points relative to the points they sum
/// to, and without bound next to the chart's edge. The GPU evaluates a curve only where `E ≤`
/// [`GPU_BOUND`]; keys up to distance 4 from the origin (`K ≈ 27`, and up to `K ≈ 340` for
/// squad's inner points) are far inside: there `E ≈ b·ε₃₂`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// `E`.
    pub error: f64,
    /// `b`, the f32 part away from antipodal ends in units of `ε₃₂`.
    pub base: f64,
    /// The largest coordinate `K` and where it is.
    pub far: (FarPoint, f64),
    /// Squad: the segment whose outer slerp comes closest to antipodal ends and `A` there.
    pub antipodal: Option<(usize, f64)>,
    /// The chapter-4 Bézier curve: where its estimate is largest ([`BezierWorst`]).
    pub bezier: Option<BezierWorst>,
    /// How much the shader's sums cancel far out on a Minkowski space (1 elsewhere), which
    /// multiplies `b`.
    pub thin: f64,
}

/// Where the estimate of a chapter-4 Bézier curve is largest: its span (a cubic piece of the
/// smoothing spline), the lower bound there of the lift's radicand (`1 − |v|²`,
/// `1 + v₀² − v₁²`, `1 + |v|²`; at or below 0 the curve may leave its chart) and the size
/// of the plane coordinates the shader sums to reach points of size about `size`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BezierWorst {
    pub span: usize,
    pub radicand: f64,
    pub plane: f64,
    pub size: f64,
}

/// A point whose size enters [`Estimate`]: key `i`, or the inner quadrangle point `s_i` of
/// squad at key `i`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FarPoint {
    Key(usize),
    Inner(usize),
}

impl std::fmt::Display for FarPoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FarPoint::Key(i) => write!(f, "key {i}"),
            FarPoint::Inner(i) => write!(f, "the inner quadrangle point s_{i} (of key {i})"),
        }
    }
}

/// The largest coordinate `K` up to which [`Estimate`] stays within [`GPU_BOUND`] for a curve
/// whose f32 part is `b·ε₃₂` (for `b` = 8, about 6.5·10⁴, distance 11.8 on H₀²).
#[must_use]
pub fn coordinate_limit(b: f64) -> f64 {
    ((GPU_BOUND - b * EPS32) / EPS64).sqrt()
}

/// `acosh` of a coordinate: the distance from the origin of H₀² of a point with that
/// `x`, the scale in which the limits are stated.
fn distance_of(k: f64) -> f64 {
    k.max(1.0).acosh()
}

/// The smallest `1 + c` of squad's outer slerp over a segment (`c = ⟨q(h), s(h)⟩/κ`), from a
/// grid of `G + 1` values of `h`, less what `c` can dip between two of them: `M/(8G²)` with
/// `M ≥ |c″|`, on the spheres `(θ_key + θ_inner)²` (`c″ = ⟨q″,s⟩ + 2⟨q′,s′⟩ + ⟨q,s″⟩` and
/// `|q′| = θ_key`, `|q″| = θ_key²`); the same margin on the Minkowski spaces. A grid of 16
/// first, and of [`OUTER_GRID`] where that leaves `1 + c` below 1/2 (`A > 1`). Only where the
/// outer slerp is elliptic somewhere (`c < 1`).
fn outer_min(key: &Arc, inner: &Arc) -> Option<f64> {
    let space = key.space();
    let m = (key.angle() + inner.angle()).powi(2);
    let mut out = None;
    for g in [16, OUTER_GRID] {
        let lo = (0..=g)
            .map(|j| {
                let h = j as f64 / g as f64;
                space.form_accurate(&key.eval(h), &inner.eval(h)) / space.kappa()
            })
            .fold(f64::INFINITY, f64::min);
        let bound = (1.0 + lo - m / (8 * g * g) as f64).max(0.0);
        out = (lo < 1.0 || bound < 2.0).then_some(bound);
        if bound >= 0.5 {
            break;
        }
    }
    out
}

/// Points of the segment grid on which [`cancellation`] compares the sizes.
const CANCEL_GRID: usize = 64;

/// How much the sums of the shader cancel on a Minkowski space: the largest ratio, over a
/// grid of each segment, of the size of the terms it adds — a block's point and the part
/// `sin δ·T` of its tangent on an elliptic arc (`|δ| ≤ MAX_DELTA`), `q₀ + x u` on a parabolic
/// one (a hyperbolic arc's chord basis does not cancel), squad's outer slerp's two ends — to
/// the size of the point they make, `max(1, |q|∞)`, over [`CANCEL_USUAL`], at least 1. Far out
/// the sums can cancel by orders of magnitude: an elliptic split arc from a key at distance 5
/// to one near the origin, a squad segment between keys at distance 5 and 9 whose outer slerp
/// passes near the origin. 1 on S³ and S².
fn cancellation(curve: &AnyCurve) -> f64 {
    if !curve.space().is_minkowski() {
        return 1.0;
    }
    let big = |c: &Coords| c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // the size of the terms an arc's point is summed from at h
    let terms = |a: &Arc, h: f64| {
        let x = h * a.angle();
        match a.regime() {
            // a block's point P and tangent T = −sin x q₀ + cos x e₁, the tangent reached by
            // sin δ ≤ 1/2 of it (|δ| ≤ MAX_DELTA)
            Regime::Elliptic => {
                big(&a.eval(h)) + MAX_DELTA.min(a.angle()).sin() * big(&tangent(a, x))
            }
            // the point and the tangent of the chord basis ([`frame`]), reached by
            // sinh δ ≤ sinh 1/2 of it: where the arc dips far below both keys (split keys
            // at distance 9 and 4 whose geodesic passes within 1 of the origin) the tangent
            // is much larger than the point, and its f32 rounding shows in the point
            Regime::Hyperbolic => {
                big(&a.eval(h)) + MAX_DELTA.min(a.angle()).sinh() * big(&tangent(a, x))
            }
            Regime::Parabolic => big(&a.q0()) + h * big(&a.u()),
        }
    };
    // a ratio that is NaN makes the estimate infinite (refused), where `max` would drop it
    let larger = |w: f64, v: f64| if v.is_nan() { f64::INFINITY } else { w.max(v) };
    let mut worst = 0.0f64;
    for j in 0..=CANCEL_GRID {
        let h = j as f64 / CANCEL_GRID as f64;
        match parts(curve) {
            Parts::Slerp(arcs) => {
                for a in arcs {
                    worst = larger(worst, terms(a, h) / big(&a.eval(h)).max(1.0));
                }
            }
            Parts::Squad(keys, inner) => {
                for (i, (k, s)) in keys.iter().zip(inner).enumerate() {
                    let Ok(p) = curve.eval_segment(i, h) else {
                        return f64::INFINITY;
                    };
                    // the outer slerp's ends against its point
                    let (qk, qs) = (k.eval(h), s.eval(h));
                    worst = larger(worst, (big(&qk) + big(&qs)) / big(&p).max(1.0));
                    // and each inner arc's own sums against its point, as for slerp (a
                    // squad of two split keys at distance 9 and 4 is that MSlerp: found by
                    // `random_far_keys_the_gpu_keeps_its_bound_or_refuses`, 4.6e-6 off)
                    for a in [k, s] {
                        worst = larger(worst, terms(a, h) / big(&a.eval(h)).max(1.0));
                    }
                }
            }
            _ => return 1.0,
        }
    }
    (worst / CANCEL_USUAL).max(1.0)
}

/// The ratio [`cancellation`] takes as usual: sums that cancel this much are what the
/// constants `b` were measured on (squads on the test grid out to distance 4 reach 16, where
/// their error stays below half the estimate this gives).
const CANCEL_USUAL: f64 = 12.0;

/// The a-priori estimate of the GPU's error for `curve` ([`Estimate`]).
#[must_use]
pub fn gpu_estimate(curve: &AnyCurve) -> Estimate {
    let space = curve.space();
    let big = |c: &Coords| c.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let mut far = (FarPoint::Key(0), 1.0);
    if space.is_minkowski() {
        for (i, k) in curve.keys().iter().enumerate() {
            if big(k) > far.1 {
                far = (FarPoint::Key(i), big(k));
            }
        }
    }
    let mut antipodal = None;
    let b = match parts(curve) {
        // on the Minkowski spaces the f32 recurrence loses up to 10 ε₃₂ where a block's
        // points shrink towards a key near the origin from one far out (split quaternions
        // from distance 4 to 1, found by `random_far_keys_the_gpu_keeps_its_bound_or_refuses`)
        Parts::Slerp(_) if space.is_minkowski() => 14.0,
        Parts::Slerp(_) => 4.0,
        Parts::Bezier(bz) => {
            let (error, worst) = bezier_estimate(bz);
            return Estimate {
                error,
                base: 0.0,
                far,
                antipodal: None,
                bezier: Some(worst),
                thin: 1.0,
            };
        }
        // no kernel: `Tables::new` refuses it by its method, not by an estimate
        Parts::Cpu => 0.0,
        Parts::Squad(keys, inner) => {
            if space.is_minkowski() {
                if let AnyCurve::Squad(c) = curve {
                    for (i, s) in c.inner_points().iter().enumerate() {
                        if big(s) > far.1 {
                            far = (FarPoint::Inner(i), big(s));
                        }
                    }
                }
            }
            for (i, (k, s)) in keys.iter().zip(inner).enumerate() {
                if let Some(m) = outer_min(k, s) {
                    let a = 1.0 / (2.0 * m).sqrt();
                    if antipodal.is_none_or(|(_, b)| a > b) {
                        antipodal = Some((i, a));
                    }
                }
            }
            if space.is_minkowski() {
                8.0
            } else {
                2.0
            }
        }
    };
    let amp = antipodal.map_or(0.0, |(_, a)| a);
    // sums that cancel far out on the Minkowski spaces amplify the base
    let thin = cancellation(curve);
    Estimate {
        error: EPS32 * (b * thin + 2.0 * amp) + EPS64 * far.1 * far.1,
        base: b,
        far,
        antipodal,
        bezier: None,
        thin,
    }
}

/// The four Bernstein coefficients of a cubic on `[0, 1]` split at `1/2` (de Casteljau):
/// the halves' coefficients.
fn halves(p: [[f64; 2]; 4]) -> [[[f64; 2]; 4]; 2] {
    let mid = |a: [f64; 2], b: [f64; 2]| [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
    let (a, b, c) = (mid(p[0], p[1]), mid(p[1], p[2]), mid(p[2], p[3]));
    let (d, e) = (mid(a, b), mid(b, c));
    let f = mid(d, e);
    [[p[0], a, d, f], [f, e, c, p[3]]]
}

/// How finely each span is cut for [`bezier_estimate`]: into `2^BEZIER_SPLITS` pieces, and
/// where that does not show the bound, down to `2^BEZIER_DEPTH`.
const BEZIER_SPLITS: u32 = 4;
const BEZIER_DEPTH: u32 = 24;
/// [`bezier_estimate`]'s constants, in units of `ε₃₂`: the error of the Bernstein sum per unit
/// of `Σ B_k |P_k|`, of the parameter per unit of `max|ΔP|·(1.5 n_s + 1)`, and of each
/// rounded sum of products (ρ, the lift) per unit of its terms' size. At least the largest
/// errors measured by `tests/it/gpu.rs` in those units.
const BZ_SUM: f64 = 0.7;
const BZ_PARAM: f64 = 0.35;
const BZ_ROUND: f64 = 0.7;

/// The a-priori estimate of the GPU's error for a chapter-4 Bézier curve, relative to
/// `max(1, |q|∞)`, and where it is largest. The shader forms each sample
/// `v = Σ B_k(s) P_k` (the span's Bernstein form, `P_k` rounded to f32) and lifts it,
/// `p = b₀ v₀ + b₁ v₁ + a √ρ` with `ρ = 1 + σ₀ v₀² + σ₁ v₁²`. Over each sixteenth of a span
/// the hull of the (subdivided) control points bounds `v` and so `ρ` from below and above,
/// and per component
/// - `δv ≤ ε₃₂·(6 max Σ B_k |P_k| + 3 max|ΔP|·(1.5 n_s + 1))` — the sum and its rounded
///   coefficients, then the parameter `s`, which the shader rounds in units of the spans'
///   count `n_s`;
/// - `δρ ≤ 2|v|·δv + δv² + 3ε₃₂(1 + |v|²)` and
///   `δ√ρ ≤ min(Σ|v_c|/√ρ·δv_c + |δv|²/(2√ρ) + 1.5ε₃₂(1 + |v|²)/√ρ, √δρ) + ε₃₂√ρ`
///   (with `|v_c|/√ρ ≤ 1` on H₀²);
/// - `δp ≤ δv₀ + δv₁ + δ√ρ + 1.5ε₃₂(|v₀| + |v₁| + √ρ)`,
///
/// divided by the smallest `max(1, |q|₂/√3) ≤ max(1, |q|∞)` there (`|q|₂² = 1`,
/// `1 + 2|v|²`, `1 + 2v₀²` on S², H₀², S₁²). Where `ρ` may reach 0 the estimate is infinite:
/// next to its chart's edge the lift loses every digit in f32, and beyond it the curve has
/// no point at all (the CPU refuses it) — so the GPU never answers where the CPU refuses.
#[must_use]
pub fn bezier_estimate(b: &Bezier) -> (f64, BezierWorst) {
    let chart = b.chart();
    let mut worst = (
        0.0f64,
        BezierWorst {
            span: 0,
            radicand: f64::INFINITY,
            plane: 0.0,
            size: 1.0,
        },
    );
    // pieces looked at, at most: a curve that needs more is refused (its estimate so far is
    // above the bound)
    let mut budget = 1usize << 16;
    for (j, p) in bezier_control(b).iter().enumerate() {
        // the shader's s = uu − j of span j, where uu = (i + k/n)·n_s/(K−1) ≤ j + 1 carries
        // about 1.5 ε₃₂ of its size
        let ds = 1.5 * (j + 1) as f64 + 1.0;
        let mut todo = vec![(*p, p.map(|c| c.map(f64::abs)), 0u32)];
        while let Some((p, a, depth)) = todo.pop() {
            let (e, w) = piece_estimate(chart, &p, &a, depth, ds);
            let w = BezierWorst { span: j, ..w };
            let e = if e.is_nan() { f64::INFINITY } else { e };
            // cut further where the hull is too coarse to show the bound, down to pieces of
            // 2^-BEZIER_DEPTH of a span; a piece that still exceeds it there refuses the curve
            if (e > GPU_BOUND || depth < BEZIER_SPLITS) && depth < BEZIER_DEPTH && budget > 0 {
                budget -= 1;
                let (hp, ha) = (halves(p), halves(a));
                todo.push((hp[0], ha[0], depth + 1));
                todo.push((hp[1], ha[1], depth + 1));
                continue;
            }
            if e > worst.0 {
                worst = (e, w);
            }
            if e > GPU_BOUND {
                return worst;
            }
        }
    }
    worst
}

/// [`bezier_estimate`] over one piece of a span, `2^-depth` of it: its Bernstein
/// coefficients `p` and those `a` of `Σ B_k |P_k|`.
fn piece_estimate(
    chart: Chart,
    p: &[[f64; 2]; 4],
    a: &[[f64; 2]; 4],
    depth: u32,
    ds: f64,
) -> (f64, BezierWorst) {
    // the hull: |v_c| between lo and hi, Σ B_k |P_k| at most sum
    let (mut lo, mut hi, mut sum) = ([0.0f64; 2], [0.0f64; 2], [0.0f64; 2]);
    // |dv_c/ds| on the piece: its derivative's Bernstein coefficients 3Δp, in the
    // span's parameter (the piece is 2^-depth of it)
    let dmax: [f64; 2] = std::array::from_fn(|c| {
        let steep = (0..3)
            .map(|k| (p[k + 1][c] - p[k][c]).abs())
            .fold(0.0, f64::max);
        3.0 * steep * 2f64.powi(depth as i32)
    });
    for c in 0..2 {
        let min = p.iter().map(|q| q[c]).fold(f64::INFINITY, f64::min);
        let max = p.iter().map(|q| q[c]).fold(f64::NEG_INFINITY, f64::max);
        hi[c] = min.abs().max(max.abs());
        lo[c] = if min <= 0.0 && max >= 0.0 {
            0.0
        } else {
            min.abs().min(max.abs())
        };
        sum[c] = a.iter().map(|q| q[c]).fold(0.0, f64::max);
    }
    let (rad_lo, rad_hi) = match chart {
        Chart::Hyperbolic => (
            1.0 + lo[0] * lo[0] + lo[1] * lo[1],
            1.0 + hi[0] * hi[0] + hi[1] * hi[1],
        ),
        Chart::Sphere { .. } => (
            1.0 - hi[0] * hi[0] - hi[1] * hi[1],
            1.0 - lo[0] * lo[0] - lo[1] * lo[1],
        ),
        Chart::Lorentzian { .. } => (
            1.0 + lo[0] * lo[0] - hi[1] * hi[1],
            1.0 + hi[0] * hi[0] - lo[1] * lo[1],
        ),
    };
    // per component of v: the sum and the parameter s
    let dv: [f64; 2] = std::array::from_fn(|c| EPS32 * (BZ_SUM * sum[c] + BZ_PARAM * dmax[c] * ds));
    let dv2 = (dv[0] * dv[0] + dv[1] * dv[1]).sqrt();
    let v2 = hi[0] * hi[0] + hi[1] * hi[1];
    let root_hi = rad_hi.max(0.0).sqrt();
    // the rows of (b₀ b₁ a) are orthonormal: |δq|∞ ≤ |(δv, δ√ρ)|₂, and
    // δ√ρ ≤ |∇√ρ|·|δv| + |δv|²/(2√ρ) + (rounding of ρ)/(2√ρ), |∇√ρ| = |v|/√ρ
    // (below 1 on H₀²); √δρ where that is smaller
    let dq = if rad_lo > 0.0 {
        let root_lo = rad_lo.sqrt();
        let grad = (v2.sqrt() / root_lo).min(if chart == Chart::Hyperbolic {
            1.0
        } else {
            f64::INFINITY
        });
        let drad = 2.0 * v2.sqrt() * dv2 + dv2 * dv2 + BZ_ROUND * EPS32 * (1.0 + v2);
        let dsqrt = (grad * dv2
            + dv2 * dv2 / (2.0 * root_lo)
            + BZ_ROUND * EPS32 * (1.0 + v2) / (2.0 * root_lo))
            .min(drad.sqrt())
            + EPS32 * root_hi;
        (dv2 * dv2 + dsqrt * dsqrt).sqrt() + BZ_ROUND * EPS32 * (v2.sqrt() + root_hi)
    } else {
        f64::INFINITY
    };
    // the smallest max(1, |q|∞) there
    let size = match chart {
        Chart::Hyperbolic => rad_lo.max(1.0).sqrt(),
        Chart::Sphere { .. } => 1.0,
        Chart::Lorentzian { .. } => lo[0].max(((1.0 + lo[0] * lo[0]) / 2.0).sqrt()).max(1.0),
    };
    // the f64 set-up: the control points from the keys, as the other methods' K²
    let setup = EPS64 * (1.0 + hi[0].max(hi[1])).powi(2);
    let dp = dq;
    let e = dp / size + setup;
    (
        e,
        BezierWorst {
            span: 0,
            radicand: rad_lo,
            plane: sum[0].max(sum[1]),
            size,
        },
    )
}

/// Why the tables of a set of curves could not be built.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// A curve beyond the range of the f32 error bound.
    #[error(transparent)]
    Range(#[from] RangeError),
    /// A curve of a method the shader does not evaluate (lerp, the spline).
    #[error("the GPU does not evaluate {method} curves: evaluate it on the CPU backend")]
    Method { method: slerpscope_core::Method },
    /// A sample plan with `plan` segments for a curve of `curve` segments.
    #[error("the plan has {plan} segments but the curve {curve}")]
    PlanMismatch { plan: usize, curve: usize },
}

/// A curve for which the GPU cannot promise its bound [`GPU_BOUND`]: its space and the
/// [`Estimate`] of its error, which names what makes it large.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("{}", range_message(self))]
pub struct RangeError {
    pub space: Space,
    pub estimate: Estimate,
}

fn range_message(e: &RangeError) -> String {
    let est = &e.estimate;
    let amp = est.antipodal.map_or(0.0, |(_, a)| a);
    let (what, k) = est.far;
    let cause = if let Some(bz) = est.bezier {
        if bz.radicand <= 0.0 {
            format!(
                "the smoothed curve may come to the edge of its chart in span {} (the lift's radicand is bounded there only by {}), where f32's square root loses its digits",
                bz.span,
                fmt_num(bz.radicand.max(-1e300))
            )
        } else {
            format!(
                "span {} sums plane coordinates of up to {} to points of size {}",
                bz.span,
                fmt_num((bz.plane * 10.0).round() / 10.0),
                fmt_num((bz.size * 10.0).round() / 10.0)
            )
        }
    } else if est.thin > 1.0
        && EPS32 * est.base * est.thin >= (EPS64 * k * k).max(2.0 * EPS32 * amp)
    {
        format!(
            "its sums cancel: points {}× smaller than the terms they are summed from",
            fmt_num((est.thin * 10.0).round() / 10.0)
        )
    } else if EPS64 * k * k >= 2.0 * EPS32 * amp {
        let lim = coordinate_limit(est.base + 2.0 * amp);
        format!(
            "{what} has a coordinate of {} (distance {} from the origin); the limit is {} (distance {})",
            fmt_num((k * 10.0).round() / 10.0),
            fmt_num((distance_of(k) * 100.0).round() / 100.0),
            fmt_num(lim.floor()),
            fmt_num((distance_of(lim) * 100.0).round() / 100.0),
        )
    } else {
        let (i, a) = est.antipodal.unwrap_or((0, 0.0));
        format!(
            "the outer slerp of squad between keys {i} and {} comes within {} rad of antipodal ends",
            i + 1,
            fmt_num(((1.0 / a) * 1e4).round() / 1e4)
        )
    };
    format!(
        "the GPU (f32) keeps its error bound {}·max(1,|q|) only where its a-priori estimate stays below it: on this {} curve {cause}, so the estimate is {:.1e}; evaluate it on the CPU",
        fmt_num(GPU_BOUND),
        e.space.name(),
        est.error
    )
}

/// Why the GPU cannot evaluate `curve` within [`GPU_BOUND`], or `None` when it can: where
/// [`gpu_estimate`] exceeds the bound. The renderer draws such curves from the CPU;
/// `sample --backend gpu` refuses them.
#[must_use]
pub fn gpu_range_error(curve: &AnyCurve) -> Option<RangeError> {
    let estimate = gpu_estimate(curve);
    // a NaN estimate refuses too
    (estimate.error.is_nan() || estimate.error > GPU_BOUND).then_some(RangeError {
        space: curve.space(),
        estimate,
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
    /// Per segment: whether its blocks carry the Gram matrix (squad on a Minkowski space).
    seg_gram: Vec<bool>,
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
    bezier_control(b)
        .iter()
        .map(|[p0, p1, p2, p3]| SpanGpu {
            p01: [p0[0] as f32, p0[1] as f32, p1[0] as f32, p1[1] as f32],
            p23: [p2[0] as f32, p2[1] as f32, p3[0] as f32, p3[1] as f32],
        })
        .collect()
}

/// The Bézier control points of each span in f64 (what [`bezier_spans`] rounds).
fn bezier_control(b: &Bezier) -> Vec<[[f64; 2]; 4]> {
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
            [p0, p1, p2, p3]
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
                Parts::Cpu => {
                    return Err(TableError::Method {
                        method: ec.curve.method(),
                    })
                }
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
                    Parts::Bezier(_) | Parts::Cpu => (None, None),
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
                t.seg_gram.push(inner.is_some() && space.is_minkowski());
                t.total += written as u64;
            }
            t.curve_ranges.push((start, t.total - start));
        }
        Ok(t)
    }

    /// One [`SegmentGpu`] per segment of every curve, in order.
    #[must_use]
    pub fn segments(&self) -> &[SegmentGpu] {
        &self.segments
    }

    /// One [`CurveGpu`] per curve.
    #[must_use]
    pub fn curves(&self) -> &[CurveGpu] {
        &self.curves
    }

    /// The Bézier spans of the chapter-4 curves (a curve's first is `CurveGpu.kind[3]`).
    #[must_use]
    pub fn spans(&self) -> &[SpanGpu] {
        &self.spans
    }

    /// Per curve: the output index of its first sample and its number of samples.
    #[must_use]
    pub fn curve_ranges(&self) -> &[(u64, u64)] {
        &self.curve_ranges
    }

    /// The blocks that cover output samples `[g0, g1)`.
    #[must_use]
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
                let mut b = BlockGpu {
                    seg: si as u32,
                    k0: k,
                    count,
                    out: (first + k as u64) as u32,
                    ..Default::default()
                };
                let kf = key.as_ref().map(|a| frame(a, *n, k));
                let inf = inner.as_ref().map(|a| frame(a, *n, k));
                if let Some((p, t)) = kf {
                    (b.key_p, b.key_t) = (f4(&p), f4(&t));
                }
                if let Some((p, t)) = inf {
                    (b.inner_p, b.inner_t) = (f4(&p), f4(&t));
                }
                if let (true, Some(a), Some((p, t)), Some((pi, ti))) =
                    (self.seg_gram[si], key, kf, inf)
                {
                    let sp = a.space();
                    b.gram = [
                        cosine(sp, &p, &pi),
                        cosine(sp, &p, &ti),
                        cosine(sp, &t, &pi),
                        cosine(sp, &t, &ti),
                    ];
                }
                out.push(b);
                k += count;
            }
        }
        out
    }

    /// Evaluates output samples `[g0, g1)` with the CPU mirror (f32).
    #[must_use]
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
