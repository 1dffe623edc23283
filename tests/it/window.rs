//! The viewer in a real window under Xvfb (started here when there is no display): it opens,
//! renders, saves its screenshot and exits; the screenshot matches a golden, and a scripted
//! orbit moves a key to where the orbit camera model says.

use crate::common;

use slerpscope::render::orbit::OrbitCamera;
use slerpscope::render::scene;
use std::process::{Child, Command};

pub(crate) struct Display {
    pub(crate) name: String,
    child: Option<Child>,
}

impl Drop for Display {
    fn drop(&mut self) {
        if let Some(c) = self.child.as_mut() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// The display to use: $DISPLAY if set, else a private Xvfb.
pub(crate) fn display() -> Display {
    if let Ok(d) = std::env::var("DISPLAY") {
        if !d.is_empty() {
            return Display {
                name: d,
                child: None,
            };
        }
    }
    // Xvfb picks a free display number itself and writes it to `-displayfd` once it listens:
    // choosing one here from the sockets in /tmp/.X11-unix raced with the other tests of this
    // file, which could end up on one server that the first to finish then killed.
    let mut child = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "1024x768x24",
            "-nolisten",
            "tcp",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start Xvfb ({e}); install it with .ci/install"));
    let mut out = std::io::BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    let read = std::io::BufRead::read_line(&mut out, &mut line);
    child.stdout = Some(out.into_inner()); // kept open: Xvfb is not to get SIGPIPE
    let d = Display {
        name: format!(":{}", line.trim()),
        child: Some(child),
    }; // killed and waited for if it did not start
    match (read, line.trim().parse::<u32>()) {
        (Ok(_), Ok(_)) => d,
        (r, _) => panic!("Xvfb did not start (it wrote {line:?}, {r:?})"),
    }
}

fn view(disp: &str, args: &[&str], dir: &std::path::Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_slerpscope"))
        .arg("view")
        .args(args)
        .env("DISPLAY", disp)
        .env_remove("WAYLAND_DISPLAY")
        .current_dir(dir)
        .output()
        .unwrap()
}

const SCENE: &str = "[[surface]]\nkind = \"sphere\"\n[[curve]]\nspace = \"sphere\"\nmethod = \"squad\"\nkeys = [[0.6403, -0.7631, -0.0872], [0.7849, -0.366, 0.5], [0.4698, 0.671, 0.5736], [0.6645, 0.6645, -0.342]]\nnormalize = true\nkey_color = \"#00ff00\"\nkey_radius = 0.07\nkey_labels = false\n";

#[test]
fn the_viewer_opens_renders_saves_and_exits() {
    let disp = display();
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("s.toml"), SCENE).unwrap();
    let o = view(
        &disp.name,
        &[
            "s.toml",
            "--frames",
            "3",
            "--screenshot",
            "shot.png",
            "--size",
            "256x256",
        ],
        d.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(d.path().join("shot.png")).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (256, 256));
    common::check_golden("view-squad", img.as_raw(), 256, 256);

    // a scripted orbit: 10 frames of 9° = a quarter turn, and the first key lands where the
    // orbit camera predicts
    let o = view(
        &disp.name,
        &[
            "s.toml",
            "--frames",
            "10",
            "--orbit",
            "9",
            "--screenshot",
            "orbit.png",
            "--size",
            "256x256",
        ],
        d.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let turned = image::open(d.path().join("orbit.png")).unwrap().to_rgba8();
    assert!(
        common::flip_mean(img.as_raw(), turned.as_raw(), 256, 256) > 0.02,
        "the picture changed"
    );
    let mut f = scene::parse(SCENE).unwrap();
    f.size = Some([256, 256]);
    let b = scene::build(&f).unwrap();
    let mut orbit = OrbitCamera::from_camera(&b.camera);
    orbit.orbit(90.0);
    let cam = orbit.camera();
    let key = glam::DVec3::from_slice(&b.curves[0].keys_drawn[0].to_array());
    let (x, y, _) = cam.project(key, 256, 256).unwrap();
    let p = turned.get_pixel(x as u32, y as u32).0;
    assert!(
        p[1] as i32 > p[0] as i32 + 50 && p[1] as i32 > p[2] as i32 + 50,
        "the key is at ({x}, {y}): {p:?}"
    );
    let (x0, y0, _) = b.camera.project(key, 256, 256).unwrap();
    assert!((x - x0).abs() + (y - y0).abs() > 20.0, "and it moved");
}

#[test]
fn without_a_display_the_viewer_says_what_to_use() {
    let o = Command::new(env!("CARGO_BIN_EXE_slerpscope"))
        .args([
            "view", "--space", "sphere", "--method", "slerp", "--key", "1,0,0", "--key", "0,1,0",
        ])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err.starts_with("error: no display")
            && err.contains("slerpscope render")
            && err.contains("slerpscope animate"),
        "{err}"
    );
}

/// `wait4(2)`, for the peak resident memory of one child (`std` keeps `rusage` to itself).
#[cfg(target_os = "linux")]
mod rusage {
    use std::os::raw::{c_int, c_long};

    /// Linux's `struct rusage`: two `timeval`s, then `ru_maxrss` (KiB) and 13 more longs.
    #[repr(C)]
    #[derive(Default)]
    pub struct Rusage {
        pub times: [c_long; 4],
        pub maxrss: c_long,
        pub rest: [c_long; 13],
    }

    pub const WNOHANG: c_int = 1;

    extern "C" {
        pub fn wait4(pid: c_int, status: *mut c_int, options: c_int, usage: *mut Rusage) -> c_int;
    }
}

/// Kills the viewer if the test fails before it was waited for.
#[cfg(target_os = "linux")]
struct Running(Option<Child>);

#[cfg(target_os = "linux")]
impl Drop for Running {
    fn drop(&mut self) {
        if let Some(c) = self.0.as_mut() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// The resident memory of a running process, in KiB.
#[cfg(target_os = "linux")]
fn rss_kb(pid: u32) -> Option<u64> {
    let s = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = s.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// The scene of issue 9: a translucent sphere, two curves as tubes, keys and inner points.
#[cfg(target_os = "linux")]
const ISSUE_9_SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/squad-sphere.toml");

/// The viewer's peak resident memory (KiB) over `frames` frames of [`ISSUE_9_SCENE`] on `gpu`
/// (`SLERPSCOPE_GPU`, which allows that backend only), run in `dir`. With `limit`, it is
/// stopped, and the test failed, as soon as it holds more than `limit` KiB.
#[cfg(target_os = "linux")]
fn peak_rss_kb(
    disp: &str,
    dir: &std::path::Path,
    gpu: &str,
    frames: u64,
    limit: Option<u64>,
) -> u64 {
    let err = dir.join(format!("{gpu}-{frames}.stderr"));
    let shot = format!("{gpu}-{frames}.png");
    let child = Command::new(env!("CARGO_BIN_EXE_slerpscope"))
        .arg("view")
        .args([
            ISSUE_9_SCENE,
            "--frames",
            &frames.to_string(),
            "--play",
            "--orbit",
            "0.5",
        ])
        .args(["--screenshot", &shot, "--size", "300x180"])
        .env("DISPLAY", disp)
        .env("SLERPSCOPE_GPU", gpu)
        .env_remove("WAYLAND_DISPLAY")
        .current_dir(dir)
        .stdout(std::process::Stdio::null())
        .stderr(std::fs::File::create(&err).unwrap())
        .spawn()
        .unwrap();
    let pid = child.id();
    let mut running = Running(Some(child));
    let stderr = || std::fs::read_to_string(&err).unwrap_or_default();
    loop {
        let mut status = 0;
        let mut usage = rusage::Rusage::default();
        // SAFETY: a child of this process that nothing else waits for; both pointers are to
        // live locals of the right layout.
        let r = unsafe { rusage::wait4(pid as i32, &mut status, rusage::WNOHANG, &mut usage) };
        if r == pid as i32 {
            std::mem::forget(running.0.take()); // reaped here, not by `Child`
            let exited = status & 0x7f == 0;
            assert!(
                exited && (status >> 8) & 0xff == 0,
                "the viewer on {gpu} failed (wait status {status:#x}): {}",
                stderr()
            );
            return usage.maxrss as u64;
        }
        let e = std::io::Error::last_os_error();
        assert!(
            r == 0 || e.kind() == std::io::ErrorKind::Interrupted,
            "wait4: {e}"
        );
        if let (Some(limit), Some(now)) = (limit, rss_kb(pid)) {
            assert!(
                now <= limit,
                "the viewer on {gpu} holds {now} KiB, more than {limit} KiB, before its {frames} frames were drawn"
            );
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
}

/// Issue 9: on lavapipe the viewer grew by about 2 MB a frame (Vulkan only; the cause is in
/// shaders/scene.wgsl, at `has_flag`). Its peak resident memory after 3,000 frames stays
/// within 50 MB of that after 100, on Vulkan and on GL (side by side, about a minute on two
/// cores), with the playback running and the camera turning. The window is small to keep
/// that short: the 3-D view beside the panel is a strip, but every frame still draws the
/// whole scene, and the leak was per draw, not per pixel.
#[cfg(target_os = "linux")]
#[test]
fn the_viewer_holds_its_memory_over_3000_frames_on_vulkan_and_gl() {
    const SLACK_KB: u64 = 50 * 1024;
    let disp = display();
    let d = tempfile::tempdir().unwrap();
    std::thread::scope(|s| {
        let runs = ["vulkan", "gl"].map(|gpu| {
            let (disp, dir) = (&disp.name, d.path());
            s.spawn(move || {
                let base = peak_rss_kb(disp, dir, gpu, 100, None);
                let long = peak_rss_kb(disp, dir, gpu, 3000, Some(base + SLACK_KB));
                eprintln!("{gpu}: peak RSS {base} KiB after 100 frames, {long} KiB after 3000");
                assert!(
                    long <= base + SLACK_KB,
                    "on {gpu} the viewer's peak RSS grew from {base} KiB after 100 frames to {long} KiB after 3000"
                );
            })
        });
        for r in runs {
            if let Err(e) = r.join() {
                std::panic::resume_unwind(e); // the message of the run that failed
            }
        }
    });
}
