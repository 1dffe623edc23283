//! A census of the hard regions: many thousands of generated inputs over every space and
//! category — near the origin, far from it (distance 8–40), huge and tiny scales,
//! lightlike-adjacent keys, near-antipodal and near-null pairs — each run through the public
//! API as the CLI runs it (`Point::parse_keys` → `build_curve` → `sample`).
//!
//! Every input must end in one of two ways:
//! - **accepted**: every sample finite, non-zero, within the supported range, on the right
//!   side of the light cone, on its quadric within `|Q(p) − κ| ≤ 1e-12·Σpᵢ²` (the form
//!   evaluated here in double length, independently of the library), the first and last
//!   samples equal to the (scaled, sign-fixed) keys, and — for slerp and squad — the five
//!   variants in agreement (see [`AGREE`]);
//! - **refused** with an error whose reason this test can confirm on its own: a key beyond
//!   the supported range or on the light cone, antipodal keys, no geodesic, no chart.
//!
//! Anything else is counted as WRONG, printed with its input, and fails the test. The table of
//! counts per space and category is printed (`cargo test --test census -- --nocapture`).

use slerpscope_core::{
    build_curve, sample, Coords, Curve, Method, Point, SamplePlan, Space, Variant,
};
use std::collections::BTreeMap;

/// The supported range of the Minkowski spaces (README, "Supported ranges"): 2²⁴.
const LIMIT: f64 = 16_777_216.0;

/// The five variants agree with the `sine` variant within `AGREE · K^m` in every coordinate,
/// where `K ≥ 1` is the largest Euclidean norm of the points the slerps join — the keys, and
/// for squad its inner quadrangle points (`K = 1` on the unit spaces; `≈ e^r` for points at
/// distance `r` on H₀² and S₁²) — and `m` counts the factors of `K` in the rounding: 1 for the
/// power-based variants (a sum of key-sized terms), 2 for `definition` (a product of two
/// key-sized group elements), one more for squad, whose outer slerp moves with its inner
/// ones' end points.
///
/// Near θ = π on the Minkowski spaces the bound is multiplied by `max(1, 2/sin θ)` for the
/// smallest `sin θ` of the elliptic arcs the curve evaluates — for `definition`, whose
/// logarithm divides a vector part of key-sized terms by `sin θ`, and for squad, whose outer
/// slerp (checked on 65 points per segment) amplifies the difference of its ends by its
/// weights' `1/sin θ`. Measured: at most 0.72 of that over forty seeds.
const AGREE: f64 = 1e-12;

thread_local! {
    /// The largest disagreement seen, in units of `ε·K^power` (power-based variants,
    /// definition).
    static WORST: std::cell::RefCell<[f64; 2]> = const { std::cell::RefCell::new([0.0; 2]) };
}

/// Cases per space and category.
const CASES: usize = 320;

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [a, b).
    fn uni(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn int(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn sign(&mut self) -> f64 {
        if self.int(2) == 0 {
            -1.0
        } else {
            1.0
        }
    }
}

// ---- independent arithmetic: the forms in double length (TwoProduct by FMA) ----

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `Σ sᵢ aᵢ²` in double length.
fn form_dd(sig: [f64; 4], p: &Coords) -> f64 {
    let (mut s, mut c) = (0.0, 0.0);
    for i in 0..4 {
        let x = sig[i] * p[i] * p[i];
        let e = (sig[i] * p[i]).mul_add(p[i], -x);
        let (t, f) = two_sum(s, x);
        s = t;
        c += f + e;
    }
    s + c
}

fn sig(space: Space) -> [f64; 4] {
    match space {
        Space::Quaternion | Space::Sphere => [1.0, 1.0, 1.0, 1.0],
        Space::Split => [1.0, 1.0, -1.0, -1.0],
        Space::Hyperbolic | Space::Lorentzian => [0.0, -1.0, 1.0, 1.0],
    }
}

fn kappa(space: Space) -> f64 {
    if space == Space::Hyperbolic {
        -1.0
    } else {
        1.0
    }
}

fn norm(p: &Coords) -> f64 {
    p.iter().map(|v| v * v).sum::<f64>().sqrt()
}

fn big(p: &Coords) -> f64 {
    p.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Why a computed point is not a valid sample, or `None`.
fn invalid(space: Space, p: &Coords) -> Option<String> {
    if p.iter().any(|v| !v.is_finite()) {
        return Some("non-finite".into());
    }
    let e: f64 = p.iter().map(|v| v * v).sum();
    if e.is_nan() || e <= 0.25 {
        return Some("zero or far too short".into());
    }
    if space.is_minkowski() && big(p) > LIMIT {
        return Some(format!("beyond the supported range ({})", big(p)));
    }
    if !space.is_group() && p[0] != 0.0 {
        return Some("not pure".into());
    }
    let h = |a: f64, b: f64| a.hypot(b);
    let side = match space {
        Space::Quaternion | Space::Sphere => true,
        Space::Hyperbolic => p[1] > h(p[2], p[3]),
        Space::Lorentzian => h(p[2], p[3]) > p[1].abs(),
        Space::Split => h(p[0], p[1]) > h(p[2], p[3]),
    };
    if !side {
        return Some("on the wrong side of the light cone (or the wrong sheet)".into());
    }
    let q = form_dd(sig(space), p);
    if (q - kappa(space)).abs() > 1e-12 * e {
        return Some(format!(
            "off the quadric: Q − κ = {:e} > 1e-12·Σp² = {:e}",
            q - kappa(space),
            1e-12 * e
        ));
    }
    None
}

// ---- generators ----

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Category {
    Origin,
    Far,
    Huge,
    Tiny,
    Lightlike,
    NearAntipodal,
    NearNull,
}

const CATEGORIES: [Category; 7] = [
    Category::Origin,
    Category::Far,
    Category::Huge,
    Category::Tiny,
    Category::Lightlike,
    Category::NearAntipodal,
    Category::NearNull,
];

/// A point of `space` at "distance" `r` from the origin (rapidity for the group `split`),
/// in a random direction.
fn point_at(space: Space, r: f64, g: &mut Rng) -> Coords {
    let a = g.uni(0.0, std::f64::consts::TAU);
    match space {
        Space::Quaternion => {
            let v = unit3(g);
            let (s, c) = g.uni(-3.2, 3.2).sin_cos();
            [c, s * v[0], s * v[1], s * v[2]]
        }
        Space::Sphere => {
            let v = unit3(g);
            [0.0, v[0], v[1], v[2]]
        }
        Space::Hyperbolic => [0.0, r.cosh(), r.sinh() * a.cos(), r.sinh() * a.sin()],
        Space::Lorentzian => {
            let s = g.sign();
            [0.0, s * r.sinh(), r.cosh() * a.cos(), r.cosh() * a.sin()]
        }
        Space::Split => {
            // rotation about the timelike i axis times a boost of rapidity 2r about a
            // spacelike axis in the j,k plane: (cos β + i sin β)(cosh r + (j cos a + k sin a) sinh r)
            let (sb, cb) = g.uni(-3.2, 3.2).sin_cos();
            let (ch, sh) = (r.cosh(), r.sinh());
            let (j, k) = (a.cos() * sh, a.sin() * sh);
            // i·j = k, i·k = −j
            [cb * ch, sb * ch, cb * j - sb * k, cb * k + sb * j]
        }
    }
}

fn unit3(g: &mut Rng) -> [f64; 3] {
    loop {
        let v = [g.uni(-1.0, 1.0), g.uni(-1.0, 1.0), g.uni(-1.0, 1.0)];
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if n > 0.1 && n <= 1.0 {
            return v.map(|x| x / n);
        }
    }
}

/// A null vector of the space (in input coordinates, `w` included), scaled by `s`.
fn null_vector(space: Space, s: f64, g: &mut Rng) -> Coords {
    let a = g.uni(0.0, std::f64::consts::TAU);
    match space {
        Space::Split => {
            let b = g.uni(0.0, std::f64::consts::TAU);
            [s * b.cos(), s * b.sin(), s * a.cos(), s * a.sin()]
        }
        _ => [0.0, s, s * a.cos(), s * a.sin()],
    }
}

struct Case {
    space: Space,
    keys: Vec<Vec<f64>>,
    normalize: bool,
    method: Method,
    /// Refusals this case may legitimately end in (substrings of the message), with the
    /// reason this test knows independently.
    may_refuse: Vec<&'static str>,
}

fn components(space: Space, p: &Coords) -> Vec<f64> {
    p[4 - space.dim()..].to_vec()
}

fn generate(space: Space, cat: Category, g: &mut Rng) -> Option<Case> {
    let method = match g.int(4) {
        0 | 1 => Method::Slerp,
        2 => Method::Squad,
        _ => Method::Bezier,
    };
    let method = if method == Method::Bezier && space.is_group() {
        Method::Squad
    } else {
        method
    };
    let nkeys = if method == Method::Slerp {
        2 + g.int(2) as usize
    } else {
        3 + g.int(2) as usize
    };
    let mut may: Vec<&'static str> = Vec::new();
    if space == Space::Sphere && method == Method::Bezier {
        // the chart needs every key in one open hemisphere; random keys often are not
        may.push("do not lie in one open hemisphere");
    }
    let mut normalize = false;
    let near = |g: &mut Rng, space: Space| point_at(space, g.uni(0.0, 2.0), g);
    let keys: Vec<Coords> = match cat {
        Category::Origin => {
            if space == Space::Lorentzian {
                may.extend(["no geodesic joins them", "chart", "logarithm"]);
            }
            if space == Space::Split {
                may.extend(["logarithm", "no MSlerp joins them"]);
            }
            (0..nkeys).map(|_| near(g, space)).collect()
        }
        Category::Far => {
            if !space.is_minkowski() {
                return None;
            }
            // distance 8–40: keys beyond the supported range must be refused as such
            may.extend([
                "too far from the origin",
                "is not timelike",
                "is not spacelike",
                "cannot be told from the light cone",
            ]);
            may.extend(["beyond the supported", "no geodesic joins them", "chart"]);
            may.extend(["logarithm", "no MSlerp joins them"]);
            let r0 = g.uni(8.0, 40.0);
            (0..nkeys)
                .map(|_| point_at(space, (r0 + g.uni(-2.0, 2.0)).max(8.0), g))
                .collect()
        }
        Category::Huge | Category::Tiny => {
            normalize = g.int(4) != 0;
            if !normalize {
                may.push("is not");
            }
            if space == Space::Lorentzian {
                may.extend(["no geodesic joins them", "chart", "logarithm"]);
            }
            if space == Space::Split {
                may.extend(["logarithm", "no MSlerp joins them"]);
            }
            let e = if cat == Category::Huge {
                g.uni(100.0, 307.0)
            } else {
                -g.uni(100.0, 321.0)
            };
            let s = 10f64.powf(e);
            (0..nkeys).map(|_| near(g, space).map(|v| v * s)).collect()
        }
        Category::Lightlike => {
            if !space.is_minkowski() {
                return None;
            }
            normalize = true;
            // one key within a few units in the last place of the light cone, at any scale;
            // it normalises to a point far out, or is refused
            may.extend([
                "is not timelike",
                "is not spacelike",
                "too far from the origin",
                "cannot be told from the light cone",
            ]);
            may.extend(["beyond the supported", "no geodesic joins them", "chart"]);
            may.extend(["logarithm", "no MSlerp joins them"]);
            let mut keys: Vec<Coords> = (0..nkeys).map(|_| near(g, space)).collect();
            let s = 10f64.powf(g.uni(-150.0, 150.0));
            let mut n = null_vector(space, s, g);
            let ulps = g.int(9) as f64 - 4.0;
            // move the timelike part by `ulps` units in the last place
            let i = if space == Space::Split { 0 } else { 1 };
            n[i] += ulps * n[i].abs() * f64::EPSILON;
            let j = g.int(nkeys as u64) as usize;
            keys[j] = n;
            keys
        }
        Category::NearAntipodal => {
            let d = 10f64.powf(g.uni(-13.0, -3.0));
            may.extend([
                "antipodal",
                "negatives of each other",
                "no geodesic joins them",
            ]);
            may.extend(["chart", "logarithm", "no MSlerp joins them", "hemisphere"]);
            let p = near(g, space);
            let mut q = p.map(|v| -v);
            let k = 1 + g.int(3) as usize;
            q[k] += d;
            if space == Space::Hyperbolic {
                return None;
            }
            normalize = true;
            let mut keys = vec![p, q];
            while keys.len() < nkeys {
                keys.push(near(g, space));
            }
            keys
        }
        Category::NearNull => {
            // de Sitter: p and p + a n with n null and Lorentz-orthogonal to p (a null
            // geodesic), nudged by up to 1e-9; split: p (1 + ν) with ν² = 0
            if !matches!(space, Space::Lorentzian | Space::Split) {
                return None;
            }
            normalize = true;
            may.extend([
                "no geodesic joins them",
                "chart",
                "logarithm",
                "no MSlerp joins them",
            ]);
            let p = near(g, space);
            let kick = [0.0, 1e-9, -1e-9, 1e-12][g.int(4) as usize];
            let a = g.uni(0.1, 3.0);
            let q = if space == Space::Lorentzian {
                let (x, y, z) = (p[1], p[2], p[3]);
                let t = [0.0, y * y + z * z, x * y, x * z];
                let s = [0.0, 0.0, -z, y];
                let lt = (t[1] * t[1] - t[2] * t[2] - t[3] * t[3]).abs().sqrt();
                let ls = (s[2] * s[2] + s[3] * s[3]).sqrt();
                std::array::from_fn(|i| p[i] + a * (t[i] / lt + s[i] / ls) + kick * (i as f64))
            } else {
                // ν = a(i + j cos b + k sin b) is null: −a² + a² = 0 (i² = −1, j² = k² = 1)
                let b = g.uni(0.0, 6.3);
                let nu = [1.0, a, a * b.cos(), a * b.sin()];
                // p·ν (split product)
                let m = |x: &Coords, y: &Coords| -> Coords {
                    [
                        x[0] * y[0] - x[1] * y[1] + x[2] * y[2] + x[3] * y[3],
                        x[0] * y[1] + x[1] * y[0] - x[2] * y[3] + x[3] * y[2],
                        x[0] * y[2] + x[2] * y[0] + x[3] * y[1] - x[1] * y[3],
                        x[0] * y[3] + x[3] * y[0] + x[1] * y[2] - x[2] * y[1],
                    ]
                };
                let mut q = m(&p, &nu);
                q[2] += kick;
                q
            };
            let mut keys = vec![p, q];
            while keys.len() < nkeys {
                keys.push(near(g, space));
            }
            keys
        }
    };
    Some(Case {
        space,
        keys: keys.iter().map(|k| components(space, k)).collect(),
        normalize,
        method,
        may_refuse: may,
    })
}

#[derive(Default, Clone, Copy)]
struct Tally {
    accepted: usize,
    refused: usize,
    wrong: usize,
}

/// Runs one case; `Err` describes a wrong outcome.
fn run(case: &Case, g: &mut Rng) -> Result<bool, String> {
    let space = case.space;
    let keys = match Point::parse_keys(space, &case.keys, case.normalize) {
        Ok(k) => k,
        Err(e) => return refused(case, &e.to_string()),
    };
    let variants: Vec<Variant> = if case.method == Method::Bezier {
        vec![Variant::default()]
    } else {
        Variant::ALL.to_vec()
    };
    let n = [1usize, 2, 7, 33][g.int(4) as usize];
    let mut reference: Option<Vec<Coords>> = None;
    let mut all: Vec<(Variant, Vec<Coords>)> = Vec::new();
    // The scale of the terms: the keys and, for squad, the inner quadrangle points, which are
    // the end points of its inner slerps (and may lie farther out than the keys).
    let mut big_key = keys.iter().map(|k| norm(&k.coords())).fold(1.0, f64::max);
    let mut chains: Vec<Vec<Coords>> = vec![keys.iter().map(|k| k.coords()).collect()];
    if case.method == Method::Squad {
        if let Ok(sq) = slerpscope_core::Squad::new(&keys, Variant::default()) {
            big_key = sq.inner_points().iter().map(norm).fold(big_key, f64::max);
            chains.push(sq.inner_points().to_vec());
        }
    }
    let mut sin_min = elliptic_sin_min(space, &chains);
    if chains.len() == 2 && space.is_minkowski() {
        // squad's outer slerps, between the points of its two inner slerps
        let (q, s) = (&chains[0], &chains[1]);
        for i in 0..q.len() - 1 {
            let (Ok(a), Ok(b)) = (
                slerpscope_core::Arc::new(space, q[i], q[i + 1]),
                slerpscope_core::Arc::new(space, s[i], s[i + 1]),
            ) else {
                continue;
            };
            for k in 0..=64 {
                let h = k as f64 / 64.0;
                let pair = vec![
                    slerpscope_core::eval_arc(&a, Variant::Sine, h),
                    slerpscope_core::eval_arc(&b, Variant::Sine, h),
                ];
                sin_min = sin_min.min(elliptic_sin_min(space, &[pair]));
            }
        }
    }
    for v in variants {
        let curve = match build_curve(case.method, &keys, v) {
            Ok(c) => c,
            Err(e) => return refused(case, &e.to_string()),
        };
        let plan = SamplePlan::uniform(keys.len() - 1, n).unwrap();
        let (_, pts) = match sample(&curve, &plan) {
            Ok(s) => s,
            Err(e) => return refused(case, &e.to_string()),
        };
        for (i, p) in pts.iter().enumerate() {
            if let Some(why) = invalid(space, p) {
                return Err(format!("{v}: sample {i} {p:?} is {why}"));
            }
        }
        // end points: the (sign-fixed) keys
        let ks = curve.keys();
        let same = |a: &Coords, b: &Coords| {
            let d = a
                .iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            d <= 1e-15 * norm(b)
        };
        if !same(&pts[0], &ks[0]) || !same(&pts[pts.len() - 1], &ks[ks.len() - 1]) {
            return Err(format!(
                "{v}: the curve does not start and end at the keys: {:?} … {:?} vs {:?} … {:?}",
                pts[0],
                pts[pts.len() - 1],
                ks[0],
                ks[ks.len() - 1]
            ));
        }
        // the keys as given, scaled: parse_keys must keep their direction
        for (k, raw) in keys.iter().zip(&case.keys) {
            let c = k.coords();
            let m = raw.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let dir: Vec<f64> = raw.iter().map(|v| v / m).collect();
            let cm = big(&c);
            let cd: Vec<f64> = components(space, &c).iter().map(|v| v / cm).collect();
            let off = dir
                .iter()
                .zip(&cd)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            let tol: f64 = if case.normalize { 1e-14 } else { 2e-9 };
            // far keys are moved along the quadric (not scaled), by their distance from it
            let tol = if space.is_minkowski() {
                tol.max(4e-9)
            } else {
                tol
            };
            if off > tol {
                return Err(format!(
                    "key {raw:?} became {c:?} (direction moved by {off:e})"
                ));
            }
        }
        // the reference for the agreement is the sine variant, the best-conditioned one
        if v == Variant::Sine {
            reference = Some(pts.clone());
        }
        all.push((v, pts));
    }
    let reference = reference.unwrap_or_else(|| all[0].1.clone());
    // slerp: one level of slerps; squad: an outer slerp between inner ones, which multiplies
    // the inner errors by up to K once more
    let depth = if case.method == Method::Squad { 1 } else { 0 };
    for (v, pts) in &all {
        let d = reference
            .iter()
            .zip(pts)
            .map(|(a, b)| {
                a.iter()
                    .zip(b)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        let power = if *v == Variant::Definition {
            2 + depth
        } else {
            1 + depth
        };
        // near θ = π on the Minkowski spaces: definition's logarithm divides a vector part
        // formed from key-sized terms by sin θ, and squad's outer slerp amplifies the
        // difference of its ends by its weights' 1/sin θ, for every variant (see AGREE)
        let cond = if *v == Variant::Definition || case.method == Method::Squad {
            (2.0 / sin_min).max(1.0)
        } else {
            1.0
        };
        let bound = AGREE * big_key.powi(power) * cond;
        let ratio = d / (f64::EPSILON * big_key.powi(power) * cond);
        if std::env::var_os("CENSUS_SIN").is_some() && cond > 1.0 {
            eprintln!(
                "SIN {space} {} {v} ratio {ratio:.0} sin {sin_min:.3e} K {big_key:.2}",
                case.method
            );
        }
        WORST.with(|w| {
            let mut w = w.borrow_mut();
            let i = usize::from(*v == Variant::Definition);
            if ratio > w[i] {
                w[i] = ratio;
                if std::env::var_os("CENSUS_WORST").is_some() {
                    eprintln!(
                        "worst so far ({v}): {ratio:.1} for {} {} {:?}",
                        case.space, case.method, case.keys
                    );
                }
            }
        });
        if d > bound {
            return Err(format!(
                "{v} differs from sine by {d:e} > {bound:e} (K = {big_key:e})"
            ));
        }
    }
    Ok(true)
}

/// The smallest sin θ of the elliptic arcs between consecutive points of each chain on the
/// Minkowski spaces (1 elsewhere and where there is none).
fn elliptic_sin_min(space: Space, chains: &[Vec<Coords>]) -> f64 {
    if !space.is_minkowski() {
        return 1.0;
    }
    let sig = sig(space);
    let dot = |p: &Coords, q: &Coords| (0..4).map(|c| sig[c] * p[c] * q[c]).sum::<f64>();
    let mut m: f64 = 1.0;
    for ch in chains {
        for w in ch.windows(2) {
            let c = dot(&w[0], &w[1]) / (dot(&w[0], &w[0]) * dot(&w[1], &w[1])).abs().sqrt();
            if c.abs() < 1.0 {
                m = m.min((1.0 - c * c).sqrt());
            }
        }
    }
    m
}

fn refused(case: &Case, msg: &str) -> Result<bool, String> {
    if !case.may_refuse.iter().any(|m| msg.contains(m)) {
        return Err(format!("refused: {msg}"));
    }
    reason_holds(case, msg)?;
    // "keys i and j … no geodesic joins them" on the de Sitter sphere: confirm, from the keys as
    // given and in plain arithmetic, that ⟨p,q⟩_L ≤ −1 (within the rounding of far keys)
    if case.space == Space::Lorentzian && msg.contains("no geodesic joins them") {
        if let Some((i, j)) = key_pair(msg) {
            let pad = |k: &[f64]| [0.0, k[0], k[1], k[2]];
            let (p, q) = (pad(&case.keys[i]), pad(&case.keys[j]));
            let sig = sig(Space::Lorentzian);
            let dot: f64 = (0..4).map(|c| sig[c] * p[c] * q[c]).sum();
            let np = form_dd(sig, &p).abs().sqrt();
            let nq = form_dd(sig, &q).abs().sqrt();
            let c = dot / (np * nq);
            let tol = 1e-9 * (norm(&p) * norm(&q)) / (np * nq);
            if c > -1.0 + tol {
                return Err(format!("refused with ⟨p,q⟩_L = {c} > −1: {msg}"));
            }
        }
    }
    Ok(false)
}

/// The key `i` of a case as four coordinates (the point spaces' padded with a leading 0).
fn key_coords(case: &Case, i: usize) -> Coords {
    let k = &case.keys[i];
    if k.len() == 4 {
        [k[0], k[1], k[2], k[3]]
    } else {
        [0.0, k[0], k[1], k[2]]
    }
}

/// `i` of a message that starts "key i ".
fn key_of(msg: &str) -> Option<usize> {
    msg.strip_prefix("key ")?.split(' ').next()?.parse().ok()
}

/// Each refusal reason checked on its own, from the keys as given and in plain arithmetic
/// (beyond its words): a key "is not a point" of the quadric only if it is off it by more
/// than the relative 1e-9 the keys are allowed; "too far from the origin" only if on the
/// quadric it has a coordinate beyond 2²⁴; "not timelike/spacelike" only if ⟨p,p⟩/κ is not
/// clearly positive; "antipodal" keys only if they are within 1e-5 of −1 in cosine.
fn reason_holds(case: &Case, msg: &str) -> Result<(), String> {
    let sig = sig(case.space);
    if msg.contains("is not a point of") {
        let i = key_of(msg).ok_or_else(|| format!("no key named: {msg}"))?;
        // in units of a power of two near the key's size, so that huge keys do not overflow
        let p = key_coords(case, i);
        let e = big(&p).log2().floor() as i32;
        let ps = p.map(|v| v * 2f64.powi(-e));
        let off = (form_dd(sig, &ps) - kappa(case.space) * 4f64.powi(-e)).abs();
        let scale: f64 = ps.iter().map(|v| v * v).sum();
        if case.normalize || off <= 1e-9 * scale {
            return Err(format!(
                "key {i} refused as off its quadric, off by {off:e} of {scale:e}: {msg}"
            ));
        }
    }
    if msg.contains("is too far from the origin") {
        let i = key_of(msg).ok_or_else(|| format!("no key named: {msg}"))?;
        let p = key_coords(case, i);
        let q = form_dd(sig, &p) / kappa(case.space);
        // a key within the keys' tolerance of the quadric is on it as given (far keys are
        // moved along the quadric, not scaled); a normalised key is scaled onto it
        let largest = if case.normalize {
            big(&p) / q.abs().sqrt()
        } else {
            big(&p)
        };
        if q > 0.0 && largest <= 16_777_216.0 * (1.0 - 1e-9) {
            return Err(format!("key {i} refused as too far with its largest coordinate {largest:e} on the quadric: {msg}"));
        }
    }
    if msg.contains("is not timelike") || msg.contains("is not spacelike") {
        // the key is not clearly on its quadric's side of the light cone: ⟨p,p⟩/κ is not
        // positive beyond the rounding of its terms
        let i = key_of(msg).ok_or_else(|| format!("no key named: {msg}"))?;
        let p = key_coords(case, i);
        let q = form_dd(sig, &p) / kappa(case.space);
        let scale: f64 = p.iter().map(|v| v * v).sum();
        if q > 1e-9 * scale {
            return Err(format!("key {i} refused as on the wrong side of the light cone with ⟨p,p⟩/κ = {q:e} of {scale:e}: {msg}"));
        }
    }
    if msg.contains("cannot be told from the light cone") {
        // a key as large as the range, with a form that is zero within the keys' tolerance
        // and not clearly on its quadric's side of the cone
        let i = key_of(msg).ok_or_else(|| format!("no key named: {msg}"))?;
        let p = key_coords(case, i);
        let q = form_dd(sig, &p) / kappa(case.space);
        let scale: f64 = p.iter().map(|v| v * v).sum();
        if q > 1e-9 * scale || q.abs() > 3e-9 * scale || big(&p) < 8_388_608.0 * (1.0 - 1e-9) {
            return Err(format!("key {i} refused as lightlike with ⟨p,p⟩/κ = {q:e} of {scale:e}, largest {:e}: {msg}", big(&p)));
        }
    }
    if msg.contains("are negatives of each other") {
        let (i, j) = key_pair(msg).ok_or_else(|| format!("no pair named: {msg}"))?;
        let (p, q) = (key_coords(case, i), key_coords(case, j));
        let off = (0..4).map(|c| (p[c] + q[c]).abs()).fold(0.0, f64::max);
        if off > 1e-6 * big(&p) {
            return Err(format!(
                "keys {i} and {j} refused as negatives, |p+q|∞ = {off:e}: {msg}"
            ));
        }
    }
    if msg.contains("do not lie in one open hemisphere") {
        // no axis a with ⟨a,p_i⟩ > 0 for every key: look for one (a perceptron from the mean,
        // which finds one whenever the keys leave a margin)
        let keys: Vec<Coords> = (0..case.keys.len()).map(|i| key_coords(case, i)).collect();
        let unit = |p: &Coords| {
            let n = norm(p);
            p.map(|v| v / n)
        };
        let keys: Vec<Coords> = keys.iter().map(unit).collect();
        let mut a = [0.0; 4];
        for k in &keys {
            (0..4).for_each(|c| a[c] += k[c]);
        }
        for _ in 0..20_000 {
            let worst = keys
                .iter()
                .map(|k| (0..4).map(|c| a[c] * k[c]).sum::<f64>())
                .enumerate()
                .fold(
                    (0, f64::INFINITY),
                    |m, (i, d)| if d < m.1 { (i, d) } else { m },
                );
            if worst.1 > 1e-6 * norm(&a) {
                return Err(format!(
                    "refused as in no open hemisphere, but every key has ⟨a,p⟩ > 0 for a = {a:?}: {msg}"
                ));
            }
            (0..4).for_each(|c| a[c] += keys[worst.0][c]);
        }
    }
    if msg.contains("no chart of the Lorentzian sphere holds all keys")
        || msg.contains("leaves every chart of the Lorentzian sphere")
    {
        // The charts are the spacelike axes a = (0, cos α, sin α) with ⟨a,p⟩_L > 0 for every
        // key: one exists exactly when the keys' directions θ = atan2(z, y) lie in an open half
        // circle, that is when the largest gap between them (around the circle) exceeds π.
        let mut th: Vec<f64> = (0..case.keys.len())
            .map(|i| {
                let p = key_coords(case, i);
                p[3].atan2(p[2])
            })
            .collect();
        th.sort_by(f64::total_cmp);
        let wrap = th[0] + std::f64::consts::TAU - th[th.len() - 1];
        let gap = th.windows(2).map(|w| w[1] - w[0]).fold(wrap, f64::max);
        let pi = std::f64::consts::PI;
        if msg.contains("no chart") && gap > pi + 1e-6 {
            return Err(format!(
                "refused as in no chart, but the keys' directions leave a gap of {gap} > π: {msg}"
            ));
        }
        if msg.contains("leaves every chart") && gap < pi - 1e-6 {
            return Err(format!("no chart holds the keys (largest gap {gap} < π), but the refusal says the curve leaves them: {msg}"));
        }
    }
    // reasons about the inner quadrangle points and the outer slerp: the value the message
    // states must be what its reason says (⟨p,q⟩ ≤ −1, a coordinate beyond 2²⁴)
    if msg.contains("inner quadrangle point") || msg.starts_with("squad segment") {
        let stated = |after: &str| -> Option<f64> {
            let rest = &msg[msg.find(after)? + after.len()..];
            rest.split([' ', ',', ':']).next()?.parse().ok()
        };
        if msg.contains("≤ −1") {
            // the number just before "≤ −1"
            let v: Option<f64> = msg[..msg.find(" ≤ −1").unwrap()]
                .rsplit(' ')
                .next()
                .and_then(|w| w.parse().ok());
            let v = v.ok_or_else(|| format!("no value stated: {msg}"))?;
            if v > -1.0 {
                return Err(format!("refused with ⟨p,q⟩ = {v} > −1: {msg}"));
            }
        } else if msg.contains("beyond the supported") {
            let v = stated("coordinate of ").ok_or_else(|| format!("no value stated: {msg}"))?;
            if v.abs() <= 16_777_216.0 {
                return Err(format!(
                    "refused with a coordinate of {v}, within the range: {msg}"
                ));
            }
        } else {
            return Err(format!("an inner-point refusal of no known reason: {msg}"));
        }
    }
    if msg.contains("are antipodal") {
        let (i, j) = key_pair(msg).ok_or_else(|| format!("no pair named: {msg}"))?;
        let (p, q) = (key_coords(case, i), key_coords(case, j));
        let dot: f64 = (0..4).map(|c| sig[c] * p[c] * q[c]).sum();
        let c = dot / (form_dd(sig, &p).abs() * form_dd(sig, &q).abs()).sqrt();
        if c > -1.0 + 1e-5 {
            return Err(format!(
                "keys {i} and {j} refused as antipodal with cosine {c}: {msg}"
            ));
        }
    }
    Ok(())
}

/// `(i, j)` of a message that starts "keys i and j ".
fn key_pair(msg: &str) -> Option<(usize, usize)> {
    let rest = msg.strip_prefix("keys ")?;
    let mut w = rest.split(' ');
    let i = w.next()?.parse().ok()?;
    (w.next()? == "and").then_some(())?;
    let j = w.next()?.parse().ok()?;
    Some((i, j))
}

#[test]
fn every_input_is_right_or_refused_for_a_reason() {
    let mut table: BTreeMap<(usize, Category), Tally> = BTreeMap::new();
    let mut wrong = Vec::new();
    // CENSUS_SEED=n draws another census (CI keeps the fixed one)
    let seed = std::env::var("CENSUS_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5eed_2013);
    let mut g = Rng(seed);
    for (si, space) in Space::ALL.into_iter().enumerate() {
        for cat in CATEGORIES {
            for _ in 0..CASES {
                let Some(case) = generate(space, cat, &mut g) else {
                    continue;
                };
                let t = table.entry((si, cat)).or_default();
                match run(&case, &mut g) {
                    Ok(true) => t.accepted += 1,
                    Ok(false) => t.refused += 1,
                    Err(why) => {
                        t.wrong += 1;
                        if wrong.len() < 40 {
                            wrong.push(format!(
                                "{space} {cat:?} {} keys {:?} normalize={}: {why}",
                                case.method, case.keys, case.normalize
                            ));
                        }
                    }
                }
            }
        }
    }
    println!(
        "{:<11} {:<14} {:>8} {:>8} {:>6}",
        "space", "category", "accepted", "refused", "WRONG"
    );
    let mut total = Tally::default();
    for ((si, cat), t) in &table {
        println!(
            "{:<11} {:<14} {:>8} {:>8} {:>6}",
            Space::ALL[*si].to_string(),
            format!("{cat:?}"),
            t.accepted,
            t.refused,
            t.wrong
        );
        total.accepted += t.accepted;
        total.refused += t.refused;
        total.wrong += t.wrong;
    }
    WORST.with(|w| {
        let w = w.borrow();
        println!(
            "largest disagreement with sine: {:.1} ε·K^m (gram-schmidt, de-moivre, fast-de-moivre), {:.1} ε·K^m (definition)",
            w[0], w[1]
        );
    });
    println!(
        "total: {} cases, {} accepted, {} refused, {} WRONG",
        total.accepted + total.refused + total.wrong,
        total.accepted,
        total.refused,
        total.wrong
    );
    assert!(
        wrong.is_empty(),
        "{} wrong outcomes, the first ones:\n{}",
        total.wrong,
        wrong.join("\n")
    );
    // a census that refused everything would pass the checks above: every category answers
    // a share of its inputs. Lightlike keys are refused by design but for the few that
    // normalise to points within range (0–2 of 320 per space over thirty seeds): they are
    // held to their refusals' reasons alone. The floor of 10 lies below the fewest accepted
    // over thirty seeds (13, far keys on S₁², where most pairs have no geodesic).
    for ((si, cat), t) in &table {
        if *cat == Category::Lightlike {
            continue;
        }
        let floor = 10;
        assert!(
            t.accepted >= floor,
            "{} {cat:?}: only {} of {} inputs accepted (at least {floor})",
            Space::ALL[*si],
            t.accepted,
            t.accepted + t.refused
        );
    }
}

/// Keys in a thin open hemisphere (margin 0.014) or a thin range of de Sitter charts, which the
/// census found refused as in none: they are now sampled, on their surface.
#[test]
fn thin_charts_are_found() {
    let cases: [(Space, Vec<Vec<f64>>); 2] = [
        (
            Space::Sphere,
            vec![
                vec![
                    -0.07535913038718642,
                    0.9680864901328312,
                    0.23901788445549974,
                ],
                vec![-0.8194139680128104, -0.4021041004770219, 0.4085009686709029],
                vec![0.605128824882374, -0.5986845647213864, -0.5247817615550688],
                vec![-0.568136874859815, 0.7736520140629244, 0.2805049956077496],
            ],
        ),
        (
            Space::Lorentzian,
            vec![
                vec![0.5512098979160289, 0.3888450953567251, 1.0736069315059484],
                vec![
                    -0.5512098979160289,
                    -0.3888450953567251,
                    -1.0735658816724338,
                ],
                vec![
                    -0.2410946756396599,
                    -1.0033189332956012,
                    -0.22688711006218495,
                ],
            ],
        ),
    ];
    for (space, raw) in cases {
        let keys = Point::parse_keys(space, &raw, true).unwrap();
        let curve = build_curve(Method::Bezier, &keys, Variant::default())
            .unwrap_or_else(|e| panic!("{space}: {e}"));
        let (_, pts) = sample(&curve, &SamplePlan::uniform(keys.len() - 1, 16).unwrap()).unwrap();
        for p in &pts {
            assert_eq!(invalid(space, p), None, "{space}: {p:?}");
        }
    }
}

/// The chart search ends on any input of the public `Chart::choose`, also on coordinates
/// that are not finite (a negative NaN once kept the exact fallback looping).
#[test]
fn the_chart_search_ends_on_keys_that_are_not_finite() {
    use slerpscope_core::Chart;
    for bad in [-f64::NAN, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let keys = [
            [0.0, 1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0, 0.0],
            [0.0, 0.0, bad, 0.0],
        ];
        assert!(Chart::choose(Space::Sphere, &keys).is_err(), "{bad}");
    }
}
