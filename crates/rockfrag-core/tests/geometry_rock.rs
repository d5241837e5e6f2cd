//! The spherical-harmonic rock generator.
use rockfrag_core::geometry::{random_rock, RockParams};

#[test]
fn size_is_exact_and_vertex_count_in_range() {
    for (k, size) in [0.005, 0.2, 1.0, 37.0].into_iter().enumerate() {
        for seed in 0..5 {
            let r = random_rock(size, seed * 7 + k as u64, &RockParams::default()).unwrap();
            assert!((r.size() - size).abs() <= 1e-12 * size, "size {} vs {size}", r.size());
            assert!(r.centroid().length() < 1e-12 * size);
            let n = r.vertices().len();
            assert!((20..=60).contains(&n), "{n} vertices");
            assert!(r.sphericity() > 0.75 && r.sphericity() < 1.0);
        }
    }
}

#[test]
fn same_seed_same_rock_other_seed_other_rock() {
    let p = RockParams::default();
    let a = random_rock(1.0, 12, &p).unwrap();
    let b = random_rock(1.0, 12, &p).unwrap();
    let c = random_rock(1.0, 13, &p).unwrap();
    let bits = |r: &rockfrag_core::geometry::ConvexPolyhedron| {
        r.vertices().iter().flat_map(|v| v.to_array().map(f64::to_bits)).collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.faces(), b.faces());
    assert_ne!(bits(&a), bits(&c));
    // β given directly equals the D_f mapping β = 4 − D_f.
    let via_df = random_rock(1.0, 5, &RockParams { fractal_dimension: 2.5, ..p.clone() }).unwrap();
    let via_beta = random_rock(1.0, 5, &RockParams { spectral_exponent: Some(1.5), ..p.clone() }).unwrap();
    assert_eq!(bits(&via_df), bits(&via_beta));
}

#[test]
fn smooth_rock_is_the_ellipsoid_with_the_requested_axes() {
    // No roughness: an ellipsoid with semi-axes (1, 0.8, 0.8·0.7). Its principal moments are
    // ∝ (b²+c², a²+c², a²+b²), so moment ratios give the axis ratios back.
    let p = RockParams { roughness: 0.0, elongation: 0.8, flatness: 0.7, max_vertices: 200, directions: 2000, ..RockParams::default() };
    let r = random_rock(2.0, 1, &p).unwrap();
    let (m, _) = r.principal_inertia();
    let (a2, b2, c2) = (1.0f64, 0.64, 0.64 * 0.49);
    let expected = [b2 + c2, a2 + c2, a2 + b2];
    let mut e_sorted = expected;
    e_sorted.sort_by(f64::total_cmp);
    for k in 0..3 {
        let got = [m.x, m.y, m.z][k] / m.z;
        assert!((got - e_sorted[k] / e_sorted[2]).abs() < 0.01, "moment ratio {k}: {got}");
    }
    let sphere = RockParams { roughness: 0.0, elongation: 1.0, flatness: 1.0, ..RockParams::default() };
    assert!(random_rock(1.0, 1, &sphere).unwrap().sphericity() > 0.97);
    let rough = random_rock(1.0, 1, &RockParams { roughness: 0.3, ..sphere.clone() }).unwrap();
    assert!(rough.sphericity() < 0.97);
}

#[test]
fn bad_parameters_are_named() {
    let cases: Vec<(RockParams, &str)> = vec![
        (RockParams { fractal_dimension: 3.5, ..Default::default() }, "fractal_dimension = 3.5 is not allowed: must be in [2, 3]"),
        (RockParams { elongation: 0.0, ..Default::default() }, "elongation = 0"),
        (RockParams { flatness: f64::NAN, ..Default::default() }, "flatness = NaN"),
        (RockParams { max_degree: 1, ..Default::default() }, "max_degree = 1"),
        (RockParams { spectral_exponent: Some(-1.0), ..Default::default() }, "spectral_exponent = -1"),
        (RockParams { roughness: 0.9, ..Default::default() }, "roughness = 0.9"),
        (RockParams { directions: 30, ..Default::default() }, "directions = 30"),
        (RockParams { max_vertices: 4, ..Default::default() }, "max_vertices = 4"),
    ];
    for (p, msg) in cases {
        let e = random_rock(1.0, 0, &p).unwrap_err().to_string();
        assert!(e.contains(msg), "{e}");
    }
    let e = random_rock(-1.0, 0, &RockParams::default()).unwrap_err().to_string();
    assert!(e.contains("size = -1"), "{e}");
}
