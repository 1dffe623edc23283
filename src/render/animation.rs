//! Animations of a model turned along a curve: the frames (the model at q(t), the curve drawn
//! up to t, optionally the camera orbiting), rendered headlessly, written as an animated GIF,
//! a directory of numbered PNGs, or an MP4 through an `ffmpeg` on the PATH.

use super::camera::Camera;
use super::orbit::OrbitCamera;
use super::picture::{annotate_with, png_bytes, resolve_jobs, Painter};
use super::renderer::Offscreen;
use super::scene::{Built, ModelSpec, SceneFile};
use crate::outfile::{self, Target, TempDir, TempFile};
use glam::Mat4;
use std::io::Write;
use std::path::{Path, PathBuf};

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
pub fn one_model(mut built: Built) -> Built {
    built.list.models.truncate(1);
    built
}

impl Timeline {
    /// The state of frame `i` of `built` (which must have a model and a curve).
    pub fn frame(&self, built: &Built, i: usize) -> FrameState {
        let n = self.frames.max(2) - 1;
        let f = (i as f64 / n as f64).min(1.0);
        let (t, model, fraction) = match (&built.model, built.curves.first()) {
            (Some(m), _) => {
                let c = &built.curves[m.curve];
                let end = c.t.last().copied().unwrap_or(0.0);
                let t = f * end;
                let idx = c.t.partition_point(|&x| x < t - 1e-12).min(c.t.len() - 1);
                (
                    t,
                    Some(m.matrix_at(c, t)),
                    idx as f32 / (c.t.len() - 1).max(1) as f32,
                )
            }
            (None, Some(c)) => (f * c.t.last().copied().unwrap_or(0.0), None, f as f32),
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

/// Renders every frame of `built`, calling `sink(i, rgba)` in order.
pub fn render_frames(
    painter: &Painter,
    built: &Built,
    timeline: &Timeline,
    mut sink: impl FnMut(usize, Vec<u8>) -> Result<(), String>,
) -> Result<(), String> {
    let (w, h) = built.size;
    let target = Offscreen::new(&painter.gpu, &painter.renderer, w, h)?;
    let list = resolve_jobs(&painter.gpu, painter.evaluator(), &built.list)?;
    list.check_fits(&painter.gpu)?;
    let mut gs = painter
        .renderer
        .upload(&painter.gpu, &list, built.background);
    painter.gpu.check("uploading the scene")?;
    for i in 0..timeline.frames {
        let st = timeline.frame(built, i);
        if let Some(m) = st.model {
            gs.set_model(&painter.gpu.queue, 0, m);
        }
        gs.set_curve_fraction(&painter.gpu.queue, st.fraction);
        let mut px = target.try_render(&painter.gpu, &painter.renderer, &gs, &st.camera)?;
        annotate_with(&mut px, built, &st.camera);
        sink(i, px)?;
    }
    Ok(())
}

/// The output kinds of `animate`.
#[derive(Clone, Debug, PartialEq)]
pub enum Output {
    Gif(PathBuf),
    /// `dir/name.png` → the directory `dir/name/` of `frame-0000.png` …
    Frames(PathBuf),
    Mp4(PathBuf),
}

impl Output {
    /// From the output path, checking up front what can be checked: the extension, an
    /// existing frame directory, ffmpeg for MP4.
    pub fn from_path(p: &Path) -> Result<Output, String> {
        let ext = p
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .unwrap_or_default();
        match ext.as_str() {
            "gif" => {
                outfile::target(p)?;
                Ok(Output::Gif(p.to_path_buf()))
            }
            "png" => {
                let dir = p.with_extension("");
                if std::fs::symlink_metadata(&dir).is_ok() {
                    return Err(format!("the frame directory '{}' already exists; remove it or choose another --output", dir.display()));
                }
                Ok(Output::Frames(dir))
            }
            "mp4" => {
                if !ffmpeg_available() {
                    return Err("writing .mp4 needs an ffmpeg binary on the PATH (apt-get install ffmpeg), or use --output anim.gif".into());
                }
                outfile::target(p)?;
                Ok(Output::Mp4(p.to_path_buf()))
            }
            _ => Err(format!(
                "the output '{}' must end in .gif, .png (a directory of numbered frames) or .mp4",
                p.display()
            )),
        }
    }
}

fn ffmpeg_available() -> bool {
    std::process::Command::new("ffmpeg")
        .arg("-version")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// Writes the animation; nothing is left behind on error.
pub fn write(
    painter: &Painter,
    built: &Built,
    timeline: &Timeline,
    fps: f64,
    out: &Output,
    mut progress: impl FnMut(usize),
) -> Result<(), String> {
    let (w, h) = built.size;
    match out {
        Output::Gif(path) => outfile::write_file(path, ".gif", |file| {
            let mut enc = image::codecs::gif::GifEncoder::new_with_speed(file, 10);
            enc.set_repeat(image::codecs::gif::Repeat::Infinite)
                .map_err(|e| e.to_string())?;
            let delay =
                image::Delay::from_numer_denom_ms((1000.0 / fps).round().max(1.0) as u32, 1);
            render_frames(painter, built, timeline, |i, px| {
                let img = image::RgbaImage::from_raw(w, h, px).ok_or("bad frame size")?;
                enc.encode_frame(image::Frame::from_parts(img, 0, 0, delay))
                    .map_err(|e| format!("cannot encode the GIF: {e}"))?;
                progress(i);
                Ok(())
            })
        }),
        Output::Frames(dir) => {
            let tmp = TempDir::beside(dir)?;
            render_frames(painter, built, timeline, |i, px| {
                tmp.write(&format!("frame-{i:04}.png"), &png_bytes(&px, w, h)?)?;
                progress(i);
                Ok(())
            })?;
            tmp.commit()
        }
        Output::Mp4(path) => {
            // ffmpeg writes a file by name: beside the target, or in the temporary directory
            // when the target is a device or a FIFO (then copied into it)
            let target = outfile::target(path)?;
            let tmp = match &target {
                Target::Replace(dest) => TempFile::beside(dest, ".mp4")?,
                Target::Direct(_) => TempFile::beside(&std::env::temp_dir().join("x.mp4"), ".mp4")?,
            };
            let mut child = std::process::Command::new("ffmpeg")
                .args([
                    "-loglevel",
                    "error",
                    "-y",
                    "-f",
                    "rawvideo",
                    "-pix_fmt",
                    "rgba",
                    "-s",
                    &format!("{w}x{h}"),
                    "-r",
                    &format!("{fps}"),
                    "-i",
                    "-",
                    "-c:v",
                    "libx264",
                    "-pix_fmt",
                    "yuv420p",
                ])
                .arg(tmp.path())
                .stdin(std::process::Stdio::piped())
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .map_err(|e| format!("cannot run ffmpeg: {e}"))?;
            let mut stdin = child.stdin.take().ok_or("cannot talk to ffmpeg")?;
            let res = render_frames(painter, built, timeline, |i, px| {
                stdin
                    .write_all(&px)
                    .map_err(|e| format!("ffmpeg stopped reading frames: {e}"))?;
                progress(i);
                Ok(())
            });
            drop(stdin);
            let out = child
                .wait_with_output()
                .map_err(|e| format!("ffmpeg failed: {e}"))?;
            res?;
            if !out.status.success() {
                let msg = String::from_utf8_lossy(&out.stderr);
                return Err(format!(
                    "ffmpeg failed: {}",
                    msg.lines().next().unwrap_or("no message")
                ));
            }
            match target {
                Target::Replace(_) => tmp.commit(),
                Target::Direct(dest) => {
                    let mut src = tmp.as_file();
                    std::io::Seek::rewind(&mut src)
                        .map_err(|e| format!("cannot read the video: {e}"))?;
                    let mut out = std::fs::OpenOptions::new()
                        .write(true)
                        .open(&dest)
                        .map_err(|e| format!("cannot open the output '{}': {e}", path.display()))?;
                    std::io::copy(&mut src, &mut out)
                        .and_then(|_| out.flush())
                        .map(|_| ())
                        .map_err(|e| format!("cannot write '{}': {e}", path.display()))
                }
            }
        }
    }
}
