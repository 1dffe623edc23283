//! Rendering speed: adapter start-up, and the time per figure at 1024² (render, read back,
//! annotate, encode PNG) for a simple and a busy figure, with matplotlib's 3-D rendering of
//! the same sphere + curve figure (benches/matplotlib_peer.py) as the peer in the same run
//! when `python3 -c "import matplotlib"` works.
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
}

criterion_group!(benches, bench);
criterion_main!(benches);
