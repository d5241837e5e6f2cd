//! Python bindings of the core's `breakage` layer: `BreakageParams` and the formulas
//! (wrapped with docs and broadcasting in `rockfrag.breakage`).
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rockfrag_core::breakage::{self, BreakageSettings, CellWeights, FinesPolicy, GeneratorLayout, NewbornLoading, ProgenyCurve, T10Energy};
use rockfrag_core::dynamics::EnergyPartition;
use rockfrag_core::simulation::Simulation;
use rockfrag_core::material::{BreakageParams, TnCoefficient};

/// Breakage constants of a material (spec §4, §8).
///
/// BreakageParams(selection=0.002, reference_size=0.005, min_energy_ref=100.0, max_t10=0.67,
/// tn=None): S (kg/J), d_ref (m), E_min,ref (J/kg), A (fraction), and the t_n table as a list of
/// (n, α_n, β_n) (default: the ore's). ``BreakageParams.ore()`` is the preset of the spec.
#[pyclass(name = "BreakageParams", module = "rockfrag._core", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyBreakageParams {
    pub inner: BreakageParams,
}

#[pymethods]
impl PyBreakageParams {
    #[new]
    #[pyo3(signature = (selection = None, reference_size = None, min_energy_ref = None, max_t10 = None, tn = None))]
    fn new(
        selection: Option<f64>,
        reference_size: Option<f64>,
        min_energy_ref: Option<f64>,
        max_t10: Option<f64>,
        tn: Option<Vec<(f64, f64, f64)>>,
    ) -> PyResult<Self> {
        let ore = BreakageParams::ore();
        let inner = BreakageParams {
            selection: selection.unwrap_or(ore.selection),
            reference_size: reference_size.unwrap_or(ore.reference_size),
            min_energy_ref: min_energy_ref.unwrap_or(ore.min_energy_ref),
            max_t10: max_t10.unwrap_or(ore.max_t10),
            tn: match tn {
                Some(rows) => rows.into_iter().map(|(n, alpha, beta)| TnCoefficient { n, alpha, beta }).collect(),
                None => ore.tn,
            },
        };
        let checks = [
            ("selection", inner.selection, inner.selection > 0.0, "> 0"),
            ("reference_size", inner.reference_size, inner.reference_size > 0.0, "> 0"),
            ("min_energy_ref", inner.min_energy_ref, inner.min_energy_ref >= 0.0, ">= 0"),
            ("max_t10", inner.max_t10, inner.max_t10 > 0.0 && inner.max_t10 <= 1.0, "in (0, 1]"),
        ];
        for (name, value, ok, allowed) in checks {
            if !(ok && value.is_finite()) {
                return Err(PyValueError::new_err(format!("breakage.{name} = {value} is not allowed: must be {allowed}")));
            }
        }
        for c in &inner.tn {
            if !(c.n > 1.0 && c.alpha > 0.0 && c.beta > 0.0) {
                return Err(PyValueError::new_err(format!(
                    "breakage.tn row ({}, {}, {}) is not allowed: need n > 1, alpha > 0, beta > 0",
                    c.n, c.alpha, c.beta
                )));
            }
        }
        Ok(PyBreakageParams { inner })
    }

    /// Low-grade porphyry copper ore (spec §8).
    #[staticmethod]
    fn ore() -> Self {
        PyBreakageParams { inner: BreakageParams::ore() }
    }

    /// Selection function coefficient S (kg/J).
    #[getter]
    fn selection(&self) -> f64 {
        self.inner.selection
    }
    /// Reference size d_ref (m).
    #[getter]
    fn reference_size(&self) -> f64 {
        self.inner.reference_size
    }
    /// Minimum specific energy at d_ref, E_min,ref (J/kg).
    #[getter]
    fn min_energy_ref(&self) -> f64 {
        self.inner.min_energy_ref
    }
    /// Maximum t10, A (fraction).
    #[getter]
    fn max_t10(&self) -> f64 {
        self.inner.max_t10
    }
    /// The t_n table as a list of (n, α_n, β_n).
    #[getter]
    fn tn(&self) -> Vec<(f64, f64, f64)> {
        self.inner.tn.iter().map(|c| (c.n, c.alpha, c.beta)).collect()
    }

    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!(
            "BreakageParams(selection={}, reference_size={}, min_energy_ref={}, max_t10={}, tn={:?})",
            p.selection,
            p.reference_size,
            p.min_energy_ref,
            p.max_t10,
            self.tn()
        )
    }
}

/// Apply `f` elementwise to two equal-length arrays.
fn map2<'py>(
    py: Python<'py>,
    a: PyReadonlyArray1<'py, f64>,
    b: PyReadonlyArray1<'py, f64>,
    f: impl Fn(f64, f64) -> Result<f64, String>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (a, b) = (a.as_slice()?, b.as_slice()?);
    if a.len() != b.len() {
        return Err(PyValueError::new_err(format!("arrays of lengths {} and {} do not match", a.len(), b.len())));
    }
    let out: Result<Vec<f64>, String> = a.iter().zip(b).map(|(&x, &y)| f(x, y)).collect();
    Ok(PyArray1::from_vec(py, out.map_err(PyValueError::new_err)?))
}

/// E_min(d) = E_min,ref·d_ref/d for every size (J/kg).
#[pyfunction]
fn breakage_minimum_energy<'py>(py: Python<'py>, size: PyReadonlyArray1<'py, f64>, params: &PyBreakageParams) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = &params.inner;
    Ok(PyArray1::from_vec(py, size.as_slice()?.iter().map(|&d| breakage::minimum_energy(d, p)).collect()))
}

/// A `#[pyfunction] $name(a, b, params)` that applies a formula of the core elementwise over two
/// equal-length arrays (`map2`); the formula is given as `|x, y, params| -> Result<f64, String>`.
macro_rules! elementwise {
    ($(#[$doc:meta])* $name:ident($a:ident, $b:ident) = $formula:expr) => {
        $(#[$doc])*
        #[pyfunction]
        fn $name<'py>(py: Python<'py>, $a: PyReadonlyArray1<'py, f64>, $b: PyReadonlyArray1<'py, f64>, params: &PyBreakageParams) -> PyResult<Bound<'py, PyArray1<f64>>> {
            map2(py, $a, $b, |x, y| ($formula)(x, y, &params.inner))
        }
    };
}

elementwise!(
    /// P = 1 − exp(−S·E_cum·d/d_ref), elementwise.
    breakage_probability(e_cum, size) = |e, d, p| Ok(breakage::breakage_probability(e, d, p))
);
elementwise!(
    /// t10 = A·P(E_cum), elementwise.
    breakage_t10(e_cum, size) = |e, d, p| Ok(breakage::t10(e, d, p))
);
elementwise!(
    /// t_n = I_{t10}(α_n, β_n), elementwise over (t10, n).
    breakage_tn(t10, n) = breakage::tn
);

/// The progeny curve's nodes (sizes ascending, passing), and its values at `sizes` if given.
#[pyfunction]
#[pyo3(signature = (t10, parent_size, params, sizes = None))]
fn breakage_progeny<'py>(
    py: Python<'py>,
    t10: f64,
    parent_size: f64,
    params: &PyBreakageParams,
    sizes: Option<PyReadonlyArray1<'py, f64>>,
) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
    let curve = ProgenyCurve::new(t10, parent_size, &params.inner).map_err(PyValueError::new_err)?;
    let (x, y) = match sizes {
        Some(s) => {
            let s = s.as_slice()?.to_vec();
            let y = s.iter().map(|&d| curve.passing(d)).collect();
            (s, y)
        }
        None => curve.nodes(),
    };
    Ok((PyArray1::from_vec(py, x), PyArray1::from_vec(py, y)))
}

/// The value of `options` named `name`, or an error naming the setting and what it allows.
fn choice<T: Copy>(setting: &str, name: &str, options: &[(&str, T)]) -> PyResult<T> {
    options.iter().find(|(n, _)| *n == name).map(|&(_, v)| v).ok_or_else(|| {
        let allowed: Vec<String> = options.iter().map(|(n, _)| format!("{n:?}")).collect();
        PyValueError::new_err(format!("{setting} = {name:?} is not allowed: must be one of {}", allowed.join(", ")))
    })
}

/// The partition named `name` ("compliance" or "full").
pub fn energy_partition(name: &str) -> PyResult<EnergyPartition> {
    choice("energy_partition", name, &[("compliance", EnergyPartition::Compliance), ("full", EnergyPartition::Full)])
}

/// The fines policy named `name` ("absorb", "book" or "fragments").
pub fn fines_policy(name: &str) -> PyResult<FinesPolicy> {
    choice("fines", name, &[("absorb", FinesPolicy::Absorb), ("book", FinesPolicy::Book), ("fragments", FinesPolicy::Fragments)])
}

/// The modelling choices of `rockfrag.Simulation.enable_breakage` (strings as in `[breakage]`).
pub struct Choices<'a> {
    pub fines: &'a str,
    pub t10_energy: &'a str,
    pub newborn_loading: &'a str,
    pub generators: &'a str,
    pub weights: &'a str,
}

/// `Simulation.enable_breakage(...)`: switch the breakage model on with these settings.
#[allow(clippy::too_many_arguments)]
pub fn enable_breakage(
    sim: &mut Simulation,
    seed: u64,
    energy_partition: &str,
    min_fragment_fraction: f64,
    choices: Choices,
    probe: bool,
    inherit_damage: f64,
    strength_scale: f64,
    check_invariants: bool,
) -> PyResult<()> {
    let settings = BreakageSettings {
        seed,
        energy_partition: self::energy_partition(energy_partition)?,
        min_fragment_fraction,
        fines: fines_policy(choices.fines)?,
        t10_energy: choice("t10_energy", choices.t10_energy, &[("crossing", T10Energy::Crossing), ("event_peak", T10Energy::EventPeak)])?,
        newborn_loading: choice("newborn_loading", choices.newborn_loading, &[("adopt", NewbornLoading::Adopt), ("charge", NewbornLoading::Charge)])?,
        generators: choice("generators", choices.generators, &[("shells", GeneratorLayout::Shells), ("uniform", GeneratorLayout::Uniform)])?,
        weights: choice("weights", choices.weights, &[("targets", CellWeights::Targets), ("equal", CellWeights::Equal)])?,
        probe,
        inherit_damage,
        strength_scale,
        check_invariants,
    };
    sim.enable_breakage(settings).map_err(|e| PyValueError::new_err(e.to_string()))
}

fn model(sim: &Simulation) -> PyResult<&breakage::BreakageModel> {
    sim.breakage.as_ref().ok_or_else(|| PyValueError::new_err("breakage is not enabled: call enable_breakage() first"))
}

/// `Simulation.breakage_events()`: one dict per breakage.
pub fn events<'py>(py: Python<'py>, sim: &Simulation) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for e in model(sim)?.events() {
        let d = PyDict::new(py);
        d.set_item("time", e.time)?;
        d.set_item("parent_id", e.parent_id)?;
        d.set_item("parent_size", e.parent_size)?;
        d.set_item("e_cum", e.e_cum)?;
        d.set_item("t10", e.t10)?;
        d.set_item("contact_point", e.contact_point.to_array())?;
        d.set_item("fragment_ids", e.fragment_ids.clone())?;
        d.set_item("fragment_sizes", e.fragment_sizes.clone())?;
        d.set_item("fines_volume", e.fines_volume)?;
        list.append(d)?;
    }
    Ok(list)
}

/// `Simulation.breakage_state()`: E_cum, P(E_cum), strength and generation of every body in
/// `body_ids()` order (NaN / −1 for bodies the model does not follow).
pub fn state<'py>(py: Python<'py>, sim: &Simulation) -> PyResult<Bound<'py, PyDict>> {
    let m = model(sim)?;
    let w = &sim.world;
    let (mut e_cum, mut p, mut u, mut generation) = (vec![], vec![], vec![], vec![]);
    for (i, id) in w.body_ids().iter().enumerate() {
        let params = w.materials()[w.body_materials()[i]].breakage.as_ref();
        match (m.body(*id), params) {
            (Some(b), Some(params)) => {
                e_cum.push(b.damage.e_cum);
                p.push(b.damage.probability(w.sizes()[i], params));
                u.push(b.damage.strength);
                generation.push(b.generation as i64);
            }
            _ => {
                e_cum.push(f64::NAN);
                p.push(f64::NAN);
                u.push(f64::NAN);
                generation.push(-1);
            }
        }
    }
    let d = PyDict::new(py);
    d.set_item("e_cum", PyArray1::from_vec(py, e_cum))?;
    d.set_item("probability", PyArray1::from_vec(py, p))?;
    d.set_item("strength", PyArray1::from_vec(py, u))?;
    d.set_item("generation", PyArray1::from_vec(py, generation))?;
    Ok(d)
}

/// `Simulation.e_cum_history()`: (times, E_cum) of the tracked block (then its largest fragment).
pub fn history<'py>(py: Python<'py>, sim: &Simulation) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
    let (t, e): (Vec<f64>, Vec<f64>) = model(sim)?.e_cum_history().iter().copied().unzip();
    Ok((PyArray1::from_vec(py, t), PyArray1::from_vec(py, e)))
}

/// `Simulation.track_breakage(id)`: record E_cum(t) of body `id`.
pub fn track(sim: &mut Simulation, id: u64) -> PyResult<()> {
    if sim.world.body_index(id).is_none() {
        return Err(PyValueError::new_err(format!("body id {id} does not exist")));
    }
    sim.breakage.as_mut().ok_or_else(|| PyValueError::new_err("breakage is not enabled: call enable_breakage() first"))?.track(id);
    Ok(())
}

/// Add this layer's classes and functions to `rockfrag._core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyBreakageParams>()?;
    m.add_function(wrap_pyfunction!(breakage_minimum_energy, m)?)?;
    m.add_function(wrap_pyfunction!(breakage_probability, m)?)?;
    m.add_function(wrap_pyfunction!(breakage_t10, m)?)?;
    m.add_function(wrap_pyfunction!(breakage_tn, m)?)?;
    m.add_function(wrap_pyfunction!(breakage_progeny, m)?)?;
    Ok(())
}
