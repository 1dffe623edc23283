//! The renderer on lavapipe (or the GL backend): golden images compared by FLIP, geometry
//! checks that do not depend on goldens, and the two backends against each other.

use crate::common::*;
use slerpscope::render::plot::{Plot, Series};
use slerpscope::render::{Api, Color};

const SIZE: u32 = 256;

fn cam(eye: &str, target: &str, up: &str) -> String {
    format!("[camera]\neye = {eye}\ntarget = {target}\nup = {up}\nfov = 32.0\n")
}

fn sphere_cam() -> String {
    cam("[3.2, 2.2, 1.8]", "[0.0, 0.0, 0.0]", "[0.0, 0.0, 1.0]")
}

/// A camera fitted to the scene, looking from `direction`, timelike x up.
fn dir_cam(direction: &str) -> String {
    format!("[camera]\ndirection = {direction}\nup = [1.0, 0.0, 0.0]\nfov = 32.0\n")
}

fn mink_cam() -> String {
    dir_cam("[0.5, 1.0, 0.7]")
}

fn golden_scenes() -> Vec<(&'static str, String)> {
    vec![
        ("surface-sphere", format!("{}[[surface]]\nkind = \"sphere\"\n", sphere_cam())),
        ("surface-hyperbolic", format!("{}[[surface]]\nkind = \"hyperbolic\"\nheight = 2.5\nlower_sheet = true\n", dir_cam("[0.15, 1.0, 0.6]"))),
        ("surface-lorentzian", format!("{}[[surface]]\nkind = \"lorentzian\"\nheight = 1.5\n[[surface]]\nkind = \"light-cone\"\nheight = 1.5\n", dir_cam("[0.25, 1.0, 0.6]"))),
        ("curve-quaternion", format!("{}[[surface]]\nkind = \"sphere\"\nopacity = 0.2\n[[curve]]\nspace = \"quaternion\"\nmethod = \"squad\"\nkeys = [[1,0,0,0],[0.7071,0.7071,0,0],[0.5,0.5,0.5,0.5]]\nnormalize = true\nkey_labels = false\nradius = 0.03\n", sphere_cam())),
        ("curve-sphere", format!("{}[[surface]]\nkind = \"sphere\"\n[[curve]]\nspace = \"sphere\"\nmethod = \"slerp\"\nkeys = [[1,0,0],[0,0.6,0.8],[0,1,0]]\ncolor = \"red\"\nkey_labels = false\nradius = 0.03\n", sphere_cam())),
        ("curve-split", format!("{}[[surface]]\nkind = \"hyperbolic\"\nheight = 2.2\n[[curve]]\nspace = \"split\"\nmethod = \"slerp\"\nkeys = [[1,0,0,0],[1.1276259652063807,0,0.5210953054937474,0],[0.9,0.3,0.2,0.1]]\nnormalize = true\nkey_labels = false\nradius = 0.04\n", mink_cam())),
        ("curve-hyperbolic", format!("{}[[surface]]\nkind = \"hyperbolic\"\nheight = 2.2\n[[curve]]\nspace = \"hyperbolic\"\nmethod = \"squad\"\nkeys = [[1,0,0],[1.5,1,0.5],[2,0,1.7320508075688772]]\nnormalize = true\ncolor_by = \"velocity\"\nkey_labels = false\nradius = 0.04\n", mink_cam())),
        ("curve-lorentzian", format!("{}[[surface]]\nkind = \"lorentzian\"\nheight = 1.5\n[[curve]]\nspace = \"lorentzian\"\nmethod = \"bezier\"\nkeys = [[-0.7, 1.1469, -0.4180], [0.35, 1.0, 0.3620], [1.0, 0.8216, 1.1534], [0.15, -0.1801, 1.0003]]\nnormalize = true\nkey_labels = false\nradius = 0.04\n", dir_cam("[0.3, 1.0, 0.7]"))),
        ("model-airplane", format!("{}[[surface]]\nkind = \"sphere\"\nopacity = 0.15\ngrid = false\n[[curve]]\nspace = \"quaternion\"\nmethod = \"slerp\"\nkeys = [[1,0,0,0],[0.7071,0.7071,0,0]]\nnormalize = true\nkey_labels = false\n[model]\nkind = \"airplane\"\nat = [0.0, 0.5, 1.0]\nscale = 0.45\n", sphere_cam())),
    ]
}

#[test]
fn scenes_match_their_goldens() {
    let mut failures = Vec::new();
    for (name, toml) in golden_scenes() {
        let (px, _) = render(&toml, SIZE);
        if let Err(e) = std::panic::catch_unwind(|| check_golden(name, &px, SIZE, SIZE)) {
            failures.push(format!(
                "{name}: {}",
                e.downcast_ref::<String>().cloned().unwrap_or_default()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// FXAA (the default on a software rasteriser) approximates the MSAA goldens. On the pixels
/// where the picture without anti-aliasing is off the golden (by more than 24 in the sum of
/// R, G, B: the staircase edges), FXAA's mean error is at most 0.75 of the unantialiased one
/// (measured 0.4–0.67); elsewhere FXAA moves the picture by at most 2 on average (measured
/// ≤ 1.6: it softens the surfaces' grid lines, which their shader anti-aliases already and
/// MSAA leaves alone), and its mean FLIP against the golden stays under 0.02 (≤ 0.017).
#[test]
fn fxaa_approximates_msaa() {
    use slerpscope::render::Antialias;
    let (fxaa, off) = (
        painter_with(Some(Antialias::Fxaa)),
        painter_with(Some(Antialias::Off)),
    );
    let sum = |a: &[u8], b: &[u8], i: usize| -> u32 {
        (0..3)
            .map(|k| a[4 * i + k].abs_diff(b[4 * i + k]) as u32)
            .sum()
    };
    let mut rows = Vec::new();
    let mut bad = false;
    for (name, toml) in golden_scenes() {
        let golden = image::open(golden_dir().join(format!("{name}.png")))
            .unwrap()
            .to_rgba8();
        let g = golden.as_raw();
        let (f, _) = render_with(&fxaa, &toml, SIZE);
        let (o, _) = render_with(&off, &toml, SIZE);
        let n = (SIZE * SIZE) as usize;
        let aliased: Vec<bool> = (0..n).map(|i| sum(g, &o, i) > 24).collect();
        let mean = |img: &[u8], on: bool| {
            let v: Vec<u32> = (0..n)
                .filter(|&i| aliased[i] == on)
                .map(|i| sum(g, img, i))
                .collect();
            v.iter().sum::<u32>() as f64 / v.len().max(1) as f64
        };
        let (edge_f, edge_o, rest_f) = (mean(&f, true), mean(&o, true), mean(&f, false));
        let flip = flip_mean(g, &f, SIZE, SIZE);
        rows.push(format!(
            "{name}: on {} aliased pixels FXAA {edge_f:.1} / none {edge_o:.1}, elsewhere {rest_f:.2}, FLIP {flip:.4}",
            aliased.iter().filter(|a| **a).count()
        ));
        bad |= edge_f > 0.75 * edge_o || rest_f > 2.0 || flip > 0.02;
    }
    eprintln!("{}", rows.join("\n"));
    assert!(!bad, "{}", rows.join("\n"));
}

#[test]
fn the_velocity_plot_matches_its_golden() {
    let plot = Plot {
        title: "V(q_i)".into(),
        x_label: "t".into(),
        y_label: "V".into(),
        series: vec![Series {
            label: "slerp".into(),
            color: Color::parse("red").unwrap(),
            points: (0..=40)
                .map(|i| (i as f64 / 20.0, if i < 20 { 0.5 } else { 0.8 }))
                .collect(),
            marks: None,
        }],
        keys: vec![0.0, 1.0, 2.0],
        size: (SIZE, 180),
    };
    check_golden("plot-velocity", &plot.rgba().unwrap(), SIZE, 180);
    let svg = plot.svg().unwrap();
    // the subscript is typeset, not printed as a literal underscore
    assert!(svg.starts_with("<svg") && svg.contains("V(qᵢ)") && svg.contains("<polyline"));
    assert!(!svg.contains("q_i"), "no literal underscore");
}

#[test]
fn the_golden_threshold_sees_real_changes() {
    // A recoloured curve and a camera turned by one degree must both exceed the threshold.
    let (_, base_toml) = golden_scenes()
        .into_iter()
        .find(|(n, _)| *n == "curve-sphere")
        .unwrap();
    let (a, _) = render(&base_toml, SIZE);
    let (b, _) = render(
        &base_toml.replace("color = \"red\"", "color = \"#c03030\""),
        SIZE,
    );
    let (c, _) = render(
        &base_toml.replace("eye = [3.2, 2.2, 1.8]", "eye = [3.2, 2.25, 1.8]"),
        SIZE,
    );
    let (d, _) = render(&base_toml, SIZE);
    assert_eq!(
        flip_mean(&a, &d, SIZE, SIZE),
        0.0,
        "renders are deterministic"
    );
    // as `check_golden` compares: shading noise of two levels taken out first
    let mb = flip_mean(&a, &without_shading_noise(&a, &b), SIZE, SIZE);
    let mc = flip_mean(&a, &without_shading_noise(&a, &c), SIZE, SIZE);
    eprintln!("mean FLIP: recoloured curve {mb}, camera moved {mc}");
    assert!(
        mb > FLIP_THRESHOLD && mc > FLIP_THRESHOLD,
        "recolour {mb}, camera {mc}"
    );
    // and shading noise alone (every channel of every pixel one or two levels off) passes
    let noisy: Vec<u8> = a
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            if i % 4 == 3 {
                v
            } else {
                v.saturating_add(1 + (i % 2) as u8).min(254)
            }
        })
        .collect();
    assert!(
        flip_mean(&a, &noisy, SIZE, SIZE) > FLIP_THRESHOLD,
        "the noise is visible to FLIP"
    );
    assert_eq!(
        flip_mean(&a, &without_shading_noise(&a, &noisy), SIZE, SIZE),
        0.0
    );
}

fn pixel(px: &[u8], x: f32, y: f32) -> [u8; 3] {
    let (xi, yi) = (x.floor() as u32, y.floor() as u32);
    let i = ((yi * SIZE + xi) * 4) as usize;
    [px[i], px[i + 1], px[i + 2]]
}

#[test]
fn a_key_is_drawn_where_the_camera_projects_it() {
    for (space, key) in [
        ("sphere", [0.0, 0.6, 0.8]),
        ("hyperbolic", [1.5430806348152437, 1.1752011936438014, 0.0]),
    ] {
        let surf = if space == "sphere" {
            "sphere"
        } else {
            "hyperbolic"
        };
        let toml = format!(
            "[[surface]]\nkind = \"{surf}\"\nopacity = 0.0\ngrid = false\n[[curve]]\nspace = \"{space}\"\nmethod = \"slerp\"\nkeys = [[1.0, 0.0, 0.0], {:?}]\nkey_color = \"#00ff00\"\nkey_labels = false\nkey_radius = 0.08\ncolor = \"#0000ff\"\nradius = 0.01\n",
            key
        );
        let (px, b) = render(&toml, SIZE);
        let (x, y, _) = b
            .camera
            .project(glam::DVec3::from(key), SIZE, SIZE)
            .unwrap();
        let c = pixel(&px, x, y);
        assert!(
            c[1] > c[0].saturating_add(60) && c[1] > c[2].saturating_add(60),
            "{space}: pixel at the key ({x},{y}) is {c:?}"
        );
    }
}

#[test]
fn the_sphere_silhouette_is_where_the_camera_says() {
    let toml = "[camera]\neye = [5.0, 0.0, 0.0]\ntarget = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\nprojection = \"orthographic\"\nheight = 3.0\n[[surface]]\nkind = \"sphere\"\nopacity = 1.0\ngrid = false\ncolor = \"#ff0000\"\n";
    let (px, b) = render(toml, SIZE);
    let centre = b.camera.project(glam::DVec3::ZERO, SIZE, SIZE).unwrap();
    let edge = b
        .camera
        .project(glam::DVec3::new(0.0, 1.0, 0.0), SIZE, SIZE)
        .unwrap();
    let r = (edge.0 - centre.0).abs();
    assert!((r - SIZE as f32 / 3.0).abs() < 0.5, "radius {r}");
    for k in 0..16 {
        let a = k as f32 / 16.0 * std::f32::consts::TAU;
        let inside = pixel(
            &px,
            centre.0 + 0.93 * r * a.cos(),
            centre.1 + 0.93 * r * a.sin(),
        );
        let outside = pixel(
            &px,
            centre.0 + 1.07 * r * a.cos(),
            centre.1 + 1.07 * r * a.sin(),
        );
        assert!(
            inside[0] > inside[1].saturating_add(60) && inside[0] > inside[2].saturating_add(60),
            "inside at {a}: {inside:?}"
        );
        assert_eq!(outside, [255, 255, 255], "outside at {a}");
    }
}

#[test]
fn a_curve_behind_a_translucent_surface_is_tinted_by_it() {
    // The same half great circle, seen in front of the sphere and through it (behind).
    let toml = |eye: &str| {
        format!("[camera]\neye = {eye}\ntarget = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\nfov = 30.0\n[[surface]]\nkind = \"sphere\"\nopacity = 0.5\ngrid = false\ncolor = \"#4060ff\"\n[[curve]]\nspace = \"sphere\"\nmethod = \"slerp\"\nkeys = [[0,-1,0],[1,0,0],[0,1,0]]\ncolor = \"#ff0000\"\nshow_keys = false\nradius = 0.05\n")
    };
    let front = render(&toml("[5.0, 0.0, 0.0]"), SIZE);
    let back = render(&toml("[-5.0, 0.0, 0.0]"), SIZE);
    // a point of the curve facing the camera in `front` and away from it in `back`
    let p = glam::DVec3::new(0.9239, 0.3827, 0.0);
    let (xf, yf, _) = front.1.camera.project(p, SIZE, SIZE).unwrap();
    let (xb, yb, _) = back.1.camera.project(p, SIZE, SIZE).unwrap();
    let cf = pixel(&front.0, xf, yf);
    let cb = pixel(&back.0, xb, yb);
    assert!(cf[0] > 180 && cf[2] < 110, "front {cf:?}");
    assert!(
        cb[2] as i32 > cf[2] as i32 + 40,
        "behind the surface the curve is tinted blue: {cb:?} vs {cf:?}"
    );
    assert!(cb[0] > cb[1], "but still reads as the red curve: {cb:?}");
}

#[test]
fn vulkan_and_gl_give_the_same_picture() {
    // Both backends are required (CI has lavapipe and llvmpipe's GL): a missing one fails,
    // saying which and what to install, rather than leaving nothing to compare.
    let (vk, gl) = (painter_or_why(Api::Vulkan), painter_or_why(Api::Gl));
    let missing: Vec<String> = [("Vulkan", &vk), ("OpenGL (EGL)", &gl)]
        .into_iter()
        .filter_map(|(api, p)| p.as_ref().err().map(|why| format!("{api} missing: {why}")))
        .collect();
    assert!(
        missing.is_empty(),
        "this test compares Vulkan with GL and needs both backends:\n{}",
        missing.join("\n")
    );
    let (vk, gl) = (vk.unwrap(), gl.unwrap());
    let names = ["curve-sphere", "curve-hyperbolic", "surface-lorentzian"];
    let scenes: Vec<_> = golden_scenes()
        .into_iter()
        .filter(|(n, _)| names.contains(n))
        .collect();
    assert_eq!(scenes.len(), names.len(), "a compared scene is missing");
    for (name, toml) in scenes {
        let (a, _) = render_with(vk, &toml, SIZE);
        let (b, _) = render_with(gl, &toml, SIZE);
        let m = flip_mean(&a, &b, SIZE, SIZE);
        eprintln!("{name}: Vulkan vs GL mean FLIP {m}");
        assert!(m < FLIP_THRESHOLD, "{name}: Vulkan vs GL mean FLIP {m}");
    }
}

/// Without vertex storage (WebGL2), tubes and lines are made on the CPU by the mirror of
/// `vs_tube` and drawn from vertex buffers: the same picture as the storage-buffer shaders.
#[test]
fn tubes_from_vertex_buffers_match_the_storage_shaders() {
    use slerpscope::render::{renderer::OFFSCREEN_FORMAT, Gpu, Painter, Renderer};
    let mut gpu = Gpu::request(Api::Auto).unwrap();
    gpu.antialias = slerpscope::render::Antialias::Msaa;
    let r = Renderer::with_vertex_storage(&gpu, OFFSCREEN_FORMAT, false);
    let plain = std::sync::Mutex::new(Painter::with_renderer(gpu, r));
    let line = format!(
        "{}[[surface]]\nkind = \"sphere\"\n[[curve]]\nspace = \"sphere\"\nmethod = \"squad\"\nkeys = [[1,0,0],[0,0.6,0.8],[0,1,0]]\nstyle = \"line\"\nkey_labels = false\n",
        sphere_cam()
    );
    let mut scenes = golden_scenes();
    scenes.push(("line-sphere", line));
    for (name, toml) in scenes {
        let (a, _) = render(&toml, SIZE);
        let (b, _) = render_with(&plain, &toml, SIZE);
        let m = flip_mean(&a, &b, SIZE, SIZE);
        eprintln!("{name}: storage vs vertex buffers mean FLIP {m}");
        assert!(
            m < FLIP_THRESHOLD,
            "{name}: storage vs vertex buffers mean FLIP {m}"
        );
    }
}

/// Every 3-D panel of the figures fills its frame: the bounding box of what is drawn spans at
/// least 60% of the width and of the height between the legend and the caption.
#[test]
fn every_figure_panel_fills_its_frame() {
    use slerpscope::figures::{self, PanelKind};
    let p = default_painter();
    let mut thin = Vec::new();
    for panel in figures::all().unwrap() {
        let PanelKind::Scene(s) = &panel.kind else {
            continue;
        };
        let mut s = (**s).clone();
        s.size = Some([384, 384]);
        let b = slerpscope::render::scene::build(&s).unwrap();
        let px = crate::common::lock(p).paint(&b).unwrap();
        let (fw, fh) = fill_fraction(&px, 384, 384, [255; 3], subject_band(&b));
        if fw < 0.6 || fh < 0.6 {
            thin.push(format!("{}: {fw:.2} × {fh:.2}", panel.id));
        }
    }
    assert!(
        thin.is_empty(),
        "panels that leave their frame empty: {thin:?}"
    );
}

/// The fill fractions of the PNG panels in `FILL_DIR` (default `screenshots/`), as a table
/// (`cargo test --release --test it render::fill_table -- --ignored --nocapture`).
#[test]
#[ignore]
fn fill_table() {
    use slerpscope::figures::{self, PanelKind};
    let dir = std::env::var("FILL_DIR").unwrap_or_else(|_| "screenshots".into());
    println!("| panel | width | height |\n|---|---|---|");
    for panel in figures::all().unwrap() {
        let PanelKind::Scene(s) = &panel.kind else {
            continue;
        };
        let Ok(img) = image::open(std::path::Path::new(&dir).join(panel.file_name())) else {
            continue;
        };
        let img = img.to_rgba8();
        let mut s = (**s).clone();
        s.size = Some([img.width(), img.height()]);
        let b = slerpscope::render::scene::build(&s).unwrap();
        let (fw, fh) = fill_fraction(
            img.as_raw(),
            img.width(),
            img.height(),
            [255; 3],
            subject_band(&b),
        );
        println!("| {} | {fw:.2} | {fh:.2} |", panel.id);
    }
}
