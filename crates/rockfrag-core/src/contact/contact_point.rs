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
use super::clip::{ClipPoint, Polygon};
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
    with_faces(a, b, normal, face, aligned, kept, Centre)
}

/// The reference face (its body, outward normal and plane offset in its body's frame, its
/// loop) and the incident face (its body and loop) of a touching pair, chosen as the module
/// doc says.
pub struct Faces<'a, R: FaceLoop, I: FaceLoop> {
    /// The reference face's body.
    pub reference: Placed<'a>,
    /// The reference face's outward normal, in its body's frame.
    pub normal: Vec3,
    /// The reference face's plane offset, in its body's frame.
    pub offset: f64,
    /// The reference face's loop.
    pub reference_loop: &'a R,
    /// The incident face's body.
    pub incident: Placed<'a>,
    /// The incident face's loop.
    pub incident_loop: &'a I,
    /// 1 if the reference face is a's, −1 if b's: the world normal from a to b is
    /// `sign · reference.orientation · normal`.
    pub sign: f64,
    /// Which faces these are.
    pub choice: FaceChoice,
}

/// The label of the reference face's side plane k in [`Faces::clip_into`]'s clips (the
/// incident loop's edge k, from its vertex k to k + 1, is labelled k).
pub const SIDE_LABEL: u16 = 0x100;

impl<R: FaceLoop, I: FaceLoop> Faces<'_, R, I> {
    /// `polygon` := the incident face, in the reference body's frame (its vertex k made by
    /// `vertex(k, position)`), clipped by the reference face's side planes (labelled
    /// [`SIDE_LABEL`] + k); false if it overflows. The clipping is done in the reference
    /// body's frame: the incident loop is moved into it once and the side planes are the
    /// reference loop's own.
    pub fn clip_into<P: ClipPoint>(&self, polygon: &mut Polygon<P>, vertex: impl Fn(usize, Vec3) -> P) -> bool {
        polygon.clear();
        let (rotation, shift) = self.incident_frame();
        for k in 0..self.incident_loop.vertex_count() {
            if !polygon.push(vertex(k, rotation * self.incident_loop.vertex(k) + shift)) {
                return false;
            }
        }
        self.reference_loop.each_side(self.normal, |k, side, offset| polygon.clip_by(side, offset, SIDE_LABEL + k as u16))
    }

    /// The rotation and shift that take the incident body's frame into the reference body's.
    fn incident_frame(&self) -> (Mat3, Vec3) {
        let to_reference = self.reference.orientation.inverse();
        (Mat3::from_quat(to_reference * self.incident.orientation), to_reference * (self.incident.position - self.reference.position))
    }
}

/// What is computed from a pair's [`Faces`] (generic over the two loops' kinds: kept by value
/// or read from the shapes).
pub trait OnFaces {
    /// The result.
    type Out;
    /// The result for `faces`.
    fn on<R: FaceLoop, I: FaceLoop>(self, faces: Faces<R, I>) -> Self::Out;
}

/// `on` run on the reference and incident faces of a and b for `normal` (see
/// [`clipped_centre`] for `face`, `aligned` and `kept`).
pub fn with_faces<F: OnFaces>(a: Placed, b: Placed, normal: Vec3, face: Option<(bool, usize)>, aligned: &mut [AlignedFace; 2], kept: &mut KeptFaces, on: F) -> F::Out {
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
    match kept.get(choice, reference.shape, incident.shape) {
        Some((normal, offset, reference_loop, incident_loop)) => on.on(Faces { reference, normal, offset, reference_loop, incident, incident_loop, sign, choice }),
        None => {
            let (reference_loop, incident_loop) = (ShapeFace { shape: reference.shape, face: ref_face }, ShapeFace { shape: incident.shape, face: inc_face });
            let (normal, offset) = (reference.shape.face_normals[ref_face], reference.shape.face_offsets[ref_face]);
            on.on(Faces { reference, normal, offset, reference_loop: &reference_loop, incident, incident_loop: &incident_loop, sign, choice })
        }
    }
}

/// The weighted centre of the clipped incident face (see `clipped_centre`).
struct Centre;

impl OnFaces for Centre {
    type Out = Option<Clipped>;

    fn on<R: FaceLoop, I: FaceLoop>(self, faces: Faces<R, I>) -> Option<Clipped> {
        POLYGON.with_borrow_mut(|polygon| {
            if !faces.clip_into(polygon, |_, x| x) {
                return None;
            }
            let (n, offset) = (faces.normal, faces.offset);
            let m = SmoothMax::of(polygon.points(), |p| offset - n.dot(p))?;
            Some(Clipped { point: faces.reference.to_world(m.centroid() + n * m.half_depth()), smooth: m, normal: faces.reference.orientation * n * faces.sign })
        })
    }
}
