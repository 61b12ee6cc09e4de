//! The whole path a scenario text takes — validation, growth, planning,
//! a few simulated control cycles — as one call, for the scenario fuzz
//! target and the property tests: whatever the text, this returns how far
//! it got and never panics (issue #15: inputs that validated used to panic
//! in the clipper or vanish from the map).

use fuzzynav_world::Scenario;

use crate::{load_pilot, plan_path, plan_space, Mission, MissionOptions};

/// How far a scenario text got through [`run_pipeline`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Reached {
    /// Refused by validation (with places).
    Refused,
    /// Validated; the configuration space could not be built (an error,
    /// not a panic).
    Validated,
    /// The configuration space was built; no path was found (or the
    /// planner ran out of budget).
    Grown,
    /// A path was planned; the mission could not be set up.
    Planned,
    /// The mission ran its cycles (or ended sooner).
    Simulated,
}

/// Validate `text`, grow its known obstacles, plan, and run up to `cycles`
/// control cycles with the built-in thesis controllers. Errors at any
/// stage end it there; the result is the last stage passed.
pub fn run_pipeline(text: &str, cycles: usize) -> Reached {
    let Ok(scenario) = Scenario::from_toml_str(text, "pipeline.toml") else {
        return Reached::Refused;
    };
    let Ok(space) = plan_space(&scenario) else {
        return Reached::Validated;
    };
    if plan_path(&scenario, &space).is_err() {
        return Reached::Grown;
    }
    let Ok(pilot) = load_pilot(None) else {
        return Reached::Planned;
    };
    let options = MissionOptions {
        record: false,
        ..MissionOptions::default()
    };
    let Ok(mut mission) = Mission::new(&scenario, &scenario.name, pilot, options) else {
        return Reached::Planned;
    };
    for _ in 0..cycles {
        if mission.finished() || mission.step().is_err() {
            break;
        }
    }
    Reached::Simulated
}
