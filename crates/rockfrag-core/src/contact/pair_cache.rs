//! What the narrow phase keeps of a body pair between steps: the cached axis and clearance,
//! the facet of the feature walk, the kept facet with its certificate, the kept faces of the
//! contact point, the kept support vertices of the separating-axis test and, for
//! `ContactEnergy::Manifold` only, the contact manifold's points with their histories (which
//! the contact laws update), in a box of their own. Each stage of `polyhedron_contact` reads
//! and writes its part.
use super::facet::Feature;
use super::kept_faces::KeptFaces;
use super::kept_facet::KeptFacet;
use super::kept_scans::{AlignedFace, KeptSupport};
use super::manifold::Manifold;
use crate::math::Vec3;

/// Per-pair data a narrow phase keeps between steps.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PairCache {
    /// Last known contact normal or separating axis (world frame, a -> b); zero if unknown.
    pub axis: Vec3,
    /// A lower bound of the gap between the two bodies (m), 0 if unknown or touching. The
    /// narrow phase sets it when it finds the bodies apart; the world lowers it each step by
    /// how far the bodies' points can have moved (|v| + |ω| r) dt and skips the pair while it
    /// stays positive.
    pub clearance: f64,
    /// Whether the last evaluation found the bodies overlapping (then the cached axis is the
    /// contact normal, which cannot separate them, and its test is skipped).
    pub touching: bool,
    /// The facet of the Minkowski difference that gave the overlap (while touching) or that
    /// separates the bodies (while apart since a facet was found): where the next step's
    /// feature walk starts. `Unknown`: none.
    pub feature: Feature,
    /// The other body's vertex supporting that facet (see [`super::facet::Facet::support`]).
    pub support: u32,
    /// The faces of a and b best aligned with the contact normal (a's with n, b's with −n),
    /// kept for the contact point.
    pub aligned: [AlignedFace; 2],
    /// The facet with what it is computed from and what certifies it, while touching.
    pub kept: KeptFacet,
    /// The faces of the contact point, kept with their points.
    pub faces: KeptFaces,
    /// The support vertices of a and b along the cached axis, kept while the pair is apart.
    pub supports: [KeptSupport; 2],
    /// The contact manifold's points and their histories (`ContactEnergy::Manifold`), boxed:
    /// `None` for every pair of the other energies, which carry a pointer instead of the
    /// manifold's 1168 bytes (issue #15: a pair cache of 3016 bytes without the box, 1856 with
    /// it). Made at the pair's first manifold contact and kept (emptied while the pair is
    /// apart) until the pair leaves the list, so that no step allocates once the pair exists.
    pub manifold: Option<Box<Manifold>>,
}
