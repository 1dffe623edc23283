//! Every figure of the thesis (Figs. 2.1–4.3, the README's "Gallery"), panel by panel, as
//! built-in scenes and plots. `slerpscope figures` renders them all; file names carry the
//! figure and panel (`fig-2.8c-squad-with-inner-points.png`).

use crate::render::camera::Camera;
use crate::render::color::Color;
use crate::render::plot::{Plot, Series};
use crate::render::scene::{
    self, ArrowSpec, Built, CameraSpec, CurveSpec, PointSpec, PolylineSpec, SceneError, SceneFile,
    SurfaceKind, SurfaceSpec, PALETTE,
};
use glam::DVec3;
use slerpscope_core::{
    angular_velocity, sample_arc, Arc, Coords, CurveRequest, Method, Metric, Point, Space, Variant,
};

/// What a panel is.
pub enum PanelKind {
    Scene(Box<SceneFile>),
    Plot(Plot),
}

/// One panel of a figure.
pub struct Panel {
    /// `2.8c`
    pub id: String,
    /// `squad-with-inner-points`
    pub slug: &'static str,
    pub kind: PanelKind,
}

impl Panel {
    /// The file name, `fig-<id>-<slug>.png`.
    pub fn file_name(&self) -> String {
        format!("fig-{}-{}.png", self.id, self.slug)
    }
}

fn n3(v: [f64; 3]) -> Vec<f64> {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.iter().map(|x| x / l).collect()
}

/// H₀² point at rapidity `r` in direction `a` (radians in the y–z plane).
fn hyp(r: f64, a: f64) -> Vec<f64> {
    vec![r.cosh(), r.sinh() * a.cos(), r.sinh() * a.sin()]
}

/// S₁² point at height `x`, direction `b`.
fn desitter(x: f64, b: f64) -> Vec<f64> {
    let r = (1.0 + x * x).sqrt();
    vec![x, r * b.cos(), r * b.sin()]
}

/// A point of S² at longitude / latitude in degrees.
fn lonlat(lon: f64, lat: f64) -> Vec<f64> {
    let (lo, la) = (lon.to_radians(), lat.to_radians());
    n3([la.cos() * lo.cos(), la.cos() * lo.sin(), la.sin()])
}

/// Two keys 60° apart.
fn sphere_two() -> Vec<Vec<f64>> {
    vec![lonlat(-20.0, 5.0), lonlat(35.0, 40.0)]
}

/// Four keys with arcs of 42°, 66° and 56° (so that the velocity of piecewise slerp jumps).
fn sphere_four() -> Vec<Vec<f64>> {
    vec![
        lonlat(-50.0, -5.0),
        lonlat(-25.0, 30.0),
        lonlat(55.0, 35.0),
        lonlat(45.0, -20.0),
    ]
}

fn hyp_two() -> Vec<Vec<f64>> {
    vec![hyp(0.8, -0.5), hyp(1.15, 1.3)]
}

fn hyp_four() -> Vec<Vec<f64>> {
    vec![
        hyp(1.0, -0.75),
        hyp(0.55, 0.2),
        hyp(1.1, 0.95),
        hyp(0.85, 1.9),
    ]
}

fn desitter_four() -> Vec<Vec<f64>> {
    vec![
        desitter(-0.7, -0.35),
        desitter(0.35, 0.35),
        desitter(1.0, 0.95),
        desitter(0.15, 1.75),
    ]
}

fn surface(kind: SurfaceKind) -> SurfaceSpec {
    SurfaceSpec {
        height: match kind {
            SurfaceKind::Hyperbolic => Some(1.9),
            SurfaceKind::Lorentzian => Some(1.6),
            _ => None,
        },
        ..SurfaceSpec::new(kind)
    }
}

/// Samples per segment of the figures' curves: finer than a request's default
/// ([`CurveRequest::DEFAULT_SAMPLES`]).
const FIGURE_SAMPLES: usize = 128;

fn curve(space: Space, method: Method, keys: Vec<Vec<f64>>) -> CurveSpec {
    let mut req = CurveRequest::new(space, method, keys);
    req.samples = FIGURE_SAMPLES;
    req.normalize = true;
    CurveSpec::new(req)
}

fn scene(title: &str, surfaces: Vec<SurfaceSpec>, curves: Vec<CurveSpec>) -> SceneFile {
    SceneFile {
        title: Some(title.into()),
        surface: surfaces,
        curve: curves,
        ..Default::default()
    }
}

/// The hyperbolic sphere seen from inside: from high on its axis, looking down at the apex
/// region where the keys are. The screen's up is the far side of the bowl as the panel seen
/// from outside has it (the fitted camera looks from the side the keys are on, `h`), so
/// that the two panels are not mirror images: q₀ stays on the same side.
fn from_inside(mut s: SceneFile, keys: &[Vec<f64>]) -> SceneFile {
    let m = keys
        .iter()
        .fold(DVec3::ZERO, |a, k| a + DVec3::from_slice(k))
        / keys.len() as f64;
    let h = DVec3::new(0.0, m.y, m.z).normalize_or(DVec3::Y);
    s.camera = Some(CameraSpec {
        eye: Some([m.x + 2.4, -0.2 * m.y, -0.2 * m.z]),
        target: Some(m.to_array()),
        up: Some((-h).to_array()),
        fov: Some(60.0),
        ..Default::default()
    });
    s
}

/// The size the figures' shared cameras are fitted at (the figures' default).
const FIGURE_SIZE: u32 = 1024;

/// One camera for the 3-D panels `scenes` of one figure, so that a reader compares like with
/// like: fitted (at [`FIGURE_SIZE`]) to everything any of them draws, leaving room for the
/// largest legend and the longest caption among them.
fn share_camera(scenes: &mut [&mut SceneFile]) -> Result<(), FigureError> {
    let Some(first) = scenes.first() else {
        return Ok(());
    };
    let mut union = (**first).clone();
    union.size = Some([FIGURE_SIZE, FIGURE_SIZE]);
    union.camera = None;
    let mut legend = 0;
    for (i, s) in scenes.iter().enumerate() {
        let mut one = (**s).clone();
        one.size = Some([FIGURE_SIZE, FIGURE_SIZE]);
        legend = legend.max(scene::build(&one)?.legend.len());
        if s.title.as_ref().map_or(0, |t| t.chars().count())
            > union.title.as_ref().map_or(0, |t| t.chars().count())
        {
            union.title = s.title.clone();
        }
        if i > 0 {
            union.curve.extend(s.curve.iter().cloned());
            union.polyline.extend(s.polyline.iter().cloned());
            union.point.extend(s.point.iter().cloned());
            union.arrow.extend(s.arrow.iter().cloned());
        }
    }
    // as many legend entries as the largest legend of the figure
    for c in &mut union.curve {
        c.label = None;
    }
    for p in &mut union.polyline {
        p.label = None;
    }
    for c in union.curve.iter_mut().take(legend) {
        c.label = Some("legend".into());
    }
    let cam = scene::build(&union)?.camera;
    let spec = CameraSpec {
        eye: Some(cam.eye.to_array()),
        target: Some(cam.target.to_array()),
        up: Some(cam.up.to_array()),
        fov: match cam.projection {
            crate::render::camera::Projection::Perspective { fov_deg } => Some(fov_deg),
            crate::render::camera::Projection::Orthographic { .. } => None,
        },
        ..Default::default()
    };
    for s in scenes.iter_mut() {
        s.camera = Some(spec.clone());
    }
    Ok(())
}

fn minkowski_camera() -> Option<CameraSpec> {
    None
}

fn gray(c: &mut CurveSpec) {
    c.color = Some("#6f6f6f".into());
    c.radius = Some(0.011);
    c.label = Some("piecewise geodesics".into());
}

/// Velocity series of a scene's curve `i` (Euclidean coordinate norm, as the thesis).
fn velocity_series(b: &Built, i: usize, metric: Metric, label: &str, color: Color) -> Series {
    let c = &b.curves[i];
    let v = angular_velocity(c.space, &c.points, metric);
    Series {
        label: label.into(),
        color,
        points: c.t.iter().copied().zip(v).collect(),
        marks: None,
    }
}

fn velocity_plot(
    title: &str,
    file: &SceneFile,
    metrics: &[(Metric, &str)],
) -> Result<Plot, FigureError> {
    let b = scene::build(file)?;
    let keys = (0..b.curves[0].keys_drawn.len())
        .map(|k| k as f64)
        .collect();
    let series = metrics
        .iter()
        .enumerate()
        .map(|(i, (m, l))| velocity_series(&b, 0, *m, l, PALETTE[i]))
        .collect();
    Ok(Plot {
        title: title.into(),
        x_label: "t".into(),
        y_label: "V(q_i)".into(),
        series,
        keys,
        size: (1024, 720),
    })
}

/// A label at the middle of each segment of the first curve of `file` with the number of
/// samples the segment holds (the samples with `i ≤ t < i + 1`; the last key's sample, which
/// ends the curve, is not counted).
fn segment_counts(file: &SceneFile) -> Result<Vec<PointSpec>, FigureError> {
    let b = scene::build(file)?;
    let c = &b.curves[0];
    let segments = c.keys_drawn.len().saturating_sub(1);
    let mut out = Vec::new();
    for i in 0..segments {
        let idx: Vec<usize> = (0..c.t.len())
            .filter(|&k| {
                let t = c.t[k];
                t >= i as f64 && t < (i + 1) as f64
            })
            .collect();
        let Some(&mid) = idx.get(idx.len() / 2) else {
            continue;
        };
        out.push(PointSpec {
            at: c.positions[mid].to_array(),
            color: Some("#333333".into()),
            radius: Some(0.001),
            label: Some(format!("{} samples", idx.len())),
        });
    }
    Ok(out)
}

/// Velocity against the sample index of the first curve of each scene: series `(scene,
/// label, colour)`, each series' key samples marked, the last scene's keys as vertical lines.
fn velocity_index_plot(
    title: &str,
    series: &[(&SceneFile, &str, Color)],
) -> Result<Plot, FigureError> {
    let mut out = Vec::new();
    let mut keys = Vec::new();
    for (file, label, color) in series {
        let b = scene::build(file)?;
        let c = &b.curves[0];
        let v = angular_velocity(c.space, &c.points, Metric::Euclidean);
        keys =
            c.t.iter()
                .enumerate()
                .filter(|(_, t)| (*t - t.round()).abs() < 1e-12)
                .map(|(k, _)| k as f64)
                .collect();
        out.push(Series {
            label: (*label).into(),
            color: *color,
            points: v
                .into_iter()
                .enumerate()
                .map(|(k, v)| (k as f64, v))
                .collect(),
            // each series marks its own key samples (the grey Fig. 2.6b series of 2.7b at
            // 64, 128, the reparametrised one where its segments end)
            marks: Some(keys.clone()),
        });
    }
    Ok(Plot {
        title: title.into(),
        x_label: "sample index i".into(),
        y_label: "V(q_i)".into(),
        series: out,
        keys,
        size: (1024, 720),
    })
}

/// Sample points of one slerp between two keys by `variant`, as marked points, coloured by
/// whether they came from the start (k ≤ N/2) or, mirrored, from the end (fast De Moivre).
fn sample_points(
    space: Space,
    keys: &[Vec<f64>],
    variant: Variant,
    n: usize,
    split_halves: bool,
) -> Result<Vec<PointSpec>, FigureError> {
    let p: Vec<Coords> = keys
        .iter()
        .map(|k| Point::normalized(space, k).map(|p| p.coords()))
        .collect::<Result<_, _>>()?;
    let arc = Arc::new(space, p[0], p[1]).map_err(|e| FigureError::Arc(e.to_string()))?;
    let mut out = Vec::new();
    sample_arc(&arc, variant, n, 0..n + 1, &mut out);
    Ok(out
        .iter()
        .enumerate()
        .map(|(k, q)| PointSpec {
            at: [q[1], q[2], q[3]],
            color: Some(if split_halves && k > n / 2 {
                "#1f77b4".into()
            } else {
                "#d62728".into()
            }),
            radius: Some(if space.is_minkowski() { 0.05 } else { 0.03 }),
            label: None,
        })
        .collect())
}

fn samples_figure(
    title: &str,
    sp: Space,
    keys: Vec<Vec<f64>>,
    variant: Variant,
    split_halves: bool,
) -> Result<SceneFile, FigureError> {
    let space = sp;
    let surf = SurfaceKind::of(sp);
    let mut c = curve(space, Method::Slerp, keys.clone());
    c.variant = Some(variant);
    c.radius = Some(if sp.is_minkowski() { 0.014 } else { 0.008 });
    c.color = Some("#555555".into());
    let mut s = scene(title, vec![surface(surf)], vec![c]);
    s.point = sample_points(sp, &keys, variant, 10, split_halves)?;
    if sp.is_minkowski() {
        s.camera = minkowski_camera();
    }
    Ok(s)
}

fn gram_schmidt_figure() -> SceneFile {
    let k = sphere_two();
    let q0 = DVec3::from_slice(&k[0]);
    let q1 = DVec3::from_slice(&k[1]);
    let qr = (q1 - q0.dot(q1) * q0).normalize();
    let mut circle = Vec::new();
    for i in 0..=128 {
        let a = i as f64 / 128.0 * std::f64::consts::TAU;
        let p = q0 * a.cos() + qr * a.sin();
        circle.push(p.to_array());
    }
    let m = 0.12;
    let corner = vec![
        (q0 * m).to_array(),
        (q0 * m + qr * m).to_array(),
        (qr * m).to_array(),
    ];
    let mut c = curve(Space::Sphere, Method::Slerp, k.clone());
    c.show_keys = Some(false);
    c.label = Some("slerp arc".into());
    let mut s = scene(
        "Fig. 2.2 — Gram–Schmidt: q_r = (q₁ − (q₀·q₁) q₀)/‖q₁ − (q₀·q₁) q₀‖ is orthogonal to q₀ in the plane of q₀, q₁",
        vec![SurfaceSpec { opacity: Some(0.15), ..surface(SurfaceKind::Sphere) }, SurfaceSpec {
            kind: SurfaceKind::Plane,
            center: Some([0.0; 3]),
            u: Some(q0.to_array()),
            v: Some(qr.to_array()),
            half: Some(1.15),
            step: Some(0.25),
            opacity: Some(0.18),
            color: Some("#c0c8e0".into()),
            ..SurfaceSpec::new(SurfaceKind::Plane)
        }],
        vec![c],
    );
    s.polyline = vec![
        PolylineSpec {
            points: circle,
            color: Some("#777777".into()),
            radius: Some(0.005),
            style: None,
            label: Some("great circle through q₀, q₁".into()),
        },
        PolylineSpec {
            points: corner,
            color: Some("#222222".into()),
            radius: Some(0.004),
            style: None,
            label: None,
        },
    ];
    let n = q0.cross(qr);
    let eye = (n * 1.0 + (q0 + qr).normalize() * 0.45 + DVec3::Z * 0.2).normalize() * 5.2;
    s.camera = Some(CameraSpec {
        eye: Some(eye.to_array()),
        target: Some((q0 * 0.1 + qr * 0.25).to_array()),
        up: Some([0.0, 0.0, 1.0]),
        fov: Some(30.0),
        ..Default::default()
    });
    s.arrow = vec![
        ArrowSpec {
            from: [0.0; 3],
            to: q0.to_array(),
            color: Some("#222222".into()),
            radius: Some(0.012),
            label: Some("q₀".into()),
        },
        ArrowSpec {
            from: [0.0; 3],
            to: q1.to_array(),
            color: Some("#1f77b4".into()),
            radius: Some(0.012),
            label: Some("q₁".into()),
        },
        ArrowSpec {
            from: [0.0; 3],
            to: qr.to_array(),
            color: Some("#2ca02c".into()),
            radius: Some(0.012),
            label: Some("q_r".into()),
        },
        ArrowSpec {
            from: (q0 * q0.dot(q1)).to_array(),
            to: q1.to_array(),
            color: Some("#9467bd".into()),
            radius: Some(0.006),
            label: None,
        },
    ];
    s.point = vec![PointSpec {
        at: (q0 * q0.dot(q1) * 0.5 + q1 * 0.5).to_array(),
        color: Some("#9467bd".into()),
        radius: Some(0.001),
        label: Some("q₁ − (q₀·q₁)q₀".into()),
    }];
    s
}

/// Chapter 4, panel b: the projection plane with the projected piecewise curve, the control
/// polygon and the Bézier curve in it.
fn chapter4_plane(
    title: &str,
    space: Space,
    keys: Vec<Vec<f64>>,
) -> Result<SceneFile, FigureError> {
    let bz = scene::bezier_parts(space, &keys)?;
    let chart = bz.chart();
    let (b0, b1) = chart.plane_basis();
    let to3 = |v: [f64; 2]| (b0 * v[0] + b1 * v[1]).to_array();
    let pw = bz.piecewise()?;
    let (_, pts) = scene::sampled(&pw, 64)?;
    let projected: Vec<[f64; 3]> = pts.iter().map(|p| to3(chart.project(p))).collect();
    let control: Vec<[f64; 3]> = bz.spline().control().iter().map(|v| to3(*v)).collect();
    let smooth: Vec<[f64; 3]> = (0..=256)
        .map(|i| to3(bz.plane_point(i as f64 / 256.0 * (keys.len() - 1) as f64)))
        .collect();
    let surf_kind = SurfaceKind::of(space);
    let r = if space.is_minkowski() { 0.02 } else { 0.01 };
    let reach = bz
        .spline()
        .control()
        .iter()
        .map(|v| v[0].abs().max(v[1].abs()))
        .fold(0.0, f64::max);
    let half = match space {
        Space::Sphere => 1.2,
        _ => reach * 1.25 + 0.2,
    };
    let mut gray_curve = curve(space, Method::Slerp, keys.clone());
    gray(&mut gray_curve);
    gray_curve.label = Some("piecewise geodesics on the surface".into());
    let mut s = scene(
        title,
        vec![
            SurfaceSpec {
                opacity: Some(0.3),
                grid: Some(false),
                ..surface(surf_kind)
            },
            SurfaceSpec {
                kind: SurfaceKind::Plane,
                center: Some([0.0; 3]),
                u: Some(b0.to_array()),
                v: Some(b1.to_array()),
                half: Some(half),
                step: Some(0.5),
                opacity: Some(0.22),
                color: Some("#c8d0e8".into()),
                ..SurfaceSpec::new(SurfaceKind::Plane)
            },
        ],
        vec![gray_curve],
    );
    s.polyline = vec![
        PolylineSpec {
            points: projected,
            color: Some("#c3a6e3".into()),
            radius: Some(r * 1.7),
            style: None,
            label: Some("projected onto the plane".into()),
        },
        PolylineSpec {
            points: control.clone(),
            color: Some("#1f3f8f".into()),
            radius: Some(r * 0.45),
            style: None,
            label: Some("control polygon P₀…P₃".into()),
        },
        PolylineSpec {
            points: smooth,
            color: Some("#d62728".into()),
            radius: Some(r * 1.3),
            style: None,
            label: Some("cubic Bézier (4.4) in the plane".into()),
        },
    ];
    for (i, (k, c)) in keys.iter().zip(&control).enumerate() {
        let kp = Point::normalized(space, k)?.coords();
        s.polyline.push(PolylineSpec {
            points: vec![[kp[1], kp[2], kp[3]], *c],
            color: Some("#b0b0b0".into()),
            radius: Some(r * 0.3),
            style: None,
            label: None,
        });
        s.point.push(PointSpec {
            at: *c,
            color: Some("#1f3f8f".into()),
            radius: Some(r * 2.5),
            label: Some(format!("P{}", scene::subscript(i))),
        });
    }
    // the control polygon and its points lifted off the plane towards the eye, so that the
    // projected curve under them stays in sight
    let n = b0.cross(b1).normalize();
    let mut probe = s.clone();
    probe.size = Some([FIGURE_SIZE, FIGURE_SIZE]);
    let eye = scene::build(&probe)?.camera.eye;
    let lift = n * if eye.dot(n) >= 0.0 { 1.0 } else { -1.0 } * f64::from(r) * 2.2;
    let up = |p: [f64; 3]| (DVec3::from(p) + lift).to_array();
    s.polyline[1].points = s.polyline[1].points.iter().map(|p| up(*p)).collect();
    for p in &mut s.point {
        p.at = up(p.at);
    }
    Ok(s)
}

fn chapter4_panels(
    fig: &'static str,
    space: Space,
    keys: Vec<Vec<f64>>,
    name: &str,
) -> Result<Vec<Panel>, FigureError> {
    let surf = SurfaceKind::of(space);
    let cam: Option<CameraSpec> = None;
    let mut pw = curve(space, Method::Slerp, keys.clone());
    pw.label = Some("piecewise geodesic interpolation".into());
    let mut a = scene(
        &format!("Fig. {fig}a — {name}: four keys with piecewise geodesic interpolation"),
        vec![surface(surf)],
        vec![pw],
    );
    a.camera = cam.clone();
    let b = chapter4_plane(&format!("Fig. {fig}b — projected one to one onto a plane and smoothed there by a cubic Bézier curve"), space, keys.clone())?;
    let mut g = curve(space, Method::Slerp, keys.clone());
    gray(&mut g);
    g.show_keys = Some(false);
    let mut bz = curve(space, Method::Bezier, keys.clone());
    bz.label = Some("smoothed curve lifted back onto the surface".into());
    let mut c = scene(
        &format!("Fig. {fig}c — the smoothed curve lifted back onto {name}"),
        vec![surface(surf)],
        vec![bz, g],
    );
    c.camera = cam;
    share_camera(&mut [&mut a, &mut c])?;
    Ok(vec![
        Panel {
            id: format!("{fig}a"),
            slug: "keys-piecewise",
            kind: PanelKind::Scene(Box::new(a)),
        },
        Panel {
            id: format!("{fig}b"),
            slug: "projected-bezier",
            kind: PanelKind::Scene(Box::new(b)),
        },
        Panel {
            id: format!("{fig}c"),
            slug: "lifted",
            kind: PanelKind::Scene(Box::new(c)),
        },
    ])
}

fn squad_panels(
    fig: &'static str,
    space: Space,
    keys: Vec<Vec<f64>>,
) -> Result<Vec<Panel>, FigureError> {
    let surf = SurfaceKind::of(space);
    let minkowski = space.is_minkowski();
    let cam = if minkowski { minkowski_camera() } else { None };
    let word = if minkowski { "MSquad" } else { "squad" };
    let geo = if minkowski { "MSlerp" } else { "slerp" };
    let mut out = Vec::new();
    let mk = |title: String, curves: Vec<CurveSpec>| {
        let mut s = scene(&title, vec![surface(surf)], curves);
        s.camera = cam.clone();
        s
    };
    let mut pw = curve(space, Method::Slerp, keys.clone());
    pw.label = Some(format!("piecewise {geo} through the keys"));
    let panels: Vec<(&str, &str, SceneFile)> = if minkowski {
        let mut inner = curve(space, Method::Squad, keys.clone());
        inner.show_inner = Some(true);
        inner.hide_curve = Some(true);
        inner.show_keys = Some(false);
        inner.label = Some("inner quadrangle points s_i and their MSlerp".into());
        inner.color = Some("#ff7f0e".into());
        let mut inner_alone = inner.clone();
        inner_alone.show_keys = Some(true);
        inner_alone.key_labels = Some(true);
        let mut comb_pw = pw.clone();
        gray(&mut comb_pw);
        comb_pw.label = Some(format!("piecewise {geo} (keys)"));
        let mut smooth = curve(space, Method::Squad, keys.clone());
        smooth.show_inner = Some(true);
        smooth.label = Some(format!("{word} with its inner quadrangle points"));
        let mut sq = curve(space, Method::Squad, keys.clone());
        sq.label = Some(word.into());
        vec![
            ("a", "keys-piecewise", mk(format!("Fig. {fig}a — {word}: four keys on the hyperbolic sphere with piecewise {geo}"), vec![pw.clone()])),
            ("b", "inner-quadrangle-points", mk(format!("Fig. {fig}b — the inner quadrangle points s_i (s₀ = q₀, s₃ = q₃) and the {geo} through them"), vec![inner_alone])),
            ("c", "combination", mk(format!("Fig. {fig}c — keys and inner quadrangle interpolation combined"), vec![comb_pw, inner])),
            ("d", "smoothed", mk(format!("Fig. {fig}d — the curve smoothed by the inner quadrangle points"), vec![smooth])),
            ("e", "msquad", mk(format!("Fig. {fig}e — the {word} curve"), vec![sq])),
        ]
    } else {
        let mut comb_pw = pw.clone();
        gray(&mut comb_pw);
        comb_pw.label = Some(format!("piecewise {geo} (keys)"));
        let mut inner = curve(space, Method::Squad, keys.clone());
        inner.show_inner = Some(true);
        inner.hide_curve = Some(true);
        inner.show_keys = Some(false);
        inner.label = Some("inner quadrangle points s_i and their slerp".into());
        inner.color = Some("#ff7f0e".into());
        let mut smooth = curve(space, Method::Squad, keys.clone());
        smooth.show_inner = Some(true);
        smooth.label = Some(format!("{word} with its inner quadrangle points"));
        let mut sq = curve(space, Method::Squad, keys.clone());
        sq.label = Some(word.into());
        vec![
            (
                "a",
                "keys-piecewise",
                mk(
                    format!("Fig. {fig}a — {word}: four keys on the sphere with piecewise {geo}"),
                    vec![pw],
                ),
            ),
            (
                "b",
                "keys-and-inner-quadrangle",
                mk(
                    format!("Fig. {fig}b — keys and the inner quadrangle interpolation combined"),
                    vec![comb_pw, inner],
                ),
            ),
            (
                "c",
                "smoothed-with-inner-points",
                mk(
                    format!("Fig. {fig}c — the curve smoothed by the inner quadrangle points"),
                    vec![smooth],
                ),
            ),
            (
                "d",
                "squad",
                mk(format!("Fig. {fig}d — the {word} curve"), vec![sq]),
            ),
        ]
    };
    let mut panels = panels;
    share_camera(&mut panels.iter_mut().map(|p| &mut p.2).collect::<Vec<_>>())?;
    for (p, slug, s) in panels {
        out.push(Panel {
            id: format!("{fig}{p}"),
            slug,
            kind: PanelKind::Scene(Box::new(s)),
        });
    }
    if minkowski {
        let sq = curve(space, Method::Squad, keys);
        let f = scene("", vec![], vec![sq]);
        out.push(Panel {
            id: format!("{fig}f"),
            slug: "angular-velocity",
            kind: PanelKind::Plot(velocity_plot(
                &format!("Fig. {fig}f — angular velocity of {word}"),
                &f,
                &[
                    (
                        Metric::Minkowski,
                        "‖q_{i+1} − q_i‖ in the Lorentz norm (thesis)",
                    ),
                    (Metric::Euclidean, "Euclidean coordinate norm (comparison)"),
                ],
            )?),
        });
    }
    Ok(out)
}

/// Why a figure could not be made: each variant the error of the step that failed, with its
/// own text.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FigureError {
    /// The scene of a plot's panel does not build (boxed: a scene error is large).
    #[error(transparent)]
    Scene(Box<SceneError>),
    /// The scene of the 3-D panel `id` does not build: `figure {id}: {error}`.
    #[error("figure {id}: {error}")]
    Panel { id: String, error: Box<SceneError> },
    /// The arc of a figure's sample points could not be made.
    #[error("a figure's arc: {0}")]
    Arc(String),
    /// A curve of a figure could not be built or sampled (the chapter-4 projection planes).
    #[error(transparent)]
    Curve(#[from] slerpscope_core::Error),
    /// A 3-D panel could not be painted.
    #[error(transparent)]
    Paint(#[from] crate::render::PaintError),
    /// A plot could not be drawn.
    #[error(transparent)]
    Plot(#[from] crate::render::plot::PlotError),
    /// A 3-D panel could not be drawn as SVG.
    #[error(transparent)]
    Svg(#[from] crate::render::svg::SvgError),
}

impl From<SceneError> for FigureError {
    fn from(e: SceneError) -> FigureError {
        FigureError::Scene(Box::new(e))
    }
}

impl From<FigureError> for String {
    fn from(e: FigureError) -> String {
        e.to_string()
    }
}

/// The ids of the thesis's panels, in order.
pub const IDS: [&str; 37] = [
    "2.1a", "2.1b", "2.2", "2.3", "2.4", "2.5", "2.6a", "2.6b", "2.7a", "2.7b", "2.8a", "2.8b",
    "2.8c", "2.8d", "3.1a", "3.1b", "3.1c", "3.2", "3.3", "3.4", "3.5a", "3.5b", "3.6a", "3.6b",
    "3.6c", "3.6d", "3.6e", "3.6f", "4.1a", "4.1b", "4.1c", "4.2a", "4.2b", "4.2c", "4.3a", "4.3b",
    "4.3c",
];

/// All panels of the thesis's Figs. 2.1–4.3, in order.
///
/// # Errors
/// A figure's scene, curve or plot that cannot be built (none can: the figures are fixed; an
/// error is a bug).
pub fn all() -> Result<Vec<Panel>, FigureError> {
    panels(&|_| true)
}

/// The panels `ids` (of [`IDS`], or a figure's id for all its panels: see [`selects`]), in
/// the figures' order: only their figures are built (a
/// figure's panels share a camera, so a panel is built with its figure's others, which are
/// then left out). Ids that are no panel are ignored.
///
/// # Errors
/// As [`all`].
pub fn only(ids: &[&str]) -> Result<Vec<Panel>, FigureError> {
    let mut v = panels(&|figure| ids.iter().any(|id| id.starts_with(figure)))?;
    v.retain(|p| ids.iter().any(|id| selects(id, &p.id)));
    Ok(v)
}

/// Whether `id` names the panel `panel`: its own id (`2.8c`, `2.2`), or its figure's (`2.8`
/// names 2.8a … 2.8d).
#[must_use]
pub fn selects(id: &str, panel: &str) -> bool {
    panel == id
        || panel
            .strip_prefix(id)
            .is_some_and(|rest| rest.len() == 1 && rest.chars().all(|c| c.is_ascii_lowercase()))
}

/// The panels of the figures (`"2.1"`, …) that `wanted` accepts.
fn panels(wanted: &dyn Fn(&str) -> bool) -> Result<Vec<Panel>, FigureError> {
    let want = |figures: &[&str]| figures.iter().any(|f| wanted(f));
    let mut v = Vec::new();
    let scene_panel = |id: &str, slug: &'static str, s: SceneFile| Panel {
        id: id.into(),
        slug,
        kind: PanelKind::Scene(Box::new(s)),
    };
    if want(&["2.1"]) {
        let mut c = curve(Space::Sphere, Method::Slerp, sphere_two());
        c.label = Some("slerp(q₀, q₁, h)".into());
        let s21 = scene(
            "Fig. 2.1a — slerp between two quaternions on the sphere",
            vec![surface(SurfaceKind::Sphere)],
            vec![c],
        );
        v.push(Panel {
            id: "2.1b".into(),
            slug: "angular-velocity",
            kind: PanelKind::Plot(velocity_plot(
                "Fig. 2.1b — angular velocity of slerp: constant",
                &s21,
                &[(Metric::Euclidean, "V(q_i)")],
            )?),
        });
        v.insert(0, scene_panel("2.1a", "slerp-two-keys", s21));
    }
    if want(&["2.2"]) {
        v.push(scene_panel("2.2", "gram-schmidt", gram_schmidt_figure()));
    }
    if want(&["2.3"]) {
        v.push(scene_panel(
            "2.3",
            "gram-schmidt-slerp",
            samples_figure(
                "Fig. 2.3 — fast slerp by Gram–Schmidt (2.18), N = 10 samples",
                Space::Sphere,
                sphere_two(),
                Variant::GramSchmidt,
                false,
            )?,
        ));
    }
    if want(&["2.4"]) {
        v.push(scene_panel(
            "2.4",
            "de-moivre-slerp",
            samples_figure(
                "Fig. 2.4 — slerp by De Moivre: q(n) = (q₀, q_r)·Zⁿ (2.23), N = 10",
                Space::Sphere,
                sphere_two(),
                Variant::DeMoivre,
                false,
            )?,
        ));
    }
    if want(&["2.5"]) {
        v.push(scene_panel(
            "2.5",
            "fast-de-moivre-slerp",
            samples_figure(
                "Fig. 2.5 — fast De Moivre (Leeney): red q(k), blue q(N−k) from the same Zᵏ",
                Space::Sphere,
                sphere_two(),
                Variant::FastDeMoivre,
                true,
            )?,
        ));
    }
    if want(&["2.6", "2.7"]) {
        // 2.6 / 2.7: 12 samples per segment, each segment labelled with its count; the plots
        // against the sample index, so that the samples moving between segments read at a glance
        let mut pw = curve(Space::Sphere, Method::Slerp, sphere_four());
        pw.show_samples = Some(true);
        pw.samples = Some(12);
        pw.radius = Some(0.01);
        pw.label = Some("piecewise slerp, 12 samples per segment".into());
        let mut s26 = scene(
            "Fig. 2.6a — piecewise slerp through four keys: 12 samples on every segment",
            vec![surface(SurfaceKind::Sphere)],
            vec![pw.clone()],
        );
        let mut rp = pw.clone();
        rp.reparam = Some(true);
        rp.color = Some("#1f77b4".into());
        rp.label = Some("reparametrised: samples in proportion to angle".into());
        let mut s27 = scene(
            "Fig. 2.7a — the same 36 samples reparametrised: in proportion to each segment's angle",
            vec![surface(SurfaceKind::Sphere)],
            vec![rp],
        );
        s26.point = segment_counts(&s26)?;
        s27.point = segment_counts(&s27)?;
        share_camera(&mut [&mut s26, &mut s27])?;
        // the plots from 64 samples per segment (whole samples per segment round the
        // reparametrisation's proportions less visibly than 12 do)
        let fine = |f: &SceneFile| {
            let mut f = f.clone();
            f.curve[0].samples = Some(64);
            f.point.clear();
            f
        };
        let grey = Color::from_u8(0x8a, 0x8a, 0x8a);
        let p26 = velocity_index_plot(
            "Fig. 2.6b — angular velocity: discontinuous at the keys",
            &[(
                &fine(&s26),
                "piecewise slerp, 64 samples per segment",
                PALETTE[0],
            )],
        )?;
        let p27 = velocity_index_plot(
            "Fig. 2.7b — after reparametrisation: constant up to whole samples (Fig. 2.6b in grey)",
            &[
                (&fine(&s26), "piecewise slerp (Fig. 2.6b)", grey),
                (
                    &fine(&s27),
                    "reparametrised: samples in proportion to angle",
                    PALETTE[1],
                ),
            ],
        )?;
        v.push(scene_panel("2.6a", "piecewise-slerp", s26));
        v.push(Panel {
            id: "2.6b".into(),
            slug: "angular-velocity",
            kind: PanelKind::Plot(p26),
        });
        v.push(scene_panel("2.7a", "reparametrised", s27));
        v.push(Panel {
            id: "2.7b".into(),
            slug: "angular-velocity",
            kind: PanelKind::Plot(p27),
        });
    }
    if want(&["2.8"]) {
        v.extend(squad_panels("2.8", Space::Sphere, sphere_four())?);
    }
    if want(&["3.1"]) {
        let mut c = curve(Space::Hyperbolic, Method::Slerp, hyp_two());
        c.label = Some("MSlerp(q₀, q₁, h)".into());
        let mut s31 = scene(
            "Fig. 3.1a — MSlerp between two keys on the hyperbolic sphere H₀²",
            vec![surface(SurfaceKind::Hyperbolic)],
            vec![c],
        );
        s31.camera = minkowski_camera();
        let mut s31b = from_inside(s31.clone(), &hyp_two());
        s31b.title = Some("Fig. 3.1b — the same seen from inside the hyperbolic sphere".into());
        let p31 = velocity_plot(
            "Fig. 3.1c — angular velocity of MSlerp",
            &s31,
            &[
                (
                    Metric::Minkowski,
                    "‖q_{i+1} − q_i‖ in the Lorentz norm (thesis)",
                ),
                (Metric::Euclidean, "Euclidean coordinate norm (comparison)"),
            ],
        )?;
        v.push(scene_panel("3.1a", "mslerp-two-keys", s31));
        v.push(scene_panel("3.1b", "from-inside", s31b));
        v.push(Panel {
            id: "3.1c".into(),
            slug: "angular-velocity",
            kind: PanelKind::Plot(p31),
        });
    }
    if want(&["3.2"]) {
        v.push(scene_panel(
            "3.2",
            "gram-schmidt-mslerp",
            samples_figure(
                "Fig. 3.2 — fast MSlerp by Gram–Schmidt (3.18) on H₀², N = 10",
                Space::Hyperbolic,
                hyp_two(),
                Variant::GramSchmidt,
                false,
            )?,
        ));
    }
    if want(&["3.3"]) {
        v.push(scene_panel(
            "3.3",
            "de-moivre-mslerp",
            samples_figure(
                "Fig. 3.3 — MSlerp by De Moivre with Z = cosh k_φ + j sinh k_φ (3.19–3.25)",
                Space::Hyperbolic,
                hyp_two(),
                Variant::DeMoivre,
                false,
            )?,
        ));
    }
    if want(&["3.4"]) {
        v.push(scene_panel(
            "3.4",
            "fast-de-moivre-mslerp",
            samples_figure(
                "Fig. 3.4 — fast De Moivre MSlerp: red q(k), blue q(N−k)",
                Space::Hyperbolic,
                hyp_two(),
                Variant::FastDeMoivre,
                true,
            )?,
        ));
    }
    if want(&["3.5"]) {
        let mut c = curve(Space::Hyperbolic, Method::Slerp, hyp_four());
        c.label = Some("piecewise MSlerp".into());
        let mut s35 = scene(
            "Fig. 3.5a — piecewise MSlerp through four keys on H₀²",
            vec![surface(SurfaceKind::Hyperbolic)],
            vec![c],
        );
        s35.camera = minkowski_camera();
        let mut s35b = from_inside(s35.clone(), &hyp_four());
        s35b.title = Some("Fig. 3.5b — the same seen from inside".into());
        v.push(scene_panel("3.5a", "piecewise-mslerp", s35));
        v.push(scene_panel("3.5b", "from-inside", s35b));
    }
    if want(&["3.6"]) {
        v.extend(squad_panels("3.6", Space::Hyperbolic, hyp_four())?);
    }
    if want(&["4.1"]) {
        v.extend(chapter4_panels(
            "4.1",
            Space::Lorentzian,
            desitter_four(),
            "the Lorentzian sphere S₁²",
        )?);
    }
    if want(&["4.2"]) {
        v.extend(chapter4_panels(
            "4.2",
            Space::Hyperbolic,
            hyp_four(),
            "the hyperbolic sphere H₀²",
        )?);
    }
    if want(&["4.3"]) {
        v.extend(chapter4_panels(
            "4.3",
            Space::Sphere,
            sphere_four(),
            "the sphere S²",
        )?);
    }
    Ok(v)
}

/// A panel made ready to paint at a size: its scene built (the CPU's part), or its plot.
pub enum Prepared {
    Scene(Box<Built>),
    Plot(Plot),
}

/// Builds `panel` at `size` without a GPU (the 3-D panels are square), for [`paint`].
///
/// # Errors
/// [`FigureError::Panel`]: the panel's scene does not build at `size`.
pub fn prepare(panel: &Panel, size: u32) -> Result<Prepared, FigureError> {
    prepare_with(panel, size, None)
}

/// [`prepare`], with the scene's curves evaluated on `backend` where it is given.
fn prepare_with(
    panel: &Panel,
    size: u32,
    backend: Option<scene::Backend>,
) -> Result<Prepared, FigureError> {
    match &panel.kind {
        PanelKind::Scene(s) => {
            let mut s = (**s).clone();
            s.size = Some([size, size]);
            if backend.is_some() {
                s.backend = backend;
            }
            let b = scene::build(&s).map_err(|e| FigureError::Panel {
                id: panel.id.clone(),
                error: Box::new(e),
            })?;
            Ok(Prepared::Scene(Box::new(b)))
        }
        PanelKind::Plot(p) => {
            let mut p = p.clone();
            p.size = (size, size * 7 / 10);
            Ok(Prepared::Plot(p))
        }
    }
}

/// Paints a [`prepare`]d panel: RGBA8 pixels, width, height.
///
/// # Errors
/// [`FigureError::Paint`], [`FigureError::Plot`]: it cannot be painted or drawn.
pub fn paint(
    painter: &crate::render::Painter,
    prepared: &Prepared,
) -> Result<(Vec<u8>, u32, u32), FigureError> {
    match prepared {
        Prepared::Scene(b) => Ok((painter.paint(b)?, b.size.0, b.size.1)),
        Prepared::Plot(p) => Ok((p.rgba()?, p.size.0, p.size.1)),
    }
}

/// Renders a panel at `size` (the 3-D panels are square): [`prepare`], then [`paint`].
///
/// # Errors
/// [`FigureError::Panel`]: the panel's scene does not build at `size`;
/// [`FigureError::Paint`], [`FigureError::Plot`]: it cannot be painted or drawn.
pub fn render_panel(
    painter: &crate::render::Painter,
    panel: &Panel,
    size: u32,
) -> Result<(Vec<u8>, u32, u32), FigureError> {
    paint(painter, &prepare(panel, size)?)
}

/// A panel at `size` as an SVG document: a 3-D panel drawn by [`crate::render::svg::scene_svg`]
/// from curves sampled on the CPU, a plot by plotters.
///
/// # Errors
/// [`FigureError::Panel`]: the panel's scene does not build at `size`;
/// [`FigureError::Svg`], [`FigureError::Plot`]: it cannot be drawn.
pub fn panel_svg(panel: &Panel, size: u32) -> Result<String, FigureError> {
    match prepare_with(panel, size, Some(scene::Backend::Cpu))? {
        Prepared::Scene(b) => Ok(crate::render::svg::scene_svg(&b)?),
        Prepared::Plot(p) => Ok(p.svg()?),
    }
}

/// The camera of a 3-D panel (for tests).
pub fn camera_of(panel: &Panel) -> Option<Camera> {
    match &panel.kind {
        PanelKind::Scene(s) => scene::build(s).ok().map(|b| b.camera),
        PanelKind::Plot(_) => None,
    }
}

#[cfg(test)]
mod tests {
    /// [`super::IDS`] lists the panels [`super::all`] builds, in its order, and
    /// [`super::only`] builds each alone and any pair in order.
    #[test]
    fn the_ids_are_the_panels() {
        let all = super::all().unwrap();
        assert_eq!(
            all.iter().map(|p| p.id.as_str()).collect::<Vec<_>>(),
            super::IDS
        );
        for id in super::IDS {
            let one = super::only(&[id]).unwrap();
            assert_eq!(one.iter().map(|p| p.id.as_str()).collect::<Vec<_>>(), [id]);
        }
        let two = super::only(&["4.3c", "2.1b"]).unwrap();
        assert_eq!(
            two.iter().map(|p| p.id.as_str()).collect::<Vec<_>>(),
            ["2.1b", "4.3c"]
        );
    }
}
