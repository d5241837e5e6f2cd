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

    /// [`Scan::argmax`] (the same index and value, bit for bit), the runner-up and the third
    /// largest v · d, in one pass: what keeping the best two vectors with the margin to the
    /// third needs, without a second pass. Scanned in index order with strict comparisons, so
    /// the first of equal maxima leads, as in `argmax`; the padding is left out (a repeat of
    /// vector 0 would be its own runner-up), and it never decides `argmax`'s answer either.
    pub fn leaders(&self, d: Vec3) -> Leaders {
        let mut top = Leaders { first: (0, f64::NEG_INFINITY), second: (0, f64::NEG_INFINITY), third: f64::NEG_INFINITY };
        for (k, [x, y, z]) in self.blocks.iter().enumerate() {
            for l in 0..LANES.min(self.len - k * LANES) {
                let dot = x[l] * d.x + y[l] * d.y + z[l] * d.z;
                if dot > top.first.1 {
                    (top.third, top.second, top.first) = (top.second.1, top.first, (k * LANES + l, dot));
                } else if dot > top.second.1 {
                    (top.third, top.second) = (top.second.1, (k * LANES + l, dot));
                } else if dot > top.third {
                    top.third = dot;
                }
            }
        }
        top
    }
}

/// The vectors of a [`Scan`] leading along a direction d ([`Scan::leaders`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leaders {
    /// [`Scan::argmax`]: the index and v · d of the best vector.
    pub first: (usize, f64),
    /// The index and v · d of the best of the others ((0, −∞) if there are none).
    pub second: (usize, f64),
    /// The largest v · d of the vectors other than these two (−∞ if there are none).
    pub third: f64,
}

