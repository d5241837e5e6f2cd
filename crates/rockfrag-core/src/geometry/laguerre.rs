//! Laguerre (power) tessellation of a convex polyhedron.
//!
//! Cell i = {x ∈ parent : |x − p_i|² − w_i ≤ |x − p_j|² − w_j ∀ j}. Each inequality is the
//! half-space 2 (p_j − p_i)·x ≤ |p_j|² − |p_i|² + w_i − w_j, whose plane lies at the signed
//! distance t_j = (d_j² + w_i − w_j) / (2 d_j) from p_i along p_j − p_i (d_j = |p_j − p_i|).
//! Cells are built by clipping the parent with these half-spaces (Aurenhammer 1987, SIAM J.
//! Comput. 16:78–96), nearest planes first. As in voro++ (Rycroft 2009, Chaos 19:041111), a
//! cell stops early: a plane with t_j ≥ R_i, the distance from p_i to the cell's farthest
//! vertex, cannot cut the cell, and neither can any later plane in t order. The pair (i, j)
//! uses bit-for-bit opposite planes, so neighbouring cells share their faces exactly.
use super::clip::ClipOutcome;
use super::error::GeometryError;
use super::polyhedron::ConvexPolyhedron;
use crate::math::Vec3;
use rayon::prelude::*;

/// How many nearest planes are ordered before the rest (most cells finish within them).
const FIRST_BATCH: usize = 64;

/// The Laguerre cells of `points` (with `weights`) inside `parent`: one entry per generator,
/// `None` where the cell is empty.
///
/// Generators may lie outside the parent, coincide, or carry any finite weights. Of coincident
/// generators the larger weight wins, and of equal weights the lower index. The cells' volumes
/// add up to the parent's to round-off. Cells are computed in parallel (rayon); the result
/// does not depend on the thread count.
pub fn laguerre_cells(
    parent: &ConvexPolyhedron,
    points: &[Vec3],
    weights: &[f64],
) -> Result<Vec<Option<ConvexPolyhedron>>, GeometryError> {
    if points.len() != weights.len() {
        return Err(GeometryError::Mismatch(format!(
            "laguerre_cells: {} points but {} weights (one weight per generator)",
            points.len(),
            weights.len()
        )));
    }
    if let Some(i) = points.iter().position(|p| !p.is_finite()) {
        return Err(GeometryError::NotFinite(format!("laguerre_cells: point {i} = {:?} is not finite", points[i])));
    }
    if let Some(i) = weights.iter().position(|w| !w.is_finite()) {
        return Err(GeometryError::NotFinite(format!("laguerre_cells: weight {i} = {} is not finite", weights[i])));
    }
    // Work about the parent's centroid so |p|² differences keep their precision.
    let origin = parent.centroid();
    let local = parent.translated(-origin);
    let pts: Vec<Vec3> = points.iter().map(|&p| p - origin).collect();
    let cells = (0..pts.len())
        .into_par_iter()
        .map(|i| cell(&local, &pts, weights, i).map(|c| c.translated(origin)))
        .collect();
    Ok(cells)
}

/// Cell `i`, or `None` if it is empty.
fn cell(parent: &ConvexPolyhedron, pts: &[Vec3], weights: &[f64], i: usize) -> Option<ConvexPolyhedron> {
    let (p, w) = (pts[i], weights[i]);
    // (plane distance t_j, j) for every other generator; coincident ones decide at once.
    let mut planes: Vec<(f64, u32)> = Vec::with_capacity(pts.len());
    for (j, (&q, &wj)) in pts.iter().zip(weights).enumerate() {
        if j == i {
            continue;
        }
        let d = q.distance(p);
        if d == 0.0 {
            if wj > w || (wj == w && j < i) {
                return None;
            }
            continue;
        }
        planes.push(((d * d + w - wj) / (2.0 * d), j as u32));
    }
    let mut cell: Option<ConvexPolyhedron> = None; // None: still the whole parent
    let mut radius = parent.bounding_radius_about(p);
    // Order the nearest planes first and the rest only if the cell needs them.
    let by_t = |a: &(f64, u32), b: &(f64, u32)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
    let batch = FIRST_BATCH.min(planes.len());
    if batch < planes.len() {
        planes.select_nth_unstable_by(batch, by_t);
    }
    planes[..batch].sort_unstable_by(by_t);
    for k in 0..planes.len() {
        if k == batch {
            planes[batch..].sort_unstable_by(by_t);
        }
        let (t, j) = planes[k];
        if t >= radius {
            break; // this plane misses the cell, and every later plane is at least as far
        }
        let (q, wj) = (pts[j as usize], weights[j as usize]);
        let normal = q - p;
        let offset = 0.5 * ((q.length_squared() - p.length_squared()) + (w - wj));
        let current = cell.as_ref().unwrap_or(parent);
        match current.clip_outcome(normal, offset) {
            ClipOutcome::Unchanged => {}
            ClipOutcome::Empty => return None,
            ClipOutcome::Clipped(c) => {
                radius = c.bounding_radius_about(p);
                cell = Some(c);
            }
        }
    }
    Some(cell.unwrap_or_else(|| parent.clone()))
}
