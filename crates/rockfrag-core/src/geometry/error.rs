//! The one error type of the geometry layer.
use std::fmt;

/// Why a geometric construction failed; the message names the input and what is allowed.
#[derive(Clone, Debug, PartialEq)]
pub enum GeometryError {
    /// Fewer than 4 points, or all points (nearly) on one plane or line: no solid hull.
    Degenerate(String),
    /// A coordinate, weight or parameter is NaN or infinite.
    NotFinite(String),
    /// A parameter is outside its allowed range: (name, value, allowed range).
    OutOfRange { name: &'static str, value: f64, allowed: &'static str },
    /// Inputs that do not fit together (e.g. points and weights of different lengths).
    Mismatch(String),
}

impl fmt::Display for GeometryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GeometryError::Degenerate(msg) | GeometryError::NotFinite(msg) | GeometryError::Mismatch(msg) => {
                f.write_str(msg)
            }
            GeometryError::OutOfRange { name, value, allowed } => {
                write!(f, "{name} = {value} is not allowed: must be {allowed}")
            }
        }
    }
}

impl std::error::Error for GeometryError {}
