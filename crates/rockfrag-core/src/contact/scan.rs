//! The scan "which of these vectors maximises v · d", for a shape's support function (max
//! over vertices of v·d) and most aligned face (max over face normals of n·d): coordinates
//! stored in blocks of four vectors' x, y and z, scanned in four independent lanes with selects
//! instead of branches, which the compiler vectorises. Hand-written: parry scans an array of
//! points with a branch per point.
use crate::math::Vec3;

/// Lanes of a [`Scan`].
const LANES: usize = 4;

/// A set of vectors stored for the scan "which one maximises v · d": blocks of [`LANES`]
/// vectors, each block their x, then y, then z coordinates (one contiguous array, read front to
/// back), the last block padded by repeating vector 0 (lane 0 holds vector 0 itself, so a
/// repeat never changes the winner's index).
#[derive(Clone, Debug)]
pub struct Scan {
    blocks: Vec<[[f64; LANES]; 3]>,
    /// The number of vectors (the rest of the last block is padding).
    len: usize,
}

impl Scan {
    pub fn new(vectors: &[Vec3]) -> Scan {
        let blocks = (0..vectors.len().div_ceil(LANES))
            .map(|k| std::array::from_fn(|c| std::array::from_fn(|l| vectors.get(k * LANES + l).unwrap_or(&vectors[0])[c])))
            .collect();
        Scan { blocks, len: vectors.len() }
    }

    /// The index maximising v · d (the lowest index among equal maxima) and v · d.
    pub fn argmax(&self, d: Vec3) -> (usize, f64) {
        let mut best = [f64::NEG_INFINITY; LANES];
        let mut index = [0usize; LANES];
        for (k, [x, y, z]) in self.blocks.iter().enumerate() {
            for l in 0..LANES {
                let dot = x[l] * d.x + y[l] * d.y + z[l] * d.z;
                let better = dot > best[l];
                best[l] = if better { dot } else { best[l] };
                index[l] = if better { k * LANES + l } else { index[l] };
            }
        }
        (1..LANES).fold((index[0], best[0]), |(i, b), l| if best[l] > b || best[l] == b && index[l] < i { (index[l], best[l]) } else { (i, b) })
    }

    /// [`Scan::argmax`] (the same index and value, bit for bit) and the largest v · d of the
    /// other vectors (the runner-up, −∞ if there is none; of −0 and +0 the first in the
    /// lanes' order), in one pass: what a margin between the best and the second best needs,
    /// without a second pass over the vectors. The padding is left out (a repeat of vector 0
    /// would be its own runner-up); it never decides `argmax`'s answer either, so leaving it
    /// out gives the same index and value.
    pub fn argmax_and_runner_up(&self, d: Vec3) -> (usize, f64, f64) {
        let mut best = [f64::NEG_INFINITY; LANES];
        let mut second = [f64::NEG_INFINITY; LANES];
        let mut index = [0usize; LANES];
        for (k, [x, y, z]) in self.blocks.iter().enumerate() {
            for l in 0..LANES {
                let i = k * LANES + l;
                let real = i < self.len;
                let dot = x[l] * d.x + y[l] * d.y + z[l] * d.z;
                let better = real && dot > best[l];
                second[l] = if better { best[l] } else if real && dot > second[l] { dot } else { second[l] };
                best[l] = if better { dot } else { best[l] };
                index[l] = if better { i } else { index[l] };
            }
        }
        let (i, b, lane) = (1..LANES).fold((index[0], best[0], 0), |(i, b, m), l| if best[l] > b || best[l] == b && index[l] < i { (index[l], best[l], l) } else { (i, b, m) });
        // The runner-up: the winner's lane's second best, or another lane's best.
        let runner_up = (0..LANES).map(|l| if l == lane { second[l] } else { best[l] }).fold(f64::NEG_INFINITY, f64::max);
        (i, b, runner_up)
    }
}
