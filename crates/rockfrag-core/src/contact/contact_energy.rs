//! Stage 6 of a touching polyhedron pair: the overlap, normal and force factor handed to the
//! contact laws, formed from the facet's depth and the clipped points as the narrow phase's
//! [`ContactEnergy`] says.
//!
//! - `Depth` (default): the overlap is the penetration depth δ, the force F(δ) along the
//!   facet's axis n at the clipped points' weighted centre. Face-on-face contacts push at the
//!   middle of the overlap polygon, an edge at the middle of its submerged part, a vertex at
//!   the vertex; as soon as the faces tilt, the point moves towards the deepest point, where the
//!   exact gradient of the depth acts (the EPA witness point alone conserves energy best, 0.09 %
//!   in the 100-rock test, but spins a face-down cube landing on a block at 0.6 rad/s; linear
//!   depth weights spin it not at all but drift 2 %; these weights: no spin and 0.38 %). Not the
//!   gradient of any energy: a rock resting on a rock can creep and gain energy (issue #13).
//! - `Smooth`: the overlap is max(h, δ) with h = (Σ d_k^p)^(1/p) the smooth maximum of the
//!   clipped depths, and while h is the larger the force is F(h) Σw_k along the reference
//!   face's normal at the point (Σ w_k = ∂h/∂d_k summed, as against a wall): the wrench
//!   −∂U(h)/∂q exactly for every incident vertex inside the reference face (its depth is a
//!   function of the relative pose alone), and for a point where an incident edge crosses a
//!   side plane up to the slide of that point along the edge (a relative term (n·e)/(m·e), e
//!   the edge, m the side's normal: none for an edge lying in the face). While the pair keeps
//!   its reference and incident faces the energy is continuous (points cross the reference
//!   plane at d_k = 0; max(h, δ) hands over where the two are equal), so resting and rocking
//!   contacts hold still; it jumps when the faces change and when a point crosses a side plane
//!   below the reference plane, which tumbling collisions do often (the 100-rock test drifts
//!   12 % in 1 s instead of 0.4 %). A face flat on a face through N points is N^(2/p) times
//!   stiffer than a vertex (1.41 for a square); restitution and loading work are the same
//!   functions of the overlap.
//!
//! With no clipped point (edge crossing edge) both use the facet's depth at its witness point.
use super::contact_geometry::ContactGeometry;
use super::contact_point::Clipped;

/// How the overlap and the force of two touching polyhedra are formed (module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ContactEnergy {
    /// The penetration depth δ, pushed at the weighted centre of the clipped points: not the
    /// gradient of an energy (resting rocks can creep), the best energy balance in collisions.
    #[default]
    Depth,
    /// max(h, δ), h the smooth maximum of the clipped points' depths, pushed as the gradient of
    /// U(h): rests and rocks without pumping energy while the contact keeps its faces; its
    /// energy jumps when the faces change, which makes tumbling collisions drift far more.
    Smooth,
}

impl ContactEnergy {
    /// The contact of a touching pair from its clipped points and from the facet's depth δ
    /// (`depth`: δ along the facet's axis at its witness midpoint).
    pub fn contact(self, clipped: Option<Clipped>, depth: ContactGeometry) -> ContactGeometry {
        match (self, clipped) {
            (ContactEnergy::Depth, Some(c)) => ContactGeometry { point: c.point, ..depth },
            (ContactEnergy::Smooth, Some(c)) => {
                let smooth = ContactGeometry { normal: c.normal, overlap: c.smooth.overlap(), point: c.point, force_factor: c.smooth.force_factor() };
                if smooth.overlap >= depth.overlap { smooth } else { depth }
            }
            (_, None) => depth,
        }
    }
}
