//! A mission's files: the run figure, `trajectory.csv` and `summary.json`.
//! Apart from [`crate::mission`] so that the mission does not depend on
//! its own figure (which reads the mission).

use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::trajectory::write_trajectory;
use crate::Mission;

impl Mission {
    /// Write the figure (SVG and PNG), `trajectory.csv` and `summary.json`
    /// into `dir` (which must exist); returns the paths written.
    pub fn write_outputs(&self, dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
        let mut written = Vec::new();
        let svg = crate::figure::run_svg(self);
        let [svg_path, png_path] =
            fuzzynav_figure::save::save_svg_and_png(&svg, &dir.join("figure"))?;
        written.push(svg_path);
        written.push(png_path);
        let csv = dir.join("trajectory.csv");
        write_trajectory(self.rows(), &csv)
            .with_context(|| format!("cannot write {}", csv.display()))?;
        written.push(csv);
        let json = dir.join("summary.json");
        std::fs::write(&json, serde_json::to_string_pretty(&self.summary())? + "\n")
            .with_context(|| format!("cannot write {}", json.display()))?;
        written.push(json);
        Ok(written)
    }
}
