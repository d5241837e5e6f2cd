//! Validation 4 (rest): a rock resting on the floor stays at rest.
mod engine_common;
use engine_common::*;
use rockfrag_core::dynamics::BodyDesc;
use rockfrag_core::math::Vec3;

#[test]
fn a_rock_resting_on_the_floor_stays_at_rest() {
    let mut w = awake_world(Vec3::new(0.0, 0.0, -9.81));
    let m = w.add_material(material(0.38, 0.59, 0.01)).unwrap();
    w.add_box(2.0, 2.0, 2.0, m);
    let desc = BodyDesc { orientation: random_orientation(5), ..body(random_rock(5, 0.2), m, Vec3::new(0.0, 0.0, 0.15), Vec3::ZERO) };
    w.add_body(desc).unwrap();
    // Settle with deposition damping, then switch it off.
    w.set_numerical_damping(10.0);
    w.step((4.0 / w.dt()) as usize).unwrap();
    w.set_numerical_damping(0.0);
    let start = w.positions()[0];
    let (mut vmax, mut wmax) = (0.0f64, 0.0f64);
    for _ in 0..(1.0 / w.dt()) as usize {
        w.step_once().unwrap();
        vmax = vmax.max(w.velocities()[0].length());
        wmax = wmax.max(w.angular_velocities()[0].length() * 0.1);
    }
    let creep = (w.positions()[0] - start).length();
    println!("resting rock over 1 s: max speed {vmax:.2e} m/s, max rim speed from spin {wmax:.2e} m/s, creep {creep:.2e} m, {} contacts", w.contacts().len());
    assert!(vmax < 1e-6 && wmax < 1e-6 && creep < 1e-6);
}

