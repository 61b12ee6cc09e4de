//! `fuzzynav.Scenario` and `fuzzynav.run`: one mission end to end through
//! `fuzzynav_mission::Mission`, as `fuzzynav run` drives it; the summary as
//! a dict (`summary.json`'s fields) and the trajectory as NumPy columns
//! (`trajectory.csv`'s, with the same names and values).

use std::path::PathBuf;

use fuzzynav_mission::{Mission, MissionOptions};
use fuzzynav_world::Scenario;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{message, to_py};

/// A validated scenario: arena, robot, known/unmapped/moving obstacles,
/// way-points, planner and simulator settings.
#[pyclass(name = "Scenario", module = "fuzzynav")]
#[derive(Clone)]
pub struct PyScenario {
    scenario: Scenario,
    /// The name runs report it by.
    label: String,
}

#[pymethods]
impl PyScenario {
    /// Read and validate a scenario file (TOML); errors carry
    /// `path:line:column: message`.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<PyScenario> {
        let (scenario, label) =
            fuzzynav_mission::load_scenario(Some(&path), None).map_err(to_py)?;
        Ok(PyScenario { scenario, label })
    }

    /// Parse and validate a scenario from TOML text; `source` names it in
    /// errors (`source:line:column`).
    #[staticmethod]
    #[pyo3(signature = (text, source = "<string>"))]
    fn from_toml(text: &str, source: &str) -> PyResult<PyScenario> {
        let scenario = Scenario::from_toml_str(text, source).map_err(|e| message(e.to_string()))?;
        let label = scenario.name.clone();
        Ok(PyScenario { scenario, label })
    }

    /// The built-in default: thesis fig. 24, an unmapped box on the path.
    #[staticmethod]
    fn default() -> PyResult<PyScenario> {
        let (scenario, label) = fuzzynav_mission::load_scenario(None, None).map_err(to_py)?;
        Ok(PyScenario { scenario, label })
    }

    /// Scene `seed` of campaign class `class_` (what `fuzzynav run
    /// --campaign-seed SEED --class CLASS` replays).
    #[staticmethod]
    #[pyo3(signature = (seed, class_ = "rooms"))]
    fn campaign(seed: u64, class_: &str) -> PyResult<PyScenario> {
        let class = crate::campaign::class(class_)?;
        let (scenario, label) =
            fuzzynav_mission::load_scenario(None, Some((class, seed))).map_err(to_py)?;
        Ok(PyScenario { scenario, label })
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> &str {
        &self.label
    }

    /// Its simulator seed (runs use it unless given another).
    #[getter]
    fn seed(&self) -> u64 {
        self.scenario.seed
    }

    /// Start pose `(x m, y m, heading rad)`.
    #[getter]
    fn start(&self) -> (f64, f64, f64) {
        let p = self.scenario.start();
        (p.x, p.y, p.theta)
    }

    /// Way-points in order, metres; the last is the goal.
    #[getter]
    fn waypoints(&self) -> Vec<(f64, f64)> {
        self.scenario.waypoints.iter().map(|p| (p.x, p.y)).collect()
    }

    /// Arena `(width m, height m)`.
    #[getter]
    fn arena(&self) -> (f64, f64) {
        (self.scenario.arena.width, self.scenario.arena.height)
    }

    fn __repr__(&self) -> String {
        format!("Scenario({:?})", self.label)
    }
}

/// The trajectory as columns: `trajectory.csv` (written by the library's
/// own writer) read back column by column, numbers as float arrays and the
/// `mode` column as strings.
fn columns<'py>(py: Python<'py>, m: &Mission) -> PyResult<Bound<'py, PyDict>> {
    let mut csv = Vec::new();
    fuzzynav_mission::trajectory_csv(m.rows(), &mut csv).map_err(to_py)?;
    let text = String::from_utf8(csv).map_err(to_py)?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let mut cols: Vec<Vec<&str>> = vec![Vec::new(); header.len()];
    for line in lines {
        for (c, cell) in cols.iter_mut().zip(line.split(',')) {
            c.push(cell);
        }
    }
    let d = PyDict::new_bound(py);
    for (name, cells) in header.iter().zip(cols) {
        let numbers: Option<Vec<f64>> = cells.iter().map(|c| c.parse().ok()).collect();
        match numbers {
            Some(v) => d.set_item(*name, PyArray1::from_vec_bound(py, v))?,
            None => d.set_item(*name, cells)?,
        }
    }
    Ok(d)
}

/// Run one mission to the end, as `fuzzynav run` does: `scenario` (None:
/// the built-in fig. 24), `profile` ("thesis", "fuzzynav"; None: the
/// scenario's), `controllers` (None, a folder, or `controller_texts`),
/// simulator `seed` (None: the scenario's), `max_time` seconds, the
/// footprint `guard`. Returns `{"summary": dict, "trajectory": {column:
/// array}}` (no trajectory when `record` is false). The GIL is released
/// while the robot drives.
#[pyfunction]
#[pyo3(signature = (scenario = None, *, profile = None, controllers = None, seed = None, max_time = None, guard = true, record = true))]
#[allow(clippy::too_many_arguments)]
pub fn run(
    py: Python<'_>,
    scenario: Option<PyScenario>,
    profile: Option<&str>,
    controllers: Option<&Bound<'_, PyAny>>,
    seed: Option<u64>,
    max_time: Option<f64>,
    guard: bool,
    record: bool,
) -> PyResult<PyObject> {
    let s = match scenario {
        Some(s) => s,
        None => PyScenario::default()?,
    };
    let pilot = crate::pilot::pilot(controllers)?;
    let options = MissionOptions {
        seed,
        max_time_s: max_time,
        guard,
        record,
        profile: profile.map(crate::pilot::profile).transpose()?,
        ..MissionOptions::default()
    };
    let mut mission = Mission::new(&s.scenario, &s.label, pilot, options).map_err(to_py)?;
    py.allow_threads(|| -> anyhow::Result<()> {
        while !mission.finished() {
            mission.step()?;
        }
        Ok(())
    })
    .map_err(to_py)?;
    let d = PyDict::new_bound(py);
    d.set_item(
        "summary",
        crate::convert::to_object(py, &mission.summary())?,
    )?;
    if record {
        d.set_item("trajectory", columns(py, &mission)?)?;
    }
    Ok(d.into_any().unbind())
}
