//! Campaigns from Python: whole (`fuzzynav.campaign`, as `fuzzynav
//! campaign` runs them), or by shards — contiguous ranges of scene indices
//! run by `fuzzynav_mission::campaign::Campaign::run_range` — and merged
//! with `Report::from_results`, which is what `fuzzynav.ray` spreads over a
//! Ray cluster. Scene `i` of campaign seed `S` is scene seed `S + i`, a
//! pure function of its class and seed, so shards give the same per-scene
//! results as one run.

use fuzzynav_mission::campaign::{
    thread_pool, Campaign, ClassTable, Report, SceneClass, SceneResult,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{from_object, to_object};
use crate::error::{message, to_py};

/// A scene class by name.
pub fn class(name: &str) -> PyResult<SceneClass> {
    name.parse::<SceneClass>()
        .map_err(|e| message(format!("class: {e}")))
}

/// The classes `classes` names: None (the default, rooms), a name, a
/// comma-separated list or `all`, or a list of names.
fn classes(classes: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<SceneClass>> {
    let Some(c) = classes.filter(|c| !c.is_none()) else {
        return Ok(vec![SceneClass::default()]);
    };
    let text = match c.extract::<String>() {
        Ok(s) => s,
        Err(_) => c
            .extract::<Vec<String>>()
            .map_err(|_| {
                message(
                    "classes: give a class name, a comma-separated list, `all`, or a list of names",
                )
            })?
            .join(","),
    };
    SceneClass::parse_list(&text).map_err(|e| message(format!("classes: {e}")))
}

/// Every scene class's name, in `fuzzynav campaign --class all` order.
#[pyfunction]
pub fn class_names() -> Vec<&'static str> {
    SceneClass::ALL.iter().map(|c| c.name()).collect()
}

#[allow(clippy::too_many_arguments)]
fn campaign_of(
    class: SceneClass,
    seed: u64,
    scenes: u64,
    profile: &str,
    controllers: Option<&Bound<'_, PyAny>>,
    guard: bool,
    jobs: Option<usize>,
) -> PyResult<Campaign> {
    Ok(Campaign {
        class,
        seed,
        scenes,
        pilot: crate::pilot::pilot(controllers)?,
        guard,
        profile: crate::pilot::profile(profile)?,
        // As the profile has it, like `fuzzynav campaign` without
        // `--map-matching`.
        map_matching: None,
        jobs,
    })
}

/// Run a campaign of `n` scenes of each of `classes` from seed `seed`, as
/// `fuzzynav campaign --n N --seed S --class …` does (same scenes, same
/// results; `controllers` as in `run`, `jobs` threads, None: one per
/// core). Returns `{"scenes": [per-scene dict, …], "reports": [report
/// per class], "classes": [table row per class]}`; the reports and rows
/// are what `fuzzynav campaign --json` prints.
#[pyfunction]
#[pyo3(signature = (n = 100, seed = 1, classes = None, *, profile = "fuzzynav", controllers = None, guard = true, jobs = None))]
#[allow(clippy::too_many_arguments)]
pub fn campaign(
    py: Python<'_>,
    n: u64,
    seed: u64,
    classes: Option<&Bound<'_, PyAny>>,
    profile: &str,
    controllers: Option<&Bound<'_, PyAny>>,
    guard: bool,
    jobs: Option<usize>,
) -> PyResult<PyObject> {
    if n == 0 {
        return Err(message("n: a campaign needs at least 1 scene"));
    }
    let list = self::classes(classes)?;
    let mut c = campaign_of(list[0], seed, n, profile, controllers, guard, jobs)?;
    let mut reports = Vec::new();
    let mut scenes: Vec<SceneResult> = Vec::new();
    for class in list {
        c.class = class;
        let (report, results) = py
            .allow_threads(|| -> anyhow::Result<(Report, Vec<SceneResult>)> {
                let pool = thread_pool(c.jobs, usize::try_from(n).unwrap_or(usize::MAX))?;
                let started = std::time::Instant::now();
                let results = pool.install(|| c.run_range(0..n, |_| {}));
                let report =
                    Report::from_results(seed, results.clone(), started.elapsed().as_secs_f64());
                Ok((report, results))
            })
            .map_err(to_py)?;
        reports.push(report);
        scenes.extend(results);
    }
    result_dict(py, &scenes, &reports)
}

fn result_dict(py: Python<'_>, scenes: &[SceneResult], reports: &[Report]) -> PyResult<PyObject> {
    let d = PyDict::new_bound(py);
    d.set_item("scenes", to_object(py, &scenes)?)?;
    d.set_item("reports", to_object(py, &reports)?)?;
    let tables: Vec<ClassTable> = reports.iter().map(ClassTable::of).collect();
    d.set_item("classes", to_object(py, &tables)?)?;
    Ok(d.into_any().unbind())
}

/// Run scenes `start` … `stop - 1` (indices into the campaign of class
/// `class_` and seed `seed`) on `jobs` threads: one shard of a distributed
/// campaign. Returns the per-scene dicts in scene order.
#[pyfunction]
#[pyo3(signature = (class_, seed, start, stop, *, profile = "fuzzynav", controllers = None, guard = true, jobs = None))]
#[allow(clippy::too_many_arguments)]
pub fn campaign_shard(
    py: Python<'_>,
    class_: &str,
    seed: u64,
    start: u64,
    stop: u64,
    profile: &str,
    controllers: Option<&Bound<'_, PyAny>>,
    guard: bool,
    jobs: Option<usize>,
) -> PyResult<PyObject> {
    if stop < start {
        return Err(message(format!(
            "shard: stop {stop} is before start {start}"
        )));
    }
    let c = campaign_of(
        class(class_)?,
        seed,
        stop - start,
        profile,
        controllers,
        guard,
        jobs,
    )?;
    let results = py
        .allow_threads(|| -> anyhow::Result<Vec<SceneResult>> {
            let tasks = usize::try_from(stop - start).unwrap_or(usize::MAX);
            let pool = thread_pool(c.jobs, tasks)?;
            Ok(pool.install(|| c.run_range(start..stop, |_| {})))
        })
        .map_err(to_py)?;
    to_object(py, &results)
}

/// Merge per-scene dicts (from shards, in any order, of one class or
/// several) into `{"scenes", "reports", "classes"}` as `campaign`
/// returns: one report per class, classes in `fuzzynav campaign --class`
/// order, `wall_s` the campaign's wall-clock time.
#[pyfunction]
pub fn campaign_report(
    py: Python<'_>,
    seed: u64,
    scenes: &Bound<'_, PyList>,
    wall_s: f64,
) -> PyResult<PyObject> {
    let mut results: Vec<SceneResult> = Vec::with_capacity(scenes.len());
    for (i, s) in scenes.iter().enumerate() {
        results.push(from_object(&s, &format!("scene result {i}"))?);
    }
    results.sort_by_key(|r| (r.class, r.seed));
    let mut reports = Vec::new();
    for class in SceneClass::ALL {
        let of: Vec<SceneResult> = results
            .iter()
            .filter(|r| r.class == class)
            .cloned()
            .collect();
        if !of.is_empty() {
            reports.push(Report::from_results(seed, of, wall_s));
        }
    }
    result_dict(py, &results, &reports)
}
