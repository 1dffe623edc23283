//! The `slerpscope` command line.

mod bench;
mod error;
mod output;
#[cfg(feature = "render")]
mod render;
mod sample;
mod signals;

use clap::{Args, Parser, Subcommand};
pub use error::{CliError, CliResult};
use slerpscope::{CurveRequest, KeyTimes, Method, SamplePlan, Space, Variant};
use std::process::ExitCode;

/// Exit status of every error.
const EXIT_ERROR: u8 = 2;

#[derive(Parser, Debug)]
#[command(
    name = "slerpscope",
    version,
    about = "Slerp, squad and their Minkowski counterparts (MSlerp, MSquad) on quaternions, split quaternions and the Euclidean, hyperbolic and de Sitter spheres",
    long_about = None,
    after_help = "Spaces and coordinates (the first coordinate of E₁³, x, is timelike):\n  quaternion  w,x,y,z  w²+x²+y²+z² = 1\n  sphere      x,y,z    x²+y²+z² = 1\n  split       w,x,y,z  w²+x²−y²−z² = 1\n  hyperbolic  x,y,z    −x²+y²+z² = −1, x > 0\n  lorentzian  x,y,z    −x²+y²+z² = 1\n\nExample:\n  slerpscope sample --space sphere --method slerp \\\n      --key 1,0,0 --key 0,1,0 --samples 4"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Sample a curve through keys and print t and the point (CSV or JSON)
    #[command(after_help = sample::SAMPLE_EXAMPLES)]
    Sample(sample::SampleArgs),
    /// Approximate angular velocity V(q_i) of the sampled curve (thesis 2.1, 3.2)
    #[command(after_help = sample::VELOCITY_EXAMPLES)]
    Velocity(sample::VelocityArgs),
    /// Measure the five methods, the fast kernels and glam's slerp (the thesis's Tables 2.1/3.1)
    #[command(after_help = bench::BENCH_EXAMPLES)]
    Bench(bench::BenchArgs),
    /// Render a scene (TOML file) or a curve to PNG on the GPU (Vulkan/lavapipe, else GL)
    #[cfg(feature = "render")]
    #[command(after_help = render::RENDER_EXAMPLES)]
    Render(render::RenderArgs),
    /// Plot the angular velocity of a curve against t, as PNG or SVG
    #[cfg(feature = "render")]
    #[command(after_help = render::PLOT_EXAMPLES)]
    Plot(render::PlotArgs),
    /// Animate a model turned along a curve (GIF, numbered PNGs, or MP4 with ffmpeg), headlessly
    #[cfg(feature = "render")]
    #[command(after_help = render::ANIMATE_EXAMPLES)]
    Animate(render::AnimateArgs),
    /// Look at a scene or a curve in a window: orbit, play the model along the curve, edit the keys
    #[cfg(feature = "window")]
    #[command(after_help = render::VIEW_EXAMPLES)]
    View(render::ViewArgs),
    /// Render every figure of the thesis (Figs. 2.1–4.3) into a directory
    #[cfg(feature = "render")]
    #[command(after_help = render::FIGURES_EXAMPLES)]
    Figures(render::FiguresArgs),
}

/// A word of the core's that a flag takes (a space, a method, a variant, a metric): the
/// flag's parser is made from the type's own list of names, so that a new space or method
/// reaches every flag, and gives the typed value.
pub trait Word: Copy + Send + Sync + 'static {
    /// Every name, in the order `--help` lists them.
    fn names() -> Vec<&'static str>;
    /// The value of a name.
    fn from_name(name: &str) -> Option<Self>;
}

macro_rules! word {
    ($($t:ty),*) => {$(
        impl Word for $t {
            fn names() -> Vec<&'static str> {
                <$t>::ALL.iter().map(|v| v.name()).collect()
            }
            fn from_name(name: &str) -> Option<Self> {
                <$t>::ALL.iter().copied().find(|v| v.name() == name)
            }
        }
    )*};
}
word!(Space, Method, Variant, slerpscope::Metric);
#[cfg(feature = "render")]
word!(slerpscope::render::scene::Backend);

/// `T`'s names for a message: `a, b or c`.
fn listed<T: Word>() -> String {
    match T::names().split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => T::names().join(""),
    }
}

/// The parser of a flag that takes one of `T`'s names and gives the `T` it names.
pub fn one_of<T: Word>() -> impl clap::builder::TypedValueParser<Value = T> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(T::names())
        .try_map(|s| T::from_name(&s).ok_or("not one of the names"))
}

/// The flags that define a curve, shared by every subcommand that draws or samples one.
/// Each is optional here: `render`, `animate` and `view` take a scene file instead, and
/// `sample`, `velocity` and `plot` make `--space` and `--method` required (`mut_arg`).
#[derive(Args, Debug, Clone, Default)]
pub struct CurveArgs {
    /// The space the keys live in
    #[arg(long, value_name = "SPACE", value_parser = one_of::<Space>())]
    pub space: Option<Space>,
    /// The interpolation method: piecewise slerp/MSlerp, squad/MSquad, the chapter-4 projection + cubic Bézier, the C² spline through the keys at their times (scipy's RotationSpline on quaternions), or lerp (the normalised chord (1−h)q₀ + h q₁ scaled onto the quadric, for comparison: not constant speed)
    #[arg(long, value_name = "METHOD", value_parser = one_of::<Method>())]
    pub method: Option<Method>,
    /// How every slerp of the method is evaluated (thesis Tables 2.1/3.1; default: de-moivre, or the scene's)
    #[arg(long, value_name = "VARIANT", value_parser = one_of::<Variant>())]
    pub variant: Option<Variant>,
    /// A key: comma-separated coordinates in the order of the space (w,x,y,z or x,y,z); give at least two
    #[arg(long = "key", value_name = "C,C,C[,C]", allow_hyphen_values = true, action = clap::ArgAction::Append)]
    pub keys: Vec<String>,
    /// Samples per segment N: the curve has (K−1)·N + 1 samples (default: 64, or the scene's)
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub samples: Option<u64>,
    /// Share the samples among segments in proportion to their angles (constant angular velocity, Fig. 2.7)
    #[arg(long)]
    pub reparam: bool,
    /// Project keys onto the quadric by scaling instead of refusing keys that are off it
    #[arg(long)]
    pub normalize: bool,
    /// Key times, one per key, strictly increasing (default 0,1,…,K−1): segment i runs from Ti to Ti+1 and t is printed in key time; squad and spline are smooth in time
    #[arg(long, value_name = "T0,T1,…", allow_hyphen_values = true)]
    pub times: Option<String>,
}

/// The curve of the flags, validated and built: its curve and sampling plan.
pub struct Sampled {
    pub space: Space,
    pub method: Method,
    pub variant: Variant,
    pub reparam: bool,
    pub curve: slerpscope::AnyCurve,
    pub plan: SamplePlan,
}

impl CurveArgs {
    /// Whether any flag of the curve is given (`render` takes a scene file or the flags).
    pub fn given(&self) -> bool {
        self.space.is_some()
            || self.method.is_some()
            || !self.keys.is_empty()
            || self.variant.is_some()
            || self.samples.is_some()
            || self.times.is_some()
    }

    /// `--samples`, or the default.
    pub fn samples(&self) -> u64 {
        self.samples.unwrap_or(CurveRequest::DEFAULT_SAMPLES as u64)
    }

    /// The curve request of the flags: the keys and times read as numbers (the keys
    /// themselves are validated when the request is built).
    ///
    /// # Errors
    /// No `--space` or `--method`; fewer than two keys; a key or a time that is not numbers;
    /// times the core refuses.
    pub fn request(&self) -> CliResult<CurveRequest> {
        let space = self.space.ok_or_else(|| {
            format!(
                "--space is required ({}), or give a scene file",
                listed::<Space>()
            )
        })?;
        let method = self
            .method
            .ok_or_else(|| format!("--method is required ({})", listed::<Method>()))?;
        Ok(CurveRequest {
            space,
            method,
            variant: self.variant.unwrap_or_default(),
            keys: parse_keys(&self.keys)?,
            samples: usize::try_from(self.samples()).unwrap_or(usize::MAX),
            reparam: self.reparam,
            normalize: self.normalize,
            times: match &self.times {
                Some(t) => Some(
                    KeyTimes::new(parse_numbers("--times", t)?)
                        .map_err(slerpscope::Error::Times)?,
                ),
                None => None,
            },
        })
    }

    /// Parses and validates everything, builds the curve and its sampling plan.
    ///
    /// # Errors
    /// Those of [`CurveArgs::request`] and of [`CurveRequest::build`], in the command
    /// line's words.
    pub fn build(&self) -> CliResult<Sampled> {
        let req = self.request()?;
        let built = req.build()?;
        Ok(Sampled {
            space: req.space,
            method: req.method,
            variant: req.variant,
            reparam: req.reparam,
            curve: built.curve,
            plan: built.plan,
        })
    }
}

pub use slerpscope::words::cli_words;

/// Parses `--key` values: comma-separated finite or non-finite numbers (validation of the
/// values themselves is the space's job).
pub fn parse_keys(keys: &[String]) -> CliResult<Vec<Vec<f64>>> {
    if keys.len() < 2 {
        return Err(format!(
            "{} key{} given; a curve needs at least two (--key C,C,C --key C,C,C)",
            keys.len(),
            if keys.len() == 1 { "" } else { "s" }
        )
        .into());
    }
    keys.iter()
        .enumerate()
        .map(|(i, k)| {
            k.split(',')
                .map(|c| {
                    let c = c.trim();
                    c.parse::<f64>().map_err(|_| {
                        CliError::from(format!("key {i} ({k}): '{c}' is not a number; keys are comma-separated numbers like 0.6,-0.8,0"))
                    })
                })
                .collect()
        })
        .collect()
}

/// Parses a flag's comma-separated numbers (`--times`, `--at`); whether they are finite is
/// the caller's check.
pub fn parse_numbers(flag: &str, text: &str) -> CliResult<Vec<f64>> {
    text.split(',')
        .enumerate()
        .map(|(i, c)| {
            let c = c.trim();
            c.parse::<f64>().map_err(|_| {
                CliError::from(format!("{flag} value {i} '{c}' is not a number; give comma-separated numbers like 0,0.5,2"))
            })
        })
        .collect()
}

/// Turns a clap error into one line: its message and hints joined, without the usage block.
fn one_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    // clap's indented lines are the items of the line before them ("… were not provided:"
    // then "  --space <SPACE>"): they join it as a list, the other lines join with "; "
    let mut joined = String::new();
    let mut items = 0;
    for line in text.lines() {
        let l = line.trim();
        if l.is_empty() {
            items = 0;
            continue;
        }
        if l.starts_with("Usage:") || l.starts_with("For more information") {
            continue;
        }
        let item = line.starts_with(' ') && (items > 0 || joined.ends_with(':'));
        if joined.is_empty() {
            joined.push_str(l);
        } else if l.starts_with('[') {
            // "[possible values: …]" belongs to the line before it
            joined.push(' ');
            joined.push_str(l);
        } else if item {
            joined.push_str(if items == 0 { " " } else { ", " });
            joined.push_str(l);
            items += 1;
            continue;
        } else {
            joined.push_str("; ");
            joined.push_str(l);
        }
        items = 0;
    }
    let joined = joined
        .strip_prefix("error: ")
        .unwrap_or(&joined)
        .to_string();
    format!("{joined} (see --help)")
}

/// The message of a bare `slerpscope` (or a subcommand group without its subcommand).
fn missing_subcommand() -> String {
    use clap::CommandFactory;
    let names: Vec<String> = Cli::command()
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .filter(|n| n != "help")
        .collect();
    format!(
        "no subcommand given; expected one of {} (see --help)",
        names.join(", ")
    )
}

/// Entry point of the binary.
pub fn run() -> ExitCode {
    output::check_stdout();
    #[cfg(feature = "render")]
    slerpscope::env::ensure_runtime_dir();
    signals::install();
    if let Err(e) = slerpscope::env::apply_isa_cap() {
        eprintln!("error: {e}");
        return ExitCode::from(EXIT_ERROR);
    }
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            return match e.kind() {
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                    let _ = e.print();
                    ExitCode::SUCCESS
                }
                ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
                    // a usage error like any other: one line (the help is behind --help)
                    eprintln!("error: {}", missing_subcommand());
                    ExitCode::from(EXIT_ERROR)
                }
                _ => {
                    eprintln!("error: {}", one_line(&e));
                    ExitCode::from(EXIT_ERROR)
                }
            };
        }
    };
    let result = match cli.command {
        Command::Sample(a) => sample::run_sample(&a),
        Command::Velocity(a) => sample::run_velocity(&a),
        Command::Bench(a) => bench::run_bench(&a),
        #[cfg(feature = "render")]
        Command::Render(a) => render::run_render(&a),
        #[cfg(feature = "render")]
        Command::Plot(a) => render::run_plot(&a),
        #[cfg(feature = "render")]
        Command::Figures(a) => render::run_figures(&a),
        #[cfg(feature = "render")]
        Command::Animate(a) => render::run_animate(&a),
        #[cfg(feature = "window")]
        Command::View(a) => render::run_view(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", e.to_string().replace('\n', " "));
            ExitCode::from(EXIT_ERROR)
        }
    }
}
