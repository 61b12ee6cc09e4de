//! Values between Rust and Python: the library's serde types become plain
//! dicts, lists and floats (NaN stays NaN) and come back the same way, so
//! a shard's results can travel through Ray and be merged in Rust.

use pyo3::prelude::*;
use serde::de::DeserializeOwned;
use serde::Serialize;

/// `value` as Python objects (dicts, lists, floats, strings).
pub fn to_object<T: Serialize>(py: Python<'_>, value: &T) -> PyResult<PyObject> {
    pythonize::pythonize(py, value)
        .map(|b| b.unbind())
        .map_err(|e| crate::error::message(format!("cannot convert a result to Python: {e}")))
}

/// A value of type `T` read back from Python objects that [`to_object`]
/// made; `what` names it in the error.
pub fn from_object<T: DeserializeOwned>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<T> {
    pythonize::depythonize(obj).map_err(|e| crate::error::message(format!("{what}: {e}")))
}
