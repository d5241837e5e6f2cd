//! The narrow phase of a convex polyhedron pair: one dispatcher, [`polyhedron_contact`], that
//! tries the stages in order, each in a module of its own, each handing on to the next when it
//! cannot certify its answer. Every stage returns the δ and n that GJK/EPA would, to its
//! tolerance; what the pair keeps between steps is its [`PairCache`].
//!
//! 1. Kept facet ([`super::kept_facet`]): a pair with a facet from the previous step
//!    (touching, or apart since) re-evaluates it from the vectors kept in its cache while a
//!    Lipschitz certificate proves that the walk would stop there: the walk's facet, bit for bit.
//! 2. Feature walk ([`super::feature_walk`]): otherwise a descent over the facets of the
//!    Minkowski difference ([`super::facet`]) from that facet gives δ and n exactly, and is kept
//!    for stage 1. For a pair that was apart, a facet of negative overlap proves it still apart
//!    (by −overlap along its axis); one that does not is only a local minimum, and the pair goes
//!    on to 4.
//! 3. Cached separating axis ([`super::separating_axis`]): a pair with no facet whose axis kept
//!    from the previous step still separates the two support intervals is apart, and nothing
//!    else is computed.
//! 4. GJK/EPA ([`super::gjk_epa`], parry3d-f64), warm-started from the cached axis: a new
//!    contact starts its feature walk from the EPA normal; if the walk's facet agrees with EPA's
//!    depth (to `EPA_AGREEMENT`) it is used and kept, otherwise EPA's result, and the next step
//!    runs GJK/EPA again. Bodies GJK finds apart keep the facet a walk from GJK's direction
//!    settles on, if it separates them (then 1 tests them next), else the axis.
//! 5. Contact point ([`super::contact_point`]): the reference and incident faces of the normal,
//!    clipped, their points weighted towards the deepest.
//! 6. Overlap and force ([`super::contact_energy`]): δ at the point, the smooth maximum of
//!    the clipped depths, the intersection's thickness or the contact manifold
//!    ([`super::manifold`]), as the narrow phase's `ContactEnergy` says.
//!
//! The reference face is chosen by alignment, not by argument order, so swapping a and b gives
//! the same overlap and point and the opposite normal.
use super::contact_energy::{volume_contact, ContactEnergy};
use super::contact_geometry::{ContactGeometry, Placed};
use super::contact_point::clipped_centre;
use super::facet::{Facet, Feature, PairFrame};
use super::gjk_epa::{gjk_epa, EPA_AGREEMENT};
use super::kept_facet::KeptFacet;
use super::manifold::manifold_contact;
use super::pair_cache::PairCache;
use super::separating_axis::{gap_along, gap_along_kept};
use crate::math::{Mat3, Pose3, Vec3};
use parry3d_f64::query::gjk::{GJKResult, VoronoiSimplex};

/// b in a's body frame, for the feature walk.
fn pair_frame<'s>(a: &Placed<'s>, b: &Placed<'s>) -> PairFrame<'s> {
    let to_a = a.orientation.inverse();
    PairFrame::new(a.shape, b.shape, Mat3::from_quat(to_a * b.orientation), to_a * (b.position - a.position))
}

/// Contact between a and b: the stages of the module doc in order.
pub fn polyhedron_contact(a: Placed, b: Placed, cache: &mut PairCache, energy: ContactEnergy) -> Option<ContactGeometry> {
    if cache.feature != Feature::Unknown {
        // Stages 1 and 2: the kept facet, else the walk from it.
        let frame = pair_frame(&a, &b);
        // A facet that separates proves the pair apart; one that does not, for a pair that was
        // apart, is only a local minimum: the new contact is found as below.
        let touching = cache.touching;
        let holds = |facet: &Facet| touching || facet.overlap < 0.0;
        if let Some(facet) = cache.kept.facet(&frame) {
            if holds(&facet) {
                return facet_contact(a, b, &frame, facet, None, cache, energy);
            }
        } else if let Some((facet, survey)) = frame.walk(cache.feature, Some(cache.support), a.orientation.inverse() * cache.axis) {
            if holds(&facet) {
                return facet_contact(a, b, &frame, facet, Some(&KeptFacet::new(&frame, &facet, &survey)), cache, energy);
            }
        }
    }
    // Stage 3: the cached separating axis.
    if cache.axis != Vec3::ZERO && !cache.touching && cache.feature == Feature::Unknown {
        let gap = gap_along_kept(a, b, cache.axis, &mut cache.supports);
        if gap > 0.0 {
            cache.clearance = gap;
            return None;
        }
    }
    // Stage 4: GJK/EPA.
    cache.clearance = 0.0;
    cache.touching = false;
    cache.feature = Feature::Unknown;
    let pose_a = Pose3::from_parts(a.position, a.orientation);
    let pose_b = Pose3::from_parts(b.position, b.orientation);
    let pos12 = pose_a.inv_mul(&pose_b);
    let dir = if cache.axis != Vec3::ZERO { a.orientation.inverse() * cache.axis } else { pos12.translation.try_normalize().unwrap_or(Vec3::X) };
    let mut simplex = VoronoiSimplex::new();
    match gjk_epa(&pos12, a.shape, b.shape, &mut simplex, dir) {
        GJKResult::ClosestPoints(p1, p2, n1) => {
            let normal = a.orientation * n1;
            let overlap = -(p2 - p1).dot(n1);
            cache.axis = normal;
            if overlap <= 0.0 {
                cache.clearance = -overlap;
                return None;
            }
            let frame = pair_frame(&a, &b);
            match frame.walk(Feature::Unknown, None, n1) {
                Some((facet, survey)) if (facet.overlap - overlap).abs() <= EPA_AGREEMENT => facet_contact(a, b, &frame, facet, Some(&KeptFacet::new(&frame, &facet, &survey)), cache, energy),
                _ => {
                    cache.touching = true;
                    let point = pose_a * ((p1 + p2) * 0.5);
                    overlap_and_force(a, b, normal, overlap, |_| point, None, cache, energy)
                }
            }
        }
        GJKResult::NoIntersection(dir) => {
            // The facet of least overlap found from GJK's direction, if it separates, is kept:
            // then the pair is tested by its kept facet while it stays near.
            let frame = pair_frame(&a, &b);
            if let Some((facet, survey)) = frame.walk(Feature::Unknown, None, dir).filter(|(facet, _)| facet.overlap < 0.0) {
                return facet_contact(a, b, &frame, facet, Some(&KeptFacet::new(&frame, &facet, &survey)), cache, energy);
            }
            let axis = a.orientation * dir;
            let (gap, flipped) = (gap_along(a, b, axis), gap_along(a, b, -axis));
            (cache.axis, cache.clearance) = if gap >= flipped { (axis, gap.max(0.0)) } else { (-axis, flipped.max(0.0)) };
            None
        }
        _ => None,
    }
}

/// The contact given by a facet of the feature walk (in `frame`, kept as `kept`, or `None`
/// when it is the cache's kept facet: a kept facet is over a kilobyte, not copied per step),
/// and the cache for the next step: apart (clearance −overlap; the facet kept to test the pair
/// next) or touching at this facet.
fn facet_contact(a: Placed, b: Placed, frame: &PairFrame, facet: Facet, kept: Option<&KeptFacet>, cache: &mut PairCache, energy: ContactEnergy) -> Option<ContactGeometry> {
    let normal = a.orientation * facet.axis;
    cache.axis = normal;
    if let Some(kept) = kept {
        cache.kept = *kept;
    }
    if facet.overlap <= 0.0 {
        // Apart by −overlap along the facet's axis, which is kept for the next test.
        (cache.touching, cache.feature, cache.support, cache.clearance) = (false, facet.feature, facet.support, -facet.overlap);
        return None;
    }
    (cache.touching, cache.feature, cache.support, cache.clearance) = (true, facet.feature, facet.support, 0.0);
    let face = match facet.feature {
        Feature::FaceA(f) => Some((true, f as usize)),
        Feature::FaceB(g) => Some((false, g as usize)),
        _ => None,
    };
    overlap_and_force(a, b, normal, facet.overlap, |kept| a.to_world(kept.witness_mid(frame, &facet)), face, cache, energy)
}

/// Stages 5 and 6 of a touching pair: the contact point, the overlap and the force, from the
/// facet's depth `overlap` along `normal` at its witness point (`witness` of the pair's kept
/// facet, computed only if the energy asks for it: `Depth` pushes at the clipped centre
/// whenever there is one) and its face `face` if any.
#[allow(clippy::too_many_arguments)]
fn overlap_and_force(a: Placed, b: Placed, normal: Vec3, overlap: f64, witness: impl FnOnce(&KeptFacet) -> Vec3, face: Option<(bool, usize)>, cache: &mut PairCache, energy: ContactEnergy) -> Option<ContactGeometry> {
    match energy {
        ContactEnergy::Volume => volume_contact(a, b, normal, witness(&cache.kept)),
        ContactEnergy::Manifold => {
            let depth = ContactGeometry { normal, overlap, point: witness(&cache.kept), force_factor: 1.0, couple: Vec3::ZERO, twist_radius: 0.0 };
            Some(manifold_contact(a, b, depth, face, &mut cache.aligned, &mut cache.faces, cache.manifold.get_or_insert_with(Box::default)))
        }
        _ => Some(energy.contact(clipped_centre(a, b, normal, face, &mut cache.aligned, &mut cache.faces), normal, overlap, || witness(&cache.kept))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::shape::{cuboid, ContactShape};
    use crate::math::Rot3;
    use std::f64::consts::FRAC_PI_4;

    fn placed(shape: &ContactShape, position: Vec3, orientation: Rot3) -> Placed<'_> {
        Placed { shape, position, orientation }
    }

    fn both_ways(a: Placed, b: Placed, energy: ContactEnergy) -> (ContactGeometry, ContactGeometry) {
        let ab = polyhedron_contact(a, b, &mut PairCache::default(), energy).expect("touching");
        let ba = polyhedron_contact(b, a, &mut PairCache::default(), energy).expect("touching");
        assert!((ab.overlap - ba.overlap).abs() < 1e-12, "{ab:?} {ba:?}");
        assert!((ab.normal + ba.normal).length() < 1e-9 && (ab.point - ba.point).length() < 1e-9, "{ab:?} {ba:?}");
        (ab, ba)
    }

    /// The overlap and force factor of n points of equal depth `depth` under `energy`: δ and 1
    /// for the depth, n^(1/p) δ and n^(1/p) for the smooth overlap.
    fn of_points(energy: ContactEnergy, n: f64, depth: f64) -> (f64, f64) {
        let factor = if energy == ContactEnergy::Smooth { n.powf(1.0 / crate::contact::smooth_max::SMOOTH_MAX_EXPONENT as f64) } else { 1.0 };
        (depth * factor, factor)
    }

    #[test]
    fn face_on_face_pushes_at_the_overlap_centre() {
        let big = ContactShape::new(&cuboid(2.0, 2.0, 1.0)).unwrap();
        let small = ContactShape::new(&cuboid(0.5, 0.5, 0.5)).unwrap();
        let a = placed(&big, Vec3::ZERO, Rot3::IDENTITY);
        let b = placed(&small, Vec3::new(0.3, -0.4, 0.5 + 0.25 - 1e-3), Rot3::from_rotation_z(0.3));
        for energy in [ContactEnergy::Depth, ContactEnergy::Smooth] {
            let (g, _) = both_ways(a, b, energy);
            let (overlap, factor) = of_points(energy, 4.0, 1e-3);
            assert!((g.overlap - overlap).abs() < 1e-9 && (g.force_factor - factor).abs() < 1e-9 && (g.normal - Vec3::Z).length() < 1e-9, "{energy:?}: {g:?}");
            assert!((g.point - Vec3::new(0.3, -0.4, 0.5 - 5e-4)).length() < 1e-9, "{energy:?}: {g:?}");
        }
    }

    #[test]
    fn edge_and_vertex_on_a_face() {
        let big = ContactShape::new(&cuboid(2.0, 2.0, 1.0)).unwrap();
        let cube = ContactShape::new(&cuboid(0.5, 0.5, 0.5)).unwrap();
        let a = placed(&big, Vec3::ZERO, Rot3::IDENTITY);
        let h = 0.25 * 2f64.sqrt();
        let edge = placed(&cube, Vec3::new(0.1, 0.2, 0.5 + h - 2e-3), Rot3::from_rotation_x(FRAC_PI_4));
        let q = Rot3::from_rotation_arc(Vec3::new(1.0, 1.0, 1.0).normalize(), -Vec3::Z);
        let vertex = placed(&cube, Vec3::new(-0.3, 0.0, 0.5 + 0.25 * 3f64.sqrt() - 1e-3), q);
        for energy in [ContactEnergy::Depth, ContactEnergy::Smooth] {
            let (g, _) = both_ways(a, edge, energy);
            let (overlap, factor) = of_points(energy, 2.0, 2e-3);
            assert!((g.overlap - overlap).abs() < 1e-9 && (g.force_factor - factor).abs() < 1e-9 && (g.normal - Vec3::Z).length() < 1e-9, "{energy:?}: {g:?}");
            assert!((g.point - Vec3::new(0.1, 0.2, 0.5 - 1e-3)).length() < 1e-9, "{energy:?}: {g:?}");
            let (g, _) = both_ways(a, vertex, energy);
            assert!((g.overlap - 1e-3).abs() < 1e-9 && (g.force_factor - 1.0).abs() < 1e-12 && (g.point - Vec3::new(-0.3, 0.0, 0.5 - 5e-4)).length() < 1e-9, "{energy:?}: {g:?}");
        }
    }

    #[test]
    fn the_volume_contact_is_the_same_both_ways_and_as_deep_as_its_overlap_is_thick() {
        // Face, edge and vertex of a cube pressed into a block (as above): δ = the thickness of
        // the intersection (d, d/√2, d √0.3 for these right angles, `overlap_volume`), the
        // force factor its rate dδ/dd, no couple; the same with the bodies swapped.
        let big = ContactShape::new(&cuboid(2.0, 2.0, 1.0)).unwrap();
        let cube = ContactShape::new(&cuboid(0.5, 0.5, 0.5)).unwrap();
        let a = placed(&big, Vec3::ZERO, Rot3::IDENTITY);
        let (h2, h3) = (0.25 * 2f64.sqrt(), 0.25 * 3f64.sqrt());
        let q = Rot3::from_rotation_arc(Vec3::new(1.0, 1.0, 1.0).normalize(), -Vec3::Z);
        let cases = [
            (placed(&cube, Vec3::new(0.3, -0.4, 0.75 - 1e-3), Rot3::from_rotation_z(0.3)), 1e-3, 1.0),
            (placed(&cube, Vec3::new(0.1, 0.2, 0.5 + h2 - 2e-3), Rot3::from_rotation_x(FRAC_PI_4)), 2e-3, 0.5f64.sqrt()),
            (placed(&cube, Vec3::new(-0.3, 0.0, 0.5 + h3 - 1e-3), q), 1e-3, 0.3f64.sqrt()),
        ];
        for (b, depth, kappa) in cases {
            let (g, _) = both_ways(a, b, ContactEnergy::Volume);
            assert!((g.overlap / (kappa * depth) - 1.0).abs() < 2e-4 && (g.force_factor / kappa - 1.0).abs() < 2e-4, "{g:?}");
            assert!((g.normal - Vec3::Z).length() < 1e-9 && g.couple.length() < 1e-9, "{g:?}");
        }
    }

    fn rock(seed: u64) -> ContactShape {
        ContactShape::new(&crate::geometry::random_rock(0.2, seed, &crate::geometry::RockParams::default()).unwrap()).unwrap()
    }

    #[test]
    fn a_persistent_contact_is_walked_and_matches_a_new_epa() {
        let (ra, rb) = (rock(7), rock(8));
        let a = placed(&ra, Vec3::ZERO, Rot3::IDENTITY);
        let mut cache = PairCache::default();
        let mut walked = 0;
        for step in 0..200 {
            // b approaches, rolls and slides over a, then leaves.
            let s = step as f64;
            let position = Vec3::new(0.002 * s - 0.2, 0.0, 0.19 - 0.0004 * s + 0.000002 * s * s);
            let b = placed(&rb, position, Rot3::from_rotation_y(0.01 * s));
            let was_touching = cache.touching && cache.feature != Feature::Unknown;
            let tracked = polyhedron_contact(a, b, &mut cache, ContactEnergy::Depth);
            let fresh = polyhedron_contact(a, b, &mut PairCache::default(), ContactEnergy::Depth);
            match (tracked, fresh) {
                (Some(t), Some(f)) => {
                    assert!((t.overlap - f.overlap).abs() < EPA_AGREEMENT && (t.normal - f.normal).length() < 1e-6, "step {step}: {t:?} {f:?}");
                    walked += usize::from(was_touching);
                }
                (None, None) => {}
                (t, f) => panic!("step {step}: tracked {t:?}, fresh {f:?}"),
            }
        }
        assert!(walked >= 50, "only {walked} steps were walked");
    }

    #[test]
    fn kept_facets_and_faces_give_the_contact_of_a_fresh_walk_bit_for_bit() {
        // b rests on a and creeps (slowly, then faster): the pair's kept facet and faces give
        // the same contact, bit for bit, as the same cache with nothing kept.
        let (ra, rb) = (rock(17), rock(18));
        let a = placed(&ra, Vec3::ZERO, Rot3::IDENTITY);
        let mut start = PairCache::default();
        let (mut s, mut far) = (0.0, 0.5);
        for _ in 0..50 {
            let mid = 0.5 * (s + far);
            match polyhedron_contact(a, placed(&rb, Vec3::new(0.0, 0.0, mid), Rot3::IDENTITY), &mut PairCache::default(), ContactEnergy::Depth) {
                Some(g) if g.overlap > 2e-4 => s = mid,
                _ => far = mid,
            }
        }
        assert!(polyhedron_contact(a, placed(&rb, Vec3::new(0.0, 0.0, s), Rot3::IDENTITY), &mut start, ContactEnergy::Depth).is_some());
        let (mut cache, mut facets_kept, mut faces_kept, mut steps, mut changes) = (start, 0, 0, 0, 0);
        let (mut position, mut angle) = (Vec3::new(0.0, 0.0, s), 0.0);
        for step in 1..4000 {
            // Creeping, then rolling over a.
            let speed = [1e-7, 2e-6, 1e-5][step / 1500];
            position += Vec3::new(speed, 0.5 * speed, 0.0);
            angle += 300.0 * speed;
            let b = placed(&rb, position, Rot3::from_rotation_x(angle));
            let mut fresh = cache.clone();
            (fresh.kept, fresh.faces, fresh.aligned) = Default::default();
            let (before_kept, before_faces, before_feature) = (cache.kept, cache.faces, cache.feature);
            let kept = polyhedron_contact(a, b, &mut cache, ContactEnergy::Depth);
            let walked = polyhedron_contact(a, b, &mut fresh, ContactEnergy::Depth);
            let bits = |g: Option<ContactGeometry>| g.map(|g| (g.overlap.to_bits(), g.normal.to_array().map(f64::to_bits), g.point.to_array().map(f64::to_bits)));
            assert_eq!(bits(kept), bits(walked), "step {step}");
            assert_eq!((cache.feature, cache.support, cache.touching), (fresh.feature, fresh.support, fresh.touching), "step {step}");
            // The overlap kept near 0.2 mm, oscillating by 0.05 mm.
            position.z += kept.map_or(-1e-5, |g| g.overlap - 2e-4 - 5e-5 * (0.003 * step as f64).sin());
            steps += usize::from(kept.is_some());
            changes += usize::from(cache.feature != before_feature);
            facets_kept += usize::from(kept.is_some() && cache.kept == before_kept);
            faces_kept += usize::from(kept.is_some() && cache.faces == before_faces);
        }
        assert!(steps > 3500 && changes >= 20, "touching in only {steps} steps, {changes} facet changes");
        assert!(facets_kept > 500 && facets_kept < steps, "the facet was kept in {facets_kept} of {steps} steps: both ways must be tested");
        assert!(faces_kept > 3000 && faces_kept < steps, "the faces were kept in {faces_kept} of {steps} steps: both ways must be tested");
    }

    #[test]
    fn a_pair_apart_is_tested_by_its_kept_facet_and_found_as_a_new_evaluation_finds_it() {
        // b bounces on a, in and out of contact by up to 0.1 mm, turning slowly: the pair's
        // cache gives the contact or its absence as a fresh evaluation does at every step,
        // and while apart it is tested by its facet in most steps.
        let (ra, rb) = (rock(27), rock(28));
        let a = placed(&ra, Vec3::ZERO, Rot3::IDENTITY);
        let dir = Vec3::new(0.1, -0.3, 0.9).normalize();
        let (mut s, mut far) = (0.0, 0.5);
        for _ in 0..50 {
            let mid = 0.5 * (s + far);
            match polyhedron_contact(a, placed(&rb, dir * mid, Rot3::IDENTITY), &mut PairCache::default(), ContactEnergy::Depth) {
                Some(_) => s = mid,
                None => far = mid,
            }
        }
        let (mut cache, mut apart, mut by_facet, mut touching) = (PairCache::default(), 0, 0, 0);
        for step in 0..3000 {
            let x = step as f64;
            let b = placed(&rb, dir * (s + 1e-4 * (0.01 * x).sin()), Rot3::from_rotation_z(1e-5 * x));
            let kept = polyhedron_contact(a, b, &mut cache, ContactEnergy::Depth);
            let fresh = polyhedron_contact(a, b, &mut PairCache::default(), ContactEnergy::Depth);
            match (kept, fresh) {
                (Some(k), Some(f)) => assert!((k.overlap - f.overlap).abs() < EPA_AGREEMENT && (k.normal - f.normal).length() < 1e-6, "step {step}: {k:?} {f:?}"),
                (None, None) => {
                    apart += 1;
                    by_facet += usize::from(cache.feature != Feature::Unknown);
                }
                (k, f) => panic!("step {step}: kept {k:?}, fresh {f:?}"),
            }
            touching += usize::from(kept.is_some());
        }
        assert!(touching > 500 && apart > 1000, "{touching} steps touching, {apart} apart: both must be tested");
        assert!(by_facet > apart / 2, "only {by_facet} of {apart} steps apart were tested by the kept facet");
    }

    #[test]
    fn cached_axis_skips_separated_pairs_and_is_refreshed() {
        let cube = ContactShape::new(&cuboid(1.0, 1.0, 1.0)).unwrap();
        let a = placed(&cube, Vec3::ZERO, Rot3::IDENTITY);
        let b = placed(&cube, Vec3::new(1.2, 0.3, 0.0), Rot3::from_rotation_z(0.2));
        let mut cache = PairCache::default();
        assert!(polyhedron_contact(a, b, &mut cache, ContactEnergy::Depth).is_none());
        assert!(gap_along(a, b, cache.axis) > 0.0, "a separating axis is cached: {cache:?}");
        assert!(cache.clearance > 0.0 && cache.clearance <= 0.2 + 1e-12, "the gap is a lower bound of the distance: {cache:?}");
        let closer = placed(&cube, Vec3::new(0.95, 0.3, 0.0), Rot3::from_rotation_z(0.2));
        assert!(polyhedron_contact(a, closer, &mut cache, ContactEnergy::Depth).is_some());
    }
}
