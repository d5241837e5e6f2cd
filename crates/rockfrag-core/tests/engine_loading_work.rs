//! Validation 7: loading work of a head-on collision with the floor is ½ m v_n².
mod engine_common;
use engine_common::*;
use rockfrag_core::dynamics::{EnergyPartition, World};
use rockfrag_core::math::Vec3;

/// Peak contact loading work and body loading energy over a collision at `velocity`.
fn collide(w: &mut World, velocity: Vec3) -> (f64, f64, f64) {
    let m = w.materials().len() - 1;
    w.add_box(10.0, 10.0, 10.0, m);
    let id = w.add_body(body(cuboid(0.2, 0.2, 0.2), m, Vec3::new(0.0, 0.0, 0.1 + 1e-4), velocity)).unwrap();
    let (mut work, mut body_energy) = (0.0f64, 0.0f64);
    for _ in 0..100_000 {
        w.step_once().unwrap();
        for c in w.contacts() {
            work = work.max(c.loading_work);
        }
        body_energy = body_energy.max(w.body_loading_energy(id));
        if work > 0.0 && w.contacts().is_empty() {
            break;
        }
    }
    (work, body_energy, w.masses()[0])
}

#[test]
fn head_on_loading_work_is_the_normal_approach_energy() {
    for partition in [EnergyPartition::Full, EnergyPartition::Compliance] {
        let mut w = awake_world(Vec3::ZERO);
        let rock = material(0.38, 0.0, 0.01);
        w.add_material(rock.clone()).unwrap();
        w.set_energy_partition(partition);
        let v = 5.0;
        let (work, body_energy, mass) = collide(&mut w, Vec3::new(0.0, 0.0, -v));
        let expected = 0.5 * mass * v * v;
        // Wall of the same material: K_wall = K_p, the body's compliance share is 1/2.
        let share = if partition == EnergyPartition::Full { 1.0 } else { 0.5 };
        println!("{partition:?}: contact loading work {work:.4} J, body {body_energy:.4} J, ½ m v² = {expected:.4} J (error {:+.3} %)", 100.0 * (work / expected - 1.0));
        assert!((work / expected - 1.0).abs() < 0.01);
        assert!((body_energy / (share * expected) - 1.0).abs() < 0.01);
    }
}
