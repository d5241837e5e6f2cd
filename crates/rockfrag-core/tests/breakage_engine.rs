//! The breakage model inside the engine (spec §4): breakage frequency of single-particle drops
//! against the formula, delayed fracture, and the probe estimator against ordinary runs.
mod engine_common;
use engine_common::{awake_world, body, random_orientation};
use rockfrag_core::breakage::{breakage_probability, minimum_energy, BreakageSettings, Damage};
use rockfrag_core::dynamics::{BodyId, EnergyPartition};
use rockfrag_core::geometry::{random_rock, ConvexPolyhedron, RockParams};
use rockfrag_core::material::{BreakageParams, Material};
use rockfrag_core::math::Vec3;
use rockfrag_core::simulation::Simulation;

/// Soft ore (f_s = 0.01) so that the contacts take tens of steps.
fn soft_ore() -> Material {
    Material { stiffness_scale: 0.01, ..Material::ore() }
}

/// A cube of edge `a` centred at the origin.
fn cube(a: f64) -> ConvexPolyhedron {
    let pts: Vec<Vec3> = (0..8).map(|i| Vec3::new((i & 1) as f64 - 0.5, ((i >> 1) & 1) as f64 - 0.5, ((i >> 2) & 1) as f64 - 0.5) * a).collect();
    ConvexPolyhedron::from_points(&pts).unwrap()
}

/// `n` bodies in a grid 0.1 m apart, each with its lowest point `gap` above the floor z = 0,
/// falling at `speed` without gravity; returns the simulation and the original ids.
fn drops(shapes: Vec<ConvexPolyhedron>, speed: f64, settings: BreakageSettings) -> (Simulation, Vec<BodyId>) {
    let mut w = awake_world(Vec3::ZERO);
    let m = w.add_material(soft_ore()).unwrap();
    w.add_plane(Vec3::ZERO, Vec3::Z, m);
    let side = (shapes.len() as f64).sqrt().ceil() as usize;
    let ids = shapes
        .into_iter()
        .enumerate()
        .map(|(k, s)| {
            let lowest = s.vertices().iter().map(|v| v.z).fold(f64::INFINITY, f64::min) - s.centroid().z;
            let at = Vec3::new(0.1 * (k % side) as f64, 0.1 * (k / side) as f64, -lowest + 1e-4);
            let mut b = body(s, m, at, Vec3::new(0.0, 0.0, -speed));
            b.breakable = true;
            w.add_body(b).unwrap()
        })
        .collect();
    let mut sim = Simulation::new(w);
    sim.enable_breakage(settings).unwrap();
    (sim, ids)
}

/// How many of `ids` broke.
fn broken(sim: &Simulation, ids: &[BodyId]) -> usize {
    sim.breakage.as_ref().unwrap().events().iter().filter(|e| ids.contains(&e.parent_id)).count()
}

#[test]
fn drop_frequency_matches_the_formula() {
    let (n, a, v) = (400, 0.02, 13.4);
    let settings = BreakageSettings { seed: 7, energy_partition: EnergyPartition::Full, min_fragment_fraction: 0.3, ..Default::default() };
    let (mut sim, ids) = drops(vec![cube(a); n], v, settings);
    sim.run(6e-4).unwrap();
    let d = cube(a).size();
    let p = BreakageParams::ore();
    let expected = breakage_probability(0.5 * v * v - minimum_energy(d, &p), d, &p);
    let k = broken(&sim, &ids);
    let freq = k as f64 / n as f64;
    let band = 2.576 * (expected * (1.0 - expected) / n as f64).sqrt();
    println!("{n} cube drops at {v} m/s (d = {d:.4} m, full partition, rigid floor): broke {k} = {freq:.4}, formula P(½v² − E_min) = {expected:.4}, 99 % band ±{band:.4}");
    assert!((freq - expected).abs() <= band);
    // Every original body was loaded exactly once: its E_cum is ½v² − E_min to 2 %.
    let model = sim.breakage.as_ref().unwrap();
    let survivor = ids.iter().find(|id| sim.world.body_index(**id).is_some()).unwrap();
    let e = model.body(*survivor).unwrap().damage.e_cum;
    assert!((e / (0.5 * v * v - minimum_energy(d, &p)) - 1.0).abs() < 0.02, "E_cum {e}");
}

#[test]
fn fracture_can_come_on_a_later_loading() {
    // A cube bounces between a floor and a ceiling 0.05 m apart: two loadings, the second one
    // ε² = 0.144 times the first in energy.
    let (a, v) = (0.02, 25.0);
    let build = |seed: u64, probe: bool| {
        let settings = BreakageSettings { seed, probe, energy_partition: EnergyPartition::Full, min_fragment_fraction: 0.3, ..Default::default() };
        let (mut sim, ids) = drops(vec![cube(a)], v, settings);
        let m = 0;
        sim.world.add_plane(Vec3::new(0.0, 0.0, a + 0.05), -Vec3::Z, m);
        (sim, ids[0])
    };
    let (mut probe, id) = build(0, true);
    let mut first_contact_end = None;
    let mut touched = false;
    while probe.world.time() < 0.02 {
        probe.step(1).unwrap();
        let touching = !probe.world.contacts().is_empty();
        touched |= touching;
        if touched && !touching && first_contact_end.is_none() {
            first_contact_end = Some(probe.world.time());
        }
    }
    let t1 = first_contact_end.expect("first contact ended");
    let model = probe.breakage.as_ref().unwrap();
    let history = model.e_cum_history();
    let e1 = history.iter().filter(|(t, _)| *t <= t1).map(|h| h.1).fold(0.0, f64::max);
    let e2 = model.body(id).unwrap().damage.e_cum;
    let p = BreakageParams::ore();
    let d = cube(a).size();
    let (p1, p2) = (breakage_probability(e1, d, &p), breakage_probability(e2, d, &p));
    assert!(e2 > e1 * 1.05, "a second loading above E_min: E_cum {e1} then {e2}");
    // A seed whose strength survives the first loading but not the second.
    let seed = (0..100_000).find(|&s| (p1..p2).contains(&Damage::for_body(s, id).strength)).unwrap();
    let (mut sim, id) = build(seed, false);
    sim.run(0.02).unwrap();
    let events = sim.breakage.as_ref().unwrap().events();
    println!("E_cum {e1:.2} then {e2:.2} J/kg (P {p1:.4} → {p2:.4}); seed {seed}: first contact ended at {t1:.3e} s, fracture at {:.3e} s", events[0].time);
    assert_eq!(events[0].parent_id, id);
    assert!(events[0].time > t1, "t_frac {} must follow the first contact (ended {t1})", events[0].time);
}

#[test]
fn probe_probability_matches_ordinary_runs() {
    let (n, size, v) = (300, 0.025, 16.0);
    let shapes: Vec<ConvexPolyhedron> = (0..n)
        .map(|k| {
            let rock = random_rock(size, k, &RockParams::default()).unwrap();
            rock.transformed(random_orientation(k), Vec3::ZERO)
        })
        .collect();
    let settings = |probe| BreakageSettings { seed: 3, probe, min_fragment_fraction: 0.3, ..Default::default() };
    let (mut probe, ids) = drops(shapes.clone(), v, settings(true));
    probe.run(8e-4).unwrap();
    let p = BreakageParams::ore();
    let model = probe.breakage.as_ref().unwrap();
    let p_run: Vec<f64> = ids.iter().map(|id| model.body(*id).unwrap().damage.probability(probe.world.sizes()[probe.world.body_index(*id).unwrap()], &p)).collect();
    let (mut ordinary, _) = drops(shapes, v, settings(false));
    ordinary.run(8e-4).unwrap();
    let k = broken(&ordinary, &ids);
    let mean_p = p_run.iter().sum::<f64>() / n as f64;
    let freq = k as f64 / n as f64;
    let sigma = p_run.iter().map(|p| p * (1.0 - p)).sum::<f64>().sqrt() / n as f64;
    let events = ordinary.breakage.as_ref().unwrap().events();
    let agree = ids
        .iter()
        .zip(&p_run)
        .filter(|(id, pr)| events.iter().any(|e| e.parent_id == **id) == (Damage::for_body(3, **id).strength < **pr))
        .count();
    println!("{n} rock drops at {v} m/s: probe mean P_run = {mean_p:.4}, ordinary broken fraction = {freq:.4} (σ = {sigma:.4}); per-body outcome = (U < P_run) for {agree}/{n}");
    assert!(mean_p > 0.05 && mean_p < 0.95, "choose a speed with an informative P: {mean_p}");
    assert!((freq - mean_p).abs() <= 3.0 * sigma);
}

#[test]
fn a_breakage_into_one_piece_leaves_it_unbreakable() {
    // With a minimum fragment size of 0.99 d every child is absorbed: nothing splits off. The
    // cube is left as it is and must not break into itself at each later step of the loading.
    let settings = BreakageSettings { seed: 7, energy_partition: EnergyPartition::Full, min_fragment_fraction: 0.99, ..Default::default() };
    let (mut sim, ids) = drops(vec![cube(0.02); 50], 13.4, settings);
    sim.run(6e-4).unwrap();
    let events = sim.breakage.as_ref().unwrap().events();
    assert!(!events.is_empty(), "some of the 50 cubes break at 13.4 m/s");
    let world = &sim.world;
    for e in events {
        assert!(ids.contains(&e.parent_id), "only the original cubes break, not their one-piece fragments: {e:?}");
        // Left as it was (same body, its contacts kept), and unbreakable from then on.
        assert_eq!(e.fragment_ids, vec![e.parent_id]);
        let k = world.body_index(e.parent_id).unwrap();
        assert!(!world.breakable_flags()[k]);
    }
    assert_eq!(world.body_ids().len(), 50, "no body replaced");
    println!("{} of 50 cubes broke into one piece each", events.len());
}
