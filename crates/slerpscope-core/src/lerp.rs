//! Linear interpolation, the thesis's starting point (Giriş): the chord `(1−h)q₀ + h q₁`,
//! here scaled back onto the quadric so that every sample is a point of its space — a
//! comparison curve for the figures and the velocity plots, not a geodesic and not of constant
//! speed.

use crate::curve::{curve_keys, Curve};
use crate::error::{Error, Result};
use crate::space::{Coords, Point, Space};

/// How close (in the form, relative to the keys' squared Euclidean size `K²`) the chord may
/// come to the origin (S³, S²) or to the light cone (S₁²): keys whose chord's midpoint has
/// `κ⟨c,c⟩ ≤ LERP_TOLERANCE·K²` are refused. On S² that is keys within 2e-3 rad of antipodal.
pub const LERP_TOLERANCE: f64 = 1e-6;

/// Piecewise lerp through K ≥ 2 keys: on segment `i`,
/// `lerp(q_i, q_{i+1}, h) = c/√(⟨c,c⟩/κ)` with the chord `c = (1−h)q_i + h q_{i+1}` and `κ`
/// the quadric's constant — the normalised chord ("nlerp"). It has the keys at `h = 0, 1`
/// and stays in the plane of `q_i, q_{i+1}` and the origin, on the same curve as slerp but not
/// at constant speed: on S² a chord of angle `θ` gives the point at angle `ψ` with
/// `tan ψ = h sin θ/(1 − h + h cos θ)`, on H₀² the rapidity `tanh ψ = h sinh φ/(1 − h + h cosh φ)`.
/// Group keys are sign-fixed along the chain first, as for slerp.
///
/// Accuracy: `⟨c,c⟩` is summed in twice the working precision, so every sample is on its
/// quadric (as every sample printed: [`crate::Space::check_sample`], within
/// `1e-12·Σpᵢ²`); the rounding of `c` itself (`ε` relative) moves the scale factor by about
/// `2ε|c|²/|⟨c,c⟩|` — `ε`-sized on S³ and S² (at most `4e-13` at the refusal limit), at most
/// `2ε·1e6 ≈ 5e-10` on S₁² by the refusal rule, and about `4ε·K` for keys of Euclidean size `K`
/// on H₀² and the split quaternions (`1e-15` for keys at distance 2, `4e-9` at the range
/// limit 2²⁴).
///
/// Where the chord leaves the region of the space the normalised chord is no point of it: on
/// S³ and S² through the origin (antipodal keys; with sign-fixed quaternion keys never), on
/// S₁² across the light cone (`⟨p,q⟩_L ≤ −1`, where no geodesic joins the keys either). On H₀²
/// and the split quaternions the chord of sign-fixed keys never leaves (a sum of future
/// timelike vectors is future timelike; `N(c) ≥ (1 + ⟨p,q⟩)/2 ≥ 1/2`), so it never reaches
/// the other sheet or the light cone.
#[derive(Clone, Debug)]
pub struct Lerp {
    space: Space,
    keys: Vec<Coords>,
    times: Option<crate::KeyTimes>,
}

impl Lerp {
    /// Piecewise lerp through `keys`.
    ///
    /// # Errors
    /// [`Error::TooFewKeys`], [`Error::MixedSpaces`], and [`Error::LerpChord`] for a pair of
    /// consecutive keys whose chord comes within [`LERP_TOLERANCE`] of the origin (S², S³) or
    /// of the light cone (S₁²), or crosses it. (On H₀² and the split quaternions it cannot;
    /// the check is kept there, without the tolerance.)
    pub fn new(keys: &[Point]) -> Result<Self> {
        let (space, keys) = curve_keys(keys)?;
        let kappa = space.kappa();
        for (i, w) in keys.windows(2).enumerate() {
            // ⟨c,c⟩ at h = ½ is (2κ + 2⟨p,q⟩)/4, its smallest value along the chord (in κ's
            // sign) for keys on the quadric
            let form = space.form_accurate(&w[0], &w[1]);
            let closest = kappa * (kappa + form) / 2.0;
            let size = w
                .iter()
                .map(|p| p.iter().map(|v| v * v).sum::<f64>())
                .fold(1.0f64, f64::max);
            let margin = match space {
                Space::Hyperbolic | Space::Split => 0.0,
                _ => LERP_TOLERANCE * size,
            };
            // (a NaN form is refused too)
            if closest.is_nan() || closest <= margin {
                return Err(Error::LerpChord {
                    first: i,
                    second: i + 1,
                    space,
                    form,
                });
            }
        }
        Ok(Self {
            space,
            keys,
            times: None,
        })
    }

    /// The same curve at key `times` (one per key): segment `i` runs over `[T_i, T_{i+1}]`.
    #[must_use]
    pub fn with_times(mut self, times: Option<crate::KeyTimes>) -> Self {
        self.times = times;
        self
    }
}

impl Curve for Lerp {
    fn space(&self) -> Space {
        self.space
    }
    fn keys(&self) -> &[Coords] {
        &self.keys
    }
    fn key_times(&self) -> Option<&crate::KeyTimes> {
        self.times.as_ref()
    }
    fn eval_segment(&self, segment: usize, h: f64) -> Result<Coords> {
        let (p, q) = (&self.keys[segment], &self.keys[segment + 1]);
        if h <= 0.0 {
            return Ok(*p);
        }
        if h >= 1.0 {
            return Ok(*q);
        }
        let space = self.space;
        let c: Coords = std::array::from_fn(|j| (1.0 - h) * p[j] + h * q[j]);
        let s = (space.form_accurate(&c, &c) / space.kappa()).sqrt();
        let mut r = c.map(|v| v / s);
        if space.is_minkowski() {
            // as every Minkowski sample: moved back only if visibly off the quadric
            let e: f64 = r.iter().map(|v| v * v).sum();
            if (space.form(&r, &r) - space.kappa()).abs() > 8.0 * f64::EPSILON * e {
                r = space.project(&r);
            }
        }
        Ok(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::any_curve::{build_curve, Method};
    use crate::sampling::{sample, SamplePlan};
    use crate::slerp::Variant;

    fn keys(space: Space, raw: &[&[f64]]) -> Vec<Point> {
        raw.iter().map(|c| Point::new(space, c).unwrap()).collect()
    }

    fn on_quadric(space: Space, p: &Coords) -> bool {
        let e: f64 = p.iter().map(|v| v * v).sum();
        (space.form(p, p) - space.kappa()).abs() <= 1e-12 * e.max(1.0)
    }

    #[test]
    fn lerp_is_the_normalised_chord_in_closed_form() {
        // S²: angle ψ with tan ψ = h sin θ/(1 − h + h cos θ); S₁² spacelike the same; H₀²,
        // S₁² timelike and split boosts: tanh ψ = h sinh φ/(1 − h + h cosh φ)
        let (th, ph) = (2.5f64, 3.0f64);
        let ell = |h: f64| (h * th.sin()).atan2(1.0 - h + h * th.cos());
        // (the rapidity in the light-cone form, e^{2ψ} = (1−h+h e^φ)/(1−h+h e^{−φ}), which
        // does not lose digits near h = 1 as atanh does)
        let hyp = |h: f64| 0.5 * ((1.0 - h + h * ph.exp()) / (1.0 - h + h * (-ph).exp())).ln();
        type ClosedForm<'a> = Box<dyn Fn(f64) -> Coords + 'a>;
        let cases: Vec<(Space, Vec<Point>, ClosedForm)> = vec![
            (
                Space::Sphere,
                keys(
                    Space::Sphere,
                    &[&[1.0, 0.0, 0.0], &[th.cos(), th.sin(), 0.0]],
                ),
                Box::new(move |h| [0.0, ell(h).cos(), ell(h).sin(), 0.0]),
            ),
            (
                Space::Quaternion,
                keys(
                    Space::Quaternion,
                    &[&[1.0, 0.0, 0.0, 0.0], &[th.cos(), 0.0, 0.0, th.sin()]],
                ),
                // sign-fixed: q₁ → −q₁ (cos 2.5 < 0), the chord of angle π − θ
                Box::new(move |h| {
                    let a = (h * th.sin()).atan2(1.0 - h - h * th.cos());
                    [a.cos(), 0.0, 0.0, -a.sin()]
                }),
            ),
            (
                Space::Lorentzian,
                keys(
                    Space::Lorentzian,
                    &[&[0.0, 1.0, 0.0], &[0.0, th.cos(), th.sin()]],
                ),
                Box::new(move |h| [0.0, 0.0, ell(h).cos(), ell(h).sin()]),
            ),
            (
                Space::Hyperbolic,
                keys(
                    Space::Hyperbolic,
                    &[&[1.0, 0.0, 0.0], &[ph.cosh(), 0.0, ph.sinh()]],
                ),
                Box::new(move |h| [0.0, hyp(h).cosh(), 0.0, hyp(h).sinh()]),
            ),
            (
                Space::Lorentzian,
                keys(
                    Space::Lorentzian,
                    &[&[0.0, 1.0, 0.0], &[ph.sinh(), ph.cosh(), 0.0]],
                ),
                Box::new(move |h| [0.0, hyp(h).sinh(), hyp(h).cosh(), 0.0]),
            ),
            (
                Space::Split,
                keys(
                    Space::Split,
                    &[&[1.0, 0.0, 0.0, 0.0], &[ph.cosh(), 0.0, ph.sinh(), 0.0]],
                ),
                Box::new(move |h| [hyp(h).cosh(), 0.0, hyp(h).sinh(), 0.0]),
            ),
        ];
        for (space, ks, want) in cases {
            let c = build_curve(Method::Lerp, &ks, Variant::default()).unwrap();
            assert_eq!(c.method(), Method::Lerp);
            let (t, pts) = sample(&c, &SamplePlan::uniform(1, 16).unwrap()).unwrap();
            assert_eq!(pts[0], c.keys()[0]);
            assert_eq!(pts[16], c.keys()[1]);
            for (h, p) in t.iter().zip(&pts) {
                let w = want(*h);
                let big = w.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                for j in 0..4 {
                    assert!(
                        (p[j] - w[j]).abs() <= 1e-14 * big,
                        "{space} h={h}: {p:?} vs {w:?}"
                    );
                }
                assert!(on_quadric(space, p), "{space} {p:?}");
            }
            // not constant speed: on elliptic chords the middle steps are the longer, on
            // hyperbolic ones the shorter (θ, φ large)
            let d = |a: &Coords, b: &Coords| space.form_accurate(&sub(a, b), &sub(a, b)).abs();
            let ratio = d(&pts[8], &pts[7]) / d(&pts[1], &pts[0]);
            assert!(!(0.8..1.2).contains(&ratio), "{space}: {ratio}");
        }
    }

    fn sub(a: &Coords, b: &Coords) -> Coords {
        std::array::from_fn(|j| a[j] - b[j])
    }

    #[test]
    fn lerp_stays_on_the_quadric_far_out_and_across_many_keys() {
        let h = |r: f64, a: f64| [r.cosh(), r.sinh() * a.cos(), r.sinh() * a.sin()];
        let ds = |x: f64, a: f64| {
            let r = (1.0 + x * x).sqrt();
            [x, r * a.cos(), r * a.sin()]
        };
        let cases: Vec<(Space, Vec<[f64; 3]>)> = vec![
            (
                Space::Hyperbolic,
                vec![h(15.0, 0.0), h(15.0, 3.0), h(0.0, 0.0), h(12.0, 1.0)],
            ),
            (
                Space::Lorentzian,
                vec![ds(-5e6, 0.0), ds(5e6, 0.1), ds(-3e6, 0.5)],
            ),
            (
                Space::Lorentzian,
                vec![ds(-50.0, 0.0), ds(50.0, 0.1), ds(0.0, 1.5)],
            ),
        ];
        for (space, raw) in cases {
            let ks: Vec<Point> = raw.iter().map(|c| Point::new(space, c).unwrap()).collect();
            let c = build_curve(Method::Lerp, &ks, Variant::default()).unwrap();
            let (_, pts) = sample(&c, &SamplePlan::uniform(ks.len() - 1, 200).unwrap()).unwrap();
            for p in &pts {
                assert!(on_quadric(space, p), "{space} {p:?}");
                assert!(space.check_sample(p).is_ok(), "{space} {p:?}");
            }
        }
        // split quaternions of either sign and far out: the chain is sign-fixed
        let b = crate::SplitQuaternion::from_boost(glam::DVec3::new(0.2, 1.0, 0.3), 20.0).unwrap();
        let r = crate::SplitQuaternion::from_timelike_rotation(glam::DVec3::X, 3.0).unwrap();
        let ks: Vec<Point> = [b, -(b * r), r, -r]
            .iter()
            .map(|q| Point::new(Space::Split, &q.to_array()).unwrap())
            .collect();
        let c = build_curve(Method::Lerp, &ks, Variant::default()).unwrap();
        let (_, pts) = sample(&c, &SamplePlan::uniform(3, 100).unwrap()).unwrap();
        assert!(pts.iter().all(|p| on_quadric(Space::Split, p)));
    }

    #[test]
    fn lerp_refuses_chords_that_leave_the_space() {
        let refused = |space: Space, raw: &[&[f64]]| {
            let e = Lerp::new(&keys(space, raw)).unwrap_err();
            assert!(
                matches!(
                    e,
                    Error::LerpChord {
                        first: 0,
                        second: 1,
                        ..
                    }
                ),
                "{e:?}"
            );
            e.to_string()
        };
        // antipodal and nearly antipodal on S²: the chord passes through (or next to) 0
        let m = refused(Space::Sphere, &[&[1.0, 0.0, 0.0], &[-1.0, 0.0, 0.0]]);
        assert!(
            m.starts_with("keys 0 and 1 cannot be joined by lerp") && m.contains("0"),
            "{m}"
        );
        let a = std::f64::consts::PI - 1e-3;
        refused(Space::Sphere, &[&[1.0, 0.0, 0.0], &[a.cos(), a.sin(), 0.0]]);
        let a = std::f64::consts::PI - 1e-2;
        assert!(Lerp::new(&keys(
            Space::Sphere,
            &[&[1.0, 0.0, 0.0], &[a.cos(), a.sin(), 0.0]]
        ))
        .is_ok());
        // de Sitter: ⟨p,q⟩_L = −1 (the midpoint is null) and −1.5 (it crosses the cone)
        let m = refused(Space::Lorentzian, &[&[0.0, 1.0, 0.0], &[0.0, -1.0, 0.0]]);
        assert!(m.contains("light cone"), "{m}");
        let x = 0.5f64;
        let r = (1.0 + x * x).sqrt();
        // ⟨(0,1,0), (x, −r, 0)⟩_L = −r < −1
        let m = refused(Space::Lorentzian, &[&[0.0, 1.0, 0.0], &[x, -r, 0.0]]);
        assert!(m.contains("light cone") && m.contains("-1.118"), "{m}");
        // the second pair of a chain is named
        let e = Lerp::new(&keys(
            Space::Sphere,
            &[&[1.0, 0.0, 0.0], &[0.0, 1.0, 0.0], &[0.0, -1.0, 0.0]],
        ))
        .unwrap_err();
        assert!(
            matches!(
                e,
                Error::LerpChord {
                    first: 1,
                    second: 2,
                    ..
                }
            ),
            "{e:?}"
        );
        // a quaternion and its negative: sign-fixed, the same rotation, a constant curve
        let c = Lerp::new(&keys(
            Space::Quaternion,
            &[&[0.6, 0.8, 0.0, 0.0], &[-0.6, -0.8, 0.0, 0.0]],
        ))
        .unwrap();
        assert_eq!(c.eval(0.5).unwrap(), [0.6, 0.8, 0.0, 0.0]);
    }
}
