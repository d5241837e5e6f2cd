//! Python bindings of the core's `scenario` layer: the bed deposition.
use crate::material::PyMaterial;
use crate::arrays::{rows, value_error};
use numpy::PyArray2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rockfrag_core::contact::ContactEnergy;
use rockfrag_core::geometry::RockParams;
use crate::geometry::vec3_rows;
use crate::simulation::quaternion;
use numpy::PyReadonlyArray2;
use rockfrag_core::geometry::ConvexPolyhedron;
use rockfrag_core::dynamics::SavedContactee;
use rockfrag_core::scenario::{deposit_bed as core_deposit_bed, rest_bed as core_rest_bed, tile_bed as core_tile_bed, Bed, BedRock, BedSpec, Deposit, DepositProgress, DepositSettings, Progress};

/// Set the `f64` fields named in `fields` from `overrides` (a value of None keeps the
/// default); an unknown key is a ValueError that lists the allowed ones.
fn apply_overrides(what: &str, overrides: &Bound<'_, PyDict>, fields: &mut [(&str, &mut f64)]) -> PyResult<()> {
    for (key, value) in overrides.iter() {
        let key: String = key.extract()?;
        if value.is_none() {
            continue;
        }
        match fields.iter_mut().find(|(name, _)| *name == key) {
            Some((_, slot)) => {
                **slot = value
                    .extract()
                    .map_err(|_| PyValueError::new_err(format!("{what}.{key} = {value} is not allowed: must be a number")))?
            }
            None => {
                let allowed: Vec<&str> = fields.iter().map(|(n, _)| *n).collect();
                return Err(PyValueError::new_err(format!("{what}.{key} is not a setting: allowed keys are {}", allowed.join(", "))));
            }
        }
    }
    Ok(())
}

/// Rock shape parameters (spec §2) from a dict of `RockParams` field names; unset keys keep
/// their defaults, an unknown key or a bad value is a ValueError naming it.
pub fn rock_params_from(overrides: &Bound<'_, PyDict>) -> PyResult<RockParams> {
    let mut p = RockParams::default();
    let (mut max_degree, mut directions, mut max_vertices) = (p.max_degree as f64, p.directions as f64, p.max_vertices as f64);
    let mut spectral = p.spectral_exponent.unwrap_or(f64::NAN);
    apply_overrides(
        "rock",
        overrides,
        &mut [
            ("fractal_dimension", &mut p.fractal_dimension),
            ("spectral_exponent", &mut spectral),
            ("roughness", &mut p.roughness),
            ("elongation", &mut p.elongation),
            ("flatness", &mut p.flatness),
            ("max_degree", &mut max_degree),
            ("directions", &mut directions),
            ("max_vertices", &mut max_vertices),
        ],
    )?;
    p.spectral_exponent = (!spectral.is_nan()).then_some(spectral);
    p.max_degree = whole("rock.max_degree", max_degree)?;
    p.directions = whole("rock.directions", directions)?;
    p.max_vertices = whole("rock.max_vertices", max_vertices)?;
    p.validate().map_err(value_error)?;
    Ok(p)
}

/// A non-negative whole number given as a float; ValueError naming `what` otherwise.
fn whole(what: &str, value: f64) -> PyResult<usize> {
    if value.fract() != 0.0 || !(0.0..=u32::MAX as f64).contains(&value) {
        return Err(PyValueError::new_err(format!("{what} = {value} is not allowed: must be a whole number >= 0")));
    }
    Ok(value as usize)
}

fn deposit_settings(overrides: &Bound<'_, PyDict>) -> PyResult<DepositSettings> {
    let mut s = DepositSettings::default();
    let (mut check_every, mut wave_layers) = (s.check_every as f64, s.wave_layers as f64);
    apply_overrides(
        "deposit",
        overrides,
        &mut [
            ("soft_stiffness_scale", &mut s.soft_stiffness_scale),
            ("wave_layers", &mut wave_layers),
            ("wave_settle_time", &mut s.wave_settle_time),
            ("freeze_depth", &mut s.freeze_depth),
            ("stiffen_time", &mut s.stiffen_time),
            ("damping", &mut s.damping),
            ("contact_damping", &mut s.contact_damping),
            ("stiffen_damping", &mut s.stiffen_damping),
            ("time_step_safety", &mut s.time_step_safety),
            ("kinetic_tolerance", &mut s.kinetic_tolerance),
            ("max_speed", &mut s.max_speed),
            ("rest_window", &mut s.rest_window),
            ("clearance", &mut s.clearance),
            ("hold_time", &mut s.hold_time),
            ("hold_displacement", &mut s.hold_displacement),
            ("check_every", &mut check_every),
            ("max_stage_time", &mut s.max_stage_time),
        ],
    )?;
    s.check_every = whole("deposit.check_every", check_every)?;
    s.wave_layers = whole("deposit.wave_layers", wave_layers)?;
    s.validate().map_err(value_error)?;
    Ok(s)
}

fn progress_dict<'py>(py: Python<'py>, p: &DepositProgress) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("stage", p.stage)?;
    d.set_item("stiffness_scale", p.stiffness_scale)?;
    d.set_item("time", p.time)?;
    d.set_item("steps", p.steps)?;
    d.set_item("kinetic_ratio", p.kinetic_ratio)?;
    d.set_item("max_speed", p.max_speed)?;
    d.set_item("drift_speed", p.drift_speed)?;
    d.set_item("rocks", p.rocks)?;
    d.set_item("asleep", p.asleep)?;
    d.set_item("fixed", p.fixed)?;
    Ok(d)
}

/// The contact energy named `name` (`solver.contact_energy`); ValueError naming the key, the
/// value and the allowed names otherwise.
pub fn contact_energy(name: &str) -> PyResult<ContactEnergy> {
    ContactEnergy::from_name(name).map_err(|e| PyValueError::new_err(format!("solver.contact_energy: {e}")))
}

/// The bed spec of a deposition from the Python arguments.
#[allow(clippy::too_many_arguments)]
fn bed_spec(count: usize, particle_size: f64, length: f64, width: f64, material: &PyMaterial, wall_material: &PyMaterial, gravity: f64, seed: u64, rock_params: &Bound<'_, PyDict>, energy: &str, periodic: bool) -> PyResult<BedSpec> {
    Ok(BedSpec {
        count,
        particle_size,
        length,
        width,
        material: material.inner.clone(),
        wall_material: wall_material.inner.clone(),
        rock: rock_params_from(rock_params)?,
        gravity,
        seed,
        contact_energy: contact_energy(energy)?,
        periodic,
    })
}

/// Run `work` with the GIL released, calling `progress(dict)` with each report (Ctrl-C
/// aborts); an exception raised by `progress` is re-raised as it was.
fn with_progress<T: Send>(py: Python<'_>, progress: Option<Py<PyAny>>, work: impl FnOnce(Progress) -> Result<T, String> + Send) -> PyResult<T> {
    let mut callback_error: Option<PyErr> = None;
    let result = py.detach(|| {
        let mut report = |p: &DepositProgress| -> Result<(), String> {
            Python::attach(|py| {
                let outcome = py.check_signals().and_then(|()| match &progress {
                    Some(cb) => cb.call1(py, (progress_dict(py, p)?,)).map(drop),
                    None => Ok(()),
                });
                outcome.map_err(|err| {
                    let message = err.to_string();
                    callback_error = Some(err);
                    message
                })
            })
        };
        work(&mut report)
    });
    match (result, callback_error) {
        (Err(_), Some(err)) => Err(err),
        (result, _) => result.map_err(value_error),
    }
}

/// A deposition as the dict the Python `Bed` is made from (see `deposit_bed`).
fn deposit_dict<'py>(py: Python<'py>, deposit: &Deposit) -> PyResult<Bound<'py, PyDict>> {
    let bed = &deposit.bed;
    let d = PyDict::new(py);
    let vertices: Vec<Bound<'py, PyArray2<f64>>> = bed
        .rocks
        .iter()
        .map(|r| rows(py, r.shape.vertices().iter().map(|v| v.to_array())))
        .collect();
    d.set_item("vertices", vertices)?;
    d.set_item("positions", rows(py, bed.rocks.iter().map(|r| r.position.to_array())))?;
    d.set_item("orientations", rows(py, bed.rocks.iter().map(|r| [r.orientation.w, r.orientation.x, r.orientation.y, r.orientation.z])))?;
    d.set_item("height", bed.height())?;
    d.set_item("packing_fraction", bed.packing_fraction())?;
    let stages = deposit
        .stages
        .iter()
        .map(|s| {
            let st = PyDict::new(py);
            st.set_item("stage", s.stage)?;
            st.set_item("stiffness_scale", s.stiffness_scale)?;
            st.set_item("dt", s.dt)?;
            st.set_item("steps", s.steps)?;
            st.set_item("time", s.time)?;
            st.set_item("wall_s", s.wall_s)?;
            st.set_item("kinetic_ratio", s.kinetic_ratio)?;
            st.set_item("max_speed", s.max_speed)?;
            st.set_item("drift_speed", s.drift_speed)?;
            st.set_item("displacement", s.displacement)?;
            st.set_item("damping_energy", s.damping_energy)?;
            Ok(st)
        })
        .collect::<PyResult<Vec<_>>>()?;
    d.set_item("stages", stages)?;
    d.set_item("held", deposit.held)?;
    Ok(d)
}

/// Deposit a rock bed (spec §1.2) and return it as a dict of arrays: vertices (list of (n_i, 3)
/// body-frame arrays), positions (N, 3), orientations (N, 4) as (w, x, y, z), height,
/// packing_fraction, stages (list of dicts), held; `contact_energy` names the polyhedra's contact
/// energy ("depth", "smooth", "volume" or "manifold"); `periodic`: periodic lateral boundaries of
/// periods length × width instead of the box's side walls. The GIL is released while the engine
/// runs; `progress(dict)` is called every `check_every` steps and Ctrl-C aborts.
#[pyfunction]
#[pyo3(signature = (count, particle_size, length, width, material, wall_material, gravity, seed, rock_params, settings, progress = None, contact_energy = "depth", periodic = false))]
#[allow(clippy::too_many_arguments)]
fn deposit_bed<'py>(
    py: Python<'py>,
    count: usize,
    particle_size: f64,
    length: f64,
    width: f64,
    material: &PyMaterial,
    wall_material: &PyMaterial,
    gravity: f64,
    seed: u64,
    rock_params: &Bound<'py, PyDict>,
    settings: &Bound<'py, PyDict>,
    progress: Option<Py<PyAny>>,
    contact_energy: &str,
    periodic: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let spec = bed_spec(count, particle_size, length, width, material, wall_material, gravity, seed, rock_params, contact_energy, periodic)?;
    let settings = deposit_settings(settings)?;
    let deposit = with_progress(py, progress, |report| core_deposit_bed(&spec, &settings, report))?;
    deposit_dict(py, &deposit)
}

/// The bed given by `inputs`, the dict of what it was deposited from (the Python `Bed.inputs`:
/// count, particle_size, length, width, gravity, seed, rock_params, settings and, when not the
/// default "depth", contact_energy; when true, periodic), its materials, and
/// its arrays (`vertices`: list of (n_i, 3) body-frame arrays, `positions` (N, 3),
/// `orientations` (N, 4) as (w, x, y, z)): its spec, its deposition settings and its rocks.
fn given_bed(
    inputs: &Bound<'_, PyDict>,
    material: &PyMaterial,
    wall_material: &PyMaterial,
    vertices: &[PyReadonlyArray2<'_, f64>],
    positions: &PyReadonlyArray2<'_, f64>,
    orientations: &PyReadonlyArray2<'_, f64>,
) -> PyResult<(BedSpec, DepositSettings, Bed)> {
    let item = |key: &str| inputs.get_item(key)?.ok_or_else(|| PyValueError::new_err(format!("the bed's inputs have no {key}")));
    let (length, width, particle_size): (f64, f64, f64) = (item("length")?.extract()?, item("width")?.extract()?, item("particle_size")?.extract()?);
    let rock_params = item("rock_params")?;
    let energy: String = match inputs.get_item("contact_energy")? {
        Some(name) => name.extract()?,
        None => ContactEnergy::default().name().to_string(),
    };
    let periodic: bool = match inputs.get_item("periodic")? {
        Some(flag) => flag.extract()?,
        None => false,
    };
    let spec = bed_spec(item("count")?.extract()?, particle_size, length, width, material, wall_material, item("gravity")?.extract()?, item("seed")?.extract()?, rock_params.cast()?, &energy, periodic)?;
    let settings = deposit_settings(item("settings")?.cast()?)?;
    let (positions, orientations) = (vec3_rows("positions", positions)?, orientations.as_array());
    if vertices.len() != positions.len() || orientations.shape() != [positions.len(), 4] {
        return Err(PyValueError::new_err(format!(
            "the bed's arrays do not fit together: {} vertex arrays, positions ({}, 3), orientations {:?}",
            vertices.len(),
            positions.len(),
            orientations.shape()
        )));
    }
    let rocks = vertices
        .iter()
        .zip(positions)
        .zip(orientations.rows())
        .map(|((v, position), q)| {
            let shape = ConvexPolyhedron::from_points(&vec3_rows("vertices", v)?).map_err(value_error)?;
            Ok(BedRock { shape, position, orientation: quaternion([q[0], q[1], q[2], q[3]], "orientation")? })
        })
        .collect::<PyResult<Vec<_>>>()?;
    Ok((spec, settings, Bed { length, width, particle_size, rocks }))
}

/// Tile a deposited cell `tiles` = [nx, ny] times by mirror images across its side walls, relax
/// and hold it (`rockfrag_core::scenario::tile_bed`); the cell as `given_bed` reads it.
/// Returns the dict of `deposit_bed` for the tiled bed (its stages: the relax and the holds).
#[pyfunction]
#[pyo3(signature = (inputs, material, wall_material, vertices, positions, orientations, tiles, progress = None))]
#[allow(clippy::too_many_arguments)]
fn tile_bed<'py>(
    py: Python<'py>,
    inputs: &Bound<'py, PyDict>,
    material: &PyMaterial,
    wall_material: &PyMaterial,
    vertices: Vec<PyReadonlyArray2<'py, f64>>,
    positions: PyReadonlyArray2<'py, f64>,
    orientations: PyReadonlyArray2<'py, f64>,
    tiles: [usize; 2],
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (spec, settings, cell) = given_bed(inputs, material, wall_material, &vertices, &positions, &orientations)?;
    let deposit = with_progress(py, progress, |report| core_tile_bed(&spec, &cell, tiles, &settings, report))?;
    deposit_dict(py, &deposit)
}

/// Relax a settled bed in a fresh world until at rest and keep its contact history
/// (`rockfrag_core::scenario::rest_bed`); the bed as `given_bed` reads it. Returns the dict of
/// `deposit_bed` (one stage, "rest") with `contact_pairs` (M, 2) int64, rock positions a, b (a
/// wall of the box as −1 − its index: floor, −x, +x, −y, +y) and `contact_springs` (M, 3), the
/// tangential spring force on a (N).
#[pyfunction]
#[pyo3(signature = (inputs, material, wall_material, vertices, positions, orientations, progress = None))]
#[allow(clippy::too_many_arguments)]
fn rest_bed<'py>(
    py: Python<'py>,
    inputs: &Bound<'py, PyDict>,
    material: &PyMaterial,
    wall_material: &PyMaterial,
    vertices: Vec<PyReadonlyArray2<'py, f64>>,
    positions: PyReadonlyArray2<'py, f64>,
    orientations: PyReadonlyArray2<'py, f64>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (spec, settings, bed) = given_bed(inputs, material, wall_material, &vertices, &positions, &orientations)?;
    let (deposit, contacts) = with_progress(py, progress, |report| core_rest_bed(&spec, &bed, &settings, report))?;
    let d = deposit_dict(py, &deposit)?;
    let pairs = contacts.iter().map(|c| {
        let b = match c.b {
            SavedContactee::Body(k) => k as i64,
            SavedContactee::Wall(w) => -1 - w as i64,
        };
        [c.a as i64, b]
    });
    d.set_item("contact_pairs", rows(py, pairs))?;
    d.set_item("contact_springs", rows(py, contacts.iter().map(|c| c.spring.to_array())))?;
    Ok(d)
}

/// The default deposition settings as a dict (one source of truth for the Python side).
#[pyfunction]
fn deposit_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let s = DepositSettings::default();
    let d = PyDict::new(py);
    d.set_item("soft_stiffness_scale", s.soft_stiffness_scale)?;
    d.set_item("wave_layers", s.wave_layers)?;
    d.set_item("wave_settle_time", s.wave_settle_time)?;
    d.set_item("freeze_depth", s.freeze_depth)?;
    d.set_item("stiffen_time", s.stiffen_time)?;
    d.set_item("damping", s.damping)?;
    d.set_item("contact_damping", s.contact_damping)?;
    d.set_item("stiffen_damping", s.stiffen_damping)?;
    d.set_item("time_step_safety", s.time_step_safety)?;
    d.set_item("kinetic_tolerance", s.kinetic_tolerance)?;
    d.set_item("max_speed", s.max_speed)?;
    d.set_item("rest_window", s.rest_window)?;
    d.set_item("clearance", s.clearance)?;
    d.set_item("hold_time", s.hold_time)?;
    d.set_item("hold_displacement", s.hold_displacement)?;
    d.set_item("check_every", s.check_every)?;
    d.set_item("max_stage_time", s.max_stage_time)?;
    Ok(d)
}

/// Add `deposit_bed`, `tile_bed` and `deposit_defaults` to `rockfrag._core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(deposit_bed, m)?)?;
    m.add_function(wrap_pyfunction!(tile_bed, m)?)?;
    m.add_function(wrap_pyfunction!(rest_bed, m)?)?;
    m.add_function(wrap_pyfunction!(deposit_defaults, m)?)
}
