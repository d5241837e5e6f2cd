//! A touching pair's facet kept from step to step with a certificate, so that while the two
//! bodies barely move relative to each other the contact's overlap is computed from a few
//! vectors kept in the pair, without the feature walk's reads of the two shapes (scattered
//! over a bed of thousands of shapes, each a cache miss).
//!
//! The walk settles on a facet F whose overlap o_F is below that of every neighbour i (by the
//! margin m = min_i o_i − o_F) at the relative pose (R₀, t₀) of b in a's frame. At a later
//! pose (R, t), with ρ = ‖R − R₀‖ (Frobenius, which bounds the turn of any unit vector) and
//! τ = |t − t₀|, each facet's overlap has changed by at most τ + K ρ (bounds below). So if
//! 2 (τ + K ρ) < m, F is still below its neighbours, and a walk from F would stop at F at
//! once: the kept facet is the walk's, and its overlap is computed by the walk's own formulas
//! ([`PairFrame::face_a_at`], [`PairFrame::face_b_at`], [`super::feature_walk::edge_pair`]) from
//! the kept vectors, bit for bit the walk's. The certificate also requires ρ below the turn at
//! which an edge-pair test among F and its neighbours could change its outcome (a neighbour
//! becoming a facet, or F ceasing to be one; [`Survey::turn`]), below the sine of the angle of
//! every edge pair among them (so their axes turn continuously), and below the turn at which
//! F's support vertex could be overtaken by one of its neighbours (for a face).
//!
//! The overlap o(m) = h_A(m) + h_B(−m) (h the support functions, a's frame) of each facet
//! kind, with R_a, R_b the bodies' bounding radii and τ ≤ m/2:
//! - a face of a (fixed axis): b's points move by at most τ + R_b ρ;
//! - a face of b (axis −R n_g): h_A changes by at most R_a ρ, (R n_g)·t by ρ (|t₀| + τ) + τ;
//! - an edge pair: its axis m = ±(u_a × R u_b)/|u_a × R u_b| turns by at most 2ρ/sin α (α the
//!   angle of the edges) and o is Lipschitz in m with constant R_a + |t| + R_b, while b's
//!   points move by τ + R_b ρ.
//!
//! So K = max(S, R_b + 2 S / sin α_min) with S = R_a + R_b + |t₀| + m/2 bounds all three.
//! This certificate is this project's own (kept-face margins as in `shape::AlignedFace`,
//! applied to the separating-axis facets of Gregorius's walk).
use super::feature_walk::{edge_pair, Edge, Facet, Feature, PairFrame, Survey};
use crate::math::{Mat3, Vec3};

/// What the facet's overlap is computed from, in each body's frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
enum Kept {
    /// Nothing kept.
    #[default]
    Nothing,
    /// A face of a (normal, offset) and b's support vertex (index, point in b's frame).
    FaceA { face: u32, normal: Vec3, offset: f64, support: u32, point: Vec3 },
    /// A face of b (normal, offset in b's frame) and a's support vertex.
    FaceB { face: u32, normal: Vec3, offset: f64, support: u32, point: Vec3 },
    /// An edge of a and an edge of b, each in its body's frame, with their second end points
    /// (the first is the edge's point).
    Edges { a: Edge, b: Edge, end_a: Vec3, end_b: Vec3 },
}

/// A facet with the pose at which it was surveyed and what certifies it (module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeptFacet {
    kept: Kept,
    /// Relative pose of b in a's frame at the survey.
    rotation: Mat3,
    translation: Vec3,
    /// m: least neighbour overlap minus the facet's (m; ≤ 0: nothing certified).
    margin: f64,
    /// K: bound on any of the facets' overlap change per unit ‖ΔR‖ (m).
    rate: f64,
    /// Largest ‖ΔR‖ certified.
    turn: f64,
}

impl Default for KeptFacet {
    /// Nothing kept: never reused.
    fn default() -> Self {
        KeptFacet { kept: Kept::Nothing, rotation: Mat3::IDENTITY, translation: Vec3::ZERO, margin: -1.0, rate: 0.0, turn: 0.0 }
    }
}

/// Slack for rounding in the margin test (m).
const ROUNDING: f64 = 1e-12;

impl KeptFacet {
    /// Keep `facet`, where a walk in `frame` settled with `survey` of its neighbours.
    pub fn new(frame: &PairFrame, facet: &Facet, survey: &Survey) -> KeptFacet {
        let (a, b) = frame.shapes();
        let (rotation, translation) = frame.pose();
        let (kept, support_turn) = match facet.feature {
            Feature::Unknown => (Kept::Nothing, 0.0),
            Feature::FaceA(f) => {
                let v = facet.support as usize;
                let direction = rotation.transpose() * -facet.axis;
                (Kept::FaceA { face: f, normal: a.face_normals[f as usize], offset: a.face_offsets[f as usize], support: facet.support, point: b.vertices[v] }, b.support_turn(v, direction))
            }
            Feature::FaceB(g) => {
                let v = facet.support as usize;
                let kept = Kept::FaceB { face: g, normal: b.face_normals[g as usize], offset: b.face_offsets[g as usize], support: facet.support, point: a.vertices[v] };
                (kept, a.support_turn(v, facet.axis))
            }
            Feature::Edges(ea, eb) => {
                let end = |shape: &super::shape::ContactShape, e: u32| shape.vertices[shape.edges[e as usize].ends[1] as usize];
                let kept = Kept::Edges { a: Edge::of(&a.edges[ea as usize], ea), b: Edge::of(&b.edges[eb as usize], eb), end_a: end(a, ea), end_b: end(b, eb) };
                (kept, f64::INFINITY)
            }
        };
        // Finite (a facet without neighbours is certified while the rate allows).
        let margin = (survey.neighbour_overlap - facet.overlap).min(f64::MAX);
        let s = a.bounding_radius + b.bounding_radius + translation.length() + 0.5 * margin.max(0.0);
        let rate = s.max(b.bounding_radius + 2.0 * s / survey.edge_sine);
        let turn = survey.turn.min(survey.edge_sine).min(support_turn);
        KeptFacet { kept, rotation, translation, margin, rate, turn }
    }

    /// The facet at the pose of `frame` if the certificate holds (the walk's facet, overlap and
    /// support, computed by the walk's formulas), `None` otherwise.
    pub fn facet(&self, frame: &PairFrame) -> Option<Facet> {
        if self.margin <= 0.0 {
            return None;
        }
        let (rotation, translation) = frame.pose();
        let turned = frobenius(rotation - self.rotation);
        let shift = (translation - self.translation).length();
        if !(turned < self.turn && 2.0 * (shift + self.rate * turned) + ROUNDING < self.margin) {
            return None;
        }
        match self.kept {
            Kept::Nothing => None,
            Kept::FaceA { face, normal, offset, support, point } => Some(frame.face_a_at(face, normal, offset, support, point)),
            Kept::FaceB { face, normal, offset, support, point } => Some(frame.face_b_at(face, normal, offset, support, point)),
            Kept::Edges { a, b, .. } => edge_pair(&a, &frame.placed(b)),
        }
    }

    /// The kept facet's [`PairFrame::witness_mid`] from the kept points.
    pub fn witness_mid(&self, frame: &PairFrame, facet: &Facet) -> Vec3 {
        match self.kept {
            Kept::FaceA { point, .. } | Kept::FaceB { point, .. } => frame.witness_mid_at(facet, [point; 2], [Vec3::ZERO; 2]),
            Kept::Edges { a, b, end_a, end_b } => frame.witness_mid_at(facet, [a.point(), end_a], [b.point(), end_b]),
            Kept::Nothing => frame.witness_mid(facet),
        }
    }
}

/// Frobenius norm of a matrix: a bound of how far it moves any unit vector.
fn frobenius(m: Mat3) -> f64 {
    (m.x_axis.length_squared() + m.y_axis.length_squared() + m.z_axis.length_squared()).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::feature_walk::brute_force;
    use crate::contact::shape::ContactShape;
    use crate::geometry::{random_rock, RockParams};
    use crate::math::Rot3;

    fn rock(seed: u64) -> ContactShape {
        ContactShape::new(&random_rock(0.2, seed, &RockParams::default()).unwrap()).unwrap()
    }

    /// b slides and rolls slowly over a (`shift` m and `turn` rad per step, the overlap
    /// oscillating around 0.2 mm); at every step the kept facet, when certified, must be bit
    /// for bit the walk's, and otherwise it is kept anew. Returns (steps reused, feature changes).
    fn track(seed: u64, shift: f64, turn: f64, steps: usize) -> (usize, usize) {
        let (a, b) = (rock(seed), rock(seed + 1));
        let dir = Vec3::new(0.2, 0.4, 0.9).normalize();
        let side = Vec3::new(-dir.y, dir.x, 0.0).normalize();
        let axis_of_turn = Vec3::new(1.0, -0.5, 0.3).normalize();
        let (mut near, mut far) = (0.0, a.bounding_radius + b.bounding_radius);
        for _ in 0..40 {
            let mid = 0.5 * (near + far);
            if brute_force(&PairFrame::new(&a, &b, Mat3::IDENTITY, dir * mid)) > 2e-4 { near = mid } else { far = mid }
        }
        let pose = |step: usize| {
            let s = step as f64;
            (Mat3::from_quat(Rot3::from_axis_angle(axis_of_turn, turn * s)), dir * (far + 1e-4 * (0.01 * s).sin()) + side * (shift * s))
        };
        let (r, t) = pose(0);
        let (first, _) = PairFrame::new(&a, &b, r, t).walk(Feature::Unknown, None, dir).unwrap();
        let (mut feature, mut support, mut axis) = (first.feature, first.support, first.axis);
        let (mut kept, mut reused, mut changes) = (KeptFacet::default(), 0, 0);
        for step in 1..=steps {
            let (r, t) = pose(step);
            let frame = PairFrame::new(&a, &b, r, t);
            let (walked, survey) = frame.walk(feature, Some(support), axis).expect("settles");
            match kept.facet(&frame) {
                Some(k) => {
                    assert_eq!((k.feature, k.support), (walked.feature, walked.support), "step {step}");
                    assert_eq!((k.overlap.to_bits(), k.axis.to_array().map(f64::to_bits)), (walked.overlap.to_bits(), walked.axis.to_array().map(f64::to_bits)), "step {step}");
                    assert_eq!(kept.witness_mid(&frame, &k), frame.witness_mid(&walked), "step {step}");
                    reused += 1;
                }
                None => kept = KeptFacet::new(&frame, &walked, &survey),
            }
            changes += usize::from(walked.feature != feature);
            (feature, support, axis) = (walked.feature, walked.support, walked.axis);
        }
        (reused, changes)
    }

    #[test]
    fn a_kept_facet_is_the_walks_own_while_certified() {
        let mut total = (0, 0);
        for seed in [31, 41, 51, 61] {
            // Slow (a resting contact) and faster motion (a rolling one).
            for (shift, turn) in [(2e-7, 2e-6), (3e-6, 3e-5), (1e-6, 3e-4)] {
                let (reused, changes) = track(seed, shift, turn, 4000);
                total = (total.0 + reused, total.1 + changes);
            }
        }
        let (reused, changes) = total;
        assert!(changes >= 20, "only {changes} feature changes: the motion does not test the certificate");
        assert!(reused > 12000, "only {reused} of 48000 steps reused the kept facet");
    }
}
