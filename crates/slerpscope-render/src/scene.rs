//! Scenes: what a picture shows, as a TOML file (see `examples/*.toml`) or built in code,
//! turned into a [`DrawList`], a camera and the text laid over the picture.
//!
//! ```toml
//! title = "slerp on S²"            # caption under the picture
//! size = [1024, 1024]              # default 1024×1024
//! background = "#ffffff"
//!
//! [camera]                          # optional: fitted to the scene when left out
//! eye = [3.0, 2.0, 1.6]
//! target = [0.0, 0.0, 0.0]
//! up = [0.0, 0.0, 1.0]              # Minkowski scenes default to the timelike x axis up
//! fov = 30.0                        # degrees; or projection = "orthographic", height = 3.0
//!
//! [[surface]]
//! kind = "sphere"                   # sphere | hyperbolic | lorentzian | light-cone | plane
//! opacity = 0.35
//! grid = true
//!
//! [[curve]]
//! space = "sphere"
//! method = "slerp"                  # slerp | squad | bezier
//! keys = [[1, 0, 0], [0, 0.6, 0.8]]
//! color = "red"                     # or color_by = "velocity" | "segment"
//! ```

use super::color::{viridis, Color};
use super::mesh::{self, Mesh};
use super::models;
use super::renderer::{CurveSource, DrawList};
use super::scene_shader::CurvePoint;
use glam::{DMat3, DVec3, Mat4, Vec3};
use serde::Deserialize;
use slerpscope_core::{angular_velocity, Metric};
use slerpscope_core::{build_curve, key_lengths, sample, Curve, Method, SamplePlan};
use slerpscope_core::{Bezier, Coords, Point, Quaternion, Space, SplitQuaternion, Squad, Variant};

/// A scene as written in TOML.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    pub title: Option<String>,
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
    /// Where the curves are evaluated: `gpu` (the compute shader, drawn from its output
    /// buffer with no read-back; curves coloured by velocity or segment stay on the CPU) or
    /// `cpu` (default).
    pub backend: Option<String>,
}

/// A curve to be evaluated by the compute shader at paint time.
#[derive(Clone, Debug)]
pub struct GpuJob {
    pub keys: Vec<Point>,
    pub method: Method,
    pub variant: Variant,
    pub plan: SamplePlan,
    pub reference: DVec3,
    pub stereographic: bool,
    pub color: Color,
    /// A coarse CPU sampling of where the curve is drawn (for bounds and the camera).
    pub preview: Vec<Vec3>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSpec {
    pub eye: Option<[f64; 3]>,
    /// Instead of `eye`: the direction from the target towards the eye; the distance is
    /// fitted to the scene.
    pub direction: Option<[f64; 3]>,
    pub target: Option<[f64; 3]>,
    pub up: Option<[f64; 3]>,
    /// Vertical field of view, degrees (perspective).
    pub fov: Option<f32>,
    /// `perspective` (default) or `orthographic`.
    pub projection: Option<String>,
    /// Visible height (orthographic).
    pub height: Option<f32>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceSpec {
    /// `sphere`, `hyperbolic`, `lorentzian`, `light-cone` or `plane`.
    pub kind: String,
    pub color: Option<String>,
    pub opacity: Option<f32>,
    pub grid: Option<bool>,
    pub grid_color: Option<String>,
    /// Truncation `|x| ≤ height` of the hyperboloids and the cone (default 3 / 2 / 2).
    pub height: Option<f64>,
    /// Also draw the lower sheet of the two-sheeted hyperboloid.
    pub lower_sheet: Option<bool>,
    /// Plane: centre, two spanning directions, half-width, grid step.
    pub center: Option<[f64; 3]>,
    pub u: Option<[f64; 3]>,
    pub v: Option<[f64; 3]>,
    pub half: Option<f64>,
    pub step: Option<f64>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurveSpec {
    pub space: String,
    pub method: String,
    pub variant: Option<String>,
    pub keys: Vec<Vec<f64>>,
    pub samples: Option<usize>,
    pub reparam: Option<bool>,
    pub normalize: Option<bool>,
    pub color: Option<String>,
    /// `none` (default), `velocity` or `segment`.
    pub color_by: Option<String>,
    pub radius: Option<f32>,
    /// `tube` (default) or `line`.
    pub style: Option<String>,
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
    /// (0,0,1) on S², (1,0,0) on H₀²).
    pub reference: Option<[f64; 3]>,
    /// `trace` (default) or, for quaternions, `stereographic` (S³ → R³ from −1).
    pub view: Option<String>,
    /// Draw the curve only up to this global parameter t.
    pub upto: Option<f64>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolylineSpec {
    pub points: Vec<[f64; 3]>,
    pub color: Option<String>,
    pub radius: Option<f32>,
    pub style: Option<String>,
    pub label: Option<String>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointSpec {
    pub at: [f64; 3],
    pub color: Option<String>,
    pub radius: Option<f32>,
    pub label: Option<String>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArrowSpec {
    pub from: [f64; 3],
    pub to: [f64; 3],
    pub color: Option<String>,
    pub radius: Option<f32>,
    pub label: Option<String>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// `airplane` (default), `triad`, or `obj` with `path`.
    pub kind: Option<String>,
    pub path: Option<String>,
    /// Index of the curve (of space `quaternion` or `split`) whose rotations turn the model.
    pub curve: Option<usize>,
    /// Global parameters at which a copy is drawn (default: 5 evenly spaced).
    pub at: Option<Vec<f64>>,
    pub scale: Option<f64>,
    /// Draw the copies on the trace of the reference point (default) or all at `position`.
    pub position: Option<[f64; 3]>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightSpec {
    /// Direction towards the light, in world coordinates.
    pub direction: [f64; 3],
    pub color: Option<String>,
    /// Default 0.8.
    pub intensity: Option<f32>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlotSpec {
    /// Which curve (default 0).
    pub curve: Option<usize>,
    /// `euclidean` (default, as the thesis) or `intrinsic`.
    pub metric: Option<String>,
    /// Height of the plot as a fraction of the picture's height (default 0.45).
    pub height: Option<f32>,
    pub title: Option<String>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxesSpec {
    pub length: Option<f64>,
    pub labels: Option<bool>,
}

/// A text label anchored at a 3-D point.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    pub at: DVec3,
    pub text: String,
    pub color: Color,
}

/// A scene ready to render.
#[derive(Clone, Debug)]
pub struct Built {
    pub list: DrawList,
    pub camera: super::camera::Camera,
    pub size: (u32, u32),
    pub background: Color,
    pub title: Option<String>,
    pub labels: Vec<Label>,
    pub legend: Vec<(Color, String)>,
    /// The sampled curves (for plots, animations and tests): global parameters and points.
    pub curves: Vec<BuiltCurve>,
    pub model: Option<BuiltModel>,
    /// The plot laid under the picture, if any.
    pub plot: Option<super::plot::Plot>,
}

impl Built {
    /// The size of the finished picture: the scene's, plus the plot under it.
    pub fn output_size(&self) -> (u32, u32) {
        (
            self.size.0,
            self.size.1 + self.plot.as_ref().map_or(0, |p| p.size.1),
        )
    }
}

/// A sampled curve of a scene.
#[derive(Clone, Debug)]
pub struct BuiltCurve {
    pub space: Space,
    pub t: Vec<f64>,
    pub points: Vec<Coords>,
    /// Where each sample is drawn (the trace for group spaces).
    pub positions: Vec<DVec3>,
    pub keys_drawn: Vec<DVec3>,
    pub color: Color,
    pub label: Option<String>,
    pub reference: DVec3,
}

/// A model to be placed along a curve.
#[derive(Clone, Debug)]
pub struct BuiltModel {
    pub mesh: Mesh,
    pub curve: usize,
    pub scale: f64,
    pub position: Option<DVec3>,
}

impl BuiltModel {
    /// The model matrix of the model at the sample nearest to global parameter `t`: turned by
    /// q(t) on the group spaces; on the surfaces, carried along by the curve's moving frame
    /// (x along the tangent, z along the surface normal).
    pub fn matrix_at(&self, curve: &BuiltCurve, t: f64) -> Mat4 {
        let i = nearest(&curve.t, t);
        let pos = self.position.unwrap_or(curve.positions[i]);
        if curve.space.is_group() {
            return model_matrix(curve.space, &curve.points[i], pos, self.scale);
        }
        let p = &curve.positions;
        let (a, b) = (p[i.saturating_sub(1)], p[(i + 1).min(p.len() - 1)]);
        let n = surface_normal(curve.space, curve.positions[i]).normalize_or(DVec3::Z);
        let x = (b - a).normalize_or(n.any_orthonormal_vector());
        let x = (x - x.dot(n) * n).normalize_or(n.any_orthonormal_vector());
        let y = n.cross(x);
        let m = DMat3::from_cols(x, y, n) * self.scale;
        (glam::DMat4::from_translation(pos) * glam::DMat4::from_mat3(m)).as_mat4()
    }
}

fn nearest(ts: &[f64], t: f64) -> usize {
    let i = ts.partition_point(|&x| x < t).min(ts.len() - 1);
    if i > 0 && (t - ts[i - 1]).abs() < (ts[i] - t).abs() {
        i - 1
    } else {
        i
    }
}

/// `translate(pos) · R(q) · scale`: `R` the rotation (Hamilton) or Lorentz transformation
/// (split) of `q`.
pub fn model_matrix(space: Space, q: &Coords, pos: DVec3, scale: f64) -> Mat4 {
    let m: DMat3 = match space {
        Space::Split => SplitQuaternion::from_array(*q).to_lorentz_matrix(),
        _ => Quaternion::from_array(*q).to_rotation_matrix(),
    };
    let m4 = glam::DMat4::from_translation(pos) * glam::DMat4::from_mat3(m * scale);
    m4.as_mat4()
}

/// An error naming the key of the scene that is wrong.
fn bad(key: &str, msg: impl std::fmt::Display) -> String {
    format!("{key}: {msg}")
}

/// A core error with its advice in the words of a scene file (`normalize = true`,
/// `method = "bezier"`); the command line renames them for curves given as flags.
pub fn in_scene_words(e: &slerpscope_core::Error) -> String {
    use slerpscope_core::Advice;
    match e.advice() {
        Some(Advice::Normalize) => {
            format!("{e} (set normalize = true to project keys onto the quadric)")
        }
        Some(Advice::ProjectionMethod) => {
            format!("{e} (use method = \"bezier\", the projection method of thesis ch. 4)")
        }
        None => e.to_string(),
    }
}

fn color_or(key: &str, v: &Option<String>, default: Color) -> Result<Color, String> {
    match v {
        Some(s) => Color::parse(s).map_err(|e| bad(key, e)),
        None => Ok(default),
    }
}

/// Parses scene TOML; the error is one line naming the place.
pub fn parse(text: &str) -> Result<SceneFile, String> {
    toml::from_str::<SceneFile>(text).map_err(|e| {
        let (line, col) = e
            .span()
            .map(|s| {
                let before = &text[..s.start.min(text.len())];
                (
                    before.matches('\n').count() + 1,
                    before.len() - before.rfind('\n').map_or(0, |p| p + 1) + 1,
                )
            })
            .unwrap_or((0, 0));
        let msg = e.message().replace('\n', " ");
        if line > 0 {
            format!("line {line}, column {col}: {msg}")
        } else {
            msg
        }
    })
}

/// The line of the scene text that holds the key path `key` (`curve[2].radius`,
/// `camera.eye`, `polyline[0].points[7]`); the deepest part of the path that exists.
pub fn line_of(text: &str, key: &str) -> Option<usize> {
    use toml::de::{DeTable, DeValue};
    let root = DeTable::parse(text).ok()?;
    let mut span: Option<std::ops::Range<usize>> = None;
    let mut cur: Option<&DeValue> = None;
    let mut table: Option<&DeTable> = Some(root.get_ref());
    for part in key.split('.') {
        let (name, idx) = match part.find('[') {
            Some(b) => (&part[..b], &part[b..]),
            None => (part, ""),
        };
        if !name.is_empty() {
            let t = table?;
            let (_, v) = t.iter().find(|(k, _)| k.get_ref().as_ref() == name)?;
            span = Some(v.span());
            cur = Some(v.get_ref());
        }
        for i in idx
            .split(']')
            .filter_map(|s| s.strip_prefix('['))
            .filter_map(|s| s.parse::<usize>().ok())
        {
            match cur {
                Some(DeValue::Array(a)) => match a.get(i) {
                    Some(v) => {
                        span = Some(v.span());
                        cur = Some(v.get_ref());
                    }
                    None => break,
                },
                _ => break,
            }
        }
        table = match cur {
            Some(DeValue::Table(t)) => Some(t),
            _ => None,
        };
    }
    let start = span?.start.min(text.len());
    Some(text[..start].matches('\n').count() + 1)
}

/// `msg` (an error of [`build`] that starts with a key path, `curve[2].radius: …`) with the
/// line of that key in the scene text at the end: `curve[2].radius: … (line 14)`.
pub fn with_line(text: &str, msg: &str) -> String {
    let Some((key, _)) = msg.split_once(": ") else {
        return msg.to_string();
    };
    if key.is_empty() || key.contains(' ') {
        return msg.to_string();
    }
    match line_of(text, key) {
        Some(line) => format!("{msg} (line {line})"),
        None => msg.to_string(),
    }
}

/// The palette used for curves without a colour.
pub const PALETTE: [Color; 6] = [
    Color::from_u8(0xd6, 0x27, 0x28),
    Color::from_u8(0x1f, 0x77, 0xb4),
    Color::from_u8(0x2c, 0xa0, 0x2c),
    Color::from_u8(0xff, 0x7f, 0x0e),
    Color::from_u8(0x94, 0x67, 0xbd),
    Color::from_u8(0x8c, 0x56, 0x4b),
];

/// Subscript digits for key labels.
pub fn subscript(i: usize) -> String {
    i.to_string()
        .chars()
        .map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap()).unwrap())
        .collect()
}

/// Euclidean surface normal of the surface a point of `space` lies on (the tube frame's
/// reference direction).
fn surface_normal(space: Space, p: DVec3) -> DVec3 {
    match space {
        Space::Hyperbolic | Space::Lorentzian | Space::Split => DVec3::new(-p.x, p.y, p.z),
        _ => p,
    }
}

/// Parallel-transport frame normals along a polyline, seeded by `seed` at the first point.
pub fn transport_frames(pos: &[Vec3], seed: Vec3) -> Vec<Vec3> {
    let n = pos.len();
    let mut out = Vec::with_capacity(n);
    if n == 0 {
        return out;
    }
    let tangent = |i: usize| {
        let a = pos[i.saturating_sub(1)];
        let b = pos[(i + 1).min(n - 1)];
        (b - a).normalize_or(Vec3::Z)
    };
    let mut t0 = tangent(0);
    let mut r = (seed - seed.dot(t0) * t0).normalize_or(t0.any_orthonormal_vector());
    out.push(r);
    for i in 1..n {
        let t1 = tangent(i);
        let axis = t0.cross(t1);
        if axis.length_squared() > 1e-16 {
            let ang = t0.dot(t1).clamp(-1.0, 1.0).acos();
            r = glam::Quat::from_axis_angle(axis.normalize(), ang) * r;
        }
        r = (r - r.dot(t1) * t1).normalize_or(t1.any_orthonormal_vector());
        out.push(r);
        t0 = t1;
    }
    out
}

/// Curve points of a curve on a surface: the tube frame's reference is the surface normal
/// (exactly what the compute shader writes, so CPU and GPU tubes are built alike).
pub fn surface_curve_points(space: Space, pos: &[DVec3], colors: &[Color]) -> Vec<CurvePoint> {
    pos.iter()
        .zip(colors.iter().cycle())
        .map(|(p, c)| {
            let p = p.as_vec3();
            let n = surface_normal(space, p.as_dvec3()).as_vec3();
            CurvePoint {
                pos: [p.x, p.y, p.z, 1.0],
                nref: [n.x, n.y, n.z, 0.0],
                color: c.linear(),
            }
        })
        .collect()
}

/// Curve points for the renderer: positions with transported frames and colours.
pub fn curve_points(pos: &[DVec3], colors: &[Color], seed: DVec3) -> Vec<CurvePoint> {
    let p32: Vec<Vec3> = pos.iter().map(|p| p.as_vec3()).collect();
    let frames = transport_frames(&p32, seed.as_vec3());
    p32.iter()
        .zip(&frames)
        .zip(colors.iter().cycle())
        .map(|((p, f), c)| CurvePoint {
            pos: [p.x, p.y, p.z, 1.0],
            nref: [f.x, f.y, f.z, 0.0],
            color: c.linear(),
        })
        .collect()
}

/// Where a point of a curve is drawn: points of the surfaces as they are; rotations as the
/// trace `q v q⁻¹` of the reference point `v`, or stereographically (S³ → R³ from −1).
pub fn position_of(space: Space, q: &Coords, reference: DVec3, stereographic: bool) -> DVec3 {
    match space {
        Space::Quaternion if stereographic => {
            let d = 1.0 + q[0];
            DVec3::new(q[1], q[2], q[3]) / d.max(1e-9)
        }
        Space::Quaternion => Quaternion::from_array(*q).rotate(reference),
        Space::Split => SplitQuaternion::from_array(*q).transform(reference),
        _ => DVec3::new(q[1], q[2], q[3]),
    }
}

/// Default reference point of the group spaces.
pub fn default_reference(space: Space) -> DVec3 {
    match space {
        Space::Split => DVec3::X,
        _ => DVec3::new(0.0, 0.0, 1.0),
    }
}

fn default_radius(space: Space) -> f32 {
    if space.is_minkowski() {
        0.028
    } else {
        0.016
    }
}

/// Largest magnitude of a coordinate in a scene (positions, camera, directions): beyond it
/// the renderer's f32 arithmetic cannot place anything.
pub const MAX_COORD: f64 = 1e6;

/// An `f32` of the scene as messages print it: its shortest form (`0.3`, not the `f64`
/// digits of its binary value).
fn fmt32(x: f32) -> String {
    slerpscope_core::fmt_num(wide(x))
}

/// An `f32` as the `f64` of its shortest decimal form (for checks and messages).
fn wide(x: f32) -> f64 {
    x.to_string().parse::<f64>().unwrap_or(x as f64)
}

fn fmt3(v: &[f64; 3]) -> String {
    format!(
        "[{}, {}, {}]",
        slerpscope_core::fmt_num(v[0]),
        slerpscope_core::fmt_num(v[1]),
        slerpscope_core::fmt_num(v[2])
    )
}

/// A position or direction of the scene: finite, within ±[`MAX_COORD`] (a direction must
/// also be non-zero).
fn check_vec(key: &str, v: &[f64; 3], direction: bool) -> Result<(), String> {
    if v.iter().any(|x| !x.is_finite() || x.abs() > MAX_COORD) {
        return Err(bad(
            key,
            format!(
                "{} is not possible; expected finite coordinates within ±{}",
                fmt3(v),
                slerpscope_core::fmt_num(MAX_COORD)
            ),
        ));
    }
    if direction && DVec3::from(*v).length() < 1e-12 {
        return Err(bad(
            key,
            format!("must be a non-zero direction; {} has length 0", fmt3(v)),
        ));
    }
    Ok(())
}

/// A positive finite length at most `max`.
fn check_len(key: &str, v: Option<f64>, max: f64) -> Result<(), String> {
    match v {
        Some(x) if !(x > 0.0 && x <= max) => Err(bad(
            key,
            format!(
                "{} is not possible; expected a number above 0 and at most {}",
                slerpscope_core::fmt_num(x),
                slerpscope_core::fmt_num(max)
            ),
        )),
        _ => Ok(()),
    }
}

/// Checks every number and every count of a scene before anything is built: non-finite or
/// out-of-range values, and scenes too large to build (see [`super::limits`]).
///
/// # Errors
/// One line naming the key (`curve[2].radius: …`), the value and what was expected.
pub fn validate(file: &SceneFile) -> Result<(), String> {
    use super::limits::{self, MAX_CURVES, MAX_KEYS, MAX_OBJECTS, MAX_POLYLINES};
    if let Some([w, h]) = file.size {
        limits::check_picture(&format!("size = [{w}, {h}]"), w, h).map_err(|e| bad("size", e))?;
    }
    if let Some(c) = &file.camera {
        for (k, v, dir) in [
            ("eye", &c.eye, false),
            ("target", &c.target, false),
            ("up", &c.up, true),
            ("direction", &c.direction, true),
        ] {
            if let Some(v) = v {
                check_vec(&format!("camera.{k}"), v, dir)?;
            }
        }
        if let Some(f) = c.fov {
            if !(1.0..=170.0).contains(&f) {
                return Err(bad(
                    "camera.fov",
                    format!("{} degrees is not possible; expected 1 to 170", fmt32(f)),
                ));
            }
        }
        check_len("camera.height", c.height.map(wide), MAX_COORD)?;
    }
    for (i, s) in file.surface.iter().enumerate() {
        let key = |k: &str| format!("surface[{i}].{k}");
        if let Some(o) = s.opacity {
            if !(0.0..=1.0).contains(&o) {
                return Err(bad(
                    &key("opacity"),
                    format!("{} is not possible; expected 0 to 1", fmt32(o)),
                ));
            }
        }
        check_len(&key("height"), s.height, MAX_COORD)?;
        for (k, v, dir) in [
            ("center", &s.center, false),
            ("u", &s.u, true),
            ("v", &s.v, true),
        ] {
            if let Some(v) = v {
                check_vec(&key(k), v, dir)?;
            }
        }
        check_len(&key("half"), s.half, MAX_COORD)?;
        check_len(&key("step"), s.step, MAX_COORD)?;
        let (half, step) = (s.half.unwrap_or(1.5), s.step.unwrap_or(0.5));
        if half / step > 10_000.0 {
            return Err(bad(
                &key("step"),
                format!(
                    "{} makes {} grid lines across a plane of half-width {}; at most 20000",
                    slerpscope_core::fmt_num(step),
                    slerpscope_core::fmt_num((2.0 * half / step).ceil()),
                    slerpscope_core::fmt_num(half)
                ),
            ));
        }
    }
    if file.curve.len() > MAX_CURVES {
        return Err(bad(
            "curve",
            format!(
                "{} curves are too many; at most {MAX_CURVES}",
                file.curve.len()
            ),
        ));
    }
    if file.polyline.len() > MAX_POLYLINES {
        return Err(bad(
            "polyline",
            format!(
                "{} polylines are too many; at most {MAX_POLYLINES}",
                file.polyline.len()
            ),
        ));
    }
    let mut samples: u64 = 0;
    let mut objects: u64 = (file.point.len() + file.arrow.len()) as u64;
    for (ci, c) in file.curve.iter().enumerate() {
        let key = |k: &str| format!("curve[{ci}].{k}");
        if c.keys.len() > MAX_KEYS {
            return Err(bad(
                &key("keys"),
                format!("{} keys are too many; at most {MAX_KEYS}", c.keys.len()),
            ));
        }
        for (k, v) in [
            ("radius", c.radius.map(wide)),
            ("key_radius", c.key_radius.map(wide)),
        ] {
            check_len(&key(k), v, MAX_COORD)?;
        }
        if let Some(r) = &c.reference {
            check_vec(&key("reference"), r, true)?;
        }
        if let Some(u) = c.upto {
            if u.is_nan() {
                return Err(bad(
                    &key("upto"),
                    "NaN is not a parameter; expected a number t (the curve is drawn up to t)",
                ));
            }
        }
        let n = c.samples.unwrap_or(128) as u64;
        let segments = c.keys.len().saturating_sub(1).max(1) as u64;
        let total = n.saturating_mul(segments).saturating_add(1);
        limits::check_samples(&format!("samples = {n} with {} keys", c.keys.len()), total)
            .map_err(|e| bad(&key("samples"), e))?;
        samples = samples.saturating_add(total);
        if c.show_keys.unwrap_or(true) {
            objects += c.keys.len() as u64;
        }
        if c.show_samples.unwrap_or(false) {
            objects = objects.saturating_add(total);
        }
    }
    for (i, p) in file.polyline.iter().enumerate() {
        let key = |k: &str| format!("polyline[{i}].{k}");
        for (j, x) in p.points.iter().enumerate() {
            check_vec(&format!("polyline[{i}].points[{j}]"), x, false)?;
        }
        check_len(&key("radius"), p.radius.map(wide), MAX_COORD)?;
        samples = samples.saturating_add(p.points.len() as u64);
    }
    limits::check_samples("the curves and polylines of the scene together", samples)?;
    if objects > MAX_OBJECTS {
        return Err(format!(
            "the scene draws {objects} balls and arrows (points, arrows, keys and samples shown); at most {MAX_OBJECTS}"
        ));
    }
    for (i, p) in file.point.iter().enumerate() {
        check_vec(&format!("point[{i}].at"), &p.at, false)?;
        check_len(&format!("point[{i}].radius"), p.radius.map(wide), MAX_COORD)?;
    }
    for (i, a) in file.arrow.iter().enumerate() {
        check_vec(&format!("arrow[{i}].from"), &a.from, false)?;
        check_vec(&format!("arrow[{i}].to"), &a.to, false)?;
        check_len(&format!("arrow[{i}].radius"), a.radius.map(wide), MAX_COORD)?;
    }
    if let Some(m) = &file.model {
        if let Some(at) = &m.at {
            if at.len() > 1000 {
                return Err(bad(
                    "model.at",
                    format!("{} copies are too many; at most 1000", at.len()),
                ));
            }
            if let Some((j, t)) = at.iter().enumerate().find(|(_, t)| !t.is_finite()) {
                return Err(bad(
                    &format!("model.at[{j}]"),
                    format!(
                        "{} is not a parameter; expected a finite t",
                        slerpscope_core::fmt_num(*t)
                    ),
                ));
            }
        }
        check_len("model.scale", m.scale, MAX_COORD)?;
        if let Some(p) = &m.position {
            check_vec("model.position", p, false)?;
        }
    }
    for (i, l) in file.light.iter().enumerate() {
        check_vec(&format!("light[{i}].direction"), &l.direction, true)?;
        if let Some(x) = l.intensity {
            if !(0.0..=100.0).contains(&x) {
                return Err(bad(
                    &format!("light[{i}].intensity"),
                    format!("{} is not possible; expected 0 to 100", fmt32(x)),
                ));
            }
        }
    }
    if let Some(p) = &file.plot {
        if let Some(frac) = p.height {
            if !(0.1..=2.0).contains(&frac) {
                return Err(bad(
                    "plot.height",
                    format!(
                        "{} is not possible; expected 0.1 to 2 (a fraction of the picture's height)",
                        fmt32(frac)
                    ),
                ));
            }
        }
        if let Some([w, h]) = file.size {
            let ph = ((h as f32 * p.height.unwrap_or(0.45)) as u32).max(64);
            limits::check_picture(
                &format!("size = [{w}, {h}] with its plot"),
                w,
                h.saturating_add(ph),
            )
            .map_err(|e| bad("plot.height", e))?;
        }
    }
    if let Some(ax) = &file.axes {
        check_len("axes.length", ax.length, MAX_COORD)?;
    }
    Ok(())
}

/// Builds a scene. Errors name the key of the scene (`curve[0].keys: …`).
pub fn build(file: &SceneFile) -> Result<Built, String> {
    validate(file)?;
    let mut list = DrawList::default();
    let mut labels = Vec::new();
    let mut legend = Vec::new();
    let mut curves = Vec::new();
    let mut minkowski = false;
    let mut camera_points: Vec<DVec3> = Vec::new();
    let gpu = match file.backend.as_deref() {
        None | Some("cpu") => false,
        Some("gpu") => true,
        Some(o) => {
            return Err(bad(
                "backend",
                format!("'{o}' is not a backend; expected cpu or gpu"),
            ))
        }
    };
    let background = color_or("background", &file.background, Color::rgb(1.0, 1.0, 1.0))?;
    let size = match file.size {
        Some([w, h]) if w > 0 && h > 0 => (w, h),
        Some([w, h]) => {
            return Err(bad(
                "size",
                format!("{w}x{h} is not a picture size; both sides must be positive"),
            ))
        }
        None => (1024, 1024),
    };

    for (i, s) in file.surface.iter().enumerate() {
        let key = |k: &str| format!("surface[{i}].{k}");
        let default_color = match s.kind.as_str() {
            "sphere" => Color::from_u8(0x9d, 0xb4, 0xd0),
            "hyperbolic" => Color::from_u8(0xa9, 0xc8, 0xa0),
            "lorentzian" => Color::from_u8(0xd8, 0xb4, 0x8c),
            "light-cone" => Color::from_u8(0xe0, 0xd0, 0x70),
            _ => Color::from_u8(0xc8, 0xc8, 0xd8),
        };
        let color = color_or(&key("color"), &s.color, default_color)?;
        let opacity = s
            .opacity
            .unwrap_or(if s.kind == "light-cone" { 0.18 } else { 0.32 });
        if !(0.0..=1.0).contains(&opacity) {
            return Err(bad(
                &key("opacity"),
                format!("{} is outside 0..1", fmt32(opacity)),
            ));
        }
        let height = s.height.unwrap_or(match s.kind.as_str() {
            "hyperbolic" => 3.0,
            _ => 2.0,
        });
        if !(height > 0.0 && height.is_finite()) {
            return Err(bad(
                &key("height"),
                format!("{} must be positive", slerpscope_core::fmt_num(height)),
            ));
        }
        let mesh = match s.kind.as_str() {
            "sphere" => mesh::sphere_surface(color),
            "hyperbolic" => {
                minkowski = true;
                if height <= 1.0 {
                    return Err(bad(&key("height"), format!("{} must exceed 1 (the apex of H₀² is at x = 1)", slerpscope_core::fmt_num(height))));
                }
                let mut m = mesh::hyperbolic_surface(height, false, color);
                if s.lower_sheet.unwrap_or(false) {
                    m.append(&mesh::hyperbolic_surface(height, true, color));
                }
                m
            }
            "lorentzian" => {
                minkowski = true;
                mesh::lorentzian_surface(height, color)
            }
            "light-cone" => {
                minkowski = true;
                mesh::light_cone(height, color)
            }
            "plane" => {
                let c = DVec3::from(s.center.unwrap_or([0.0; 3]));
                let u = DVec3::from(s.u.unwrap_or([1.0, 0.0, 0.0])).normalize_or_zero();
                let v = DVec3::from(s.v.unwrap_or([0.0, 1.0, 0.0])).normalize_or_zero();
                if u == DVec3::ZERO || v == DVec3::ZERO || u.cross(v).length() < 1e-9 {
                    return Err(bad(&key("u"), "u and v must be two independent directions"));
                }
                mesh::plane(c, u, v, s.half.unwrap_or(1.5), s.step.unwrap_or(0.5), color)
            }
            other => {
                return Err(bad(
                    &key("kind"),
                    format!("'{other}' is not a surface; expected sphere, hyperbolic, lorentzian, light-cone or plane"),
                ))
            }
        };
        let grid = if s.grid.unwrap_or(true) {
            Some(color_or(
                &key("grid_color"),
                &s.grid_color,
                Color::rgb(0.36, 0.40, 0.48).with_alpha((opacity + 0.22).min(1.0)),
            )?)
        } else {
            None
        };
        list.surfaces.push((mesh, color.with_alpha(opacity), grid));
    }

    for (ci, c) in file.curve.iter().enumerate() {
        let key = |k: &str| format!("curve[{ci}].{k}");
        let space: Space = c
            .space
            .parse()
            .map_err(|e: slerpscope_core::Error| bad(&key("space"), e))?;
        minkowski |= space.is_minkowski();
        let method: Method = c
            .method
            .parse()
            .map_err(|e: slerpscope_core::Error| bad(&key("method"), e))?;
        let variant: Variant = match &c.variant {
            Some(v) => v
                .parse()
                .map_err(|e: slerpscope_core::Error| bad(&key("variant"), e))?,
            None => Variant::default(),
        };
        let keys = Point::parse_keys(space, &c.keys, c.normalize.unwrap_or(false))
            .map_err(|e| bad(&key("keys"), in_scene_words(&e)))?;
        let curve = build_curve(method, &keys, variant)
            .map_err(|e| bad(&format!("curve[{ci}]"), in_scene_words(&e)))?;
        let n = c.samples.unwrap_or(128);
        let plan = if c.reparam.unwrap_or(false) {
            let coords: Vec<Coords> = keys.iter().map(Point::coords).collect();
            SamplePlan::reparametrised(&key_lengths(space, &coords), n)
        } else {
            SamplePlan::uniform(keys.len() - 1, n)
        }
        .map_err(|e| bad(&key("samples"), e))?;
        let uniform = matches!(c.color_by.as_deref(), None | Some("none"));
        // Curves the f32 kernel cannot evaluate within its bound are drawn from the CPU.
        let on_gpu = gpu && uniform && super::eval::gpu_range_error(&curve).is_none();
        // On the GPU the CPU keeps a coarse sampling only (camera, models, labels).
        let cpu_plan = if on_gpu && plan.counts().iter().any(|&n| n > 64) {
            SamplePlan::uniform(keys.len() - 1, 64).map_err(|e| bad(&key("samples"), e))?
        } else {
            plan.clone()
        };
        let (t, pts) =
            sample(curve.as_ref(), &cpu_plan).map_err(|e| bad(&format!("curve[{ci}]"), e))?;
        let reference = match c.reference {
            Some(r) => DVec3::from(r),
            None => default_reference(space),
        };
        let stereo = match c.view.as_deref() {
            None | Some("trace") => false,
            Some("stereographic") if space == Space::Quaternion => true,
            Some(v) => {
                return Err(bad(
                    &key("view"),
                    format!(
                    "'{v}' is not a view; expected trace, or stereographic for quaternion curves"
                ),
                ))
            }
        };
        let positions: Vec<DVec3> = pts
            .iter()
            .map(|q| position_of(space, q, reference, stereo))
            .collect();
        // A coarse sampling, the same whichever backend draws the curve: the camera is fitted
        // to it, so that CPU- and GPU-drawn pictures of a scene are framed alike.
        let coarse: Vec<DVec3> = {
            let cp =
                SamplePlan::uniform(keys.len() - 1, 32).map_err(|e| bad(&key("samples"), e))?;
            let (_, q) =
                sample(curve.as_ref(), &cp).map_err(|e| bad(&format!("curve[{ci}]"), e))?;
            q.iter()
                .map(|q| position_of(space, q, reference, stereo))
                .collect()
        };
        let color = color_or(&key("color"), &c.color, PALETTE[ci % PALETTE.len()])?;
        let radius = c.radius.unwrap_or(default_radius(space));
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(bad(
                &key("radius"),
                format!("{} must be positive", fmt32(radius)),
            ));
        }
        let upto = c.upto.unwrap_or(f64::INFINITY);
        let shown = t.iter().take_while(|&&x| x <= upto + 1e-12).count().max(1);
        let colors: Vec<Color> = match c.color_by.as_deref() {
            None | Some("none") => vec![color],
            Some("velocity") => {
                let v = angular_velocity(space, &pts, Metric::Euclidean);
                let (lo, hi) = v
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                        (a.min(x), b.max(x))
                    });
                v.iter()
                    .map(|x| {
                        viridis(if hi > lo {
                            ((x - lo) / (hi - lo)) as f32
                        } else {
                            0.5
                        })
                    })
                    .collect()
            }
            Some("segment") => t
                .iter()
                .map(|x| PALETTE[(x.floor() as usize).min(keys.len() - 2) % PALETTE.len()])
                .collect(),
            Some(o) => {
                return Err(bad(
                    &key("color_by"),
                    format!("'{o}' is not a colouring; expected none, velocity or segment"),
                ))
            }
        };
        let src = if on_gpu && upto.is_infinite() {
            CurveSource::Job(Box::new(GpuJob {
                keys: keys.clone(),
                method,
                variant,
                plan: plan.clone(),
                reference,
                stereographic: stereo,
                color,
                preview: coarse.iter().map(|p| p.as_vec3()).collect(),
            }))
        } else if stereo {
            CurveSource::Cpu(curve_points(
                &positions[..shown],
                &colors,
                surface_normal(space, positions[0]),
            ))
        } else {
            CurveSource::Cpu(surface_curve_points(space, &positions[..shown], &colors))
        };
        if !c.hide_curve.unwrap_or(false) {
            match c.style.as_deref() {
                None | Some("tube") => list.tubes.push((src, radius, 12, uniform.then_some(color))),
                Some("line") => list.lines.push((src, uniform.then_some(color))),
                Some(o) => {
                    return Err(bad(
                        &key("style"),
                        format!("'{o}' is not a style; expected tube or line"),
                    ))
                }
            }
        }
        if let Some(l) = &c.label {
            legend.push((color, l.clone()));
        }
        let key_pos: Vec<DVec3> = curve
            .keys()
            .iter()
            .map(|q| position_of(space, q, reference, stereo))
            .collect();
        if c.show_keys.unwrap_or(true) {
            let kc = color_or(
                &key("key_color"),
                &c.key_color,
                Color::from_u8(0x22, 0x22, 0x22),
            )?;
            let kr = c.key_radius.unwrap_or(radius * 2.4) as f64;
            for (i, p) in key_pos.iter().enumerate() {
                list.meshes.push(mesh::ball(*p, kr, kc));
                if c.key_labels.unwrap_or(true) {
                    labels.push(Label {
                        at: *p,
                        text: format!("q{}", subscript(i)),
                        color: kc,
                    });
                }
            }
        }
        if c.show_samples.unwrap_or(false) {
            let sc = color_or(&key("sample_color"), &c.sample_color, color)?;
            for p in &positions[..shown] {
                list.meshes.push(mesh::ball(*p, (radius * 1.6) as f64, sc));
            }
        }
        if c.show_inner.unwrap_or(false) {
            if method != Method::Squad {
                return Err(bad(
                    &key("show_inner"),
                    "inner quadrangle points exist only for method = \"squad\"",
                ));
            }
            let sq = Squad::new(&keys, variant).map_err(|e| bad(&format!("curve[{ci}]"), e))?;
            let ic = Color::from_u8(0xff, 0x7f, 0x0e);
            let inner = sq.inner_points();
            let mut ipos = Vec::new();
            for seg in 0..inner.len() - 1 {
                for k in 0..=64 {
                    ipos.push(position_of(
                        space,
                        &sq.inner_curve(seg, k as f64 / 64.0),
                        reference,
                        stereo,
                    ));
                }
            }
            list.tubes.push((
                CurveSource::Cpu(surface_curve_points(space, &ipos, &[ic])),
                radius * 0.6,
                10,
                Some(ic),
            ));
            for (i, s) in inner
                .iter()
                .enumerate()
                .skip(1)
                .take(inner.len().saturating_sub(2))
            {
                let p = position_of(space, s, reference, stereo);
                list.meshes.push(mesh::ball(p, (radius * 2.0) as f64, ic));
                labels.push(Label {
                    at: p,
                    text: format!("s{}", subscript(i)),
                    color: ic,
                });
            }
        }
        camera_points.extend(coarse);
        curves.push(BuiltCurve {
            space,
            t,
            points: pts,
            positions,
            keys_drawn: key_pos,
            color,
            label: c.label.clone(),
            reference,
        });
    }

    for (i, p) in file.polyline.iter().enumerate() {
        let key = |k: &str| format!("polyline[{i}].{k}");
        let color = color_or(&key("color"), &p.color, Color::rgb(0.3, 0.3, 0.3))?;
        let pos: Vec<DVec3> = p.points.iter().map(|x| DVec3::from(*x)).collect();
        if pos.len() < 2 {
            return Err(bad(&key("points"), "a polyline needs at least two points"));
        }
        let cp = curve_points(&pos, &[color], DVec3::Z);
        match p.style.as_deref() {
            None | Some("tube") => list.tubes.push((
                CurveSource::Cpu(cp),
                p.radius.unwrap_or(0.01),
                10,
                Some(color),
            )),
            Some("line") => list.lines.push((CurveSource::Cpu(cp), Some(color))),
            Some(o) => {
                return Err(bad(
                    &key("style"),
                    format!("'{o}' is not a style; expected tube or line"),
                ))
            }
        }
        if let Some(l) = &p.label {
            legend.push((color, l.clone()));
        }
    }
    for (i, p) in file.point.iter().enumerate() {
        let color = color_or(
            &format!("point[{i}].color"),
            &p.color,
            Color::rgb(0.1, 0.1, 0.1),
        )?;
        let at = DVec3::from(p.at);
        list.meshes
            .push(mesh::ball(at, p.radius.unwrap_or(0.035) as f64, color));
        if let Some(l) = &p.label {
            labels.push(Label {
                at,
                text: l.clone(),
                color,
            });
        }
    }
    for (i, a) in file.arrow.iter().enumerate() {
        let color = color_or(
            &format!("arrow[{i}].color"),
            &a.color,
            Color::rgb(0.15, 0.15, 0.15),
        )?;
        let (from, to) = (DVec3::from(a.from), DVec3::from(a.to));
        if (to - from).length() < 1e-12 {
            return Err(bad(&format!("arrow[{i}].to"), "the arrow has zero length"));
        }
        list.meshes.push(mesh::arrow(
            from,
            to,
            a.radius.unwrap_or(0.012) as f64,
            color,
        ));
        if let Some(l) = &a.label {
            labels.push(Label {
                at: to,
                text: l.clone(),
                color,
            });
        }
    }
    if let Some(ax) = &file.axes {
        let l = ax.length.unwrap_or(if minkowski { 2.0 } else { 1.4 });
        let names: [&str; 3] = if minkowski {
            ["x (time)", "y", "z"]
        } else {
            ["x", "y", "z"]
        };
        let cols = [
            Color::from_u8(0xc0, 0x30, 0x30),
            Color::from_u8(0x30, 0x90, 0x30),
            Color::from_u8(0x30, 0x50, 0xc0),
        ];
        for (k, axis) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
            list.meshes
                .push(mesh::arrow(DVec3::ZERO, axis * l, 0.008 * l, cols[k]));
            if ax.labels.unwrap_or(true) {
                labels.push(Label {
                    at: axis * l * 1.06,
                    text: names[k].to_string(),
                    color: cols[k],
                });
            }
        }
    }
    let model = match &file.model {
        None => None,
        Some(m) => Some(build_model(m, &curves)?),
    };
    if let Some(m) = &model {
        let curve = &curves[m.curve];
        let at = file
            .model
            .as_ref()
            .and_then(|s| s.at.clone())
            .unwrap_or_else(|| {
                let end = curve.t.last().copied().unwrap_or(1.0);
                (0..5).map(|i| end * i as f64 / 4.0).collect()
            });
        for t in at {
            list.models.push((m.mesh.clone(), m.matrix_at(curve, t)));
        }
    }
    // Look at the curves from the side they are on (sphere scenes): the mean direction of
    // their samples from the centre of the scene.
    let mean: DVec3 =
        camera_points.iter().copied().sum::<DVec3>() / camera_points.len().max(1) as f64;
    // ... and from off the plane they lie in (the area vector Σ pᵢ × pᵢ₊₁), so that an arc is
    // not seen edge-on.
    let area: DVec3 = camera_points.windows(2).map(|w| w[0].cross(w[1])).sum();
    let camera = camera_for(file.camera.as_ref(), &list, minkowski, size, mean, area)?;
    for (i, l) in file.light.iter().enumerate() {
        if i >= 3 {
            return Err(bad("light", "at most three lights"));
        }
        let d = DVec3::from(l.direction);
        if !(d.length() > 0.0 && d.is_finite()) {
            return Err(bad(
                &format!("light[{i}].direction"),
                "must be a non-zero direction",
            ));
        }
        let c = color_or(
            &format!("light[{i}].color"),
            &l.color,
            Color::rgb(1.0, 1.0, 1.0),
        )?;
        list.lights
            .push((d.as_vec3(), c, l.intensity.unwrap_or(0.8)));
    }
    let plot = match &file.plot {
        None => None,
        Some(p) => {
            let ci = p.curve.unwrap_or(0);
            let c = curves
                .get(ci)
                .ok_or_else(|| bad("plot.curve", format!("there is no curve {ci}")))?;
            let metric = match p.metric.as_deref() {
                None | Some("euclidean") => Metric::Euclidean,
                Some("intrinsic") => Metric::Intrinsic,
                Some(o) => {
                    return Err(bad(
                        "plot.metric",
                        format!("'{o}' is not a metric; expected euclidean or intrinsic"),
                    ))
                }
            };
            let frac = p.height.unwrap_or(0.45);
            if !(0.1..=2.0).contains(&frac) {
                return Err(bad(
                    "plot.height",
                    format!("{} is outside 0.1..2", fmt32(frac)),
                ));
            }
            let v = angular_velocity(c.space, &c.points, metric);
            Some(super::plot::Plot {
                title: p.title.clone().unwrap_or_else(|| "angular velocity".into()),
                x_label: "t".into(),
                y_label: "V(q_i)".into(),
                series: vec![super::plot::Series {
                    label: c.label.clone().unwrap_or_default(),
                    color: c.color,
                    points: c.t.iter().copied().zip(v).collect(),
                }],
                keys: (0..c.keys_drawn.len()).map(|k| k as f64).collect(),
                size: (size.0, ((size.1 as f32 * frac) as u32).max(64)),
            })
        }
    };
    let show_legend = file.legend.unwrap_or(!legend.is_empty());
    Ok(Built {
        list,
        camera,
        size,
        background,
        title: file.title.clone(),
        labels,
        legend: if show_legend { legend } else { Vec::new() },
        curves,
        model,
        plot,
    })
}

/// The distance from `target` along `dir` at which every point of `list` is inside the
/// perspective view (with a margin for the caption and legend).
fn fit_distance(
    list: &DrawList,
    target: DVec3,
    dir: DVec3,
    up: DVec3,
    fov_deg: f64,
    aspect: f64,
) -> Option<f64> {
    let f = -dir;
    let right = f.cross(up).normalize_or(f.any_orthonormal_vector());
    let upv = right.cross(f);
    let ty = (fov_deg.to_radians() * 0.5).tan() / 1.16;
    let tx = ty * aspect;
    let mut d: f64 = 0.0;
    let mut any = false;
    list.for_each_point(|p| {
        let v = p.as_dvec3() - target;
        let c = v.dot(dir); // towards the camera
        let a = v.dot(right).abs();
        let b = v.dot(upv).abs();
        d = d.max(c + a / tx).max(c + b / ty);
        any = true;
    });
    any.then_some(d * 1.02)
}

fn build_model(m: &ModelSpec, curves: &[BuiltCurve]) -> Result<BuiltModel, String> {
    let ci = m.curve.unwrap_or(0);
    let curve = curves.get(ci).ok_or_else(|| {
        bad(
            "model.curve",
            format!("there is no curve {ci} (the scene has {})", curves.len()),
        )
    })?;
    let mesh = match m.kind.as_deref() {
        None | Some("airplane") => models::airplane(),
        Some("triad") => models::triad(),
        Some("obj") => {
            let p = m
                .path
                .as_deref()
                .ok_or_else(|| bad("model.path", "kind = \"obj\" needs path = \"file.obj\""))?;
            models::load_obj(std::path::Path::new(p)).map_err(|e| bad("model.path", e))?
        }
        Some(o) => {
            return Err(bad(
                "model.kind",
                format!("'{o}' is not a model; expected airplane, triad or obj"),
            ))
        }
    };
    let scale = m.scale.unwrap_or(if curve.space.is_minkowski() {
        0.35
    } else {
        0.22
    });
    Ok(BuiltModel {
        mesh,
        curve: ci,
        scale,
        position: m.position.map(DVec3::from),
    })
}

fn camera_for(
    spec: Option<&CameraSpec>,
    list: &DrawList,
    minkowski: bool,
    size: (u32, u32),
    curve_mean: DVec3,
    curve_normal: DVec3,
) -> Result<super::camera::Camera, String> {
    use super::camera::{Camera, Projection};
    let (centre, radius) = list.bounding_sphere().unwrap_or((DVec3::ZERO, 1.0));
    let radius = radius.max(0.5);
    let spec = spec.cloned().unwrap_or_default();
    let up = DVec3::from(spec.up.unwrap_or(if minkowski {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    }));
    if up.length() < 1e-12 {
        return Err(bad("camera.up", "the up direction is zero"));
    }
    let fov = spec.fov.unwrap_or(30.0);
    if !(1.0..=170.0).contains(&fov) {
        return Err(bad(
            "camera.fov",
            format!("{} degrees is outside 1..170", fmt32(fov)),
        ));
    }
    let target = spec.target.map(DVec3::from).unwrap_or(centre);
    let aspect = size.0 as f64 / size.1 as f64;
    let eye = match spec.eye {
        Some(e) => DVec3::from(e),
        None => {
            let m = curve_mean - target;
            let dir = match spec.direction {
                Some(d) => DVec3::from(d).normalize_or(DVec3::X),
                None if minkowski => {
                    // timelike x up: look from the side the curves are on, from a little above
                    let h = DVec3::new(0.0, m.y, m.z);
                    let h = if h.length() > 0.2 {
                        h.normalize()
                    } else {
                        DVec3::new(0.0, 0.85, 0.53)
                    };
                    (h + DVec3::X * 0.32).normalize()
                }
                None => {
                    let d = DVec3::new(1.0, 0.72, 0.55).normalize();
                    if m.length() > 0.2 {
                        let mut n = curve_normal.normalize_or_zero();
                        if n.dot(up) < 0.0 {
                            n = -n;
                        }
                        let n = n - n.dot(m.normalize()) * m.normalize();
                        let auto =
                            (m.normalize() * 0.8 + n * 0.55 + up.normalize() * 0.15).normalize();
                        // never look along the up direction (a degenerate view)
                        if auto.cross(up.normalize()).length() > 1e-3 {
                            auto
                        } else {
                            d
                        }
                    } else {
                        d
                    }
                }
            };
            target
                + dir
                    * fit_distance(list, target, dir, up, fov as f64, aspect)
                        .unwrap_or(radius * 4.0)
        }
    };
    if (eye - target).length() < 1e-9 {
        return Err(bad("camera.eye", "the eye is at the target"));
    }
    let view = (target - eye).normalize();
    if !view.is_finite() {
        return Err(bad(
            "camera.eye",
            "the view direction is not finite; expected eye and target within the scene",
        ));
    }
    if view.cross(up.normalize()).length() < 1e-6 {
        let (k, what) = if spec.eye.is_some() || spec.direction.is_none() {
            ("camera.up", "the line from the eye to the target")
        } else {
            ("camera.direction", "the view direction")
        };
        return Err(bad(
            k,
            format!(
                "{what} is parallel to the up direction {}; expected an up direction across the view",
                fmt3(&up.to_array())
            ),
        ));
    }
    let mut cam = Camera::perspective(eye, target, up, fov);
    match spec.projection.as_deref() {
        None | Some("perspective") => {}
        Some("orthographic") => {
            cam.projection = Projection::Orthographic {
                height: spec.height.unwrap_or((2.2 * radius) as f32),
            };
        }
        Some(o) => {
            return Err(bad(
                "camera.projection",
                format!("'{o}' is not a projection; expected perspective or orthographic"),
            ))
        }
    }
    Ok(cam)
}

/// The keys and scene of a chapter-4 curve, for figures: the projection chart and the
/// smoothing in its plane.
pub fn bezier_parts(space: Space, keys: &[Vec<f64>]) -> Result<Bezier, String> {
    let pts = Point::parse_keys(space, keys, true).map_err(|e| e.to_string())?;
    Bezier::new(&pts, Variant::default()).map_err(|e| e.to_string())
}

/// Samples of any curve (a helper for figures).
pub fn sampled(curve: &dyn Curve, n: usize) -> Result<(Vec<f64>, Vec<Coords>), String> {
    let plan = SamplePlan::uniform(curve.segment_count(), n).map_err(|e| e.to_string())?;
    sample(curve, &plan).map_err(|e| e.to_string())
}

#[cfg(test)]
mod line_tests {
    use super::{line_of, with_line};

    #[test]
    fn keys_are_found_on_their_lines() {
        let text = "title = \"t\"\n[camera]\neye = [1, 2, 3]\n\n[[curve]]\nspace = \"sphere\"\n[[curve]]\nradius = -1.0\nkeys = [[1, 0, 0],\n  [0, 1, 0]]\n";
        assert_eq!(line_of(text, "camera.eye"), Some(3));
        assert_eq!(line_of(text, "curve[1].radius"), Some(8));
        assert_eq!(line_of(text, "curve[1].keys[1]"), Some(10));
        assert_eq!(line_of(text, "light[0].direction"), None);
        assert_eq!(
            with_line(text, "curve[1].radius: -1 must be positive"),
            "curve[1].radius: -1 must be positive (line 8)"
        );
        assert_eq!(with_line(text, "no key here"), "no key here");
    }
}
