//! Curves through K keys: their common interface, in the manner of kurbo's `ParamCurve`.
//!
//! A curve through `K` keys has `K − 1` segments; the global parameter `t = i + h` names the
//! point at local parameter `h ∈ [0, 1]` of segment `i`. Sampled with `N` samples
//! per segment it gives `t = i + k/N` (`k = 0..N−1`) and the last key at `t = K − 1`:
//! `(K−1)·N + 1` samples. With reparametrisation (Fig. 2.7) segment `i` gets `n_i`
//! samples in proportion to its angle instead.

use crate::error::{Error, Result};
use crate::space::{Coords, Point, Space};
use crate::times::KeyTimes;
use std::ops::Range;

/// A curve through keys of one space, in the manner of kurbo's `ParamCurve`: a point for
/// every global parameter `t ∈ [0, K−1]`, with segment `i` the part `t ∈ [i, i+1]`.
///
/// ```
/// use slerpscope_core::{build_curve, Curve, Method, Point, Space, Variant};
/// let keys = Point::parse_keys(Space::Sphere, &[vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 0.0]], false)?;
/// let curve = build_curve(Method::Slerp, &keys, Variant::default())?;
/// assert_eq!(curve.segment_count(), 1);
/// assert_eq!(curve.start(), keys[0].coords());
/// assert_eq!(curve.eval(1.0)?, curve.end());
/// // the quarter circle at its middle, with the speed θ = π/2 along z−y
/// let h = std::f64::consts::FRAC_1_SQRT_2;
/// let mid = curve.eval(0.5)?;
/// assert!((mid[1] - h).abs() < 1e-15 && (mid[2] - h).abs() < 1e-15);
/// let d = curve.deriv(0.5).unwrap();
/// let speed = std::f64::consts::FRAC_PI_2;
/// assert!((d[1] + speed * h).abs() < 1e-15 && (d[2] - speed * h).abs() < 1e-15);
/// # Ok::<(), slerpscope_core::Error>(())
/// ```
pub trait Curve {
    /// The space the curve lies in.
    fn space(&self) -> Space;
    /// The keys as the curve uses them (group keys sign-fixed).
    fn keys(&self) -> &[Coords];
    /// Number of segments, `K − 1`.
    fn segment_count(&self) -> usize {
        self.keys().len() - 1
    }
    /// The point at local parameter `h ∈ [0, 1]` of `segment`.
    ///
    /// # Errors
    /// Where the curve has no point in f64 (squad's outer slerp between points no geodesic
    /// joins, the chapter-4 curve leaving its chart).
    ///
    /// # Panics
    /// If `segment ≥ segment_count()`.
    fn eval_segment(&self, segment: usize, h: f64) -> Result<Coords>;
    /// Samples `k ∈ range` of `segment` at `h = k/n`, appended to `out` in order
    /// (`range.end ≤ n + 1`). The default evaluates each point; curves override it with their
    /// dense methods.
    ///
    /// # Errors
    /// As [`Curve::eval_segment`].
    fn sample_range(
        &self,
        segment: usize,
        n: usize,
        range: Range<usize>,
        out: &mut Vec<Coords>,
    ) -> Result<()> {
        for k in range {
            out.push(self.eval_segment(segment, k as f64 / n as f64)?);
        }
        Ok(())
    }
    /// The point at global parameter `t ∈ [0, K−1]` (clamped): local parameter `t − i` of
    /// segment `i = ⌊t⌋` (the last segment at `t = K − 1`).
    ///
    /// # Errors
    /// As [`Curve::eval_segment`].
    fn eval(&self, t: f64) -> Result<Coords> {
        let (i, h) = split_parameter(self.segment_count(), t);
        self.eval_segment(i, h)
    }
    /// The first key: the curve's point at `t = 0`.
    fn start(&self) -> Coords {
        self.keys()[0]
    }
    /// The last key: the curve's point at `t = K − 1`.
    fn end(&self) -> Coords {
        self.keys()[self.keys().len() - 1]
    }
    /// The derivative `dq/dt` at global parameter `t` (clamped; at a key, that of the segment
    /// that starts there), where the curve has it in closed form; `None` otherwise. The
    /// default has none.
    fn deriv(&self, t: f64) -> Option<Coords> {
        let _ = t;
        None
    }
    /// The key times, where the curve was given any; `None` means `0, 1, …, K−1`, the global
    /// parameter. The default has none.
    fn key_times(&self) -> Option<&KeyTimes> {
        None
    }
    /// The key time of local parameter `h` of `segment` ([`KeyTimes::time`]; `segment + h`
    /// without key times).
    ///
    /// # Panics
    /// If `segment ≥ segment_count()`.
    fn time_at(&self, segment: usize, h: f64) -> f64 {
        match self.key_times() {
            Some(t) => t.time(segment, h),
            None if h == 1.0 => (segment + 1) as f64,
            None => segment as f64 + h,
        }
    }
    /// `(segment, h)` of a key time `τ ∈ [T₀, T_{K−1}]` ([`KeyTimes::locate`]; without key
    /// times `τ ∈ [0, K−1]` is the global parameter).
    ///
    /// # Errors
    /// [`Error::Times`] for a time that is not finite or outside the key times.
    fn locate(&self, tau: f64) -> Result<(usize, f64)> {
        match self.key_times() {
            Some(t) => Ok(t.locate(tau)?),
            None => {
                let m = self.segment_count();
                if !tau.is_finite() {
                    return Err(crate::TimesError::TimeNotFinite { time: tau }.into());
                }
                if !(0.0..=m as f64).contains(&tau) {
                    return Err(crate::TimesError::Outside {
                        time: tau,
                        first: 0.0,
                        last: m as f64,
                    }
                    .into());
                }
                Ok(split_parameter(m, tau))
            }
        }
    }
    /// The point at key time `τ` ([`Curve::locate`], then [`Curve::eval_segment`]).
    ///
    /// # Errors
    /// Those of [`Curve::locate`] and [`Curve::eval_segment`].
    fn eval_time(&self, tau: f64) -> Result<Coords> {
        let (i, h) = self.locate(tau)?;
        self.eval_segment(i, h)
    }
}

/// `(i, h)` with `t = i + h` for a curve of `m` segments: `t` clamped to `[0, m]`, the last
/// segment at `t = m`.
pub(crate) fn split_parameter(m: usize, t: f64) -> (usize, f64) {
    let t = t.clamp(0.0, m as f64);
    let i = (t.floor() as usize).min(m - 1);
    (i, t - i as f64)
}

/// The keys as a curve uses them: checked (at least two, all of one space) and, on the group
/// spaces, sign-fixed along the chain ([`crate::fix_signs`]; point spaces unchanged).
pub(crate) fn curve_keys(keys: &[Point]) -> Result<(Space, Vec<Coords>)> {
    if keys.len() < 2 {
        return Err(Error::TooFewKeys { got: keys.len() });
    }
    let space = keys[0].space();
    if let Some((i, k)) = keys.iter().enumerate().find(|(_, k)| k.space() != space) {
        return Err(Error::MixedSpaces {
            index: i,
            space: k.space(),
            first: space,
        });
    }
    let raw: Vec<Coords> = keys.iter().map(Point::coords).collect();
    Ok((space, crate::slerp::fix_signs(space, &raw)))
}
