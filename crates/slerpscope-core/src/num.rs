//! Small numerical kernels shared by the algebras and the curves.
//!
//! The exponential of a pure (split) quaternion `V` depends only on the real number
//! `s = V²`: for Hamilton quaternions `s = −|V|²`, for split quaternions `s = ⟨V,V⟩_L`
//! of any sign. Writing the elliptic, parabolic and hyperbolic cases as functions of `s`
//! makes them one continuous formula:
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

/// Veltkamp's split of `a` into two halves of 26 bits each (`a = hi + lo` exactly).
/// Valid while `|a| < 2^995`.
#[inline]
fn split(a: f64) -> (f64, f64) {
    let c = 134_217_729.0 * a; // 2^27 + 1
    let hi = c - (c - a);
    (hi, a - hi)
}

/// `a·b = p + e` exactly, with `p` the rounded product (Dekker's TwoProduct, no FMA needed).
/// Valid while no partial product overflows or underflows (`|a|, |b| < 2^995`).
#[inline]
pub fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

/// `a + b = s + e` exactly, with `s` the rounded sum (Knuth's TwoSum).
#[inline]
pub fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `Σ aᵢ bᵢ` as an unevaluated sum `hi + lo`, computed as if in twice the working precision
/// (Ogita, Rump and Oishi's Dot2, 2005): the error of `hi + lo` is at most about
/// `ε² Σ|aᵢ bᵢ|` plus the rounding of the result. This is what keeps the forms of the
/// indefinite spaces exact enough far from the origin, where `⟨p,q⟩` is a small difference of
/// huge products.
#[inline]
pub fn dot2(pairs: &[(f64, f64)]) -> (f64, f64) {
    let mut s = 0.0;
    let mut c = 0.0;
    for &(a, b) in pairs {
        let (p, e) = two_prod(a, b);
        let (t, f) = two_sum(s, p);
        s = t;
        c += f + e;
    }
    two_sum(s, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dot2_is_exact_where_the_plain_sum_cancels() {
        // (1e8+1)² − (1e8)² − 2e8 = 1, with products near 1e16 where f64 spacing is 2.
        let a = 1e8 + 1.0;
        let (hi, lo) = dot2(&[(a, a), (-1e8, 1e8), (-2e8, 1.0)]);
        assert_eq!(hi + lo, 1.0);
        let (p, e) = two_prod(0.1, 0.3);
        assert_eq!(p, 0.1 * 0.3);
        assert!(e != 0.0 && e.abs() < 1e-17);
        assert_eq!(two_sum(1e16, 1.0), (1e16, 1.0));
    }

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
