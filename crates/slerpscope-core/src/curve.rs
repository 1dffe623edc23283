//! Curves through K keys, their common interface, and how they are sampled.
//!
//! A curve through `K` keys has `K − 1` segments; the global parameter `t = i + h` names the
//! point at local parameter `h ∈ [0, 1]` of segment `i`. Sampled with `N` samples
//! per segment it gives `t = i + k/N` (`k = 0..N−1`) and the last key at `t = K − 1`:
//! `(K−1)·N + 1` samples. With reparametrisation (Fig. 2.7) segment `i` gets `n_i`
//! samples in proportion to its angle instead.

use crate::arc::Arc;
use crate::bezier::Bezier;
use crate::error::{Error, Result};
use crate::slerp::{arcs_between, fix_signs, sample_arc, Variant};
use crate::space::{Coords, Point, Space};
use crate::squad::Squad;
use std::fmt;
use std::ops::Range;
use std::str::FromStr;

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
}

/// `(i, h)` with `t = i + h` for a curve of `m` segments: `t` clamped to `[0, m]`, the last
/// segment at `t = m`.
pub(crate) fn split_parameter(m: usize, t: f64) -> (usize, f64) {
    let t = t.clamp(0.0, m as f64);
    let i = (t.floor() as usize).min(m - 1);
    (i, t - i as f64)
}

/// One of the curves [`build_curve`] makes, as a value: what a caller (the GPU path among
/// them) matches on to reach a curve's parts.
#[derive(Clone, Debug)]
pub enum AnyCurve {
    /// [`Method::Slerp`].
    Slerp(PiecewiseSlerp),
    /// [`Method::Squad`].
    Squad(Squad),
    /// [`Method::Bezier`].
    Bezier(Bezier),
}

impl AnyCurve {
    /// The method that made the curve.
    pub fn method(&self) -> Method {
        match self {
            AnyCurve::Slerp(_) => Method::Slerp,
            AnyCurve::Squad(_) => Method::Squad,
            AnyCurve::Bezier(_) => Method::Bezier,
        }
    }

    // The trait's methods, callable without importing [`Curve`] (as on a `Box<dyn Curve>`).

    /// [`Curve::space`].
    pub fn space(&self) -> Space {
        self.inner().space()
    }
    /// [`Curve::keys`].
    pub fn keys(&self) -> &[Coords] {
        self.inner().keys()
    }
    /// [`Curve::segment_count`].
    pub fn segment_count(&self) -> usize {
        self.inner().segment_count()
    }
    /// [`Curve::eval_segment`].
    ///
    /// # Errors
    /// As [`Curve::eval_segment`].
    ///
    /// # Panics
    /// If `segment ≥ segment_count()`.
    pub fn eval_segment(&self, segment: usize, h: f64) -> Result<Coords> {
        self.inner().eval_segment(segment, h)
    }
    /// [`Curve::eval`].
    ///
    /// # Errors
    /// As [`Curve::eval_segment`].
    pub fn eval(&self, t: f64) -> Result<Coords> {
        self.inner().eval(t)
    }
    /// [`Curve::start`].
    pub fn start(&self) -> Coords {
        self.inner().start()
    }
    /// [`Curve::end`].
    pub fn end(&self) -> Coords {
        self.inner().end()
    }
    /// [`Curve::deriv`].
    pub fn deriv(&self, t: f64) -> Option<Coords> {
        self.inner().deriv(t)
    }

    fn inner(&self) -> &dyn Curve {
        match self {
            AnyCurve::Slerp(c) => c,
            AnyCurve::Squad(c) => c,
            AnyCurve::Bezier(c) => c,
        }
    }
}

impl From<PiecewiseSlerp> for AnyCurve {
    fn from(c: PiecewiseSlerp) -> Self {
        AnyCurve::Slerp(c)
    }
}

impl From<Squad> for AnyCurve {
    fn from(c: Squad) -> Self {
        AnyCurve::Squad(c)
    }
}

impl From<Bezier> for AnyCurve {
    fn from(c: Bezier) -> Self {
        AnyCurve::Bezier(c)
    }
}

/// `curve.as_ref()` gives the curve as a trait object, as it did when [`build_curve`]
/// returned a box.
impl AsRef<dyn Curve> for AnyCurve {
    fn as_ref(&self) -> &(dyn Curve + 'static) {
        self
    }
}

impl Curve for AnyCurve {
    fn space(&self) -> Space {
        self.inner().space()
    }
    fn keys(&self) -> &[Coords] {
        self.inner().keys()
    }
    fn segment_count(&self) -> usize {
        self.inner().segment_count()
    }
    fn eval_segment(&self, segment: usize, h: f64) -> Result<Coords> {
        self.inner().eval_segment(segment, h)
    }
    fn sample_range(
        &self,
        segment: usize,
        n: usize,
        range: Range<usize>,
        out: &mut Vec<Coords>,
    ) -> Result<()> {
        self.inner().sample_range(segment, n, range, out)
    }
    fn eval(&self, t: f64) -> Result<Coords> {
        self.inner().eval(t)
    }
    fn start(&self) -> Coords {
        self.inner().start()
    }
    fn end(&self) -> Coords {
        self.inner().end()
    }
    fn deriv(&self, t: f64) -> Option<Coords> {
        self.inner().deriv(t)
    }
}

/// The interpolation method (`--method`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// Piecewise slerp / MSlerp: one geodesic per pair of consecutive keys (Fig. 2.6, 3.5).
    Slerp,
    /// Squad / MSquad through all keys, C¹ at the keys (Fig. 2.8, 3.6).
    Squad,
    /// The projection + cubic Bézier method of thesis ch. 4 (Fig. 4.1–4.3).
    Bezier,
}

impl Method {
    /// All three.
    pub const ALL: [Method; 3] = [Method::Slerp, Method::Squad, Method::Bezier];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Method::Slerp => "slerp",
            Method::Squad => "squad",
            Method::Bezier => "bezier",
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| Error::UnknownName {
                what: "method",
                value: s.into(),
                expected: &["slerp", "squad", "bezier"],
            })
    }
}

/// Piecewise slerp / MSlerp through K ≥ 2 keys (Fig. 2.6, 3.5). Group keys are sign-fixed
/// first (each key on the side of the previous one), which is the shortest-path rule (README,
/// "Conventions") applied along the chain; the samples are then continuous in sign.
#[derive(Clone, Debug)]
pub struct PiecewiseSlerp {
    space: Space,
    keys: Vec<Coords>,
    arcs: Vec<Arc>,
    variant: Variant,
}

impl PiecewiseSlerp {
    /// Piecewise slerp through `keys` with `variant`.
    ///
    /// # Errors
    /// [`Error::TooFewKeys`], [`Error::MixedSpaces`], and [`Error::KeyPair`] for a pair of
    /// keys that no geodesic joins (antipodal points of the sphere, de Sitter points with
    /// `⟨p,q⟩_L ≤ −1`).
    pub fn new(keys: &[Point], variant: Variant) -> Result<Self> {
        let space = check_keys(keys)?;
        let raw: Vec<Coords> = keys.iter().map(Point::coords).collect();
        let keys = fix_signs(space, &raw);
        let arcs = arcs_between(space, &keys, false)?;
        Ok(Self {
            space,
            keys,
            arcs,
            variant,
        })
    }

    /// The geodesic set-up of each segment.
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
    /// `dq/dt` of the segment's geodesic in closed form ([`Arc::derivative`]).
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

/// Checks that there are at least two keys, all of one space.
pub(crate) fn check_keys(keys: &[Point]) -> Result<Space> {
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
    Ok(space)
}

/// Builds the curve of `method` through `keys`.
///
/// # Errors
/// Those of [`PiecewiseSlerp::new`], [`Squad::new`] and [`Bezier::new`].
pub fn build_curve(method: Method, keys: &[Point], variant: Variant) -> Result<AnyCurve> {
    Ok(match method {
        Method::Slerp => AnyCurve::Slerp(PiecewiseSlerp::new(keys, variant)?),
        Method::Squad => AnyCurve::Squad(Squad::new(keys, variant)?),
        Method::Bezier => AnyCurve::Bezier(Bezier::new(keys, variant)?),
    })
}

/// The largest number of samples one request may ask for.
pub const MAX_SAMPLES: u64 = 1_000_000_000;

/// How many samples each segment gets.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SamplePlan {
    /// `n_i` for each segment, all ≥ 1 (the invariant the constructors keep).
    counts: Vec<usize>,
}

impl SamplePlan {
    /// `n` samples in every one of `segments` segments.
    ///
    /// # Errors
    /// [`Error::Samples`] for `n = 0` or more than [`MAX_SAMPLES`] samples in all.
    pub fn uniform(segments: usize, n: usize) -> Result<Self> {
        Self::check(segments, n)?;
        Ok(Self {
            counts: vec![n; segments],
        })
    }

    /// Reparametrisation (Fig. 2.7): the `segments·n` samples are shared among the
    /// segments in proportion to their lengths (`lengths[i]`, the angle `θ` or rapidity `φ`
    /// between keys `i` and `i+1`), at least one each, by largest remainders. If every length
    /// is zero the samples are shared equally.
    ///
    /// # Errors
    /// As [`SamplePlan::uniform`].
    pub fn reparametrised(lengths: &[f64], n: usize) -> Result<Self> {
        let m = lengths.len();
        Self::check(m, n)?;
        let total = m * n;
        let sum: f64 = lengths.iter().sum();
        if !(sum > 0.0 && sum.is_finite()) {
            return Self::uniform(m, n);
        }
        let spare = total - m; // one each is given up front
        let exact: Vec<f64> = lengths.iter().map(|l| l / sum * spare as f64).collect();
        let mut counts: Vec<usize> = exact.iter().map(|e| 1 + e.floor() as usize).collect();
        let mut left = total - counts.iter().sum::<usize>();
        let mut order: Vec<usize> = (0..m).collect();
        order.sort_by(|&a, &b| {
            let fa = exact[a] - exact[a].floor();
            let fb = exact[b] - exact[b].floor();
            fb.total_cmp(&fa).then(a.cmp(&b))
        });
        for &i in order.iter().cycle() {
            if left == 0 {
                break;
            }
            counts[i] += 1;
            left -= 1;
        }
        Ok(Self { counts })
    }

    fn check(segments: usize, n: usize) -> Result<()> {
        let total = (segments as u64)
            .checked_mul(n as u64)
            .and_then(|t| t.checked_add(1));
        match total {
            Some(t) if n > 0 && t <= MAX_SAMPLES => Ok(()),
            _ => Err(Error::Samples {
                per_segment: n as u64,
                segments,
            }),
        }
    }

    /// `n_i`, the samples of each segment (all ≥ 1).
    pub fn counts(&self) -> &[usize] {
        &self.counts
    }

    /// Total number of samples, `Σ n_i + 1`.
    pub fn total(&self) -> usize {
        self.counts.iter().sum::<usize>() + 1
    }

    /// The global parameters `t = i + k/n_i` and the final `K − 1`, in order.
    pub fn parameters(&self) -> impl Iterator<Item = f64> + '_ {
        self.counts
            .iter()
            .enumerate()
            .flat_map(|(i, &n)| (0..n).map(move |k| i as f64 + k as f64 / n as f64))
            .chain(std::iter::once(self.counts.len() as f64))
    }
}

/// Segment lengths used by reparametrisation: the arc length between consecutive
/// (sign-fixed) keys, `θ` with `cos θ = q_i·q_{i+1}` or `φ` with `cosh φ = −⟨q_i,q_{i+1}⟩_L`
/// (thesis 2.1 and 3.2); 0 for null pairs and for pairs no geodesic joins.
pub fn key_lengths(space: Space, keys: &[Coords]) -> Vec<f64> {
    let keys = fix_signs(space, keys);
    keys.windows(2)
        .map(|w| {
            Arc::unflipped(space, w[0], w[1])
                .map(|a| a.length())
                .unwrap_or(0.0)
        })
        .collect()
}

/// Samples a curve by a plan, calling `sink` with chunks of `(t, point)` in order (at most
/// `chunk` points at a time), so that arbitrarily long outputs need bounded memory.
///
/// # Errors
/// Those of [`Curve::sample_range`] and [`check_samples`], and the first error of `sink`.
pub fn sample_chunked(
    curve: &dyn Curve,
    plan: &SamplePlan,
    chunk: usize,
    mut sink: impl FnMut(&[f64], &[Coords]) -> Result<()>,
) -> Result<()> {
    let chunk = chunk.max(1);
    let space = curve.space();
    let mut pts = Vec::with_capacity(chunk.min(plan.total()));
    let mut ts = Vec::with_capacity(chunk.min(plan.total()));
    let last = plan.counts.len() - 1;
    for (i, &n) in plan.counts.iter().enumerate() {
        let end = if i == last { n + 1 } else { n };
        let mut k = 0;
        while k < end {
            let k1 = (k + chunk).min(end);
            pts.clear();
            ts.clear();
            curve.sample_range(i, n, k..k1, &mut pts)?;
            ts.extend((k..k1).map(|k| {
                if k == n {
                    (i + 1) as f64
                } else {
                    i as f64 + k as f64 / n as f64
                }
            }));
            check_samples(space, &ts, &pts)?;
            sink(&ts, &pts)?;
            k = k1;
        }
    }
    Ok(())
}

/// Refuses a chunk of samples of which one is not a valid point of `space` (see
/// [`Space::check_sample`]): non-finite, on the wrong side of the light cone, or beyond the
/// supported range. No curve is printed or drawn with such a point.
///
/// # Errors
/// [`Error::Sample`] for the first such sample.
pub fn check_samples(space: Space, ts: &[f64], pts: &[Coords]) -> Result<()> {
    for (t, p) in ts.iter().zip(pts) {
        space.check_sample(p).map_err(|reason| Error::Sample {
            t: *t,
            space,
            point: *p,
            reason,
        })?;
    }
    Ok(())
}

/// All samples of a curve by a plan: `(t, point)` pairs.
///
/// # Errors
/// As [`sample_chunked`].
pub fn sample(curve: &dyn Curve, plan: &SamplePlan) -> Result<(Vec<f64>, Vec<Coords>)> {
    let mut ts = Vec::with_capacity(plan.total());
    let mut pts = Vec::with_capacity(plan.total());
    sample_chunked(curve, plan, 1 << 16, |t, p| {
        ts.extend_from_slice(t);
        pts.extend_from_slice(p);
        Ok(())
    })?;
    Ok((ts, pts))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(space: Space, raw: &[Vec<f64>]) -> Vec<Point> {
        Point::parse_keys(space, raw, true).unwrap()
    }

    fn cases() -> Vec<(Space, Vec<Point>)> {
        let r = 0.8f64;
        vec![
            (
                Space::Sphere,
                keys(
                    Space::Sphere,
                    &[
                        vec![1.0, 0.0, 0.0],
                        vec![0.0, 1.0, 0.0],
                        vec![0.0, 0.6, 0.8],
                        vec![0.6, 0.0, 0.8],
                    ],
                ),
            ),
            (
                Space::Quaternion,
                keys(
                    Space::Quaternion,
                    &[
                        vec![1.0, 0.0, 0.0, 0.0],
                        vec![0.0, 1.0, 0.0, 0.0],
                        vec![-0.5, 0.5, 0.5, 0.5],
                    ],
                ),
            ),
            (
                Space::Hyperbolic,
                keys(
                    Space::Hyperbolic,
                    &[
                        vec![1.0, 0.0, 0.0],
                        vec![r.cosh(), r.sinh(), 0.0],
                        vec![(2.0 * r).cosh(), 0.0, (2.0 * r).sinh()],
                    ],
                ),
            ),
            (
                Space::Lorentzian,
                keys(
                    Space::Lorentzian,
                    &[
                        vec![0.0, 0.0, 1.0],
                        vec![r.sinh(), 0.0, r.cosh()],
                        vec![0.0, 1.0, 0.0],
                        vec![0.5, 0.5, 1.0],
                    ],
                ),
            ),
        ]
    }

    #[test]
    fn eval_is_the_global_parameter_and_starts_and_ends_at_the_keys() {
        for (space, ks) in cases() {
            for m in Method::ALL {
                let Ok(c) = build_curve(m, &ks, Variant::default()) else {
                    continue;
                };
                assert_eq!(c.method(), m);
                assert_eq!(c.start(), c.keys()[0]);
                assert_eq!(c.end(), *c.keys().last().unwrap());
                assert_eq!(c.eval(0.0).unwrap(), c.start(), "{space} {m}");
                assert_eq!(
                    c.eval(c.segment_count() as f64).unwrap(),
                    c.end(),
                    "{space} {m}"
                );
                assert_eq!(c.eval(-3.0).unwrap(), c.start());
                for k in 0..=8 * c.segment_count() {
                    let t = k as f64 / 8.0;
                    let i = (t.floor() as usize).min(c.segment_count() - 1);
                    let want = c.eval_segment(i, t - i as f64).unwrap();
                    assert_eq!(c.eval(t).unwrap(), want, "{space} {m} t={t}");
                    let dynamic: &dyn Curve = c.as_ref();
                    assert_eq!(dynamic.eval(t).unwrap(), want);
                }
            }
        }
    }

    #[test]
    fn slerp_derivative_is_the_central_difference() {
        for (space, ks) in cases() {
            let c = build_curve(Method::Slerp, &ks, Variant::default()).unwrap();
            let d = 1e-5;
            for k in 1..8 * c.segment_count() {
                let t = k as f64 / 8.0 + 0.03;
                let (a, b) = (c.eval(t - d).unwrap(), c.eval(t + d).unwrap());
                let fd: Vec<f64> = (0..4).map(|j| (b[j] - a[j]) / (2.0 * d)).collect();
                let q = c.deriv(t).unwrap();
                let scale = q.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                for j in 0..4 {
                    assert!(
                        (q[j] - fd[j]).abs() < 1e-8 * scale,
                        "{space} t={t}: {q:?} vs {fd:?}"
                    );
                }
            }
            let sq = build_curve(Method::Squad, &ks, Variant::default());
            assert!(sq.map_or(true, |s| s.deriv(0.5).is_none()));
        }
    }

    #[test]
    fn reparametrisation_shares_by_length() {
        let p = SamplePlan::reparametrised(&[1.0, 2.0, 1.0], 8).unwrap();
        assert_eq!(p.counts.iter().sum::<usize>(), 24);
        assert_eq!(p.counts, vec![6, 12, 6]);
        let p = SamplePlan::reparametrised(&[1.0, 0.0, 1e-9], 2).unwrap();
        assert_eq!(p.counts.iter().sum::<usize>(), 6);
        assert!(p.counts.iter().all(|&c| c >= 1));
        assert_eq!(
            SamplePlan::reparametrised(&[0.0, 0.0], 3).unwrap().counts,
            vec![3, 3]
        );
        assert!(SamplePlan::uniform(3, 0).is_err());
        assert!(SamplePlan::uniform(3, usize::MAX).is_err());
        let u = SamplePlan::uniform(2, 4).unwrap();
        let t: Vec<f64> = u.parameters().collect();
        assert_eq!(t, vec![0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]);
    }
}
