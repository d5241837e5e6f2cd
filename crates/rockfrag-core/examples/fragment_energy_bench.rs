//! Where a breaking run's energy drift comes from (issue 14, docs/fragmentation.md): the
//! Laguerre fragments of one rock, crushed together without gravity, floor or breakage, so only
//! the fragment–fragment contacts act. Printed: the relative change of the energy total over
//! 2 ms, with the fragments as born (the shared crack faces exactly parallel), shrunk by 2 %
//! (parallel faces a gap apart), and each also turned by a small angle about its centroid (faces
//! no longer parallel). Asserts nothing.
//!
//! `cargo run --release -p rockfrag-core --example fragment_energy_bench`
//!
//! Measured (2026-12-17, under load): 20 fragments, +12 % and +9 % of the kinetic energy with
//! parallel faces (touching or 2 % apart), +2 % turned by 0.05 rad, −0.9 to +0.2 % turned by
//! 0.3 rad: the polyhedron contact (`contact::polyhedron_contact`, `ContactEnergy::Depth`: the
//! force pushed at the centre of the clipped face while the depth is set by its deepest
//! point) is far from conservative between nearly parallel faces, which is what every pair of
//! sibling fragments is (issue 13 is that contact's rework).
use rockfrag_core::breakage::targets::Targets;
use rockfrag_core::breakage::{fragment, CellRules, FinesPolicy};
use rockfrag_core::dynamics::{BodyDesc, SleepSettings, World};
use rockfrag_core::geometry::{random_rock, RockParams};
use rockfrag_core::material::Material;
use rockfrag_core::math::{Rot3, Vec3};
use rockfrag_core::rng;

/// Relative change of the energy total of `n` fragments of a 0.3 m rock thrown together at
/// `speed` × distance from the centroid, each shrunk by `shrink` and turned by `tilt` (rad).
fn crush(seed: u64, n: usize, speed: f64, shrink: f64, tilt: f64) -> (usize, f64) {
    let mut w = World::new(Vec3::ZERO);
    w.set_sleep(SleepSettings { enabled: false, ..SleepSettings::default() });
    let m = w.add_material(Material { stiffness_scale: 0.01, ..Material::ore() }).unwrap();
    let rock = random_rock(0.3, seed, &RockParams::default()).unwrap();
    let sizes: Vec<f64> = (0..n).map(|k| 0.24 / (n as f64).cbrt() * (1.0 - 0.3 * k as f64 / n as f64)).collect();
    let targets = Targets { sizes, fines_fraction: 0.0 };
    let split = fragment(&rock, Vec3::ZERO, Vec3::ZERO, rock.vertices()[0], &targets, 0.01, FinesPolicy::Absorb, CellRules::default(), &mut rng::stream(seed, "bench", 0)).unwrap();
    let c = rock.centroid();
    let count = split.fragments.len();
    for f in split.fragments {
        let x = f.shape.centroid();
        let mut d = BodyDesc::new(f.shape.translated(-x).scaled(shrink).translated(x), m, x);
        d.orientation = Rot3::from_axis_angle(Vec3::new(x.y + 0.1, x.z - 0.2, x.x + 0.3).normalize(), tilt);
        d.velocity = (c - x) * speed;
        w.add_body(d).unwrap();
    }
    let e0 = w.energy();
    while w.time() < 2e-3 {
        w.step_once().unwrap();
    }
    (count, (w.energy().total() - e0.total()) / e0.kinetic())
}

fn main() {
    for seed in [0, 1] {
        for (shrink, tilt) in [(1.0, 0.0), (0.98, 0.0), (0.98, 0.05), (0.9, 0.3)] {
            let (n, drift) = crush(seed, 20, 100.0, shrink, tilt);
            println!("seed {seed}: {n} fragments, shrunk to {shrink}, turned {tilt} rad: energy total changed by {:+.2} % of the kinetic energy", 100.0 * drift);
        }
    }
}
