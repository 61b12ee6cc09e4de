//! Scenario files: the arena, known and unmapped obstacles, moving
//! obstacles, the robot and its sensor pods, the goal, the planner and the
//! simulator settings — read from TOML and validated.
//!
//! The format is documented in `docs/scenario.md`; scenario files live in
//! `scenarios/`.
//!
//! # Design
//!
//! * **Validate everything, report everything, with places.** Loading
//!   either gives a [`Scenario`] that every other part can trust (polygons
//!   simple, radii positive, start and goal free, ids unique, robot and
//!   sensors physically sensible) or a [`ScenarioError`] listing *every*
//!   problem, each with its key path (`known[3].polygon[2]`), its line and
//!   column, and a hint. Unknown keys are rejected (`deny_unknown_fields`),
//!   so a misspelt key never silently falls back to a default.
//! * **Two readers of one text:** serde (`toml`) gives the typed structure;
//!   `toml_edit`'s span-keeping document (already a dependency of `toml`)
//!   maps each key path back to a line and column, so semantic checks
//!   point at the value at fault, not just at the table.
//! * **SI inside, friendly units outside.** Angles are degrees in the file
//!   (headings, pod directions, beam widths, turn rates) and radians in
//!   the structs; lengths are metres, times seconds.
//! * The thesis robot is the default: leave out `[robot]`'s optional keys
//!   and you get the Tag robot (track width 0.205 m, 0.28 m/s, three pods
//!   left/front/right); what the thesis does not say is assumed and
//!   documented in [`pods`].
//!
//! # Example
//!
//! ```
//! use fuzzynav_world::Scenario;
//!
//! let text = r#"
//! goal = [4.0, 3.0]
//! [arena]
//! width = 5.0
//! height = 4.0
//! [robot]
//! start = { x = 1.0, y = 1.0, heading = 90 }
//! [[known]]
//! id = "crate"
//! rectangle = { center = [2.5, 2.0], size = [1.0, 0.6] }
//! "#;
//! let s = Scenario::from_toml_str(text, "inline.toml").unwrap();
//! assert_eq!(s.known[0].id, "crate");
//! assert_eq!(s.robot.pods.len(), 3); // the Tag robot's pods
//! assert!((s.robot.start.theta - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
//!
//! // A goal inside the crate is refused, with the place and the obstacle.
//! let bad = text.replace("goal = [4.0, 3.0]", "goal = [2.5, 2.0]");
//! let err = Scenario::from_toml_str(&bad, "inline.toml").unwrap_err();
//! assert!(err.to_string().contains("inline.toml:2:8: goal: goal lies inside known obstacle `crate`"));
//! ```
#![deny(missing_docs)]

pub mod barn;
mod error;
pub mod limits;
mod model;
pub mod number;
pub mod pods;
mod profile;
mod raw;
mod sim;
mod spans;
mod validate;

pub use error::{Location, Problem, ScenarioError};
pub use model::{
    Arena, CircleGrowth, Motion, MovingObstacle, Obstacle, PlannerKind, PlannerSettings, Repeat,
    Robot, Scenario, SensorPod, UnknownPlanner,
};
pub use profile::{NavigatorSettings, Profile, UnknownProfile};
pub use sim::{
    degrees, physics_step_ok, SimSettings, SpecularMode, MAX_PHYSICS_STEP, MIN_PHYSICS_STEP,
};

use std::path::Path;

impl Scenario {
    /// Parse and validate a scenario from TOML text. `source_name` (usually
    /// the file's path) prefixes every error message.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Scenario, ScenarioError> {
        validate::load(text, source_name)
    }

    /// Read, parse and validate a scenario file.
    pub fn load(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        let io = |error| ScenarioError::Io {
            path: path.to_path_buf(),
            error,
        };
        if path.is_dir() {
            return Err(io(std::io::Error::other("it is a folder, not a file")));
        }
        let bytes = std::fs::read(path).map_err(io)?;
        let source = path.display().to_string();
        let text = String::from_utf8(bytes).map_err(|e| {
            // Binary data: say where the first byte that is not text lies.
            let at = e.utf8_error().valid_up_to();
            let valid = std::str::from_utf8(&e.as_bytes()[..at]).unwrap_or_default();
            ScenarioError::Invalid {
                source_name: source.clone(),
                problems: vec![Problem {
                    path: String::new(),
                    location: Some(Location::of_offset(valid, at)),
                    message: format!(
                        "not a text file: byte 0x{:02x} at offset {at} is not UTF-8",
                        e.as_bytes()[at]
                    ),
                    hint: Some("a scenario is a TOML text file; see docs/scenario.md".into()),
                }],
            }
        })?;
        Scenario::from_toml_str(&text, &source)
    }
}
