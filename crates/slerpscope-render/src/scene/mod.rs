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
//! samples = 128                     # per segment; default 64, as --samples and the viewer
//! color = "red"                     # or color_by = "velocity" | "segment"
//! ```
//!
//! The model is split by concern: [`spec`] holds the file's tables and its words as typed
//! enums, [`validate`] checks every number before anything is built, and one file each builds
//! the surfaces, the curves, the decorations (points, arrows, polylines, axes, lights), the
//! model, the plot and fits the camera. Every error is a [`SceneError`] naming its key.
//! A curve's table is a [`CurveRequest`] (the one model of a curve that the command line
//! and the viewer share, with its defaults) and how it is drawn.

mod curves;
mod decorations;
mod error;
mod fit;
mod lines;
mod models;
mod plots;
mod source;
pub mod spec;
mod surfaces;
mod validate;

pub use crate::draw::GpuJob;
pub use crate::shaders::eval::position_of;
pub use curves::{
    curve_points, default_reference, subscript, surface_curve_points, transport_frames,
};
pub use error::{in_scene_words, SceneError, SceneErrorKind};
pub use fit::fit_distance;
pub use lines::{line_of, with_line};
pub use models::{across_the_boosts, axis_trace, build_model, model_matrix, BuiltModel};
pub use source::parse;
pub use spec::{
    ArrowSpec, AxesSpec, Backend, CameraSpec, ColorBy, CurveSpec, LightSpec, Metric, ModelKind,
    ModelSpec, PlotSpec, PointSpec, PolylineSpec, ProjectionKind, SceneFile, Style, SurfaceKind,
    SurfaceSpec, View,
};
pub use validate::{text_char_allowed, validate, MAX_COORD};

use crate::color::Color;
use crate::draw::DrawList;
use glam::DVec3;
#[cfg(doc)]
use slerpscope_core::CurveRequest;
use slerpscope_core::{sample, Bezier, Coords, Curve, Point, SamplePlan, Space, Variant};
use validate::bad;

/// What the builders of each concern add to: the draw list, the labels and legend, the
/// sampled curves, and what the camera is fitted to.
#[derive(Default)]
struct Parts {
    list: DrawList,
    labels: Vec<Label>,
    /// The balls drawn at points (keys, inner points, samples, points): centre and radius.
    markers: Vec<(DVec3, f64)>,
    legend: Vec<(Color, String)>,
    curves: Vec<BuiltCurve>,
    /// Whether anything of the scene lives in Minkowski space (timelike x up).
    minkowski: bool,
    /// Coarse samples of every curve, for the camera's direction.
    camera_points: Vec<DVec3>,
}

/// The colour of `key`: the file's (`v`), else `default`.
fn color_or(key: &str, v: &Option<String>, default: Color) -> Result<Color, SceneError> {
    match v {
        Some(s) => Color::parse(s).map_err(|e| bad(key, e)),
        None => Ok(default),
    }
}

/// Builds a scene: validates it ([`validate`]), then adds its surfaces, curves, polylines,
/// points, arrows, axes and model, fits the camera and lays out the plot.
///
/// # Errors
/// A [`SceneError`] naming the key of the scene (`curve[0].keys: …`); its line is added by
/// [`SceneError::locate`] (or [`with_line`]) where the text is known.
pub fn build(file: &SceneFile) -> Result<Built, SceneError> {
    validate(file)?;
    let gpu = file.backend == Some(Backend::Gpu);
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
    let mut parts = Parts::default();
    for (i, s) in file.surface.iter().enumerate() {
        surfaces::add(&mut parts, i, s)?;
    }
    for (i, c) in file.curve.iter().enumerate() {
        curves::add(&mut parts, i, c, gpu)?;
    }
    for (i, p) in file.polyline.iter().enumerate() {
        decorations::polyline(&mut parts, i, p)?;
    }
    for (i, p) in file.point.iter().enumerate() {
        decorations::point(&mut parts, i, p)?;
    }
    for (i, a) in file.arrow.iter().enumerate() {
        decorations::arrow(&mut parts, i, a)?;
    }
    if let Some(ax) = &file.axes {
        decorations::axes(&mut parts, ax);
    }
    let model = models::place(&mut parts, file.model.as_ref())?;
    // Look at the curves from the side they are on (sphere scenes): the mean direction of
    // their samples from the centre of the scene ...
    let pts = &parts.camera_points;
    let mean: DVec3 = pts.iter().copied().sum::<DVec3>() / pts.len().max(1) as f64;
    // ... and from off the plane they lie in (the area vector Σ pᵢ × pᵢ₊₁), so that an arc is
    // not seen edge-on.
    let area: DVec3 = pts.windows(2).map(|w| w[0].cross(w[1])).sum();
    let show_legend = file.legend.unwrap_or(!parts.legend.is_empty());
    let legend_lines = if show_legend { parts.legend.len() } else { 0 };
    let band = crate::layout::free_band(size, legend_lines, file.title.as_deref());
    // the hyperbolic sphere's bowl (and not the de Sitter sphere's waist) is seen from above
    let shapes = &parts.list.shapes;
    let bowl = shapes
        .iter()
        .any(|s| matches!(s, crate::draw::SurfaceShape::Hyperbolic { .. }))
        && !shapes
            .iter()
            .any(|s| matches!(s, crate::draw::SurfaceShape::Lorentzian { .. }))
        || shapes.is_empty()
            && !parts.curves.is_empty()
            && parts
                .curves
                .iter()
                .all(|c| matches!(c.space, Space::Hyperbolic | Space::Split));
    // a split model with its axes is seen across the plane its curve boosts in
    let mut camera_spec = file.camera.clone();
    if let (Some(m), Some(bm)) = (&file.model, &model) {
        let c = &parts.curves[bm.curve];
        let free = camera_spec
            .as_ref()
            .is_none_or(|s| s.eye.is_none() && s.direction.is_none());
        if m.trace_axes == Some(true) && c.space == Space::Split && free {
            let mut s = camera_spec.unwrap_or_default();
            s.direction = Some(models::across_the_boosts(c).to_array());
            camera_spec = Some(s);
        }
    }
    let camera = fit::camera_for(
        camera_spec.as_ref(),
        &parts.list,
        parts.minkowski,
        size,
        mean,
        area,
        band,
        bowl,
    )?;
    decorations::lights(&mut parts, &file.light)?;
    let plot = match &file.plot {
        None => None,
        Some(p) => Some(plots::build(p, &parts.curves, size)?),
    };
    Ok(Built {
        list: parts.list,
        camera,
        size,
        background,
        title: file.title.clone(),
        labels: parts.labels,
        markers: parts.markers,
        legend: if show_legend {
            parts.legend
        } else {
            Vec::new()
        },
        curves: parts.curves,
        model,
        plot,
    })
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
    pub camera: crate::camera::Camera,
    pub size: (u32, u32),
    pub background: Color,
    pub title: Option<String>,
    pub labels: Vec<Label>,
    /// The balls drawn at points (keys, inner points, sample dots, points): centre and
    /// radius, which labels are placed around ([`crate::layout::place_labels`]).
    pub markers: Vec<(DVec3, f64)>,
    pub legend: Vec<(Color, String)>,
    /// The sampled curves (for plots, animations and tests): global parameters and points.
    pub curves: Vec<BuiltCurve>,
    pub model: Option<BuiltModel>,
    /// The plot laid under the picture, if any.
    pub plot: Option<crate::plot::Plot>,
}

impl Built {
    /// The size of the finished picture: the scene's, plus the plot under it.
    #[must_use]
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
    /// The time of each key (`0, 1, …, K−1` without `times`).
    pub key_times: Vec<f64>,
    pub color: Color,
    pub label: Option<String>,
    pub reference: DVec3,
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

/// The keys and scene of a chapter-4 curve, for figures: the projection chart and the
/// smoothing in its plane.
///
/// # Errors
/// A key off the quadric that cannot be projected, or a space without the projection method.
pub fn bezier_parts(space: Space, keys: &[Vec<f64>]) -> Result<Bezier, slerpscope_core::Error> {
    let pts = Point::parse_keys(space, keys, true)?;
    Bezier::new(&pts, Variant::default())
}

/// Samples of any curve (a helper for figures).
///
/// # Errors
/// `n = 0` or too many samples, or a sample the space refuses.
pub fn sampled(
    curve: &dyn Curve,
    n: usize,
) -> Result<(Vec<f64>, Vec<Coords>), slerpscope_core::Error> {
    let plan = SamplePlan::uniform(curve.segment_count(), n)?;
    sample(curve, &plan)
}

#[cfg(test)]
mod tests;
