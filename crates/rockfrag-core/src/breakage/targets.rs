//! Fragment target sizes drawn from the progeny curve (spec §4).
use super::progeny::ProgenyCurve;
use rand::{Rng, RngExt};
use std::f64::consts::PI;

/// Target sizes and the fines left over.
#[derive(Clone, Debug, PartialEq)]
pub struct Targets {
    /// Volume-equivalent diameters of the fragments (m), largest first, all ≥ the minimum size.
    pub sizes: Vec<f64>,
    /// Fraction of the parent volume finer than the minimum size (not drawn as fragments).
    pub fines_fraction: f64,
}

impl Targets {
    /// The fines made into fragments at the minimum size ([`FinesPolicy::Fragments`](super::FinesPolicy::Fragments)):
    /// the volume F(d_min)·V passing `min_size` is cut into n = ⌊F(d_min) V / v(d_min)⌋ equal
    /// fragments (each of size ≥ `min_size`, exactly [F(d_min) V / n]^(1/3)·(6/π)^(1/3)), appended
    /// after the drawn sizes; the fines fraction left is zero, or the whole fines fraction when
    /// it holds less than one fragment of the minimum size (it is then absorbed).
    pub fn with_cutoff_fragments(mut self, parent_volume: f64, min_size: f64) -> Targets {
        let fines = self.fines_fraction * parent_volume;
        let n = (fines / (PI / 6.0 * min_size.powi(3))).floor();
        if n >= 1.0 {
            let size = (6.0 * fines / (PI * n)).cbrt();
            self.sizes.extend(std::iter::repeat_n(size, n as usize));
            self.fines_fraction = 0.0;
        }
        self
    }
}

/// Number of log-size bins of the number distribution.
const BINS: usize = 512;

/// Draw fragment sizes from `curve` for a parent of volume `parent_volume` (m³): sizes in
/// [`min_size`, d_i], largest first, using the parent volume not booked as fines.
///
/// Material finer than `min_size` is the fines fraction F(d_min). The rest is cut into
/// fragments whose sizes are independent draws from the number distribution of the progeny,
/// n(d) ∝ (dF/dd) / v(d) with v(d) = (π/6)d³ (the mass distribution F divided by the mass of
/// one fragment), until the non-fines volume is used; the last draw overshoots it, so all
/// sizes are then scaled by one factor to fill it exactly (sizes that fall below `min_size`
/// are dropped; the tessellation shares their volume out). Independent draws give a mass
/// distribution that follows F in expectation (renewal-reward). Measured (200 draws, t10 =
/// 0.1): passing d/10, d/4, d/2 within +0.003, +0.009, +0.035 of F; cutting the last draw down
/// instead gave +0.07 at d/2, and consuming the mass axis band by band (each next size from the
/// remaining mass distribution) −0.085, as a coarse draw also takes more of the parent.
pub fn target_sizes<R: Rng>(curve: &ProgenyCurve, parent_volume: f64, min_size: f64, rng: &mut R) -> Targets {
    let d_max = curve.parent_size();
    let fines_fraction = curve.passing(min_size).min(1.0);
    let volume_of = |d: f64| PI / 6.0 * d * d * d;
    if min_size >= d_max {
        return Targets { sizes: vec![], fines_fraction };
    }
    // Cumulative number per unit parent volume over log-size bins (midpoint rule per bin).
    let (l0, l1) = (min_size.ln(), d_max.ln());
    let edges: Vec<f64> = (0..=BINS).map(|k| l0 + (l1 - l0) * k as f64 / BINS as f64).collect();
    let mut cumulative = vec![0.0; BINS + 1];
    for k in 0..BINS {
        let mass = curve.passing(edges[k + 1].exp()) - curve.passing(edges[k].exp());
        cumulative[k + 1] = cumulative[k] + mass / volume_of((0.5 * (edges[k] + edges[k + 1])).exp());
    }
    let total = cumulative[BINS];
    let mut left = (1.0 - fines_fraction) * parent_volume;
    let mut sizes = Vec::new();
    while left > 0.0 && total > 0.0 {
        let u = rng.random::<f64>() * total;
        let k = cumulative.partition_point(|&c| c <= u).clamp(1, BINS) - 1;
        let width = cumulative[k + 1] - cumulative[k];
        let s = if width > 0.0 { (u - cumulative[k]) / width } else { 0.5 };
        let d = (edges[k] + s * (edges[k + 1] - edges[k])).exp();
        left -= volume_of(d);
        sizes.push(d);
    }
    // The last draw overshoots the volume: scale all sizes so they fill it exactly.
    let scale = (1.0 - (-left) / (((1.0 - fines_fraction) * parent_volume) - left)).cbrt();
    sizes.iter_mut().for_each(|d| *d *= scale);
    sizes.retain(|&d| d >= min_size);
    sizes.sort_by(|a, b| b.total_cmp(a));
    Targets { sizes, fines_fraction }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cutoff_fragments_hold_the_mass_passing_the_cutoff_at_the_cutoff_size() {
        let p = crate::material::BreakageParams::ore();
        let (d, min_size) = (0.5, 0.025);
        let v = PI / 6.0 * d * d * d;
        for t10 in [0.1, 0.3, 0.6] {
            let curve = ProgenyCurve::new(t10, d, &p).unwrap();
            let drawn = target_sizes(&curve, v, min_size, &mut rng::stream(7, "targets", 0));
            let passing = curve.passing(min_size);
            let t = drawn.clone().with_cutoff_fragments(v, min_size);
            let added = &t.sizes[drawn.sizes.len()..];
            let n = (passing * v / (PI / 6.0 * min_size.powi(3))).floor();
            assert_eq!(added.len() as f64, n, "t10 {t10}");
            let volume: f64 = added.iter().map(|s| PI / 6.0 * s.powi(3)).sum();
            assert!((volume - passing * v).abs() < 1e-12 * v, "t10 {t10}: {volume} vs F(d_min) V = {}", passing * v);
            assert!(added.iter().all(|&s| s >= min_size && s < min_size * (1.0 + 1.0 / n).cbrt() * (1.0 + 1e-12)));
            assert_eq!(t.fines_fraction, 0.0);
            assert_eq!(&t.sizes[..drawn.sizes.len()], &drawn.sizes[..], "the drawn sizes are kept");
        }
        // Less than one cutoff fragment of fines: nothing added, absorbed as before.
        let few = Targets { sizes: vec![0.4], fines_fraction: 1e-6 }.with_cutoff_fragments(v, min_size);
        assert_eq!((few.sizes.len(), few.fines_fraction), (1, 1e-6));
    }
    use crate::material::BreakageParams;
    use crate::rng;

    #[test]
    fn targets_use_the_volume_and_follow_the_curve() {
        let p = BreakageParams::ore();
        let d = 0.1;
        let v = PI / 6.0 * d * d * d;
        let curve = ProgenyCurve::new(0.1, d, &p).unwrap();
        let mut passing10 = 0.0;
        let mut passing4 = 0.0;
        let mut passing2 = 0.0;
        let runs = 200;
        for seed in 0..runs {
            let t = target_sizes(&curve, v, 0.05 * d, &mut rng::stream(seed, "targets", 0));
            let used: f64 = t.sizes.iter().map(|&s| PI / 6.0 * s.powi(3) / v).sum();
            assert!(used + t.fines_fraction <= 1.0 + 1e-12 && used + t.fines_fraction > 1.0 - 0.02, "{used} {}", t.fines_fraction);
            assert!(t.sizes.iter().all(|&s| s >= 0.05 * d));
            assert!(t.sizes.windows(2).all(|w| w[0] >= w[1]), "largest first");
            let fine = |limit: f64| t.fines_fraction + t.sizes.iter().filter(|&&s| s < limit).map(|&s| PI / 6.0 * s.powi(3) / v).sum::<f64>();
            passing10 += fine(d / 10.0) / runs as f64;
            passing4 += fine(d / 4.0) / runs as f64;
            passing2 += fine(d / 2.0) / runs as f64;
        }
        assert!((passing10 - 0.1).abs() < 0.01, "t10 {passing10}");
        assert!((passing4 - curve.passing(d / 4.0)).abs() < 0.02, "t4 {passing4}");
        assert!((passing2 - curve.passing(d / 2.0)).abs() < 0.05, "t2 {passing2}");
    }
}
