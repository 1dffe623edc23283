//! Approximate angular velocity of a sampled curve (thesis 2.1 and 3.2):
//! `V(q_i) = (d(q_i, q_{i−1}) + d(q_i, q_{i+1}))/2`, one-sided at the ends (`V(q₀) = d(q₀,q₁)`).
//! It is the step length per sample, not divided by the step in `t`: that is what makes the
//! piecewise slerp of Fig. 2.6b jump at the keys and the reparametrised one of Fig. 2.7b flat.

use crate::arc::Arc;
use crate::error::{Error, Result};
use crate::space::{Coords, Space};
use std::fmt;
use std::str::FromStr;

/// How the distance between consecutive samples is measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Metric {
    /// `d(p,q) = ‖p − q‖`, the Euclidean norm of the coordinates (what the thesis uses, also
    /// on the Minkowski spaces).
    #[default]
    Euclidean,
    /// The length of the geodesic from `p` to `q` in the metric of the space: the angle `θ`
    /// (S³, S², elliptic split pairs) or rapidity `φ` (H₀², hyperbolic pairs); 0 for null
    /// pairs. Pairs no geodesic joins fall back to the chord `√|⟨p−q,p−q⟩|`.
    Intrinsic,
}

impl Metric {
    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Metric::Euclidean => "euclidean",
            Metric::Intrinsic => "intrinsic",
        }
    }

    /// The distance between two points of `space`.
    pub fn distance(self, space: Space, p: &Coords, q: &Coords) -> f64 {
        let d = [p[0] - q[0], p[1] - q[1], p[2] - q[2], p[3] - q[3]];
        match self {
            Metric::Euclidean => d.iter().map(|v| v * v).sum::<f64>().sqrt(),
            Metric::Intrinsic => match Arc::unflipped(space, *p, *q) {
                Ok(a) => a.length(),
                Err(_) => space.form(&d, &d).abs().sqrt(),
            },
        }
    }
}

impl fmt::Display for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Metric {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "euclidean" => Ok(Metric::Euclidean),
            "intrinsic" => Ok(Metric::Intrinsic),
            _ => Err(Error::UnknownName {
                what: "metric",
                value: s.into(),
                expected: &["euclidean", "intrinsic"],
            }),
        }
    }
}

/// `V(q_i)` for every sample (one-sided at both ends). A single sample has velocity 0.
pub fn angular_velocity(space: Space, samples: &[Coords], metric: Metric) -> Vec<f64> {
    let n = samples.len();
    if n < 2 {
        return vec![0.0; n];
    }
    let d: Vec<f64> = samples
        .windows(2)
        .map(|w| metric.distance(space, &w[0], &w[1]))
        .collect();
    (0..n)
        .map(|i| match i {
            0 => d[0],
            i if i == n - 1 => d[n - 2],
            i => 0.5 * (d[i - 1] + d[i]),
        })
        .collect()
}
