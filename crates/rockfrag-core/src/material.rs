//! Material constants: the one table every layer reads (spec §3, §4, §8).

/// Coefficients (α_n, β_n) of t_n = I_{t10}(α_n, β_n) for one n (spec §4, table §8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TnCoefficient {
    /// Size ratio n: t_n is the mass fraction finer than d_i / n.
    pub n: f64,
    /// First shape parameter α_n of the regularised incomplete beta function.
    pub alpha: f64,
    /// Second shape parameter β_n.
    pub beta: f64,
}

/// Breakage constants of the Ab-T10 / Vogel–Peukert / Shi–Kojovic model (spec §4).
#[derive(Clone, Debug, PartialEq)]
pub struct BreakageParams {
    /// Selection function coefficient S (kg/J).
    pub selection: f64,
    /// Reference size d_ref (m).
    pub reference_size: f64,
    /// Minimum specific energy E_min,ref at the reference size (J/kg).
    pub min_energy_ref: f64,
    /// Maximum t10, A (fraction).
    pub max_t10: f64,
    /// t_n coefficients for n in {1.2, 1.5, 2, 4, 25, 50, 75}.
    pub tn: Vec<TnCoefficient>,
}

impl BreakageParams {
    /// Low-grade porphyry copper ore (spec §8).
    pub fn ore() -> Self {
        let table = [
            (1.2, 0.51, 11.95),
            (1.5, 1.07, 13.87),
            (2.0, 1.01, 8.09),
            (4.0, 1.08, 3.03),
            (25.0, 1.01, 0.53),
            (50.0, 1.03, 0.36),
            (75.0, 1.03, 0.30),
        ];
        BreakageParams {
            selection: 0.002,
            reference_size: 0.005,
            min_energy_ref: 100.0,
            max_t10: 0.67,
            tn: table.iter().map(|&(n, alpha, beta)| TnCoefficient { n, alpha, beta }).collect(),
        }
    }
}

/// Mechanical constants of a material and its optional breakage constants.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Density ρ (kg/m³).
    pub density: f64,
    /// Young's modulus E (Pa).
    pub young_modulus: f64,
    /// Poisson's ratio ν (-).
    pub poisson_ratio: f64,
    /// Coulomb friction coefficient μ (-).
    pub friction: f64,
    /// Normal coefficient of restitution ε in (0, 1] (-).
    pub restitution: f64,
    /// Stiffness softening factor f_s in (0, 1]: K_p = f_s · E · L_p (spec §3).
    pub stiffness_scale: f64,
    /// Breakage constants; `None` for materials that never break (steel).
    pub breakage: Option<BreakageParams>,
}

impl Material {
    /// Low-grade porphyry copper ore (spec §8).
    pub fn ore() -> Self {
        Material {
            density: 2930.0,
            young_modulus: 52e9,
            poisson_ratio: 0.25,
            friction: 0.59,
            restitution: 0.38,
            stiffness_scale: 1.0,
            breakage: Some(BreakageParams::ore()),
        }
    }

    /// Steel of the drop-weight ball and the walls (spec §8).
    pub fn steel() -> Self {
        Material {
            density: 7850.0,
            young_modulus: 210e9,
            poisson_ratio: 0.3,
            friction: 0.59,
            restitution: 0.38,
            stiffness_scale: 1.0,
            breakage: None,
        }
    }

    /// Check every constant against its allowed range; the error names the field.
    pub fn validate(&self) -> Result<(), String> {
        let checks = [
            ("density", self.density, self.density > 0.0, "> 0"),
            ("young_modulus", self.young_modulus, self.young_modulus > 0.0, "> 0"),
            ("poisson_ratio", self.poisson_ratio, (-1.0..0.5).contains(&self.poisson_ratio), "in [-1, 0.5)"),
            ("friction", self.friction, self.friction >= 0.0, ">= 0"),
            ("restitution", self.restitution, self.restitution > 0.0 && self.restitution <= 1.0, "in (0, 1]"),
            ("stiffness_scale", self.stiffness_scale, self.stiffness_scale > 0.0 && self.stiffness_scale <= 1.0, "in (0, 1]"),
        ];
        for (name, value, ok, allowed) in checks {
            if !(ok && value.is_finite()) {
                return Err(format!("material.{name} = {value} is not allowed: must be {allowed}"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_valid_and_bad_values_are_named() {
        assert!(Material::ore().validate().is_ok());
        assert!(Material::steel().validate().is_ok());
        let mut m = Material::ore();
        m.restitution = 1.5;
        let err = m.validate().unwrap_err();
        assert!(err.contains("restitution") && err.contains("1.5"), "{err}");
    }
}
