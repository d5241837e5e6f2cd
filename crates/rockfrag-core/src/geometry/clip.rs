//! Exact clipping of a convex polyhedron by a half-space {x : n·x ≤ offset}.
//!
//! Written by hand: parry's `TriMesh::split` re-triangulates and loses volume across repeated
//! cuts. Here every face loop is clipped (Sutherland–Hodgman on the polygon), each cut edge
//! gets one new vertex shared by both faces that use it, and the cap face is chained from the
//! segments the clipped faces leave on the plane. The two halves of a cut compute the same
//! new vertices bit for bit (same edge key, t = s_a / (s_a − s_b)), so their volumes add up
//! to the whole to round-off, and kept faces keep their exact planes.
use super::polyhedron::ConvexPolyhedron;
use crate::math::Vec3;

/// Vertices within CLIP_TOL · max |vertex| of the plane count as on it.
const CLIP_TOL: f64 = 1e-12;

/// What a half-space does to a polyhedron.
pub(crate) enum ClipOutcome {
    /// Nothing is cut off.
    Unchanged,
    /// Nothing (of positive volume) is left.
    Empty,
    /// A proper part is left.
    Clipped(ConvexPolyhedron),
}

impl ConvexPolyhedron {
    /// The part in {x : n·x ≤ offset}, or `None` when nothing of positive volume is left.
    ///
    /// `normal` need not be unit length. A zero normal keeps everything when `offset ≥ 0` and
    /// nothing otherwise; a non-finite normal or offset keeps everything unchanged.
    pub fn clip(&self, normal: Vec3, offset: f64) -> Option<ConvexPolyhedron> {
        match self.clip_outcome(normal, offset) {
            ClipOutcome::Unchanged => Some(self.clone()),
            ClipOutcome::Empty => None,
            ClipOutcome::Clipped(p) => Some(p),
        }
    }

    /// Like [`clip`](Self::clip) without copying when nothing is cut off.
    pub(crate) fn clip_outcome(&self, normal: Vec3, offset: f64) -> ClipOutcome {
        let len = normal.length();
        if !(len.is_finite() && offset.is_finite()) {
            return ClipOutcome::Unchanged;
        }
        if len == 0.0 {
            return if offset >= 0.0 { ClipOutcome::Unchanged } else { ClipOutcome::Empty };
        }
        let (n, offset) = (normal / len, offset / len);
        // First pass without allocating: most planes of a tessellation miss the cell.
        let (mut lo, mut hi, mut scale) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
        for v in self.vertices() {
            let s = n.dot(*v) - offset;
            (lo, hi, scale) = (lo.min(s), hi.max(s), scale.max(v.length_squared()));
        }
        let eps = CLIP_TOL * scale.sqrt();
        if hi <= eps {
            return ClipOutcome::Unchanged;
        }
        if lo >= -eps {
            return ClipOutcome::Empty;
        }
        let dist: Vec<f64> = self.vertices().iter().map(|v| n.dot(*v) - offset).collect();
        let side: Vec<i8> = dist.iter().map(|&s| if s < -eps { -1 } else if s > eps { 1 } else { 0 }).collect();
        // A vertex is kept strictly inside and the cap closes the rest: a proper solid.
        match Clipper::new(self, &dist, &side).run(n, offset) {
            Some(p) => ClipOutcome::Clipped(p),
            None => ClipOutcome::Unchanged,
        }
    }
}

/// Working state of one clip.
struct Clipper<'a> {
    poly: &'a ConvexPolyhedron,
    dist: &'a [f64],
    side: &'a [i8],
    /// New index of each old vertex that is kept (u32::MAX if cut off).
    kept: Vec<u32>,
    vertices: Vec<Vec3>,
    /// Whether each new vertex lies on the cutting plane.
    on_plane: Vec<bool>,
    /// Cut edges (low old index, high old index, new vertex).
    cut_edges: Vec<(u32, u32, u32)>,
}

impl<'a> Clipper<'a> {
    fn new(poly: &'a ConvexPolyhedron, dist: &'a [f64], side: &'a [i8]) -> Self {
        let mut kept = vec![u32::MAX; side.len()];
        let (mut vertices, mut on_plane) = (Vec::new(), Vec::new());
        for (i, &s) in side.iter().enumerate() {
            if s <= 0 {
                kept[i] = vertices.len() as u32;
                vertices.push(poly.vertices()[i]);
                on_plane.push(s == 0);
            }
        }
        Clipper { poly, dist, side, kept, vertices, on_plane, cut_edges: Vec::new() }
    }

    /// The new vertex where the plane crosses edge (a, b), created once per edge.
    fn crossing(&mut self, a: u32, b: u32) -> u32 {
        let (lo, hi) = (a.min(b), a.max(b));
        if let Some(&(_, _, id)) = self.cut_edges.iter().find(|e| e.0 == lo && e.1 == hi) {
            return id;
        }
        let (sl, sh) = (self.dist[lo as usize], self.dist[hi as usize]);
        let (vl, vh) = (self.poly.vertices()[lo as usize], self.poly.vertices()[hi as usize]);
        let id = self.vertices.len() as u32;
        self.vertices.push(vl + (vh - vl) * (sl / (sl - sh)));
        self.on_plane.push(true);
        self.cut_edges.push((lo, hi, id));
        id
    }

    /// Clip every face, close the hole with the cap, drop unused vertices. `None` if no cap
    /// can be formed (fewer than 3 points on the plane: nothing is cut off beyond round-off).
    fn run(mut self, n: Vec3, offset: f64) -> Option<ConvexPolyhedron> {
        let (mut faces, mut normals, mut offsets) = (Vec::new(), Vec::new(), Vec::new());
        // At most one new vertex per edge; edges = vertices + faces − 2 (Euler).
        let bound = self.vertices.len() + self.poly.vertices().len() + self.poly.faces().len();
        let mut cap_next = vec![u32::MAX; bound];
        for (k, face) in self.poly.faces().iter().enumerate() {
            if !face.iter().any(|&i| self.side[i as usize] < 0) {
                continue; // entirely cut off or lying in the plane
            }
            let mut out: Vec<u32> = Vec::with_capacity(face.len() + 2);
            for (j, &a) in face.iter().enumerate() {
                let b = face[(j + 1) % face.len()];
                let (sa, sb) = (self.side[a as usize], self.side[b as usize]);
                if sa <= 0 {
                    out.push(self.kept[a as usize]);
                }
                if sa * sb < 0 {
                    out.push(self.crossing(a, b));
                }
            }
            for j in 0..out.len() {
                let (p, q) = (out[j], out[(j + 1) % out.len()]);
                if self.on_plane[p as usize] && self.on_plane[q as usize] {
                    cap_next[q as usize] = p; // the cap walks this edge the other way
                }
            }
            faces.push(out);
            normals.push(self.poly.face_normals()[k]);
            offsets.push(self.poly.face_offsets()[k]);
        }
        let cap = chain(&cap_next).or_else(|| self.sorted_cap(&faces, n))?;
        faces.push(cap);
        normals.push(n);
        offsets.push(offset);
        Some(compact(self.vertices, faces, normals, offsets))
    }
}

impl Clipper<'_> {
    /// Fallback cap when the segments do not chain (round-off at near-degenerate cuts): the
    /// plane vertices used by kept faces, sorted by angle about the plane normal.
    fn sorted_cap(&self, faces: &[Vec<u32>], n: Vec3) -> Option<Vec<u32>> {
        let mut ids: Vec<u32> = faces.iter().flatten().copied().filter(|&i| self.on_plane[i as usize]).collect();
        ids.sort_unstable();
        ids.dedup();
        if ids.len() < 3 {
            return None;
        }
        let c = ids.iter().map(|&i| self.vertices[i as usize]).sum::<Vec3>() / ids.len() as f64;
        let (u, w) = n.any_orthonormal_pair();
        let sign = u.cross(w).dot(n).signum();
        let angle = |i: &u32| {
            let d = self.vertices[*i as usize] - c;
            (sign * d.dot(w)).atan2(d.dot(u))
        };
        // Counter-clockwise about n seen from outside.
        ids.sort_by(|a, b| angle(a).total_cmp(&angle(b)));
        Some(ids)
    }
}

/// The single cycle of the successor map `next` (u32::MAX = none), or `None` if the map is
/// not one cycle of at least 3 vertices.
fn chain(next: &[u32]) -> Option<Vec<u32>> {
    let start = next.iter().position(|&q| q != u32::MAX)? as u32;
    let links = next.iter().filter(|&&q| q != u32::MAX).count();
    let mut cycle = vec![start];
    let mut at = next[start as usize];
    while at != start {
        if at == u32::MAX || cycle.len() > links {
            return None;
        }
        cycle.push(at);
        at = next[at as usize];
    }
    (cycle.len() == links && links >= 3).then_some(cycle)
}

/// Renumber so that only vertices used by a face remain.
fn compact(vertices: Vec<Vec3>, mut faces: Vec<Vec<u32>>, normals: Vec<Vec3>, offsets: Vec<f64>) -> ConvexPolyhedron {
    let mut index = vec![u32::MAX; vertices.len()];
    let mut used = Vec::with_capacity(vertices.len());
    for face in &mut faces {
        for i in face.iter_mut() {
            if index[*i as usize] == u32::MAX {
                index[*i as usize] = used.len() as u32;
                used.push(vertices[*i as usize]);
            }
            *i = index[*i as usize];
        }
    }
    ConvexPolyhedron::from_parts(used, faces, normals, offsets)
}
