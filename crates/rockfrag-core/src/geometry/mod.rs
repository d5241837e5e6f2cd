//! Convex polyhedra and everything built from them: hull, mass properties, clipping,
//! Laguerre tessellation and the spherical-harmonic rock generator.
mod clip;
mod error;
mod hull;
mod laguerre;
mod mass;
mod polyhedron;

pub use error::GeometryError;
pub use laguerre::laguerre_cells;
pub use polyhedron::ConvexPolyhedron;

