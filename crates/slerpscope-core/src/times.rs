//! Key times: the time `T_i` at which a curve passes through key `i`.
//!
//! A curve through `K` keys has `K − 1` segments; segment `i` runs from `T_i` to `T_{i+1}`,
//! and its local parameter is `h = (τ − T_i)/(T_{i+1} − T_i) ∈ [0, 1]`. Without times the keys
//! are at `0, 1, …, K−1` and the key time is the global parameter `t = i + h` of [`crate::Curve`]
//! (the same numbers, bit for bit). Slerp and the projection method map each segment linearly
//! onto its interval (as scipy's `Slerp(times, rotations)` does); squad and the spline take
//! the intervals into their shape, so that they are smooth in time.
//!
//! ```
//! use slerpscope_core::KeyTimes;
//! let t = KeyTimes::new(vec![0.0, 0.5, 2.0])?;
//! assert_eq!(t.locate(1.25)?, (1, 0.5));
//! assert_eq!(t.time(1, 0.5), 1.25);
//! assert!(t.locate(2.5).is_err());
//! assert!(KeyTimes::new(vec![0.0, 0.0]).is_err());
//! assert!(KeyTimes::uniform(3).is_uniform());
//! # Ok::<(), slerpscope_core::TimesError>(())
//! ```

use crate::error::fmt_num;
use thiserror::Error;

/// What is wrong with key times, or with a time asked of a curve. Indices are 0-based.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TimesError {
    /// No times at all.
    #[error("no key times given; a curve needs one time per key")]
    Empty,
    /// Not one time per key.
    #[error("{times} key time{} for {keys} keys; give one time per key", if *.times == 1 { "" } else { "s" })]
    Count { times: usize, keys: usize },
    /// A key time that is NaN or infinite.
    #[error("key time {index} = {} is not finite", fmt_num(*.value))]
    NotFinite { index: usize, value: f64 },
    /// A key time not after the one before it.
    #[error("key time {index} = {} is not after key time {} = {}; key times must be strictly increasing", fmt_num(*.value), .index - 1, fmt_num(*.previous))]
    NotIncreasing {
        index: usize,
        value: f64,
        previous: f64,
    },
    /// Two key times whose difference overflows f64.
    #[error("key time {index} − key time {} = {} − {} overflows", .index - 1, fmt_num(*.value), fmt_num(*.previous))]
    Overflow {
        index: usize,
        value: f64,
        previous: f64,
    },
    /// Two key times so close, for the samples asked of the segment between them, that f64
    /// cannot tell the samples' times apart: printed, several rows would share one time, or
    /// a key's time would stand beside a point that is not the key.
    #[error("key time {} = {} and key time {} = {} are too close for {samples} samples per segment: the samples' times are not distinct in f64; give fewer samples or key times that differ in more digits", .segment, fmt_num(*.first), .segment + 1, fmt_num(*.last))]
    Indistinct {
        segment: usize,
        first: f64,
        last: f64,
        samples: usize,
    },
    /// A time asked of a curve that is NaN or infinite.
    #[error("the time {} is not finite", fmt_num(*.time))]
    TimeNotFinite { time: f64 },
    /// A time asked of a curve outside its key times.
    #[error("the time {} is outside the key times [{}, {}]", fmt_num(*.time), fmt_num(*.first), fmt_num(*.last))]
    Outside { time: f64, first: f64, last: f64 },
}

/// Key times `T₀ < T₁ < … < T_{K−1}`: all finite, strictly increasing, with finite
/// differences (the invariant [`KeyTimes::new`] keeps).
#[derive(Clone, Debug, PartialEq)]
pub struct KeyTimes {
    times: Vec<f64>,
}

impl KeyTimes {
    /// Checks and keeps `times`.
    ///
    /// # Errors
    /// [`TimesError::Empty`], [`TimesError::NotFinite`], [`TimesError::NotIncreasing`] or
    /// [`TimesError::Overflow`] for the first time at fault.
    pub fn new(times: Vec<f64>) -> Result<Self, TimesError> {
        if times.is_empty() {
            return Err(TimesError::Empty);
        }
        for (index, &value) in times.iter().enumerate() {
            if !value.is_finite() {
                return Err(TimesError::NotFinite { index, value });
            }
            if index > 0 {
                let previous = times[index - 1];
                if value <= previous {
                    return Err(TimesError::NotIncreasing {
                        index,
                        value,
                        previous,
                    });
                }
                if !(value - previous).is_finite() {
                    return Err(TimesError::Overflow {
                        index,
                        value,
                        previous,
                    });
                }
            }
        }
        Ok(Self { times })
    }

    /// `0, 1, …, keys − 1`: the times of a curve that names none.
    #[must_use]
    pub fn uniform(keys: usize) -> Self {
        Self {
            times: (0..keys).map(|i| i as f64).collect(),
        }
    }

    /// Whether these are exactly `0, 1, …, K−1`.
    #[must_use]
    pub fn is_uniform(&self) -> bool {
        self.times.iter().enumerate().all(|(i, &t)| t == i as f64)
    }

    /// The times.
    #[must_use]
    pub fn as_slice(&self) -> &[f64] {
        &self.times
    }

    /// `K`, the number of times.
    #[must_use]
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Never true (there is at least one time); for clippy's sake.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// `T₀`.
    #[must_use]
    pub fn first(&self) -> f64 {
        self.times[0]
    }

    /// `T_{K−1}`.
    #[must_use]
    pub fn last(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// `Δ_i = T_{i+1} − T_i > 0`, the duration of segment `i`.
    ///
    /// # Panics
    /// If `segment ≥ K − 1`.
    #[must_use]
    pub fn duration(&self, segment: usize) -> f64 {
        self.times[segment + 1] - self.times[segment]
    }

    /// Checks that there is one time per key.
    ///
    /// # Errors
    /// [`TimesError::Count`] otherwise.
    pub fn check_keys(&self, keys: usize) -> Result<(), TimesError> {
        if self.times.len() == keys {
            Ok(())
        } else {
            Err(TimesError::Count {
                times: self.times.len(),
                keys,
            })
        }
    }

    /// The time of local parameter `h` of `segment`: `T_i + h·Δ_i`, and exactly `T_{i+1}` at
    /// `h = 1`. For [`uniform`](Self::uniform) times this is `i + h`, bit for bit.
    ///
    /// # Panics
    /// If `segment ≥ K − 1`.
    #[must_use]
    pub fn time(&self, segment: usize, h: f64) -> f64 {
        if h == 1.0 {
            self.times[segment + 1]
        } else {
            self.times[segment] + h * self.duration(segment)
        }
    }

    /// `(i, h)` of a time `τ ∈ [T₀, T_{K−1}]`: the segment whose interval holds it (the
    /// later one at an inner key, the last one at `T_{K−1}`) and
    /// `h = (τ − T_i)/(T_{i+1} − T_i) ∈ [0, 1]`.
    ///
    /// # Errors
    /// [`TimesError::TimeNotFinite`], [`TimesError::Outside`]; [`TimesError::Count`] for
    /// fewer than two times (no segment).
    pub fn locate(&self, tau: f64) -> Result<(usize, f64), TimesError> {
        let m = self.times.len() - 1;
        if m == 0 {
            return Err(TimesError::Count { times: 1, keys: 2 });
        }
        if !tau.is_finite() {
            return Err(TimesError::TimeNotFinite { time: tau });
        }
        if !(self.first()..=self.last()).contains(&tau) {
            return Err(TimesError::Outside {
                time: tau,
                first: self.first(),
                last: self.last(),
            });
        }
        let i = self.times.partition_point(|&t| t <= tau).clamp(1, m) - 1;
        let h = ((tau - self.times[i]) / self.duration(i)).clamp(0.0, 1.0);
        Ok((i, h))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_name_the_time_at_fault() {
        let e = KeyTimes::new(vec![0.0, 1.0, 1.0]).unwrap_err();
        assert_eq!(
            e,
            TimesError::NotIncreasing {
                index: 2,
                value: 1.0,
                previous: 1.0
            }
        );
        assert!(e
            .to_string()
            .contains("key time 2 = 1 is not after key time 1 = 1"));
        assert!(matches!(
            KeyTimes::new(vec![0.0, f64::NAN]),
            Err(TimesError::NotFinite { index: 1, .. })
        ));
        assert!(matches!(
            KeyTimes::new(vec![-f64::MAX, f64::MAX]),
            Err(TimesError::Overflow { index: 1, .. })
        ));
        assert_eq!(KeyTimes::new(vec![]), Err(TimesError::Empty));
        let t = KeyTimes::new(vec![0.0, 3.0]).unwrap();
        assert_eq!(
            t.check_keys(3),
            Err(TimesError::Count { times: 2, keys: 3 })
        );
        assert!(t.check_keys(2).is_ok());
    }

    #[test]
    fn locate_and_time_are_inverse_and_uniform_is_the_parameter() {
        let t = KeyTimes::new(vec![-1.0, 0.5, 4.0, 4.25]).unwrap();
        assert_eq!(t.locate(-1.0).unwrap(), (0, 0.0));
        assert_eq!(t.locate(0.5).unwrap(), (1, 0.0));
        assert_eq!(t.locate(4.25).unwrap(), (2, 1.0));
        for k in 0..=100 {
            let tau = -1.0 + 5.25 * k as f64 / 100.0;
            let (i, h) = t.locate(tau).unwrap();
            assert!((t.time(i, h) - tau).abs() <= 4.0 * f64::EPSILON * 5.0);
        }
        assert!(matches!(
            t.locate(4.3),
            Err(TimesError::Outside { time, .. }) if time == 4.3
        ));
        assert!(matches!(
            t.locate(f64::NAN),
            Err(TimesError::TimeNotFinite { .. })
        ));
        let u = KeyTimes::uniform(5);
        assert!(u.is_uniform() && !t.is_uniform());
        for i in 0..4 {
            for k in 0..7 {
                let h = k as f64 / 7.0;
                assert_eq!(u.time(i, h).to_bits(), (i as f64 + h).to_bits());
            }
            assert_eq!(u.time(i, 1.0), (i + 1) as f64);
        }
    }
}
