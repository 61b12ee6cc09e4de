//! Missions of fuzzynav: one run end to end — scenario → configuration
//! space → planner → simulated Tag robot ⇄ navigator and fuzzy pilot, cycle
//! by cycle — judged from the ground truth; and campaigns of many random
//! scenes run in parallel.
//!
//! This is where the robot side (`fuzzynav-nav`, which sees the world only
//! through `fuzzynav-hal`) and the simulator (`fuzzynav-sim`) are wired
//! together. Every front end — the command line, the robot daemon, the GUI,
//! benchmarks — runs missions through this crate, so a robot behaves the
//! same whichever one watches it. It sits above nav, sim and plan and must
//! never depend on the command line, the GUI or the link: it prints
//! nothing and parses no arguments.
//!
//! - [`Mission`]: one mission ([`MissionOptions`] for what is not in the
//!   scenario); [`Summary`] and [`Outcome`] judge it; [`TrajectoryRow`] is
//!   one recorded cycle ([`write_trajectory`] for the CSV).
//! - [`campaign`]: the random scene classes (generators) and the parallel,
//!   seeded, mergeable campaign runner.
//! - set-up helpers shared by the front ends: [`load_scenario`],
//!   [`load_pilot`], [`plan_space`], [`plan_path`], [`navigator_config`].
//!
//! ```
//! use fuzzynav_mission::{load_pilot, load_scenario, Mission, MissionOptions};
//!
//! // The built-in default: thesis fig. 24, an unmapped box on the path.
//! let (scenario, name) = load_scenario(None, None)?;
//! let options = MissionOptions { record: false, ..MissionOptions::default() };
//! let mut mission = Mission::new(&scenario, &name, load_pilot(None)?, options)?;
//! mission.run_to_end(|_| {})?;
//! let summary = mission.summary();
//! assert!(summary.reached, "{}", summary.outcome.describe());
//! assert_eq!(summary.collisions, 0);
//! # Ok::<(), anyhow::Error>(())
//! ```

#![deny(missing_docs)]

pub mod barn;
mod beams;
pub mod bench;
pub mod campaign;
mod figure;
pub mod mcap;
mod measure;
mod mission;
mod outcome;
mod outputs;
pub mod pipeline;
pub mod replay;
pub mod reproduce;
mod scenario;
mod setup;
mod summary;
mod trajectory;

pub use figure::run_svg;
pub use measure::{
    arc_length_at, clearance, direction_at, distance_to_path, path_length, point_at,
};
pub use mission::{
    default_time_limit, Mission, MissionOptions, MAX_DEFAULT_TIME_LIMIT_S, MAX_RECORDED_ROWS,
    MAX_TIME_LIMIT_S,
};
pub use outcome::{obstacle_kind, Outcome, GOAL_TOLERANCE};
pub use scenario::{load_scenario, DEFAULT_SCENARIO};
pub use setup::{
    known_map, load_pilot, load_profile_pilot, navigator_config, plan_path, plan_space,
    scenario_planner, with_profile,
};
pub use summary::{format_summary, Summary};
pub use trajectory::{
    trajectory_csv, write_trajectory, TrajectoryRow, LOCALISATION_HEADER, TRAJECTORY_HEADER,
};
