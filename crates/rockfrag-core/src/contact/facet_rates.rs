//! How fast a facet's overlap can change with the relative pose of the pair: the rates k of
//! the kept facet's certificate (|Δo| ≤ τ + k ρ for a turn ρ = ‖R − R₀‖, Frobenius, which
//! bounds the turn of any vector by ρ times its length, and a shift τ = |t − t₀| of b in a's
//! frame), for turns below [`MAX_TURN`] and shifts below [`MAX_SHIFT`] R_b. The feature walk
//! records them in its survey of a facet's neighbours; the kept facet adds the facet's own.
//!
//! The rates (R_a, R_b the bodies' bounding radii about their centroids):
//! - a face of a, o = offset − min_y n·(R y + t): b's points move by at most R_b ρ + τ, so
//!   k = R_b;
//! - a face of b, o = offset + (R n_g)·(t − x) with x a's support vertex, while x stays the
//!   support: k = |t₀ − x| + MAX_SHIFT R_b (the axis turns by ρ, t moves by τ); otherwise
//!   x's distance is bounded by R_a + |t₀|;
//! - an edge pair, o = m·(p − q) for any points p, q of the two edges' lines: its axis
//!   m = ±(u_a × R u_b)/|u_a × R u_b| turns by at most 2ρ/sin α (α the angle of the edges, by
//!   |x/|x| − y/|y|| ≤ 2|x − y|/|y|), and q moves by at most R_b ρ + τ, so with p, q the
//!   edges' points k = R_b + 2 (|p − q₀| + 2 MAX_SHIFT R_b)/sin α.
//!
//! This certificate is this project's own (kept-face margins as in `kept_scans::AlignedFace`,
//! applied to the separating-axis facets of Gregorius's walk).
use super::shape::ContactShape;
use crate::math::Vec3;

/// Largest turn ‖ΔR‖ for which a kept facet is certified (the rates assume it).
pub const MAX_TURN: f64 = 0.01;

/// Largest shift |Δt|, in b's bounding radii, for which a kept facet is certified.
pub const MAX_SHIFT: f64 = 0.01;

/// Rate of a face of a (module doc).
pub fn face_a_rate(radius_b: f64) -> f64 {
    radius_b
}

/// Rate of a face of b whose support vertex of a lies at `reach` from b's centroid (module doc).
pub fn face_b_rate(reach: f64, radius_b: f64) -> f64 {
    reach + MAX_SHIFT * radius_b
}

/// [`face_b_rate`] of a face of b with axis `axis` (a's frame) supported by a's vertex
/// `support`, b's origin at `t` in a's frame: the reach is the support vertex's distance from
/// b's centroid when no turn below [`MAX_TURN`] can change the support
/// ([`ContactShape::support_turn`]), else a's bounding sphere's.
pub fn face_b_rate_at(a: &ContactShape, support: usize, axis: Vec3, t: Vec3, radius_b: f64) -> f64 {
    let reach = if a.support_turn(support, axis) >= MAX_TURN { (a.vertices[support] - t).length() } else { a.bounding_radius + t.length() };
    face_b_rate(reach, radius_b)
}

/// Rate of an edge pair whose edges' points lie `spread` apart at an angle of sine `sine`
/// (module doc).
pub fn edge_rate(radius_b: f64, spread: f64, sine: f64) -> f64 {
    radius_b + 2.0 * (spread + 2.0 * MAX_SHIFT * radius_b) / sine
}
