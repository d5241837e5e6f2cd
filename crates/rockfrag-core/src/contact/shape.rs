//! A body's convex shape prepared for the narrow phase: flat arrays in the body frame
//! (centroid at the origin, principal axes), plus the parry hull used by GJK/EPA.
use crate::geometry::ConvexPolyhedron;
use crate::math::Vec3;
use parry3d_f64::shape::ConvexPolyhedron as ParryHull;

/// Contact data of one shape, body frame.
#[derive(Clone, Debug)]
pub struct ContactShape {
    /// Vertices.
    pub vertices: Vec<Vec3>,
    /// Outward unit normal of each face.
    pub face_normals: Vec<Vec3>,
    /// Plane offset of each face: points x on face f satisfy n_f · x = offset_f.
    pub face_offsets: Vec<f64>,
    /// Face f's vertex loop is `face_vertices[face_starts[f]..face_starts[f + 1]]`.
    pub face_starts: Vec<usize>,
    /// Concatenated vertex loops of all faces.
    pub face_vertices: Vec<usize>,
    /// Largest distance of a vertex from the origin (the centroid).
    pub bounding_radius: f64,
    /// The same hull for parry's GJK/EPA.
    pub hull: ParryHull,
}

impl ContactShape {
    /// From a polyhedron given in its body frame. `None` if parry cannot hull the vertices.
    pub fn new(shape: &ConvexPolyhedron) -> Option<Self> {
        let mut face_starts = vec![0];
        let mut face_vertices = Vec::new();
        for face in shape.faces() {
            face_vertices.extend(face.iter().map(|&v| v as usize));
            face_starts.push(face_vertices.len());
        }
        let vertices = shape.vertices().to_vec();
        let bounding_radius = vertices.iter().map(|v| v.length()).fold(0.0, f64::max);
        Some(ContactShape {
            hull: ParryHull::from_convex_hull(&vertices)?,
            face_normals: shape.face_normals().to_vec(),
            face_offsets: shape.face_offsets().to_vec(),
            face_starts,
            face_vertices,
            bounding_radius,
            vertices,
        })
    }

    /// Vertex loop of face `f`.
    pub fn face(&self, f: usize) -> &[usize] {
        &self.face_vertices[self.face_starts[f]..self.face_starts[f + 1]]
    }

    /// max over vertices of v · d (body frame).
    pub fn support(&self, d: Vec3) -> f64 {
        self.vertices.iter().fold(f64::NEG_INFINITY, |m, v| m.max(v.dot(d)))
    }

    /// The face whose normal is most aligned with `d` (body frame), with its alignment n·d.
    pub fn most_aligned_face(&self, d: Vec3) -> (usize, f64) {
        self.face_normals.iter().enumerate().fold((0, f64::NEG_INFINITY), |best, (f, n)| {
            let a = n.dot(d);
            if a > best.1 { (f, a) } else { best }
        })
    }
}

/// The box a × b × c centred on the origin (test fixture).
#[cfg(test)]
pub fn cuboid(a: f64, b: f64, c: f64) -> ConvexPolyhedron {
    let pts: Vec<Vec3> = (0..8).map(|i| Vec3::new(a * ((i & 1) as f64 - 0.5), b * (((i >> 1) & 1) as f64 - 0.5), c * (((i >> 2) & 1) as f64 - 0.5))).collect();
    ConvexPolyhedron::from_points(&pts).expect("box")
}
