//! Bodies born overlapping (fragments of a breakage, or bodies placed so): the overlap they are
//! born with is adopted — no loading work, no hysteresis booked — and the spring energy it
//! holds is booked under `EnergyBalance::restructured`, so the total stays constant across a
//! breakage (spec §3 energy balance, §4 "specific contact energy": work while the overlap
//! increases).
mod engine_common;
use engine_common::{awake_world, body, material, random_rock};
use rockfrag_core::breakage::{BreakageSettings, T10Energy};
use rockfrag_core::contact::{ClipNarrowPhase, ContactEnergy};
use rockfrag_core::dynamics::EnergyPartition;
use rockfrag_core::material::Material;
use rockfrag_core::math::Vec3;
use rockfrag_core::simulation::Simulation;

#[test]
fn a_body_born_overlapping_the_floor_gets_no_loading_work_and_keeps_the_total() {
    let mut w = awake_world(Vec3::ZERO);
    let m = w.add_material(material(0.38, 0.0, 0.01)).unwrap();
    w.add_plane(Vec3::ZERO, Vec3::Z, m);
    let rock = random_rock(3, 0.2);
    let lowest = rock.vertices().iter().map(|v| v.z).fold(f64::INFINITY, f64::min) - rock.centroid().z;
    // 1 mm into the floor, at rest: the spring pushes it out.
    let id = w.add_body(body(rock, m, Vec3::new(0.0, 0.0, -lowest - 1e-3), Vec3::ZERO)).unwrap();
    let e0 = w.energy();
    assert_eq!(e0.total(), e0.potential);
    w.step_once().unwrap();
    let e1 = w.energy();
    assert!(e1.elastic > 0.0, "the overlap is held by the spring");
    // One step of velocity Verlet: kinetic + elastic equals the adopted energy to O(dt²).
    assert!((e1.restructured + e1.elastic + e1.kinetic()).abs() < 1e-3 * e1.elastic, "{e1:?}");
    assert!(e1.restructured < 0.0);
    assert_eq!(w.body_loading_energy(id), 0.0, "no loading work for the overlap it was born with");
    assert_eq!(e1.dissipated_normal, 0.0);
    for _ in 0..2000 {
        w.step_once().unwrap();
    }
    let e = w.energy();
    // Pushed out: the adopted spring energy became kinetic energy, total unchanged.
    assert!(w.contacts().is_empty() && e.kinetic() > 0.9 * e1.elastic, "{e:?}");
    let error = (e.total() - e0.total()).abs() / e1.elastic;
    println!("born 1 mm deep: adopted {:.4e} J, kinetic after the push-out {:.4e} J, total error {error:.2e} of it", -e1.restructured, e.kinetic());
    // The step's O(dt²) error at the start and end of the contact, no more.
    assert!(error < 1e-2, "total {} -> {}", e0.total(), e.total());
}

#[test]
fn total_energy_is_kept_across_a_breakage_on_the_floor() {
    breakage_on_the_floor(ContactEnergy::Depth);
}

#[test]
fn total_energy_is_kept_across_a_breakage_on_the_floor_with_the_smooth_energy() {
    breakage_on_the_floor(ContactEnergy::Smooth);
}

#[test]
fn total_energy_is_kept_across_a_breakage_on_the_floor_with_the_volume_energy() {
    breakage_on_the_floor(ContactEnergy::Volume);
}

/// The manifold: every point of a newborn's contact adopts its depth.
#[test]
fn total_energy_is_kept_across_a_breakage_on_the_floor_with_the_manifold() {
    breakage_on_the_floor(ContactEnergy::Manifold);
}

fn breakage_on_the_floor(energy: ContactEnergy) {
    // A 0.3 m rock at 14 m/s onto the floor, no gravity; seeds until one breaks into fragments
    // of ≥ 10 % of its size. Kinetic energy is split exactly (v + ω × r), the springs of the
    // parent's contacts and of the fragments' birth contacts go to `restructured`.
    let mut ore = Material::ore();
    ore.stiffness_scale = 0.01;
    let mut tried = 0;
    for seed in 0..20 {
        let mut w = awake_world(Vec3::ZERO);
        w.set_narrow_phase(Box::new(ClipNarrowPhase { energy }));
        let m = w.add_material(ore.clone()).unwrap();
        w.add_plane(Vec3::ZERO, Vec3::Z, m);
        let rock = random_rock(seed, 0.3);
        let lowest = rock.vertices().iter().map(|v| v.z).fold(f64::INFINITY, f64::min) - rock.centroid().z;
        let mut b = body(rock, m, Vec3::new(0.0, 0.0, -lowest + 1e-4), Vec3::new(0.0, 0.0, -14.0));
        b.breakable = true;
        w.add_body(b).unwrap();
        let mut sim = Simulation::new(w);
        // At the crossing (not the default event peak) the rock breaks while it is still being
        // pressed into the floor, so the fragments are born into rock–rock and floor contacts
        // under load: the case this test is about.
        let settings = BreakageSettings { seed, energy_partition: EnergyPartition::Full, min_fragment_fraction: 0.1,
                                          t10_energy: T10Energy::Crossing, ..Default::default() };
        sim.enable_breakage(settings).unwrap();
        let e0 = sim.world.energy();
        let scale = e0.kinetic();
        // Step by step: the total may move by the integrator's error, O(1e-4) of the kinetic
        // energy per step here, but not jump when a body is replaced by its fragments (the
        // springs of ~100 fragment contacts would add ½ K δ² each without the adoption).
        let (mut events, mut worst_jump) = (0, 0.0f64);
        while sim.world.time() < 1e-3 {
            let before = sim.world.energy().total();
            sim.step(1).unwrap();
            let now = sim.breakage.as_ref().unwrap().events().len();
            if now > events {
                worst_jump = worst_jump.max((sim.world.energy().total() - before).abs() / scale);
                events = now;
            }
        }
        tried += 1;
        if events == 0 {
            continue;
        }
        let e = sim.world.energy();
        let drift = (e.total() - e0.total()) / scale;
        println!("{energy:?}, seed {seed}: {events} breakage(s), {} bodies, restructured {:.4e} J, largest jump at a breakage step {worst_jump:.2e}, drift over 1 ms {drift:.2e} of the initial kinetic energy {scale:.4e} J", sim.world.body_ids().len(), e.restructured);
        assert!(sim.world.body_ids().len() > 2);
        assert!(worst_jump < 1e-3, "the total jumped by {worst_jump} of the kinetic energy at a breakage");
        // Polyhedral contacts are not exactly conservative (the contact normal and point jump
        // between faces): a pile of fragments drifts by about 1 % here (33× the kinetic energy
        // without the adoption).
        assert!(drift.abs() < 3e-2, "energy drift {drift} over the breakage: {e:?}");
        return;
    }
    panic!("none of {tried} rocks broke");
}

/// Σ m v and Σ (x × m v + R I Rᵀ ω) of the moving bodies other than `except`.
fn momenta(w: &rockfrag_core::dynamics::World, except: u64) -> (Vec3, Vec3) {
    let (mut p, mut l) = (Vec3::ZERO, Vec3::ZERO);
    for i in (0..w.body_ids().len()).filter(|&i| !w.fixed_flags()[i] && w.body_ids()[i] != except) {
        let (m, x, v, q) = (w.masses()[i], w.positions()[i], w.velocities()[i], w.orientations()[i]);
        let spin = q * (w.principal_inertias()[i] * (q.inverse() * w.angular_velocities()[i]));
        p += m * v;
        l += x.cross(m * v) + spin;
    }
    (p, l)
}

#[test]
fn a_breakage_keeps_momentum_and_the_other_contacts_history() {
    // No gravity: a spinning 0.3 m rock hits a free 0.4 m rock at 14 m/s and breaks. Contact
    // forces are equal and opposite at one point and the free-rotor integrator conserves both
    // momenta, so Σ p and Σ L of all moving bodies stay constant through the breakage (the
    // fragments get v + ω × r and ω). Meanwhile, far away, a cube is pressed slowly into a fixed
    // one: the loading work of that contact keeps growing across the breakage step (its history
    // is not reset when the pair list is rebuilt). Found with it: the eigen solver's absolute
    // tolerance gave fragments a wrong inertia tensor (ΔL/L was 7e-3 here, now 1e-15).
    let mut ore = Material::ore();
    ore.stiffness_scale = 0.01;
    for seed in 0..20 {
        let mut w = awake_world(Vec3::ZERO);
        let m = w.add_material(ore.clone()).unwrap();
        let mut block = body(random_rock(seed, 0.3), m, Vec3::ZERO, Vec3::new(14.0, 0.0, 0.0));
        block.angular_velocity = Vec3::new(0.0, 20.0, 30.0);
        block.breakable = true;
        w.add_body(block).unwrap();
        w.add_body(body(random_rock(100 + seed, 0.4), m, Vec3::new(0.37, 0.0, 0.0), Vec3::ZERO)).unwrap();
        let cube = |a: f64| rockfrag_core::geometry::ConvexPolyhedron::from_points(&(0..8).map(|i| Vec3::new((i & 1) as f64 - 0.5, ((i >> 1) & 1) as f64 - 0.5, ((i >> 2) & 1) as f64 - 0.5) * a).collect::<Vec<_>>()).unwrap();
        let mut anvil = body(cube(0.2), m, Vec3::new(0.0, 3.0, 0.0), Vec3::ZERO);
        anvil.fixed = true;
        let anvil = w.add_body(anvil).unwrap();
        let pressed = w.add_body(body(cube(0.2), m, Vec3::new(0.0, 3.0, 0.2 - 1e-6), Vec3::new(0.0, 0.0, -0.05))).unwrap();
        let mut sim = Simulation::new(w);
        let settings = BreakageSettings { seed, energy_partition: EnergyPartition::Full, min_fragment_fraction: 0.2, ..Default::default() };
        sim.enable_breakage(settings).unwrap();
        let (p0, l0) = momenta(&sim.world, pressed);
        let pressed_work = |w: &rockfrag_core::dynamics::World| w.contacts().iter().filter(|c| (c.a == anvil || c.a == pressed) && c.b == rockfrag_core::contact::history::Contactee::Body(if c.a == anvil { pressed } else { anvil })).map(|c| c.loading_work).next();
        let mut last_work = 0.0;
        let mut broke_at = None;
        while sim.world.time() < 5e-4 {
            sim.step(1).unwrap();
            let events = sim.breakage.as_ref().unwrap().events().len();
            if let Some(work) = pressed_work(&sim.world) {
                assert!(work >= last_work, "the pressed contact's loading work fell from {last_work} to {work} at t = {}", sim.world.time());
                last_work = work;
            }
            if events > 0 && broke_at.is_none() {
                broke_at = Some(sim.world.time());
            }
        }
        let Some(t) = broke_at else { continue };
        let (p, l) = momenta(&sim.world, pressed);
        let (p_scale, l_scale) = (p0.length(), l0.length().max(p0.length() * 0.3));
        println!("seed {seed}: broke at {t:.3e} s into {} bodies; |Δp|/|p| = {:.2e}, |ΔL|/|L| = {:.2e}, pressed contact's loading work {last_work:.3e} J", sim.world.body_ids().len(), (p - p0).length() / p_scale, (l - l0).length() / l_scale);
        assert!(sim.world.body_ids().len() > 5 && last_work > 0.0);
        assert!((p - p0).length() < 1e-10 * p_scale, "{p:?} vs {p0:?}");
        assert!((l - l0).length() < 1e-10 * l_scale, "{l:?} vs {l0:?}");
        return;
    }
    panic!("no block broke");
}
