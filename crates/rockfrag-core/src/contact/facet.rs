//! The facets of the Minkowski difference of two convex polyhedra, evaluated in the pair's
//! frame: the data every narrow-phase stage of a polyhedron pair reads (the feature walk steps
//! over them, the kept facet re-evaluates one, the contact point reads its witness).
//!
//! The overlap of A and B along a unit axis m (from a to b) is o(m) = h_A(m) + h_B(−m), with
//! h the support function. Every axis bounds the penetration depth from above (o(m) ≥ δ), an
//! axis with o(m) < 0 separates the bodies, and δ = min o(m) is reached at a facet of the
//! Minkowski difference A − B (the separating-axis theorem). Its facets are:
//! - a face of A (axis its outward normal, o = its plane offset + h_B(−n)),
//! - a face of B (axis minus its outward normal),
//! - an edge of A and an edge of B whose arcs on the Gauss map cross (a "Minkowski face";
//!   axis the cross product of the edges, o = m · (p_a − p_b) for points of the two edges;
//!   Gregorius, "The separating axis test between convex polyhedra", GDC 2013).
//!
//! Everything is computed in A's body frame, with B's points mapped by y ↦ r y + t.
//! Hand-written: parry offers SAT only for cuboids and triangles.
use super::shape::{ContactShape, EdgeRecord};
use crate::math::{Mat3, Vec3};
use parry3d_f64::query::closest_points::closest_points_segment_segment_with_locations_nD;
use parry3d_f64::shape::Segment;

/// A facet of the Minkowski difference of the pair (a, b): the contact feature.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Feature {
    /// Not known: the next evaluation starts from GJK/EPA.
    #[default]
    Unknown,
    /// Face of body a.
    FaceA(u32),
    /// Face of body b.
    FaceB(u32),
    /// Edge of a and edge of b.
    Edges(u32, u32),
}

/// A facet evaluated at the current poses.
#[derive(Clone, Copy, Debug)]
pub struct Facet {
    /// The facet.
    pub feature: Feature,
    /// Its unit axis, a -> b, in a's body frame.
    pub axis: Vec3,
    /// Overlap along the axis (m; negative: the axis separates the bodies by that much).
    pub overlap: f64,
    /// A vertex of the other body where it supports the facet (b's for a face of a, a's for a
    /// face of b; unused for an edge pair): where the next step's support search starts.
    pub support: u32,
}

/// Body b placed in body a's frame.
pub struct PairFrame<'a> {
    pub(super) a: &'a ContactShape,
    pub(super) b: &'a ContactShape,
    /// Rotation of b's body frame into a's.
    pub(super) r: Mat3,
    /// Its transpose (a's frame into b's).
    pub(super) rt: Mat3,
    /// b's origin in a's frame.
    pub(super) t: Vec3,
}

impl<'a> PairFrame<'a> {
    /// The pair with b at rotation `r` (a Mat3 of b's frame into a's) and origin `t` in a's frame.
    pub fn new(a: &'a ContactShape, b: &'a ContactShape, r: Mat3, t: Vec3) -> Self {
        PairFrame { a, b, r, rt: r.transpose(), t }
    }

    /// Face `f` of a: its normal, and b's support against it, searched from b's vertex `near`
    /// if given (exact either way, see [`ContactShape::support_from`]).
    pub(super) fn face_a(&self, f: u32, near: Option<u32>) -> Facet {
        let axis = self.a.face_normals[f as usize];
        let d = self.rt * -axis;
        let (vb, _) = near.map_or_else(|| self.b.support_vertex(d), |v| self.b.support_from(d, v as usize));
        self.face_a_at(f, axis, self.a.face_offsets[f as usize], vb as u32, self.b.vertices[vb])
    }

    /// Face `f` of a (outward normal `axis`, plane offset `offset`) against b's vertex `vb` at
    /// `y` (b's frame) as its support: the facet of `face_a` when `vb` is b's support.
    pub(super) fn face_a_at(&self, f: u32, axis: Vec3, offset: f64, vb: u32, y: Vec3) -> Facet {
        let hb = y.dot(self.rt * -axis);
        Facet { feature: Feature::FaceA(f), axis, overlap: offset + hb - axis.dot(self.t), support: vb }
    }

    /// Face `g` of b: minus its normal, and a's support along it (searched as in `face_a`).
    pub(super) fn face_b(&self, g: u32, near: Option<u32>) -> Facet {
        let normal = self.b.face_normals[g as usize];
        let nb = self.r * normal;
        let (va, _) = near.map_or_else(|| self.a.support_vertex(-nb), |v| self.a.support_from(-nb, v as usize));
        self.face_b_at(g, normal, self.b.face_offsets[g as usize], va as u32, self.a.vertices[va])
    }

    /// Face `g` of b (outward normal `normal` and plane offset `offset` in b's frame) against
    /// a's vertex `va` at `x` as its support: the facet of `face_b` when `va` is a's support.
    pub(super) fn face_b_at(&self, g: u32, normal: Vec3, offset: f64, va: u32, x: Vec3) -> Facet {
        let nb = self.r * normal;
        Facet { feature: Feature::FaceB(g), axis: -nb, overlap: x.dot(-nb) + nb.dot(self.t) + offset, support: va }
    }

    /// Edge `e` of a (body frame).
    pub(super) fn edge_a(&self, e: u32) -> Edge {
        Edge::of(&self.a.edges[e as usize], e)
    }

    /// Edge `e` of b, in a's frame.
    pub(super) fn edge_b(&self, e: u32) -> Edge {
        self.placed(Edge::of(&self.b.edges[e as usize], e))
    }

    /// An edge of b given in b's frame, in a's frame.
    pub(super) fn placed(&self, e: Edge) -> Edge {
        Edge { index: e.index, n0: self.r * e.n0, n1: self.r * e.n1, direction: self.r * e.direction, inverse_length: e.inverse_length, point: self.r * e.point + self.t }
    }

    /// The rotation of b's frame into a's and b's origin in a's frame.
    pub(super) fn pose(&self) -> (Mat3, Vec3) {
        (self.r, self.t)
    }

    /// The two shapes.
    pub(super) fn shapes(&self) -> (&'a ContactShape, &'a ContactShape) {
        (self.a, self.b)
    }
    /// The facet's axis and overlap, the other body's support searched from vertex `near` if
    /// given; `None` for an edge pair that is not a facet.
    pub fn evaluate(&self, feature: Feature, near: Option<u32>) -> Option<Facet> {
        match feature {
            Feature::Unknown => None,
            Feature::FaceA(f) => Some(self.face_a(f, near)),
            Feature::FaceB(g) => Some(self.face_b(g, near)),
            Feature::Edges(ea, eb) => edge_pair(&self.edge_a(ea), &self.edge_b(eb)),
        }
    }

    /// The middle of the overlap at `facet` (a's frame): for a face, the other body's deepest
    /// vertex moved back half the overlap; for an edge pair, the midpoint of the closest points
    /// of the two edges.
    pub fn witness_mid(&self, facet: &Facet) -> Vec3 {
        match facet.feature {
            Feature::FaceA(_) => self.witness_mid_at(facet, [self.b.vertices[facet.support as usize]; 2], [Vec3::ZERO; 2]),
            Feature::FaceB(_) => self.witness_mid_at(facet, [self.a.vertices[facet.support as usize]; 2], [Vec3::ZERO; 2]),
            Feature::Edges(ea, eb) => {
                let ends = |shape: &ContactShape, e: u32| shape.topology.edge_vertices[e as usize].map(|v| shape.vertices[v as usize]);
                self.witness_mid_at(facet, ends(self.a, ea), ends(self.b, eb))
            }
            Feature::Unknown => Vec3::ZERO,
        }
    }

    /// [`Self::witness_mid`] from the points it reads, each in its body's frame: for a face of
    /// a, `first[0]` is b's support vertex; for a face of b, a's; for an edge pair, `first` and
    /// `second` are the end points of a's and b's edge (lower vertex index first).
    pub(super) fn witness_mid_at(&self, facet: &Facet, first: [Vec3; 2], second: [Vec3; 2]) -> Vec3 {
        match facet.feature {
            Feature::FaceA(_) => (self.r * first[0] + self.t) + facet.axis * (0.5 * facet.overlap),
            Feature::FaceB(_) => first[0] - facet.axis * (0.5 * facet.overlap),
            Feature::Edges(..) => {
                let [a0, a1] = first;
                let [b0, b1] = second.map(|p| self.r * p + self.t);
                let (on_a, on_b) = closest_points_segment_segment_with_locations_nD((&a0, &a1), (&b0, &b1));
                (Segment::new(a0, a1).point_at(&on_a) + Segment::new(b0, b1).point_at(&on_b)) * 0.5
            }
            Feature::Unknown => Vec3::ZERO,
        }
    }
}

/// An edge with what the Minkowski-face test needs, in one body's frame (a's, once placed):
/// its two faces' outward normals, their cross product (along the edge) with its inverse
/// length, and one end point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Edge {
    index: u32,
    n0: Vec3,
    n1: Vec3,
    direction: Vec3,
    inverse_length: f64,
    point: Vec3,
}

impl Edge {
    /// Edge `index` from its record, in its body's frame.
    pub(super) fn of(record: &EdgeRecord, index: u32) -> Edge {
        Edge { index, n0: record.normals[0], n1: record.normals[1], direction: record.direction, inverse_length: record.inverse_length, point: record.point }
    }

    /// Its first end point.
    pub(super) fn point(&self) -> Vec3 {
        self.point
    }
}

/// The outcome of the Minkowski-face test of two edges, and how far it is from changing.
pub(super) struct EdgeTest {
    /// The two edges (a's, b's).
    pub(super) edges: (u32, u32),
    /// The facet, if the edges' arcs cross.
    pub(super) facet: Option<Facet>,
    /// The least change of rotation of b relative to a (Frobenius norm of ΔR) at which the
    /// outcome can change: each product of the test keeps its sign while both its factors do,
    /// and a factor n_b·u_a (n_a·R u_b) changes by at most ‖ΔR‖ |u_a| (‖ΔR‖ |u_b|).
    pub(super) turn: f64,
    /// The sine of the angle between the edges (computed for a facet only, 0 otherwise).
    pub(super) sine: f64,
    /// The distance between the two edges' points (0 unless a facet).
    pub(super) spread: f64,
}

/// The Minkowski-face test of edge `a` of body a and edge `b` of body b, both in a's frame:
/// their arcs on the Gauss map cross (each arc joins the normals of the edge's two faces, b's
/// negated) if b's normals lie on opposite sides of the plane of a's arc, a's on opposite
/// sides of that of b's, and the arcs in the same hemisphere (Gregorius, GDC 2013), written
/// with the edge directions u = n0 × n1: (b0·u_a)(b1·u_a) < 0, (a0·u_b)(a1·u_b) < 0,
/// (b0·u_a)(a1·u_b) < 0. The axis u_a × u_b is turned to a's side of the arc (towards n0 + n1
/// of a); the overlap is then axis · (p_a − p_b), the two edges being the supports along it.
pub(super) fn edge_test(a: &Edge, b: &Edge) -> EdgeTest {
    let (b0, b1) = (b.n0.dot(a.direction), b.n1.dot(a.direction));
    let (a0, a1) = (a.n0.dot(b.direction), a.n1.dot(b.direction));
    // The rotation at which each factor may change its sign.
    let (tb0, tb1, ta0, ta1) = (b0.abs() * a.inverse_length, b1.abs() * a.inverse_length, a0.abs() * b.inverse_length, a1.abs() * b.inverse_length);
    let (crossing_b, crossing_a, same_side) = (b0 * b1 < 0.0, a0 * a1 < 0.0, b0 * a1 < 0.0);
    if !(crossing_b && crossing_a && same_side) {
        // Not a facet while one failing condition keeps failing.
        let failing = |holds: bool, t: f64| if holds { 0.0 } else { t };
        let turn = failing(crossing_b, tb0.min(tb1)).max(failing(crossing_a, ta0.min(ta1))).max(failing(same_side, tb0.min(ta1)));
        return EdgeTest { edges: (a.index, b.index), facet: None, turn, sine: 0.0, spread: 0.0 };
    }
    let turn = tb0.min(tb1).min(ta0).min(ta1);
    let cross = a.direction.cross(b.direction);
    let sine = cross.length() * a.inverse_length * b.inverse_length;
    let Some(axis) = cross.try_normalize() else {
        return EdgeTest { edges: (a.index, b.index), facet: None, turn: 0.0, sine, spread: 0.0 };
    };
    let axis = if axis.dot(a.n0 + a.n1) < 0.0 { -axis } else { axis };
    let facet = Facet { feature: Feature::Edges(a.index, b.index), axis, overlap: axis.dot(a.point - b.point), support: 0 };
    EdgeTest { edges: (a.index, b.index), facet: Some(facet), turn, sine, spread: (a.point - b.point).length() }
}

/// [`edge_test`]'s facet.
pub(super) fn edge_pair(a: &Edge, b: &Edge) -> Option<Facet> {
    edge_test(a, b).facet
}

/// The least overlap over every face of a, every face of b and every edge pair that is a
/// facet: the separating-axis theorem by brute force (tests only).
#[cfg(test)]
pub(crate) fn brute_force(frame: &PairFrame) -> f64 {
    let faces_a = (0..frame.a.face_normals.len()).map(|f| Feature::FaceA(f as u32));
    let faces_b = (0..frame.b.face_normals.len()).map(|g| Feature::FaceB(g as u32));
    let (na, nb) = (frame.a.topology.edge_vertices.len() as u32, frame.b.topology.edge_vertices.len() as u32);
    let edges = (0..na).flat_map(|ea| (0..nb).map(move |eb| Feature::Edges(ea, eb)));
    faces_a.chain(faces_b).chain(edges).filter_map(|f| frame.evaluate(f, None)).map(|f| f.overlap).fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{random_rock, RockParams};
    use crate::math::Rot3;

    fn rock(seed: u64, size: f64) -> ContactShape {
        ContactShape::new(&random_rock(size, seed, &RockParams::default()).unwrap()).unwrap()
    }

    fn turn(k: f64) -> Rot3 {
        Rot3::from_rotation_z(k * 0.7) * Rot3::from_rotation_y(k * 1.9) * Rot3::from_rotation_x(k * 0.3)
    }

    fn edge(n0: Vec3, n1: Vec3) -> Edge {
        let direction = n0.cross(n1);
        Edge { index: 0, n0, n1, direction, inverse_length: 1.0 / direction.length(), point: Vec3::ZERO }
    }

    #[test]
    fn two_edges_are_a_facet_when_their_arcs_cross() {
        // a's arc runs from +x over +z to (−1, 0, 1); the arc of b's negated normals lies over
        // +z in the y–z plane (the arcs cross at +z: a facet with axis +z); b turned upside
        // down, its negated arc lies over −z, which a's arc misses.
        let a = edge(Vec3::X, Vec3::new(-1.0, 0.0, 1.0).normalize());
        let b = edge(-Vec3::new(0.0, 1.0, 1.0).normalize(), -Vec3::new(0.0, -1.0, 1.0).normalize());
        let facet = edge_pair(&a, &b).expect("a facet");
        assert!((facet.axis - Vec3::Z).length() < 1e-15);
        assert!(edge_pair(&a, &edge(-b.n0, -b.n1)).is_none());
        assert!(edge_pair(&a, &edge(b.n1, b.n0)).is_some(), "the order of an edge's faces does not matter");
    }

    #[test]
    fn an_edge_pair_test_keeps_its_outcome_for_turns_below_its_bound() {
        // Every edge of a against every edge of b at a random relative rotation, then b turned
        // further by a random rotation with ‖ΔR‖ just below the test's bound.
        let (a, b) = (rock(3, 0.2), rock(4, 0.2));
        let (mut tested, mut facets) = (0, 0);
        for k in 0..4 {
            let r0 = turn(k as f64 + 0.25);
            let frame = PairFrame::new(&a, &b, Mat3::from_quat(r0), Vec3::ZERO);
            for ea in 0..a.edges.len() as u32 {
                for eb in (0..b.edges.len() as u32).step_by(3) {
                    let test = edge_test(&frame.edge_a(ea), &frame.edge_b(eb));
                    // ‖M − I‖_F = 2√2 sin(φ/2) for a rotation M by φ.
                    if !(test.turn < 2.0 * 2f64.sqrt()) || test.turn == 0.0 {
                        continue;
                    }
                    let phi = 2.0 * (0.999 * test.turn / (2.0 * 2f64.sqrt())).asin();
                    let spin = Rot3::from_axis_angle(turn(ea as f64 + 0.1 * eb as f64) * Vec3::X, phi);
                    let turned = PairFrame::new(&a, &b, Mat3::from_quat(spin * r0), Vec3::ZERO);
                    let after = edge_test(&turned.edge_a(ea), &turned.edge_b(eb));
                    assert_eq!(after.facet.is_some(), test.facet.is_some(), "edges {ea}, {eb}: bound {}", test.turn);
                    tested += 1;
                    facets += usize::from(test.facet.is_some());
                }
            }
        }
        assert!(tested > 10000 && facets > 100, "{tested} pairs tested, {facets} of them facets");
    }

}
