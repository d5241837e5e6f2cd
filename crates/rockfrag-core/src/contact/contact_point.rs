//! Stage 5 of a touching polyhedron pair: the contact point from the reference face and the
//! incident face it clips (a contact manifold reduced to its weighted centre).
//!
//! The face of either body best aligned with the contact normal n is the reference face, the
//! other body's face most opposed to it the incident face (when the walk's facet is a face,
//! that face is the reference face). The incident face is clipped by the reference face's side
//! planes (Sutherland–Hodgman, [`super::clip`]), and the clipped points k below the reference
//! plane (depth d_k) are weighted by w_k = (d_k/d_max)^(p−1), p = 8 (the weights of the smooth
//! maximum, [`super::smooth_max`]); the point is Σ w_k x_k / Σ w_k moved back half the mean
//! depth. Reads: the placed pair, n, the facet's face if any, and the pair's kept aligned
//! faces and kept face loops (read from the shapes only when the faces change). Returns:
//! [`Clipped`] (the point, the smooth maximum of the clipped depths and the reference face's
//! normal), or `None` when no clipped point lies below the reference plane (an edge crossing
//! an edge; then the facet's witness point is used). The reference face is chosen by
//! alignment, not by argument order, so swapping a and b gives the same point.
use super::clip::Polygon;
use super::contact_geometry::Placed;
use super::kept_faces::{FaceChoice, FaceLoop, KeptFaces, ShapeFace};
use super::kept_scans::AlignedFace;
use super::smooth_max::SmoothMax;
use crate::math::{Mat3, Vec3};
use std::cell::RefCell;

thread_local! {
    /// One clipping polygon per thread (its two 64-point buffers are not cleared per contact).
    static POLYGON: RefCell<Polygon> = RefCell::new(Polygon::new());
}

/// The clipped points below the reference plane (module doc): the smooth maximum of their
/// depths and the world point Σ w_k x_k / Σ w_k moved back half the mean depth.
#[derive(Clone, Copy, Debug)]
pub struct Clipped {
    /// Σ w_k x_k / Σ w_k moved back half the mean depth (world frame).
    pub point: Vec3,
    /// The smooth maximum of the clipped depths.
    pub smooth: SmoothMax,
    /// The reference face's normal, world frame, from a to b.
    pub normal: Vec3,
}

/// Weighted centre of the incident face clipped by the reference face (module doc).
/// `face`: the facet's face when the walk's facet is one (a's face: true), which is then the
/// face best aligned with the normal, and the reference face. The best aligned faces are
/// looked up through `aligned` (a's with the normal, b's against it): the incident face is the
/// other body's. The two faces' data are taken from `kept` when it holds them.
pub fn clipped_centre(a: Placed, b: Placed, normal: Vec3, face: Option<(bool, usize)>, aligned: &mut [AlignedFace; 2], kept: &mut KeptFaces) -> Option<Clipped> {
    let [kept_a, kept_b] = aligned;
    let mut best_a = || a.shape.most_aligned_face_kept(a.orientation.inverse() * normal, kept_a);
    let mut best_b = || b.shape.most_aligned_face_kept(b.orientation.inverse() * -normal, kept_b);
    let (reference_is_a, ref_face, inc_face) = match face {
        Some((true, f)) => (true, f, best_b().0),
        Some((false, g)) => (false, g, best_a().0),
        None => {
            let ((fa, align_a), (fb, align_b)) = (best_a(), best_b());
            if align_a >= align_b { (true, fa, fb) } else { (false, fb, fa) }
        }
    };
    let (reference, incident) = if reference_is_a { (a, b) } else { (b, a) };
    let choice = FaceChoice { reference_is_a, reference: ref_face as u32, incident: inc_face as u32 };
    let sign = if reference_is_a { 1.0 } else { -1.0 };
    POLYGON.with_borrow_mut(|polygon| match kept.get(choice, reference.shape, incident.shape) {
        Some((n, offset, ref_loop, inc_loop)) => clip_and_weigh(polygon, reference, n, offset, ref_loop, incident, inc_loop, sign),
        None => {
            let faces = (ShapeFace { shape: reference.shape, face: ref_face }, ShapeFace { shape: incident.shape, face: inc_face });
            let (n, offset) = (reference.shape.face_normals[ref_face], reference.shape.face_offsets[ref_face]);
            clip_and_weigh(polygon, reference, n, offset, &faces.0, incident, &faces.1, sign)
        }
    })
}

/// The weighted centre of the incident face `inc_loop` clipped by the reference face
/// `ref_loop` with outward normal `n` and plane offset `offset` (see `clipped_centre`; each
/// in its body's frame), in `polygon`. The clipping is done in the reference body's frame:
/// the incident loop is moved into it once, the side planes are the reference loop's own, and
/// only the centre is moved back to the world.
fn clip_and_weigh(polygon: &mut Polygon, reference: Placed, n: Vec3, offset: f64, ref_loop: &impl FaceLoop, incident: Placed, inc_loop: &impl FaceLoop, sign: f64) -> Option<Clipped> {
    polygon.clear();
    let to_reference = reference.orientation.inverse();
    let rotation = Mat3::from_quat(to_reference * incident.orientation);
    let shift = to_reference * (incident.position - reference.position);
    for k in 0..inc_loop.vertex_count() {
        if !polygon.push(rotation * inc_loop.vertex(k) + shift) {
            return None;
        }
    }
    let count = ref_loop.vertex_count();
    let centre = (0..count).map(|k| ref_loop.vertex(k)).fold(Vec3::ZERO, |s, p| s + p) / count as f64;
    for k in 0..count {
        let p = ref_loop.vertex(k);
        let q = ref_loop.vertex((k + 1) % count);
        let mut side = (q - p).cross(n);
        if side.dot(centre - p) > 0.0 {
            side = -side;
        }
        let side = side.normalize_or_zero();
        if !polygon.clip(side, side.dot(p)) {
            return None;
        }
    }
    let m = SmoothMax::of(polygon.points(), |p| offset - n.dot(p))?;
    Some(Clipped { point: reference.to_world(m.centroid() + n * m.half_depth()), smooth: m, normal: reference.orientation * n * sign })
}
