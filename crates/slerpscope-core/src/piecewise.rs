//! Piecewise slerp / MSlerp: one geodesic per pair of consecutive keys.

use crate::arc::Arc;
use crate::curve::{curve_keys, split_parameter, Curve};
use crate::error::Result;
use crate::slerp::{arcs_between, sample_arc, Variant};
use crate::space::{Coords, Point, Space};
use crate::times::KeyTimes;
use std::ops::Range;

/// Piecewise slerp / MSlerp through K ≥ 2 keys (Fig. 2.6, 3.5). Group keys are sign-fixed
/// first (each key on the side of the previous one), which is the shortest-path rule (README,
/// "Conventions") applied along the chain; the samples are then continuous in sign.
#[derive(Clone, Debug)]
pub struct PiecewiseSlerp {
    space: Space,
    keys: Vec<Coords>,
    arcs: Vec<Arc>,
    variant: Variant,
    times: Option<KeyTimes>,
}

impl PiecewiseSlerp {
    /// Piecewise slerp through `keys` with `variant`.
    ///
    /// # Errors
    /// [`Error::TooFewKeys`](crate::Error::TooFewKeys), [`Error::MixedSpaces`](crate::Error::MixedSpaces), and
    /// [`Error::KeyPair`](crate::Error::KeyPair) for a pair of
    /// keys that no geodesic joins (antipodal points of the sphere, de Sitter points with
    /// `⟨p,q⟩_L ≤ −1`).
    pub fn new(keys: &[Point], variant: Variant) -> Result<Self> {
        let (space, keys) = curve_keys(keys)?;
        let arcs = arcs_between(space, &keys, false)?;
        Ok(Self {
            space,
            keys,
            arcs,
            variant,
            times: None,
        })
    }

    /// The same curve at key `times` (one per key, as [`crate::build_curve_timed`] checks):
    /// segment `i` runs from `T_i` to `T_{i+1}` at constant speed (scipy's
    /// `Slerp(times, rotations)`).
    #[must_use]
    pub fn with_times(mut self, times: Option<KeyTimes>) -> Self {
        self.times = times;
        self
    }

    /// The geodesic set-up of each segment.
    #[must_use]
    pub fn arcs(&self) -> &[Arc] {
        &self.arcs
    }
}

impl Curve for PiecewiseSlerp {
    fn space(&self) -> Space {
        self.space
    }
    fn keys(&self) -> &[Coords] {
        &self.keys
    }
    fn eval_segment(&self, segment: usize, h: f64) -> Result<Coords> {
        Ok(crate::slerp::eval_arc(&self.arcs[segment], self.variant, h))
    }
    fn key_times(&self) -> Option<&KeyTimes> {
        self.times.as_ref()
    }
    /// `dq/dt` of the segment's geodesic in closed form ([`Arc::derivative`]), in the global
    /// parameter `t` (divide by `Δ_i` for the rate in key time).
    fn deriv(&self, t: f64) -> Option<Coords> {
        let (i, h) = split_parameter(self.arcs.len(), t);
        Some(self.arcs[i].derivative(h))
    }
    fn sample_range(
        &self,
        segment: usize,
        n: usize,
        range: Range<usize>,
        out: &mut Vec<Coords>,
    ) -> Result<()> {
        sample_arc(&self.arcs[segment], self.variant, n, range, out);
        Ok(())
    }
}
