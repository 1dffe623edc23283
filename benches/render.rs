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
//! `cargo bench --bench render`

use criterion::{criterion_group, criterion_main, Criterion};
use slerpscope::render::{figures, picture, Painter};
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
    let have_mpl = Command::new("python3")
        .args(["-c", "import matplotlib"])
        .status()
        .is_ok_and(|s| s.success());
    if have_mpl {
        g.bench_function("matplotlib-figure-2.1a-1024", |b| {
            b.iter_custom(|iters| {
                let out = Command::new("python3")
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
}

/// 60 frames of the airplane example at 800x600: rendered only, written as GIF, written as
/// PNG frames (throughput in frames).
fn animation(c: &mut Criterion, painter: &Painter) {
    let mut g = c.benchmark_group("animate");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(10))
        .warm_up_time(Duration::from_secs(1));
    use slerpscope::render::animation::{animated_scene, one_model, render_frames, Timeline};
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
    g.throughput(criterion::Throughput::Elements(60));
    g.bench_function("animate-60-800x600-render-only", |b| {
        b.iter(|| render_frames(painter, &built, &timeline, |_, _| Ok::<(), ()>(())).unwrap())
    });
    let dir = tempfile::tempdir().unwrap();
    for (name, out) in [("gif", "a.gif"), ("png-frames", "a.png")] {
        g.bench_function(format!("animate-60-800x600-{name}"), |b| {
            b.iter(|| {
                let out = slerpscope::export::Output::from_path(&dir.path().join(out)).unwrap();
                slerpscope::export::write(painter, &built, &timeline, 24.0, &out, |_| {}).unwrap();
                let _ = std::fs::remove_file(dir.path().join("a.gif"));
                let _ = std::fs::remove_dir_all(dir.path().join("a"));
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
