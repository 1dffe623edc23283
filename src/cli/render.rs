//! `slerpscope render`, `slerpscope plot` and `slerpscope figures`.

use super::output::{write_atomically, Destination};
use super::{one_of, CliError, CliResult, CurveArgs};
use clap::Args;
use slerpscope::figures;
use slerpscope::render::plot::{Plot, Series};
use slerpscope::render::scene::{
    self, Backend, CurveSpec, ModelKind, ModelSpec, SceneError, SceneFile, SurfaceKind, SurfaceSpec,
};
use slerpscope::render::{limits, picture, Painter};
use slerpscope::Space;
use slerpscope::{angular_velocity, Metric};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub const RENDER_EXAMPLES: &str = "Examples:
  # a scene file (see examples/*.toml)
  slerpscope render examples/squad-sphere.toml --output squad.png
  # straight from curve flags: MSquad on the hyperbolic sphere, 800×600
  slerpscope render --space hyperbolic --method squad --normalize \\
      --key 1,0,0 --key 1.5,1,0.5 --key 2,0,1.7320508075688772 \\
      --size 800x600 --output msquad.png
  # a vector figure (SVG, drawn on the CPU)
  slerpscope render examples/squad-sphere.toml --output squad.svg
  # the GL backend instead of Vulkan
  SLERPSCOPE_GPU=gl slerpscope render examples/squad-sphere.toml";

pub const PLOT_EXAMPLES: &str = "Examples:
  slerpscope plot --space sphere --method slerp --key 1,0,0 \\
      --key 0,1,0 --key 0,0.6,0.8 --output velocity.svg
  slerpscope plot --space hyperbolic --method squad --metric intrinsic \\
      --key 1,0,0 --key 1.5,1,0.5 --key 2,0,1.7320508075688772 \\
      --normalize";

pub const ANIMATE_EXAMPLES: &str = "Examples:
  # the airplane of the scene turned along its squad, 48 frames at 24 fps
  slerpscope animate examples/airplane-quaternion.toml \\
      --output plane.gif --frames 48
  # a boost squeezing a triad, the camera orbiting 90° over the whole
  # animation, as numbered PNGs in boost/
  slerpscope animate examples/boost-split.toml --output boost.png \\
      --orbit 90
  # from curve flags, as MP4 (needs ffmpeg on the PATH)
  slerpscope animate --space quaternion --method squad --normalize \\
      --key 1,0,0,0 --key 0.7071,0.7071,0,0 --key 0.5,0.5,0.5,0.5 \\
      --output squad.mp4";

pub const VIEW_EXAMPLES: &str = "Examples:
  slerpscope view examples/squad-sphere.toml
  slerpscope view --space hyperbolic --method squad --normalize \\
      --key 1,0,0 --key 1.5,1,0.5 --key 2,0,1.7320508075688772
  # scripts and tests: 30 frames turning the camera 2° a frame, save the
  # last one, exit
  slerpscope view examples/airplane-quaternion.toml --frames 30 \\
      --orbit 2 --screenshot shot.png

Controls: drag to turn, right- or shift-drag to pan, wheel to zoom,
R or double-click to reset, space to play/pause the model, arrow keys
to step, +/- for speed, S for a screenshot, Esc to quit.";

pub const FIGURES_EXAMPLES: &str = "Examples:
  # every panel of the thesis into screenshots/
  slerpscope figures
  # two panels and every panel of Fig. 2.8, 512 pixels wide, into figs/
  slerpscope figures --out figs --size 512 --only 2.1a --only 2.8
  # vector figures, drawn on the CPU
  slerpscope figures --format svg --out figs";

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// A scene file (TOML); or give curve flags instead
    #[arg(value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    #[command(flatten)]
    pub curve: CurveArgs,
    /// The picture to write: .png, .svg for a vector figure, or .html for an interactive figure (the web viewer and the scene in one file; needs web/build) (default: the scene's name with .png, or curve.png)
    #[arg(long, short = 'o', value_name = "FILE.png|FILE.svg|FILE.html")]
    pub output: Option<PathBuf>,
    /// Picture size, WIDTHxHEIGHT (default: the scene's, or 1024x1024)
    #[arg(long, value_name = "WxH")]
    pub size: Option<String>,
    /// Evaluate the curves in the WGSL compute shader and draw them from its output buffer (gpu), or on the CPU (default: gpu, or the scene's)
    #[arg(long, value_name = "BACKEND", value_parser = one_of::<Backend>())]
    pub backend: Option<Backend>,
}

#[derive(Args, Debug)]
pub struct AnimateArgs {
    /// A scene file (TOML); or give curve flags instead
    #[arg(value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    #[command(flatten)]
    pub curve: CurveArgs,
    /// .gif (animated GIF), .png (a directory of numbered frames named after it) or .mp4 (needs ffmpeg)
    #[arg(long, short = 'o', value_name = "OUT")]
    pub output: PathBuf,
    /// Number of frames
    #[arg(long, value_name = "N", default_value_t = 60)]
    pub frames: usize,
    /// Frames per second
    #[arg(
        long,
        value_name = "F",
        default_value_t = 24.0,
        allow_hyphen_values = true
    )]
    pub fps: f64,
    /// Frame size, WIDTHxHEIGHT
    #[arg(long, value_name = "WxH", default_value = "480x480")]
    pub size: String,
    /// Degrees the camera orbits about its up axis over the whole animation (view's --orbit is per frame)
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    pub orbit: f64,
    /// Evaluate the curves on the GPU or the CPU (default: gpu, or the scene's)
    #[arg(long, value_name = "BACKEND", value_parser = one_of::<Backend>())]
    pub backend: Option<Backend>,
}

#[cfg(feature = "window")]
#[derive(Args, Debug)]
pub struct ViewArgs {
    /// A scene file (TOML); or give curve flags instead
    #[arg(value_name = "SCENE.toml")]
    pub scene: Option<PathBuf>,
    #[command(flatten)]
    pub curve: CurveArgs,
    /// Render this many frames, save the last one to --screenshot, and exit
    #[arg(long, value_name = "N")]
    pub frames: Option<u64>,
    /// Where --frames saves the last frame (the 3-D view with its labels, without the panel)
    #[arg(long, value_name = "FILE.png")]
    pub screenshot: Option<PathBuf>,
    /// Turn the camera by DEG degrees every frame, a scripted orbit (animate's --orbit is the total over the animation)
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    pub orbit: f64,
    /// Start with the model playing along the curve
    #[arg(long)]
    pub play: bool,
    /// Window size, WIDTHxHEIGHT
    #[arg(long, value_name = "WxH", default_value = "1100x800")]
    pub size: String,
}

#[cfg(feature = "window")]
pub fn run_view(a: &ViewArgs) -> CliResult {
    let size = parse_size(&a.size)?;
    check_size_flag(&a.size, size)?;
    if a.screenshot.is_some() != a.frames.is_some() {
        return Err(
            "--frames and --screenshot go together: render N frames, save the last one".into(),
        );
    }
    if let Some(p) = &a.screenshot {
        check_extension(p, &["png"])?;
    }
    if a.frames == Some(0) {
        return Err("--frames 0: give at least one frame".into());
    }
    let (file, given) = scene_from(&a.scene, &a.curve)?;
    // check the scene before opening a window
    given.build(&file)?;
    Ok(slerpscope::view::run(
        file,
        slerpscope::view::Options {
            frames: a.frames,
            screenshot: a.screenshot.clone(),
            orbit_per_frame: a.orbit,
            play: a.play,
            size,
            panel: true,
        },
    )?)
}

#[derive(Args, Debug)]
#[command(mut_arg("space", |a| a.required(true)), mut_arg("method", |a| a.required(true)))]
pub struct PlotArgs {
    #[command(flatten)]
    pub curve: CurveArgs,
    /// Distance between samples, as for `velocity`: minkowski (the space's own norm, the default on split, hyperbolic, lorentzian), euclidean (the default on quaternion, sphere) or intrinsic
    #[arg(long, value_name = "METRIC", value_parser = one_of::<Metric>())]
    pub metric: Option<Metric>,
    /// The plot to write: .png or .svg
    #[arg(
        long,
        short = 'o',
        value_name = "FILE.png|FILE.svg",
        default_value = "velocity.png"
    )]
    pub output: PathBuf,
    /// Plot size, WIDTHxHEIGHT
    #[arg(long, value_name = "WxH", default_value = "1024x720")]
    pub size: String,
}

#[derive(Args, Debug)]
pub struct FiguresArgs {
    /// The directory for the figures (created if missing)
    #[arg(long, value_name = "DIR", default_value = "screenshots")]
    pub out: PathBuf,
    /// Side of the square 3-D panels in pixels (plots are 10:7)
    #[arg(long, value_name = "N", default_value_t = 1024)]
    pub size: u32,
    /// Render only these panels (e.g. 2.8c) or figures (2.8: all its panels); repeatable
    #[arg(long, value_name = "ID")]
    pub only: Vec<String>,
    /// png (rendered on the GPU) or svg (vector figures drawn on the CPU)
    #[arg(long, value_name = "FORMAT", default_value = "png", value_parser = ["png", "svg"])]
    pub format: String,
}

/// Parses `WxH`.
pub fn parse_size(s: &str) -> CliResult<(u32, u32)> {
    let bad = || {
        format!("--size '{s}' is not a size; expected WIDTHxHEIGHT with positive whole numbers, e.g. 1024x768")
    };
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if w == 0 || h == 0 {
        return Err(bad().into());
    }
    Ok((w, h))
}

fn painter() -> CliResult<Painter> {
    Ok(Painter::new(slerpscope::env::gpu()?))
}

/// A scene for plain curve flags: the surface of the space and the curve with its keys.
pub fn scene_for_curve(c: &CurveArgs) -> CliResult<SceneFile> {
    let req = c.request()?;
    let surface = SurfaceKind::of(req.space);
    let title = format!("{} on {} ({})", req.method, req.space, req.variant);
    let squad = req.method == slerpscope::Method::Squad;
    let group = req.space.is_group();
    let split = req.space == Space::Split;
    let end = req.keys.len().saturating_sub(1) as f64;
    let minkowski = req.space.is_minkowski();
    let mut curve = CurveSpec::new(req);
    // the inner quadrangle points are drawn on the surfaces; beside a model (whose curve is
    // the trace of an axis) they would only widen the frame round far-off points
    curve.show_inner = Some(squad && !group);
    if squad && !group {
        // the legend then names the curve and the orange inner points and their curve
        curve.label = Some(if minkowski { "MSquad" } else { "squad" }.into());
    }
    // a group curve turns a large airplane at the centre, with its axes reaching the sphere
    // (or hyperboloid) and the traces of their tips; the curve is the trace of the reference
    // axis (z for rotations, the timelike x for split quaternions), drawn in its colour
    let model = group.then(|| {
        curve.color = Some(if split { "#d62728" } else { "#1f77b4" }.into());
        ModelSpec {
            kind: Some(ModelKind::Airplane),
            position: Some([0.0; 3]),
            scale: Some(if split { 1.0 } else { 1.65 }),
            trace_axes: Some(true),
            at: Some(vec![end]),
            ..Default::default()
        }
    });
    let mut surface = SurfaceSpec::new(surface);
    if group {
        // the model is seen through the surface: a lighter veil
        surface.opacity = Some(if split { 0.12 } else { 0.06 });
    }
    if split {
        // the hyperboloid close round the model (which is seen across the plane the keys
        // boost in: the scene's camera for a split model with its axes)
        surface.height = Some(1.6);
    }
    Ok(SceneFile {
        title: Some(title),
        surface: vec![surface],
        curve: vec![curve],
        model,
        ..Default::default()
    })
}

/// Reads and parses a scene file (a regular file or a pipe of at most
/// [`limits::MAX_SCENE_BYTES`]); returns it with its text (for line numbers in errors).
fn read_scene(path: &Path) -> CliResult<(SceneFile, String)> {
    let bytes = limits::read_input("scene", path, limits::MAX_SCENE_BYTES, true)?;
    let text = String::from_utf8(bytes).map_err(|e| {
        format!(
            "the scene '{}' is not UTF-8 text (byte {} is not)",
            path.display(),
            e.utf8_error().valid_up_to()
        )
    })?;
    let file = scene::parse(&text).map_err(|error| CliError::Scene {
        file: Some(path.to_path_buf()),
        error: Box::new(error),
    })?;
    Ok((file, text))
}

/// A scene as given: the file and its text, or the curve flags.
pub struct Given {
    /// The scene's path and text; `None` for curve flags.
    pub source: Option<(PathBuf, String)>,
}

impl Given {
    /// Builds the scene; errors name the file and the line of the key, or the flags.
    pub fn build(&self, file: &SceneFile) -> CliResult<scene::Built> {
        scene::build(file).map_err(|e| self.explain(e))
    }

    /// An error of the scene, placed: `scene.toml: curve[0].radius: … (line 7)`; for curve
    /// flags, the scene keys that the flags set are named as the flags
    /// ([`slerpscope::words::scene_flag_words`]).
    pub fn explain(&self, e: SceneError) -> CliError {
        match &self.source {
            Some((p, text)) => CliError::Scene {
                file: Some(p.clone()),
                error: Box::new(e.locate(text)),
            },
            None => CliError::Scene {
                file: None,
                error: Box::new(e),
            },
        }
    }
}

/// Checks `--size` (the picture's pixels) before anything is allocated.
fn check_size_flag(s: &str, (w, h): (u32, u32)) -> CliResult {
    limits::picture(w, h).map_err(|e| e.message(&format!("--size {s}")).into())
}

/// Checks that the curve of the flags can be sampled in memory ((K−1)·N + 1 samples).
fn check_samples_flag(c: &CurveArgs) -> CliResult {
    let segments = c.keys.len().saturating_sub(1).max(1) as u64;
    let total = c.samples().saturating_mul(segments).saturating_add(1);
    limits::samples(total).map_err(|e| {
        e.message(&format!(
            "--samples {} with {} keys",
            c.samples(),
            c.keys.len()
        ))
        .into()
    })
}

pub fn run_render(a: &RenderArgs) -> CliResult {
    let size = a.size.as_deref().map(parse_size).transpose()?;
    if let (Some(s), Some(wh)) = (&a.size, size) {
        check_size_flag(s, wh)?;
    }
    let out = a.output.clone().unwrap_or_else(|| match &a.scene {
        Some(p) => PathBuf::from(format!(
            "{}.png",
            p.file_stem().and_then(|s| s.to_str()).unwrap_or("scene")
        )),
        None => PathBuf::from("curve.png"),
    });
    let ext = check_extension(&out, &["png", "svg", "html"])?;
    slerpscope::outfile::target(&out)?;
    if ext == "html" {
        return render_html(a, &out);
    }
    let (mut file, given) = scene_from(&a.scene, &a.curve)?;
    if let Some((w, h)) = size {
        file.size = Some([w, h]);
    }
    if ext == "svg" {
        // a vector figure is drawn on the CPU from curves sampled on the CPU
        if a.backend == Some(Backend::Gpu) {
            return Err(format!(
                "--backend gpu: the SVG '{}' is drawn from curves sampled on the CPU; leave --backend out",
                out.display()
            ).into());
        }
        file.backend = Some(Backend::Cpu);
        let built = given.build(&file)?;
        let svg = slerpscope::render::svg::scene_svg(&built)?;
        return write_atomically(&Destination::File(out.clone()), |wr| {
            wr.write_all(svg.as_bytes())
                .map_err(|e| format!("cannot write '{}': {e}", out.display()).into())
        });
    }
    // the GPU evaluates the curves unless the flag or the scene says otherwise
    file.backend = a.backend.or(file.backend.take()).or(Some(Backend::Gpu));
    let built = given.build(&file)?;
    let painter = painter()?;
    let (w, h) = built.size;
    painter.gpu.check_texture_size(w, h)?;
    let px = painter.paint(&built)?;
    let (w, h) = built.output_size();
    let png = picture::png_bytes(&px, w, h)?;
    write_atomically(&Destination::File(out.clone()), |wr| {
        wr.write_all(&png)
            .map_err(|e| format!("cannot write '{}': {e}", out.display()).into())
    })
}

/// `render scene.toml --output fig.html`: the interactive figure (the web viewer and the
/// scene in one file), written only once the scene draws and the web bundle is there.
fn render_html(a: &RenderArgs, out: &Path) -> CliResult {
    let html_only =
        |flag: &str, instead: &str| format!("{flag}: an .html figure {instead}; leave {flag} out",);
    if a.size.is_some() {
        return Err(html_only(
            "--size",
            "fills the browser's window (its address takes ?size=WxH)",
        )
        .into());
    }
    if a.backend.is_some() {
        return Err(html_only(
            "--backend",
            "draws with the browser's WebGPU or WebGL2 (its address takes ?backend=)",
        )
        .into());
    }
    let Some(path) = &a.scene else {
        return Err(format!(
            "the figure '{}' is made from a scene file, not from curve flags; write the curve as a scene (examples/*.toml) and give its path",
            out.display()
        ).into());
    };
    let (file, given) = scene_from(&a.scene, &a.curve)?;
    given.build(&file)?;
    let text = given
        .source
        .as_ref()
        .map(|(_, t)| t.clone())
        .unwrap_or_default();
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene.toml".into());
    let bundle = slerpscope::export::html::web_bundle()?;
    let html = slerpscope::export::html::figure_html(&bundle, &name, &text)?;
    write_atomically(&Destination::File(out.to_path_buf()), |wr| {
        wr.write_all(html.as_bytes())
            .map_err(|e| format!("cannot write '{}': {e}", out.display()).into())
    })
}

fn check_extension(p: &Path, allowed: &[&str]) -> CliResult<String> {
    let ext = p
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    if allowed.contains(&ext.as_str()) {
        Ok(ext)
    } else {
        Err(format!(
            "the output '{}' must end in {}",
            p.display(),
            allowed
                .iter()
                .map(|e| format!(".{e}"))
                .collect::<Vec<_>>()
                .join(" or ")
        )
        .into())
    }
}

/// The scene of `render`/`animate`/`view`: a file, or the curve flags (their sample count
/// checked).
pub fn scene_from(scene: &Option<PathBuf>, curve: &CurveArgs) -> CliResult<(SceneFile, Given)> {
    match (scene, curve.given()) {
        (Some(_), true) => Err(
            "give either a scene file or curve flags (--space, --method, --key …), not both".into(),
        ),
        (Some(p), false) => {
            let (file, text) = read_scene(p)?;
            Ok((
                file,
                Given {
                    source: Some((p.clone(), text)),
                },
            ))
        }
        (None, _) => {
            check_samples_flag(curve)?;
            let file = scene_for_curve(curve)?;
            Ok((file, Given { source: None }))
        }
    }
}

pub fn run_animate(a: &AnimateArgs) -> CliResult {
    let (w, h) = parse_size(&a.size)?;
    check_size_flag(&a.size, (w, h))?;
    if a.frames == 0 || a.frames > 100_000 {
        return Err(format!(
            "--frames {} is not possible; give 1 to 100000 frames",
            a.frames
        )
        .into());
    }
    if !(a.fps > 0.0 && a.fps <= 1000.0) {
        return Err(format!(
            "--fps {} is not possible; give a rate above 0 and at most 1000",
            slerpscope::fmt_num(a.fps)
        )
        .into());
    }
    if !(a.orbit.is_finite() && a.orbit.abs() <= 1e6) {
        return Err(format!(
            "--orbit {} is not possible; give a number of degrees within ±1000000",
            slerpscope::fmt_num(a.orbit)
        )
        .into());
    }
    let out = slerpscope::export::Output::from_path(&a.output)?;
    let (mut file, given) = scene_from(&a.scene, &a.curve)?;
    file.size = Some([w, h]);
    file.backend = a.backend.or(file.backend.take()).or(Some(Backend::Gpu));
    let file = slerpscope::render::animation::animated_scene(file);
    let built = given.build(&file)?;
    let built = slerpscope::render::animation::one_model(built);
    let painter = painter()?;
    painter.gpu.check_texture_size(w, h)?;
    let timeline = slerpscope::render::animation::Timeline {
        frames: a.frames,
        orbit_deg: a.orbit,
    };
    use std::io::IsTerminal;
    let bar = if std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(a.frames as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} frames {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let res = slerpscope::export::write(&painter, &built, &timeline, a.fps, &out, |i| {
        bar.set_position(i as u64 + 1)
    });
    bar.finish_and_clear();
    Ok(res?)
}

pub fn run_plot(a: &PlotArgs) -> CliResult {
    let (w, h) = parse_size(&a.size)?;
    check_size_flag(&a.size, (w, h))?;
    let ext = check_extension(&a.output, &["png", "svg"])?;
    slerpscope::outfile::target(&a.output)?;
    check_samples_flag(&a.curve)?;
    let req = a.curve.build()?;
    let metric = super::sample::metric_flag(a.metric, req.space);
    let (t, pts) = slerpscope::sample(&req.curve, &req.plan).map_err(CliError::Sample)?;
    let v = angular_velocity(req.space, &pts, metric);
    let plot = Plot {
        title: format!(
            "angular velocity: {} on {} ({})",
            req.method, req.space, req.variant
        ),
        x_label: "t".into(),
        y_label: match metric {
            Metric::Euclidean => "V(q_i) = (‖q_i − q_{i−1}‖ + ‖q_i − q_{i+1}‖)/2".into(),
            Metric::Minkowski if req.space.is_minkowski() => {
                "V(q_i) = (‖q_i − q_{i−1}‖ + ‖q_i − q_{i+1}‖)/2, ‖Δ‖ = √|⟨Δ,Δ⟩|".into()
            }
            Metric::Minkowski => "V(q_i) = (‖q_i − q_{i−1}‖ + ‖q_i − q_{i+1}‖)/2".into(),
            Metric::Intrinsic => "V(q_i), intrinsic".into(),
        },
        series: vec![Series {
            label: String::new(),
            color: scene::PALETTE[0],
            points: t.into_iter().zip(v).collect(),
            marks: None,
        }],
        keys: (0..=req.plan.counts().len()).map(|k| k as f64).collect(),
        size: (w, h),
    };
    let bytes = if ext == "svg" {
        plot.svg()?.into_bytes()
    } else {
        picture::png_bytes(&plot.rgba()?, w, h)?
    };
    let out = &a.output;
    write_atomically(&Destination::File(out.clone()), |wr| {
        wr.write_all(&bytes)
            .map_err(|e| format!("cannot write '{}': {e}", out.display()).into())
    })
}

pub fn run_figures(a: &FiguresArgs) -> CliResult {
    if a.size < 64 {
        return Err(format!(
            "--size {} is too small; figures need at least 64 pixels",
            a.size
        )
        .into());
    }
    let svg = a.format == "svg";
    // The GPU opens (loading the driver and its compiler, ~50 ms on lavapipe) on another
    // thread while the panels are built here.
    for id in &a.only {
        if !figures::IDS.iter().any(|p| figures::selects(id, p)) {
            return Err(format!(
                "--only {id}: no such panel or figure; the panels are {} (a figure's id, like 2.8, names all its panels)",
                figures::IDS.join(", ")
            ).into());
        }
    }
    check_size_flag(&a.size.to_string(), (a.size, a.size))?;
    let opening = (!svg).then(|| std::thread::spawn(painter));
    // only the figures asked for are built
    let panels = if a.only.is_empty() {
        figures::all()
    } else {
        figures::only(&a.only.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let panels = match panels {
        Ok(p) => p,
        Err(e) => {
            // not while the GPU is still opening on the other thread
            if let Some(t) = opening {
                let _ = t.join();
            }
            return Err(e.into());
        }
    };
    // (figures::only has kept just the panels asked for)
    let selected: Vec<&figures::Panel> = panels.iter().collect();
    // the first panel's scene too, while the GPU opens
    let first = match (&opening, selected.first()) {
        (Some(_), Some(p)) => Some(figures::prepare(p, a.size)),
        _ => None,
    };
    let painter = match opening {
        Some(t) => Some(
            t.join()
                .map_err(|_| "the thread opening the GPU panicked".to_string())?,
        ),
        None => None,
    };
    let painter = painter.transpose()?;
    if let Some(painter) = &painter {
        painter.gpu.check_texture_size(a.size, a.size)?;
    }
    // a failing run removes the directories it made while they are empty
    let new_dirs = slerpscope::outfile::create_dir_all(&a.out)?;
    // Progress is a bar on a terminal (cleared at the end); the lines are printed at the
    // end, so that a failure is one `error:` line (the panels finished before it stay
    // written).
    use std::io::IsTerminal;
    let todo = selected.len();
    let bar = if std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(todo as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} panels {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let mut notes = Vec::new();
    let mut note = |line: String| notes.push(line);
    match &painter {
        Some(painter) => note(format!("rendering on {}", painter.gpu.describe())),
        None => note("drawing SVG figures on the CPU".to_string()),
    }
    let start = Instant::now();
    let mut count = 0;
    let res = slerpscope::export::figures::write_panels(
        painter.as_ref(),
        &selected,
        first,
        a.size,
        &a.out,
        |_, path, secs| {
            note(format!("{} ({secs:.2} s)", path.display()));
            count += 1;
            bar.set_position(count as u64);
        },
    );
    if let Err(slerpscope::export::figures::PanelError { index: i, error: e }) = res {
        bar.finish_and_clear();
        new_dirs.remove_empty();
        let p = selected[i];
        return Err(format!(
            "panel {} ({}) failed after {count} finished panel{}: {e}",
            p.id,
            slerpscope::export::figures::panel_path(&a.out, p, svg).display(),
            if count == 1 { "" } else { "s" }
        )
        .into());
    }
    bar.finish_and_clear();
    note(format!(
        "{count} panel{} in {:.1} s",
        if count == 1 { "" } else { "s" },
        start.elapsed().as_secs_f64()
    ));
    for l in notes {
        eprintln!("{l}");
    }
    Ok(())
}
