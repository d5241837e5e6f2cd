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

/// Draw fragment sizes from `curve` for a parent of volume `parent_volume`, largest first,
/// until the parent volume is used or the next fragment would be smaller than `min_size`.
///
/// The mass axis is consumed from the top: with F_top the fraction not yet assigned (1 at the
/// start), the next fragment takes the band [F_top − v, F_top] where v = (π/6)d³/V is its
/// volume fraction, and its size d is the point of its own band at a uniform random depth u:
/// F(d) = F_top − u·v (unique, since F(d) + u·v(d) increases with d). The fragments' mass
/// distribution then follows F band by band, and Σ v = 1 − fines_fraction exactly.
pub fn target_sizes<R: Rng>(curve: &ProgenyCurve, parent_volume: f64, min_size: f64, rng: &mut R) -> Targets {
    let mut sizes = Vec::new();
    let mut top = 1.0;
    let volume_fraction = |d: f64| PI / 6.0 * d * d * d / parent_volume;
    loop {
        let u: f64 = rng.random();
        let g = |d: f64| curve.passing(d) + u * volume_fraction(d) - top;
        // Bisection on [0, size where F = top] (g < 0 at 0, g ≥ 0 at the upper end).
        let (mut lo, mut hi) = (0.0, curve.size_at(top.min(1.0)).min(curve.parent_size()));
        if g(hi) < 0.0 {
            hi = curve.parent_size();
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if g(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let d = hi.min((6.0 * top * parent_volume / PI).cbrt());
        if d < min_size || top <= 0.0 {
            break;
        }
        sizes.push(d);
        top -= volume_fraction(d);
        if top <= 1e-12 {
            top = top.max(0.0);
            break;
        }
    }
    Targets { sizes, fines_fraction: top }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::BreakageParams;
    use crate::rng;

    #[test]
    fn targets_use_the_volume_and_follow_the_curve() {
        let p = BreakageParams::ore();
        let d = 0.1;
        let v = PI / 6.0 * d * d * d;
        let curve = ProgenyCurve::new(0.2, d, &p).unwrap();
        let mut passing10 = 0.0;
        let mut passing4 = 0.0;
        let runs = 200;
        for seed in 0..runs {
            let t = target_sizes(&curve, v, 0.05 * d, &mut rng::stream(seed, "targets", 0));
            let used: f64 = t.sizes.iter().map(|&s| PI / 6.0 * s.powi(3) / v).sum();
            assert!((used + t.fines_fraction - 1.0).abs() < 1e-12);
            assert!(t.sizes.iter().all(|&s| s >= 0.05 * d));
            assert!(t.sizes.windows(2).all(|w| w[0] >= w[1] * 0.999), "largest first");
            let fine = |limit: f64| t.fines_fraction + t.sizes.iter().filter(|&&s| s < limit).map(|&s| PI / 6.0 * s.powi(3) / v).sum::<f64>();
            passing10 += fine(d / 10.0) / runs as f64;
            passing4 += fine(d / 4.0) / runs as f64;
        }
        assert!((passing10 - 0.2).abs() < 0.02, "t10 {passing10}");
        assert!((passing4 - curve.passing(d / 4.0)).abs() < 0.03, "t4 {passing4}");
    }
}
