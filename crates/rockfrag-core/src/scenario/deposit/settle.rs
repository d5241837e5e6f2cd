//! Settle and relax (module documentation of [`super`], 3): damped stages run until the bed is at
//! rest.
use super::reports::{Progress, StageReport};
use super::settings::{BedSpec, DepositSettings};
use super::stage::StageRun;
use super::stiffen::set_elastic;
use super::world::deposition_sleep;

impl StageRun<'_> {
    /// The settle after the pour: on elastic contacts (ε = 1, [`set_elastic`]: the contacts of
    /// the pile, many on Walton–Braun unloading lines, jump to their loading lines here, at the
    /// soft stiffness, and not at the start of the ramp), mass-proportional damping `damping`
    /// (the contact damping on since the pour) until at rest, at the soft stiffness.
    pub(super) fn settle(&mut self, spec: &BedSpec, settings: &DepositSettings, progress: Progress) -> Result<StageReport, String> {
        set_elastic(self.world, spec, self.stiffness)?;
        self.world.set_numerical_damping(settings.damping);
        self.run("settle", settings, progress, None, &mut |m| m.at_rest)
    }

    /// A relax, after the ramp or after a failed hold: damping `stiffen_damping`, contact damping
    /// `contact_damping` and the deposition's sleeping on, until at rest.
    pub(super) fn relax(&mut self, spec: &BedSpec, settings: &DepositSettings, progress: Progress) -> Result<StageReport, String> {
        self.world.set_numerical_damping(settings.stiffen_damping);
        self.world.set_contact_damping(settings.contact_damping);
        self.world.set_sleep(deposition_sleep(spec, settings));
        self.run("relax", settings, progress, None, &mut |m| m.at_rest)
    }
}
