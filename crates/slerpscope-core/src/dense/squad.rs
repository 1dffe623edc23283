//! Dense squad / MSquad (re-exported in [`crate::dense`]): the samples `q(k/N)` of one segment
//! of a [`Squad`] on any of the five spaces, at about the speed of dense slerp.
//!
//! **Method.** A segment of squad,
//! `q(h) = slerp(slerp(q_i, q_{i+1}, h), slerp(s_i, s_{i+1}, h), 2h(1−h))`, is analytic in `h`
//! wherever its outer slerp exists (its coefficients `sin(τθ)/sin θ` are analytic functions of
//! the generalised cosine `c` on `c > −1`, through the elliptic, parabolic and hyperbolic
//! regimes alike). The segment `[0, 1]` is cut into `P` dyadic pieces (`P = 1, 2, 4, …, 64`,
//! bisected where needed); on each piece the four coordinates are interpolated at the
//! `D + 1` Chebyshev–Lobatto points `x_j = cos(πj/D)` of the piece (`D = 24` for f64 output,
//! `16` for f32) from the closed forms (the inner slerps by [`crate::Arc::eval`], the outer one
//! in its chord form, see `DenseSquad::node`), truncated to the least degree of
//! [`KERNEL_DEGREES`] whose dropped Chebyshev coefficients are negligible, converted to a
//! polynomial in the local variable `x ∈ [−1, 1]` and evaluated per sample by Horner's scheme
//! with fused multiply-adds, sixteen samples (one vector of lanes per coordinate) at a time.
//!
//! **Error bound.** With `s = max(1, |q|∞)` (the least over the piece's nodes) and the tolerance
//! `τ_fit` of the output type (`2e-14` for f64, `2e-8` for f32), a piece is accepted only when
//! 1. its last two Chebyshev coefficients are below `τ_fit·s/8` (for coefficients decaying at
//!    least geometrically, as those of an analytic function do, the interpolation error is
//!    about the neglected tail: the estimate), and the coefficients dropped by the truncation
//!    sum below `τ_fit·s/4`,
//! 2. at three check points between the nodes (next to both ends, where the interpolation error
//!    of Lobatto points is largest, and in the middle) the truncated polynomial is within
//!    `τ_fit·s` of the closed form (the run-time validation),
//! 3. Horner's rounding bound `(deg+1)·u·Σ|a_m|` (`u = 2⁻⁵³`, one rounding per fused step) of
//!    its monomial coefficients is below `τ_fit·s/4`, and the outer slerp's `c` stays above
//!    `−1/2` at all nodes and check points,
//!
//! else it is bisected; a segment that still fails at 64 pieces (or is sampled fewer times than
//! the fit would cost, or lies farther out on a Minkowski space than `|q|∞ = 8` for f64
//! output or `10⁵` for f32: [`Precision::far`]) is evaluated exactly, sample by sample ([`Curve::eval_segment`], which also reports an outer
//! slerp that does not exist). So an f64 sample is within about `2τ_fit·s` plus the closed
//! forms' own rounding of the scalar squad — the bound stated and tested is `1e-13·s` — and an
//! f32 sample within `τ_fit·s` plus its rounding (`2⁻²⁴|q|∞`): `≤ 2e-7·s`. The samples are not
//! projected onto the quadric: they are within that distance of the exact point, which lies on
//! it (a projection would cost a square root and a division per sample). The end samples
//! `k = 0` and `k = N` are the keys themselves. `tests/dense_squad.rs` measures the bound for N
//! from 2 to 10⁶ on every space, and in hard regimes (near-antipodal keys, tiny segments, keys
//! at distance 6, huge and tiny boosts).
//!
//! **Portability.** The same plain Rust loop is compiled three times like the slerp kernels
//! (baseline, AVX2+FMA, AVX-512) and picked by [`Isa`]; the fused multiply-add
//! ([`f64::mul_add`], correctly rounded by definition) gives bit-identical answers on all three
//! (the baseline build calls the C library's `fma`, which is slower).

use super::kernel::{Component, Isa};
use super::precision::{Precision, KERNEL_DEGREES};
use crate::curve::Curve;
use crate::error::Result;
use crate::space::Coords;
use crate::squad::Squad;

/// At most this many bisections (64 pieces) before a segment is evaluated exactly.
pub const MAX_DEPTH: u32 = 6;

/// One piece `h ∈ [j/2ᴸ, (j+1)/2ᴸ]`: the monomial coefficients in `x = k·alpha − beta`.
#[derive(Clone, Debug)]
struct Piece {
    level: u32,
    index: u64,
    alpha: f64,
    beta: f64,
    /// The monomial coefficients `a_0 … a_deg` (four coordinates each).
    coef: Vec<[f64; 4]>,
}

/// The set-up of one squad segment sampled `n` times: its pieces, or the exact fallback.
#[derive(Clone, Debug)]
pub struct DenseSquad<'a> {
    squad: &'a Squad,
    segment: usize,
    n: usize,
    precision: Precision,
    pieces: Vec<Piece>,
    /// `true`: every sample is the definition itself (see the module docs for when).
    exact: bool,
    first: Coords,
    last: Coords,
}

/// The fixed tables of one fit degree `D`: the Lobatto points, the interpolation matrix
/// (values → Chebyshev coefficients) and the monomial coefficients of `T_0 … T_D`.
struct Tables {
    nodes: Vec<f64>,
    /// Row `k`: `c_k = Σ_j dct[k][j] v_j`.
    dct: Vec<Vec<f64>>,
    mono: Vec<Vec<f64>>,
}

impl Tables {
    fn new(d: usize) -> Tables {
        let pi = std::f64::consts::PI;
        let nodes = (0..=d).map(|j| (pi * j as f64 / d as f64).cos()).collect();
        let dct = (0..=d)
            .map(|k| {
                let f = if k == 0 || k == d { 1.0 } else { 2.0 } / d as f64;
                (0..=d)
                    .map(|j| {
                        let w = if j == 0 || j == d { 0.5 } else { 1.0 };
                        f * w * (pi * ((j * k) % (2 * d)) as f64 / d as f64).cos()
                    })
                    .collect()
            })
            .collect();
        Tables {
            nodes,
            dct,
            mono: chebyshev_monomials(d),
        }
    }

    fn get(precision: Precision) -> &'static Tables {
        static F64: std::sync::OnceLock<Tables> = std::sync::OnceLock::new();
        static F32: std::sync::OnceLock<Tables> = std::sync::OnceLock::new();
        match precision {
            Precision::F64 => F64.get_or_init(|| Tables::new(Precision::F64.degree())),
            Precision::F32 => F32.get_or_init(|| Tables::new(Precision::F32.degree())),
        }
    }

    /// The Chebyshev coefficients of the interpolant of `values` (at [`Tables::nodes`]).
    fn chebyshev(&self, values: &[Coords]) -> Vec<Coords> {
        self.dct
            .iter()
            .map(|row| {
                let mut s = [0.0; 4];
                for (w, v) in row.iter().zip(values) {
                    for i in 0..4 {
                        s[i] += w * v[i];
                    }
                }
                s
            })
            .collect()
    }
}

/// The monomial coefficients of `T_0 … T_d` (row `k`: `T_k`), exact in f64 for `d ≤ 20`.
fn chebyshev_monomials(d: usize) -> Vec<Vec<f64>> {
    let mut t = vec![vec![0.0; d + 1]; d + 1];
    t[0][0] = 1.0;
    if d >= 1 {
        t[1][1] = 1.0;
    }
    for k in 2..=d {
        for m in 0..=d {
            let up = if m >= 1 { 2.0 * t[k - 1][m - 1] } else { 0.0 };
            t[k][m] = up - t[k - 2][m];
        }
    }
    t
}

fn inf_norm(q: &Coords) -> f64 {
    q.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

impl<'a> DenseSquad<'a> {
    /// The set-up of segment `segment` of `squad` sampled `n` times (`h = k/n`) for output of
    /// `precision`: the pieces fitted and validated as the module docs describe. Where the
    /// outer slerp comes near its singularity or does not exist, the segment is left to the
    /// exact evaluation, which reports the definition's error ([`DenseSquad::sample_with`]).
    ///
    /// # Panics
    /// If `segment` is not a segment of `squad` or `n = 0`.
    #[must_use]
    pub fn new(squad: &'a Squad, segment: usize, n: usize, precision: Precision) -> DenseSquad<'a> {
        assert!(n > 0, "a segment is sampled at least once");
        let arc = &squad.key_arcs()[segment];
        let mut ds = DenseSquad {
            squad,
            segment,
            n,
            precision,
            pieces: Vec::new(),
            exact: true,
            first: arc.q0(),
            last: arc.q1(),
        };
        let d = precision.degree();
        // a fit costs about D + 4 exact evaluations per piece: not worth it for short runs
        if n + 1 < 4 * (d + 4) {
            return ds;
        }
        let tables = Tables::get(precision);
        // dyadic pieces, depth first, left to right
        let mut stack = vec![(0u32, 0u64)];
        while let Some((level, index)) = stack.pop() {
            match ds.fit(level, index, tables) {
                Some(p) => ds.pieces.push(p),
                None if level < MAX_DEPTH => {
                    stack.push((level + 1, 2 * index + 1));
                    stack.push((level + 1, 2 * index));
                }
                None => {
                    ds.pieces.clear();
                    return ds;
                }
            }
        }
        ds.exact = false;
        ds
    }

    /// Whether every sample is evaluated exactly (no fit: short run, or a segment the pieces do
    /// not resolve).
    #[must_use]
    pub fn is_exact(&self) -> bool {
        self.exact
    }

    /// The number of polynomial pieces (0 when exact).
    #[must_use]
    pub fn pieces(&self) -> usize {
        self.pieces.len()
    }

    /// The point at `h` for the fit's nodes: the two inner slerps by the arcs' closed forms
    /// ([`crate::Arc::eval`]) and the outer slerp in its chord form
    /// `q = S((1−τ)θ)/S(θ)·a + S(τθ)/S(θ)·b` (`S` = sin, sinh, or `τ ↦ τ` at `c = 1`), with
    /// `c = ⟨a,b⟩/κ` (in twice the working precision on the Minkowski spaces) and
    /// `θ = acos c` / `acosh c`. The
    /// coefficients depend on `θ` only at second order (`S(τθ)/S(θ) = τ(1 + (1−τ²)θ²/6 + …)`),
    /// so the rounding of `c` near 1 does not matter; `None` where `c ≤ −1/2` (the outer slerp
    /// is near its singularity at `c = −1`, or does not exist).
    fn node(&self, h: f64) -> Option<Coords> {
        let space = self.squad.space();
        let a = self.squad.key_arcs()[self.segment].eval(h);
        let b = self.squad.inner_arcs()[self.segment].eval(h);
        // on the definite spaces |a| = |b| = 1 and the plain form is exact enough
        let c = if space.is_minkowski() {
            let (hi, lo) = space.form2(&a, &b);
            (hi + lo) / space.kappa()
        } else {
            space.form(&a, &b)
        };
        if c.is_nan() || c <= -0.5 {
            return None;
        }
        let tau = 2.0 * h * (1.0 - h);
        // β = S(τθ)/S(θ) and α = S((1−τ)θ)/S(θ), the latter as C(τθ) − c·β where that does
        // not cancel (elliptic with c > −1/2: α ≳ 0.2; hyperbolic up to φ = 1)
        let (alpha, beta) = if c < 1.0 {
            let th = c.acos();
            let (st, ct) = (tau * th).sin_cos();
            let s1 = th.sin();
            let beta = if s1 > 0.0 { st / s1 } else { tau };
            (ct - c * beta, beta)
        } else if c > 1.0 {
            let ph = c.acosh();
            let s1 = ph.sinh();
            let beta = (tau * ph).sinh() / s1;
            if ph > 1.0 {
                (((1.0 - tau) * ph).sinh() / s1, beta)
            } else {
                ((tau * ph).cosh() - c * beta, beta)
            }
        } else {
            (1.0 - tau, tau)
        };
        let q: Coords = std::array::from_fn(|i| alpha * a[i] + beta * b[i]);
        q.iter().all(|v| v.is_finite()).then_some(q)
    }

    /// The fit of piece `index` of level `level`, or `None` where it fails a test.
    fn fit(&self, level: u32, index: u64, tables: &Tables) -> Option<Piece> {
        let d = self.precision.degree();
        let width = 1.0 / (1u64 << level) as f64;
        let (a, b) = (index as f64 * width, (index + 1) as f64 * width);
        let (mid, half) = ((a + b) / 2.0, (b - a) / 2.0);
        let space = self.squad.space();
        let h_of = |x: f64| (mid + half * x).clamp(0.0, 1.0);
        let mut values = Vec::with_capacity(d + 1);
        let mut scale = f64::INFINITY;
        let mut far = 0.0f64;
        for &x in &tables.nodes {
            let v = self.node(h_of(x))?;
            far = far.max(inf_norm(&v));
            scale = scale.min(inf_norm(&v).max(1.0));
            values.push(v);
        }
        if space.is_minkowski() && far > self.precision.far() {
            return None;
        }
        let tol = self.precision.tolerance() * scale;
        let c = tables.chebyshev(&values);
        // 1. the interpolant has converged: its last two coefficients are negligible
        if inf_norm(&c[d]).max(inf_norm(&c[d - 1])) * 8.0 > tol {
            return None;
        }
        // the least kernel degree whose dropped coefficients sum below tol/4
        let mut dropped = 0.0;
        let mut deg = d;
        for k in (0..=d).rev() {
            dropped += inf_norm(&c[k]);
            if dropped * 4.0 > tol {
                break;
            }
            if KERNEL_DEGREES.contains(&k.saturating_sub(1)) && k >= 1 {
                deg = k - 1;
            }
        }
        // monomial coefficients in x of the truncation to degree `deg`
        let mut a_m = vec![[0.0f64; 4]; deg + 1];
        for (k, ck) in c[..=deg].iter().enumerate() {
            for (m, am) in a_m.iter_mut().enumerate().take(k + 1) {
                let t = tables.mono[k][m];
                for i in 0..4 {
                    am[i] += ck[i] * t;
                }
            }
        }
        // 3. Horner's rounding (one rounding per fused step): (deg+1)·u·Σ|a_m| ≤ tol/4
        let kappa: f64 = a_m.iter().map(inf_norm).sum();
        if (deg + 1) as f64 * (f64::EPSILON / 2.0) * kappa * 4.0 > tol {
            return None;
        }
        // 2. the polynomial that will be evaluated, at check points halfway (in angle)
        // between nodes next to x = 1, x = −1 and in the middle, against the exact value
        for j in [0, d / 2, d - 1] {
            let x = (std::f64::consts::PI * (j as f64 + 0.5) / d as f64).cos();
            let exact = self.node(h_of(x))?;
            let mut p = a_m[deg];
            for am in a_m[..deg].iter().rev() {
                for i in 0..4 {
                    p[i] = p[i].mul_add(x, am[i]);
                }
            }
            let e = (0..4).map(|i| (p[i] - exact[i]).abs()).fold(0.0, f64::max);
            if e > tol {
                return None;
            }
        }
        // x = (k/n − mid)/half = k·alpha − beta
        let alpha = 1.0 / (self.n as f64 * half);
        let beta = mid / half;
        Some(Piece {
            level,
            index,
            alpha,
            beta,
            coef: a_m,
        })
    }

    /// The first sample index of the piece (`⌈j·n/2ᴸ⌉`, exact in integers).
    fn piece_start(&self, p: &Piece) -> usize {
        let num = p.index as u128 * self.n as u128;
        let den = 1u128 << p.level;
        num.div_ceil(den) as usize
    }

    /// Samples `k0 .. k0 + out.len()` (`h = k/n`, `k0 + out.len() ≤ n + 1`) with `isa`.
    ///
    /// # Errors
    /// Those of [`Curve::eval_segment`] where the segment is evaluated exactly.
    ///
    /// # Panics
    /// If the samples run past `k = n`.
    pub fn sample_with<T: Component>(&self, isa: Isa, k0: usize, out: &mut [[T; 4]]) -> Result<()> {
        let k1 = k0 + out.len();
        assert!(k1 <= self.n + 1, "samples past k = n");
        if self.exact {
            for (k, o) in (k0..k1).zip(out.iter_mut()) {
                let q = self
                    .squad
                    .eval_segment(self.segment, k as f64 / self.n as f64)?;
                *o = q.map(T::from_f64);
            }
        } else {
            for (pi, p) in self.pieces.iter().enumerate() {
                let s = self.piece_start(p);
                let e = self
                    .pieces
                    .get(pi + 1)
                    .map_or(self.n + 1, |q| self.piece_start(q));
                let (lo, hi) = (s.max(k0), e.min(k1));
                if lo < hi {
                    run_with(isa, p, lo, &mut out[lo - k0..hi - k0]);
                }
            }
        }
        // the end samples are the keys
        if k0 == 0 {
            if let Some(o) = out.first_mut() {
                *o = self.first.map(T::from_f64);
            }
        }
        if k1 == self.n + 1 {
            if let Some(o) = out.last_mut() {
                *o = self.last.map(T::from_f64);
            }
        }
        Ok(())
    }
}

/// Samples per step of [`horner_run`]: sixteen lanes per coordinate, four coordinates.
const STEP: usize = 16;

/// `out[i] = P(x_k)` for `k = k0 + i`, `x_k = k·alpha − beta`, by Horner with fused
/// multiply-adds: [`STEP`] samples at a time, one vector of lanes per coordinate (`k` is
/// formed as `k_base + l`, exact in f64, so every lane performs the very operations of the
/// one-at-a-time loop that finishes the run, and both give the same bits).
#[inline(always)]
fn horner_run<T: Component, const M: usize>(
    coef: &[[f64; 4]; M],
    alpha: f64,
    beta: f64,
    k0: usize,
    out: &mut [[T; 4]],
) {
    let len = out.len();
    let offsets: [f64; STEP] = std::array::from_fn(|l| l as f64);
    let mut i = 0;
    while i + STEP <= len {
        let base = (k0 + i) as f64;
        let mut x = [0.0f64; STEP];
        for l in 0..STEP {
            x[l] = (base + offsets[l]) * alpha - beta;
        }
        let mut acc = [[0.0f64; STEP]; 4];
        for (c, a) in acc.iter_mut().enumerate() {
            *a = [coef[M - 1][c]; STEP];
        }
        for m in (0..M - 1).rev() {
            for (c, a) in acc.iter_mut().enumerate() {
                let cm = coef[m][c];
                for l in 0..STEP {
                    a[l] = a[l].mul_add(x[l], cm);
                }
            }
        }
        for (l, o) in out[i..i + STEP].iter_mut().enumerate() {
            *o = [
                T::from_f64(acc[0][l]),
                T::from_f64(acc[1][l]),
                T::from_f64(acc[2][l]),
                T::from_f64(acc[3][l]),
            ];
        }
        i += STEP;
    }
    while i < len {
        let x = (k0 + i) as f64 * alpha - beta;
        let mut acc = [
            coef[M - 1][0],
            coef[M - 1][1],
            coef[M - 1][2],
            coef[M - 1][3],
        ];
        for m in (0..M - 1).rev() {
            for l in 0..4 {
                acc[l] = acc[l].mul_add(x, coef[m][l]);
            }
        }
        out[i] = acc.map(T::from_f64);
        i += 1;
    }
}

#[inline(always)]
fn run_generic<T: Component>(p: &Piece, k0: usize, out: &mut [[T; 4]]) {
    macro_rules! run {
        ($m:literal) => {{
            let c: &[[f64; 4]; $m] = p.coef.as_slice().try_into().expect("kernel degree");
            horner_run(c, p.alpha, p.beta, k0, out)
        }};
    }
    match p.coef.len() {
        9 => run!(9),
        11 => run!(11),
        13 => run!(13),
        15 => run!(15),
        17 => run!(17),
        19 => run!(19),
        21 => run!(21),
        23 => run!(23),
        25 => run!(25),
        m => unreachable!("no kernel for {m} coefficients"),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn run_avx2<T: Component>(p: &Piece, k0: usize, out: &mut [[T; 4]]) {
    run_generic(p, k0, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn run_avx512<T: Component>(p: &Piece, k0: usize, out: &mut [[T; 4]]) {
    run_generic(p, k0, out)
}

fn run_with<T: Component>(isa: Isa, p: &Piece, k0: usize, out: &mut [[T; 4]]) {
    match isa {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: AVX2 and FMA are checked at run time.
        Isa::Avx2
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma") =>
        unsafe { run_avx2(p, k0, out) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: AVX-512F (which implies FMA) is checked at run time.
        Isa::Avx512 if std::arch::is_x86_feature_detected!("avx512f") => unsafe {
            run_avx512(p, k0, out)
        },
        _ => run_generic(p, k0, out),
    }
}

/// Samples `k = 0 .. out.len()` of segment `segment` of `squad` (sampled `n` times,
/// `out.len() ≤ n + 1`) with `isa`, on any space: [`DenseSquad`] for the output type's
/// precision.
///
/// # Errors
/// Those of [`DenseSquad::sample_with`].
///
/// # Panics
/// If `segment` is not a segment of `squad`, `n = 0` or `out.len() > n + 1`.
pub fn squad_with<T: Component>(
    isa: Isa,
    squad: &Squad,
    segment: usize,
    n: usize,
    out: &mut [[T; 4]],
) -> Result<()> {
    DenseSquad::new(squad, segment, n, T::PRECISION).sample_with(isa, 0, out)
}

/// Runs at least this long are sampled by [`DenseSquad`] in [`Squad`]'s `sample_range` (for
/// the recurrence variants `de-moivre` and `fast-de-moivre`).
pub const SAMPLE_RANGE_FROM: usize = 512;

/// `Squad::sample_range` by the dense kernel with f64 output, or `None` where the scalar path
/// should run instead: a run shorter than [`SAMPLE_RANGE_FROM`], or a segment the pieces do
/// not resolve (there the scalar path is the faster exact one).
pub(crate) fn sample_range(
    squad: &Squad,
    segment: usize,
    n: usize,
    range: &std::ops::Range<usize>,
    out: &mut Vec<Coords>,
) -> Option<Result<()>> {
    if range.len() < SAMPLE_RANGE_FROM || range.end > n + 1 {
        return None;
    }
    let ds = DenseSquad::new(squad, segment, n, Precision::F64);
    if ds.is_exact() {
        return None;
    }
    let start = out.len();
    out.resize(start + range.len(), [0.0; 4]);
    Some(ds.sample_with(Isa::detect(), range.start, &mut out[start..]))
}
