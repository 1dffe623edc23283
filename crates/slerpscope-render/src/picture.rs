//! From a built scene to a finished picture: render, then lay the caption, the key labels and
//! the legend over it.

use super::color::Color;
use super::draw::{CurveSource, DrawList, GpuJob};
use super::eval::{EvalCurve, EvalError, Evaluator};
use super::gpu::{Gpu, GpuError};
use super::layout;
use super::plot::PlotError;
use super::renderer::{Offscreen, RenderError, Renderer, OFFSCREEN_FORMAT};
use super::scene::Built;
use super::text::Canvas;
use slerpscope_core::build_curve;

/// Why a picture of a built scene was not painted (or its GPU curves not evaluated): each
/// variant the error of the step that failed, as it is, with its own text.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PaintError {
    /// Making, filling or reading back the picture failed (a curve too long for the device,
    /// a size beyond the adapter's limit, the device's own errors).
    #[error(transparent)]
    Render(#[from] RenderError),
    /// A curve of the scene could not be evaluated by the compute shader.
    #[error(transparent)]
    Eval(#[from] EvalError),
    /// A curve of the scene to be evaluated on the GPU could not be built from its keys.
    #[error(transparent)]
    Curve(#[from] slerpscope_core::Error),
    /// The plot under the picture could not be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// The pixels could not be encoded as PNG ([`png_bytes`]).
    #[error("cannot encode the PNG: {0}")]
    Png(image::ImageError),
}

impl From<GpuError> for PaintError {
    fn from(e: GpuError) -> PaintError {
        PaintError::Render(RenderError::Gpu(e))
    }
}

impl From<PaintError> for String {
    fn from(e: PaintError) -> String {
        e.to_string()
    }
}

/// A device with its offscreen renderer, reused for many pictures.
pub struct Painter {
    pub gpu: Gpu,
    pub renderer: Renderer,
    evaluator: std::sync::OnceLock<Evaluator>,
    /// The targets of the last picture, reused by the next one of the same size (the
    /// figures are 37 pictures of two sizes: no fresh 4x MSAA targets for each).
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))] // painted only natively
    targets: std::sync::Mutex<Option<Offscreen>>,
}

/// Replaces every curve of `list` that is still to be evaluated by the compute shader with
/// the GPU buffers the shader writes (no read-back). `evaluator` is asked for only when
/// there is such a curve (building the compute pipelines costs a software rasteriser 15 ms).
///
/// # Errors
/// [`PaintError::Curve`]: a job's curve cannot be built from its keys;
/// [`PaintError::Eval`]: the compute shader cannot evaluate it (range, memory, device).
pub fn resolve_jobs<'e>(
    gpu: &Gpu,
    evaluator: impl Fn() -> &'e Evaluator,
    list: &DrawList,
) -> Result<DrawList, PaintError> {
    let run = |job: &GpuJob| -> Result<Vec<CurveSource>, PaintError> {
        let curve = build_curve(job.method, &job.keys, job.variant)?;
        let ec = EvalCurve {
            curve: &curve,
            plan: &job.plan,
            reference: job.reference,
            stereographic: job.stereographic,
            color: job.color.linear(),
        };
        Ok(evaluator()
            .points(gpu, &ec)?
            .into_iter()
            .map(|(buffer, count)| CurveSource::Gpu {
                buffer,
                offset: 0,
                count,
            })
            .collect())
    };
    let mut out = list.clone();
    out.tubes.clear();
    for (src, r, sides, c) in &list.tubes {
        match src {
            CurveSource::Job(j) => out
                .tubes
                .extend(run(j)?.into_iter().map(|s| (s, *r, *sides, *c))),
            s => out.tubes.push((s.clone(), *r, *sides, *c)),
        }
    }
    out.lines.clear();
    for (src, c) in &list.lines {
        match src {
            CurveSource::Job(j) => out.lines.extend(run(j)?.into_iter().map(|s| (s, *c))),
            s => out.lines.push((s.clone(), *c)),
        }
    }
    Ok(out)
}

impl Painter {
    #[must_use]
    pub fn new(gpu: Gpu) -> Painter {
        let renderer = Renderer::new(&gpu, OFFSCREEN_FORMAT);
        Self::with_renderer(gpu, renderer)
    }

    /// A painter drawing with `renderer` (made for [`OFFSCREEN_FORMAT`] on `gpu`; one
    /// without vertex storage, say, as a browser's WebGL2 has it).
    #[must_use]
    pub fn with_renderer(gpu: Gpu, renderer: Renderer) -> Painter {
        Painter {
            gpu,
            renderer,
            evaluator: Default::default(),
            targets: Default::default(),
        }
    }

    /// The compute pipelines (built on first use).
    pub fn evaluator(&self) -> &Evaluator {
        self.evaluator.get_or_init(|| Evaluator::new(&self.gpu))
    }

    /// Renders a scene to RGBA8 with its text (and its plot under it), at
    /// [`Built::output_size`].
    ///
    /// # Errors
    /// The first step that failed, as a [`PaintError`]: the picture cannot be made (size,
    /// memory), a GPU curve cannot be evaluated, a CPU curve is too long for the device, the
    /// device reported an error, or the plot cannot be drawn.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn paint(&self, scene: &Built) -> Result<Vec<u8>, PaintError> {
        let (w, h) = scene.size;
        let mut targets = self.targets.lock().unwrap_or_else(|e| e.into_inner());
        let target = match targets.take() {
            Some(t) if t.size == (w, h) => t,
            _ => Offscreen::new(&self.gpu, &self.renderer, w, h)?,
        };
        let list = resolve_jobs(&self.gpu, || self.evaluator(), &scene.list)?;
        list.check_fits(&self.gpu)?;
        let gs = self.renderer.upload(&self.gpu, &list, scene.background);
        self.gpu.check("uploading the scene")?;
        let mut px = target.try_render(&self.gpu, &self.renderer, &gs, &scene.camera)?;
        *targets = Some(target);
        drop(targets);
        if self.gpu.antialias == crate::Antialias::Fxaa {
            crate::fxaa::fxaa(&mut px, w, h);
        }
        annotate(&mut px, scene);
        if let Some(p) = &scene.plot {
            // the plot under the picture, same width (RGBA rows append)
            px.extend_from_slice(&p.rgba()?);
        }
        Ok(px)
    }
}

/// Draws the labels, legend and caption of `scene` onto its rendered pixels.
pub fn annotate(px: &mut [u8], scene: &Built) {
    annotate_with(px, scene, &scene.camera)
}

/// [`annotate`] for a picture taken with another camera (animations, the viewer). The
/// positions come from [`crate::layout`]: labels placed where they overprint nothing, the
/// legend at the top left, the caption at the bottom.
pub fn annotate_with(px: &mut [u8], scene: &Built, camera: &super::camera::Camera) {
    annotate_frame(px, scene, camera, None)
}

/// [`annotate_with`] for a frame whose (first) model is drawn with the matrix `model`
/// instead of the scene's: the labels give way to the model where the frame draws it, so
/// that a frame is annotated as the still picture of that moment.
pub fn annotate_frame(
    px: &mut [u8],
    scene: &Built,
    camera: &super::camera::Camera,
    model: Option<glam::Mat4>,
) {
    let (w, h) = scene.size;
    let size = layout::font_px(w, h);
    let halo = Some(scene.background);
    let ink = Color::rgb(0.1, 0.1, 0.12);
    let mut canvas = Canvas {
        pixels: px,
        width: w,
        height: h,
    };
    for l in placed_labels_with(scene, camera, model) {
        canvas.text(l.x, l.y, size, &l.text, l.color, halo);
    }
    if let Some(lb) = layout::legend_box(&scene.legend, size) {
        let r = lb.rect;
        canvas.fill_rect(
            r.x0 as i32,
            r.y0 as i32,
            (r.x1 - r.x0) as i32,
            (r.y1 - r.y0) as i32,
            scene.background.with_alpha(0.85),
        );
        for (i, (c, t)) in scene.legend.iter().enumerate() {
            let y = r.y0 + lb.pad + (i as f32 + 0.75) * lb.line;
            canvas.fill_rect(
                (r.x0 + lb.pad) as i32,
                (y - 0.45 * size) as i32,
                (2.0 * size) as i32,
                (0.3 * size).max(3.0) as i32,
                *c,
            );
            canvas.text(
                r.x0 + lb.pad + 2.6 * size,
                y,
                size,
                &layout::typeset(t),
                ink,
                None,
            );
        }
    }
    if let Some(t) = &scene.title {
        for (l, y) in layout::caption(t, size, w, h) {
            canvas.text_centred(0.5 * w as f32, y, size * 1.05, &l, ink, halo);
        }
    }
}

/// The labels of `scene` seen by `camera`, placed by [`layout::place_labels`] among its
/// markers, curves, legend and caption.
#[must_use]
pub fn placed_labels(scene: &Built, camera: &super::camera::Camera) -> Vec<layout::PlacedLabel> {
    placed_labels_with(scene, camera, None)
}

/// [`placed_labels`] with the first model drawn with the matrix `model`, if given.
fn placed_labels_with(
    scene: &Built,
    camera: &super::camera::Camera,
    model: Option<glam::Mat4>,
) -> Vec<layout::PlacedLabel> {
    let labels: Vec<_> = scene
        .labels
        .iter()
        .map(|l| (l.at, l.text.as_str(), l.color))
        .collect();
    let samples = scene
        .curves
        .iter()
        .flat_map(|c| {
            let step = (c.positions.len() / 400).max(1);
            c.positions.iter().step_by(step).copied()
        })
        .collect();
    // the models' triangles, in world space
    let solids = scene
        .list
        .models
        .iter()
        .enumerate()
        .map(|(i, (mesh, m))| (mesh, if i == 0 { model.unwrap_or(*m) } else { *m }))
        .flat_map(|(mesh, m)| {
            let at = move |i: u32| {
                m.transform_point3(glam::Vec3::from(mesh.vertices[i as usize].pos))
                    .as_dvec3()
            };
            mesh.indices
                .chunks_exact(3)
                .map(move |t| [at(t[0]), at(t[1]), at(t[2])])
        })
        .collect();
    let scenery = layout::Scenery {
        size: scene.size,
        legend: &scene.legend,
        title: scene.title.as_deref(),
        markers: &scene.markers,
        samples,
        solids,
    };
    layout::place_labels(&labels, &scenery, camera)
}

/// Encodes RGBA8 pixels as PNG.
///
/// # Errors
/// [`PaintError::Png`]: the encoder refused the pixels (fewer than `w × h × 4` bytes).
pub fn png_bytes(px: &[u8], w: u32, h: u32) -> Result<Vec<u8>, PaintError> {
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image_rgba(px, w, h)
        .map_err(PaintError::Png)?;
    Ok(out)
}

trait WriteRgba {
    fn write_image_rgba(self, px: &[u8], w: u32, h: u32) -> image::ImageResult<()>;
}

impl<W: std::io::Write> WriteRgba for image::codecs::png::PngEncoder<W> {
    fn write_image_rgba(self, px: &[u8], w: u32, h: u32) -> image::ImageResult<()> {
        use image::ImageEncoder;
        self.write_image(px, w, h, image::ExtendedColorType::Rgba8)
    }
}
