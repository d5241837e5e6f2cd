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
//! 5. The ramp and all that follows are elastic (ε = 1, so K_nu = K_nl): the contact forces
//!    are then those of the loading line, F = K·δ, which is what a new simulation rebuilds from
//!    the overlaps when the bed is loaded (the bed file keeps no contact history), so a loaded
//!    bed starts in equilibrium instead of jumping.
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
use super::bed::{Bed, BedRock};
use super::lattice::bcc_sites;
use crate::dynamics::sleep::UNBALANCED_WAKE;
use crate::dynamics::{BodyDesc, BodyId, SleepSettings, TimeStep, World};
use crate::geometry::{random_rock, ConvexPolyhedron, RockParams};
use crate::material::Material;
use crate::math::{Rot3, Vec3};
use crate::rng::stream;
use rand::RngExt;
use std::f64::consts::TAU;
use std::ops::Range;
use std::time::Instant;

/// Holds tried before the deposition returns a bed that did not stay still undamped.
const MAX_HOLD_ATTEMPTS: usize = 3;

/// What a bed is made of: with the seed, this identifies a bed (the cache key).
#[derive(Clone, Debug, PartialEq)]
pub struct BedSpec {
    /// Number of rocks N.
    pub count: usize,
    /// Rock size d, the volume-equivalent diameter (m).
    pub particle_size: f64,
    /// Box length along x (m).
    pub length: f64,
    /// Box width along y (m).
    pub width: f64,
    /// Rock material; its stiffness scale is the one of the settled bed.
    pub material: Material,
    /// Material of the box walls.
    pub wall_material: Material,
    /// Shape parameters of the rocks (spec §2).
    pub rock: RockParams,
    /// Gravitational acceleration g (m/s², acting along −z).
    pub gravity: f64,
    /// Seed of the streams "bed-shape", "bed-orientation" and "bed-position".
    pub seed: u64,
}

/// How the bed is settled (see the module documentation for each speed-up).
#[derive(Clone, Debug, PartialEq)]
pub struct DepositSettings {
    /// Stiffness scale f_s while the rocks fall and first settle (≤ the material's).
    pub soft_stiffness_scale: f64,
    /// Lattice layers poured together as one wave (≥ 1; more than the lattice has: one wave).
    pub wave_layers: usize,
    /// Damped time each wave gets after its fall before the next wave comes (s).
    pub wave_settle_time: f64,
    /// Depth, in particle sizes, below the pile's top beyond which a poured rock is held fixed
    /// while the later waves come (all are freed before the settle stage); 0: none is held.
    /// The landing waves stir only the top few layers, but without this every rock of the pile
    /// costs a step: none of them sleeps while waves keep landing. Measured on the 2000-rock bed
    /// (16 waves, 2 threads): the pour took 144 s with the default 4, against 1248 s before.
    pub freeze_depth: f64,
    /// Duration of the stiffness ramp from the soft f_s to the material's (s).
    pub stiffen_time: f64,
    /// Rate c (1/s) of the engine's temporary mass-proportional damping while the fallen rocks
    /// settle (v and L decay as exp(−c t); a rock sliding into place creeps at most at g/c).
    pub damping: f64,
    /// Damping ratio ζ in [0, 1] of the temporary normal contact damping in every stage but the
    /// hold (`World::set_contact_damping`). Normal only, it neither brakes free fall nor holds
    /// back a rock sliding or rolling into its place. It damps the contact vibrations, which
    /// mass-proportional damping barely touches (c/(2ω) ≈ 0.4 % for c = 10/s at ω ≈ 1300 rad/s,
    /// f_s = 1e-3): polyhedral contacts whose force acts at the overlap's centre are not exactly
    /// conservative, and in a pile such vibrations, on the elastic unloading line of the
    /// Walton–Braun law, are pumped (the 2000-rock bed at f_s = 1e-3 and c = 10/s, after 1 s:
    /// 59 rocks above 0.02 m/s and 921 above 5e-3 m/s; with a full-vector ζ = 0.2, 14 and 56).
    /// Measured (ζ = 0.3 against 0, the other settings at their defaults; the runs without it
    /// woke the sleepers at half their weight of imbalance, see `deposition_sleep`): the 2000-rock bench
    /// bed (f_s = 0.1) settles at f_s = 1e-3 in 1.93 s simulated, against a drift still at
    /// 1.2–5.8e-2 m/s after 6 s without it; the 300-rock test bed (f_s = 1e-3) is done in 67800
    /// steps instead of 111200, its hold passed at the third try instead of the first.
    pub contact_damping: f64,
    /// Damping rate (1/s) in the stiffening stages, where only elastic vibration is left.
    pub stiffen_damping: f64,
    /// Safety factor c of the automatic time step dt = c·√(m_min / K_max).
    pub time_step_safety: f64,
    /// At rest: kinetic energy / Σ m g z below this.
    pub kinetic_tolerance: f64,
    /// At rest: largest drift speed of a rock's surface over `rest_window` below this (m/s).
    pub max_speed: f64,
    /// Time over which the drift speed is measured (s): long against the contact vibrations'
    /// periods (≈ 5 ms at f_s = 1e-3), so that a vibration of amplitude A adds at most 2A/window.
    pub rest_window: f64,
    /// Clearance between the rocks' bounding spheres on the start lattice, relative to their
    /// diameter (≥ 0).
    pub clearance: f64,
    /// Undamped time the bed, rebuilt without contact history, must hold still at the end
    /// (s): a bed kept still only by the damping creeps at (unbalanced force)/(m·c).
    pub hold_time: f64,
    /// Largest displacement of a rock during the hold, in particle sizes (0.1 s and 5e-3 d
    /// reject unbalanced accelerations above ≈ 0.02 g for d = 0.2 m; the ringing of the
    /// rebuild alone moves rocks by about 1e-3 d).
    pub hold_displacement: f64,
    /// Steps between two rest checks (and progress reports).
    pub check_every: usize,
    /// Simulated time after which a stage that is not at rest is an error (s).
    pub max_stage_time: f64,
}

impl Default for DepositSettings {
    fn default() -> Self {
        DepositSettings {
            soft_stiffness_scale: 1e-3,
            wave_layers: 4,
            wave_settle_time: 0.1,
            freeze_depth: 4.0,
            stiffen_time: 0.2,
            damping: 10.0,
            contact_damping: 0.3,
            stiffen_damping: 20.0,
            time_step_safety: 0.2,
            kinetic_tolerance: 1e-6,
            max_speed: 5e-3,
            rest_window: 0.05,
            clearance: 0.02,
            hold_time: 0.1,
            hold_displacement: 5e-3,
            check_every: 100,
            max_stage_time: 20.0,
        }
    }
}

impl DepositSettings {
    /// Check every setting; the error names it, its value and what is allowed.
    pub fn validate(&self) -> Result<(), String> {
        let checks = [
            ("soft_stiffness_scale", self.soft_stiffness_scale, self.soft_stiffness_scale > 0.0 && self.soft_stiffness_scale <= 1.0, "in (0, 1]"),
            ("wave_layers", self.wave_layers as f64, self.wave_layers >= 1, ">= 1"),
            ("wave_settle_time", self.wave_settle_time, self.wave_settle_time >= 0.0, ">= 0 s"),
            ("freeze_depth", self.freeze_depth, self.freeze_depth >= 0.0, ">= 0 particle sizes"),
            ("stiffen_time", self.stiffen_time, self.stiffen_time >= 0.0, ">= 0 s"),
            ("damping", self.damping, self.damping >= 0.0, ">= 0 1/s"),
            ("contact_damping", self.contact_damping, (0.0..=1.0).contains(&self.contact_damping), "in [0, 1]"),
            ("stiffen_damping", self.stiffen_damping, self.stiffen_damping >= 0.0, ">= 0 1/s"),
            ("time_step_safety", self.time_step_safety, self.time_step_safety > 0.0 && self.time_step_safety <= 1.0, "in (0, 1]"),
            ("kinetic_tolerance", self.kinetic_tolerance, self.kinetic_tolerance > 0.0, "> 0"),
            ("max_speed", self.max_speed, self.max_speed > 0.0, "> 0 m/s"),
            ("rest_window", self.rest_window, self.rest_window > 0.0, "> 0 s"),
            ("clearance", self.clearance, self.clearance >= 0.0, ">= 0"),
            ("hold_time", self.hold_time, self.hold_time >= 0.0, ">= 0 s"),
            ("hold_displacement", self.hold_displacement, self.hold_displacement > 0.0, "> 0"),
            ("check_every", self.check_every as f64, self.check_every >= 1, ">= 1"),
            ("max_stage_time", self.max_stage_time, self.max_stage_time > 0.0, "> 0 s"),
        ];
        for (name, value, ok, allowed) in checks {
            if !(ok && value.is_finite()) {
                return Err(format!("deposit.{name} = {value} is not allowed: must be {allowed}"));
            }
        }
        Ok(())
    }
}

/// Reported every `check_every` steps while depositing.
#[derive(Clone, Debug, PartialEq)]
pub struct DepositProgress {
    /// "fall", "settle", "stiffen", "relax" or "hold".
    pub stage: &'static str,
    /// Stiffness scale f_s of the stage.
    pub stiffness_scale: f64,
    /// Simulated time within the stage (s).
    pub time: f64,
    /// Steps so far, all stages.
    pub steps: u64,
    /// Kinetic energy / Σ m g z.
    pub kinetic_ratio: f64,
    /// Largest surface speed |v| + |ω| r now (m/s).
    pub max_speed: f64,
    /// Largest drift speed over the last complete `rest_window` (m/s; infinite before the first).
    pub drift_speed: f64,
    /// Rocks in the world.
    pub rocks: usize,
    /// How many of them sleep (the engine's sleeping).
    pub asleep: usize,
    /// How many of them are held fixed, buried in the pile while it is poured (`freeze_depth`).
    pub fixed: usize,
}

/// What one stage did.
#[derive(Clone, Debug, PartialEq)]
pub struct StageReport {
    /// "fall", "settle", "stiffen", "relax" or "hold".
    pub stage: &'static str,
    /// Stiffness scale f_s of the stage.
    pub stiffness_scale: f64,
    /// Time step (s).
    pub dt: f64,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time (s).
    pub time: f64,
    /// Wall-clock time (s).
    pub wall_s: f64,
    /// Kinetic energy / Σ m g z at the end.
    pub kinetic_ratio: f64,
    /// Largest surface speed at the end (m/s).
    pub max_speed: f64,
    /// Largest drift speed over the stage's last complete `rest_window` (m/s).
    pub drift_speed: f64,
    /// Largest displacement of a rock over the stage (m).
    pub displacement: f64,
    /// Energy removed by the numerical damping (and by bodies put to sleep) in this stage, as
    /// booked by the engine's energy balance (`dissipated_numerical`, J).
    pub damping_energy: f64,
}

/// A settled bed and how it was settled.
#[derive(Clone, Debug, PartialEq)]
pub struct Deposit {
    /// The settled bed.
    pub bed: Bed,
    /// One entry per stage, in order.
    pub stages: Vec<StageReport>,
    /// Whether the last hold passed (see the module documentation).
    pub held: bool,
}

/// Called with each progress report; an `Err` aborts the deposition with that message.
pub type Progress<'a> = &'a mut dyn FnMut(&DepositProgress) -> Result<(), String>;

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
    stage.world.set_numerical_damping(settings.damping);
    stages.push(stage.run("settle", settings, progress, None, &mut |m| m.at_rest)?);
    // The ramp: elastic contacts, f_s = soft · (target/soft)^(t/T) updated every check, damped.
    let elastic = |m: &Material, f: f64| Material { stiffness_scale: m.stiffness_scale * f / target, restitution: 1.0, ..m.clone() };
    let mut ramp = |world: &mut World, t: f64| -> Result<(), String> {
        let f = soft * (target / soft).powf((t / settings.stiffen_time).min(1.0));
        world.set_material(ROCK_MATERIAL, elastic(&spec.material, f)).map_err(|e| e.to_string())?;
        world.set_material(WALL_MATERIAL, elastic(&spec.wall_material, f)).map_err(|e| e.to_string())
    };
    ramp(&mut *stage.world, 0.0)?;
    stage.world.set_numerical_damping(settings.stiffen_damping);
    stage.stiffness = target;
    stages.push(stage.run("stiffen", settings, progress, Some(&mut ramp), &mut |m| m.time >= settings.stiffen_time)?);
    ramp(&mut *stage.world, settings.stiffen_time)?;
    stages.push(stage.run("relax", settings, progress, None, &mut |m| m.at_rest)?);
    let mut rocks = read_rocks(&world)?;
    let held = hold(spec, settings, start.wall_height, &radii, &mut rocks, &mut stages, &mut steps, progress)?;
    let bed = Bed { length: spec.length, width: spec.width, particle_size: spec.particle_size, rocks };
    Ok(Deposit { bed, stages, held })
}

/// The hold test of the last stage: the bed, rebuilt at rest in a fresh world (no contact
/// history, as a loaded bed file is), undamped and with sleeping off, must keep every rock
/// within `hold_displacement`·d of its place for `hold_time`. The rebuild rings elastically
/// (the tangential springs restart from zero) at speeds ~ g·√(m/K) but goes nowhere; a rock
/// with an unbalanced acceleration a moves a·t²/2 and fails. If it does not, it is damped in that world (sleeping
/// on again) until at rest and tried
/// again, at most `MAX_HOLD_ATTEMPTS` times. Returns whether a hold passed; the bed kept is the
/// state at the start of the hold that passed, or the last relaxed state.
#[allow(clippy::too_many_arguments)]
fn hold(
    spec: &BedSpec,
    settings: &DepositSettings,
    wall_height: f64,
    radii: &[f64],
    rocks: &mut Vec<BedRock>,
    stages: &mut Vec<StageReport>,
    steps: &mut u64,
    progress: Progress,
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
        stage.world.set_numerical_damping(settings.stiffen_damping);
        stage.world.set_contact_damping(settings.contact_damping);
        stage.world.set_sleep(deposition_sleep(spec, settings));
        stages.push(stage.run("relax", settings, progress, None, &mut |m| m.at_rest)?);
        *rocks = read_rocks(&world)?;
    }
    Ok(false)
}

fn validate_spec(spec: &BedSpec) -> Result<(), String> {
    let checks = [
        ("count", spec.count as f64, spec.count >= 1, ">= 1"),
        ("particle_size", spec.particle_size, spec.particle_size > 0.0, "> 0 m"),
        ("length", spec.length, spec.length > 0.0, "> 0 m"),
        ("width", spec.width, spec.width > 0.0, "> 0 m"),
        ("gravity", spec.gravity, spec.gravity > 0.0, "> 0 m/s²"),
    ];
    for (name, value, ok, allowed) in checks {
        if !(ok && value.is_finite()) {
            return Err(format!("bed.{name} = {value} is not allowed: must be {allowed}"));
        }
    }
    spec.material.validate()?;
    spec.wall_material.validate().map_err(|e| e.replacen("material.", "wall_material.", 1))
}

/// The rocks on their start lattice, the top of the highest one and the wall height.
struct Start {
    /// The rocks at their lattice places, lowest layer first.
    rocks: Vec<BedRock>,
    /// Index ranges of `rocks` poured together: `wave_layers` lattice layers each.
    waves: Vec<Range<usize>>,
    /// Lattice spacing: the largest bounding diameter with the clearance (m).
    spacing: f64,
    /// Height given to the box walls (m).
    wall_height: f64,
}

/// Random shapes ("bed-shape"), uniform random orientations ("bed-orientation") and lattice
/// sites jittered inside each rock's free space ("bed-position"), rock i from stream id i.
fn initial_rocks(spec: &BedSpec, settings: &DepositSettings) -> Result<Start, String> {
    let shapes = (0..spec.count as u64)
        .map(|i| {
            let shape_seed: u64 = stream(spec.seed, "bed-shape", i).random();
            random_rock(spec.particle_size, shape_seed, &spec.rock).map_err(|e| format!("bed rock {i}: {e}"))
        })
        .collect::<Result<Vec<ConvexPolyhedron>, String>>()?;
    let r_max = shapes.iter().map(|s| s.bounding_radius()).fold(0.0, f64::max);
    let spacing = 2.0 * r_max * (1.0 + settings.clearance);
    let sites = bcc_sites(spec.count, spacing, spec.length, spec.width)?;
    let rocks: Vec<BedRock> = shapes
        .into_iter()
        .zip(&sites)
        .enumerate()
        .map(|(i, (shape, &site))| {
            let orientation = uniform_rotation(&mut stream(spec.seed, "bed-orientation", i as u64));
            // Inside the cube inscribed in the ball of radius s/2 − r_i the bounding sphere
            // stays clear of the walls and of every other site's free ball.
            let half = (0.5 * spacing - shape.bounding_radius()) / 3f64.sqrt();
            let mut rng = stream(spec.seed, "bed-position", i as u64);
            let jitter = Vec3::new(rng.random_range(-1.0..=1.0), rng.random_range(-1.0..=1.0), rng.random_range(-1.0..=1.0));
            let centroid = shape.centroid();
            BedRock { shape: shape.translated(-centroid), position: site + jitter * half, orientation }
        })
        .collect();
    // Sites of one lattice layer share their z exactly; a wave starts at every
    // `wave_layers`-th change of z.
    let mut waves: Vec<Range<usize>> = Vec::new();
    let mut layers = 0;
    for i in 0..sites.len() {
        if i == 0 || sites[i].z != sites[i - 1].z {
            if layers % settings.wave_layers == 0 {
                waves.push(i..i);
            }
            layers += 1;
        }
        waves.last_mut().expect("a wave starts at site 0").end = i + 1;
    }
    let top = sites.iter().map(|p| p.z).fold(0.0, f64::max) + 0.5 * spacing;
    Ok(Start { rocks, waves, spacing, wall_height: top + spacing })
}

/// Uniformly distributed rotation (Shoemake 1992, "Uniform random rotations", Graphics Gems III).
fn uniform_rotation(rng: &mut impl rand::Rng) -> Rot3 {
    let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    Rot3::from_xyzw(a * (TAU * u2).sin(), a * (TAU * u2).cos(), b * (TAU * u3).sin(), b * (TAU * u3).cos())
}

/// Material indices in a deposition world.
const ROCK_MATERIAL: usize = 0;
const WALL_MATERIAL: usize = 1;

/// A world with the box and the rocks, both materials' stiffness scales multiplied by `soften`
/// and, if `elastic`, their restitution set to 1.
fn build_world(
    spec: &BedSpec,
    soften: f64,
    elastic: bool,
    wall_height: f64,
    rocks: &[BedRock],
    settings: &DepositSettings,
) -> Result<World, String> {
    let mut world = World::new(Vec3::new(0.0, 0.0, -spec.gravity));
    let stage_material = |m: &Material| Material {
        stiffness_scale: m.stiffness_scale * soften,
        restitution: if elastic { 1.0 } else { m.restitution },
        ..m.clone()
    };
    for m in [&spec.material, &spec.wall_material] {
        world.add_material(stage_material(m)).map_err(|e| e.to_string())?;
    }
    world.add_box(spec.length, spec.width, wall_height, WALL_MATERIAL);
    world.set_sleep(deposition_sleep(spec, settings));
    for r in rocks {
        add_rock(&mut world, r)?;
    }
    world.set_time_step(TimeStep::Auto { safety: settings.time_step_safety }).map_err(|e| e.to_string())?;
    Ok(world)
}

/// The engine's sleeping with sleepers woken at half the imbalance the hold rejects: a rock
/// pushed off balance by f·m g moves f g t²/2 in the hold, so f = `hold_displacement`·d /
/// (g·`hold_time`²) is half of what fails it (≈ 0.01 with the defaults, against the engine's
/// [`UNBALANCED_WAKE`] = 0.5, at which a sleeper leaning on its neighbours stays asleep and the
/// bed passes for at rest until the hold wakes it).
fn deposition_sleep(spec: &BedSpec, settings: &DepositSettings) -> SleepSettings {
    let f = settings.hold_displacement * spec.particle_size / (spec.gravity * settings.hold_time * settings.hold_time);
    SleepSettings { unbalanced_wake: f.min(UNBALANCED_WAKE), ..SleepSettings::default() }
}

/// Add bed rock `r`, at rest, of the rock material.
fn add_rock(world: &mut World, r: &BedRock) -> Result<(), String> {
    let desc = BodyDesc { orientation: r.orientation, ..BodyDesc::new(r.shape.clone(), ROCK_MATERIAL, r.position) };
    world.add_body(desc).map(|_| ()).map_err(|e| e.to_string())
}

/// The rocks' shapes and poses as the world holds them, in insertion order.
fn read_rocks(world: &World) -> Result<Vec<BedRock>, String> {
    let (positions, orientations) = (world.positions(), world.orientations());
    world
        .body_ids()
        .iter()
        .map(|&id| {
            let (Some(k), Some(shape)) = (world.body_index(id), world.shape(id)) else {
                return Err(format!("bed deposition: body {id} vanished from the world"));
            };
            Ok(BedRock { shape: shape.clone(), position: positions[k], orientation: orientations[k] })
        })
        .collect()
}

/// What a stage's stop condition sees at each check.
struct Measures {
    /// Kinetic energy and speed below the rest tolerances.
    at_rest: bool,
    /// Simulated time since the stage started (s).
    time: f64,
    /// Largest displacement of a rock since the stage started (m).
    displacement: f64,
}

/// Called before each block of steps of a stage with the world and the stage time (s).
type BeforeBlock<'a> = dyn FnMut(&mut World, f64) -> Result<(), String> + 'a;

/// One stage of stepping a world until a condition holds.
struct StageRun<'a> {
    world: &'a mut World,
    radii: &'a [f64],
    g: f64,
    stiffness: f64,
    steps: &'a mut u64,
}

impl StageRun<'_> {
    /// Pour the rocks in waves (module documentation, 1): each wave's lattice layers are moved
    /// down to just above the pile, added, fall undamped until their highest rock could have
    /// landed, and are damped for `wave_settle_time` before the next wave comes. After each
    /// wave the rocks buried deeper than `freeze_depth` are held fixed; all are freed at the end.
    fn pour(&mut self, spec: &BedSpec, settings: &DepositSettings, start: &Start, stages: &mut Vec<StageReport>, progress: Progress) -> Result<(), String> {
        let gap = settings.clearance * start.spacing;
        for (k, wave) in start.waves.iter().enumerate() {
            let rocks = &start.rocks[wave.clone()];
            let bottom = rocks.iter().map(|r| r.position.z).fold(f64::INFINITY, f64::min) - 0.5 * start.spacing;
            let top_of_wave = rocks.iter().map(|r| r.position.z).fold(0.0, f64::max) + 0.5 * start.spacing;
            let pile = self.world.positions().iter().zip(self.radii).map(|(p, r)| p.z + r).fold(0.0, f64::max);
            let shift = if k == 0 { 0.0 } else { pile + gap - bottom };
            for r in rocks {
                let moved = BedRock { position: r.position + Vec3::Z * shift, ..r.clone() };
                add_rock(self.world, &moved)?;
            }
            let fall_time = (2.0 * (top_of_wave + shift - pile) / spec.gravity).sqrt();
            self.world.set_numerical_damping(0.0);
            stages.push(self.run("fall", settings, progress, None, &mut |m| m.time >= fall_time)?);
            self.world.set_numerical_damping(settings.damping);
            stages.push(self.run("land", settings, progress, None, &mut |m| m.time >= settings.wave_settle_time)?);
            if settings.freeze_depth > 0.0 {
                self.freeze_buried(settings.freeze_depth * spec.particle_size)?;
            }
        }
        let held: Vec<BodyId> = self.world.body_ids().iter().zip(self.world.fixed_flags()).filter(|(_, &f)| f).map(|(&id, _)| id).collect();
        for id in held {
            self.world.set_fixed(id, false).map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    /// Hold fixed every rock whose top lies more than `depth` below the pile's top.
    fn freeze_buried(&mut self, depth: f64) -> Result<(), String> {
        let tops: Vec<f64> = self.world.positions().iter().zip(self.radii).map(|(p, r)| p.z + r).collect();
        let pile = tops.iter().copied().fold(0.0, f64::max);
        let buried: Vec<BodyId> = self
            .world
            .body_ids()
            .iter()
            .zip(&tops)
            .zip(self.world.fixed_flags())
            .filter(|((_, &top), &fixed)| !fixed && top < pile - depth)
            .map(|((&id, _), _)| id)
            .collect();
        for id in buried {
            self.world.set_fixed(id, true).map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    /// Step in blocks of `check_every` until `done(at_rest, stage_time)`, calling
    /// `before_block(world, stage_time)` before each block.
    fn run(
        &mut self,
        stage: &'static str,
        settings: &DepositSettings,
        progress: Progress,
        mut before_block: Option<&mut BeforeBlock>,
        done: &mut dyn FnMut(&Measures) -> bool,
    ) -> Result<StageReport, String> {
        let clock = Instant::now();
        let (t0, steps0) = (self.world.time(), *self.steps);
        let damped0 = damping_energy(self.world);
        let start = self.world.positions().to_vec();
        let mut drift = Drift::new(self.world);
        loop {
            if let Some(hook) = before_block.as_mut() {
                hook(self.world, self.world.time() - t0)?;
            }
            self.world.step(settings.check_every).map_err(|e| e.to_string())?;
            *self.steps += settings.check_every as u64;
            let time = self.world.time() - t0;
            let (kinetic_ratio, max_speed) = rest_measures(self.world, self.radii, self.g);
            let drift_speed = drift.update(self.world, self.radii, settings.rest_window);
            let count = |flags: &[bool]| flags.iter().filter(|&&f| f).count();
            let (rocks, asleep, fixed) = (self.world.body_count(), count(self.world.asleep_flags()), count(self.world.fixed_flags()));
            progress(&DepositProgress { stage, stiffness_scale: self.stiffness, time, steps: *self.steps, kinetic_ratio, max_speed, drift_speed, rocks, asleep, fixed })?;
            let at_rest = kinetic_ratio <= settings.kinetic_tolerance && drift_speed <= settings.max_speed;
            let displacement = self.world.positions().iter().zip(&start).map(|(p, q)| p.distance(*q)).fold(0.0, f64::max);
            if done(&Measures { at_rest, time, displacement }) {
                return Ok(StageReport {
                    stage,
                    stiffness_scale: self.stiffness,
                    dt: self.world.dt(),
                    steps: *self.steps - steps0,
                    time,
                    wall_s: clock.elapsed().as_secs_f64(),
                    kinetic_ratio,
                    max_speed,
                    drift_speed,
                    displacement,
                    damping_energy: damping_energy(self.world) - damped0,
                });
            }
            if time > settings.max_stage_time {
                return Err(format!(
                    "bed deposition: stage '{stage}' (f_s = {:.3e}) not at rest after {time:.3} s simulated \
                     (kinetic/potential = {kinetic_ratio:.3e}, drift speed = {drift_speed:.3e} m/s); raise \
                     deposit.max_stage_time = {} or loosen deposit.kinetic_tolerance / deposit.max_speed",
                    self.stiffness, settings.max_stage_time
                ));
            }
        }
    }
}

/// The rocks' poses at the start of the current rest window, and the drift speed of the last
/// complete one.
struct Drift {
    time: f64,
    positions: Vec<Vec3>,
    orientations: Vec<Rot3>,
    speed: f64,
}

impl Drift {
    fn new(world: &World) -> Self {
        Drift { time: world.time(), positions: world.positions().to_vec(), orientations: world.orientations().to_vec(), speed: f64::INFINITY }
    }

    /// When a window of at least `window` has passed since its start: the largest
    /// (|Δx_i| + |Δθ_i| r_i) / elapsed over the rocks becomes the drift speed and a new window
    /// starts. Returns the drift speed of the last complete window.
    fn update(&mut self, world: &World, radii: &[f64], window: f64) -> f64 {
        let elapsed = world.time() - self.time;
        if elapsed >= window {
            let (positions, orientations) = (world.positions(), world.orientations());
            self.speed = positions
                .iter()
                .zip(orientations)
                .zip(self.positions.iter().zip(&self.orientations))
                .zip(radii)
                .map(|(((x, q), (x0, q0)), r)| x.distance(*x0) + q.angle_between(*q0) * r)
                .fold(0.0, f64::max)
                / elapsed;
            self.time = world.time();
            self.positions.copy_from_slice(positions);
            self.orientations.copy_from_slice(orientations);
        }
        self.speed
    }
}

/// Energy removed so far by the numerical damping and by sleeping bodies (J).
fn damping_energy(world: &World) -> f64 {
    world.energy().dissipated_numerical
}

/// (kinetic energy / Σ m_i g z_i, largest surface speed |v_i| + |ω_i| r_i).
fn rest_measures(world: &World, radii: &[f64], g: f64) -> (f64, f64) {
    let energy = world.energy();
    let kinetic = energy.kinetic();
    let scale: f64 = world.masses().iter().zip(world.positions()).map(|(m, p)| m * g * p.z.max(0.0)).sum();
    let speed = world
        .velocities()
        .iter()
        .zip(world.angular_velocities())
        .zip(radii)
        .map(|((v, w), r)| v.length() + w.length() * r)
        .fold(0.0, f64::max);
    (kinetic / scale.max(f64::MIN_POSITIVE), speed)
}


#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_rotations_are_unit_and_isotropic() {
        // For R uniform on SO(3), R·x is uniform on the sphere: E[R x] = 0, E[(R x)_k²] = 1/3.
        let mut rng = stream(1, "test", 0);
        let n = 20000;
        let (mut mean, mut second) = (Vec3::ZERO, Vec3::ZERO);
        for _ in 0..n {
            let q = uniform_rotation(&mut rng);
            assert!((q.length() - 1.0).abs() < 1e-12);
            let v = q * Vec3::X;
            mean += v / n as f64;
            second += v * v / n as f64;
        }
        // Standard errors: sqrt(1/(3n)) = 0.004 for the mean, ≈ 0.002 for the second moment.
        assert!(mean.abs().max_element() < 0.02, "{mean:?}");
        assert!((second - Vec3::splat(1.0 / 3.0)).abs().max_element() < 0.01, "{second:?}");
    }

    #[test]
    fn the_drift_speed_is_the_surface_motion_over_a_complete_window() {
        // A cube in free flight at v with spin ω about a principal axis: it drifts at |v| + ω r.
        let mut world = World::new(Vec3::ZERO);
        let m = world.add_material(Material::ore()).unwrap();
        let corners: Vec<Vec3> = (0..8).map(|i| Vec3::new((i & 1) as f64 - 0.5, ((i >> 1) & 1) as f64 - 0.5, ((i >> 2) & 1) as f64 - 0.5) * 0.2).collect();
        let cube = ConvexPolyhedron::from_points(&corners).unwrap();
        let r = cube.bounding_radius();
        let (v, w) = (Vec3::new(0.003, -0.004, 0.0), 0.02);
        let desc = BodyDesc { velocity: v, angular_velocity: Vec3::new(0.0, 0.0, w), ..BodyDesc::new(cube, m, Vec3::ZERO) };
        world.add_body(desc).unwrap();
        world.set_time_step(TimeStep::Fixed(1e-5)).unwrap();
        let mut drift = Drift::new(&world);
        world.step(4000).unwrap();
        assert_eq!(drift.update(&world, &[r], 0.045), f64::INFINITY, "no window complete yet");
        world.step(1000).unwrap();
        let speed = drift.update(&world, &[r], 0.045);
        let expected = v.length() + w * r;
        assert!((speed / expected - 1.0).abs() < 1e-6, "{speed} vs {expected}");
        // A new window started: the same motion gives the same drift only once it is complete.
        world.step(3000).unwrap();
        assert_eq!(drift.update(&world, &[r], 0.045), speed);
    }

    /// One ore rock of 0.2 m in a 1 m box.
    fn one_rock() -> BedSpec {
        BedSpec {
            count: 1,
            particle_size: 0.2,
            length: 1.0,
            width: 1.0,
            material: Material::ore(),
            wall_material: Material::steel(),
            rock: RockParams::default(),
            gravity: 9.81,
            seed: 0,
        }
    }

    #[test]
    fn deposition_sleepers_wake_at_half_the_imbalance_the_hold_rejects() {
        let spec = one_rock();
        let settings = DepositSettings::default();
        // A rock off balance by f m g moves f g t²/2 in the hold: at f it moves half the limit.
        let f = deposition_sleep(&spec, &settings).unbalanced_wake;
        let moved = 0.5 * f * spec.gravity * settings.hold_time * settings.hold_time;
        assert!((moved / (settings.hold_displacement * spec.particle_size) - 0.5).abs() < 1e-12, "f = {f}");
        let no_hold = DepositSettings { hold_time: 0.0, ..settings };
        assert_eq!(deposition_sleep(&spec, &no_hold).unbalanced_wake, UNBALANCED_WAKE);
    }

    #[test]
    fn bad_settings_and_specs_are_named() {
        let mut s = DepositSettings::default();
        assert!(s.validate().is_ok());
        s.wave_layers = 0;
        assert!(s.validate().unwrap_err().contains("wave_layers"));
        let spec = BedSpec { count: 0, ..one_rock() };
        let err = deposit_bed(&spec, &DepositSettings::default(), &mut |_| Ok(())).unwrap_err();
        assert!(err.contains("bed.count = 0"), "{err}");
    }
}
