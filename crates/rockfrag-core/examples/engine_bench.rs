//! Times the engine on a synthetic bed and prints particle-steps/s with the split into broad
//! phase, narrow phase, laws and integration (`World::timings`).
//!
//! `cargo run --release -p rockfrag-core --example engine_bench -- [rocks] [steps] [threads]
//! [depth|smooth|volume|manifold]` (defaults 2000, 2000, 1, depth: the polyhedra's contact energy). The bed: rocks of size 0.2 m (ore, f_s = 0.01) on a loose grid
//! (spacing 0.26 m) in a 2 m × 2 m box, falling at 2 m/s; the first half of the steps lets
//! the grid collapse into contacts, the second half is timed. dt = 1e-5 s fixed.
use rockfrag_core::contact::{ClipNarrowPhase, ContactEnergy};
use rockfrag_core::dynamics::{BodyDesc, TimeStep, World};
use rockfrag_core::geometry::{random_rock, RockParams};
use rockfrag_core::material::Material;
use rockfrag_core::math::{Rot3, Vec3};
use std::time::Instant;

fn main() {
    let args: Vec<usize> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let (rocks, steps, threads) = (args.first().copied().unwrap_or(2000), args.get(1).copied().unwrap_or(2000), args.get(2).copied().unwrap_or(1));
    let energy = std::env::args().nth(4).map_or(Ok(ContactEnergy::Depth), |name| ContactEnergy::from_name(&name)).unwrap_or_else(|e| panic!("{e}"));
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
    pool.install(|| {
        let mut w = World::new(Vec3::new(0.0, 0.0, -9.81));
        w.set_narrow_phase(Box::new(ClipNarrowPhase { energy }));
        let m = w.add_material(Material { stiffness_scale: 0.01, ..Material::ore() }).expect("material");
        w.add_box(2.0, 2.0, 10.0, m);
        let params = RockParams::default();
        for k in 0..rocks {
            let (i, j, l) = (k % 7, (k / 7) % 7, k / 49);
            let shape = random_rock(0.2, k as u64, &params).expect("rock");
            let position = Vec3::new(-0.78 + 0.26 * i as f64, -0.78 + 0.26 * j as f64, 0.15 + 0.26 * l as f64);
            let q = Rot3::from_rotation_z(k as f64 * 0.3) * Rot3::from_rotation_y(k as f64 * 1.3) * Rot3::from_rotation_x(k as f64 * 0.7);
            w.add_body(BodyDesc { orientation: q, velocity: Vec3::new(0.0, 0.0, -2.0), ..BodyDesc::new(shape, m, position) }).expect("body");
        }
        w.set_time_step(TimeStep::Fixed(1e-5)).expect("dt");
        w.step(steps / 2).expect("warm-up");
        w.reset_timings();
        let start = Instant::now();
        w.step(steps - steps / 2).expect("timed steps");
        let wall = start.elapsed().as_secs_f64();
        let t = w.timings();
        let n = (steps - steps / 2) as f64;
        let per = |x: f64| 1e6 * x / n;
        let touching = w.contacts().len();
        println!("bodies {rocks}, threads {threads}, {energy:?}, timed steps {n}, contacts {touching}, candidate pairs {}", w.candidate_pair_count());
        println!("wall {wall:.3} s, {:.0} particle-steps/s", rocks as f64 * n / wall);
        println!("per step (µs): broad {:.1}, narrow {:.1}, laws {:.1}, integration {:.1}, total {:.1}", per(t.broad_phase), per(t.narrow_phase), per(t.laws), per(t.integration), per(t.total()));
    });
}
