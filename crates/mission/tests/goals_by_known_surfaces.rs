//! Goals close in front of what the map knows — an end wall, a cabinet —
//! and the annotated example every newcomer opens are reached on every
//! simulator seed: the pilot does not avoid echoes the map explains while
//! it follows its path (`NavigatorConfig::map_echoes`, docs/pilot.md).
//! Map matching is off here (see `reached_on_seeds`).

use std::path::Path;

use fuzzynav_mission::{load_pilot, Mission, MissionOptions};
use fuzzynav_world::Scenario;

fn reached_on_seeds(file: &str, replan: bool) -> Vec<String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(file);
    let scenario = Scenario::load(&path).unwrap();
    let mut failures = Vec::new();
    for seed in 0..10 {
        // The default profile (map matching off: with it goal_near_wall
        // ends 0.37 m off the goal on every seed, docs/localisation.md).
        let options = MissionOptions {
            seed: Some(seed),
            record: false,
            ..MissionOptions::default()
        };
        let mut m = Mission::new(&scenario, file, load_pilot(None).unwrap(), options).unwrap();
        if replan {
            m.enable_replanning().unwrap();
        }
        m.run_to_end(|_| {}).unwrap();
        let s = m.summary();
        if !s.reached {
            failures.push(format!("seed {seed}: {}", s.outcome.describe()));
        }
    }
    failures
}

#[test]
fn goals_in_front_of_a_mapped_wall_or_obstacle_are_reached_on_every_seed() {
    for file in [
        "goal_near_wall.toml",
        "goal_near_wall_close.toml",
        "goal_near_wall_far.toml",
        "goal_near_wall_box.toml",
        "goal_near_wall_oblique.toml",
        "goal_near_obstacle.toml",
    ] {
        let failures = reached_on_seeds(file, false);
        assert!(failures.is_empty(), "{file}: {failures:?}");
    }
}

#[test]
fn the_annotated_example_is_reached_on_every_seed() {
    for replan in [false, true] {
        let failures = reached_on_seeds("example.toml", replan);
        assert!(failures.is_empty(), "replan {replan}: {failures:?}");
    }
}
