//! The web page's pictures against the native ones: `web/tests/run.mjs OUT` writes what
//! headless Chromium showed for three example scenes on WebGPU and on WebGL2 (the picture
//! alone, `panel=off`, 512×384); this test renders the same scenes natively on lavapipe and
//! compares them by mean FLIP. `.ci/run` runs it with `SLERPSCOPE_WEB_SHOTS=OUT`; without
//! it the test says so and passes (the browser suite is CI's, not `cargo test`'s).
//!
//! The page draws its key labels with egui (the native picture with the renderer's own
//! text) and neither the scene's legend nor its caption: the bound allows for that, and is
//! far below what a missing curve or a wrong camera gives (the test checks the other
//! scenes' pictures are that far off). The two backends' pages are held to each other more
//! tightly.

use crate::common::*;

/// Mean FLIP of the page's picture against the native one (measured 0.015–0.105 on both
/// backends: the native picture makes room for the scene's legend and caption, which the
/// viewer does not draw, so its framing differs most where the scene has both).
const WEB_FLIP: f32 = 0.12;

/// Mean FLIP of the WebGPU page against the WebGL2 page (measured 0: both on SwiftShader).
const BACKENDS_FLIP: f32 = 0.01;

const SCENES: [&str; 3] = ["squad-sphere", "msquad-hyperbolic", "bezier-desitter"];

fn native(scene: &str) -> Vec<u8> {
    let text = std::fs::read_to_string(format!("examples/{scene}.toml")).unwrap();
    let mut f = slerpscope::render::scene::parse(&text).unwrap();
    f.size = Some([512, 384]);
    let b = slerpscope::render::animation::one_model(slerpscope::render::scene::build(&f).unwrap());
    lock(default_painter()).paint(&b).unwrap()
}

#[test]
fn the_page_draws_what_the_native_renderer_draws() {
    let Some(dir) = std::env::var_os("SLERPSCOPE_WEB_SHOTS") else {
        eprintln!(
            "SLERPSCOPE_WEB_SHOTS is not set: run web/tests/run.mjs OUT first (.ci/run does)"
        );
        return;
    };
    let dir = std::path::PathBuf::from(dir);
    let natives: Vec<Vec<u8>> = SCENES.iter().map(|s| native(s)).collect();
    let mut bad = Vec::new();
    for backend in ["webgpu", "webgl2"] {
        for (i, scene) in SCENES.iter().enumerate() {
            let p = dir.join(format!("{scene}-{backend}.png"));
            let img = image::open(&p)
                .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
                .to_rgba8();
            assert_eq!(img.dimensions(), (512, 384), "{}", p.display());
            let page = img.into_raw();
            let m = flip_mean(&natives[i], &page, 512, 384);
            // the same page against another scene's native picture: far off
            let other = flip_mean(&natives[(i + 1) % 3], &page, 512, 384);
            eprintln!("{scene} on {backend}: mean FLIP {m:.4} (against another scene {other:.4})");
            if m >= WEB_FLIP || other < 2.0 * WEB_FLIP {
                bad.push(format!(
                    "{scene} on {backend}: {m:.4} (another scene: {other:.4})"
                ));
            }
        }
    }
    for scene in SCENES {
        let load = |b: &str| {
            image::open(dir.join(format!("{scene}-{b}.png")))
                .unwrap()
                .to_rgba8()
                .into_raw()
        };
        let m = flip_mean(&load("webgpu"), &load("webgl2"), 512, 384);
        eprintln!("{scene}: WebGPU against WebGL2 mean FLIP {m:.4}");
        if m >= BACKENDS_FLIP {
            bad.push(format!("{scene}: WebGPU against WebGL2 {m:.4}"));
        }
    }
    assert!(
        bad.is_empty(),
        "the page differs from the native picture:\n{}",
        bad.join("\n")
    );
}
