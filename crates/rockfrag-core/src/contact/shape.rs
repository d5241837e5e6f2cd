//! A body's convex shape prepared for the narrow phase: flat arrays in the body frame
//! (centroid at the origin, principal axes), the edges in records of what the facets read, and
//! the support function (max over vertices of v·d) and most aligned face (max over face
//! normals of n·d) as [`Scan`]s. The support function is also the [`SupportMap`] that parry's
//! GJK/EPA call (faster than parry's own hull, which scans an array of points with a branch per
//! point).
use super::scan::{Leaders, Scan};
use super::topology::Topology;
use crate::geometry::ConvexPolyhedron;
use crate::math::Vec3;
use parry3d_f64::shape::SupportMap;

/// An edge with what the facets of the narrow phase read of it, in one record (112 bytes) instead of five
/// arrays: the walk visits edges in no order, and each array read would be a cache miss.
#[derive(Clone, Copy, Debug)]
pub struct EdgeRecord {
    /// Outward normals of its two faces.
    pub normals: [Vec3; 2],
    /// normals[0] × normals[1]: along the edge (not unit).
    pub direction: Vec3,
    /// 1 / |direction|.
    pub inverse_length: f64,
    /// Its first end vertex.
    pub point: Vec3,
    /// Its two faces.
    pub faces: [u32; 2],
    /// Its end vertices (`point` is the first).
    pub ends: [u32; 2],
}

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
    /// Edges, and the faces and vertices they join.
    pub topology: Topology,
    /// Each edge in one record of what the feature walk reads of it.
    pub edges: Vec<EdgeRecord>,
    vertex_scan: Scan,
    face_scan: Scan,
}

impl ContactShape {
    /// From a polyhedron given in its body frame. `None` with fewer than 4 vertices or an
    /// open surface.
    pub fn new(shape: &ConvexPolyhedron) -> Option<Self> {
        let mut face_starts = vec![0];
        let mut face_vertices = Vec::new();
        for face in shape.faces() {
            face_vertices.extend(face.iter().map(|&v| v as usize));
            face_starts.push(face_vertices.len());
        }
        let vertices = shape.vertices().to_vec();
        if vertices.len() < 4 {
            return None;
        }
        let bounding_radius = vertices.iter().map(|v| v.length()).fold(0.0, f64::max);
        let face_normals = shape.face_normals().to_vec();
        let topology = Topology::new(vertices.len(), &face_starts, &face_vertices)?;
        let edges = topology
            .edge_faces
            .iter()
            .zip(&topology.edge_vertices)
            .map(|(&faces, &ends)| {
                let normals = faces.map(|f| face_normals[f as usize]);
                let direction = normals[0].cross(normals[1]);
                EdgeRecord { normals, direction, inverse_length: 1.0 / direction.length(), point: vertices[ends[0] as usize], faces, ends }
            })
            .collect();
        Some(ContactShape {
            topology,
            edges,
            vertex_scan: Scan::new(&vertices),
            face_scan: Scan::new(&face_normals),
            face_normals,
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
        self.vertex_scan.argmax(d).1
    }

    /// The vertex index maximising v · d (the lowest index among equal maxima) and v · d.
    pub fn support_vertex(&self, d: Vec3) -> (usize, f64) {
        self.vertex_scan.argmax(d)
    }

    /// The vertex maximising v · d and v · d, found by climbing from vertex `start` to a
    /// neighbour of larger v · d while there is one. On a convex polyhedron a vertex with no
    /// larger neighbour is a maximum (the simplex method's argument), so the value is that of
    /// [`Self::support_vertex`]; among equal maxima the vertex may differ. Cheaper than the
    /// scan when `start` is close (the support of a nearby direction).
    pub fn support_from(&self, d: Vec3, start: usize) -> (usize, f64) {
        let (mut v, mut best) = (start, self.vertices[start].dot(d));
        loop {
            let mut next = v;
            for &w in self.topology.vertex_neighbours(v) {
                let x = self.vertices[w as usize].dot(d);
                if x > best {
                    (best, next) = (x, w as usize);
                }
            }
            if next == v {
                return (v, best);
            }
            v = next;
        }
    }

    /// The least turn of the direction `d` (unit, |Δd| ≤ the turn) at which a neighbour of
    /// vertex `v` could reach v's v · d: the least (v − w) · d / |v − w| over its neighbours w
    /// (each difference changes by at most |v − w| |Δd|). While d turns less, `v` stays the
    /// only maximum of its neighbourhood, and so (convexity) the support vertex.
    pub fn support_turn(&self, v: usize, d: Vec3) -> f64 {
        let p = self.vertices[v];
        self.topology.vertex_neighbours(v).iter().map(|&w| p - self.vertices[w as usize]).map(|e| e.dot(d) / e.length()).fold(f64::INFINITY, f64::min)
    }

    /// The face whose normal is most aligned with `d` (body frame; the lowest index among
    /// equal alignments), with its alignment n·d.
    pub fn most_aligned_face(&self, d: Vec3) -> (usize, f64) {
        self.face_scan.argmax(d)
    }

    /// [`Self::most_aligned_face`] (the same face and alignment), the runner-up face and the
    /// third largest alignment, in one scan ([`Scan::leaders`]).
    pub fn most_aligned_faces(&self, d: Vec3) -> Leaders {
        self.face_scan.leaders(d)
    }
}

impl SupportMap for ContactShape {
    fn local_support_point(&self, dir: Vec3) -> Vec3 {
        self.vertices[self.support_vertex(dir).0]
    }
}

/// The box a × b × c centred on the origin (test fixture).
#[cfg(test)]
pub fn cuboid(a: f64, b: f64, c: f64) -> ConvexPolyhedron {
    let pts: Vec<Vec3> = (0..8).map(|i| Vec3::new(a * ((i & 1) as f64 - 0.5), b * (((i >> 1) & 1) as f64 - 0.5), c * (((i >> 2) & 1) as f64 - 0.5))).collect();
    ConvexPolyhedron::from_points(&pts).expect("box")
}

/// Uniform numbers in [−0.5, 0.5) from a linear congruential generator (test fixture).
#[cfg(test)]
pub fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::kept_scans::AlignedFace;

    #[test]
    fn support_and_aligned_face_are_the_first_of_largest_projection() {
        let prism = [(0.0, 0.0), (1.0, 0.0), (0.3, 0.8)].iter().flat_map(|&(x, y)| [Vec3::new(x, y, 0.0), Vec3::new(x, y, 2.0)]).collect::<Vec<_>>();
        let shapes = [cuboid(1.0, 2.0, 3.0), ConvexPolyhedron::from_points(&prism).unwrap()];
        let mut next = uniform(7);
        let mut reuses = 0;
        for k in 0..1000 {
            // The prism's 6 vertices leave padding lanes; axis directions make vertices tie.
            let shape = ContactShape::new(&shapes[k % 2]).unwrap();
            let d = if k % 5 < 2 { [Vec3::X, -Vec3::Y, Vec3::Z, -Vec3::X, -Vec3::Z][(k / 5) % 5] } else { Vec3::new(next(), next(), next()) };
            let dots: Vec<f64> = shape.vertices.iter().map(|v| v.dot(d)).collect();
            let max = dots.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let first = dots.iter().position(|&x| x == max).unwrap();
            assert_eq!(shape.support_vertex(d), (first, max), "direction {d:?}");
            let alignments: Vec<f64> = shape.face_normals.iter().map(|n| n.dot(d)).collect();
            let best = alignments.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let f = alignments.iter().position(|&x| x == best).unwrap();
            assert_eq!(shape.most_aligned_face(d), (f, best), "direction {d:?}");
            assert_leaders(&shape, d);
            // Kept from a nearby direction, the face and alignment are the scan's.
            let mut kept = AlignedFace::default();
            shape.most_aligned_face_kept((d + Vec3::new(next(), next(), next()) * 0.01).normalize(), &mut kept);
            let reused = kept;
            assert_eq!(shape.most_aligned_face_kept(d.normalize(), &mut kept), shape.most_aligned_face(d.normalize()));
            reuses += usize::from(kept == reused);
        }
        assert!(reuses > 100 && reuses < 1000, "{reuses} of 1000 queries reused the kept face: both ways must be tested");
    }

    /// The leading faces along `d` are the scan's best face (bit for bit), the best of the
    /// others and the best alignment of the rest (−0 and +0 tie: which of them comes out is
    /// the order's, as with `f64::max`).
    fn assert_leaders(shape: &ContactShape, d: Vec3) {
        let alignments: Vec<f64> = shape.face_normals.iter().map(|n| n.dot(d)).collect();
        let top = shape.most_aligned_faces(d);
        let ((f, best), (g, second)) = (top.first, top.second);
        let (scan_f, scan_best) = shape.most_aligned_face(d);
        assert!((f, best.to_bits()) == (scan_f, scan_best.to_bits()), "direction {d:?}: {top:?}");
        let best_of = |skip: &[usize]| alignments.iter().enumerate().filter(|(h, _)| !skip.contains(h)).map(|(_, &x)| x).fold(f64::NEG_INFINITY, f64::max);
        assert!(g != f && alignments[g] == second && second == best_of(&[f]), "direction {d:?}: {top:?}");
        assert!(top.third == best_of(&[f, g]), "direction {d:?}: {top:?}");
    }

    #[test]
    fn the_leading_faces_are_the_best_three_on_rocks() {
        // Rocks of 60 vertices (their faces leave padding lanes or not), random directions and
        // each face's own normal (face 0 among them: the padding repeats it).
        let mut next = uniform(3);
        for seed in 0..6 {
            let shape = ContactShape::new(&crate::geometry::random_rock(0.2, seed, &crate::geometry::RockParams::default()).unwrap()).unwrap();
            let directions: Vec<Vec3> = shape.face_normals.iter().copied().chain((0..300).map(|_| Vec3::new(next(), next(), next()))).collect();
            for d in directions {
                assert_leaders(&shape, d);
            }
        }
    }

    #[test]
    fn the_support_vertex_stays_for_turns_below_its_bound() {
        let shape = ContactShape::new(&crate::geometry::random_rock(0.2, 9, &crate::geometry::RockParams::default()).unwrap()).unwrap();
        let mut next = uniform(3);
        for _ in 0..2000 {
            let d = Vec3::new(next(), next(), next()).normalize();
            let (v, _) = shape.support_vertex(d);
            let bound = shape.support_turn(v, d);
            assert!(bound >= 0.0);
            // d turned by just less than the bound, towards a random side.
            let side = Vec3::new(next(), next(), next()).reject_from(d).normalize();
            let phi = 2.0 * (0.999 * bound.min(1.0) / 2.0).asin();
            let turned = d * phi.cos() + side * phi.sin();
            assert_eq!(shape.support_vertex(turned).0, v, "bound {bound}");
        }
    }
}
