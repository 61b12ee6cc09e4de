//! `fuzzynav.FuzzynavError`: every failure of the library reaches Python as
//! this one exception (a `ValueError`), its message the library's own — the
//! same `file:line:column: …` text the command line prints.

use pyo3::PyErr;

pub use exception::FuzzynavError;

mod exception {
    // pyo3 0.22's macro tests a `gil-refs` feature this crate does not have.
    #![allow(unexpected_cfgs)]
    use pyo3::create_exception;
    use pyo3::exceptions::PyValueError;

    create_exception!(
        fuzzynav,
        FuzzynavError,
        PyValueError,
        "A fuzzynav error: bad input (a file, a scenario, a setting) or a run that could not start. The message is the library's, with file:line:column where the problem is in a file."
    );
}

/// The exception for a library error `e`, with its whole chain of causes
/// (as the command line prints it).
pub fn to_py(e: impl Into<anyhow::Error>) -> PyErr {
    FuzzynavError::new_err(format!("{:#}", e.into()))
}

/// The exception for a message of this crate's own.
pub fn message(text: impl Into<String>) -> PyErr {
    FuzzynavError::new_err(text.into())
}
