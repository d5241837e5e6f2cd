//! The drop-weight test (spec §7, material calibration): a steel ball (88 mm, 2.78 kg) falls on
//! one ore particle (4.75–6.3 mm, random shape and orientation) resting on a steel anvil.
//!
//! One run: the particle is drawn (size uniform in the range, shape and orientation from the
//! seed), placed on the anvil (the plane z = 0, steel), the ball — a polyhedral sphere whose
//! density is set so its mass is exactly the given one — is placed centred above it, a small
//! gap above its highest point, moving down at the impact speed. The run ends when the ball
//! leaves the contact moving up after loading (a real drop-weight rig catches it), plus a tenth of the
//! contact time, or `after_break` seconds after the first breakage (default 0: the progeny is
//! that of the first breakage; simulating hundreds of 0.3 mm fragments under the ball needs a
//! time step ~1e-8 s), or at `max_time`. The specific impact energy is
//! E = ½ M v² / m_particle.
use crate::breakage::{BreakageSettings, FinesPolicy};
use crate::dynamics::{BodyDesc, EngineError, SleepSettings, World};
use crate::geometry::{fibonacci_sphere, random_rock, ConvexPolyhedron, RockParams};
use crate::material::Material;
use crate::math::{Rot3, Vec3};
use crate::rng;
use crate::simulation::Simulation;
use rand::RngExt;

/// Settings of one drop-weight run.
#[derive(Clone, Debug, PartialEq)]
pub struct DropWeightSettings {
    /// Ball diameter (m).
    pub ball_diameter: f64,
    /// Ball mass (kg).
    pub ball_mass: f64,
    /// Smallest and largest particle size (m); the size is uniform in between.
    pub particle_size_range: (f64, f64),
    /// Impact speed of the ball (m/s).
    pub impact_speed: f64,
    /// Particle material (with breakage constants).
    pub particle: Material,
    /// Ball and anvil material.
    pub steel: Material,
    /// Shape parameters of the particle.
    pub rock: RockParams,
    /// Breakage settings (seed: the run seed is used for the strengths and fragments).
    pub breakage: BreakageSettings,
    /// Gravity (m/s², downwards).
    pub gravity: f64,
    /// Longest simulated time (s).
    pub max_time: f64,
    /// Simulated time kept after the first breakage (s).
    pub after_break: f64,
    /// Run seed: particle size, shape, orientation and strengths.
    pub seed: u64,
}

impl Default for DropWeightSettings {
    fn default() -> Self {
        DropWeightSettings {
            ball_diameter: 0.088,
            ball_mass: 2.78,
            particle_size_range: (0.00475, 0.0063),
            impact_speed: 2.0,
            particle: Material { stiffness_scale: 0.01, ..Material::ore() },
            steel: Material { stiffness_scale: 0.01, ..Material::steel() },
            rock: RockParams::default(),
            breakage: BreakageSettings { fines: FinesPolicy::Book, ..BreakageSettings::default() },
            gravity: 9.81,
            max_time: 0.05,
            after_break: 0.0,
            seed: 0,
        }
    }
}

/// What one run measured.
#[derive(Clone, Debug, PartialEq)]
pub struct DropWeightOutcome {
    /// The particle broke.
    pub broke: bool,
    /// Particle size (m) and mass (kg).
    pub particle_size: f64,
    /// Particle mass (kg).
    pub particle_mass: f64,
    /// Specific impact energy E = ½ M v² / m (J/kg).
    pub specific_energy: f64,
    /// The particle's E_cum at breakage or at the end (J/kg).
    pub e_cum: f64,
    /// P(E_cum) of the particle at the end, or at the fracture if it broke: in probe mode the
    /// run's exact breakage probability.
    pub p_run: f64,
    /// The particle's strength U (it breaks at the first instant P(E_cum) > U).
    pub strength: f64,
    /// t10 of the (first) breakage; `None` if it did not break.
    pub t10: Option<f64>,
    /// Time of the first ball–particle contact (s).
    pub t_contact: Option<f64>,
    /// Time of the first breakage (s).
    pub t_frac: Option<f64>,
    /// Volumes (m³) of the bodies that came from the particle at the end.
    pub fragment_volumes: Vec<f64>,
    /// Volume booked as fines (m³).
    pub fines_volume: f64,
    /// Simulated time (s).
    pub time: f64,
}

/// A polyhedral sphere of diameter `d`: hull of 200 Fibonacci directions.
fn ball(d: f64) -> Result<ConvexPolyhedron, EngineError> {
    let pts: Vec<Vec3> = fibonacci_sphere(200).into_iter().map(|p| p * (0.5 * d)).collect();
    ConvexPolyhedron::from_points(&pts).map_err(|e| EngineError::InvalidInput { name: "ball_diameter", value: e.to_string(), allowed: "> 0" })
}

impl DropWeightSettings {
    /// Check the ranges; the error names the setting.
    pub fn validate(&self) -> Result<(), EngineError> {
        let (lo, hi) = self.particle_size_range;
        let checks = [
            ("ball_diameter", self.ball_diameter, self.ball_diameter > 0.0, "> 0"),
            ("ball_mass", self.ball_mass, self.ball_mass > 0.0, "> 0"),
            ("particle_size_range", lo, lo > 0.0 && hi >= lo, "0 < min <= max"),
            ("impact_speed", self.impact_speed, self.impact_speed > 0.0, "> 0"),
            ("gravity", self.gravity, self.gravity >= 0.0, ">= 0"),
            ("max_time", self.max_time, self.max_time > 0.0, "> 0"),
            ("after_break", self.after_break, self.after_break >= 0.0, ">= 0"),
        ];
        for (name, value, ok, allowed) in checks {
            if !(ok && value.is_finite()) {
                return Err(EngineError::InvalidInput { name, value: value.to_string(), allowed });
            }
        }
        if self.particle.breakage.is_none() {
            return Err(EngineError::InvalidInput { name: "particle", value: "a material without breakage constants".into(), allowed: "a material with breakage constants (e.g. Material::ore())" });
        }
        Ok(())
    }
}

/// One drop-weight run.
pub fn drop_weight(s: &DropWeightSettings) -> Result<DropWeightOutcome, EngineError> {
    s.validate()?;
    let mut r = rng::stream(s.seed, "drop-weight", 0);
    let (lo, hi) = s.particle_size_range;
    let size = lo + (hi - lo) * r.random::<f64>();
    let orientation = Rot3::from_xyzw(r.random_range(-1.0..1.0), r.random_range(-1.0..1.0), r.random_range(-1.0..1.0), r.random_range(-1.0..1.0)).normalize();
    let rock = random_rock(size, s.seed, &s.rock)
        .map_err(|e| EngineError::InvalidInput { name: "rock", value: e.to_string(), allowed: "valid rock shape parameters" })?
        .transformed(orientation, Vec3::ZERO);
    let ball_shape = ball(s.ball_diameter)?;

    let mut world = World::new(Vec3::new(0.0, 0.0, -s.gravity));
    world.set_sleep(SleepSettings { enabled: false, ..SleepSettings::default() });
    let ore = world.add_material(s.particle.clone())?;
    let steel = world.add_material(Material { density: s.ball_mass / ball_shape.volume(), ..s.steel.clone() })?;
    world.add_plane(Vec3::ZERO, Vec3::Z, steel);
    let z = |p: &ConvexPolyhedron, f: fn(f64, f64) -> f64| p.vertices().iter().map(|v| v.z).fold(p.vertices()[0].z, f) - p.centroid().z;
    let (bottom, top) = (z(&rock, f64::min), z(&rock, f64::max));
    let particle_at = Vec3::new(0.0, 0.0, -bottom);
    let particle = world.add_body(BodyDesc { breakable: true, ..BodyDesc::new(rock, ore, particle_at) })?;
    let gap = 1e-3 * size;
    let ball_at = Vec3::new(0.0, 0.0, particle_at.z + top + gap + 0.5 * s.ball_diameter);
    let ball_id = world.add_body(BodyDesc { velocity: Vec3::new(0.0, 0.0, -s.impact_speed), ..BodyDesc::new(ball_shape, steel, ball_at) })?;
    let particle_mass = world.masses()[world.body_index(particle).expect("just added")];

    let mut sim = Simulation::new(world);
    sim.enable_breakage(BreakageSettings { seed: s.seed, ..s.breakage.clone() })?;
    sim.breakage.as_mut().expect("enabled").track(particle);
    let ball_rising = |w: &World| w.body_index(ball_id).is_some_and(|i| w.velocities()[i].z > 0.0);
    let (mut t_contact, mut released) = (None, None);
    while sim.world.time() < s.max_time {
        sim.step(1)?;
        let ball_touches = sim.world.contacts().iter().any(|c| c.a == ball_id || c.b == crate::dynamics::Contactee::Body(ball_id));
        let t = sim.world.time();
        if ball_touches && t_contact.is_none() {
            t_contact = Some(t);
        }
        let broke_at = sim.breakage.as_ref().expect("enabled").events().first().map(|e| e.time);
        if broke_at.is_some_and(|tb| t >= tb + s.after_break) {
            break;
        }
        match (t_contact, released) {
            (Some(t0), None) if !ball_touches && ball_rising(&sim.world) => released = Some((t, 0.1 * (t - t0))),
            (_, Some((t1, tail))) if t > t1 + tail => break,
            _ => {}
        }
    }
    let model = sim.breakage.as_ref().expect("enabled");
    let first = model.events().first();
    let tracked = model.tracked().and_then(|id| model.body(id));
    let params = s.particle.breakage.as_ref().expect("validated");
    let (e_cum, p_run) = match first {
        Some(e) => (e.e_cum, crate::breakage::breakage_probability(e.e_cum, size, params)),
        None => {
            let d = tracked.map_or(0.0, |b| b.damage.e_cum);
            (d, crate::breakage::breakage_probability(d, size, params))
        }
    };
    let ids = sim.world.body_ids();
    let fragment_volumes = ids
        .iter()
        .filter(|&&id| id != ball_id)
        .map(|&id| sim.world.masses()[sim.world.body_index(id).expect("listed")] / s.particle.density)
        .collect();
    Ok(DropWeightOutcome {
        broke: first.is_some(),
        particle_size: size,
        particle_mass,
        specific_energy: 0.5 * s.ball_mass * s.impact_speed * s.impact_speed / particle_mass,
        e_cum,
        p_run,
        strength: model.body(particle).map_or(f64::NAN, |b| b.damage.strength),
        t10: first.map(|e| e.t10),
        t_contact,
        t_frac: first.map(|e| e.time),
        fragment_volumes,
        fines_volume: model.events().iter().map(|e| e.fines_volume).sum(),
        time: sim.world.time(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::breakage::breakage_probability;
    use crate::dynamics::EnergyPartition;

    /// A round particle (no roughness, no elongation) hit head-on, probe mode, full partition:
    /// the ball's energy is stored in the two contacts in series (ball–particle and
    /// particle–anvil), so the particle's peak e_c = E_cum + E_min is close to E = ½Mv²/m.
    /// It is measured ~20 % above E: the ball's weight works through the compression (~9 % at
    /// 0.3 m/s), and the light particle vibrates between ball and anvil, so each contact's
    /// overlap rises more than once and its loading work (counted while the overlap increases,
    /// spec §4) exceeds the net work.
    #[test]
    fn probe_energy_follows_the_impact_energy() {
        let s = DropWeightSettings {
            impact_speed: 0.3,
            breakage: BreakageSettings { probe: true, energy_partition: EnergyPartition::Full, ..BreakageSettings::default() },
            seed: 5,
            rock: RockParams { roughness: 0.0, elongation: 1.0, flatness: 1.0, ..RockParams::default() },
            ..DropWeightSettings::default()
        };
        let o = drop_weight(&s).unwrap();
        let p = s.particle.breakage.as_ref().unwrap();
        let expected = o.specific_energy - crate::breakage::minimum_energy(o.particle_size, p);
        println!("drop weight 0.3 m/s, round particle: E = {:.1} J/kg, E_cum = {:.1} J/kg (E − E_min = {expected:.1}), P_run = {:.3}, t = {:.2e} s", o.specific_energy, o.e_cum, o.p_run, o.time);
        assert!(!o.broke && o.t_contact.is_some());
        let peak = o.e_cum + crate::breakage::minimum_energy(o.particle_size, p);
        assert!(peak > o.specific_energy && peak < 1.3 * o.specific_energy, "peak e_c {peak} vs E {}", o.specific_energy);
        assert!((o.p_run - breakage_probability(o.e_cum, o.particle_size, p)).abs() < 1e-15);
        let bad = DropWeightSettings { impact_speed: -1.0, ..DropWeightSettings::default() };
        assert!(drop_weight(&bad).unwrap_err().to_string().contains("impact_speed"));
    }
}
