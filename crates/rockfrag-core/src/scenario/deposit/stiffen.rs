//! The stiffness ramp (module documentation of [`super`], 4 and 5): elastic contacts stiffened from
//! the soft f_s to the material's in the same world, damped.
use super::reports::{Progress, StageReport};
use super::settings::{BedSpec, DepositSettings};
use super::stage::StageRun;
use super::world::{ROCK_MATERIAL, WALL_MATERIAL};
use crate::dynamics::World;
use crate::material::Material;

impl StageRun<'_> {
    /// The ramp f_s = soft · (target/soft)^(t/T), T = `stiffen_time`, target the material's f_s,
    /// set every check (`World::set_material`) on elastic contacts (ε = 1) and damped at
    /// `stiffen_damping`; the materials are left at the target.
    pub(super) fn stiffen(&mut self, spec: &BedSpec, settings: &DepositSettings, soft: f64, progress: Progress) -> Result<StageReport, String> {
        let target = spec.material.stiffness_scale;
        let mut ramp = |world: &mut World, t: f64| set_elastic(world, spec, soft * (target / soft).powf((t / settings.stiffen_time).min(1.0)));
        ramp(&mut *self.world, 0.0)?;
        self.world.set_numerical_damping(settings.stiffen_damping);
        self.stiffness = target;
        let report = self.run("stiffen", settings, progress, Some(&mut ramp), &mut |m| m.time >= settings.stiffen_time)?;
        ramp(&mut *self.world, settings.stiffen_time)?;
        Ok(report)
    }
}

/// Both materials made elastic (ε = 1) at the rock stiffness scale `f` (the wall's in the same
/// proportion to its own). The switch from ε < 1 keeps each contact's δ_max, so a contact at
/// rest on a Walton–Braun unloading line, F = K_nu (δ − δ_0), jumps to the loading line
/// F = K_nl δ (2.9 times the force at δ = 0.9 δ_max for ε = 0.38): made at rest, it pushes the
/// pile apart (measured: 331 rocks at rest, vmax 0.011 m/s, were at 0.98 m/s 500 steps later),
/// so the settle makes it (`settle`) and the ramp starts from an elastic rest.
pub(super) fn set_elastic(world: &mut World, spec: &BedSpec, f: f64) -> Result<(), String> {
    let target = spec.material.stiffness_scale;
    let elastic = |m: &Material| Material { stiffness_scale: m.stiffness_scale * f / target, restitution: 1.0, ..m.clone() };
    world.set_material(ROCK_MATERIAL, elastic(&spec.material)).map_err(|e| e.to_string())?;
    world.set_material(WALL_MATERIAL, elastic(&spec.wall_material)).map_err(|e| e.to_string())
}
