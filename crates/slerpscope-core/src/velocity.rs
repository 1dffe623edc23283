//! Approximate angular velocity of a sampled curve (thesis 2.1 and 3.2):
//! `V(q_i) = (d(q_i, q_{i−1}) + d(q_i, q_{i+1}))/2`, one-sided at the ends (`V(q₀) = d(q₀,q₁)`).
//! It is the step length per sample, not divided by the step in `t`: that is what makes the
//! piecewise slerp of Fig. 2.6b jump at the keys and the reparametrised one of Fig. 2.7b flat.
//!
//! On the Minkowski spaces the thesis measures `d(q₀,q₁) = ‖q₀ − q₁‖` in the split norm (§3.2,
//! the paragraph before Şekil 3.1): the chord's length in the space's own form,
//! [`Metric::Minkowski`], under which MSlerp has constant steps (Teorem 3.1.5).
//! [`Metric::default_for`] picks it there and the Euclidean norm on S³ and S².

use crate::arc::Arc;
use crate::error::{Error, Result};
use crate::space::{Coords, Space};
use std::fmt;
use std::str::FromStr;

/// How the distance between consecutive samples is measured.
///
/// `Default` is [`Metric::Euclidean`], the thesis's choice on S³ and S² only; a caller that
/// knows the space takes [`Metric::default_for`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Metric {
    /// `d(p,q) = ‖p − q‖`, the Euclidean norm of the coordinates (the thesis's on S³ and S²;
    /// on the Minkowski spaces only a comparison: it is not constant along MSlerp).
    #[default]
    Euclidean,
    /// `d(p,q) = √|⟨p − q, p − q⟩|` in the space's own form (the norm of Tanım 1.1.3): the split norm `√|N(Δ)|` on the
    /// split quaternions, the Lorentz norm on H₀² and S₁², the Euclidean norm on S³ and S²
    /// (thesis §3.2, `d(q₀,q₁) = ‖q₀ − q₁‖` in the split norm). Along a geodesic of rapidity
    /// (angle) step `s` it is `2 sinh(s/2)` (`2 sin(s/2)`), the same for every step
    /// (Teorem 3.1.5); 0 along a null geodesic.
    ///
    /// `⟨Δ,Δ⟩` is summed in twice the working precision ([`Space::form2`]); `Δ` itself is
    /// exact (Sterbenz) for neighbouring samples. What remains is the samples' own rounding,
    /// about `ε·K` in each coordinate of points of Euclidean norm `K`: the relative error of
    /// `d` is then about `2ε·K²/d` (for consecutive samples of MSlerp at distance `r` from
    /// the origin `K ≈ cosh r`, the chord's Euclidean length is about `K·d`). Along MSlerp the
    /// steps were measured equal within `4ε·K²/d` and are tested to `8ε·K²/d`: 1e-12 wherever
    /// `d ≥ 1.8e-3·K²`.
    Minkowski,
    /// The length of the geodesic from `p` to `q` in the metric of the space: the angle `θ`
    /// (S³, S², elliptic split pairs) or rapidity `φ` (H₀², hyperbolic pairs); 0 for null
    /// pairs. Pairs no geodesic joins fall back to the chord `√|⟨p−q,p−q⟩|`.
    Intrinsic,
}

impl Metric {
    /// The CLI name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Metric::Euclidean => "euclidean",
            Metric::Intrinsic => "intrinsic",
            Metric::Minkowski => "minkowski",
        }
    }

    /// All three, in the order of their CLI names' list.
    pub const ALL: [Metric; 3] = [Metric::Minkowski, Metric::Euclidean, Metric::Intrinsic];

    /// The thesis's metric for `space`: [`Metric::Minkowski`] on `split`, `hyperbolic` and
    /// `lorentzian` (§3.2), [`Metric::Euclidean`] on `quaternion` and `sphere` (§2.1; there
    /// the two are the same norm).
    #[must_use]
    pub fn default_for(space: Space) -> Metric {
        if space.is_minkowski() {
            Metric::Minkowski
        } else {
            Metric::Euclidean
        }
    }

    /// The distance between two points of `space`.
    #[must_use]
    pub fn distance(self, space: Space, p: &Coords, q: &Coords) -> f64 {
        let d = [p[0] - q[0], p[1] - q[1], p[2] - q[2], p[3] - q[3]];
        match self {
            Metric::Minkowski if space.is_minkowski() => space.form_accurate(&d, &d).abs().sqrt(),
            Metric::Euclidean | Metric::Minkowski => d.iter().map(|v| v * v).sum::<f64>().sqrt(),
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
            "minkowski" => Ok(Metric::Minkowski),
            _ => Err(Error::UnknownName {
                what: "metric",
                value: s.into(),
                expected: &["minkowski", "euclidean", "intrinsic"],
            }),
        }
    }
}

/// `V(q_i)` for every sample (one-sided at both ends). A single sample has velocity 0.
#[must_use]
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::any_curve::{build_curve, Method};
    use crate::sampling::{sample, SamplePlan};
    use crate::slerp::Variant;
    use crate::space::Point;
    use crate::split::SplitQuaternion;
    use glam::DVec3;

    /// Pairs of keys of every Minkowski space, near and far (Euclidean norm up to about
    /// cosh 6 ≈ 202, i.e. distance 6 from the origin), in every regime that has a length.
    fn pairs() -> Vec<(Space, Coords, Coords)> {
        let mut v = Vec::new();
        let h = |r: f64, a: f64| [0.0, r.cosh(), r.sinh() * a.cos(), r.sinh() * a.sin()];
        let ds = |x: f64, a: f64| {
            let r = (1.0 + x * x).sqrt();
            [0.0, x, r * a.cos(), r * a.sin()]
        };
        for (r0, r1, a0, a1) in [
            (0.0, 0.5, 0.0, 0.0),
            (0.3, 2.0, 0.2, 1.1),
            (2.0, 4.0, 0.0, 2.0),
            (6.0, 6.0, 0.0, 0.4),
            (6.0, 5.5, 1.0, 1.3),
            (4.0, 6.0, -1.0, 2.5),
        ] {
            v.push((Space::Hyperbolic, h(r0, a0), h(r1, a1)));
        }
        // de Sitter: timelike geodesics (c > 1) and spacelike ones (|c| < 1)
        for (x0, x1, a0, a1) in [
            (0.0, 1.0, 0.0, 0.0),
            (-3.0, 40.0, 0.3, 0.5),
            (100.0, 200.0, 0.0, 0.0),
            (0.2, 0.1, 0.0, 2.0),
            (150.0, 150.0, 0.0, 0.005),
        ] {
            v.push((Space::Lorentzian, ds(x0, a0), ds(x1, a1)));
        }
        // split quaternions: boosts (hyperbolic arcs) and rotations (elliptic arcs)
        let b = |axis: DVec3, r: f64| SplitQuaternion::from_boost(axis, r).unwrap();
        let t = |axis: DVec3, a: f64| SplitQuaternion::from_timelike_rotation(axis, a).unwrap();
        let base = b(DVec3::new(0.3, 1.0, 0.2), 5.0) * t(DVec3::X, 0.7);
        for (q0, q1) in [
            (SplitQuaternion::IDENTITY, b(DVec3::Z, 1.0)),
            (base, base * b(DVec3::Y, 1.5)),
            (base, base * t(DVec3::new(1.0, 0.3, 0.1), 2.0)),
            (b(DVec3::Y, 12.0), b(DVec3::Y, 11.0) * t(DVec3::X, 0.01)),
        ] {
            v.push((Space::Split, q0.to_array(), q1.to_array()));
        }
        v
    }

    /// The relative spread `(max − min)/max` of V along one MSlerp, the smallest V, and `K`.
    fn spread(space: Space, keys: &[Point], n: usize, var: Variant) -> (f64, f64, f64) {
        let c = build_curve(Method::Slerp, keys, var).unwrap();
        let (_, pts) = sample(&c, &SamplePlan::uniform(1, n).unwrap()).unwrap();
        let v = angular_velocity(space, &pts, Metric::Minkowski);
        let (lo, hi) = v
            .iter()
            .fold((f64::MAX, 0.0f64), |(l, h), x| (l.min(*x), h.max(*x)));
        let k = pts
            .iter()
            .map(|p| p.iter().map(|x| x * x).sum::<f64>().sqrt())
            .fold(1.0f64, f64::max);
        ((hi - lo) / hi, lo, k)
    }

    /// Teorem 3.1.5: MSlerp has constant steps in the space's own norm. The samples carry
    /// their own rounding, about `ε·K` per coordinate for points of Euclidean norm `K`, and
    /// the chord `Δ` between neighbours has Euclidean length about `K·d`, so `⟨Δ,Δ⟩ = d²`
    /// changes by up to about `2·(K·d)·(2εK)` and `d` by a relative `2εK²/d`; measured over
    /// these cases the spread stays below `4εK²/d`, and is held to `8εK²/d`. That is 1e-12
    /// wherever `d ≥ 1.8e-3·K²` — near the origin (K ≤ 1.2) down to steps of 2.6e-3, i.e.
    /// N ≤ 380 samples per unit of rapidity, and at distance 6 (K ≈ 202 … 285) only for steps
    /// of 75 and more: there the samples' rounding, not the metric, sets the spread (4e-8
    /// at N = 20000 between keys at distance 6).
    #[test]
    fn mslerp_has_constant_steps_in_the_split_norm() {
        let mut in_regime = 0;
        for (space, a, b) in pairs() {
            let keys = [a, b].map(|p| Point::new(space, &p[4 - space.dim()..]).unwrap());
            for n in [2usize, 8, 64, 1000, 20000] {
                for var in Variant::ALL {
                    let (s, d, k) = spread(space, &keys, n, var);
                    let bound = 8.0 * f64::EPSILON * k * k / d;
                    assert!(s <= bound, "{space} n={n} {var}: spread {s:e} > {bound:e}");
                    if bound <= 1e-12 {
                        in_regime += 1;
                        assert!(s <= 1e-12);
                    }
                }
            }
        }
        // the 1e-12 regime is not empty (80 of the 375 cases: near the origin, N up to 64)
        assert!(in_regime >= 80, "{in_regime}");
        // and the step is the closed form 2 sinh(φ/2N) (2 sin(θ/2N) for an elliptic arc)
        let r = 0.8f64;
        let keys = [[1.0, 0.0, 0.0], [r.cosh(), r.sinh(), 0.0]]
            .map(|p| Point::new(Space::Hyperbolic, &p).unwrap());
        let c = build_curve(Method::Slerp, &keys, Variant::Sine).unwrap();
        let (_, pts) = sample(&c, &SamplePlan::uniform(1, 16).unwrap()).unwrap();
        let want = 2.0 * (r / 32.0).sinh();
        let tol = 8.0 * f64::EPSILON * r.cosh().powi(2); // 8εK²/d, relative, times d
        for v in angular_velocity(Space::Hyperbolic, &pts, Metric::Minkowski) {
            assert!((v - want).abs() <= tol, "{v} vs {want}");
        }
    }

    #[test]
    fn the_euclidean_norm_is_not_constant_along_mslerp_far_out() {
        let h = |r: f64, a: f64| [r.cosh(), r.sinh() * a.cos(), r.sinh() * a.sin()];
        let keys = [h(6.0, 0.0), h(6.0, 0.4)].map(|p| Point::new(Space::Hyperbolic, &p).unwrap());
        let c = build_curve(Method::Slerp, &keys, Variant::Sine).unwrap();
        let (_, pts) = sample(&c, &SamplePlan::uniform(1, 64).unwrap()).unwrap();
        let e = angular_velocity(Space::Hyperbolic, &pts, Metric::Euclidean);
        let (lo, hi) = e
            .iter()
            .fold((f64::MAX, 0.0f64), |(l, h), x| (l.min(*x), h.max(*x)));
        assert!(hi / lo > 1.5, "{}", hi / lo);
    }

    #[test]
    fn on_the_euclidean_spaces_minkowski_is_the_euclidean_norm() {
        let p = [0.0, 0.6, 0.8, 0.0];
        let q = [0.0, 0.0, 0.28, 0.96];
        for space in [Space::Sphere, Space::Quaternion] {
            assert_eq!(
                Metric::Minkowski.distance(space, &p, &q),
                Metric::Euclidean.distance(space, &p, &q)
            );
            assert_eq!(Metric::default_for(space), Metric::Euclidean);
        }
        for space in [Space::Split, Space::Hyperbolic, Space::Lorentzian] {
            assert_eq!(Metric::default_for(space), Metric::Minkowski);
        }
        // a split chord: Δ = (0, 0, 3, 4), N(Δ) = −25
        let a = [1.0, 0.0, 0.0, 0.0];
        let b = [1.0, 0.0, 3.0, 4.0];
        assert_eq!(Metric::Minkowski.distance(Space::Split, &a, &b), 5.0);
        // a nearly null chord far out is summed in double length: (1e8+1)² − 1e16 − 2e8 = 1
        let a = [0.0, 0.0, 0.0, 0.0];
        let b = [0.0, 1e8 + 1.0, 1e8, 14142.0];
        let want = (2e8 + 1.0 - 14142.0f64 * 14142.0).abs().sqrt();
        assert_eq!(Metric::Minkowski.distance(Space::Lorentzian, &a, &b), want);
        for m in Metric::ALL {
            assert_eq!(m.name().parse::<Metric>().unwrap(), m);
        }
        assert!("l2".parse::<Metric>().is_err());
    }
}
