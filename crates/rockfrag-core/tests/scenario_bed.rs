//! Issue test 6: a 300-rock bed settles inside its box with a packing fraction in [0.45, 0.65],
//! and depositing it again with the same seed gives a bit-identical bed, on 1 and on 2 threads.
use rockfrag_core::geometry::RockParams;
use rockfrag_core::material::Material;
use rockfrag_core::dynamics::{BodyDesc, Contactee, SleepSettings, World};
use rockfrag_core::math::Vec3;
use rockfrag_core::scenario::{deposit_bed, rest_bed, BedSpec, Deposit, DepositSettings};

/// 300 ore rocks of 0.2 m in a 2 m x 2 m box (a bed ≈ 3 d deep), settled at f_s = 1e-3: the soft stage is
/// then the last one (the stiffening stages are tested from Python on a small bed).
fn spec() -> BedSpec {
    let mut material = Material::ore();
    material.stiffness_scale = 1e-3;
    let mut wall_material = Material::steel();
    wall_material.stiffness_scale = 1e-3;
    BedSpec {
        count: 300,
        particle_size: 0.2,
        length: 2.0,
        width: 2.0,
        material,
        wall_material,
        rock: RockParams::default(),
        gravity: 9.81,
        seed: 42,
        contact_energy: rockfrag_core::contact::ContactEnergy::Depth,
        periodic: false,
    }
}

fn deposit_on(threads: usize) -> Deposit {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| deposit_bed(&spec(), &DepositSettings::default(), &mut |_| Ok(())).unwrap())
}

#[test]
fn a_300_rock_bed_settles_in_its_box_and_is_bit_identical_on_1_and_2_threads() {
    let one = deposit_on(1);
    let two = deposit_on(2);
    let spec = spec();
    let bed = &one.bed;
    assert_eq!(bed.rocks.len(), 300);
    // At rest at the end of the last damped stage, the state the bed is taken from (the
    // deposition's own criteria; an undamped hold after it rings and is judged by displacement).
    let last = one.stages.iter().rev().find(|s| s.stage != "hold").unwrap();
    let settings = DepositSettings::default();
    assert!(last.kinetic_ratio <= settings.kinetic_tolerance && last.drift_speed <= settings.max_speed, "{last:?}");
    assert_eq!(last.stiffness_scale, spec.material.stiffness_scale);
    // No rock leaves the box: every vertex inside the walls, up to a contact overlap of 1 % of d.
    let tol = 0.01 * spec.particle_size;
    for (i, rock) in bed.rocks.iter().enumerate() {
        for v in rock.world_shape().vertices() {
            assert!(v.x.abs() <= 0.5 * spec.length + tol && v.y.abs() <= 0.5 * spec.width + tol && v.z >= -tol, "rock {i} vertex {v:?}");
        }
    }
    let phi = bed.packing_fraction();
    let height = bed.height();
    println!("packing fraction {phi:.4}, height {height:.4} m, held still undamped: {}, stages {:#?}", one.held, one.stages);
    assert!((0.45..=0.65).contains(&phi), "packing fraction {phi}");
    // Solid volume over the box volume up to the height bounds φ from below: a sanity check of
    // the height and of the volume below the cut.
    assert!(bed.solid_volume() / (spec.length * spec.width * height) < phi);
    // Same seed, 1 vs 2 threads: bit-identical shapes, positions and orientations.
    assert!(one.bed == two.bed, "the 2-thread bed differs from the 1-thread bed");
}

/// While later waves are poured, the rocks buried deeper than `freeze_depth` below the pile's
/// top are held fixed (more of them with every wave), and all are freed before the settle stage.
#[test]
fn buried_rocks_are_held_while_the_pile_is_poured_and_freed_before_it_settles() {
    let spec = BedSpec { count: 120, length: 1.0, width: 1.0, ..spec() };
    let settings = DepositSettings { wave_layers: 1, freeze_depth: 1.0, ..DepositSettings::default() };
    let mut reports: Vec<(&'static str, usize)> = Vec::new();
    let deposit = deposit_bed(&spec, &settings, &mut |p| {
        reports.push((p.stage, p.fixed));
        Ok(())
    })
    .unwrap();
    let poured = reports.iter().position(|(stage, _)| *stage == "settle").unwrap();
    let held: Vec<usize> = reports[..poured].iter().map(|&(_, fixed)| fixed).collect();
    let mut counts = held.clone();
    counts.dedup();
    println!("rocks held fixed while poured (successive counts): {counts:?}");
    assert!(held.windows(2).all(|w| w[1] >= w[0]), "once buried, a rock stays held until the pour ends");
    assert!(*held.last().unwrap() > 0, "the lowest rocks are held under the last waves");
    assert!(reports[poured..].iter().all(|&(_, fixed)| fixed == 0), "all are freed before the settle stage");
    let last = deposit.stages.iter().rev().find(|s| s.stage != "hold").unwrap();
    assert!(last.kinetic_ratio <= settings.kinetic_tolerance && last.drift_speed <= settings.max_speed, "{last:?}");
}

/// A small deposited bed rested with its contact history (`rest_bed`), loaded with it as
/// `rockfrag.Simulation.add_bed` does and stepped undamped with sleeping off, holds still: its
/// rocks stay within 0.1 mm and slower than the engine's wake speed (1 cm/s), while the same
/// bed loaded without its history (as a bed file without it is) moves ten times as fast. The rest
/// is bit-identical on 1 and 2 threads.
#[test]
fn a_bed_rested_with_its_contact_history_restarts_in_balance() {
    let spec = BedSpec { count: 60, length: 1.0, width: 1.0, ..spec() };
    let settings = DepositSettings::default();
    let deposit = deposit_bed(&spec, &settings, &mut |_| Ok(())).unwrap();
    let rest_on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| rest_bed(&spec, &deposit.bed, &settings, &mut |_| Ok(())).unwrap())
    };
    let (rested, contacts) = rest_on(1);
    let (rested_2, contacts_2) = rest_on(2);
    assert!(rested.bed == rested_2.bed && contacts == contacts_2, "the 2-thread rest differs from the 1-thread rest");
    assert_eq!(rested.stages[0].stage, "rest");
    assert!(contacts.len() > spec.count, "{} contacts", contacts.len());
    let run = |history: bool| {
        let mut w = World::new(Vec3::new(0.0, 0.0, -spec.gravity));
        let m = w.add_material(spec.material.clone()).unwrap();
        let wall = w.add_material(spec.wall_material.clone()).unwrap();
        w.add_box(spec.length, spec.width, 1.0, wall);
        let ids: Vec<u64> = rested.bed.rocks.iter().map(|r| w.add_body(BodyDesc { orientation: r.orientation, ..BodyDesc::new(r.shape.clone(), m, r.position) }).unwrap()).collect();
        if history {
            let restored = w.restore_contact_history(&ids, 0, &contacts).unwrap();
            assert!(restored + 2 >= contacts.len(), "{restored} of {} contacts touch again", contacts.len());
        }
        w.set_sleep(SleepSettings { enabled: false, ..SleepSettings::default() });
        let start = w.positions().to_vec();
        let (mut moved, mut speed) = (0.0f64, 0.0f64);
        for _ in 0..20 {
            w.step(50).unwrap();
            moved = moved.max(w.positions().iter().zip(&start).map(|(p, q)| p.distance(*q)).fold(0.0, f64::max));
            speed = speed.max(w.velocities().iter().map(|v| v.length()).fold(0.0, f64::max));
        }
        (moved, speed)
    };
    let ((moved, speed), (moved_fresh, speed_fresh)) = (run(true), run(false));
    println!("1000 steps undamped: with its history moved {moved:.3e} m, fastest {speed:.3e} m/s; without {moved_fresh:.3e} m, {speed_fresh:.3e} m/s");
    assert!(moved < 1e-4 && speed < 1e-2 && speed_fresh > 10.0 * speed, "{moved} {speed} {speed_fresh}");
}

/// A periodic cell (`BedSpec::periodic`: no side walls, the lateral boundaries periodic) settles
/// by the same stages, holds, and keeps its rocks' centroids in the cell; rocks touch across its
/// boundaries (the contacts a walled cell has with its walls are contacts with the rocks of the
/// other side); rested with its history, it restarts in balance in a periodic world.
#[test]
fn a_periodic_cell_settles_touches_across_its_boundaries_and_restarts_in_balance() {
    let spec = BedSpec { count: 60, length: 1.0, width: 1.0, periodic: true, ..spec() };
    let settings = DepositSettings::default();
    let deposit = deposit_bed(&spec, &settings, &mut |_| Ok(())).unwrap();
    let (rested, contacts) = rest_bed(&spec, &deposit.bed, &settings, &mut |_| Ok(())).unwrap();
    let inside = rested.bed.rocks.iter().all(|r| r.position.x.abs() <= 0.5 && r.position.y.abs() <= 0.5);
    let mut w = World::new(Vec3::new(0.0, 0.0, -spec.gravity));
    w.set_periodic(Some([spec.length, spec.width])).unwrap();
    let m = w.add_material(spec.material.clone()).unwrap();
    let wall = w.add_material(spec.wall_material.clone()).unwrap();
    w.add_plane(Vec3::ZERO, Vec3::Z, wall);
    let ids: Vec<u64> = rested.bed.rocks.iter().map(|r| w.add_body(BodyDesc { orientation: r.orientation, ..BodyDesc::new(r.shape.clone(), m, r.position) }).unwrap()).collect();
    let restored = w.restore_contact_history(&ids, 0, &contacts).unwrap();
    let positions = w.positions().to_vec();
    let body = |b: Contactee| match b {
        Contactee::Body(id) => w.body_index(id),
        Contactee::Wall(_) => None,
    };
    let across = w.contacts().iter().filter_map(|c| Some((w.body_index(c.a)?, body(c.b)?))).filter(|&(i, j)| {
        let d = positions[i] - positions[j];
        d.x.abs() > 0.5 || d.y.abs() > 0.5
    }).count();
    w.set_sleep(SleepSettings { enabled: false, ..SleepSettings::default() });
    let (mut moved, mut speed) = (0.0f64, 0.0f64);
    for _ in 0..20 {
        w.step(50).unwrap();
        moved = moved.max(w.positions().iter().zip(&positions).map(|(p, q)| p.distance(*q)).fold(0.0, f64::max));
        speed = speed.max(w.velocities().iter().map(|v| v.length()).fold(0.0, f64::max));
    }
    println!("held {}, {} of {} contacts restored, {across} across the boundaries; 1000 steps undamped: moved {moved:.3e} m, fastest {speed:.3e} m/s; stages {:?}", deposit.held, restored, contacts.len(), deposit.stages.iter().map(|s| (s.stage, s.steps)).collect::<Vec<_>>());
    assert!(inside, "every centroid in the cell");
    assert!(across >= 5, "rocks must touch across the boundaries");
    assert!(restored + 2 >= contacts.len());
    assert!(moved < 1e-4 && speed < 1e-2, "{moved} {speed}");
}
