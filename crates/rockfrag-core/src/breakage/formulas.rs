//! The closed-form breakage formulas (spec §4): one source of truth for the engine and, through
//! the bindings, for the Python analysis.
use crate::material::BreakageParams;
use statrs::function::beta::beta_reg;

/// Minimum specific energy of a particle of size `size` (m), J/kg:
/// `E_min(d) = E_min,ref · (d_ref / d)` (spec §4: size × minimum energy is constant; the
/// published `d/d_ref` is a typo).
pub fn minimum_energy(size: f64, p: &BreakageParams) -> f64 {
    p.min_energy_ref * p.reference_size / size
}

/// Breakage probability after a cumulative specific energy `e_cum` (J/kg) for a particle of
/// size `size` (m): `P = 1 − exp[−S · E_cum · (d / d_ref)]` (spec §4). Zero for `e_cum ≤ 0`.
pub fn breakage_probability(e_cum: f64, size: f64, p: &BreakageParams) -> f64 {
    -(-p.selection * e_cum.max(0.0) * size / p.reference_size).exp_m1()
}

/// Fraction of the progeny passing d/10: `t10 = A · {1 − exp[−S · E_cum · (d / d_ref)]}`
/// (spec §4), i.e. `A · P(E_cum)`.
pub fn t10(e_cum: f64, size: f64, p: &BreakageParams) -> f64 {
    p.max_t10 * breakage_probability(e_cum, size, p)
}

/// Fraction of the progeny passing d/n for a given t10: `t_n = I_{t10}(α_n, β_n)`, the
/// regularised incomplete beta function (statrs `beta_reg(a, b, x)`), with (α_n, β_n) from the
/// material table; `t_10 = t10` itself. Errors name `n` (not in the table) or `t10` (outside
/// [0, 1]).
pub fn tn(t10: f64, n: f64, p: &BreakageParams) -> Result<f64, String> {
    if !(0.0..=1.0).contains(&t10) {
        return Err(format!("t10 = {t10} is not allowed: must be in [0, 1]"));
    }
    if n == 10.0 {
        return Ok(t10);
    }
    let c = p.tn.iter().find(|c| c.n == n).ok_or_else(|| {
        let ns: Vec<String> = p.tn.iter().map(|c| c.n.to_string()).collect();
        format!("n = {n} is not allowed: must be 10 or one of the table's [{}]", ns.join(", "))
    })?;
    Ok(beta_reg(c.alpha, c.beta, t10))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Spec §8 reference table: d = 0.1 m, e = g·h fully received in one loading,
    /// E_cum = e − E_min, P = 1 − exp[−S (e d/d_ref − E_min,ref)].
    #[test]
    fn reference_table() {
        let p = BreakageParams::ore();
        let d = 0.1;
        for (h, expected) in [(1.0, 0.175), (2.0, 0.443), (5.0, 0.828), (10.0, 0.976)] {
            let e = 9.81 * h;
            let got = breakage_probability(e - minimum_energy(d, &p), d, &p);
            assert!((got - expected).abs() < 5e-4, "h = {h}: P = {got}, spec {expected}");
        }
    }

    #[test]
    fn minimum_energy_times_size_is_constant() {
        let p = BreakageParams::ore();
        assert!((minimum_energy(p.reference_size, &p) - p.min_energy_ref).abs() < 1e-12);
        for d in [0.001, 0.1, 1.0, 2.0] {
            assert!((minimum_energy(d, &p) * d - p.min_energy_ref * p.reference_size).abs() < 1e-12);
        }
        assert!(minimum_energy(1.0, &p) < minimum_energy(0.1, &p));
    }

    #[test]
    fn tn_limits_and_errors() {
        let p = BreakageParams::ore();
        assert_eq!(tn(0.3, 10.0, &p).unwrap(), 0.3);
        assert_eq!(tn(0.0, 4.0, &p).unwrap(), 0.0);
        assert!((tn(1.0, 4.0, &p).unwrap() - 1.0).abs() < 1e-15);
        // Closed form for α = 1: I_x(1, b) = 1 − (1 − x)^b.
        let mut q = p.clone();
        q.tn[3].alpha = 1.0;
        assert!((tn(0.3, 4.0, &q).unwrap() - (1.0 - 0.7f64.powf(3.03))).abs() < 1e-14);
        assert!(tn(0.3, 3.0, &p).unwrap_err().contains("n = 3"));
        assert!(tn(1.5, 4.0, &p).unwrap_err().contains("t10 = 1.5"));
        assert_eq!(t10(1e9, 1.0, &p), p.max_t10);
    }
}
