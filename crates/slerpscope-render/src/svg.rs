//! Vector figures: a built scene as an SVG document, drawn on the CPU from the [`Built`]
//! scene and its [`Camera`] (no device).
//!
//! Points are projected with [`Camera::project`], the matrix the GPU draws with, so the SVG
//! and the PNG of a scene agree in silhouette and curve positions. The surfaces are drawn
//! from their analytic shapes ([`SurfaceShape`]): the outline as one filled path (the sphere
//! from its circle of contact with the cone of sight, the other patches as the union of a
//! coarse parametric grid: strips of quads wound the same way on screen, filled non-zero),
//! their grid lines, and every curve split at the points
//! where it passes behind a surface. Whether a point is hidden is decided exactly
//! ([`hidden`]: the segment from the point to the eye is intersected with each quadric and
//! the intersections kept inside the drawn patch). Hidden parts are drawn first, dashed and
//! faint, under the translucent surfaces; visible parts over them. Keys (small balls) are
//! circles, other meshes (arrows, boxes) and models are flat-shaded triangles in depth
//! order (the painter's algorithm), labels, the legend and the title are `<text>`.

use crate::camera::Camera;
use crate::color::Color;
use crate::draw::{CurveSource, SurfaceShape};
use crate::mesh::{Mesh, MERIDIANS};
use crate::plot::PlotError;
use crate::scene::Built;
use glam::{DVec3, Vec3};
use std::fmt::Write;

/// Why a scene was not drawn as SVG.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SvgError {
    /// A curve of the scene is to be evaluated on the GPU; an SVG is drawn from CPU samples.
    #[error("curve {index} is evaluated on the GPU; an SVG is drawn from curves sampled on the CPU (backend = \"cpu\")")]
    GpuCurve { index: usize },
    /// The plot under the picture could not be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
}

impl From<SvgError> for String {
    fn from(e: SvgError) -> String {
        e.to_string()
    }
}

/// Linear RGB (the draw list's vertex and curve colours) to sRGB.
fn srgb(c: [f32; 4]) -> Color {
    let f = |v: f32| {
        let v = v.clamp(0.0, 1.0);
        if v <= 0.003_130_8 {
            12.92 * v
        } else {
            1.055 * v.powf(1.0 / 2.4) - 0.055
        }
    };
    Color::rgb(f(c[0]), f(c[1]), f(c[2]))
}

/// Linear RGB to 8-bit sRGB hex.
fn hex_linear(c: [f32; 4]) -> String {
    hex(srgb(c))
}

/// An sRGB colour as hex.
fn hex(c: Color) -> String {
    let [r, g, b, _] = c.to_u8();
    format!("#{r:02x}{g:02x}{b:02x}")
}

fn mix(a: Color, b: Color, t: f32) -> Color {
    Color::rgb(
        a.r + (b.r - a.r) * t,
        a.g + (b.g - a.g) * t,
        a.b + (b.b - a.b) * t,
    )
    .with_alpha(a.a)
}

/// Text as XML character data or an attribute value: the five markup characters escaped, and
/// any character XML 1.0 does not allow (scenes refuse them: [`crate::scene::text_char_allowed`])
/// replaced by U+FFFD, so that the file is well-formed whatever reaches it.
fn esc(s: &str) -> String {
    let s: String = s
        .chars()
        .map(|c| {
            if crate::scene::text_char_allowed(c) {
                c
            } else {
                '\u{fffd}'
            }
        })
        .collect();
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Whether `p` is hidden from the camera by one of `shapes`: the segment from `p` to the eye
/// (perspective), or the ray from `p` towards the viewer (orthographic), meets a shape's
/// drawn patch at a parameter beyond a tolerance of 10⁻⁶ of the scene's scale (so that a
/// point on a surface does not hide itself).
#[must_use]
pub fn hidden(shapes: &[SurfaceShape], camera: &Camera, p: DVec3) -> bool {
    let d = (camera.eye - camera.target).length().max(1e-9);
    let v = if camera.is_orthographic() {
        (camera.eye - camera.target) / d * (20.0 * d + 20.0)
    } else {
        camera.eye - p
    };
    let len = v.length();
    if len == 0.0 {
        return false;
    }
    let eps = 1e-6 * (1.0 + p.length()) / len;
    shapes.iter().any(|s| crosses(s, p, v, eps))
}

/// Whether `p + t v` meets the patch of `s` for some `t` in `(eps, 1)`.
fn crosses(s: &SurfaceShape, p: DVec3, v: DVec3, eps: f64) -> bool {
    let in_range = |t: f64| t > eps && t < 1.0;
    if let SurfaceShape::Plane {
        center,
        u,
        v: w,
        half,
        ..
    } = *s
    {
        let n = u.cross(w);
        let den = v.dot(n);
        if den == 0.0 {
            return false;
        }
        let t = (center - p).dot(n) / den;
        if !in_range(t) {
            return false;
        }
        let (a, b) = plane_coords(p + v * t - center, u, w);
        return a.abs() <= half && b.abs() <= half;
    }
    // Q(x) = s₀x² + y² + z² − k restricted to the patch
    let (s0, k) = match s {
        SurfaceShape::Sphere => (1.0, 1.0),
        SurfaceShape::Hyperbolic { .. } => (-1.0, -1.0),
        SurfaceShape::Lorentzian { .. } => (-1.0, 1.0),
        SurfaceShape::LightCone { .. } => (-1.0, 0.0),
        SurfaceShape::Plane { .. } => unreachable!(),
    };
    let form = |a: DVec3, b: DVec3| s0 * a.x * b.x + a.y * b.y + a.z * b.z;
    let qa = form(v, v);
    let qb = 2.0 * form(p, v);
    let qc = form(p, p) - k;
    let mut roots = [f64::NAN; 2];
    if qa.abs() < 1e-14 * v.length_squared() {
        if qb != 0.0 {
            roots[0] = -qc / qb;
        }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            return false;
        }
        // the stable pair of roots
        let q = -0.5 * (qb + qb.signum() * disc.sqrt());
        if q != 0.0 {
            roots = [q / qa, qc / q];
        } else {
            roots = [0.0, 0.0];
        }
    }
    roots.iter().any(|&t| {
        in_range(t) && {
            let x = (p + v * t).x;
            match *s {
                SurfaceShape::Sphere => true,
                SurfaceShape::Hyperbolic { height, lower } => {
                    (x > 0.0 || lower) && x.abs() <= height
                }
                SurfaceShape::Lorentzian { height } | SurfaceShape::LightCone { height } => {
                    x.abs() <= height
                }
                SurfaceShape::Plane { .. } => false,
            }
        }
    })
}

/// The coordinates `(a, b)` of `d = a u + b v` (u, v independent).
fn plane_coords(d: DVec3, u: DVec3, v: DVec3) -> (f64, f64) {
    let (uu, uv, vv) = (u.dot(u), u.dot(v), v.dot(v));
    let (du, dv) = (d.dot(u), d.dot(v));
    let det = uu * vv - uv * uv;
    ((du * vv - dv * uv) / det, (dv * uu - du * uv) / det)
}

/// The point of a shape's patch at parameters `(a, b) ∈ [0,1]²` (the meshes' own
/// parametrisations, `mesh.rs`), for `sheet` 0 or 1 (the lower sheet, the lower nappe).
fn shape_point(s: &SurfaceShape, sheet: usize, a: f64, b: f64) -> DVec3 {
    use std::f64::consts::{PI, TAU};
    let ph = b * TAU;
    let sg = if sheet == 1 { -1.0 } else { 1.0 };
    match *s {
        SurfaceShape::Sphere => {
            let th = a * PI;
            DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos())
        }
        SurfaceShape::Hyperbolic { height, .. } => {
            let r = a * height.max(1.0).acosh();
            DVec3::new(sg * r.cosh(), r.sinh() * ph.cos(), r.sinh() * ph.sin())
        }
        SurfaceShape::Lorentzian { height } => {
            let s = (2.0 * a - 1.0) * height.asinh();
            DVec3::new(s.sinh(), s.cosh() * ph.cos(), s.cosh() * ph.sin())
        }
        SurfaceShape::LightCone { height } => {
            let x = sg * a * height;
            DVec3::new(x, x.abs() * ph.cos(), x.abs() * ph.sin())
        }
        SurfaceShape::Plane {
            center, u, v, half, ..
        } => center + u * ((2.0 * a - 1.0) * half) + v * ((2.0 * b - 1.0) * half),
    }
}

fn sheets(s: &SurfaceShape) -> usize {
    match s {
        SurfaceShape::Hyperbolic { lower: true, .. } | SurfaceShape::LightCone { .. } => 2,
        _ => 1,
    }
}

/// The grid lines of a shape as 3-D polylines: where the meshes' grid coordinates cross
/// integers (meridians every 30°; parallels every 30° on S², circles every 0.5 in rapidity,
/// arc length or |x| on H₀², S₁² and the cone; the plane's lines every `step`).
fn grid_lines(s: &SurfaceShape) -> Vec<Vec<DVec3>> {
    let mut out = Vec::new();
    let along = |f: &dyn Fn(f64) -> DVec3, n: usize| {
        (0..=n).map(|i| f(i as f64 / n as f64)).collect::<Vec<_>>()
    };
    let m = MERIDIANS as usize;
    for sheet in 0..sheets(s) {
        // rings: a fixed, b all the way round; the a of each ring
        let rings: Vec<f64> = match *s {
            SurfaceShape::Sphere => (1..6).map(|k| k as f64 / 6.0).collect(),
            SurfaceShape::Hyperbolic { height, .. } => {
                let rm = height.max(1.0).acosh();
                (1..)
                    .map(|k| 0.5 * k as f64)
                    .take_while(|r| *r <= rm)
                    .map(|r| r / rm)
                    .collect()
            }
            SurfaceShape::Lorentzian { height } => {
                let sm = height.asinh();
                let k0 = (-sm / 0.5).ceil() as i64;
                let k1 = (sm / 0.5).floor() as i64;
                (k0..=k1)
                    .map(|k| (0.5 * k as f64 / sm + 1.0) / 2.0)
                    .collect()
            }
            SurfaceShape::LightCone { height } => (1..)
                .map(|k| 0.5 * k as f64)
                .take_while(|x| *x <= height)
                .map(|x| x / height)
                .collect(),
            SurfaceShape::Plane { half, step, .. } => {
                let k = (half / step).floor() as i64;
                let ts: Vec<f64> = (-k..=k)
                    .map(|i| (i as f64 * step / half + 1.0) / 2.0)
                    .collect();
                for &t in &ts {
                    out.push(along(&|b| shape_point(s, 0, t, b), 1));
                    out.push(along(&|a| shape_point(s, 0, a, t), 1));
                }
                return out;
            }
        };
        for a in rings {
            out.push(along(&|b| shape_point(s, sheet, a, b), 144));
        }
        for j in 0..m {
            let b = j as f64 / m as f64;
            out.push(along(&|a| shape_point(s, sheet, a, b), 72));
        }
    }
    out
}

/// A run of a polyline, with whether it is hidden.
struct Run {
    hidden: bool,
    points: Vec<DVec3>,
}

/// The point a fraction `m` along the segment `q p`, its length interpolated too (so that
/// on a sphere about the origin the chord bends onto the sphere and does not dip inside).
fn between(q: DVec3, p: DVec3, m: f64) -> DVec3 {
    let x = q.lerp(p, m);
    let l = q.length() + (p.length() - q.length()) * m;
    let lx = x.length();
    if lx > 0.0 {
        x * (l / lx)
    } else {
        x
    }
}

/// Splits a polyline into visible and hidden runs, each switch located by bisection on its
/// segment.
fn split_runs(pts: &[DVec3], vis: &dyn Fn(DVec3) -> bool) -> Vec<Run> {
    let mut runs: Vec<Run> = Vec::new();
    let mut prev: Option<(DVec3, bool)> = None;
    for &p in pts {
        let h = vis(p);
        match prev {
            None => runs.push(Run {
                hidden: h,
                points: vec![p],
            }),
            Some((q, hq)) if hq != h => {
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..16 {
                    let mid = 0.5 * (lo + hi);
                    if vis(between(q, p, mid)) == hq {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let x = between(q, p, 0.5 * (lo + hi));
                if let Some(r) = runs.last_mut() {
                    r.points.push(x);
                }
                runs.push(Run {
                    hidden: h,
                    points: vec![x, p],
                });
            }
            Some(_) => {
                if let Some(r) = runs.last_mut() {
                    r.points.push(p);
                }
            }
        }
        prev = Some((p, h));
    }
    runs
}

/// The SVG text being written, in two layers: what is behind a surface and what is in
/// front of every surface.
struct Doc<'a> {
    camera: &'a Camera,
    w: u32,
    h: u32,
    back: String,
    front: String,
}

impl Doc<'_> {
    fn proj(&self, p: DVec3) -> Option<(f32, f32, f32)> {
        self.camera.project(p, self.w, self.h)
    }

    /// `points="…"` of a projected polyline, dropping points within 0.3 px of the previous
    /// one; `None` when fewer than two are left or one is behind the camera.
    fn points(&self, pts: &[DVec3]) -> Option<String> {
        let mut s = String::new();
        let mut last: Option<(f32, f32)> = None;
        let mut n = 0;
        for (i, &p) in pts.iter().enumerate() {
            let (x, y, _) = self.proj(p)?;
            if let Some((lx, ly)) = last {
                if (x - lx).hypot(y - ly) < 0.3 && i + 1 < pts.len() {
                    continue;
                }
            }
            if n > 0 {
                s.push(' ');
            }
            let _ = write!(s, "{x:.1},{y:.1}");
            last = Some((x, y));
            n += 1;
        }
        (n >= 2).then_some(s)
    }

    fn polyline(&mut self, pts: &[DVec3], hidden: bool, stroke: &str, width: f32, opacity: f32) {
        let Some(p) = self.points(pts) else { return };
        let layer = if hidden {
            &mut self.back
        } else {
            &mut self.front
        };
        let _ = write!(
            layer,
            "<polyline points=\"{p}\" stroke=\"{stroke}\" stroke-width=\"{width:.2}\""
        );
        if opacity < 1.0 {
            let _ = write!(layer, " stroke-opacity=\"{opacity:.2}\"");
        }
        if hidden {
            let _ = write!(
                layer,
                " stroke-dasharray=\"{:.1} {:.1}\"",
                (3.0 * width).max(3.0),
                (2.0 * width).max(2.5)
            );
        }
        layer.push_str("/>\n");
    }

    /// The radius in pixels of a world-space radius `r` at `p`.
    fn px_radius(&self, p: DVec3, r: f64) -> f32 {
        let dir = (self.camera.target - self.camera.eye).normalize_or_zero();
        let right = dir
            .cross(self.camera.up)
            .normalize_or(dir.any_orthonormal_vector());
        match (self.proj(p), self.proj(p + right * r)) {
            (Some((x0, y0, _)), Some((x1, y1, _))) => (x1 - x0).hypot(y1 - y0),
            _ => 0.0,
        }
    }
}

/// The scene `b` as an SVG document of [`Built::output_size`] (the plot, if any, under the
/// picture as a nested `<svg>`).
///
/// # Errors
/// [`SvgError::GpuCurve`]: a curve is to be evaluated on the GPU (build the scene with the
/// CPU backend); [`SvgError::Plot`]: the plot under the picture cannot be drawn.
pub fn scene_svg(b: &Built) -> Result<String, SvgError> {
    let (w, h) = b.size;
    let (ow, oh) = b.output_size();
    let cam = &b.camera;
    let shapes = &b.list.shapes;
    let is_hidden = |p: DVec3| hidden(shapes, cam, p);
    // a tube or ball of radius r is hidden where its point nearest the eye is
    let front_hidden = |p: DVec3, r: f64| {
        let to_eye = if cam.is_orthographic() {
            cam.eye - cam.target
        } else {
            cam.eye - p
        };
        hidden(shapes, cam, p + to_eye.normalize_or_zero() * r)
    };
    let mut doc = Doc {
        camera: cam,
        w,
        h,
        back: String::new(),
        front: String::new(),
    };
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{ow}\" height=\"{oh}\" viewBox=\"0 0 {ow} {oh}\">"
    );
    let _ = writeln!(
        out,
        "<rect width=\"{w}\" height=\"{h}\" fill=\"{}\"/>",
        hex(b.background)
    );

    // surfaces: outlines (between the layers) and grid lines
    let mut fills = String::new();
    let mut defs = String::new();
    for (i, ((_, color, grid), shape)) in b.list.surfaces.iter().zip(shapes).enumerate() {
        let d = outline(&doc, shape);
        let _ = writeln!(
            defs,
            "<radialGradient id=\"s{i}\" cx=\"0.42\" cy=\"0.38\" r=\"0.7\">\
<stop offset=\"0\" stop-color=\"{}\"/><stop offset=\"0.75\" stop-color=\"{}\"/>\
<stop offset=\"1\" stop-color=\"{}\"/></radialGradient>",
            hex(mix(*color, Color::rgb(1.0, 1.0, 1.0), 0.45)),
            hex(*color),
            hex(mix(*color, Color::rgb(0.0, 0.0, 0.0), 0.25)),
        );
        let _ = writeln!(
            fills,
            "<path d=\"{d}\" fill=\"url(#s{i})\" fill-opacity=\"{:.3}\"/>",
            color.a
        );
        if let Some(g) = grid {
            let gs = hex(*g);
            for line in grid_lines(shape) {
                for r in split_runs(&line, &is_hidden) {
                    let (wd, op) = if r.hidden {
                        (0.8, 0.5 * g.a)
                    } else {
                        (1.1, g.a)
                    };
                    doc.polyline(&r.points, r.hidden, &gs, wd, op);
                }
            }
        }
    }

    // curves
    let draw_curve = |doc: &mut Doc,
                      index: usize,
                      src: &CurveSource,
                      width: Option<f64>,
                      uniform: Option<Color>|
     -> Result<(), SvgError> {
        let CurveSource::Cpu(pts) = src else {
            return Err(SvgError::GpuCurve { index });
        };
        if pts.len() < 2 {
            return Ok(());
        }
        let pos: Vec<DVec3> = pts
            .iter()
            .map(|c| Vec3::from_slice(&c.pos[..3]).as_dvec3())
            .collect();
        let px = match width {
            Some(r) => 2.0 * doc.px_radius(pos[pos.len() / 2], r),
            None => 1.5,
        }
        .max(0.8);
        // pieces of one colour: the whole curve, or runs of 6 points coloured by their middle
        let step = if uniform.is_some() { pos.len() } else { 6 };
        let mut i = 0;
        while i + 1 < pos.len() {
            let j = (i + step).min(pos.len() - 1);
            let color = match uniform {
                Some(c) => c,
                None => srgb(pts[(i + j) / 2].color),
            };
            let lift = width.unwrap_or(0.0);
            for r in split_runs(&pos[i..=j], &|p| front_hidden(p, lift)) {
                // hidden: faded towards the background (opaque, so that pieces do not overlap
                // into beads)
                let stroke = if r.hidden {
                    hex(mix(color, b.background, 0.5))
                } else {
                    hex(color)
                };
                doc.polyline(&r.points, r.hidden, &stroke, px, 1.0);
            }
            i = j;
        }
        Ok(())
    };
    for (k, (src, r, _, c)) in b.list.tubes.iter().enumerate() {
        draw_curve(&mut doc, k, src, Some(*r as f64), *c)?;
    }
    for (k, (src, c)) in b.list.lines.iter().enumerate() {
        draw_curve(&mut doc, b.list.tubes.len() + k, src, None, *c)?;
    }

    // meshes: balls as circles, the rest (and models) as triangles in depth order
    let mut tris: Vec<(f32, bool, String)> = Vec::new();
    for m in &b.list.meshes {
        if let Some((c, r)) = ball_of(m) {
            let Some((x, y, z)) = doc.proj(c) else {
                continue;
            };
            if !(0.0..=1.0).contains(&z) {
                continue;
            }
            let rp = doc.px_radius(c, r).max(1.0);
            let sw = (0.18 * rp).clamp(0.5, 2.0);
            let col = m.vertices[0].color;
            let dark = hex_linear(col.map(|v| v * 0.55));
            let hid = front_hidden(c, r);
            let layer = if hid { &mut doc.back } else { &mut doc.front };
            let _ = writeln!(
                layer,
                "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"{:.1}\" fill=\"{}\" stroke=\"{dark}\" stroke-width=\"{sw:.2}\"{}/>",
                (rp - 0.5 * sw).max(0.5),
                hex_linear(col),
                if hid { " fill-opacity=\"0.6\"" } else { "" }
            );
        } else {
            triangles(&doc, m, None, &is_hidden, &mut tris);
        }
    }
    for (m, t) in &b.list.models {
        triangles(&doc, m, Some(*t), &is_hidden, &mut tris);
    }
    tris.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (_, hid, s) in tris {
        if hid {
            doc.back.push_str(&s);
        } else {
            doc.front.push_str(&s);
        }
    }

    if !defs.is_empty() {
        let _ = write!(out, "<defs>\n{defs}</defs>\n");
    }
    let _ = write!(
        out,
        "<g fill=\"none\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n{}</g>\n",
        doc.back
    );
    out.push_str(&fills);
    let _ = write!(
        out,
        "<g fill=\"none\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n{}</g>\n",
        doc.front
    );
    text(&mut out, b);
    if let Some(p) = &b.plot {
        let s = p.svg()?;
        let s = match s.find("<svg") {
            Some(i) => &s[i + 4..],
            None => s.as_str(),
        };
        let _ = write!(out, "<svg x=\"0\" y=\"{h}\"{s}");
        if !s.trim_end().ends_with('>') {
            out.push('\n');
        }
    }
    out.push_str("</svg>\n");
    Ok(out)
}

/// The outline of a shape as path data: the sphere's circle of contact with the cone of
/// sight (exact), or the union (non-zero fill, every quad wound the same way on screen) of a
/// coarse parametric grid of the patch.
fn outline(doc: &Doc, s: &SurfaceShape) -> String {
    let cam = doc.camera;
    let mut d = String::new();
    if *s == SurfaceShape::Sphere {
        let (c, r, n) = if cam.is_orthographic() {
            (
                DVec3::ZERO,
                1.0,
                (cam.eye - cam.target).normalize_or(DVec3::Z),
            )
        } else {
            let e2 = cam.eye.length_squared();
            if e2 > 1.0 {
                (cam.eye / e2, (1.0 - 1.0 / e2).sqrt(), cam.eye / e2.sqrt())
            } else {
                (DVec3::ZERO, 0.0, DVec3::Z)
            }
        };
        if r > 0.0 {
            let e1 = n.any_orthonormal_vector();
            let e2 = n.cross(e1);
            let mut ok = true;
            for k in 0..240 {
                let a = k as f64 / 240.0 * std::f64::consts::TAU;
                match doc.proj(c + (e1 * a.cos() + e2 * a.sin()) * r) {
                    Some((x, y, _)) => {
                        let _ = write!(d, "{}{x:.1},{y:.1}", if k == 0 { "M" } else { "L" });
                    }
                    None => ok = false,
                }
            }
            if ok {
                d.push('Z');
                return d;
            }
            d.clear();
        }
    }
    let (na, nb) = match s {
        SurfaceShape::Plane { .. } => (1, 1),
        SurfaceShape::LightCone { .. } => (4, 96),
        _ => (16, 96),
    };
    let at = |sheet: usize, i: usize, j: usize| {
        doc.proj(shape_point(
            s,
            sheet,
            i as f64 / na as f64,
            j as f64 / nb as f64,
        ))
        .map(|(x, y, _)| (x, y))
    };
    for sheet in 0..sheets(s) {
        for j in 0..nb {
            // each column as strips of quads wound the same way on screen: a strip's
            // boundary winds round each of its quads once (the shared edges cancel)
            let sign = |i: usize| -> Option<f32> {
                let q =
                    [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)].map(|(a, b)| at(sheet, a, b));
                let q: Vec<(f32, f32)> = q.into_iter().collect::<Option<_>>()?;
                let area: f32 = (0..4)
                    .map(|k| {
                        let (a, b) = (q[k], q[(k + 1) % 4]);
                        a.0 * b.1 - b.0 * a.1
                    })
                    .sum();
                (area.abs() >= 1e-3).then_some(area.signum())
            };
            let signs: Vec<Option<f32>> = (0..na).map(sign).collect();
            let mut i0 = 0;
            while i0 < na {
                let Some(sg) = signs[i0] else {
                    i0 += 1;
                    continue;
                };
                let mut i1 = i0 + 1;
                while i1 < na && signs[i1] == Some(sg) {
                    i1 += 1;
                }
                let mut ring: Vec<(usize, usize)> = (i0..=i1).map(|i| (i, j)).collect();
                ring.extend((i0..=i1).rev().map(|i| (i, j + 1)));
                if sg < 0.0 {
                    ring.reverse();
                }
                for (k, &(a, b)) in ring.iter().enumerate() {
                    if let Some((x, y)) = at(sheet, a, b) {
                        let _ = write!(d, "{}{x:.1},{y:.1}", if k == 0 { "M" } else { "L" });
                    }
                }
                d.push('Z');
                i0 = i1;
            }
        }
    }
    d
}

/// `(centre, radius)` of a mesh that is a ball ([`crate::mesh::ball`]: every vertex at one
/// distance from the mean).
fn ball_of(m: &Mesh) -> Option<(DVec3, f64)> {
    if m.vertices.len() != 13 * 21 {
        return None;
    }
    let c: DVec3 = m
        .vertices
        .iter()
        .map(|v| Vec3::from(v.pos).as_dvec3())
        .sum::<DVec3>()
        / m.vertices.len() as f64;
    let ds: Vec<f64> = m
        .vertices
        .iter()
        .map(|v| (Vec3::from(v.pos).as_dvec3() - c).length())
        .collect();
    let r = ds.iter().sum::<f64>() / ds.len() as f64;
    // the mean of a ball's grid vertices is off its centre by its pole rows: use the poles
    let top = Vec3::from(m.vertices[0].pos).as_dvec3();
    let bottom = Vec3::from(m.vertices[12 * 21].pos).as_dvec3();
    let centre = 0.5 * (top + bottom);
    let rad = 0.5 * (top - bottom).length();
    let round = m.vertices.iter().all(|v| {
        ((Vec3::from(v.pos).as_dvec3() - centre).length() - rad).abs()
            <= 1e-3 * rad.max(1e-9) + 1e-6
    });
    (round && r > 0.0).then_some((centre, rad))
}

/// The front-facing triangles of a mesh (moved by `model`), flat-shaded, as
/// `(depth, hidden, element)`.
fn triangles(
    doc: &Doc,
    m: &Mesh,
    model: Option<glam::Mat4>,
    is_hidden: &dyn Fn(DVec3) -> bool,
    out: &mut Vec<(f32, bool, String)>,
) {
    let cam = doc.camera;
    let light = {
        let dir = (cam.target - cam.eye).normalize_or_zero();
        let right = dir.cross(cam.up).normalize_or_zero();
        (-dir + cam.up.normalize_or_zero() * 0.5 - right * 0.4).normalize_or_zero()
    };
    let pos = |k: u32| {
        let p = Vec3::from(m.vertices[k as usize].pos);
        model.map_or(p, |t| t.transform_point3(p)).as_dvec3()
    };
    for t in m.indices.chunks_exact(3) {
        let [a, b, c] = [pos(t[0]), pos(t[1]), pos(t[2])];
        let n = (b - a).cross(c - a);
        if n.length_squared() == 0.0 {
            continue;
        }
        let n = n.normalize();
        let centroid = (a + b + c) / 3.0;
        let to_eye = if cam.is_orthographic() {
            cam.eye - cam.target
        } else {
            cam.eye - centroid
        };
        if n.dot(to_eye) <= 0.0 {
            continue;
        }
        let (Some(pa), Some(pb), Some(pc), Some(pm)) =
            (doc.proj(a), doc.proj(b), doc.proj(c), doc.proj(centroid))
        else {
            continue;
        };
        let col = m.vertices[t[0] as usize].color;
        let shade = 0.45 + 0.55 * n.dot(light).max(0.0) as f32;
        let fill = hex_linear([col[0] * shade, col[1] * shade, col[2] * shade, 1.0]);
        let s = format!(
            "<path d=\"M{:.1},{:.1}L{:.1},{:.1}L{:.1},{:.1}Z\" fill=\"{fill}\" stroke=\"{fill}\" stroke-width=\"0.4\"/>\n",
            pa.0, pa.1, pb.0, pb.1, pc.0, pc.1
        );
        out.push((pm.2, is_hidden(centroid), s));
    }
}

/// Labels, legend and title as text, where [`crate::picture::annotate`] paints them.
fn text(out: &mut String, b: &Built) {
    let (w, h) = b.size;
    let size = crate::layout::font_px(w, h);
    // the pictures' text is laid out at a pixel height (ascent − descent, ab_glyph's
    // `PxScale`); SVG's font-size is the em
    let em = {
        use ab_glyph::Font;
        let f = crate::text::font();
        f.units_per_em().unwrap_or(2048.0) / f.height_unscaled()
    };
    let ink = "#1a1a1f";
    let bg = hex(b.background);
    let font = "font-family=\"DejaVu Sans, Verdana, sans-serif\"";
    let halo = format!(
        "stroke=\"{bg}\" stroke-width=\"{:.1}\" stroke-linejoin=\"round\" paint-order=\"stroke\"",
        0.18 * size
    );
    for l in crate::picture::placed_labels(b, &b.camera) {
        let _ = writeln!(
            out,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"{:.1}\" {font} fill=\"{}\" {halo}>{}</text>",
            l.x,
            l.y,
            size * em,
            hex(l.color),
            esc(&l.text)
        );
    }
    if let Some(lb) = crate::layout::legend_box(&b.legend, size) {
        let r = lb.rect;
        let _ = writeln!(
            out,
            "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{bg}\" fill-opacity=\"0.85\"/>",
            r.x0,
            r.y0,
            r.x1 - r.x0,
            r.y1 - r.y0
        );
        for (i, (c, t)) in b.legend.iter().enumerate() {
            let y = r.y0 + lb.pad + (i as f32 + 0.75) * lb.line;
            let _ = writeln!(
                out,
                "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{}\"/>\n<text x=\"{:.1}\" y=\"{y:.1}\" font-size=\"{:.1}\" {font} fill=\"{ink}\">{}</text>",
                r.x0 + lb.pad,
                y - 0.45 * size,
                2.0 * size,
                (0.3 * size).max(3.0),
                hex(*c),
                r.x0 + lb.pad + 2.6 * size,
                size * em,
                esc(&crate::layout::typeset(t))
            );
        }
    }
    if let Some(t) = &b.title {
        for (l, y) in crate::layout::caption(t, size, w, h) {
            let _ = writeln!(
                out,
                "<text x=\"{:.1}\" y=\"{y:.1}\" font-size=\"{:.1}\" {font} text-anchor=\"middle\" fill=\"{ink}\" {halo}>{}</text>",
                0.5 * w as f32,
                size * 1.05 * em,
                esc(&l)
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: march from `p` to the eye in small steps and look for a sign change of
    /// the quadric's form inside the patch.
    fn marched(s: &SurfaceShape, cam: &Camera, p: DVec3) -> bool {
        let v = cam.eye - p;
        let (s0, k) = match s {
            SurfaceShape::Sphere => (1.0, 1.0),
            SurfaceShape::Hyperbolic { .. } => (-1.0, -1.0),
            SurfaceShape::Lorentzian { .. } => (-1.0, 1.0),
            _ => (-1.0, 0.0),
        };
        let q = |x: DVec3| s0 * x.x * x.x + x.y * x.y + x.z * x.z - k;
        let inside = |x: DVec3| match *s {
            SurfaceShape::Sphere => true,
            SurfaceShape::Hyperbolic { height, lower } => {
                (x.x > 0.0 || lower) && x.x.abs() <= height
            }
            SurfaceShape::Lorentzian { height } | SurfaceShape::LightCone { height } => {
                x.x.abs() <= height
            }
            _ => false,
        };
        let n = 20_000;
        let start = 1e-3;
        let mut prev = p + v * start;
        for i in 1..=n {
            let t = start + (1.0 - start) * i as f64 / n as f64;
            let x = p + v * t;
            if q(prev).signum() != q(x).signum() && inside(0.5 * (prev + x)) {
                return true;
            }
            prev = x;
        }
        false
    }

    fn rand(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn hidden_agrees_with_ray_marching() {
        let cam = Camera::perspective(DVec3::new(3.2, 2.1, 1.4), DVec3::ZERO, DVec3::Z, 35.0);
        let shapes = [
            SurfaceShape::Sphere,
            SurfaceShape::Hyperbolic {
                height: 3.0,
                lower: true,
            },
            SurfaceShape::Lorentzian { height: 2.0 },
            SurfaceShape::LightCone { height: 2.0 },
        ];
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        for s in &shapes {
            let (mut agree, mut total, mut both) = (0, 0, [0, 0]);
            for _ in 0..400 {
                let p = DVec3::new(
                    4.0 * rand(&mut seed) - 2.0,
                    4.0 * rand(&mut seed) - 2.0,
                    4.0 * rand(&mut seed) - 2.0,
                );
                let a = hidden(std::slice::from_ref(s), &cam, p);
                let m = marched(s, &cam, p);
                total += 1;
                agree += usize::from(a == m);
                both[usize::from(a)] += 1;
            }
            // a marched step can step over a grazing pair of crossings
            assert!(agree * 100 >= total * 99, "{s:?}: {agree}/{total}");
            assert!(both[0] > 20 && both[1] > 20, "{s:?}: {both:?}");
        }
    }

    #[test]
    fn a_curve_left_to_the_gpu_is_refused_and_a_cpu_one_drawn() {
        let text = "[[surface]]\nkind = \"sphere\"\n[[curve]]\nspace = \"sphere\"\n\
                    method = \"slerp\"\nkeys = [[1, 0, 0], [0, 1, 0]]\n";
        let mut file = crate::scene::parse(text).unwrap();
        file.backend = Some(crate::scene::Backend::Gpu);
        let b = crate::scene::build(&file).unwrap();
        assert!(matches!(
            scene_svg(&b),
            Err(SvgError::GpuCurve { index: 0 })
        ));
        file.backend = Some(crate::scene::Backend::Cpu);
        let s = scene_svg(&crate::scene::build(&file).unwrap()).unwrap();
        assert!(s.starts_with("<svg") && s.ends_with("</svg>\n"));
        assert!(s.contains("<polyline") && s.contains("<circle") && s.contains("url(#s0)"));
    }

    #[test]
    fn a_point_on_the_sphere_is_hidden_exactly_on_its_far_side() {
        let eye = DVec3::new(4.0, 0.0, 0.0);
        let cam = Camera::perspective(eye, DVec3::ZERO, DVec3::Z, 30.0);
        let sh = [SurfaceShape::Sphere];
        for k in 0..360 {
            let a = (k as f64 + 0.5).to_radians();
            let p = DVec3::new(a.cos(), a.sin(), 0.0);
            // visible iff (eye − p)·p > 0, i.e. x > 1/4
            assert_eq!(hidden(&sh, &cam, p), (eye - p).dot(p) < 0.0, "at {k}°");
        }
    }

    #[test]
    fn a_great_circle_round_the_back_splits_into_front_and_back_runs() {
        let cam = Camera::perspective(DVec3::new(4.0, 0.0, 0.0), DVec3::ZERO, DVec3::Z, 30.0);
        let sh = [SurfaceShape::Sphere];
        let circle: Vec<DVec3> = (0..=180)
            .map(|k| {
                let a = (k as f64 * 2.0).to_radians();
                DVec3::new(a.cos(), 0.0, a.sin())
            })
            .collect();
        let runs = split_runs(&circle, &|p| hidden(&sh, &cam, p));
        let flags: Vec<bool> = runs.iter().map(|r| r.hidden).collect();
        assert_eq!(flags, [false, true, false]);
        // the switches lie on the contact circle x = 1/4
        for r in &runs[1..] {
            assert!((r.points[0].x - 0.25).abs() < 1e-3, "{}", r.points[0].x);
        }
    }
}
