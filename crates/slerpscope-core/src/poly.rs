//! The polynomial coefficients of the elementary functions that are evaluated without libm:
//! the branch-free f64 kernels of squad's outer slerp (`dense`, feature `simd`), and the f32
//! compute shader `shaders/eval.wgsl` with its CPU mirror in the renderer.
//!
//! Every table is a Taylor series, constant term first, for Horner's scheme in `z = x²`
//! (in `x` for [`EXP`]): `p(z) = c₀ + z(c₁ + z(c₂ + …))`. A kernel uses a prefix of a table,
//! as many terms as its interval and precision need; the shader writes the same numbers as
//! literals (the renderer's tests check each of them against these, rounded to f32).
//!
//! The errors quoted are measured on a grid of 2·10⁵ points of the interval against libm in
//! f64: for a kernel in f64 the polynomial alone, evaluated in f64 (so they include its
//! rounding); for the shader the f32 evaluation of the f32-rounded coefficients.

/// `atan w = w·p(w²)`, `p(z) = Σ (−1)ᵏ zᵏ/(2k+1)`, `k = 0..11`.
///
/// - f64 (`dense::atan_unit`): all 12 terms on `|w| ≤ tan(π/16)`
///   (after the reduction `π/4 + atan((t−1)/(t+1))` and one halving), error ≤ 3e-17.
/// - f32 (the shader's `atan_unit`): the first 10 terms on `|w| ≤ tan(π/8)`, truncation
///   ≤ 4e-10, error of the f32 evaluation ≤ 3e-8.
pub const ATAN: [f64; 12] = [
    1.0,
    -1.0 / 3.0,
    1.0 / 5.0,
    -1.0 / 7.0,
    1.0 / 9.0,
    -1.0 / 11.0,
    1.0 / 13.0,
    -1.0 / 15.0,
    1.0 / 17.0,
    -1.0 / 19.0,
    1.0 / 21.0,
    -1.0 / 23.0,
];

/// `atanh s = s·p(s²)`, `p(z) = Σ zᵏ/(2k+1)`, `k = 0..8`: the shader's `log1p_pos` takes
/// `ln(1 + y) = 2 atanh(y/(2+y))` (`|s| ≤ 1/3`) or, for `y ≥ 1`, `e ln 2 + 2 atanh((m−1)/(m+1))`
/// with the mantissa `m ∈ [√2/2, √2]` (`|s| ≤ 0.172`). Truncation of `2 atanh` ≤ 1.1e-10 on
/// `|s| ≤ 1/3`; error of the f32 evaluation ≤ 7e-8.
pub const ATANH: [f64; 9] = [
    1.0,
    1.0 / 3.0,
    1.0 / 5.0,
    1.0 / 7.0,
    1.0 / 9.0,
    1.0 / 11.0,
    1.0 / 13.0,
    1.0 / 15.0,
    1.0 / 17.0,
];

/// `cos x = p(x²)`, `p(z) = Σ (−1)ᵏ zᵏ/(2k)!`, `k = 0..9`.
///
/// - f64 (`dense::cos_sin`): all 10 terms on `|x| ≤ π/4` (after the
///   quarter turn), error ≤ 1.2e-16.
/// - f32 (the shader's `cos_sin_poly`): the first 9 terms on `|x| ≤ π/2`, truncation
///   ≤ 6e-13, error of the f32 evaluation ≤ 1.2e-7.
pub const COS: [f64; 10] = [
    1.0,
    -0.5,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40320.0,
    -1.0 / 3628800.0,
    1.0 / 479001600.0,
    -1.0 / 87178291200.0,
    1.0 / 20922789888000.0,
    -1.0 / 6402373705728000.0,
];

/// `sin x = x·p(x²)`, `p(z) = Σ (−1)ᵏ zᵏ/(2k+1)!`, `k = 0..9`, on the intervals of [`COS`]:
/// f64 error ≤ 1.2e-16 (10 terms, `|x| ≤ π/4`); f32: truncation ≤ 5e-14 (9 terms,
/// `|x| ≤ π/2`), error of the f32 evaluation ≤ 1.7e-7.
pub const SIN: [f64; 10] = [
    1.0,
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362880.0,
    -1.0 / 39916800.0,
    1.0 / 6227020800.0,
    -1.0 / 1307674368000.0,
    1.0 / 355687428096000.0,
    -1.0 / 121645100408832000.0,
];

/// `cosh x = p(x²)`, `p(z) = Σ zᵏ/(2k)!`, `k = 0..6`: the shader's `cosh_sinh` on `|x| < 1/2`
/// (beyond, from [`EXP`]); relative truncation ≤ 8e-16.
pub const COSH: [f64; 7] = [
    1.0,
    1.0 / 2.0,
    1.0 / 24.0,
    1.0 / 720.0,
    1.0 / 40320.0,
    1.0 / 3628800.0,
    1.0 / 479001600.0,
];

/// `sinh x = x·p(x²)`, `p(z) = Σ zᵏ/(2k+1)!`, `k = 0..6`, on `|x| < 1/2` as [`COSH`];
/// relative truncation ≤ 5e-16.
pub const SINH: [f64; 7] = [
    1.0,
    1.0 / 6.0,
    1.0 / 120.0,
    1.0 / 5040.0,
    1.0 / 362880.0,
    1.0 / 39916800.0,
    1.0 / 6227020800.0,
];

/// `eʳ = p(r)`, `p(r) = Σ rᵏ/k!`, `k = 0..10`: the shader's `exp_poly` after `x = k ln 2 + r`,
/// `|r| ≤ ln 2 / 2`; relative truncation ≤ 3e-13, error of the f32 evaluation ≤ 8e-8
/// (relative).
pub const EXP: [f64; 11] = [
    1.0,
    1.0,
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40320.0,
    1.0 / 362880.0,
    1.0 / 3628800.0,
];

#[cfg(test)]
mod tests {
    use super::*;

    /// `1/n!` by the product, exact in f64 up to 22!.
    fn inv_factorial(n: u32) -> f64 {
        1.0 / (1..=n).map(f64::from).product::<f64>()
    }

    #[test]
    fn tables_are_the_taylor_series() {
        let sign = |k: usize| if k % 2 == 0 { 1.0 } else { -1.0 };
        for (k, &c) in ATAN.iter().enumerate() {
            assert_eq!(c, sign(k) / (2 * k + 1) as f64, "ATAN[{k}]");
        }
        for (k, &c) in ATANH.iter().enumerate() {
            assert_eq!(c, 1.0 / (2 * k + 1) as f64, "ATANH[{k}]");
        }
        for (k, &c) in COS.iter().enumerate() {
            assert_eq!(c, sign(k) * inv_factorial(2 * k as u32), "COS[{k}]");
        }
        for (k, &c) in SIN.iter().enumerate() {
            assert_eq!(c, sign(k) * inv_factorial(2 * k as u32 + 1), "SIN[{k}]");
        }
        for (k, &c) in COSH.iter().enumerate() {
            assert_eq!(c, inv_factorial(2 * k as u32), "COSH[{k}]");
        }
        for (k, &c) in SINH.iter().enumerate() {
            assert_eq!(c, inv_factorial(2 * k as u32 + 1), "SINH[{k}]");
        }
        for (k, &c) in EXP.iter().enumerate() {
            assert_eq!(c, inv_factorial(k as u32), "EXP[{k}]");
        }
    }
}
