//! Python bindings of the core's `Simulation` (the `World` of rigid polyhedra and walls).
//! Numpy in and out; the GIL is released while the engine steps.
use crate::material::PyMaterial;
use crate::arrays::{rows, value_error};
use crate::geometry::{vec3_rows, PyConvexPolyhedron};
use numpy::{PyArray1, PyArray2, PyReadonlyArray2, ToPyArray};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rockfrag_core::contact::ClipNarrowPhase;
use rockfrag_core::dynamics::{BodyDesc, Contactee, SavedContact, SavedContactee, SleepSettings, TimeStep, WakeBy, World};
use rockfrag_core::geometry::ConvexPolyhedron;
use rockfrag_core::material::Material;
use rockfrag_core::math::{Rot3, Vec3};
use rockfrag_core::simulation::Simulation;

/// Unit quaternion from (w, x, y, z); ValueError if it is not finite or (near) zero.
pub fn quaternion(q: [f64; 4], what: &str) -> PyResult<Rot3> {
    let quat = Rot3::from_xyzw(q[1], q[2], q[3], q[0]);
    let norm = quat.length();
    if !norm.is_finite() || norm < 1e-12 {
        return Err(PyValueError::new_err(format!("{what} = {q:?} is not allowed: must be a non-zero quaternion (w, x, y, z)")));
    }
    Ok(quat / norm)
}

fn vec3(v: [f64; 3]) -> Vec3 {
    Vec3::new(v[0], v[1], v[2])
}

/// A DEM simulation of rigid convex polyhedra and planar walls (the Rust `Simulation`).
#[pyclass(name = "Simulation", module = "rockfrag._core")]
pub struct PySimulation {
    sim: Simulation,
    /// Materials added so far; index = the engine's material id.
    materials: Vec<Material>,
}

impl PySimulation {
    /// The engine's id of `material`, adding it on first use.
    fn material_id(&mut self, material: &PyMaterial) -> PyResult<usize> {
        if let Some(i) = self.materials.iter().position(|m| *m == material.inner) {
            return Ok(i);
        }
        let id = self.sim.world.add_material(material.inner.clone()).map_err(value_error)?;
        self.materials.push(material.inner.clone());
        debug_assert_eq!(id + 1, self.materials.len());
        Ok(id)
    }
}

#[pymethods]
impl PySimulation {
    #[new]
    #[pyo3(signature = (gravity = [0.0, 0.0, -9.81], dt = None, time_step_safety = None, contact_energy = "depth"))]
    fn new(gravity: [f64; 3], dt: Option<f64>, time_step_safety: Option<f64>, contact_energy: &str) -> PyResult<Self> {
        let mut sim = Simulation::new(World::new(vec3(gravity)));
        sim.world.set_narrow_phase(Box::new(ClipNarrowPhase { energy: crate::scenario::contact_energy(contact_energy)? }));
        let step = match (dt, time_step_safety) {
            (Some(_), Some(_)) => return Err(PyValueError::new_err("give dt or time_step_safety, not both")),
            (Some(dt), None) => Some(TimeStep::Fixed(dt)),
            (None, Some(safety)) => Some(TimeStep::Auto { safety }),
            (None, None) => None,
        };
        if let Some(step) = step {
            sim.world.set_time_step(step).map_err(value_error)?;
        }
        Ok(PySimulation { sim, materials: Vec::new() })
    }

    /// Add a rigid body; `shape` is a ConvexPolyhedron or an (n, 3) array of points (their
    /// convex hull), in any frame: the engine puts the centroid at `position`. Returns its id.
    #[pyo3(signature = (shape, material, position, orientation = [1.0, 0.0, 0.0, 0.0], velocity = [0.0; 3], angular_velocity = [0.0; 3], fixed = false, breakable = false))]
    #[allow(clippy::too_many_arguments)]
    fn add_body(
        &mut self,
        shape: &Bound<'_, PyAny>,
        material: &PyMaterial,
        position: [f64; 3],
        orientation: [f64; 4],
        velocity: [f64; 3],
        angular_velocity: [f64; 3],
        fixed: bool,
        breakable: bool,
    ) -> PyResult<u64> {
        let shape = match shape.cast::<PyConvexPolyhedron>() {
            Ok(poly) => poly.get().inner.clone(),
            Err(_) => {
                let points: PyReadonlyArray2<'_, f64> = shape.extract().map_err(|_| {
                    PyValueError::new_err("shape must be a ConvexPolyhedron or an (n, 3) array of points")
                })?;
                ConvexPolyhedron::from_points(&vec3_rows("shape", &points)?).map_err(value_error)?
            }
        };
        let material = self.material_id(material)?;
        let desc = BodyDesc {
            shape,
            material,
            position: vec3(position),
            orientation: quaternion(orientation, "orientation")?,
            velocity: vec3(velocity),
            angular_velocity: vec3(angular_velocity),
            fixed,
            breakable,
        };
        self.sim.world.add_body(desc).map_err(value_error)
    }

    /// Put the bodies `ids` to sleep at rest with the forces of their present contacts
    /// (`World::start_asleep`): a settled bed then costs nothing until an impact wakes it.
    fn start_asleep(&mut self, ids: Vec<u64>) -> PyResult<()> {
        self.sim.world.start_asleep(&ids).map_err(value_error)
    }

    /// Put back a bed's contact history (`World::restore_contact_history`): `pairs` (M, 2) int64
    /// of positions in `ids` (a wall as −1 − its index counted from `first_wall`), `springs`
    /// (M, 3) the tangential spring force on the first (N). Returns how many were restored.
    fn restore_contact_history(&mut self, py: Python<'_>, ids: Vec<u64>, first_wall: usize, pairs: PyReadonlyArray2<'_, i64>, springs: PyReadonlyArray2<'_, f64>) -> PyResult<usize> {
        let (pairs, springs) = (pairs.as_array(), vec3_rows("springs", &springs)?);
        if pairs.ncols() != 2 || pairs.nrows() != springs.len() {
            return Err(PyValueError::new_err(format!("contact history: pairs {:?} and springs ({}, 3) do not fit together: must be (M, 2) and (M, 3)", pairs.shape(), springs.len())));
        }
        let saved = pairs
            .rows()
            .into_iter()
            .zip(springs)
            .map(|(p, spring)| {
                let a = usize::try_from(p[0]).map_err(|_| PyValueError::new_err(format!("contact history: body position {} is not allowed: must be >= 0", p[0])))?;
                let b = if p[1] >= 0 { SavedContactee::Body(p[1] as usize) } else { SavedContactee::Wall((-1 - p[1]) as usize) };
                Ok(SavedContact { a, b, spring })
            })
            .collect::<PyResult<Vec<_>>>()?;
        let world = &mut self.sim.world;
        py.detach(|| world.restore_contact_history(&ids, first_wall, &saved)).map_err(value_error)
    }

    /// Add the rigid plane through `point` with outward (into the domain) `normal`; returns its index.
    fn add_plane(&mut self, point: [f64; 3], normal: [f64; 3], material: &PyMaterial) -> PyResult<usize> {
        let material = self.material_id(material)?;
        Ok(self.sim.world.add_plane(vec3(point), vec3(normal), material))
    }

    /// Add a box of five walls: floor z = 0, sides at x = ±length/2, y = ±width/2.
    fn add_box(&mut self, length: f64, width: f64, height: f64, material: &PyMaterial) -> PyResult<()> {
        let material = self.material_id(material)?;
        self.sim.world.add_box(length, width, height, material);
        Ok(())
    }

    /// Periodic lateral boundaries of periods `lengths` = [L_x, L_y] (m, 0: that axis not
    /// periodic), or None for none (`rockfrag_core::dynamics::periodic`).
    #[pyo3(signature = (lengths))]
    fn set_periodic(&mut self, lengths: Option<[f64; 2]>) -> PyResult<()> {
        self.sim.world.set_periodic(lengths).map_err(value_error)
    }

    /// The periods [L_x, L_y] of the periodic lateral boundaries, or None.
    #[getter]
    fn periodic(&self) -> Option<[f64; 2]> {
        self.sim.world.periodic().map(|p| p.lengths)
    }

    /// Take `n` steps (the GIL is released meanwhile). An engine failure (e.g. instability)
    /// raises ValueError; the state before the failing step is kept.
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<()> {
        let sim = &mut self.sim;
        py.detach(|| sim.step(n as usize)).map_err(value_error)
    }

    /// Number of walls added so far (the next wall's index).
    #[getter]
    fn wall_count(&self) -> usize {
        self.sim.world.walls().len()
    }

    /// Whether slow bodies are put to sleep (the engine's default: on).
    #[getter]
    fn get_sleep(&self) -> bool {
        self.sim.world.sleep_settings().enabled
    }

    #[setter]
    fn set_sleep(&mut self, enabled: bool) {
        let settings = self.sim.world.sleep_settings();
        self.sim.world.set_sleep(SleepSettings { enabled, ..settings });
    }

    /// The sleep settings (`SleepSettings`): enabled, speed (m/s), duration (s), wake_speed
    /// (m/s), unbalanced_wake (fraction of the weight), wake_by ("force" or "impulse").
    fn sleep_settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.sim.world.sleep_settings();
        let d = PyDict::new(py);
        d.set_item("enabled", s.enabled)?;
        d.set_item("speed", s.speed)?;
        d.set_item("duration", s.duration)?;
        d.set_item("wake_speed", s.wake_speed)?;
        d.set_item("unbalanced_wake", s.unbalanced_wake)?;
        d.set_item("wake_by", match s.wake_by { WakeBy::Force => "force", WakeBy::Impulse => "impulse" })?;
        Ok(d)
    }

    /// Change the sleep settings given (the others are kept); ValueError names a bad one.
    #[pyo3(signature = (speed=None, duration=None, wake_speed=None, wake_by=None))]
    fn configure_sleep(&mut self, speed: Option<f64>, duration: Option<f64>, wake_speed: Option<f64>, wake_by: Option<&str>) -> PyResult<()> {
        let mut s = self.sim.world.sleep_settings();
        for (name, value, target) in [("speed", speed, &mut s.speed), ("duration", duration, &mut s.duration), ("wake_speed", wake_speed, &mut s.wake_speed)] {
            if let Some(v) = value {
                if !(v.is_finite() && v > 0.0) {
                    return Err(PyValueError::new_err(format!("sleep {name} = {v}: allowed a positive number")));
                }
                *target = v;
            }
        }
        if let Some(w) = wake_by {
            s.wake_by = match w {
                "force" => WakeBy::Force,
                "impulse" => WakeBy::Impulse,
                other => return Err(PyValueError::new_err(format!("sleep wake_by = {other:?}: allowed \"force\" or \"impulse\""))),
            };
        }
        self.sim.world.set_sleep(s);
        Ok(())
    }

    /// Whether any of the bodies `ids` touches a body or a wall now (without building the
    /// contact list).
    fn touching(&self, ids: Vec<u64>) -> bool {
        self.sim.world.touching(&ids)
    }

    /// Temporary mass-proportional damping rate c (1/s, >= 0), for deposition only.
    #[getter]
    fn get_numerical_damping(&self) -> f64 {
        self.sim.world.damping().0
    }

    #[setter]
    fn set_numerical_damping(&mut self, c: f64) -> PyResult<()> {
        if !(c >= 0.0 && c.is_finite()) {
            return Err(PyValueError::new_err(format!("numerical_damping = {c} is not allowed: must be >= 0 (1/s)")));
        }
        self.sim.world.set_numerical_damping(c);
        Ok(())
    }

    /// Temporary viscous contact damping ratio ζ in [0, 1], for deposition only.
    #[getter]
    fn get_contact_damping(&self) -> f64 {
        self.sim.world.damping().1
    }

    #[setter]
    fn set_contact_damping(&mut self, zeta: f64) -> PyResult<()> {
        if !(0.0..=1.0).contains(&zeta) {
            return Err(PyValueError::new_err(format!("contact_damping = {zeta} is not allowed: must be in [0, 1]")));
        }
        self.sim.world.set_contact_damping(zeta);
        Ok(())
    }

    /// Give every body and wall of material `old` the material `new` (the engine's
    /// `set_material`: stiffness, time step and forces follow; the change of stored spring
    /// energy is booked as `restructured`).
    fn replace_material(&mut self, old: &PyMaterial, new: &PyMaterial) -> PyResult<()> {
        let Some(i) = self.materials.iter().position(|m| *m == old.inner) else {
            return Err(PyValueError::new_err("replace_material: the old material is not used in this simulation"));
        };
        self.sim.world.set_material(i, new.inner.clone()).map_err(value_error)?;
        self.materials[i] = new.inner.clone();
        Ok(())
    }

    #[getter]
    fn time(&self) -> f64 {
        self.sim.world.time()
    }

    #[getter]
    fn dt(&self) -> f64 {
        self.sim.world.dt()
    }

    #[getter]
    fn body_ids<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        self.sim.world.body_ids().to_pyarray(py)
    }

    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self.sim.world.positions().iter().map(|v| v.to_array()))
    }

    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self.sim.world.velocities().iter().map(|v| v.to_array()))
    }

    #[getter]
    fn angular_velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self.sim.world.angular_velocities().iter().map(|v| v.to_array()))
    }

    /// Body-to-world unit quaternions, (N, 4) as (w, x, y, z).
    #[getter]
    fn orientations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self.sim.world.orientations().iter().map(|q| [q.w, q.x, q.y, q.z]))
    }

    #[getter]
    fn masses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.sim.world.masses().to_pyarray(py)
    }

    #[getter]
    fn sizes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.sim.world.sizes().to_pyarray(py)
    }

    /// Whether each body is asleep (not integrated until an impact wakes it).
    #[getter]
    fn asleep<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        self.sim.world.asleep_flags().to_pyarray(py)
    }

    /// The energy balance (J): kinetic_translational, kinetic_rotational, potential, elastic,
    /// dissipated_normal, dissipated_friction, total.
    fn energy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let e = self.sim.world.energy();
        let d = PyDict::new(py);
        d.set_item("kinetic_translational", e.kinetic_translational)?;
        d.set_item("kinetic_rotational", e.kinetic_rotational)?;
        d.set_item("potential", e.potential)?;
        d.set_item("elastic", e.elastic)?;
        d.set_item("dissipated_normal", e.dissipated_normal)?;
        d.set_item("dissipated_friction", e.dissipated_friction)?;
        d.set_item("dissipated_numerical", e.dissipated_numerical)?;
        d.set_item("restructured", e.restructured)?;
        d.set_item("total", e.total())?;
        Ok(d)
    }

    /// Current contacts as arrays: `pairs` (M, 2) int64 body ids (b = -1 for a wall), `walls`
    /// (M,) wall index or -1, `points`, `normals` (M, 3), `overlaps` (M,), `normal_forces` (M,)
    /// (N, ≥ 0), `tangential_forces` (M, 3), `forces` (M, 3) total force on body a.
    fn contacts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let contacts = self.sim.world.contacts();
        let mut pairs = Vec::with_capacity(contacts.len());
        let mut walls = Vec::with_capacity(contacts.len());
        for c in &contacts {
            let (b, wall) = match c.b {
                Contactee::Body(id) => (id as i64, -1i64),
                Contactee::Wall(w) => (-1, w as i64),
            };
            pairs.push([c.a as i64, b]);
            walls.push(wall);
        }
        let d = PyDict::new(py);
        d.set_item("pairs", rows(py, pairs))?;
        d.set_item("walls", walls.to_pyarray(py))?;
        d.set_item("points", rows(py, contacts.iter().map(|c| c.point.to_array())))?;
        d.set_item("normals", rows(py, contacts.iter().map(|c| c.normal.to_array())))?;
        d.set_item("overlaps", contacts.iter().map(|c| c.overlap).collect::<Vec<_>>().to_pyarray(py))?;
        d.set_item("normal_forces", contacts.iter().map(|c| c.normal_force).collect::<Vec<_>>().to_pyarray(py))?;
        d.set_item("tangential_forces", rows(py, contacts.iter().map(|c| c.tangential_force.to_array())))?;
        d.set_item(
            "forces",
            rows(py, contacts.iter().map(|c| (c.tangential_force - c.normal * c.normal_force).to_array())),
        )?;
        d.set_item("loading_work", contacts.iter().map(|c| c.loading_work).collect::<Vec<_>>().to_pyarray(py))?;
        Ok(d)
    }

    /// Every body's shape in the world frame: (vertices (n_i, 3) list, faces list of index lists).
    fn world_shapes<'py>(&self, py: Python<'py>) -> PyResult<(Vec<Bound<'py, PyArray2<f64>>>, Vec<Vec<Vec<u32>>>)> {
        let world = &self.sim.world;
        let mut vertices = Vec::new();
        let mut faces = Vec::new();
        for &id in world.body_ids() {
            let shape = world.world_shape(id).expect("a listed body id exists");
            vertices.push(rows(py, shape.vertices().iter().map(|v| v.to_array())));
            faces.push(shape.faces().to_vec());
        }
        Ok((vertices, faces))
    }

    /// Wall-clock seconds spent so far per phase of the step (broad_phase, narrow_phase, laws,
    /// integration) and the number of steps they cover.
    fn timings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = self.sim.world.timings();
        let d = PyDict::new(py);
        d.set_item("steps", t.steps)?;
        d.set_item("broad_phase", t.broad_phase)?;
        d.set_item("narrow_phase", t.narrow_phase)?;
        d.set_item("laws", t.laws)?;
        d.set_item("integration", t.integration)?;
        Ok(d)
    }

    /// Switch the breakage model on (spec §4); see `rockfrag.Simulation.enable_breakage`.
    #[pyo3(signature = (seed = 0, energy_partition = "compliance", min_fragment_fraction = 0.05, fines = "absorb", probe = false, inherit_damage = 0.0, check_invariants = false, t10_energy = "crossing", newborn_loading = "adopt", generators = "shells", weights = "targets", strength_scale = 1.0))]
    #[allow(clippy::too_many_arguments)]
    fn enable_breakage(&mut self, seed: u64, energy_partition: &str, min_fragment_fraction: f64, fines: &str, probe: bool, inherit_damage: f64, check_invariants: bool, t10_energy: &str, newborn_loading: &str, generators: &str, weights: &str, strength_scale: f64) -> PyResult<()> {
        let choices = crate::breakage::Choices { fines, t10_energy, newborn_loading, generators, weights };
        crate::breakage::enable_breakage(&mut self.sim, seed, energy_partition, min_fragment_fraction, choices, probe, inherit_damage, strength_scale, check_invariants)
    }

    /// One dict per breakage so far.
    fn breakage_events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyList>> {
        crate::breakage::events(py, &self.sim)
    }

    /// E_cum, P(E_cum), strength and generation of every body, in `body_ids` order.
    fn breakage_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        crate::breakage::state(py, &self.sim)
    }

    /// (times, E_cum) of the tracked block, then of its largest fragment.
    fn e_cum_history<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
        crate::breakage::history(py, &self.sim)
    }

    /// Record E_cum(t) of body `id`.
    fn track_breakage(&mut self, id: u64) -> PyResult<()> {
        crate::breakage::track(&mut self.sim, id)
    }
}

/// Add `Simulation` to `rockfrag._core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySimulation>()
}
