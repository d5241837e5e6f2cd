//! Python bindings of the core's `breakage` layer.
use pyo3::prelude::*;

/// Add this layer's classes and functions to `rockfrag._core`.
pub fn register(_m: &Bound<'_, PyModule>) -> PyResult<()> {
    Ok(())
}
