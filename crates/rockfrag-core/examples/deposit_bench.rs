//! Times the bed deposition (spec §1.2) and prints each stage: steps, simulated and wall time,
//! the rest measures at its end, and the bed's height and packing fraction.
//!
//! `cargo run --release -p rockfrag-core --example deposit_bench -- [rocks] [box side m] [f_s] [threads] [setting=value ...]`
//!
//! Defaults 300, 2.0, 1e-3, 1: the bed of `tests/scenario_bed.rs`, about 3 min. The impact
//! benchmark's bed is `2000 2.0 0.1`, about 10 min on 2 threads. Ore rocks of
//! d = 0.2 m, steel walls, seed 1, `DepositSettings` defaults unless overridden (e.g.
//! `damping=5 wave_layers=6`; `seed=N` changes the seed). The last line is one JSON object.
use rockfrag_core::geometry::RockParams;
use rockfrag_core::material::Material;
use rockfrag_core::scenario::{deposit_bed, BedSpec, DepositSettings};
use std::time::Instant;

fn main() {
    let (overrides, args): (Vec<String>, Vec<String>) = std::env::args().skip(1).partition(|a| a.contains('='));
    let mut settings = DepositSettings::default();
    let mut seed = 1;
    for o in &overrides {
        let (key, value) = o.split_once('=').expect("key=value");
        let v: f64 = value.parse().unwrap_or_else(|_| panic!("{o}: not a number"));
        match key {
            "soft_stiffness_scale" => settings.soft_stiffness_scale = v,
            "damping" => settings.damping = v,
            "contact_damping" => settings.contact_damping = v,
            "stiffen_damping" => settings.stiffen_damping = v,
            "stiffen_time" => settings.stiffen_time = v,
            "wave_layers" => settings.wave_layers = v as usize,
            "wave_settle_time" => settings.wave_settle_time = v,
            "freeze_depth" => settings.freeze_depth = v,
            "kinetic_tolerance" => settings.kinetic_tolerance = v,
            "max_speed" => settings.max_speed = v,
            "rest_window" => settings.rest_window = v,
            "seed" => seed = v as u64,
            _ => panic!("{key}: not a setting of this bench"),
        }
    }
    let arg = |k: usize, default: f64| args.get(k).and_then(|a| a.parse().ok()).unwrap_or(default);
    let (count, side, stiffness, threads) = (arg(0, 300.0) as usize, arg(1, 2.0), arg(2, 1e-3), arg(3, 1.0) as usize);
    let spec = BedSpec {
        count,
        particle_size: 0.2,
        length: side,
        width: side,
        material: Material { stiffness_scale: stiffness, ..Material::ore() },
        wall_material: Material::steel(),
        rock: RockParams::default(),
        gravity: 9.81,
        seed,
        contact_energy: rockfrag_core::contact::ContactEnergy::Depth,
        periodic: false,
    };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
    let clock = Instant::now();
    let mut last = 0u64;
    let result = pool.install(|| {
        deposit_bed(&spec, &settings, &mut |p| {
            if p.steps >= last + 5000 {
                last = p.steps;
                eprintln!("  {:8} f_s {:.1e} t {:7.3} s steps {:7} KE/PE {:.2e} vmax {:.2e} drift {:.2e} m/s asleep {}/{} ({:.0} s)", p.stage, p.stiffness_scale, p.time, p.steps, p.kinetic_ratio, p.max_speed, p.drift_speed, p.asleep, p.rocks, clock.elapsed().as_secs_f64());
            }
            Ok(())
        })
    });
    let wall = clock.elapsed().as_secs_f64();
    let deposit = match result {
        Ok(d) => d,
        Err(e) => {
            eprintln!("deposition failed after {wall:.1} s: {e}");
            std::process::exit(1);
        }
    };
    for s in &deposit.stages {
        println!("{:8} f_s {:.1e} dt {:.2e} s steps {:7} t {:6.3} s wall {:7.1} s KE/PE {:.2e} vmax {:.2e} drift {:.2e} m/s moved {:.2e} m", s.stage, s.stiffness_scale, s.dt, s.steps, s.time, s.wall_s, s.kinetic_ratio, s.max_speed, s.drift_speed, s.displacement);
    }
    let steps: u64 = deposit.stages.iter().map(|s| s.steps).sum();
    let bed = &deposit.bed;
    println!(
        "{{\"rocks\": {count}, \"threads\": {threads}, \"stiffness_scale\": {stiffness}, \"steps\": {steps}, \"wall_s\": {wall:.2}, \"held\": {}, \"height\": {:.4}, \"packing_fraction\": {:.4}}}",
        deposit.held,
        bed.height(),
        bed.packing_fraction()
    );
}
