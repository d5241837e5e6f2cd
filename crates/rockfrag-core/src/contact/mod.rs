//! Contacts: broad phase, narrow phase behind one trait, contact history, and the contact
//! laws as small pure functions (geometry, history, material) -> force, history.
//!
//! The modules in the order of their layers, each using only those before it:
//! - shape data: `topology`, `scan`, `shape`, `kept_scans`, `kept_faces`;
//! - what the stages share: `contact_geometry` (`Placed`, `ContactGeometry`), `smooth_max`,
//!   `clip`;
//! - the facets of a polyhedron pair and their stages: `facet`, `facet_rates`,
//!   `feature_walk`, `kept_facet`, `separating_axis`, `gjk_epa`;
//! - the contact point and the overlap handed to the laws: `contact_point`, `manifold`,
//!   `overlap_volume`, `contact_energy`;
//! - a pair's cache and the dispatchers: `pair_cache`, `polyhedron_contact`, `plane_contact`,
//!   `narrow_phase`;
//! - candidate pairs and their state: `broad_phase`, `history`;
//! - the laws: `normal_law`, `tangential_law`, `twisting_law`, `pair_law`.
pub mod broad_phase;
pub mod clip;
pub mod contact_energy;
pub mod contact_geometry;
pub mod contact_point;
pub mod facet;
pub mod facet_rates;
pub mod feature_walk;
pub mod gjk_epa;
pub mod history;
pub mod kept_faces;
pub mod kept_facet;
pub mod kept_scans;
pub mod manifold;
pub mod narrow_phase;
pub mod normal_law;
pub mod overlap_volume;
pub mod pair_cache;
pub mod pair_law;
pub mod plane_contact;
pub mod polyhedron_contact;
pub mod scan;
pub mod separating_axis;
pub mod shape;
pub mod smooth_max;
pub mod tangential_law;
pub mod topology;
pub mod twisting_law;

pub use contact_energy::ContactEnergy;
pub use contact_geometry::{ContactGeometry, Placed};
pub use history::Contactee;
pub use narrow_phase::{ClipNarrowPhase, NarrowPhase};
pub use pair_cache::PairCache;
