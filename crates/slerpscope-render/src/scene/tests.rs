//! The scene model without a GPU: parsing into typed words, the errors users see, validation,
//! curve building and camera fitting.

use super::*;
use crate::camera::Projection;
use crate::mesh;
use slerpscope_core::{CurveRequest, Method, Space, Variant};

const ARC: &str =
    "[[curve]]\nspace = \"sphere\"\nmethod = \"slerp\"\nkeys = [[1, 0, 0], [0, 1, 0]]\n";

fn err(text: &str) -> String {
    match parse(text) {
        Ok(f) => build(&f)
            .map(|_| ())
            .expect_err("the scene should be refused")
            .locate(text)
            .to_string(),
        Err(e) => e.to_string(),
    }
}

#[test]
fn words_parse_into_typed_enums() {
    let f = parse(
        "backend = \"gpu\"\n[camera]\nprojection = \"orthographic\"\n[[surface]]\nkind = \"light-cone\"\n[[curve]]\nspace = \"quaternion\"\nmethod = \"squad\"\nvariant = \"fast-de-moivre\"\nkeys = [[1,0,0,0],[0,1,0,0]]\ncolor_by = \"segment\"\nstyle = \"line\"\nview = \"stereographic\"\n[model]\nkind = \"triad\"\n[plot]\nmetric = \"intrinsic\"\n",
    )
    .unwrap();
    assert_eq!(f.backend, Some(Backend::Gpu));
    assert_eq!(
        f.camera.unwrap().projection,
        Some(ProjectionKind::Orthographic)
    );
    assert_eq!(f.surface[0].kind, SurfaceKind::LightCone);
    let c = &f.curve[0];
    assert_eq!((c.space, c.method), (Space::Quaternion, Method::Squad));
    assert_eq!(c.variant, Some(Variant::FastDeMoivre));
    assert_eq!(c.color_by, Some(ColorBy::Segment));
    assert_eq!(c.style, Some(Style::Line));
    assert_eq!(c.view, Some(View::Stereographic));
    assert_eq!(f.model.unwrap().kind, Some(ModelKind::Triad));
    assert_eq!(f.plot.unwrap().metric, Some(Metric::Intrinsic));
    for k in SurfaceKind::ALL {
        assert_eq!(k.name().parse::<SurfaceKind>(), Ok(*k));
    }
}

#[test]
fn unknown_words_are_refused_with_their_line_and_the_names_expected() {
    assert_eq!(
        err(&format!("{ARC}style = \"dotted\"\n")),
        "line 5, column 9: 'dotted' is not a style; expected tube or line"
    );
    assert_eq!(
        err("[[surface]]\nkind = \"torus\"\n"),
        "line 2, column 8: 'torus' is not a surface; expected sphere, hyperbolic, lorentzian, light-cone or plane"
    );
    assert_eq!(
        err("[[curve]]\nspace = \"sphere\"\nmethod = \"nlerp\"\nkeys = [[1, 0, 0], [0, 1, 0]]\n"),
        "line 3, column 10: unknown method 'nlerp'; expected one of slerp, squad, bezier, spline, lerp"
    );
}

#[test]
fn errors_name_the_key_the_value_and_the_line() {
    assert_eq!(
        err(&format!("{ARC}radius = -1.0\n")),
        "curve[0].radius: -1 is not possible; expected a number above 0 and at most 1000000 (line 5)"
    );
    assert!(err("[[surface]]\nkind = \"sphere\"\ncolor = \"#zz\"\n")
        .starts_with("surface[0].color: '#zz' is not a colour"));
    assert_eq!(
        err(&format!("{ARC}view = \"stereographic\"\n")),
        "curve[0].view: 'stereographic' is not a view; expected trace, or stereographic for quaternion curves (line 5)"
    );
    let e =
        err("[[curve]]\nspace = \"sphere\"\nmethod = \"slerp\"\nkeys = [[1, 0, 0], [0, 2, 0]]\n");
    assert!(
        e.starts_with("curve[0].keys: key 1 (0,2,0) is not a point of the unit sphere")
            && e.contains("(set normalize = true to project keys onto the quadric)")
            && e.ends_with("(line 4)"),
        "{e}"
    );
    let e = build(&parse(&format!("{ARC}radius = -1.0\n")).unwrap()).unwrap_err();
    assert_eq!(e.key(), Some("curve[0].radius"));
    assert!(matches!(e.kind(), SceneErrorKind::Range { value, .. } if value == "-1"));
}

#[test]
fn validate_rejects_non_finite_numbers() {
    let mut f = parse(ARC).unwrap();
    f.point.push(PointSpec {
        at: [f64::NAN, 0.0, 0.0],
        ..Default::default()
    });
    let e = validate(&f).unwrap_err();
    assert_eq!(e.key(), Some("point[0].at"));
    assert!(e.to_string().contains("expected finite coordinates"), "{e}");
    let mut f = parse(ARC).unwrap();
    f.curve[0].upto = Some(f64::NAN);
    assert_eq!(validate(&f).unwrap_err().key(), Some("curve[0].upto"));
    let mut f = parse(ARC).unwrap();
    f.camera = Some(CameraSpec {
        eye: Some([f64::INFINITY, 0.0, 0.0]),
        ..Default::default()
    });
    assert_eq!(validate(&f).unwrap_err().key(), Some("camera.eye"));
}

#[test]
fn curves_are_sampled_as_their_request_says() {
    let b = build(&parse(ARC).unwrap()).unwrap();
    let c = &b.curves[0];
    assert_eq!(c.t.len(), CurveRequest::DEFAULT_SAMPLES + 1);
    assert_eq!(c.space, Space::Sphere);
    // a great circle from x to y: the middle sample is (1, 1, 0)/√2, drawn where it is
    let mid = c.positions[CurveRequest::DEFAULT_SAMPLES / 2];
    assert!((mid - DVec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-12);
    assert_eq!(c.keys_drawn, vec![DVec3::X, DVec3::Y]);
    let mut f = parse(&format!("{ARC}samples = 10\n")).unwrap();
    assert_eq!(build(&f).unwrap().curves[0].t.len(), 11);
    assert_eq!(f.curve[0].request().samples, 10);
    f.curve[0].samples = None;
    assert_eq!(f.curve[0].request(), {
        let mut r = CurveRequest::new(
            Space::Sphere,
            Method::Slerp,
            vec![vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 0.0]],
        );
        r.samples = CurveRequest::DEFAULT_SAMPLES;
        r
    });
    // one tube (CPU points) and two key balls
    assert_eq!(b.list.tubes.len(), 1);
    assert_eq!(b.list.tubes[0].0.len(), CurveRequest::DEFAULT_SAMPLES + 1);
    assert_eq!(b.list.meshes.len(), 2);
    assert_eq!(b.labels.len(), 2);
}

#[test]
fn group_curves_are_drawn_as_the_trace_of_the_reference_point() {
    let f = parse("[[curve]]\nspace = \"quaternion\"\nmethod = \"slerp\"\nkeys = [[1, 0, 0, 0], [0, 1, 0, 0]]\nsamples = 4\n").unwrap();
    let c = &build(&f).unwrap().curves[0];
    // q(t) = cos(πt/2) + sin(πt/2) i turns (0,0,1) about x by πt
    let end = c.positions.last().unwrap();
    assert!(
        (*end - DVec3::new(0.0, 0.0, -1.0)).length() < 1e-12,
        "{end}"
    );
    assert_eq!(c.reference, DVec3::Z);
}

#[test]
fn a_fitted_camera_sees_the_whole_box() {
    let mut list = crate::draw::DrawList::default();
    // a unit cube's corners as balls of radius 0
    let color = crate::color::Color::rgb(0.0, 0.0, 0.0);
    for i in 0..8 {
        let p = DVec3::new(
            (i & 1) as f64 * 2.0 - 1.0,
            (i >> 1 & 1) as f64 * 2.0 - 1.0,
            (i >> 2 & 1) as f64 * 2.0 - 1.0,
        );
        list.meshes.push(mesh::ball(p, 1e-6, color));
    }
    let spec = CameraSpec {
        direction: Some([1.0, 0.0, 0.0]),
        ..Default::default()
    };
    let cam = fit::camera_for(
        Some(&spec),
        &list,
        false,
        (100, 100),
        DVec3::ZERO,
        DVec3::ZERO,
        (0.0, 100.0),
        false,
    )
    .unwrap();
    assert!(cam.target.length() < 1e-6);
    assert!(cam.eye.y.abs() < 1e-9 && cam.eye.z.abs() < 1e-9 && cam.eye.x > 1.0);
    // the nearest face x = 1 spans ±1 at distance eye.x − 1: exactly the 30° field of view
    // less its 2% margin on each side (tan 15° · 0.96), up to the balls' radius (1e-6) and the
    // f32 vertices
    let half = (15f64.to_radians().tan() * 0.96) * (cam.eye.x - 1.0);
    assert!((half - 1.0).abs() < 1e-5, "{half}");
    // a legend band at the top and a caption band at the bottom: the box is framed between
    // them, centred in that window, and smaller
    let banded = fit::camera_for(
        Some(&spec),
        &list,
        false,
        (100, 100),
        DVec3::ZERO,
        DVec3::ZERO,
        (20.0, 90.0),
        false,
    )
    .unwrap();
    let (_, top, _) = banded.project(DVec3::new(1.0, 1.0, 1.0), 100, 100).unwrap();
    let (_, bottom, _) = banded
        .project(DVec3::new(1.0, 1.0, -1.0), 100, 100)
        .unwrap();
    // (centred to 1e-4 of the half-height: 0.005 px here)
    assert!(
        (top - 22.0).abs() < 0.01 && (bottom - 88.0).abs() < 0.01,
        "{top} {bottom}"
    );
    assert!(matches!(cam.projection, Projection::Perspective { .. }));
    let ortho = CameraSpec {
        projection: Some(ProjectionKind::Orthographic),
        ..spec
    };
    let cam = fit::camera_for(
        Some(&ortho),
        &list,
        false,
        (100, 100),
        DVec3::ZERO,
        DVec3::ZERO,
        (0.0, 100.0),
        false,
    )
    .unwrap();
    assert!(matches!(cam.projection, Projection::Orthographic { height } if height > 3.0));
}

#[test]
fn limits_are_refused_with_the_typed_error_in_the_scene_s_words() {
    use crate::limits;
    let e = validate(&parse(&format!("size = [12000, 12000]\n{ARC}")).unwrap()).unwrap_err();
    let want = limits::picture(12000, 12000).unwrap_err();
    assert_eq!(e.key(), Some("size"));
    assert_eq!(
        e.kind(),
        &SceneErrorKind::Limit {
            subject: Some("size = [12000, 12000]".into()),
            error: want,
        }
    );
    assert_eq!(
        e.to_string(),
        format!("size: {}", want.message("size = [12000, 12000]"))
    );
    let e = validate(&parse("size = [8000, 8000]\n[plot]\n").unwrap()).unwrap_err();
    let want = limits::picture(8000, 8000 + 3600).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "plot.height: {}",
            want.message("size = [8000, 8000] with its plot")
        )
    );
    let e = validate(&parse(&format!("{ARC}samples = 5000000\n")).unwrap()).unwrap_err();
    let want = limits::samples(5_000_001).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "curve[0].samples: {}",
            want.message("samples = 5000000 with 2 keys")
        )
    );
    let two = format!("{ARC}samples = 3000000\n{ARC}samples = 3000000\n");
    let e = validate(&parse(&two).unwrap()).unwrap_err();
    let want = limits::samples(6_000_002).unwrap_err();
    assert_eq!(e.key(), None);
    assert_eq!(
        e.to_string(),
        want.message("the curves and polylines of the scene together")
    );
}

#[test]
fn curves_take_key_times() {
    let f = parse(&format!("{ARC}times = [1, 3.5]\nsamples = 4\n")).unwrap();
    let b = build(&f).unwrap();
    assert_eq!(b.curves[0].t, vec![1.0, 1.625, 2.25, 2.875, 3.5]);
    assert_eq!(b.curves[0].key_times, vec![1.0, 3.5]);
    // checked as they are read, and one per key when the curve is built
    let e = err(&format!("{ARC}times = [0, 0]\n"));
    assert!(
        e.contains("times") && e.contains("key time 1 = 0 is not after key time 0 = 0"),
        "{e}"
    );
    let e = err(&format!("{ARC}times = [0, 1, 2]\n"));
    assert!(
        e.contains("curve[0]") && e.contains("3 key times for 2 keys"),
        "{e}"
    );
}

#[test]
fn the_key_times_example_plots_both_curves_in_key_time() {
    let f = parse(include_str!("../../data/times-squad-spline.toml")).unwrap();
    let mut f2 = f.clone();
    f2.backend = Some(Backend::Cpu);
    let b = build(&f2).unwrap();
    assert_eq!(b.curves.len(), 2);
    let times = [0.0, 0.4, 2.0, 2.5, 4.0];
    for c in &b.curves {
        assert_eq!(c.key_times, times);
        for (i, &t) in times.iter().enumerate() {
            assert_eq!(c.t[96 * i], t);
        }
    }
    let p = b.plot.as_ref().expect("the example has a plot");
    assert_eq!(p.series.len(), 2);
    assert_eq!(p.keys, times);
}
