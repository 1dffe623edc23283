//! Writing an animation (`slerpscope animate`): an animated GIF, a directory of numbered PNGs,
//! or an MP4 through an `ffmpeg` on the PATH — all or nothing, through [`crate::outfile`].
//! The frames come from [`crate::render::animation::render_frames`].

use crate::outfile::{self, Target, TempDir, TempFile};
use crate::render::animation::{render_frames, Timeline};
use crate::render::picture::{png_bytes, Painter};
use crate::render::scene::Built;
use std::io::Write;
use std::path::{Path, PathBuf};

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
    if matches!(out, Output::Mp4(_)) && (w % 2 == 1 || h % 2 == 1) {
        return Err(format!(
            "the size {w}x{h} cannot be written as MP4: H.264 in yuv420p needs an even width and height"
        ));
    }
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
                Ok::<(), String>(())
            })
            .map_err(String::from)
        }),
        Output::Frames(dir) => {
            let tmp = TempDir::beside(dir)?;
            render_frames(painter, built, timeline, |i, px| {
                tmp.write(&format!("frame-{i:04}.png"), &png_bytes(&px, w, h)?)?;
                progress(i);
                Ok::<(), String>(())
            })?;
            Ok(tmp.commit()?)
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
                Ok::<(), String>(())
            });
            drop(stdin);
            let out = child
                .wait_with_output()
                .map_err(|e| format!("ffmpeg failed: {e}"))?;
            // ffmpeg's own message explains a broken pipe better than the pipe does
            if !out.status.success() {
                let msg = String::from_utf8_lossy(&out.stderr);
                return Err(format!(
                    "ffmpeg failed: {}",
                    msg.lines().next().unwrap_or("no message")
                ));
            }
            res?;
            match target {
                Target::Replace(_) => Ok(tmp.commit()?),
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
