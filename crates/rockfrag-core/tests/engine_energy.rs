//! Validation 3: with ε = 1 and μ = 0, rocks bouncing in a box conserve the total energy.
mod engine_common;
use engine_common::*;
use rand::RngExt;
use rockfrag_core::contact::{ClipNarrowPhase, ContactEnergy};
use rockfrag_core::dynamics::{BodyDesc, World};
use rockfrag_core::math::Vec3;
use rockfrag_core::rng::stream;

/// `n` random rocks of size 0.1 m on a loose grid in a 1 m box, random velocities.
pub fn rocks_in_a_box(w: &mut World, n: usize, material: usize) {
    w.add_box(1.0, 1.0, 2.0, material);
    let mut r = stream(3, "test-velocities", 0);
    for k in 0..n {
        let (i, j, l) = (k % 6, (k / 6) % 6, k / 36);
        let position = Vec3::new(-0.375 + 0.15 * i as f64, -0.375 + 0.15 * j as f64, 0.1 + 0.15 * l as f64);
        let velocity = Vec3::new(r.random_range(-1.0..1.0), r.random_range(-1.0..1.0), r.random_range(-1.0..1.0));
        let desc = BodyDesc { orientation: random_orientation(k as u64), angular_velocity: velocity * 5.0, ..body(random_rock(k as u64, 0.1), material, position, velocity) };
        w.add_body(desc).unwrap();
    }
}

#[test]
fn elastic_frictionless_rocks_conserve_energy_over_one_second() {
    // dt = 0.1·√(m/K): the default contact (`Depth`) is not exactly conservative (the contact
    // point and normal jump between faces), and at the default safety the 1 s drift is 0.9 %.
    hundred_rocks(ContactEnergy::Depth, 0.1);
}

/// The overlap-volume contact is the exact gradient of an energy: at the default safety
/// (0.15) the drift is the integrator's.
#[test]
fn elastic_frictionless_rocks_conserve_energy_over_one_second_with_the_volume_energy() {
    hundred_rocks(ContactEnergy::Volume, rockfrag_core::dynamics::time_step::DEFAULT_SAFETY);
}

/// 100 rocks in a box, ε = 1, μ = 0, 1 s with the polyhedra's contact `energy` at the time
/// step `safety`: the worst |ΔE| must stay below 0.5 % of E.
fn hundred_rocks(energy: ContactEnergy, safety: f64) {
    let mut w = awake_world(Vec3::new(0.0, 0.0, -9.81));
    w.set_narrow_phase(Box::new(ClipNarrowPhase { energy }));
    let m = w.add_material(material(1.0, 0.0, 1e-3)).unwrap();
    rocks_in_a_box(&mut w, 100, m);
    w.set_time_step(rockfrag_core::dynamics::TimeStep::Auto { safety }).unwrap();
    let e0 = w.energy();
    let steps = (1.0 / w.dt()).ceil() as usize;
    let (mut worst, mut max_contacts) = (0.0f64, 0);
    for _ in 0..steps {
        w.step_once().unwrap();
        worst = worst.max((w.energy().total() - e0.total()).abs());
        max_contacts = max_contacts.max(w.contacts().len());
    }
    let e1 = w.energy();
    println!("100 rocks ({energy:?}), ε = 1, μ = 0, dt = {:.3e} s, {steps} steps, up to {max_contacts} contacts: E0 = {:.4} J, E1 = {:.4} J, worst |ΔE|/E0 = {:.3e} ({e1:?})", w.dt(), e0.total(), e1.total(), worst / e0.total());
    assert!(worst / e0.total() < 5e-3);
    assert!(e1.dissipated_normal.abs() < 1e-9 && e1.dissipated_friction == 0.0);
}


#[test]
fn an_elastic_spinning_rock_bouncing_in_a_box_conserves_energy() {
    // The wall contact alone (power-consistent smooth maximum, see contact::plane_contact).
    let mut w = awake_world(Vec3::new(0.0, 0.0, -9.81));
    let m = w.add_material(material(1.0, 0.0, 1e-3)).unwrap();
    w.add_box(0.4, 0.4, 2.0, m);
    let desc = BodyDesc { orientation: random_orientation(4), angular_velocity: Vec3::new(4.0, -7.0, 3.0), ..body(random_rock(4, 0.1), m, Vec3::new(0.0, 0.0, 0.3), Vec3::new(1.5, 0.7, -1.0)) };
    w.add_body(desc).unwrap();
    let e0 = w.energy().total();
    let (mut worst, mut touching) = (0.0f64, 0);
    for _ in 0..(1.0 / w.dt()).ceil() as usize {
        w.step_once().unwrap();
        worst = worst.max((w.energy().total() - e0).abs() / e0);
        touching += !w.contacts().is_empty() as usize;
    }
    println!("one rock, ε = 1, μ = 0, 1 s: {touching} steps in wall contact, worst |ΔE|/E0 = {worst:.3e}");
    assert!(touching > 100 && worst < 5e-3);
}
