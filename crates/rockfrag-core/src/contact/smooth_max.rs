//! The smooth maximum of the depths d_k > 0 of some points (p-norm, p = [`SMOOTH_MAX_EXPONENT`]):
//!
//! ```text
//! δ = (Σ d_k^p)^(1/p),   w_k = ∂δ/∂d_k = (d_k / δ)^(p−1)
//! ```
//! With the law's force F(δ) acting as F·Σw_k at the point Σ w_k x_k / Σ w_k (moved half the
//! weighted mean depth back), the wrench is −∂U/∂q of U(δ(q)) whenever each d_k is a function
//! of the relative pose alone: the contact is power-consistent (the work done on the bodies
//! is ∫ F dδ). A contact through N equally deep points is N^(1/p) deeper and N^(1/p) more
//! strongly pushed than a one-point one, N^(2/p) times stiffer (1.41 for a square face with
//! p = 8), which changes neither restitution nor loading work. Used against walls
//! (`plane_contact`) and for the clipped points of a polyhedron pair (`contact_point`).
//! Hand-written: parry has no power-consistent manifold.
use crate::math::Vec3;

/// Exponent p of the smooth maximum.
pub const SMOOTH_MAX_EXPONENT: i32 = 8;

/// The smooth maximum δ = (Σ d_k^p)^(1/p) of the positive depths d_k of some points (module
/// doc), kept as the sums it is computed from: of w_k = (d_k/d_max)^(p−1) and of w_k d_k/d_max
/// (scaled by the deepest depth d_max for range safety), of w_k x_k and of w_k d_k.
#[derive(Clone, Copy, Debug)]
pub struct SmoothMax {
    /// d_max (m).
    pub deepest: f64,
    sum_w: f64,
    sum_p: f64,
    weighted: Vec3,
    depth_w: f64,
}

impl SmoothMax {
    /// The sums over `points` with depths `depth`; `None` if none is at a positive depth.
    pub fn of(points: &[Vec3], depth: impl Fn(Vec3) -> f64) -> Option<SmoothMax> {
        let deepest = points.iter().map(|&x| depth(x)).fold(0.0, f64::max);
        if deepest <= 0.0 {
            return None;
        }
        let mut m = SmoothMax { deepest, sum_w: 0.0, sum_p: 0.0, weighted: Vec3::ZERO, depth_w: 0.0 };
        for &x in points {
            let d = depth(x);
            if d > 0.0 {
                let r = d / deepest;
                let w = r.powi(SMOOTH_MAX_EXPONENT - 1);
                m.sum_w += w;
                m.sum_p += w * r;
                m.weighted += x * w;
                m.depth_w += w * d;
            }
        }
        Some(m)
    }

    /// δ (m).
    pub fn overlap(&self) -> f64 {
        self.deepest * self.norm()
    }

    /// Σ w_k with w_k = ∂δ/∂d_k = (d_k/δ)^(p−1) = r_k^(p−1) / norm^(p−1).
    pub fn force_factor(&self) -> f64 {
        self.sum_w / self.norm().powi(SMOOTH_MAX_EXPONENT - 1)
    }

    /// Σ w_k x_k / Σ w_k.
    pub fn centroid(&self) -> Vec3 {
        self.weighted / self.sum_w
    }

    /// Half the weighted mean depth, Σ w_k d_k / (2 Σ w_k): how far the point is moved back.
    pub fn half_depth(&self) -> f64 {
        0.5 * self.depth_w / self.sum_w
    }

    /// δ / d_max = (Σ r_k^p)^(1/p).
    fn norm(&self) -> f64 {
        self.sum_p.powf(1.0 / SMOOTH_MAX_EXPONENT as f64)
    }
}
