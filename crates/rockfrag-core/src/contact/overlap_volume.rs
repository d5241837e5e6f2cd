//! The intersection Ω = A ∩ B of two convex polyhedra and its thickness δ, a smooth function
//! of the bodies' relative pose, with the exact gradient of δ (spec §3, "the intersection
//! volume"). The overlap-volume contact (`contact_energy`, the stage above) takes U(δ) as the
//! contact's energy and −U'(δ) ∇δ as its wrench.
//!
//! ```text
//! V = ∫_Ω dV,  c = ∫_Ω x dV / V,  J = ∫_Ω (x − c)(x − c)ᵀ dV,  t = tr J⁻¹
//! δ² = 12 / (V t)
//! ```
//! δ is Ω's equivalent slab thickness: for a slab of area A and thickness d, J has the
//! eigenvalues V d²/12 and V w_i²/12 (w_i its widths), so δ = d (1 + O(d²/w²)): a face pressed
//! on a face has δ equal to its depth, and the law's F = K δ. A vertex or an edge pressed in by
//! d has Ω self-similar in d, so δ = κ d with κ < 1 set by the wedge's angles (measured in the
//! tests): F stays linear in the depth. δ depends on Ω alone, so it is continuous, with its
//! gradient wherever J is invertible (V > 0), through every change of the touching features.
//!
//! The gradient: moving B at u_B, ω_B (A fixed), Reynolds' transport theorem gives for any
//! f(x), d/dt ∫_Ω f dV = ∫_Γ f (v·n) dA over Γ, the part of ∂Ω on ∂B (outward normals n of B,
//! v = u_B + ω_B × (x − x_B)). Differentiating δ(V, ∫x, ∫xxᵀ) gives one scalar field,
//! ```text
//! dδ/dt = ∫_Γ φ (v·n) dA,   φ(x) = δ/(2t) (x − c)ᵀ J⁻² (x − c) − δ/(2V)
//! ∇_u δ = G = Σ_f n_f ∫_f φ dA,   ∇_ω δ = H + (c − x_B) × G,   H = Σ_f (∫_f φ (x − c) dA) × n_f
//! ```
//! (dt = −tr(J⁻¹ dJ J⁻¹), dJ from the moments' rates). So the wrench of U(δ) on B is the force
//! −U'(δ) G at c and the couple −U'(δ) H; A takes the opposite force and the torque that
//! balances angular momentum (δ does not change under a common rigid motion).
//!
//! How: every face of Ω is a face of one body clipped by the other body's half-spaces
//! (Sutherland–Hodgman, [`super::clip::Polygon`], on the stack), so the moments come from face
//! polygons alone (signed tetrahedra, `geometry::mass`), and φ is integrated over B's
//! clipped faces by the degree-3 triangle rule (exact for the cubic φ·x). Cull: for any unit
//! axis n, Ω lies in the slab lo ≤ n·x ≤ hi, hi = max over A's vertices of n·x, lo = min over
//! B's; each face is first clipped by the slab plane of the other body, and only by the other
//! body's faces that reach into the slab (the others cut nothing of Ω: a face of A ∩ slab is a
//! face of A meeting the slab). The axis (the narrow phase's facet axis) makes the cull small
//! and is the frame of the moments (taken about a point near Ω in the slab's middle), so that J's small
//! eigenvalue along the thin direction is not lost to round-off against the wide ones; the
//! result does not depend on it beyond round-off. A face of A lying in a face plane of B with
//! the same outward normal (flush sides) is counted once, as B's.
//!
//! Written by hand: parry3d-f64 has mesh booleans (`TriMesh` intersections, allocating per
//! call) but no convex–convex intersection with the moments of its faces.
use super::clip::Polygon;
use super::shape::ContactShape;
use crate::geometry::mass::{outer, tetrahedron_moments};
use crate::math::{Mat3, Vec3};

/// Candidate faces kept on the stack per body; a shape with more faces or vertices has every
/// face a candidate.
const MAX_CANDIDATES: usize = 256;

/// Points of B's clipped faces kept from the moments' pass for the gradient's (beyond it, they
/// are clipped again).
const KEPT_POINTS: usize = 256;

/// B's clipped faces kept from the moments' pass (beyond it, they are clipped again).
const KEPT_FACES: usize = 64;

/// The other body's candidate planes taken into the contact frame once per pass (beyond it,
/// each clip takes its plane there again).
const KEPT_PLANES: usize = 64;

/// An overlap thinner than this times the bodies' bounding radii is no contact: its moments
/// would be round-off (fragments born face to face overlap by 1e-17 m), and the energy left
/// out, ½ K δ², is below 1e-12 of m g d.
const MIN_SLAB: f64 = 1e-10;

/// Largest angle between the cull axis and the thin direction of Ω (rad) for its moments to be
/// taken in the axis's frame whatever Ω's shape.
const ALIGNMENT: f64 = 1e-3;

/// Beyond ALIGNMENT, Ω's moments are taken again along its thin direction only when its mean
/// thickness V / |S_B| is less than this of its depth along the axis (a slab of thickness d
/// tilted by θ against the axis over a width w: d / (d + w θ); the round-off of J grows as
/// (w θ / d)²). A vertex or edge pressed in is about 1/3 to 1/2 as thick as deep.
const FILL: f64 = 1e-3;

/// The culling box is widened by this times the bodies' bounding radii.
const REGION_TOL: f64 = 1e-10;

/// Two face planes are the same plane with the same outward normal within this (relative).
const FLUSH_TOL: f64 = 1e-12;

/// Ω = A ∩ B and its thickness, in A's body frame (module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Overlap {
    /// V (m³).
    pub volume: f64,
    /// Centroid c of Ω.
    pub centroid: Vec3,
    /// δ (m).
    pub thickness: f64,
    /// G = ∇_u δ, the rate of δ per unit velocity of B: points from B into A.
    pub gradient: Vec3,
    /// H: the rate of δ per unit angular velocity of B is H + (c − x_B) × G (m).
    pub couple: Vec3,
    /// ρ² (m²): Ω's second moment about the axis through c along G, per volume, the squared
    /// radius of gyration about the normal of the patch Ω presses (a slab's: its cross-section's,
    /// (w₁² + w₂²)/12 for a w₁ × w₂ rectangle).
    pub polar: f64,
}

/// One body's faces: `rotation`, `translation` take the shape's body frame to A's, `to`,
/// `shift` to the contact frame (y = `to` x_body + `shift`, one product per point).
struct Side<'s> {
    shape: &'s ContactShape,
    rotation: Mat3,
    translation: Vec3,
    to: Mat3,
    shift: Vec3,
}

impl<'s> Side<'s> {
    /// The side of `shape` at `rotation`, `translation` in A's frame, seen in the contact frame
    /// `frame`ᵀ (x − `origin`).
    fn new(shape: &'s ContactShape, rotation: Mat3, translation: Vec3, frame: Mat3, origin: Vec3) -> Self {
        let to_frame = frame.transpose();
        Side { shape, rotation, translation, to: to_frame * rotation, shift: to_frame * (translation - origin) }
    }

    /// Vertex `v` in the contact frame.
    fn at(&self, v: usize) -> Vec3 {
        self.to * self.shape.vertices[v] + self.shift
    }

    /// Face `f`'s plane n·y ≤ offset in the contact frame.
    fn plane(&self, f: usize) -> (Vec3, f64) {
        let n = self.to * self.shape.face_normals[f];
        (n, self.shape.face_offsets[f] + n.dot(self.shift))
    }

    /// The cap of the body beyond `bound` along `axis` (n·x > bound when `above`, else
    /// n·x < bound): the faces that reach into it, in `out`, and its bounding box in the
    /// contact frame; `None` if the shape has more than
    /// MAX_CANDIDATES faces or vertices (then every face is a candidate, in no box). The
    /// vertices beyond the plane are found by a walk from the support vertex (on a convex
    /// polyhedron they are joined by edges); the cap's corners are they and the points where
    /// their edges cross the plane.
    fn cap(&self, axis: Vec3, bound: f64, above: bool, out: &mut [u16; MAX_CANDIDATES]) -> Option<(usize, Aabb)> {
        let shape = self.shape;
        if shape.face_normals.len() > MAX_CANDIDATES || shape.vertices.len() > MAX_CANDIDATES {
            return None;
        }
        let sign = if above { 1.0 } else { -1.0 };
        let local = self.rotation.transpose() * axis * sign;
        let bound = (bound - axis.dot(self.translation)) * sign;
        let (start, top) = shape.support_vertex(local);
        let mut cap = Aabb::EMPTY;
        if top <= bound {
            return Some((0, cap));
        }
        let at = |v: usize| self.at(v);
        let (mut seen_v, mut seen_f) = ([0u64; MAX_CANDIDATES / 64], [0u64; MAX_CANDIDATES / 64]);
        let mut stack = [0u16; MAX_CANDIDATES];
        let (mut depth, mut len) = (1, 0);
        stack[0] = start as u16;
        seen_v[start / 64] |= 1 << (start % 64);
        while depth > 0 {
            depth -= 1;
            let v = stack[depth] as usize;
            let (y_v, s_v) = (at(v), local.dot(shape.vertices[v]) - bound);
            cap.add(y_v);
            for (&e, &w) in shape.topology.vertex_edges(v).iter().zip(shape.topology.vertex_neighbours(v)) {
                for f in shape.topology.edge_faces[e as usize] {
                    let f = f as usize;
                    if seen_f[f / 64] & (1 << (f % 64)) == 0 {
                        seen_f[f / 64] |= 1 << (f % 64);
                        out[len] = f as u16;
                        len += 1;
                    }
                }
                let w = w as usize;
                let s_w = local.dot(shape.vertices[w]) - bound;
                if s_w > 0.0 {
                    if seen_v[w / 64] & (1 << (w % 64)) == 0 {
                        seen_v[w / 64] |= 1 << (w % 64);
                        stack[depth] = w as u16;
                        depth += 1;
                    }
                } else {
                    cap.add(y_v + (at(w) - y_v) * (s_v / (s_v - s_w)));
                }
            }
        }
        Some((len, cap))
    }

    /// Whether face `f`'s bounding box in the contact frame meets `region`.
    fn face_meets(&self, f: usize, region: &Aabb) -> bool {
        let mut b = Aabb::EMPTY;
        for &v in self.shape.face(f) {
            b.add(self.at(v));
        }
        b.min.cmple(region.max).all() && b.max.cmpge(region.min).all()
    }
}

/// An axis-aligned box (in the contact frame).
#[derive(Clone, Copy, Debug)]
struct Aabb {
    min: Vec3,
    max: Vec3,
}

impl Aabb {
    const EMPTY: Aabb = Aabb { min: Vec3::splat(f64::INFINITY), max: Vec3::splat(f64::NEG_INFINITY) };

    fn add(&mut self, p: Vec3) {
        (self.min, self.max) = (self.min.min(p), self.max.max(p));
    }

    fn meet(&self, other: &Aabb) -> Aabb {
        Aabb { min: self.min.max(other.min), max: self.max.min(other.max) }
    }
}

/// The moments of Ω from its faces: 6 V, ∫ y dV, ∫ y yᵀ dV in the contact frame's
/// coordinates y (tetrahedra from its origin).
struct Moments {
    volume: f64,
    first: Vec3,
    second: Mat3,
}

impl Moments {
    /// Add the face polygon `pts` (convex, outward loop).
    fn add(&mut self, pts: &[Vec3]) {
        for k in 1..pts.len() - 1 {
            let (v, f, s) = tetrahedron_moments(pts[0], pts[k], pts[k + 1]);
            self.volume += v;
            self.first += f;
            self.second += s;
        }
    }
}

/// B's clipped faces (points, and per face its first point, count and normal), unless they
/// did not fit (`complete` false).
struct KeptFaces {
    points: [Vec3; KEPT_POINTS],
    faces: [(usize, usize, Vec3); KEPT_FACES],
    len: usize,
    count: usize,
    complete: bool,
}

impl KeptFaces {
    fn push(&mut self, pts: &[Vec3], n: Vec3) {
        if !self.complete || self.len + pts.len() > KEPT_POINTS || self.count == KEPT_FACES {
            self.complete = false;
            return;
        }
        self.points[self.len..self.len + pts.len()].copy_from_slice(pts);
        self.faces[self.count] = (self.len, pts.len(), n);
        (self.len, self.count) = (self.len + pts.len(), self.count + 1);
    }
}

/// Each candidate face of `clipped` clipped by the box `region` (contact frame, the slab
/// along its third axis) and by the candidate face planes of `by`, handed to `each` with its
/// outward normal, both in the contact frame; `skip_flush` drops a face lying in one of `by`'s
/// planes with the same outward normal. `by`'s candidate planes are taken into the frame once.
fn each_face(clipped: &Side, faces: Option<&[u16]>, region: &Aabb, by: &Side, by_faces: Option<&[u16]>, skip_flush: bool, mut each: impl FnMut(&[Vec3], Vec3)) {
    let count = |f: Option<&[u16]>, s: &Side| f.map_or(s.shape.face_normals.len(), <[u16]>::len);
    let index = |f: Option<&[u16]>, k: usize| f.map_or(k, |f| f[k] as usize);
    let planes_len = count(by_faces, by);
    let mut planes = [(Vec3::ZERO, 0.0); KEPT_PLANES];
    let kept = planes_len <= KEPT_PLANES;
    if kept {
        for (j, plane) in planes[..planes_len].iter_mut().enumerate() {
            *plane = by.plane(index(by_faces, j));
        }
    }
    let mut poly = Polygon::new();
    'faces: for k in 0..count(faces, clipped) {
        let f = index(faces, k);
        let (n, offset) = clipped.plane(f);
        poly.clear();
        for &v in clipped.shape.face(f) {
            poly.push(clipped.at(v));
        }
        for (k, e) in [Vec3::X, Vec3::Y, Vec3::Z].into_iter().enumerate() {
            let (low, high) = (region.min[k], region.max[k]);
            if (high.is_finite() && !poly.clip(e, high)) || (low.is_finite() && !poly.clip(-e, -low)) || poly.points().len() < 3 {
                continue 'faces;
            }
        }
        for j in 0..planes_len {
            let (m, o) = if kept { planes[j] } else { by.plane(index(by_faces, j)) };
            if skip_flush && n.dot(m) > 1.0 - FLUSH_TOL && (offset - o).abs() <= FLUSH_TOL * (1.0 + offset.abs()) {
                continue 'faces;
            }
            if !poly.clip(m, o) || poly.points().len() < 3 {
                continue 'faces;
            }
        }
        each(poly.points(), n);
    }
}

/// Ω = A ∩ B for B at `rotation`, `translation` in A's body frame, culled along the unit
/// `axis` (A's frame, from A towards B), its moments taken about `near`'s projection on the
/// middle of the slab (a point near Ω, such as the facet's witness point, keeps the round-off
/// of the tetrahedra small); `None` if Ω has no volume. If B's faces of Ω turn out to face
/// more than ALIGNMENT away from the axis and Ω is thin across its box (as fragments born face
/// to face under an edge–edge facet), Ω is taken again along their area vector, its thin
/// direction, so that J's small eigenvalue is not lost to round-off.
pub fn overlap(a: &ContactShape, b: &ContactShape, rotation: Mat3, translation: Vec3, axis: Vec3, near: Vec3) -> Option<Overlap> {
    overlap_along(a, b, rotation, translation, axis, near, true)
}

fn overlap_along(a: &ContactShape, b: &ContactShape, rotation: Mat3, translation: Vec3, axis: Vec3, near: Vec3, realign: bool) -> Option<Overlap> {
    let hi = a.support(axis);
    let lo = axis.dot(translation) - b.support(-(rotation.transpose() * axis));
    if hi - lo <= MIN_SLAB * (a.bounding_radius + b.bounding_radius) {
        return None;
    }
    // The contact frame: axis as its third direction, origin in the middle of the slab.
    let (e1, e2) = axis.any_orthonormal_pair();
    let frame = Mat3::from_cols(e1, e2, axis);
    let origin = near + axis * (0.5 * (hi + lo) - axis.dot(near));
    let side_a = Side::new(a, Mat3::IDENTITY, Vec3::ZERO, frame, origin);
    let side_b = Side::new(b, rotation, translation, frame, origin);
    // Ω lies in both caps: A beyond lo, B below hi; only faces meeting both boxes can bound it.
    let (mut cand_a, mut cand_b) = ([0u16; MAX_CANDIDATES], [0u16; MAX_CANDIDATES]);
    let cap_a = side_a.cap(axis, lo, true, &mut cand_a);
    let cap_b = side_b.cap(axis, hi, false, &mut cand_b);
    let mut region = Aabb { min: Vec3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, lo - axis.dot(origin)), max: Vec3::new(f64::INFINITY, f64::INFINITY, hi - axis.dot(origin)) };
    for cap in [cap_a, cap_b].iter().flatten() {
        region = region.meet(&cap.1);
    }
    if region.min.cmpgt(region.max).any() {
        return None;
    }
    // The box is only a cull: widened by REGION_TOL, so that a face lying in one of its
    // planes (a body's own support plane, to round-off) is kept whole.
    let widen = Vec3::splat(REGION_TOL * (a.bounding_radius + b.bounding_radius));
    region = Aabb { min: region.min - widen, max: region.max + widen };
    let keep = |side: &Side, cap: Option<(usize, Aabb)>, list: &mut [u16; MAX_CANDIDATES]| {
        cap.map(|(len, _)| {
            let mut kept = 0;
            for k in 0..len {
                if side.face_meets(list[k] as usize, &region) {
                    list[kept] = list[k];
                    kept += 1;
                }
            }
            kept
        })
    };
    let (len_a, len_b) = (keep(&side_a, cap_a, &mut cand_a), keep(&side_b, cap_b, &mut cand_b));
    let faces_a = len_a.map(|n| &cand_a[..n]);
    let faces_b = len_b.map(|n| &cand_b[..n]);
    let mut m = Moments { volume: 0.0, first: Vec3::ZERO, second: Mat3::ZERO };
    let mut kept = KeptFaces { points: [Vec3::ZERO; KEPT_POINTS], faces: [(0, 0, Vec3::ZERO); KEPT_FACES], len: 0, count: 0, complete: true };
    let mut area_b = Vec3::ZERO;
    each_face(&side_b, faces_b, &region, &side_a, faces_a, false, |pts, n| {
        m.add(pts);
        kept.push(pts, n);
        area_b += (1..pts.len() - 1).map(|k| (pts[k] - pts[0]).cross(pts[k + 1] - pts[0])).sum::<Vec3>() * 0.5;
    });
    each_face(&side_a, faces_a, &region, &side_b, faces_b, true, |pts, _| m.add(pts));
    let volume = m.volume;
    if !(volume > 0.0) {
        return None;
    }
    let c = m.first / volume;
    let thin = -area_b.normalize_or_zero();
    // V / |S_B| is Ω's mean thickness; the slab along the axis is its depth in this frame.
    let slab = region.max.z - region.min.z;
    if realign && thin.z < ALIGNMENT.cos() && thin != Vec3::ZERO && volume < FILL * area_b.length() * slab {
        return overlap_along(a, b, rotation, translation, frame * thin, origin + frame * c, false);
    }
    let spread = m.second - outer(c, c) * volume;
    let inverse = spread.inverse();
    let t = inverse.x_axis.x + inverse.y_axis.y + inverse.z_axis.z;
    let thickness = (12.0 / (volume * t)).sqrt();
    // Ω lies in the slab, so its spread along the axis, and δ with it, is at most √3 (hi − lo):
    // beyond it (or with J not positive) the moments are round-off.
    if !(thickness.is_finite() && t > 0.0 && thickness <= 3f64.sqrt() * (hi - lo) * (1.0 + 1e-6)) {
        return None;
    }
    let (g2, scale, shift) = (inverse * inverse, thickness / (2.0 * t), thickness / (2.0 * volume));
    let phi = |y: Vec3| {
        let r = y - c;
        scale * r.dot(g2 * r) - shift
    };
    // ∫ φ dA and ∫ φ (y − c) dA over B's faces of Ω: per triangle, weights 1/20 at the
    // vertices, 2/15 at the edge midpoints, 9/20 at the centroid (exact for cubics).
    let (mut gradient, mut couple) = (Vec3::ZERO, Vec3::ZERO);
    let mut integrate = |pts: &[Vec3], n: Vec3| {
        let (mut i0, mut i1) = (0.0, Vec3::ZERO);
        for k in 1..pts.len() - 1 {
            let (p, q, r) = (pts[0], pts[k], pts[k + 1]);
            let area = 0.5 * (q - p).cross(r - p).dot(n);
            let nodes = [(p, 1.0 / 20.0), (q, 1.0 / 20.0), (r, 1.0 / 20.0), ((p + q) * 0.5, 2.0 / 15.0), ((q + r) * 0.5, 2.0 / 15.0), ((r + p) * 0.5, 2.0 / 15.0), ((p + q + r) / 3.0, 9.0 / 20.0)];
            for (y, w) in nodes {
                let f = phi(y) * w * area;
                i0 += f;
                i1 += (y - c) * f;
            }
        }
        gradient += n * i0;
        couple += i1.cross(n);
    };
    if kept.complete {
        for &(start, len, n) in &kept.faces[..kept.count] {
            integrate(&kept.points[start..start + len], n);
        }
    } else {
        each_face(&side_b, faces_b, &region, &side_a, faces_a, false, integrate);
    }
    let along = gradient.normalize_or_zero();
    let polar = ((spread.x_axis.x + spread.y_axis.y + spread.z_axis.z - along.dot(spread * along)) / volume).max(0.0);
    Some(Overlap { volume, centroid: origin + frame * c, thickness, gradient: frame * gradient, couple: frame * couple, polar })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::shape::cuboid;
    use crate::math::Rot3;
    use std::f64::consts::FRAC_PI_4;

    fn shape(p: &crate::geometry::ConvexPolyhedron) -> ContactShape {
        ContactShape::new(p).unwrap()
    }

    #[test]
    fn a_box_pressed_into_a_box_is_as_thick_as_its_depth() {
        // b (0.5 cube, turned about z) sinks d into a's top face (2 × 2 × 1): Ω is a
        // 0.5 × 0.5 × d slab centred d/2 below the face, δ² = 1 / (1/d² + 2/0.5²), G = −ẑ dδ/dd
        // (δ grows by what b sinks), no couple; down to d = 1e-9 m.
        let (a, b) = (shape(&cuboid(2.0, 2.0, 1.0)), shape(&cuboid(0.5, 0.5, 0.5)));
        for d in [1e-3, 1e-6, 1e-9] {
            let t = Vec3::new(0.3, -0.4, 0.75 - d);
            let o = overlap(&a, &b, Mat3::from_quat(Rot3::from_rotation_z(0.3)), t, Vec3::Z, Vec3::new(0.4, -0.3, 0.5)).unwrap();
            let stretch = 1.0 + 2.0 * d * d / 0.25;
            // The depth itself is known to the round-off of 0.75 − d, 1e-16 m.
            let tol = 1e-9 * d + 2e-16;
            assert!((o.volume - 0.25 * d).abs() < 0.25 * tol, "{d}: {o:?}");
            assert!((o.thickness - d / stretch.sqrt()).abs() < tol, "{d}: {o:?}");
            assert!((o.centroid - Vec3::new(0.3, -0.4, 0.5 - 0.5 * d)).length() < 1e-9, "{d}: {o:?}");
            assert!((o.gradient + Vec3::Z / stretch.powf(1.5)).length() < 1e-9 && o.couple.length() < 1e-9 * 0.5, "{d}: {o:?}");
            // About the normal: the 0.5 × 0.5 square's (0.5² + 0.5²) / 12.
            assert!((o.polar - 0.5 / 12.0).abs() < 1e-9, "{d}: {o:?}");
            // b's bottom face lies in the slab's plane: a cull axis off by round-off, and a
            // point taken at a corner of a's face, keep it whole.
            let off = overlap(&a, &b, Mat3::from_quat(Rot3::from_rotation_z(0.3)), t, Vec3::new(1e-15, -1e-15, 0.9999999999999999), Vec3::new(1.0, -1.0, 0.5)).unwrap();
            assert!((off.volume / o.volume - 1.0).abs() < 1e-6 && (off.thickness / o.thickness - 1.0).abs() < 1e-6, "{d}: {off:?}");
            // A cull axis 40° off the thin direction (as an edge–edge facet of fragments born
            // face to face): Ω is taken again along its area vector, and is the same.
            let tilted = overlap(&a, &b, Mat3::from_quat(Rot3::from_rotation_z(0.3)), t, Vec3::new(0.64, 0.0, 0.77).normalize(), Vec3::new(0.3, -0.4, 0.5)).unwrap();
            assert!((tilted.thickness / o.thickness - 1.0).abs() < 1e-6 && (tilted.gradient - o.gradient).length() < 1e-6, "{d}: {tilted:?}");
        }
    }

    #[test]
    fn an_edge_and_a_vertex_are_thinner_than_their_depth_in_proportion() {
        // A cube's edge and vertex pressed d into a block: Ω is self-similar in d, so δ / d is
        // the same at every depth (κ < 1), and δ grows by κ per unit of depth.
        let (a, cube) = (shape(&cuboid(2.0, 2.0, 1.0)), shape(&cuboid(0.5, 0.5, 0.5)));
        let edge = (Rot3::from_rotation_x(FRAC_PI_4), 0.25 * 2f64.sqrt());
        let vertex = (Rot3::from_rotation_arc(Vec3::new(1.0, 1.0, 1.0).normalize(), -Vec3::Z), 0.25 * 3f64.sqrt());
        for (name, (q, reach)) in [("edge", edge), ("vertex", vertex)] {
            let at = |d: f64| overlap(&a, &cube, Mat3::from_quat(q), Vec3::new(0.1, 0.2, 0.5 + reach - d), Vec3::Z, Vec3::new(0.1, 0.2, 0.5)).unwrap();
            let kappa = at(1e-5).thickness / 1e-5;
            println!("{name}: δ / d = {kappa:.6}");
            assert!(kappa > 0.2 && kappa < 1.0, "{name}: {kappa}");
            for d in [1e-8, 1e-6] {
                let o = at(d);
                assert!((o.thickness / d - kappa).abs() < 1e-6 * kappa + 1e-16 / d, "{name} at {d}: {}", o.thickness / d);
                assert!((o.gradient.z + kappa).abs() < 1e-6 * kappa && o.gradient.truncate().length() < 1e-6, "{name} at {d}: {o:?}");
            }
        }
    }

    #[test]
    fn the_thickness_and_its_gradient_agree_with_finite_differences() {
        // Two random rocks overlapping, at random relative poses and depths: dδ along a small
        // translation and rotation of b is G·u and (H + (c − x_B) × G)·ω (module doc), and the
        // result does not depend on the cull axis.
        let p = crate::geometry::RockParams::default();
        let (ra, rb) = (crate::geometry::random_rock(0.2, 3, &p).unwrap(), crate::geometry::random_rock(0.2, 4, &p).unwrap());
        let (a, b) = (shape(&ra), shape(&rb));
        for (k, scale) in [1.0, 0.9, 0.8].into_iter().enumerate() {
            let q = Rot3::from_rotation_x(0.4 + k as f64) * Rot3::from_rotation_y(-0.7) * Rot3::from_rotation_z(1.1 * k as f64);
            let t = Vec3::new(0.05, 0.12, 0.1) * scale;
            let at = |q: Rot3, t: Vec3| overlap(&a, &b, Mat3::from_quat(q), t, t.normalize(), t * 0.5).unwrap();
            let o = at(q, t);
            let other_axis = overlap(&a, &b, Mat3::from_quat(q), t, Vec3::new(0.3, 0.2, 0.9).normalize(), Vec3::ZERO).unwrap();
            assert!((o.thickness - other_axis.thickness).abs() < 1e-9 * o.thickness && (o.gradient - other_axis.gradient).length() < 1e-9, "{o:?} {other_axis:?}");
            let h = 1e-7;
            for u in [Vec3::X, Vec3::Y, Vec3::Z, Vec3::new(0.3, -0.5, 0.8).normalize()] {
                let dd = (at(q, t + u * h).thickness - at(q, t - u * h).thickness) / (2.0 * h);
                assert!((dd - o.gradient.dot(u)).abs() < 1e-5, "translation {u}: {dd} vs {}", o.gradient.dot(u));
                let turn = |s: f64| Rot3::from_axis_angle(u, s * h) * q;
                let dd = (at(turn(1.0), t).thickness - at(turn(-1.0), t).thickness) / (2.0 * h);
                let torque = o.couple + (o.centroid - t).cross(o.gradient);
                assert!((dd - torque.dot(u)).abs() < 1e-5 * 0.1, "rotation {u}: {dd} vs {}", torque.dot(u));
            }
            println!("V = {:.3e} m³, δ = {:.3e} m, |G| = {:.4}, |H| = {:.3e} m", o.volume, o.thickness, o.gradient.length(), o.couple.length());
        }
    }
}
