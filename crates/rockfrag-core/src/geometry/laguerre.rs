//! Laguerre (power) tessellation of a convex polyhedron.
//!
//! Cell i = {x ∈ parent : |x − p_i|² − w_i ≤ |x − p_j|² − w_j ∀ j}. Each inequality is the
//! half-space 2 (p_j − p_i)·x ≤ |p_j|² − |p_i|² + w_i − w_j, whose plane lies at the signed
//! distance t_j = (d_j² + w_i − w_j) / (2 d_j) from p_i along p_j − p_i (d_j = |p_j − p_i|).
//! Cells are built by clipping the parent with these half-spaces (Aurenhammer 1987, SIAM J.
//! Comput. 16:78–96), nearest generators first. As in voro++ (Rycroft 2009, Chaos 19:041111),
//! generators are binned in a grid and scanned in rings of grid cells around p_i, and a cell
//! stops early: a plane with t_j ≥ R_i, the distance from p_i to the cell's farthest vertex,
//! cannot cut the cell (see [`cell`] for the bound on the rings not yet scanned). The pair (i, j)
//! uses bit-for-bit opposite planes, so neighbouring cells share their faces exactly.
use super::bins::Bins;
use super::clip::ClipOutcome;
use super::error::GeometryError;
use super::polyhedron::ConvexPolyhedron;
use crate::math::Vec3;
use rayon::prelude::*;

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
    let bins = Bins::new(&pts, 1.5);
    let w_max = weights.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let cells = (0..pts.len())
        .into_par_iter()
        .map(|i| cell(&local, &bins, &pts, weights, w_max, i).map(|c| c.translated(origin)))
        .collect();
    Ok(cells)
}

/// Cell `i`, or `None` if it is empty. Neighbours come ring by ring of grid cells around p_i,
/// each ring in order of plane distance; a generator in a ring beyond k lies at d ≥ k·h, so
/// its plane is at t ≥ (d² − (w_max − w_i)) / (2d), which grows with d: once that bound
/// reaches the cell's radius R_i, no farther generator can cut the cell.
fn cell(parent: &ConvexPolyhedron, bins: &Bins, pts: &[Vec3], weights: &[f64], w_max: f64, i: usize) -> Option<ConvexPolyhedron> {
    let (p, w) = (pts[i], weights[i]);
    let centre = bins.cell_of(p);
    let slack = w_max - w;
    let mut cell: Option<ConvexPolyhedron> = None; // None: still the whole parent
    let mut radius = parent.bounding_radius_about(p);
    let mut ring: Vec<(f64, u32)> = Vec::new();
    for k in 0.. {
        if !bins.ring_exists(centre, k) {
            break;
        }
        // (plane distance t_j, j) of the ring's generators; coincident ones decide at once.
        ring.clear();
        let mut loses_tie = false;
        bins.for_each_in_ring(centre, k, |j| {
            let (q, wj) = (pts[j as usize], weights[j as usize]);
            let d = q.distance(p);
            if j as usize == i {
            } else if d == 0.0 {
                loses_tie |= wj > w || (wj == w && (j as usize) < i);
            } else {
                ring.push(((d * d + w - wj) / (2.0 * d), j));
            }
        });
        if loses_tie {
            return None;
        }
        ring.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for &(t, j) in &ring {
            if t >= radius {
                break; // this plane misses the cell, and so do the rest of the ring
            }
            let (q, wj) = (pts[j as usize], weights[j as usize]);
            let normal = q - p;
            let offset = 0.5 * ((q.length_squared() - p.length_squared()) + (w - wj));
            match cell.as_ref().unwrap_or(parent).clip_outcome(normal, offset) {
                ClipOutcome::Unchanged => {}
                ClipOutcome::Empty => return None,
                ClipOutcome::Clipped(c) => {
                    radius = c.bounding_radius_about(p);
                    cell = Some(c);
                }
            }
        }
        let d = k as f64 * bins.side();
        if d > 0.0 && (d * d - slack) / (2.0 * d) >= radius {
            break;
        }
    }
    Some(cell.unwrap_or_else(|| parent.clone()))
}
