//! Reduce a convex polyhedron to at most a given number of vertices, removing first the
//! vertices whose removal loses least volume.
//!
//! A vertex v with edge neighbours u_1..u_k (mean c) costs the volume of the cone between v
//! and the fan of its incident faces around c, Σ_f |det(prev_f − v, next_f − v, c − v)| / 6,
//! a close estimate of what the hull loses without v. Each round removes an independent set
//! (no two neighbours) of the cheapest vertices, at most a sixth of them, and re-hulls; the
//! remaining points were extreme and stay hull vertices. By hand: parry has no hull decimation.
use super::error::GeometryError;
use super::polyhedron::ConvexPolyhedron;
use crate::math::Vec3;

/// Per vertex: its edge neighbours and the (prev, next) pair of each incident face.
fn vertex_stars(poly: &ConvexPolyhedron) -> Vec<Vec<(u32, u32)>> {
    let mut stars = vec![Vec::new(); poly.vertices().len()];
    for face in poly.faces() {
        let k = face.len();
        for j in 0..k {
            stars[face[j] as usize].push((face[(j + k - 1) % k], face[(j + 1) % k]));
        }
    }
    stars
}

/// The estimated volume lost by removing each vertex.
fn removal_costs(poly: &ConvexPolyhedron, stars: &[Vec<(u32, u32)>]) -> Vec<f64> {
    let v = poly.vertices();
    stars
        .iter()
        .enumerate()
        .map(|(i, star)| {
            let p = v[i];
            let c = star.iter().map(|&(a, _)| v[a as usize]).sum::<Vec3>() / star.len() as f64;
            star.iter().map(|&(a, b)| (v[a as usize] - p).cross(v[b as usize] - p).dot(c - p)).sum::<f64>().abs() / 6.0
        })
        .collect()
}

/// The polyhedron with at most `max_vertices` vertices (≥ 4).
pub(crate) fn simplify(mut poly: ConvexPolyhedron, max_vertices: usize) -> Result<ConvexPolyhedron, GeometryError> {
    let max_vertices = max_vertices.max(4);
    while poly.vertices().len() > max_vertices {
        let n = poly.vertices().len();
        let stars = vertex_stars(&poly);
        let costs = removal_costs(&poly, &stars);
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| costs[a].total_cmp(&costs[b]).then(a.cmp(&b)));
        let quota = (n - max_vertices).min((n / 6).max(1));
        let mut blocked = vec![false; n];
        let mut removed = vec![false; n];
        let mut count = 0;
        for i in order {
            if count == quota {
                break;
            }
            if blocked[i] {
                continue;
            }
            removed[i] = true;
            count += 1;
            for &(a, _) in &stars[i] {
                blocked[a as usize] = true;
            }
        }
        let kept: Vec<Vec3> = poly.vertices().iter().zip(&removed).filter(|(_, &r)| !r).map(|(p, _)| *p).collect();
        poly = ConvexPolyhedron::from_points(&kept)?;
    }
    Ok(poly)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::fibonacci_sphere;

    #[test]
    fn least_loss_removal_keeps_nearly_the_best_volume() {
        let fine = ConvexPolyhedron::from_points(&fibonacci_sphere(1000)).unwrap();
        let simple = simplify(fine.clone(), 60).unwrap();
        assert_eq!(simple.vertices().len(), 60);
        // Reference: 60 near-uniform points, close to the largest 60-vertex inscribed hull.
        let even = ConvexPolyhedron::from_points(&fibonacci_sphere(60)).unwrap();
        let (ratio, reference) = (simple.volume() / fine.volume(), even.volume() / fine.volume());
        assert!(ratio > reference - 0.02, "kept {ratio:.4} of the volume, evenly spread points keep {reference:.4}");
        // Removing every other vertex instead loses far more on an elongated shape.
        let stretched = fine.transformed(Default::default(), Vec3::ZERO);
        let pts: Vec<Vec3> = stretched.vertices().iter().map(|v| *v * Vec3::new(3.0, 1.0, 0.5)).collect();
        let long = ConvexPolyhedron::from_points(&pts).unwrap();
        let kept = simplify(long.clone(), 60).unwrap();
        let naive: Vec<Vec3> = pts.iter().step_by(pts.len() / 60 + 1).copied().collect();
        let naive = ConvexPolyhedron::from_points(&naive).unwrap();
        assert!(naive.vertices().len() <= 60);
        assert!(kept.volume() > naive.volume(), "{} vs {}", kept.volume(), naive.volume());

    }
}
