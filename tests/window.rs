//! The viewer in a real window under Xvfb (started here when there is no display): it opens,
//! renders, saves its screenshot and exits; the screenshot matches a golden, and a scripted
//! orbit moves a key to where the orbit camera model says.

mod common;

use slerpscope::render::orbit::OrbitCamera;
use slerpscope::render::scene;
use std::process::{Child, Command};

struct Display {
    name: String,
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
fn display() -> Display {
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
