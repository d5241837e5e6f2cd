//! Conversions shared by the simulation and scenario bindings: rows -> numpy, errors -> ValueError.
use numpy::{PyArray2, PyArrayMethods, ToPyArray};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Rust error -> Python ValueError with the core's message.
pub fn value_error(err: impl ToString) -> PyErr {
    PyValueError::new_err(err.to_string())
}

/// Rows of `K` values -> an `(N, K)` numpy array.
pub fn rows<'py, T: numpy::Element + Copy, const K: usize>(
    py: Python<'py>,
    rows: impl IntoIterator<Item = [T; K]>,
) -> Bound<'py, PyArray2<T>> {
    let flat: Vec<T> = rows.into_iter().flatten().collect();
    let n = flat.len() / K;
    flat.to_pyarray(py).reshape([n, K]).expect("N x K elements")
}
