//! Slerp and MSlerp (thesis ch. 2 and 3) with the five evaluation methods the thesis
//! compares in Tables 2.1 and 3.1, for the elliptic, parabolic and hyperbolic regimes.

use crate::algebra;
use crate::arc::{axpy, Arc, Regime};
use crate::error::{Error, Result};
use crate::space::{Coords, Space};
use std::fmt;
use std::ops::Range;
use std::str::FromStr;

/// The De Moivre recurrences `Zᵏ⁺¹ = Zᵏ Z` are re-seeded from direct trigonometry at every
/// multiple of this many samples, so their drift stays bounded.
///
/// Error bound (f64): one step of the complex or split-complex product adds at most about
/// `4ε` relative to `|Zᵏ|` (`|Zᵏ| = 1` elliptic, `≤ cosh kφ + sinh kφ` hyperbolic), and the
/// seed is within `2ε`, so every power is within `(4·RESEED_BLOCK + 2)·ε ≈ 3e-14` of the
/// exact value relative to `|Zᵏ|`, independently of `N`. A sample is then within that bound
/// times `|q₀| + |q_r|` (de-moivre) or `(|q₀| + |q₁|)/|sin θ|` (fast-de-moivre).
pub const RESEED_BLOCK: usize = 32;

/// How the samples of one slerp are computed. All five give the same curve to
/// about 1e-12 in f64.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Variant {
    /// `q₀ (q₀⁻¹q₁)^h` through the algebra's exp and log (2.9, 3.10).
    Definition,
    /// The ratio form `(q₀ sin((1−h)θ) + q₁ sin(hθ))/sin θ` (2.10, 3.11).
    Sine,
    /// "HSlerp" (Barrera et al. 2004): `q₀ cos(n k_θ) + q_r sin(n k_θ)` with the normalised
    /// Gram–Schmidt tangent `q_r = (q₁ − c q₀)/‖q₁ − c q₀‖` (2.14–2.18, 3.15–3.18).
    GramSchmidt,
    /// Gram–Schmidt with `(cos, sin)(n k_θ)` taken from the powers `Zⁿ` of a unit complex
    /// (elliptic), split-complex (hyperbolic) or dual (parabolic) number (2.19–2.25,
    /// 3.19–3.25): one multiply per sample, re-seeded every 32 samples.
    /// The default: as accurate as Gram–Schmidt and one of the two fastest.
    #[default]
    DeMoivre,
    /// Leeney 2009: `q(k) = q̂₀(sin θ cos kθ_N − cos θ sin kθ_N) + q̂₁ sin kθ_N` and, from the
    /// same `Zᵏ`, `q(N−k)` (2.26–2.34, 3.26–3.34): half the powers.
    FastDeMoivre,
}

impl Variant {
    /// All five, in the order of the thesis's comparison (Tables 2.1 and 3.1).
    pub const ALL: [Variant; 5] = [
        Variant::Definition,
        Variant::Sine,
        Variant::GramSchmidt,
        Variant::DeMoivre,
        Variant::FastDeMoivre,
    ];

    /// The CLI name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Variant::Definition => "definition",
            Variant::Sine => "sine",
            Variant::GramSchmidt => "gram-schmidt",
            Variant::DeMoivre => "de-moivre",
            Variant::FastDeMoivre => "fast-de-moivre",
        }
    }
}

impl fmt::Display for Variant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Variant {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Variant::ALL
            .into_iter()
            .find(|v| v.name() == s)
            .ok_or_else(|| Error::UnknownName {
                what: "variant",
                value: s.into(),
                expected: &[
                    "definition",
                    "sine",
                    "gram-schmidt",
                    "de-moivre",
                    "fast-de-moivre",
                ],
            })
    }
}

/// `q₀`, `q₁` and the logarithms `log(q₀⁻¹q₁)`, `log(q₁⁻¹q₀)` in the algebra of the space:
/// what the `definition` method needs.
///
/// The definition (2.9, 3.10) is evaluated as `q₀ (q₀⁻¹q₁)^h` or as `q₁ (q₁⁻¹q₀)^{1−h}` (the
/// same curve, by the symmetry of (2.9)), whichever multiplies the smaller factors: the
/// products of group elements in it are the size of `|q₀|·e^{hφ}`, which far from the origin is
/// much larger than the point they sum to; the choice keeps that at most about `|q₀|·|q₁|`
/// instead of `|q₀|²·|q₁|`. Elliptic arcs switch at `h = 1/2`.
#[derive(Clone, Copy, Debug)]
struct DefinitionArc {
    space: Space,
    q0: Coords,
    q1: Coords,
    log01: Coords,
    log10: Coords,
    /// `φ` for hyperbolic arcs, else 0.
    phi: f64,
    /// `ln |q₀|`, `ln |q₁|` (Euclidean).
    ln_n0: f64,
    ln_n1: f64,
}

impl DefinitionArc {
    fn new(arc: &Arc) -> DefinitionArc {
        DefinitionArc {
            space: arc.space(),
            q0: arc.q0(),
            q1: arc.q1(),
            log01: algebra::log_quotient_accurate(arc.space(), &arc.q0(), &arc.q1()),
            log10: algebra::log_quotient_accurate(arc.space(), &arc.q1(), &arc.q0()),
            phi: if arc.regime() == Regime::Hyperbolic {
                arc.angle()
            } else {
                0.0
            },
            ln_n0: arc.q0().iter().map(|v| v * v).sum::<f64>().ln() * 0.5,
            ln_n1: arc.q1().iter().map(|v| v * v).sum::<f64>().ln() * 0.5,
        }
    }

    /// `q₀ exp(h log(q₀⁻¹q₁))`, from the key whose product is the smaller.
    #[inline]
    fn eval(&self, h: f64) -> Coords {
        let from_q0 = if self.phi > 0.0 {
            // |q₀|·e^{hφ} against |q₁|·e^{(1−h)φ}, the sizes of the two products
            self.ln_n0 + h * self.phi <= self.ln_n1 + (1.0 - h) * self.phi
        } else {
            h <= 0.5
        };
        let (base, log, h) = if from_q0 {
            (&self.q0, &self.log01, h)
        } else {
            (&self.q1, &self.log10, 1.0 - h)
        };
        let l = log.map(|v| v * h);
        let mut p = algebra::mul(self.space, base, &algebra::exp(self.space, &l));
        if !self.space.is_group() {
            p[0] = 0.0; // pure by construction; drop the rounding
        }
        p
    }
}

/// The ratio form (2.10, 3.11): `(q₀ S((1−h)θ) + q₁ S(hθ))/S(θ)` with `S = sin`, `sinh`, or
/// the dual `S(x) = x`. For elliptic arcs longer than a quarter turn (`c < 0`), where
/// `1/sin θ` grows without bound towards antipodal keys, the arc is split at its midpoint
/// `m = q₀ cos(θ/2) + (u/‖u‖) sin(θ/2)` and the ratio form is applied to each half, whose angle
/// is at most a quarter turn.
struct SineArc {
    r: Regime,
    q0: Coords,
    q1: Coords,
    angle: f64,
    /// `Some(m)` when the arc is split at its midpoint.
    mid: Option<Coords>,
}

impl SineArc {
    fn new(arc: &Arc) -> SineArc {
        let split = arc.regime() == Regime::Elliptic && arc.c() < 0.0;
        SineArc {
            r: arc.regime(),
            q0: arc.q0(),
            q1: arc.q1(),
            angle: arc.angle(),
            mid: split.then(|| arc.point(arc.power(0.5 * arc.angle()))),
        }
    }

    #[inline]
    fn ratio(&self, a: &Coords, b: &Coords, angle: f64, h: f64) -> Coords {
        let s = self.r.trig(angle).1;
        let ca = self.r.trig((1.0 - h) * angle).1 / s;
        let cb = self.r.trig(h * angle).1 / s;
        axpy(ca, a, cb, b)
    }

    #[inline]
    fn eval(&self, h: f64) -> Coords {
        match &self.mid {
            None => self.ratio(&self.q0, &self.q1, self.angle, h),
            Some(m) if h <= 0.5 => self.ratio(&self.q0, m, 0.5 * self.angle, 2.0 * h),
            Some(m) => self.ratio(m, &self.q1, 0.5 * self.angle, 2.0 * h - 1.0),
        }
    }
}

/// Computes samples `k ∈ range` of the arc at `h = k/n` with `variant`, appending them to
/// `out` in order. `range.end ≤ n + 1` (sample `n` is the end point, returned as the key
/// itself; sample 0 is the start key).
///
/// Every variant combines its powers in the well-conditioned basis of [`Arc::point`] (or, for
/// `sine`, in the split ratio form of its own), so the five agree to a few units in the last
/// place of the terms in every regime. On the Minkowski spaces a sample that is more than
/// `8ε·Σcᵢ²` off its quadric (far from the origin) is then put back onto it by
/// [`Space::project`] (the lift along the timelike axis on H₀²), which moves it by no more
/// than its rounding error.
pub fn sample_arc(
    arc: &Arc,
    variant: Variant,
    n: usize,
    range: Range<usize>,
    out: &mut Vec<Coords>,
) {
    debug_assert!(n > 0 && range.end <= n + 1);
    let end = range.end;
    let inv_n = 1.0 / n as f64;
    let start = out.len();
    let first = range.start;
    out.reserve(range.len());
    match variant {
        Variant::Definition => {
            let d = DefinitionArc::new(arc);
            out.extend(range.map(|k| d.eval(k as f64 * inv_n)));
        }
        Variant::Sine => {
            let s = SineArc::new(arc);
            out.extend(range.map(|k| s.eval(k as f64 * inv_n)));
        }
        Variant::GramSchmidt => {
            let step = arc.angle() * inv_n;
            out.extend(range.map(|k| arc.point(arc.power(k as f64 * step))));
        }
        Variant::DeMoivre => {
            let step = arc.angle() * inv_n;
            let z = arc.power(step);
            let mut zk = arc.power(0.0);
            for k in range {
                zk = if k % RESEED_BLOCK == 0 || out.len() == start {
                    arc.power(k as f64 * step)
                } else {
                    arc.power_mul(zk, z)
                };
                out.push(arc.point(zk));
            }
        }
        Variant::FastDeMoivre => fast_de_moivre(arc, n, range, out),
    }
    finish(arc, &mut out[start..], first == 0, end == n + 1);
}

/// The common end of every evaluation: pure parts dropped on the point spaces, Minkowski
/// samples projected onto their quadric, and the end points replaced by the keys themselves.
#[inline]
fn finish(arc: &Arc, pts: &mut [Coords], starts: bool, ends: bool) {
    let space = arc.space();
    if !space.is_group() {
        for p in pts.iter_mut() {
            p[0] = 0.0;
        }
    }
    if space.is_minkowski() {
        for p in pts.iter_mut() {
            // Only samples visibly off the quadric are moved (far from the origin); near it
            // the samples are already exact to an ulp or two and stay as computed.
            let e: f64 = p.iter().map(|v| v * v).sum();
            if (space.form(p, p) - space.kappa()).abs() > 8.0 * f64::EPSILON * e {
                *p = space.project(p);
            }
        }
    }
    if starts {
        if let Some(p) = pts.first_mut() {
            *p = arc.q0();
        }
    }
    if ends {
        if let Some(p) = pts.last_mut() {
            *p = arc.q1();
        }
    }
}

/// Leeney's fast De Moivre (2.26–2.34): the powers `Zʲ` for `j ≤ n/2` give both `q(j)` and
/// `q(n−j)` ([`Arc::mirrored_point`]). For a partial `range` only the powers it needs are
/// formed.
fn fast_de_moivre(arc: &Arc, n: usize, range: Range<usize>, out: &mut Vec<Coords>) {
    let step = arc.angle() / n as f64;
    let z = arc.power(step);
    let start = out.len();
    let len = range.len();
    out.resize(start + len, [0.0; 4]);
    let half = n / 2;
    // j-ranges needed: lower samples k ≤ half use j = k; upper samples k > half use j = n − k.
    let lo = range.start.min(half + 1)..range.end.min(half + 1);
    let hi_k = range.start.max(half + 1)..range.end.max(half + 1);
    let hi = (n + 1 - hi_k.end)..(n + 1 - hi_k.start);
    let (jlo, jhi) = match (lo.is_empty(), hi.is_empty()) {
        (true, true) => return,
        (false, true) => (lo.start, lo.end),
        (true, false) => (hi.start, hi.end),
        (false, false) => (lo.start.min(hi.start), lo.end.max(hi.end)),
    };
    let mut zj = arc.power(0.0);
    for j in jlo..jhi {
        zj = if j % RESEED_BLOCK == 0 || j == jlo {
            arc.power(j as f64 * step)
        } else {
            arc.power_mul(zj, z)
        };
        if range.contains(&j) {
            out[start + j - range.start] = arc.point(zj);
        }
        let m = n - j;
        if m != j && range.contains(&m) {
            out[start + m - range.start] = arc.mirrored_point(zj);
        }
    }
}

/// The point at `h` of one slerp, evaluated the way `variant` evaluates a single point:
/// `definition` through exp/log, `sine` by the ratio form, the other three by
/// [`Arc::point`] with direct trigonometry (a recurrence needs a run of equally spaced
/// samples, which a single point does not have). Projected like [`sample_arc`]'s samples.
#[must_use]
pub fn eval_arc(arc: &Arc, variant: Variant, h: f64) -> Coords {
    let mut p = [match variant {
        Variant::Definition => DefinitionArc::new(arc).eval(h),
        Variant::Sine => SineArc::new(arc).eval(h),
        _ => arc.point(arc.power(h * arc.angle())),
    }];
    finish(arc, &mut p, h == 0.0, h == 1.0);
    p[0]
}

/// Make the signs of group keys consistent: each `q_{i+1}` is negated when
/// `⟨q_i, q_{i+1}⟩ < 0`, so that consecutive keys are on the same side (same rotations).
/// Point spaces are returned unchanged.
#[must_use]
pub fn fix_signs(space: Space, keys: &[Coords]) -> Vec<Coords> {
    let mut out: Vec<Coords> = keys.to_vec();
    if space.is_group() {
        for i in 1..out.len() {
            if space.form(&out[i - 1], &out[i]) < 0.0 {
                out[i] = out[i].map(|v| -v);
            }
        }
    }
    out
}

/// Builds the arcs between consecutive keys, naming the pair that fails.
pub(crate) fn arcs_between(space: Space, keys: &[Coords], flip: bool) -> Result<Vec<Arc>> {
    keys.windows(2)
        .enumerate()
        .map(|(i, w)| {
            let a = if flip {
                Arc::new(space, w[0], w[1])
            } else {
                Arc::unflipped(space, w[0], w[1])
            };
            a.map_err(|e| e.at_keys(i, i + 1))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dist(a: &Coords, b: &Coords) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }

    fn all_variants(arc: &Arc, n: usize) -> Vec<Vec<Coords>> {
        Variant::ALL
            .iter()
            .map(|&v| {
                let mut out = Vec::new();
                sample_arc(arc, v, n, 0..n + 1, &mut out);
                out
            })
            .collect()
    }

    #[test]
    fn five_variants_agree_on_the_sphere() {
        let a = [0.0, 1.0, 0.0, 0.0];
        let b = [0.0, 0.0, 0.6, 0.8];
        let arc = Arc::new(Space::Sphere, a, b).unwrap();
        let s = all_variants(&arc, 37);
        for v in &s[1..] {
            for (p, q) in v.iter().zip(&s[0]) {
                assert!(dist(p, q) < 1e-14, "{p:?} {q:?}");
            }
        }
        assert_eq!(s[0][0], a);
        assert!(dist(&s[4][37], &b) < 1e-15);
    }

    #[test]
    fn partial_ranges_match_the_whole() {
        let r = 2.0f64;
        let a = [0.0, 1.0, 0.0, 0.0];
        let b = [0.0, r.cosh(), r.sinh() * 0.6, r.sinh() * 0.8];
        let arc = Arc::new(Space::Hyperbolic, a, b).unwrap();
        for v in Variant::ALL {
            let mut whole = Vec::new();
            sample_arc(&arc, v, 100, 0..100, &mut whole);
            let mut parts = Vec::new();
            for ch in [0..7, 7..50, 50..51, 51..99, 99..100] {
                sample_arc(&arc, v, 100, ch, &mut parts);
            }
            for (p, q) in whole.iter().zip(&parts) {
                assert!(dist(p, q) < 1e-13, "{v}");
            }
        }
    }
}
