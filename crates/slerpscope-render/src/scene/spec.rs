//! The scene file's model: the TOML tables as serde structs, every word of the file as a typed
//! enum (`kind = "light-cone"` is [`SurfaceKind::LightCone`]).
//!
//! A word that is not one of its enum's names is refused while the file is parsed, with the
//! line and column of the value and the names that were expected:
//! `line 7, column 9: 'dotted' is not a style; expected tube or line`.

use serde::{Deserialize, Deserializer};
use slerpscope_core::{CurveRequest, KeyTimes, Method, Space, Variant};
use std::fmt;
use std::str::FromStr;

/// A word of the scene file that is not one of its enum's names.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("'{value}' is not a {what}; expected {expected}")]
pub struct UnknownWord {
    /// The word as written.
    pub value: String,
    /// What the word names (`style`, `surface`, …).
    pub what: &'static str,
    /// The names it may take, in words.
    pub expected: &'static str,
}

/// An enum of the scene file's words, each variant with its one name; deserialised from its
/// name (`'{value}' is not a {what}; expected {names}` otherwise).
macro_rules! words {
    ($(#[$m:meta])* $name:ident, $what:literal, $expected:literal,
     { $($(#[$vm:meta])* $var:ident = $s:literal),+ $(,)? }) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Deserialize)]
        #[serde(try_from = "String")]
        pub enum $name {
            $($(#[$vm])* $var),+
        }

        impl $name {
            /// Every variant, in the order of the file's documentation.
            pub const ALL: &'static [$name] = &[$($name::$var),+];

            /// The name of the variant in a scene file.
            pub fn name(self) -> &'static str {
                match self {
                    $($name::$var => $s),+
                }
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }

        impl FromStr for $name {
            type Err = UnknownWord;

            fn from_str(s: &str) -> Result<Self, UnknownWord> {
                Self::ALL
                    .iter()
                    .copied()
                    .find(|v| v.name() == s)
                    .ok_or_else(|| UnknownWord {
                        value: s.to_string(),
                        what: $what,
                        expected: $expected,
                    })
            }
        }

        impl TryFrom<String> for $name {
            type Error = UnknownWord;

            fn try_from(s: String) -> Result<Self, UnknownWord> {
                s.parse()
            }
        }
    };
}

words!(
    /// A surface of the scene.
    SurfaceKind, "surface", "sphere, hyperbolic, lorentzian, light-cone or plane", {
        /// The unit sphere S², x² + y² + z² = 1.
        Sphere = "sphere",
        /// The hyperbolic sphere H₀², −x² + y² + z² = −1, x > 0 (and its lower sheet).
        Hyperbolic = "hyperbolic",
        /// De Sitter space S₁², −x² + y² + z² = 1.
        Lorentzian = "lorentzian",
        /// The light cone −x² + y² + z² = 0.
        LightCone = "light-cone",
        /// A square of a plane with a grid.
        Plane = "plane",
    }
);

impl SurfaceKind {
    /// The surface the points of `space` are drawn on: the sphere for S³ and S² (the groups
    /// by their traces), H₀² for the split quaternions and H₀², the de Sitter sphere for S₁².
    #[must_use]
    pub fn of(space: Space) -> SurfaceKind {
        match space {
            Space::Quaternion | Space::Sphere => SurfaceKind::Sphere,
            Space::Split | Space::Hyperbolic => SurfaceKind::Hyperbolic,
            Space::Lorentzian => SurfaceKind::Lorentzian,
        }
    }
}

words!(
    /// How a curve or polyline is drawn.
    Style, "style", "tube or line", {
        /// A lit tube (the default).
        Tube = "tube",
        /// A thin line.
        Line = "line",
    }
);

words!(
    /// What colours a curve along its length.
    ColorBy, "colouring", "none, velocity or segment", {
        /// One colour (the default).
        None = "none",
        /// The angular velocity V(q_i) on the viridis scale.
        Velocity = "velocity",
        /// One palette colour per segment.
        Segment = "segment",
    }
);

words!(
    /// Where the points of a curve are drawn.
    View, "view", "trace or stereographic", {
        /// Points of the surfaces as they are; rotations as the trace q v q⁻¹ of a reference
        /// point v (the default).
        Trace = "trace",
        /// Quaternions stereographically, S³ → R³ from −1.
        Stereographic = "stereographic",
    }
);

words!(
    /// The camera's projection.
    ProjectionKind, "projection", "perspective or orthographic", {
        /// Perspective with a vertical field of view (the default).
        Perspective = "perspective",
        /// Orthographic with a visible height.
        Orthographic = "orthographic",
    }
);

words!(
    /// The distance between consecutive samples of a velocity plot.
    Metric, "metric", "minkowski, euclidean or intrinsic", {
        /// The space's own norm of the chord, `√|⟨Δ,Δ⟩|`, as the thesis (the default on the
        /// Minkowski spaces; on S³ and S² the Euclidean norm).
        Minkowski = "minkowski",
        /// The Euclidean coordinate norm (the default on S³ and S²).
        Euclidean = "euclidean",
        /// The geodesic angle or rapidity.
        Intrinsic = "intrinsic",
    }
);

impl From<Metric> for slerpscope_core::Metric {
    fn from(m: Metric) -> Self {
        match m {
            Metric::Minkowski => slerpscope_core::Metric::Minkowski,
            Metric::Euclidean => slerpscope_core::Metric::Euclidean,
            Metric::Intrinsic => slerpscope_core::Metric::Intrinsic,
        }
    }
}

words!(
    /// The model turned along a curve.
    ModelKind, "model", "airplane, triad or obj", {
        /// The built-in airplane (the default).
        Airplane = "airplane",
        /// Three arrows along the body axes.
        Triad = "triad",
        /// A Wavefront OBJ file named by `path`.
        Obj = "obj",
    }
);

words!(
    /// Where a scene's curves are evaluated.
    Backend, "backend", "cpu or gpu", {
        /// On the CPU, in f64 (the default).
        Cpu = "cpu",
        /// In the compute shader, drawn from its output buffer with no read-back.
        Gpu = "gpu",
    }
);

/// A core word (`Space`, `Method`, `Variant`) from its name, the core's message otherwise.
fn core_word<'de, D, T>(d: D) -> Result<T, D::Error>
where
    D: Deserializer<'de>,
    T: FromStr,
    T::Err: fmt::Display,
{
    let s = String::deserialize(d)?;
    s.parse().map_err(serde::de::Error::custom)
}

fn core_word_opt<'de, D, T>(d: D) -> Result<Option<T>, D::Error>
where
    D: Deserializer<'de>,
    T: FromStr,
    T::Err: fmt::Display,
{
    core_word(d).map(Some)
}

/// `times = [T0, T1, …]`: the core's [`KeyTimes`], checked as they are read (finite,
/// strictly increasing); one per key is checked when the curve is built.
fn key_times_opt<'de, D>(d: D) -> Result<Option<KeyTimes>, D::Error>
where
    D: Deserializer<'de>,
{
    let v = Vec::<f64>::deserialize(d)?;
    KeyTimes::new(v).map(Some).map_err(serde::de::Error::custom)
}

/// A fixed-length array of the file (`eye = [x, y, z]`) read from exactly `N` values: serde's
/// own arrays read the first `N` and drop the rest, so `at = [0, 0, 1, 99]` would draw
/// (0, 0, 1). Too few or too many values are the same error, with the file's line and column:
/// `invalid length 4, expected an array of length 3`.
struct Exact<T, const N: usize>([T; N]);

impl<'de, T: Deserialize<'de>, const N: usize> Deserialize<'de> for Exact<T, N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Values<T, const N: usize>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>, const N: usize> serde::de::Visitor<'de> for Values<T, N> {
            type Value = [T; N];

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "an array of length {N}")
            }

            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<[T; N], A::Error> {
                let mut got = Vec::with_capacity(N);
                while let Some(x) = seq.next_element::<T>()? {
                    got.push(x);
                    if got.len() > N {
                        // count the rest without keeping it
                        let mut len = got.len();
                        while seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
                            len += 1;
                        }
                        return Err(serde::de::Error::invalid_length(len, &self));
                    }
                }
                got.try_into()
                    .map_err(|v: Vec<T>| serde::de::Error::invalid_length(v.len(), &self))
            }
        }
        d.deserialize_seq(Values::<T, N>(std::marker::PhantomData))
            .map(Exact)
    }
}

/// `[T; N]` of exactly `N` values ([`Exact`]).
fn exact<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
    d: D,
) -> Result<[T; N], D::Error> {
    Exact::deserialize(d).map(|e| e.0)
}

/// An optional `[T; N]` of exactly `N` values ([`Exact`]).
fn exact_opt<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
    d: D,
) -> Result<Option<[T; N]>, D::Error> {
    exact(d).map(Some)
}

/// A list of `[T; N]`, each of exactly `N` values ([`Exact`]).
fn exact_vec<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
    d: D,
) -> Result<Vec<[T; N]>, D::Error> {
    Vec::<Exact<T, N>>::deserialize(d).map(|v| v.into_iter().map(|e| e.0).collect())
}

/// A scene as written in TOML.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    pub title: Option<String>,
    #[serde(default, deserialize_with = "exact_opt")]
    pub size: Option<[u32; 2]>,
    pub background: Option<String>,
    pub camera: Option<CameraSpec>,
    #[serde(default)]
    pub surface: Vec<SurfaceSpec>,
    #[serde(default)]
    pub curve: Vec<CurveSpec>,
    #[serde(default)]
    pub polyline: Vec<PolylineSpec>,
    #[serde(default)]
    pub point: Vec<PointSpec>,
    #[serde(default)]
    pub arrow: Vec<ArrowSpec>,
    pub model: Option<ModelSpec>,
    pub axes: Option<AxesSpec>,
    /// Show a legend of the labelled curves (default true when any curve has a label).
    pub legend: Option<bool>,
    /// Up to three lights (default: a key, a fill and a rim light fixed to the camera).
    #[serde(default)]
    pub light: Vec<LightSpec>,
    /// A plot of the angular velocity of a curve under the picture, in the same PNG.
    pub plot: Option<PlotSpec>,
    /// Where the curves are evaluated: the compute shader (curves coloured by velocity or
    /// segment stay on the CPU) or the CPU (default).
    pub backend: Option<Backend>,
}

/// `[camera]`: left out, the camera is fitted to the scene.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSpec {
    #[serde(default, deserialize_with = "exact_opt")]
    pub eye: Option<[f64; 3]>,
    /// Instead of `eye`: the direction from the target towards the eye; the distance is
    /// fitted to the scene.
    #[serde(default, deserialize_with = "exact_opt")]
    pub direction: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "exact_opt")]
    pub target: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "exact_opt")]
    pub up: Option<[f64; 3]>,
    /// Vertical field of view, degrees (perspective).
    pub fov: Option<f32>,
    /// `perspective` (default) or `orthographic`.
    pub projection: Option<ProjectionKind>,
    /// Visible height (orthographic).
    pub height: Option<f32>,
}

/// `[[surface]]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceSpec {
    pub kind: SurfaceKind,
    pub color: Option<String>,
    pub opacity: Option<f32>,
    pub grid: Option<bool>,
    pub grid_color: Option<String>,
    /// Truncation `|x| ≤ height` of the hyperboloids and the cone (default 3 / 2 / 2).
    pub height: Option<f64>,
    /// Also draw the lower sheet of the two-sheeted hyperboloid.
    pub lower_sheet: Option<bool>,
    /// Plane: centre, two spanning directions, half-width, grid step.
    #[serde(default, deserialize_with = "exact_opt")]
    pub center: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "exact_opt")]
    pub u: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "exact_opt")]
    pub v: Option<[f64; 3]>,
    pub half: Option<f64>,
    pub step: Option<f64>,
}

impl SurfaceSpec {
    /// A surface of `kind` with every other key left out.
    #[must_use]
    pub fn new(kind: SurfaceKind) -> Self {
        Self {
            kind,
            color: None,
            opacity: None,
            grid: None,
            grid_color: None,
            height: None,
            lower_sheet: None,
            center: None,
            u: None,
            v: None,
            half: None,
            step: None,
        }
    }
}

/// `[[curve]]`: a [`CurveRequest`] and how it is drawn.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurveSpec {
    #[serde(deserialize_with = "core_word")]
    pub space: Space,
    #[serde(deserialize_with = "core_word")]
    pub method: Method,
    #[serde(default, deserialize_with = "core_word_opt")]
    pub variant: Option<Variant>,
    pub keys: Vec<Vec<f64>>,
    /// Key times, one per key (default `0, 1, …, K−1`).
    #[serde(default, deserialize_with = "key_times_opt")]
    pub times: Option<KeyTimes>,
    /// Samples per segment (default [`CurveRequest::DEFAULT_SAMPLES`]).
    pub samples: Option<usize>,
    pub reparam: Option<bool>,
    pub normalize: Option<bool>,
    pub color: Option<String>,
    /// `none` (default), `velocity` or `segment`.
    pub color_by: Option<ColorBy>,
    pub radius: Option<f32>,
    /// `tube` (default) or `line`.
    pub style: Option<Style>,
    pub label: Option<String>,
    pub show_keys: Option<bool>,
    pub key_color: Option<String>,
    pub key_radius: Option<f32>,
    /// Label the keys q₀, q₁, … (default true when keys are shown).
    pub key_labels: Option<bool>,
    /// Mark every sample with a dot.
    pub show_samples: Option<bool>,
    pub sample_color: Option<String>,
    /// Squad: the inner quadrangle points s_i and the curve through them.
    pub show_inner: Option<bool>,
    /// Draw the curve only (no keys): for overlays of the same keys.
    pub hide_curve: Option<bool>,
    /// Group spaces: the reference point whose trace q(t) v q(t)⁻¹ is drawn (default
    /// (0,0,1) on S³, (1,0,0) on the split quaternions).
    #[serde(default, deserialize_with = "exact_opt")]
    pub reference: Option<[f64; 3]>,
    /// `trace` (default) or, for quaternions, `stereographic` (S³ → R³ from −1).
    pub view: Option<View>,
    /// Draw the curve only up to this global parameter t.
    pub upto: Option<f64>,
}

impl CurveSpec {
    /// A curve of `req` drawn with the defaults.
    #[must_use]
    pub fn new(req: CurveRequest) -> Self {
        Self {
            space: req.space,
            method: req.method,
            variant: Some(req.variant),
            keys: req.keys,
            times: req.times,
            samples: Some(req.samples),
            reparam: Some(req.reparam),
            normalize: Some(req.normalize),
            color: None,
            color_by: None,
            radius: None,
            style: None,
            label: None,
            show_keys: None,
            key_color: None,
            key_radius: None,
            key_labels: None,
            show_samples: None,
            sample_color: None,
            show_inner: None,
            hide_curve: None,
            reference: None,
            view: None,
            upto: None,
        }
    }

    /// The samples per segment: the file's, else [`CurveRequest::DEFAULT_SAMPLES`].
    #[must_use]
    pub fn samples(&self) -> usize {
        self.samples.unwrap_or(CurveRequest::DEFAULT_SAMPLES)
    }

    /// The curve this table asks for, with the shared defaults for what it leaves out.
    #[must_use]
    pub fn request(&self) -> CurveRequest {
        CurveRequest {
            space: self.space,
            method: self.method,
            variant: self.variant.unwrap_or_default(),
            keys: self.keys.clone(),
            samples: self.samples(),
            reparam: self.reparam.unwrap_or(false),
            normalize: self.normalize.unwrap_or(false),
            times: self.times.clone(),
        }
    }
}

/// `[[polyline]]`: straight segments through points.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolylineSpec {
    #[serde(deserialize_with = "exact_vec")]
    pub points: Vec<[f64; 3]>,
    pub color: Option<String>,
    pub radius: Option<f32>,
    pub style: Option<Style>,
    pub label: Option<String>,
}

/// `[[point]]`: a ball.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointSpec {
    #[serde(deserialize_with = "exact")]
    pub at: [f64; 3],
    pub color: Option<String>,
    pub radius: Option<f32>,
    pub label: Option<String>,
}

/// `[[arrow]]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArrowSpec {
    #[serde(deserialize_with = "exact")]
    pub from: [f64; 3],
    #[serde(deserialize_with = "exact")]
    pub to: [f64; 3],
    pub color: Option<String>,
    pub radius: Option<f32>,
    pub label: Option<String>,
}

/// `[model]`: copies of a model turned (or carried) along a curve.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// `airplane` (default), `triad`, or `obj` with `path`.
    pub kind: Option<ModelKind>,
    pub path: Option<String>,
    /// Index of the curve (of space `quaternion` or `split`) whose rotations turn the model.
    pub curve: Option<usize>,
    /// Global parameters at which a copy is drawn (default: 5 evenly spaced).
    pub at: Option<Vec<f64>>,
    pub scale: Option<f64>,
    /// Draw the copies on the trace of the reference point (default) or all at `position`.
    #[serde(default, deserialize_with = "exact_opt")]
    pub position: Option<[f64; 3]>,
    /// Group curves: give the model its axes, reaching the unit quadric (x red, y green, z
    /// blue), and draw the trace of each axis' tip, R(q(t))·e_k — on the sphere for
    /// rotations; for split quaternions the Lorentz transformation's, the timelike axis on
    /// H₀², the spacelike ones on the de Sitter sphere S₁² (default false). With `position
    /// = [0, 0, 0]` this is the model turning at the centre of its sphere or hyperboloid.
    pub trace_axes: Option<bool>,
}

/// `[[light]]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightSpec {
    /// Direction towards the light, in world coordinates.
    #[serde(deserialize_with = "exact")]
    pub direction: [f64; 3],
    pub color: Option<String>,
    /// Default 0.8.
    pub intensity: Option<f32>,
}

/// `[plot]`: the angular velocity of a curve under the picture.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlotSpec {
    /// Which curve (default 0).
    pub curve: Option<usize>,
    /// Several curves in one plot, one series each (instead of `curve`).
    pub curves: Option<Vec<usize>>,
    /// Plot the angular speed per unit of t, `(d_{i−1} + d_i)/(t_{i+1} − t_{i−1})`, instead of
    /// the thesis's V(q_i) per sample (default false): the rate in key time for curves with
    /// `times`.
    pub rate: Option<bool>,
    /// `minkowski` (the space's own norm; the default on the Minkowski spaces, as the thesis),
    /// `euclidean` (the default on S³ and S²) or `intrinsic`.
    pub metric: Option<Metric>,
    /// Height of the plot as a fraction of the picture's height (default 0.45).
    pub height: Option<f32>,
    pub title: Option<String>,
}

/// `[axes]`: the three coordinate axes as arrows.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxesSpec {
    pub length: Option<f64>,
    pub labels: Option<bool>,
}
