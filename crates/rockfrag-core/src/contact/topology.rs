//! Adjacency of a contact shape's boundary: each edge with its two end vertices and its two
//! faces, the edges of each face (in loop order) and the edges around each vertex, in flat
//! compressed arrays. The feature walk of the narrow phase steps from face to neighbouring face
//! and edge pair through them. Hand-written: parry's convex
//! polyhedron keeps a similar structure but only for its own triangulated hull.
use std::collections::HashMap;

/// Boundary adjacency of a closed convex polyhedron given by its face loops.
#[derive(Clone, Debug, Default)]
pub struct Topology {
    /// End vertices of each edge (lower index first).
    pub edge_vertices: Vec<[u32; 2]>,
    /// The two faces sharing each edge.
    pub edge_faces: Vec<[u32; 2]>,
    face_edge_starts: Vec<u32>,
    face_edges: Vec<u32>,
    vertex_edge_starts: Vec<u32>,
    vertex_edges: Vec<u32>,
    /// The vertex at the other end of each of `vertex_edges`.
    vertex_neighbours: Vec<u32>,
}

impl Topology {
    /// From face loops (`face_vertices[face_starts[f]..face_starts[f + 1]]`) over `vertex_count`
    /// vertices. `None` if an edge does not have exactly two faces (not a closed surface).
    pub fn new(vertex_count: usize, face_starts: &[usize], face_vertices: &[usize]) -> Option<Topology> {
        let mut index: HashMap<(usize, usize), usize> = HashMap::new();
        let mut edge_vertices = Vec::new();
        let mut edge_faces: Vec<[u32; 2]> = Vec::new();
        let mut sides = Vec::new();
        let mut face_edges = Vec::with_capacity(face_vertices.len());
        for f in 0..face_starts.len() - 1 {
            let face = &face_vertices[face_starts[f]..face_starts[f + 1]];
            for (k, &v) in face.iter().enumerate() {
                let w = face[(k + 1) % face.len()];
                let key = (v.min(w), v.max(w));
                let e = *index.entry(key).or_insert_with(|| {
                    edge_vertices.push([key.0 as u32, key.1 as u32]);
                    edge_faces.push([f as u32; 2]);
                    sides.push(0u8);
                    edge_vertices.len() - 1
                });
                if sides[e] == 2 {
                    return None;
                }
                edge_faces[e][sides[e] as usize] = f as u32;
                sides[e] += 1;
                face_edges.push(e as u32);
            }
        }
        if sides.iter().any(|&s| s != 2) {
            return None;
        }
        let face_edge_starts = face_starts.iter().map(|&s| s as u32).collect();
        let mut vertex_edges: Vec<Vec<u32>> = vec![Vec::new(); vertex_count];
        for (e, [v, w]) in edge_vertices.iter().enumerate() {
            vertex_edges[*v as usize].push(e as u32);
            vertex_edges[*w as usize].push(e as u32);
        }
        let mut vertex_edge_starts = vec![0u32];
        for list in &vertex_edges {
            vertex_edge_starts.push(vertex_edge_starts.last().unwrap() + list.len() as u32);
        }
        let vertex_neighbours = vertex_edges.iter().enumerate().flat_map(|(v, list)| list.iter().map(move |&e| (v, e))).map(|(v, e)| {
            let [p, q] = edge_vertices[e as usize];
            if p as usize == v { q } else { p }
        });
        let vertex_neighbours = vertex_neighbours.collect();
        Some(Topology { edge_vertices, edge_faces, face_edge_starts, face_edges, vertex_edge_starts, vertex_edges: vertex_edges.concat(), vertex_neighbours })
    }

    /// Edges of face `f`, in the order of its vertex loop.
    pub fn face_edges(&self, f: usize) -> &[u32] {
        &self.face_edges[self.face_edge_starts[f] as usize..self.face_edge_starts[f + 1] as usize]
    }

    /// Edges meeting at vertex `v`.
    pub fn vertex_edges(&self, v: usize) -> &[u32] {
        &self.vertex_edges[self.vertex_edge_starts[v] as usize..self.vertex_edge_starts[v + 1] as usize]
    }

    /// The vertices joined to vertex `v` by an edge (in the order of `vertex_edges(v)`).
    pub fn vertex_neighbours(&self, v: usize) -> &[u32] {
        &self.vertex_neighbours[self.vertex_edge_starts[v] as usize..self.vertex_edge_starts[v + 1] as usize]
    }

}

#[cfg(test)]
mod tests {
    use crate::contact::shape::{cuboid, ContactShape};

    #[test]
    fn a_box_has_twelve_edges_with_two_faces_and_three_at_each_corner() {
        let shape = ContactShape::new(&cuboid(1.0, 2.0, 3.0)).unwrap();
        let t = &shape.topology;
        assert_eq!(t.edge_vertices.len(), 12);
        for f in 0..6 {
            assert_eq!(t.face_edges(f).len(), 4);
            for &e in t.face_edges(f) {
                let [f0, f1] = t.edge_faces[e as usize].map(|g| g as usize);
                assert!(f0 != f1 && (f0 == f || f1 == f));
                let g = f0 + f1 - f;
                assert!(shape.face_normals[f].dot(shape.face_normals[g]).abs() < 1e-12, "neighbouring faces of a box are perpendicular");
            }
        }
        for v in 0..8 {
            let edges = t.vertex_edges(v);
            assert_eq!(edges.len(), 3);
            assert!(edges.iter().all(|&e| t.edge_vertices[e as usize].contains(&(v as u32))));
            for (&e, &w) in edges.iter().zip(t.vertex_neighbours(v)) {
                assert!(t.edge_vertices[e as usize].contains(&w) && w as usize != v);
            }
        }
    }
}
