//! What a deposition is given: the bed's [`BedSpec`] and how it is settled, [`DepositSettings`].
use crate::contact::ContactEnergy;
use crate::geometry::RockParams;
use crate::material::Material;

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
    /// The polyhedra's contact energy the bed is settled with (that of the impact that follows).
    pub contact_energy: ContactEnergy,
    /// Periodic lateral boundaries of periods `length` × `width` instead of the box's side walls
    /// (`dynamics::periodic`): the bed is a cell of an unbounded bed, which tiles by translation
    /// without seams (each rock's neighbours across a boundary are those of the cell).
    pub periodic: bool,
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

/// Check every field of the spec and both materials; the error names the key, its value and what
/// is allowed.
pub(super) fn validate_spec(spec: &BedSpec) -> Result<(), String> {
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
