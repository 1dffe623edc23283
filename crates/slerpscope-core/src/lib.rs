//! # slerpscope-core
//!
//! The mathematics of slerpscope: interpolation curves of rotations — slerp and squad on unit
//! quaternions and the sphere, and their Minkowski-space counterparts MSlerp and MSquad on
//! split quaternions, the hyperbolic sphere H₀² and the Lorentzian (de Sitter) sphere S₁² —
//! after the thesis "Kuaterniyonlar ve İnterpolasyonlar" (Ankara University, 2013). Equation
//! numbers such as (2.18) are the thesis's.
//!
//! This crate depends on `glam` and `thiserror` (and, with the default feature `simd`, on
//! `wide` for the dense kernels); it knows nothing of GPUs, files, flags or windows. The
//! renderer and the command line are built on top of it in the `slerpscope` crate.
//!
//! ```
//! use slerpscope_core::{build_curve, sample, Method, Point, SamplePlan, Space, Variant};
//! let keys = Point::parse_keys(Space::Sphere, &[vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 0.0]], false)?;
//! let curve = build_curve(Method::Slerp, &keys, Variant::default())?;
//! let (t, points) = sample(curve.as_ref(), &SamplePlan::uniform(1, 4)?)?;
//! assert_eq!(t, [0.0, 0.25, 0.5, 0.75, 1.0]);
//! let mid = points[2];
//! assert!((mid[1] - mid[2]).abs() < 1e-15 && (mid[1] - 0.5f64.sqrt()).abs() < 1e-15);
//! # Ok::<(), slerpscope_core::Error>(())
//! ```

pub mod algebra;
pub mod arc;
pub mod bezier;
pub mod curve;
#[cfg(feature = "simd")]
pub mod dense;
pub mod error;
pub mod minkowski;
mod num;
pub mod quaternion;
mod request;
pub mod rotation;
pub mod slerp;
pub mod space;
pub mod split;
pub mod squad;
pub mod velocity;

pub use arc::{Arc, Regime};
pub use bezier::{Bezier, Chart, Spline};
pub use curve::{build_curve, key_lengths, sample, Curve, Method, PiecewiseSlerp, SamplePlan};
pub use error::{fmt_num, Error, Result};
pub use quaternion::Quaternion;
pub use request::{BuiltRequest, CurveRequest};
pub use slerp::Variant;
pub use space::{Coords, Point, Space};
pub use split::SplitQuaternion;
pub use squad::Squad;
pub use velocity::{angular_velocity, Metric};
