//! Python binding of the drop-weight scenario (`rockfrag.scenarios.drop_weight` drives it).
use crate::breakage::{energy_partition, fines_policy, PyBreakageParams};
use crate::material::PyMaterial;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rockfrag_core::breakage::BreakageSettings;
use rockfrag_core::scenario::drop_weight::{drop_weight, DropWeightSettings};

/// One drop-weight run (spec §7); returns a dict of what it measured. The GIL is released.
#[pyfunction]
#[pyo3(signature = (impact_speed, seed, *, particle = None, breakage = None, ball_diameter = 0.088, ball_mass = 2.78,
                    particle_size_min = 0.00475, particle_size_max = 0.0063, stiffness_scale = 0.01,
                    energy_partition = "compliance", fines = "book", min_fragment_fraction = 0.05, probe = false, max_time = 0.05, after_break = 0.0))]
#[allow(clippy::too_many_arguments)]
fn drop_weight_run<'py>(
    py: Python<'py>,
    impact_speed: f64,
    seed: u64,
    particle: Option<PyRef<'py, PyMaterial>>,
    breakage: Option<PyRef<'py, PyBreakageParams>>,
    ball_diameter: f64,
    ball_mass: f64,
    particle_size_min: f64,
    particle_size_max: f64,
    stiffness_scale: f64,
    energy_partition: &str,
    fines: &str,
    min_fragment_fraction: f64,
    probe: bool,
    max_time: f64,
    after_break: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let mut s = DropWeightSettings::default();
    if let Some(m) = particle {
        s.particle = m.inner.clone();
    }
    if let Some(b) = breakage {
        s.particle.breakage = Some(b.inner.clone());
    }
    if !(stiffness_scale > 0.0 && stiffness_scale <= 1.0) {
        return Err(PyValueError::new_err(format!("stiffness_scale = {stiffness_scale} is not allowed: must be in (0, 1]")));
    }
    s.particle.stiffness_scale = stiffness_scale;
    s.steel.stiffness_scale = stiffness_scale;
    s.ball_diameter = ball_diameter;
    s.ball_mass = ball_mass;
    s.particle_size_range = (particle_size_min, particle_size_max);
    s.impact_speed = impact_speed;
    s.max_time = max_time;
    s.after_break = after_break;
    s.seed = seed;
    s.breakage = BreakageSettings {
        energy_partition: self::energy_partition(energy_partition)?,
        fines: fines_policy(fines)?,
        min_fragment_fraction,
        probe,
        ..BreakageSettings::default()
    };
    let o = py.detach(|| drop_weight(&s)).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let d = PyDict::new(py);
    d.set_item("broke", o.broke)?;
    d.set_item("particle_size", o.particle_size)?;
    d.set_item("particle_mass", o.particle_mass)?;
    d.set_item("specific_energy", o.specific_energy)?;
    d.set_item("e_cum", o.e_cum)?;
    d.set_item("p_run", o.p_run)?;
    d.set_item("strength", o.strength)?;
    d.set_item("t10", o.t10)?;
    d.set_item("t_contact", o.t_contact)?;
    d.set_item("t_frac", o.t_frac)?;
    d.set_item("fragment_volumes", o.fragment_volumes)?;
    d.set_item("fines_volume", o.fines_volume)?;
    d.set_item("time", o.time)?;
    Ok(d)
}

/// Add the drop-weight run to `rockfrag._core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(drop_weight_run, m)?)
}
