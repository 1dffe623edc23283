//! A curve request: everything that defines a sampled curve — the space, the method, how each
//! slerp is evaluated, the raw keys, the samples per segment and their sharing — with one set
//! of defaults for the command line, the scene files and the viewer.
//!
//! ```
//! use slerpscope_core::{CurveRequest, Method, Space};
//!
//! let req = CurveRequest::new(Space::Sphere, Method::Slerp, vec![vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 0.0]]);
//! assert_eq!(req.samples, CurveRequest::DEFAULT_SAMPLES);
//! let built = req.build()?;
//! assert_eq!(built.plan.total(), CurveRequest::DEFAULT_SAMPLES + 1);
//! # Ok::<(), slerpscope_core::Error>(())
//! ```

use crate::any_curve::{build_curve_timed, AnyCurve, Method};
use crate::error::Result;
use crate::sampling::{key_lengths, SamplePlan};
use crate::slerp::Variant;
use crate::space::{Point, Space};
use crate::times::KeyTimes;

/// What defines a sampled curve, before anything is validated.
///
/// The fields carry no invariant: [`CurveRequest::build`] (or its steps [`points`](Self::points),
/// [`curve`](Self::curve), [`plan`](Self::plan)) checks them.
#[derive(Clone, Debug, PartialEq)]
pub struct CurveRequest {
    /// The space the keys live in.
    pub space: Space,
    /// Piecewise slerp, squad, or the projection + Bézier method.
    pub method: Method,
    /// How every slerp of the method is evaluated.
    pub variant: Variant,
    /// The keys as given: coordinates in the order of the space.
    pub keys: Vec<Vec<f64>>,
    /// Samples per segment N: the curve has (K−1)·N + 1 samples.
    pub samples: usize,
    /// Share the (K−1)·N samples among the segments in proportion to their angles or
    /// rapidities (Fig. 2.7) instead of N to each.
    pub reparam: bool,
    /// Project keys onto the quadric by scaling instead of refusing keys that are off it.
    pub normalize: bool,
    /// The key times (one per key, checked by [`curve`](Self::curve)); `None`: `0, 1, …, K−1`.
    /// The samples' `t` are then key times.
    pub times: Option<KeyTimes>,
}

/// A request built: its keys, its curve and how it is sampled.
pub struct BuiltRequest {
    /// The validated keys.
    pub keys: Vec<Point>,
    /// The curve through them.
    pub curve: AnyCurve,
    /// The samples of each segment.
    pub plan: SamplePlan,
}

impl CurveRequest {
    /// The samples per segment of every request that does not name them (the command line's
    /// `--samples`, a scene's `samples`, the viewer).
    pub const DEFAULT_SAMPLES: usize = 64;

    /// A request with the defaults: the default [`Variant`], [`Self::DEFAULT_SAMPLES`]
    /// samples per segment, uniform sharing, keys not normalised.
    #[must_use]
    pub fn new(space: Space, method: Method, keys: Vec<Vec<f64>>) -> Self {
        Self {
            space,
            method,
            variant: Variant::default(),
            keys,
            samples: Self::DEFAULT_SAMPLES,
            reparam: false,
            normalize: false,
            times: None,
        }
    }

    /// The keys as points of the space.
    ///
    /// # Errors
    /// A key that is not a point of the space (or, with `normalize`, cannot be projected onto
    /// it), naming its index.
    pub fn points(&self) -> Result<Vec<Point>> {
        Point::parse_keys(self.space, &self.keys, self.normalize)
    }

    /// The curve of the method through `keys` (the request's [`points`](Self::points)).
    ///
    /// # Errors
    /// Too few keys for the method, keys with no geodesic between them, a method that
    /// does not exist on the space, or key times that are not one per key.
    pub fn curve(&self, keys: &[Point]) -> Result<AnyCurve> {
        build_curve_timed(self.method, keys, self.variant, self.times.as_ref())
    }

    /// The sampling plan over the segments between `keys`: N to each, or with `reparam` the
    /// (K−1)·N shared in proportion to the segments' lengths.
    ///
    /// # Errors
    /// N = 0, or more than [`MAX_SAMPLES`](crate::MAX_SAMPLES) samples in all.
    pub fn plan(&self, keys: &[Point]) -> Result<SamplePlan> {
        let segments = keys.len().saturating_sub(1);
        if self.reparam {
            let coords: Vec<_> = keys.iter().map(Point::coords).collect();
            SamplePlan::reparametrised(&key_lengths(self.space, &coords), self.samples)
        } else {
            SamplePlan::uniform(segments, self.samples)
        }
    }

    /// Validates the keys, builds the curve and its sampling plan.
    ///
    /// # Errors
    /// The first error of [`points`](Self::points), [`curve`](Self::curve) or
    /// [`plan`](Self::plan).
    pub fn build(&self) -> Result<BuiltRequest> {
        let keys = self.points()?;
        let curve = self.curve(&keys)?;
        let plan = self.plan(&keys)?;
        Ok(BuiltRequest { keys, curve, plan })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_plans() {
        let keys = vec![
            vec![1.0, 0.0, 0.0],
            vec![0.0, 1.0, 0.0],
            vec![0.0, 0.0, 1.0],
        ];
        let mut r = CurveRequest::new(Space::Sphere, Method::Slerp, keys);
        assert_eq!(r.variant, Variant::default());
        assert_eq!(r.build().unwrap().plan.counts(), &[64, 64]);
        r.samples = 3;
        r.reparam = true;
        assert_eq!(r.build().unwrap().plan.total(), 7);
        r.samples = 0;
        assert!(r.build().is_err());
    }

    #[test]
    fn keys_off_the_quadric_need_normalize() {
        let mut r = CurveRequest::new(
            Space::Sphere,
            Method::Slerp,
            vec![vec![2.0, 0.0, 0.0], vec![0.0, 1.0, 0.0]],
        );
        assert!(r.points().is_err());
        r.normalize = true;
        assert_eq!(r.points().unwrap().len(), 2);
    }
}
