//! Which rule bases drive the robot: the profile's built-in controllers, a
//! controller folder (`--controller DIR`), or the three FCL texts of one
//! (what a Ray task carries to a worker that has no copy of the folder).

use std::path::PathBuf;

use fuzzynav_nav::{Pilot, Profile};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{message, to_py};

/// The three files of a controller folder, in the pilot's order.
const FILES: [(&str, &str); 3] = [
    ("tracing", "tracing.fcl"),
    ("avoidance", "avoidance.fcl"),
    ("weight", "weight.fcl"),
];

/// A profile by name (`"thesis"` or `"fuzzynav"`).
pub fn profile(name: &str) -> PyResult<Profile> {
    name.parse::<Profile>()
        .map_err(|e| message(format!("profile: {e}")))
}

/// The pilot `controllers` names: None (the built-in ones, swapped by the
/// mission for its profile's own), a folder path, or a dict of texts
/// `{"source": name, "tracing": …, "avoidance": …, "weight": …}` as
/// [`controller_texts`] makes.
pub fn pilot(controllers: Option<&Bound<'_, PyAny>>) -> PyResult<Pilot> {
    let Some(c) = controllers else {
        return fuzzynav_mission::load_pilot(None).map_err(to_py);
    };
    if c.is_none() {
        return fuzzynav_mission::load_pilot(None).map_err(to_py);
    }
    if let Ok(d) = c.downcast::<PyDict>() {
        let get = |k: &str| -> PyResult<String> {
            d.get_item(k)?
                .ok_or_else(|| message(format!("controllers: the dict has no `{k}` text")))?
                .extract()
        };
        let source = get("source")?;
        return Pilot::from_fcl(
            &get("tracing")?,
            &get("avoidance")?,
            &get("weight")?,
            &source,
        )
        .map_err(|e| message(e.to_string()));
    }
    let dir: PathBuf = c
        .extract()
        .map_err(|_| message("controllers: give a folder path or a dict of FCL texts"))?;
    fuzzynav_mission::load_pilot(Some(&dir)).map_err(to_py)
}

/// The three rule bases of controller folder `path` as texts, for
/// [`pilot`] on a machine without the folder: `{"source": path,
/// "tracing": …, "avoidance": …, "weight": …}`. Checked here (a bad file
/// fails with its `path:line:column`), so workers do not all fail later.
#[pyfunction]
pub fn controller_texts(py: Python<'_>, path: PathBuf) -> PyResult<PyObject> {
    fuzzynav_mission::load_pilot(Some(&path)).map_err(to_py)?;
    let d = PyDict::new_bound(py);
    d.set_item("source", path.display().to_string())?;
    for (key, file) in FILES {
        let p = path.join(file);
        let text =
            std::fs::read_to_string(&p).map_err(|e| message(format!("{}: {e}", p.display())))?;
        d.set_item(key, text)?;
    }
    Ok(d.into_any().unbind())
}
