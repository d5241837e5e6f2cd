//! Changing a material while a world runs (the bed deposition's stiffness ramp).
use super::error::EngineError;
use super::world::World;
use crate::contact::pair_law::particle_stiffness;
use crate::material::Material;

impl World {
    /// Replace material `index` by `m` (validated) in the running world.
    ///
    /// The bodies of that material get the particle stiffness K_p = f_s·E·L of `m` (walls read
    /// their material every step), the time-step bound is recomputed, every body is woken (the
    /// forces of frozen contacts change too) and the forces are re-evaluated at the current
    /// overlaps without moving. The contact springs then hold a different elastic energy at the
    /// same overlaps (½K δ² scales with K; a new restitution moves the unloading line); that
    /// change is booked under `restructured`, so the energy total stays continuous.
    pub fn set_material(&mut self, index: usize, m: Material) -> Result<(), EngineError> {
        self.check_material(index)?;
        m.validate().map_err(EngineError::InvalidMaterial)?;
        self.refresh_forces()?;
        let before = self.energy().elastic;
        let b = &mut self.bodies;
        for i in 0..b.len() {
            if b.materials[i] == index {
                b.stiffnesses[i] = particle_stiffness(&m, b.sizes[i]);
            }
            b.wake(i);
        }
        self.materials[index] = m;
        self.update_bound();
        self.forces_valid = false;
        self.refresh_forces()?;
        self.restructured += before - self.energy().elastic;
        Ok(())
    }
}
