//! The BARN bench from Python: whole (`fuzzynav.barn`, as `fuzzynav bench
//! barn --json` runs it) or by shards — contiguous ranges of its jobs
//! (run `r` of world `w` is job `w · runs + r`) through
//! `fuzzynav_mission::barn::BarnBench::run_jobs` — merged and scored by
//! `BarnSummary::of`. A shard carries its worlds' JSON texts, so a Ray
//! worker needs no copy of the folder.

use std::path::PathBuf;

use fuzzynav_mission::barn::{self as library, BarnBench, BarnRun, BarnSummary};
use fuzzynav_world::barn::BarnMap;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{from_object, to_object};
use crate::error::{message, to_py};

fn map(name: &str) -> PyResult<BarnMap> {
    match name {
        "known" => Ok(BarnMap::Known),
        "unknown" => Ok(BarnMap::Unknown),
        _ => Err(message(format!(
            "map: `{name}` is neither `known` nor `unknown`"
        ))),
    }
}

#[allow(clippy::too_many_arguments)]
fn bench(
    dir: PathBuf,
    scale: f64,
    map_name: &str,
    runs: u32,
    seed: u64,
    sample: Option<usize>,
    profile: &str,
    controllers: Option<&Bound<'_, PyAny>>,
) -> PyResult<BarnBench> {
    Ok(BarnBench {
        dir,
        scale,
        map: map(map_name)?,
        runs,
        seed,
        pilot: crate::pilot::pilot(controllers)?,
        profile: crate::pilot::profile(profile)?,
        keep_failures: false,
        sample,
    })
}

/// Run the BARN worlds of folder `dir` as `fuzzynav bench barn DIR
/// --json` does (`scale`, `map` "known"/"unknown", `runs` per world from
/// simulator seed `seed`, `sample` worlds evenly spaced, `profile`,
/// `controllers`, `jobs` threads). Returns `{"summary", "wall_s", "runs"}`.
#[pyfunction]
#[pyo3(signature = (dir, *, scale = 1.0, map = "known", runs = 1, seed = 1, sample = None, profile = "fuzzynav", controllers = None, jobs = None))]
#[allow(clippy::too_many_arguments)]
pub fn barn(
    py: Python<'_>,
    dir: PathBuf,
    scale: f64,
    map: &str,
    runs: u32,
    seed: u64,
    sample: Option<usize>,
    profile: &str,
    controllers: Option<&Bound<'_, PyAny>>,
    jobs: Option<usize>,
) -> PyResult<PyObject> {
    let b = bench(dir, scale, map, runs, seed, sample, profile, controllers)?;
    let (done, wall_s) = py
        .allow_threads(|| -> anyhow::Result<(Vec<BarnRun>, f64)> {
            let pool = fuzzynav_mission::campaign::thread_pool(jobs, usize::MAX)?;
            let started = std::time::Instant::now();
            let done = pool.install(|| b.run(&|_| {}))?;
            Ok((done, started.elapsed().as_secs_f64()))
        })
        .map_err(to_py)?;
    let d = PyDict::new_bound(py);
    d.set_item("summary", to_object(py, &BarnSummary::of(&done, &b))?)?;
    d.set_item("wall_s", wall_s)?;
    d.set_item("runs", to_object(py, &done)?)?;
    Ok(d.into_any().unbind())
}

/// The world files of `dir` that a bench with `sample` runs, in its order,
/// as `(name, JSON text)` pairs for `barn_shard`.
#[pyfunction]
#[pyo3(signature = (dir, sample = None))]
pub fn barn_world_texts(dir: PathBuf, sample: Option<usize>) -> PyResult<Vec<(String, String)>> {
    if sample == Some(0) {
        return Err(message("sample: at least 1 world"));
    }
    let files = library::sample(library::world_files(&dir).map_err(to_py)?, sample);
    files
        .into_iter()
        .map(|f| {
            let text = std::fs::read_to_string(&f)
                .map_err(|e| message(format!("{}: {e}", f.display())))?;
            Ok((f.display().to_string(), text))
        })
        .collect()
}

/// Run jobs `start` … `stop - 1` of a bench over `worlds` (`(name, JSON
/// text)` pairs, as `barn_world_texts` gives them): one shard of a
/// distributed bench. Returns the runs' dicts in job order.
#[pyfunction]
#[pyo3(signature = (worlds, start, stop, *, scale = 1.0, map = "known", runs = 1, seed = 1, profile = "fuzzynav", controllers = None, jobs = None))]
#[allow(clippy::too_many_arguments)]
pub fn barn_shard(
    py: Python<'_>,
    worlds: Vec<(String, String)>,
    start: usize,
    stop: usize,
    scale: f64,
    map: &str,
    runs: u32,
    seed: u64,
    profile: &str,
    controllers: Option<&Bound<'_, PyAny>>,
    jobs: Option<usize>,
) -> PyResult<PyObject> {
    if stop < start {
        return Err(message(format!(
            "shard: stop {stop} is before start {start}"
        )));
    }
    let b = bench(
        PathBuf::new(),
        scale,
        map,
        runs,
        seed,
        None,
        profile,
        controllers,
    )?;
    let done = py
        .allow_threads(|| -> anyhow::Result<Vec<BarnRun>> {
            let loaded = b.worlds_from_texts(&worlds)?;
            let pool = fuzzynav_mission::campaign::thread_pool(jobs, stop - start)?;
            Ok(pool.install(|| b.run_jobs(&loaded, start..stop, &|_| {})))
        })
        .map_err(to_py)?;
    to_object(py, &done)
}

/// Score runs' dicts (from shards, concatenated in job order) as the
/// challenge does: `fuzzynav bench barn --json`'s `summary`.
#[pyfunction]
#[pyo3(signature = (runs, *, scale = 1.0, map = "known"))]
pub fn barn_summary(
    py: Python<'_>,
    runs: &Bound<'_, PyList>,
    scale: f64,
    map: &str,
) -> PyResult<PyObject> {
    let mut done: Vec<BarnRun> = Vec::with_capacity(runs.len());
    for (i, r) in runs.iter().enumerate() {
        done.push(from_object(&r, &format!("BARN run {i}"))?);
    }
    let b = bench(PathBuf::new(), scale, map, 1, 1, None, "fuzzynav", None)?;
    to_object(py, &BarnSummary::of(&done, &b))
}
