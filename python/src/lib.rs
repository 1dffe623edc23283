//! The extension module `slerpscope._slerpscope` of the Python package `slerpscope`: the
//! curves of the core (`sample`, `velocity`, `slerp`) and the renderer (`render`,
//! `render_png`) with numpy arrays in and out.
//!
//! Nothing here computes a curve: the core builds, samples and checks them, the renderer
//! draws them, and [`slerpscope::words::cli_words`] phrases every core error as the command
//! line prints it after `error: `, raised as `ValueError`. Every number returned has passed
//! the core's sample check (finite, on the right side of the light cone, in range). No
//! function panics on bad input; the heavy work runs with the GIL released.

use numpy::ndarray::{Array2, ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayDyn};
use numpy::{PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use slerpscope::render::{limits, picture, scene, Painter};
use slerpscope::words::{cli_words, times_words};
use slerpscope::{
    angular_velocity, check_samples, dense, fmt_num, AnyCurve, Arc, Coords, Curve, CurveRequest,
    Error, KeyTimes, Method, Metric, Point, SamplePlan, Space, TimesError, Variant,
};
use std::path::PathBuf;
use std::sync::Mutex;

/// A message as a `ValueError`.
fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// A core error in the command line's words, as a `ValueError`.
fn core_error(e: Error) -> PyErr {
    value_error(cli_words(&e))
}

/// The keys as rows of numbers: a 2-D float array, or any sequence of sequences of numbers
/// (keys of different lengths reach the core, which names the key that is wrong).
fn read_keys(obj: &Bound<'_, PyAny>) -> PyResult<Vec<Vec<f64>>> {
    if let Ok(a) = obj.cast::<PyArray2<f64>>() {
        let a = a.readonly();
        return Ok(a
            .as_array()
            .rows()
            .into_iter()
            .map(|r| r.to_vec())
            .collect());
    }
    if obj.is_instance_of::<PyString>() {
        return Err(PyTypeError::new_err(
            "keys must be a sequence of keys, each a sequence of numbers like [0.6, -0.8, 0], not a string",
        ));
    }
    let rows = obj.try_iter().map_err(|_| {
        PyTypeError::new_err(format!(
            "keys must be a sequence of keys, each a sequence of numbers like [0.6, -0.8, 0], not {}",
            type_name(obj)
        ))
    })?;
    let mut keys = Vec::new();
    for (i, row) in rows.enumerate() {
        keys.push(read_key(&row?, &format!("key {i}"))?);
    }
    Ok(keys)
}

/// One key (or quaternion): a sequence of numbers. `what` names it in errors.
fn read_key(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    let not_seq = || {
        PyTypeError::new_err(format!(
            "{what} must be a sequence of numbers like [0.6, -0.8, 0], not {}",
            type_name(obj)
        ))
    };
    if obj.is_instance_of::<PyString>() {
        return Err(not_seq());
    }
    let items = obj.try_iter().map_err(|_| not_seq())?;
    let mut out = Vec::new();
    for (j, item) in items.enumerate() {
        let item = item?;
        out.push(number(&item).ok_or_else(|| {
            let complex = is_abc(&item, "Complex");
            PyTypeError::new_err(format!(
                "{what}: coordinate {j} ({}) is {}",
                repr(&item),
                if complex {
                    "a complex number; coordinates are real (its imaginary part would be dropped)"
                } else {
                    "not a number"
                }
            ))
        })?);
    }
    Ok(out)
}

/// A real number: a Python or numpy float or integer, or any other `numbers.Real` (not a
/// string, not a bool, not a complex number, whose imaginary part `float()` would drop).
fn number(obj: &Bound<'_, PyAny>) -> Option<f64> {
    if obj.is_instance_of::<PyString>() || obj.is_instance_of::<PyBool>() {
        return None;
    }
    if obj.is_instance_of::<PyFloat>() || obj.is_instance_of::<PyInt>() || is_abc(obj, "Real") {
        return obj.extract::<f64>().ok();
    }
    None
}

/// Whether `obj` is an instance of `numbers.<name>` (numpy registers its scalar types there).
fn is_abc(obj: &Bound<'_, PyAny>, name: &str) -> bool {
    obj.py()
        .import("numbers")
        .and_then(|m| m.getattr(name))
        .and_then(|abc| obj.is_instance(&abc))
        .unwrap_or(false)
}

/// The text of a Python object for messages (its `repr`, or `?`).
fn repr(obj: &Bound<'_, PyAny>) -> String {
    obj.repr().map_or_else(|_| "?".into(), |r| r.to_string())
}

/// A count argument (`samples`): a whole number (a Python or numpy integer), as an `i64`;
/// beyond `i64` it is refused in the words of the command line's limits.
fn count_arg(obj: &Bound<'_, PyAny>, name: &str, too_large: &str) -> PyResult<i64> {
    if obj.is_instance_of::<PyBool>() || !(obj.is_instance_of::<PyInt>() || is_abc(obj, "Integral"))
    {
        return Err(PyTypeError::new_err(format!(
            "{name} must be a whole number, not {} ({})",
            type_name(obj),
            repr(obj)
        )));
    }
    match obj.extract::<i64>() {
        Ok(n) => Ok(n),
        Err(_) => {
            let negative = obj.lt(0).unwrap_or(false);
            let text = obj.str().map_or_else(|_| "?".into(), |s| s.to_string());
            Err(value_error(if negative {
                format!("--{name} {text} is negative; each segment needs at least one sample")
            } else {
                format!("--{name} {text} is too large; {too_large}")
            }))
        }
    }
}

/// An array argument of real numbers (`times`, `at`, `t`) as float64, without a copy where it
/// is one already; one line naming the argument otherwise (complex, boolean, strings, ragged
/// lists are refused; integers are taken as floats). `ndim` asks for that many dimensions.
fn real_array<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    ndim: Option<usize>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let py = obj.py();
    let np = py.import("numpy")?;
    let a = np.call_method1("asarray", (obj,)).map_err(|e| {
        let msg = e.value(py).to_string();
        value_error(format!(
            "{name} must be an array of numbers: {}",
            msg.lines().next().unwrap_or("numpy cannot read it")
        ))
    })?;
    let dtype = a.getattr("dtype")?;
    let kind: String = dtype.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        let what = dtype.str().map_or_else(|_| "?".into(), |s| s.to_string());
        return Err(value_error(format!(
            "{name} must be real numbers, not an array of {what}{}",
            if kind == "c" {
                " (the imaginary parts would be dropped)"
            } else {
                ""
            }
        )));
    }
    let a = np.call_method1("asarray", (a, "float64"))?;
    let a = a
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|_| value_error(format!("{name} cannot be read as float64")))?;
    if let Some(want) = ndim {
        if a.ndim() != want {
            let shape: Vec<String> = a.shape().iter().map(usize::to_string).collect();
            return Err(value_error(format!(
                "{name} must be a {want}-D sequence of numbers, not an array of shape ({}{})",
                shape.join(", "),
                if shape.len() == 1 { "," } else { "" }
            )));
        }
    }
    Ok(a)
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "this object".into(), |n| n.to_string())
}

/// The curve of the arguments: the core's request, its keys and its curve, validated in the
/// command line's order (names, then the number of keys, then each key, then the curve).
struct Request {
    req: CurveRequest,
    /// `samples` as given (negative counts are refused when a plan is made).
    samples: i64,
    keys: Vec<Point>,
    curve: AnyCurve,
}

// the default of `samples` in the signatures below
const _: () = assert!(CurveRequest::DEFAULT_SAMPLES == 64);

#[allow(clippy::too_many_arguments)]
fn request(
    space: &str,
    method: &str,
    variant: &str,
    keys: &Bound<'_, PyAny>,
    samples: i64,
    reparam: bool,
    normalize: bool,
    times: Option<Vec<f64>>,
) -> PyResult<Request> {
    let space: Space = space.parse().map_err(core_error)?;
    let method: Method = method.parse().map_err(core_error)?;
    let variant: Variant = variant.parse().map_err(core_error)?;
    let raw = read_keys(keys)?;
    if raw.len() < 2 {
        return Err(core_error(Error::TooFewKeys { got: raw.len() }));
    }
    let times = times.map(|t| key_times(t, raw.len())).transpose()?;
    let req = CurveRequest {
        space,
        method,
        variant,
        keys: raw,
        samples: usize::try_from(samples).unwrap_or(usize::MAX),
        reparam,
        normalize,
        times,
    };
    let keys = req.points().map_err(core_error)?;
    let curve = req.curve(&keys).map_err(core_error)?;
    Ok(Request {
        req,
        samples,
        keys,
        curve,
    })
}

/// The sampling plan: `samples` per segment, or shared by angle with `reparam`; refused
/// beyond the core's limit or the memory this machine has, before anything is allocated.
fn plan(r: &Request) -> PyResult<SamplePlan> {
    let samples = r.samples;
    if samples < 0 {
        return Err(value_error(format!(
            "--samples {samples} is negative; each segment needs at least one sample"
        )));
    }
    let plan = r.req.plan(&r.keys).map_err(core_error)?;
    check_memory(
        &format!("--samples {samples} with {} keys", r.keys.len()),
        plan.total(),
    )?;
    Ok(plan)
}

/// Bytes one returned point costs at the peak: the core's point and parameter, the array of
/// coordinates and the parameter's array.
const BYTES_PER_POINT: u64 = 32 + 8 + 32 + 8;

/// Refuses `count` points when they would not fit in the memory this machine has available
/// (the arrays are built whole; an allocation that fails would end the process).
fn check_memory(what: &str, count: usize) -> PyResult<()> {
    let need = (count as u64).saturating_mul(BYTES_PER_POINT);
    match limits::available_memory() {
        Some(avail) if need > avail => Err(value_error(format!(
            "{what}: {count} samples would need about {} of memory; {} are available",
            limits::bytes(need),
            limits::bytes(avail)
        ))),
        _ => Ok(()),
    }
}

/// The points as an `(M, dim)` array in the coordinate order of the space.
fn points_array<'py>(py: Python<'py>, space: Space, pts: Vec<Coords>) -> Bound<'py, PyArray2<f64>> {
    let (dim, len) = (space.dim(), pts.len());
    let flat: Vec<f64> = if dim == 4 {
        pts.into_flattened()
    } else {
        pts.iter()
            .flat_map(|p| p[4 - dim..].iter().copied())
            .collect()
    };
    match Array2::from_shape_vec((len, dim), flat) {
        Ok(a) => a.into_pyarray(py),
        // unreachable: the vector has exactly pts.len()·dim values
        Err(_) => PyArray2::zeros(py, (0, dim), false),
    }
}

/// `samples` (default [`CurveRequest::DEFAULT_SAMPLES`]): a whole number; beyond `i64`,
/// refused as the core refuses too many samples.
fn samples_arg(samples: Option<&Bound<'_, PyAny>>) -> PyResult<i64> {
    match samples {
        None => Ok(CurveRequest::DEFAULT_SAMPLES as i64),
        Some(s) => count_arg(
            s,
            "samples",
            &format!("at most {} samples are allowed", slerpscope::MAX_SAMPLES),
        ),
    }
}

/// `times`: a 1-D array of real numbers, or none.
fn times_arg(times: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Vec<f64>>> {
    times
        .map(|t| {
            let a = real_array(t, "times", Some(1))?;
            let v = a.readonly().as_array().iter().copied().collect();
            Ok(v)
        })
        .transpose()
}

/// `times` as the core's [`KeyTimes`], one per key.
fn key_times(times: Vec<f64>, keys: usize) -> PyResult<KeyTimes> {
    let t = KeyTimes::new(times).map_err(|e| value_error(times_words(&e)))?;
    t.check_keys(keys)
        .map_err(|e| value_error(times_words(&e)))?;
    Ok(t)
}

/// The index of the `k`-th value (C order) of an array of `shape`, as Python writes it:
/// `[3]`, `[1, 0]`; `` for a 0-d array.
fn index_text(k: usize, shape: &[usize]) -> String {
    if shape.is_empty() {
        return String::new();
    }
    let mut rest = k;
    let mut idx = vec![0; shape.len()];
    for (d, &n) in shape.iter().enumerate().rev() {
        let n = n.max(1);
        idx[d] = rest % n;
        rest /= n;
    }
    let parts: Vec<String> = idx.iter().map(usize::to_string).collect();
    format!("[{}]", parts.join(", "))
}

/// The points of `curve` at `at` (key times: the global parameters without `times`), each
/// checked to lie within the curve's key times ([`Curve::locate`]) and then as a sample.
fn eval_at(curve: &AnyCurve, at: &[f64], shape: &[usize]) -> Result<Vec<Coords>, String> {
    let what = if curve.key_times().is_some() {
        "the key times"
    } else {
        "the curve's parameters"
    };
    let mut pts = Vec::with_capacity(at.len());
    for (k, &t) in at.iter().enumerate() {
        let p = match curve.locate(t) {
            Ok((i, h)) => curve.eval_segment(i, h).map_err(|e| cli_words(&e))?,
            Err(Error::Times(TimesError::Outside { first, last, .. })) => {
                return Err(format!(
                    "at{} = {} is outside {what} [{}, {}]",
                    index_text(k, shape),
                    fmt_num(t),
                    fmt_num(first),
                    fmt_num(last)
                ))
            }
            Err(_) => {
                return Err(format!(
                    "at{} = {} is not finite",
                    index_text(k, shape),
                    fmt_num(t)
                ))
            }
        };
        check_samples(curve.space(), &[t], &[p]).map_err(|e| cli_words(&e))?;
        pts.push(p);
    }
    Ok(pts)
}

/// Sample the curve of `method` ("slerp", "squad", "bezier", "spline" or "lerp": METHODS)
/// through `keys` in `space` ("quaternion", "sphere", "split", "hyperbolic" or "lorentzian":
/// SPACES), as `slerpscope sample` does; `variant` is one of VARIANTS.
///
/// Returns `(t, points)`: `t` of shape (M,), `points` of shape (M, 4) (quaternion, split:
/// w, x, y, z) or (M, 3) (sphere, hyperbolic, lorentzian: x, y, z; in Minkowski space x is
/// timelike). Without `at`, M = (K−1)·samples + 1 at t = i + k/samples (with `reparam`, the
/// samples shared among the segments by angle).
///
/// `times` (one per key, finite, strictly increasing) gives the keys times, and `t` is
/// returned in time units, for every method: segment i runs from times[i] to times[i+1] — at
/// constant speed for "slerp" (scipy's `Slerp`); "squad" weighs its inner points by the
/// intervals so that it is C¹ in time; "spline" is the C² spline through the keys at their
/// times (scipy's `RotationSpline` on quaternions); "bezier" and "lerp" run each segment over
/// its interval. `at` (any shape) evaluates the curve at those
/// parameters instead of sampling it: global parameters in [0, K−1], or times in
/// [times[0], times[-1]] when `times` is given; `points` then has shape at.shape + (dim,), and
/// `samples`/`reparam` are not used. `normalize` projects keys onto the quadric by scaling.
///
/// Raises ValueError with the command line's one-line message for bad names, keys off the
/// quadric, pairs no curve joins, bad sample counts and any sample that is not a valid point
/// in f64 (nothing is returned then); TypeError for keys that are not sequences of numbers.
#[pyfunction]
#[pyo3(
    signature = (space, method, keys, samples=None, variant="de-moivre", reparam=false, times=None, at=None, normalize=false),
    text_signature = "(space, method, keys, samples=64, variant='de-moivre', reparam=False, times=None, at=None, normalize=False)"
)]
#[allow(clippy::too_many_arguments)]
fn sample<'py>(
    py: Python<'py>,
    space: &str,
    method: &str,
    keys: &Bound<'py, PyAny>,
    samples: Option<Bound<'py, PyAny>>,
    variant: &str,
    reparam: bool,
    times: Option<Bound<'py, PyAny>>,
    at: Option<Bound<'py, PyAny>>,
    normalize: bool,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let samples = samples_arg(samples.as_ref())?;
    let times = times_arg(times.as_ref())?;
    let req = request(
        space, method, variant, keys, samples, reparam, normalize, times,
    )?;
    let space = req.req.space;
    if let Some(at) = at {
        let at = real_array(&at, "at", None)?;
        let at = at.readonly();
        let shape = at.shape().to_vec();
        check_memory("at", at.len())?;
        let values: Vec<f64> = at.as_array().iter().copied().collect();
        let pts = py
            .detach(|| eval_at(&req.curve, &values, &shape))
            .map_err(value_error)?;
        let dim = space.dim();
        let flat: Vec<f64> = pts
            .iter()
            .flat_map(|p| p[4 - dim..].iter().copied())
            .collect();
        let mut pshape = shape.clone();
        pshape.push(dim);
        let t = ArrayD::from_shape_vec(IxDyn(&shape), values)
            .map_err(|e| value_error(e.to_string()))?;
        let p =
            ArrayD::from_shape_vec(IxDyn(&pshape), flat).map_err(|e| value_error(e.to_string()))?;
        return Ok((t.into_pyarray(py).into_any(), p.into_pyarray(py).into_any()));
    }
    let plan = plan(&req)?;
    // t in key time (the core's sampler gives it so).
    let (t, pts) = py
        .detach(|| slerpscope::sample(&req.curve, &plan))
        .map_err(core_error)?;
    Ok((
        PyArray1::from_vec(py, t).into_any(),
        points_array(py, space, pts).into_any(),
    ))
}

/// Two 1-D float arrays.
type Pair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// The approximate angular velocity V(q_i) = (d(q_i, q_{i−1}) + d(q_i, q_{i+1}))/2 of the
/// sampled curve (thesis 2.1, 3.2; one-sided at the ends), as `slerpscope velocity` prints it:
/// the step length per sample, not divided by the step in t, so piecewise slerp jumps at the
/// keys and the reparametrised curve is flat.
///
/// Returns `(t, speed)`, both of shape (M,). `metric` (METRICS) is "minkowski" (the chord in the space's
/// own norm √|⟨Δ,Δ⟩|, as the thesis; the default on split, hyperbolic and lorentzian),
/// "euclidean" (the coordinate norm; the default on quaternion and sphere, where the two
/// agree) or "intrinsic" (the geodesic angle or rapidity). The other arguments and the
/// errors are those of `sample`; `t` is in key time with `times`.
#[pyfunction]
#[pyo3(
    signature = (space, method, keys, samples=None, variant="de-moivre", reparam=false, metric=None, normalize=false, times=None),
    text_signature = "(space, method, keys, samples=64, variant='de-moivre', reparam=False, metric=None, normalize=False, times=None)"
)]
#[allow(clippy::too_many_arguments)]
fn velocity<'py>(
    py: Python<'py>,
    space: &str,
    method: &str,
    keys: &Bound<'py, PyAny>,
    samples: Option<Bound<'py, PyAny>>,
    variant: &str,
    reparam: bool,
    metric: Option<&str>,
    normalize: bool,
    times: Option<Bound<'py, PyAny>>,
) -> PyResult<Pair<'py>> {
    let samples = samples_arg(samples.as_ref())?;
    let times = times_arg(times.as_ref())?;
    let req = request(
        space, method, variant, keys, samples, reparam, normalize, times,
    )?;
    let metric: Metric = match metric {
        Some(m) => m.parse().map_err(core_error)?,
        None => Metric::default_for(req.req.space),
    };
    let plan = plan(&req)?;
    let space = req.req.space;
    let (t, v) = py
        .detach(|| {
            slerpscope::sample(&req.curve, &plan)
                .map(|(t, pts)| (t, angular_velocity(space, &pts, metric)))
        })
        .map_err(core_error)?;
    Ok((PyArray1::from_vec(py, t), PyArray1::from_vec(py, v)))
}

/// A quaternion argument of `slerp`, `[w, x, y, z]`, scaled exactly onto S³.
fn unit_quaternion(obj: &Bound<'_, PyAny>, index: usize) -> PyResult<Coords> {
    let name = if index == 0 { "q0" } else { "q1" };
    let c = read_key(obj, name)?;
    Point::normalized(Space::Quaternion, &c)
        .map(|p| p.coords())
        .map_err(|e| core_error(e.at_key(index)))
}

/// `t` is the grid k/n, k = 0..n (n ≥ 1), within rounding (numpy's `linspace(0, 1, n+1)`).
fn is_unit_grid(t: &[f64]) -> bool {
    let n = t.len().saturating_sub(1);
    n >= 1
        && t.iter().enumerate().all(|(k, &v)| {
            let want = k as f64 / n as f64;
            (v - want).abs() <= 2.0 * f64::EPSILON * want
        })
}

/// The points of the arc at every `t`: the dense eight-lane kernel for the grid k/n, the
/// closed form point by point otherwise; every point checked.
fn slerp_points(arc: &Arc, t: &[f64], shape: &[usize]) -> Result<Vec<f64>, String> {
    if let Some((k, &v)) = t.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(format!(
            "t{} = {} is not finite",
            index_text(k, shape),
            fmt_num(v)
        ));
    }
    let mut pts: Vec<Coords> = vec![[0.0; 4]; t.len()];
    if t.len() >= 2 && is_unit_grid(t) {
        dense::slerp_into::<f64>(arc, t.len() - 1, &mut pts);
    } else {
        for (p, &h) in pts.iter_mut().zip(t) {
            *p = slerpscope::eval_arc(arc, Variant::DeMoivre, h);
        }
    }
    check_samples(Space::Quaternion, t, &pts).map_err(|e| cli_words(&e))?;
    Ok(pts.into_flattened())
}

/// Spherical linear interpolation of rotations, q0 (q0⁻¹ q1)^t (thesis 2.9), along the
/// shortest arc (q1 is negated when q0·q1 < 0: the same rotation).
///
/// QUATERNIONS ARE SCALAR-FIRST: q0 and q1 are [w, x, y, z] (scipy's `Rotation.as_quat()` is
/// [x, y, z, w]; pass `q[[3, 0, 1, 2]]`). Any finite non-zero q0, q1 is scaled onto the unit
/// sphere first. `t` is a number or an array of any shape; t outside [0, 1] extrapolates along
/// the same great circle.
///
/// Returns an array of shape t.shape + (4,), [w, x, y, z] per point: t = 0 gives q0, t = 1
/// gives ±q1. A `t` that is the grid `linspace(0, 1, n + 1)` is evaluated by the dense
/// eight-lane kernels (within 1e-13 of the closed form); any other `t` point by point.
///
/// Raises ValueError for a zero or non-finite quaternion or a non-finite t (naming it).
#[pyfunction]
fn slerp<'py>(
    py: Python<'py>,
    q0: &Bound<'py, PyAny>,
    q1: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let a = unit_quaternion(q0, 0)?;
    let b = unit_quaternion(q1, 1)?;
    let t = real_array(t, "t", None)?;
    let t = t.readonly();
    let arc = Arc::new(Space::Quaternion, a, b).map_err(|e| core_error(e.at_keys(0, 1)))?;
    let mut shape = t.shape().to_vec();
    check_memory("t", t.len())?;
    let values: Vec<f64> = t.as_array().iter().copied().collect();
    let flat = py
        .detach(|| slerp_points(&arc, &values, &shape))
        .map_err(value_error)?;
    shape.push(4);
    let out =
        ArrayD::from_shape_vec(IxDyn(&shape), flat).map_err(|e| value_error(e.to_string()))?;
    Ok(out.into_pyarray(py))
}

// ---------------------------------------------------------------------------------------
// Pictures

/// One device and renderer per process, made on the first picture (a failure is kept out so
/// that a later call tries again).
static PAINTER: Mutex<Option<Painter>> = Mutex::new(None);

/// A scene argument: TOML text, or a dict (nested dicts, lists, strings, numbers, booleans)
/// written as TOML. Returns the text and whether it came from the caller (for line numbers).
fn scene_text(scene: &Bound<'_, PyAny>) -> PyResult<(String, bool)> {
    if let Ok(s) = scene.cast::<PyString>() {
        return Ok((s.to_cow()?.into_owned(), true));
    }
    if let Ok(d) = scene.cast::<PyDict>() {
        let table = toml_table(d, "", 0)?;
        let text = toml::to_string(&table)
            .map_err(|e| value_error(format!("the scene cannot be written as TOML: {e}")))?;
        return Ok((text, false));
    }
    Err(PyTypeError::new_err(format!(
        "scene must be TOML text (str) or a dict, not {}",
        type_name(scene)
    )))
}

/// How deep a scene dict may nest (a scene file is three levels deep): deeper, and in
/// particular a dict that holds itself, is refused instead of recursing without end.
const MAX_SCENE_DEPTH: usize = 32;

fn toml_table(d: &Bound<'_, PyDict>, path: &str, depth: usize) -> PyResult<toml::Table> {
    if depth > MAX_SCENE_DEPTH {
        return Err(too_deep(path));
    }
    let mut table = toml::Table::new();
    for (k, v) in d.iter() {
        let key: String = k.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "scene{}: keys must be strings, not {}",
                if path.is_empty() {
                    String::new()
                } else {
                    format!(" {path}")
                },
                type_name(&k)
            ))
        })?;
        let here = if path.is_empty() {
            key.clone()
        } else {
            format!("{path}.{key}")
        };
        if v.is_none() {
            continue; // None: the key is left out (its default)
        }
        table.insert(key, toml_value(&v, &here, depth + 1)?);
    }
    Ok(table)
}

fn too_deep(path: &str) -> PyErr {
    // the path of a dict that holds itself is the same key again and again: shown short
    let shown: String = path.chars().take(80).collect();
    value_error(format!(
        "scene {shown}{}: nested more than {MAX_SCENE_DEPTH} levels deep (a dict or list that holds itself?); a scene is three levels deep",
        if shown.len() < path.len() { "…" } else { "" }
    ))
}

fn toml_value(v: &Bound<'_, PyAny>, path: &str, depth: usize) -> PyResult<toml::Value> {
    if depth > MAX_SCENE_DEPTH {
        return Err(too_deep(path));
    }
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    // a numpy scalar or 0-d array (np.int64(8), np.bool_(True), np.float32(0.5)): its
    // Python value
    if !v.is_instance_of::<PyInt>()
        && !v.is_instance_of::<PyFloat>()
        && v.hasattr("__array__")?
        && v.getattr("ndim").and_then(|n| n.extract::<usize>()).ok() == Some(0)
    {
        if let Ok(item) = v.call_method0("item") {
            if !item.is(v) {
                return toml_value(&item, path, depth + 1);
            }
        }
    }
    if v.is_instance_of::<PyInt>() || (is_abc(v, "Integral") && !v.is_instance_of::<PyFloat>()) {
        return match v.extract::<i64>() {
            Ok(i) => Ok(toml::Value::Integer(i)),
            Err(_) => Err(value_error(format!(
                "scene {path}: the integer {} is out of TOML's range",
                v.str().map_or_else(|_| "?".into(), |s| s.to_string())
            ))),
        };
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_cow()?.into_owned()));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return Ok(toml::Value::Table(toml_table(d, path, depth)?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() || v.hasattr("__array__")? {
        let mut out = Vec::new();
        for (i, item) in v.try_iter()?.enumerate() {
            out.push(toml_value(&item?, &format!("{path}[{i}]"), depth + 1)?);
        }
        return Ok(toml::Value::Array(out));
    }
    // numpy scalars and other numbers
    if let Some(x) = number(v) {
        return Ok(toml::Value::Float(x));
    }
    Err(PyTypeError::new_err(format!(
        "scene {path}: {} cannot be written as TOML (give str, int, float, bool, list or dict)",
        type_name(v)
    )))
}

/// The picture of a scene as RGBA8 with its size.
fn paint(
    py: Python<'_>,
    scene: &Bound<'_, PyAny>,
    size: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Vec<u8>, u32, u32)> {
    let (text, given) = scene_text(scene)?;
    let mut file = scene::parse(&text).map_err(|e| value_error(format!("scene: {e}")))?;
    if let Some(size) = size {
        // any sequence of two whole numbers; its items as Python writes them in the message
        let items: Vec<Bound<'_, PyAny>> = if size.is_instance_of::<PyString>() {
            Vec::new()
        } else {
            size.try_iter()
                .and_then(|it| it.collect::<PyResult<Vec<_>>>())
                .unwrap_or_default()
        };
        let shown = if items.is_empty() {
            repr(size)
        } else {
            let parts: Vec<String> = items
                .iter()
                .map(|v| v.str().map_or_else(|_| "?".into(), |s| s.to_string()))
                .collect();
            format!("({})", parts.join(", "))
        };
        let bad = || {
            value_error(format!(
                "size {shown} is not a size; give (width, height) in positive whole pixels"
            ))
        };
        let side = |v: &Bound<'_, PyAny>| {
            if v.is_instance_of::<PyBool>()
                || !(v.is_instance_of::<PyInt>() || is_abc(v, "Integral"))
            {
                return None;
            }
            v.extract::<u32>().ok().filter(|&x| x > 0)
        };
        let [w, h] = &items[..] else {
            return Err(bad());
        };
        let w = side(w).ok_or_else(bad)?;
        let h = side(h).ok_or_else(bad)?;
        limits::picture(w, h).map_err(|e| value_error(e.message(&format!("size {w}x{h}"))))?;
        file.size = Some([w, h]);
    }
    // the GPU evaluates the curves unless the scene says otherwise, as on the command line
    file.backend = file.backend.take().or(Some(scene::Backend::Gpu));
    let result = py.detach(move || -> Result<(Vec<u8>, u32, u32), String> {
        // placed as the command line places a scene file's errors, with "scene" for its path
        let built = scene::build(&file).map_err(|e| {
            if given {
                format!("scene: {}", e.locate(&text))
            } else {
                format!("scene: {e}")
            }
        })?;
        let mut slot = PAINTER.lock().unwrap_or_else(|p| p.into_inner());
        if slot.is_none() {
            // Mesa wants a private XDG_RUNTIME_DIR; give it one before the first device
            slerpscope::env::ensure_runtime_dir();
            *slot = Some(Painter::new(
                slerpscope::env::gpu().map_err(|e| e.to_string())?,
            ));
        }
        let Some(painter) = slot.as_ref() else {
            return Err("no GPU device".into());
        };
        let (w, h) = built.size;
        painter
            .gpu
            .check_texture_size(w, h)
            .map_err(|e| e.message("size"))?;
        let px = painter.paint(&built)?;
        let (w, h) = built.output_size();
        Ok((px, w, h))
    });
    result.map_err(value_error)
}

/// Render a scene on the GPU (Vulkan, or GL; `SLERPSCOPE_GPU=vulkan|gl` picks one) as
/// `slerpscope render` does, and return the picture as an (h, w, 4) uint8 RGBA array.
///
/// `scene` is the TOML text of a scene file (every key is documented in the renderer's
/// `scene` module; see examples/*.toml) or a dict of the same shape (`None` values are left
/// out). `size=(w, h)` overrides the scene's size; a plot under the scene adds its height.
/// Curves are evaluated in the compute shader unless the scene says `backend = "cpu"`. The
/// device is made on the first call and kept for the process.
///
/// Raises ValueError with the command line's message for a scene that does not parse or
/// validate (with the line of the key for TOML text), a size beyond the limits, or a GPU
/// error; TypeError for a scene that is neither str nor dict.
#[pyfunction]
#[pyo3(signature = (scene, size=None))]
fn render<'py>(
    py: Python<'py>,
    scene: &Bound<'py, PyAny>,
    size: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let (px, w, h) = paint(py, scene, size.as_ref())?;
    let a =
        numpy::ndarray::Array3::from_shape_vec((h as usize, w as usize, 4), px).map_err(|e| {
            value_error(format!(
                "the renderer returned a picture of the wrong size: {e}"
            ))
        })?;
    Ok(a.into_pyarray(py))
}

/// Render a scene as `render` does and write it to `path` (str or os.PathLike, ending in
/// .png) as a PNG, all or nothing: on any error no file is created or changed (the picture
/// goes to a temporary file that is renamed when complete; a symbolic link is followed).
///
/// Raises ValueError as `render`, and for a path that does not end in .png or cannot be
/// written (naming it).
#[pyfunction]
#[pyo3(signature = (scene, path, size=None))]
fn render_png(
    py: Python<'_>,
    scene: &Bound<'_, PyAny>,
    path: PathBuf,
    size: Option<Bound<'_, PyAny>>,
) -> PyResult<()> {
    let png_ext = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !png_ext {
        return Err(value_error(format!(
            "the output '{}' must end in .png",
            path.display()
        )));
    }
    slerpscope::outfile::target(&path).map_err(|e| value_error(e.to_string()))?;
    let (px, w, h) = paint(py, scene, size.as_ref())?;
    py.detach(|| {
        let png = picture::png_bytes(&px, w, h)?;
        slerpscope::outfile::write_file(&path, ".tmp", |out| {
            out.write_all(&png)
                .map_err(|e| format!("cannot write '{}': {e}", path.display()))
        })
    })
    .map_err(value_error)
}

/// The extension module.
#[pymodule]
fn _slerpscope(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // SLERPSCOPE_ISA caps the dense kernels as for the command line (a bad value fails the
    // import with the command line's line)
    slerpscope::env::apply_isa_cap().map_err(|e| value_error(e.to_string()))?;
    m.add_function(wrap_pyfunction!(sample, m)?)?;
    m.add_function(wrap_pyfunction!(velocity, m)?)?;
    m.add_function(wrap_pyfunction!(slerp, m)?)?;
    m.add_function(wrap_pyfunction!(render, m)?)?;
    m.add_function(wrap_pyfunction!(render_png, m)?)?;
    m.add("MAX_SAMPLES", slerpscope::MAX_SAMPLES)?;
    // the names every function takes, from the core's own lists (the stubs and the docs are
    // tested against them)
    m.add("SPACES", Space::ALL.map(Space::name).to_vec())?;
    m.add("METHODS", Method::ALL.map(Method::name).to_vec())?;
    m.add("VARIANTS", Variant::ALL.map(Variant::name).to_vec())?;
    m.add("METRICS", Metric::ALL.map(Metric::name).to_vec())?;
    Ok(())
}
