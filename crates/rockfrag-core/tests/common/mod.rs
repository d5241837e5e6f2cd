//! Shared fixtures of the geometry tests.
#![allow(dead_code)]
use rockfrag_core::geometry::ConvexPolyhedron;
use rockfrag_core::math::Vec3;

/// The axis-aligned box [0, a] × [0, b] × [0, c].
pub fn cuboid(a: f64, b: f64, c: f64) -> ConvexPolyhedron {
    let pts: Vec<Vec3> = (0..8)
        .map(|i| Vec3::new(a * (i & 1) as f64, b * ((i >> 1) & 1) as f64, c * ((i >> 2) & 1) as f64))
        .collect();
    ConvexPolyhedron::from_points(&pts).unwrap()
}

/// A small deterministic generator for test inputs (xorshift64*), uniform in [0, 1).
pub struct TestRng(pub u64);

impl TestRng {
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn vec_in(&mut self, lo: f64, hi: f64) -> Vec3 {
        Vec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }

    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// A random hull of `n` points in the unit ball.
    pub fn hull(&mut self, n: usize) -> ConvexPolyhedron {
        let mut pts = Vec::new();
        while pts.len() < n {
            let p = self.vec_in(-1.0, 1.0);
            if p.length() <= 1.0 {
                pts.push(p);
            }
        }
        ConvexPolyhedron::from_points(&pts).unwrap()
    }
}

/// Every vertex inside every face plane, every face's vertices on its plane, unit normals,
/// each edge shared by exactly two faces walked in opposite directions.
pub fn assert_valid(p: &ConvexPolyhedron, tol: f64) {
    let v = p.vertices();
    for (k, face) in p.faces().iter().enumerate() {
        let (n, d) = (p.face_normals()[k], p.face_offsets()[k]);
        assert!((n.length() - 1.0).abs() < 1e-12, "normal {k} not unit");
        assert!(face.len() >= 3);
        for &i in face {
            assert!((n.dot(v[i as usize]) - d).abs() <= tol, "vertex {i} off face {k} by {}", n.dot(v[i as usize]) - d);
        }
        for (i, x) in v.iter().enumerate() {
            assert!(n.dot(*x) - d <= tol, "vertex {i} outside face {k} by {}", n.dot(*x) - d);
        }
    }
    let mut directed: Vec<(u32, u32)> =
        p.faces().iter().flat_map(|f| (0..f.len()).map(move |k| (f[k], f[(k + 1) % f.len()]))).collect();
    directed.sort_unstable();
    for w in directed.windows(2) {
        assert_ne!(w[0], w[1], "directed edge walked twice");
    }
    for &(a, b) in &directed {
        assert!(directed.binary_search(&(b, a)).is_ok(), "edge {a}->{b} has no twin");
    }
    assert_eq!(p.edges().len() * 2, directed.len());
    assert_eq!(v.len() + p.faces().len(), p.edges().len() + 2, "Euler characteristic");
}

/// |a - b| <= tol · max(1, |b|).
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}
