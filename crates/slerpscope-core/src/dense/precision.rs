//! The output precision of the dense kernels ([`Precision`]) and the ranges the dense squad
//! fits hold in: what the slerp kernels' output types and the squad fits share.

/// The output precision a fit is made for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    /// f64 output: fit degree 24, tolerance `2e-14·max(1, |q|∞)`.
    F64,
    /// f32 output: fit degree 16, tolerance `2e-8·max(1, |q|∞)`.
    F32,
}

impl Precision {
    /// The degree `D` of each piece's interpolant (`D + 1` nodes); the polynomial evaluated
    /// per sample is its truncation to the least degree of [`KERNEL_DEGREES`] that keeps the
    /// dropped Chebyshev coefficients below `τ_fit·s/4`.
    #[must_use]
    pub const fn degree(self) -> usize {
        match self {
            Precision::F64 => 24,
            Precision::F32 => 16,
        }
    }

    /// The fit tolerance `τ_fit`, relative to `max(1, |q|∞)`.
    #[must_use]
    pub const fn tolerance(self) -> f64 {
        match self {
            Precision::F64 => 2e-14,
            Precision::F32 => 2e-8,
        }
    }

    /// On a Minkowski space, segments with a node beyond this `|q|∞` are evaluated exactly.
    ///
    /// For f64 the nodes' own rounding grows like `ε·|q|²` relative to `|q|`, as the scalar
    /// squad's does, and the two differ by that much: from `|q|∞ ≈ 8` (distance ≈ 2.8 from
    /// the origin) it is no longer far below `τ_fit`, and a fit that passed its check points
    /// was measured 1.05e-13 from the scalar squad between them (keys at distance 4.1). There
    /// the segment is evaluated exactly. f32 output has room to [`FAR`].
    #[must_use]
    pub const fn far(self) -> f64 {
        match self {
            Precision::F64 => FAR_F64,
            Precision::F32 => FAR,
        }
    }
}

/// The degrees of the per-sample kernels (one compiled loop each).
pub const KERNEL_DEGREES: [usize; 9] = [8, 10, 12, 14, 16, 18, 20, 22, 24];

/// On a Minkowski space, segments with a node beyond this `|q|∞` are evaluated exactly
/// (f32 output; for f64 see [`FAR_F64`]).
pub const FAR: f64 = 1e5;

/// [`FAR`] for f64 output ([`Precision::far`]).
pub const FAR_F64: f64 = 8.0;
