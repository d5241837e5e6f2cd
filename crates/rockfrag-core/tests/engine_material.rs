//! `World::set_material` in a running world: the bodies take the new stiffness, the time step
//! follows, the energy total stays continuous, and a resting body settles to the overlap of the
//! new stiffness (the bed deposition's stiffness ramp relies on all four).
mod engine_common;
use engine_common::*;
use rockfrag_core::dynamics::World;
use rockfrag_core::math::Vec3;

/// A 0.2 m cube resting face-down on the floor, elastic, damped to rest.
fn resting_cube(stiffness_scale: f64) -> (World, usize) {
    let mut w = awake_world(Vec3::new(0.0, 0.0, -9.81));
    let m = w.add_material(material(1.0, 0.59, stiffness_scale)).unwrap();
    w.add_box(2.0, 2.0, 2.0, m);
    w.add_body(body(cuboid(0.2, 0.2, 0.2), m, Vec3::new(0.0, 0.0, 0.1), Vec3::ZERO)).unwrap();
    w.set_numerical_damping(200.0);
    w.step((0.2 / w.dt()) as usize).unwrap();
    (w, m)
}

/// Overlap of the floor contact (m).
fn overlap(w: &World) -> f64 {
    let contacts = w.contacts();
    assert_eq!(contacts.len(), 1, "one floor contact");
    contacts[0].overlap
}

#[test]
fn ten_times_stiffer_in_place_shrinks_the_step_and_the_overlap_and_keeps_the_energy_total() {
    let (mut w, m) = resting_cube(1e-3);
    let (bound, delta, total) = (w.dt_bound(), overlap(&w), w.energy().total());
    let stiffer = rockfrag_core::material::Material { stiffness_scale: 1e-2, ..w.materials()[m].clone() };
    w.set_material(m, stiffer).unwrap();
    assert!((w.dt_bound() / bound - 10f64.sqrt().recip()).abs() < 1e-9, "dt bound ∝ 1/√K");
    let jump = (w.energy().total() - total).abs() / total.abs();
    assert!(jump < 1e-12, "energy total jumps by {jump:e} at the change");
    w.step((0.2 / w.dt()) as usize).unwrap();
    let settled = overlap(&w);
    // At rest the contact carries the weight, F = K δ (times the plane contact's fixed face
    // factor): ten times the stiffness, a tenth of the overlap.
    println!("overlap {delta:.4e} m at f_s = 1e-3, {settled:.4e} m at 1e-2");
    assert!((10.0 * settled / delta - 1.0).abs() < 1e-3, "overlaps {delta} -> {settled}");
}

#[test]
fn an_unknown_or_invalid_material_is_refused_and_named() {
    let (mut w, m) = resting_cube(1e-3);
    let err = w.set_material(m + 5, w.materials()[m].clone()).unwrap_err().to_string();
    assert!(err.contains(&(m + 5).to_string()), "{err}");
    let bad = rockfrag_core::material::Material { stiffness_scale: -1.0, ..w.materials()[m].clone() };
    let err = w.set_material(m, bad).unwrap_err().to_string();
    assert!(err.contains("stiffness_scale"), "{err}");
}
