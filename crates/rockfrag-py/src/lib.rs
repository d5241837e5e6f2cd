//! Python bindings (`rockfrag._core`): thin conversions between numpy and the core crate.
//! One file per core layer, each with a `register` function.
use pyo3::prelude::*;

mod arrays;
mod breakage;
mod drop_weight;
mod geometry;
mod material;
mod scenario;
mod simulation;

/// The compiled core of rockfrag.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    material::register(m)?;
    geometry::register(m)?;
    simulation::register(m)?;
    scenario::register(m)?;
    breakage::register(m)?;
    drop_weight::register(m)?;
    Ok(())
}
