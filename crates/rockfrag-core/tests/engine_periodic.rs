//! Periodic lateral boundaries (`dynamics::periodic`): a pair across a boundary is the same
//! pair as in the middle of the cell, momentum and energy are kept as rocks cross the
//! boundaries, and a period too short for the bodies is refused.
mod engine_common;
use engine_common::*;
use rockfrag_core::dynamics::{BodyDesc, World};
use rockfrag_core::math::Vec3;

/// Two rocks colliding obliquely (no gravity, ε = 0.38, μ = 0.59) with a at `a` and b 0.17 m
/// further along x, both given `offset`, in a world with the periods `periodic`.
fn colliding_pair(a: Vec3, b_offset: Vec3, periodic: Option<[f64; 2]>) -> World {
    let mut w = awake_world(Vec3::ZERO);
    w.set_periodic(periodic).unwrap();
    let m = w.add_material(material(0.38, 0.59, 1e-2)).unwrap();
    w.add_body(BodyDesc { orientation: random_orientation(1), ..body(random_rock(1, 0.2), m, a, Vec3::new(2.0, 0.3, 0.1)) }).unwrap();
    w.add_body(BodyDesc { orientation: random_orientation(2), ..body(random_rock(2, 0.2), m, a + Vec3::new(0.22, 0.03, -0.02) + b_offset, Vec3::new(-1.5, 0.0, 0.2)) }).unwrap();
    w
}

#[test]
fn a_pair_across_the_boundaries_is_the_pair_in_the_middle() {
    // The same collision in the middle of an open world and across the corner of a 1 m x 1.2 m
    // cell: b's coordinates there lie one period away along x and y (b is on the far side).
    let mut open = colliding_pair(Vec3::new(0.5, 0.6, 0.0), Vec3::ZERO, None);
    let mut cell = colliding_pair(Vec3::new(0.9, 1.15, 0.0), Vec3::new(-1.0, -1.2, 0.0), Some([1.0, 1.2]));
    let shift_a = Vec3::new(0.4, 0.55, 0.0);
    let mut touched = 0;
    for _ in 0..4000 {
        open.step_once().unwrap();
        cell.step_once().unwrap();
        touched += usize::from(!open.contacts().is_empty());
        assert_eq!(open.contacts().len(), cell.contacts().len());
    }
    let (p, q) = (open.positions(), cell.positions());
    let da = (q[0] - shift_a - p[0]).length();
    let db = (q[1] - shift_a + Vec3::new(1.0, 1.2, 0.0) - p[1]).length();
    let dv = (open.velocities()[1] - cell.velocities()[1]).length() + (open.angular_velocities()[1] - cell.angular_velocities()[1]).length();
    let (eo, ec) = (open.energy(), cell.energy());
    println!("{touched} steps in contact; positions differ by {da:.2e}, {db:.2e} m; velocities by {dv:.2e}; dissipated {:.6e} / {:.6e} J", eo.dissipated_normal, ec.dissipated_normal);
    assert!(touched > 50, "the rocks must collide");
    assert!(da < 1e-9 && db < 1e-9 && dv < 1e-7, "the pair across the boundary must move as in the middle");
    assert!((eo.dissipated_normal - ec.dissipated_normal).abs() < 1e-9 * eo.dissipated_normal.max(1e-30) + 1e-12);
    assert!(eo.dissipated_normal > 0.0);
}

#[test]
fn momentum_and_energy_are_kept_as_rocks_cross_the_boundaries() {
    // 27 rocks of 0.1 m with random velocities in a 0.45 m square cell without side walls, a
    // floor, no gravity, elastic (ε = 1) and frictionless: nothing external acts along x and y,
    // so the lateral momentum is that of the start to round-off, and the energy is kept as by
    // the contacts of an open world; the rocks cross the boundaries many times.
    let mut w = awake_world(Vec3::ZERO);
    w.set_periodic(Some([0.45, 0.45])).unwrap();
    let m = w.add_material(material(1.0, 0.0, 1e-2)).unwrap();
    w.add_plane(Vec3::ZERO, Vec3::Z, m);
    for k in 0..27u64 {
        let (i, j, l) = (k % 3, (k / 3) % 3, k / 9);
        let position = Vec3::new(0.075 + 0.15 * i as f64, 0.075 + 0.15 * j as f64, 0.08 + 0.14 * l as f64);
        let o = random_orientation(100 + k);
        let v = o * Vec3::new(1.5, 0.0, 0.0);
        w.add_body(BodyDesc { orientation: o, angular_velocity: o * Vec3::new(0.0, 3.0, 0.0), ..body(random_rock(k, 0.1), m, position, v) }).unwrap();
    }
    let momentum = |w: &World| w.velocities().iter().zip(w.masses()).fold(Vec3::ZERO, |s, (v, m)| s + *v * *m);
    let total = |w: &World| { let e = w.energy(); e.kinetic_translational + e.kinetic_rotational + e.elastic + e.dissipated_normal + e.dissipated_friction };
    let (p0, e0) = (momentum(&w), total(&w));
    let scale = w.velocities().iter().zip(w.masses()).map(|(v, m)| v.length() * m).sum::<f64>();
    let mut crossings = 0;
    let mut inside: Vec<(i64, i64)> = w.positions().iter().map(|p| ((p.x / 0.45).floor() as i64, (p.y / 0.45).floor() as i64)).collect();
    for _ in 0..20 {
        w.step(1000).unwrap();
        for (c, p) in inside.iter_mut().zip(w.positions()) {
            let now = ((p.x / 0.45).floor() as i64, (p.y / 0.45).floor() as i64);
            crossings += usize::from(now != *c);
            *c = now;
        }
    }
    let (p1, e1) = (momentum(&w), total(&w));
    let lateral = ((p1 - p0) * Vec3::new(1.0, 1.0, 0.0)).length() / scale;
    println!("{crossings} boundary crossings; lateral momentum change {lateral:.2e} of Σ m|v|; energy {e0:.6e} -> {e1:.6e} J ({:+.2e})", (e1 - e0) / e0);
    assert!(crossings > 20, "the rocks must cross the boundaries");
    assert!(lateral < 1e-12, "no external lateral force in a periodic cell");
    assert!(((e1 - e0) / e0).abs() < 5e-3, "energy kept as in an open world");
}

#[test]
fn a_period_too_short_for_the_bodies_is_refused() {
    let mut w = awake_world(Vec3::ZERO);
    assert!(w.set_periodic(Some([-1.0, 1.0])).unwrap_err().to_string().contains("periodic length"));
    w.set_periodic(Some([0.3, 0.0])).unwrap();
    let m = w.add_material(material(0.38, 0.59, 1e-2)).unwrap();
    w.add_body(body(random_rock(3, 0.2), m, Vec3::ZERO, Vec3::ZERO)).unwrap();
    w.step(1).unwrap(); // one body touches no image of itself
    w.add_body(body(random_rock(4, 0.2), m, Vec3::new(0.0, 0.5, 0.0), Vec3::ZERO)).unwrap();
    let message = w.step(1).unwrap_err().to_string();
    println!("{message}");
    assert!(message.contains("periodic length") && message.contains("along x"));
}
