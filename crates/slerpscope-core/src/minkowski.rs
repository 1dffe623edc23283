//! Minkowski 3-space E₁³: the pure split quaternions `x i + y j + z k` with the Lorentz form
//! `⟨u,v⟩_L = −u_x v_x + u_y v_y + u_z v_z`. **The first coordinate (x, the i-axis) is
//! timelike**, as the split-quaternion product (1.1.15) needs (thesis Tanım 1.1.1 writes the
//! third one; the split-quaternion chapters use the first).

use glam::DVec3;

/// The Lorentz inner product `⟨u,v⟩_L = −u_x v_x + u_y v_y + u_z v_z`.
#[inline]
#[must_use]
pub fn lorentz_dot(u: DVec3, v: DVec3) -> f64 {
    -u.x * v.x + u.y * v.y + u.z * v.z
}

/// The Lorentzian cross product
/// `u ∧_L v = (−(u_y v_z − u_z v_y), u_z v_x − u_x v_z, u_x v_y − u_y v_x)`,
/// the vector part of the split-quaternion product of two pure split quaternions (1.1.15).
/// It is Lorentz-orthogonal to both factors.
#[inline]
#[must_use]
pub fn lorentz_cross(u: DVec3, v: DVec3) -> DVec3 {
    DVec3::new(
        -(u.y * v.z - u.z * v.y),
        u.z * v.x - u.x * v.z,
        u.x * v.y - u.y * v.x,
    )
}

/// Causal character of a vector (or of a split quaternion by the sign of its norm, 1.1.20).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Character {
    /// `⟨v,v⟩_L < 0` (for a split quaternion: `N > 0`).
    Timelike,
    /// `⟨v,v⟩_L > 0` (for a split quaternion: `N < 0`).
    Spacelike,
    /// `⟨v,v⟩_L = 0` (within the tolerance asked for).
    Lightlike,
}

impl Character {
    /// Classify a vector of E₁³. `rel_tol` is relative to `|v|²` (Euclidean): a vector with
    /// `|⟨v,v⟩_L| ≤ rel_tol·|v|²` is lightlike. The zero vector is lightlike.
    #[must_use]
    pub fn of_vector(v: DVec3, rel_tol: f64) -> Character {
        let q = lorentz_dot(v, v);
        if q.abs() <= rel_tol * v.length_squared() {
            Character::Lightlike
        } else if q < 0.0 {
            Character::Timelike
        } else {
            Character::Spacelike
        }
    }

    /// The name used in messages: `timelike`, `spacelike`, `lightlike`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Character::Timelike => "timelike",
            Character::Spacelike => "spacelike",
            Character::Lightlike => "lightlike",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cross_is_lorentz_orthogonal() {
        let u = DVec3::new(0.3, -1.2, 0.7);
        let v = DVec3::new(2.0, 0.1, -0.4);
        let w = lorentz_cross(u, v);
        assert!(lorentz_dot(w, u).abs() < 1e-15);
        assert!(lorentz_dot(w, v).abs() < 1e-15);
    }

    #[test]
    fn basis_products() {
        // i ∧ j = k, j ∧ k = −i, k ∧ i = j (with the erratum of Tanım 1.1.14).
        let (i, j, k) = (DVec3::X, DVec3::Y, DVec3::Z);
        assert_eq!(lorentz_cross(i, j), k);
        assert_eq!(lorentz_cross(j, k), -i);
        assert_eq!(lorentz_cross(k, i), j);
        assert_eq!(Character::of_vector(i, 0.0), Character::Timelike);
        assert_eq!(Character::of_vector(j, 0.0), Character::Spacelike);
        assert_eq!(
            Character::of_vector(DVec3::new(1.0, 1.0, 0.0), 0.0),
            Character::Lightlike
        );
    }
}
