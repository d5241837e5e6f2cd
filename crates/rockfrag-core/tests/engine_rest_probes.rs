//! Validation 4 (rest, issue #13): bodies at rest on polyhedral contacts stay at rest without
//! damping. Each probe settles for 3 s with numerical damping c = 10/s, then runs 1 s
//! undamped: the largest point speed of a moving body (|v| + |ω| r) must stay ≤ 1e-4 m/s and
//! the total energy (kinetic, potential, elastic and the dissipated books) must change by at
//! most 1e-5 of m·g·d (m the moving mass, d = 0.2 m the rocks' size). μ = 0.59, ε = 0.38.
//! Each probe runs with the polyhedra's contact energies it holds with (`ContactEnergy`):
//! `Smooth` holds every probe here, `Depth` all but the rock on a rock, `Volume` the edge and
//! the face on a face, and the rock on a rock for the seeds where it stays on the rock (issue
//! #13, bench/RESULTS.md: with `Volume`'s twisting spring a rock on a rock no longer turns about
//! the contact, but of seeds 1–6 it rolls off the rock for 2, 4 and 5, and the leaning rocks
//! hold for seed 1 only, creep for 2 and 6 and fall apart for 3–5: `Volume`'s rocking is 10 to
//! 100 times less damped than the others'; two rocks leaning 5 mm apart instead of 1 cm creep
//! with every energy). `Manifold` holds the edge and the face on a face, the rock on a rock
//! for seeds 1, 3 and 6 and the leaning rocks for 1, 2 and 6, as `Volume` does; the others roll
//! off (with their books closed) or part, and where `Smooth` settles them they hold. A rocking
//! rock (ε = 1, μ = 0) must keep its energy over 1e5 steps; a kicked rock must stop rocking.
mod engine_common;
use engine_common::*;
use rockfrag_core::contact::{ClipNarrowPhase, ContactEnergy, Contactee};
use rockfrag_core::dynamics::{BodyDesc, BodyId, World};
use rockfrag_core::math::{Rot3, Vec3};

const G: f64 = 9.81;
const SIZE: f64 = 0.2;

/// Settle `w` damped, then measure over 1 s undamped: (max point speed, |ΔE| / (m g d)).
fn hold(w: &mut World) -> (f64, f64) {
    w.set_numerical_damping(10.0);
    w.step((3.0 / w.dt()) as usize).unwrap();
    w.set_numerical_damping(0.0);
    let moving: Vec<usize> = (0..w.body_count()).filter(|&i| !w.fixed_flags()[i]).collect();
    let mass: f64 = moving.iter().map(|&i| w.masses()[i]).sum();
    let e0 = w.energy().total();
    let mut vmax = 0.0f64;
    for _ in 0..(1.0 / w.dt()) as usize {
        w.step_once().unwrap();
        for &i in &moving {
            vmax = vmax.max(w.velocities()[i].length() + w.angular_velocities()[i].length() * 0.5 * w.sizes()[i]);
        }
    }
    (vmax, (w.energy().total() - e0).abs() / (mass * G * SIZE))
}

fn world() -> (World, usize) {
    let mut w = awake_world(Vec3::new(0.0, 0.0, -G));
    let m = w.add_material(material(0.38, 0.59, 0.01)).unwrap();
    (w, m)
}

fn fixed(shape: rockfrag_core::geometry::ConvexPolyhedron, m: usize, position: Vec3, orientation: Rot3) -> BodyDesc {
    BodyDesc { fixed: true, orientation, ..body(shape, m, position, Vec3::ZERO) }
}

/// The number of contacts between two bodies.
fn body_contacts(w: &World) -> usize {
    w.contacts().iter().filter(|c| matches!(c.b, Contactee::Body(_))).count()
}

fn report(name: &str, seed: u64, w: &World, (vmax, de): (f64, f64)) {
    println!("{name}, seed {seed}: max speed {vmax:.2e} m/s, |ΔE|/(m g d) {de:.2e}, {} contacts ({} between bodies)", w.contacts().len(), body_contacts(w));
    for c in w.contacts() {
        println!("    {} - {:?}: normal {:.3?}, overlap {:.2e} m, force {:.3e} N", c.a, c.b, c.normal, c.overlap, c.normal_force);
    }
}

/// A 0.2 m rock dropped onto a fixed 0.4 m rock (on the floor, its shortest axis up).
fn rock_on_a_fixed_rock(seed: u64) -> World {
    let (mut w, m) = world();
    w.add_box(2.0, 2.0, 2.0, m);
    w.add_body(fixed(random_rock(100 + seed, 0.4), m, Vec3::new(0.0, 0.0, 0.2), Rot3::IDENTITY)).unwrap();
    w.add_body(BodyDesc { orientation: random_orientation(seed), ..body(random_rock(seed, SIZE), m, Vec3::new(0.01, -0.02, 0.47), Vec3::ZERO) }).unwrap();
    w
}

/// Two 0.2 m rocks standing on the floor 1 cm apart, their long axes tilted 30° from the
/// vertical towards each other, so that each tips onto the other: an A-frame, each rock on the
/// floor and on the other.
fn two_rocks_leaning_on_each_other(seed: u64) -> World {
    let (mut w, m) = world();
    w.add_box(2.0, 2.0, 2.0, m);
    for (side, k) in [(-1.0f64, 0u64), (1.0, 1)] {
        let tilt = Rot3::from_rotation_y(side * (std::f64::consts::FRAC_PI_2 - 0.52)) * Rot3::from_rotation_x(0.7 * (seed + k) as f64);
        let shape = random_rock(400 + 10 * seed + k, SIZE);
        let points: Vec<Vec3> = shape.vertices().iter().map(|v| tilt * *v).collect();
        let lowest = points.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
        let inner = points.iter().map(|p| -side * p.x).fold(f64::NEG_INFINITY, f64::max);
        let position = Vec3::new(side * (0.005 + inner), 0.0, 1e-4 - lowest);
        w.add_body(BodyDesc { orientation: tilt, ..body(shape, m, position, Vec3::ZERO) }).unwrap();
    }
    w
}

/// A 0.2 × 0.06 × 0.06 m bar leaning like a ladder between a fixed floor block and a fixed wall
/// block: both of its contacts are an edge lying on a face.
fn edge_on_a_face(seed: u64) -> World {
    let (mut w, m) = world();
    w.add_body(fixed(cuboid(1.0, 1.0, 0.2), m, Vec3::new(0.0, 0.0, -0.1), Rot3::IDENTITY)).unwrap();
    w.add_body(fixed(cuboid(0.2, 1.0, 0.6), m, Vec3::new(-0.1, 0.0, 0.3), Rot3::IDENTITY)).unwrap();
    let lean = 0.3 + 0.05 * seed as f64;
    let orientation = Rot3::from_rotation_y(-lean);
    let (half, thick) = (0.1, 0.03);
    // Its lower edge on the floor and its upper edge against the wall, 0.1 mm clear of both.
    let centre = Vec3::new(half * lean.sin() + thick * lean.cos() + 1e-4, 0.0, half * lean.cos() + thick * lean.sin() + 1e-4);
    w.add_body(BodyDesc { orientation, ..body(cuboid(0.06, 0.06, 0.2), m, centre, Vec3::ZERO) }).unwrap();
    w
}

/// A 0.2 m cube dropped face down onto a fixed block.
fn face_on_a_face(seed: u64) -> World {
    let (mut w, m) = world();
    w.add_body(fixed(cuboid(1.0, 1.0, 0.4), m, Vec3::new(0.0, 0.0, -0.2), Rot3::IDENTITY)).unwrap();
    let orientation = Rot3::from_rotation_z(0.3 * seed as f64) * Rot3::from_rotation_x(0.01 * seed as f64);
    w.add_body(BodyDesc { orientation, ..body(cuboid(SIZE, SIZE, SIZE), m, Vec3::new(0.05 * seed as f64, 0.0, 0.12), Vec3::ZERO) }).unwrap();
    w
}

/// Run `make`'s world for `seeds` with the polyhedra's contact `energy`; each must end with
/// `touching` contacts between bodies. Every seed is run and reported before the verdict.
fn probe(name: &str, make: impl Fn(u64) -> World, touching: usize, energy: ContactEnergy, seeds: &[u64]) {
    let mut worst = (0.0f64, 0.0f64);
    let mut not_touching = Vec::new();
    for &seed in seeds {
        let mut w = make(seed);
        w.set_narrow_phase(Box::new(ClipNarrowPhase { energy }));
        let r = hold(&mut w);
        report(&format!("{name} ({energy:?})"), seed, &w, r);
        if body_contacts(&w) != touching {
            not_touching.push(seed);
        }
        worst = (worst.0.max(r.0), worst.1.max(r.1));
    }
    assert!(not_touching.is_empty(), "{name} ({energy:?}), seeds {not_touching:?}: not the probe's {touching} contacts between bodies");
    assert!(worst.0 <= 1e-4 && worst.1 <= 1e-5, "{name} ({energy:?}): worst max speed {:.2e} m/s, worst |ΔE|/(m g d) {:.2e}", worst.0, worst.1);
}

/// With the depth's energy, seed 3 moves at 2e-2 m/s and gains 2.5e-4 m g d (issue #13).
#[test]
fn a_rock_on_a_fixed_rock_holds_still_with_the_smooth_energy() {
    probe("rock on a fixed rock", rock_on_a_fixed_rock, 1, ContactEnergy::Smooth, &[1, 2, 3]);
}

/// Without the twisting spring the rock turned about the contact's normal (seed 1 at 0.2 rad/s)
/// and seeds 1–3 moved at 0.03–0.18 m/s; seeds 2, 4 and 5 roll off the rock (module doc).
#[test]
fn a_rock_on_a_fixed_rock_holds_still_with_the_volume_energy() {
    probe("rock on a fixed rock", rock_on_a_fixed_rock, 1, ContactEnergy::Volume, &[1, 3, 6]);
}

/// Of seeds 1–6, 2, 4 and 5 roll off the fixed rock with the manifold, as with `Volume`
/// (below: their books stay closed as they roll).
#[test]
fn a_rock_on_a_fixed_rock_holds_still_with_the_manifold() {
    probe("rock on a fixed rock", rock_on_a_fixed_rock, 1, ContactEnergy::Manifold, &[1, 3, 6]);
}

/// A rock that rolls off the fixed rock is no contact defect if the contact neither makes nor
/// loses energy beyond its books while it rolls: seeds 2 and 5 with the manifold, in the 1 s
/// undamped (moving at more than 0.1 m/s), change the total energy by at most 1e-4 m g d.
#[test]
fn a_rock_rolling_off_a_fixed_rock_keeps_its_books_with_the_manifold() {
    for seed in [2, 5] {
        let mut w = rock_on_a_fixed_rock(seed);
        w.set_narrow_phase(Box::new(ClipNarrowPhase { energy: ContactEnergy::Manifold }));
        let (vmax, de) = hold(&mut w);
        report("rock rolling off a fixed rock (Manifold)", seed, &w, (vmax, de));
        assert!(vmax > 0.1 && de <= 1e-4, "seed {seed}: max speed {vmax:.2e} m/s, |ΔE|/(m g d) {de:.2e}");
    }
}

/// `make`'s world settled 3 s (damped) with `Smooth`.
fn settled_with_smooth(make: fn(u64) -> World) -> impl Fn(u64) -> World {
    move |seed| {
        let mut w = make(seed);
        w.set_narrow_phase(Box::new(ClipNarrowPhase { energy: ContactEnergy::Smooth }));
        w.set_numerical_damping(10.0);
        w.step((3.0 / w.dt()) as usize).unwrap();
        w
    }
}

/// Where `Smooth` settles the seeds that leave the probe's contact with the manifold, the
/// manifold holds them: a rock on a fixed rock, seed 2, and the leaning rocks, seed 3 (seeds 4
/// and 5 roll off or part with `Smooth` too).
#[test]
fn where_smooth_settles_them_the_manifold_holds_them() {
    probe("rock on a fixed rock, from Smooth's rest", settled_with_smooth(rock_on_a_fixed_rock), 1, ContactEnergy::Manifold, &[2]);
    probe("two rocks leaning on each other, from Smooth's rest", settled_with_smooth(two_rocks_leaning_on_each_other), 1, ContactEnergy::Manifold, &[3]);
}

/// Of seeds 1–6, 3, 4 and 5 part in the damped settle with the manifold, as with `Volume`.
#[test]
fn two_rocks_leaning_on_each_other_hold_still_with_the_manifold() {
    probe("two rocks leaning on each other", two_rocks_leaning_on_each_other, 1, ContactEnergy::Manifold, &[1, 2, 6]);
}

#[test]
fn two_rocks_leaning_on_each_other_hold_still() {
    for energy in [ContactEnergy::Depth, ContactEnergy::Smooth] {
        probe("two rocks leaning on each other", two_rocks_leaning_on_each_other, 1, energy, &[1, 2, 3]);
    }
}

#[test]
fn an_edge_lying_on_a_face_holds_still() {
    for energy in ContactEnergy::ALL {
        probe("edge on a face", edge_on_a_face, 2, energy, &[1, 2, 3]);
    }
}

#[test]
fn a_face_on_a_face_holds_still() {
    for energy in ContactEnergy::ALL {
        probe("face on a face", face_on_a_face, 1, energy, &[1, 2, 3]);
    }
}

/// A 0.2 m rock of material `m` settled in `w` on a fixed block (or on a wall), 3 s damped,
/// then at rest turning at `spin`, undamped: its id.
fn kicked(w: &mut World, m: usize, seed: u64, on_a_wall: bool, spin: Vec3) -> BodyId {
    if on_a_wall {
        w.add_plane(Vec3::ZERO, Vec3::Z, m);
    } else {
        w.add_body(fixed(cuboid(1.0, 1.0, 0.4), m, Vec3::new(0.0, 0.0, -0.2), Rot3::IDENTITY)).unwrap();
    }
    let id = w.add_body(BodyDesc { orientation: random_orientation(seed), ..body(random_rock(seed, SIZE), m, Vec3::new(0.0, 0.0, 0.13), Vec3::ZERO) }).unwrap();
    w.set_numerical_damping(10.0);
    w.step((3.0 / w.dt()) as usize).unwrap();
    w.set_numerical_damping(0.0);
    w.set_velocity(id, Vec3::ZERO).unwrap();
    w.set_angular_velocity(id, spin).unwrap();
    id
}

/// Energy of a rocking rock over 1e5 undamped steps, in m·g·d: the worst excursion |E − E₀|
/// (bounded oscillation of the integrator included) and the drift, the mean of E over the last
/// 1e4 steps minus that over the first 1e4.
struct Rocking {
    worst: f64,
    drift: f64,
}

/// A 0.2 m rock settled on a fixed block (or on a wall, the power-consistent control), ε = 1,
/// μ = 0, then set rocking by a turn of 0.11 rad/s about a horizontal axis and run undamped for
/// 1e5 steps.
fn rocking(seed: u64, energy: ContactEnergy, on_a_wall: bool) -> Rocking {
    let mut w = awake_world(Vec3::new(0.0, 0.0, -G));
    let m = w.add_material(material(1.0, 0.0, 0.01)).unwrap();
    w.set_narrow_phase(Box::new(ClipNarrowPhase { energy }));
    let id = kicked(&mut w, m, seed, on_a_wall, Vec3::new(0.1, 0.05, 0.0));
    let e0 = w.energy().total();
    let mgd = w.masses()[w.body_index(id).unwrap()] * G * SIZE;
    let (steps, window) = (100_000, 10_000);
    let (mut worst, mut first, mut last, mut contacts) = (0.0f64, 0.0, 0.0, 0);
    for n in 0..steps {
        w.step_once().unwrap();
        let e = w.energy().total() - e0;
        worst = worst.max(e.abs());
        first += if n < window { e } else { 0.0 };
        last += if n >= steps - window { e } else { 0.0 };
        contacts = contacts.max(w.contacts().len());
    }
    let r = Rocking { worst: worst / mgd, drift: (last - first) / window as f64 / mgd };
    let on = if on_a_wall { ", on a wall" } else { "" };
    println!("rocking rock ({energy:?}{on}), seed {seed}: worst |ΔE| {:.2e}, drift {:.2e} of m g d; up to {contacts} contacts, dt {:.2e} s", r.worst, r.drift, w.dt());
    r
}

/// The drift must stay within 1e-6 m g d with the smooth and the volume energies and the
/// manifold (up to 4.2e-7); the depth's (up to 2.6e-5) and the wall's (the power-consistent
/// control, up to 2.8e-6) are printed.
#[test]
fn a_rocking_rock_keeps_its_energy_with_the_smooth_volume_and_manifold_energies() {
    let mut worst = [0.0f64; 5];
    for seed in 1..=3 {
        let runs = [rocking(seed, ContactEnergy::Smooth, true), rocking(seed, ContactEnergy::Depth, false), rocking(seed, ContactEnergy::Smooth, false), rocking(seed, ContactEnergy::Volume, false), rocking(seed, ContactEnergy::Manifold, false)];
        for (w, r) in worst.iter_mut().zip(&runs) {
            *w = w.max(r.drift.abs());
        }
    }
    println!("worst drift of m g d: wall {:.2e}, Depth {:.2e}, Smooth {:.2e}, Volume {:.2e}, Manifold {:.2e}", worst[0], worst[1], worst[2], worst[3], worst[4]);
    assert!(worst[2] <= 1e-6, "smooth energy: worst drift {:.2e} of m g d", worst[2]);
    assert!(worst[3] <= 1e-6, "volume energy: worst drift {:.2e} of m g d", worst[3]);
    assert!(worst[4] <= 1e-6, "manifold: worst drift {:.2e} of m g d", worst[4]);
}

/// The kinetic energy left, as a fraction of the kick's, of a 0.2 m rock settled on a fixed
/// block (ε = 0.38, μ = 0.59, 3 s damped), kicked to ω = (0.3, 0.15, 0) rad/s and run 0.5 s
/// undamped: how strongly its rocking is damped by its landings.
fn rocking_left(seed: u64, energy: ContactEnergy) -> f64 {
    let (mut w, m) = world();
    w.set_narrow_phase(Box::new(ClipNarrowPhase { energy }));
    kicked(&mut w, m, seed, false, Vec3::new(0.3, 0.15, 0.0));
    let kick = w.energy().kinetic();
    w.step((0.5 / w.dt()) as usize).unwrap();
    let left = w.energy().kinetic() / kick;
    println!("kicked rock ({energy:?}), seed {seed}: kinetic energy left after 0.5 s {left:.2e} of the kick's");
    left
}

/// A rocking rock loses its energy at its landings: with the manifold each landing edge or
/// vertex is a loading of its own spring (Housner's rocking), so less than 1 % of the kick is
/// left after 0.5 s (`Depth` and `Smooth` leave 1e-4 to 5e-3, `Volume` 0.05 to 0.24, whose one
/// overlap hardly changes as the contact rolls: printed).
#[test]
fn a_kicked_rock_stops_rocking_with_the_manifold() {
    let mut worst = 0.0f64;
    for seed in 1..=3 {
        for energy in ContactEnergy::ALL {
            let left = rocking_left(seed, energy);
            if energy == ContactEnergy::Manifold {
                worst = worst.max(left);
            }
        }
    }
    assert!(worst < 1e-2, "manifold: {worst:.2e} of the kick's kinetic energy left");
}
