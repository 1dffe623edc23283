//! The projection method of thesis ch. 4 (Figs. 4.1–4.3): smooth a sequence of keys
//! on a surface where squad is not available (the de Sitter sphere S₁², where many pairs of
//! points have no geodesic), and on H₀² and S² for comparison.
//!
//! 1. the keys on the surface;
//! 2. the piecewise geodesic interpolation through them
//!    ([`crate::PiecewiseSlerp`]);
//! 3. an orthogonal projection onto a plane that is one to one on a chart holding all keys
//!    ([`Chart`]);
//! 4. a cubic Bézier curve (4.4) `R(t) = (1−t)³P₀ + 3t(1−t)²P₁ + 3t²(1−t)P₂ + t³P₃` in the
//!    plane whose control points are the projected keys;
//! 5. the lift of the smoothed curve back onto the surface.
//!
//! **K keys.** The thesis uses four keys and one cubic. For any K ≥ 2 this implementation uses
//! the clamped uniform B-spline of degree `min(3, K−1)` whose control polygon is the projected
//! keys: for K = 4 it is exactly (4.4); for K > 4 it is a C² composite cubic Bézier curve (its
//! Bézier points follow from the keys by knot insertion); for K = 2, 3 it is the line and the
//! quadratic Bézier curve. Like (4.4) it starts at the first key and ends at the last; in
//! between it approximates the keys rather than passing through them. The global parameter
//! `t ∈ [0, K−1]` maps to the spline parameter `t/(K−1)`.
//!
//! **Charts.** `hyperbolic`: H₀²⁺ → the (y,z) plane along the timelike axis, always one to one,
//! lift `x = √(1+y²+z²)`. `sphere`: the plane orthogonal to an axis `a` with every key on the
//! side `a·p > 0`, lift `p = v + √(1−|v|²) a`; the axis maximising `min a·p_i` is chosen (a
//! disk is convex, so the smoothed curve never leaves it). `lorentzian`: the plane
//! Lorentz-orthogonal to a spacelike axis `a = (0, cos α, sin α)` with every key on the side
//! `⟨a,p⟩_L > 0`, lift `p = v + √(1 − ⟨v,v⟩_L) a`, valid only where `⟨v,v⟩_L ≤ 1`; that region
//! is not convex, so the axis is chosen among 720 directions to keep the whole smoothed curve
//! inside with the largest margin, and an error names the failure when none does.

use crate::curve::{curve_keys, Curve};
use crate::error::{ChartError, Error, Result};
use crate::piecewise::PiecewiseSlerp;
use crate::slerp::Variant;
use crate::space::{Coords, Point, Space};
use glam::DVec3;

/// A lift whose radicand is above `−LIFT_TOLERANCE` is clamped to the chart's boundary.
const LIFT_TOLERANCE: f64 = 1e-12;

/// A one-to-one orthogonal projection of (part of) a surface onto a plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Chart {
    /// H₀²⁺ → the (y, z) plane along the timelike x axis.
    Hyperbolic,
    /// S² → the plane orthogonal to `axis`; `e1`, `e2` span the plane.
    Sphere { axis: DVec3, e1: DVec3, e2: DVec3 },
    /// S₁² → the plane Lorentz-orthogonal to the spacelike axis `(0, cos α, sin α)`,
    /// spanned by the timelike `(1, 0, 0)` and the spacelike `(0, −sin α, cos α)`.
    Lorentzian { alpha: f64 },
}

fn v3(p: &Coords) -> DVec3 {
    DVec3::new(p[1], p[2], p[3])
}

fn c4(v: DVec3) -> Coords {
    [0.0, v.x, v.y, v.z]
}

impl Chart {
    /// The axis the chart projects along (for drawing).
    #[must_use]
    pub fn axis(&self) -> DVec3 {
        match *self {
            Chart::Hyperbolic => DVec3::X,
            Chart::Sphere { axis, .. } => axis,
            Chart::Lorentzian { alpha } => DVec3::new(0.0, alpha.cos(), alpha.sin()),
        }
    }

    /// The two vectors spanning the plane (for drawing): plane coordinates `(v₀, v₁)` are the
    /// point `v₀ b₀ + v₁ b₁`.
    #[must_use]
    pub fn plane_basis(&self) -> (DVec3, DVec3) {
        match *self {
            Chart::Hyperbolic => (DVec3::Y, DVec3::Z),
            Chart::Sphere { e1, e2, .. } => (e1, e2),
            Chart::Lorentzian { alpha } => (DVec3::X, DVec3::new(0.0, -alpha.sin(), alpha.cos())),
        }
    }

    /// How far `p` is on the chart's side: `a·p` (sphere), `⟨a,p⟩_L` (Lorentzian), `x`
    /// (hyperbolic). The chart holds `p` when this is positive.
    #[must_use]
    pub fn side(&self, p: &Coords) -> f64 {
        match *self {
            Chart::Hyperbolic => p[1],
            _ => self.axis().dot(v3(p)),
        }
    }

    /// The orthogonal projection onto the plane, in plane coordinates.
    #[must_use]
    pub fn project(&self, p: &Coords) -> [f64; 2] {
        let (b0, b1) = self.plane_basis();
        let v = v3(p);
        [b0.dot(v), b1.dot(v)]
    }

    /// The radicand of the lift: `1 − |v|²` (sphere), `1 + v₀² − v₁²` (Lorentzian),
    /// `1 + |v|²` (hyperbolic). The lift exists where it is ≥ 0.
    #[must_use]
    pub fn radicand(&self, v: [f64; 2]) -> f64 {
        match self {
            Chart::Hyperbolic => 1.0 + v[0] * v[0] + v[1] * v[1],
            Chart::Sphere { .. } => 1.0 - v[0] * v[0] - v[1] * v[1],
            Chart::Lorentzian { .. } => 1.0 + v[0] * v[0] - v[1] * v[1],
        }
    }

    /// The inverse of [`Chart::project`]: the point of the surface on the chart's side above
    /// `v`, or `None` where the radicand is negative (beyond rounding).
    #[must_use]
    pub fn lift(&self, v: [f64; 2]) -> Option<Coords> {
        let r = self.radicand(v);
        if r < -LIFT_TOLERANCE * (1.0 + v[0] * v[0] + v[1] * v[1]) || !r.is_finite() {
            return None;
        }
        let s = r.max(0.0).sqrt();
        let (b0, b1) = self.plane_basis();
        Some(c4(b0 * v[0] + b1 * v[1] + self.axis() * s))
    }

    /// A short description for messages and figure captions.
    #[must_use]
    pub fn describe(&self) -> String {
        match *self {
            Chart::Hyperbolic => "H₀²⁺ → (y,z) plane along the timelike x axis".into(),
            Chart::Sphere { axis, .. } => format!(
                "S² → plane orthogonal to ({:.3}, {:.3}, {:.3})",
                axis.x, axis.y, axis.z
            ),
            Chart::Lorentzian { alpha } => format!(
                "S₁² → plane Lorentz-orthogonal to (0, {:.3}, {:.3})",
                alpha.cos(),
                alpha.sin()
            ),
        }
    }

    /// Chooses the chart for `keys` of `space` automatically (see the module docs), checking
    /// that the smoothed curve stays inside it.
    ///
    /// # Errors
    /// [`Error::NotASurface`] off the surfaces, [`Error::Chart`] where no chart holds the
    /// keys or the smoothed curve leaves every chart that does.
    pub fn choose(space: Space, keys: &[Coords]) -> Result<Chart> {
        // keys that are not finite are no points: refused before any search
        for p in keys {
            let c = &p[4 - space.dim()..];
            if let Some((i, v)) = c.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(Error::Point {
                    coords: c.to_vec(),
                    reason: crate::KeyProblem::NotFinite {
                        name: space.coordinate_names()[i],
                        value: *v,
                    },
                });
            }
        }
        match space {
            Space::Hyperbolic => Ok(Chart::Hyperbolic),
            Space::Sphere => choose_sphere(keys),
            Space::Lorentzian => choose_lorentzian(keys),
            s => Err(Error::NotASurface { space: s }),
        }
    }
}

fn sphere_chart(axis: DVec3) -> Chart {
    let e1 = axis.any_orthonormal_vector();
    let e2 = axis.cross(e1);
    Chart::Sphere { axis, e1, e2 }
}

fn choose_sphere(keys: &[Coords]) -> Result<Chart> {
    let pts: Vec<DVec3> = keys.iter().map(v3).collect();
    let mut candidates: Vec<DVec3> = Vec::new();
    let mean: DVec3 = pts.iter().copied().sum();
    if mean.length() > 1e-12 {
        candidates.push(mean.normalize());
    }
    candidates.extend(pts.iter().copied());
    for a in [DVec3::X, DVec3::Y, DVec3::Z] {
        candidates.push(a);
        candidates.push(-a);
    }
    // a Fibonacci sphere of directions
    let m = 1024;
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    for i in 0..m {
        let z = 1.0 - 2.0 * (i as f64 + 0.5) / m as f64;
        let r = (1.0 - z * z).sqrt();
        let (s, c) = (golden * i as f64).sin_cos();
        candidates.push(DVec3::new(r * c, r * s, z));
    }
    let score = |a: DVec3| pts.iter().map(|p| a.dot(*p)).fold(f64::INFINITY, f64::min);
    let mut best = candidates[0];
    for &a in &candidates {
        if score(a) > score(best) {
            best = a;
        }
    }
    // refine: move the axis towards the worst key a few times
    for _ in 0..64 {
        let worst = pts
            .iter()
            .copied()
            .min_by(|p, q| best.dot(*p).total_cmp(&best.dot(*q)))
            .unwrap();
        let trial = (best + worst * 0.05).normalize();
        if score(trial) > score(best) {
            best = trial;
        }
    }
    if score(best) <= 1e-9 {
        // The search above misses thin hemispheres; decide exactly. The axis of largest
        // margin points to the point of the keys' convex hull nearest the origin, and the
        // margin is its distance: the keys lie in an open hemisphere exactly when the hull
        // misses the origin.
        if let Some(exact) = hemisphere_axis(&pts) {
            if score(exact) > 1e-9 {
                return Ok(sphere_chart(exact));
            }
        }
        return Err(ChartError::NoSphereChart.into());
    }
    Ok(sphere_chart(best))
}

/// The axis `a` with the largest `min a·p` over the unit vectors `pts`, from the point of
/// their hull nearest the origin ([`nearest_hull_point`]); `None` where the keys are not
/// finite or the hull holds the origin. The axis is taken from the shape of the support set
/// the point lies on (one key; the foot of the perpendicular on the line of two; the normal
/// of the plane of three), which is exact where normalising the small point itself is not,
/// and from the point where that is better.
fn hemisphere_axis(pts: &[DVec3]) -> Option<DVec3> {
    if !pts.iter().all(|p| p.is_finite()) {
        return None;
    }
    let (near, set) = nearest_hull_point(pts);
    let score = |a: DVec3| pts.iter().map(|p| a.dot(*p)).fold(f64::INFINITY, f64::min);
    let mut candidates = vec![near.normalize_or_zero()];
    match set.as_slice() {
        [p] => candidates.push(*p),
        [p, q] => {
            let d = *q - *p;
            let foot = *p - d * (p.dot(d) / d.length_squared().max(f64::MIN_POSITIVE));
            candidates.push(foot.normalize_or_zero());
        }
        [p, q, r] => {
            let n = (*q - *p).cross(*r - *p).normalize_or_zero();
            candidates.push(if n.dot(*p) < 0.0 { -n } else { n });
        }
        _ => {}
    }
    candidates
        .into_iter()
        .filter(|a| *a != DVec3::ZERO)
        .max_by(|a, b| score(*a).total_cmp(&score(*b)))
}

/// The point of the convex hull of `pts` nearest the origin and the hull points it is a
/// convex combination of (Wolfe's minimum-norm-point algorithm, 1976: a finite sequence of
/// affine minimisations over at most four hull points). `pts` must be finite.
fn nearest_hull_point(pts: &[DVec3]) -> (DVec3, Vec<DVec3>) {
    let scale = pts.iter().map(|p| p.length_squared()).fold(0.0, f64::max);
    let Some(&first) = pts
        .iter()
        .min_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))
    else {
        return (DVec3::ZERO, Vec::new());
    };
    let mut set: Vec<DVec3> = vec![first];
    let mut weight: Vec<f64> = vec![1.0];
    let mut x = first;
    for _ in 0..1000 {
        if x.length_squared() <= 1e-24 * scale {
            return (DVec3::ZERO, set);
        }
        let Some(&next) = pts.iter().min_by(|a, b| x.dot(**a).total_cmp(&x.dot(**b))) else {
            break;
        };
        // optimal: no hull point lies farther below the plane through x normal to it
        if x.dot(next) >= x.length_squared() - 1e-15 * scale || set.len() == 4 {
            return (x, set);
        }
        set.push(next);
        weight.push(0.0);
        // each pass drops at least one point of at most four: it ends within four passes
        for _ in 0..8 {
            let Some(mu) = affine_nearest(&set) else {
                set.pop();
                weight.pop();
                return (x, set);
            };
            if mu.iter().all(|&m| m > 0.0) {
                weight = mu;
                break;
            }
            // step from the weights towards mu until the first weight reaches zero
            let theta = weight
                .iter()
                .zip(&mu)
                .filter(|(_, m)| **m <= 0.0)
                .map(|(w, m)| w / (w - m))
                .fold(1.0, f64::min);
            for (w, m) in weight.iter_mut().zip(&mu) {
                *w += theta * (m - *w);
            }
            let mut i = 0;
            while i < set.len() {
                if weight[i] <= 1e-15 {
                    set.swap_remove(i);
                    weight.swap_remove(i);
                } else {
                    i += 1;
                }
            }
            if set.is_empty() {
                return (x, set);
            }
            let total: f64 = weight.iter().sum();
            weight.iter_mut().for_each(|w| *w /= total);
        }
        x = set.iter().zip(&weight).map(|(p, w)| *p * *w).sum();
    }
    (x, set)
}

/// The weights μ (summing to 1) of the point of the affine hull of `set` nearest the origin,
/// by Gaussian elimination with partial pivoting on [[SᵀS, 1], [1ᵀ, 0]]; `None` when the
/// points are affinely dependent.
fn affine_nearest(set: &[DVec3]) -> Option<Vec<f64>> {
    let n = set.len();
    let mut a = vec![vec![0.0; n + 2]; n + 1];
    for i in 0..n {
        for j in 0..n {
            a[i][j] = set[i].dot(set[j]);
        }
        a[i][n] = 1.0;
        a[n][i] = 1.0;
    }
    a[n][n + 1] = 1.0;
    for c in 0..=n {
        let piv = (c..=n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[piv][c].abs() <= 1e-14 {
            return None;
        }
        a.swap(c, piv);
        let pivot = a[c].clone();
        for (r, row) in a.iter_mut().enumerate() {
            if r != c {
                let f = row[c] / pivot[c];
                for (x, p) in row.iter_mut().zip(&pivot).skip(c) {
                    *x -= f * p;
                }
            }
        }
    }
    Some((0..n).map(|i| a[i][n + 1] / a[i][i]).collect())
}

fn choose_lorentzian(keys: &[Coords]) -> Result<Chart> {
    let mut best: Option<(f64, Chart)> = None;
    let mut any_side = false;
    let m = 720;
    for i in 0..m {
        let chart = Chart::Lorentzian {
            alpha: std::f64::consts::TAU * i as f64 / m as f64,
        };
        if keys.iter().any(|p| chart.side(p) <= 1e-9) {
            continue;
        }
        any_side = true;
        let margin = chart_margin(&chart, keys);
        if margin >= 0.0 && best.as_ref().is_none_or(|(b, _)| margin > *b) {
            best = Some((margin, chart));
        }
    }
    if best.is_none() {
        // The grid misses thin ranges of axes; the axes with every key on their side are
        // exactly an open arc: |α − θ_i| < π/2 for each key's direction θ_i = atan2(z, y).
        // Try axes spread over that arc.
        if let Some((lo, hi)) = lorentzian_axes(keys) {
            for i in 1..m {
                let chart = Chart::Lorentzian {
                    alpha: lo + (hi - lo) * i as f64 / m as f64,
                };
                if keys.iter().any(|p| chart.side(p) <= 1e-9) {
                    continue;
                }
                any_side = true;
                let margin = chart_margin(&chart, keys);
                if margin >= 0.0 && best.as_ref().is_none_or(|(b, _)| margin > *b) {
                    best = Some((margin, chart));
                }
            }
        }
    }
    match best {
        Some((_, c)) => Ok(c),
        None if !any_side => Err(ChartError::NoLorentzianChart.into()),
        None => Err(ChartError::CurveLeavesCharts.into()),
    }
}

/// The smallest radicand of the smoothed curve in `chart` (negative: it leaves the chart).
fn chart_margin(chart: &Chart, keys: &[Coords]) -> f64 {
    let control: Vec<[f64; 2]> = keys.iter().map(|p| chart.project(p)).collect();
    let spline = Spline::new(control);
    (0..=256 * spline.spans())
        .map(|j| chart.radicand(spline.eval(j as f64 / (256 * spline.spans()) as f64)))
        .fold(f64::INFINITY, f64::min)
}

/// The open arc `(lo, hi)` of angles α with `cos α·y + sin α·z > 0` for every key, or `None`.
fn lorentzian_axes(keys: &[Coords]) -> Option<(f64, f64)> {
    use std::f64::consts::{FRAC_PI_2, PI, TAU};
    let first = keys.first()?;
    let t0 = first[3].atan2(first[2]);
    // every direction relative to the first, in (−π, π]; the arc is ∩ (θ_i − π/2, θ_i + π/2)
    let (mut lo, mut hi) = (t0 - FRAC_PI_2, t0 + FRAC_PI_2);
    for p in keys {
        let mut d = p[3].atan2(p[2]) - t0;
        if d > PI {
            d -= TAU;
        } else if d <= -PI {
            d += TAU;
        }
        lo = lo.max(t0 + d - FRAC_PI_2);
        hi = hi.min(t0 + d + FRAC_PI_2);
    }
    (lo < hi).then_some((lo, hi))
}

/// A clamped uniform B-spline of degree `min(3, K−1)` in the plane (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Spline {
    control: Vec<[f64; 2]>,
    degree: usize,
    knots: Vec<f64>,
}

impl Spline {
    /// The spline with `control` (at least two points) as its control polygon.
    #[must_use]
    pub fn new(control: Vec<[f64; 2]>) -> Spline {
        let k = control.len();
        let degree = 3.min(k - 1);
        let spans = k - degree;
        let mut knots = vec![0.0; degree + 1];
        knots.extend((1..spans).map(|i| i as f64 / spans as f64));
        knots.extend(std::iter::repeat_n(1.0, degree + 1));
        Spline {
            control,
            degree,
            knots,
        }
    }

    /// Number of polynomial pieces, `K − degree`.
    #[must_use]
    pub fn spans(&self) -> usize {
        self.control.len() - self.degree
    }

    /// The control polygon.
    #[must_use]
    pub fn control(&self) -> &[[f64; 2]] {
        &self.control
    }

    /// The point at `u ∈ [0, 1]` (de Boor's algorithm). For four control points this is the
    /// cubic Bézier curve (4.4).
    #[must_use]
    pub fn eval(&self, u: f64) -> [f64; 2] {
        let p = self.degree;
        let u = u.clamp(0.0, 1.0);
        let n = self.control.len();
        // span index s with knots[s] ≤ u < knots[s+1], s in p..n−1
        let mut s = p;
        while s + 1 < n && self.knots[s + 1] <= u {
            s += 1;
        }
        let mut d: Vec<[f64; 2]> = (0..=p).map(|j| self.control[j + s - p]).collect();
        for r in 1..=p {
            for j in (r..=p).rev() {
                let i = j + s - p;
                let den = self.knots[i + p + 1 - r] - self.knots[i];
                let a = if den == 0.0 {
                    0.0
                } else {
                    (u - self.knots[i]) / den
                };
                d[j] = [
                    (1.0 - a) * d[j - 1][0] + a * d[j][0],
                    (1.0 - a) * d[j - 1][1] + a * d[j][1],
                ];
            }
        }
        d[p]
    }
}

/// The chapter-4 curve: keys projected by a [`Chart`], smoothed by a [`Spline`], lifted back.
#[derive(Clone, Debug)]
pub struct Bezier {
    space: Space,
    keys: Vec<Coords>,
    chart: Chart,
    spline: Spline,
    variant: Variant,
    times: Option<crate::KeyTimes>,
}

impl Bezier {
    /// The chapter-4 curve through `keys`.
    ///
    /// # Errors
    /// [`Error::TooFewKeys`], [`Error::MixedSpaces`]; those of [`Chart::choose`].
    pub fn new(keys: &[Point], variant: Variant) -> Result<Self> {
        let (space, keys) = curve_keys(keys)?;
        let chart = Chart::choose(space, &keys)?;
        let spline = Spline::new(keys.iter().map(|p| chart.project(p)).collect());
        Ok(Self {
            space,
            keys,
            chart,
            spline,
            variant,
            times: None,
        })
    }

    /// The same curve at key `times` (one per key): segment `i` of the global parameter is
    /// mapped linearly onto `[T_i, T_{i+1}]`.
    #[must_use]
    pub fn with_times(mut self, times: Option<crate::KeyTimes>) -> Self {
        self.times = times;
        self
    }

    /// The chart in use.
    #[must_use]
    pub fn chart(&self) -> Chart {
        self.chart
    }

    /// The smoothing spline in the plane.
    #[must_use]
    pub fn spline(&self) -> &Spline {
        &self.spline
    }

    /// Step 2: the piecewise geodesic interpolation through the keys (with the same variant),
    /// which on the de Sitter sphere may not exist.
    ///
    /// # Errors
    /// As [`PiecewiseSlerp::new`].
    pub fn piecewise(&self) -> Result<PiecewiseSlerp> {
        let pts: Vec<Point> = self
            .keys
            .iter()
            .map(|c| Point::from_coords_unchecked(self.space, *c))
            .collect();
        PiecewiseSlerp::new(&pts, self.variant)
    }

    /// The smoothed curve in the plane at global parameter `t ∈ [0, K−1]`.
    #[must_use]
    pub fn plane_point(&self, t: f64) -> [f64; 2] {
        self.spline.eval(t / (self.keys.len() - 1) as f64)
    }
}

impl Curve for Bezier {
    fn space(&self) -> Space {
        self.space
    }
    fn key_times(&self) -> Option<&crate::KeyTimes> {
        self.times.as_ref()
    }
    fn keys(&self) -> &[Coords] {
        &self.keys
    }
    fn eval_segment(&self, segment: usize, h: f64) -> Result<Coords> {
        let t = segment as f64 + h;
        // The spline starts and ends at the first and last keys: return them exactly.
        if t <= 0.0 {
            return Ok(self.keys[0]);
        }
        if t >= self.segment_count() as f64 {
            return Ok(self.keys[self.keys.len() - 1]);
        }
        let v = self.plane_point(t);
        self.chart.lift(v).ok_or_else(|| {
            ChartError::LeavesChart {
                chart: self.chart.describe(),
                t,
                radicand: self.chart.radicand(v),
            }
            .into()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_points_give_the_cubic_bezier_4_4() {
        let c = vec![[0.0, 0.0], [1.0, 2.0], [3.0, 2.0], [4.0, 0.0]];
        let s = Spline::new(c.clone());
        for i in 0..=10 {
            let t = i as f64 / 10.0;
            let b = |k: usize| {
                (1.0 - t).powi(3) * c[0][k]
                    + 3.0 * t * (1.0 - t).powi(2) * c[1][k]
                    + 3.0 * t * t * (1.0 - t) * c[2][k]
                    + t.powi(3) * c[3][k]
            };
            let p = s.eval(t);
            assert!((p[0] - b(0)).abs() < 1e-14 && (p[1] - b(1)).abs() < 1e-14);
        }
    }

    #[test]
    fn spline_ends_at_the_end_keys_and_is_c2() {
        let c: Vec<[f64; 2]> = (0..7).map(|i| [i as f64, ((i * i) % 5) as f64]).collect();
        let s = Spline::new(c.clone());
        assert_eq!(s.eval(0.0), c[0]);
        let e = s.eval(1.0);
        assert!((e[0] - 6.0).abs() < 1e-14 && (e[1] - c[6][1]).abs() < 1e-14);
        // C²: the jump of the second difference across the inner knot at 1/4 shrinks
        // linearly with the offset (a break in the second derivative would not shrink).
        let d2 = |u: f64, h: f64| {
            let (a, b, c) = (s.eval(u - h), s.eval(u), s.eval(u + h));
            (a[1] - 2.0 * b[1] + c[1]) / (h * h)
        };
        let jump = |d: f64| (d2(0.25 - d, d / 4.0) - d2(0.25 + d, d / 4.0)).abs();
        assert!(
            jump(1e-3) > 1e-3,
            "the test needs a curve with a third-derivative jump"
        );
        assert!(
            jump(1e-4) < 0.2 * jump(1e-3),
            "{} {}",
            jump(1e-4),
            jump(1e-3)
        );
    }

    #[test]
    fn charts_are_one_to_one() {
        let chart = sphere_chart(DVec3::new(1.0, 1.0, 0.0).normalize());
        let p = [0.0, 0.8, 0.6, 0.0];
        let back = chart.lift(chart.project(&p)).unwrap();
        assert!(back.iter().zip(&p).all(|(a, b)| (a - b).abs() < 1e-15));
        let l = Chart::Lorentzian { alpha: 0.3 };
        let r = 0.7f64;
        let q = [
            0.0,
            r.sinh(),
            r.cosh() * 0.3f64.cos(),
            r.cosh() * 0.3f64.sin(),
        ];
        let back = l.lift(l.project(&q)).unwrap();
        assert!(back.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-14));
    }
}
