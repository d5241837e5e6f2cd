//! The two faces of a touching pair's contact point (the reference face and the incident face
//! it clips, see `contact_point`), kept in the pair with the points they are computed
//! from, so that while the pair keeps the same two faces its contact point reads nothing of
//! the shapes (on a bed of thousands of shapes each read of a face loop and its vertices is a
//! cache miss). Faces of up to [`KEPT_LOOP`] vertices are kept (every face of a default rock
//! is a triangle); larger ones are read from their shapes each time. The reference face is kept
//! with its side planes, which the clip of every step reads (computing them took 16 % of
//! `Depth`'s narrow phase of a touching pair, `examples/contact_bench`).
use super::shape::ContactShape;
use crate::math::Vec3;

/// Most vertices of a kept face loop.
pub const KEPT_LOOP: usize = 4;

/// A face's vertex loop, in its body's frame.
pub trait FaceLoop {
    /// Its vertices, in loop order.
    fn vertex_count(&self) -> usize;
    /// Vertex `k` of the loop.
    fn vertex(&self, k: usize) -> Vec3;
    /// `plane(k, side, offset)` for each side plane k of the face in order, while it returns
    /// true (returns whether it always did): the plane through its edge from vertex k to k + 1
    /// perpendicular to the face of outward unit normal `normal`, as its unit outward normal
    /// and offset ([`side_planes`]).
    fn each_side(&self, normal: Vec3, plane: impl FnMut(usize, Vec3, f64) -> bool) -> bool {
        side_planes(self, normal, plane)
    }
}

/// [`FaceLoop::each_side`] computed from the loop's vertices: side k is s = (q − p) × n through
/// p (p, q the edge's ends, n the face's normal), turned outward (away from c, the mean of the
/// vertices) and normalised, offset s·p.
fn side_planes<L: FaceLoop + ?Sized>(face: &L, normal: Vec3, mut plane: impl FnMut(usize, Vec3, f64) -> bool) -> bool {
    let count = face.vertex_count();
    let centre = (0..count).map(|k| face.vertex(k)).fold(Vec3::ZERO, |s, p| s + p) / count as f64;
    (0..count).all(|k| {
        let (p, q) = (face.vertex(k), face.vertex((k + 1) % count));
        let mut side = (q - p).cross(normal);
        if side.dot(centre - p) > 0.0 {
            side = -side;
        }
        let side = side.normalize_or_zero();
        plane(k, side, side.dot(p))
    })
}

/// Face `face` of `shape`, read from the shape.
pub struct ShapeFace<'s> {
    /// The shape.
    pub shape: &'s ContactShape,
    /// The face.
    pub face: usize,
}

impl FaceLoop for ShapeFace<'_> {
    fn vertex_count(&self) -> usize {
        self.shape.face(self.face).len()
    }

    fn vertex(&self, k: usize) -> Vec3 {
        self.shape.vertices[self.shape.face(self.face)[k]]
    }
}

/// A face loop kept by value.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KeptLoop {
    count: u8,
    points: [Vec3; KEPT_LOOP],
}

impl KeptLoop {
    /// A copy of `face`, `None` if it has more than [`KEPT_LOOP`] vertices.
    fn of(face: &ShapeFace) -> Option<KeptLoop> {
        let count = face.vertex_count();
        (count <= KEPT_LOOP).then(|| KeptLoop { count: count as u8, points: std::array::from_fn(|k| if k < count { face.vertex(k) } else { Vec3::ZERO }) })
    }
}

impl FaceLoop for KeptLoop {
    fn vertex_count(&self) -> usize {
        self.count as usize
    }

    fn vertex(&self, k: usize) -> Vec3 {
        self.points[k]
    }
}

/// A reference face's loop kept by value with its side planes (as [`side_planes`] makes them).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KeptReference {
    face: KeptLoop,
    sides: [(Vec3, f64); KEPT_LOOP],
}

impl KeptReference {
    fn of(face: KeptLoop, normal: Vec3) -> KeptReference {
        let mut sides = [(Vec3::ZERO, 0.0); KEPT_LOOP];
        side_planes(&face, normal, |k, side, offset| {
            sides[k] = (side, offset);
            true
        });
        KeptReference { face, sides }
    }
}

impl FaceLoop for KeptReference {
    fn vertex_count(&self) -> usize {
        self.face.vertex_count()
    }

    fn vertex(&self, k: usize) -> Vec3 {
        self.face.vertex(k)
    }

    /// The kept planes (of the kept normal, which is the only one `normal` can be).
    fn each_side(&self, _normal: Vec3, mut plane: impl FnMut(usize, Vec3, f64) -> bool) -> bool {
        self.sides[..self.face.vertex_count()].iter().enumerate().all(|(k, &(side, offset))| plane(k, side, offset))
    }
}

/// Which faces give the contact point: the reference face (of a if `reference_is_a`) and the
/// incident face of the other body.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FaceChoice {
    /// Whether the reference face is a's.
    pub reference_is_a: bool,
    /// The reference face.
    pub reference: u32,
    /// The incident face.
    pub incident: u32,
}

/// The reference face's plane, its loop with its side planes and the incident loop, kept for
/// one [`FaceChoice`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KeptFaces {
    /// `None`: nothing kept.
    choice: Option<FaceChoice>,
    /// The reference face's outward normal and plane offset, in its body's frame.
    normal: Vec3,
    offset: f64,
    reference: KeptReference,
    incident: KeptLoop,
}

impl KeptFaces {
    /// The kept faces of `choice`, read from the shapes first if other faces are kept (the
    /// reference face of `reference`, the incident face of `incident`); `None` if a face has
    /// more than [`KEPT_LOOP`] vertices (nothing is kept then).
    pub fn get(&mut self, choice: FaceChoice, reference: &ContactShape, incident: &ContactShape) -> Option<(Vec3, f64, &KeptReference, &KeptLoop)> {
        if self.choice != Some(choice) {
            let (r, i) = (choice.reference as usize, choice.incident as usize);
            let loops = KeptLoop::of(&ShapeFace { shape: reference, face: r }).zip(KeptLoop::of(&ShapeFace { shape: incident, face: i }));
            *self = match loops {
                Some((reference_loop, incident_loop)) => {
                    let normal = reference.face_normals[r];
                    KeptFaces { choice: Some(choice), normal, offset: reference.face_offsets[r], reference: KeptReference::of(reference_loop, normal), incident: incident_loop }
                }
                None => KeptFaces::default(),
            };
        }
        self.choice.map(|_| (self.normal, self.offset, &self.reference, &self.incident))
    }
}
