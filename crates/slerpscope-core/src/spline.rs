//! The C² interpolating spline through keys at their times: scipy's `RotationSpline` on the
//! unit quaternions, and the same construction on the split quaternions and, through the
//! group acting on them, on S², H₀² and S₁².
//!
//! **The group spaces** (`quaternion`, `split`). Between keys `q_i` and `q_{i+1}` (sign-fixed)
//! the curve is `q(τ) = q_i exp(r(s)/2)`, `s = τ − T_i ∈ [0, Δ_i]`, where the "rotation
//! vector" `r(s) = c₃s³ + c₂s² + c₁s` is a cubic in the Lie algebra (the pure quaternions, or
//! the pure split quaternions) with `r(0) = 0` and `r(Δ_i) = ρ_i = 2 log(q_i⁻¹ q_{i+1})`.
//! The rate `ω` (body angular velocity, `dq/dτ = q ω/2`) and `dr/ds` are related by
//! `ω = J(r) ṙ`, `J(r) = I − k₁(σ) X + k₂(σ) X²`, where `X v = ½[r, v]` (the cross product on
//! the quaternions, its Lorentzian twin on the split quaternions), `σ = B(r, r)` with
//! `B(a, b) = −½(ab + ba)` (|r|² on the quaternions, `x² − y² − z²` on the split ones) and
//! `k₁ = (1 − cos √σ)/σ`, `k₂ = (√σ − sin √σ)/σ^{3/2}` — entire functions of σ, which for
//! σ < 0 read with cosh and sinh. The rates at the first and last keys are `ρ₀/Δ₀` and
//! `ρ_{K−2}/Δ_{K−2}`; those at the inner keys solve the block-tridiagonal system that makes
//! the angular acceleration `J(r) r̈ + (nonlinear term in ṙ)` continuous at every key,
//! iterated on the nonlinear term exactly as scipy's `RotationSpline._solve_for_angular_rates`
//! does (same first guess, same matrices; its test `1e-9·(1 + |ω|)` made unit-free as
//! `1e-9·(W + |ω|)`, `W` the largest rate, and the rates then iterated on until they have
//! settled to `1e-12·W`, damped by half where scipy's iteration circles instead), from N. Rusinkiewicz's
//! and N. Mayorov's "Smooth attitude interpolation" note that scipy cites. Every identity of
//! that derivation (`X³ = −σX`, `X²v = B(r,v) r − σ v`) holds in both algebras, so the
//! formulas carry over with σ in place of |r|². (scipy's series for one coefficient near
//! `r = 0`, `−1/60 + |r|²/12604`, has a typo for `/1260`; it changes nothing below 1e-4.)
//!
//! **The point spaces** (`sphere`, `hyperbolic`, `lorentzian`). The keys are lifted to the
//! group that acts on them by conjugation, `p = g p₀ g⁻¹` (SO(3) through the unit quaternions
//! on S², the Lorentz group through the unit split quaternions on H₀² and S₁²): `g₀ = 1`,
//! `g_{i+1} = √(p_{i+1} p_i⁻¹) g_i`, the smallest motion taking `p_i` to `p_{i+1}` (its
//! square root is ∝ `1 + p_{i+1}p_i⁻¹`, which conjugates `p_i` to `p_{i+1}`). The spline of
//! the lifts, applied to `p₀`, is the curve: C² because conjugation is smooth, on the surface
//! (and on its sheet) because conjugation by a unit (split) quaternion of the identity
//! component keeps every quadric and sheet. It exists where each `p_{i+1}p_i⁻¹` has a
//! logarithm: on S² for all but antipodal neighbours; on H₀² always; on S₁² where the
//! quotient has a positive real part or an elliptic (timelike) vector part — neighbours
//! with `⟨p_i, p_{i+1}⟩_L ≤ −1` (the pairs no MSlerp geodesic joins either) are refused,
//! naming them.
//!
//! At the keys (`h = 0` and `1`) the curve returns the keys exactly; elsewhere Minkowski
//! samples are projected back onto their quadric (as every other curve's) and checked by
//! the sampler.

use crate::algebra;
use crate::curve::{curve_keys, Curve};
use crate::error::{Error, Result};
use crate::space::{Coords, Point, Space};
use crate::times::KeyTimes;

type V3 = [f64; 3];
type M3 = [[f64; 3]; 3];

/// scipy's tolerance on the change of the rates between iterations: scipy stops when every
/// change is below `TOL·(1 + |ω|)` in the key times' unit. Here `TOL·(W + |ω|)`, `W` the
/// largest rate component, which does not depend on the unit of time; the step at which it
/// first passes is reported as the iteration count.
const TOL: f64 = 1e-9;
/// The iteration goes on until its change is below `SETTLED·W`: scipy's test can pass while
/// the rates still circle at ~1e-6 of themselves (property tests found keys on H₀² and S₁²
/// where they do), so a spline is accepted only once its rates have settled three orders
/// beyond it.
const SETTLED: f64 = 1e-12;
/// scipy stops after 10 iterations whether converged or not; this spline goes on to 512, then
/// tries the iteration damped by half for twice as long, and refuses the keys if the rates have
/// not settled by then.
const MAX_ITER: usize = 512;

/// The C² interpolating spline through K ≥ 2 keys at their times (module docs).
#[derive(Clone, Debug)]
pub struct KeySpline {
    space: Space,
    keys: Vec<Coords>,
    times: Option<KeyTimes>,
    durations: Vec<f64>,
    group: Space,
    lifts: Vec<Coords>,
    /// Per segment the coefficients of `s³`, `s²`, `s` of `r(s)`.
    coeffs: Vec<[V3; 3]>,
    iterations: usize,
    /// The unit of time of `durations` and `coeffs` (a power of two).
    unit: f64,
}

fn v(a: &Coords) -> V3 {
    [a[1], a[2], a[3]]
}
fn pure(a: &V3) -> Coords {
    [0.0, a[0], a[1], a[2]]
}
fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn scale(k: f64, a: V3) -> V3 {
    a.map(|x| k * x)
}
fn mat_vec(m: &M3, x: &V3) -> V3 {
    [0, 1, 2].map(|r| m[r][0] * x[0] + m[r][1] * x[1] + m[r][2] * x[2])
}
fn mat_mul(a: &M3, b: &M3) -> M3 {
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| (0..3).map(|k| a[r][k] * b[k][c]).sum()))
}
fn mat_sub(a: &M3, b: &M3) -> M3 {
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| a[r][c] - b[r][c]))
}

/// `X(a) b = ½[a, b]` in the algebra of `group`.
fn bracket(group: Space, a: &V3, b: &V3) -> V3 {
    let ab = algebra::mul(group, &pure(a), &pure(b));
    let ba = algebra::mul(group, &pure(b), &pure(a));
    [
        0.5 * (ab[1] - ba[1]),
        0.5 * (ab[2] - ba[2]),
        0.5 * (ab[3] - ba[3]),
    ]
}

/// `B(a, b) = −½(ab + ba)`: the dot product on the quaternions, `a₁b₁ − a₂b₂ − a₃b₃` on the
/// split quaternions.
fn form(group: Space, a: &V3, b: &V3) -> f64 {
    if group.is_minkowski() {
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2]
    } else {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }
}

fn bracket_matrix(group: Space, r: &V3) -> M3 {
    let cols = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]].map(|e| bracket(group, r, &e));
    [0, 1, 2].map(|row| [cols[0][row], cols[1][row], cols[2][row]])
}

/// The scalar functions of scipy's matrices as functions of `σ = B(r, r)` (|r|² on the
/// quaternions): the closed forms with cos/sin for σ > 0, cosh/sinh for σ < 0, and scipy's
/// series where `|r| ≤ 1e-4`.
struct Coefficients {
    /// `(1 − cos x)/x²`, `(x − sin x)/x³` of `J` (rotvec-dot to rate).
    j1: f64,
    j2: f64,
    /// `(1 − (x/2) cot(x/2))/x²` of `J⁻¹` (rate to rotvec-dot).
    a: f64,
    /// The nonlinear term's `(−x sin x − 2(cos x − 1))/x⁴`, `(−2x + 3 sin x − x cos x)/x⁵`.
    n1: f64,
    n2: f64,
}

fn coefficients(sigma: f64) -> Coefficients {
    let x = sigma.abs().sqrt();
    if x <= 1e-4 {
        return Coefficients {
            j1: 0.5 - sigma / 24.0,
            j2: 1.0 / 6.0 - sigma / 120.0,
            a: 1.0 / 12.0 + sigma / 720.0,
            n1: 1.0 / 12.0 - sigma / 180.0,
            n2: -1.0 / 60.0 + sigma / 1260.0,
        };
    }
    let (x2, x3, x4, x5) = (x * x, x * x * x, x * x * x * x, x * x * x * x * x);
    if sigma > 0.0 {
        let (s, c) = x.sin_cos();
        Coefficients {
            j1: (1.0 - c) / x2,
            j2: (x - s) / x3,
            a: (1.0 - 0.5 * x / (0.5 * x).tan()) / x2,
            n1: (-x * s - 2.0 * (c - 1.0)) / x4,
            n2: (-2.0 * x + 3.0 * s - x * c) / x5,
        }
    } else {
        let (s, c) = (x.sinh(), x.cosh());
        Coefficients {
            j1: (c - 1.0) / x2,
            j2: (s - x) / x3,
            a: (0.5 * x / (0.5 * x).tanh() - 1.0) / x2,
            n1: (x * s - 2.0 * (c - 1.0)) / x4,
            n2: (-2.0 * x + 3.0 * s - x * c) / x5,
        }
    }
}

const I3: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// `J(r)`: rotvec derivative to rate (scipy's `_rotvec_dot_to_angular_rate_matrix`).
fn rate_matrix(group: Space, r: &V3) -> M3 {
    let k = coefficients(form(group, r, r));
    let x = bracket_matrix(group, r);
    let x2 = mat_mul(&x, &x);
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| I3[i][j] - k.j1 * x[i][j] + k.j2 * x2[i][j]))
}

/// `J(r)⁻¹`: rate to rotvec derivative (scipy's `_angular_rate_to_rotvec_dot_matrix`).
fn rotvec_dot_matrix(group: Space, r: &V3) -> M3 {
    let k = coefficients(form(group, r, r));
    let x = bracket_matrix(group, r);
    let x2 = mat_mul(&x, &x);
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| I3[i][j] + 0.5 * x[i][j] + k.a * x2[i][j]))
}

/// The part of the angular acceleration quadratic in `ṙ` (scipy's
/// `_angular_acceleration_nonlinear_term`).
fn nonlinear_term(group: Space, r: &V3, rd: &V3) -> V3 {
    let k = coefficients(form(group, r, r));
    let dp = form(group, r, rd);
    let cp = bracket(group, r, rd);
    let ccp = bracket(group, r, &cp);
    let dccp = bracket(group, rd, &cp);
    add(
        scale(dp, add(scale(k.n1, cp), scale(k.n2, ccp))),
        scale(k.j2, dccp),
    )
}

/// Solves the 3×3 system `m x = b` by Gaussian elimination with partial pivoting; `None` if
/// it is singular.
fn solve3(m: &M3, b: &V3) -> Option<V3> {
    let mut a = [[0.0; 4]; 3];
    for r in 0..3 {
        a[r] = [m[r][0], m[r][1], m[r][2], b[r]];
    }
    for c in 0..3 {
        let p = (c..3).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c] == 0.0 || !a[p][c].is_finite() {
            return None;
        }
        a.swap(c, p);
        for r in c + 1..3 {
            let f = a[r][c] / a[c][c];
            let pivot = a[c];
            for (x, p) in a[r].iter_mut().zip(pivot).skip(c) {
                *x -= f * p;
            }
        }
    }
    let mut x = [0.0; 3];
    for r in (0..3).rev() {
        let s: f64 = (r + 1..3).map(|k| a[r][k] * x[k]).sum();
        x[r] = (a[r][3] - s) / a[r][r];
    }
    Some(x)
}

fn solve3m(m: &M3, b: &M3) -> Option<M3> {
    let cols: Vec<V3> = (0..3)
        .map(|c| solve3(m, &[b[0][c], b[1][c], b[2][c]]))
        .collect::<Option<_>>()?;
    Some([0, 1, 2].map(|r| [cols[0][r], cols[1][r], cols[2][r]]))
}

/// Block-tridiagonal solve (block Thomas): `sub[j] x_{j−1} + d_j x_j + sup[j] x_{j+1} = b_j`
/// (`sub[0]` and the last `sup` unused); `None` if a pivot block is singular.
fn solve_blocks(sub: &[M3], d: &[f64], sup: &[M3], b: &[V3]) -> Option<Vec<V3>> {
    let n = d.len();
    let mut cp: Vec<M3> = Vec::with_capacity(n);
    let mut yp: Vec<V3> = Vec::with_capacity(n);
    for j in 0..n {
        let diag = [0, 1, 2].map(|r| [0, 1, 2].map(|c| if r == c { d[j] } else { 0.0 }));
        let (s, rhs) = if j == 0 {
            (diag, b[0])
        } else {
            let lc = mat_mul(&sub[j], &cp[j - 1]);
            let ly = mat_vec(&sub[j], &yp[j - 1]);
            (mat_sub(&diag, &lc), [0, 1, 2].map(|r| b[j][r] - ly[r]))
        };
        cp.push(if j + 1 < n {
            solve3m(&s, &sup[j])?
        } else {
            [[0.0; 3]; 3]
        });
        yp.push(solve3(&s, &rhs)?);
    }
    let mut x = yp;
    for j in (0..n.saturating_sub(1)).rev() {
        let c = mat_vec(&cp[j], &x[j + 1]);
        x[j] = [0, 1, 2].map(|r| x[j][r] - c[r]);
    }
    Some(x)
}

impl KeySpline {
    /// The spline through `keys` at `times` (one per key; `None`: `0, 1, …, K−1`).
    ///
    /// # Errors
    /// [`Error::TooFewKeys`], [`Error::MixedSpaces`]; [`Error::Times`] for times that are
    /// not one per key; [`Error::KeyPair`] for neighbours whose quotient has no logarithm
    /// (antipodal on S², `⟨p,q⟩_L ≤ −1` on S₁², a split quotient with no logarithm) or
    /// whose rotation vector reaches the end of the range where the rate matrices exist
    /// (`|ρ| ≥ 2π`); [`Error::SplineRates`] where the rates do not converge.
    pub fn new(keys: &[Point], times: Option<KeyTimes>) -> Result<Self> {
        if let Some(t) = &times {
            t.check_keys(keys.len())?;
        }
        let (space, keys) = curve_keys(keys)?;
        let group = if space.is_minkowski() {
            Space::Split
        } else {
            Space::Quaternion
        };
        let pair_error = |i: usize, e: String| Error::KeyPair {
            first: i,
            second: i + 1,
            reason: format!("have no logarithm of their quotient, which the spline needs: {e}"),
            advice: None,
        };
        let lifts: Vec<Coords> = if space.is_group() {
            keys.clone()
        } else {
            let mut g = vec![[1.0, 0.0, 0.0, 0.0]];
            for i in 0..keys.len() - 1 {
                let (a, b) = (&keys[i], &keys[i + 1]);
                // log(p_{i+1} p_i⁻¹) = log((p_{i+1}⁻¹)⁻¹ p_i⁻¹)
                let l = algebra::log_quotient(
                    space,
                    &algebra::unit_inverse(space, b),
                    &algebra::unit_inverse(space, a),
                )
                .map_err(|e| pair_error(i, e.to_string()))?;
                let half = algebra::exp(group, &l.map(|c| 0.5 * c));
                let next = algebra::mul(group, &half, &g[i]);
                g.push(group.project(&next));
            }
            g
        };
        let m = keys.len() - 1;
        // The rates are solved in units of `unit`, the power of two at or below the longest
        // interval (1 without times): exact scaling, so the numbers are those of the
        // unscaled construction, but 1/Δ² cannot overflow for long intervals.
        let longest = (0..m)
            .map(|i| times.as_ref().map_or(1.0, |t| t.duration(i)))
            .fold(0.0f64, f64::max);
        let unit = 2f64.powi(longest.log2().floor() as i32);
        let durations: Vec<f64> = (0..m)
            .map(|i| times.as_ref().map_or(1.0, |t| t.duration(i)) / unit)
            .collect();
        let mut rho: Vec<V3> = Vec::with_capacity(m);
        for i in 0..m {
            let l = algebra::log_quotient(group, &lifts[i], &lifts[i + 1])
                .map_err(|e| pair_error(i, e.to_string()))?;
            let r = scale(2.0, v(&l));
            let s = form(group, &r, &r);
            if s >= (2.0 * std::f64::consts::PI).powi(2) {
                return Err(pair_error(
                    i,
                    format!("the rotation vector's size {} is not below 2π", s.sqrt()),
                ));
            }
            rho.push(r);
        }
        let (rates, rd_end, iterations) = solve_rates(group, &durations, &rho)?;
        let coeffs = (0..m)
            .map(|j| {
                let dt = durations[j];
                let (r, w, e) = (rho[j], rates[j], rd_end[j]);
                let c3 = [0, 1, 2].map(|c| (-2.0 * r[c] + dt * w[c] + dt * e[c]) / (dt * dt * dt));
                let c2 = [0, 1, 2].map(|c| (3.0 * r[c] - 2.0 * dt * w[c] - dt * e[c]) / (dt * dt));
                [c3, c2, w]
            })
            .collect();
        Ok(Self {
            space,
            keys,
            times,
            durations,
            group,
            lifts,
            coeffs,
            iterations,
            unit,
        })
    }

    /// The iterations the rates took to converge (scipy allows 10).
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// The keys lifted to the group (the keys themselves on `quaternion` and `split`).
    pub fn lifts(&self) -> &[Coords] {
        &self.lifts
    }

    /// The rotation vector `r(s)` of `segment` at local time `s ∈ [0, Δ_i]` and its first
    /// two derivatives in `s`, with time measured in the spline's internal unit (a power of
    /// two at or below the longest interval; 1 without key times).
    ///
    /// # Panics
    /// If `segment ≥ K − 1`.
    fn rotation_vector(&self, segment: usize, s: f64) -> [[f64; 3]; 3] {
        let [c3, c2, c1] = self.coeffs[segment];
        let r = [0, 1, 2].map(|c| ((c3[c] * s + c2[c]) * s + c1[c]) * s);
        let rd = [0, 1, 2].map(|c| (3.0 * c3[c] * s + 2.0 * c2[c]) * s + c1[c]);
        let rdd = [0, 1, 2].map(|c| 6.0 * c3[c] * s + 2.0 * c2[c]);
        [r, rd, rdd]
    }

    /// The body angular velocity `ω = J(r) ṙ` (in the units of the key times, `dq/dτ = qω/2`)
    /// and angular acceleration `J(r) r̈ + (nonlinear term)` of the lifted curve at
    /// local parameter `h` of `segment` — what scipy's `RotationSpline(t, 1)` and `(t, 2)`
    /// return on the quaternions.
    ///
    /// # Panics
    /// If `segment ≥ K − 1`.
    pub fn rates(&self, segment: usize, h: f64) -> [[f64; 3]; 2] {
        let [r, rd, rdd] = self.rotation_vector(segment, h * self.durations[segment]);
        let j = rate_matrix(self.group, &r);
        let w = mat_vec(&j, &rd);
        let acc = add(mat_vec(&j, &rdd), nonlinear_term(self.group, &r, &rd));
        // from the internal unit of time to that of the key times (exact: a power of two)
        [
            scale(1.0 / self.unit, w),
            scale(1.0 / (self.unit * self.unit), acc),
        ]
    }
}

/// scipy's `_solve_for_angular_rates`: the rates at the starts of the segments and the
/// rotation-vector derivatives at their ends.
type Rates = (Vec<V3>, Vec<V3>, usize);

/// The largest component of the rates: the scale of the convergence test.
fn rate_scale(rates: &[V3]) -> f64 {
    rates.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn solve_rates(group: Space, dt: &[f64], rho: &[V3]) -> Result<Rates> {
    let m = rho.len();
    let first = scale(1.0 / dt[0], rho[0]);
    if m == 1 {
        return Ok((vec![first], vec![first], 0));
    }
    let last = scale(1.0 / dt[m - 1], rho[m - 1]);
    let a: Vec<M3> = rho.iter().map(|r| rotvec_dot_matrix(group, r)).collect();
    let ainv: Vec<M3> = rho.iter().map(|r| rate_matrix(group, r)).collect();
    let n = m - 1; // inner keys 1..=m−1
    let d: Vec<f64> = (0..n)
        .map(|j| 4.0 * (1.0 / dt[j] + 1.0 / dt[j + 1]))
        .collect();
    let sub: Vec<M3> = (0..n)
        .map(|j| ainv[j].map(|row| row.map(|x| 2.0 * x / dt[j])))
        .collect();
    let sup: Vec<M3> = (0..n)
        .map(|j| a[j + 1].map(|row| row.map(|x| 2.0 * x / dt[j + 1])))
        .collect();
    let mut b0: Vec<V3> = (0..n)
        .map(|j| {
            [0, 1, 2]
                .map(|c| 6.0 * (rho[j][c] * dt[j].powi(-2) + rho[j + 1][c] * dt[j + 1].powi(-2)))
        })
        .collect();
    let f = mat_vec(&ainv[0], &first);
    b0[0] = [0, 1, 2].map(|c| b0[0][c] - 2.0 / dt[0] * f[c]);
    let l = mat_vec(&a[m - 1], &last);
    b0[n - 1] = [0, 1, 2].map(|c| b0[n - 1][c] - 2.0 / dt[m - 1] * l[c]);
    // rates[j] is ω_{j+1}: the inner keys, then the last key.
    let initial: Vec<V3> = (0..m).map(|j| scale(1.0 / dt[j], rho[j])).collect();
    // one step of scipy's iteration: the inner rates that solve the linear system with the
    // nonlinear term taken at `rates`
    let step = |rates: &[V3]| -> Option<Vec<V3>> {
        let b: Vec<V3> = (0..n)
            .map(|j| {
                let rd = mat_vec(&a[j], &rates[j]);
                let nl = nonlinear_term(group, &rho[j], &rd);
                [0, 1, 2].map(|c| b0[j][c] - nl[c])
            })
            .collect();
        solve_blocks(&sub, &d, &sup, &b)
    };
    // The iteration, damped by `beta` (1: scipy's), run until its residual is at the settled
    // level SETTLED·W (W the largest rate, so the test does not depend on the unit of time),
    // three orders beyond scipy's tolerance: the rates are then the fixed point whatever the
    // unit. Returns the rates and the step at which scipy's test (with W for its absolute 1)
    // first passed, or the steps taken and the last residual.
    let run = |beta: f64, max: usize| -> std::result::Result<(Vec<V3>, usize), (usize, f64)> {
        let mut rates = initial.clone();
        let mut passed = None;
        let mut residual = f64::NAN;
        for it in 1..=max {
            let new = step(&rates).ok_or((it, f64::NAN))?;
            let w = rate_scale(&new[..n]);
            residual = 0.0;
            let mut passes = true;
            for j in 0..n {
                for c in 0..3 {
                    let delta = (new[j][c] - rates[j][c]).abs();
                    if !delta.is_finite() {
                        return Err((it, f64::NAN));
                    }
                    residual = residual.max(delta);
                    passes &= delta <= TOL * (w + new[j][c].abs());
                    rates[j][c] += beta * (new[j][c] - rates[j][c]);
                }
            }
            if passes && passed.is_none() {
                passed = Some(it);
            }
            if residual <= SETTLED * w {
                return Ok((rates, passed.unwrap_or(it)));
            }
        }
        Err((max, residual))
    };
    // scipy's iteration first; where it does not settle (it can circle at ~1e-6 of the rates,
    // passing scipy's test now and then), the same iteration damped by half
    let (rates, iterations) = match run(1.0, MAX_ITER) {
        Ok(r) => r,
        Err(_) => run(0.5, 2 * MAX_ITER)
            .map_err(|(iterations, change)| Error::SplineRates { iterations, change })?,
    };
    let rd_end: Vec<V3> = (0..m).map(|j| mat_vec(&a[j], &rates[j])).collect();
    let mut starts = vec![first];
    starts.extend_from_slice(&rates[..m - 1]);
    Ok((starts, rd_end, iterations))
}

impl Curve for KeySpline {
    fn space(&self) -> Space {
        self.space
    }
    fn keys(&self) -> &[Coords] {
        &self.keys
    }
    fn key_times(&self) -> Option<&KeyTimes> {
        self.times.as_ref()
    }
    fn eval_segment(&self, segment: usize, h: f64) -> Result<Coords> {
        if h <= 0.0 {
            return Ok(self.keys[segment]);
        }
        if h >= 1.0 {
            return Ok(self.keys[segment + 1]);
        }
        let [r, _, _] = self.rotation_vector(segment, h * self.durations[segment]);
        let g = algebra::mul(
            self.group,
            &self.lifts[segment],
            &algebra::exp(self.group, &pure(&scale(0.5, r))),
        );
        let mut p = if self.space.is_group() {
            g
        } else {
            let gi = algebra::unit_inverse(self.group, &g);
            let mut p = algebra::mul(
                self.group,
                &algebra::mul(self.group, &g, &self.keys[0]),
                &gi,
            );
            p[0] = 0.0;
            p
        };
        if self.space.is_minkowski() || !self.space.is_group() {
            p = self.space.project(&p);
        }
        Ok(p)
    }
}
