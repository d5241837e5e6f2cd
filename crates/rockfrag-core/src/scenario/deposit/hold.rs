//! The last stage, the hold (module documentation of [`super`], 3): the bed rebuilt at rest must
//! stay still undamped, or is relaxed and tried again.
use super::reports::{Progress, StageReport};
use super::settings::{BedSpec, DepositSettings};
use super::stage::StageRun;
use super::world::{build_world, read_rocks};
use crate::dynamics::SleepSettings;
use crate::scenario::bed::BedRock;

/// Holds tried before the deposition returns a bed that did not stay still undamped.
const MAX_HOLD_ATTEMPTS: usize = 3;

/// The hold test of the last stage: the bed, rebuilt at rest in a fresh world (no contact
/// history, as a loaded bed file is), undamped and with sleeping off, must keep every rock
/// within `hold_displacement`·d of its place for `hold_time`. The rebuild rings elastically
/// (the tangential springs restart from zero) at speeds ~ g·√(m/K) but goes nowhere; a rock
/// with an unbalanced acceleration a moves a·t²/2 and fails. A bed that fails is relaxed in that
/// world (damped, sleeping on again, until at rest; the rocks of `relax_fixed`, indices in
/// `rocks`, held fixed in it) and tried again, at most `MAX_HOLD_ATTEMPTS` times. Returns whether a hold passed; the bed kept is the state at the start of the hold that
/// passed, or the last relaxed state.
#[allow(clippy::too_many_arguments)]
pub(super) fn hold(
    spec: &BedSpec,
    settings: &DepositSettings,
    wall_height: f64,
    radii: &[f64],
    rocks: &mut Vec<BedRock>,
    stages: &mut Vec<StageReport>,
    steps: &mut u64,
    progress: Progress,
    relax_fixed: &[usize],
) -> Result<bool, String> {
    let stiffness = spec.material.stiffness_scale;
    let (duration, creep) = (settings.hold_time, settings.hold_displacement * spec.particle_size);
    for _ in 0..MAX_HOLD_ATTEMPTS {
        let mut world = build_world(spec, 1.0, true, wall_height, rocks, settings)?;
        world.set_sleep(SleepSettings { enabled: false, ..world.sleep_settings() });
        let mut stage = StageRun { world: &mut world, radii, g: spec.gravity, stiffness, steps: &mut *steps };
        let report = stage.run("hold", settings, progress, None, &mut |m| m.displacement > creep || m.time >= duration)?;
        let held = report.displacement <= creep;
        stages.push(report);
        if held {
            return Ok(true);
        }
        if !relax_fixed.is_empty() {
            let fixed: Vec<u64> = relax_fixed.iter().map(|&i| stage.world.body_ids()[i]).collect();
            stage.world.set_fixed_many(&fixed, true).map_err(|e| e.to_string())?;
        }
        stages.push(stage.relax(spec, settings, progress)?);
        *rocks = read_rocks(&world)?;
    }
    Ok(false)
}
