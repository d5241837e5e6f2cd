//! Hull, faces and closed-form mass properties of `ConvexPolyhedron`.
mod common;
use common::*;
use rockfrag_core::geometry::{fibonacci_sphere, ConvexPolyhedron};
use rockfrag_core::math::{Mat3, Rot3, Vec3};
use std::f64::consts::PI;

fn assert_mat_close(a: Mat3, b: Mat3, tol: f64) {
    for (x, y) in a.to_cols_array().iter().zip(b.to_cols_array()) {
        assert!((x - y).abs() <= tol, "{a:?} != {b:?}");
    }
}

#[test]
fn unit_cube_closed_form() {
    let c = cuboid(1.0, 1.0, 1.0);
    assert_valid(&c, 1e-12);
    assert_eq!((c.vertices().len(), c.faces().len(), c.edges().len()), (8, 6, 12));
    assert!(c.faces().iter().all(|f| f.len() == 4));
    assert!(close(c.volume(), 1.0, 1e-14));
    assert!((c.centroid() - Vec3::splat(0.5)).length() < 1e-14);
    assert_mat_close(c.inertia_unit(), Mat3::from_diagonal(Vec3::splat(1.0 / 6.0)), 1e-14);
    assert_mat_close(c.inertia(2.0), Mat3::from_diagonal(Vec3::splat(1.0 / 3.0)), 1e-14);
    assert!(close(c.surface_area(), 6.0, 1e-14));
    assert!(close(c.sphericity(), PI.cbrt() * 6f64.powf(2.0 / 3.0) / 6.0, 1e-14));
    assert!(close(c.size(), (6.0 / PI).cbrt(), 1e-14));
    assert!(close(c.bounding_radius(), 0.75f64.sqrt(), 1e-14));
}

#[test]
fn box_closed_form_and_principal_axes() {
    let (a, b, c) = (3.0, 2.0, 0.5);
    let bx = cuboid(a, b, c);
    let v = a * b * c;
    assert!(close(bx.volume(), v, 1e-14));
    let expected = Vec3::new(b * b + c * c, a * a + c * c, a * a + b * b) * (v / 12.0);
    assert_mat_close(bx.inertia_unit(), Mat3::from_diagonal(expected), 1e-13);
    // Rotated: the principal moments stay, the axes follow the rotation, right-handed.
    let q = Rot3::from_axis_angle(Vec3::new(1.0, 2.0, -0.5).normalize(), 0.7);
    let r = bx.transformed(q, Vec3::new(1.0, -2.0, 3.0));
    let (moments, axes) = r.principal_inertia();
    assert!(moments.x <= moments.y && moments.y <= moments.z);
    let mut sorted = expected.to_array();
    sorted.sort_by(f64::total_cmp);
    assert!((moments - Vec3::from_array(sorted)).length() < 1e-12);
    assert!((axes.determinant() - 1.0).abs() < 1e-12);
    assert_mat_close(axes * Mat3::from_diagonal(moments) * axes.transpose(), r.inertia_unit(), 1e-12);
    // The largest moment is about the box's shortest side (local z).
    assert!(axes.z_axis.dot(q * Vec3::Z).abs() > 1.0 - 1e-12);
    // Principal dimensions are the box's sides, largest first; sieve size the middle one.
    assert!((r.principal_dimensions() - Vec3::new(a, b, c)).length() < 1e-12);
    assert!(close(r.sieve_size(), b, 1e-12));
}

#[test]
fn regular_tetrahedron_closed_form() {
    let pts = [Vec3::new(1.0, 1.0, 1.0), Vec3::new(1.0, -1.0, -1.0), Vec3::new(-1.0, 1.0, -1.0), Vec3::new(-1.0, -1.0, 1.0)];
    let t = ConvexPolyhedron::from_points(&pts).unwrap();
    assert_valid(&t, 1e-12);
    let edge = 8f64.sqrt();
    let v = edge.powi(3) / (6.0 * 2f64.sqrt());
    assert!(close(t.volume(), v, 1e-14));
    assert!(t.centroid().length() < 1e-14);
    // Regular tetrahedron: isotropic inertia m a² / 20.
    assert_mat_close(t.inertia_unit(), Mat3::from_diagonal(Vec3::splat(v * edge * edge / 20.0)), 1e-13);
    assert!(close(t.surface_area(), 3f64.sqrt() * edge * edge, 1e-14));
}

#[test]
fn octahedron_closed_form() {
    let pts: Vec<Vec3> = [Vec3::X, Vec3::Y, Vec3::Z].iter().flat_map(|&e| [e, -e]).map(|e| e + Vec3::new(5.0, 0.0, -1.0)).collect();
    let o = ConvexPolyhedron::from_points(&pts).unwrap();
    assert_valid(&o, 1e-12);
    assert_eq!((o.vertices().len(), o.faces().len(), o.edges().len()), (6, 8, 12));
    assert!(close(o.volume(), 4.0 / 3.0, 1e-14));
    assert!((o.centroid() - Vec3::new(5.0, 0.0, -1.0)).length() < 1e-13);
    // ∫ x² dV = 2/15 over |x|+|y|+|z| ≤ 1, so I = 4/15 (= m a²/10 with a = √2).
    assert_mat_close(o.inertia_unit(), Mat3::from_diagonal(Vec3::splat(4.0 / 15.0)), 1e-13);
}

#[test]
fn coplanar_triangles_and_redundant_points_merge() {
    // Cube corners plus face centres, edge midpoints and interior points.
    let mut pts = Vec::new();
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..3 {
                pts.push(Vec3::new(i as f64, j as f64, k as f64) * 0.5);
            }
        }
    }
    let c = ConvexPolyhedron::from_points(&pts).unwrap();
    assert_valid(&c, 1e-12);
    assert_eq!((c.vertices().len(), c.faces().len()), (8, 6));
    assert!(close(c.volume(), 1.0, 1e-14));
}

#[test]
fn sphere_hull_converges_to_sphere_volume() {
    let exact = 4.0 / 3.0 * PI * 8.0;
    let errors: Vec<f64> = [100, 400, 1600]
        .iter()
        .map(|&n| {
            let pts: Vec<Vec3> = fibonacci_sphere(n).into_iter().map(|u| u * 2.0).collect();
            let s = ConvexPolyhedron::from_points(&pts).unwrap();
            assert_valid(&s, 1e-10);
            assert!(s.volume() < exact);
            (exact - s.volume()) / exact
        })
        .collect();
    // Inscribed hull of n near-uniform points: error ∝ 1/n.
    assert!(errors[2] < 5e-3, "{errors:?}");
    assert!(errors[1] / errors[2] > 3.5 && errors[0] / errors[1] > 3.5, "{errors:?}");
}

#[test]
fn rigid_motion_and_scaling() {
    let mut rng = TestRng(11);
    let p = rng.hull(40);
    let q = Rot3::from_axis_angle(Vec3::new(-0.3, 0.2, 0.9).normalize(), 2.1);
    let t = Vec3::new(0.5, -7.0, 2.0);
    let m = p.transformed(q, t);
    assert_valid(&m, 1e-12);
    assert!(close(m.volume(), p.volume(), 1e-13));
    assert!((m.centroid() - (q * p.centroid() + t)).length() < 1e-13);
    let r = Mat3::from_quat(q);
    assert_mat_close(m.inertia_unit(), r * p.inertia_unit() * r.transpose(), 1e-13);
    let s = p.scaled(3.0).translated(t);
    assert!(close(s.volume(), 27.0 * p.volume(), 1e-13));
    assert!((s.centroid() - (3.0 * p.centroid() + t)).length() < 1e-12);
    assert!(close(s.size(), 3.0 * p.size(), 1e-13));
    assert!(close(s.sphericity(), p.sphericity(), 1e-13));
}

#[test]
fn bad_inputs_are_errors_with_messages() {
    let three = [Vec3::ZERO, Vec3::X, Vec3::Y];
    let e = ConvexPolyhedron::from_points(&three).unwrap_err();
    assert!(e.to_string().contains("at least 4"), "{e}");
    let flat: Vec<Vec3> = (0..20).map(|i| Vec3::new(i as f64, (i * i) as f64, 0.0)).collect();
    let e = ConvexPolyhedron::from_points(&flat).unwrap_err();
    assert!(e.to_string().contains("plane"), "{e}");
    let same = [Vec3::ONE; 6];
    assert!(ConvexPolyhedron::from_points(&same).is_err());
    let nan = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(0.0, f64::NAN, 1.0)];
    let e = ConvexPolyhedron::from_points(&nan).unwrap_err();
    assert!(e.to_string().contains("not finite"), "{e}");
}

#[test]
fn awkward_point_clouds_give_a_valid_hull_or_an_error() {
    let mut rng = TestRng(23);
    for round in 0..600 {
        let n = 4 + round % 40;
        let mut pts: Vec<Vec3> = (0..n).map(|_| rng.vec_in(-1.0, 1.0)).collect();
        match round % 6 {
            0 => pts.iter_mut().for_each(|p| p.z *= 1e-7),        // thin slab
            1 => pts.iter_mut().for_each(|p| *p += Vec3::splat(1e6)), // far from the origin
            2 => {
                let copy = pts.clone();
                pts.extend(copy); // every point twice
            }
            3 => pts.iter_mut().for_each(|p| *p = (*p * 4.0).round() / 4.0), // lattice: many coplanar
            4 => pts.iter_mut().for_each(|p| { p.y *= 1e-7; p.z *= 1e-7 }), // needle
            _ => pts.iter_mut().for_each(|p| *p *= 1e-9),           // tiny
        }
        match ConvexPolyhedron::from_points(&pts) {
            Ok(h) => {
                let scale = h.bounding_radius() + h.centroid().length();
                assert_valid(&h, 1e-8 * scale);
                assert!(h.volume() > 0.0);
                for p in &pts {
                    for (nrm, d) in h.face_normals().iter().zip(h.face_offsets()) {
                        assert!(nrm.dot(*p) - d <= 1e-8 * scale, "round {round}: input point outside the hull by {:e} (scale {scale})", nrm.dot(*p) - d);
                    }
                }
            }
            // Only clouds of very few points may be flat within the tolerance.
            Err(e) => assert!(n < 8 && e.to_string().contains("plane or line"), "round {round}: {e}"),
        }
    }
}

#[test]
fn principal_inertia_reconstructs_the_tensor_of_centimetre_cells() {
    // R diag(I) Rᵀ = the inertia tensor to round-off, also for cells of ~1 cm, whose tensor
    // per unit density is ~1e-8 m⁵ (an absolute tolerance in the eigen solver got them 10-50 %
    // wrong, and with them every fragment's rotation).
    let rock = rockfrag_core::geometry::random_rock(0.3, 5, &rockfrag_core::geometry::RockParams::default()).unwrap();
    let pts: Vec<Vec3> = (0..30).map(|i| { let f = i as f64; Vec3::new((f * 0.37).sin(), (f * 0.71).cos(), (f * 1.3).sin()) * 0.08 }).collect();
    let cells = rockfrag_core::geometry::laguerre_cells(&rock, &pts, &vec![0.0; pts.len()]).unwrap();
    let mut checked = 0;
    for c in cells.into_iter().flatten().chain([rock.clone()]) {
        let a = c.inertia(1.0);
        let (moments, axes) = c.principal_inertia();
        let back = axes * rockfrag_core::math::Mat3::from_diagonal(moments) * axes.transpose();
        let err = (0..3).map(|k| (a.col(k) - back.col(k)).length()).fold(0.0, f64::max) / moments.max_element();
        assert!(err < 1e-12, "cell of volume {:.3e}: relative error {err:.2e}", c.volume());
        assert!((axes.determinant() - 1.0).abs() < 1e-12);
        checked += 1;
    }
    assert!(checked > 20);
}
