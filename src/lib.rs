//! # slerpscope
//!
//! Interpolation curves of rotations — slerp and squad on unit quaternions and the sphere,
//! and their Minkowski-space counterparts MSlerp and MSquad on split quaternions, the
//! hyperbolic sphere H₀² and the Lorentzian (de Sitter) sphere S₁² — after the thesis
//! "Kuaterniyonlar ve İnterpolasyonlar" (Ankara University, 2013). Equation numbers such as
//! (2.18) are the thesis's.
//!
//! The mathematics lives in the crate `slerpscope-core` (`crates/slerpscope-core`), which
//! knows nothing of GPUs, files or flags; it is re-exported here whole, so that
//! `slerpscope::Point` names the same item as
//! `slerpscope_core::Point`. The renderer is the crate `slerpscope-render`
//! (`crates/slerpscope-render`, feature `render`), re-exported as [`render`]. This crate is the
//! application on top: the thesis's figures ([`figures`], the data `slerpscope figures`
//! renders), the viewer (feature `window` for a native window, `web` for the web page), the files a run writes ([`outfile`],
//! `export`), what it reads from the environment (`env`), the words of its error messages
//! ([`words`], shared by the command line and the Python package) and the command line.
//!
//! ```
//! use slerpscope::{build_curve, sample, Method, Point, SamplePlan, Space, Variant};
//! let keys = Point::parse_keys(Space::Sphere, &[vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 0.0]], false)?;
//! let curve = build_curve(Method::Slerp, &keys, Variant::default())?;
//! let (t, points) = sample(&curve, &SamplePlan::uniform(1, 4)?)?;
//! assert_eq!(t, [0.0, 0.25, 0.5, 0.75, 1.0]);
//! # Ok::<(), slerpscope::Error>(())
//! ```

pub use slerpscope_core::*;

#[cfg(not(target_arch = "wasm32"))]
pub mod outfile;
pub mod words;

#[cfg(not(target_arch = "wasm32"))]
pub mod env;
#[cfg(feature = "render")]
pub mod export;
#[cfg(feature = "render")]
pub mod figures;

#[cfg(any(feature = "render", feature = "viewer"))]
pub use slerpscope_render as render;
#[cfg(feature = "viewer")]
pub mod view;

/// README's Rust example, compiled and run as a doctest so that it cannot go stale.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
