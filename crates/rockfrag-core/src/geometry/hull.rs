//! `ConvexPolyhedron::from_points`: parry's quickhull, then coplanar triangles merged into
//! polygon faces (parry returns triangles only).
use super::error::GeometryError;
use super::polyhedron::ConvexPolyhedron;
use crate::math::{Vec2, Vec3};
use parry3d_f64::transformation::try_convex_hull;

/// Relative tolerance for "same plane" and "collinear" (times the point cloud's extent).
const PLANE_TOL: f64 = 1e-9;

impl ConvexPolyhedron {
    /// Convex hull of `points`.
    ///
    /// Fails with a message when there are fewer than 4 points, a coordinate is not finite,
    /// or the points do not span a solid (all on one plane or line).
    pub fn from_points(points: &[Vec3]) -> Result<ConvexPolyhedron, GeometryError> {
        if points.len() < 4 {
            return Err(GeometryError::Degenerate(format!(
                "a convex polyhedron needs at least 4 non-coplanar points, got {}",
                points.len()
            )));
        }
        if let Some(i) = points.iter().position(|p| !p.is_finite()) {
            return Err(GeometryError::NotFinite(format!("point {i} = {:?} is not finite", points[i])));
        }
        let extent = spanned_extent(points)?;
        let (hull_points, triangles) = try_convex_hull(points).map_err(|e| {
            GeometryError::Degenerate(format!("convex hull of {} points failed: {e:?}", points.len()))
        })?;
        let poly = merge_coplanar(&hull_points, &triangles, extent);
        if !(poly.volume() > 0.0) || poly.faces().len() < 4 {
            return Err(GeometryError::Degenerate(format!(
                "the convex hull of {} points has no volume (points coplanar within round-off)",
                points.len()
            )));
        }
        Ok(poly)
    }
}

/// The diagonal of the bounding box, after checking the points span a solid: the largest
/// tetrahedron built greedily from extreme points must have a height > PLANE_TOL · extent.
fn spanned_extent(points: &[Vec3]) -> Result<f64, GeometryError> {
    let lo = points.iter().copied().fold(Vec3::splat(f64::INFINITY), Vec3::min);
    let hi = points.iter().copied().fold(Vec3::splat(f64::NEG_INFINITY), Vec3::max);
    let extent = (hi - lo).length();
    let farthest = |score: &dyn Fn(Vec3) -> f64| {
        points.iter().copied().max_by(|a, b| score(*a).total_cmp(&score(*b))).unwrap_or(Vec3::ZERO)
    };
    let a = points[0];
    let b = farthest(&|p| p.distance_squared(a));
    let ab = (b - a).normalize_or_zero();
    let c = farthest(&|p| (p - a).cross(ab).length_squared());
    let n = (b - a).cross(c - a).normalize_or_zero();
    let d = farthest(&|p| (p - a).dot(n).abs());
    if extent == 0.0 || (d - a).dot(n).abs() <= PLANE_TOL * extent {
        return Err(GeometryError::Degenerate(format!(
            "the {} points lie on one plane or line: a convex polyhedron needs at least 4 non-coplanar points",
            points.len()
        )));
    }
    Ok(extent)
}

/// One polygon face under construction: accumulated area-weighted normal and its vertices.
struct FaceCluster {
    normal: Vec3,
    unit: Vec3,
    offset: f64,
    vertices: Vec<u32>,
}

/// Merge the hull's triangles by supporting plane (on a convex hull, triangles with the same
/// outward plane belong to the same face) and order each face's vertices counter-clockwise.
fn merge_coplanar(points: &[Vec3], triangles: &[[u32; 3]], extent: f64) -> ConvexPolyhedron {
    let mut clusters: Vec<FaceCluster> = Vec::new();
    for tri in triangles {
        let [a, b, c] = tri.map(|i| points[i as usize]);
        let n = (b - a).cross(c - a);
        let Some(unit) = n.try_normalize() else { continue };
        let offset = unit.dot(a);
        let found = clusters.iter_mut().find(|f| {
            f.unit.dot(unit) > 1.0 - PLANE_TOL && (f.offset - offset).abs() <= PLANE_TOL * extent
        });
        match found {
            Some(f) => {
                f.normal += n;
                f.vertices.extend_from_slice(tri);
            }
            None => clusters.push(FaceCluster { normal: n, unit, offset, vertices: tri.to_vec() }),
        }
    }
    let mut index = vec![u32::MAX; points.len()];
    let mut vertices = Vec::new();
    let (mut faces, mut normals, mut offsets) = (Vec::new(), Vec::new(), Vec::new());
    for cluster in clusters {
        let n = cluster.normal.normalize();
        let mut ids = cluster.vertices;
        ids.sort_unstable();
        ids.dedup();
        let lp = ccw_polygon(points, &ids, n, extent);
        if lp.len() < 3 {
            continue;
        }
        let offset = lp.iter().map(|&i| n.dot(points[i as usize])).fold(f64::NEG_INFINITY, f64::max);
        let face = lp
            .into_iter()
            .map(|i| {
                if index[i as usize] == u32::MAX {
                    index[i as usize] = vertices.len() as u32;
                    vertices.push(points[i as usize]);
                }
                index[i as usize]
            })
            .collect();
        faces.push(face);
        normals.push(n);
        offsets.push(offset);
    }
    ConvexPolyhedron::from_parts(vertices, faces, normals, offsets)
}

/// The corners of the planar point set `ids` (normal `n`) in counter-clockwise order seen from
/// outside, without interior or collinear points (Andrew's monotone chain, by hand: parry has
/// no index-returning 2-D hull).
fn ccw_polygon(points: &[Vec3], ids: &[u32], n: Vec3, extent: f64) -> Vec<u32> {
    let (u, w) = n.any_orthonormal_pair();
    let mut pts: Vec<(Vec2, u32)> = ids
        .iter()
        .map(|&i| {
            let p = points[i as usize];
            (Vec2::new(p.dot(u), p.dot(w)), i)
        })
        .collect();
    pts.sort_by(|a, b| a.0.x.total_cmp(&b.0.x).then(a.0.y.total_cmp(&b.0.y)));
    let eps = PLANE_TOL * extent * extent;
    let turns_left = |h: &[(Vec2, u32)], p: Vec2| {
        let (o, a) = (h[h.len() - 2].0, h[h.len() - 1].0);
        (a - o).perp_dot(p - o) > eps
    };
    let mut hull: Vec<(Vec2, u32)> = Vec::with_capacity(pts.len() + 1);
    for &p in &pts {
        while hull.len() >= 2 && !turns_left(&hull, p.0) {
            hull.pop();
        }
        hull.push(p);
    }
    let lower_len = hull.len() + 1;
    for &p in pts.iter().rev().skip(1) {
        while hull.len() >= lower_len && !turns_left(&hull, p.0) {
            hull.pop();
        }
        hull.push(p);
    }
    hull.pop();
    let mut loop_ids: Vec<u32> = hull.into_iter().map(|(_, i)| i).collect();
    // Counter-clockwise in (u, w) is counter-clockwise about n only if u × w = n.
    if u.cross(w).dot(n) < 0.0 {
        loop_ids.reverse();
    }
    loop_ids
}
