//! The [`World`]: bodies, walls, materials, contact pairs and the settings of a simulation.
//! Stepping lives in `world_step.rs`, the force pass in `world_forces.rs`.
use super::body::{Bodies, BodyDesc, BodyId, NewBody};
use super::energy::EnergyBalance;
use super::periodic::Periodic;
use super::error::EngineError;
use super::rotation::angular_momentum;
use super::sleep::SleepSettings;
use super::time_step::{body_bound, TimeStep};
use super::timings::StepTimings;
use super::wall::Wall;
use super::accumulate::HalfSums;
use crate::contact::broad_phase::SweepAndPrune;
use crate::contact::history::{Contactee, PairGate, PairList, PairState};
use crate::contact::{ClipNarrowPhase, NarrowPhase, PairCache};
use crate::contact::plane_contact::NearVertices;
use crate::contact::pair_law::{particle_stiffness, DEFAULT_TANGENTIAL_RATIO};
use crate::contact::shape::ContactShape;
use crate::geometry::ConvexPolyhedron;
use crate::material::Material;
use crate::math::{Mat3, Rot3, Vec3};
use std::collections::HashMap;
use std::sync::Arc;

/// How a contact's loading work is shared between its two bodies (spec §4).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EnergyPartition {
    /// Body i receives K_j / (K_i + K_j) of it (springs in series; the default).
    #[default]
    Compliance,
    /// Each body receives all of it.
    Full,
}

/// One touching contact, as reported by [`World::contacts`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactInfo {
    /// Body a.
    pub a: BodyId,
    /// What a touches.
    pub b: Contactee,
    /// Point where the force acts (m).
    pub point: Vec3,
    /// Unit normal from a to b.
    pub normal: Vec3,
    /// Overlap δ (m).
    pub overlap: f64,
    /// Normal force magnitude (N); it pushes a along −normal and b along +normal.
    pub normal_force: f64,
    /// Tangential force on a (N); b receives its opposite.
    pub tangential_force: Vec3,
    /// Work done by the normal force while the overlap increased, since the contact opened (J).
    /// The tangential force's work is not part of it (it is sliding or tangential strain, not
    /// compressive loading).
    pub loading_work: f64,
}

/// A DEM world of rigid convex polyhedra and planar walls.
pub struct World {
    pub(super) gravity: Vec3,
    pub(super) materials: Vec<Material>,
    pub(super) bodies: Bodies,
    pub(super) index_of: HashMap<BodyId, usize>,
    pub(super) next_id: BodyId,
    pub(super) walls: Vec<Wall>,
    /// Body-body candidate pairs, sorted by (a id, b id).
    pub(super) pairs: PairList<PairCache>,
    /// `gates[k]` is the compact state of pair k that the force pass reads first.
    pub(super) gates: Vec<PairGate>,
    /// Body-wall candidate pairs, sorted by (body id, wall), with the vertices near the wall.
    pub(super) wall_pairs: PairList<NearVertices>,
    /// The second half's sums of the accumulation.
    pub(super) half_sums: HalfSums,
    pub(super) candidate_keys: Vec<(u64, usize, Contactee, usize)>,
    pub(super) index_pairs: Vec<(usize, usize)>,
    pub(super) inflated: Vec<f64>,
    pub(super) scratch: Vec<f64>,
    /// Per body, how far its points can move over the step being evaluated (m).
    pub(super) reach: Vec<f64>,
    pub(super) sweep: SweepAndPrune,
    /// Periodic lateral boundaries (`super::periodic`), if any.
    pub(super) periodic: Option<Periodic>,
    /// The broad phase's images of the bodies in a periodic world: centres, radii, body.
    pub(super) image_centres: Vec<Vec3>,
    pub(super) image_radii: Vec<f64>,
    pub(super) image_origin: Vec<usize>,
    pub(super) narrow: Box<dyn NarrowPhase>,
    pub(super) time_step: TimeStep,
    pub(super) dt: f64,
    pub(super) dt_bound: f64,
    pub(super) time: f64,
    pub(super) pairs_dirty: bool,
    pub(super) forces_valid: bool,
    /// Verlet margin as a fraction of each body's bounding radius.
    pub(super) margin_fraction: f64,
    pub(super) tangential_ratio: f64,
    pub(super) partition: EnergyPartition,
    /// Whether newborn bodies are charged with the loading work of the overlaps they are born
    /// into (see [`World::set_charge_newborns`]).
    pub(super) charge_newborns: bool,
    pub(super) damping: f64,
    /// Damping ratio ζ of the temporary contact damping, see [`World::set_contact_damping`].
    pub(super) contact_damping: f64,
    pub(super) sleep: SleepSettings,
    pub(super) dissipated_normal: f64,
    pub(super) dissipated_friction: f64,
    pub(super) dissipated_numerical: f64,
    /// See `EnergyBalance::restructured`.
    pub(super) restructured: f64,
    pub(super) pending_error: Option<EngineError>,
    pub(super) timings: StepTimings,
}

fn finite(name: &'static str, v: Vec3) -> Result<Vec3, EngineError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(EngineError::InvalidInput { name, value: format!("{v:?}"), allowed: "finite" })
    }
}

/// A proper rotation from principal axes given as matrix columns (flips one if det < 0).
fn principal_rotation(axes: Mat3) -> Rot3 {
    let axes = if axes.determinant() < 0.0 { Mat3::from_cols(axes.x_axis, axes.y_axis, -axes.z_axis) } else { axes };
    Rot3::from_mat3(&axes).normalize()
}

impl World {
    /// An empty world with gravity `gravity` (m/s²), automatic time step, sleeping on.
    pub fn new(gravity: Vec3) -> World {
        World {
            gravity,
            materials: Vec::new(),
            bodies: Bodies::default(),
            index_of: HashMap::new(),
            next_id: 0,
            walls: Vec::new(),
            pairs: PairList::default(),
            gates: Vec::new(),
            wall_pairs: PairList::default(),
            half_sums: HalfSums::default(),
            candidate_keys: Vec::new(),
            index_pairs: Vec::new(),
            inflated: Vec::new(),
            scratch: Vec::new(),
            reach: Vec::new(),
            sweep: SweepAndPrune::default(),
            periodic: None,
            image_centres: Vec::new(),
            image_radii: Vec::new(),
            image_origin: Vec::new(),
            narrow: Box::new(ClipNarrowPhase::default()),
            time_step: TimeStep::default(),
            dt: 0.0,
            dt_bound: f64::INFINITY,
            time: 0.0,
            pairs_dirty: true,
            forces_valid: false,
            margin_fraction: 0.1,
            tangential_ratio: DEFAULT_TANGENTIAL_RATIO,
            partition: EnergyPartition::default(),
            charge_newborns: false,
            damping: 0.0,
            contact_damping: 0.0,
            sleep: SleepSettings::default(),
            dissipated_normal: 0.0,
            dissipated_friction: 0.0,
            dissipated_numerical: 0.0,
            restructured: 0.0,
            pending_error: None,
            timings: StepTimings::default(),
        }
    }

    /// Add a material (validated); returns its index.
    pub fn add_material(&mut self, m: Material) -> Result<usize, EngineError> {
        m.validate().map_err(EngineError::InvalidMaterial)?;
        self.materials.push(m);
        self.structure_changed();
        Ok(self.materials.len() - 1)
    }

    /// The materials, by index.
    pub fn materials(&self) -> &[Material] {
        &self.materials
    }

    pub(super) fn check_material(&self, index: usize) -> Result<(), EngineError> {
        if index < self.materials.len() {
            Ok(())
        } else {
            Err(EngineError::UnknownMaterial { index, count: self.materials.len() })
        }
    }

    /// Prepare one body: recentre and rotate the shape to its principal frame.
    fn prepare(&self, b: BodyDesc, id: BodyId) -> Result<NewBody, EngineError> {
        self.check_material(b.material)?;
        let position = finite("body.position", b.position)?;
        let velocity = finite("body.velocity", b.velocity)?;
        let angular_velocity = finite("body.angular_velocity", b.angular_velocity)?;
        let q = b.orientation;
        if !(q.is_finite() && q.length() > 0.0) {
            return Err(EngineError::InvalidInput { name: "body.orientation", value: format!("{q:?}"), allowed: "a finite non-zero quaternion" });
        }
        let volume = b.shape.volume();
        if !(volume > 0.0 && volume.is_finite()) {
            return Err(EngineError::InvalidInput { name: "body.shape volume", value: volume.to_string(), allowed: "> 0" });
        }
        let material = &self.materials[b.material];
        let (moments, axes) = b.shape.principal_inertia();
        let principal = principal_rotation(axes);
        let to_body = principal.inverse();
        let shape = b.shape.transformed(to_body, -(to_body * b.shape.centroid()));
        let contact_shape = ContactShape::new(&shape).ok_or(EngineError::InvalidInput { name: "body.shape", value: "degenerate hull".into(), allowed: "a convex polyhedron with volume" })?;
        let orientation = (q.normalize() * principal).normalize();
        let inertia = moments * material.density;
        let size = shape.size();
        let (velocity, angular_velocity) = if b.fixed { (Vec3::ZERO, Vec3::ZERO) } else { (velocity, angular_velocity) };
        Ok(NewBody {
            id,
            position,
            orientation,
            velocity,
            angular_velocity,
            angular_momentum: angular_momentum(orientation, angular_velocity, inertia),
            mass: material.density * volume,
            inertia,
            size,
            stiffness: particle_stiffness(material, size),
            material: b.material,
            fixed: b.fixed,
            breakable: b.breakable,
            shape: Arc::new(shape),
            contact_shape: Arc::new(contact_shape),
        })
    }

    /// Add a body; returns its id.
    pub fn add_body(&mut self, b: BodyDesc) -> Result<BodyId, EngineError> {
        let new = self.prepare(b, self.next_id)?;
        self.next_id += 1;
        let id = new.id;
        self.index_of.insert(id, self.bodies.len());
        self.bodies.push(new);
        self.structure_changed();
        Ok(id)
    }

    /// Remove a body and its contacts.
    pub fn remove_body(&mut self, id: BodyId) -> Result<(), EngineError> {
        let i = self.index(id)?;
        self.bodies.remove(i);
        self.after_removal(&[id]);
        Ok(())
    }

    /// Replace body `id` by `parts` (breakage); the other bodies keep their contact history.
    /// All parts are validated before anything changes. Returns the new ids.
    ///
    /// The kinetic and potential energy the parts do not carry on (material removed as booked
    /// fines) is booked under `restructured`, so the energy total stays continuous.
    pub fn replace_body(&mut self, id: BodyId, parts: Vec<BodyDesc>) -> Result<Vec<BodyId>, EngineError> {
        let i = self.index(id)?;
        let prepared = parts.into_iter().enumerate().map(|(k, p)| self.prepare(p, self.next_id + k as u64)).collect::<Result<Vec<_>, _>>()?;
        let b = &self.bodies;
        let mechanical = |m: f64, x: Vec3, v: Vec3, w: Vec3, l: Vec3| 0.5 * m * v.length_squared() + 0.5 * w.dot(l) - m * self.gravity.dot(x);
        if !b.fixed[i] {
            let before = mechanical(b.masses[i], b.positions[i], b.velocities[i], b.angular_velocities[i], b.angular_momenta[i]);
            let after: f64 = prepared.iter().filter(|p| !p.fixed).map(|p| mechanical(p.mass, p.position, p.velocity, p.angular_velocity, p.angular_momentum)).sum();
            self.restructured += before - after;
        }
        self.bodies.remove(i);
        self.next_id += prepared.len() as u64;
        let ids = prepared.iter().map(|p| p.id).collect();
        for p in prepared {
            self.bodies.push(p);
        }
        self.after_removal(&[id]);
        Ok(ids)
    }

    fn after_removal(&mut self, removed: &[BodyId]) {
        let gone = |p: &PairState| removed.contains(&p.a) || matches!(p.b, Contactee::Body(b) if removed.contains(&b));
        self.restructured += self.all_pairs().filter(|p| gone(p)).map(|p| p.elastic).sum::<f64>();
        self.store_gates();
        self.index_of = self.bodies.ids.iter().enumerate().map(|(i, &id)| (id, i)).collect();
        let index_of = &self.index_of;
        let keep = |p: &mut PairState| -> bool {
            let Some(&ia) = index_of.get(&p.a) else { return false };
            p.ia = ia;
            if let Contactee::Body(b) = p.b {
                if removed.contains(&b) {
                    return false;
                }
                p.ib = index_of[&b];
            }
            true
        };
        self.pairs.retain(keep);
        self.wall_pairs.retain(keep);
        self.structure_changed();
    }

    /// Something structural changed: pairs, forces and the time-step bound are refreshed.
    fn structure_changed(&mut self) {
        self.half_sums.forget();
        self.pairs_dirty = true;
        self.forces_valid = false;
        self.update_bound();
        self.check_periods();
    }

    /// A period too short for the bodies (`Periodic::check`) is the next step's error.
    fn check_periods(&mut self) {
        let Some(periodic) = self.periodic else { return };
        let reach = (1.0 + self.margin_fraction) * super::periodic::largest_pair_reach(&self.bodies.radii);
        if let Some(problem) = periodic.check(reach) {
            self.pending_error = Some(EngineError::InvalidInput { name: "periodic length", value: problem, allowed: "above twice the largest pair reach, so that no body touches two images of another" });
        }
    }

    /// Recompute the stability bound (see `time_step`) and the automatic dt.
    pub(super) fn update_bound(&mut self) {
        let b = &self.bodies;
        let restitution = self.materials.iter().map(|m| m.restitution).fold(1.0, f64::min);
        let max_kp = b.stiffnesses.iter().copied().fold(0.0, f64::max);
        let max_wall = self.walls.iter().map(|w| particle_stiffness(&self.materials[w.material], 1.0)).fold(0.0, f64::max);
        self.dt_bound = (0..b.len())
            .filter(|&i| !b.fixed[i])
            .map(|i| body_bound(b.masses[i], b.stiffnesses[i], max_kp.max(max_wall * b.sizes[i]), restitution))
            .fold(f64::INFINITY, f64::min);
        match self.time_step.resolve(self.dt_bound) {
            Ok(dt) if dt.is_finite() => self.dt = dt,
            Ok(_) => self.dt = 0.0,
            Err(_) => {}
        }
    }

    /// Periodic lateral boundaries with periods `lengths` = [L_x, L_y] (m; 0 on an axis that
    /// is not periodic), or none (see `super::periodic`). A period must be finite and 0 or
    /// positive; one too short for the bodies (not above twice a pair's reach) is reported by
    /// the next step.
    pub fn set_periodic(&mut self, lengths: Option<[f64; 2]>) -> Result<(), EngineError> {
        if let Some(l) = lengths {
            if let Some(&bad) = l.iter().find(|x| !x.is_finite() || **x < 0.0) {
                return Err(EngineError::InvalidInput { name: "periodic length", value: bad.to_string(), allowed: "0 (not periodic) or a positive length in m" });
            }
        }
        self.periodic = lengths.filter(|l| l.iter().any(|&x| x > 0.0)).map(|lengths| Periodic { lengths });
        self.structure_changed();
        Ok(())
    }

    /// The periodic lateral boundaries, if any.
    pub fn periodic(&self) -> Option<Periodic> {
        self.periodic
    }

    /// Add a wall: the plane through `point` with normal `normal` (pointing into the free
    /// space; normalised here), of material `material`. Returns its index. An invalid plane is
    /// not added and its error is returned by the next step (use [`World::try_add_plane`] to get
    /// it at once).
    pub fn add_plane(&mut self, point: Vec3, normal: Vec3, material: usize) -> usize {
        match self.try_add_plane(point, normal, material) {
            Ok(i) => i,
            Err(e) => {
                self.pending_error.get_or_insert(e);
                usize::MAX
            }
        }
    }

    /// [`World::add_plane`] returning the error instead of deferring it.
    pub fn try_add_plane(&mut self, point: Vec3, normal: Vec3, material: usize) -> Result<usize, EngineError> {
        self.check_material(material)?;
        let point = finite("plane.point", point)?;
        let n = finite("plane.normal", normal)?.normalize_or_zero();
        if n == Vec3::ZERO {
            return Err(EngineError::InvalidInput { name: "plane.normal", value: format!("{normal:?}"), allowed: "a non-zero vector" });
        }
        self.walls.push(Wall { point, normal: n, material });
        self.structure_changed();
        Ok(self.walls.len() - 1)
    }

    /// An open box: floor z = 0 and side walls at x = ±length/2, y = ±width/2 (infinite planes,
    /// so nothing leaves through the sides whatever its height; `height` is checked > 0 and
    /// otherwise only documents the container). Errors are deferred like [`World::add_plane`].
    pub fn add_box(&mut self, length: f64, width: f64, height: f64, material: usize) {
        for (name, value) in [("box.length", length), ("box.width", width), ("box.height", height)] {
            if !(value > 0.0 && value.is_finite()) {
                self.pending_error.get_or_insert(EngineError::InvalidInput { name, value: value.to_string(), allowed: "> 0 and finite" });
                return;
            }
        }
        let (hl, hw) = (0.5 * length, 0.5 * width);
        self.add_plane(Vec3::ZERO, Vec3::Z, material);
        self.add_plane(Vec3::new(-hl, 0.0, 0.0), Vec3::X, material);
        self.add_plane(Vec3::new(hl, 0.0, 0.0), -Vec3::X, material);
        self.add_plane(Vec3::new(0.0, -hw, 0.0), Vec3::Y, material);
        self.add_plane(Vec3::new(0.0, hw, 0.0), -Vec3::Y, material);
    }

    /// The walls, by index.
    pub fn walls(&self) -> &[Wall] {
        &self.walls
    }

    /// Choose the time step; a fixed dt above the current stability bound is refused.
    pub fn set_time_step(&mut self, ts: TimeStep) -> Result<(), EngineError> {
        ts.validate()?;
        ts.resolve(self.dt_bound)?;
        self.time_step = ts;
        self.update_bound();
        Ok(())
    }

    /// Current time step (s). With `Auto` it is 0 until a moving body exists.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The stability bound sqrt(m_min / K_max) (s); infinite without moving bodies.
    pub fn dt_bound(&self) -> f64 {
        self.dt_bound
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Gravity (m/s²).
    pub fn gravity(&self) -> Vec3 {
        self.gravity
    }

    fn index(&self, id: BodyId) -> Result<usize, EngineError> {
        self.index_of.get(&id).copied().ok_or(EngineError::UnknownBody(id))
    }

    /// Ids in index order.
    pub fn body_ids(&self) -> &[BodyId] {
        &self.bodies.ids
    }

    /// Index of body `id` in the SoA views.
    pub fn body_index(&self, id: BodyId) -> Option<usize> {
        self.index_of.get(&id).copied()
    }

    /// Number of bodies.
    pub fn body_count(&self) -> usize {
        self.bodies.len()
    }

    /// Centroid positions (m), index order.
    pub fn positions(&self) -> &[Vec3] {
        &self.bodies.positions
    }

    /// Orientations (body frame = principal axes, see [`World::shape`]), index order.
    pub fn orientations(&self) -> &[Rot3] {
        &self.bodies.orientations
    }

    /// Velocities (m/s), index order.
    pub fn velocities(&self) -> &[Vec3] {
        &self.bodies.velocities
    }

    /// Angular velocities, world frame (rad/s), index order.
    pub fn angular_velocities(&self) -> &[Vec3] {
        &self.bodies.angular_velocities
    }

    /// Masses (kg), index order.
    pub fn masses(&self) -> &[f64] {
        &self.bodies.masses
    }

    /// Principal moments of inertia (kg m²), index order.
    pub fn principal_inertias(&self) -> &[Vec3] {
        &self.bodies.inertias
    }

    /// Sizes (volume-equivalent diameters, m), index order.
    pub fn sizes(&self) -> &[f64] {
        &self.bodies.sizes
    }

    /// Material indices, index order.
    pub fn body_materials(&self) -> &[usize] {
        &self.bodies.materials
    }

    /// Fixed flags, index order.
    pub fn fixed_flags(&self) -> &[bool] {
        &self.bodies.fixed
    }

    /// Breakable flags, index order.
    pub fn breakable_flags(&self) -> &[bool] {
        &self.bodies.breakable
    }

    /// Sleep flags, index order.
    pub fn asleep_flags(&self) -> &[bool] {
        &self.bodies.asleep
    }

    /// Loading energy of every body (J), index order (see [`World::body_loading_energy`]).
    pub fn loading_energies(&self) -> &[f64] {
        &self.bodies.loading_energies
    }

    /// Total contact force on each body at the last evaluation (N), index order.
    pub fn contact_forces(&self) -> &[Vec3] {
        &self.bodies.forces
    }

    /// Shape of body `id` in its body frame (centroid at the origin, principal axes).
    pub fn shape(&self, id: BodyId) -> Option<&ConvexPolyhedron> {
        self.body_index(id).map(|i| &*self.bodies.shapes[i])
    }

    /// Shape of body `id` in the world frame.
    pub fn world_shape(&self, id: BodyId) -> Option<ConvexPolyhedron> {
        self.body_index(id).map(|i| self.bodies.shapes[i].transformed(self.bodies.orientations[i], self.bodies.positions[i]))
    }

    /// Set the velocity of body `id` (wakes it).
    pub fn set_velocity(&mut self, id: BodyId, v: Vec3) -> Result<(), EngineError> {
        let i = self.index(id)?;
        self.bodies.velocities[i] = finite("velocity", v)?;
        self.wake(i);
        Ok(())
    }

    /// Set the world angular velocity of body `id` (wakes it).
    pub fn set_angular_velocity(&mut self, id: BodyId, w: Vec3) -> Result<(), EngineError> {
        let i = self.index(id)?;
        let w = finite("angular_velocity", w)?;
        let b = &mut self.bodies;
        b.angular_velocities[i] = w;
        b.angular_momenta[i] = angular_momentum(b.orientations[i], w, b.inertias[i]);
        self.wake(i);
        Ok(())
    }

    /// Fix or free body `id`; a fixed body stops.
    pub fn set_fixed(&mut self, id: BodyId, fixed: bool) -> Result<(), EngineError> {
        self.set_fixed_many(&[id], fixed)
    }

    /// [`World::set_fixed`] for every body of `ids`, with one structural update for all (the
    /// time-step bound is a pass over the bodies: once per call, not once per body).
    pub fn set_fixed_many(&mut self, ids: &[BodyId], fixed: bool) -> Result<(), EngineError> {
        for &id in ids {
            let i = self.index(id)?;
            self.bodies.fixed[i] = fixed;
            if fixed {
                self.stop(i);
            }
        }
        self.structure_changed();
        Ok(())
    }

    /// Put body `id` to sleep (it stops) or wake it.
    pub fn set_asleep(&mut self, id: BodyId, asleep: bool) -> Result<(), EngineError> {
        let i = self.index(id)?;
        if asleep {
            self.stop(i);
            self.bodies.fall_asleep(i, None);
        } else {
            self.wake(i);
        }
        Ok(())
    }

    /// Set whether body `id` may break.
    pub fn set_breakable(&mut self, id: BodyId, breakable: bool) -> Result<(), EngineError> {
        let i = self.index(id)?;
        self.bodies.breakable[i] = breakable;
        Ok(())
    }

    pub(super) fn wake(&mut self, i: usize) {
        self.bodies.wake(i);
    }

    /// Zero the velocities of body i, booking its kinetic energy as numerical dissipation.
    pub(super) fn stop(&mut self, i: usize) {
        let b = &mut self.bodies;
        if !b.fixed[i] || b.velocities[i] != Vec3::ZERO {
            self.dissipated_numerical += 0.5 * b.masses[i] * b.velocities[i].length_squared() + 0.5 * b.angular_velocities[i].dot(b.angular_momenta[i]);
        }
        b.velocities[i] = Vec3::ZERO;
        b.angular_velocities[i] = Vec3::ZERO;
        b.angular_momenta[i] = Vec3::ZERO;
    }

    /// Sleep settings.
    pub fn set_sleep(&mut self, s: SleepSettings) {
        self.sleep = s;
        // Every sleeper is judged again by the new settings at the next step.
        self.half_sums.forget();
        if !s.enabled {
            self.bodies.asleep.iter_mut().for_each(|a| *a = false);
        }
    }

    /// Current sleep settings.
    pub fn sleep_settings(&self) -> SleepSettings {
        self.sleep
    }

    /// How loading work is shared between the two bodies of a contact.
    pub fn set_energy_partition(&mut self, p: EnergyPartition) {
        self.partition = p;
    }

    /// Whether a newborn body's contacts that it is born overlapping start with the loading work
    /// ½ K_nl δ² of that overlap (the work along the loading line to δ), instead of none; the
    /// overlap is adopted either way (no hysteresis booked, its spring energy under
    /// `restructured`). Off by default (`breakage::NewbornLoading`).
    pub fn set_charge_newborns(&mut self, charge: bool) {
        self.charge_newborns = charge;
    }

    /// Temporary mass-proportional damping c (1/s) for deposition only: each step multiplies
    /// v and L by exp(−c dt); the kinetic energy removed is booked as numerical dissipation.
    /// 0 switches it off. Negative or non-finite values are ignored (it stays as it was).
    pub fn set_numerical_damping(&mut self, c: f64) {
        if c >= 0.0 && c.is_finite() {
            self.damping = c;
        }
    }

    /// Temporary viscous contact damping for deposition only, as the damping ratio ζ in [0, 1]
    /// of each contact's spring (Cundall & Strack 1979): a force −η (v_rel·n) n at the contact
    /// point, η = 2 ζ √(m* K_nl), m* = m_a m_b/(m_a + m_b) (m_a against a wall), limited so that
    /// the contact never pulls. Normal only, so sliding and rolling are left to friction (a
    /// tangential dashpot would hold a sliding rock to a slow creep that passes for rest).
    /// Unlike mass-proportional damping it damps the contact
    /// vibrations (a damping ratio c/(2ω) of under 1 % at ω = √(K/m) for c = 10/s) and leaves
    /// free fall alone; a linear spring with it rebounds with ε = exp(−β t_end), β = ζ ω₀,
    /// ω = ω₀ √(1 − ζ²), ω t_end = π − atan(2βω/(ω² − β²)) (the contact ends when the force
    /// reaches zero; Schwager & Pöschel 2007). The
    /// energy it removes is booked as numerical dissipation. 0 switches it off; values outside
    /// [0, 1] are ignored.
    pub fn set_contact_damping(&mut self, zeta: f64) {
        if (0.0..=1.0).contains(&zeta) {
            self.contact_damping = zeta;
        }
    }

    /// The mass-proportional damping rate c (1/s) and the contact damping ratio ζ now.
    pub fn damping(&self) -> (f64, f64) {
        (self.damping, self.contact_damping)
    }

    /// Tangential-to-normal stiffness ratio r_K (default 0.5).
    pub fn set_tangential_ratio(&mut self, r: f64) -> Result<(), EngineError> {
        if !(r > 0.0 && r.is_finite()) {
            return Err(EngineError::InvalidInput { name: "tangential_ratio", value: r.to_string(), allowed: "> 0" });
        }
        self.tangential_ratio = r;
        Ok(())
    }

    /// Replace the narrow phase.
    pub fn set_narrow_phase(&mut self, n: Box<dyn NarrowPhase>) {
        self.narrow = n;
        self.forces_valid = false;
    }

    /// Time spent per phase since the last [`World::reset_timings`].
    pub fn timings(&self) -> StepTimings {
        self.timings
    }

    /// Number of candidate pairs (body-body + body-wall) in the broad-phase list.
    pub fn candidate_pair_count(&self) -> usize {
        self.pairs.len() + self.wall_pairs.len()
    }

    /// Zero the timings.
    pub fn reset_timings(&mut self) {
        self.timings = StepTimings::default();
    }

    /// The energy balance now.
    pub fn energy(&self) -> EnergyBalance {
        let b = &self.bodies;
        let mut e = EnergyBalance { dissipated_normal: self.dissipated_normal, dissipated_friction: self.dissipated_friction, dissipated_numerical: self.dissipated_numerical, restructured: self.restructured, ..Default::default() };
        for i in (0..b.len()).filter(|&i| !b.fixed[i]) {
            e.kinetic_translational += 0.5 * b.masses[i] * b.velocities[i].length_squared();
            e.kinetic_rotational += 0.5 * b.angular_velocities[i].dot(b.angular_momenta[i]);
            e.potential -= b.masses[i] * self.gravity.dot(b.positions[i]);
        }
        e.elastic = self.all_pairs().map(|p| p.elastic).sum();
        e
    }

    /// Every candidate pair's state: the body pairs, then the wall pairs.
    fn all_pairs(&self) -> impl Iterator<Item = &PairState> {
        self.pairs.states.iter().chain(&self.wall_pairs.states)
    }

    /// Whether any of the bodies `ids` touches a body or a wall now: read from the body pairs'
    /// gates when they are current (a few bytes a pair, not the pair states: on a bed of 67 000
    /// contacts 4 ms a call otherwise).
    pub fn touching(&self, ids: &[BodyId]) -> bool {
        let of = |i: usize| ids.contains(&self.bodies.ids[i]);
        let bodies = if self.gates.len() == self.pairs.len() {
            self.gates.iter().any(|g| g.touching && (of(g.ia as usize) || of(g.ib as usize)))
        } else {
            self.pairs.states.iter().any(|p| p.geometry.is_some() && (of(p.ia) || of(p.ib)))
        };
        bodies || self.wall_pairs.states.iter().any(|p| p.geometry.is_some() && of(p.ia))
    }

    /// Every touching contact.
    pub fn contacts(&self) -> Vec<ContactInfo> {
        self.all_pairs()
            .filter_map(|p| {
                let g = p.geometry?;
                Some(ContactInfo { a: p.a, b: p.b, point: g.point, normal: g.normal, overlap: g.overlap, normal_force: p.normal_force, tangential_force: p.spring, loading_work: p.loading_work })
            })
            .collect()
    }

    /// Σ over the current contacts of body `id` of its share of their loading work (J); 0 for
    /// an unknown id.
    pub fn body_loading_energy(&self, id: BodyId) -> f64 {
        self.body_index(id).map_or(0.0, |i| self.bodies.loading_energies[i])
    }

    /// The contact point delivering the most loading work to body `id`, and that work (J).
    pub fn body_peak_contact(&self, id: BodyId) -> Option<(Vec3, f64)> {
        self.body_index(id).and_then(|i| self.bodies.peak_contacts[i])
    }
}
