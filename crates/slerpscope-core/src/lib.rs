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
//! Everything is at the crate root (the modules are private), but for [`dense`], the
//! eight-lane kernels, and [`poly`], the tables of polynomial coefficients they share with the
//! renderer's compute shader. Rotations are glam's `DQuat` ([`slerp`], [`slerp_samples`] into a
//! slice, [`SquadCurve`]); the other spaces have point types of their own ([`SpherePoint`],
//! [`HyperbolicPoint`], [`DeSitterPoint`], [`UnitSplitQuaternion`], all [`SpacePoint`]s);
//! [`Point`] carries the space as a run-time value for front ends that read it from a flag.
//! Curves implement [`Curve`] (`eval(t)`, `start`, `end`, `segment_count`, `deriv`);
//! [`build_curve`] returns an [`AnyCurve`]. Errors are one [`Error`] whose variants carry the
//! values at fault.
//!
//! ```
//! use slerpscope_core::{build_curve, sample, Method, Point, SamplePlan, Space, Variant};
//! let keys = Point::parse_keys(Space::Sphere, &[vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 0.0]], false)?;
//! let curve = build_curve(Method::Slerp, &keys, Variant::default())?;
//! let (t, points) = sample(&curve, &SamplePlan::uniform(1, 4)?)?;
//! assert_eq!(t, [0.0, 0.25, 0.5, 0.75, 1.0]);
//! let mid = points[2];
//! assert!((mid[1] - mid[2]).abs() < 1e-15 && (mid[1] - 0.5f64.sqrt()).abs() < 1e-15);
//! # Ok::<(), slerpscope_core::Error>(())
//! ```

mod algebra;
mod any_curve;
mod arc;
mod bezier;
mod curve;
// The dense eight-lane kernels stay a module of their own: their names (`LANES`,
// `reference`, `slerp_into`, …) only make sense next to each other.
#[cfg(feature = "simd")]
pub mod dense;
mod error;
mod four;
mod lerp;
mod minkowski;
mod num;
mod piecewise;
mod points;
// The polynomial coefficients of the dense kernels and the compute shader: a namespace of
// tables, like `dense`.
pub mod poly;
mod quaternion;
mod request;
mod rotation;
mod sampling;
mod slerp;
mod space;
mod spline;
mod split;
mod squad;
mod squad_curve;
mod times;
mod velocity;

/// The `glam` (0.34) whose `DQuat` and `DVec3` this crate takes and returns: use
/// `slerpscope_core::glam::DQuat` to need no `glam` dependency of your own, or depend on the
/// same version of `glam`.
pub use glam;

pub use any_curve::{build_curve, build_curve_timed, AnyCurve, Method};
pub use arc::{Arc, ArcError, Power, Regime, ANTIPODAL_TOLERANCE};
pub use bezier::{Bezier, Chart, Spline};
pub use curve::Curve;
pub use error::{fmt_num, Advice, AlgebraError, ChartError, Error, Result};
pub use lerp::{Lerp, LERP_TOLERANCE};
pub use minkowski::{lorentz_cross, lorentz_dot, Character};
pub use piecewise::PiecewiseSlerp;
pub use points::{DeSitterPoint, HyperbolicPoint, SpacePoint, SpherePoint, UnitSplitQuaternion};
pub use quaternion::Quaternion;
pub use request::{BuiltRequest, CurveRequest};
pub use rotation::{slerp, slerp_f32, slerp_samples, slerp_variant, try_slerp, SquadCurve};
pub use sampling::{check_samples, sample, sample_at, sample_chunked, SamplePlan, MAX_SAMPLES};
pub use slerp::{eval_arc, sample_arc, Variant};
pub(crate) use space::format_coords;
pub use space::{Coords, KeyProblem, Point, SampleProblem, Space, KEY_TOLERANCE, MINKOWSKI_LIMIT};
pub use spline::KeySpline;
pub use split::{Polar, SplitQuaternion};
pub use squad::{inner_quadrangle_points, inner_quadrangle_points_timed, Squad};
pub use times::{KeyTimes, TimesError};
pub use velocity::{angular_velocity, Metric};

/// The crate README's example, compiled and run as a doctest so that it cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
