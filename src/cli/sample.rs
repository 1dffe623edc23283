//! `slerpscope sample` and `slerpscope velocity`.

use super::output::{write_atomically, Destination};
use super::{one_of, CliError, CliResult, CurveArgs};
use clap::Args;
use slerpscope::sample_chunked;
use slerpscope::{Coords, Curve, Metric};
use std::io::Write;
use std::path::PathBuf;

pub const SAMPLE_EXAMPLES: &str = "Examples:
  # a quarter great circle on S², 4 samples: t,x,y,z
  slerpscope sample --space sphere --method slerp \\
      --key 1,0,0 --key 0,1,0 --samples 4
  # MSlerp on the hyperbolic sphere H₀² (x timelike, −x²+y²+z² = −1)
  slerpscope sample --space hyperbolic --method slerp --key 1,0,0 \\
      --key 1.5430806348152437,1.1752011936438014,0
  # squad through three rotations, as JSON, into a file
  slerpscope sample --space quaternion --method squad --key 1,0,0,0 \\
      --key 0.7071067811865476,0.7071067811865476,0,0 \\
      --key 0.5,0.5,0.5,0.5 --format json --output squad.json
  # the chapter-4 projection method on the de Sitter sphere
  slerpscope sample --space lorentzian --method bezier --normalize \\
      --key 0,1,0 --key 0.5,0.6,1 --key -0.3,-0.2,1.1 --key 0.2,-1,0.2
  # the C² spline at uneven key times, evaluated at two times
  slerpscope sample --space quaternion --method spline --key 1,0,0,0 \\
      --key 0,1,0,0 --key 0.5,0.5,0.5,0.5 --times 0,1,3 --at 2.5,0.5";

pub const VELOCITY_EXAMPLES: &str = "Examples:
  # piecewise slerp through four keys: the velocity jumps at the keys
  # (Fig. 2.6b)
  slerpscope velocity --space sphere --method slerp --key 1,0,0 \\
      --key 0,1,0 --key 0,0.6,0.8 --key -0.6,0,0.8
  # reparametrised: constant velocity (Fig. 2.7b)
  slerpscope velocity --space sphere --method slerp --reparam \\
      --key 1,0,0 --key 0,1,0 --key 0,0.6,0.8 --key -0.6,0,0.8
  # MSlerp on H₀²: constant steps in the Lorentz norm (the default there,
  # Teorem 3.1.5) ...
  slerpscope velocity --space hyperbolic --method slerp --key 1,0,0 \\
      --key 3.7621956910836314,3.626860407847019,0 --samples 8
  # ... and the Euclidean coordinate norm of the same samples
  slerpscope velocity --space hyperbolic --method slerp \\
      --metric euclidean --key 1,0,0 \\
      --key 3.7621956910836314,3.626860407847019,0 --samples 8
  # rapidity between samples on H₀²
  slerpscope velocity --space hyperbolic --method squad \\
      --metric intrinsic --normalize \\
      --key 1,0,0 --key 1.5,1.1,0.2 --key 2,0,1.7";

#[derive(Args, Debug)]
#[command(mut_arg("space", |a| a.required(true)), mut_arg("method", |a| a.required(true)))]
pub struct SampleArgs {
    #[command(flatten)]
    pub curve: CurveArgs,
    /// Evaluate on the CPU (f64) or in the WGSL compute shader (f32, within 2e-6 of the CPU; the variant does not apply there)
    #[arg(long, value_name = "BACKEND", default_value = "cpu", value_parser = ["cpu", "gpu"])]
    pub backend: String,
    /// Output format: CSV with a header `t,w,x,y,z` / `t,x,y,z`, or one JSON object
    #[arg(long, value_name = "FORMAT", default_value = "csv", value_parser = ["csv", "json"])]
    pub format: String,
    /// Write to FILE (atomically: a failed run leaves no file and never clobbers one) instead of standard output
    #[arg(long, short = 'o', value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Evaluate at these key times (any order, each within [T0, T_{K−1}]; 0..K−1 without --times) instead of N per segment
    #[arg(long, value_name = "T,T,…", allow_hyphen_values = true)]
    pub at: Option<String>,
}

#[derive(Args, Debug)]
#[command(mut_arg("space", |a| a.required(true)), mut_arg("method", |a| a.required(true)))]
pub struct VelocityArgs {
    #[command(flatten)]
    pub curve: CurveArgs,
    /// Evaluate the samples on the CPU (f64) or in the WGSL compute shader (f32)
    #[arg(long, value_name = "BACKEND", default_value = "cpu", value_parser = ["cpu", "gpu"])]
    pub backend: String,
    /// Distance between consecutive samples: the chord in the space's own norm √|⟨Δ,Δ⟩| (minkowski: the split/Lorentz norm, the thesis's and the default on split, hyperbolic, lorentzian), the Euclidean coordinate norm (euclidean: the default on quaternion, sphere, where the two agree), or the geodesic angle/rapidity (intrinsic)
    #[arg(long, value_name = "METRIC", value_parser = one_of::<Metric>())]
    pub metric: Option<Metric>,
    /// Output format: CSV `t,speed` or one JSON object
    #[arg(long, value_name = "FORMAT", default_value = "csv", value_parser = ["csv", "json"])]
    pub format: String,
    /// Write to FILE (atomically) instead of standard output
    #[arg(long, short = 'o', value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// Shortest round-trip text of a finite f64.
pub fn num(buf: &mut ryu::Buffer, v: f64) -> &str {
    if v.is_finite() {
        buf.format_finite(v)
    } else {
        "null"
    }
}

/// A consumer of chunks of samples.
type Sink<'a> = dyn FnMut(&[f64], &[Coords]) -> Result<(), slerpscope::Error> + 'a;

/// Samples of a request in chunks of `(t, points)`, from the CPU (f64) or the GPU (f32
/// values widened to f64, which round-trip when printed as f32).
fn for_each_chunk(
    req: &super::Sampled,
    backend: &str,
    mut sink: impl FnMut(&[f64], &[Coords]) -> Result<(), slerpscope::Error>,
) -> CliResult {
    if backend == "cpu" {
        return sample_chunked(&req.curve, &req.plan, CHUNK, sink).map_err(CliError::Sample);
    }
    gpu_chunks(req, &mut sink)
}

#[cfg(feature = "render")]
fn gpu_chunks(req: &super::Sampled, sink: &mut Sink) -> CliResult {
    use slerpscope::render::eval::{EvalCurve, Evaluator};
    let gpu = slerpscope::env::gpu()?;
    let ev = Evaluator::new(&gpu);
    let curve = EvalCurve {
        curve: &req.curve,
        plan: &req.plan,
        reference: glam::DVec3::Z,
        stereographic: false,
        color: [1.0; 4],
    };
    let mut ts = req.plan.times(&req.curve);
    let mut bad = None;
    ev.coords_chunked(&gpu, &[curve], |_, data| {
        let t: Vec<f64> = ts.by_ref().take(data.len()).collect();
        let pts: Vec<Coords> = data.iter().map(|q| q.map(f64::from)).collect();
        if bad.is_none() {
            if let Some(i) = pts.iter().position(|p| p.iter().any(|v| !v.is_finite())) {
                bad = Some(t[i]);
            }
        }
        if let Some(t) = bad {
            return Err(CliError::from(format!(
                "the GPU produced a non-finite sample at t = {}; use --backend cpu for these keys",
                slerpscope::fmt_num(t)
            )));
        }
        sink(&t, &pts).map_err(CliError::Sample)
    })
}

#[cfg(not(feature = "render"))]
fn gpu_chunks(_req: &super::Sampled, _sink: &mut Sink) -> CliResult {
    Err("--backend gpu needs slerpscope built with the render feature".into())
}

fn io_err(e: std::io::Error) -> String {
    format!("cannot write the output: {e}")
}

fn io_e(e: std::io::Error) -> slerpscope::Error {
    slerpscope::Error::Sink(io_err(e))
}

/// One sample: a CSV row `t,c,c,c` or a JSON object `{"t":…,"point":[…]}`.
fn write_sample(
    w: &mut dyn Write,
    buf: &mut ryu::Buffer,
    json: bool,
    first: bool,
    t: f64,
    c: &[f64],
) -> std::io::Result<()> {
    if json {
        if !first {
            w.write_all(b",")?;
        }
        write!(w, "{{\"t\":{},\"point\":[", num(buf, t))?;
        for (j, v) in c.iter().enumerate() {
            if j > 0 {
                w.write_all(b",")?;
            }
            w.write_all(num(buf, *v).as_bytes())?;
        }
        w.write_all(b"]}")
    } else {
        w.write_all(num(buf, t).as_bytes())?;
        for v in c {
            w.write_all(b",")?;
            w.write_all(num(buf, *v).as_bytes())?;
        }
        w.write_all(b"\n")
    }
}

/// One sample of f32 values (GPU): the coordinates in their shortest f32 form.
fn write_sample32(
    w: &mut dyn Write,
    json: bool,
    first: bool,
    t: f64,
    c: &[f64],
) -> std::io::Result<()> {
    let mut b64 = ryu::Buffer::new();
    let mut b32 = ryu::Buffer::new();
    if json {
        if !first {
            w.write_all(b",")?;
        }
        write!(w, "{{\"t\":{},\"point\":[", num(&mut b64, t))?;
        for (j, v) in c.iter().enumerate() {
            if j > 0 {
                w.write_all(b",")?;
            }
            w.write_all(b32.format_finite(*v as f32).as_bytes())?;
        }
        w.write_all(b"]}")
    } else {
        w.write_all(num(&mut b64, t).as_bytes())?;
        for v in c {
            w.write_all(b",")?;
            w.write_all(b32.format_finite(*v as f32).as_bytes())?;
        }
        w.write_all(b"\n")
    }
}

/// One velocity row: CSV `t,speed` or JSON `{"t":…,"speed":…}`.
fn write_speed(
    w: &mut dyn Write,
    buf: &mut ryu::Buffer,
    json: bool,
    first: bool,
    t: f64,
    v: f64,
) -> std::io::Result<()> {
    if json {
        if !first {
            w.write_all(b",")?;
        }
        write!(w, "{{\"t\":{},", num(buf, t))?;
        write!(w, "\"speed\":{}}}", num(buf, v))
    } else {
        write!(w, "{},", num(buf, t))?;
        writeln!(w, "{}", num(buf, v))
    }
}

/// Samples streamed per call to the writer.
const CHUNK: usize = 1 << 16;

/// The points of the curve at `--at`'s times, in the command line's words.
fn points_at(req: &super::Sampled, at: &[f64], backend: &str) -> CliResult<Vec<Coords>> {
    if backend == "gpu" {
        return Err("--at evaluates on the CPU; drop --backend gpu".into());
    }
    for &t in at {
        // The time at fault named as the flag's value.
        if let Err(e) = req.curve.locate(t) {
            return Err(
                format!("--at {}: {}", slerpscope::fmt_num(t), super::cli_words(&e)).into(),
            );
        }
    }
    slerpscope::sample_at(&req.curve, at).map_err(CliError::Sample)
}

pub fn run_sample(a: &SampleArgs) -> CliResult {
    let req = a.curve.build()?;
    let at = match &a.at {
        Some(text) => {
            let at = super::parse_numbers("--at", text)?;
            Some((points_at(&req, &at, &a.backend)?, at))
        }
        None => None,
    };
    let dim = req.space.dim();
    let json = a.format == "json";
    let dest = Destination::from_option(a.output.as_deref());
    write_atomically(&dest, |w| {
        let mut buf = ryu::Buffer::new();
        if json {
            write!(
                w,
                "{{\"space\":\"{}\",\"method\":\"{}\",\"variant\":\"{}\",\"reparam\":{},\"samples\":[",
                req.space, req.method, req.variant, req.reparam
            )
            .map_err(io_err)?;
        } else {
            let names = req.space.coordinate_names().join(",");
            writeln!(w, "t,{names}").map_err(io_err)?;
        }
        let mut first = true;
        let single = a.backend == "gpu";
        if let Some((pts, ts)) = &at {
            for (t, p) in ts.iter().zip(pts) {
                write_sample(w, &mut buf, json, first, *t, &p[4 - dim..]).map_err(io_err)?;
                first = false;
            }
            if json {
                w.write_all(b"]}\n").map_err(io_err)?;
            }
            return Ok(());
        }
        for_each_chunk(&req, &a.backend, |ts, pts| {
            for (t, p) in ts.iter().zip(pts) {
                let c = &p[4 - dim..];
                if single {
                    write_sample32(w, json, first, *t, c).map_err(io_e)?;
                } else {
                    write_sample(w, &mut buf, json, first, *t, c).map_err(io_e)?;
                }
                first = false;
            }
            Ok(())
        })?;
        if json {
            w.write_all(b"]}\n").map_err(io_err)?;
        }
        Ok(())
    })
}

/// `--metric`, or the thesis's metric of `space` when it is not given.
pub fn metric_flag(flag: Option<Metric>, space: slerpscope::Space) -> Metric {
    flag.unwrap_or_else(|| Metric::default_for(space))
}

pub fn run_velocity(a: &VelocityArgs) -> CliResult {
    let req = a.curve.build()?;
    let metric = metric_flag(a.metric, req.space);
    let json = a.format == "json";
    let dest = Destination::from_option(a.output.as_deref());
    let space = req.space;
    write_atomically(&dest, |w| {
        let mut buf = ryu::Buffer::new();
        if json {
            write!(
                w,
                "{{\"space\":\"{}\",\"method\":\"{}\",\"variant\":\"{}\",\"reparam\":{},\"metric\":\"{}\",\"velocity\":[",
                req.space, req.method, req.variant, req.reparam, metric
            )
            .map_err(io_err)?;
        } else {
            writeln!(w, "t,speed").map_err(io_err)?;
        }
        // Streaming V(q_i) = (d_{i−1} + d_i)/2, one-sided at the ends.
        let mut rows = 0usize;
        let mut prev: Option<(f64, Coords)> = None;
        let mut prev_d: Option<f64> = None;
        for_each_chunk(&req, &a.backend, |ts, pts| {
            for (t, p) in ts.iter().zip(pts) {
                if let Some((tp, pp)) = prev {
                    let d = metric.distance(space, &pp, p);
                    let v = prev_d.map_or(d, |dp| 0.5 * (dp + d));
                    write_speed(w, &mut buf, json, rows == 0, tp, v).map_err(io_e)?;
                    rows += 1;
                    prev_d = Some(d);
                }
                prev = Some((*t, *p));
            }
            Ok(())
        })?;
        if let Some((t, _)) = prev {
            write_speed(w, &mut buf, json, rows == 0, t, prev_d.unwrap_or(0.0)).map_err(io_err)?;
        }
        if json {
            w.write_all(b"]}\n").map_err(io_err)?;
        }
        Ok(())
    })
}
