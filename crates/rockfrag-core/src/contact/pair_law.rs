//! Physics of a contact pair (Yade's "Ip2" step): stiffness, friction, restitution and the
//! compliance split of the loading work, from the two bodies' materials and sizes (spec §3, §4).
//!
//! ```text
//! K_p = f_s · E · L_p                 (per body; for a wall, f_s and E of the wall's material
//!                                      and L_p the size of the body touching it)
//! 1/K_nl = 1/K_a + 1/K_b              (springs in series)
//! K_t = r_K · K_nl                    (r_K = 0.5 by default)
//! μ = min(μ_a, μ_b),  ε = min(ε_a, ε_b)   (the weaker surface governs, as Yade's FrictPhys)
//! share_a = K_b / (K_a + K_b)         (body a's share of the loading work, compliance split)
//! ```
use super::normal_law::NormalStiffness;
use crate::material::Material;

/// Default tangential-to-normal stiffness ratio r_K (spec §3).
pub const DEFAULT_TANGENTIAL_RATIO: f64 = 0.5;

/// The law constants of one contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairLaw {
    /// Normal loading / unloading stiffness.
    pub normal: NormalStiffness,
    /// Tangential stiffness K_t (N/m).
    pub tangential: f64,
    /// Friction coefficient μ of the pair.
    pub friction: f64,
    /// Share of the contact's loading work that body a receives under the compliance split.
    pub share_a: f64,
}

/// Particle stiffness K_p = f_s · E · L_p (N/m).
pub fn particle_stiffness(material: &Material, size: f64) -> f64 {
    material.stiffness_scale * material.young_modulus * size
}

/// Constants of the contact between bodies of stiffness `k_a`, `k_b` and materials `a`, `b`.
pub fn pair_law(k_a: f64, k_b: f64, a: &Material, b: &Material, tangential_ratio: f64) -> PairLaw {
    let loading = k_a * k_b / (k_a + k_b);
    PairLaw {
        normal: NormalStiffness::new(loading, a.restitution.min(b.restitution)),
        tangential: tangential_ratio * loading,
        friction: a.friction.min(b.friction),
        share_a: k_b / (k_a + k_b),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_springs_and_compliance_share() {
        let (ore, steel) = (Material::ore(), Material::steel());
        let (ka, kb) = (particle_stiffness(&ore, 0.2), particle_stiffness(&steel, 0.2));
        let law = pair_law(ka, kb, &ore, &steel, DEFAULT_TANGENTIAL_RATIO);
        assert!((law.normal.loading - 1.0 / (1.0 / ka + 1.0 / kb)).abs() < 1e-6 * law.normal.loading);
        assert!((law.share_a - 210.0 / 262.0).abs() < 1e-12, "softer body takes the larger share");
        assert!((law.normal.unloading * 0.38 * 0.38 - law.normal.loading).abs() < 1e-6 * law.normal.loading);
    }
}
