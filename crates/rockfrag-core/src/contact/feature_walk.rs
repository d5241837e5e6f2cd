//! Stage 2 of a polyhedron pair (after the kept facet): the feature walk, a descent over the
//! facets of the Minkowski difference ([`super::facet`]) that keeps the penetration depth from
//! step to step instead of a new GJK/EPA.
//!
//! Reads: the pair frame, the facet of the previous step (or, without one, the axis of the
//! face to start from) and the other body's support vertex it had. Returns: the facet of least
//! overlap among its neighbours (δ = its overlap, n = its axis) and the [`Survey`] of those
//! neighbours that the kept facet's certificate is built from; `None` if it does not settle.
//! Certifies: only a local minimum on the facet graph, exact to rounding (no iteration
//! tolerance, unlike EPA). Started from the previous step's minimum it stays the global one as
//! long as no facet that is not a neighbour overtakes it; the dispatcher checks it against
//! GJK/EPA when a contact starts. Hand-written: parry offers SAT only for cuboids and
//! triangles.
use super::facet::{edge_test, EdgeTest, Facet, Feature, PairFrame};
use super::facet_rates::{edge_rate, face_a_rate, face_b_rate_at};
use super::shape::EdgeRecord;
use crate::math::Vec3;

/// Most steps of one walk; a walk that does not settle within them gives up (the caller uses
/// GJK/EPA). Typical walks take 0 to 2 steps.
const MAX_STEPS: usize = 64;

impl PairFrame<'_> {
    /// [`face_b_rate_at`] of a facet that is a face of b.
    fn face_b_rate(&self, facet: &Facet) -> f64 {
        face_b_rate_at(self.a, facet.support as usize, facet.axis, self.t, self.b.bounding_radius)
    }

    /// The facet of least overlap among `facet` and its neighbours on the Minkowski difference
    /// (across each of its edges; for a face also the faces of the same body across its
    /// edges), and the survey of them. Each edge of b is rotated into a's frame once.
    fn best_neighbour(&self, facet: &Facet) -> Round {
        let (ta, tb) = (&self.a.topology, &self.b.topology);
        let mut round = Round { best: *facet, survey: Survey::EMPTY, radius_b: self.b.bounding_radius };
        match facet.feature {
            Feature::Unknown => {}
            Feature::FaceA(f) => {
                for &e in ta.face_edges(f as usize) {
                    round.face(self.face_a(other_face(&self.a.edges[e as usize], f), Some(facet.support)), face_a_rate(self.b.bounding_radius));
                }
                for &e in tb.vertex_edges(facet.support as usize) {
                    let eb = self.edge_b(e);
                    for &ea in ta.face_edges(f as usize) {
                        round.edges(edge_test(&self.edge_a(ea), &eb));
                    }
                }
            }
            Feature::FaceB(g) => {
                for &e in tb.face_edges(g as usize) {
                    let c = self.face_b(other_face(&self.b.edges[e as usize], g), Some(facet.support));
                    round.face(c, self.face_b_rate(&c));
                    let eb = self.edge_b(e);
                    for &ea in ta.vertex_edges(facet.support as usize) {
                        round.edges(edge_test(&self.edge_a(ea), &eb));
                    }
                }
            }
            Feature::Edges(ea, eb) => {
                let (record_a, record_b) = (&self.a.edges[ea as usize], &self.b.edges[eb as usize]);
                for f in record_a.faces {
                    round.face(self.face_a(f, Some(record_b.ends[0])), face_a_rate(self.b.bounding_radius));
                }
                for g in record_b.faces {
                    let c = self.face_b(g, Some(record_a.ends[0]));
                    round.face(c, self.face_b_rate(&c));
                }
                let (edge_a, edge_b) = (self.edge_a(ea), self.edge_b(eb));
                for v in record_b.ends {
                    for &e in tb.vertex_edges(v as usize).iter().filter(|&&e| e != eb) {
                        round.edges(edge_test(&edge_a, &self.edge_b(e)));
                    }
                }
                for v in record_a.ends {
                    for &e in ta.vertex_edges(v as usize).iter().filter(|&&e| e != ea) {
                        round.edges(edge_test(&self.edge_a(e), &edge_b));
                    }
                }
            }
        }
        round
    }

    /// The facet of least overlap reached by steps to a neighbour of strictly less overlap,
    /// from `start` (with the other body's support searched from `near`, the facet's last
    /// support), or if that is no longer a facet (an edge pair whose arcs stopped crossing)
    /// from the face best aligned with `axis` (a -> b, a's frame), with the survey of its
    /// neighbours; `None` if the walk does not settle.
    pub fn walk(&self, start: Feature, near: Option<u32>, axis: Vec3) -> Option<(Facet, Survey)> {
        let mut current = self.evaluate(start, near).or_else(|| self.evaluate(self.start(axis), None))?;
        for _ in 0..MAX_STEPS {
            let round = self.best_neighbour(&current);
            if round.best.feature == current.feature {
                return Some((current, round.survey));
            }
            current = round.best;
        }
        None
    }

    /// The face of a or b best aligned with the axis `n` (a -> b, a's frame): where a walk
    /// starts without a feature.
    fn start(&self, n: Vec3) -> Feature {
        let (fa, align_a) = self.a.most_aligned_face(n);
        let (fb, align_b) = self.b.most_aligned_face(self.rt * -n);
        if align_a >= align_b { Feature::FaceA(fa as u32) } else { Feature::FaceB(fb as u32) }
    }
}

/// The face across `edge` from face `f`.
fn other_face(edge: &EdgeRecord, f: u32) -> u32 {
    if edge.faces[0] == f { edge.faces[1] } else { edge.faces[0] }
}

/// Neighbours of a facet kept as its rivals by the kept facet: evaluated each step while
/// the margin to the next neighbour certifies the others.
pub const RIVALS: usize = 3;

/// Neighbour edge pairs that are not facets, of least turn, watched by the kept facet: their
/// tests are run again when their turn runs out, instead of a walk.
pub const WATCHED: usize = 8;

/// What a round of the walk saw around a facet, for keeping it (stage 1, `kept_facet`): how far
/// the overlaps of its nearest neighbours lie above its own, how fast they can change with the
/// relative pose, and how far b may turn relative to a before a neighbour edge pair that is not
/// a facet can become one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Survey {
    /// The [`RIVALS`] + 1 neighbours of least overlap that are facets, in increasing overlap
    /// (of equal ones the first seen first): overlap (m; ∞ where there are fewer), facet and
    /// its support vertex (`Feature::Unknown` where there are fewer).
    pub nearest: [(f64, Feature, u32); RIVALS + 1],
    /// Largest rate among the neighbours that are facets (m; see [`super::facet_rates`]).
    pub rate: f64,
    /// Least change of rotation (Frobenius norm of ΔR) at which a neighbour edge pair that is
    /// not a facet and not watched may become one, or the axis of one that is a facet turn
    /// discontinuously (its edges' sine; ∞ if there are none).
    pub turn: f64,
    /// The [`WATCHED`] neighbour edge pairs that are not facets of least turn at which they may
    /// become one, in increasing turn: turn, a's edge, b's edge (∞ where there are fewer).
    pub watched: [(f64, u32, u32); WATCHED],
}

impl Survey {
    /// Nothing seen.
    const EMPTY: Survey = Survey { nearest: [(f64::INFINITY, Feature::Unknown, 0); RIVALS + 1], rate: 0.0, turn: f64::INFINITY, watched: [(f64::INFINITY, 0, 0); WATCHED] };
}

/// One round of the walk: the best facet so far and the survey of the neighbours.
struct Round {
    best: Facet,
    survey: Survey,
    /// b's bounding radius.
    radius_b: f64,
}

impl Round {
    /// A neighbour that is a facet, with its rate.
    fn face(&mut self, candidate: Facet, rate: f64) {
        let nearest = &mut self.survey.nearest;
        if let Some(k) = nearest.iter().position(|n| candidate.overlap < n.0) {
            nearest.copy_within(k..RIVALS, k + 1);
            nearest[k] = (candidate.overlap, candidate.feature, candidate.support);
        }
        self.survey.rate = self.survey.rate.max(rate);
        if candidate.overlap < self.best.overlap {
            self.best = candidate;
        }
    }

    /// A neighbour edge pair, a facet or not. One that is not is watched if its turn is among
    /// the [`WATCHED`] least, else bounds the turn by its test's (it must not become a facet
    /// unseen); one that is, by its sine alone (its axis must turn continuously for its rate to
    /// hold): should it cease to be a facet, the walk has one candidate fewer, which cannot
    /// move it.
    fn edges(&mut self, test: EdgeTest) {
        match test.facet {
            None => {
                let watched = &mut self.survey.watched;
                let (ea, eb) = test.edges;
                let dropped = match watched.iter().position(|w| test.turn < w.0) {
                    Some(k) => {
                        let last = watched[WATCHED - 1].0;
                        watched.copy_within(k..WATCHED - 1, k + 1);
                        watched[k] = (test.turn, ea, eb);
                        last
                    }
                    None => test.turn,
                };
                self.survey.turn = self.survey.turn.min(dropped);
            }
            Some(c) => {
                self.survey.turn = self.survey.turn.min(test.sine);
                self.face(c, edge_rate(self.radius_b, test.spread, test.sine));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::facet::brute_force;
    use crate::contact::shape::ContactShape;
    use crate::geometry::{random_rock, RockParams};
    use crate::math::{Mat3, Rot3};

    fn rock(seed: u64, size: f64) -> ContactShape {
        ContactShape::new(&random_rock(size, seed, &RockParams::default()).unwrap()).unwrap()
    }

    /// b at rotation `q` and origin `base + s dir`, with s found by bisection in [near, far]
    /// (s = near overlapping more than `depth`, s = far less) so that the brute-force depth
    /// is `depth`; returns the frame and s.
    fn placed_at_depth<'a>(a: &'a ContactShape, b: &'a ContactShape, q: Rot3, base: Vec3, dir: Vec3, depth: f64, (mut near, mut far): (f64, f64)) -> (PairFrame<'a>, f64) {
        let r = Mat3::from_quat(q);
        for _ in 0..40 {
            let mid = 0.5 * (near + far);
            if brute_force(&PairFrame::new(a, b, r, base + dir * mid)) > depth { near = mid } else { far = mid }
        }
        (PairFrame::new(a, b, r, base + dir * far), far)
    }

    fn turn(k: f64) -> Rot3 {
        Rot3::from_rotation_z(k * 0.7) * Rot3::from_rotation_y(k * 1.9) * Rot3::from_rotation_x(k * 0.3)
    }

    #[test]
    fn a_walk_from_the_best_aligned_face_finds_the_least_overlap_of_all_facets() {
        let trials = 60;
        let mut missed = 0;
        for k in 0..trials {
            let (a, b) = (rock(2 * k, 0.2), rock(2 * k + 1, 0.15 + 0.002 * k as f64));
            let dir = turn(k as f64 + 0.5) * Vec3::X;
            let depth = 1e-5 * (1 + k % 50) as f64;
            let (frame, _) = placed_at_depth(&a, &b, turn(k as f64), Vec3::ZERO, dir, depth, (0.0, a.bounding_radius + b.bounding_radius));
            let exact = brute_force(&frame);
            let (walked, _) = frame.walk(Feature::Unknown, None, dir).expect("settles");
            assert!(walked.overlap >= exact - 1e-15, "no facet overlaps less than the depth");
            missed += usize::from(walked.overlap > exact + 1e-15);
        }
        assert!(missed <= 1, "{missed} of {trials} walks missed the least overlap");
    }

    #[test]
    fn a_walk_from_the_last_facet_tracks_a_rolling_and_sliding_pair() {
        let (a, b) = (rock(11, 0.2), rock(12, 0.2));
        let dir = Vec3::new(0.3, -0.5, 0.8).normalize();
        let side = Vec3::new(-dir.y, dir.x, 0.0).normalize();
        let (start, mut s) = placed_at_depth(&a, &b, Rot3::IDENTITY, Vec3::ZERO, dir, 2e-4, (0.0, 0.4));
        let (first, _) = start.walk(Feature::Unknown, None, dir).unwrap();
        let (mut feature, mut near, mut axis, mut changes) = (first.feature, first.support, first.axis, 0);
        for step in 1..=300 {
            // b turns (0.003 rad per step) and slides sideways (0.1 mm per step) over a, its
            // overlap oscillating between 0.1 and 0.3 mm.
            let q = Rot3::from_axis_angle(Vec3::new(1.0, 1.0, 0.0).normalize(), 0.003 * step as f64);
            let depth = 2e-4 + 1e-4 * (step as f64 * 0.05).sin();
            let frame;
            (frame, s) = placed_at_depth(&a, &b, q, side * (1e-4 * step as f64), dir, depth, (s - 0.01, s + 0.01));
            let (walked, _) = frame.walk(feature, Some(near), axis).expect("settles");
            let exact = brute_force(&frame);
            assert!((walked.overlap - exact).abs() <= 1e-15, "step {step}: walked {} against {exact}", walked.overlap);
            changes += usize::from(walked.feature != feature);
            (feature, near, axis) = (walked.feature, walked.support, walked.axis);
        }
        assert!(changes >= 5, "the contact changed its feature only {changes} times: the test does not walk");
    }
}
