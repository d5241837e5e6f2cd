//! A shape's scans kept from step to step with what certifies them: the most aligned face
//! ([`AlignedFace`], for the contact point's reference and incident faces) and the support
//! vertex ([`KeptSupport`], for the cached separating axis), so that while a pair barely turns
//! the scans of every face or vertex (a few cache misses each on a bed of thousands of shapes)
//! are not needed. Each query returns the scan's own answer, bit for bit.
use super::shape::ContactShape;
use crate::math::Vec3;

/// The face of a shape most aligned with a direction, kept from step to step with what
/// certifies it: each face's alignment n·d changes by at most |Δd| when d changes (unit
/// normals), so while 2|d − d_scan| is below the margin between the best and the second-best
/// alignment at the scan, the best face is the same and the scan of every face (a few cache
/// misses each on a bed of thousands of shapes) is not needed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlignedFace {
    face: u32,
    /// Its normal (so that a kept face is not read from the shape).
    normal: Vec3,
    direction: Vec3,
    margin: f64,
}

impl Default for AlignedFace {
    /// Nothing kept: the next query scans.
    fn default() -> Self {
        AlignedFace { face: 0, normal: Vec3::ZERO, direction: Vec3::ZERO, margin: -1.0 }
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
    /// from `kept` while that certifies it (see [`AlignedFace`]; the alignment is recomputed as
    /// the scan computes it) and scanned and kept otherwise.
    pub fn most_aligned_face_kept(&self, d: Vec3, kept: &mut AlignedFace) -> (usize, f64) {
        if 2.0 * (d - kept.direction).length() + 1e-12 < kept.margin {
            return (kept.face as usize, kept.normal.dot(d));
        }
        let (f, best, second) = self.most_aligned_face_and_runner_up(d);
        *kept = AlignedFace { face: f as u32, normal: self.face_normals[f], direction: d, margin: best - second };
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
}
