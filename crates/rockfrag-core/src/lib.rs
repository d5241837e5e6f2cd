//! rockfrag-core: discrete-element engine for rigid, breakable convex polyhedra.
//!
//! Layers (see `docs/architecture.md`): `geometry` (convex polyhedra, clipping, hull,
//! Laguerre tessellation, rock shapes) -> `contact` (broad/narrow phase, contact laws) ->
//! `dynamics` (bodies, integration, walls) -> `breakage` (energy, damage, progeny,
//! fragmentation) -> `scenario` (bed deposition, drop tests); `simulation` ties the world and
//! the breakage model together. No Python and no file formats.

/// Math types used throughout: the glam types re-exported by parry3d-f64.
pub mod math {
    pub use parry3d_f64::math::*;
}

pub mod breakage;
pub mod contact;
pub mod dynamics;
pub mod geometry;
pub mod material;
pub mod rng;
pub mod scenario;
pub mod simulation;
