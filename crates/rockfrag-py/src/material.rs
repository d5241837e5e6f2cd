//! Python bindings of the core's `material` table: `rockfrag.Material`.
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rockfrag_core::material::Material;

/// Mechanical constants of a material (SI units).
///
/// Material(density, young_modulus, poisson_ratio, friction, restitution, stiffness_scale=1.0)
///
/// density ρ (kg/m³), Young's modulus E (Pa), Poisson's ratio ν, Coulomb friction μ, normal
/// restitution ε in (0, 1], stiffness softening factor f_s in (0, 1] (contact stiffness
/// K_p = f_s·E·L_p). A bad value raises ValueError naming the field. ``Material.ore()`` and
/// ``Material.steel()`` are the presets of the spec (§8); only ``ore()`` carries breakage
/// constants.
#[pyclass(name = "Material", module = "rockfrag._core", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyMaterial {
    pub inner: Material,
}

fn checked(inner: Material) -> PyResult<PyMaterial> {
    inner.validate().map_err(PyValueError::new_err)?;
    Ok(PyMaterial { inner })
}

#[pymethods]
impl PyMaterial {
    #[new]
    #[pyo3(signature = (density, young_modulus, poisson_ratio, friction, restitution, stiffness_scale = 1.0))]
    fn new(density: f64, young_modulus: f64, poisson_ratio: f64, friction: f64, restitution: f64, stiffness_scale: f64) -> PyResult<Self> {
        checked(Material { density, young_modulus, poisson_ratio, friction, restitution, stiffness_scale, breakage: None })
    }

    /// Low-grade porphyry copper ore (spec §8), with its breakage constants.
    #[staticmethod]
    fn ore() -> Self {
        PyMaterial { inner: Material::ore() }
    }

    /// Steel (drop-weight ball, walls; spec §8).
    #[staticmethod]
    fn steel() -> Self {
        PyMaterial { inner: Material::steel() }
    }

    /// A copy with some constants changed, e.g. ``Material.ore().replace(stiffness_scale=0.1)``.
    #[pyo3(signature = (*, density = None, young_modulus = None, poisson_ratio = None, friction = None, restitution = None, stiffness_scale = None))]
    fn replace(
        &self,
        density: Option<f64>,
        young_modulus: Option<f64>,
        poisson_ratio: Option<f64>,
        friction: Option<f64>,
        restitution: Option<f64>,
        stiffness_scale: Option<f64>,
    ) -> PyResult<Self> {
        let m = &self.inner;
        checked(Material {
            density: density.unwrap_or(m.density),
            young_modulus: young_modulus.unwrap_or(m.young_modulus),
            poisson_ratio: poisson_ratio.unwrap_or(m.poisson_ratio),
            friction: friction.unwrap_or(m.friction),
            restitution: restitution.unwrap_or(m.restitution),
            stiffness_scale: stiffness_scale.unwrap_or(m.stiffness_scale),
            breakage: m.breakage.clone(),
        })
    }

    #[getter]
    fn density(&self) -> f64 {
        self.inner.density
    }
    #[getter]
    fn young_modulus(&self) -> f64 {
        self.inner.young_modulus
    }
    #[getter]
    fn poisson_ratio(&self) -> f64 {
        self.inner.poisson_ratio
    }
    #[getter]
    fn friction(&self) -> f64 {
        self.inner.friction
    }
    #[getter]
    fn restitution(&self) -> f64 {
        self.inner.restitution
    }
    #[getter]
    fn stiffness_scale(&self) -> f64 {
        self.inner.stiffness_scale
    }
    /// True if the material carries breakage constants (``Material.ore()``).
    #[getter]
    fn has_breakage(&self) -> bool {
        self.inner.breakage.is_some()
    }

    /// The breakage constants (``BreakageParams``), or None for materials that never break.
    #[getter]
    fn breakage(&self) -> Option<crate::breakage::PyBreakageParams> {
        self.inner.breakage.clone().map(|inner| crate::breakage::PyBreakageParams { inner })
    }

    /// The mechanical constants as a dict (e.g. for a cache key or a result file).
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = &self.inner;
        let d = PyDict::new(py);
        d.set_item("density", m.density)?;
        d.set_item("young_modulus", m.young_modulus)?;
        d.set_item("poisson_ratio", m.poisson_ratio)?;
        d.set_item("friction", m.friction)?;
        d.set_item("restitution", m.restitution)?;
        d.set_item("stiffness_scale", m.stiffness_scale)?;
        d.set_item("breakage", m.breakage.is_some())?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let m = &self.inner;
        format!(
            "Material(density={}, young_modulus={:e}, poisson_ratio={}, friction={}, restitution={}, stiffness_scale={})",
            m.density, m.young_modulus, m.poisson_ratio, m.friction, m.restitution, m.stiffness_scale
        )
    }
}

/// Add `Material` to `rockfrag._core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyMaterial>()
}
