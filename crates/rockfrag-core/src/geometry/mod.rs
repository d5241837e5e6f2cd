//! Convex polyhedra and everything built from them: hull, mass properties, clipping,
//! Laguerre tessellation and the spherical-harmonic rock generator.
mod bins;
mod clip;
mod error;
mod hull;
mod laguerre;
pub(crate) mod mass;
mod polyhedron;
mod rock;
mod simplify;
mod sphere;

pub use error::GeometryError;
pub use laguerre::laguerre_cells;
pub use polyhedron::ConvexPolyhedron;
pub use rock::{random_rock, RockParams};
pub use sphere::{fibonacci_sphere, harmonic_index, real_harmonics};
