//! Animations of a model turned along a curve: the frames (the model at q(t), the curve drawn
//! up to t, optionally the camera orbiting), rendered headlessly as RGBA images. Writing them
//! (GIF, numbered PNGs, MP4) is the application's business (`slerpscope::export`).

use crate::camera::Camera;
use crate::orbit::OrbitCamera;
use crate::picture::{resolve_jobs, PaintError, Painter};
use crate::renderer::{GpuScene, Offscreen, RenderError};
use crate::scene::{Built, ModelSpec, SceneFile};
use glam::Mat4;

/// Why the frames of an animation stopped: the renderer failed, the scene could not be
/// prepared for drawing (its GPU curves evaluated), or the caller's sink failed (its error
/// `E`, as it is).
#[derive(Debug, thiserror::Error)]
pub enum FrameError<E> {
    /// Making or reading back a picture failed.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// Preparing the scene's draw list failed (its GPU curves could not be evaluated).
    #[error(transparent)]
    Scene(PaintError),
    /// The sink refused a frame.
    #[error("{0}")]
    Sink(E),
}

impl From<FrameError<String>> for String {
    fn from(e: FrameError<String>) -> String {
        match e {
            FrameError::Sink(s) => s,
            FrameError::Scene(e) => e.to_string(),
            FrameError::Render(e) => e.to_string(),
        }
    }
}

/// How an animation is framed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timeline {
    pub frames: usize,
    /// Degrees the camera turns about its up axis over the whole animation.
    pub orbit_deg: f64,
}

/// One frame: the global parameter, the camera, the model matrix and the fraction of the
/// curve drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameState {
    pub t: f64,
    pub camera: Camera,
    pub model: Option<Mat4>,
    pub fraction: f32,
}

/// Prepares a scene for animation: a model (a default airplane on the first curve when the
/// scene has none), placed along the whole curve so that the camera is fitted to everywhere
/// it goes; [`one_model`] then keeps the single copy that the animation moves.
#[must_use]
pub fn animated_scene(mut file: SceneFile) -> SceneFile {
    let mut m = file.model.take().unwrap_or(ModelSpec {
        curve: Some(0),
        ..Default::default()
    });
    m.at = None;
    file.model = Some(m);
    file
}

/// Keeps only the first copy of the model of a built scene (the one an animation moves).
#[must_use]
pub fn one_model(mut built: Built) -> Built {
    built.list.models.truncate(1);
    built
}

impl Timeline {
    /// The state of frame `i` of `built` (which must have a model and a curve).
    #[must_use]
    pub fn frame(&self, built: &Built, i: usize) -> FrameState {
        let n = self.frames.max(2) - 1;
        let f = (i as f64 / n as f64).min(1.0);
        let (t, model, fraction) = match (&built.model, built.curves.first()) {
            (Some(m), _) => {
                let c = &built.curves[m.curve];
                // Uniform in key time: with uneven key times the model slows and speeds.
                let start = c.t.first().copied().unwrap_or(0.0);
                let end = c.t.last().copied().unwrap_or(0.0);
                let t = start + f * (end - start);
                let idx = c.t.partition_point(|&x| x < t - 1e-12).min(c.t.len() - 1);
                (
                    t,
                    Some(m.matrix_at(c, t)),
                    idx as f32 / (c.t.len() - 1).max(1) as f32,
                )
            }
            (None, Some(c)) => {
                let start = c.t.first().copied().unwrap_or(0.0);
                let end = c.t.last().copied().unwrap_or(0.0);
                (start + f * (end - start), None, f as f32)
            }
            (None, None) => (0.0, None, 1.0),
        };
        let mut orbit = OrbitCamera::from_camera(&built.camera);
        orbit.orbit(self.orbit_deg * f);
        let camera = if self.orbit_deg == 0.0 {
            built.camera
        } else {
            orbit.camera()
        };
        FrameState {
            t,
            camera,
            model,
            fraction,
        }
    }
}

/// The frames of one animation, rendered one at a time in any order: the targets, the
/// scene's draw list (its GPU curves evaluated once) and its GPU buffers are made once, each
/// frame only moves the model, the drawn part of the curve and the camera.
#[cfg_attr(target_arch = "wasm32", allow(dead_code))] // rendered only natively
pub struct FrameRenderer<'a> {
    painter: &'a Painter,
    built: &'a Built,
    timeline: Timeline,
    target: Offscreen,
    scene: GpuScene,
}

impl<'a> FrameRenderer<'a> {
    /// Prepares the frames of `built` along `timeline`.
    ///
    /// # Errors
    /// The targets cannot be made ([`FrameError::Render`]: a size beyond the device's limit,
    /// out of memory) or the scene's GPU curves cannot be evaluated ([`FrameError::Scene`]).
    pub fn new<E>(
        painter: &'a Painter,
        built: &'a Built,
        timeline: &Timeline,
    ) -> Result<FrameRenderer<'a>, FrameError<E>> {
        let (w, h) = built.size;
        let target = Offscreen::new(&painter.gpu, &painter.renderer, w, h)?;
        let list = resolve_jobs(&painter.gpu, || painter.evaluator(), &built.list)
            .map_err(FrameError::Scene)?;
        list.check_fits(&painter.gpu)?;
        let scene = painter
            .renderer
            .upload(&painter.gpu, &list, built.background);
        painter
            .gpu
            .check("uploading the scene")
            .map_err(RenderError::from)?;
        Ok(FrameRenderer {
            painter,
            built,
            timeline: *timeline,
            target,
            scene,
        })
    }

    /// The number of frames.
    #[must_use]
    pub fn len(&self) -> usize {
        self.timeline.frames
    }

    /// Whether the animation has no frames.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.timeline.frames == 0
    }

    /// Frame `i` as tightly packed RGBA8 (sRGB) rows, its text laid over it.
    ///
    /// # Errors
    /// The device failed to render or read back the picture.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn render(&mut self, i: usize) -> Result<Vec<u8>, RenderError> {
        let p = self.painter;
        let st = self.timeline.frame(self.built, i);
        if let Some(m) = st.model {
            self.scene.set_model(p.gpu.queue(), 0, m);
        }
        self.scene.set_curve_fraction(p.gpu.queue(), st.fraction);
        let mut px = self
            .target
            .try_render(&p.gpu, &p.renderer, &self.scene, &st.camera)?;
        if p.gpu.antialias == crate::Antialias::Fxaa {
            let (w, h) = self.built.size;
            crate::fxaa::fxaa(&mut px, w, h);
        }
        crate::picture::annotate_frame(&mut px, self.built, &st.camera, st.model);
        Ok(px)
    }
}

/// Renders every frame of `built`, calling `sink(i, rgba)` in order.
///
/// # Errors
/// The first failure of the renderer, of the evaluation of the scene's GPU curves, or of
/// `sink`; no frame is rendered after it.
#[cfg(not(target_arch = "wasm32"))]
pub fn render_frames<E>(
    painter: &Painter,
    built: &Built,
    timeline: &Timeline,
    mut sink: impl FnMut(usize, Vec<u8>) -> Result<(), E>,
) -> Result<(), FrameError<E>> {
    let mut frames = FrameRenderer::new(painter, built, timeline)?;
    for i in 0..frames.len() {
        let px = frames.render(i)?;
        sink(i, px).map_err(FrameError::Sink)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene;

    /// With key times the frames are uniform in key time, from the first key's time to the
    /// last's, so the model reaches each key at the frame of its time.
    #[test]
    fn frames_are_uniform_in_key_time() {
        let f = scene::parse(
            "backend = \"cpu\"\n[[curve]]\nspace = \"quaternion\"\nmethod = \"spline\"\nkeys = [[1,0,0,0],[0,1,0,0],[0.5,0.5,0.5,0.5]]\ntimes = [1, 1.5, 5]\nsamples = 140\n",
        )
        .unwrap();
        let built = one_model(scene::build(&animated_scene(f)).unwrap());
        let tl = Timeline {
            frames: 9,
            orbit_deg: 0.0,
        };
        let ts: Vec<f64> = (0..9).map(|i| tl.frame(&built, i).t).collect();
        assert_eq!(ts, vec![1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0]);
        // frame 1 is the time of key 1: the model is turned as key 1 says
        let c = &built.curves[0];
        let m = built.model.as_ref().unwrap();
        let k1 = c.t.iter().position(|&t| t == 1.5).unwrap();
        assert_eq!(c.points[k1], c.points[140]);
        assert_eq!(tl.frame(&built, 1).model, Some(m.matrix_at(c, c.t[140])));
    }
}
