//! Times the narrow phase of one touching pair of rocks per contact energy: two 0.2 m rocks
//! (`random_rock`, default shape parameters, a new pair per pose), B turned and lowered onto A
//! along z until it touches, then by `depth` more (a face, an edge or a vertex meets A
//! depending on the pose), each pose evaluated `calls` times with its pair cache kept (the
//! engine's steady state), in 50 batches: the smallest batch's time per call, which the
//! machine's other load inflates least (short batches, ~1 ms, are less often interrupted).
//!
//! `cargo run --release -p rockfrag-core --example contact_bench -- [poses] [calls] [depth] [energy]`
//! (defaults 20 poses, 200 calls, 1e-5 m, every contact energy; one energy's name, e.g.
//! `depth`, times that one alone, for a profile of it).
use rockfrag_core::contact::shape::ContactShape;
use rockfrag_core::contact::{ClipNarrowPhase, ContactEnergy, NarrowPhase, PairCache, Placed};
use rockfrag_core::geometry::{random_rock, RockParams};
use rockfrag_core::math::{Rot3, Vec3};
use std::time::Instant;

fn main() {
    let args: Vec<f64> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let (poses, calls, depth) = (args.first().map_or(20, |&x| x as u64), args.get(1).map_or(200, |&x| x as usize), args.get(2).copied().unwrap_or(1e-5));
    let only = std::env::args().nth(4).map(|name| ContactEnergy::from_name(&name).unwrap_or_else(|e| panic!("{e}")));
    let params = RockParams::default();
    for energy in ContactEnergy::ALL.into_iter().filter(|&e| only.is_none_or(|o| o == e)) {
        let narrow = ClipNarrowPhase { energy };
        let (mut total, mut worst, mut touching, mut overlap) = (0.0, 0.0f64, 0, 0.0f64);
        for k in 0..poses {
            let a = ContactShape::new(&random_rock(0.2, 2 * k, &params).expect("rock")).expect("shape");
            let b = ContactShape::new(&random_rock(0.2, 2 * k + 1, &params).expect("rock")).expect("shape");
            let q = Rot3::from_rotation_x(0.4 * k as f64) * Rot3::from_rotation_y(0.9 * k as f64);
            let pa = Placed { shape: &a, position: Vec3::ZERO, orientation: Rot3::IDENTITY };
            // First touch, by bisection between B's lowest point level with A's highest (apart)
            // and 0.2 m lower (overlapping); then pushed in by `depth`.
            let at = |z: f64| Placed { shape: &b, position: Vec3::new(0.0, 0.0, z), orientation: q };
            let (mut apart, mut overlapping) = (a.support(Vec3::Z) + b.support(q.inverse() * -Vec3::Z), 0.0);
            overlapping += apart - 0.2;
            while apart - overlapping > 1e-10 {
                let mid = 0.5 * (apart + overlapping);
                let probe = ClipNarrowPhase::default().polyhedra(pa, at(mid), &mut PairCache::default());
                if probe.is_some() { overlapping = mid } else { apart = mid }
            }
            let pb = at(apart - depth);
            let mut cache = PairCache::default();
            let Some(g) = narrow.polyhedra(pa, pb, &mut cache) else {
                continue;
            };
            overlap = overlap.max(g.overlap);
            touching += 1;
            let mut best = f64::INFINITY;
            for _ in 0..50 {
                let start = Instant::now();
                for _ in 0..calls {
                    std::hint::black_box(narrow.polyhedra(std::hint::black_box(pa), pb, &mut cache));
                }
                best = best.min(start.elapsed().as_secs_f64() / calls as f64);
            }
            total += best;
            worst = worst.max(best);
        }
        println!("{energy:?}: {touching} touching poses of {poses}, {:.2} µs per call on average, {:.2} µs the slowest pose (pushed in {depth:e} m past first touch; largest overlap {overlap:.1e} m)", 1e6 * total / touching as f64, 1e6 * worst);
    }
}
