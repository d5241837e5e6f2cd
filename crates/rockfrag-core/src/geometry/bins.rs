//! A uniform grid of points for nearest-first neighbour scans (counting sort into cells).
use crate::math::Vec3;

/// Points binned into cubic cells of side `h` over their bounding box.
pub(crate) struct Bins {
    lo: Vec3,
    h: f64,
    dims: [usize; 3],
    /// Points of cell c are `items[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Bins {
    /// About `per_cell` points per occupied cell for a uniform cloud.
    pub(crate) fn new(points: &[Vec3], per_cell: f64) -> Bins {
        let lo = points.iter().copied().fold(Vec3::splat(f64::INFINITY), Vec3::min);
        let hi = points.iter().copied().fold(Vec3::splat(f64::NEG_INFINITY), Vec3::max);
        let extent = hi - lo;
        // Shrink the side from the largest extent until there are about n / per_cell cells:
        // works for solid, flat and linear clouds alike.
        let cells = |h: f64| extent.to_array().map(|e| (e / h).floor().min(1e6) as usize + 1);
        let target = (points.len() as f64 / per_cell).max(1.0);
        let largest = extent.max_element().max(f64::MIN_POSITIVE);
        let mut h = largest;
        while (cells(h).iter().product::<usize>() as f64) < target && h > largest * 1e-6 {
            h /= 1.26;
        }
        let dims = cells(h);
        let n_cells = dims.iter().product::<usize>();
        let mut start = vec![0u32; n_cells + 1];
        let ids: Vec<usize> = points.iter().map(|p| Self::flat(dims, Self::coords(lo, h, dims, *p))).collect();
        for &c in &ids {
            start[c + 1] += 1;
        }
        for c in 0..n_cells {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut items = vec![0u32; points.len()];
        for (i, &c) in ids.iter().enumerate() {
            items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        Bins { lo, h, dims, start, items }
    }

    /// Side of a cell.
    pub(crate) fn side(&self) -> f64 {
        self.h
    }

    /// The cell holding `p` (clamped to the grid).
    pub(crate) fn cell_of(&self, p: Vec3) -> [usize; 3] {
        Self::coords(self.lo, self.h, self.dims, p)
    }

    fn coords(lo: Vec3, h: f64, dims: [usize; 3], p: Vec3) -> [usize; 3] {
        let q = ((p - lo) / h).to_array();
        [0, 1, 2].map(|k| (q[k].max(0.0) as usize).min(dims[k] - 1))
    }

    fn flat(dims: [usize; 3], c: [usize; 3]) -> usize {
        (c[2] * dims[1] + c[1]) * dims[0] + c[0]
    }

    /// Whether ring `k` around `centre` has any cell inside the grid.
    pub(crate) fn ring_exists(&self, centre: [usize; 3], k: usize) -> bool {
        (0..3).any(|a| centre[a] >= k || centre[a] + k < self.dims[a])
    }

    /// Calls `f` with every point in the cells at Chebyshev distance exactly `k` from `centre`.
    /// Points there are at least (k − 1)·side from any point of the centre cell.
    pub(crate) fn for_each_in_ring(&self, centre: [usize; 3], k: usize, mut f: impl FnMut(u32)) {
        let k = k as isize;
        let range = |a: usize| {
            let c = centre[a] as isize;
            ((c - k).max(0), (c + k).min(self.dims[a] as isize - 1))
        };
        let ((x0, x1), (y0, y1), (z0, z1)) = (range(0), range(1), range(2));
        let c = centre.map(|v| v as isize);
        for z in z0..=z1 {
            for y in y0..=y1 {
                let mut visit = |x: isize| {
                    let cell = Self::flat(self.dims, [x as usize, y as usize, z as usize]);
                    for &i in &self.items[self.start[cell] as usize..self.start[cell + 1] as usize] {
                        f(i);
                    }
                };
                // Rows on the shell's top, bottom, front or back are whole; others: two ends.
                if (z - c[2]).abs() == k || (y - c[1]).abs() == k {
                    (x0..=x1).for_each(&mut visit);
                } else {
                    [c[0] - k, c[0] + k].into_iter().filter(|x| (x0..=x1).contains(x)).for_each(&mut visit);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rings_visit_every_point_once_and_respect_the_distance_bound() {
        let mut s = 7u64;
        let mut u = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for layout in 0..3 {
            let pts: Vec<Vec3> = (0..300)
                .map(|_| Vec3::new(u(), if layout > 0 { u() } else { 0.5 }, if layout > 1 { u() } else { 0.5 }))
                .collect();
            let bins = Bins::new(&pts, 1.5);
            for &i in &[0usize, 17, 299] {
                let centre = bins.cell_of(pts[i]);
                let mut seen = vec![0; pts.len()];
                for k in 0.. {
                    if !bins.ring_exists(centre, k) {
                        break;
                    }
                    bins.for_each_in_ring(centre, k, |j| {
                        seen[j as usize] += 1;
                        let d = pts[j as usize].distance(pts[i]);
                        assert!(k == 0 || d >= (k as f64 - 1.0) * bins.side() - 1e-12);
                    });
                }
                assert!(seen.iter().all(|&c| c == 1), "layout {layout}");
            }
        }
    }
}
