//! Validation 4: equal and opposite forces, order independence;
//! validation 5 through the world; bit-identical results on 1 and 2 threads.
mod engine_common;
use engine_common::*;
use rockfrag_core::contact::{ClipNarrowPhase, ContactEnergy};
use rockfrag_core::dynamics::{BodyDesc, TimeStep, World};
use rockfrag_core::math::{Rot3, Vec3};

/// Two rocks thrown at each other off-centre (no gravity, no walls), added in swapped order if
/// `swap`, with the polyhedra's contact `energy`.
fn collision(swap: bool, energy: ContactEnergy) -> (World, [u64; 2]) {
    let mut w = awake_world(Vec3::ZERO);
    w.set_narrow_phase(Box::new(ClipNarrowPhase { energy }));
    let m = w.add_material(material(0.38, 0.59, 0.01)).unwrap();
    let a = BodyDesc { orientation: random_orientation(1), ..body(random_rock(1, 0.2), m, Vec3::new(-0.2, 0.0, 0.0), Vec3::new(2.0, 0.1, 0.0)) };
    let b = BodyDesc { orientation: random_orientation(2), angular_velocity: Vec3::new(0.0, 3.0, 1.0), ..body(random_rock(2, 0.25), m, Vec3::new(0.2, 0.05, 0.03), Vec3::new(-1.0, 0.0, 0.2)) };
    let ids = if swap {
        let ib = w.add_body(b).unwrap();
        [w.add_body(a).unwrap(), ib]
    } else {
        let ia = w.add_body(a).unwrap();
        [ia, w.add_body(b).unwrap()]
    };
    w.set_time_step(TimeStep::Fixed(2e-5)).unwrap();
    (w, ids)
}

fn momenta(w: &World) -> (Vec3, Vec3) {
    let mut p = Vec3::ZERO;
    let mut l = Vec3::ZERO;
    for i in 0..w.body_count() {
        let (m, x, v, q, om) = (w.masses()[i], w.positions()[i], w.velocities()[i], w.orientations()[i], w.angular_velocities()[i]);
        p += v * m;
        let inertia = w.principal_inertias()[i];
        l += x.cross(v * m) + q * ((q.inverse() * om) * inertia);
    }
    (p, l)
}

#[test]
fn forces_are_equal_and_opposite_and_order_does_not_matter() {
    for energy in ContactEnergy::ALL {
        equal_and_opposite(energy);
    }
}

fn equal_and_opposite(energy: ContactEnergy) {
    let (mut w1, ids1) = collision(false, energy);
    let (mut w2, ids2) = collision(true, energy);
    let (p0, l0) = momenta(&w1);
    let mut touched = 0;
    for _ in 0..20_000 {
        w1.step_once().unwrap();
        w2.step_once().unwrap();
        touched += !w1.contacts().is_empty() as usize;
    }
    let (p1, l1) = momenta(&w1);
    println!("{energy:?}: contact lasted {touched} steps; |Δp| = {:.2e} kg m/s of |p| {:.3}, |ΔL| = {:.2e} of {:.3}", (p1 - p0).length(), p0.length(), (l1 - l0).length(), l0.length());
    assert!(touched > 10, "the rocks must collide");
    assert!((p1 - p0).length() < 1e-9 * (1.0 + p0.length()) && (l1 - l0).length() < 1e-9 * (1.0 + l0.length()));
    let mut worst = 0.0f64;
    for k in 0..2 {
        let (i1, i2) = (w1.body_index(ids1[k]).unwrap(), w2.body_index(ids2[k]).unwrap());
        worst = worst.max((w1.positions()[i1] - w2.positions()[i2]).length());
        worst = worst.max((w1.velocities()[i1] - w2.velocities()[i2]).length());
        worst = worst.max(w1.orientations()[i1].angle_between(w2.orientations()[i2]));
    }
    println!("swapped body order: largest difference in position/velocity/orientation {worst:.2e}");
    assert!(worst < 1e-9);
}

#[test]
fn tumbling_in_the_world_conserves_energy_and_angular_momentum() {
    let mut w = awake_world(Vec3::ZERO);
    let m = w.add_material(material(0.38, 0.59, 1e-4)).unwrap();
    let desc = BodyDesc { orientation: Rot3::from_rotation_x(0.4), angular_velocity: Vec3::new(0.3, 6.0, 0.5), ..body(random_rock(9, 0.2), m, Vec3::ZERO, Vec3::ZERO) };
    w.add_body(desc).unwrap();
    w.set_time_step(TimeStep::Fixed(1e-4)).unwrap();
    let (_, l0) = momenta(&w);
    let e0 = w.energy().kinetic_rotational;
    let (mut de, mut dl) = (0.0f64, 0.0f64);
    for _ in 0..100_000 {
        w.step_once().unwrap();
        de = de.max((w.energy().kinetic_rotational - e0).abs() / e0);
        dl = dl.max((momenta(&w).1 - l0).length() / l0.length());
    }
    println!("world tumbling, 1e5 steps: max |ΔE|/E = {de:.2e}, max |ΔL|/|L| = {dl:.2e}");
    assert!(de < 1e-6 && dl < 1e-6);
}

#[test]
fn one_and_two_threads_give_bit_identical_states() {
    let run = |threads: usize, energy: ContactEnergy| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut w = World::new(Vec3::new(0.0, 0.0, -9.81));
            w.set_narrow_phase(Box::new(ClipNarrowPhase { energy }));
            let m = w.add_material(material(0.38, 0.59, 1e-3)).unwrap();
            w.add_box(1.5, 1.5, 2.0, m);
            for k in 0..300 {
                let (i, j, l) = (k % 10, (k / 10) % 10, k / 100);
                let desc = BodyDesc { orientation: random_orientation(k as u64), ..body(random_rock(k as u64, 0.12), m, Vec3::new(-0.63 + 0.14 * i as f64, -0.63 + 0.14 * j as f64, 0.07 + 0.125 * l as f64), Vec3::new(0.0, 0.0, -1.0)) };
                w.add_body(desc).unwrap();
            }
            w.step(400).unwrap();
            (w.positions().to_vec(), w.orientations().to_vec(), w.velocities().to_vec(), w.energy(), w.contacts().len())
        })
    };
    for energy in ContactEnergy::ALL {
        let (a, b) = (run(1, energy), run(2, energy));
        println!("{energy:?}: 300 rocks, 400 steps: {} contacts, energy {:?}", a.4, a.3);
        assert!(a.4 > 30, "the test must exercise contacts");
        assert!(a == b, "{energy:?}: 1 and 2 threads differ");
    }
}
