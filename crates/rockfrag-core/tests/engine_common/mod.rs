//! Shared helpers of the engine validation tests.
#![allow(dead_code)]
use rand::RngExt;
use rockfrag_core::dynamics::{BodyDesc, SleepSettings, World};
use rockfrag_core::geometry::ConvexPolyhedron;
use rockfrag_core::material::Material;
use rockfrag_core::math::{Rot3, Vec3};
use rockfrag_core::rng::stream;

/// A material with the given restitution and friction, softened by `stiffness_scale`.
pub fn material(restitution: f64, friction: f64, stiffness_scale: f64) -> Material {
    Material { restitution, friction, stiffness_scale, breakage: None, ..Material::ore() }
}

/// An irregular convex rock: hull of 40 random points on an ellipsoid (axes 1 : 0.8 : 0.64),
/// scaled to roughly `size`.
pub fn random_rock(seed: u64, size: f64) -> ConvexPolyhedron {
    let mut r = stream(seed, "test-rock", 0);
    let points: Vec<Vec3> = (0..40)
        .map(|_| {
            let z: f64 = r.random_range(-1.0..1.0);
            let phi: f64 = r.random_range(0.0..std::f64::consts::TAU);
            let s = (1.0 - z * z).sqrt();
            Vec3::new(s * phi.cos(), 0.8 * s * phi.sin(), 0.64 * z) * (0.5 * size / 0.8)
        })
        .collect();
    ConvexPolyhedron::from_points(&points).expect("hull")
}

/// A random unit quaternion from `seed`.
pub fn random_orientation(seed: u64) -> Rot3 {
    let mut r = stream(seed, "test-orientation", 0);
    Rot3::from_xyzw(r.random_range(-1.0..1.0), r.random_range(-1.0..1.0), r.random_range(-1.0..1.0), r.random_range(-1.0..1.0)).normalize()
}

/// A world without sleeping (validation runs want every body integrated).
pub fn awake_world(gravity: Vec3) -> World {
    let mut w = World::new(gravity);
    w.set_sleep(SleepSettings { enabled: false, ..SleepSettings::default() });
    w
}

/// A body description at `position` with `velocity`.
pub fn body(shape: ConvexPolyhedron, material: usize, position: Vec3, velocity: Vec3) -> BodyDesc {
    BodyDesc { velocity, ..BodyDesc::new(shape, material, position) }
}

/// Step until the body stops touching anything after having touched (or `max_steps`).
pub fn run_through_contact(w: &mut World, max_steps: usize) -> usize {
    let mut touched = false;
    for n in 0..max_steps {
        w.step_once().unwrap();
        let touching = !w.contacts().is_empty();
        touched |= touching;
        if touched && !touching {
            return n;
        }
    }
    panic!("contact did not end within {max_steps} steps");
}

/// The box a × b × c centred on the origin.
pub fn cuboid(a: f64, b: f64, c: f64) -> ConvexPolyhedron {
    let pts: Vec<Vec3> = (0..8).map(|i| Vec3::new(a * ((i & 1) as f64 - 0.5), b * (((i >> 1) & 1) as f64 - 0.5), c * (((i >> 2) & 1) as f64 - 0.5))).collect();
    ConvexPolyhedron::from_points(&pts).expect("box")
}
