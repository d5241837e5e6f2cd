//! The narrow-phase interface: how two placed convex shapes (or a shape and a plane) touch.
//! One trait so a faster specialised implementation can replace the default one; the world
//! calls it for every candidate pair of the broad phase, and the contact laws read what it
//! returns. The top of the narrow-phase pipeline: nothing in `contact` below it uses it.
use super::contact_energy::ContactEnergy;
use super::contact_geometry::{ContactGeometry, Placed};
use super::pair_cache::PairCache;
use super::plane_contact::{plane_contact, NearVertices};
use super::polyhedron_contact::polyhedron_contact;
use crate::math::Vec3;

/// Contact detection between convex bodies and against planes.
pub trait NarrowPhase: Send + Sync {
    /// Contact between two convex bodies, `None` if they do not overlap. Must be symmetric:
    /// swapping a and b flips the normal and keeps overlap and point.
    fn polyhedra(&self, a: Placed, b: Placed, cache: &mut PairCache) -> Option<ContactGeometry>;
    /// Contact of a convex body with the half-space behind the plane through `point` with
    /// unit outward `normal`; the returned normal points from the body into the wall. `near`
    /// is the pair's cache: the body's vertices near the wall.
    fn plane(&self, body: Placed, point: Vec3, normal: Vec3, near: &mut NearVertices) -> Option<ContactGeometry>;
}

/// The default narrow phase: the smooth maximum of the vertex depths against planes
/// ([`super::plane_contact`]); kept facet, feature walk, cached separating axis, GJK/EPA and the
/// clipped faces between polyhedra ([`super::polyhedron_contact`]), with the polyhedra's overlap
/// and force formed as `energy` says.
#[derive(Clone, Copy, Debug, Default)]
pub struct ClipNarrowPhase {
    /// The polyhedra's contact energy ([`ContactEnergy::Depth`] by default).
    pub energy: ContactEnergy,
}

impl NarrowPhase for ClipNarrowPhase {
    fn polyhedra(&self, a: Placed, b: Placed, cache: &mut PairCache) -> Option<ContactGeometry> {
        polyhedron_contact(a, b, cache, self.energy)
    }

    fn plane(&self, body: Placed, point: Vec3, normal: Vec3, near: &mut NearVertices) -> Option<ContactGeometry> {
        plane_contact(body, point, normal, near)
    }
}
