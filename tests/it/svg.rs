//! Vector figures: `render --output fig.svg` and `figures --format svg` write small SVGs
//! that, rasterised by `rsvg-convert` (librsvg2-bin, `.ci/install`), match the PNG render of
//! the same scene in silhouette and curve positions.

use std::path::Path;
use std::process::{Command, Output};

use crate::common::run_in_dir as run;

fn ok(o: &Output, what: &str) {
    assert!(
        o.status.success(),
        "{what}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn example(name: &str) -> String {
    format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Every element opened is closed (or self-closing), in order.
fn balanced(svg: &str) -> bool {
    let mut stack: Vec<&str> = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find('<') {
        let Some(j) = rest[i..].find('>') else {
            return false;
        };
        let tag = &rest[i + 1..i + j];
        rest = &rest[i + j + 1..];
        if tag.starts_with('?') || tag.starts_with('!') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            if stack.pop() != Some(name.trim()) {
                return false;
            }
        } else if !tag.ends_with('/') {
            stack.push(tag.split_whitespace().next().unwrap_or(""));
        }
    }
    stack.is_empty()
}

const SCENE: &str = r##"
size = [512, 512]
[camera]
eye = [3.2, 1.6, 1.3]
target = [0.0, 0.0, 0.0]
up = [0.0, 0.0, 1.0]
fov = 36.0
[[surface]]
kind = "sphere"
opacity = 0.4
grid = false
[[curve]]
space = "sphere"
method = "squad"
keys = [[1, 0, 0], [0.6, 0.8, 0], [0, 0.6, 0.8], [-0.6, 0, 0.8]]
color = "#ff0000"
radius = 0.012
show_keys = false
"##;

fn rgba(p: &Path) -> image::RgbaImage {
    image::open(p)
        .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
        .to_rgba8()
}

/// Rasterises `svg` to `png` with rsvg-convert.
fn rasterise(svg: &Path, png: &Path) {
    let o = Command::new("rsvg-convert")
        .arg(svg)
        .arg("-o")
        .arg(png)
        .output()
        .unwrap_or_else(|e| {
            panic!("rsvg-convert (Debian librsvg2-bin, see .ci/install) cannot run: {e}")
        });
    ok(&o, "rsvg-convert");
}

fn mask(img: &image::RgbaImage, f: impl Fn([u8; 4]) -> bool) -> Vec<bool> {
    img.pixels().map(|p| f(p.0)).collect()
}

fn dilate(m: &[bool], w: usize, h: usize, r: i64) -> Vec<bool> {
    let mut out = vec![false; m.len()];
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            if m[(y as usize) * w + x as usize] {
                for dy in -r..=r {
                    for dx in -r..=r {
                        let (u, v) = (x + dx, y + dy);
                        if u >= 0 && v >= 0 && (u as usize) < w && (v as usize) < h {
                            out[v as usize * w + u as usize] = true;
                        }
                    }
                }
            }
        }
    }
    out
}

/// The fraction of `a`'s pixels within `r` pixels of one of `b`'s.
fn near(a: &[bool], b: &[bool], w: usize, h: usize, r: i64) -> f64 {
    let bd = dilate(b, w, h, r);
    let n = a.iter().filter(|&&x| x).count();
    let hit = a.iter().zip(&bd).filter(|(&x, &y)| x && y).count();
    hit as f64 / n.max(1) as f64
}

/// H₀² seen through an orthographic camera, with a curve on it.
const HYPERBOLIC: &str = r##"
size = [512, 512]
[camera]
eye = [2.0, 3.0, 1.2]
target = [1.4, 0.0, 0.0]
up = [1.0, 0.0, 0.0]
projection = "orthographic"
height = 4.4
[[surface]]
kind = "hyperbolic"
height = 2.2
opacity = 0.45
grid = false
[[curve]]
space = "hyperbolic"
method = "squad"
keys = [[1.5430806, 0.9, -0.8510698], [1.1544652, 0.5674295, 0.1150151], [1.6685186, 0.7753006, 1.0920596]]
normalize = true
color = "#ff0000"
radius = 0.015
show_keys = false
"##;

/// Renders `scene` as PNG and as SVG (rasterised) and returns the silhouettes' IoU and the
/// fractions of each image's red curve pixels within 3 px of the other's.
fn compare(scene: &str) -> (f64, f64, f64) {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("s.toml"), scene).unwrap();
    ok(
        &run(&["render", "s.toml", "--output", "s.png"], d.path()),
        "render png",
    );
    ok(
        &run(&["render", "s.toml", "--output", "s.svg"], d.path()),
        "render svg",
    );
    rasterise(&d.path().join("s.svg"), &d.path().join("s-svg.png"));
    let (png, svg) = (
        rgba(&d.path().join("s.png")),
        rgba(&d.path().join("s-svg.png")),
    );
    assert_eq!(png.dimensions(), svg.dimensions());
    let (w, h) = (png.width() as usize, png.height() as usize);
    // the silhouette: everything that is not the white background
    let fg = |p: [u8; 4]| p[0].min(p[1]).min(p[2]) < 245;
    let (a, b) = (mask(&png, fg), mask(&svg, fg));
    let inter = a.iter().zip(&b).filter(|(&x, &y)| x && y).count();
    let union = a.iter().zip(&b).filter(|(&x, &y)| x || y).count();
    let iou = inter as f64 / union as f64;
    // the curve: its red pixels (the visible part; the hidden part is faint in both)
    let red = |p: [u8; 4]| p[0] > 150 && p[1] < 110 && p[2] < 110;
    let (ca, cb) = (mask(&png, red), mask(&svg, red));
    let n_png = ca.iter().filter(|&&x| x).count();
    let n_svg = cb.iter().filter(|&&x| x).count();
    assert!(n_png > 300 && n_svg > 300, "{n_png} {n_svg}");
    let png_near_svg = near(&ca, &cb, w, h, 3);
    let svg_near_png = near(&cb, &ca, w, h, 3);
    eprintln!(
        "silhouette IoU {iou:.4}; curve pixels png {n_png} svg {n_svg}; \
         png within 3 px of svg {png_near_svg:.4}, svg within 3 px of png {svg_near_png:.4}"
    );
    (iou, png_near_svg, svg_near_png)
}

#[test]
fn the_svg_matches_the_png_in_silhouette_and_curve() {
    for scene in [SCENE, HYPERBOLIC] {
        let (iou, a, b) = compare(scene);
        assert!(iou >= 0.9, "silhouette IoU {iou}");
        assert!(a >= 0.9, "png curve near the svg's: {a}");
        assert!(b >= 0.9, "svg curve near the png's: {b}");
    }
}

#[test]
fn a_scene_svg_is_small_and_has_its_elements() {
    let d = tempfile::tempdir().unwrap();
    for (ex, max) in [
        ("squad-sphere.toml", 200_000),
        ("msquad-hyperbolic.toml", 200_000),
        ("bezier-desitter.toml", 200_000),
    ] {
        let out = ex.replace(".toml", ".svg");
        ok(
            &run(
                &[
                    "render",
                    &example(ex),
                    "--size",
                    "1024x1024",
                    "--output",
                    &out,
                ],
                d.path(),
            ),
            ex,
        );
        let s = std::fs::read_to_string(d.path().join(&out)).unwrap();
        eprintln!("{out}: {} bytes", s.len());
        assert!(s.starts_with("<svg"), "{out}");
        assert!(balanced(&s), "{out} is not balanced");
        assert!(s.len() < max, "{out}: {} bytes", s.len());
        for el in ["<polyline", "<path", "<text"] {
            assert!(s.contains(el), "{out} has no {el}");
        }
    }
    // a scene with its plot: the plot's SVG nested under the picture
    ok(
        &run(
            &[
                "render",
                &example("slerp-with-velocity.toml"),
                "--output",
                "plot.svg",
            ],
            d.path(),
        ),
        "slerp-with-velocity",
    );
    let s = std::fs::read_to_string(d.path().join("plot.svg")).unwrap();
    assert!(
        balanced(&s) && s.matches("<svg").count() == 2,
        "{}",
        &s[..200]
    );
    let s = std::fs::read_to_string(d.path().join("squad-sphere.svg")).unwrap();
    // keys as circles, labels and the legend as text, hidden grid lines dashed
    assert!(s.matches("<circle").count() >= 4);
    assert!(
        s.contains(">q₀</text>") || s.contains(">q<"),
        "no key label"
    );
    assert!(s.contains("stroke-dasharray"));
}

#[test]
fn svg_refuses_the_gpu_backend_and_figures_write_svg() {
    let d = tempfile::tempdir().unwrap();
    let o = run(
        &[
            "render",
            &example("squad-sphere.toml"),
            "--backend",
            "gpu",
            "--output",
            "x.svg",
        ],
        d.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("--backend gpu"), "{err}");
    assert!(!d.path().join("x.svg").exists());
    let o = run(
        &["render", &example("squad-sphere.toml"), "--output", "x.jpg"],
        d.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains(".png or .svg"));
    let o = run(
        &[
            "figures", "--format", "svg", "--out", "figs", "--size", "256", "--only", "2.8c",
        ],
        d.path(),
    );
    ok(&o, "figures --format svg");
    let names: Vec<String> = std::fs::read_dir(d.path().join("figs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
    assert!(names[0].starts_with("fig-2.8c-") && names[0].ends_with(".svg"));
    let s = std::fs::read_to_string(d.path().join("figs").join(&names[0])).unwrap();
    assert!(s.starts_with("<svg") && balanced(&s));
}
