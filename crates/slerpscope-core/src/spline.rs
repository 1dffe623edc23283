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
//! set up as scipy's `RotationSpline._solve_for_angular_rates` does (same first guess, same
//! matrices, up to its 10 iterations on the nonlinear term), then solved by Newton's method
//! with the exact Jacobian until the rates have settled to `1e-12` of the largest (scipy's
//! iteration alone can circle at ~1e-6 of them, or settle in one unit of time and not in
//! another), from N. Rusinkiewicz's and N. Mayorov's "Smooth attitude interpolation" note that scipy cites. Every identity of
//! that derivation (`X³ = −σX`, `X²v = B(r,v) r − σ v`) holds in both algebras, so the
//! formulas carry over with σ in place of |r|². The scalar coefficients are summed from
//! their Taylor series where `|σ| ≤ 4` (scipy's closed forms lose up to all their digits
//! near `|r| = 1e-4`, and its series there, `−1/60 + |r|²/12604`, has a typo for `/1260`).
//!
//! **Accuracy.** The rates are refused unless a running error bound of the residual, carried
//! through the inverse Jacobian (Hager's estimate), says f64 determines them to 1e-9 of the
//! largest rate ([`KeySpline::rate_error`]); the bound is pessimistic (by ~300× on the
//! worst keys measured) and only fast keys near the light cone, a few percent of random
//! far-from-origin keys on the split spaces, reach it.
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

/// The rates are accepted once a Newton step changes them by at most `SETTLED·W`, `W` the
/// largest rate component (a test that does not depend on the unit of time). scipy stops
/// when its iteration changes them by less than `1e-9·(1 + |ω|)`, where they can still circle
/// at ~1e-6 of themselves.
const SETTLED: f64 = 1e-12;
/// The rates are refused where f64 determines them only to worse than `ACCURACY·W` (an
/// estimate of the rounding error's effect through the inverse Jacobian: ill-conditioned
/// keys, far from the origin or turning fast for their intervals).
const ACCURACY: f64 = 1e-9;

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
    /// The estimated rounding error of the rates, relative to the largest.
    rate_error: f64,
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

/// The matrix of the linear map `f` (its columns are the images of the unit vectors).
fn matrix_of(f: impl Fn(&V3) -> V3) -> M3 {
    transpose(&I3.map(|e| f(&e)))
}

fn bracket_matrix(group: Space, r: &V3) -> M3 {
    matrix_of(|e| bracket(group, r, e))
}

/// The scalar functions of scipy's matrices as functions of `σ = B(r, r)` (|r|² on the
/// quaternions), all entire in σ: their Taylor series where `|σ| ≤ 4`, the closed forms with
/// cos/sin for σ > 4 and cosh/sinh for σ < −4. (scipy uses the closed forms down to
/// `|r| = 1e-4` and a two-term series below; the closed forms of `n₂`, `n₁` and `a` cancel
/// catastrophically for small `|r|` — `n₂`'s relative error is about `60ε/|r|⁴`, all of it at
/// `|r| = 1e-4` — which the series avoid.)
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
    if sigma.abs() <= 4.0 {
        // j₁ = Σ (−σ)^k/(2k+2)!, j₂ = Σ (−σ)^k/(2k+3)!,
        // n₁ = Σ_{p≥2} (−1)^p (2p−2)/(2p)! σ^{p−2}, n₂ = Σ_{p≥2} (−1)^p (2−2p)/(2p+1)! σ^{p−2}
        // (from the Taylor series of sin and cos); 18 terms reach the rounding level at |σ| = 4.
        let (mut j1, mut j2, mut n1, mut n2) = (0.0, 0.0, 0.0, 0.0);
        let mut power = 1.0; // (−σ)^k
        let mut fact = 2.0; // (2k+2)!
        for k in 0..18 {
            let kf = k as f64;
            let f3 = fact * (2.0 * kf + 3.0); // (2k+3)!
            let f4 = f3 * (2.0 * kf + 4.0); // (2k+4)! = (2p)! with p = k+2
            let f5 = f4 * (2.0 * kf + 5.0); // (2p+1)!
            j1 += power / fact;
            j2 += power / f3;
            // (−1)^p σ^{p−2} = (−σ)^k (p = k+2)
            n1 += power * (2.0 * kf + 2.0) / f4;
            n2 += power * (-2.0 * kf - 2.0) / f5;
            power *= -sigma;
            fact = f4;
        }
        // J J⁻¹ = I with X³ = −σX gives a (1 − σ j₂) = j₁/2 − j₂; 1 − σ j₂ = sin x/x ≥ 0.45
        // here (sinh x/x for σ < 0)
        let a = (0.5 * j1 - j2) / (1.0 - sigma * j2);
        return Coefficients { j1, j2, a, n1, n2 };
    }
    closed_coefficients(sigma)
}

/// The closed forms of [`coefficients`] (accurate for `|σ| ≳ 1`).
fn closed_coefficients(sigma: f64) -> Coefficients {
    let x = sigma.abs().sqrt();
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
fn solve_blocks(sub: &[M3], d: &[M3], sup: &[M3], b: &[V3]) -> Option<Vec<V3>> {
    let n = d.len();
    let mut cp: Vec<M3> = Vec::with_capacity(n);
    let mut yp: Vec<V3> = Vec::with_capacity(n);
    for j in 0..n {
        let diag = d[j];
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
    /// (`|ρ| ≥ 2π`); [`Error::SplineRates`] where Newton's method does not settle the rates;
    /// [`Error::SplineConditioning`] where f64 determines them only to worse than 1e-9 of the
    /// largest (see [`KeySpline::rate_error`]).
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
        let unit = power_of_two_near(longest);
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
        let (rates, rd_end, iterations, rate_error) = solve_rates(group, &durations, &rho)?;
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
            rate_error,
            unit,
        })
    }

    /// The steps the rates took to settle: scipy's iterations (at most its 10), then Newton's.
    #[must_use]
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// The estimated error of the rates at the keys from rounding, relative to the largest
    /// rate (first order, through the inverse Jacobian of the rates' equations; Hager's
    /// estimate): at most 1e-9, as keys where it is larger are refused. 0 for two keys.
    #[must_use]
    pub fn rate_error(&self) -> f64 {
        self.rate_error
    }

    /// The keys lifted to the group (the keys themselves on `quaternion` and `split`).
    #[must_use]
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
    #[must_use]
    pub fn rates(&self, segment: usize, h: f64) -> [[f64; 3]; 2] {
        let [r, rd, rdd] = self.rotation_vector(segment, h * self.durations[segment]);
        let j = rate_matrix(self.group, &r);
        let w = mat_vec(&j, &rd);
        let acc = add(mat_vec(&j, &rdd), nonlinear_term(self.group, &r, &rd));
        // from the internal unit of time to that of the key times (exact: a power of two;
        // divided rather than multiplied by the reciprocal, which overflows for a subnormal
        // unit, and twice rather than by the square, which underflows)
        [
            w.map(|c| c / self.unit),
            acc.map(|c| c / self.unit / self.unit),
        ]
    }
}

/// A power of two within a factor of two of `x > 0` (finite, normal or subnormal), exactly:
/// `2^⌊log₂ x⌋` made as a product of two powers, since `powi` of an exponent below −1022
/// rounds the reciprocal of an overflowing power to 0.
fn power_of_two_near(x: f64) -> f64 {
    let e = x.log2().floor().clamp(-1074.0, 1023.0) as i32;
    2f64.powi(e / 2) * 2f64.powi(e - e / 2)
}

/// scipy's `_solve_for_angular_rates`: the rates at the starts of the segments, the
/// rotation-vector derivatives at their ends, and the iterations taken.
type Rates = (Vec<V3>, Vec<V3>, usize, f64);

/// The largest component of the rates: the scale of the convergence test.
fn rate_scale(rates: &[V3]) -> f64 {
    rates.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// The nonlinear term as a bilinear form `P(u, v)` in the rotvec derivative (given `r`):
/// `nonlinear_term(r, ṙ) = P(ṙ, ṙ)`, so its derivative in `ṙ` along `e` is `P(e, ṙ) + P(ṙ, e)`.
fn nonlinear_bilinear(group: Space, k: &Coefficients, r: &V3, u: &V3, w: &V3) -> V3 {
    let dp = form(group, r, u);
    let cp = bracket(group, r, w);
    let ccp = bracket(group, r, &cp);
    let dccp = bracket(group, u, &cp);
    add(
        scale(dp, add(scale(k.n1, cp), scale(k.n2, ccp))),
        scale(k.j2, dccp),
    )
}

/// The Jacobian of `nonlinear_term(r, ṙ)` in `ṙ` (exact: the term is quadratic in `ṙ`).
fn nonlinear_jacobian(group: Space, r: &V3, rd: &V3) -> M3 {
    let k = coefficients(form(group, r, r));
    matrix_of(|e| {
        add(
            nonlinear_bilinear(group, &k, r, e, rd),
            nonlinear_bilinear(group, &k, r, rd, e),
        )
    })
}

fn transpose(m: &M3) -> M3 {
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| m[c][r]))
}

/// `‖J⁻¹ diag(g)‖∞ = max_i (|J⁻¹| g)_i` for the block-tridiagonal `J` (`sub`, `diag`, `sup`
/// as in [`solve_blocks`]): the first-order bound on the error in `J⁻¹F` from errors of up to
/// `g` in the components of `F`. Estimated by Hager's method (N. J. Higham, *Accuracy and
/// Stability of Numerical Algorithms*, §15.3) on `C = diag(g) J⁻ᵀ`, whose 1-norm it is: a
/// lower bound that is exact in most cases, from a few solves with `J` and `Jᵀ`. Infinite
/// where a solve fails.
fn rounding_error_estimate(sub: &[M3], diag: &[M3], sup: &[M3], g: &[V3]) -> f64 {
    let n = diag.len();
    let diag_t: Vec<M3> = diag.iter().map(transpose).collect();
    let sub_t: Vec<M3> = (0..n)
        .map(|j| {
            if j > 0 {
                transpose(&sup[j - 1])
            } else {
                [[0.0; 3]; 3]
            }
        })
        .collect();
    let sup_t: Vec<M3> = (0..n)
        .map(|j| {
            if j + 1 < n {
                transpose(&sub[j + 1])
            } else {
                [[0.0; 3]; 3]
            }
        })
        .collect();
    let mul_g = |x: &[V3]| -> Vec<V3> {
        (0..n)
            .map(|j| [0, 1, 2].map(|c| g[j][c] * x[j][c]))
            .collect()
    };
    // C x = diag(g) J⁻ᵀ x, Cᵀ y = J⁻¹ diag(g) y
    let c = |x: &[V3]| solve_blocks(&sub_t, &diag_t, &sup_t, x).map(|y| mul_g(&y));
    let ct = |y: &[V3]| solve_blocks(sub, diag, sup, &mul_g(y));
    let len = (3 * n) as f64;
    let mut x: Vec<V3> = vec![[1.0 / len; 3]; n];
    let mut estimate = 0.0;
    for _ in 0..5 {
        let Some(y) = c(&x) else { return f64::INFINITY };
        estimate = y.iter().flatten().map(|v| v.abs()).sum::<f64>();
        let xi: Vec<V3> = y
            .iter()
            .map(|v| v.map(|t| if t >= 0.0 { 1.0 } else { -1.0 }))
            .collect();
        let Some(z) = ct(&xi) else {
            return f64::INFINITY;
        };
        let (mut best, mut at) = (0.0f64, (0, 0));
        let mut zx = 0.0;
        for j in 0..n {
            for k in 0..3 {
                zx += z[j][k] * x[j][k];
                if z[j][k].abs() > best {
                    best = z[j][k].abs();
                    at = (j, k);
                }
            }
        }
        if best <= zx {
            break;
        }
        x = vec![[0.0; 3]; n];
        x[at.0][at.1] = 1.0;
    }
    if estimate.is_finite() {
        estimate
    } else {
        f64::INFINITY
    }
}

fn abs_cross(a: &V3, b: &V3) -> V3 {
    let (a, b) = (a.map(f64::abs), b.map(f64::abs));
    [
        a[1] * b[2] + a[2] * b[1],
        a[2] * b[0] + a[0] * b[2],
        a[0] * b[1] + a[1] * b[0],
    ]
}

fn abs_dot(a: &V3, b: &V3) -> f64 {
    (0..3).map(|i| (a[i] * b[i]).abs()).sum()
}

fn abs_mat_vec(m: &M3, x: &V3) -> V3 {
    [0, 1, 2].map(|r| (0..3).map(|c| (m[r][c] * x[c]).abs()).sum())
}

/// The rounding error of each component of the residual `F` at the rates `x` (inner keys),
/// a running error bound: 8ε times the sizes of its terms' parts, evaluated with absolute
/// values (the brackets, forms and the matrices `I + X/2 + aX²`, `I − j₁X + j₂X²` with `|X|`
/// for `X` and all signs positive), so that cancellations inside a term — large, nearly null
/// rotation vectors on the split quaternions — count at the size of their parts; the
/// rounding error of `ṙ = A ω` is carried through the (quadratic) nonlinear term by its
/// Jacobian.
#[allow(clippy::too_many_arguments)]
fn rounding_scale(
    group: Space,
    dt: &[f64],
    rho: &[V3],
    a: &[M3],
    x: &[V3],
    first: &V3,
    last: &V3,
    d: &[f64],
) -> Vec<V3> {
    let n = x.len();
    let m = rho.len();
    let coeffs: Vec<Coefficients> = rho
        .iter()
        .map(|r| coefficients(form(group, r, r)))
        .collect();
    let (abs_a, abs_ainv): (Vec<M3>, Vec<M3>) = rho
        .iter()
        .zip(&coeffs)
        .map(|(r, k)| {
            let xa = bracket_matrix(group, r).map(|row| row.map(f64::abs));
            let x2 = mat_mul(&xa, &xa);
            let f = |c1: f64, c2: f64| {
                [0, 1, 2].map(|i| {
                    [0, 1, 2].map(|j| I3[i][j] + c1.abs() * xa[i][j] + c2.abs() * x2[i][j])
                })
            };
            (f(0.5, k.a), f(k.j1, k.j2))
        })
        .unzip();
    (0..n)
        .map(|j| {
            let (r, k) = (&rho[j], &coeffs[j]);
            // rd = A x as computed, its rounding error (in units of ε), and that error
            // carried through the nonlinear term to first order
            let rd = mat_vec(&a[j], &x[j]);
            let rd_err = abs_mat_vec(&abs_a[j], &x[j]);
            let carried = abs_mat_vec(&nonlinear_jacobian(group, r, &rd), &rd_err);
            let cp = abs_cross(r, &rd);
            let nl = add(
                scale(
                    abs_dot(r, &rd),
                    add(scale(k.n1.abs(), cp), scale(k.n2.abs(), abs_cross(r, &cp))),
                ),
                scale(k.j2.abs(), abs_cross(&rd, &cp)),
            );
            let nl = add(nl, carried);
            let mut t = add(scale(d[j], x[j].map(f64::abs)), nl);
            let b = [0, 1, 2].map(|c| {
                6.0 * (rho[j][c].abs() / (dt[j] * dt[j])
                    + rho[j + 1][c].abs() / (dt[j + 1] * dt[j + 1]))
            });
            t = add(t, b);
            if j > 0 {
                t = add(t, scale(2.0 / dt[j], abs_mat_vec(&abs_ainv[j], &x[j - 1])));
            } else {
                t = add(t, scale(2.0 / dt[0], abs_mat_vec(&abs_ainv[0], first)));
            }
            if j + 1 < n {
                t = add(
                    t,
                    scale(2.0 / dt[j + 1], abs_mat_vec(&abs_a[j + 1], &x[j + 1])),
                );
            } else {
                t = add(t, scale(2.0 / dt[m - 1], abs_mat_vec(&abs_a[m - 1], last)));
            }
            scale(8.0 * f64::EPSILON, t)
        })
        .collect()
}

/// scipy's iterations before Newton's method takes over (scipy stops after 10).
const SCIPY_ITER: usize = 10;
/// Newton steps allowed; from scipy's first guess it settles in a handful.
const NEWTON_ITER: usize = 64;

/// The inner rates solve `F(ω) = M ω + N(ω) − b = 0`: `M` scipy's block-tridiagonal matrix,
/// `N` the nonlinear term of the angular acceleration (block-diagonal: the term at key `j`
/// depends on `ω_j` only), `b` scipy's right-hand side. scipy iterates `ω ← M⁻¹(b − N(ω))`,
/// which contracts only while the keys turn slowly for their intervals (property tests found
/// keys where it circles at 1e-6 of the rates, or settles in one unit of time and not in
/// another). Here scipy's iteration gives the first guess (up to its 10 steps), and Newton's
/// method, with the exact Jacobian `M + ∂N/∂ω` (block-tridiagonal too, so one block-Thomas
/// solve per step) and a backtracking line search on `|F|`, finds the root, converging
/// quadratically: the rates are accepted once a Newton step is below `1e-12·W` (W the largest
/// rate; every quantity scales with the unit of time, so the test does not see it), and
/// refused with [`Error::SplineRates`] where no step reaches that.
fn solve_rates(group: Space, dt: &[f64], rho: &[V3]) -> Result<Rates> {
    let m = rho.len();
    let first = scale(1.0 / dt[0], rho[0]);
    if m == 1 {
        return Ok((vec![first], vec![first], 0, 0.0));
    }
    let last = scale(1.0 / dt[m - 1], rho[m - 1]);
    let a: Vec<M3> = rho.iter().map(|r| rotvec_dot_matrix(group, r)).collect();
    let ainv: Vec<M3> = rho.iter().map(|r| rate_matrix(group, r)).collect();
    let n = m - 1; // inner keys 1..=m−1
    let d: Vec<f64> = (0..n)
        .map(|j| 4.0 * (1.0 / dt[j] + 1.0 / dt[j + 1]))
        .collect();
    let diag = |x: f64| [0, 1, 2].map(|r| [0, 1, 2].map(|c| if r == c { x } else { 0.0 }));
    let d_blocks: Vec<M3> = d.iter().map(|&x| diag(x)).collect();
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
    let nonlinear = |j: usize, x: &V3| nonlinear_term(group, &rho[j], &mat_vec(&a[j], x));
    // one step of scipy's iteration: the inner rates that solve the linear system with the
    // nonlinear term taken at `x`
    let step = |x: &[V3]| -> Option<Vec<V3>> {
        let b: Vec<V3> = (0..n)
            .map(|j| {
                let nl = nonlinear(j, &x[j]);
                [0, 1, 2].map(|c| b0[j][c] - nl[c])
            })
            .collect();
        solve_blocks(&sub, &d_blocks, &sup, &b)
    };
    // F(x), the jump in angular acceleration at each inner key
    let residual = |x: &[V3]| -> Vec<V3> {
        (0..n)
            .map(|j| {
                let mut y = add(scale(d[j], x[j]), nonlinear(j, &x[j]));
                if j > 0 {
                    y = add(y, mat_vec(&sub[j], &x[j - 1]));
                }
                if j + 1 < n {
                    y = add(y, mat_vec(&sup[j], &x[j + 1]));
                }
                [0, 1, 2].map(|c| y[c] - b0[j][c])
            })
            .collect()
    };
    let finite = |x: &[V3]| x.iter().flatten().all(|v| v.is_finite());
    // W, the largest rate component, the end keys' included (keys that go out and back, such
    // as q₀, q₁, q₀ at even times, have inner rates of exactly 0)
    let ends = rate_scale(&[first, last]);
    let scale_of = |x: &[V3]| rate_scale(x).max(ends);
    // scipy's first guess and up to its 10 iterations, while they contract
    let mut x: Vec<V3> = (0..n).map(|j| scale(1.0 / dt[j], rho[j])).collect();
    let mut iterations = 0;
    let mut last_change = f64::INFINITY;
    while iterations < SCIPY_ITER {
        let Some(new) = step(&x).filter(|y| finite(y)) else {
            break;
        };
        let change = (0..n)
            .flat_map(|j| (0..3).map(move |c| (j, c)))
            .fold(0.0f64, |s, (j, c)| s.max((new[j][c] - x[j][c]).abs()));
        if change >= last_change {
            break;
        }
        iterations += 1;
        last_change = change;
        let w = scale_of(&new);
        x = new;
        if change <= SETTLED * w {
            break;
        }
    }
    // Newton's method from there
    let norm2 = |f: &[V3]| f.iter().flatten().map(|v| v * v).sum::<f64>();
    let mut fx = residual(&x);
    let jacobian = |x: &[V3]| -> Vec<M3> {
        (0..n)
            .map(|j| {
                let rd = mat_vec(&a[j], &x[j]);
                let k = mat_mul(&nonlinear_jacobian(group, &rho[j], &rd), &a[j]);
                [0, 1, 2].map(|r| [0, 1, 2].map(|c| d_blocks[j][r][c] + k[r][c]))
            })
            .collect()
    };
    let mut converged = false;
    let mut stalled = false;
    let mut change = f64::NAN;
    for _ in 0..NEWTON_ITER {
        let w = scale_of(&x);
        let jac = jacobian(&x);
        let Some(delta) = solve_blocks(&sub, &jac, &sup, &fx).filter(|y| finite(y)) else {
            break;
        };
        iterations += 1;
        change = rate_scale(&delta);
        if change <= SETTLED * w {
            x = (0..n)
                .map(|j| [0, 1, 2].map(|c| x[j][c] - delta[j][c]))
                .collect();
            converged = true;
            break;
        }
        // backtracking: the largest step 2^−k (down to 2^−10) that lowers |F|
        let f0 = norm2(&fx);
        let mut lambda = 1.0;
        let mut taken = None;
        while lambda >= 1.0 / 1024.0 {
            let y: Vec<V3> = (0..n)
                .map(|j| [0, 1, 2].map(|c| x[j][c] - lambda * delta[j][c]))
                .collect();
            let fy = residual(&y);
            if finite(&y) && norm2(&fy) < f0 {
                taken = Some((y, fy));
                break;
            }
            lambda *= 0.5;
        }
        let Some((y, fy)) = taken else {
            // |F| cannot be lowered: at its rounding floor if the step is of the size of
            // the rounding error (judged below), else stuck
            converged = change <= 10.0 * ACCURACY * w;
            stalled = true;
            break;
        };
        x = y;
        fx = fy;
    }
    let w = scale_of(&x);
    if !converged {
        return Err(Error::SplineRates {
            iterations,
            change: if w > 0.0 { change / w } else { change },
        });
    }
    // How well f64 determines the rates: |J⁻¹|·g, g the rounding error of each component of
    // F (a few ulps of the sum of its terms' sizes), estimated by Hager's method. It depends
    // on the keys and the ratios of their intervals only, so the decision does not see the
    // unit of time.
    let jac = jacobian(&x);
    let g = rounding_scale(group, dt, rho, &a, &x, &first, &last, &d);
    let error = rounding_error_estimate(&sub, &jac, &sup, &g);
    if error.is_nan() || error > ACCURACY * w {
        return Err(Error::SplineConditioning {
            error: if w > 0.0 { error / w } else { error },
            bound: ACCURACY,
        });
    }
    // a stalled iteration's last step is the error left: within the estimate, or refused
    if stalled && change > error.max(SETTLED * w) {
        return Err(Error::SplineRates {
            iterations,
            change: if w > 0.0 { change / w } else { change },
        });
    }
    let mut rates = x;
    rates.push(last);
    let rd_end: Vec<V3> = (0..m).map(|j| mat_vec(&a[j], &rates[j])).collect();
    let mut starts = vec![first];
    starts.extend_from_slice(&rates[..m - 1]);
    Ok((
        starts,
        rd_end,
        iterations,
        if w > 0.0 { error / w } else { 0.0 },
    ))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The series of the coefficients against their closed forms where both are accurate
    /// (`|σ|` from 3 to 4; the closed forms lose about `60ε/σ²`), and against the two-term
    /// series scipy uses near 0.
    #[test]
    fn the_coefficient_series_match_the_closed_forms() {
        let all = |c: &Coefficients| [c.j1, c.j2, c.a, c.n1, c.n2];
        for sigma in [3.0, 3.5, 4.0, -3.0, -3.5, -4.0] {
            let (s, c) = (all(&coefficients(sigma)), all(&closed_coefficients(sigma)));
            for i in 0..5 {
                assert!(
                    (s[i] - c[i]).abs() <= 2e-14 * c[i].abs(),
                    "σ={sigma} #{i}: {} vs {}",
                    s[i],
                    c[i]
                );
            }
        }
        for sigma in [1e-8, -1e-8, 1e-6] {
            let s = all(&coefficients(sigma));
            let two = [
                0.5 - sigma / 24.0,
                1.0 / 6.0 - sigma / 120.0,
                1.0 / 12.0 + sigma / 720.0,
                1.0 / 12.0 - sigma / 180.0,
                -1.0 / 60.0 + sigma / 1260.0,
            ];
            for i in 0..5 {
                assert!(
                    (s[i] - two[i]).abs() <= sigma * sigma + 1e-17,
                    "σ={sigma} #{i}: {} vs {}",
                    s[i],
                    two[i]
                );
            }
        }
    }

    /// The nonlinear term's Jacobian against central differences (the term is quadratic in
    /// `ṙ`, so the differences are exact up to rounding), on both algebras, in the cos and
    /// cosh regimes and near `r = 0`.
    #[test]
    fn the_nonlinear_jacobian_is_the_derivative() {
        let cases: [(V3, V3); 4] = [
            ([0.3, -1.2, 0.7], [2.0, 0.5, -1.5]),
            ([1.9, 0.4, -0.2], [-0.7, 3.0, 1.1]),
            ([2e-5, -1e-5, 3e-5], [1.0, -2.0, 0.5]),
            ([0.2, 1.5, 1.4], [0.1, -0.4, 2.2]),
        ];
        for group in [Space::Quaternion, Space::Split] {
            for (r, rd) in cases {
                let jac = nonlinear_jacobian(group, &r, &rd);
                for c in 0..3 {
                    let h = 1e-3;
                    let mut up = rd;
                    let mut down = rd;
                    up[c] += h;
                    down[c] -= h;
                    let (fu, fd) = (
                        nonlinear_term(group, &r, &up),
                        nonlinear_term(group, &r, &down),
                    );
                    for row in 0..3 {
                        let fdiff = (fu[row] - fd[row]) / (2.0 * h);
                        assert!(
                            (fdiff - jac[row][c]).abs() <= 1e-9 * (1.0 + fdiff.abs()),
                            "{group} r={r:?} column {c} row {row}: {fdiff} vs {}",
                            jac[row][c]
                        );
                    }
                }
            }
        }
    }
}
