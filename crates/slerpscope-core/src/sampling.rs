//! How a curve is sampled: N samples per segment, or with reparametrisation (Fig. 2.7) `n_i`
//! in proportion to each segment's angle, every sample checked before it is handed on.

use crate::arc::Arc;
use crate::curve::Curve;
use crate::error::{Error, Result};
use crate::slerp::fix_signs;
use crate::space::{Coords, Space};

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
    #[must_use]
    pub fn counts(&self) -> &[usize] {
        &self.counts
    }

    /// Total number of samples, `Σ n_i + 1`.
    #[must_use]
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

impl SamplePlan {
    /// The key times of the samples of `curve` by this plan, in order: [`Curve::time_at`]
    /// of `(i, k/n_i)` and the last key's time ([`SamplePlan::parameters`] for a curve
    /// without key times), as [`sample_chunked`] hands them on.
    pub fn times<'a>(&'a self, curve: &'a dyn Curve) -> impl Iterator<Item = f64> + 'a {
        let m = self.counts.len();
        self.counts
            .iter()
            .enumerate()
            .flat_map(move |(i, &n)| (0..n).map(move |k| curve.time_at(i, k as f64 / n as f64)))
            .chain(std::iter::once(curve.time_at(m - 1, 1.0)))
    }
}

/// Segment lengths used by reparametrisation: the arc length between consecutive
/// (sign-fixed) keys, `θ` with `cos θ = q_i·q_{i+1}` or `φ` with `cosh φ = −⟨q_i,q_{i+1}⟩_L`
/// (thesis 2.1 and 3.2); 0 for null pairs and for pairs no geodesic joins.
#[must_use]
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
/// `chunk` points at a time), so that arbitrarily long outputs need bounded memory. `t` is
/// the key time ([`Curve::time_at`]): the global parameter `i + k/n_i` for a curve without
/// key times.
///
/// # Errors
/// Those of [`Curve::sample_range`] and [`check_samples`]; [`crate::TimesError::Indistinct`]
/// where a sample's time is not after the one before it in f64; the first error of `sink`.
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
    // every sample's time after the one before it (f64 may not hold the times of many
    // samples between close key times: see `TimesError::Indistinct`)
    let mut previous = f64::NEG_INFINITY;
    for (i, &n) in plan.counts.iter().enumerate() {
        let end = if i == last { n + 1 } else { n };
        let mut k = 0;
        while k < end {
            let k1 = (k + chunk).min(end);
            pts.clear();
            ts.clear();
            curve.sample_range(i, n, k..k1, &mut pts)?;
            // In key time (the global parameter `i + k/n` without key times).
            ts.extend((k..k1).map(|k| {
                if k == n {
                    curve.time_at(i, 1.0)
                } else {
                    curve.time_at(i, k as f64 / n as f64)
                }
            }));
            for (j, &t) in ts.iter().enumerate() {
                if t <= previous {
                    // a segment's first sample (its key) repeats the last of the one before
                    let at = if k + j == 0 { i - 1 } else { i };
                    return Err(crate::TimesError::Indistinct {
                        segment: at,
                        first: curve.time_at(at, 0.0),
                        last: curve.time_at(at, 1.0),
                        samples: plan.counts[at],
                    }
                    .into());
                }
                previous = t;
            }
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

/// The points of `curve` at the key times `at` (any order), each checked as a sample: what
/// `--at` prints.
///
/// # Errors
/// [`Error::Times`] for the first time that is not finite or outside the key times; those of
/// [`Curve::eval_segment`] and [`check_samples`].
pub fn sample_at(curve: &dyn Curve, at: &[f64]) -> Result<Vec<Coords>> {
    let space = curve.space();
    let mut out = Vec::with_capacity(at.len());
    for &tau in at {
        let p = curve.eval_time(tau)?;
        check_samples(space, &[tau], &[p])?;
        out.push(p);
    }
    Ok(out)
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
