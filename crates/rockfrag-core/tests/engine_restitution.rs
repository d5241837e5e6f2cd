//! Validation 1: restitution of a flat impact, and no spin for a face-down cube.
mod engine_common;
use engine_common::*;
use rockfrag_core::contact::{ClipNarrowPhase, ContactEnergy};
use rockfrag_core::dynamics::BodyDesc;
use rockfrag_core::math::{Rot3, Vec3};

/// Rebound ratio and spin of a unit cube dropped face-down on the floor at `speed`.
fn drop_cube(restitution: f64, speed: f64, yaw: f64) -> (f64, f64) {
    let mut w = awake_world(Vec3::ZERO);
    let m = w.add_material(material(restitution, 0.0, 0.01)).unwrap();
    w.add_box(10.0, 10.0, 10.0, m);
    let mut desc = body(cuboid(0.2, 0.2, 0.2), m, Vec3::new(0.0, 0.0, 0.1 + 1e-4), Vec3::new(0.0, 0.0, -speed));
    desc.orientation = Rot3::from_rotation_z(yaw);
    w.add_body(desc).unwrap();
    run_through_contact(&mut w, 200_000);
    (w.velocities()[0].z / speed, w.angular_velocities()[0].length())
}

#[test]
fn rebound_ratio_equals_restitution_at_all_speeds() {
    for restitution in [0.38, 0.9] {
        for speed in [1.0, 5.0, 20.0] {
            let (ratio, spin) = drop_cube(restitution, speed, 0.4);
            println!("ε = {restitution}, v = {speed:>4} m/s: rebound ratio {ratio:.5} (error {:+.3} %), spin {spin:.2e} rad/s", 100.0 * (ratio / restitution - 1.0));
            assert!((ratio / restitution - 1.0).abs() < 0.02, "ratio {ratio} for ε {restitution} at {speed} m/s");
            assert!(spin < 0.5, "face-down cube spins at {spin} rad/s");
        }
    }
}

#[test]
fn face_down_cube_with_friction_does_not_spin() {
    let mut w = awake_world(Vec3::new(0.0, 0.0, -9.81));
    let m = w.add_material(material(0.38, 0.59, 0.01)).unwrap();
    w.add_box(10.0, 10.0, 10.0, m);
    w.add_body(body(cuboid(0.2, 0.2, 0.2), m, Vec3::new(0.0, 0.0, 0.1 + 1e-4), Vec3::new(0.0, 0.0, -5.0))).unwrap();
    run_through_contact(&mut w, 200_000);
    let spin = w.angular_velocities()[0].length();
    println!("face-down cube, μ = 0.59, 5 m/s: leaves the floor at {:.4} m/s, spinning at {spin:.2e} rad/s", w.velocities()[0].z);
    assert!(spin < 0.5);
}

#[test]
fn face_down_cube_on_a_fixed_block_rebounds_without_spin() {
    for (energy, speed) in ContactEnergy::ALL.into_iter().flat_map(|e| [(e, 1.0), (e, 5.0), (e, 20.0)]) {
        let mut w = awake_world(Vec3::ZERO);
        w.set_narrow_phase(Box::new(ClipNarrowPhase { energy }));
        let m = w.add_material(material(0.38, 0.0, 0.01)).unwrap();
        w.add_body(BodyDesc { fixed: true, ..body(cuboid(1.0, 1.0, 0.4), m, Vec3::new(0.0, 0.0, -0.2), Vec3::ZERO) }).unwrap();
        let mut desc = body(cuboid(0.2, 0.2, 0.2), m, Vec3::new(0.1, -0.05, 0.1 + 1e-4), Vec3::new(0.0, 0.0, -speed));
        desc.orientation = Rot3::from_rotation_z(0.4);
        w.add_body(desc).unwrap();
        run_through_contact(&mut w, 200_000);
        let (ratio, spin) = (w.velocities()[1].z / speed, w.angular_velocities()[1].length());
        println!("cube on a fixed block ({energy:?}), v = {speed} m/s: rebound ratio {ratio:.5}, spin {spin:.2e} rad/s");
        assert!((ratio / 0.38 - 1.0).abs() < 0.02 && spin < 0.5);
    }
}
