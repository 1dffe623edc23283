//! Small numerical kernels shared by the algebras and the curves.
//!
//! The exponential of a pure (split) quaternion `V` depends only on the real number
//! `s = V²`: for Hamilton quaternions `s = −|V|²`, for split quaternions `s = ⟨V,V⟩_L`
//! of any sign. Writing the elliptic, parabolic and hyperbolic cases as functions of `s`
//! makes them one continuous formula (SPEC §2):
//!
//! `exp(V) = C(s) + V·S(s)`, with `C(s) = Σ sⁿ/(2n)!` and `S(s) = Σ sⁿ/(2n+1)!`,
//! i.e. `C = cos √−s, S = sin √−s / √−s` for `s < 0`, `C = cosh √s, S = sinh √s / √s`
//! for `s > 0`, and `C = S = 1` at `s = 0`.

/// Below this |s| the power series of [`cos_sq`] / [`sinc_sq`] are used (error < 1e-20).
const SERIES_LIMIT: f64 = 1e-4;

/// `C(s)`: `cos √−s` (s < 0), `cosh √s` (s > 0), continuous through `s = 0`.
#[inline]
pub fn cos_sq(s: f64) -> f64 {
    if s.abs() < SERIES_LIMIT {
        1.0 + s * (0.5 + s * (1.0 / 24.0 + s * (1.0 / 720.0)))
    } else if s < 0.0 {
        (-s).sqrt().cos()
    } else {
        s.sqrt().cosh()
    }
}

/// `S(s)`: `sin √−s / √−s` (s < 0), `sinh √s / √s` (s > 0), `1` at `s = 0`.
#[inline]
pub fn sinc_sq(s: f64) -> f64 {
    if s.abs() < SERIES_LIMIT {
        1.0 + s * (1.0 / 6.0 + s * (1.0 / 120.0 + s * (1.0 / 5040.0)))
    } else if s < 0.0 {
        let x = (-s).sqrt();
        x.sin() / x
    } else {
        let x = s.sqrt();
        x.sinh() / x
    }
}

/// `asinh x / x`, with value 1 at 0 (used by the hyperbolic logarithm).
#[inline]
pub fn asinhc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        let x2 = x * x;
        1.0 - x2 * (1.0 / 6.0 - x2 * (3.0 / 40.0))
    } else {
        x.asinh() / x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_match_closed_forms_at_the_switch() {
        for s in [-1.0001e-4f64, -0.9999e-4, 0.9999e-4, 1.0001e-4] {
            let x = s.abs().sqrt();
            let (c, sc) = if s < 0.0 {
                (x.cos(), x.sin() / x)
            } else {
                (x.cosh(), x.sinh() / x)
            };
            assert!((cos_sq(s) - c).abs() < 1e-16, "{s}");
            assert!((sinc_sq(s) - sc).abs() < 1e-16, "{s}");
        }
        assert_eq!(cos_sq(0.0), 1.0);
        assert_eq!(sinc_sq(0.0), 1.0);
        for x in [0.99e-4f64, 1.01e-4f64] {
            assert!((asinhc(x) - x.asinh() / x).abs() < 4e-16);
        }
    }
}
