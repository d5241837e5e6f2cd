//! Progeny size distribution on breakage (spec §4): the cumulative mass fraction passing a size.
use super::formulas::tn;
use super::pchip::Pchip;
use crate::material::BreakageParams;

/// Cumulative passing curve F(d) of the progeny of a parent of size `d_i` broken with `t10`:
/// nodes (d_i, 1) and (d_i/n, t_n) for n = 10 and every n of the material's t_n table,
/// interpolated by a monotone cubic (PCHIP) in x = ln d. Below the finest node d_f it is the
/// power law F = F(d_f)·(d/d_f)^m with m the log-log slope of the two finest nodes (the
/// Gaudin–Schuhmann form of a fine tail); above d_i, F = 1.
///
/// t_n from the beta table are not guaranteed ordered for t10 < ~1e-6 (the t_1.2…t_4 fits
/// cross t10 there): the node values are made monotone by a running maximum from fine to
/// coarse, and capped at 1.
#[derive(Clone, Debug, PartialEq)]
pub struct ProgenyCurve {
    parent_size: f64,
    curve: Pchip,
    tail_exponent: f64,
}

impl ProgenyCurve {
    /// The curve for `t10` in (0, 1] and a parent of size `parent_size` > 0 (m).
    pub fn new(t10: f64, parent_size: f64, p: &BreakageParams) -> Result<Self, String> {
        if !(t10 > 0.0 && t10 <= 1.0) {
            return Err(format!("t10 = {t10} is not allowed: must be in (0, 1]"));
        }
        if !(parent_size > 0.0 && parent_size.is_finite()) {
            return Err(format!("parent_size = {parent_size} is not allowed: must be > 0"));
        }
        let mut ns: Vec<f64> = p.tn.iter().map(|c| c.n).chain([10.0]).collect();
        ns.sort_by(|a, b| b.total_cmp(a));
        ns.dedup();
        let mut x = Vec::with_capacity(ns.len() + 1);
        let mut y = Vec::with_capacity(ns.len() + 1);
        let mut running = 0.0f64;
        for &n in &ns {
            running = running.max(tn(t10, n, p)?).min(1.0);
            x.push((parent_size / n).ln());
            y.push(running);
        }
        x.push(parent_size.ln());
        y.push(1.0);
        let tail_exponent = if y[0] > 0.0 { (y[1] / y[0]).ln() / (x[1] - x[0]) } else { 0.0 };
        Ok(ProgenyCurve { parent_size, curve: Pchip::new(x, y)?, tail_exponent })
    }

    /// The parent size d_i (m).
    pub fn parent_size(&self) -> f64 {
        self.parent_size
    }

    /// The node sizes (ascending, m) and their passing fractions.
    pub fn nodes(&self) -> (Vec<f64>, Vec<f64>) {
        (self.curve.x().iter().map(|x| x.exp()).collect(), self.curve.y().to_vec())
    }

    /// Mass fraction of the progeny finer than `size` (m).
    pub fn passing(&self, size: f64) -> f64 {
        if size <= 0.0 {
            return 0.0;
        }
        let x = size.ln();
        let (x0, y0) = (self.curve.x()[0], self.curve.y()[0]);
        if x < x0 {
            y0 * (self.tail_exponent * (x - x0)).exp()
        } else {
            self.curve.eval(x)
        }
    }

    /// The size (m) at which `passing(size) = fraction`, for `fraction` in (0, 1): the
    /// smallest such size, found by bisection in ln d (F is monotone but may be flat).
    pub fn size_at(&self, fraction: f64) -> f64 {
        let mut lo = (self.parent_size * 1e-12).ln();
        let mut hi = self.parent_size.ln();
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.passing(mid.exp()) < fraction {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-14 {
                break;
            }
        }
        hi.exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_through_nodes_monotone_with_power_tail() {
        let p = BreakageParams::ore();
        let c = ProgenyCurve::new(0.25, 0.2, &p).unwrap();
        assert!((c.passing(0.02) - 0.25).abs() < 1e-14);
        assert!((c.passing(0.2) - 1.0).abs() < 1e-15);
        assert_eq!(c.passing(0.3), 1.0);
        assert!((c.passing(0.05) - tn(0.25, 4.0, &p).unwrap()).abs() < 1e-14);
        let mut prev = 0.0;
        for i in 1..=1000 {
            let d = 0.2 * (i as f64 / 1000.0).powi(3);
            let f = c.passing(d);
            assert!(f >= prev - 1e-15 && f <= 1.0);
            prev = f;
        }
        // Power law below d_i/75: F(d)/F(d/2) = 2^m at any two sizes in the tail.
        let (a, b) = (c.passing(0.2 / 200.0), c.passing(0.2 / 400.0));
        assert!((a / b - 2f64.powf(c.tail_exponent)).abs() < 1e-12);
        assert!(c.tail_exponent > 0.0);
        for f in [0.01, 0.25, 0.5, 0.9] {
            assert!((c.passing(c.size_at(f)) - f).abs() < 1e-9);
        }
        assert!(ProgenyCurve::new(0.0, 0.2, &p).unwrap_err().contains("t10"));
        assert!(ProgenyCurve::new(0.2, -1.0, &p).unwrap_err().contains("parent_size"));
    }
}
