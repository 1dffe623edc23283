//! Squad and MSquad (thesis 2.6 and 3.7): a spline through all keys that is C¹ at
//! the keys.
//!
//! `squad(q_i, q_{i+1}, s_i, s_{i+1}, h) = slerp(slerp(q_i, q_{i+1}, h), slerp(s_i, s_{i+1}, h), 2h(1−h))`
//! with the inner quadrangle points (Shoemake 1985, Dam et al. 1998; the thesis prints the
//! logs garbled)
//! `s_i = q_i exp(−(log(q_i⁻¹ q_{i−1}) + log(q_i⁻¹ q_{i+1}))/4)`.
//!
//! With key times `T_i` (durations `Δ_i = T_{i+1} − T_i`) the same construction is C¹ in
//! time when the inner points weigh the two neighbouring logarithms by the intervals:
//! `s_i = q_i exp(−(Δ_i L⁻ + Δ_{i−1} L⁺) / (2(Δ_{i−1} + Δ_i)))` with
//! `L⁻ = log(q_i⁻¹ q_{i−1})`, `L⁺ = log(q_i⁻¹ q_{i+1})`. Derivation: with `s_i = q_i exp(a_i)`
//! squad leaves `q_i` with `dq/dh = q_i (L⁺ + 2a_i)` and arrives there with
//! `dq/dh = −q_i (L⁻ + 2a_i)` (the outer weight `2h(1−h)` has slope ±2 at the ends, the
//! inner slerps do not move at weight 0), and `dq/dτ = (dq/dh)/Δ`; equating the two rates
//! in time gives the formula above, under which both equal `q_i (L⁺ − L⁻)/(T_{i+1} − T_{i−1})`:
//! the central difference of the logarithms (the tangent of a non-uniform Catmull–Rom
//! spline). With equal intervals it is the uniform `s_i` above, bit for bit (the weights are
//! scaled by the larger interval, so equal ones are exactly 1).
//!
//! Conventions of this implementation:
//! - End points: `s₀ = q₀` and `s_{K−1} = q_{K−1}`; with two keys squad is the slerp.
//! - Group keys are sign-fixed once (each `q_{i+1}` on the side of `q_i`); the `s_i` are
//!   computed from the fixed keys, and none of the three slerps flips a sign (flipping
//!   `s_{i+1}` as numpy-quaternion and DirectXMath do breaks C¹ at the keys).
//! - On the point spaces the pure-quaternion form is used (`q⁻¹ = −q` on S² and H₀², `q⁻¹ = q`
//!   on S₁²); it stays on the surface. On `lorentzian` every log must exist, else an error.
//! - The variant applies to the two inner slerps, which are sampled densely; the outer slerp
//!   changes its end points at every sample and is evaluated pointwise (see
//!   [`crate::slerp::eval_arc`]). With the recurrence variants (`de-moivre`,
//!   `fast-de-moivre`) and the feature `simd`, runs of `dense::SAMPLE_RANGE_FROM` samples or
//!   more are the dense kernel's instead (`dense::DenseSquad`: within `1e-13·max(1, |q|∞)`).
//!
//! # MSquad on the de Sitter sphere S₁²
//!
//! The thesis calls MSquad undefined there (chapter 4: the points of S₁² form no group under
//! the split product) and uses the projection method instead. slerpscope computes the same
//! formulas in the pure-quaternion form wherever every logarithm they need exists, and
//! refuses the rest. For points `p, q` of S₁², `p⁻¹ = p` and `p⁻¹q = ⟨p,q⟩_L + p ∧_L q` is a
//! unit timelike split quaternion with `w = c = ⟨p,q⟩_L` and `⟨V,V⟩_L = c² − 1`, so its log
//! exists exactly when `c > −1` (elliptic for `|c| < 1`, parabolic at `c = 1`, hyperbolic for
//! `c > 1`): the pairs a geodesic joins. Then `s_i = q_i exp(−(log(q_i q_{i−1}) +
//! log(q_i q_{i+1}))/4)` is again a point of S₁², and the curve passes through the keys, lies
//! on S₁² and is C¹ at the keys (`tests/desitter_squad.rs`). Where a logarithm is missing the
//! result is one of three errors, in this order:
//! 1. consecutive keys with `⟨q_i, q_{i+1}⟩_L ≤ −1` ([`Error::KeyPair`], advice: the
//!    projection method) — from [`Squad::new`];
//! 2. neighbouring inner quadrangle points with `⟨s_i, s_{i+1}⟩_L ≤ −1`
//!    ([`Error::InnerPair`]) — from [`Squad::new`];
//! 3. for some `h` of a segment, the two inner slerps' points `slerp(q_i, q_{i+1}, h)` and
//!    `slerp(s_i, s_{i+1}, h)` with `⟨·,·⟩_L ≤ −1`, which the outer slerp cannot join
//!    ([`Error::SquadOuter`], naming the segment and `h`) — when the curve is evaluated there,
//!    so `sample` ends in that error before anything is printed.
//!
//! Of 20,000 random sets of four keys with heights in [−2, 2] about 21% were computed whole,
//! 63% stopped at 1, 12% at 2 and 4% at 3.

use crate::algebra;
use crate::arc::Arc;
use crate::curve::curve_keys;
use crate::error::{Error, Result};
use crate::slerp::{arcs_between, eval_arc, Variant};
use crate::space::{Coords, Point, Space};
use crate::times::KeyTimes;

/// Squad / MSquad through K ≥ 2 keys.
#[derive(Clone, Debug)]
pub struct Squad {
    pub(crate) space: Space,
    pub(crate) keys: Vec<Coords>,
    inner: Vec<Coords>,
    pub(crate) key_arcs: Vec<Arc>,
    pub(crate) inner_arcs: Vec<Arc>,
    pub(crate) variant: Variant,
    pub(crate) times: Option<KeyTimes>,
}

/// The inner quadrangle points `s_i` of sign-fixed keys (`s₀ = q₀`, `s_{K−1} = q_{K−1}`).
///
/// # Errors
/// [`Error::KeyPair`] where the quotient of neighbouring keys has no logarithm (on
/// `lorentzian`), [`Error::InnerPoint`] for an `s_i` that is not a valid point.
pub fn inner_quadrangle_points(space: Space, keys: &[Coords]) -> Result<Vec<Coords>> {
    inner_quadrangle_points_timed(space, keys, None)
}

/// The inner quadrangle points `s_i` of sign-fixed keys at key `times` (module docs: the
/// logarithms weighed by the neighbouring intervals, so that squad is C¹ in time); `None`
/// gives [`inner_quadrangle_points`].
///
/// # Errors
/// As [`inner_quadrangle_points`].
///
/// # Panics
/// If `times` has fewer times than there are keys.
pub fn inner_quadrangle_points_timed(
    space: Space,
    keys: &[Coords],
    times: Option<&KeyTimes>,
) -> Result<Vec<Coords>> {
    let k = keys.len();
    let mut s = keys.to_vec();
    for i in 1..k.saturating_sub(1) {
        let lq = |j: usize| {
            algebra::log_quotient(space, &keys[i], &keys[j]).map_err(|e| Error::KeyPair {
                first: i,
                second: j,
                reason: format!("give no log(q_{i}⁻¹ q_{j}), which squad needs: {e}"),
                advice: None,
            })
        };
        let a = lq(i - 1)?;
        let b = lq(i + 1)?;
        let m = match times {
            None => [0, 1, 2, 3].map(|c| -(a[c] + b[c]) / 4.0),
            Some(t) => {
                // Scaled by the larger interval: no overflow, and equal intervals weigh 1.
                let (d0, d1) = (t.duration(i - 1), t.duration(i));
                let big = d0.max(d1);
                let (w0, w1) = (d0 / big, d1 / big);
                [0, 1, 2, 3].map(|c| -(w1 * a[c] + w0 * b[c]) / (2.0 * (w0 + w1)))
            }
        };
        let mut p = algebra::mul(space, &keys[i], &algebra::exp(space, &m));
        if !space.is_group() {
            p[0] = 0.0;
        }
        // Back onto the quadric (far from the origin the products above round visibly).
        if space.is_minkowski() {
            p = space.project(&p);
        }
        space
            .check_sample(&p)
            .map_err(|reason| Error::InnerPoint { index: i, reason })?;
        s[i] = p;
    }
    Ok(s)
}

impl Squad {
    /// Squad / MSquad through `keys` with `variant`.
    ///
    /// # Errors
    /// [`Error::TooFewKeys`], [`Error::MixedSpaces`]; [`Error::KeyPair`] for consecutive keys
    /// no geodesic joins; those of [`inner_quadrangle_points`]; [`Error::InnerPair`] for inner
    /// quadrangle points no geodesic joins.
    pub fn new(keys: &[Point], variant: Variant) -> Result<Self> {
        Self::with_times(keys, variant, None)
    }

    /// Squad / MSquad through `keys` at key `times` (one per key; `None`: `0, 1, …, K−1`),
    /// C¹ in time (module docs).
    ///
    /// # Errors
    /// As [`Squad::new`]; [`Error::Times`] for times that are not one per key.
    pub fn with_times(keys: &[Point], variant: Variant, times: Option<KeyTimes>) -> Result<Self> {
        if let Some(t) = &times {
            t.check_keys(keys.len())?;
        }
        let (space, keys) = curve_keys(keys)?;
        let key_arcs = arcs_between(space, &keys, false)?;
        let inner = inner_quadrangle_points_timed(space, &keys, times.as_ref())?;
        let inner_arcs = arcs_between(space, &inner, false).map_err(|e| match e {
            Error::KeyPair {
                first,
                second,
                reason,
                ..
            } => Error::InnerPair {
                first,
                second,
                reason,
            },
            e => e,
        })?;
        Ok(Self {
            space,
            keys,
            inner,
            key_arcs,
            inner_arcs,
            variant,
            times,
        })
    }

    /// The arcs between consecutive (sign-fixed) keys.
    #[must_use]
    pub fn key_arcs(&self) -> &[Arc] {
        &self.key_arcs
    }

    /// The arcs between consecutive inner quadrangle points.
    #[must_use]
    pub fn inner_arcs(&self) -> &[Arc] {
        &self.inner_arcs
    }

    /// The inner quadrangle points `s_i`.
    #[must_use]
    pub fn inner_points(&self) -> &[Coords] {
        &self.inner
    }

    /// The point of the curve joining the inner quadrangle points, `slerp(s_i, s_{i+1}, h)`
    /// (Fig. 2.8b, 3.6b).
    ///
    /// # Panics
    /// If `segment` is not a segment of the curve (`segment ≥ K − 1`).
    #[must_use]
    pub fn inner_curve(&self, segment: usize, h: f64) -> Coords {
        eval_arc(&self.inner_arcs[segment], self.variant, h)
    }

    /// The outer slerp of segment `segment` at `h` between the points `a`, `b` of its inner
    /// slerps.
    pub(crate) fn outer(&self, segment: usize, h: f64, a: &Coords, b: &Coords) -> Result<Coords> {
        let arc = Arc::unflipped(self.space, *a, *b).map_err(|e| Error::SquadOuter {
            segment,
            h,
            reason: e.to_string(),
        })?;
        Ok(eval_arc(&arc, self.variant, 2.0 * h * (1.0 - h)))
    }
}
