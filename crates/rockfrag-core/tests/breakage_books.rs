//! Found by the reliability campaign (issue #18, docs/reliability.md): a breakage that books
//! fines took their kinetic and potential energy out of the simulation without booking it, so
//! the energy total fell by up to 36 % of the run's energy scale at a breakage. `World::replace_body`
//! now books what the parts do not carry on under `EnergyBalance::restructured`.
use rockfrag_core::breakage::targets::Targets;
use rockfrag_core::breakage::{fragment, CellRules, FinesPolicy};
use rockfrag_core::dynamics::{BodyDesc, World};
use rockfrag_core::geometry::{random_rock, RockParams};
use rockfrag_core::material::Material;
use rockfrag_core::math::{Rot3, Vec3};
use rockfrag_core::rng;

/// Energy total and its mechanical part before and after breaking a spinning, falling rock
/// into its Laguerre cells with `fines`.
fn break_once(fines: FinesPolicy, seed: u64) -> (f64, f64, f64, f64) {
    let mut world = World::new(Vec3::new(0.0, 0.0, -9.81));
    let m = world.add_material(Material::ore()).unwrap();
    let shape = random_rock(0.4, seed, &RockParams::default()).unwrap();
    let mut desc = BodyDesc::new(shape, m, Vec3::new(1.0, 2.0, 5.0));
    desc.orientation = Rot3::from_axis_angle(Vec3::new(3.0, -1.0, 2.0).normalize(), 1.1);
    (desc.velocity, desc.angular_velocity) = (Vec3::new(2.0, 0.5, -11.0), Vec3::new(-8.0, 20.0, 3.0));
    let id = world.add_body(desc).unwrap();
    let i = world.body_index(id).unwrap();
    let e0 = world.energy();
    let parent = world.world_shape(id).unwrap();
    let targets = Targets { sizes: vec![0.3, 0.2, 0.15, 0.12, 0.1], fines_fraction: 0.25 };
    let (v, w) = (world.velocities()[i], world.angular_velocities()[i]);
    let split = fragment(&parent, v, w, parent.vertices()[0], &targets, 0.03, fines, CellRules::default(), &mut rng::stream(seed, "test", 0)).unwrap();
    let parts = split
        .fragments
        .into_iter()
        .map(|f| BodyDesc { position: f.shape.centroid(), velocity: f.velocity, angular_velocity: f.angular_velocity, ..BodyDesc::new(f.shape, m, Vec3::ZERO) })
        .collect();
    world.replace_body(id, parts).unwrap();
    let e1 = world.energy();
    let mechanical = |e: &rockfrag_core::dynamics::EnergyBalance| e.kinetic() + e.potential;
    (e0.total(), e1.total(), mechanical(&e0), mechanical(&e1))
}

#[test]
fn booked_fines_keep_the_energy_total_across_a_breakage() {
    for seed in 0..3 {
        let (total0, total1, mech0, mech1) = break_once(FinesPolicy::Book, seed);
        // A quarter of the mass left as fines: the bodies carry on about 3/4 of the energy.
        assert!(mech1 < 0.8 * mech0, "{mech1} of {mech0}");
        let error = (total1 - total0).abs() / mech0;
        println!("book, seed {seed}: bodies keep {:.4} of the mechanical energy, total changed by {error:.2e} of it", mech1 / mech0);
        assert!(error < 1e-12, "{error:e}");
    }
}

#[test]
fn absorbed_fines_keep_the_mechanical_energy_itself() {
    // Fragments moving with the parent's rigid velocity field carry its kinetic energy exactly
    // (Σ ½ m_k |v + ω × r_k|² + ½ ω·I_k ω = ½ m |v|² + ½ ω·I ω, parallel-axis theorem).
    for seed in 0..3 {
        let (total0, total1, mech0, mech1) = break_once(FinesPolicy::Absorb, seed);
        assert!((mech1 - mech0).abs() < 1e-12 * mech0, "{mech1} vs {mech0}");
        assert!((total1 - total0).abs() < 1e-12 * mech0);
    }
}
