//! The viewer's state, shared by the native window and the browser's canvas: the scene as
//! given, the panel's edit of its first curve, the camera, the playback, and the scene
//! (re)built from them.

use super::error::ViewError;
use super::passes::Gfx;
use crate::render::camera::Camera;
use crate::render::orbit::{Action, Input, OrbitCamera, Playback};
use crate::render::picture::{annotate_frame, png_bytes, resolve_jobs};
use crate::render::renderer::{Offscreen, Renderer, OFFSCREEN_FORMAT};
use crate::render::scene::{
    self, Backend, CurveSpec, ModelSpec, SceneFile, SurfaceKind, SurfaceSpec,
};
use crate::{angular_velocity, CurveRequest, KeyTimes, Method, Metric, Space};
use std::path::PathBuf;
use web_time::Instant;

/// How the viewer runs.
#[derive(Clone, Debug)]
pub struct Options {
    /// Render this many frames, save the last one to `screenshot`, and exit.
    pub frames: Option<u64>,
    pub screenshot: Option<PathBuf>,
    /// Turn the camera by this many degrees per frame (scripted orbit, for tests).
    pub orbit_per_frame: f64,
    /// Start with the playback running.
    pub play: bool,
    pub size: (u32, u32),
    /// Show the panel (`false`: the picture alone, the web page's `panel=off`).
    pub panel: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            frames: None,
            screenshot: None,
            orbit_per_frame: 0.0,
            play: false,
            size: (1280, 800),
            panel: true,
        }
    }
}

/// The editable state of the panel: the first curve of the scene and the display toggles.
#[derive(Clone, Debug, PartialEq)]
pub struct Edit {
    /// The curve being edited, with the defaults every curve request shares.
    pub curve: CurveRequest,
    pub show_surface: bool,
    pub show_grid: bool,
    pub show_cone: bool,
    pub show_inner: bool,
    pub show_model: bool,
    /// The key times as edited (`None`: `0, 1, …, K−1`); checked when the scene is rebuilt.
    pub times: Option<Vec<f64>>,
    /// Why the last edit could not be drawn (the last good curve stays).
    pub error: Option<ViewError>,
}

/// The scene `text` named `name`, parsed and checked to build: its error as the command line
/// words it for a file of that name (`name: curve[0].keys: … (line 7)`).
///
/// # Errors
/// The scene does not parse or cannot be built ([`ViewError::Scene`]).
pub fn checked_scene(name: &str, text: &str) -> Result<SceneFile, ViewError> {
    let placed = |error: scene::SceneError| ViewError::Scene {
        name: name.to_string(),
        error: Box::new(error),
    };
    let f = scene::parse(text).map_err(placed)?;
    scene::build(&f).map_err(|e| placed(e.locate(text)))?;
    Ok(f)
}

/// The scenes of `examples/`, by file stem: the panel's menu and the web page's
/// `?scene=`.
pub const EXAMPLES: [(&str, &str); 8] = [
    (
        "squad-sphere",
        include_str!("../../examples/squad-sphere.toml"),
    ),
    (
        "msquad-hyperbolic",
        include_str!("../../examples/msquad-hyperbolic.toml"),
    ),
    (
        "bezier-desitter",
        include_str!("../../examples/bezier-desitter.toml"),
    ),
    (
        "slerp-with-velocity",
        include_str!("../../examples/slerp-with-velocity.toml"),
    ),
    (
        "airplane-quaternion",
        include_str!("../../examples/airplane-quaternion.toml"),
    ),
    (
        "boost-split",
        include_str!("../../examples/boost-split.toml"),
    ),
    (
        "stereographic",
        include_str!("../../examples/stereographic.toml"),
    ),
    (
        "times-squad-spline",
        include_str!("../../examples/times-squad-spline.toml"),
    ),
];

/// Example keys for a space (the panel's "example keys").
pub fn example_keys(space: Space) -> Vec<Vec<f64>> {
    match space {
        Space::Quaternion => vec![
            vec![1.0, 0.0, 0.0, 0.0],
            vec![0.7, 0.7, 0.0, 0.0],
            vec![0.5, 0.5, 0.5, 0.5],
            vec![0.7, 0.0, 0.7, 0.0],
        ],
        Space::Sphere => vec![
            vec![0.6403, -0.7631, -0.0872],
            vec![0.7849, -0.366, 0.5],
            vec![0.4698, 0.671, 0.5736],
            vec![0.6645, 0.6645, -0.342],
        ],
        Space::Split => vec![
            vec![1.0, 0.0, 0.0, 0.0],
            vec![1.1276, 0.0, 0.5211, 0.0],
            vec![1.1276, 0.3, 0.0, 0.5],
            vec![1.0, 0.2, 0.2, 0.0],
        ],
        Space::Hyperbolic => vec![
            vec![1.5431, 0.9, -0.8511],
            vec![1.1545, 0.5674, 0.1150],
            vec![1.6685, 0.7753, 1.0921],
            vec![1.3836, -0.3115, 0.9068],
        ],
        Space::Lorentzian => vec![
            vec![-0.7, 1.1469, -0.4180],
            vec![0.35, 1.0, 0.3620],
            vec![1.0, 0.8216, 1.1534],
            vec![0.15, -0.1801, 1.0003],
        ],
    }
}

impl Edit {
    /// From the first curve of a scene (or an example when it has none).
    pub fn from_scene(f: &SceneFile) -> Edit {
        let c = f.curve.first().cloned().unwrap_or_else(|| {
            let mut req =
                CurveRequest::new(Space::Sphere, Method::Squad, example_keys(Space::Sphere));
            req.normalize = true;
            CurveSpec::new(req)
        });
        let curve = c.request();
        Edit {
            show_surface: !f.surface.is_empty() || f.curve.is_empty(),
            show_grid: f
                .surface
                .iter()
                .filter(|s| s.kind != SurfaceKind::LightCone)
                .all(|s| s.grid.unwrap_or(true)),
            show_cone: f.surface.iter().any(|s| s.kind == SurfaceKind::LightCone),
            show_inner: c.show_inner.unwrap_or(false),
            show_model: f.model.is_some() || curve.space.is_group(),
            times: curve.times.as_ref().map(|t| t.as_slice().to_vec()),
            curve,
            error: None,
        }
    }

    /// The scene: `base` with its first curve replaced by the edited one, the toggles applied,
    /// and one model copy (moved by the playback).
    pub fn to_scene(&self, base: &SceneFile) -> SceneFile {
        let mut f = base.clone();
        let r = &self.curve;
        let mut c = match f.curve.first() {
            Some(c) => c.clone(),
            None => CurveSpec::new(r.clone()),
        };
        c.space = r.space;
        c.method = r.method;
        c.variant = Some(r.variant);
        c.samples = Some(r.samples);
        c.reparam = Some(r.reparam);
        c.normalize = Some(r.normalize);
        c.keys = r.keys.clone();
        // Invalid times never reach a scene: `App::rebuild` refuses the edit first.
        c.times = self.times.clone().and_then(|t| KeyTimes::new(t).ok());
        c.show_inner = Some(self.show_inner && r.method == Method::Squad);
        if f.curve.is_empty() {
            f.curve.push(c);
        } else {
            f.curve[0] = c;
        }
        let kind = SurfaceKind::of(r.space);
        f.surface.retain(|s| s.kind != SurfaceKind::LightCone);
        if f.surface.is_empty() || !f.surface.iter().any(|s| s.kind == kind) {
            f.surface.retain(|s| {
                !matches!(
                    s.kind,
                    SurfaceKind::Sphere | SurfaceKind::Hyperbolic | SurfaceKind::Lorentzian
                )
            });
            f.surface.push(SurfaceSpec::new(kind));
        }
        if !self.show_surface {
            f.surface.clear();
        }
        if self.show_cone && r.space.is_minkowski() {
            f.surface.push(SurfaceSpec {
                grid: Some(false),
                ..SurfaceSpec::new(SurfaceKind::LightCone)
            });
        }
        for s in &mut f.surface {
            s.grid = Some(self.show_grid && s.kind != SurfaceKind::LightCone);
        }
        f.model = if self.show_model {
            let mut m = f.model.clone().unwrap_or(ModelSpec {
                curve: Some(0),
                ..Default::default()
            });
            m.at = None; // copies along the curve for the camera fit; the viewer keeps one
            Some(m)
        } else {
            None
        };
        f
    }
}

/// The viewer.
pub(super) struct App {
    pub base: SceneFile,
    /// The name the scene's errors are placed under (`squad-sphere.toml: curve[0]…`) and its
    /// text (for line numbers).
    pub source: Option<(String, String)>,
    pub edit: Edit,
    pub opts: Options,
    pub gfx: Option<Gfx>,
    pub orbit: Option<OrbitCamera>,
    pub input: Input,
    pub play: Playback,
    pub start: Instant,
    pub last_frame: Instant,
    pub frames: u64,
    /// When the first frame was drawn (for the frame rate `--frames` reports).
    pub first_frame: Option<Instant>,
    /// The camera and playback time of the last frame drawn (a change means the view moves).
    pub last_view: Option<(Camera, f64)>,
    /// The error that ended the run (natively; the page shows its errors instead).
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    pub error: Option<String>,
    pub status: String,
}

impl App {
    pub fn new(scene: SceneFile, source: Option<(String, String)>, opts: Options) -> App {
        let edit = Edit::from_scene(&scene);
        let mut play = Playback::new(0.0);
        play.playing = opts.play;
        App {
            base: scene,
            source,
            edit,
            play,
            opts,
            gfx: None,
            orbit: None,
            input: Input::default(),
            start: Instant::now(),
            last_frame: Instant::now(),
            frames: 0,
            first_frame: None,
            last_view: None,
            error: None,
            status: String::new(),
        }
    }

    /// Shows the scene `text` named `name` (an example from the menu, a file dropped on the
    /// page), its camera fitted anew. A scene that cannot be drawn leaves the last one
    /// on screen, and its error — the command line's line for the same file, `name:` and
    /// the key — in the panel.
    ///
    /// # Errors
    /// The scene does not parse or cannot be built, or its curves cannot be drawn.
    pub fn load(&mut self, name: &str, text: &str) -> Result<(), ViewError> {
        match checked_scene(name, text) {
            Ok(f) => {
                self.edit = Edit::from_scene(&f);
                self.base = f;
                self.source = Some((name.to_string(), text.to_string()));
                self.orbit = None;
                self.rebuild();
                match self.edit.error.clone() {
                    Some(e) => Err(e),
                    None => Ok(()),
                }
            }
            Err(e) => {
                self.edit.error = Some(e.clone());
                Err(e)
            }
        }
    }

    /// (Re)builds the scene from the edit; on error keeps the last good one.
    pub fn rebuild(&mut self) {
        let Some(g) = self.gfx.as_mut() else { return };
        if let Some(Err(e)) = self.edit.times.clone().map(KeyTimes::new) {
            self.edit.error = Some(ViewError::Times(e));
            return;
        }
        let mut f = self.edit.to_scene(&self.base);
        f.size = Some([g.config.width, g.config.height]);
        // the compute shader where the device has one (not WebGL2)
        f.backend = Some(if g.evaluator.is_some() {
            Backend::Gpu
        } else {
            Backend::Cpu
        });
        let unedited = self.edit == Edit::from_scene(&self.base);
        let source = self.source.as_ref().filter(|_| unedited);
        match scene::build(&f)
            .map_err(|e| match source {
                // the scene as given: its error as the command line words it
                Some((name, text)) => ViewError::Scene {
                    name: name.clone(),
                    error: Box::new(e.locate(text)),
                },
                None => ViewError::Edit(Box::new(e)),
            })
            .map(crate::render::animation::one_model)
            .and_then(|b| {
                let list = match &g.evaluator {
                    Some(ev) => resolve_jobs(&g.gpu, || ev, &b.list)
                        .map_err(|e| ViewError::Draw(std::sync::Arc::new(e)))?,
                    None => b.list.clone(),
                };
                let gs = g.renderer.upload(&g.gpu, &list, b.background);
                Ok((b, gs))
            }) {
            Ok((b, gs)) => {
                let end = b
                    .curves
                    .first()
                    .and_then(|c| c.t.last().copied())
                    .unwrap_or(0.0);
                if self.orbit.is_none() {
                    self.orbit = Some(OrbitCamera::from_camera(&b.camera));
                }
                if (self.play.end - end).abs() > 1e-12 {
                    let playing = self.play.playing;
                    self.play = Playback::new(end);
                    self.play.playing = playing;
                }
                g.scene = Some((b, gs));
                self.edit.error = None;
            }
            Err(e) => self.edit.error = Some(e),
        }
    }

    pub fn camera(&self) -> Option<Camera> {
        self.orbit.map(|o| o.camera())
    }

    /// Turns the camera and the playback as `a` says (quitting and screenshots are the
    /// shell's).
    pub fn apply(&mut self, a: Action) {
        let h = self.gfx.as_ref().map_or(600.0, |g| g.config.height as f64);
        if let Some(o) = self.orbit.as_mut() {
            match a {
                Action::Rotate(dx, dy) => o.rotate(dx, dy),
                Action::Pan(dx, dy) => o.pan(dx, dy, h),
                Action::Zoom(l) => o.zoom(l),
                Action::Reset => o.reset(),
                _ => {}
            }
        }
        self.play.apply(a);
    }

    /// Model and curve of the current playback time.
    pub fn update_scene(&mut self) {
        let t = self.play.t;
        let Some(g) = self.gfx.as_mut() else { return };
        let Some((b, gs)) = g.scene.as_mut() else {
            return;
        };
        if let (Some(m), Some(c)) = (&b.model, b.curves.first()) {
            gs.set_model(g.gpu.queue(), 0, m.matrix_at(c, t));
        }
    }

    /// The scene as the window shows it (without the panel), rendered offscreen, with its
    /// labels, as PNG bytes: drawn now, read back by the future (which owns what it needs:
    /// in a browser the read-back completes in a later task).
    pub fn screenshot_png(
        &self,
    ) -> Result<impl std::future::Future<Output = Result<Vec<u8>, String>> + 'static, String> {
        let g = self.gfx.as_ref().ok_or("no window")?;
        let (b, _) = g.scene.as_ref().ok_or("nothing to draw")?;
        let cam = self.camera().ok_or("no camera")?;
        let (w, h) = (g.config.width, g.config.height);
        let gpu = g.gpu.clone();
        let r = Renderer::new(&gpu, OFFSCREEN_FORMAT);
        let target = Offscreen::new(&gpu, &r, w, h)?;
        let list = match &g.evaluator {
            Some(ev) => resolve_jobs(&gpu, || ev, &b.list)?,
            None => b.list.clone(),
        };
        let mut gs = r.upload(&gpu, &list, b.background);
        let model = match (&b.model, b.curves.first()) {
            (Some(m), Some(c)) => Some(m.matrix_at(c, self.play.t)),
            _ => None,
        };
        if let Some(m) = model {
            gs.set_model(gpu.queue(), 0, m);
        }
        let b = b.clone();
        Ok(async move {
            let mut px = target.render_async(&gpu, &r, &gs, &cam).await?;
            if gpu.antialias == crate::render::Antialias::Fxaa {
                crate::render::fxaa::fxaa(&mut px, w, h);
            }
            annotate_frame(&mut px, &b, &cam, model);
            Ok(png_bytes(&px, w, h)?)
        })
    }

    /// t, q(t) and the angular velocity at t.
    pub fn info(&self) -> String {
        let Some((b, _)) = self.gfx.as_ref().and_then(|g| g.scene.as_ref()) else {
            return String::new();
        };
        let Some(c) = b.curves.first() else {
            return String::new();
        };
        let i =
            c.t.partition_point(|&x| x < self.play.t - 1e-12)
                .min(c.t.len() - 1);
        let q = &c.points[i][4 - c.space.dim()..];
        let v = angular_velocity(
            c.space,
            &c.points[i.saturating_sub(1)..(i + 2).min(c.points.len())],
            Metric::Intrinsic,
        );
        let vi = if i == 0 { v[0] } else { v[1.min(v.len() - 1)] };
        format!(
            "t = {:.3}\nq(t) = ({})\nangular velocity ≈ {:.4} per sample\n{}",
            c.t[i],
            q.iter()
                .map(|x| format!("{x:.4}"))
                .collect::<Vec<_>>()
                .join(", "),
            vi,
            self.status
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edits_become_scenes() {
        let f = scene::parse("[[surface]]\nkind = \"sphere\"\n[[curve]]\nspace = \"sphere\"\nmethod = \"slerp\"\nkeys = [[1,0,0],[0,1,0]]\n").unwrap();
        let mut e = Edit::from_scene(&f);
        assert_eq!(
            (e.curve.space, e.curve.method, e.curve.keys.len()),
            (Space::Sphere, Method::Slerp, 2)
        );
        e.curve.space = Space::Hyperbolic;
        e.curve.keys = example_keys(Space::Hyperbolic);
        e.curve.normalize = true;
        e.show_cone = true;
        let s = e.to_scene(&f);
        assert!(
            s.surface.iter().any(|s| s.kind == SurfaceKind::Hyperbolic)
                && s.surface.iter().any(|s| s.kind == SurfaceKind::LightCone)
        );
        assert!(scene::build(&s).is_ok());
        // key times travel into the scene and out of it
        e.times = Some(vec![0.0, 0.25, 1.0, 3.0]);
        let s = e.to_scene(&f);
        assert_eq!(
            s.curve[0].times.as_ref().map(|t| t.as_slice().to_vec()),
            e.times
        );
        assert_eq!(Edit::from_scene(&s).times, e.times);
        assert!(scene::build(&s).is_ok());
        e.times = None;
        // a bad edit is an error of the scene, which the viewer shows and survives
        e.curve.keys[1] = vec![1.0, 2.0];
        assert!(scene::build(&e.to_scene(&f))
            .unwrap_err()
            .to_string()
            .contains("key 1"));
    }
}
