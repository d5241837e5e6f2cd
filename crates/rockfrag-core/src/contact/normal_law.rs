//! Walton–Braun hysteretic linear normal spring (Walton & Braun 1986; spec §3).
//!
//! ```text
//! loading   (δ ≥ δ_max):  F = K_nl · δ
//! unloading (δ < δ_max):  F = K_nu · (δ − δ_0),  K_nu = K_nl / ε²,  F ≥ 0
//! δ_0 = δ_max · (1 − K_nl / K_nu)
//! ```
//! Reloading runs back up the unloading line to δ_max and then continues on the loading
//! line, so the force is the pure function `F = max(0, min(K_nl δ, K_nu (δ − δ_0)))` of the
//! overlap δ and of the largest overlap δ_max reached since the contact opened: no viscous
//! damping, and a head-on collision rebounds with exactly ε times its approach speed.
//!
//! Energy split (used by the world's energy balance): the *elastic* energy is what the spring
//! gives back on unloading, `½ K_nu (δ − δ_0)²` for δ > δ_0 (on the loading line too, where it
//! equals `½ ε² K_nl δ²`); the *dissipated* hysteresis energy is booked while δ_max grows,
//! `½ K_nl (1 − ε²) δ_max²` in total. Their sum is the work `∫ F dδ` done on the spring.

/// Loading and unloading stiffness of one contact (N/m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalStiffness {
    /// Loading stiffness K_nl.
    pub loading: f64,
    /// Unloading (and reloading) stiffness K_nu = K_nl / ε².
    pub unloading: f64,
}

impl NormalStiffness {
    /// From the loading stiffness K_nl and the restitution coefficient ε in (0, 1].
    pub fn new(loading: f64, restitution: f64) -> Self {
        NormalStiffness { loading, unloading: loading / (restitution * restitution) }
    }

    /// Residual (plastic) overlap δ_0 = δ_max (1 − K_nl/K_nu) after a turn at δ_max.
    pub fn residual_overlap(&self, max_overlap: f64) -> f64 {
        max_overlap * (1.0 - self.loading / self.unloading)
    }
}

/// Normal history carried by a contact: the largest overlap since it opened (m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NormalHistory {
    /// δ_max, the largest overlap reached since the contact opened.
    pub max_overlap: f64,
}

/// What the normal law returns for one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NormalResponse {
    /// Normal force magnitude F_n ≥ 0 (N), repulsive.
    pub force: f64,
    /// Recoverable energy stored in the spring (J).
    pub elastic_energy: f64,
    /// Hysteresis energy dissipated during this step (J), ≥ 0.
    pub dissipated: f64,
}

/// Force for overlap `overlap` (m, > 0 while touching); updates `history`.
/// An overlap ≤ 0 opens the contact: zero force and a fresh history.
pub fn walton_braun(k: &NormalStiffness, overlap: f64, history: &mut NormalHistory) -> NormalResponse {
    if overlap <= 0.0 {
        *history = NormalHistory::default();
        return NormalResponse::default();
    }
    let mut dissipated = 0.0;
    if overlap > history.max_overlap {
        let dissipation_per_m2 = 0.5 * (k.loading - k.loading * k.loading / k.unloading);
        dissipated = dissipation_per_m2 * (overlap * overlap - history.max_overlap * history.max_overlap);
        history.max_overlap = overlap;
    }
    let residual = k.residual_overlap(history.max_overlap);
    let stretch = (overlap - residual).max(0.0);
    let force = (k.loading * overlap).min(k.unloading * stretch);
    NormalResponse { force, elastic_energy: 0.5 * k.unloading * stretch * stretch, dissipated }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loading_unloading_reloading_follow_the_spec_branches() {
        let k = NormalStiffness::new(1.0e6, 0.5); // K_nu = 4e6
        let mut h = NormalHistory::default();
        let f = walton_braun(&k, 1e-3, &mut h).force;
        assert!((f - 1e3).abs() < 1e-9, "loading K_nl δ: {f}");
        // Unload to half: δ0 = 1e-3 · (1 − 1/4) = 7.5e-4, F = 4e6 (5e-4 − 7.5e-4) -> 0.
        assert_eq!(walton_braun(&k, 5e-4, &mut h).force, 0.0);
        // On the unloading line: δ = 9e-4 -> F = 4e6 · 1.5e-4 = 600 N.
        let f = walton_braun(&k, 9e-4, &mut h).force;
        assert!((f - 600.0).abs() < 1e-9, "reloading on the unloading line: {f}");
        // Past δ_max back on the loading line.
        let f = walton_braun(&k, 1.2e-3, &mut h).force;
        assert!((f - 1200.0).abs() < 1e-9, "loading line again: {f}");
        assert_eq!(h.max_overlap, 1.2e-3);
        walton_braun(&k, -1e-6, &mut h);
        assert_eq!(h, NormalHistory::default());
    }

    #[test]
    fn elastic_plus_dissipated_equals_the_work_of_a_cycle() {
        let k = NormalStiffness::new(2.0e5, 0.38);
        let mut h = NormalHistory::default();
        let (mut work, mut dissipated, mut last_f, mut last_d) = (0.0, 0.0, 0.0, 0.0);
        let path: Vec<f64> = (0..=1000).map(|i| 1e-3 * (i as f64 / 1000.0)).chain((0..=1000).rev().map(|i| 1e-3 * (0.8 + 0.2 * i as f64 / 1000.0))).collect();
        let mut elastic = 0.0;
        for d in path {
            let r = walton_braun(&k, d, &mut h);
            work += 0.5 * (r.force + last_f) * (d - last_d);
            dissipated += r.dissipated;
            elastic = r.elastic_energy;
            last_f = r.force;
            last_d = d;
        }
        let rel = (work - elastic - dissipated).abs() / work;
        println!("W = {work:.6e} J, elastic + dissipated = {:.6e} J (rel {rel:.2e})", elastic + dissipated);
        assert!(rel < 1e-6);
        // Full cycle dissipation ½ K_nl (1 − ε²) δ_max².
        let expected = 0.5 * 2.0e5 * (1.0 - 0.38f64.powi(2)) * 1e-6;
        assert!((dissipated - expected).abs() < 1e-12 * expected.max(1.0));
    }
}
