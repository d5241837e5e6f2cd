//! A shape's scans kept from step to step with what certifies them: the most aligned face
//! ([`AlignedFace`], for the contact point's reference and incident faces) and the support
//! vertex ([`KeptSupport`], for the cached separating axis), so that while a pair barely turns
//! the scans of every face or vertex (a few cache misses each on a bed of thousands of shapes)
//! are not needed. Each query returns the scan's own answer, bit for bit.
use super::shape::ContactShape;
use crate::math::Vec3;

/// The face of a shape most aligned with a direction, kept from step to step with what
/// certifies it: each face's alignment n·d changes by at most |Δd| when d changes (unit
/// normals), so while 2|d − d_scan| is below the margin between the best and the third-best
/// alignment at the scan, the best face is one of the two best at the scan, and comparing
/// those two replaces the scan of every face (a few cache misses each on a bed of thousands of
/// shapes). Two are kept, not one: a contact normal near an edge of the shape has two faces
/// nearly tied, whose margin alone ran out within a step or two (on the impact benchmark 250
/// scans per step with the best face kept alone, 7 with the best two).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlignedFace {
    /// The best and the second best face at the scan.
    faces: [u32; 2],
    /// Their normals (so that kept faces are not read from the shape).
    normals: [Vec3; 2],
    direction: Vec3,
    margin: f64,
}

impl Default for AlignedFace {
    /// Nothing kept: the next query scans.
    fn default() -> Self {
        AlignedFace { faces: [0; 2], normals: [Vec3::ZERO; 2], direction: Vec3::ZERO, margin: -1.0 }
    }
}

/// A shape's support vertex along a direction, kept from step to step with what certifies it
/// ([`ContactShape::support_turn`]): while the direction (body frame) has turned less than
/// `turn` since, the vertex is still the support, and its point is kept so that the support
/// value is computed without reading the shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeptSupport {
    point: Vec3,
    direction: Vec3,
    turn: f64,
}

impl Default for KeptSupport {
    /// Nothing kept: the next query scans.
    fn default() -> Self {
        KeptSupport { point: Vec3::ZERO, direction: Vec3::ZERO, turn: -1.0 }
    }
}

impl ContactShape {
    /// [`Self::most_aligned_face`] of a unit direction `d`, the same face and alignment, taken
    /// from `kept` while that certifies it (see [`AlignedFace`]; the two kept faces' alignments
    /// are computed as the scan computes them, and of equal ones the lower index wins, as in
    /// the scan) and scanned and kept otherwise.
    pub fn most_aligned_face_kept(&self, d: Vec3, kept: &mut AlignedFace) -> (usize, f64) {
        if 2.0 * (d - kept.direction).length() + 1e-12 < kept.margin {
            let ([f, g], [a, b]) = (kept.faces, kept.normals.map(|n| n.dot(d)));
            return if b > a || b == a && g < f { (g as usize, b) } else { (f as usize, a) };
        }
        let top = self.most_aligned_faces(d);
        let ((f, best), (g, _)) = (top.first, top.second);
        *kept = AlignedFace { faces: [f as u32, g as u32], normals: [self.face_normals[f], self.face_normals[g]], direction: d, margin: best - top.third };
        (f, best)
    }
}

impl ContactShape {
    /// [`Self::support`] of `d`, the same value, computed from `kept` while that certifies it
    /// (see [`KeptSupport`]), scanned and kept otherwise.
    pub fn support_kept(&self, d: Vec3, kept: &mut KeptSupport) -> f64 {
        if (d - kept.direction).length() < kept.turn {
            return kept.point.dot(d);
        }
        let (v, h) = self.support_vertex(d);
        *kept = KeptSupport { point: self.vertices[v], direction: d, turn: self.support_turn(v, d) };
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::shape::uniform;

    #[test]
    fn a_kept_support_gives_the_scans_value() {
        // A direction drifting by small random turns: the kept support's value is the scan's,
        // bit for bit, whether it was kept or scanned anew.
        let shape = ContactShape::new(&crate::geometry::random_rock(0.2, 5, &crate::geometry::RockParams::default()).unwrap()).unwrap();
        let mut next = uniform(11);
        let (mut d, mut kept, mut reused) = (Vec3::new(0.3, -0.2, 0.9).normalize(), KeptSupport::default(), 0);
        for _ in 0..20000 {
            d = (d + Vec3::new(next(), next(), next()) * 2e-2).normalize();
            let before = kept;
            assert_eq!(shape.support_kept(d, &mut kept).to_bits(), shape.support(d).to_bits());
            reused += usize::from(kept == before);
        }
        assert!(reused > 10000 && reused < 20000, "{reused} of 20000 queries reused the kept support: both ways must be tested");
    }

    #[test]
    fn a_kept_pair_of_faces_gives_the_scans_face_across_their_edge() {
        // A direction rocking across each edge of a rock, between the normals of its two faces:
        // the kept answer is the scan's at every step, and it is the runner-up kept at the
        // last scan in many of them.
        let shape = ContactShape::new(&crate::geometry::random_rock(0.2, 4, &crate::geometry::RockParams::default()).unwrap()).unwrap();
        let (mut runner_up, mut scans, mut queries) = (0, 0, 0);
        for edge in &shape.edges {
            let [n0, n1] = edge.normals;
            let mut kept = AlignedFace::default();
            for step in 0..40 {
                let d = (n0 + n1 + (n1 - n0) * (0.02 * (0.3 * step as f64).sin())).normalize();
                let before = kept;
                let got = shape.most_aligned_face_kept(d, &mut kept);
                let scan = shape.most_aligned_face(d);
                assert_eq!((got.0, got.1.to_bits()), (scan.0, scan.1.to_bits()), "direction {d:?}");
                queries += 1;
                if kept == before {
                    runner_up += usize::from(got.0 == before.faces[1] as usize);
                } else {
                    scans += 1;
                }
            }
        }
        assert!(runner_up > queries / 10 && scans < queries / 4, "of {queries} queries {runner_up} gave the kept runner-up, {scans} scanned");
    }
}
