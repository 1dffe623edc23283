//! Slerp and MSlerp (thesis ch. 2 and 3, SPEC §3) with the five evaluation methods the thesis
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

/// How the samples of one slerp are computed (SPEC §3). All five give the same curve to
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
    /// 3.19–3.25): one multiply per sample, re-seeded every [`RESEED_BLOCK`] samples.
    /// The default: as accurate as Gram–Schmidt and one of the two fastest.
    #[default]
    DeMoivre,
    /// Leeney 2009: `q(k) = q̂₀(sin θ cos kθ_N − cos θ sin kθ_N) + q̂₁ sin kθ_N` and, from the
    /// same `Zᵏ`, `q(N−k)` (2.26–2.34, 3.26–3.34): half the powers.
    FastDeMoivre,
}

impl Variant {
    /// All five, in the order of SPEC §3.
    pub const ALL: [Variant; 5] = [
        Variant::Definition,
        Variant::Sine,
        Variant::GramSchmidt,
        Variant::DeMoivre,
        Variant::FastDeMoivre,
    ];

    /// The CLI name.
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
            .ok_or_else(|| {
                Error::Request(format!(
                    "unknown variant '{s}'; expected one of definition, sine, gram-schmidt, de-moivre, fast-de-moivre"
                ))
            })
    }
}

/// `q₀` and `log(q₀⁻¹q₁)` in the algebra of the space: what the `definition` method needs.
#[derive(Clone, Copy, Debug)]
struct DefinitionArc {
    space: Space,
    q0: Coords,
    log: Coords,
}

impl DefinitionArc {
    fn new(arc: &Arc) -> DefinitionArc {
        // `Arc` has already refused every pair whose quotient has no logarithm, so the
        // fallback (a zero log) is unreachable for arcs made by `Arc::new`/`Arc::unflipped`.
        let log = algebra::log_quotient(arc.space, &arc.q0, &arc.q1).unwrap_or([0.0; 4]);
        DefinitionArc {
            space: arc.space,
            q0: arc.q0,
            log,
        }
    }

    /// `q₀ exp(h log(q₀⁻¹q₁))`.
    #[inline]
    fn eval(&self, h: f64) -> Coords {
        let l = self.log.map(|v| v * h);
        let mut p = algebra::mul(self.space, &self.q0, &algebra::exp(self.space, &l));
        if !self.space.is_group() {
            p[0] = 0.0; // pure by construction; drop the rounding
        }
        p
    }
}

/// The basis `(e₀, e₁)` and total angle that the Gram–Schmidt / De Moivre forms use:
/// `q = e₀ Re(Z) + e₁ Im(Z)`; in the parabolic case `e₁ = u` and the dual angle is 1.
#[inline]
fn gram_schmidt_basis(arc: &Arc) -> (Coords, Coords) {
    let qr = if arc.regime == Regime::Parabolic {
        arc.u
    } else {
        arc.u.map(|v| v / arc.norm_u)
    };
    (arc.q0, qr)
}

/// The fast De Moivre basis `(q̂₀, q̂₁) = (q₀, q₁)/sin θ` and `(cos θ, sin θ)` (dual: (1, 1)).
#[inline]
fn fast_basis(arc: &Arc) -> (Coords, Coords, f64, f64) {
    let (c, s) = arc.regime.trig(arc.angle);
    (arc.q0.map(|v| v / s), arc.q1.map(|v| v / s), c, s)
}

/// Computes samples `k ∈ range` of the arc at `h = k/n` with `variant`, appending them to
/// `out` in order. `range.end ≤ n + 1` (sample `n` is the end point).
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
    out.reserve(range.len());
    match variant {
        Variant::Definition => {
            let d = DefinitionArc::new(arc);
            out.extend(range.map(|k| d.eval(k as f64 * inv_n)));
        }
        Variant::Sine => {
            let r = arc.regime;
            let s = r.trig(arc.angle).1;
            out.extend(range.map(|k| {
                let h = k as f64 * inv_n;
                let a = r.trig((1.0 - h) * arc.angle).1 / s;
                let b = r.trig(h * arc.angle).1 / s;
                axpy(a, &arc.q0, b, &arc.q1)
            }));
        }
        Variant::GramSchmidt => {
            let (e0, e1) = gram_schmidt_basis(arc);
            let step = arc.angle * inv_n;
            out.extend(range.map(|k| {
                let (c, s) = arc.regime.trig(k as f64 * step);
                axpy(c, &e0, s, &e1)
            }));
        }
        Variant::DeMoivre => {
            let (e0, e1) = gram_schmidt_basis(arc);
            let step = arc.angle * inv_n;
            let r = arc.regime;
            let z = r.trig(step);
            let mut zk = (1.0, 0.0);
            for k in range {
                zk = if k % RESEED_BLOCK == 0 || out.len() == start {
                    r.trig(k as f64 * step)
                } else {
                    r.mul(zk, z)
                };
                out.push(axpy(zk.0, &e0, zk.1, &e1));
            }
        }
        Variant::FastDeMoivre => fast_de_moivre(arc, n, range, out),
    }
    if !arc.space.is_group() {
        for p in &mut out[start..] {
            p[0] = 0.0;
        }
    }
    // The end point is the (sign-fixed) key itself, not its rounding.
    if end == n + 1 && out.len() > start {
        if let Some(last) = out.last_mut() {
            *last = arc.q1;
        }
    }
}

/// Leeney's fast De Moivre (2.26–2.34): the powers `Zʲ` for `j ≤ n/2` give both `q(j)` and
/// `q(n−j)`. For a partial `range` only the powers it needs are formed.
fn fast_de_moivre(arc: &Arc, n: usize, range: Range<usize>, out: &mut Vec<Coords>) {
    let (h0, h1, c, s) = fast_basis(arc);
    let r = arc.regime;
    let step = arc.angle / n as f64;
    let z = r.trig(step);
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
    // Split-complex powers are kept in the idempotent (light-cone) basis (1 ± j)/2, where
    // Zʲ = (e^{jx}, e^{−jx}) and the product is componentwise: (3.32) then reads
    // sinh((n−j)x) = (e^{nx} e^{−jx} − e^{−nx} e^{jx})/2 and loses no precision, whereas
    // sinh φ cosh jx − cosh φ sinh jx cancels catastrophically for large φ. (For φ ≤ 1 the
    // usual form is the accurate one: e^{x} − e^{−x} would cancel for small x.)
    let hyperbolic = r == Regime::Hyperbolic && arc.angle > 1.0;
    let (ep, em) = (step.exp(), (-step).exp());
    let (en, emn) = (arc.angle.exp(), (-arc.angle).exp());
    let mut zj = (1.0, 0.0);
    for j in jlo..jhi {
        let seed = j % RESEED_BLOCK == 0 || j == jlo;
        zj = match (hyperbolic, seed) {
            (true, true) => ((j as f64 * step).exp(), (-(j as f64) * step).exp()),
            (true, false) => (zj.0 * ep, zj.1 * em),
            (false, true) => r.trig(j as f64 * step),
            (false, false) => r.mul(zj, z),
        };
        let (a, b) = if hyperbolic {
            (0.5 * (en * zj.1 - emn * zj.0), 0.5 * (zj.0 - zj.1))
        } else {
            // sin((n−j)θ_n) = sin θ cos jθ_n − cos θ sin jθ_n  (2.32)
            (s * zj.0 - c * zj.1, zj.1)
        };
        if range.contains(&j) {
            out[start + j - range.start] = axpy(a, &h0, b, &h1);
        }
        let m = n - j;
        if m != j && range.contains(&m) {
            out[start + m - range.start] = axpy(b, &h0, a, &h1);
        }
    }
}

/// The point at `h` of one slerp, evaluated the way `variant` evaluates a single point:
/// `definition` through exp/log, `sine` by the ratio form, the other three by the
/// Gram–Schmidt form with direct trigonometry (a recurrence needs a run of equally spaced
/// samples, which a single point does not have).
pub fn eval_arc(arc: &Arc, variant: Variant, h: f64) -> Coords {
    if h == 1.0 {
        return arc.q1;
    }
    let mut p = match variant {
        Variant::Definition => DefinitionArc::new(arc).eval(h),
        Variant::Sine => {
            let r = arc.regime;
            let s = r.trig(arc.angle).1;
            let a = r.trig((1.0 - h) * arc.angle).1 / s;
            let b = r.trig(h * arc.angle).1 / s;
            axpy(a, &arc.q0, b, &arc.q1)
        }
        _ => {
            let (e0, e1) = gram_schmidt_basis(arc);
            let (c, s) = arc.regime.trig(h * arc.angle);
            axpy(c, &e0, s, &e1)
        }
    };
    if !arc.space.is_group() {
        p[0] = 0.0;
    }
    p
}

/// Make the signs of group keys consistent: each `q_{i+1}` is negated when
/// `⟨q_i, q_{i+1}⟩ < 0`, so that consecutive keys are on the same side (same rotations).
/// Point spaces are returned unchanged.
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
            a.map_err(|e| Error::KeyPair {
                first: i,
                second: i + 1,
                reason: e.describe(space),
            })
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
