//! The slerp kernels and what every dense kernel shares (the output [`Component`]s, the
//! instruction sets [`Isa`]); the module docs of [`crate::dense`] describe them.

use super::precision::Precision;
use crate::arc::{Arc, Regime};
use crate::poly;
use crate::slerp::Variant;
use crate::space::Coords;

/// Independent recurrences (vector lanes).
pub const LANES: usize = 8;
/// Samples between exact re-seeds.
pub const RESEED: usize = 4096;
/// Samples per inner block (coefficients kept in L1).
const BLOCK: usize = 256;

/// An output component type.
pub trait Component: Copy + Default + Send + Sync + 'static {
    /// The precision dense squad fits its pieces for ([`DenseSquad`](super::DenseSquad)).
    const PRECISION: Precision = Precision::F64;

    fn from_f64(v: f64) -> Self;

    /// `combine` (the module's plain kernel) with non-temporal (streaming) stores where the
    /// CPU and the output allow it; `false` when not done. Same operations, same answers.
    #[inline(always)]
    fn combine_streaming(
        _q0: &[f64; 4],
        _us: &[f64; 4],
        _a: &[f64],
        _b: &[f64],
        _out: &mut [[Self; 4]],
    ) -> bool {
        false
    }
}

/// Outputs of at least this many samples (32 MB of f32) bypass the caches (streaming stores,
/// f32 on x86-64).
pub const STREAM_FROM: usize = 1 << 21;

thread_local! {
    /// Samples written by this thread with streaming stores (see [`streamed_samples`]).
    static STREAMED: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// How many samples this thread has written with streaming stores so far, for tests that
/// must know the streaming path ran. Added to once per call that streamed, never per sample.
#[doc(hidden)]
pub fn streamed_samples() -> usize {
    STREAMED.with(std::cell::Cell::get)
}

impl Component for f32 {
    const PRECISION: Precision = Precision::F32;

    #[inline(always)]
    fn from_f64(v: f64) -> Self {
        v as f32
    }

    #[inline(always)]
    fn combine_streaming(
        q0: &[f64; 4],
        us: &[f64; 4],
        a: &[f64],
        b: &[f64],
        out: &mut [[f32; 4]],
    ) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx") && (out.as_ptr() as usize) % 16 == 0 {
                // SAFETY: AVX is present (checked above), `out` is 16-byte aligned, and the
                // loop stays inside `out`, `a` and `b`.
                unsafe { stream_f32(q0, us, a, b, out) };
                return true;
            }
        }
        let _ = (q0, us, a, b, out);
        false
    }
}

/// `out[k] = (a[k] q₀ + b[k] u_s) as f32` with `_mm_stream_ps`: the operations of
/// [`combine`] (two products, one sum, one rounding to f32), in the same order.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn stream_f32(q0: &[f64; 4], us: &[f64; 4], a: &[f64], b: &[f64], out: &mut [[f32; 4]]) {
    use std::arch::x86_64::*;
    let q = _mm256_loadu_pd(q0.as_ptr());
    let u = _mm256_loadu_pd(us.as_ptr());
    let n = out.len().min(a.len()).min(b.len());
    let p = out.as_mut_ptr() as *mut f32;
    for k in 0..n {
        let r = _mm256_add_pd(
            _mm256_mul_pd(_mm256_set1_pd(*a.get_unchecked(k)), q),
            _mm256_mul_pd(_mm256_set1_pd(*b.get_unchecked(k)), u),
        );
        _mm_stream_ps(p.add(4 * k), _mm256_cvtpd_ps(r));
    }
    _mm_sfence();
}

impl Component for f64 {
    #[inline(always)]
    fn from_f64(v: f64) -> Self {
        v
    }
}

/// The implementation picked at run time, from the narrowest to the widest.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Isa {
    Baseline,
    Avx2,
    Avx512,
}

/// The widest [`Isa`] the kernels may use, as set by [`Isa::set_cap`] (`u8::MAX`: no cap).
static CAP: std::sync::atomic::AtomicU8 = std::sync::atomic::AtomicU8::new(u8::MAX);

impl Isa {
    /// Every implementation, narrowest first.
    pub const ALL: [Isa; 3] = [Isa::Baseline, Isa::Avx2, Isa::Avx512];

    /// Its name (`baseline`, `avx2`, `avx512`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Isa::Baseline => "baseline",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
        }
    }

    /// The implementation called `name`, if there is one.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Isa> {
        Isa::ALL.into_iter().find(|i| i.name() == name)
    }

    /// The widest the CPU supports (detected once).
    pub fn supported() -> Isa {
        static BEST: std::sync::OnceLock<Isa> = std::sync::OnceLock::new();
        *BEST.get_or_init(|| {
            #[cfg(target_arch = "x86_64")]
            {
                if std::arch::is_x86_feature_detected!("avx512f") {
                    return Isa::Avx512;
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    return Isa::Avx2;
                }
            }
            Isa::Baseline
        })
    }

    /// Caps, for the whole process, the implementation [`Isa::detect`] picks (to measure or
    /// test the narrower kernels on a wide CPU). The application sets it from its environment;
    /// this crate reads none.
    ///
    /// This is the crate's one piece of process-wide state, on purpose: the kernels are
    /// reached from every curve's `sample` (squad's `sample_range` among them), and threading
    /// an instruction set through every call would put it in every signature for the sake
    /// of benchmarks and tests. It only ever narrows the choice, and every implementation
    /// gives the same bits (`tests/dense.rs: every_instruction_set_gives_the_same_bits`), so
    /// changing it between two calls changes their speed, never their answers. Code that
    /// needs one set for one call passes it explicitly ([`slerp_with`], `squad_with`).
    pub fn set_cap(cap: Isa) {
        CAP.store(cap as u8, std::sync::atomic::Ordering::Relaxed);
    }

    /// The implementation the kernels use: the widest the CPU supports, within the cap.
    pub fn detect() -> Isa {
        let cap = CAP.load(std::sync::atomic::Ordering::Relaxed);
        Isa::ALL
            .into_iter()
            .rev()
            .find(|&i| i <= Isa::supported() && (i as u8) <= cap)
            .unwrap_or(Isa::Baseline)
    }
}

/// Everything the kernel needs of one arc sampled `n` times.
#[derive(Clone, Copy, Debug)]
pub struct DenseArc {
    q0: [f64; 4],
    /// `u / sin θ` (`u / sinh φ`; `u` parabolic), so that `q = a q₀ + s·u_s`.
    us: [f64; 4],
    sigma: f64,
    regime: Regime,
    delta: f64,
    end: [f64; 4],
    n: usize,
}

impl DenseArc {
    /// The kernel's set-up of `arc` sampled `n` times, read from the arc's own closed form
    /// (`q(h) = C(hθ) q₀ + S(hθ)/S(θ) u`, [`Arc::coefficients`]): `u/S(θ)` from
    /// [`Arc::sin_angle`], the step `θ/n` from [`Arc::angle`], and `σ = ι²` of the De Moivre
    /// step from [`Regime::iota_squared`].
    #[must_use]
    pub fn new(arc: &Arc, n: usize) -> DenseArc {
        let s1 = arc.sin_angle();
        let regime = arc.regime();
        DenseArc {
            q0: arc.q0(),
            us: arc.u().map(|v| v / s1),
            sigma: regime.iota_squared(),
            regime,
            delta: arc.angle() / n as f64,
            end: arc.q1(),
            n,
        }
    }
}

/// `(cos, sin)` of the regime at `x`, exactly (libm): [`Regime::trig`].
#[inline]
fn exact(regime: Regime, x: f64) -> (f64, f64) {
    regime.trig(x)
}

/// The coefficients `(a_k, s_k)` of samples `k0 .. k0+len` (`len ≤ BLOCK`), given the lane
/// states at `k0` (`c[l], s[l] = Z^(k0+l)`) and `Z^LANES = (cl, sl)`; leaves the states at
/// `k0 + len` (rounded up to a multiple of LANES).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn coefficients(
    c: &mut [f64; LANES],
    s: &mut [f64; LANES],
    cl: f64,
    sl: f64,
    sigma: f64,
    a: &mut [f64; BLOCK],
    b: &mut [f64; BLOCK],
    len: usize,
) {
    let steps = len.div_ceil(LANES);
    for j in 0..steps {
        let (aa, bb) = (
            &mut a[j * LANES..j * LANES + LANES],
            &mut b[j * LANES..j * LANES + LANES],
        );
        for l in 0..LANES {
            aa[l] = c[l];
            bb[l] = s[l];
            let (cn, sn) = (c[l] * cl + sigma * (s[l] * sl), s[l] * cl + c[l] * sl);
            c[l] = cn;
            s[l] = sn;
        }
    }
}

/// `out[k] = a[k] q₀ + b[k] u_s`, rounded to `T`.
#[inline(always)]
fn combine<T: Component>(q0: &[f64; 4], us: &[f64; 4], a: &[f64], b: &[f64], out: &mut [[T; 4]]) {
    for ((o, &ak), &bk) in out.iter_mut().zip(a).zip(b) {
        *o = [
            T::from_f64(ak * q0[0] + bk * us[0]),
            T::from_f64(ak * q0[1] + bk * us[1]),
            T::from_f64(ak * q0[2] + bk * us[2]),
            T::from_f64(ak * q0[3] + bk * us[3]),
        ];
    }
}

#[inline(always)]
fn slerp_generic<T: Component>(arc: &DenseArc, k_start: usize, out: &mut [[T; 4]]) {
    let mut a = [0.0f64; BLOCK];
    let mut b = [0.0f64; BLOCK];
    let (cl, sl) = exact(arc.regime, arc.delta * LANES as f64);
    let stream = out.len() >= STREAM_FROM;
    let mut streamed = 0;
    let mut k = k_start;
    let mut done = 0;
    while done < out.len() {
        // re-seed exactly at multiples of RESEED (and at the start)
        let mut c = [0.0; LANES];
        let mut s = [0.0; LANES];
        for l in 0..LANES {
            (c[l], s[l]) = exact(arc.regime, (k + l) as f64 * arc.delta);
        }
        let stop = ((k / RESEED + 1) * RESEED).min(k_start + out.len());
        while k < stop {
            let len = (stop - k).min(BLOCK);
            coefficients(&mut c, &mut s, cl, sl, arc.sigma, &mut a, &mut b, len);
            let o = &mut out[done..done + len];
            if stream && T::combine_streaming(&arc.q0, &arc.us, &a[..len], &b[..len], o) {
                streamed += len;
            } else {
                combine(&arc.q0, &arc.us, &a[..len], &b[..len], o);
            }
            done += len;
            k += len;
        }
    }
    if streamed > 0 {
        STREAMED.with(|c| c.set(c.get() + streamed));
    }
    // the end point is the key itself
    if k_start + out.len() == arc.n + 1 {
        if let Some(last) = out.last_mut() {
            *last = arc.end.map(T::from_f64);
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn slerp_avx2<T: Component>(arc: &DenseArc, k0: usize, out: &mut [[T; 4]]) {
    slerp_generic(arc, k0, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn slerp_avx512<T: Component>(arc: &DenseArc, k0: usize, out: &mut [[T; 4]]) {
    slerp_generic(arc, k0, out)
}

/// Samples `k0 .. k0 + out.len()` of `arc` (at `h = k/n`) into `out`, with `isa`.
pub fn slerp_with<T: Component>(isa: Isa, arc: &DenseArc, k0: usize, out: &mut [[T; 4]]) {
    match isa {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `Isa::detect` returns Avx2/Avx512 only when the CPU has the feature.
        Isa::Avx2 if std::arch::is_x86_feature_detected!("avx2") => unsafe {
            slerp_avx2(arc, k0, out)
        },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        Isa::Avx512 if std::arch::is_x86_feature_detected!("avx512f") => unsafe {
            slerp_avx512(arc, k0, out)
        },
        _ => slerp_generic(arc, k0, out),
    }
}

/// Samples `k = 0 .. out.len()` of one arc sampled `n` times (`out.len() ≤ n + 1`) with the
/// best implementation of this CPU.
pub fn slerp_into<T: Component>(arc: &Arc, n: usize, out: &mut [[T; 4]]) {
    slerp_with(Isa::detect(), &DenseArc::new(arc, n), 0, out)
}

// ---------------------------------------------------------------------------------------
// Branch-free polynomial atan / cos / sin in f64 (tables in `poly`), kept for users of the
// dense kernels; squad is in `squad` (re-exported by the module)

/// `atan t` for `t ∈ [0, 1]` in f64: `t > tan π/8` is reduced by `π/4 + atan((t−1)/(t+1))`,
/// then halved by `atan w = 2 atan(w / (1 + √(1 + w²)))` to `|w| ≤ 0.2`, and the Taylor series
/// to `w²³` (truncation < 1e-17).
#[inline(always)]
#[must_use]
pub fn atan_unit(t: f64) -> f64 {
    let big = t > 0.414_213_562_373_095_1;
    let w = if big { (t - 1.0) / (t + 1.0) } else { t };
    let base = if big {
        std::f64::consts::FRAC_PI_4
    } else {
        0.0
    };
    let w = w / (1.0 + (1.0 + w * w).sqrt());
    let z = w * w;
    // Horner in z of Σ (−1)^k z^k / (2k+1), k = 0..11
    const C: [f64; 12] = poly::ATAN;
    let mut h = C[11];
    for &c in C[..11].iter().rev() {
        h = c + z * h;
    }
    base + 2.0 * w * h
}

/// `atan2(y, x)` for `y ≥ 0`, branch-free.
#[inline(always)]
#[must_use]
pub fn atan2_pos(y: f64, x: f64) -> f64 {
    let ax = x.abs();
    let (num, den) = if y <= ax { (y, ax) } else { (ax, y) };
    let r = if den > 0.0 { atan_unit(num / den) } else { 0.0 };
    let a = if y <= ax {
        r
    } else {
        std::f64::consts::FRAC_PI_2 - r
    };
    if x < 0.0 {
        std::f64::consts::PI - a
    } else {
        a
    }
}

/// `(cos x, sin x)` for `|x| ≤ π/2` in f64: reduced to `|r| ≤ π/4` by the quarter turn, Taylor
/// to `r¹⁸` / `r¹⁹` (truncation < 2e-17).
#[inline(always)]
#[must_use]
pub fn cos_sin(x: f64) -> (f64, f64) {
    let q = x > std::f64::consts::FRAC_PI_4;
    let r = if q {
        std::f64::consts::FRAC_PI_2 - x
    } else {
        x
    };
    let z = r * r;
    // Horner with the exact reciprocal factorials
    const CC: [f64; 10] = poly::COS;
    const SS: [f64; 10] = poly::SIN;
    let mut hc = CC[9];
    let mut hs = SS[9];
    for k in (0..9).rev() {
        hc = CC[k] + z * hc;
        hs = SS[k] + z * hs;
    }
    let (c, s) = (hc, r * hs);
    if q {
        (s, c)
    } else {
        (c, s)
    }
}

/// Many arcs at once on `threads` threads (std threads, each taking a contiguous share of the
/// arcs): `arcs[i]` sampled `n` times into `outs[i]`.
pub fn slerp_batch<T: Component>(arcs: &[Arc], n: usize, outs: &mut [Vec<[T; 4]>], threads: usize) {
    let isa = Isa::detect();
    let threads = threads.max(1).min(arcs.len().max(1));
    let per = arcs.len().div_ceil(threads);
    std::thread::scope(|sc| {
        for (ac, oc) in arcs.chunks(per).zip(outs.chunks_mut(per)) {
            sc.spawn(move || {
                for (a, o) in ac.iter().zip(oc.iter_mut()) {
                    o.resize(n + 1, [T::default(); 4]);
                    slerp_with(isa, &DenseArc::new(a, n), 0, o);
                }
            });
        }
    });
}

/// The variant that these kernels compute (for tables): De Moivre.
pub const VARIANT: Variant = Variant::DeMoivre;

/// Samples of `arc` as `[w,x,y,z]` f64 by the exact closed form (for tests: the reference).
#[must_use]
pub fn reference(arc: &Arc, n: usize, k: usize) -> Coords {
    crate::slerp::eval_arc(arc, Variant::Definition, k as f64 / n as f64)
}
