//! Rotations as glam quaternions: slerp and squad on [`DQuat`] (and [`Quat`]) with no
//! conversion, space tag or coordinate order to think about.
//!
//! glam stores a quaternion as `(x, y, z, w)`; the rest of this crate uses `[w, x, y, z]`
//! (the thesis's `w + x i + y j + z k`). These functions take and return glam's types.

use crate::curve::Curve;
use crate::error::{Error, Result};
use crate::slerp::{eval_arc, sample_arc, Variant};
use crate::space::{Coords, Point, Space};
use crate::squad::Squad;
use crate::Arc;
use glam::{DQuat, Quat};

fn coords(q: DQuat) -> Coords {
    [q.w, q.x, q.y, q.z]
}

fn quat(c: &Coords) -> DQuat {
    DQuat::from_xyzw(c[1], c[2], c[3], c[0])
}

/// `q` as a validated unit quaternion: scaled exactly onto S³ (any finite non-zero size).
fn unit(q: DQuat, which: usize) -> Result<Coords> {
    Point::normalized(Space::Quaternion, &coords(q))
        .map(|p| p.coords())
        .map_err(|e| e.at_key(which))
}

/// The shortest arc from `q0` to `q1` (with `q1 → −q1` when `q0·q1 < 0`).
fn arc(q0: DQuat, q1: DQuat) -> Result<Arc> {
    let (a, b) = (unit(q0, 0)?, unit(q1, 1)?);
    // on the group no pair is refused: −q₀ is the same rotation and is flipped away
    Arc::new(Space::Quaternion, a, b).map_err(|e| e.at_keys(0, 1))
}

/// Spherical linear interpolation `q₀ (q₀⁻¹q₁)^t` (2.9) along the shortest arc, evaluated with
/// the `de-moivre` variant's basis (accurate to a few ulps for any pair, nearly opposite
/// rotations included). `t = 0` gives `q0` and `t = 1` gives `q1` or `−q1` (normalised); `t`
/// outside `[0, 1]` extrapolates along the same great circle.
///
/// ```
/// use glam::DQuat;
/// use slerpscope_core::{slerp, SquadCurve};
/// let a = DQuat::IDENTITY;
/// let b = DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2);
/// let m = slerp(a, b, 0.5);
/// assert!(m.abs_diff_eq(DQuat::from_rotation_z(std::f64::consts::FRAC_PI_4), 1e-15));
/// // the shortest path: −b is the same rotation as b
/// assert!(slerp(a, -b, 0.5).abs_diff_eq(m, 1e-15));
/// // squad through three keys (the README's example)
/// let curve = SquadCurve::new(&[a, b, DQuat::from_rotation_x(1.0)])?;
/// let q = curve.eval(1.5)?; // C¹ at every key
/// assert!((q.length() - 1.0).abs() < 1e-15);
/// # Ok::<(), slerpscope_core::Error>(())
/// ```
///
/// # Panics
/// If `q0` or `q1` is zero or not finite. See [`try_slerp`] for a `Result`.
#[must_use]
pub fn slerp(q0: DQuat, q1: DQuat, t: f64) -> DQuat {
    try_slerp(q0, q1, t).unwrap_or_else(|e| panic!("slerp: {e}"))
}

/// [`slerp`] that returns the error instead of panicking.
///
/// # Errors
/// [`Error::Key`] when `q0` or `q1` is zero or has a non-finite coordinate.
pub fn try_slerp(q0: DQuat, q1: DQuat, t: f64) -> Result<DQuat> {
    slerp_variant(q0, q1, t, Variant::DeMoivre)
}

/// [`slerp`] evaluated with one of the thesis's five methods (Tables 2.1/3.1); all five agree
/// to about 1e-15 here.
///
/// # Errors
/// As [`try_slerp`].
pub fn slerp_variant(q0: DQuat, q1: DQuat, t: f64, variant: Variant) -> Result<DQuat> {
    if !t.is_finite() {
        return Err(Error::NotFinite {
            name: "t",
            value: t,
        });
    }
    Ok(quat(&eval_arc(&arc(q0, q1)?, variant, t)))
}

/// [`slerp`] in f32, for glam's [`Quat`]: computed in f64 and rounded once.
///
/// # Panics
/// As [`slerp`].
#[must_use]
pub fn slerp_f32(q0: Quat, q1: Quat, t: f32) -> Quat {
    slerp(q0.as_dquat(), q1.as_dquat(), f64::from(t)).as_quat()
}

/// `out.len()` equally spaced samples of the shortest arc from `q0` to `q1`, at
/// `t = k/(len − 1)` (both ends included), by De Moivre's recurrence (one complex multiply per
/// sample, re-seeded every 32). For the fastest f32 path over millions of samples see
/// [`crate::dense`] (feature `simd`).
///
/// # Errors
/// As [`try_slerp`]; an empty `out` is left as it is.
pub fn slerp_samples(q0: DQuat, q1: DQuat, out: &mut [DQuat]) -> Result<()> {
    let a = arc(q0, q1)?;
    match out.len() {
        0 => {}
        1 => out[0] = quat(&a.q0()),
        len => {
            let n = len - 1;
            let mut pts = Vec::with_capacity(len);
            sample_arc(&a, Variant::DeMoivre, n, 0..n + 1, &mut pts);
            for (o, p) in out.iter_mut().zip(&pts) {
                *o = quat(p);
            }
        }
    }
    Ok(())
}

/// Squad through rotations (thesis 2.6): C¹ at every key, with the inner quadrangle points
/// `s_i = q_i exp(−(log(q_i⁻¹q_{i−1}) + log(q_i⁻¹q_{i+1}))/4)`, `s₀ = q₀`, `s_{K−1} = q_{K−1}`.
/// The keys are normalised and sign-fixed once (each on the side of the previous one).
///
/// ```
/// use glam::DQuat;
/// use slerpscope_core::SquadCurve;
/// let keys = [
///     DQuat::IDENTITY,
///     DQuat::from_rotation_x(1.0),
///     DQuat::from_rotation_y(1.0) * DQuat::from_rotation_x(1.0),
/// ];
/// let s = SquadCurve::new(&keys)?;
/// assert_eq!(s.segment_count(), 2);
/// assert!(s.eval(1.0)?.abs_diff_eq(keys[1], 1e-15));
/// # Ok::<(), slerpscope_core::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct SquadCurve {
    squad: Squad,
}

impl SquadCurve {
    /// # Errors
    /// Fewer than two keys, or a key that is zero or not finite ([`Error::Key`] names it).
    pub fn new(keys: &[DQuat]) -> Result<SquadCurve> {
        let pts = keys
            .iter()
            .enumerate()
            .map(|(i, q)| unit(*q, i).map(|c| Point::from_coords_unchecked(Space::Quaternion, c)))
            .collect::<Result<Vec<_>>>()?;
        Ok(SquadCurve {
            squad: Squad::new(&pts, Variant::DeMoivre)?,
        })
    }

    /// Number of segments, `K − 1`.
    #[must_use]
    pub fn segment_count(&self) -> usize {
        self.squad.segment_count()
    }

    /// The keys as the curve passes through them (normalised, sign-fixed).
    pub fn keys(&self) -> Vec<DQuat> {
        self.squad.keys().iter().map(quat).collect()
    }

    /// The rotation at global parameter `t ∈ [0, K−1]` (clamped): segment `⌊t⌋` at
    /// `h = t − ⌊t⌋`; `eval(i as f64)` is key `i`.
    ///
    /// # Errors
    /// `t` is not finite, or (in pathological configurations) the outer slerp meets two exactly
    /// opposite points, which no arc joins.
    pub fn eval(&self, t: f64) -> Result<DQuat> {
        if !t.is_finite() {
            return Err(Error::NotFinite {
                name: "t",
                value: t,
            });
        }
        self.squad.eval(t).map(|c| quat(&c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// glam's own slerp is the independent model near the identity; nearly opposite rotations
    /// are checked against the closed form `cos(tθ) + n sin(tθ)` about a known axis.
    #[test]
    fn matches_glam_and_the_closed_form() {
        let a = DQuat::from_axis_angle(glam::DVec3::new(1.0, 2.0, 3.0).normalize(), 0.4);
        let b = DQuat::from_axis_angle(glam::DVec3::new(-1.0, 0.5, 0.2).normalize(), 1.9);
        for i in 0..=10 {
            let t = i as f64 / 10.0;
            assert!(slerp(a, b, t).abs_diff_eq(a.slerp(b, t), 1e-14), "{t}");
            assert!(slerp(a, -b, t).abs_diff_eq(a.slerp(b, t), 1e-14), "{t}");
        }
        // a rotation by 2θ about z, θ up to π/2 − 1e-9 (the shortest arc is then nearly a
        // half-turn of the quaternion sphere away)
        let th = std::f64::consts::FRAC_PI_2 - 1e-9;
        let q1 = DQuat::from_xyzw(0.0, 0.0, th.sin(), th.cos());
        let mut out = vec![DQuat::IDENTITY; 9];
        slerp_samples(DQuat::IDENTITY, q1, &mut out).unwrap();
        for (k, q) in out.iter().enumerate() {
            let x = th * k as f64 / 8.0;
            let exact = DQuat::from_xyzw(0.0, 0.0, x.sin(), x.cos());
            assert!(q.abs_diff_eq(exact, 4e-16), "{k}: {q:?} {exact:?}");
            for v in Variant::ALL {
                let p = slerp_variant(DQuat::IDENTITY, q1, k as f64 / 8.0, v).unwrap();
                assert!(p.abs_diff_eq(exact, 1e-15), "{v} {k}");
            }
        }
        assert_eq!(slerp(a, b, 0.0), a);
        assert!(try_slerp(DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0), b, 0.5).is_err());
        assert!(try_slerp(a, DQuat::from_xyzw(f64::NAN, 0.0, 0.0, 1.0), 0.5).is_err());
        assert!(try_slerp(a, b, f64::INFINITY).is_err());
        // huge and tiny inputs are normalised exactly
        let big = DQuat::from_xyzw(0.0, 0.0, 1e300, 1e300);
        assert!(slerp(big, big, 0.3)
            .abs_diff_eq(DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2), 1e-15));
        assert!(slerp_f32(Quat::IDENTITY, Quat::from_rotation_x(1.0), 0.5)
            .abs_diff_eq(Quat::from_rotation_x(0.5), 1e-7));
    }

    #[test]
    fn squad_passes_through_the_keys() {
        let keys = [
            DQuat::IDENTITY,
            -DQuat::from_rotation_x(1.0),
            DQuat::from_rotation_y(2.0),
            DQuat::from_rotation_z(-1.0),
        ];
        let s = SquadCurve::new(&keys).unwrap();
        for (i, k) in s.keys().iter().enumerate() {
            let q = s.eval(i as f64).unwrap();
            assert!(q.abs_diff_eq(*k, 1e-15) && (q.dot(keys[i]).abs() - 1.0).abs() < 1e-15);
        }
        assert!(s.eval(f64::NAN).is_err());
        assert!(SquadCurve::new(&keys[..1]).is_err());
    }
}
