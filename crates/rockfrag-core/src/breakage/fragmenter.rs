//! Fragment geometry on breakage (spec §4): a Laguerre (power) tessellation of the parent.
//!
//! 1. Target sizes come from the progeny curve ([`target_sizes`](super::targets::target_sizes)).
//! 2. Generators: uniform candidate points inside the parent are ranked by their distance from
//!    the contact point that delivered the most energy; the fragments, smallest first, take
//!    consecutive volume shells around it (fragment k's generator is a random candidate of the
//!    shell whose volume fraction equals its target's), so small fragments sit near the contact
//!    point and large ones far from it.
//!    ([`GeneratorLayout::Uniform`] instead takes uniform points: no size gradient.)
//! 3. Weights start at w_k = r_k² (r_k the target's equivalent radius: larger targets push their
//!    power bisectors outward) and are iterated, w_k += r_k² − r_k,actual², keeping the iterate
//!    with the smallest total volume error. Generators stay put: moving them to their cells'
//!    centroids (Lloyd-type relaxation) was measured to spread the small fragments away from the
//!    contact point and to match the progeny curve less well. ([`CellWeights::Equal`]: all zero,
//!    a plain Voronoi tessellation.)
//! 4. Cells smaller than the minimum fragment size (and empty cells) are merged into their
//!    neighbours by re-tessellating without their generators: the union of two adjacent convex
//!    cells is not convex in general, while a Laguerre tessellation with one generator fewer
//!    still partitions the parent exactly, so Σ cell volumes = parent volume to round-off.
//! 5. Kinematics: each fragment gets v_parent + ω × (x_frag − x_parent) and ω, which conserves
//!    linear and angular momentum (orbital + spin, by the parallel-axis theorem) exactly.
use super::choices::{CellWeights, FinesPolicy, GeneratorLayout};
use super::targets::Targets;
use crate::geometry::{laguerre_cells, ConvexPolyhedron};
use crate::math::Vec3;
use rand::{Rng, RngExt};
use std::f64::consts::PI;

/// Number of weight iterations of the tessellation.
const WEIGHT_ITERATIONS: usize = 12;

/// One fragment in the world frame.
#[derive(Clone, Debug)]
pub struct Fragment {
    /// Shape in world coordinates.
    pub shape: ConvexPolyhedron,
    /// Velocity of its centroid: v_parent + ω × (x_frag − x_parent).
    pub velocity: Vec3,
    /// Angular velocity (the parent's).
    pub angular_velocity: Vec3,
}

/// The fragments of one breakage and the fines it booked.
#[derive(Clone, Debug)]
pub struct Fragmentation {
    /// The fragment bodies.
    pub fragments: Vec<Fragment>,
    /// Volume booked as fines (m³); zero with [`FinesPolicy::Absorb`].
    pub fines_volume: f64,
}

/// The generator layout and the weights of the tessellation (see [`GeneratorLayout`],
/// [`CellWeights`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CellRules {
    /// Where the generators go.
    pub generators: GeneratorLayout,
    /// How the cells are weighted.
    pub weights: CellWeights,
}

/// Split `parent` (world frame; moving with `velocity` at its centroid and `angular_velocity`)
/// into fragments of about the `targets` sizes, concentrated at `contact_point`, by `rules`.
/// `min_size` is the minimum fragment size (m): no cell smaller than it is kept. With
/// [`FinesPolicy::Fragments`] the targets already hold the cutoff-size fragments
/// ([`Targets::with_cutoff_fragments`]) and what is left of the fines is absorbed.
#[allow(clippy::too_many_arguments)]
pub fn fragment<R: Rng>(
    parent: &ConvexPolyhedron,
    velocity: Vec3,
    angular_velocity: Vec3,
    contact_point: Vec3,
    targets: &Targets,
    min_size: f64,
    fines: FinesPolicy,
    rules: CellRules,
    rng: &mut R,
) -> Result<Fragmentation, String> {
    let volume = parent.volume();
    let cells = if targets.sizes.len() < 2 {
        vec![parent.clone()]
    } else {
        tessellate(parent, contact_point, &targets.sizes, min_size, rules, rng)?
    };
    let (shrink, fines_volume) = match fines {
        FinesPolicy::Absorb | FinesPolicy::Fragments => (1.0, 0.0),
        FinesPolicy::Book => ((1.0 - targets.fines_fraction).cbrt(), targets.fines_fraction * volume),
    };
    let x_parent = parent.centroid();
    let fragments = cells
        .into_iter()
        .map(|cell| {
            let c = cell.centroid();
            let shape = if shrink < 1.0 { cell.translated(-c).scaled(shrink).translated(c) } else { cell };
            Fragment { shape, velocity: velocity + angular_velocity.cross(c - x_parent), angular_velocity }
        })
        .collect();
    Ok(Fragmentation { fragments, fines_volume })
}

/// The cells of a Laguerre tessellation of `parent` whose volumes approach the target sizes
/// (normalised to fill the parent), none smaller than `min_size`.
fn tessellate<R: Rng>(
    parent: &ConvexPolyhedron,
    contact_point: Vec3,
    sizes: &[f64],
    min_size: f64,
    rules: CellRules,
    rng: &mut R,
) -> Result<Vec<ConvexPolyhedron>, String> {
    let volume = parent.volume();
    // Targets smallest first, volumes scaled to fill the parent (absorbs the fines).
    let mut target: Vec<f64> = sizes.iter().rev().map(|d| PI / 6.0 * d * d * d).collect();
    let scale = volume / target.iter().sum::<f64>();
    target.iter_mut().for_each(|v| *v *= scale);
    let points = match rules.generators {
        GeneratorLayout::Shells => shell_generators(parent, contact_point, &target, rng),
        GeneratorLayout::Uniform => uniform_points(parent, target.len(), rng),
    };
    let radius2 = |v: f64| (3.0 * v / (4.0 * PI)).cbrt().powi(2);
    let (mut weights, iterations): (Vec<f64>, usize) = match rules.weights {
        CellWeights::Targets => (target.iter().map(|&v| radius2(v)).collect(), WEIGHT_ITERATIONS),
        CellWeights::Equal => (vec![0.0; target.len()], 1),
    };
    let iterate = rules.weights == CellWeights::Targets;
    let cells_of = |p: &[Vec3], w: &[f64]| laguerre_cells(parent, p, w).map_err(|e| format!("fragmenter: {e}"));
    let mut best: Option<(f64, Vec<Vec3>, Vec<f64>)> = None;
    for _ in 0..iterations {
        let cells = cells_of(&points, &weights)?;
        let actual: Vec<f64> = cells.iter().map(|c| c.as_ref().map_or(0.0, |c| c.volume())).collect();
        let error: f64 = actual.iter().zip(&target).map(|(a, t)| (a - t).abs()).sum();
        // The weights that gave this error (kept before they are updated).
        if best.as_ref().is_none_or(|b| error < b.0) {
            best = Some((error, points.clone(), weights.clone()));
        }
        if iterate {
            weights.iter_mut().zip(actual.iter().zip(&target)).for_each(|(w, (&a, &t))| *w += radius2(t) - radius2(a));
        }
    }
    let (_, mut points, mut weights) = best.expect("at least one iteration");
    // Merge: drop the generators of empty or too-small cells and re-tessellate, until none is
    // left (all of one round at once: each round removes at least one generator).
    let min_volume = PI / 6.0 * min_size.powi(3);
    loop {
        let cells = cells_of(&points, &weights)?;
        let volumes: Vec<f64> = cells.iter().map(|c| c.as_ref().map_or(0.0, |c| c.volume())).collect();
        let largest = volumes.iter().copied().fold(0.0, f64::max);
        // Keep the large enough cells (the largest one in any case).
        let keep = |v: f64| v >= min_volume.min(largest);
        if volumes.iter().all(|&v| keep(v)) {
            return Ok(cells.into_iter().flatten().collect());
        }
        (points, weights) =
            points.iter().zip(&weights).zip(&volumes).filter(|(_, &v)| keep(v)).map(|((p, w), _)| (*p, *w)).unzip();
    }
}

/// Generator points: fragment k (targets smallest first) takes a random candidate of the
/// volume shell around `contact_point` whose volume fraction equals its target's.
fn shell_generators<R: Rng>(parent: &ConvexPolyhedron, contact_point: Vec3, target: &[f64], rng: &mut R) -> Vec<Vec3> {
    let volume: f64 = target.iter().sum();
    let smallest = target.iter().copied().fold(f64::INFINITY, f64::min) / volume;
    let n = ((4.0 / smallest).ceil() as usize).clamp(2000, 200_000).max(4 * target.len());
    let candidates = uniform_points(parent, n, rng);
    let mut ranked: Vec<(f64, Vec3)> = candidates.into_iter().map(|p| (p.distance_squared(contact_point), p)).collect();
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut cumulative = 0.0;
    let mut next_free = 0usize;
    target
        .iter()
        .map(|&v| {
            let lo = ((cumulative / volume) * ranked.len() as f64) as usize;
            cumulative += v;
            let hi = ((cumulative / volume) * ranked.len() as f64) as usize;
            let lo = lo.max(next_free).min(ranked.len() - 1);
            let hi = hi.max(lo + 1).min(ranked.len());
            let pick = rng.random_range(lo..hi);
            next_free = pick + 1;
            ranked[pick].1
        })
        .collect()
}

/// `n` points uniform in the parent, by rejection from its bounding box.
fn uniform_points<R: Rng>(parent: &ConvexPolyhedron, n: usize, rng: &mut R) -> Vec<Vec3> {
    let (lo, hi) = parent
        .vertices()
        .iter()
        .fold((Vec3::splat(f64::INFINITY), Vec3::splat(f64::NEG_INFINITY)), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    let inside = |x: Vec3| parent.face_normals().iter().zip(parent.face_offsets()).all(|(nk, &ok)| nk.dot(x) <= ok);
    let mut points = Vec::with_capacity(n);
    while points.len() < n {
        let x = lo + (hi - lo) * Vec3::new(rng.random(), rng.random(), rng.random());
        if inside(x) {
            points.push(x);
        }
    }
    points
}
