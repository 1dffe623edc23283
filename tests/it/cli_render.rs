//! `render`, `plot` and `figures` as a user runs them.

use crate::common::run_in_dir as run;

fn png_size(p: &std::path::Path) -> (u32, u32) {
    let img = image::open(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    (img.width(), img.height())
}

fn example(name: &str) -> String {
    format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The picture the library paints for scene file `path` at `w × h`, as the command line
/// renders it (on the GPU unless the scene says otherwise, the device's default
/// anti-aliasing).
fn library_picture(path: &str, w: u32, h: u32) -> (Vec<u8>, u32, u32) {
    use slerpscope::render::scene;
    static PAINTER: std::sync::OnceLock<std::sync::Mutex<slerpscope::render::Painter>> =
        std::sync::OnceLock::new();
    let painter = PAINTER.get_or_init(|| crate::common::painter_with(None));
    let mut f = scene::parse(&std::fs::read_to_string(path).unwrap()).unwrap();
    f.size = Some([w, h]);
    f.backend = f.backend.or(Some(scene::Backend::Gpu));
    let b = scene::build(&f).unwrap();
    let px = crate::common::lock(painter).paint(&b).unwrap();
    let (w, h) = b.output_size();
    (px, w, h)
}

/// What the command line wrote is the library's picture of the same scene (mean FLIP under
/// the golden threshold), not merely a PNG of the right size.
fn same_picture_as_the_library(png: &std::path::Path, scene: &str, w: u32, h: u32) {
    let img = image::open(png).unwrap().to_rgba8();
    let (px, lw, lh) = library_picture(scene, w, h);
    assert_eq!((img.width(), img.height()), (lw, lh), "{}", png.display());
    let m = crate::common::flip_mean(img.as_raw(), &px, lw, lh);
    assert!(
        m < crate::common::FLIP_THRESHOLD,
        "{}: mean FLIP {m} against the library's picture of {scene}",
        png.display()
    );
}

#[test]
fn render_scene_files_and_curve_flags() {
    let d = tempfile::tempdir().unwrap();
    for ex in [
        "squad-sphere.toml",
        "msquad-hyperbolic.toml",
        "bezier-desitter.toml",
        "airplane-quaternion.toml",
        "boost-split.toml",
        "stereographic.toml",
    ] {
        let out = d.path().join(ex.replace(".toml", ".png"));
        let o = run(
            &[
                "render",
                &example(ex),
                "--size",
                "200x150",
                "--output",
                out.to_str().unwrap(),
            ],
            d.path(),
        );
        assert!(
            o.status.success(),
            "{ex}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(
            o.stderr.is_empty(),
            "{ex}: quiet on success: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert_eq!(png_size(&out), (200, 150));
        same_picture_as_the_library(&out, &example(ex), 200, 150);
    }
    // default output name: the scene's stem in the current directory
    let o = run(
        &["render", &example("squad-sphere.toml"), "--size", "64x64"],
        d.path(),
    );
    assert!(o.status.success());
    assert_eq!(png_size(&d.path().join("squad-sphere.png")), (64, 64));
    let o = run(
        &[
            "render",
            "--space",
            "hyperbolic",
            "--method",
            "squad",
            "--key",
            "1,0,0",
            "--key",
            "1.5,1,0.5",
            "--key",
            "2,0,1.7320508075688772",
            "--normalize",
            "--size",
            "96x96",
        ],
        d.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(png_size(&d.path().join("curve.png")), (96, 96));
}

#[test]
fn plot_png_and_svg() {
    let d = tempfile::tempdir().unwrap();
    let args = [
        "plot",
        "--space",
        "sphere",
        "--method",
        "slerp",
        "--key",
        "1,0,0",
        "--key",
        "0,1,0",
        "--key",
        "0,0.6,0.8",
    ];
    let mut a = args.to_vec();
    a.extend(["--output", "v.svg"]);
    let o = run(&a, d.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(d.path().join("v.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("angular velocity"));
    let mut a = args.to_vec();
    a.extend(["--output", "v.png", "--size", "300x200"]);
    assert!(run(&a, d.path()).status.success());
    assert_eq!(png_size(&d.path().join("v.png")), (300, 200));
}

#[test]
fn figures_writes_the_named_panels() {
    let d = tempfile::tempdir().unwrap();
    let o = run(
        &[
            "figures", "--out", "figs", "--size", "96", "--only", "2.8c", "--only", "3.6f",
        ],
        d.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let names: Vec<String> = std::fs::read_dir(d.path().join("figs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
    assert!(
        names.contains(&"fig-2.8c-smoothed-with-inner-points.png".to_string()),
        "{names:?}"
    );
    assert!(
        names.contains(&"fig-3.6f-angular-velocity.png".to_string()),
        "{names:?}"
    );
}

#[test]
fn render_errors_are_one_line_and_touch_nothing() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(
        d.path().join("bad.toml"),
        "[[curve]]\nspace = \"sphere\"\nmethod = \"slerp\"\nkeys = [[1,0,0],[0,2,0]]\n",
    )
    .unwrap();
    std::fs::write(
        d.path().join("typo.toml"),
        "[[surface]]\nkind = \"sphere\"\ncolour = \"red\"\n",
    )
    .unwrap();
    std::fs::write(
        d.path().join("color.toml"),
        "[[surface]]\nkind = \"sphere\"\ncolor = \"#zz\"\n",
    )
    .unwrap();
    std::fs::write(d.path().join("keep.png"), "precious").unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["render", "bad.toml", "-o", "keep.png"],
            "bad.toml: curve[0].keys: key 1 (0,2,0) is not a point of the unit sphere",
        ),
        (
            vec!["render", "typo.toml", "-o", "keep.png"],
            "typo.toml: line 3, column 1: unknown field `colour`",
        ),
        (
            vec!["render", "color.toml", "-o", "keep.png"],
            "surface[0].color: '#zz' is not a colour",
        ),
        (
            vec!["render", "missing.toml", "-o", "keep.png"],
            "cannot read the scene 'missing.toml'",
        ),
        (
            vec!["render", "bad.toml", "--size", "0x10", "-o", "keep.png"],
            "--size '0x10' is not a size",
        ),
        (
            vec!["render", "bad.toml", "--size", "wide", "-o", "keep.png"],
            "--size 'wide' is not a size",
        ),
        (
            vec![
                "render", "--space", "sphere", "--method", "slerp", "--key", "1,0,0", "--key",
                "0,1,0", "--size", "99999x10", "-o", "keep.png",
            ],
            "exceeds the adapter's texture limit",
        ),
        (
            vec!["render", "typo.toml", "--space", "sphere", "-o", "keep.png"],
            "give either a scene file or curve flags",
        ),
        (
            vec!["render", "--method", "slerp", "-o", "keep.png"],
            "--space is required",
        ),
        (
            vec![
                "render", "--space", "sphere", "--method", "slerp", "--key", "1,0,0", "--key",
                "0,1,0", "-o", "keep.jpg",
            ],
            "must end in .png",
        ),
        (
            vec![
                "plot", "--space", "sphere", "--method", "slerp", "--key", "1,0,0", "--key",
                "0,1,0", "-o", "keep.gif",
            ],
            "must end in .png or .svg",
        ),
        (
            vec!["figures", "--only", "9.9", "--out", "keep-dir"],
            "--only 9.9: no such panel",
        ),
    ];
    for (args, needle) in cases {
        let o = run(&args, d.path());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(needle),
            "{args:?}\n  wanted: {needle}\n  got:    {err}"
        );
        assert!(o.stdout.is_empty());
        assert_eq!(
            std::fs::read_to_string(d.path().join("keep.png")).unwrap(),
            "precious"
        );
    }
    // an anti-aliasing the environment names that does not exist: refused before anything
    for args in [
        vec!["figures", "--only", "2.1a", "--out", "keep-dir"],
        vec![
            "render", "--space", "sphere", "--method", "slerp", "--key", "1,0,0", "--key", "0,1,0",
            "-o", "keep.png",
        ],
    ] {
        let o = crate::common::bin()
            .args(&args)
            .current_dir(d.path())
            .env("SLERPSCOPE_AA", "smooth")
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(
            err.trim_end(),
            "error: SLERPSCOPE_AA: 'smooth' is no anti-aliasing; expected msaa, fxaa or off"
        );
        assert!(o.stdout.is_empty());
        assert_eq!(
            std::fs::read_to_string(d.path().join("keep.png")).unwrap(),
            "precious"
        );
    }
    let left: Vec<_> = std::fs::read_dir(d.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 4, "no stray files: {left:?}");
}

#[test]
fn sample_and_velocity_on_the_gpu_match_the_cpu() {
    let d = tempfile::tempdir().unwrap();
    let base = [
        "--space",
        "hyperbolic",
        "--method",
        "squad",
        "--key",
        "1,0,0",
        "--key",
        "1.5,1,0.5",
        "--key",
        "2,0,1.7320508075688772",
        "--normalize",
        "--samples",
        "50",
    ];
    for sub in ["sample", "velocity"] {
        let mut cpu = vec![sub];
        cpu.extend_from_slice(&base);
        let mut gpu = cpu.clone();
        gpu.extend(["--backend", "gpu"]);
        let (a, b) = (run(&cpu, d.path()), run(&gpu, d.path()));
        assert!(
            a.status.success() && b.status.success(),
            "{}",
            String::from_utf8_lossy(&b.stderr)
        );
        let (ta, tb) = (
            String::from_utf8(a.stdout).unwrap(),
            String::from_utf8(b.stdout).unwrap(),
        );
        assert_eq!(ta.lines().count(), tb.lines().count());
        for (x, y) in ta.lines().zip(tb.lines()).skip(1) {
            for (p, q) in x.split(',').zip(y.split(',')) {
                let (p, q): (f64, f64) = (p.parse().unwrap(), q.parse().unwrap());
                let tol = if sub == "sample" {
                    2e-6 * p.abs().max(1.0)
                } else {
                    1e-5
                };
                assert!((p - q).abs() <= tol, "{sub}: {x} vs {y}");
            }
        }
    }
}

#[test]
fn an_obj_model_is_turned_along_the_curve() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(
        d.path().join("tet.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
    )
    .unwrap();
    let scene = "[[curve]]\nspace = \"quaternion\"\nmethod = \"slerp\"\nkeys = [[1,0,0,0],[0.7071,0.7071,0,0]]\nnormalize = true\n[model]\nkind = \"obj\"\npath = \"tet.obj\"\nat = [0.0, 1.0]\nscale = 0.4\n";
    std::fs::write(d.path().join("s.toml"), scene).unwrap();
    let o = run(&["render", "s.toml", "--size", "96x96"], d.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(png_size(&d.path().join("s.png")), (96, 96));
    // the model is in the picture: its tan (#c8a070, shaded) where the scene without it has
    // none, and the picture is the library's
    let tan = |p: &std::path::Path| {
        image::open(p)
            .unwrap()
            .to_rgba8()
            .pixels()
            .filter(|px| {
                let [r, g, b, _] = px.0.map(i32::from);
                r > g && g > b && r - b > 40 && r > 60
            })
            .count()
    };
    std::fs::write(
        d.path().join("none.toml"),
        scene.split("[model]").next().unwrap(),
    )
    .unwrap();
    let o = run(&["render", "none.toml", "--size", "96x96"], d.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (with, without) = (
        tan(&d.path().join("s.png")),
        tan(&d.path().join("none.png")),
    );
    assert!(
        with > 40 && without < 5,
        "tan pixels: {with} with the model, {without} without"
    );
    // (the library reads the model from its absolute path: it reads paths from the current
    // directory, as the command line does)
    let abs = d.path().join("abs.toml");
    let tet = d.path().join("tet.obj");
    std::fs::write(&abs, scene.replace("tet.obj", tet.to_str().unwrap())).unwrap();
    same_picture_as_the_library(&d.path().join("s.png"), abs.to_str().unwrap(), 96, 96);
    std::fs::write(
        d.path().join("bad.toml"),
        scene.replace("tet.obj", "missing.obj"),
    )
    .unwrap();
    let o = run(&["render", "bad.toml", "--size", "96x96"], d.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err.contains("model.path: cannot read the OBJ file 'missing.obj'"),
        "{err}"
    );
}

#[test]
fn a_3d_panel_with_its_plot_in_one_picture() {
    let d = tempfile::tempdir().unwrap();
    let o = run(
        &[
            "render",
            &example("slerp-with-velocity.toml"),
            "--size",
            "200x160",
            "--output",
            "f.png",
        ],
        d.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // the plot (half the height) goes under the 3-D panel
    assert_eq!(png_size(&d.path().join("f.png")), (200, 240));
    same_picture_as_the_library(
        &d.path().join("f.png"),
        &example("slerp-with-velocity.toml"),
        200,
        160,
    );
    std::fs::write(
        d.path().join("bad.toml"),
        "[[light]]\ndirection = [0, 0, 0]\n",
    )
    .unwrap();
    let o = run(&["render", "bad.toml", "--size", "64x64"], d.path());
    assert!(String::from_utf8_lossy(&o.stderr)
        .contains("light[0].direction: must be a non-zero direction"));
}

/// `--only` takes a whole figure (2.8: its four panels) as well as a panel, and the summary
/// counts in the singular for one.
#[test]
fn figures_only_takes_a_figure_or_a_panel() {
    let d = tempfile::tempdir().unwrap();
    let o = run(
        &["figures", "--only", "2.8", "--out", "a", "--size", "96"],
        d.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut names: Vec<String> = std::fs::read_dir(d.path().join("a"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "fig-2.8a-keys-piecewise.png",
            "fig-2.8b-keys-and-inner-quadrangle.png",
            "fig-2.8c-smoothed-with-inner-points.png",
            "fig-2.8d-squad.png"
        ]
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("4 panels in "));
    let o = run(
        &["figures", "--only", "2.2", "--out", "b", "--size", "96"],
        d.path(),
    );
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("1 panel in "), "{err}");
    // 2.8 names 2.8a…d, not 2.8x or 2.80
    let o = run(&["figures", "--only", "2.", "--out", "c"], d.path());
    assert_eq!(o.status.code(), Some(2));
}
