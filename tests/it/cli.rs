//! The command line as users and scripts see it: golden CSV per space, the output forms, and
//! every class of bad input (exit 2, one `error:` line, nothing on stdout, no file touched).

use std::path::Path;
use std::process::Output;

use crate::common::bin;

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("run slerpscope")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

fn golden(name: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("missing golden {}: {e}", p.display()))
}

#[test]
fn golden_csv_for_each_space() {
    let cases: [(&str, &[&str]); 5] = [
        (
            "sample-quaternion.csv",
            &[
                "--space",
                "quaternion",
                "--key",
                "1,0,0,0",
                "--key",
                "0.5,0.5,0.5,0.5",
            ],
        ),
        (
            "sample-sphere.csv",
            &["--space", "sphere", "--key", "1,0,0", "--key", "0,0.6,0.8"],
        ),
        (
            "sample-split.csv",
            &[
                "--space",
                "split",
                "--key",
                "1,0,0,0",
                "--key",
                "1.5430806348152437,0,1.1752011936438014,0",
            ],
        ),
        (
            "sample-hyperbolic.csv",
            &[
                "--space",
                "hyperbolic",
                "--key",
                "1,0,0",
                "--key",
                "1.5430806348152437,1.1752011936438014,0",
            ],
        ),
        (
            "sample-lorentzian.csv",
            &["--space", "lorentzian", "--key", "0,1,0", "--key", "0,0,1"],
        ),
    ];
    for (file, args) in cases {
        let mut a = vec!["sample", "--method", "slerp", "--samples", "4"];
        a.extend_from_slice(args);
        let o = run(&a);
        assert!(o.status.success(), "{file}: {}", stderr(&o));
        assert_eq!(stdout(&o), golden(file), "{file}");
        // every variant succeeds and prints the same rows to within 1e-12: a header and
        // (K−1)·N+1 rows for K keys and N samples per segment
        let keys = a.iter().filter(|s| **s == "--key").count();
        let n: usize = a[a.iter().position(|s| *s == "--samples").unwrap() + 1]
            .parse()
            .unwrap();
        let rows = (keys - 1) * n + 1;
        let want = golden(file);
        let want: Vec<&str> = want.lines().collect();
        assert_eq!(want.len(), 1 + rows, "{file}: the golden's row count");
        for v in ["definition", "sine", "gram-schmidt", "fast-de-moivre"] {
            let mut b = a.clone();
            b.extend_from_slice(&["--variant", v]);
            let o = run(&b);
            assert_eq!(o.status.code(), Some(0), "{file} {v}: {}", stderr(&o));
            assert_eq!(stderr(&o), "", "{file} {v}: stderr");
            let got = stdout(&o);
            let got: Vec<&str> = got.lines().collect();
            assert_eq!(got.len(), 1 + rows, "{file} {v}: header and {rows} rows");
            assert_eq!(got[0], want[0], "{file} {v}: header");
            for (x, y) in got.iter().zip(&want).skip(1) {
                let (px, py): (Vec<&str>, Vec<&str>) =
                    (x.split(',').collect(), y.split(',').collect());
                assert_eq!(px.len(), py.len(), "{file} {v}: columns of {x} vs {y}");
                for (p, q) in px.iter().zip(&py) {
                    let (p, q): (f64, f64) = (p.parse().unwrap(), q.parse().unwrap());
                    assert!((p - q).abs() < 1e-12, "{file} {v}: {x} vs {y}");
                }
            }
        }
    }
}

#[test]
fn numbers_round_trip_and_rows_count() {
    let o = run(&[
        "sample",
        "--space",
        "sphere",
        "--method",
        "squad",
        "--key",
        "1,0,0",
        "--key",
        "0,1,0",
        "--key",
        "0,0,1",
        "--samples",
        "10",
    ]);
    assert!(o.status.success());
    let text = stdout(&o);
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows[0], "t,x,y,z");
    assert_eq!(rows.len(), 1 + 2 * 10 + 1);
    for r in &rows[1..] {
        for f in r.split(',') {
            let v: f64 = f.parse().unwrap();
            assert_eq!(ryu::Buffer::new().format(v), f, "shortest round-trip form");
        }
    }
    assert!(rows[1].starts_with("0.0,1.0,0.0,0.0"));
    assert!(rows.last().unwrap().starts_with("2.0,0.0,0.0,1.0"));
}

#[test]
fn negative_key_values_work_as_typed() {
    let o = run(&[
        "sample",
        "--space",
        "sphere",
        "--method",
        "slerp",
        "--key",
        "-0.6,0.8,0",
        "--key",
        "0,-1,0",
        "--samples",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o)
        .lines()
        .nth(1)
        .unwrap()
        .starts_with("0.0,-0.6,0.8,0.0"));
}

#[test]
fn json_output_has_the_documented_shape() {
    let o = run(&[
        "sample",
        "--space",
        "hyperbolic",
        "--method",
        "squad",
        "--variant",
        "sine",
        "--key",
        "1,0,0",
        "--key",
        "1.5,1,0.5",
        "--key",
        "2,0,1.7320508075688772",
        "--normalize",
        "--samples",
        "8",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["space"], "hyperbolic");
    assert_eq!(v["method"], "squad");
    assert_eq!(v["variant"], "sine");
    let s = v["samples"].as_array().unwrap();
    assert_eq!(s.len(), 2 * 8 + 1);
    assert_eq!(s[0]["t"], 0.0);
    assert_eq!(s[16]["t"], 2.0);
    for p in s {
        let c: Vec<f64> = p["point"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(c.len(), 3);
        assert!((-c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + 1.0).abs() < 1e-12);
    }
}

#[test]
fn reparam_shares_samples_by_angle() {
    // angles 90°, 45°: 2·6 = 12 samples shared 8 : 4
    let o = run(&[
        "sample",
        "--space",
        "sphere",
        "--method",
        "slerp",
        "--reparam",
        "--key",
        "1,0,0",
        "--key",
        "0,1,0",
        "--key",
        "0,0.7071067811865476,0.7071067811865476",
        "--samples",
        "6",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let t: Vec<f64> = stdout(&o)
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(t.len(), 13);
    assert_eq!(t[8], 1.0);
    assert_eq!(t[1], 0.125);
    assert_eq!(t[9], 1.25);
    // and the velocity is then constant
    let o = run(&[
        "velocity",
        "--space",
        "sphere",
        "--method",
        "slerp",
        "--reparam",
        "--key",
        "1,0,0",
        "--key",
        "0,1,0",
        "--key",
        "0,0.7071067811865476,0.7071067811865476",
        "--samples",
        "6",
        "--metric",
        "intrinsic",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Vec<f64> = stdout(&o)
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    // one row per sample: an empty output cannot pass the check below
    assert_eq!(v.len(), 13, "{v:?}");
    assert!(
        v.iter()
            .all(|x| (x - std::f64::consts::PI / 16.0).abs() < 1e-12),
        "{v:?}"
    );
}

/// Thesis §3.2: on the Minkowski spaces the chord is measured in the space's own norm by
/// default, and MSlerp's steps are then constant (Teorem 3.1.5); `--metric euclidean` stays.
#[test]
fn velocity_measures_minkowski_chords_in_their_own_norm_by_default() {
    let speeds = |extra: &[&str]| -> (Vec<f64>, String) {
        let mut a = vec![
            "velocity",
            "--space",
            "hyperbolic",
            "--method",
            "slerp",
            "--key",
            "1,0,0",
            "--key",
            "3.7621956910836314,3.626860407847019,0",
            "--samples",
            "8",
            "--format",
            "json",
        ];
        a.extend_from_slice(extra);
        let o = run(&a);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        let s = v["velocity"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["speed"].as_f64().unwrap())
            .collect();
        (s, v["metric"].as_str().unwrap().to_string())
    };
    let (v, metric) = speeds(&[]);
    assert_eq!(metric, "minkowski");
    let want = 2.0 * (2.0f64 / 16.0).sinh();
    assert_eq!(v.len(), 9, "{v:?}");
    assert!(v.iter().all(|x| (x - want).abs() < 1e-14), "{v:?}");
    assert_eq!(speeds(&["--metric", "minkowski"]).0, v);
    let (e, metric) = speeds(&["--metric", "euclidean"]);
    assert_eq!(metric, "euclidean");
    assert!(e[8] / e[0] > 4.0, "{e:?}");
    // on S² the default stays the Euclidean norm, the same numbers as minkowski
    let s2 = |m: Option<&str>| {
        let mut a = vec![
            "velocity",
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
        if let Some(m) = m {
            a.extend_from_slice(&["--metric", m]);
        }
        stdout(&run(&a))
    };
    assert_eq!(s2(None), s2(Some("minkowski")));
    assert_eq!(s2(None), s2(Some("euclidean")));
}

/// `--method lerp`: the normalised chord on every space, refused in one line where the chord
/// leaves the space.
#[test]
fn lerp_samples_the_normalised_chord_or_refuses_in_one_line() {
    let o = run(&[
        "sample",
        "--space",
        "sphere",
        "--method",
        "lerp",
        "--key",
        "1,0,0",
        "--key",
        "0,1,0",
        "--samples",
        "4",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Vec<Vec<f64>> = stdout(&o)
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    // (1−h, h, 0) scaled to unit length: at h = 1/4, (3, 1, 0)/√10
    assert_eq!(rows[0], [0.0, 1.0, 0.0, 0.0]);
    assert!((rows[1][1] - 3.0 / 10f64.sqrt()).abs() < 1e-15);
    assert!((rows[1][2] - 1.0 / 10f64.sqrt()).abs() < 1e-15);
    assert_eq!(rows[4], [1.0, 0.0, 1.0, 0.0]);
    for (space, a, b, what) in [
        ("sphere", "1,0,0", "-1,0,0", "passes through 0"),
        (
            "lorentzian",
            "0,1,0",
            "0.5,-1.118033988749895,0",
            "light cone",
        ),
    ] {
        let o = run(&[
            "velocity", "--space", space, "--method", "lerp", "--key", a, "--key", b,
        ]);
        assert_eq!(o.status.code(), Some(2));
        let e = stderr(&o);
        assert!(
            e.starts_with("error: keys 0 and 1 cannot be joined by lerp") && e.contains(what),
            "{e}"
        );
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(stdout(&o).is_empty());
    }
    let o = run(&[
        "sample",
        "--space",
        "sphere",
        "--method",
        "lerp",
        "--key",
        "1,0,0",
        "--key",
        "0,1,0",
        "--backend",
        "gpu",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stdout(&o).is_empty());
}

#[test]
fn velocity_rows_and_the_jump_at_the_keys() {
    let o = run(&[
        "velocity",
        "--space",
        "sphere",
        "--method",
        "slerp",
        "--key",
        "1,0,0",
        "--key",
        "0,1,0",
        "--key",
        "0,0.7071067811865476,0.7071067811865476",
        "--samples",
        "4",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let rows: Vec<(f64, f64)> = text
        .lines()
        .skip(1)
        .map(|l| {
            let mut f = l.split(',').map(|x| x.parse::<f64>().unwrap());
            (f.next().unwrap(), f.next().unwrap())
        })
        .collect();
    assert_eq!(text.lines().next(), Some("t,speed"));
    assert_eq!(rows.len(), 9);
    let chord = |a: f64| 2.0 * (a / 2.0).sin();
    let first = chord(std::f64::consts::FRAC_PI_2 / 4.0);
    let second = chord(std::f64::consts::FRAC_PI_4 / 4.0);
    assert!((rows[0].1 - first).abs() < 1e-12);
    assert!((rows[4].1 - 0.5 * (first + second)).abs() < 1e-12);
    assert!((rows[8].1 - second).abs() < 1e-12);
}

#[test]
fn output_file_is_written_whole() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("curve.csv");
    let o = run(&[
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
        "3",
        "--output",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    assert_eq!(std::fs::read_to_string(&out).unwrap().lines().count(), 5);
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary files left"
    );
}

/// Every bad input: exit 2, one line on stderr starting `error:` that contains `needle`,
/// nothing on stdout, and an existing output file left as it was.
#[test]
fn bad_input_is_refused_cleanly() {
    let s = |a: &[&str]| -> Vec<String> {
        let mut v: Vec<String> = vec!["sample".into()];
        v.extend(a.iter().map(|x| x.to_string()));
        v
    };
    let base = ["--space", "sphere", "--method", "slerp", "--key", "1,0,0"];
    let with = |extra: &[&str]| {
        let mut v = base.to_vec();
        v.extend_from_slice(extra);
        s(&v)
    };
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            s(&[
                "--space", "euclid", "--method", "slerp", "--key", "1,0,0", "--key", "0,1,0",
            ]),
            "invalid value 'euclid' for '--space",
        ),
        (
            s(&[
                "--space", "sphere", "--method", "nlerp", "--key", "1,0,0", "--key", "0,1,0",
            ]),
            "invalid value 'nlerp' for '--method",
        ),
        (
            with(&["--key", "0,1,0", "--variant", "fast"]),
            "invalid value 'fast' for '--variant",
        ),
        (
            with(&["--key", "0,1,x"]),
            "key 1 (0,1,x): 'x' is not a number",
        ),
        (
            with(&["--key", "0,1"]),
            "key 1 (0,1) has 2 coordinates; sphere keys have 3",
        ),
        (with(&["--key", "0,nan,1"]), "key 1 (0,NaN,1) has y = NaN"),
        (
            with(&["--key", "0,2,0"]),
            "key 1 (0,2,0) is not a point of the unit sphere S²: x²+y²+z² = 4, expected 1",
        ),
        (with(&[]), "1 key given; a curve needs at least two"),
        (
            with(&["--key", "0,1,0", "--samples", "0"]),
            "--samples is 0",
        ),
        (
            with(&["--key", "0,1,0", "--samples", "4000000000"]),
            "at most 1000000000 are allowed",
        ),
        (with(&["--key", "-1,0,0"]), "keys 0 and 1 are antipodal"),
        (
            with(&["--key", "0,1,0", "--frobnicate"]),
            "unexpected argument '--frobnicate'",
        ),
        (
            s(&[
                "--space",
                "hyperbolic",
                "--method",
                "slerp",
                "--key",
                "1,0,0",
                "--key",
                "-1,0,0",
            ]),
            "key 1 (-1,0,0) has x = -1 ≤ 0: it is not on the upper sheet",
        ),
        (
            s(&[
                "--space",
                "hyperbolic",
                "--method",
                "slerp",
                "--key",
                "1,0,0",
                "--key",
                "1,1,0",
                "--normalize",
            ]),
            "key 1 (1,1,0) is not timelike",
        ),
        (
            s(&[
                "--space",
                "split",
                "--method",
                "slerp",
                "--key",
                "1,0,0,0",
                "--key",
                "1,0,1,0",
                "--normalize",
            ]),
            "key 1 (1,0,1,0) is not timelike",
        ),
        (
            s(&[
                "--space",
                "lorentzian",
                "--method",
                "slerp",
                "--key",
                "0,1,0",
                "--key",
                "0.5,-1.118033988749895,0",
            ]),
            "no geodesic joins them (use --method bezier",
        ),
        (
            s(&[
                "--space",
                "lorentzian",
                "--method",
                "squad",
                "--key",
                "0,1,0",
                "--key",
                "1,-1.4142135623730951,0",
                "--key",
                "0,0,1",
            ]),
            "no geodesic joins them",
        ),
        (
            s(&[
                "--space",
                "quaternion",
                "--method",
                "bezier",
                "--key",
                "1,0,0,0",
                "--key",
                "0,1,0,0",
            ]),
            "--method bezier works on the surfaces",
        ),
        (
            s(&[
                "--space", "sphere", "--method", "bezier", "--key", "1,0,0", "--key", "-1,0,0",
                "--key", "0,1,0",
            ]),
            "no chart of the sphere holds all keys",
        ),
        (
            s(&[
                "--space",
                "lorentzian",
                "--method",
                "bezier",
                "--key",
                "0,1,0",
                "--key",
                "0,-1,0",
                "--key",
                "0,0,1",
            ]),
            "no chart of the Lorentzian sphere holds all keys",
        ),
        (
            s(&[
                "--space",
                "lorentzian",
                "--method",
                "bezier",
                "--key",
                "4,0.8021407492604142,4.0443256815414745",
                "--key",
                "-2,0.7050822371416442,2.1219941184808535",
                "--key",
                "3,0.6152138708105356,-3.1018562012385935",
            ]),
            "the smoothed curve leaves every chart",
        ),
    ];
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("existing.csv");
    for (args, needle) in cases {
        std::fs::write(&out, "precious\n").unwrap();
        let mut a: Vec<&str> = args.iter().map(String::as_str).collect();
        a.extend_from_slice(&["--output", out.to_str().unwrap()]);
        let o = run(&a);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(o.stdout.is_empty(), "{args:?}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("error: "), "{err}");
        assert!(
            err.contains(needle),
            "{args:?}\n  wanted: {needle}\n  got:    {err}"
        );
        assert_eq!(
            std::fs::read_to_string(&out).unwrap(),
            "precious\n",
            "{args:?} clobbered the file"
        );
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "{args:?} left a file behind"
        );
        // and the same to standard output: still nothing printed
        let o = run(&a[..a.len() - 2]);
        assert_eq!(o.status.code(), Some(2));
        assert!(o.stdout.is_empty());
    }
    // a missing directory and a directory as output
    let o = run(&[
        "sample",
        "--space",
        "sphere",
        "--method",
        "slerp",
        "--key",
        "1,0,0",
        "--key",
        "0,1,0",
        "--output",
        "/nonexistent/dir/x.csv",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).starts_with("error: cannot create the output file in '/nonexistent/dir'"),
        "{}",
        stderr(&o)
    );
    let o = run(&[
        "sample",
        "--space",
        "sphere",
        "--method",
        "slerp",
        "--key",
        "1,0,0",
        "--key",
        "0,1,0",
        "--output",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("is a directory"), "{}", stderr(&o));
}

#[test]
fn help_has_worked_examples() {
    for sub in [
        &["--help"][..],
        &["sample", "--help"],
        &["velocity", "--help"],
    ] {
        let o = run(sub);
        assert!(o.status.success());
        let t = stdout(&o);
        assert!(t.contains("Example"), "{sub:?}: {t}");
    }
}

#[test]
fn bench_compares_with_the_thesis_tables_as_multiples_of_fast_de_moivre() {
    let o = run(&["bench", "--json", "--samples", "50", "--repeat", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["repeat"].as_u64(), Some(3));
    for (table, want) in [
        (
            "euclidean",
            [("de-moivre", 1.75), ("gram-schmidt", 1.80), ("sine", 4.17)],
        ),
        (
            "minkowski",
            [("de-moivre", 2.86), ("gram-schmidt", 2.89), ("sine", 6.61)],
        ),
    ] {
        let rows = v[table].as_array().unwrap();
        let row = |m: &str| rows.iter().find(|r| r["method"] == m).unwrap();
        let fast = row("fast-de-moivre");
        assert_eq!(fast["multiple_of_fast_de_moivre"].as_f64(), Some(1.0));
        for (m, thesis) in want {
            let r = row(m);
            let t = r["thesis_multiple"].as_f64().unwrap();
            assert!((t - thesis).abs() < 0.005, "{table} {m}: {t}");
            let here = r["multiple_of_fast_de_moivre"].as_f64().unwrap();
            let ns = r["ns_per_sample"].as_f64().unwrap();
            let fns = fast["ns_per_sample"].as_f64().unwrap();
            assert!((here - ns / fns).abs() <= 1e-12 * here, "{table} {m}");
            assert!(r["ns_per_sample_std"].as_f64().is_some_and(|s| s >= 0.0));
            assert!(r["thesis_name"].is_string());
        }
        assert!(row("dense-f64")["thesis_multiple"].is_null());
    }
    let o = run(&["bench", "--samples", "20", "--repeat", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    for s in [
        "Table 2.1 as in the thesis",
        "Table 3.1 as in the thesis",
        "N = 20",
        "mean ± std of 2 repetitions",
        "HSlerp",
        "MHSlerp",
        "1.75×",
        "6.61×",
    ] {
        assert!(text.contains(s), "{s}: {text}");
    }
    let o = run(&["bench", "--repeat", "1"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(stderr(&o), "error: --repeat 1 is outside 2..1000\n");
    assert!(stdout(&o).is_empty());
}

#[test]
fn bench_json_has_the_documented_shape() {
    let o = run(&["bench", "--json", "--samples", "500"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for table in ["euclidean", "minkowski"] {
        let rows = v[table].as_array().unwrap();
        let names: Vec<&str> = rows.iter().map(|r| r["method"].as_str().unwrap()).collect();
        for m in [
            "definition",
            "sine",
            "gram-schmidt",
            "de-moivre",
            "fast-de-moivre",
            "dense-f64",
            "dense-f32",
            "dense-f64-squad",
            "dense-f32-squad",
            "glam-slerp",
            "glam-dslerp",
        ] {
            assert!(names.contains(&m), "{table} lacks {m}: {names:?}");
        }
        for r in rows {
            for k in [
                "ns_per_sample",
                "samples_per_s",
                "ratio_to_definition",
                "max_error",
            ] {
                assert!(
                    r[k].as_f64().is_some_and(|x| x.is_finite() && x >= 0.0),
                    "{table} {k}: {r}"
                );
            }
        }
        let def = rows.iter().find(|r| r["method"] == "definition").unwrap();
        assert_eq!(def["ratio_to_definition"].as_f64(), Some(1.0));
        let dense = rows.iter().find(|r| r["method"] == "dense-f64").unwrap();
        assert!(dense["max_error"].as_f64().unwrap() < 1e-13);
        for (m, bound) in [("dense-f64-squad", 1e-13), ("dense-f32-squad", 2e-7)] {
            let r = rows.iter().find(|r| r["method"] == m).unwrap();
            assert!(
                r["max_error"].as_f64().unwrap() <= bound,
                "{table} {m}: {r}"
            );
        }
    }
}

/// `--times`: the default times change nothing (byte for byte, every space and method),
/// uneven times put `t` in key time, and `--at` evaluates at given times in any order.
#[test]
fn key_times_and_at() {
    let cases: [(&str, &[&str]); 5] = [
        ("quaternion", &["1,0,0,0", "0.5,0.5,0.5,0.5", "0,0.6,0.8,0"]),
        ("sphere", &["1,0,0", "0,0.6,0.8", "0,1,0"]),
        (
            "split",
            &[
                "1,0,0,0",
                "1.1276259652063807,0,0.5210953054937474,0",
                "1,0.3,0,0.2",
            ],
        ),
        (
            "hyperbolic",
            &[
                "1,0,0",
                "1.5430806348152437,1.1752011936438014,0",
                "1.2,0.3,0.5",
            ],
        ),
        ("lorentzian", &["0,1,0", "0.5,0.6,1", "-0.3,-0.2,1.1"]),
    ];
    for (space, keys) in cases {
        for method in ["slerp", "squad", "bezier", "spline"] {
            let mut a = vec![
                "sample",
                "--space",
                space,
                "--method",
                method,
                "--normalize",
                "--samples",
                "5",
            ];
            for k in keys {
                a.extend(["--key", k]);
            }
            let plain = run(&a);
            if !plain.status.success() {
                // bezier on the groups; the message says so
                assert!(
                    method == "bezier" && stderr(&plain).contains("not on"),
                    "{space} {method}: {}",
                    stderr(&plain)
                );
                continue;
            }
            let mut b = a.clone();
            b.extend(["--times", "0,1,2"]);
            assert_eq!(run(&b).stdout, plain.stdout, "{space} {method}");
            let mut c = a.clone();
            c.extend(["--times", "-1,-0.5,3"]);
            let o = run(&c);
            assert!(o.status.success(), "{space} {method}: {}", stderr(&o));
            let out = stdout(&o);
            let t: Vec<f64> = out
                .lines()
                .skip(1)
                .map(|l| l.split(',').next().unwrap().parse().unwrap())
                .collect();
            assert_eq!(t.len(), 11);
            assert_eq!((t[0], t[5], t[10]), (-1.0, -0.5, 3.0), "{space} {method}");
            assert!(t.windows(2).all(|w| w[0] < w[1]));
            // --at gives the rows of the same times, in the order asked
            let rows: Vec<&str> = out.lines().skip(1).collect();
            let mut d = c.clone();
            d.extend(["--at", "3,-1,-0.5"]);
            let o = run(&d);
            assert!(o.status.success(), "{space} {method}: {}", stderr(&o));
            let at: Vec<String> = stdout(&o).lines().skip(1).map(String::from).collect();
            assert_eq!(
                at,
                vec![
                    rows[10].to_string(),
                    rows[0].to_string(),
                    rows[5].to_string()
                ],
                "{space} {method}"
            );
        }
    }
}

#[test]
fn bad_times_and_at_are_refused_cleanly() {
    let base = [
        "sample",
        "--space",
        "sphere",
        "--method",
        "squad",
        "--key",
        "1,0,0",
        "--key",
        "0,1,0",
        "--key",
        "0,0.6,0.8",
    ];
    let cases: [(&[&str], &str); 9] = [
        (&["--times", "0,1"], "error: --times: 2 key times for 3 keys; give one time per key\n"),
        (&["--times", "0,1,1"], "error: --times: key time 2 = 1 is not after key time 1 = 1; key times must be strictly increasing\n"),
        (&["--times", "0,nan,2"], "error: --times: key time 1 = NaN is not finite\n"),
        (&["--times", "0,1,inf"], "error: --times: key time 2 = inf is not finite\n"),
        (&["--times", "0,x,2"], "error: --times value 1 'x' is not a number; give comma-separated numbers like 0,0.5,2\n"),
        (&["--times", "-1e308,1e308,1.5e308"], "error: --times: key time 1 − key time 0 = 1e308 − -1e308 overflows\n"),
        (&["--at", "0.5,2.5"], "error: --at 2.5: the time 2.5 is outside the key times [0, 2]\n"),
        (&["--times", "1,2,4", "--at", "0.5"], "error: --at 0.5: the time 0.5 is outside the key times [1, 4]\n"),
        (&["--at", "1", "--backend", "gpu"], "error: --at evaluates on the CPU; drop --backend gpu\n"),
    ];
    for (extra, want) in cases {
        let mut a = base.to_vec();
        a.extend_from_slice(extra);
        let o = run(&a);
        assert_eq!(o.status.code(), Some(2), "{extra:?}");
        assert!(o.stdout.is_empty(), "{extra:?}");
        assert_eq!(stderr(&o), want, "{extra:?}");
    }
    // the spline where a logarithm does not exist, and on the GPU backend
    let o = run(&[
        "sample", "--space", "sphere", "--method", "spline", "--key", "1,0,0", "--key", "-1,0,0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).starts_with("error: keys 0 and 1 have no logarithm of their quotient"),
        "{}",
        stderr(&o)
    );
    let o = run(&[
        "sample",
        "--space",
        "sphere",
        "--method",
        "spline",
        "--key",
        "1,0,0",
        "--key",
        "0,1,0",
        "--backend",
        "gpu",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
}

/// A missing flag is one line that reads as a sentence: the flags listed after the colon.
#[test]
fn missing_flags_are_listed_in_one_line() {
    let o = run(&["sample"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        stderr(&o),
        "error: the following required arguments were not provided: --space <SPACE>, --method <METHOD> (see --help)\n"
    );
    // the values a flag takes, from the core's own list, in the same sentence
    let o = run(&["sample", "--space", "euclid"]);
    assert_eq!(
        stderr(&o),
        "error: invalid value 'euclid' for '--space <SPACE>' [possible values: quaternion, sphere, split, hyperbolic, lorentzian] (see --help)\n"
    );
}
