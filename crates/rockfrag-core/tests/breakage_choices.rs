//! The modelling choices of the breakage step (`breakage::choices`), each against a case with a
//! known answer: the event-peak energy is the E_cum a probe run reaches over the same loading
//! event; a newborn charged with its birth overlap holds ½ K_nl δ² of loading work and that
//! work per mass as E_cum; the Laguerre layouts; every choice conserves mass, volume and both
//! momenta to round-off at every breakage of a run.
mod engine_common;
use engine_common::{awake_world, body};
use rockfrag_core::breakage::{
    fragment, minimum_energy, target_sizes, BreakageSettings, CellRules, CellWeights, FinesPolicy, GeneratorLayout, NewbornLoading, ProgenyCurve, T10Energy,
};
use rockfrag_core::contact::pair_law::{pair_law, particle_stiffness};
use rockfrag_core::dynamics::{EnergyPartition, World};
use rockfrag_core::geometry::{random_rock, ConvexPolyhedron, RockParams};
use rockfrag_core::material::{BreakageParams, Material};
use rockfrag_core::math::{Rot3, Vec3};
use rockfrag_core::rng;
use rockfrag_core::simulation::Simulation;

fn ore() -> Material {
    Material { stiffness_scale: 0.01, ..Material::ore() }
}

/// A 0.3 m rock of the spec's shape just above a floor, falling at `speed` (no gravity), breakable.
fn floor_drop(seed: u64, speed: f64) -> World {
    let mut w = awake_world(Vec3::ZERO);
    let m = w.add_material(ore()).unwrap();
    w.add_plane(Vec3::ZERO, Vec3::Z, m);
    let rock = random_rock(0.3, seed, &RockParams::default()).unwrap();
    let lowest = rock.vertices().iter().map(|v| v.z).fold(f64::INFINITY, f64::min) - rock.centroid().z;
    let mut b = body(rock, m, Vec3::new(0.0, 0.0, -lowest + 1e-4), Vec3::new(0.0, 0.0, -speed));
    b.breakable = true;
    w.add_body(b).unwrap();
    w
}

fn settings(seed: u64) -> BreakageSettings {
    BreakageSettings { seed, energy_partition: EnergyPartition::Full, min_fragment_fraction: 0.1, check_invariants: true, ..Default::default() }
}

/// Step until the first breakage (or `t_end`); the first event's (time, E_cum).
fn first_break(sim: &mut Simulation, t_end: f64) -> Option<(f64, f64)> {
    while sim.world.time() < t_end {
        sim.step(1).unwrap();
        if let Some(e) = sim.breakage.as_ref().unwrap().events().first() {
            return Some((e.time, e.e_cum));
        }
    }
    None
}

#[test]
fn event_peak_breaks_when_the_load_stops_rising_with_the_energy_reached() {
    // E_cum only grows while the specific contact energy e_c (the loading work of the body's
    // contacts per mass) grows. With `EventPeak` the breakage is decided at the crossing
    // P(E_cum) > U, as with `Crossing`, and made at the first later step where e_c no longer
    // grows (the body starts to unload) or falls below E_min, with the E_cum reached then. The
    // known answer comes from a probe run of the same rock (same trajectory until the break).
    let mut checked = 0;
    for seed in 0..12 {
        let run = |t10_energy, probe| {
            let mut sim = Simulation::new(floor_drop(seed, 10.0));
            sim.enable_breakage(BreakageSettings { t10_energy, probe, ..settings(seed) }).unwrap();
            sim
        };
        let mut crossing = run(T10Energy::Crossing, false);
        let Some((t_cross, e_cross)) = first_break(&mut crossing, 2e-3) else { continue };
        let mut peak = run(T10Energy::EventPeak, false);
        let (t_peak, e_peak) = first_break(&mut peak, 2e-3).expect("decided at the crossing, so it breaks");
        let mut probe = run(T10Energy::Crossing, true);
        let id = probe.world.body_ids()[0];
        let e_min = minimum_energy(probe.world.sizes()[0], ore().breakage.as_ref().unwrap());
        let mut last_e_c = 0.0;
        let expected = loop {
            probe.step(1).unwrap();
            let e_c = probe.world.body_loading_energy(id) / probe.world.masses()[0];
            let e_cum = probe.breakage.as_ref().unwrap().body(id).unwrap().damage.e_cum;
            if probe.world.time() > t_cross * (1.0 + 1e-12) && (e_c <= last_e_c || e_c < e_min) {
                break (probe.world.time(), e_cum);
            }
            last_e_c = e_c;
        };
        println!("seed {seed}: crossing at {t_cross:.4e} s, E_cum {e_cross:.3} J/kg; event peak at {t_peak:.4e} s, {e_peak:.3} J/kg (probe: load stops rising at {:.4e} s, {:.3} J/kg)", expected.0, expected.1);
        assert!(t_peak > t_cross && e_peak >= e_cross);
        assert_eq!((t_peak, e_peak), expected);
        checked += 1;
        if checked == 3 {
            return;
        }
    }
    panic!("only {checked} rocks broke");
}

#[test]
fn a_newborn_charged_with_its_overlap_holds_its_loading_work() {
    // A cube standing on one vertex, born 0.1 mm into the floor at rest (no gravity): with
    // charging on, the contact starts with the loading work ½ K_nl δ² of its overlap (the
    // overlap then only falls, so no more is added); without, with none.
    let cube = |a: f64| ConvexPolyhedron::from_points(&(0..8).map(|i| Vec3::new((i & 1) as f64 - 0.5, ((i >> 1) & 1) as f64 - 0.5, ((i >> 2) & 1) as f64 - 0.5) * a).collect::<Vec<_>>()).unwrap();
    for charge in [true, false] {
        let mut w = awake_world(Vec3::ZERO);
        let m = w.add_material(ore()).unwrap();
        w.add_plane(Vec3::ZERO, Vec3::Z, m);
        w.set_charge_newborns(charge);
        w.set_energy_partition(EnergyPartition::Full);
        let q = Rot3::from_rotation_arc(Vec3::new(1.0, 1.0, 1.0).normalize(), Vec3::Z);
        let shape = cube(0.2);
        let depth = 1e-4;
        let lowest = shape.vertices().iter().map(|&v| (q * v).z).fold(f64::INFINITY, f64::min);
        let mut b = body(shape.clone(), m, Vec3::new(0.0, 0.0, -lowest - depth), Vec3::ZERO);
        b.orientation = q;
        let id = w.add_body(b).unwrap();
        w.step_once().unwrap();
        let c = w.contacts()[0];
        let k = pair_law(particle_stiffness(&ore(), shape.size()), particle_stiffness(&ore(), shape.size()), &ore(), &ore(), 0.5).normal.loading;
        let expected = if charge { 0.5 * k * depth * depth } else { 0.0 };
        println!("charge {charge}: loading work {:.6e} J, ½ K_nl δ² = {:.6e} J", c.loading_work, 0.5 * k * depth * depth);
        assert!((c.loading_work - expected).abs() <= 1e-6 * 0.5 * k * depth * depth, "{} vs {expected}", c.loading_work);
        assert_eq!(w.body_loading_energy(id), c.loading_work, "the body's share (full against a wall)");
    }
}

#[test]
fn charged_fragments_start_with_their_birth_work_per_mass() {
    // After a breakage on the floor, each fragment's E_cum at its first update is its loading
    // energy then (Σ of its share of its contacts' loading work, the birth work ½ K δ² included)
    // divided by its mass; adopted fragments start at zero.
    for seed in 0..12 {
        let mut runs = Vec::new();
        for newborn_loading in [NewbornLoading::Charge, NewbornLoading::Adopt] {
            let mut sim = Simulation::new(floor_drop(seed, 14.0));
            sim.enable_breakage(BreakageSettings { newborn_loading, ..settings(seed) }).unwrap();
            if first_break(&mut sim, 2e-3).is_none() {
                break;
            }
            let ids = sim.breakage.as_ref().unwrap().events()[0].fragment_ids.clone();
            sim.step(1).unwrap();
            let w = &sim.world;
            let model = sim.breakage.as_ref().unwrap();
            let params = ore().breakage.unwrap();
            let per_mass: Vec<(f64, f64, f64)> = ids
                .iter()
                .filter_map(|&k| {
                    let i = w.body_index(k)?;
                    Some((model.body(k)?.damage.e_cum, w.body_loading_energy(k) / w.masses()[i], minimum_energy(w.sizes()[i], &params)))
                })
                .collect();
            runs.push(per_mass);
        }
        let [charged, adopted] = runs.as_slice() else { continue };
        let loaded = charged.iter().filter(|p| p.1 > 0.0).count();
        println!("seed {seed}: {} fragments, {loaded} loaded at birth, largest birth work {:.3e} J/kg", charged.len(), charged.iter().map(|p| p.1).fold(0.0, f64::max));
        assert!(loaded > 0);
        for &(e_cum, e_c, _) in charged {
            assert!((e_cum - e_c).abs() <= 1e-12 * e_c.max(1.0), "E_cum {e_cum} vs birth work per mass {e_c}");
        }
        // Adopted: only the loading of the first step counts, by the loading-peak rule.
        for &(e_cum, e_c, e_min) in adopted {
            assert!((e_cum - (e_c - e_min).max(0.0)).abs() <= 1e-12 * e_c.max(1.0), "{e_cum} vs {e_c} − {e_min}");
        }
        let (charged_sum, adopted_sum): (f64, f64) = (charged.iter().map(|p| p.0).sum(), adopted.iter().map(|p| p.0).sum());
        assert!(charged_sum > adopted_sum, "{charged_sum} vs {adopted_sum}");
        return;
    }
    panic!("no rock broke");
}

/// Spearman-like rank correlation of fragment size with distance from the contact point.
fn size_distance_correlation(generators: GeneratorLayout, weights: CellWeights, seed: u64) -> (f64, usize) {
    let p = random_rock(0.5, seed, &RockParams::default()).unwrap();
    let curve = ProgenyCurve::new(0.3, p.size(), &BreakageParams::ore()).unwrap();
    let min_size = 0.05 * p.size();
    let mut r = rng::stream(seed, "fragments", 0);
    let targets = target_sizes(&curve, p.volume(), min_size, &mut r);
    let contact = *p.vertices().iter().min_by(|a, b| a.z.total_cmp(&b.z)).unwrap();
    let split = fragment(&p, Vec3::ZERO, Vec3::ZERO, contact, &targets, min_size, FinesPolicy::Absorb, CellRules { generators, weights }, &mut r).unwrap();
    let vol: f64 = split.fragments.iter().map(|f| f.shape.volume()).sum();
    assert!((vol / p.volume() - 1.0).abs() < 1e-12, "{generators:?} {weights:?}: volume {vol}");
    let rank = |x: Vec<f64>| {
        let mut idx: Vec<usize> = (0..x.len()).collect();
        idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
        let mut r = vec![0.0; x.len()];
        idx.iter().enumerate().for_each(|(k, &i)| r[i] = k as f64);
        r
    };
    let a = rank(split.fragments.iter().map(|f| f.shape.size()).collect());
    let b = rank(split.fragments.iter().map(|f| f.shape.centroid().distance(contact)).collect());
    let n = a.len() as f64;
    let mean = (n - 1.0) / 2.0;
    let cov: f64 = a.iter().zip(&b).map(|(x, y)| (x - mean) * (y - mean)).sum();
    let var: f64 = a.iter().map(|x| (x - mean).powi(2)).sum();
    (cov / var, split.fragments.len())
}

#[test]
fn shells_put_small_fragments_near_the_contact_point_and_uniform_does_not() {
    let mean = |g, w| (0..6).map(|s| size_distance_correlation(g, w, s).0).sum::<f64>() / 6.0;
    let shells = mean(GeneratorLayout::Shells, CellWeights::Targets);
    let uniform = mean(GeneratorLayout::Uniform, CellWeights::Targets);
    let voronoi = mean(GeneratorLayout::Shells, CellWeights::Equal);
    println!("rank correlation of size with distance from the contact point: shells {shells:.2}, uniform {uniform:.2}, shells with equal weights {voronoi:.2}");
    assert!(shells > 0.4, "{shells}");
    assert!(uniform.abs() < 0.25, "{uniform}");
    // Equal weights keep the generators' layout: small cells where the generators are dense.
    assert!(voronoi > 0.2, "{voronoi}");
}

#[test]
fn every_choice_conserves_mass_volume_and_momenta_at_every_breakage() {
    // `check_invariants` stops the step with an error at the first miss (1e-12 relative).
    let choices = [
        BreakageSettings { fines: FinesPolicy::Book, ..settings(0) },
        BreakageSettings { fines: FinesPolicy::Fragments, ..settings(0) },
        BreakageSettings { t10_energy: T10Energy::EventPeak, ..settings(0) },
        BreakageSettings { newborn_loading: NewbornLoading::Charge, inherit_damage: 0.5, ..settings(0) },
        BreakageSettings { generators: GeneratorLayout::Uniform, weights: CellWeights::Equal, ..settings(0) },
    ];
    for s in choices {
        let mut broke = false;
        for seed in 0..12 {
            let mut sim = Simulation::new(floor_drop(seed, 14.0));
            sim.enable_breakage(BreakageSettings { seed, ..s.clone() }).unwrap();
            while sim.world.time() < 1e-3 {
                sim.step(1).unwrap_or_else(|e| panic!("{s:?}, seed {seed}: {e}"));
            }
            let events = sim.breakage.as_ref().unwrap().events().len();
            if events > 0 {
                println!("{:?} {:?} {:?} {:?}/{:?}: {events} breakages, {} bodies, all conserved", s.fines, s.t10_energy, s.newborn_loading, s.generators, s.weights, sim.world.body_ids().len());
                broke = true;
                break;
            }
        }
        assert!(broke, "{s:?}: nothing broke");
    }
}

#[test]
fn cutoff_fragments_are_made_at_the_minimum_size() {
    // With `Fragments`, the fines F(d_min)·V are targets at the minimum size: measured here is
    // how much of that volume the tessellation keeps in cells below 1.5 d_min (cells smaller
    // than d_min are merged into neighbours) against `Absorb`, which makes no such targets.
    let p = random_rock(0.5, 3, &RockParams::default()).unwrap();
    let min_size = 0.05 * p.size();
    let fine_volume = |fines: FinesPolicy, t10: f64| {
        let curve = ProgenyCurve::new(t10, p.size(), &BreakageParams::ore()).unwrap();
        let mut r = rng::stream(9, "fragments", 0);
        let mut targets = target_sizes(&curve, p.volume(), min_size, &mut r);
        if fines == FinesPolicy::Fragments {
            targets = targets.with_cutoff_fragments(p.volume(), min_size);
        }
        let split = fragment(&p, Vec3::ZERO, Vec3::ZERO, p.vertices()[0], &targets, min_size, fines, CellRules::default(), &mut r).unwrap();
        assert!(split.fragments.iter().all(|f| f.shape.size() >= min_size * (1.0 - 1e-9)));
        let fine: f64 = split.fragments.iter().filter(|f| f.shape.size() < 1.5 * min_size).map(|f| f.shape.volume()).sum();
        (fine / p.volume(), curve.passing(min_size))
    };
    for t10 in [0.3, 0.6] {
        let (made, passing) = fine_volume(FinesPolicy::Fragments, t10);
        let (absorbed, _) = fine_volume(FinesPolicy::Absorb, t10);
        println!("t10 {t10}: F(d_min) = {passing:.3}; volume fraction in cells < 1.5 d_min: fragments {made:.3}, absorb {absorbed:.3}");
        assert!(made > absorbed + 0.5 * passing, "{made} vs {absorbed}, F(d_min) {passing}");
    }
}

#[test]
fn strength_scale_samples_the_breakage_of_the_original_bodies_conditionally() {
    // U·s for the original body (so P_j ≤ s breaks with probability P_j / s), fresh unscaled U
    // for its fragments; s outside (0, 1] is refused, naming the setting.
    use rockfrag_core::breakage::Damage;
    for seed in 0..12 {
        let mut sim = Simulation::new(floor_drop(seed, 14.0));
        let id = sim.world.body_ids()[0];
        sim.enable_breakage(BreakageSettings { strength_scale: 0.25, ..settings(seed) }).unwrap();
        let Some(_) = first_break(&mut sim, 2e-3) else { continue };
        let model = sim.breakage.as_ref().unwrap();
        assert_eq!(model.body(id).unwrap().damage.strength, 0.25 * Damage::for_body(seed, id).strength);
        for &k in &model.events()[0].fragment_ids {
            assert_eq!(model.body(k).unwrap().damage.strength, Damage::for_body(seed, k).strength);
        }
        for bad in [0.0, 1.5] {
            let err = Simulation::new(floor_drop(seed, 14.0)).enable_breakage(BreakageSettings { strength_scale: bad, ..settings(seed) }).unwrap_err();
            assert!(err.to_string().contains("breakage.strength_scale"), "{err}");
        }
        return;
    }
    panic!("no rock broke");
}
