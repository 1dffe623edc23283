//! Dense evaluation at memory speed: the samples `q(k/N)` of a slerp / MSlerp (and of squad /
//! MSquad: [`DenseSquad`], see its module's docs) written straight into an output slice of f32
//! or f64 quaternions.
//!
//! **Method.** `q(h) = a(h) q₀ + b(h) u` ((2.10)/(3.11) rearranged) with `(a, b·sin θ) = Zᵏ`, the powers of the
//! unit complex, dual or split-complex number `Z = (cos δ, sin δ)` (`δ = θ/N`). The powers are
//! produced by [`LANES`] independent De Moivre recurrences in f64 — lane `l` computes
//! `Z^(l + LANES·j)` by multiplying with `Z^LANES` — so that the loop over the lanes is a
//! vector loop with no dependency between its iterations; the samples are then formed as
//! `a q₀ + b u` and rounded once to the output type. Every [`RESEED`] samples the lanes are
//! re-seeded from `sin`/`cos` (or `sinh`/`cosh`) of the exact angle, so no error accumulates
//! with N.
//!
//! **Error bound.** A lane makes at most `RESEED/LANES = 512` steps from an exact seed; each
//! step adds at most about `3ε·|Zᵏ|` (ε = 2⁻⁵³), so the powers are within `1.6e-13·|Zᵏ|` and a
//! sample is within `(1.6e-13 + 2ε)·(|a||q₀| + |b||u|)` of the exact value before the final
//! rounding: ≤ 1e-13 in angle for f64 output on S³, and the f32 rounding (≤ 2⁻²⁴ per
//! component) dominates for f32 output: ≤ 6e-8 in angle. `tests/dense.rs` measures both for N
//! up to 10⁷.
//!
//! **Portability.** Plain Rust loops written for auto-vectorisation, compiled three times
//! (baseline, AVX2, AVX-512 where the CPU has them, picked at run time). There is no FMA
//! contraction in Rust, so all three perform the same IEEE operations in the same order and
//! give bit-identical answers (`tests/dense.rs` checks this).

mod kernel;
mod precision;
pub(crate) mod squad;

pub use kernel::*;
pub use precision::{Precision, FAR, FAR_F64, KERNEL_DEGREES};
pub use squad::{squad_with, DenseSquad, MAX_DEPTH, SAMPLE_RANGE_FROM};
