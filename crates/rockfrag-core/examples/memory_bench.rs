//! Where a world's memory goes (issue #15): the sizes of the per-pair records and the resident
//! memory (`/proc/self/statm`) added by the bodies and by the pairs.
//!
//! `cargo run --release -p rockfrag-core --example memory_bench -- [rocks] [steps] [depth|smooth|volume|manifold]`
//! (defaults 2000, 2000, depth). The bed of `engine_bench`: rocks of size 0.2 m (ore, f_s =
//! 0.01, `random_rock` defaults) on a loose grid in a 2 m × 2 m box, falling at 2 m/s, dt =
//! 1e-5 s. Prints the type sizes, the resident memory of a rock's polyhedron and contact shape
//! (measured on copies), then the resident memory per rock after adding the rocks and
//! per candidate pair after the steps (the pair list, its merge scratch, the gates, the
//! broad phase's keys and the narrow phase's caches), and a hash of the end state's bits
//! (positions, orientations, velocities, angular velocities) for comparing two builds.
use rockfrag_core::contact::history::{PairGate, PairState};
use rockfrag_core::contact::kept_faces::KeptFaces;
use rockfrag_core::contact::kept_facet::KeptFacet;
use rockfrag_core::contact::manifold::Manifold;
use rockfrag_core::contact::plane_contact::NearVertices;
use rockfrag_core::contact::shape::ContactShape;
use rockfrag_core::contact::{ClipNarrowPhase, ContactEnergy, ContactGeometry, PairCache};
use rockfrag_core::dynamics::{BodyDesc, TimeStep, World};
use rockfrag_core::geometry::{random_rock, RockParams};
use rockfrag_core::material::Material;
use rockfrag_core::math::{Rot3, Vec3};
use std::hash::{DefaultHasher, Hash, Hasher};
use std::mem::size_of;

/// Resident memory of the process (bytes): `/proc/self/statm`'s second field times the page size.
fn resident() -> f64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: f64 = statm.split_whitespace().nth(1).and_then(|x| x.parse().ok()).expect("resident pages");
    pages * 4096.0
}

fn main() {
    let args: Vec<usize> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let (rocks, steps) = (args.first().copied().unwrap_or(2000), args.get(1).copied().unwrap_or(2000));
    let energy = std::env::args().nth(3).map_or(Ok(ContactEnergy::Depth), |name| ContactEnergy::from_name(&name)).unwrap_or_else(|e| panic!("{e}"));
    println!("bytes: PairState {}, PairCache {}, PairGate {}, NearVertices {}, ContactGeometry {}", size_of::<PairState>(), size_of::<PairCache>(), size_of::<PairGate>(), size_of::<NearVertices>(), size_of::<ContactGeometry>());
    println!("bytes: in the cache KeptFacet {}, KeptFaces {}; Manifold {}", size_of::<KeptFacet>(), size_of::<KeptFaces>(), size_of::<Manifold>());
    let mut w = World::new(Vec3::new(0.0, 0.0, -9.81));
    w.set_narrow_phase(Box::new(ClipNarrowPhase { energy }));
    let m = w.add_material(Material { stiffness_scale: 0.01, ..Material::ore() }).expect("material");
    w.add_box(2.0, 2.0, 10.0, m);
    let params = RockParams::default();
    let shapes: Vec<_> = (0..rocks).map(|k| random_rock(0.2, k as u64, &params).expect("rock")).collect();
    let vertices = shapes.iter().map(|s| s.vertices().len()).sum::<usize>() as f64 / rocks as f64;
    // What one rock's two shapes take: the polyhedron (kept for breakage and output) and the
    // narrow phase's contact shape, each measured on copies of the rocks' shapes (kept to the
    // end, so that the bodies below do not reuse their memory).
    let start = resident();
    let _polyhedra = shapes.clone();
    let with_polyhedra = resident();
    let _contact_shapes: Vec<_> = shapes.iter().map(|s| ContactShape::new(s).expect("contact shape")).collect();
    let with_contact_shapes = resident();
    println!("resident per rock: polyhedron {:.1} KiB, contact shape {:.1} KiB", (with_polyhedra - start) / 1024.0 / rocks as f64, (with_contact_shapes - with_polyhedra) / 1024.0 / rocks as f64);
    let start = resident();
    for (k, shape) in shapes.into_iter().enumerate() {
        let (i, j, l) = (k % 7, (k / 7) % 7, k / 49);
        let position = Vec3::new(-0.78 + 0.26 * i as f64, -0.78 + 0.26 * j as f64, 0.15 + 0.26 * l as f64);
        let q = Rot3::from_rotation_z(k as f64 * 0.3) * Rot3::from_rotation_y(k as f64 * 1.3) * Rot3::from_rotation_x(k as f64 * 0.7);
        w.add_body(BodyDesc { orientation: q, velocity: Vec3::new(0.0, 0.0, -2.0), ..BodyDesc::new(shape, m, position) }).expect("body");
    }
    let bodies = resident();
    w.set_time_step(TimeStep::Fixed(1e-5)).expect("dt");
    w.step(steps).expect("steps");
    let stepped = resident();
    let (pairs, contacts) = (w.candidate_pair_count(), w.contacts().len());
    println!("{rocks} rocks ({vertices:.1} vertices each), {energy:?}, {steps} steps: {pairs} candidate pairs, {contacts} touching");
    let mut hash = DefaultHasher::new();
    for v in w.positions().iter().chain(w.velocities()).chain(w.angular_velocities()) {
        v.to_array().map(f64::to_bits).hash(&mut hash);
    }
    w.orientations().iter().for_each(|q| q.to_array().map(f64::to_bits).hash(&mut hash));
    println!("end state hash {:016x}", hash.finish());
    println!("resident: rocks {:.1} KiB per rock; pairs {:.0} B per candidate pair ({:.1} KiB per rock); total {:.1} MiB", (bodies - start) / 1024.0 / rocks as f64, (stepped - bodies) / pairs as f64, (stepped - bodies) / 1024.0 / rocks as f64, stepped / 1048576.0);
}
