//! `render`, `plot` and `figures` as a user runs them.

use crate::common::run_in_dir as run;

fn png_size(p: &std::path::Path) -> (u32, u32) {
    let img = image::open(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    (img.width(), img.height())
}

fn example(name: &str) -> String {
    format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"))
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
    std::fs::write(
        d.path().join("bad.toml"),
        "[[light]]\ndirection = [0, 0, 0]\n",
    )
    .unwrap();
    let o = run(&["render", "bad.toml", "--size", "64x64"], d.path());
    assert!(String::from_utf8_lossy(&o.stderr)
        .contains("light[0].direction: must be a non-zero direction"));
}
