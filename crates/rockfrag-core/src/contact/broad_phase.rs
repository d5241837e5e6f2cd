//! Sort-and-sweep broad phase on bounding boxes of inflated bounding spheres.
//!
//! Each body is a sphere (centroid, bounding radius + Verlet margin); spheres are
//! rotation-invariant, so the candidate list stays valid until some body has moved farther
//! than its own margin (two bodies can only come into contact after d_i + d_j > m_i + m_j).
//! Sweeping along the axis of largest spread copes with any mix of sizes (a 2 m block only
//! meets what its interval spans) without the cell-size tuning of a grid. The buffers are
//! kept between rebuilds: no allocation once warmed up.
use crate::math::Vec3;

/// Reusable sort-and-sweep state.
#[derive(Clone, Debug, Default)]
pub struct SweepAndPrune {
    order: Vec<usize>,
    lower: Vec<f64>,
}

impl SweepAndPrune {
    /// Pairs (i, j), i < j, whose boxes `centre ± radius` overlap, written sorted into `out`.
    /// `skip(i, j)` drops pairs that need no contact (two fixed bodies).
    pub fn pairs(&mut self, centres: &[Vec3], radii: &[f64], skip: impl Fn(usize, usize) -> bool, out: &mut Vec<(usize, usize)>) {
        out.clear();
        let n = centres.len();
        if n < 2 {
            return;
        }
        let mean = centres.iter().fold(Vec3::ZERO, |s, c| s + *c) / n as f64;
        let spread = centres.iter().fold(Vec3::ZERO, |s, c| s + (*c - mean) * (*c - mean));
        let axis = if spread.x >= spread.y && spread.x >= spread.z { 0 } else if spread.y >= spread.z { 1 } else { 2 };
        self.lower.clear();
        self.lower.extend(centres.iter().zip(radii).map(|(c, r)| c[axis] - r));
        self.order.clear();
        self.order.extend(0..n);
        let lower = &self.lower;
        self.order.sort_unstable_by(|&i, &j| lower[i].total_cmp(&lower[j]).then(i.cmp(&j)));
        for (k, &i) in self.order.iter().enumerate() {
            let upper = centres[i][axis] + radii[i];
            for &j in &self.order[k + 1..] {
                if lower[j] > upper {
                    break;
                }
                let d = (centres[i] - centres[j]).abs();
                let reach = radii[i] + radii[j];
                if d.x <= reach && d.y <= reach && d.z <= reach {
                    let pair = (i.min(j), i.max(j));
                    if !skip(pair.0, pair.1) {
                        out.push(pair);
                    }
                }
            }
        }
        out.sort_unstable();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_exactly_the_overlapping_boxes_of_mixed_sizes() {
        let mut centres = Vec::new();
        let mut radii = Vec::new();
        let mut state = 12345u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for k in 0..300 {
            centres.push(Vec3::new(next() * 4.0, next() * 4.0, next()));
            radii.push(if k == 0 { 1.0 } else { 0.005 + 0.1 * next() });
        }
        let mut out = Vec::new();
        SweepAndPrune::default().pairs(&centres, &radii, |_, _| false, &mut out);
        let mut brute = Vec::new();
        for i in 0..300 {
            for j in i + 1..300 {
                let d = (centres[i] - centres[j]).abs();
                let r = radii[i] + radii[j];
                if d.x <= r && d.y <= r && d.z <= r {
                    brute.push((i, j));
                }
            }
        }
        assert_eq!(out, brute);
        assert!(!out.is_empty());
    }
}
