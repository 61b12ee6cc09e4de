//! The Python package `fuzzynav`: the project's library crates from Python.
//!
//! This crate is glue and nothing more: every engine, mission, campaign and
//! BARN run goes through the same library functions the command line calls
//! (`fuzzynav_fuzzy`, `fuzzynav_mission`), so a result from Python is the
//! result `fuzzynav …` prints. Long work (an engine over a NumPy array, a
//! mission, a campaign shard) runs with the GIL released, so Python threads
//! and Ray workers keep going beside it.
//!
//! - [`engine`]: `fuzzynav.Engine` (load `.fll`/`.fis`/`.fcl`, process,
//!   evaluate arrays, read and edit terms, save).
//! - [`mission`]: `fuzzynav.Scenario` and `fuzzynav.run`.
//! - [`campaign`]: `fuzzynav.campaign` and the shard/merge functions the
//!   Ray front end (`fuzzynav.ray`) distributes.
//! - [`barn`]: the BARN bench, whole or by shards.
//! - [`error`]: `fuzzynav.FuzzynavError`, carrying the library's messages.

// pyo3 0.22's #[pyfunction] expansion converts PyErr into itself.
#![allow(clippy::useless_conversion)]

use pyo3::prelude::*;

pub mod barn;
pub mod campaign;
pub mod convert;
pub mod engine;
pub mod error;
pub mod mission;
pub mod pilot;

/// The extension module `fuzzynav._native` (re-exported by `fuzzynav`).
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add(
        "FuzzynavError",
        m.py().get_type_bound::<error::FuzzynavError>(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<engine::PyEngine>()?;
    m.add_class::<mission::PyScenario>()?;
    m.add_function(wrap_pyfunction!(mission::run, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::campaign, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::campaign_shard, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::campaign_report, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::class_names, m)?)?;
    m.add_function(wrap_pyfunction!(barn::barn, m)?)?;
    m.add_function(wrap_pyfunction!(barn::barn_world_texts, m)?)?;
    m.add_function(wrap_pyfunction!(barn::barn_shard, m)?)?;
    m.add_function(wrap_pyfunction!(barn::barn_summary, m)?)?;
    m.add_function(wrap_pyfunction!(pilot::controller_texts, m)?)?;
    Ok(())
}
