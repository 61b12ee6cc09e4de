//! Figures of fuzzynav: scenes, plans, runs and fuzzy engines, as SVG text,
//! saved as SVG or rendered to PNG with an embedded font.
//!
//! Owns every picture the command line and the GUI show, so they look the
//! same wherever they are made. Takes plain drawing inputs (scenarios,
//! configuration spaces, trails of poses, sampled curves): it must never
//! depend on the mission, navigator, simulator or link crates, so that the
//! mission crate can draw its runs without a cycle.
//!
//! - [`scene`]: a scenario (arena, obstacles, start, goal, pods) and what is
//!   drawn over it, to the thesis's figure style.
//! - [`run`]: a run's trail on its scene (thesis figs. 23–32).
//! - [`plan`]: several plans side by side; bar charts for benchmarks.
//! - [`fuzzy`]: membership functions and control surfaces.
//! - [`save`]: SVG or PNG by the file's extension (resvg, DejaVu Sans).
//! - [`files`]: input files read and output places checked, with one kind
//!   of message for every front end.
//!
//! ```
//! use fuzzynav_figure::scene::SceneFigure;
//! let scenario = fuzzynav_world::Scenario::from_toml_str(
//!     "goal = [4.0, 1.0]\n[arena]\nwidth = 5.0\nheight = 2.0\n\
//!      [robot]\nstart = { x = 1.0, y = 1.0, heading = 0 }\n",
//!     "example.toml",
//! )
//! .unwrap();
//! let svg = SceneFigure::of_scenario(&scenario, None).to_svg();
//! assert!(svg.starts_with("<svg"));
//! let png = fuzzynav_figure::save::render_png(&svg).unwrap();
//! assert_eq!(&png[1..4], b"PNG");
//! ```

#![deny(missing_docs)]

pub mod curve;
pub mod files;
pub mod fuzzy;
pub mod plan;
pub mod ruleview;
pub mod run;
pub mod save;
pub mod scene;
