//! Conservation checks of one breakage, switched on by
//! [`BreakageSettings::check_invariants`](super::BreakageSettings::check_invariants).
//!
//! A breakage replaces a rigid body by fragments that partition it and move with its rigid
//! velocity field (see [`fragmenter`](super::fragmenter)), so it conserves exactly (to
//! round-off): mass Σ m_k = m, volume Σ V_k = V, linear momentum Σ m_k v_k = m v and angular
//! momentum about the parent's centroid x, Σ [m_k (x_k − x) × v_k + R_k (I_k (R_kᵀ ω_k))] = R (I (Rᵀ ω))
//! (parallel-axis theorem; Goldstein, Classical Mechanics, §5.3). With booked fines
//! ([`FinesPolicy::Book`](super::FinesPolicy::Book)) every cell was shrunk about its centroid by
//! s = (1 − f)^(1/3), f the fines fraction: the fines take f of the mass and volume, and of
//! each cell's momentum the share removed with it, so the cells' books are those of the bodies
//! with the linear terms divided by s³ (mass) and the spin terms by s⁵ (mass × length²); s³ is
//! taken as the bodies' share of the parent's mass (the mass balance checks it against f).
//!
//! Each balance must close to [`TOLERANCE`] relative to its scale: m, V, m·u and m·R·u, with
//! u = |v| + |ω| R the parent's largest point speed and R its bounding radius.
use crate::dynamics::{BodyId, EngineError, World};
use crate::math::Vec3;

/// Relative tolerance of every balance.
pub const TOLERANCE: f64 = 1e-12;

/// Mass, volume, linear momentum and angular momentum (about a chosen point) of some bodies.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Books {
    mass: f64,
    volume: f64,
    momentum: Vec3,
    orbital: Vec3,
    spin: Vec3,
}

impl Books {
    /// The books of the bodies at `indices` of `world`, angular momentum about `about`.
    fn of(world: &World, indices: impl Iterator<Item = usize>, about: Vec3) -> Books {
        let mut b = Books::default();
        for i in indices {
            let (m, x, v) = (world.masses()[i], world.positions()[i], world.velocities()[i]);
            let (q, w, inertia) = (world.orientations()[i], world.angular_velocities()[i], world.principal_inertias()[i]);
            b.mass += m;
            b.volume += world.shape(world.body_ids()[i]).map_or(0.0, |s| s.volume());
            b.momentum += m * v;
            b.orbital += m * (x - about).cross(v);
            b.spin += q * ((q.inverse() * w) * inertia);
        }
        b
    }
}

/// What a breakage started from: the parent's books and the scales of the balances.
#[derive(Clone, Copy, Debug)]
pub(super) struct Before {
    id: BodyId,
    centroid: Vec3,
    books: Books,
    speed_scale: f64,
    radius: f64,
    body_count: usize,
}

impl Before {
    /// The state of body `i` of `world`, about to break.
    pub(super) fn of(world: &World, i: usize) -> Before {
        let id = world.body_ids()[i];
        let centroid = world.positions()[i];
        let radius = world.shape(id).map_or(0.0, |s| s.bounding_radius());
        let speed_scale = world.velocities()[i].length() + world.angular_velocities()[i].length() * radius;
        Before { id, centroid, books: Books::of(world, std::iter::once(i), centroid), speed_scale, radius, body_count: world.body_count() }
    }

    /// Check that `children` (now in `world`) and the fines (`fines_volume`, m³, of density
    /// `density`) conserve the parent's books; the error names the quantity and the size of the miss.
    pub(super) fn check(&self, world: &World, children: &[BodyId], fines_volume: f64, density: f64) -> Result<(), EngineError> {
        let fail = |quantity: &'static str, relative_error: f64| {
            Err(EngineError::BreakageInvariant { quantity, body: self.id, relative_error, tolerance: TOLERANCE, time: world.time() })
        };
        if world.body_count() + 1 != self.body_count + children.len() {
            let lost = (self.body_count + children.len()) as f64 - 1.0 - world.body_count() as f64;
            return fail("body count (bodies lost)", lost);
        }
        for (quantity, error) in self.misses(world, children, fines_volume, density)? {
            if !(error <= TOLERANCE) {
                return fail(quantity, error);
            }
        }
        Ok(())
    }

    /// The relative misses of the mass, volume, linear and angular momentum balances.
    fn misses(&self, world: &World, children: &[BodyId], fines_volume: f64, density: f64) -> Result<[(&'static str, f64); 4], EngineError> {
        let mut indices = Vec::with_capacity(children.len());
        for &k in children {
            indices.push(world.body_index(k).ok_or(EngineError::UnknownBody(k))?);
        }
        let after = Books::of(world, indices.into_iter(), self.centroid);
        let p = &self.books;
        // The share μ = s³ of the cells' mass the bodies kept, from the bodies themselves:
        // 1 − f from the fines would lose its digits as f → 1 (a fragment shrunk to 1e-4 of
        // its cell divided the momenta's round-off by 1e-4: found by bench/campaign.py).
        let (s3, s5) = if fines_volume > 0.0 {
            let mu = after.mass / p.mass;
            (mu, mu.powf(5.0 / 3.0))
        } else {
            (1.0, 1.0)
        };
        let relative = |miss: f64, scale: f64| miss / scale.max(f64::MIN_POSITIVE);
        Ok([
            ("mass", relative((after.mass + density * fines_volume - p.mass).abs(), p.mass)),
            ("volume", relative((after.volume + fines_volume - p.volume).abs(), p.volume)),
            ("linear momentum", relative((after.momentum / s3 - p.momentum).length(), p.mass * self.speed_scale)),
            (
                "angular momentum",
                relative((after.orbital / s3 + after.spin / s5 - p.orbital - p.spin).length(), p.mass * self.radius * self.speed_scale),
            ),
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::breakage::{fragment, CellRules, FinesPolicy};
    use crate::breakage::targets::Targets;
    use crate::dynamics::BodyDesc;
    use crate::geometry::{random_rock, RockParams};
    use crate::material::Material;
    use crate::math::Rot3;
    use crate::rng;

    /// A spinning, moving rock far from the origin, broken into 6 fragments (`fines` policy):
    /// the world, the parent's books and the new ids.
    fn broken(fines: FinesPolicy, seed: u64) -> (World, Before, Vec<BodyId>, f64) {
        broken_into(fines, seed, Targets { sizes: vec![0.2, 0.15, 0.12, 0.1, 0.08, 0.07], fines_fraction: 0.1 })
    }

    fn broken_into(fines: FinesPolicy, seed: u64, targets: Targets) -> (World, Before, Vec<BodyId>, f64) {
        let mut world = World::new(Vec3::ZERO);
        let m = world.add_material(Material::ore()).unwrap();
        let shape = random_rock(0.3, seed, &RockParams::default()).unwrap();
        let mut desc = BodyDesc::new(shape, m, Vec3::new(7.0, -3.0, 12.0));
        desc.orientation = Rot3::from_axis_angle(Vec3::new(1.0, 2.0, 3.0).normalize(), 0.7);
        (desc.velocity, desc.angular_velocity) = (Vec3::new(1.5, -0.4, -9.0), Vec3::new(30.0, -12.0, 5.0));
        let id = world.add_body(desc).unwrap();
        let i = world.body_index(id).unwrap();
        let before = Before::of(&world, i);
        let parent = world.world_shape(id).unwrap();
        let mut r = rng::stream(seed, "test", 0);
        let (v, w) = (world.velocities()[i], world.angular_velocities()[i]);
        let split = fragment(&parent, v, w, parent.vertices()[0], &targets, 0.02, fines, CellRules::default(), &mut r).unwrap();
        let parts = split
            .fragments
            .into_iter()
            .map(|f| BodyDesc { position: f.shape.centroid(), velocity: f.velocity, angular_velocity: f.angular_velocity, ..BodyDesc::new(f.shape, m, Vec3::ZERO) })
            .collect();
        let ids = world.replace_body(id, parts).unwrap();
        (world, before, ids, split.fines_volume)
    }

    #[test]
    fn a_breakage_conserves_its_books_and_a_perturbed_one_is_named() {
        for fines in [FinesPolicy::Absorb, FinesPolicy::Book] {
            for seed in 0..4 {
                let (mut world, before, ids, fines_volume) = broken(fines, seed);
                assert!(ids.len() >= 2);
                let misses = before.misses(&world, &ids, fines_volume, 2930.0).unwrap();
                println!("{fines:?} seed {seed}: {} fragments, relative misses {misses:?}", ids.len());
                assert_eq!(before.check(&world, &ids, fines_volume, 2930.0), Ok(()), "{fines:?} seed {seed}");
                // A child 1e-9 of the parent's speed faster breaks the linear momentum balance.
                let k = ids[1];
                let v = world.velocities()[world.body_index(k).unwrap()];
                world.set_velocity(k, v + Vec3::X * (1e-9 * before.speed_scale)).unwrap();
                let err = before.check(&world, &ids, fines_volume, 2930.0).unwrap_err();
                assert!(matches!(err, EngineError::BreakageInvariant { quantity: "linear momentum", .. }), "{err}");
                world.set_velocity(k, v).unwrap();
                // A child's spin 1e-6 faster breaks the angular momentum balance only.
                let w = world.angular_velocities()[world.body_index(k).unwrap()];
                world.set_angular_velocity(k, w * (1.0 + 1e-6)).unwrap();
                let err = before.check(&world, &ids, fines_volume, 2930.0).unwrap_err();
                assert!(matches!(err, EngineError::BreakageInvariant { quantity: "angular momentum", .. }), "{err}");
                assert!(err.to_string().contains("did not conserve angular momentum") && err.to_string().contains("check_invariants"));
                world.set_angular_velocity(k, w).unwrap();
                // Fines not booked: the mass balance misses by them.
                if fines_volume > 0.0 {
                    let err = before.check(&world, &ids, 0.0, 2930.0).unwrap_err();
                    assert!(matches!(err, EngineError::BreakageInvariant { quantity: "mass", .. }), "{err}");
                }
                // A lost fragment.
                let err = before.check(&world, &ids[1..], fines_volume, 2930.0).unwrap_err();
                assert!(matches!(err, EngineError::BreakageInvariant { quantity: "body count (bodies lost)", .. }), "{err}");
            }
        }
    }

    #[test]
    fn a_fragment_shrunk_to_2e_5_of_its_parent_still_closes_its_books() {
        // Found by bench/campaign.py: one fragment keeping 8e-5 of the parent (the rest booked
        // as fines) failed at 8.5e-12 when s³ was taken as 1 − f.
        for seed in 0..4 {
            let targets = Targets { sizes: vec![0.3], fines_fraction: 0.99998 };
            let (world, before, ids, fines_volume) = broken_into(FinesPolicy::Book, seed, targets);
            assert_eq!(ids.len(), 1);
            let misses = before.misses(&world, &ids, fines_volume, 2930.0).unwrap();
            println!("seed {seed}: one fragment of 2e-5 of the parent, relative misses {misses:?}");
            assert_eq!(before.check(&world, &ids, fines_volume, 2930.0), Ok(()));
        }
    }
}
