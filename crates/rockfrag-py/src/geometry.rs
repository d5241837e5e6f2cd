//! Python bindings of the core's `geometry` layer: `ConvexPolyhedron`, `laguerre_cells`,
//! `random_rock` (wrapped with docs in `rockfrag.geometry`).
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use rockfrag_core::geometry::{laguerre_cells, random_rock, ConvexPolyhedron, GeometryError, RockParams};
use rockfrag_core::math::{Mat3, Rot3, Vec3};

fn value_error(e: GeometryError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// Rows of an (n, 3) float array as vectors; the error names the argument.
pub fn vec3_rows(name: &str, a: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<Vec3>> {
    let view = a.as_array();
    if view.ncols() != 3 {
        return Err(PyValueError::new_err(format!("{name} must be an (n, 3) array, got shape {:?}", view.shape())));
    }
    Ok(view.rows().into_iter().map(|r| Vec3::new(r[0], r[1], r[2])).collect())
}

/// A 3-vector argument; the error names the argument.
fn vec3_arg(name: &str, a: &[f64]) -> PyResult<Vec3> {
    match a {
        [x, y, z] if a.iter().all(|v| v.is_finite()) => Ok(Vec3::new(*x, *y, *z)),
        _ => Err(PyValueError::new_err(format!("{name} must be 3 finite numbers, got {a:?}"))),
    }
}

fn vec3_array(py: Python<'_>, v: Vec3) -> Bound<'_, PyArray1<f64>> {
    PyArray1::from_vec(py, v.to_array().to_vec())
}

fn rows_array<'py>(py: Python<'py>, rows: &[Vec3]) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((rows.len(), 3), |(i, k)| rows[i][k]).into_pyarray(py)
}

fn mat3_array(py: Python<'_>, m: Mat3) -> Bound<'_, PyArray2<f64>> {
    Array2::from_shape_fn((3, 3), |(i, k)| m.col(k)[i]).into_pyarray(py)
}

/// A closed convex polyhedron (SI units: m, m³; inertia about the centroid at unit density, m⁵).
///
/// Build with ``ConvexPolyhedron.from_points(points)`` (convex hull of an (n, 3) array), or get
/// one from ``rockfrag.geometry.random_rock`` / ``laguerre_cells``. Properties: ``vertices``
/// (n, 3), ``faces`` (index arrays, counter-clockwise seen from outside), ``face_normals``
/// (outward unit), ``face_offsets`` (face k: normal·x = offset), ``edges`` (m, 2), ``volume``,
/// ``centroid``, ``inertia`` (3×3), ``principal_inertia`` ((3,) ascending moments, (3, 3) axes as
/// columns, right-handed), ``principal_dimensions`` (extents along those axes, largest first),
/// ``sieve_size`` (the second-largest of them), ``surface_area``, ``size`` (volume-equivalent
/// sphere diameter),
/// ``bounding_radius`` (largest vertex distance from the centroid), ``sphericity`` (Wadell,
/// π^(1/3) (6V)^(2/3) / A). Methods: ``clip(normal, offset)`` -> the part with normal·x ≤ offset
/// or None; ``transformed(quaternion_wxyz, translation)``; ``translated(t)``; ``scaled(f)``.
/// Immutable; picklable.
#[pyclass(name = "ConvexPolyhedron", module = "rockfrag._core", frozen)]
#[derive(Clone)]
pub struct PyConvexPolyhedron {
    pub inner: ConvexPolyhedron,
}

#[pymethods]
impl PyConvexPolyhedron {
    /// Convex hull of an (n, 3) array of points (n ≥ 4, not coplanar).
    #[staticmethod]
    fn from_points(py: Python<'_>, points: PyReadonlyArray2<'_, f64>) -> PyResult<Self> {
        let pts = vec3_rows("points", &points)?;
        let inner = py.detach(|| ConvexPolyhedron::from_points(&pts)).map_err(value_error)?;
        Ok(PyConvexPolyhedron { inner })
    }

    /// Vertices, (n, 3) array.
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows_array(py, self.inner.vertices())
    }

    /// Faces: list of vertex index arrays, counter-clockwise seen from outside.
    #[getter]
    fn faces<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray1<i64>>> {
        self.inner.faces().iter().map(|f| Array1::from_iter(f.iter().map(|&i| i as i64)).into_pyarray(py)).collect()
    }

    /// Outward unit face normals, (n_faces, 3) array.
    #[getter]
    fn face_normals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows_array(py, self.inner.face_normals())
    }

    /// Face plane offsets: face k lies in the plane face_normals[k] · x = face_offsets[k].
    #[getter]
    fn face_offsets<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.face_offsets())
    }

    /// Unique edges, (n_edges, 2) int array.
    #[getter]
    fn edges<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let e = self.inner.edges();
        Array2::from_shape_fn((e.len(), 2), |(i, k)| if k == 0 { e[i].0 as i64 } else { e[i].1 as i64 }).into_pyarray(py)
    }

    #[getter]
    fn volume(&self) -> f64 {
        self.inner.volume()
    }

    #[getter]
    fn centroid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3_array(py, self.inner.centroid())
    }

    /// Inertia tensor about the centroid at unit density, (3, 3).
    #[getter]
    fn inertia<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        mat3_array(py, self.inner.inertia_unit())
    }

    /// (moments (3,) ascending, axes (3, 3) with the axes as columns, right-handed).
    #[getter]
    fn principal_inertia<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>) {
        let (m, axes) = self.inner.principal_inertia();
        (vec3_array(py, m), mat3_array(py, axes))
    }

    /// Extents along the principal axes, largest first (3,).
    #[getter]
    fn principal_dimensions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec3_array(py, self.inner.principal_dimensions())
    }

    /// Second-largest principal dimension (sieve size).
    #[getter]
    fn sieve_size(&self) -> f64 {
        self.inner.sieve_size()
    }

    #[getter]
    fn surface_area(&self) -> f64 {
        self.inner.surface_area()
    }

    #[getter]
    fn size(&self) -> f64 {
        self.inner.size()
    }

    #[getter]
    fn bounding_radius(&self) -> f64 {
        self.inner.bounding_radius()
    }

    #[getter]
    fn sphericity(&self) -> f64 {
        self.inner.sphericity()
    }

    /// The part in {x : normal · x ≤ offset}, or None when nothing is left.
    fn clip(&self, normal: Vec<f64>, offset: f64) -> PyResult<Option<Self>> {
        let n = vec3_arg("normal", &normal)?;
        if !offset.is_finite() {
            return Err(PyValueError::new_err(format!("offset = {offset} is not allowed: must be finite")));
        }
        Ok(self.inner.clip(n, offset).map(|inner| PyConvexPolyhedron { inner }))
    }

    /// Rigid motion x' = R x + t with R the unit quaternion (w, x, y, z) (normalised here).
    fn transformed(&self, quaternion: Vec<f64>, translation: Vec<f64>) -> PyResult<Self> {
        let q = match quaternion[..] {
            [w, x, y, z] => Rot3::from_xyzw(x, y, z, w),
            _ => return Err(PyValueError::new_err(format!("quaternion must be 4 numbers (w, x, y, z), got {quaternion:?}"))),
        };
        let len = q.length();
        if !(len.is_finite() && len > 0.0) {
            return Err(PyValueError::new_err(format!("quaternion = {quaternion:?} is not allowed: must be finite and non-zero")));
        }
        let t = vec3_arg("translation", &translation)?;
        Ok(PyConvexPolyhedron { inner: self.inner.transformed(q / len, t) })
    }

    /// Translated: x' = x + translation.
    fn translated(&self, translation: Vec<f64>) -> PyResult<Self> {
        Ok(PyConvexPolyhedron { inner: self.inner.translated(vec3_arg("translation", &translation)?) })
    }

    /// Scaled about the origin: x' = factor · x (factor > 0).
    fn scaled(&self, factor: f64) -> PyResult<Self> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(PyValueError::new_err(format!("factor = {factor} is not allowed: must be finite and > 0")));
        }
        Ok(PyConvexPolyhedron { inner: self.inner.scaled(factor) })
    }

    fn __repr__(&self) -> String {
        format!(
            "ConvexPolyhedron({} vertices, {} faces, volume={:.6e}, size={:.6e})",
            self.inner.vertices().len(),
            self.inner.faces().len(),
            self.inner.volume(),
            self.inner.size()
        )
    }

    /// Pickling rebuilds the hull from the vertices.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let vertices = slf.get().vertices(py);
        Ok((slf.get_type().getattr("from_points")?, PyTuple::new(py, [vertices])?))
    }
}

/// Laguerre cells of generators `points` (n, 3) with `weights` (n,) inside `poly`.
#[pyfunction]
fn geometry_laguerre_cells(
    py: Python<'_>,
    poly: &PyConvexPolyhedron,
    points: PyReadonlyArray2<'_, f64>,
    weights: PyReadonlyArray1<'_, f64>,
) -> PyResult<Vec<Option<PyConvexPolyhedron>>> {
    let pts = vec3_rows("points", &points)?;
    let w = weights.as_array().to_vec();
    let parent = &poly.inner;
    let cells = py.detach(|| laguerre_cells(parent, &pts, &w)).map_err(value_error)?;
    Ok(cells.into_iter().map(|c| c.map(|inner| PyConvexPolyhedron { inner })).collect())
}

/// A count parameter as usize; negative values name the parameter.
fn count(name: &str, value: i64) -> PyResult<usize> {
    usize::try_from(value).map_err(|_| PyValueError::new_err(format!("{name} = {value} is not allowed: must be a non-negative integer")))
}

/// A random rock (spec §2); parameters as in `rockfrag.geometry.random_rock`.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (size, seed, fractal_dimension, spectral_exponent, roughness, elongation, flatness, max_degree, directions, max_vertices))]
fn geometry_random_rock(
    py: Python<'_>,
    size: f64,
    seed: u64,
    fractal_dimension: f64,
    spectral_exponent: Option<f64>,
    roughness: f64,
    elongation: f64,
    flatness: f64,
    max_degree: i64,
    directions: i64,
    max_vertices: i64,
) -> PyResult<PyConvexPolyhedron> {
    let params = RockParams {
        fractal_dimension,
        spectral_exponent,
        roughness,
        elongation,
        flatness,
        max_degree: count("max_degree", max_degree)?,
        directions: count("directions", directions)?,
        max_vertices: count("max_vertices", max_vertices)?,
    };
    let inner = py.detach(|| random_rock(size, seed, &params)).map_err(value_error)?;
    Ok(PyConvexPolyhedron { inner })
}

/// The default rock parameters as a dict (one source of truth for the Python signature).
#[pyfunction]
fn geometry_rock_defaults(py: Python<'_>) -> PyResult<Bound<'_, pyo3::types::PyDict>> {
    let p = RockParams::default();
    let d = pyo3::types::PyDict::new(py);
    d.set_item("fractal_dimension", p.fractal_dimension)?;
    d.set_item("spectral_exponent", p.spectral_exponent)?;
    d.set_item("roughness", p.roughness)?;
    d.set_item("elongation", p.elongation)?;
    d.set_item("flatness", p.flatness)?;
    d.set_item("max_degree", p.max_degree)?;
    d.set_item("directions", p.directions)?;
    d.set_item("max_vertices", p.max_vertices)?;
    Ok(d)
}

/// Add this layer's classes and functions to `rockfrag._core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyConvexPolyhedron>()?;
    m.add_function(wrap_pyfunction!(geometry_laguerre_cells, m)?)?;
    m.add_function(wrap_pyfunction!(geometry_random_rock, m)?)?;
    m.add_function(wrap_pyfunction!(geometry_rock_defaults, m)?)?;
    Ok(())
}
