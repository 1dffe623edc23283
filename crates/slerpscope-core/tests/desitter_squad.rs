//! MSquad on the de Sitter sphere S₁², which the thesis calls undefined (chapter 4's
//! introduction: "Split kuaterniyonların Lorentz küresi üzerinde grup yapısı olmadığı için
//! MSquad tanımlanmaz"): what slerpscope computes where the logarithms exist, and the error it
//! gives at each of the three places where they do not (see the rustdoc of `Squad`).

use slerpscope_core::{sample, Advice, Curve, Error, Point, SamplePlan, Space, Squad, Variant};

/// The point of S₁² at height `x` in direction `a`.
fn ds(x: f64, a: f64) -> Vec<f64> {
    let r = (1.0f64 + x * x).sqrt();
    vec![x, r * a.cos(), r * a.sin()]
}

fn squad(raw: &[Vec<f64>]) -> Result<Squad, Error> {
    let keys = Point::parse_keys(Space::Lorentzian, raw, true).unwrap();
    Squad::new(&keys, Variant::Sine)
}

fn lorentz(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    -a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

#[test]
fn msquad_on_de_sitter_where_the_logarithms_exist() {
    let s = squad(&[ds(-0.3, 0.0), ds(0.2, 0.6), ds(0.4, 1.3), ds(-0.1, 2.0)]).unwrap();
    let (t, pts) = sample(&s, &SamplePlan::uniform(3, 200).unwrap()).unwrap();
    for p in &pts {
        assert_eq!(p[0], 0.0);
        assert!((lorentz(p, p) - 1.0).abs() < 1e-14, "{p:?}");
    }
    // through every key
    for (i, k) in s.keys().iter().enumerate() {
        assert_eq!(pts[200 * i], *k, "key {i} at t = {}", t[200 * i]);
    }
    // the inner quadrangle points are points of S₁² as well
    for p in s.inner_points() {
        assert!((lorentz(p, p) - 1.0).abs() < 1e-14, "{p:?}");
    }
    // C¹ at the inner keys: the one-sided difference quotients agree to O(δ)
    for i in 1..3 {
        let d = 1e-6;
        let k = s.eval(i as f64).unwrap();
        let l = s.eval(i as f64 - d).unwrap();
        let r = s.eval(i as f64 + d).unwrap();
        for j in 1..4 {
            let (dl, dr) = ((k[j] - l[j]) / d, (r[j] - k[j]) / d);
            assert!((dl - dr).abs() < 1e-4, "key {i}: {dl} vs {dr}");
        }
    }
    // keys on one spacelike geodesic (the waist x = 0): the curve stays on it
    let w = squad(&[ds(0.0, 0.0), ds(0.0, 0.7), ds(0.0, 1.1), ds(0.0, 2.5)]).unwrap();
    let (_, pts) = sample(&w, &SamplePlan::uniform(3, 64).unwrap()).unwrap();
    assert!(pts.iter().all(|p| p[1].abs() < 1e-15), "{pts:?}");
    // and a timelike one (x, y) with z = 0
    let w = squad(&[ds(-1.0, 0.0), ds(0.0, 0.0), ds(0.5, 0.0), ds(2.0, 0.0)]).unwrap();
    let (_, pts) = sample(&w, &SamplePlan::uniform(3, 64).unwrap()).unwrap();
    assert!(pts.iter().all(|p| p[3].abs() < 1e-15), "{pts:?}");
}

#[test]
fn msquad_on_de_sitter_refuses_where_a_logarithm_is_missing() {
    // 1. consecutive keys with ⟨q_i, q_i+1⟩_L ≤ −1: no geodesic, no log(q_i⁻¹ q_i+1)
    let e = squad(&[ds(0.5, 0.0), ds(0.5, 3.0), ds(0.3, 1.0)]).unwrap_err();
    assert!(
        matches!(
            e,
            Error::KeyPair {
                first: 0,
                second: 1,
                ..
            }
        ),
        "{e:?}"
    );
    assert_eq!(e.advice(), Some(Advice::ProjectionMethod));
    // 2. inner quadrangle points s_1, s_2 no geodesic joins (the keys' pairs are fine)
    let raw = vec![
        vec![0.6234, -1.1732, -0.1104],
        vec![1.4172, -0.0809, 1.7326],
        vec![-0.8273, -1.2449, 0.3669],
        vec![1.7998, 2.0144, 0.4259],
    ];
    let e = squad(&raw).unwrap_err();
    assert!(
        matches!(
            e,
            Error::InnerPair {
                first: 1,
                second: 2,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .starts_with("the inner quadrangle points s_1 and s_2"),
        "{e}"
    );
    // 3. the outer slerp between slerp(q_i, q_i+1, h) and slerp(s_i, s_i+1, h) at some h
    let raw = vec![
        vec![0.5494, -1.0730, 0.3878],
        vec![-0.1997, 1.0196, 0.0149],
        vec![-1.2939, -0.2523, 1.6157],
        vec![-0.1775, -0.8605, 0.5395],
    ];
    let s = squad(&raw).unwrap();
    let e = sample(&s, &SamplePlan::uniform(3, 64).unwrap()).unwrap_err();
    assert!(matches!(e, Error::SquadOuter { .. }), "{e:?}");
    assert!(e.to_string().starts_with("squad segment"), "{e}");
    // the same through the dense path of the recurrence variants (long runs)
    let keys = Point::parse_keys(Space::Lorentzian, &raw, true).unwrap();
    let s = Squad::new(&keys, Variant::DeMoivre).unwrap();
    let e = sample(&s, &SamplePlan::uniform(3, 5000).unwrap()).unwrap_err();
    assert!(matches!(e, Error::SquadOuter { segment: 0, .. }), "{e:?}");
}
