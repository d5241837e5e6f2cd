//! Convex polyhedron against a planar wall: the narrow phase of a body–wall pair.
//!
//! The wall is the half-space behind the plane (n · (x − p) < 0). Every vertex behind it
//! penetrates by d_k = n · (p − x_k). The overlap δ is the smooth maximum of these depths
//! ([`super::smooth_max`], p = 8), and the law's force F(δ) acts as the wrench −∂U/∂q of
//! U(δ(q)): a normal force F·Σw_k at the point Σ w_k x_k / Σ w_k (moved half the mean depth
//! back towards the plane). The contact is therefore exactly power-consistent (the work done on
//! the bodies is ∫ F dδ), so an elastic contact conserves energy and a box resting on a face
//! cannot pump energy into rocking; the point moves continuously as vertices start or stop
//! touching, and a face lying flat is pushed at its centre (a face-down cube rebounds without
//! spin). Reads: the body, the plane and the pair's [`NearVertices`]; returns the contact or
//! `None` when no vertex is behind the plane.
use super::contact_geometry::{ContactGeometry, Placed};
use super::shape::ContactShape;
use super::smooth_max::SmoothMax;
use crate::math::Vec3;

/// Most vertices kept near a wall by [`NearVertices`].
pub const NEAR_VERTICES: usize = 8;

/// Slack of [`NearVertices`], in bounding radii: the vertices within it of the plane are kept.
const NEAR_SLACK: f64 = 0.05;

/// The vertices of a body near a wall (depth above −s, s = `NEAR_SLACK` bounding radii),
/// kept in vertex order with the body-frame wall normal and plane offset they were found at.
/// A vertex's depth d_k = base − n·v_k changes by at most |Δbase| + |Δn| R as the body moves
/// and turns (|v_k| ≤ R), so while that stays below s the vertices not kept are still clear of
/// the wall and the contact computed from the kept ones is the one from all vertices, bit
/// for bit (the same vertices in the same order).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NearVertices {
    normal: Vec3,
    base: f64,
    /// The body's bounding radius R (0: nothing kept).
    radius: f64,
    count: usize,
    points: [Vec3; NEAR_VERTICES],
}

impl NearVertices {
    /// The vertices to compute the contact from at body-frame normal `normal` and offset
    /// `base`: the kept ones while they certify, else those of `shape`, kept anew if there are
    /// at most [`NEAR_VERTICES`] near the wall.
    fn vertices<'v>(&'v mut self, shape: &'v ContactShape, normal: Vec3, base: f64) -> &'v [Vec3] {
        if (base - self.base).abs() + (normal - self.normal).length() * self.radius < NEAR_SLACK * self.radius {
            return &self.points[..self.count];
        }
        let slack = NEAR_SLACK * shape.bounding_radius;
        *self = NearVertices { normal, base, radius: shape.bounding_radius, count: 0, points: [Vec3::ZERO; NEAR_VERTICES] };
        for v in shape.vertices.iter().filter(|v| base - normal.dot(**v) > -slack) {
            if self.count == NEAR_VERTICES {
                *self = NearVertices::default();
                return &shape.vertices;
            }
            self.points[self.count] = *v;
            self.count += 1;
        }
        &self.points[..self.count]
    }
}

/// Contact of `body` with the wall through `point` with outward unit `normal`; `near` keeps
/// the body's vertices near the wall from call to call.
pub fn plane_contact(body: Placed, point: Vec3, normal: Vec3, near: &mut NearVertices) -> Option<ContactGeometry> {
    let local_normal = body.orientation.inverse() * normal;
    let base = normal.dot(point - body.position);
    let vertices = near.vertices(body.shape, local_normal, base);
    let m = SmoothMax::of(vertices, |v| base - local_normal.dot(v))?;
    let centroid = body.to_world(m.centroid());
    Some(ContactGeometry { normal: -normal, overlap: m.overlap(), point: centroid + normal * m.half_depth(), force_factor: m.force_factor(), couple: Vec3::ZERO, twist_radius: 0.0 })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::shape::{cuboid, ContactShape};
    use crate::math::Rot3;

    fn cube() -> ContactShape {
        ContactShape::new(&cuboid(1.0, 1.0, 1.0)).unwrap()
    }

    #[test]
    fn face_edge_and_vertex_on_the_floor() {
        let c = cube();
        // Face down, 1 mm deep: point under the centre.
        let face = Placed { shape: &c, position: Vec3::new(0.3, -0.2, 0.499), orientation: Rot3::IDENTITY };
        let g = plane_contact(face, Vec3::ZERO, Vec3::Z, &mut NearVertices::default()).unwrap();
        let four = 4f64.powf(1.0 / 8.0);
        assert!((g.overlap - 1e-3 * four).abs() < 1e-12 && (g.normal + Vec3::Z).length() < 1e-15, "{g:?}");
        assert!((g.force_factor - four).abs() < 1e-12, "Σ w_k = 4^(1/p) for four equal depths");
        assert!((g.point - Vec3::new(0.3, -0.2, -5e-4)).length() < 1e-12, "{:?}", g.point);
        // Edge down (45° about x): overlap 1 mm, point on the edge's midpoint.
        let h = 0.5 * 2f64.sqrt();
        let edge = Placed { shape: &c, position: Vec3::new(0.0, 0.0, h - 1e-3), orientation: Rot3::from_rotation_x(std::f64::consts::FRAC_PI_4) };
        let g = plane_contact(edge, Vec3::ZERO, Vec3::Z, &mut NearVertices::default()).unwrap();
        assert!((g.overlap - 1e-3 * 2f64.powf(0.125)).abs() < 1e-9 && (g.point - Vec3::new(0.0, 0.0, -5e-4)).length() < 1e-9, "{g:?}");
        // Vertex down: the body diagonal along z.
        let q = Rot3::from_rotation_arc(Vec3::new(1.0, 1.0, 1.0).normalize(), -Vec3::Z);
        let vertex = Placed { shape: &c, position: Vec3::new(1.0, 2.0, 0.5 * 3f64.sqrt() - 2e-3), orientation: q };
        let g = plane_contact(vertex, Vec3::ZERO, Vec3::Z, &mut NearVertices::default()).unwrap();
        assert!((g.overlap - 2e-3).abs() < 1e-9 && (g.point - Vec3::new(1.0, 2.0, -1e-3)).length() < 1e-9 && (g.force_factor - 1.0).abs() < 1e-12, "{g:?}");
        // Clear of the floor.
        let above = Placed { shape: &c, position: Vec3::new(0.0, 0.0, 0.6), orientation: Rot3::IDENTITY };
        assert!(plane_contact(above, Vec3::ZERO, Vec3::Z, &mut NearVertices::default()).is_none());
    }

    /// The wrench is −∂U/∂q: the power F·Σw·(normal rate at the point) equals F dδ/dt.
    #[test]
    fn force_is_power_consistent_with_the_overlap() {
        let c = cube();
        let pose = |t: f64| (Vec3::new(0.0, 0.0, 0.49 - 0.01 * t), Rot3::from_rotation_x(0.05 + 0.2 * t) * Rot3::from_rotation_y(0.03));
        let (x, q) = pose(0.0);
        let g = plane_contact(Placed { shape: &c, position: x, orientation: q }, Vec3::ZERO, Vec3::Z, &mut NearVertices::default()).unwrap();
        let h = 1e-6;
        let (x1, q1) = pose(h);
        let g1 = plane_contact(Placed { shape: &c, position: x1, orientation: q1 }, Vec3::ZERO, Vec3::Z, &mut NearVertices::default()).unwrap();
        let rate = (g1.overlap - g.overlap) / h;
        // Velocity of the body point at the force point: v + ω × r (ω about x at 0.2 rad/s).
        let (v, omega) = (Vec3::new(0.0, 0.0, -0.01), q * Vec3::ZERO + Vec3::X * 0.2);
        let point_rate = -(v + omega.cross(g.point - x)).dot(Vec3::Z);
        println!("dδ/dt = {rate:.6e}, Σw · (rate at point) = {:.6e}", g.force_factor * point_rate);
        assert!((rate - g.force_factor * point_rate).abs() < 1e-5 * rate.abs());
    }

    #[test]
    fn kept_near_vertices_give_the_contact_of_all_vertices_bit_for_bit() {
        // A rock rocking and sliding on the floor, its lowest point oscillating about 0.1 mm
        // deep: the contact from the kept vertices is the one from all of them.
        let rock = ContactShape::new(&crate::geometry::random_rock(0.2, 3, &crate::geometry::RockParams::default()).unwrap()).unwrap();
        let (mut near, mut kept, mut touching) = (NearVertices::default(), 0, 0);
        for step in 0..5000 {
            let s = step as f64;
            let q = Rot3::from_rotation_x(0.2 * (0.002 * s).sin()) * Rot3::from_rotation_y(0.3 + 1e-4 * s);
            let lowest = rock.vertices.iter().map(|v| (q * *v).z).fold(f64::INFINITY, f64::min);
            let body = Placed { shape: &rock, position: Vec3::new(1e-5 * s, 0.0, -lowest - 1e-4 * (0.01 * s).cos()), orientation: q };
            let before = near;
            let g = plane_contact(body, Vec3::ZERO, Vec3::Z, &mut near);
            let all = plane_contact(body, Vec3::ZERO, Vec3::Z, &mut NearVertices::default());
            let bits = |g: Option<ContactGeometry>| g.map(|g| (g.overlap.to_bits(), g.force_factor.to_bits(), g.point.to_array().map(f64::to_bits)));
            assert_eq!(bits(g), bits(all), "step {step}");
            kept += usize::from(near == before);
            touching += usize::from(g.is_some());
        }
        assert!(touching > 2000 && touching < 5000, "touching in {touching} of 5000 steps: both ways must be tested");
        assert!(kept > 2500 && kept < 5000, "the near vertices were kept in {kept} of 5000 steps: both ways must be tested");
    }
}
