//! Stage 4 of a polyhedron pair: GJK, and EPA when they overlap (parry3d-f64), warm-started
//! from the cached axis. Reads: the two shapes in a's frame and a start direction. Returns:
//! the closest points (apart) or the EPA witness points and normal (overlapping: the
//! penetration depth δ, continuous as bodies move and rotate, and its direction n, a -> b).
//! Certifies: nothing but parry's tolerance; the dispatcher starts a feature walk from EPA's
//! normal and takes the walk's facet when it agrees with EPA's depth to [`EPA_AGREEMENT`].
use super::shape::ContactShape;
use crate::math::{Pose3, Vec3};
use parry3d_f64::query::epa::EPA;
use parry3d_f64::query::gjk::{self, CsoPoint, GJKResult, VoronoiSimplex};
use std::cell::RefCell;

thread_local! {
    /// One EPA per thread, reused: its polytope buffers are allocated once, not per contact.
    static EPA_BUFFERS: RefCell<EPA> = RefCell::new(EPA::new());
}

/// parry's `contact_support_map_support_map_with_params` with the EPA of this thread: GJK from
/// `dir` (b in a's frame, `pos12`), EPA if the shapes overlap.
pub fn gjk_epa(pos12: &Pose3, a: &ContactShape, b: &ContactShape, simplex: &mut VoronoiSimplex, dir: Vec3) -> GJKResult {
    simplex.reset(CsoPoint::from_shapes(pos12, a, b, dir));
    let result = gjk::closest_points(pos12, a, b, 0.0, true, simplex);
    if result != GJKResult::Intersection {
        return result;
    }
    match EPA_BUFFERS.with_borrow_mut(|epa| epa.closest_points(pos12, a, b, simplex)) {
        Some((p1, p2, n)) => GJKResult::ClosestPoints(p1, p2, n),
        None => GJKResult::NoIntersection(Vec3::X),
    }
}

/// Largest difference between EPA's depth and the walk's for the walk's facet to be taken as
/// the contact's (m): parry's EPA stops within about 1e-10 of the depth of rocks of 0.2 m.
pub const EPA_AGREEMENT: f64 = 1e-9;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::facet::{brute_force, PairFrame};
    use crate::math::{Mat3, Rot3};

    fn rock(seed: u64) -> ContactShape {
        ContactShape::new(&crate::geometry::random_rock(0.2, seed, &crate::geometry::RockParams::default()).unwrap()).unwrap()
    }

    /// EPA's depth of a at the origin and b at (`q`, `t`), a's frame = world.
    fn epa_depth(a: &ContactShape, b: &ContactShape, q: Rot3, t: Vec3) -> Option<f64> {
        let pos12 = Pose3::from_parts(t, q);
        match gjk_epa(&pos12, a, b, &mut VoronoiSimplex::new(), t.normalize()) {
            GJKResult::ClosestPoints(p1, p2, n) => Some(-(p2 - p1).dot(n)),
            _ => None,
        }
    }

    #[test]
    fn the_separating_axis_depth_over_all_facets_is_epas_depth() {
        // An independent check of the facets (above all the edge-pair test) of the walk.
        let mut compared = 0;
        for k in 0..40u64 {
            let (a, b) = (rock(100 + k), rock(200 + k));
            let q = Rot3::from_rotation_z(k as f64 * 0.9) * Rot3::from_rotation_x(k as f64 * 0.4);
            let t = Rot3::from_rotation_y(k as f64 * 1.3) * Rot3::from_rotation_z(k as f64 * 0.6) * Vec3::new(0.17, 0.0, 0.0);
            let sat = brute_force(&PairFrame::new(&a, &b, Mat3::from_quat(q), t));
            if let Some(epa) = epa_depth(&a, &b, q, t).filter(|&d| d > 0.0) {
                assert!((sat - epa).abs() < EPA_AGREEMENT, "pair {k}: SAT {sat}, EPA {epa}");
                compared += 1;
            }
        }
        assert!(compared >= 20, "only {compared} pairs overlapped");
    }
}
