//! Stage 3 of a polyhedron pair: the cached separating axis (warm start). Reads: the axis kept
//! from the previous step (world frame, a -> b) and the two support vertices kept along it.
//! Returns: the gap between the two bodies' support intervals along the axis. Certifies: a
//! positive gap separates the two convex bodies by at least that much (then nothing else is
//! computed for the pair, and the gap is its clearance); otherwise the pair goes on to GJK/EPA.
use super::contact_geometry::Placed;
use super::kept_scans::KeptSupport;
use crate::math::Vec3;

/// Gap between the support intervals of a and b along the world axis `n` (> 0: separated).
pub fn gap_along(a: Placed, b: Placed, n: Vec3) -> f64 {
    let max_a = a.position.dot(n) + a.shape.support(a.orientation.inverse() * n);
    let min_b = b.position.dot(n) - b.shape.support(b.orientation.inverse() * -n);
    min_b - max_a
}

/// [`gap_along`], the same value, with the two support vertices kept in `kept` (a's, b's): a
/// pair a hair apart is tested every step, and its supports barely turn.
pub fn gap_along_kept(a: Placed, b: Placed, n: Vec3, kept: &mut [KeptSupport; 2]) -> f64 {
    let max_a = a.position.dot(n) + a.shape.support_kept(a.orientation.inverse() * n, &mut kept[0]);
    let min_b = b.position.dot(n) - b.shape.support_kept(b.orientation.inverse() * -n, &mut kept[1]);
    min_b - max_a
}
