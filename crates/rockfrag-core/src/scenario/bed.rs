//! A settled rock bed: each rock's shape, position and orientation, with the bed's height and
//! packing fraction (spec §1.2). Built by [`super::deposit_bed`], reused by the impact scenario.
use crate::dynamics::BodyDesc;
use crate::geometry::ConvexPolyhedron;
use crate::math::{Rot3, Vec3};

/// One rock of a bed.
#[derive(Clone, Debug, PartialEq)]
pub struct BedRock {
    /// Shape in the body frame (centroid at the origin).
    pub shape: ConvexPolyhedron,
    /// Centroid in the world frame (m).
    pub position: Vec3,
    /// Body-to-world rotation.
    pub orientation: Rot3,
}

impl BedRock {
    /// The rock's shape in the world frame.
    pub fn world_shape(&self) -> ConvexPolyhedron {
        self.shape.transformed(self.orientation, self.position)
    }
}

/// Rocks resting in the box `[−length/2, length/2] × [−width/2, width/2]` on the floor z = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Bed {
    /// Box length along x (m).
    pub length: f64,
    /// Box width along y (m).
    pub width: f64,
    /// Nominal rock size d, the volume-equivalent diameter (m).
    pub particle_size: f64,
    /// The rocks, in deposition order.
    pub rocks: Vec<BedRock>,
}

impl Bed {
    /// Bed height: the top of the highest rock (m above the floor).
    pub fn height(&self) -> f64 {
        self.rocks
            .iter()
            .flat_map(|r| r.world_shape().vertices().to_vec())
            .map(|v| v.z)
            .fold(0.0, f64::max)
    }

    /// Total rock volume (m³).
    pub fn solid_volume(&self) -> f64 {
        self.rocks.iter().map(|r| r.shape.volume()).sum()
    }

    /// Packing fraction φ of the bed body: the rock volume below the level z_c = height − d,
    /// divided by the box volume L·W·z_c. Cutting one rock size below the highest point leaves
    /// out the loose top surface, whose voids would otherwise lower φ by roughly d/(2·height);
    /// the wall layers are kept (they are part of the bed the block falls on).
    pub fn packing_fraction(&self) -> f64 {
        let cut = self.height() - self.particle_size;
        if cut <= 0.0 {
            return self.solid_volume() / (self.length * self.width * self.height());
        }
        let below: f64 = self.rocks.iter().filter_map(|r| r.world_shape().clip(Vec3::Z, cut)).map(|p| p.volume()).sum();
        below / (self.length * self.width * cut)
    }

    /// The rocks as bodies at rest of the given material (index from `World::add_material`).
    pub fn body_descs(&self, material: usize, breakable: bool) -> Vec<BodyDesc> {
        self.rocks
            .iter()
            .map(|r| BodyDesc {
                shape: r.shape.clone(),
                material,
                position: r.position,
                orientation: r.orientation,
                velocity: Vec3::ZERO,
                angular_velocity: Vec3::ZERO,
                fixed: false,
                breakable,
            })
            .collect()
    }
}
