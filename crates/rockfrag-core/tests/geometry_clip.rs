//! Exact half-space clipping.
mod common;
use common::*;
use rockfrag_core::geometry::ConvexPolyhedron;
use rockfrag_core::math::Vec3;

#[test]
fn cube_by_known_planes() {
    let c = cuboid(1.0, 1.0, 1.0);
    let slab = c.clip(Vec3::X, 0.3).unwrap();
    assert_valid(&slab, 1e-12);
    assert!(close(slab.volume(), 0.3, 1e-14));
    assert!((slab.centroid() - Vec3::new(0.15, 0.5, 0.5)).length() < 1e-14);
    assert_eq!((slab.vertices().len(), slab.faces().len()), (8, 6));
    // Through two opposite edges exactly (on-plane vertices): a triangular prism.
    let prism = c.clip(Vec3::new(1.0, 1.0, 0.0), 1.0).unwrap();
    assert_valid(&prism, 1e-12);
    assert!(close(prism.volume(), 0.5, 1e-14));
    assert_eq!((prism.vertices().len(), prism.faces().len()), (6, 5));
    // Corner tetrahedron x+y+z ≤ 1/2 and its complement; the mid cut has a hexagonal cap.
    let corner = c.clip(Vec3::ONE, 0.5).unwrap();
    assert!(close(corner.volume(), 0.125 / 6.0, 1e-14));
    assert_eq!(corner.vertices().len(), 4);
    let half = c.clip(Vec3::ONE * 2.0, 3.0).unwrap();
    assert!(close(half.volume(), 0.5, 1e-14));
    assert!(half.faces().iter().any(|f| f.len() == 6));
    assert_valid(&half, 1e-12);
    // Planes touching the cube keep all or nothing.
    assert_eq!(c.clip(Vec3::X, 1.0).unwrap(), c);
    assert!(c.clip(Vec3::X, 0.0).is_none());
    assert!(c.clip(-Vec3::ONE, -3.0).is_none());
    assert!(c.clip(Vec3::ZERO, -1.0).is_none());
    assert_eq!(c.clip(Vec3::ZERO, 1.0).unwrap(), c);
}

#[test]
fn halves_of_any_cut_add_up() {
    let mut rng = TestRng(3);
    for _ in 0..200 {
        let count = 12 + (rng.uniform() * 40.0) as usize;
        let p = rng.hull(count);
        let n = rng.vec_in(-1.0, 1.0);
        let d = rng.range(-0.5, 0.5);
        let (a, b) = (p.clip(n, d), p.clip(-n, -d));
        let va = a.as_ref().map_or(0.0, |x| x.volume());
        let vb = b.as_ref().map_or(0.0, |x| x.volume());
        assert!(close(va + vb, p.volume(), 1e-13), "{va} + {vb} != {}", p.volume());
        let moment = a.as_ref().map_or(Vec3::ZERO, |x| x.centroid() * va) + b.as_ref().map_or(Vec3::ZERO, |x| x.centroid() * vb);
        assert!((moment - p.centroid() * p.volume()).length() < 1e-13);
        for half in [a, b].into_iter().flatten() {
            assert_valid(&half, 1e-11);
        }
    }
}

#[test]
fn repeated_cuts_lose_nothing() {
    let mut rng = TestRng(5);
    let root = rng.hull(60);
    let mut pieces = vec![root.clone()];
    for _ in 0..7 {
        let n = rng.vec_in(-1.0, 1.0);
        let d = rng.range(-0.3, 0.3);
        pieces = pieces.iter().flat_map(|p| [p.clip(n, d), p.clip(-n, -d)]).flatten().collect();
    }
    assert!(pieces.len() > 20);
    let total: f64 = pieces.iter().map(ConvexPolyhedron::volume).sum();
    assert!(close(total, root.volume(), 1e-13), "{total} vs {}", root.volume());
    // Cutting the same piece again by planes through itself many times keeps a sliver exact.
    let mut p = root.clone();
    let mut removed = 0.0;
    for k in 0..100 {
        let n = Vec3::new((k as f64).cos(), (k as f64 * 0.7).sin(), 0.3);
        let d = n.dot(p.centroid()) + 0.3 * p.bounding_radius();
        if let Some(off) = p.clip(-n, -d) {
            removed += off.volume();
        }
        p = p.clip(n, d).unwrap();
    }
    assert!(close(p.volume() + removed, root.volume(), 1e-12));
}

#[test]
fn near_degenerate_cuts_stay_exact_and_closed() {
    let mut rng = TestRng(17);
    for round in 0..300 {
        let p = rng.hull(20);
        let v = p.vertices();
        let (n, d) = match round % 5 {
            // through a vertex exactly
            0 => {
                let n = rng.vec_in(-1.0, 1.0);
                (n, n.dot(v[round % v.len()]))
            }
            // through two vertices (an edge or a diagonal)
            1 => {
                let (a, b) = (v[0], v[1 + round % (v.len() - 1)]);
                let n = (b - a).cross(rng.vec_in(-1.0, 1.0));
                (n, n.dot(a))
            }
            // parallel to a face, a hair inside or outside it
            2 => {
                let k = round % p.faces().len();
                let hair = [1e-15, -1e-15, 1e-12, -1e-12, 1e-9][round / 5 % 5];
                (p.face_normals()[k], p.face_offsets()[k] + hair)
            }
            // a hair away from a vertex
            3 => {
                let n = rng.vec_in(-1.0, 1.0).normalize();
                (n, n.dot(v[round % v.len()]) + [1e-14, -1e-14, 1e-11][round / 5 % 3])
            }
            // through three vertices (a face plane or an inner triangle)
            _ => {
                let (a, b, c) = (v[0], v[1 + round % (v.len() - 2)], v[v.len() - 1 - round % 3]);
                let n = (b - a).cross(c - a);
                (n, n.dot(a))
            }
        };
        if n.length() == 0.0 {
            continue; // three picks hit the same vertex: no plane
        }
        let parts: Vec<ConvexPolyhedron> = [p.clip(n, d), p.clip(-n, -d)].into_iter().flatten().collect();
        let total: f64 = parts.iter().map(ConvexPolyhedron::volume).sum();
        assert!(close(total, p.volume(), 1e-12), "round {round}: {total} vs {}", p.volume());
        for part in &parts {
            assert_valid(part, 1e-10);
        }
    }
}
