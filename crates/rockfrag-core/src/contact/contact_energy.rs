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
//! - `Smooth`: h = (Σ d_k^p)^(1/p) is the smooth maximum of the clipped depths. While the
//!   reference face lies within [`SMOOTH_TILT`] of the facet's axis (a face facet, whose axis
//!   is its normal, or an edge pair lying almost flat on a face) and δ ≤ h ≤ [`SMOOTH_CAP`] δ,
//!   the overlap is h and the force F(h) Σw_k acts along the reference face's normal at the
//!   point (Σ w_k = ∂h/∂d_k summed, as against a wall): the wrench −∂U(h)/∂q exactly for every
//!   incident vertex inside the reference face (its depth is a function of the relative pose
//!   alone), and for a point where an incident edge crosses a side plane up to the slide of that
//!   point along the edge (a relative term (n·e)/(m·e), e the edge, m the side's normal: none
//!   for an edge lying in the face). Otherwise the overlap is δ (h < δ or a tilted reference
//!   face) or SMOOTH_CAP·δ (h above it), with the force F(δ) or SMOOTH_CAP·F(SMOOTH_CAP δ)
//!   along n at the facet's witness point: the exact gradient of U(δ) or U(SMOOTH_CAP δ). The
//!   energy is continuous while the pair keeps its reference and incident faces (points cross
//!   the reference plane at d_k = 0; the branches hand over where h = δ and h = SMOOTH_CAP δ),
//!   so resting and rocking contacts hold still; it jumps when the faces change and where the
//!   reference face's tilt crosses SMOOTH_TILT, by at most U(SMOOTH_CAP δ) − U(δ). The cap
//!   bounds h where clipped points lie deep below the reference plane but near a side face,
//!   far less deep inside the body than their depth (tumbling edge contacts, fragments born
//!   into their neighbours); the tilt keeps the edge crossings of tumbling rocks on the exact
//!   gradient of δ. Measured (bench/RESULTS.md, issue #13): 100 rocks (ε = 1, μ = 0) drift
//!   0.58 % in 1 s (12.4 % with max(h, δ) alone, 0.39 % with `Depth`), a breakage on the floor
//!   1.7e-3 of the kinetic energy (2.6 with max(h, δ), 1.1e-2 with `Depth`); a box on a block
//!   sticks at atan μ − 1° from rest (with `Depth` it creeps). A face flat on a face through N
//!   points is N^(2/p) times stiffer than a vertex (1.41 for a square, up to SMOOTH_CAP² = 2);
//!   restitution and loading work are the same functions of the overlap.
//!
//! With no clipped point (edge crossing edge) both use the facet's depth at its witness point.
//!
//! - `Volume`: the overlap is δ, the thickness of the intersection Ω = A ∩ B
//!   ([`super::overlap_volume`]: δ² = 12 / (V tr J⁻¹), V its volume, J its second moment about
//!   its centroid c), the energy the law's U(δ) and the force its exact gradient: F(δ) |G|
//!   along −G/|G| at c, and the couple F(δ) H (G = ∇δ for B's velocity, H for its rotation
//!   beyond G's lever arm). A face pressed flat on a face has δ = its depth (to O(d²/w²)), so
//!   it rests and rebounds as `Depth`; an edge or a vertex pressed in by d has δ = κ d,
//!   κ < 1 set by its angles, linear too. Continuous with its gradient through every change of
//!   the touching features (face, edge, vertex, deep overlaps), independent of the facet
//!   (which only culls the clipping), and conservative: resting and rocking contacts neither
//!   gain nor lose energy beyond the integrator's round-off. Restitution and the loading work
//!   ∫ F dδ, which is the work done on the bodies, are those of the law. The energy of a
//!   function of the contact's geometry, here of the intersection's moments, is the
//!   energy-conserving framework of Feng (2021, "An energy-conserving contact theory for
//!   discrete element modelling of arbitrarily shaped particles: basic framework and general
//!   contact model", Comput. Methods Appl. Mech. Engrg. 373); a function of the volume alone,
//!   δ = V / A_ref, was measured and dropped: a vertex (V ∝ d³) pushes with F ∝ d⁵ and sinks
//!   millimetres into a face (bench/RESULTS.md, issue #13). Measured: 100 rocks (ε = 1, μ = 0)
//!   drift 0.03 % in 1 s, a rocking rock 1e-7 m g d; a box dropped 1 µm onto a block sticks
//!   up to atan μ − 1°. Its force point, the centroid, stays in place under a twist about the
//!   normal, so the contact carries the patch's radius of gyration ρ about the normal
//!   (`ContactGeometry::twist_radius`) and its friction is a tangential and a twisting spring
//!   under one Coulomb limit ([`super::twisting_law`]; a spinning cube slows at 0.6 % from the
//!   uniformly pressed square's torque). Not the default: it costs about 7 µs per touching pair
//!   (5 times `Depth`'s narrow phase), and its rocking is 10 to 100 times less damped than
//!   `Depth`'s and `Smooth`'s (Walton–Braun's hysteresis acts on the one δ of Ω, which changes
//!   little while the patch rolls from edge to edge), so rocks roll off a rock and leaning
//!   rocks part where the others hold (bench/RESULTS.md, issue #13).
//! - `Manifold`: the points of the clipped incident face, each with its own Walton–Braun
//!   history and an area weight (Σ w = 1), pushing along the reference face's normal
//!   ([`super::manifold`], where the formula, its sources and its limits are): a face pressed
//!   flat is the spec's one spring, a landing edge of a rocking rock is a loading. Resting
//!   and rocking contacts hold still, a kicked rock's rocking is damped as with `Depth`; not
//!   the default: its energy jumps where a tumbling pair changes faces (100 rocks, ε = 1,
//!   μ = 0: +29 % in 1 s; bench/RESULTS.md, issue #13).
use super::contact_geometry::{ContactGeometry, Placed};
use super::contact_point::Clipped;
use super::overlap_volume::overlap;
use crate::math::{Mat3, Vec3};

/// Largest ratio of the smooth overlap h to the depth δ (`Smooth`): √2, 16 points equally deep,
/// so that the contact is at most SMOOTH_CAP² = 2 times stiffer than K, the time step's bound
/// (`dynamics::time_step`).
pub const SMOOTH_CAP: f64 = std::f64::consts::SQRT_2;

/// Largest angle between the reference face's normal and the facet's axis for the smooth
/// overlap (`Smooth`, rad): 3°.
pub const SMOOTH_TILT: f64 = 3.0 * std::f64::consts::PI / 180.0;

/// How the overlap and the force of two touching polyhedra are formed (module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ContactEnergy {
    /// The penetration depth δ, pushed at the weighted centre of the clipped points: not the
    /// gradient of an energy (resting rocks can creep), the best energy balance in collisions.
    #[default]
    Depth,
    /// h, the smooth maximum of the clipped points' depths, bounded to [δ, SMOOTH_CAP δ] and
    /// pushed as the gradient of U(h) while the reference face lies within SMOOTH_TILT of the
    /// facet's axis, else δ at the witness point (module doc): rests and rocks without pumping
    /// energy while the contact keeps its faces; its energy jumps when the faces change.
    Smooth,
    /// δ, the thickness of the intersection of the two bodies, pushed as the exact gradient of
    /// U(δ) at the intersection's centroid with its couple (module doc): conservative through
    /// every change of the touching features.
    Volume,
    /// Each clipped point below the reference face with its own Walton–Braun history and
    /// area weight (module doc, [`super::manifold`]).
    Manifold,
}

impl ContactEnergy {
    /// Every contact energy, in declaration order.
    pub const ALL: [ContactEnergy; 4] = [ContactEnergy::Depth, ContactEnergy::Smooth, ContactEnergy::Volume, ContactEnergy::Manifold];

    /// Its name in scenario files (`solver.contact_energy`).
    pub fn name(self) -> &'static str {
        match self {
            ContactEnergy::Depth => "depth",
            ContactEnergy::Smooth => "smooth",
            ContactEnergy::Volume => "volume",
            ContactEnergy::Manifold => "manifold",
        }
    }

    /// The contact energy named `name`; an error naming the value and the allowed names.
    pub fn from_name(name: &str) -> Result<ContactEnergy, String> {
        Self::ALL.into_iter().find(|e| e.name() == name).ok_or_else(|| {
            let allowed: Vec<String> = Self::ALL.iter().map(|e| format!("\"{}\"", e.name())).collect();
            format!("contact energy \"{name}\" is not allowed: must be one of {}", allowed.join(", "))
        })
    }

    /// The contact of a touching pair from its clipped points and from the facet's depth δ =
    /// `overlap` along `normal` at its witness midpoint (`witness`, called only when the contact
    /// acts there: it costs a segment–segment closest point for an edge pair).
    pub fn contact(self, clipped: Option<Clipped>, normal: Vec3, overlap: f64, witness: impl FnOnce() -> Vec3) -> ContactGeometry {
        let depth = |point| ContactGeometry { normal, overlap, point, force_factor: 1.0, couple: Vec3::ZERO, twist_radius: 0.0 };
        match (self, clipped) {
            (ContactEnergy::Depth, Some(c)) => depth(c.point),
            (ContactEnergy::Smooth, Some(c)) => {
                let h = c.smooth.overlap();
                if h < overlap || c.normal.dot(normal) < SMOOTH_TILT.cos() {
                    depth(witness())
                } else if h <= SMOOTH_CAP * overlap {
                    ContactGeometry { normal: c.normal, overlap: h, point: c.point, force_factor: c.smooth.force_factor(), couple: Vec3::ZERO, twist_radius: 0.0 }
                } else {
                    ContactGeometry { overlap: SMOOTH_CAP * overlap, force_factor: SMOOTH_CAP, ..depth(witness()) }
                }
            }
            (_, None) | (ContactEnergy::Volume | ContactEnergy::Manifold, _) => depth(witness()),
        }
    }
}

/// The `Volume` contact of a and b (module doc), culled along the unit `axis` and its moments
/// taken near `near` (world frame, the facet's axis from a towards b and its witness point; any
/// give the same contact to round-off); `None` if they do not overlap.
pub fn volume_contact(a: Placed, b: Placed, axis: Vec3, near: Vec3) -> Option<ContactGeometry> {
    let to_a = a.orientation.inverse();
    let o = overlap(a.shape, b.shape, Mat3::from_quat(to_a * b.orientation), to_a * (b.position - a.position), to_a * axis, to_a * (near - a.position))?;
    let push = o.gradient.length();
    if !(push > 0.0) {
        return None;
    }
    Some(ContactGeometry { normal: a.orientation * (-o.gradient / push), overlap: o.thickness, point: a.to_world(o.centroid), force_factor: push, couple: a.orientation * (-o.couple / push), twist_radius: o.polar.sqrt() })
}

#[cfg(test)]
mod tests {
    use super::ContactEnergy;

    #[test]
    fn names_read_back_and_a_bad_name_is_refused_with_the_allowed_ones() {
        for e in ContactEnergy::ALL {
            assert_eq!(ContactEnergy::from_name(e.name()), Ok(e));
        }
        let err = ContactEnergy::from_name("Volume").unwrap_err();
        assert_eq!(err, "contact energy \"Volume\" is not allowed: must be one of \"depth\", \"smooth\", \"volume\", \"manifold\"");
    }
}
