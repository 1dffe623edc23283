//! Shared helpers of the rendering tests: the GPU, rendering a scene, FLIP against goldens.

#![allow(dead_code)]

use slerpscope::render::{scene, Antialias, Api, Gpu, Painter};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, OnceLock, PoisonError};

/// A private 0700 `XDG_RUNTIME_DIR` for the command-line tests (Mesa complains on stderr
/// without one), one for the test binary.
pub fn runtime_dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("slerpscope-xdg-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&d, std::fs::Permissions::from_mode(0o700)).unwrap();
    d
}

/// The `slerpscope` binary with [`runtime_dir`] as its `XDG_RUNTIME_DIR`.
pub fn bin() -> std::process::Command {
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_slerpscope"));
    c.env("XDG_RUNTIME_DIR", runtime_dir());
    c
}

/// Runs `slerpscope args` (through [`bin`]) in `dir` and waits for it.
pub fn run_in_dir(args: &[&str], dir: &Path) -> std::process::Output {
    bin()
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run slerpscope")
}

/// One painter per backend for the whole test binary (lavapipe is happiest with few devices),
/// or why there is none (the message of [`Gpu::request`], which says what to install). It
/// anti-aliases by 4× MSAA, as the goldens were made (the default on lavapipe is FXAA, which
/// `render::fxaa_approximates_msaa` holds against them; the CLI tests run the default).
pub fn painter_or_why(api: Api) -> Result<&'static Mutex<Painter>, &'static str> {
    static VK: OnceLock<Result<Mutex<Painter>, String>> = OnceLock::new();
    static GL: OnceLock<Result<Mutex<Painter>, String>> = OnceLock::new();
    let cell = match api {
        Api::Gl => &GL,
        _ => &VK,
    };
    cell.get_or_init(|| {
        Gpu::request(api).map_err(|e| e.to_string()).map(|mut g| {
            g.antialias = Antialias::Msaa;
            Mutex::new(Painter::new(g))
        })
    })
    .as_ref()
    .map_err(String::as_str)
}

/// One painter per backend for the whole test binary, `None` where the backend is missing.
pub fn painter(api: Api) -> Option<&'static Mutex<Painter>> {
    painter_or_why(api).ok()
}

/// A painter of its own on Vulkan (else GL) anti-aliasing by `aa` (`None`: the device's
/// default, as the command line has it).
pub fn painter_with(aa: Option<Antialias>) -> Mutex<Painter> {
    let mut g = Gpu::request(Api::Vulkan)
        .or_else(|_| Gpu::request(Api::Gl))
        .unwrap_or_else(|e| panic!("{e}"));
    if let Some(aa) = aa {
        g.antialias = aa;
    }
    Mutex::new(Painter::new(g))
}

/// The default painter (Vulkan, else GL); panics with the install hint when there is none.
pub fn default_painter() -> &'static Mutex<Painter> {
    painter(Api::Vulkan)
        .or_else(|| painter(Api::Gl))
        .unwrap_or_else(|| panic!("{}", slerpscope::render::gpu::NO_ADAPTER))
}

/// A painter's lock, also after another test panicked holding it (a panic in one test must
/// not fail every test after it).
pub fn lock(p: &Mutex<Painter>) -> MutexGuard<'_, Painter> {
    p.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Renders scene TOML at `size`² with a painter.
pub fn render_with(p: &Mutex<Painter>, toml: &str, size: u32) -> (Vec<u8>, scene::Built) {
    let mut f = scene::parse(toml).unwrap();
    f.size = Some([size, size]);
    let b = scene::build(&f).unwrap();
    let px = lock(p).paint(&b).unwrap();
    (px, b)
}

pub fn render(toml: &str, size: u32) -> (Vec<u8>, scene::Built) {
    render_with(default_painter(), toml, size)
}

pub fn rgb(px: &[u8]) -> Vec<u8> {
    px.chunks(4).flat_map(|c| [c[0], c[1], c[2]]).collect()
}

/// Mean FLIP error between two RGBA8 images of the same size (0 = identical).
pub fn flip_mean(a: &[u8], b: &[u8], w: u32, h: u32) -> f32 {
    let (fa, fb) = (
        nv_flip::FlipImageRgb8::with_data(w, h, &rgb(a)),
        nv_flip::FlipImageRgb8::with_data(w, h, &rgb(b)),
    );
    let err = nv_flip::flip(fa, fb, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    nv_flip::FlipPool::from_image(&err).mean()
}

/// The FLIP error map of two images, as an RGB8 heat map.
pub fn flip_map(a: &[u8], b: &[u8], w: u32, h: u32) -> Vec<u8> {
    let (fa, fb) = (
        nv_flip::FlipImageRgb8::with_data(w, h, &rgb(a)),
        nv_flip::FlipImageRgb8::with_data(w, h, &rgb(b)),
    );
    let err = nv_flip::flip(fa, fb, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    err.apply_color_lut(&nv_flip::magma_lut()).to_vec()
}

pub fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// The largest mean FLIP error a render may have against its golden.
///
/// Justification (measured, see `the_golden_threshold_sees_real_changes` in tests/render.rs):
/// the same renderer on the same backend is bit-exact (FLIP 0); lavapipe and the GL backend
/// differ in a handful of edge pixels (mean FLIP 1e-5 to 6e-5 at 256²); recolouring one curve
/// from #d62728 to #c03030 gives 0.010 and turning the camera by under a degree 0.06.
/// 0.002 is 30× above the backend noise and 5× below the smallest real change measured.
/// Across machines the same lavapipe shades a few thousand pixels one or two levels apart
/// (another CPU, another libm: mean FLIP 0.003–0.004 at 256² although no pixel moved); such
/// channels are taken as the golden's before FLIP ([`SHADING_NOISE`]).
pub const FLIP_THRESHOLD: f32 = 0.002;

/// The levels (of 255) by which a channel may differ from its golden as shading noise across
/// machines (measured: at most 2 in the flat interiors of every golden scene). A recoloured
/// curve changes its pixels by 22 levels, a moved camera the edges by up to 255.
pub const SHADING_NOISE: u8 = 2;

/// `px` with every channel that is within [`SHADING_NOISE`] of `golden` set to the golden's.
pub fn without_shading_noise(golden: &[u8], px: &[u8]) -> Vec<u8> {
    golden
        .iter()
        .zip(px)
        .map(|(&g, &p)| if g.abs_diff(p) <= SHADING_NOISE { g } else { p })
        .collect()
}

/// Where the tests write what a failing comparison produced: `<name>.actual.png` and
/// `<name>.diff.png`, in cargo's temporary directory for integration tests
/// (`target/tmp/slerpscope-test-artefacts`), never beside the goldens.
pub fn artefact_dir() -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("slerpscope-test-artefacts");
    std::fs::create_dir_all(&d)
        .unwrap_or_else(|e| panic!("cannot create the artefact directory {}: {e}", d.display()));
    d
}

/// Compares `px` with `tests/golden/<name>.png`. On a mismatch, or when the golden is
/// missing, writes `<name>.actual.png` (and `<name>.diff.png`) to [`artefact_dir`] and fails
/// with their paths; goldens are never written by the tests.
pub fn check_golden(name: &str, px: &[u8], w: u32, h: u32) {
    let golden = golden_dir().join(format!("{name}.png"));
    let out = artefact_dir();
    let actual = out.join(format!("{name}.actual.png"));
    let diff = out.join(format!("{name}.diff.png"));
    let save = |p: &Path, data: &[u8], color: image::ExtendedColorType| {
        image::save_buffer(p, data, w, h, color)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", p.display()));
    };
    let Ok(img) = image::open(&golden) else {
        save(&actual, px, image::ExtendedColorType::Rgba8);
        panic!(
            "missing golden {}: the render was written to {} — look at it, and if it is right, copy it to {} and commit it",
            golden.display(),
            actual.display(),
            golden.display()
        );
    };
    let g = img.to_rgba8();
    assert_eq!(
        (g.width(), g.height()),
        (w, h),
        "golden {name} has another size"
    );
    let m = flip_mean(g.as_raw(), &without_shading_noise(g.as_raw(), px), w, h);
    if m > FLIP_THRESHOLD {
        save(&actual, px, image::ExtendedColorType::Rgba8);
        save(
            &diff,
            &flip_map(g.as_raw(), px, w, h),
            image::ExtendedColorType::Rgb8,
        );
        panic!(
            "{name}: mean FLIP {m} > {FLIP_THRESHOLD}; wrote the render to {} and the difference map to {}",
            actual.display(),
            diff.display()
        );
    }
    let _ = std::fs::remove_file(&actual);
    let _ = std::fs::remove_file(&diff);
}

/// How much of its frame a picture's subject fills: the bounding box of the pixels that
/// differ from the background `bg` (by more than 8 in a channel) within the rows `band`
/// (the legend's bottom to the caption's top), as fractions of the picture's width and of the
/// band's height.
pub fn fill_fraction(px: &[u8], w: u32, h: u32, bg: [u8; 3], band: (f32, f32)) -> (f64, f64) {
    let (y0, y1) = (
        band.0.ceil().max(0.0) as u32,
        (band.1.floor() as u32).min(h),
    );
    let (mut lx, mut hx, mut ly, mut hy) = (u32::MAX, 0, u32::MAX, 0);
    for y in y0..y1 {
        for x in 0..w {
            let i = ((y * w + x) * 4) as usize;
            if (0..3).any(|c| (px[i + c] as i32 - bg[c] as i32).abs() > 8) {
                lx = lx.min(x);
                hx = hx.max(x);
                ly = ly.min(y);
                hy = hy.max(y);
            }
        }
    }
    if lx > hx {
        return (0.0, 0.0);
    }
    (
        (hx - lx + 1) as f64 / w as f64,
        (hy - ly + 1) as f64 / (y1 - y0).max(1) as f64,
    )
}

/// The rows a built scene leaves for its subject: below its legend, above its caption.
pub fn subject_band(b: &scene::Built) -> (f32, f32) {
    use slerpscope::render::layout;
    let (w, h) = b.size;
    let top = layout::legend_box(&b.legend, layout::font_px(w, h)).map_or(0.0, |l| l.rect.y1);
    let bottom = h as f32 - layout::caption_height(b.title.as_deref(), w, h);
    (top, bottom)
}
