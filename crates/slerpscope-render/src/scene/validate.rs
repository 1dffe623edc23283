//! Every number and count of a scene checked before anything is built.

use super::error::{SceneError, SceneErrorKind};
use super::spec::SceneFile;
use glam::DVec3;

/// `key: msg`.
pub(crate) fn bad(key: &str, msg: impl std::fmt::Display) -> SceneError {
    SceneError::invalid(key, msg)
}

/// Largest magnitude of a coordinate in a scene (positions, camera, directions): beyond it
/// the renderer's f32 arithmetic cannot place anything.
pub const MAX_COORD: f64 = 1e6;

/// An `f32` of the scene as messages print it: its shortest form (`0.3`, not the `f64`
/// digits of its binary value).
pub(crate) fn fmt32(x: f32) -> String {
    slerpscope_core::fmt_num(wide(x))
}

/// An `f32` as the `f64` of its shortest decimal form (for checks and messages).
pub(crate) fn wide(x: f32) -> f64 {
    x.to_string().parse::<f64>().unwrap_or(x as f64)
}

pub(crate) fn fmt3(v: &[f64; 3]) -> String {
    format!(
        "[{}, {}, {}]",
        slerpscope_core::fmt_num(v[0]),
        slerpscope_core::fmt_num(v[1]),
        slerpscope_core::fmt_num(v[2])
    )
}

/// A position or direction of the scene: finite, within ±[`MAX_COORD`] (a direction must
/// also be non-zero).
fn check_vec(key: &str, v: &[f64; 3], direction: bool) -> Result<(), SceneError> {
    if v.iter().any(|x| !x.is_finite() || x.abs() > MAX_COORD) {
        return Err(SceneError::range(
            key,
            fmt3(v),
            format!(
                "finite coordinates within ±{}",
                slerpscope_core::fmt_num(MAX_COORD)
            ),
        ));
    }
    if direction && DVec3::from(*v).length() < 1e-12 {
        return Err(bad(
            key,
            format!("must be a non-zero direction; {} has length 0", fmt3(v)),
        ));
    }
    Ok(())
}

/// A positive finite length at most `max`.
fn check_len(key: &str, v: Option<f64>, max: f64) -> Result<(), SceneError> {
    match v {
        Some(x) if !(x > 0.0 && x <= max) => Err(SceneError::range(
            key,
            slerpscope_core::fmt_num(x),
            format!(
                "a number above 0 and at most {}",
                slerpscope_core::fmt_num(max)
            ),
        )),
        _ => Ok(()),
    }
}

/// Whether `c` can stand in a picture's text: not a control character (but tab, line feed
/// and carriage return) and not U+FFFE or U+FFFF — exactly the characters XML 1.0 allows, so
/// that an SVG of the scene stays a well-formed XML file.
#[must_use]
pub fn text_char_allowed(c: char) -> bool {
    matches!(c, '\t' | '\n' | '\r') || !(c.is_control() || c == '\u{fffe}' || c == '\u{ffff}')
}

/// A text of the scene (a title or a label): at most [`crate::limits::MAX_TEXT_CHARS`]
/// characters, each one a picture can show ([`text_char_allowed`]).
fn check_text(key: &str, text: Option<&str>) -> Result<(), SceneError> {
    use crate::limits::MAX_TEXT_CHARS;
    let Some(text) = text else { return Ok(()) };
    let n = text.chars().count();
    if n > MAX_TEXT_CHARS {
        return Err(bad(
            key,
            format!("a text of {n} characters is too long; at most {MAX_TEXT_CHARS}"),
        ));
    }
    if let Some((i, c)) = text
        .chars()
        .enumerate()
        .find(|&(_, c)| !text_char_allowed(c))
    {
        return Err(bad(
            key,
            format!(
                "character {i} is U+{:04X}, a control character; a text may hold any character but control characters (tab and line breaks aside) and U+FFFE, U+FFFF",
                c as u32
            ),
        ));
    }
    Ok(())
}

/// Checks every number and every count of a scene before anything is built: non-finite or
/// out-of-range values, and scenes too large to build (see [`crate::limits`]).
///
/// # Errors
/// One line naming the key (`curve[2].radius: …`), the value and what was expected.
pub fn validate(file: &SceneFile) -> Result<(), SceneError> {
    use crate::limits::{self, MAX_CURVES, MAX_KEYS, MAX_OBJECTS, MAX_POLYLINES};
    check_text("title", file.title.as_deref())?;
    let labels = (file.curve.iter().map(|c| ("curve", &c.label)))
        .chain(file.polyline.iter().map(|p| ("polyline", &p.label)));
    let mut count = std::collections::HashMap::new();
    for (table, label) in labels
        .chain(file.point.iter().map(|p| ("point", &p.label)))
        .chain(file.arrow.iter().map(|a| ("arrow", &a.label)))
    {
        let i = count.entry(table).or_insert(0usize);
        check_text(&format!("{table}[{i}].label"), label.as_deref())?;
        *i += 1;
    }
    if let Some(p) = &file.plot {
        check_text("plot.title", p.title.as_deref())?;
    }
    if let Some([w, h]) = file.size {
        limits::picture(w, h)
            .map_err(|e| SceneError::limit("size", format!("size = [{w}, {h}]"), e))?;
    }
    if let Some(c) = &file.camera {
        for (k, v, dir) in [
            ("eye", &c.eye, false),
            ("target", &c.target, false),
            ("up", &c.up, true),
            ("direction", &c.direction, true),
        ] {
            if let Some(v) = v {
                check_vec(&format!("camera.{k}"), v, dir)?;
            }
        }
        if let Some(f) = c.fov {
            if !(1.0..=170.0).contains(&f) {
                return Err(bad(
                    "camera.fov",
                    format!("{} degrees is not possible; expected 1 to 170", fmt32(f)),
                ));
            }
        }
        check_len("camera.height", c.height.map(wide), MAX_COORD)?;
    }
    for (i, s) in file.surface.iter().enumerate() {
        let key = |k: &str| format!("surface[{i}].{k}");
        if let Some(o) = s.opacity {
            if !(0.0..=1.0).contains(&o) {
                return Err(SceneError::range(key("opacity"), fmt32(o), "0 to 1"));
            }
        }
        check_len(&key("height"), s.height, MAX_COORD)?;
        for (k, v, dir) in [
            ("center", &s.center, false),
            ("u", &s.u, true),
            ("v", &s.v, true),
        ] {
            if let Some(v) = v {
                check_vec(&key(k), v, dir)?;
            }
        }
        check_len(&key("half"), s.half, MAX_COORD)?;
        check_len(&key("step"), s.step, MAX_COORD)?;
        let (half, step) = (s.half.unwrap_or(1.5), s.step.unwrap_or(0.5));
        if half / step > 10_000.0 {
            return Err(bad(
                &key("step"),
                format!(
                    "{} makes {} grid lines across a plane of half-width {}; at most 20000",
                    slerpscope_core::fmt_num(step),
                    slerpscope_core::fmt_num((2.0 * half / step).ceil()),
                    slerpscope_core::fmt_num(half)
                ),
            ));
        }
    }
    if file.curve.len() > MAX_CURVES {
        return Err(bad(
            "curve",
            format!(
                "{} curves are too many; at most {MAX_CURVES}",
                file.curve.len()
            ),
        ));
    }
    if file.polyline.len() > MAX_POLYLINES {
        return Err(bad(
            "polyline",
            format!(
                "{} polylines are too many; at most {MAX_POLYLINES}",
                file.polyline.len()
            ),
        ));
    }
    let mut samples: u64 = 0;
    let mut objects: u64 = (file.point.len() + file.arrow.len()) as u64;
    for (ci, c) in file.curve.iter().enumerate() {
        let key = |k: &str| format!("curve[{ci}].{k}");
        if c.keys.len() > MAX_KEYS {
            return Err(bad(
                &key("keys"),
                format!("{} keys are too many; at most {MAX_KEYS}", c.keys.len()),
            ));
        }
        for (k, v) in [
            ("radius", c.radius.map(wide)),
            ("key_radius", c.key_radius.map(wide)),
        ] {
            check_len(&key(k), v, MAX_COORD)?;
        }
        if let Some(r) = &c.reference {
            check_vec(&key("reference"), r, true)?;
        }
        if let Some(u) = c.upto {
            if u.is_nan() {
                return Err(bad(
                    &key("upto"),
                    "NaN is not a parameter; expected a number t (the curve is drawn up to t)",
                ));
            }
        }
        let n = c.samples() as u64;
        let segments = c.keys.len().saturating_sub(1).max(1) as u64;
        let total = n.saturating_mul(segments).saturating_add(1);
        limits::samples(total).map_err(|e| {
            SceneError::limit(
                key("samples"),
                format!("samples = {n} with {} keys", c.keys.len()),
                e,
            )
        })?;
        samples = samples.saturating_add(total);
        if c.show_keys.unwrap_or(true) {
            objects += c.keys.len() as u64;
        }
        if c.show_samples.unwrap_or(false) {
            objects = objects.saturating_add(total);
        }
    }
    for (i, p) in file.polyline.iter().enumerate() {
        let key = |k: &str| format!("polyline[{i}].{k}");
        for (j, x) in p.points.iter().enumerate() {
            check_vec(&format!("polyline[{i}].points[{j}]"), x, false)?;
        }
        check_len(&key("radius"), p.radius.map(wide), MAX_COORD)?;
        samples = samples.saturating_add(p.points.len() as u64);
    }
    limits::samples(samples).map_err(|e| {
        SceneError::whole(SceneErrorKind::Limit {
            subject: Some("the curves and polylines of the scene together".into()),
            error: e,
        })
    })?;
    if objects > MAX_OBJECTS {
        return Err(SceneError::whole(SceneErrorKind::Invalid(format!(
            "the scene draws {objects} balls and arrows (points, arrows, keys and samples shown); at most {MAX_OBJECTS}"
        ))));
    }
    for (i, p) in file.point.iter().enumerate() {
        check_vec(&format!("point[{i}].at"), &p.at, false)?;
        check_len(&format!("point[{i}].radius"), p.radius.map(wide), MAX_COORD)?;
    }
    for (i, a) in file.arrow.iter().enumerate() {
        check_vec(&format!("arrow[{i}].from"), &a.from, false)?;
        check_vec(&format!("arrow[{i}].to"), &a.to, false)?;
        check_len(&format!("arrow[{i}].radius"), a.radius.map(wide), MAX_COORD)?;
    }
    if let Some(m) = &file.model {
        if let Some(at) = &m.at {
            if at.len() > 1000 {
                return Err(bad(
                    "model.at",
                    format!("{} copies are too many; at most 1000", at.len()),
                ));
            }
            if let Some((j, t)) = at.iter().enumerate().find(|(_, t)| !t.is_finite()) {
                return Err(bad(
                    &format!("model.at[{j}]"),
                    format!(
                        "{} is not a parameter; expected a finite t",
                        slerpscope_core::fmt_num(*t)
                    ),
                ));
            }
        }
        check_len("model.scale", m.scale, MAX_COORD)?;
        if let Some(p) = &m.position {
            check_vec("model.position", p, false)?;
        }
    }
    for (i, l) in file.light.iter().enumerate() {
        check_vec(&format!("light[{i}].direction"), &l.direction, true)?;
        if let Some(x) = l.intensity {
            if !(0.0..=100.0).contains(&x) {
                return Err(SceneError::range(
                    format!("light[{i}].intensity"),
                    fmt32(x),
                    "0 to 100",
                ));
            }
        }
    }
    if let Some(p) = &file.plot {
        if let Some(frac) = p.height {
            if !(0.1..=2.0).contains(&frac) {
                return Err(SceneError::range(
                    "plot.height",
                    fmt32(frac),
                    "0.1 to 2 (a fraction of the picture's height)",
                ));
            }
        }
        if let Some([w, h]) = file.size {
            let ph = ((h as f32 * p.height.unwrap_or(0.45)) as u32).max(64);
            limits::picture(w, h.saturating_add(ph)).map_err(|e| {
                SceneError::limit("plot.height", format!("size = [{w}, {h}] with its plot"), e)
            })?;
        }
    }
    if let Some(ax) = &file.axes {
        check_len("axes.length", ax.length, MAX_COORD)?;
    }
    Ok(())
}
