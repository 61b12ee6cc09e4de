//! A mission's files: the run figure, `trajectory.csv` and `summary.json`.
//! Apart from [`crate::mission`] so that the mission does not depend on
//! its own figure (which reads the mission).

use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::trajectory::write_trajectory;
use crate::Mission;
use fuzzynav_figure::files::write_atomically;

impl Mission {
    /// Write the figure (SVG and PNG), `trajectory.csv` and `summary.json`
    /// into `dir` (which must exist); returns the paths written.
    ///
    /// A run killed while writing never leaves a truncated file or a
    /// mixed folder that looks complete: an earlier run's summary is
    /// removed first, each file is written to a temporary name and renamed
    /// into place, and the summary comes last — so a folder with a
    /// `summary.json` holds one whole run, and one without it an
    /// unfinished one (each file still whole, old or new).
    pub fn write_outputs(&self, dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
        let json = dir.join("summary.json");
        let summary = serde_json::to_string_pretty(&self.summary())? + "\n";
        let svg = crate::figure::run_svg(self);
        // Render before touching the folder: a figure that cannot be drawn
        // leaves the earlier run as it was.
        let png = fuzzynav_figure::save::render_png(&svg)?;
        match std::fs::remove_file(&json) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(e).with_context(|| format!("cannot replace {}", json.display())),
        }
        let mut written = Vec::new();
        for (name, bytes) in [("figure.svg", svg.as_bytes()), ("figure.png", &png[..])] {
            let path = dir.join(name);
            write_atomically(&path, bytes)
                .with_context(|| format!("cannot write {}", path.display()))?;
            written.push(path);
        }
        let csv = dir.join("trajectory.csv");
        write_trajectory(self.rows(), &csv)
            .with_context(|| format!("cannot write {}", csv.display()))?;
        written.push(csv);
        write_atomically(&json, summary.as_bytes())
            .with_context(|| format!("cannot write {}", json.display()))?;
        written.push(json);
        Ok(written)
    }
}
