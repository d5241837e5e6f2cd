//! A bed with its contact history (module documentation of [`super`], 6): the bed rebuilt in a
//! fresh world and relaxed (the deposition's damping and sleeping, until at rest), so that every
//! contact grows the tangential spring that holds its rocks in balance; the rocks' poses and those
//! springs are the bed that restarts where it stopped (`World::restore_contact_history`).
use super::reports::{Deposit, Progress};
use super::settings::{validate_spec, BedSpec, DepositSettings};
use super::stage::StageRun;
use super::world::{build_world, read_rocks};
use crate::dynamics::SavedContact;
use crate::scenario::bed::Bed;

/// Relax `bed` (deposited from `spec`) in a fresh world until at rest and return it with its
/// contacts' history: the contacts among its rocks, by rock position, and with the box's walls
/// (floor, −x, +x, −y, +y: the order of `World::add_box`). The stage report is named "rest". The
/// rocks move by what their fresh contacts let them slip before the springs hold them (a rock out
/// of balance by f m g moves at least f m g / K_t, µm; measured on the 1651-rock 12 d cell: at
/// most 0.93 mm, under the deposition hold's 1 mm, in 3000 steps). Same inputs ->
/// bit-identical result on any number of threads.
pub fn rest_bed(spec: &BedSpec, bed: &Bed, settings: &DepositSettings, progress: Progress) -> Result<(Deposit, Vec<SavedContact>), String> {
    validate_spec(spec)?;
    settings.validate()?;
    let radii: Vec<f64> = bed.rocks.iter().map(|r| r.shape.bounding_radius()).collect();
    let wall_height = 2.0 * bed.height().max(spec.particle_size);
    let mut world = build_world(spec, 1.0, true, wall_height, &bed.rocks, settings)?;
    let mut steps = 0u64;
    let mut stage = StageRun { world: &mut world, radii: &radii, g: spec.gravity, stiffness: spec.material.stiffness_scale, steps: &mut steps };
    let report = crate::scenario::deposit::StageReport { stage: "rest", ..stage.relax(spec, settings, progress)? };
    let rocks = read_rocks(&world)?;
    let contacts = world.contact_history(world.body_ids(), 0);
    let rested = Bed { length: bed.length, width: bed.width, particle_size: bed.particle_size, rocks };
    Ok((Deposit { bed: rested, stages: vec![report], held: true }, contacts))
}
