//! `slerpscope animate`: frame count and size, frames that differ, and first and last frames
//! that match single renders of the model at q(0) and q(1).

use crate::common;

use std::process::Command;

fn example(name: &str) -> String {
    format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

use crate::common::run_in_dir as run;

#[test]
fn gif_has_the_frames_asked_for() {
    use image::AnimationDecoder;
    let d = tempfile::tempdir().unwrap();
    let o = run(
        &[
            "animate",
            &example("airplane-quaternion.toml"),
            "--output",
            "a.gif",
            "--frames",
            "8",
            "--size",
            "96x80",
            "--orbit",
            "45",
        ],
        d.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        o.stderr.is_empty(),
        "no progress bar when stderr is not a terminal"
    );
    let f = std::fs::File::open(d.path().join("a.gif")).unwrap();
    let frames = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(f))
        .unwrap()
        .into_frames()
        .collect_frames()
        .unwrap();
    assert_eq!(frames.len(), 8);
    assert!(frames.iter().all(|fr| fr.buffer().dimensions() == (96, 80)));
    assert_ne!(
        frames[0].buffer().as_raw(),
        frames[4].buffer().as_raw(),
        "the frames change"
    );
    let (n, dd) = frames[1].delay().numer_denom_ms();
    assert!(
        (n as f64 / dd as f64 - 1000.0 / 24.0).abs() < 10.5,
        "24 fps: {n}/{dd} ms"
    );
}

#[test]
fn first_and_last_frames_match_single_renders() {
    let d = tempfile::tempdir().unwrap();
    // the example with a fixed camera, so that single renders are framed like the animation
    let scene = std::fs::read_to_string(example("airplane-quaternion.toml")).unwrap()
        + "\n[camera]\neye = [3.0, 2.2, 2.0]\ntarget = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\nfov = 35.0\n";
    std::fs::write(d.path().join("s.toml"), &scene).unwrap();
    let o = run(
        &[
            "animate",
            "s.toml",
            "--output",
            "f.png",
            "--frames",
            "5",
            "--size",
            "128x128",
            "--backend",
            "cpu",
        ],
        d.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let dir = d.path().join("f");
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names.len(), 5, "{names:?}");
    let load = |n: &str| image::open(dir.join(n)).unwrap().to_rgba8().into_raw();
    let (first, last) = (load("frame-0000.png"), load("frame-0004.png"));
    // single renders: the model at q(0) with no curve drawn yet, and at q(3) with all of it,
    // anti-aliased as the command line does by default
    let painter = common::painter_with(None);
    let single = |at: &str, hide: bool| {
        let mut s = scene.replace("at = [0.0, 0.75, 1.5, 2.25, 3.0]", &format!("at = [{at}]"));
        if hide {
            s = s.replace(
                "reference = [0.0, 0.0, 1.0]",
                "reference = [0.0, 0.0, 1.0]\nhide_curve = true",
            );
        }
        common::render_with(&painter, &s, 128).0
    };
    let (s0, s1) = (single("0.0", true), single("3.0", false));
    let m0 = common::flip_mean(&first, &s0, 128, 128);
    let m1 = common::flip_mean(&last, &s1, 128, 128);
    let cross = common::flip_mean(&first, &s1, 128, 128);
    assert!(
        m0 < common::FLIP_THRESHOLD && m1 < common::FLIP_THRESHOLD,
        "first {m0}, last {m1}"
    );
    assert!(
        cross > 10.0 * common::FLIP_THRESHOLD,
        "the comparison tells the frames apart: {cross}"
    );
}

#[test]
fn bad_animate_requests_are_refused() {
    let d = tempfile::tempdir().unwrap();
    std::fs::create_dir(d.path().join("taken")).unwrap();
    for (args, needle) in [
        (
            vec![
                "animate",
                &*example("airplane-quaternion.toml"),
                "--output",
                "x.avi",
            ],
            "must end in .gif, .png",
        ),
        (
            vec![
                "animate",
                &*example("airplane-quaternion.toml"),
                "--output",
                "taken.png",
            ],
            "already exists",
        ),
        (
            vec![
                "animate",
                &*example("airplane-quaternion.toml"),
                "--output",
                "x.gif",
                "--frames",
                "0",
            ],
            "--frames 0",
        ),
        (
            vec![
                "animate",
                &*example("airplane-quaternion.toml"),
                "--output",
                "x.gif",
                "--fps",
                "-1",
            ],
            "--fps -1",
        ),
    ] {
        let o = run(&args, d.path());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(
            err.starts_with("error: ") && err.contains(needle) && err.lines().count() == 1,
            "{args:?}: {err}"
        );
    }
    assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 1);
}

/// ffprobe's view of a video: (decoded frames, width, height, duration in seconds).
fn probe(path: &std::path::Path) -> (u64, u32, u32, f64) {
    let o = Command::new("ffprobe")
        .args([
            "-v",
            "error",
            "-count_frames",
            "-select_streams",
            "v:0",
            "-show_entries",
            "stream=nb_read_frames,width,height,codec_name,pix_fmt:format=duration",
            "-of",
            "default=nw=1",
        ])
        .arg(path)
        .output()
        .expect("ffprobe is installed with ffmpeg (.ci/install)");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    let field = |k: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(&format!("{k}=")))
            .unwrap_or_else(|| panic!("no {k} in {text}"))
            .to_string()
    };
    assert_eq!(field("codec_name"), "h264");
    assert_eq!(field("pix_fmt"), "yuv420p");
    (
        field("nb_read_frames").parse().unwrap(),
        field("width").parse().unwrap(),
        field("height").parse().unwrap(),
        field("duration").parse().unwrap(),
    )
}

#[test]
fn mp4_has_the_frames_size_and_duration_asked_for() {
    let d = tempfile::tempdir().unwrap();
    let o = run(
        &[
            "animate",
            &example("airplane-quaternion.toml"),
            "--output",
            "a.mp4",
            "--frames",
            "12",
            "--fps",
            "24",
            "--size",
            "96x80",
        ],
        d.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(o.stdout.is_empty() && o.stderr.is_empty());
    let (frames, w, h, secs) = probe(&d.path().join("a.mp4"));
    assert_eq!((frames, w, h), (12, 96, 80));
    assert!((secs - 0.5).abs() < 1e-3, "12 frames at 24 fps: {secs} s");
    // nothing else was left in the directory (no temporary file)
    assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 1);

    // through a symbolic link: the file it names is replaced, the link stays
    std::os::unix::fs::symlink("a.mp4", d.path().join("link.mp4")).unwrap();
    let o = run(
        &[
            "animate",
            &example("airplane-quaternion.toml"),
            "--output",
            "link.mp4",
            "--frames",
            "6",
            "--size",
            "64x48",
        ],
        d.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::symlink_metadata(d.path().join("link.mp4"))
        .unwrap()
        .file_type()
        .is_symlink());
    let (frames, w, h, _) = probe(&d.path().join("a.mp4"));
    assert_eq!((frames, w, h), (6, 64, 48));
}

#[test]
fn mp4_refusals_touch_nothing() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("old.mp4"), b"not ours to lose").unwrap();
    let empty = d.path().join("no-programs");
    std::fs::create_dir(&empty).unwrap();
    let animate = |out: &str, size: &str, path: Option<&std::path::Path>| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_slerpscope"));
        c.args(["animate", &example("airplane-quaternion.toml")])
            .args(["--output", out, "--frames", "4", "--size", size])
            .current_dir(d.path());
        if let Some(p) = path {
            c.env("PATH", p);
        }
        c.output().unwrap()
    };
    for (o, needle) in [
        // without ffmpeg on the PATH
        (
            animate("old.mp4", "64x48", Some(&empty)),
            "needs an ffmpeg binary on the PATH",
        ),
        // yuv420p needs even sides: refused before a frame is rendered
        (animate("old.mp4", "95x81", None), "95x81"),
    ] {
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(o.stdout.is_empty());
        assert!(
            err.starts_with("error: ") && err.contains(needle) && err.lines().count() == 1,
            "{err}"
        );
    }
    assert_eq!(
        std::fs::read(d.path().join("old.mp4")).unwrap(),
        b"not ours to lose"
    );
    assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 2);
}

/// The GIF's frames (one palette for the animation, frames mapped to it on the encoder
/// thread) against the PNG frames of the same animation: no farther in FLIP than each frame
/// quantised alone by `image`'s GIF encoder (NeuQuant per frame, the former encoder; 0.009
/// against 0.013–0.020 when measured), and nearly every pixel within 24 levels.
#[test]
fn gif_frames_match_the_png_frames() {
    use image::AnimationDecoder;
    let d = tempfile::tempdir().unwrap();
    let (w, h) = (160u32, 120u32);
    for out in ["a.gif", "a.png"] {
        let o = run(
            &[
                "animate",
                &example("airplane-quaternion.toml"),
                "--output",
                out,
                "--frames",
                "12",
                "--size",
                "160x120",
            ],
            d.path(),
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let f = std::fs::File::open(d.path().join("a.gif")).unwrap();
    let gif = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(f))
        .unwrap()
        .into_frames()
        .collect_frames()
        .unwrap();
    assert_eq!(gif.len(), 12);
    for (i, fr) in gif.iter().enumerate() {
        let png = image::open(d.path().join(format!("a/frame-{i:04}.png")))
            .unwrap()
            .to_rgba8()
            .into_raw();
        let g = fr.buffer().as_raw();
        let m = common::flip_mean(g, &png, w, h);
        // the model: the frame alone through `image`'s GIF encoder (NeuQuant on the frame)
        let mut one = Vec::new();
        {
            let mut enc = image::codecs::gif::GifEncoder::new_with_speed(&mut one, 10);
            let img = image::RgbaImage::from_raw(w, h, png.clone()).unwrap();
            enc.encode_frame(image::Frame::new(img)).unwrap();
        }
        let alone = image::codecs::gif::GifDecoder::new(std::io::Cursor::new(one))
            .unwrap()
            .into_frames()
            .collect_frames()
            .unwrap();
        let m_alone = common::flip_mean(alone[0].buffer().as_raw(), &png, w, h);
        assert!(
            m <= m_alone,
            "frame {i}: mean FLIP {m} against the PNG frame, {m_alone} for the frame alone"
        );
        let far = g
            .chunks(4)
            .zip(png.chunks(4))
            .filter(|(a, b)| (0..3).any(|c| (a[c] as i32 - b[c] as i32).abs() > 24))
            .count();
        assert!(
            far * 200 <= (w * h) as usize,
            "frame {i}: {far} pixels more than 24 levels off"
        );
    }
}

/// Mean absolute change between consecutive frames of a GIF, in 0..255 over the RGB
/// channels: (smallest, largest, mean) over the steps.
fn frame_changes(path: &std::path::Path) -> (f64, f64, f64) {
    use image::AnimationDecoder;
    let f = std::fs::File::open(path).unwrap();
    let frames = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(f))
        .unwrap()
        .into_frames()
        .collect_frames()
        .unwrap();
    let steps: Vec<f64> = frames
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0].buffer().as_raw(), w[1].buffer().as_raw());
            let (sum, n) = a
                .chunks(4)
                .zip(b.chunks(4))
                .flat_map(|(p, q)| (0..3).map(move |c| (p[c] as i32 - q[c] as i32).abs()))
                .fold((0u64, 0u64), |(s, n), d| (s + d as u64, n + 1));
            sum as f64 / n as f64
        })
        .collect();
    let min = steps.iter().copied().fold(f64::INFINITY, f64::min);
    let max = steps.iter().copied().fold(0.0, f64::max);
    (min, max, steps.iter().sum::<f64>() / steps.len() as f64)
}

/// A quaternion curve without a scene turns a large model at the centre of the sphere: the
/// frames change visibly from one to the next (the airplane riding the curve changed them by
/// 0.4–0.9 of 255; at the centre they change by several levels: README quotes what this test
/// prints). The smallest steps are where squad slows down at the middle key.
#[test]
fn a_rotated_model_is_seen_turning() {
    let d = tempfile::tempdir().unwrap();
    let o = run(
        &[
            "animate",
            "--space",
            "quaternion",
            "--method",
            "squad",
            "--key",
            "1,0,0,0",
            "--key",
            "0.8,0.6,0,0",
            "--key",
            "0.6,0,0.8,0",
            "--output",
            "turn.gif",
            "--frames",
            "24",
            "--size",
            "240x180",
        ],
        d.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (min, max, mean) = frame_changes(&d.path().join("turn.gif"));
    eprintln!("frame to frame: {min:.2}–{max:.2} of 255 (mean {mean:.2})");
    assert!(
        mean > 5.0 && min > 2.5,
        "the model turns visibly: mean change {mean:.2}, smallest {min:.2} (of 255)"
    );
}

/// The boost example squeezes its model plainly: its first and last frames differ by far more
/// than a model riding a curve changes a picture.
#[test]
fn the_boost_squeezes_its_model_visibly() {
    let d = tempfile::tempdir().unwrap();
    let o = run(
        &[
            "animate",
            &example("boost-split.toml"),
            "--output",
            "boost.gif",
            "--frames",
            "2",
            "--size",
            "240x180",
        ],
        d.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (min, _, _) = frame_changes(&d.path().join("boost.gif"));
    assert!(
        min > 5.0,
        "the squeeze changes the picture by {min:.2} of 255"
    );
}
