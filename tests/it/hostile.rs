//! Hostile inputs on the command line: huge sizes and sample counts, files that are not files,
//! scenes with non-finite or out-of-range values, scenes too large to build, a bare
//! invocation, a closed standard output. Every case must end with exit status 2, exactly one
//! stderr line starting `error: ` (short, naming what was wrong), nothing on stdout, and the
//! directory it ran in exactly as it was.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::common::{bin, runtime_dir};

/// Name → (length, modification time, first bytes) of everything in `dir`, recursively.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, (u64, std::time::SystemTime, Vec<u8>)> {
    let mut out = BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let e = e.unwrap();
            let p = e.path();
            let m = std::fs::symlink_metadata(&p).unwrap();
            if m.is_dir() {
                todo.push(p.clone());
            }
            let head = if m.is_file() && m.len() < (1 << 20) {
                std::fs::read(&p).unwrap()
            } else {
                Vec::new()
            };
            out.insert(p, (m.len(), m.modified().unwrap(), head));
        }
    }
    out
}

/// Runs with a watchdog: a hang fails the test instead of stalling it.
fn run_in(dir: &Path, mut cmd: Command) -> Output {
    let child = cmd
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run slerpscope");
    let (tx, rx) = std::sync::mpsc::channel();
    let pid = child.id();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    match rx.recv_timeout(Duration::from_secs(120)) {
        Ok(o) => o.unwrap(),
        Err(_) => {
            // SAFETY: kill(2) of the child we started
            unsafe { libc::kill(pid as i32, libc::SIGKILL) };
            panic!("the command hung for 120 s: {cmd:?}");
        }
    }
}

/// Checks the contract on one hostile case; `expect` must occur in the error line.
fn refuse(name: &str, dir: &Path, cmd: Command, expect: &[&str]) {
    let before = snapshot(dir);
    let t = Instant::now();
    let o = run_in(dir, cmd);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{name}: exit status {:?} (stderr: {err})",
        o.status
    );
    assert!(o.stdout.is_empty(), "{name}: stdout not empty");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{name}: not one stderr line: {err}");
    assert!(lines[0].starts_with("error: "), "{name}: {err}");
    assert!(
        lines[0].len() < 400,
        "{name}: the error line is {} characters long: {err}",
        lines[0].len()
    );
    for e in expect {
        assert!(lines[0].contains(e), "{name}: '{e}' missing from: {err}");
    }
    assert_eq!(
        snapshot(dir),
        before,
        "{name}: the directory changed (created or touched a file)"
    );
    assert!(
        t.elapsed() < Duration::from_secs(60),
        "{name}: refusing took {:?}",
        t.elapsed()
    );
}

fn tempdir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

const CURVE: [&str; 8] = [
    "--space", "sphere", "--method", "slerp", "--key", "1,0,0", "--key", "0,1,0",
];

fn with_curve(args: &[&str]) -> Command {
    let mut c = bin();
    c.arg(args[0]).args(CURVE).args(&args[1..]);
    c
}

#[test]
fn huge_sizes_and_sample_counts_are_refused_before_any_memory_is_committed() {
    let d = tempdir();
    let cases: [(&str, &[&str], &[&str]); 7] = [
        (
            "render 12000x12000",
            &["render", "--size", "12000x12000", "-o", "a.png"],
            &["--size 12000x12000", "8192x8192"],
        ),
        (
            "plot 40000x40000",
            &["plot", "--size", "40000x40000", "--output", "x.png"],
            &["--size 40000x40000"],
        ),
        (
            "animate 20000x20000",
            &["animate", "--size", "20000x20000", "-o", "a.gif"],
            &["--size 20000x20000"],
        ),
        (
            "plot samples",
            &["plot", "--samples", "999999999", "-o", "x.png"],
            &["--samples 999999999", "4194304"],
        ),
        (
            "render cpu samples",
            &[
                "render",
                "--backend",
                "cpu",
                "--samples",
                "999999999",
                "-o",
                "a.png",
            ],
            &["--samples 999999999"],
        ),
        (
            "render gpu samples",
            &["render", "--samples", "999999999", "-o", "a.png"],
            &["--samples 999999999"],
        ),
        (
            "animate samples",
            &["animate", "--samples", "999999999", "-o", "a.gif"],
            &["--samples 999999999"],
        ),
    ];
    for (name, args, expect) in cases {
        refuse(name, d.path(), with_curve(args), expect);
    }
}

fn scene_case(name: &str, toml: &str, expect: &[&str]) {
    let d = tempdir();
    std::fs::write(d.path().join("s.toml"), toml).unwrap();
    let mut c = bin();
    c.args(["render", "s.toml", "--size", "64x64", "-o", "out.png"]);
    refuse(name, d.path(), c, expect);
}

const ARC: &str =
    "[[curve]]\nspace = \"sphere\"\nmethod = \"slerp\"\nkeys = [[1, 0, 0], [0, 1, 0]]\n";

#[test]
fn non_finite_and_out_of_range_scene_values_name_the_key_and_line() {
    let poly = "[[polyline]]\npoints = [[0, 0, 0], [1, 1, 1]]\n";
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "arrow to inf",
            "[[arrow]]\nfrom = [0, 0, 0]\nto = [inf, 0, 0]\n".into(),
            vec!["arrow[0].to: ", "(line 3)", "inf"],
        ),
        (
            "polyline NaN point",
            "[[polyline]]\npoints = [[0, 0, 0],\n  [nan, 1, 1], [1, 0, 0]]\n".into(),
            vec!["polyline[0].points[1]: ", "(line 3)", "NaN"],
        ),
        (
            "camera eye NaN",
            format!("[camera]\neye = [nan, 1, 1]\n{poly}"),
            vec!["camera.eye: ", "(line 2)"],
        ),
        (
            "camera up NaN",
            format!("[camera]\neye = [3, 1, 1]\nup = [0, nan, 1]\n{poly}"),
            vec!["camera.up: ", "(line 3)"],
        ),
        (
            "camera target 1e308",
            format!("[camera]\ntarget = [1e308, 0, 0]\n{poly}"),
            vec!["camera.target", "1e308"],
        ),
        (
            "orthographic height NaN",
            format!("[camera]\nprojection = \"orthographic\"\nheight = nan\n{poly}"),
            vec!["camera.height: ", "(line 3)"],
        ),
        (
            "eye at the target",
            format!("[camera]\neye = [1, 1, 1]\ntarget = [1, 1, 1]\n{poly}"),
            vec!["camera.eye"],
        ),
        (
            "up along the view",
            format!("[camera]\neye = [0, 0, 5]\ntarget = [0, 0, 0]\nup = [0, 0, 2]\n{poly}"),
            vec!["camera.up", "parallel"],
        ),
        (
            "negative curve radius",
            format!("{ARC}radius = -1.0\n"),
            vec!["curve[0].radius: ", "(line 5)", "-1"],
        ),
        (
            "NaN curve radius",
            format!("{ARC}{ARC}radius = nan\n"),
            vec!["curve[1].radius: ", "(line 9)"],
        ),
        (
            "NaN upto",
            format!("{ARC}upto = nan\n"),
            vec!["curve[0].upto"],
        ),
        (
            "negative light intensity",
            format!("{poly}[[light]]\ndirection = [1, 1, 1]\nintensity = -1.0\n"),
            vec!["light[0].intensity: ", "(line 5)"],
        ),
        (
            "zero light direction",
            format!("{poly}[[light]]\ndirection = [0, 0, 0]\n"),
            vec!["light[0].direction"],
        ),
        (
            "plane step 0",
            "[[surface]]\nkind = \"plane\"\nstep = 0.0\n".into(),
            vec!["surface[0].step: ", "(line 3)"],
        ),
        (
            "plane half -1",
            "[[surface]]\nkind = \"plane\"\nhalf = -1.0\n".into(),
            vec!["surface[0].half"],
        ),
        (
            "plane with billions of grid lines",
            "[[surface]]\nkind = \"plane\"\nstep = 1e-9\n".into(),
            vec!["surface[0].step", "grid lines"],
        ),
        (
            "point radius inf",
            "[[point]]\nat = [0, 0, 0]\nradius = inf\n".into(),
            vec!["point[0].radius"],
        ),
        (
            "NaN plot height",
            format!("{ARC}[plot]\nheight = nan\n"),
            vec!["plot.height"],
        ),
        (
            "model scale -1",
            format!("{ARC}[model]\nscale = -1.0\n"),
            vec!["model.scale"],
        ),
        (
            "scene size 100000x100000",
            format!("size = [100000, 100000]\n{ARC}"),
            vec!["size", "8192x8192"],
        ),
        (
            "scene samples 999999999",
            format!("{ARC}samples = 999999999\n"),
            vec!["curve[0].samples: ", "(line 5)"],
        ),
    ];
    for (name, toml, expect) in cases {
        let d = tempdir();
        std::fs::write(d.path().join("s.toml"), &toml).unwrap();
        let mut c = bin();
        // no --size: the scene's own size (or the default) is checked
        c.args(["render", "s.toml", "-o", "out.png"]);
        refuse(name, d.path(), c, &expect);
    }
}

#[test]
fn scenes_too_large_to_build_are_refused() {
    let keys: Vec<String> = (0..200_000)
        .map(|i| {
            let a = i as f64 * 1e-4;
            format!("[{}, {}, 0]", a.cos(), a.sin())
        })
        .collect();
    scene_case(
        "200000 keys",
        &format!(
            "[[curve]]\nspace = \"sphere\"\nmethod = \"slerp\"\nsamples = 2\nkeys = [{}]\n",
            keys.join(", ")
        ),
        &["curve[0].keys", "200000", "10000"],
    );
    scene_case(
        "20000 curves",
        &ARC.repeat(20_000),
        &["curve", "20000 curves", "1000"],
    );
    let balls: String = (0..30_000)
        .map(|i| format!("[[point]]\nat = [{}, 0, 0]\n", i as f64 * 1e-4))
        .collect();
    scene_case("30000 points", &balls, &["30000", "20000"]);
}

#[test]
fn inputs_that_are_not_regular_files_or_too_large_are_refused() {
    let d = tempdir();
    // a sparse OBJ beyond the limit: no disk space used
    let big = d.path().join("big.obj");
    std::fs::File::create(&big)
        .unwrap()
        .set_len((64 << 20) + 1)
        .unwrap();
    std::fs::create_dir(d.path().join("adir.obj")).unwrap();
    for (name, path, expect) in [
        ("/dev/zero model", "/dev/zero", "not a regular file"),
        ("directory model", "adir.obj", "is a directory"),
        ("huge model", "big.obj", "67108865 bytes"),
    ] {
        std::fs::write(
            d.path().join("m.toml"),
            format!("[[curve]]\nspace = \"quaternion\"\nmethod = \"slerp\"\nkeys = [[1, 0, 0, 0], [0, 1, 0, 0]]\n[model]\nkind = \"obj\"\npath = \"{path}\"\n"),
        )
        .unwrap();
        let mut c = bin();
        c.args(["render", "m.toml", "--size", "64x64", "-o", "out.png"]);
        refuse(name, d.path(), c, &["model.path: ", "(line 7)", expect]);
    }
    let mut c = bin();
    c.args(["render", "/dev/zero", "-o", "out.png"]);
    refuse(
        "/dev/zero scene",
        d.path(),
        c,
        &["/dev/zero", "not a regular file"],
    );
    let mut c = bin();
    c.args(["render", ".", "-o", "out.png"]);
    refuse("directory scene", d.path(), c, &["is a directory"]);
}

#[test]
fn a_bare_invocation_is_a_usage_error_and_help_still_works() {
    let d = tempdir();
    refuse("bare", d.path(), bin(), &["subcommand", "--help"]);
    let o = run_in(d.path(), {
        let mut c = bin();
        c.arg("--help");
        c
    });
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).contains("Usage"));
}

#[test]
fn closed_standard_output_is_an_error() {
    let d = tempdir();
    for sub in ["sample", "velocity"] {
        let mut c = Command::new("sh");
        c.arg("-c")
            .arg("exec \"$0\" \"$@\" >&-")
            .arg(env!("CARGO_BIN_EXE_slerpscope"))
            .arg(sub)
            .args(CURVE)
            .env("XDG_RUNTIME_DIR", runtime_dir());
        refuse(sub, d.path(), c, &["standard output is closed"]);
    }
    // with a closed stdout a file output still works
    let mut c = Command::new("sh");
    c.arg("-c")
        .arg("exec \"$0\" \"$@\" >&-")
        .arg(env!("CARGO_BIN_EXE_slerpscope"))
        .arg("sample")
        .args(CURVE)
        .args(["-o", "x.csv"])
        .env("XDG_RUNTIME_DIR", runtime_dir());
    let o = run_in(d.path(), c);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::read_to_string(d.path().join("x.csv"))
        .unwrap()
        .starts_with("t,x,y,z"));
}

#[test]
fn outputs_that_cannot_be_written_are_refused() {
    let d = tempdir();
    std::fs::create_dir(d.path().join("dir.csv")).unwrap();
    let mut c = with_curve(&["sample", "-o", "dir.csv"]);
    c.current_dir(d.path());
    refuse("directory output", d.path(), c, &["dir.csv", "directory"]);
    let c = with_curve(&["sample", "-o", "missing/x.csv"]);
    refuse("missing directory", d.path(), c, &["missing"]);
}

/// The keys of issue reports that once gave wrong numbers with exit 0: each is now refused
/// with a line that names the key and the limit, or (last part) answered correctly.
#[test]
fn keys_the_arithmetic_cannot_take_are_refused_and_the_rest_is_right() {
    let d = tempdir();
    let sample = |args: &[&str]| {
        let mut c = bin();
        c.arg("sample").args(args);
        c
    };
    let far = |r: f64| format!("{},{},0", r.cosh(), r.sinh());
    let cases: Vec<(&str, Vec<String>, Vec<&str>)> = vec![
        (
            "a key of 1e308 (its square overflows)",
            vec![
                "--space",
                "sphere",
                "--method",
                "slerp",
                "--key",
                "1e308,0,0",
                "--key",
                "0,1,0",
            ]
            .into_iter()
            .map(String::from)
            .collect(),
            vec!["key 0", "is not a point of the unit sphere", "--normalize"],
        ),
        (
            "a lightlike key, huge, normalised",
            vec![
                "--space",
                "hyperbolic",
                "--method",
                "slerp",
                "--normalize",
                "--key",
                "1e300,1e300,0",
                "--key",
                "1,0,0",
            ]
            .into_iter()
            .map(String::from)
            .collect(),
            vec!["key 0", "lightlike"],
        ),
        (
            "a lightlike key that the relative tolerance once admitted",
            vec![
                "--space",
                "hyperbolic",
                "--method",
                "slerp",
                "--key",
                "1,0,0",
                "--key",
                "1e6,1e6,0",
            ]
            .into_iter()
            .map(String::from)
            .collect(),
            vec!["key 1", "lightlike"],
        ),
        (
            "a key at distance 20, beyond the supported range",
            vec![
                "--space".into(),
                "hyperbolic".into(),
                "--method".into(),
                "slerp".into(),
                "--key".into(),
                "1,0,0".into(),
                "--key".into(),
                far(20.0),
            ],
            vec!["key 1", "16777216"],
        ),
        (
            "squad whose inner quadrangle point lies beyond the range",
            vec![
                "--space",
                "hyperbolic",
                "--method",
                "squad",
                "--variant",
                "gram-schmidt",
                "--normalize",
                "--key",
                "275262.3357357403,234816.10904933227,-143634.07814522125",
                "--key",
                "214602.45449581774,195973.6473355195,87455.9490523256",
                "--key",
                "1,0,0",
            ]
            .into_iter()
            .map(String::from)
            .collect(),
            vec!["inner quadrangle point s_1", "16777216"],
        ),
        (
            "MSquad on the GPU beyond where f32 keeps its bound",
            vec![
                "--space".into(),
                "hyperbolic".into(),
                "--method".into(),
                "squad".into(),
                "--backend".into(),
                "gpu".into(),
                "--key".into(),
                "1,0,0".into(),
                "--key".into(),
                far(8.0),
                "--key".into(),
                format!("{},0,{}", 8f64.cosh(), 8f64.sinh()),
            ],
            vec![
                "GPU",
                "inner quadrangle point s_",
                "distance",
                "the limit is",
                "on the CPU",
            ],
        ),
    ];
    for (name, args, expect) in &cases {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        refuse(name, d.path(), sample(&a), expect);
        let mut v = bin();
        v.arg("velocity").args(&a);
        refuse(name, d.path(), v, expect);
    }

    // answered, and right
    let rows = |args: &[&str]| -> Vec<Vec<f64>> {
        let o = run_in(d.path(), sample(args));
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        String::from_utf8(o.stdout)
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect()
    };
    // huge and tiny keys normalise exactly
    for k in ["1e308,0,0", "1e-160,0,0", "4e-320,0,0"] {
        let r = rows(&[
            "--space",
            "sphere",
            "--method",
            "slerp",
            "--normalize",
            "--key",
            k,
            "--key",
            "0,1,0",
            "--samples",
            "2",
        ]);
        assert_eq!(r[0], vec![0.0, 1.0, 0.0, 0.0], "{k}");
        assert!(
            (r[1][1] - std::f64::consts::FRAC_1_SQRT_2).abs() < 2e-16,
            "{k}: {:?}",
            r[1]
        );
    }
    // every variant stays on the sphere next to antipodal keys, and they agree
    let mut mids = Vec::new();
    for v in [
        "definition",
        "sine",
        "gram-schmidt",
        "de-moivre",
        "fast-de-moivre",
    ] {
        let r = rows(&[
            "--space",
            "sphere",
            "--method",
            "slerp",
            "--variant",
            v,
            "--normalize",
            "--key",
            "1,0,0",
            "--key",
            "-1,2e-10,0",
            "--samples",
            "4",
        ]);
        for p in &r {
            let n: f64 = p[1..].iter().map(|x| x * x).sum();
            assert!((n - 1.0).abs() < 1e-15, "{v}: {p:?}");
        }
        mids.push(r[2].clone());
    }
    for m in &mids {
        assert!(
            m.iter().zip(&mids[0]).all(|(a, b)| (a - b).abs() < 1e-15),
            "{mids:?}"
        );
    }
    // keys at distance 10 in opposite directions: the samples stay on H₀², on the upper sheet
    let r = rows(&[
        "--space",
        "hyperbolic",
        "--method",
        "slerp",
        "--key",
        &far(10.0),
        "--key",
        &format!("{},{},0", 10f64.cosh(), -10f64.sinh()),
        "--samples",
        "8",
    ]);
    for p in &r {
        let (x, y, z) = (p[1], p[2], p[3]);
        let q = -x * x + y * y + z * z;
        assert!(
            x > 0.0 && (q + 1.0).abs() <= 1e-12 * (x * x + y * y + z * z),
            "{p:?}"
        );
    }
    // the midpoint of that geodesic is the apex (1,0,0), to the keys' own rounding (ε·e^10)
    assert!(
        (r[4][1] - 1.0).abs() < 1e-10 && r[4][2].abs() < 1e-10,
        "{:?}",
        r[4]
    );
}

const LORENTZIAN_OFF_CHART: [&str; 8] = [
    "-7.333620646134957,0.22291042446266535,-7.398128325737719",
    "1490.4788257895502,261.8576178206827,-1467.2963974999304",
    "-907.8912867695487,247.72498718636257,-873.4414229446548",
    "504.9017050229481,180.17420050928166,-471.66088369285114",
    "2.4313118048513576,-1.788805432839819,-1.3082248338310627",
    "2.431311804851357,1.788805432839819,1.3082248338310627",
    "257.0029505688437,-121.9023523198622,-226.2505980102057",
    "257.0029505688437,121.9023523198622,226.2505980102057",
];

/// The GPU refuses what the CPU refuses (a Bézier curve that leaves its chart) and what its
/// estimate cannot promise (large plane coordinates cancelling to small points).
#[test]
fn the_gpu_refuses_the_bezier_curves_the_cpu_refuses_or_it_cannot_bound() {
    let d = tempdir();
    for (space, keys) in [
        ("lorentzian", &LORENTZIAN_OFF_CHART[..4]),
        ("hyperbolic", &LORENTZIAN_OFF_CHART[4..]),
    ] {
        for backend in ["gpu", "cpu"] {
            let mut c = bin();
            c.args([
                "sample",
                "--space",
                space,
                "--method",
                "bezier",
                "--samples",
                "257",
            ]);
            for k in keys {
                c.args(["--key", k]);
            }
            c.args(["--backend", backend]);
            if space == "hyperbolic" && backend == "cpu" {
                let o = run_in(d.path(), c);
                assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
                continue;
            }
            let expect: &[&str] = match (space, backend) {
                ("lorentzian", "cpu") => &["leaves the chart", "radicand is -0.079"],
                ("lorentzian", _) => &["lorentzian curve", "evaluate it on the CPU"],
                _ => &["sums plane coordinates", "evaluate it on the CPU"],
            };
            refuse(&format!("{space} bezier {backend}"), d.path(), c, expect);
        }
    }
}

/// Model files that are not regular files are refused at once, a FIFO too (it hung in
/// `open()`), for PNG and SVG; a model with a NaN vertex is refused naming it.
#[test]
fn model_files_that_are_fifos_or_hold_nan_are_refused() {
    let d = tempdir();
    let fifo = d.path().join("model.obj");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: mkfifo(3) on a path of our temporary directory
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    std::fs::write(
        d.path().join("nan.obj"),
        "v 0 0 0\nv 1 0 0\nv nan 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
    )
    .unwrap();
    let scene = |path: &str| {
        format!("[[curve]]\nspace = \"quaternion\"\nmethod = \"slerp\"\nkeys = [[1,0,0,0],[0.7071,0.7071,0,0]]\nnormalize = true\n[model]\nkind = \"obj\"\npath = \"{path}\"\n")
    };
    std::fs::write(d.path().join("fifo.toml"), scene("model.obj")).unwrap();
    std::fs::write(d.path().join("nan.toml"), scene("nan.obj")).unwrap();
    for out in ["a.png", "a.svg"] {
        let mut c = bin();
        c.args(["render", "fifo.toml", "--size", "64x64", "-o", out]);
        refuse(
            &format!("FIFO model to {out}"),
            d.path(),
            c,
            &["model.obj", "not a regular file"],
        );
        let mut c = bin();
        c.args(["render", "nan.toml", "--size", "64x64", "-o", out]);
        refuse(
            &format!("NaN model to {out}"),
            d.path(),
            c,
            &["nan.obj", "has a vertex (NaN, 1, 0)"],
        );
    }
}

/// Key times whose samples f64 cannot tell apart are refused naming them; the spline takes
/// a subnormal unit and a span of nearly 2·f64::MAX as squad and slerp do.
#[test]
fn extreme_key_times_are_refused_by_name_or_sampled_right() {
    let d = tempdir();
    let keys = ["--key", "1,0,0", "--key", "0,1,0", "--key", "0,0,1"];
    for m in ["slerp", "squad", "spline", "lerp"] {
        let mut c = bin();
        c.args(["sample", "--space", "sphere", "--method", m])
            .args(keys)
            .args([
                "--times",
                "1e16,10000000000000002,10000000000000004",
                "--samples",
                "4",
            ]);
        refuse(
            &format!("{m} at 1e16"),
            d.path(),
            c,
            &["key time 0 = 1e16", "not distinct in f64"],
        );
        for times in [
            "0,1e-308,2e-308",
            "-1.7976931348623157e308,0,1.7976931348623157e308",
        ] {
            let mut c = bin();
            c.args(["sample", "--space", "sphere", "--method", m])
                .args(keys)
                .arg(format!("--times={times}"))
                .args(["--samples", "2"]);
            let o = run_in(d.path(), c);
            let out = String::from_utf8_lossy(&o.stdout);
            assert!(
                o.status.success(),
                "{m} {times}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            let rows: Vec<&str> = out.lines().collect();
            assert_eq!(rows.len(), 6, "{m} {times}: {out}");
            let first = times.split(',').next().unwrap().parse::<f64>().unwrap();
            assert!(
                rows[1].starts_with(&format!("{},1.0,0.0,0.0", slerpscope::fmt_num(first)))
                    || rows[1].starts_with("0.0,1.0,0.0,0.0"),
                "{m} {times}: {out}"
            );
            assert!(rows[5].ends_with(",0.0,0.0,1.0"), "{m} {times}: {out}");
        }
    }
}

/// MSlerp between split keys at distance 9 and 4 whose geodesic dips to within 1 of the
/// origin: the f32 rounding of the blocks' tangents, far larger than the points there, made
/// the GPU 4.6e-6 off with exit 0 (found by a fresh seed of
/// `gpu::random_far_keys_the_gpu_keeps_its_bound_or_refuses`). The estimate now sees the
/// tangents; the GPU refuses, the CPU answers.
#[test]
fn a_split_geodesic_that_dips_towards_the_origin_is_refused_by_the_gpu() {
    let d = tempdir();
    let args = [
        "sample",
        "--space",
        "split",
        "--method",
        "slerp",
        "--normalize",
        "--key",
        "3844.9381158750807,-1186.9065205675595,755.0194388470409,3952.4980519208234",
        "--key",
        "32.1238092429002,-7.288707997854641,8.405355721949512,31.83417000236886",
        "--samples",
        "167",
    ];
    let mut c = bin();
    c.args(args).args(["--backend", "gpu"]);
    refuse(
        "dipping split geodesic",
        d.path(),
        c,
        &["sums cancel", "evaluate it on the CPU"],
    );
    let o = run_in(d.path(), {
        let mut c = bin();
        c.args(args);
        c
    });
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 169);
}
