//! Wiring a mission from a scenario: its configuration space, planner and
//! path, the pilot's rule bases, the navigator's settings and the known map
//! the robot is given; and the scenario a run asks for.

use std::path::Path;

use anyhow::{bail, Context};
use fuzzynav_geom::Vec2;
use fuzzynav_nav::{NavigatorConfig, Pilot, Profile};
use fuzzynav_plan::PlanSpace;
use fuzzynav_world::Scenario;

/// `scenario` as `profile` (default: its own `[navigator] profile`) runs
/// it: the profile named in it, and the profile's planner settings applied
/// ([`fuzzynav_nav::ProfileSettings::apply_to_planner`]: the thesis's
/// ε = 0.2 m and fixed margin replace the scenario's own).
pub fn with_profile(scenario: &Scenario, profile: Option<Profile>) -> Scenario {
    let mut s = scenario.clone();
    s.navigator.profile = profile.unwrap_or(scenario.navigator.profile);
    fuzzynav_nav::ProfileSettings::of(s.navigator.profile).apply_to_planner(&mut s.planner);
    s
}

/// The configuration space of the scenario's known map
/// ([`fuzzynav_plan::cspace::ConfigSpace`]: every known obstacle grown by
/// the robot radius plus the planner's margin — the margin giving way where
/// a passage the robot fits through needs it — merged only where the robot
/// cannot pass between them, inside the arena shrunk by the same growth),
/// in the form the planners search.
pub fn plan_space(scenario: &Scenario) -> anyhow::Result<PlanSpace> {
    let cs = fuzzynav_plan::cspace::ConfigSpace::from_scenario(scenario).with_context(|| {
        format!(
            "cannot build the configuration space of `{}`",
            scenario.name
        )
    })?;
    // Labels name a merged obstacle by its size and first few members
    // ("merged obstacle of 412 (`c0`, `c1`, `c10`, …)").
    Ok(PlanSpace::from_cspace(&cs))
}

/// Plan start → way-points → goal with the scenario's planner.
pub fn plan_path(scenario: &Scenario, space: &PlanSpace) -> anyhow::Result<(String, Vec<Vec2>)> {
    plan_path_with(scenario, space, scenario_planner(scenario)?)
}

/// The path [`plan_path`] plans before it is pushed clear of the obstacles
/// ([`PATH_CLEARANCE`]): the campaign's generators place obstacles on it,
/// so their scenes do not depend on how the mission post-processes its
/// path.
pub fn shortest_path(scenario: &Scenario, space: &PlanSpace) -> anyhow::Result<Vec<Vec2>> {
    let planner = planner_with_clearance(scenario, 0.0)?;
    plan_path_with(scenario, space, planner).map(|(_, p)| p)
}

fn plan_path_with(
    scenario: &Scenario,
    space: &PlanSpace,
    planner: Box<dyn fuzzynav_plan::Planner>,
) -> anyhow::Result<(String, Vec<Vec2>)> {
    let mut points = vec![scenario.start().position()];
    for (i, &goal) in scenario.waypoints.iter().enumerate() {
        let from = *points.last().expect("never empty");
        let leg = planner.plan_in(space, from, goal).with_context(|| {
            if scenario.waypoints.len() == 1 {
                format!("no path to the goal of scenario `{}`", scenario.name)
            } else {
                format!(
                    "no path to way-point {} of scenario `{}`",
                    i + 1,
                    scenario.name
                )
            }
        })?;
        points.extend(leg.waypoints.into_iter().skip(1));
    }
    points.dedup();
    if points.len() < 2 {
        bail!(
            "scenario `{}`: the robot already stands on its goal",
            scenario.name
        );
    }
    Ok((planner.name().to_string(), points))
}

/// How far a mission pushes its path clear of the grown obstacles where
/// there is room, metres (`[planner.options] clearance` overrides it; 0
/// keeps the shortest path). The pilot cuts each corner by switching
/// segments 0.2 m early and swings its outer corners when it turns: on
/// the BARN courses a path touching the grown cylinders took them with a
/// corner (see `docs/benchmarks/nav.md`). Not used for Warren's method,
/// which stays the thesis's.
pub const PATH_CLEARANCE: f64 = 0.1;

/// The scenario's planner with its settings, as [`plan_path`] builds it
/// (for re-planning).
pub fn scenario_planner(scenario: &Scenario) -> anyhow::Result<Box<dyn fuzzynav_plan::Planner>> {
    planner_with_clearance(scenario, PATH_CLEARANCE)
}

/// The scenario's planner, pushing its paths `clearance` clear unless the
/// scenario's `[planner.options]` say otherwise.
fn planner_with_clearance(
    scenario: &Scenario,
    clearance: f64,
) -> anyhow::Result<Box<dyn fuzzynav_plan::Planner>> {
    use fuzzynav_plan::planner::PlannerKind;
    let settings = &scenario.planner;
    let kind = settings.name;
    let mut params: Vec<(String, f64)> = settings
        .options
        .iter()
        .map(|(k, v)| (k.clone(), *v))
        .collect();
    let has = |k: &str, params: &Vec<(String, f64)>| params.iter().any(|(n, _)| n == k);
    match kind {
        PlannerKind::Warren if !has("epsilon", &params) => {
            params.push(("epsilon".into(), settings.epsilon));
        }
        PlannerKind::Grid | PlannerKind::Theta if !has("resolution", &params) => {
            params.push(("resolution".into(), settings.resolution));
        }
        _ => {}
    }
    // Warren's method stays the thesis's; the others' paths touch the
    // obstacles they turn round, and are pushed clear where there is room.
    if kind != PlannerKind::Warren && !has("clearance", &params) {
        params.push(("clearance".into(), clearance));
    }
    fuzzynav_plan::planner::build_planner(kind, &params)
        .with_context(|| format!("cannot build the {} planner", kind.name()))
}

/// The pilot: the improved profile's built-in controllers, or the three
/// rule bases in `dir` (a mission swaps a built-in pilot for its
/// profile's own, [`crate::MissionOptions::profile`]).
pub fn load_pilot(dir: Option<&Path>) -> anyhow::Result<Pilot> {
    load_profile_pilot(dir, Profile::Fuzzynav)
}

/// The pilot of `profile`: its built-in controllers (`controllers/thesis/`
/// or `controllers/`), or the three rule bases in `dir`.
pub fn load_profile_pilot(dir: Option<&Path>, profile: Profile) -> anyhow::Result<Pilot> {
    match dir {
        None => Ok(Pilot::of_profile(profile)),
        Some(d) => {
            if !d.is_dir() {
                bail!(
                    "--controller {}: not a folder (it must hold tracing.fcl, avoidance.fcl and weight.fcl)",
                    d.display()
                );
            }
            Pilot::load_dir(d).map_err(|e| anyhow::anyhow!("{e}"))
        }
    }
}

/// What the robot is given of the world: the known obstacles and, if the
/// arena is walled, its walls (the thesis downloads the map with the path).
pub fn known_map(scenario: &Scenario) -> fuzzynav_nav::guard::KnownMap {
    let walls = scenario.arena.walls.then(|| scenario.arena.bounds());
    fuzzynav_nav::guard::KnownMap::new(scenario.known.iter().map(|o| &o.shape), walls)
}

/// The navigator's settings for this scenario's robot: its profile's
/// (`[navigator] profile`, [`fuzzynav_nav::ProfileSettings`]), with dead
/// reckoning using the robot's own track width (a robot knows its build;
/// the simulator drives with the same width) and the guard sized to its
/// footprint and infrared range.
pub fn navigator_config(scenario: &Scenario) -> NavigatorConfig {
    navigator_config_with(
        scenario,
        &fuzzynav_nav::ProfileSettings::of(scenario.navigator.profile),
    )
}

/// As [`navigator_config`], with `settings` instead of the scenario's
/// profile's.
pub fn navigator_config_with(
    scenario: &Scenario,
    settings: &fuzzynav_nav::ProfileSettings,
) -> NavigatorConfig {
    let mut config = settings.navigator_config();
    config.odometry.track_separation = scenario.robot.track_width;
    if let Some(g) = &mut config.guard {
        g.footprint = scenario.robot.footprint.bounding_box();
        if let Some(ir) = scenario
            .robot
            .pods
            .iter()
            .map(|p| p.infrared_range)
            .filter(|&r| r > 0.0)
            .reduce(f64::min)
        {
            g.infrared_range = ir;
        }
    }
    config
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round_a_box(planner: &str, options: &str) -> Scenario {
        Scenario::from_toml_str(
            &format!(
                "goal = [5.0, 2.0]\n[arena]\nwidth = 6.0\nheight = 4.0\n\
                 [robot]\nstart = {{ x = 1.0, y = 2.0 }}\nradius = 0.2\n\
                 [planner]\nname = \"{planner}\"\n{options}\n\
                 [[known]]\nid = \"crate\"\nrectangle = {{ center = [3.0, 2.0], size = [1.0, 1.0] }}\n"
            ),
            "t.toml",
        )
        .unwrap()
    }

    #[test]
    fn missions_push_their_paths_clear_but_not_warrens_or_when_told_not_to() {
        let s = round_a_box("visibility", "");
        let space = plan_space(&s).unwrap();
        let (_, path) = plan_path(&s, &space).unwrap();
        let shortest = shortest_path(&s, &space).unwrap();
        assert_eq!(path.len(), shortest.len());
        let least = |p: &[Vec2]| {
            p[1..p.len() - 1]
                .iter()
                .map(|&q| space.clearance(q))
                .fold(f64::INFINITY, f64::min)
        };
        // The shortest path touches the grown crate at its corners; the
        // mission's way-points stand off them (here 2.3 cm: the turning
        // rule of `fuzzynav_plan::clear` stops the corners' moves early,
        // as they tilt the legs between them).
        assert!(least(&shortest) < 1e-6, "{}", least(&shortest));
        assert!(least(&path) > 0.2 * PATH_CLEARANCE, "{}", least(&path));
        // `[planner.options] clearance = 0` keeps the shortest path.
        let off = round_a_box("visibility", "[planner.options]\nclearance = 0.0");
        assert_eq!(plan_path(&off, &space).unwrap().1, shortest);
        // Warren's method stays the thesis's.
        let w = round_a_box("warren", "");
        let space = plan_space(&w).unwrap();
        assert_eq!(
            plan_path(&w, &space).unwrap().1,
            shortest_path(&w, &space).unwrap()
        );
    }

    #[test]
    fn dead_reckoning_uses_the_scenarios_track_width() {
        let (mut scenario, _) = crate::load_scenario(None, None).unwrap();
        assert_eq!(
            navigator_config(&scenario).odometry.track_separation,
            fuzzynav_hal::constants::TRACK_SEPARATION
        );
        scenario.robot.track_width = 0.3;
        assert_eq!(navigator_config(&scenario).odometry.track_separation, 0.3);
    }
}
