//! What `--output` may and may not do to what it names: a symbolic link is followed (its
//! target replaced, the link kept); a FIFO, a device or `/dev/stdout` is written directly and
//! never replaced; an interrupted run (SIGINT, SIGTERM, SIGHUP) leaves no temporary file and
//! the previous output byte for byte. Also: a failing `figures` run is one error line, and a
//! 200,000-point polyline renders in bounded time.

use std::os::unix::fs::{FileTypeExt, MetadataExt};
use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Child, Output, Stdio};
use std::time::{Duration, Instant};

use crate::common::bin;

const CURVE: [&str; 10] = [
    "--space",
    "sphere",
    "--method",
    "slerp",
    "--key",
    "1,0,0",
    "--key",
    "0,1,0",
    "--samples",
    "4",
];

fn sample_to(dir: &Path, out: &str) -> Output {
    let o = bin()
        .current_dir(dir)
        .arg("sample")
        .args(CURVE)
        .args(["-o", out])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "sample -o {out}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// What `sample` prints to standard output.
fn expected() -> Vec<u8> {
    let o = bin().arg("sample").args(CURVE).output().unwrap();
    assert!(o.status.success());
    assert!(o.stdout.starts_with(b"t,x,y,z\n"));
    o.stdout
}

fn no_temporaries(dir: &Path) {
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".slerpscope-"))
        .collect();
    assert!(left.is_empty(), "temporary files left in {dir:?}: {left:?}");
}

#[test]
fn a_symlink_is_followed_and_stays_a_link() {
    let d = tempfile::tempdir().unwrap();
    let other = tempfile::tempdir().unwrap();
    let real = other.path().join("real.csv");
    std::fs::write(&real, "old\n").unwrap();
    std::os::unix::fs::symlink(&real, d.path().join("link.csv")).unwrap();
    // a chain: link2 → link.csv → real.csv (relative)
    std::os::unix::fs::symlink("link.csv", d.path().join("link2.csv")).unwrap();
    sample_to(d.path(), "link2.csv");
    for l in ["link.csv", "link2.csv"] {
        let m = std::fs::symlink_metadata(d.path().join(l)).unwrap();
        assert!(m.file_type().is_symlink(), "{l} is no longer a link");
    }
    assert_eq!(std::fs::read(&real).unwrap(), expected());
    no_temporaries(d.path());
    no_temporaries(other.path());
    // a dangling link: the file it names is created, the link stays
    let target = other.path().join("new.csv");
    std::os::unix::fs::symlink(&target, d.path().join("dangling.csv")).unwrap();
    sample_to(d.path(), "dangling.csv");
    assert!(std::fs::symlink_metadata(d.path().join("dangling.csv"))
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(std::fs::read(&target).unwrap(), expected());
}

#[test]
fn a_png_through_a_symlink_replaces_the_target() {
    let d = tempfile::tempdir().unwrap();
    let other = tempfile::tempdir().unwrap();
    let real = other.path().join("pic.png");
    std::fs::write(&real, "old").unwrap();
    std::os::unix::fs::symlink(&real, d.path().join("pic.png")).unwrap();
    let o = bin()
        .current_dir(d.path())
        .arg("render")
        .args(CURVE)
        .args(["--size", "64x64", "-o", "pic.png"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::symlink_metadata(d.path().join("pic.png"))
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::read(&real).unwrap().starts_with(b"\x89PNG"));
    no_temporaries(d.path());
    no_temporaries(other.path());
}

#[test]
fn a_fifo_is_written_and_stays_a_fifo() {
    let d = tempfile::tempdir().unwrap();
    let fifo = d.path().join("pipe.csv");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: mkfifo(3) on a path in our temporary directory
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
    let f = fifo.clone();
    let reader = std::thread::spawn(move || std::fs::read(f).unwrap());
    sample_to(d.path(), "pipe.csv");
    // first the type: had the FIFO been replaced, the reader would wait forever
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo(),
        "the FIFO was replaced"
    );
    assert_eq!(reader.join().unwrap(), expected());
    no_temporaries(d.path());
}

#[test]
fn a_device_node_is_written_and_never_replaced() {
    let d = tempfile::tempdir().unwrap();
    let node = d.path().join("null");
    let c = std::ffi::CString::new(node.to_str().unwrap()).unwrap();
    // SAFETY: mknod(2) of /dev/null's numbers in our temporary directory
    let made = unsafe { libc::mknod(c.as_ptr(), libc::S_IFCHR | 0o666, libc::makedev(1, 3)) };
    // no silent skip: without root the test fails and says why
    assert_eq!(
        made,
        0,
        "mknod of a device node failed ({}): the test needs root, as CI has",
        std::io::Error::last_os_error()
    );
    sample_to(d.path(), "null");
    let m = std::fs::symlink_metadata(&node).unwrap();
    assert!(m.file_type().is_char_device(), "the device was replaced");
    assert_eq!(m.rdev(), libc::makedev(1, 3));
    no_temporaries(d.path());
}

#[test]
fn dev_stdout_into_a_pipe_is_written_directly() {
    let d = tempfile::tempdir().unwrap();
    let o = sample_to(d.path(), "/dev/stdout");
    assert_eq!(o.stdout, expected());
    no_temporaries(d.path());
}

fn wait_for_temporary(dir: &Path, child: &mut Child) {
    let t = Instant::now();
    loop {
        let found = std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .any(|e| e.file_name().to_string_lossy().starts_with(".slerpscope-"));
        if found {
            return;
        }
        if let Some(s) = child.try_wait().unwrap() {
            panic!("the command ended ({s}) before writing a temporary file");
        }
        assert!(
            t.elapsed() < Duration::from_secs(60),
            "no temporary file after 60 s"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn wait_with_watchdog(mut child: Child) -> std::process::ExitStatus {
    let t = Instant::now();
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            return s;
        }
        if t.elapsed() > Duration::from_secs(30) {
            let _ = child.kill();
            panic!("the command did not end within 30 s of the signal");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Starts `args` in `dir`, waits for its temporary output, sends `sig` and checks the end.
fn interrupt(dir: &Path, args: &[&str], sig: i32, old: &[(&str, &[u8])]) {
    for (name, bytes) in old {
        std::fs::write(dir.join(name), bytes).unwrap();
    }
    let mut child = bin()
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_temporary(dir, &mut child);
    // SAFETY: kill(2) of the child we started
    assert_eq!(unsafe { libc::kill(child.id() as i32, sig) }, 0);
    let mut err = child.stderr.take().unwrap();
    let status = wait_with_watchdog(child);
    let mut text = String::new();
    std::io::Read::read_to_string(&mut err, &mut text).unwrap();
    assert_eq!(
        status.code(),
        Some(128 + sig),
        "{args:?} after signal {sig}: {status:?} ({text})"
    );
    assert_eq!(status.signal(), None);
    assert_eq!(text.lines().count(), 1, "{text}");
    assert!(text.starts_with("error: interrupted"), "{text}");
    no_temporaries(dir);
    for (name, bytes) in old {
        assert_eq!(
            std::fs::read(dir.join(name)).unwrap(),
            *bytes,
            "{name} changed"
        );
    }
}

const SIGNALS: [i32; 3] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP];

#[test]
fn interrupted_sample_leaves_no_debris_and_the_old_output() {
    let d = tempfile::tempdir().unwrap();
    for sig in SIGNALS {
        interrupt(
            d.path(),
            &[
                "sample",
                "--space",
                "sphere",
                "--method",
                "slerp",
                "--key",
                "1,0,0",
                "--key",
                "0,1,0",
                "--samples",
                "200000000",
                "-o",
                "out.csv",
            ],
            sig,
            &[("out.csv", b"old output\n")],
        );
    }
}

const ANIMATE: [&str; 12] = [
    "animate",
    "--space",
    "quaternion",
    "--method",
    "slerp",
    "--key",
    "1,0,0,0",
    "--key",
    "0,1,0,0",
    "--size",
    "64x64",
    "--frames",
];

#[test]
fn interrupted_animations_leave_no_debris_and_the_old_output() {
    let d = tempfile::tempdir().unwrap();
    for sig in SIGNALS {
        let mut gif = ANIMATE.to_vec();
        gif.extend(["5000", "-o", "anim.gif"]);
        interrupt(d.path(), &gif, sig, &[("anim.gif", b"old gif")]);
        let mut frames = ANIMATE.to_vec();
        frames.extend(["5000", "-o", "frames.png"]);
        interrupt(d.path(), &frames, sig, &[("other.txt", b"unrelated")]);
        assert!(!d.path().join("frames").exists());
    }
}

#[test]
fn figures_failing_on_a_later_panel_is_one_line_and_keeps_the_finished_ones() {
    let d = tempfile::tempdir().unwrap();
    let run = |out: &Path| {
        bin()
            .args([
                "figures", "--size", "64", "--only", "2.1a", "--only", "2.1b",
            ])
            .arg("--out")
            .arg(out)
            .output()
            .unwrap()
    };
    // learn the file names from a good run
    let good = d.path().join("good");
    let o = run(&good);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut names: Vec<String> = std::fs::read_dir(&good)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names.len(), 2, "{names:?}");
    // the second panel's file is a directory: its write fails
    let bad = d.path().join("bad");
    std::fs::create_dir_all(bad.join(&names[1])).unwrap();
    let o = run(&bad);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("error: panel 2.1b"), "{err}");
    assert!(o.stdout.is_empty());
    assert!(std::fs::read(bad.join(&names[0]))
        .unwrap()
        .starts_with(b"\x89PNG"));
    no_temporaries(&bad);
}

fn spiral(n: usize) -> String {
    let pts: Vec<String> = (0..n)
        .map(|i| {
            let a = i as f64 * 20.0 / n as f64;
            format!("[{}, {}, {}]", a.cos(), a.sin(), i as f64 / n as f64 - 0.5)
        })
        .collect();
    format!("[[polyline]]\npoints = [{}]\n", pts.join(", "))
}

fn render_timed(dir: &Path, name: &str, toml: &str) -> Duration {
    std::fs::write(dir.join(name), toml).unwrap();
    let t = Instant::now();
    let mut child = bin()
        .current_dir(dir)
        .args(["render", name, "--size", "256x256", "-o", "poly.png"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            assert!(s.success(), "rendering {name} failed: {s}");
            return t.elapsed();
        }
        if t.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            panic!("rendering {name} took over 120 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn a_200000_point_polyline_renders_in_bounded_time() {
    let d = tempfile::tempdir().unwrap();
    // bounded by `render_timed`'s 120 s watchdog (a quadratic step at 200,000 points would
    // not finish in it); how the time grows is measured by the render benchmark, not here
    let big = render_timed(d.path(), "p200k.toml", &spiral(200_000));
    eprintln!("200k points: {big:?}");
    let img = image::open(d.path().join("poly.png")).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (256, 256));
    let drawn = img.pixels().filter(|p| p.0[..3] != [255, 255, 255]).count();
    assert!(drawn > 1000, "the spiral is drawn: {drawn} pixels");
}

#[test]
fn a_reader_that_goes_away_ends_the_run_quietly_with_141() {
    let mut child = bin()
        .arg("sample")
        .args(&CURVE[..8])
        .args(["--samples", "200000"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // read one line, then hang up
    let mut out = child.stdout.take().unwrap();
    let mut first = [0u8; 8];
    std::io::Read::read_exact(&mut out, &mut first).unwrap();
    assert_eq!(&first, b"t,x,y,z\n");
    drop(out);
    let mut err = child.stderr.take().unwrap();
    let status = wait_with_watchdog(child);
    let mut text = String::new();
    std::io::Read::read_to_string(&mut err, &mut text).unwrap();
    assert_eq!(status.code(), Some(141), "{status:?}: {text}");
    assert!(text.is_empty(), "a vanished reader printed: {text}");
}

#[test]
fn an_animation_through_a_symlink_replaces_the_target() {
    let d = tempfile::tempdir().unwrap();
    let other = tempfile::tempdir().unwrap();
    let real = other.path().join("anim.gif");
    std::fs::write(&real, "old").unwrap();
    std::os::unix::fs::symlink(&real, d.path().join("anim.gif")).unwrap();
    let mut args = ANIMATE.to_vec();
    args.extend(["3", "-o", "anim.gif"]);
    let o = bin().current_dir(d.path()).args(&args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::symlink_metadata(d.path().join("anim.gif"))
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::read(&real).unwrap().starts_with(b"GIF8"));
    no_temporaries(d.path());
    no_temporaries(other.path());
}
