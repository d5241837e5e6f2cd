//! Bed deposition (spec §1.2): N rocks of size d dropped into a box and run until at rest.
//!
//! How it is made fast (each step is a setting of [`DepositSettings`]):
//! 1. Compact start, poured in waves: the rocks' bounding spheres sit on a body-centred cubic
//!    lattice ([`super::lattice`]) spanning the box, with a small clearance, each jittered
//!    inside its free space (no overlap, no symmetric columns). The lattice is poured
//!    `wave_layers` layers at a time: each wave is moved down to just above the pile, falls
//!    undamped until its highest rock could have landed (t = √(2 Δz / g)) and is damped for
//!    `wave_settle_time` before the next one comes. No rock falls more than a wave's height (a
//!    2000-rock lattice is ≈ 14 m tall, a wave of 4 layers ≈ 0.9 m). The pile under the waves
//!    does not sleep (measured: 0 of 244–488 rocks asleep while 1000 rocks are poured), so the
//!    rocks buried deeper than `freeze_depth` below its top are held fixed until the last wave
//!    has landed: a step costs what the top of the pile costs, not the whole pile.
//! 2. Soft springs while only bed rocks exist: the rocks fall and settle with the stiffness
//!    scale f_s,soft (default 1e-3). The stable step dt = c·√(m/K) grows as 1/√f_s, so 1e-3
//!    gives a ≈ 30× larger step than f_s = 1. The impact energy of a collision does not depend
//!    on stiffness (spec §3); only the final overlaps do, and those are redone in step 4.
//! 3. Temporary numerical damping, switched off before the bed is returned (never active during
//!    an impact), with the energy it removes booked by the engine's energy balance (reported per
//!    stage): mass-proportional damping c = `damping` (v and L decay as exp(−c t)) after each
//!    wave's fall and while the pile settles, and viscous normal contact damping
//!    (`contact_damping`, see there) in every stage but the hold. A Cundall-type local damping, α|F|
//!    against the motion, was tried and kept the pile rattling (KE/PE 3e-4 after 2.8 s against
//!    9e-6 without it, 300 rocks). What keeps a pile from resting is measured in two-rock
//!    stacks: with friction 0.59 a rock leaning on another and on the floor still moves at
//!    3–7 mm/s after 3 s at c = 10/s and gains 1.6e-3 J/s undamped, while without friction
//!    the same drops end side by side on the floor and rest at ≤ 1e-5 m/s: a rock resting on
//!    a fixed rock by one frictional contact can gain 2e-2 J/s (with the EPA witness point as
//!    the contact point too, and more with ε = 1): the contact forces, acting at a point and
//!    along a normal that move as the rock rocks, are not conservative. A damped bed creeps at v ≤ F_unbalanced/(m·c)
//!    and could pass the speed test unbalanced, so the deposition ends with a "hold": the bed
//!    is rebuilt at rest in a fresh world (no contact history, exactly as a loaded bed file),
//!    damping and sleeping off, and no rock may move more than `hold_displacement` (5e-3 d) in
//!    `hold_time` (0.1 s); if one does, the bed is damped again ("relax") and the hold retried,
//!    up to 3 times. The bed returned is the state a hold started from and passed
//!    (`Deposit::held`), or after 3 failed holds the last relaxed state, with `held = false`
//!    and the holds' displacements in the stage reports: polyhedral contacts are not exactly
//!    conservative (the contact point and normal jump between faces), so an undamped pile can
//!    slowly gain energy; callers warn about it instead of losing the deposition.
//! 4. Stiffening by a ramp, in the same world: f_s = f_s,soft·(f_s/f_s,soft)^(t/T) over
//!    T = `stiffen_time`, updated every `check_every` steps (`World::set_material`), damped,
//!    then relaxed until at rest. The overlaps shrink to those of the final stiffness a little
//!    at a time; a sudden jump (the soft overlaps carrying 10–100× their force at once) blows a
//!    soft pile apart, and its rocks take seconds to fall back through the voids.
//! 5. The settle, the ramp and all that follows are elastic (ε = 1, so K_nu = K_nl): the contact
//!    forces are then those of the loading line, F = K·δ, which is what a new simulation
//!    rebuilds from the overlaps when the bed is loaded, so a loaded bed starts without jumping.
//!    The switch is made at the settle's start, at the soft stiffness: it puts the contacts that
//!    rest on a Walton–Braun unloading line back on their loading line, F = K_nl δ instead of
//!    K_nu (δ − δ_0), which pushes a pile at rest apart. Made at the ramp's start (until
//!    2026-12-18), it set a 331-rock pile (2 d deep) at f_s = 1 moving at up to 0.98 m/s and its
//!    relax at full stiffness took 3.4 s simulated; made in the settle, the ramp leaves it at
//!    0.04 m/s and the relax takes 0.35 s. Deeper beds still leave the ramp at 0.1–0.9 m/s and
//!    relax for 1–1.4 s (an 826-rock bed 5 d deep: 232 500 relax steps; a 500-rock column 19 d
//!    deep: its kinetic energy grows as the ramp stiffens it, ramped over 0.2 s or 1 s alike):
//!    not the ramp's speed, the contacts' creep (issue #13), which grows with the stiffness.
//! 6. On request, the contact history ([`rest_bed`], `bed.contact_history`): rebuilt from its
//!    poses, a bed's contacts have no tangential springs, and each rock is out of balance by the
//!    friction that held it; the bed relaxed once more in a fresh world grows them, and its poses
//!    with its springs restart in balance where they stopped (`World::restore_contact_history`).
//!
//! At rest means: kinetic energy ≤ `kinetic_tolerance` × the bed's potential energy scale
//! Σ m_i g z_i, and the largest drift speed of a rock's surface ≤ `max_speed` (spec §1.2): its
//! displacement and rotation over the last `rest_window`, (|Δx_i| + |Δθ_i| r_i) / window. A drift,
//! not the instantaneous speed |v_i| + |ω_i| r_i (reported beside it): a few rocks of a pile
//! vibrate in place on their contacts at a few hundred hertz with amplitudes of about 1e-4 d, at
//! 0.01–0.03 m/s, for seconds even with the contact damping (measured: 1000 rocks, f_s = 1e-3,
//! 30 of them awake at that speed for 20 s), while going nowhere; a rock that creeps or rolls
//! drifts. Checked every `check_every` steps, so the result depends only on the inputs and the
//! seed.
//!
//! One file per stage, in the order they run: [`start`] (the lattice), [`pour`] (the waves),
//! [`settle`] (settle and relax: damped until at rest), [`stiffen`] (the ramp), [`hold`] (the
//! undamped test), [`history`] (the bed with its contact history), [`tile`] (a cell's mirror images side by side, relaxed and held: beds larger
//! than a pour can afford); [`stage`] steps a world until a stage's condition holds, judged by [`rest`];
//! [`world`] builds the deposition's world; [`settings`] and [`reports`] are what goes in and out.
mod history;
mod hold;
mod pour;
mod reports;
mod rest;
mod settings;
mod settle;
mod stage;
mod start;
mod stiffen;
mod tile;
mod world;

pub use reports::{Deposit, DepositProgress, Progress, StageReport};
pub use settings::{BedSpec, DepositSettings};
pub use history::rest_bed;
pub use tile::{mirror_tiles, tile_bed, tiled_spec, MAX_TILES};

use super::bed::Bed;
use hold::hold;
use settings::validate_spec;
use stage::StageRun;
use start::initial_rocks;
use world::{build_world, read_rocks};

/// Deposit `spec.count` rocks and run until at rest (see the module documentation).
/// Same spec and settings -> bit-identical bed, whatever the number of threads.
pub fn deposit_bed(spec: &BedSpec, settings: &DepositSettings, progress: Progress) -> Result<Deposit, String> {
    validate_spec(spec)?;
    settings.validate()?;
    let start = initial_rocks(spec, settings)?;
    let radii: Vec<f64> = start.rocks.iter().map(|r| r.shape.bounding_radius()).collect();
    let target = spec.material.stiffness_scale;
    let soft = settings.soft_stiffness_scale.min(target);
    let (mut stages, mut steps) = (Vec::new(), 0u64);
    let mut world = build_world(spec, soft / target, false, start.wall_height, &[], settings)?;
    world.set_contact_damping(settings.contact_damping);
    let mut stage = StageRun { world: &mut world, radii: &radii, g: spec.gravity, stiffness: soft, steps: &mut steps };
    stage.pour(spec, settings, &start, &mut stages, progress)?;
    stages.push(stage.settle(spec, settings, progress)?);
    stages.push(stage.stiffen(spec, settings, soft, progress)?);
    stages.push(stage.relax(spec, settings, progress)?);
    let mut rocks = read_rocks(&world)?;
    let held = hold(spec, settings, start.wall_height, &radii, &mut rocks, &mut stages, &mut steps, progress, &[])?;
    let bed = Bed { length: spec.length, width: spec.width, particle_size: spec.particle_size, rocks };
    Ok(Deposit { bed, stages, held })
}

#[cfg(test)]
mod tests;
