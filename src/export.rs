//! Writing an animation (`slerpscope animate`): an animated GIF, a directory of numbered PNGs,
//! or an MP4 through an `ffmpeg` on the PATH — all or nothing, through [`crate::outfile`].
//! The frames come from [`crate::render::animation::render_frames`].

use crate::outfile::{self, Target, TempDir, TempFile};
use crate::render::animation::{render_frames, FrameRenderer, Timeline};
use crate::render::picture::{png_bytes, Painter};
use crate::render::scene::Built;
use std::io::Write;
use std::path::{Path, PathBuf};

mod error;
pub mod figures;
pub mod html;
mod palette;

pub use error::{ExportError, Mp4Defect};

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
    pub fn from_path(p: &Path) -> Result<Output, ExportError> {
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
                    return Err(ExportError::FrameDirExists(dir));
                }
                Ok(Output::Frames(dir))
            }
            "mp4" => {
                if !ffmpeg_available() {
                    return Err(ExportError::NoFfmpeg);
                }
                outfile::target(p)?;
                Ok(Output::Mp4(p.to_path_buf()))
            }
            _ => Err(ExportError::Extension(p.to_path_buf())),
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
) -> Result<(), ExportError> {
    let (w, h) = built.size;
    if matches!(out, Output::Mp4(_)) && (w % 2 == 1 || h % 2 == 1) {
        return Err(ExportError::Size {
            width: w,
            height: h,
            format: "MP4",
            why: "H.264 in yuv420p needs an even width and height",
        });
    }
    match out {
        Output::Gif(path) => outfile::write_file(path, ".gif", |file| {
            write_gif(painter, built, timeline, fps, file, &mut progress)
        }),
        Output::Frames(dir) => {
            let tmp = TempDir::beside(dir)?;
            let mut frames = FrameRenderer::new::<ExportError>(painter, built, timeline)?;
            pipelined(
                frames.len(),
                |i| Ok(frames.render(i)?),
                |px| Ok(png_bytes(&px, w, h)?),
                |i, png| {
                    tmp.write(&format!("frame-{i:04}.png"), &png)?;
                    progress(i);
                    Ok(())
                },
            )?;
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
                .map_err(ExportError::io("cannot run ffmpeg"))?;
            let mut stdin = child.stdin.take().ok_or(ExportError::FfmpegPipe)?;
            let res = render_frames(painter, built, timeline, |i, px| {
                stdin
                    .write_all(&px)
                    .map_err(ExportError::io("ffmpeg stopped reading frames"))?;
                progress(i);
                Ok::<(), ExportError>(())
            });
            drop(stdin);
            let out = child
                .wait_with_output()
                .map_err(ExportError::io("ffmpeg failed"))?;
            // ffmpeg's own message explains a broken pipe better than the pipe does; with
            // `-loglevel error` any line it prints is an error, also where it exits with 0
            // (as on a full disk, where the MP4 lacks its index)
            let msg = String::from_utf8_lossy(&out.stderr);
            if !out.status.success() || !msg.trim().is_empty() {
                return Err(ExportError::Ffmpeg(
                    msg.lines().next().unwrap_or("no message").to_string(),
                ));
            }
            res?;
            check_mp4(tmp.as_file()).map_err(ExportError::IncompleteMp4)?;
            match target {
                Target::Replace(_) => Ok(tmp.commit()?),
                Target::Direct(dest) => {
                    let mut src = tmp.as_file();
                    std::io::Seek::rewind(&mut src)
                        .map_err(ExportError::io("cannot read the video"))?;
                    let mut out = std::fs::OpenOptions::new()
                        .write(true)
                        .open(&dest)
                        .map_err(ExportError::io(format!(
                            "cannot open the output '{}'",
                            path.display()
                        )))?;
                    std::io::copy(&mut src, &mut out)
                        .and_then(|_| out.flush())
                        .map(|_| ())
                        .map_err(ExportError::io(format!(
                            "cannot write '{}'",
                            path.display()
                        )))
                }
            }
        }
    }
}

/// Checks that `file` is a whole MP4 as far as its top-level boxes tell: boxes that tile the
/// file exactly, with the file type (`ftyp`), the index (`moov`) and the media (`mdat`).
///
/// # Errors
/// What is missing or cut short, in words (the detail of [`ExportError::IncompleteMp4`]).
fn check_mp4(mut file: &std::fs::File) -> Result<(), Mp4Defect> {
    use std::io::{Read, Seek, SeekFrom};
    let len = file.metadata().map_err(Mp4Defect::Unreadable)?.len();
    let (mut at, mut seen) = (0u64, Vec::new());
    while at < len {
        let mut head = [0u8; 16];
        file.seek(SeekFrom::Start(at))
            .and_then(|_| file.read_exact(&mut head[..8.min((len - at) as usize)]))
            .map_err(Mp4Defect::Unreadable)?;
        if len - at < 8 {
            return Err(Mp4Defect::StrayBytes(len - at));
        }
        let size = u32::from_be_bytes([head[0], head[1], head[2], head[3]]) as u64;
        let kind = [head[4], head[5], head[6], head[7]];
        let size = match size {
            0 => len - at,
            1 => {
                file.read_exact(&mut head[8..16])
                    .map_err(|_| Mp4Defect::HeaderCut)?;
                u64::from_be_bytes(head[8..16].try_into().unwrap_or_default())
            }
            n => n,
        };
        if size < 8 || size > len - at {
            return Err(Mp4Defect::BoxCut {
                kind: String::from_utf8_lossy(&kind).into_owned(),
                at,
            });
        }
        seen.push(kind);
        at += size;
    }
    for (want, name) in [(b"ftyp", "ftyp"), (b"moov", "moov"), (b"mdat", "mdat")] {
        if !seen.iter().any(|k| k == want) {
            return Err(Mp4Defect::Missing(name));
        }
    }
    Ok(())
}

/// Renders the frames on this thread and encodes them on another: `encode(rgba)` runs on the
/// encoder thread, frame after frame, while the next frames render; `write(i, encoded)` runs
/// here, in frame order. The renderer (lavapipe's threads) and the encoder then share the
/// cores instead of taking turns.
///
/// # Errors
/// The first error of the renderer, of `encode` or of `write`; no frame is rendered after it,
/// and every frame before it is written.
fn pipelined<F: Send, T: Send>(
    n: usize,
    mut render: impl FnMut(usize) -> Result<F, ExportError>,
    encode: impl FnMut(F) -> Result<T, ExportError> + Send,
    mut write: impl FnMut(usize, T) -> Result<(), ExportError>,
) -> Result<(), ExportError> {
    std::thread::scope(|s| {
        // two frames in flight: the encoder never waits for the renderer's next frame, and
        // at most three frames are held at once
        let (to_encoder, frames_in) = std::sync::mpsc::sync_channel::<F>(2);
        let (to_writer, encoded) = std::sync::mpsc::channel::<Result<T, ExportError>>();
        let mut encode = encode;
        s.spawn(move || {
            for px in frames_in {
                let r = encode(px);
                let failed = r.is_err();
                if to_writer.send(r).is_err() || failed {
                    return;
                }
            }
        });
        let mut written = 0;
        // writes the encoded frames up to frame `until`, waiting for them if `block`
        let mut drain =
            |block: bool, until: usize, written: &mut usize| -> Result<(), ExportError> {
                while *written < until {
                    let next = if block {
                        match encoded.recv() {
                            Ok(r) => r,
                            Err(_) => return Err(ExportError::EncoderStopped),
                        }
                    } else {
                        match encoded.try_recv() {
                            Ok(r) => r,
                            Err(_) => return Ok(()),
                        }
                    };
                    write(*written, next?)?;
                    *written += 1;
                }
                Ok(())
            };
        for i in 0..n {
            let px = match render(i) {
                Ok(px) => px,
                Err(e) => {
                    // the frames before it are written first (or one of them fails first)
                    drop(to_encoder);
                    drain(true, i, &mut written)?;
                    return Err(e);
                }
            };
            if to_encoder.send(px).is_err() {
                // the encoder stopped on an error, which is waiting in `encoded`
                break;
            }
            drain(false, n, &mut written)?;
        }
        drop(to_encoder);
        drain(true, n, &mut written)
    })
}

/// How many frames train the GIF's palette: eight, fewer where they would hold more than
/// `TRAIN_BYTES` (they are kept until their turn comes).
const TRAIN_FRAMES: usize = 8;
const TRAIN_BYTES: usize = 128 << 20;

/// The GIF: one palette for the whole animation (trained on eight frames spread over it,
/// see [`palette`]), frames mapped to it and LZW-compressed on the encoder thread.
/// A frame with a fully transparent pixel (a translucent background) gets a palette of its
/// own with a transparent index instead.
fn write_gif(
    painter: &Painter,
    built: &Built,
    timeline: &Timeline,
    fps: f64,
    file: &mut dyn Write,
    progress: &mut impl FnMut(usize),
) -> Result<(), ExportError> {
    let (w, h) = built.size;
    let (Ok(gw), Ok(gh)) = (u16::try_from(w), u16::try_from(h)) else {
        return Err(ExportError::Size {
            width: w,
            height: h,
            format: "GIF",
            why: "at most 65535 pixels per side",
        });
    };
    // the delay in hundredths of a second, as `image`'s encoder rounded it
    let delay = ((1000.0 / fps).round().max(1.0) as u32 / 10).min(u16::MAX as u32) as u16;
    let mut frames = FrameRenderer::new::<ExportError>(painter, built, timeline)?;
    let n = frames.len();
    // the training frames (eight spread over the animation, the first and the last among
    // them) are rendered first and kept for their turn
    let mut keep: Vec<(usize, Vec<u8>)> = Vec::new();
    let frame_bytes = (w as usize * h as usize * 4).max(1);
    let k = n.min((TRAIN_BYTES / frame_bytes).clamp(1, TRAIN_FRAMES));
    for j in 0..k {
        let i = if k == 1 { 0 } else { j * (n - 1) / (k - 1) };
        if !keep.iter().any(|(f, _)| *f == i) {
            keep.push((i, frames.render(i)?));
        }
    }
    let mut pal = palette::Palette::train(&keep.iter().map(|(_, px)| &px[..]).collect::<Vec<_>>());
    let mut enc = gif::Encoder::new(file, gw, gh, pal.rgb())?;
    enc.set_repeat(gif::Repeat::Infinite)?;
    let encode = move |mut px: Vec<u8>| -> Result<gif::Frame<'static>, ExportError> {
        let mut f = match pal.indices(&px) {
            Some(idx) => gif::Frame::from_indexed_pixels(gw, gh, idx, None),
            None => gif::Frame::from_rgba_speed(gw, gh, &mut px, 10),
        };
        f.delay = delay;
        f.dispose = gif::DisposalMethod::Background;
        f.make_lzw_pre_encoded();
        Ok(f)
    };
    let render = |i: usize| match keep.iter().position(|(k, _)| *k == i) {
        Some(at) => Ok(keep.swap_remove(at).1),
        None => Ok(frames.render(i)?),
    };
    pipelined(n, render, encode, |i, f| {
        enc.write_lzw_pre_encoded_frame(&f)?;
        progress(i);
        Ok(())
    })?;
    enc.into_inner()?;
    Ok(())
}
