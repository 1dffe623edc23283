//! Rendering speed: adapter start-up, and the time per figure at 1024² (render, read back,
//! annotate, encode PNG) for a simple and a busy figure, with matplotlib's 3-D rendering of
//! the same sphere + curve figure (benches/matplotlib_peer.py) as the peer in the same run
//! when `python3 -c "import matplotlib"` works.
//!
//! The animation export (`animate examples/airplane-quaternion.toml --frames 60 --size
//! 800x600`): frames per second written as GIF and as PNG frames, against the frames only
//! rendered (no encoding) in the same run — the ceiling the export approaches — and the 37
//! figures at 1024² as one batch.
//!
//! After criterion's groups, a table of the ratios the project holds itself to, each against
//! its baseline measured in the same run (medians): one figure in the process against
//! matplotlib's in Python; one figure as a whole process (`slerpscope figures --only 2.1a`)
//! against the peer's whole process (interpreter and imports included); the 37 figures; the
//! animation export in frames per second against rendering only. The peer runs on
//! `$MPL_PYTHON` (default `python3`) where it can import matplotlib.
//!
//! `cargo bench --bench render`

use criterion::{criterion_group, criterion_main, Criterion};
use slerpscope::figures;
use slerpscope::render::{picture, Painter};
use std::process::Command;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("render");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(8))
        .warm_up_time(Duration::from_secs(1));
    g.bench_function("adapter-start-up", |b| {
        b.iter(|| Painter::new(slerpscope::env::gpu().unwrap()))
    });
    let painter = Painter::new(slerpscope::env::gpu().unwrap());
    eprintln!("adapter: {}", painter.gpu.describe());
    let panels = figures::all().unwrap();
    for id in ["2.1a", "2.8c", "4.1b"] {
        let p = panels.iter().find(|p| p.id == id).unwrap();
        g.bench_function(format!("figure-{id}-1024"), |b| {
            b.iter(|| {
                let (px, w, h) = figures::render_panel(&painter, p, 1024).unwrap();
                picture::png_bytes(&px, w, h).unwrap()
            })
        });
    }
    let all = figures::all().unwrap();
    g.bench_function("figures-all-37-1024", |b| {
        b.iter(|| {
            for p in &all {
                let (px, w, h) = figures::render_panel(&painter, p, 1024).unwrap();
                picture::png_bytes(&px, w, h).unwrap();
            }
        })
    });
    let peer = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/matplotlib_peer.py");
    let python = std::env::var("MPL_PYTHON").unwrap_or_else(|_| "python3".into());
    let have_mpl = Command::new(&python)
        .args(["-c", "import matplotlib"])
        .status()
        .is_ok_and(|s| s.success());
    if have_mpl {
        g.bench_function("matplotlib-figure-2.1a-1024", |b| {
            b.iter_custom(|iters| {
                let out = Command::new(&python)
                    .arg(&peer)
                    .arg(iters.to_string())
                    .output()
                    .unwrap();
                let secs: f64 = String::from_utf8_lossy(&out.stdout).trim().parse().unwrap();
                Duration::from_secs_f64(secs)
            })
        });
    } else {
        eprintln!("matplotlib is not installed: no peer measurement (pip install matplotlib)");
    }
    g.finish();
    animation(c, &painter);
    ratios(&painter, have_mpl.then_some((&python, &peer)));
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The median seconds of `runs` runs of `f`.
fn time(runs: usize, mut f: impl FnMut()) -> f64 {
    median(
        (0..runs)
            .map(|_| {
                let t = std::time::Instant::now();
                f();
                t.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

/// The table of ratios (module docs), printed to stderr.
fn ratios(painter: &Painter, peer: Option<(&String, &std::path::PathBuf)>) {
    use slerpscope::render::animation::render_frames;
    let panels = figures::all().unwrap();
    let p21 = panels.iter().find(|p| p.id == "2.1a").unwrap();
    let one = time(9, || {
        let (px, w, h) = figures::render_panel(painter, p21, 1024).unwrap();
        picture::png_bytes(&px, w, h).unwrap();
    });
    let all = time(3, || {
        for p in &panels {
            let (px, w, h) = figures::render_panel(painter, p, 1024).unwrap();
            picture::png_bytes(&px, w, h).unwrap();
        }
    });
    let dir = tempfile::tempdir().unwrap();
    let exe = env!("CARGO_BIN_EXE_slerpscope");
    let ours = || {
        let o = Command::new(exe)
            .args(["figures", "--only", "2.1a", "--out"])
            .arg(dir.path())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let mut rows = vec![
        format!("Fig. 2.1a at 1024², in the process: {:.1} ms", one * 1e3),
        format!("the 37 figures at 1024², in the process: {all:.2} s (target ≤ 2 s)"),
    ];
    match peer {
        Some((python, peer)) => {
            let inner: f64 = {
                let o = Command::new(python).arg(peer).arg("5").output().unwrap();
                String::from_utf8_lossy(&o.stdout)
                    .trim()
                    .parse::<f64>()
                    .unwrap()
                    / 5.0
            };
            // whole processes, in turn, so that drift hits both
            let (mut a, mut b) = (Vec::new(), Vec::new());
            for _ in 0..9 {
                a.push(time(1, ours));
                b.push(time(1, || {
                    let o = Command::new(python).arg(peer).arg("1").output().unwrap();
                    assert!(o.status.success());
                }));
            }
            let (a, b) = (median(a), median(b));
            rows.push(format!(
                "matplotlib's Fig. 2.1a in Python (imports excluded): {:.1} ms: ours {:.1}× faster",
                inner * 1e3,
                inner / one
            ));
            rows.push(format!(
                "one figure as a process: slerpscope {:.0} ms, matplotlib {:.0} ms: {:.1}× faster (target ≥ 6×)",
                a * 1e3,
                b * 1e3,
                b / a
            ));
        }
        None => {
            let a = time(9, ours);
            rows.push(format!(
                "one figure as a process: {:.0} ms (no matplotlib for the ratio: set MPL_PYTHON)",
                a * 1e3
            ));
        }
    }
    let (built, timeline) = airplane();
    let render = time(3, || {
        render_frames(painter, &built, &timeline, |_, _| Ok::<(), ()>(())).unwrap()
    });
    rows.push(format!(
        "60 frames at 800x600, rendered only: {:.1} frames/s",
        60.0 / render
    ));
    for (name, out) in [("GIF", "a.gif"), ("PNG frames", "a.png")] {
        let t = time(3, || {
            export(painter, &built, &timeline, dir.path(), out);
        });
        rows.push(format!(
            "60 frames at 800x600 as {name}: {:.1} frames/s, {:.2} of rendering only (GIF target ≥ 25, PNG faster still)",
            60.0 / t,
            render / t
        ));
    }
    eprintln!(
        "\nrender ratios ({}):\n  {}",
        painter.gpu.describe(),
        rows.join("\n  ")
    );
}

/// 60 frames of the airplane example at 800x600: rendered only, written as GIF, written as
/// PNG frames (throughput in frames).
fn animation(c: &mut Criterion, painter: &Painter) {
    let mut g = c.benchmark_group("animate");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(10))
        .warm_up_time(Duration::from_secs(1));
    use slerpscope::render::animation::render_frames;
    let (built, timeline) = airplane();
    g.throughput(criterion::Throughput::Elements(60));
    g.bench_function("animate-60-800x600-render-only", |b| {
        b.iter(|| render_frames(painter, &built, &timeline, |_, _| Ok::<(), ()>(())).unwrap())
    });
    let dir = tempfile::tempdir().unwrap();
    for (name, out) in [("gif", "a.gif"), ("png-frames", "a.png")] {
        g.bench_function(format!("animate-60-800x600-{name}"), |b| {
            b.iter(|| {
                export(painter, &built, &timeline, dir.path(), out);
            })
        });
    }
    g.finish();
}

/// The airplane example at 800x600, 60 frames, as the export benchmarks animate it.
fn airplane() -> (
    slerpscope::render::Built,
    slerpscope::render::animation::Timeline,
) {
    use slerpscope::render::animation::{animated_scene, one_model, Timeline};
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/airplane-quaternion.toml");
    let mut file =
        slerpscope::render::scene::parse(&std::fs::read_to_string(path).unwrap()).unwrap();
    file.size = Some([800, 600]);
    let built = one_model(slerpscope::render::scene::build(&animated_scene(file)).unwrap());
    let timeline = Timeline {
        frames: 60,
        orbit_deg: 0.0,
    };
    (built, timeline)
}

/// Writes the animation to `dir/out` (a.gif, or the frames of a.png), then removes it.
fn export(
    painter: &Painter,
    built: &slerpscope::render::Built,
    timeline: &slerpscope::render::animation::Timeline,
    dir: &std::path::Path,
    out: &str,
) {
    let output = slerpscope::export::Output::from_path(&dir.join(out)).unwrap();
    slerpscope::export::write(painter, built, timeline, 24.0, &output, |_| {}).unwrap();
    let _ = std::fs::remove_file(dir.join("a.gif"));
    let _ = std::fs::remove_dir_all(dir.join("a"));
}

criterion_group!(benches, bench);
criterion_main!(benches);
