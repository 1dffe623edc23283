//! The curve of a method, as a value: [`AnyCurve`], made by [`build_curve`] from a
//! [`Method`], the keys and a [`Variant`].

use crate::bezier::Bezier;
use crate::curve::Curve;
use crate::error::{Error, Result};
use crate::lerp::Lerp;
use crate::piecewise::PiecewiseSlerp;
use crate::slerp::Variant;
use crate::space::{Coords, Point, Space};
use crate::spline::KeySpline;
use crate::squad::Squad;
use crate::times::KeyTimes;
use std::fmt;
use std::ops::Range;
use std::str::FromStr;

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
    /// [`Method::Spline`].
    Spline(KeySpline),
    /// [`Method::Lerp`].
    Lerp(Lerp),
}

impl AnyCurve {
    /// The method that made the curve.
    #[must_use]
    pub fn method(&self) -> Method {
        match self {
            AnyCurve::Slerp(_) => Method::Slerp,
            AnyCurve::Squad(_) => Method::Squad,
            AnyCurve::Bezier(_) => Method::Bezier,
            AnyCurve::Spline(_) => Method::Spline,
            AnyCurve::Lerp(_) => Method::Lerp,
        }
    }

    fn inner(&self) -> &dyn Curve {
        match self {
            AnyCurve::Slerp(c) => c,
            AnyCurve::Squad(c) => c,
            AnyCurve::Bezier(c) => c,
            AnyCurve::Spline(c) => c,
            AnyCurve::Lerp(c) => c,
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

impl From<Lerp> for AnyCurve {
    fn from(c: Lerp) -> Self {
        AnyCurve::Lerp(c)
    }
}

impl From<Bezier> for AnyCurve {
    fn from(c: Bezier) -> Self {
        AnyCurve::Bezier(c)
    }
}

impl From<KeySpline> for AnyCurve {
    fn from(c: KeySpline) -> Self {
        AnyCurve::Spline(c)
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
    fn key_times(&self) -> Option<&KeyTimes> {
        self.inner().key_times()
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
    /// The C² interpolating spline through the keys at their times ([`KeySpline`]; scipy's
    /// `RotationSpline` on the quaternions).
    Spline,
    /// Linear interpolation, the introduction's starting point, as a comparison: the chord
    /// `(1−h)q_i + h q_{i+1}` scaled back onto the quadric ([`Lerp`]; not constant speed).
    Lerp,
}

impl Method {
    /// All of them.
    pub const ALL: [Method; 5] = [
        Method::Slerp,
        Method::Squad,
        Method::Bezier,
        Method::Spline,
        Method::Lerp,
    ];

    /// The CLI name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Method::Slerp => "slerp",
            Method::Squad => "squad",
            Method::Bezier => "bezier",
            Method::Spline => "spline",
            Method::Lerp => "lerp",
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
                expected: &["slerp", "squad", "bezier", "spline", "lerp"],
            })
    }
}

/// Builds the curve of `method` through `keys` at the times `0, 1, …, K−1`.
///
/// # Errors
/// Those of [`PiecewiseSlerp::new`], [`Squad::new`], [`Bezier::new`], [`KeySpline::new`] and
/// [`Lerp::new`].
pub fn build_curve(method: Method, keys: &[Point], variant: Variant) -> Result<AnyCurve> {
    build_curve_timed(method, keys, variant, None)
}

/// Builds the curve of `method` through `keys` at key `times` (`None`: `0, 1, …, K−1`,
/// the same curve as [`build_curve`]). Slerp and the projection method map each segment
/// linearly onto its interval; squad ([`Squad::with_times`]) and the spline take the
/// intervals into their shape.
///
/// # Errors
/// As [`build_curve`]; [`Error::Times`] for times that are not one per key.
pub fn build_curve_timed(
    method: Method,
    keys: &[Point],
    variant: Variant,
    times: Option<&KeyTimes>,
) -> Result<AnyCurve> {
    if let Some(t) = times {
        t.check_keys(keys.len())?;
    }
    let times = times.filter(|t| !t.is_uniform()).cloned();
    Ok(match method {
        Method::Slerp => AnyCurve::Slerp(PiecewiseSlerp::new(keys, variant)?.with_times(times)),
        Method::Squad => AnyCurve::Squad(Squad::with_times(keys, variant, times)?),
        Method::Bezier => AnyCurve::Bezier(Bezier::new(keys, variant)?.with_times(times)),
        Method::Spline => AnyCurve::Spline(KeySpline::new(keys, times)?),
        Method::Lerp => AnyCurve::Lerp(Lerp::new(keys)?.with_times(times)),
    })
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
                    let dynamic: &dyn Curve = &c;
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
}
