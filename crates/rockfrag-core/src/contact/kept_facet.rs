//! Stage 1 of a polyhedron pair: the pair's facet (touching, or apart since it was) kept from
//! step to step with a certificate, so that while the two bodies barely move relative to each
//! other the overlap is computed from a few vectors kept in the pair, without the feature
//! walk's reads of the two shapes (scattered over a bed of thousands of shapes, each a cache
//! miss).
//!
//! Reads: the pair frame and the [`KeptFacet`] of the pair's cache (built from the walk's facet
//! and its [`Survey`]). Returns: the walk's facet, bit for bit, or `None` when the certificate
//! does not hold (then the walk runs). Certifies: the walk settles on a facet F whose overlap
//! o_F is below that of every neighbour i (by o_i − o_F) at the relative pose (R₀, t₀) of b in
//! a's frame. At a later pose (R, t), with ρ = ‖R − R₀‖ (Frobenius, which bounds the turn of
//! any vector by ρ times its length) and τ = |t − t₀|, each facet's overlap has changed by at
//! most τ + k ρ, k its rate ([`super::facet_rates`]). So if (k_i + k_F) ρ + 2τ < o_i − o_F for
//! every neighbour, F is still below them, and a walk from F would stop at F at once: the kept
//! facet is the walk's, and its overlap is computed by the walk's own formulas
//! (`PairFrame::face_a_at`, `PairFrame::face_b_at`, `facet::edge_pair`) from the kept vectors,
//! bit for bit the walk's. Kept as one margin m = min_i (o_i − o_F) and one rate
//! K = max_i k_i + k_F, the test is K ρ + 2τ < m. It also requires ρ below [`MAX_TURN`] and τ
//! below [`MAX_SHIFT`] R_b (the rates use these caps), ρ below the turn at which an edge-pair
//! test among F's neighbours that is not a facet could become one (but for the watched ones,
//! below; a neighbour that is a facet and ceases to be one is a candidate fewer for the walk,
//! and an edge pair F's own evaluation runs its test again, finding no facet), and ρ below the
//! sine of the angle of each edge pair among F and its neighbours that is a facet (so their
//! axes turn continuously). For a face F, the other body's support vertex must still be the
//! one the walk's climb from it stops at (its overlap, its rate and its neighbours are those
//! of that vertex): it is watched (below). When the j neighbours of least overlap (the
//! rivals, j ≤ [`RIVALS`]) are too close for the test, the margin m_j to the next one is
//! tested instead, and the rivals are evaluated from the vectors kept for them
//! ([`KeptFacet::facet`]): an edge pair by the walk's formula, a face with its support vertex
//! kept from the survey, which gives at most the walk's overlap of that face (the walk's
//! support is the other body's maximum along the axis; to rounding, allowed for by
//! [`ROUNDING`]), whether or not it is still the support. The facet is the walk's if none has
//! less overlap than the facet's plus [`ROUNDING`]. Two faces resting flat on each other are
//! such a cluster of near-tied facets: the face of a, the face of b and the pairs of their
//! edges; their rivals' support vertices are near-tied too, and a bound on their turn ran out
//! within a few steps (28 walks per step on the impact benchmark).
//!
//! In such a cluster the edge pairs of the two faces that are not facets are near the turn at
//! which they become one (their Gauss arcs meet near the faces' normals), and the support
//! vertex of a face facet is near-tied with the other vertices of the face resting on it: their
//! least turn ran out within a few dozen steps, each a walk that found the same facet (on the
//! impact benchmark 127 walks per step, 4 of them to another facet). So they are watched
//! instead: the [`WATCHED`] edge pairs of least turn by their edges' indices, and the support
//! vertex, with a pose (first the survey's) and the least turn at it of their tests and of the
//! support's neighbourhood ([`super::shape::ContactShape::support_turn`]); when b has turned by
//! that much from it, the tests and the climb are run again at the new pose from the shapes
//! (the walk's own test and comparisons), and if no watched pair is a facet and the climb
//! stays the new pose and turn are kept, else the walk runs. A few reads of edge records and
//! vertices, against the walk's rounds of face and edge evaluations and a new survey.
//!
//! This certificate is this project's own (kept-face margins as in `kept_scans::AlignedFace`,
//! applied to the separating-axis facets of Gregorius's walk).
use super::facet::{edge_pair, edge_test, Edge, Facet, Feature, PairFrame};
use super::facet_rates::{edge_rate, face_a_rate, face_b_rate, MAX_SHIFT, MAX_TURN};
use super::feature_walk::{Survey, RIVALS, WATCHED};
use crate::math::{Mat3, Vec3};

/// What a facet's overlap is computed from, in each body's frame.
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
    /// m_j: the (j+1)-th least neighbour overlap minus the facet's (m; m_0 ≤ 0: nothing
    /// certified). With the j nearest neighbours evaluated, m_j certifies the others.
    margins: [f64; RIVALS + 1],
    /// The nearest neighbours (the rivals), kept as the facet is.
    rivals: [Kept; RIVALS],
    /// K: the largest neighbour rate plus the facet's (m).
    rate: f64,
    /// Largest ‖ΔR‖ certified.
    turn: f64,
    /// Largest |Δt| certified (m).
    shift: f64,
    /// The watched neighbour edge pairs (a's edge, b's edge; module doc), `None` where there
    /// are fewer.
    watched: [Option<(u32, u32)>; WATCHED],
    /// The relative rotation of b in a's frame at which their tests were last run.
    watch_rotation: Mat3,
    /// The least turn from `watch_rotation` at which one of their tests may change its outcome.
    watch_turn: f64,
}

impl Default for KeptFacet {
    /// Nothing kept: never reused.
    fn default() -> Self {
        KeptFacet { kept: Kept::Nothing, rotation: Mat3::IDENTITY, translation: Vec3::ZERO, margins: [-1.0; RIVALS + 1], rivals: [Kept::Nothing; RIVALS], rate: 0.0, turn: 0.0, shift: 0.0, watched: [None; WATCHED], watch_rotation: Mat3::IDENTITY, watch_turn: 0.0 }
    }
}

/// Slack for rounding in the margin test (m).
const ROUNDING: f64 = 1e-12;

impl KeptFacet {
    /// Keep `facet`, where a walk in `frame` settled with `survey` of its neighbours.
    pub fn new(frame: &PairFrame, facet: &Facet, survey: &Survey) -> KeptFacet {
        let (_, b) = frame.shapes();
        let (rotation, translation) = frame.pose();
        let radius_b = b.bounding_radius;
        let kept = Kept::of(frame, facet.feature, facet.support);
        // The facet's own rate and largest turn (an edge pair's evaluation runs its test again:
        // only its sine bounds the turn; a face's support vertex is watched).
        let (rate, turn) = match kept {
            Kept::Nothing => (0.0, 0.0),
            Kept::FaceA { .. } => (face_a_rate(radius_b), f64::INFINITY),
            Kept::FaceB { point, .. } => (face_b_rate((point - translation).length(), radius_b), f64::INFINITY),
            Kept::Edges { a: edge_a, b: edge_b, .. } => {
                let test = edge_test(&edge_a, &frame.placed(edge_b));
                (edge_rate(radius_b, test.spread, test.sine), test.sine)
            }
        };
        let rivals: [Kept; RIVALS] = std::array::from_fn(|j| Kept::of(frame, survey.nearest[j].1, survey.nearest[j].2));
        KeptFacet {
            kept,
            rotation,
            translation,
            margins: survey.nearest.map(|(overlap, ..)| (overlap - facet.overlap).min(f64::MAX)),
            rivals,
            rate: survey.rate + rate,
            turn: survey.turn.min(turn).min(MAX_TURN),
            shift: MAX_SHIFT * radius_b,
            watched: survey.watched.map(|(turn, ea, eb)| turn.is_finite().then_some((ea, eb))),
            watch_rotation: rotation,
            watch_turn: survey.watched[0].0.min(kept.support_turn(frame)),
        }
    }

    /// The facet at the pose of `frame` if the certificate holds (the walk's facet, overlap and
    /// support, computed by the walk's formulas), `None` otherwise. When the margin to the
    /// nearest neighbours no longer certifies them, but the margin to the next one still
    /// certifies the others, those rivals are evaluated from their kept vectors: the facet is
    /// the walk's if none has less overlap than its own plus [`ROUNDING`] (the walk moves only
    /// to a neighbour of less overlap; a face rival's kept support gives at most the walk's
    /// overlap of it, module doc; an edge-pair rival that is no longer a facet is not one of its
    /// candidates), and if the watched edge pairs are still no facets and a face's support is
    /// still the walk's (module doc; their pose and turn are kept anew when they are tested
    /// again).
    pub fn facet(&mut self, frame: &PairFrame) -> Option<Facet> {
        let rivals = self.certified(frame)?;
        let facet = self.kept.at(frame)?;
        let overtaken = self.rivals[..rivals].iter().any(|rival| rival.at(frame).is_some_and(|r| r.overlap < facet.overlap + ROUNDING));
        (!overtaken && self.watch(frame)).then_some(facet)
    }

    /// Whether no watched edge pair is a facet and a face's kept support vertex is still the
    /// walk's at the pose of `frame`: certain while b has turned less than `watch_turn` from
    /// `watch_rotation`, else the pairs' tests and the support's climb are run again from the
    /// shapes, and if they hold this pose and their least turn are kept.
    fn watch(&mut self, frame: &PairFrame) -> bool {
        let (rotation, _) = frame.pose();
        if frobenius(rotation - self.watch_rotation) < self.watch_turn {
            return true;
        }
        let Some(mut turn) = self.kept.supported(frame) else {
            return false;
        };
        for &(ea, eb) in self.watched.iter().flatten() {
            let test = edge_test(&frame.edge_a(ea), &frame.edge_b(eb));
            if test.facet.is_some() {
                return false;
            }
            turn = turn.min(test.turn);
        }
        (self.watch_rotation, self.watch_turn) = (rotation, turn);
        true
    }

    /// How many rivals must be evaluated for the margin to the next neighbour to certify the
    /// kept facet at the pose of `frame` (the fewest that do), if any number does.
    fn certified(&self, frame: &PairFrame) -> Option<usize> {
        let (rotation, translation) = frame.pose();
        let turned = frobenius(rotation - self.rotation);
        let shift = (translation - self.translation).length();
        if !(turned < self.turn && shift < self.shift) {
            return None;
        }
        let change = self.rate * turned + 2.0 * shift + ROUNDING;
        (0..=RIVALS).find(|&j| change < self.margins[j])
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

impl Kept {
    /// What facet `feature` (with the other body's support vertex `support` for a face) is
    /// computed from, read from the shapes of `frame`.
    fn of(frame: &PairFrame, feature: Feature, support: u32) -> Kept {
        let (a, b) = frame.shapes();
        let end = |shape: &super::shape::ContactShape, e: u32| shape.vertices[shape.edges[e as usize].ends[1] as usize];
        match feature {
            Feature::Unknown => Kept::Nothing,
            Feature::FaceA(f) => Kept::FaceA { face: f, normal: a.face_normals[f as usize], offset: a.face_offsets[f as usize], support, point: b.vertices[support as usize] },
            Feature::FaceB(g) => Kept::FaceB { face: g, normal: b.face_normals[g as usize], offset: b.face_offsets[g as usize], support, point: a.vertices[support as usize] },
            Feature::Edges(ea, eb) => Kept::Edges { a: Edge::of(&a.edges[ea as usize], ea), b: Edge::of(&b.edges[eb as usize], eb), end_a: end(a, ea), end_b: end(b, eb) },
        }
    }

    /// The largest ‖ΔR‖ from the pose of `frame` for which a face's kept support vertex stays
    /// the other body's support against it ([`super::shape::ContactShape::support_turn`]); ∞
    /// for an edge pair, which is computed from its two edges alone.
    fn support_turn(&self, frame: &PairFrame) -> f64 {
        let (a, b) = frame.shapes();
        let (rotation, _) = frame.pose();
        match *self {
            Kept::Nothing => 0.0,
            Kept::FaceA { normal, support, .. } => b.support_turn(support as usize, rotation.transpose() * -normal),
            Kept::FaceB { normal, support, .. } => a.support_turn(support as usize, -(rotation * normal)),
            Kept::Edges { .. } => f64::INFINITY,
        }
    }

    /// For a face, whether its kept support vertex is, at the pose of `frame`, the vertex the
    /// walk's evaluation of the face climbs to from it (`PairFrame::face_a`, `PairFrame::face_b`:
    /// the same direction, the same comparisons): then `Some` of the turn from this pose below
    /// which it stays so ([`Self::support_turn`]); `Some(∞)` for an edge pair.
    fn supported(&self, frame: &PairFrame) -> Option<f64> {
        let (shape, d, v) = match *self {
            Kept::Nothing => return None,
            Kept::Edges { .. } => return Some(f64::INFINITY),
            Kept::FaceA { normal, support, .. } => (frame.b, frame.rt * -normal, support as usize),
            Kept::FaceB { normal, support, .. } => (frame.a, -(frame.r * normal), support as usize),
        };
        (shape.support_from(d, v).0 == v).then(|| shape.support_turn(v, d))
    }

    /// The facet computed from the kept vectors at the pose of `frame` (by the walk's formulas).
    fn at(&self, frame: &PairFrame) -> Option<Facet> {
        match *self {
            Kept::Nothing => None,
            Kept::FaceA { face, normal, offset, support, point } => Some(frame.face_a_at(face, normal, offset, support, point)),
            Kept::FaceB { face, normal, offset, support, point } => Some(frame.face_b_at(face, normal, offset, support, point)),
            Kept::Edges { a, b, .. } => edge_pair(&a, &frame.placed(b)),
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
    use crate::contact::facet::brute_force;
    use crate::contact::facet_rates::face_b_rate_at;
    use crate::contact::shape::ContactShape;
    use crate::geometry::{random_rock, RockParams};
    use crate::math::Rot3;

    fn rock(seed: u64) -> ContactShape {
        ContactShape::new(&random_rock(0.2, seed, &RockParams::default()).unwrap()).unwrap()
    }

    /// What tracking a pair's facet from step to step saw.
    #[derive(Default)]
    struct Tracked {
        /// Steps served by the kept facet, by how many rivals were evaluated (0, 1, more).
        reused: [usize; 3],
        /// Steps where a rival overtook the kept facet while it was certified beside it, in
        /// the facet as kept and in its copy with an inert first rival ([`inert_first_rival`]).
        overtaken: usize,
        overtaken_later: usize,
        /// Steps where the walk's facet changed.
        changes: usize,
        /// Steps served by the kept facet after the watched edge pairs' tests were run again.
        rewatched: usize,
    }

    /// `kept` with a rival that is no facet (`Kept::Nothing`, never a candidate) put first
    /// among its rivals, the rivals and margins moved one place on (the last dropped): a valid
    /// certificate in which every rival that can overtake the facet comes after the first.
    fn inert_first_rival(kept: &KeptFacet) -> KeptFacet {
        let mut rivals = [Kept::Nothing; RIVALS];
        rivals[1..].copy_from_slice(&kept.rivals[..RIVALS - 1]);
        let mut margins = [0.0; RIVALS + 1];
        margins[1..].copy_from_slice(&kept.margins[..RIVALS]);
        KeptFacet { rivals, margins, ..*kept }
    }

    /// Whether `kept`, at the pose of `frame`, is certified beside rivals of which one overtakes
    /// it, and that rival's place.
    fn overtaking_rival(kept: &KeptFacet, frame: &PairFrame) -> Option<usize> {
        let (rivals, facet) = (kept.certified(frame)?, kept.kept.at(frame)?);
        kept.rivals[..rivals].iter().position(|rival| rival.at(frame).is_some_and(|r| r.overlap < facet.overlap + ROUNDING))
    }

    /// b at `pose(step)` relative to a (rotation, translation), for `steps` steps from a walk
    /// along `dir`; at every step the kept facet, and its copy with an inert first rival,
    /// when certified, must be bit for bit the walk's; the facet is kept anew when it is not.
    fn track_poses(a: &ContactShape, b: &ContactShape, pose: impl Fn(usize) -> (Mat3, Vec3), dir: Vec3, steps: usize) -> Tracked {
        let (r, t) = pose(0);
        let (first, _) = PairFrame::new(a, b, r, t).walk(Feature::Unknown, None, dir).unwrap();
        let (mut feature, mut support, mut axis) = (first.feature, first.support, first.axis);
        let (mut kept, mut seen) = (KeptFacet::default(), Tracked::default());
        let mut inert = inert_first_rival(&kept);
        for step in 1..=steps {
            let (r, t) = pose(step);
            let frame = PairFrame::new(a, b, r, t);
            let (walked, survey) = frame.walk(feature, Some(support), axis).expect("settles");
            let same = |k: Facet| {
                assert_eq!((k.feature, k.support), (walked.feature, walked.support), "step {step}");
                assert_eq!((k.overlap.to_bits(), k.axis.to_array().map(f64::to_bits)), (walked.overlap.to_bits(), walked.axis.to_array().map(f64::to_bits)), "step {step}");
            };
            if let Some(k) = inert.facet(&frame) {
                same(k);
            }
            seen.overtaken_later += usize::from(overtaking_rival(&inert, &frame).is_some());
            let watched_at = kept.watch_rotation;
            match kept.facet(&frame) {
                Some(k) => {
                    same(k);
                    seen.rewatched += usize::from(kept.watch_rotation != watched_at);
                    assert_eq!(kept.witness_mid(&frame, &k), frame.witness_mid(&walked), "step {step}");
                    seen.reused[kept.certified(&frame).expect("certified").min(2)] += 1;
                }
                None => {
                    seen.overtaken += usize::from(overtaking_rival(&kept, &frame).is_some());
                    kept = KeptFacet::new(&frame, &walked, &survey);
                    inert = inert_first_rival(&kept);
                }
            }
            seen.changes += usize::from(walked.feature != feature);
            (feature, support, axis) = (walked.feature, walked.support, walked.axis);
        }
        seen
    }

    /// b slides and rolls slowly over a (`shift` m and `turn` rad per step, the overlap
    /// oscillating around 0.2 mm), see [`track_poses`].
    fn track(seed: u64, shift: f64, turn: f64, steps: usize) -> Tracked {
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
        track_poses(&a, &b, pose, dir, steps)
    }

    /// The centre of face `f` of `shape` (mean of its vertices).
    fn face_centre(shape: &ContactShape, f: usize) -> Vec3 {
        shape.face(f).iter().map(|&v| shape.vertices[v]).fold(Vec3::ZERO, |s, p| s + p) / shape.face(f).len() as f64
    }

    #[test]
    fn a_face_resting_flat_on_a_face_is_kept_beside_its_near_tied_rivals() {
        // Face 0 of b lies flat on face 0 of a, 0.2 mm deep, rocking by up to 1e-3 rad about
        // two axes and creeping sideways: the face of a, the face of b and the pairs of their
        // edges are nearly tied and take turns as the facet of least overlap.
        let mut seen = Tracked::default();
        for seed in [5, 15, 25, 35] {
            let (a, b) = (rock(seed), rock(seed + 1));
            let (n, c) = (a.face_normals[0], face_centre(&a, 0));
            let facing = Rot3::from_rotation_arc(b.face_normals[0], -n);
            let u = n.any_orthonormal_vector();
            let w = n.cross(u);
            let cb = face_centre(&b, 0);
            let pose = |step: usize| {
                let s = step as f64;
                let tilt = Rot3::from_axis_angle(u, 1e-3 * (0.01 * s).sin()) * Rot3::from_axis_angle(w, 1e-3 * (0.007 * s).cos());
                let r = tilt * facing;
                let depth = 2e-4 + 5e-5 * (0.01 * s).sin();
                (Mat3::from_quat(r), c - n * depth + u * (1e-7 * s) - r * cb)
            };
            let t = track_poses(&a, &b, pose, n, 6000);
            seen.reused.iter_mut().zip(t.reused).for_each(|(x, y)| *x += y);
            (seen.changes, seen.rewatched) = (seen.changes + t.changes, seen.rewatched + t.rewatched);
        }
        let [alone, one, more] = seen.reused;
        println!("flat faces: of 24000 steps {alone} kept alone, {one} beside one rival, {more} beside more, {} after the watched edge pairs were tested again; {} facet changes", seen.rewatched, seen.changes);
        assert!(seen.rewatched > 100, "the watched edge pairs were tested again in only {} steps kept", seen.rewatched);
        assert!(seen.changes >= 20, "only {} facet changes: the rocking does not test the rivals", seen.changes);
        assert!(more > 5000, "only {more} steps were kept beside more than one rival");
    }

    #[test]
    fn each_rate_bounds_the_overlap_change_of_its_facets() {
        // Every face of a, every face of b and every edge pair that is a facet, at a random
        // pose and at that pose turned by ρ < MAX_TURN and shifted by τ < MAX_SHIFT R_b: each
        // overlap changes by at most τ + k ρ, and (so that the bounds are not vacuous) by more
        // than a fifth of it for some facet of each kind.
        let mut worst = [0.0f64; 3];
        let mut counts = [0usize; 3];
        for k in 0..12u64 {
            let (a, b) = (rock(70 + k), rock(90 + k));
            let x = k as f64;
            let q0 = Rot3::from_rotation_z(0.9 * x) * Rot3::from_rotation_x(0.4 * x + 0.2);
            let t0 = Rot3::from_rotation_y(1.3 * x) * Rot3::from_rotation_z(0.6 * x) * Vec3::new(0.16, 0.0, 0.0);
            let spin = Rot3::from_axis_angle(Vec3::new(x.sin(), x.cos(), 0.5).normalize(), 2.0 * (0.9 * MAX_TURN / (2.0 * 2f64.sqrt())).asin() * (0.3 + 0.7 * ((3.0 * x).sin()).abs()));
            let (r0, r1) = (Mat3::from_quat(q0), Mat3::from_quat(spin * q0));
            let t1 = t0 + Vec3::new((2.0 * x).cos(), (5.0 * x).sin(), 0.3).normalize() * (0.9 * MAX_SHIFT * b.bounding_radius * ((7.0 * x).cos()).abs());
            let (before, after) = (PairFrame::new(&a, &b, r0, t0), PairFrame::new(&a, &b, r1, t1));
            let (rho, tau) = (frobenius(r1 - r0), (t1 - t0).length());
            let mut check = |kind: usize, feature: Feature, rate: &dyn Fn(&Facet) -> f64| {
                let (Some(f0), Some(f1)) = (before.evaluate(feature, None), after.evaluate(feature, None)) else { return };
                let ratio = (f1.overlap - f0.overlap).abs() / (tau + rate(&f0) * rho);
                assert!(ratio <= 1.0, "{feature:?} of pair {k}: changed by {} > bound {}", (f1.overlap - f0.overlap).abs(), tau + rate(&f0) * rho);
                worst[kind] = worst[kind].max(ratio);
                counts[kind] += 1;
            };
            let rb = b.bounding_radius;
            for f in 0..a.face_normals.len() as u32 {
                check(0, Feature::FaceA(f), &|_| face_a_rate(rb));
            }
            for g in 0..b.face_normals.len() as u32 {
                check(1, Feature::FaceB(g), &|f: &Facet| face_b_rate_at(&a, f.support as usize, f.axis, t0, rb));
            }
            for ea in 0..a.edges.len() as u32 {
                for eb in 0..b.edges.len() as u32 {
                    let test = edge_test(&Edge::of(&a.edges[ea as usize], ea), &before.placed(Edge::of(&b.edges[eb as usize], eb)));
                    if test.facet.is_some() && test.turn > rho && test.sine > rho {
                        check(2, Feature::Edges(ea, eb), &|_| edge_rate(rb, test.spread, test.sine));
                    }
                }
            }
        }
        assert!(counts.iter().all(|&c| c > 100), "facets checked: {counts:?}");
        assert!(worst.iter().all(|&w| w > 0.2), "largest change over bound per kind: {worst:?}");
    }

    #[test]
    fn a_kept_facet_is_the_walks_own_while_certified() {
        let (mut reused, mut changes, mut overtaken, mut overtaken_later) = ([0; 3], 0, 0, 0);
        for seed in [31, 41, 51, 61] {
            // Slow (a resting contact) and faster motion (a rolling one).
            for (shift, turn) in [(2e-7, 2e-6), (3e-6, 3e-5), (1e-6, 3e-4)] {
                let t = track(seed, shift, turn, 4000);
                reused.iter_mut().zip(t.reused).for_each(|(x, y)| *x += y);
                (changes, overtaken, overtaken_later) = (changes + t.changes, overtaken + t.overtaken, overtaken_later + t.overtaken_later);
            }
        }
        let [alone, one, more] = reused;
        println!("kept facets: of 48000 steps {alone} kept alone, {one} beside one rival, {more} beside more; a rival overtook the certified facet in {overtaken} (after an inert first rival: {overtaken_later}); {changes} feature changes");
        assert!(one > 500 && more > 500, "kept beside one rival in {one} steps, beside more in {more}: both must be tested");
        assert!(overtaken > 0 && overtaken_later > 0, "a rival overtook a certified facet in {overtaken} steps ({overtaken_later} after an inert first one): the rivals' evaluation is not tested");
        assert!(changes >= 20, "only {changes} feature changes: the motion does not test the certificate");
        assert!(alone + one + more > 12000, "only {} of 48000 steps reused the kept facet", alone + one + more);
    }
}
