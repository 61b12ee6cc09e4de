//! The blocked corridor (`scenarios/blocked_corridor.toml`): the thesis's
//! pilot alone cannot pass an unmapped wall that closes the planned
//! corridor; with the sonar local map and re-planning the robot turns back
//! and reaches the goal by the other route, without touching anything.

use fuzzynav_nav::local_map::{LocalMap, LocalMapConfig};
use fuzzynav_nav::replan::{MonitorConfig, Replanner, ReplanningNavigator};
use fuzzynav_nav::{CycleReport, NavError, Navigator, NavigatorConfig, Pilot};
use fuzzynav_plan::cspace::{CSpaceSettings, ConfigSpace};
use fuzzynav_plan::planner::{build_planner, PlannerKind};
use fuzzynav_plan::Planner;
use fuzzynav_sim::Simulator;
use fuzzynav_world::Scenario;

const LIMIT_S: f64 = 240.0;

fn scenario() -> Scenario {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/blocked_corridor.toml"
    );
    Scenario::load(path).expect("scenario loads")
}

fn planner(s: &Scenario) -> Box<dyn Planner> {
    let kind: PlannerKind = s.planner.name.name().parse().expect("planner");
    build_planner(kind, &[]).expect("planner builds")
}

struct Run {
    arrived: bool,
    collisions: usize,
    time_s: f64,
    max_x: f64,
    max_y: f64,
    replans: usize,
    events: Vec<String>,
    /// True distance from the goal at the end, metres.
    goal_error_m: f64,
}

fn run(s: &Scenario, replan: bool, seed: u64) -> Run {
    let cs = ConfigSpace::from_scenario(s).expect("cspace");
    let path = planner(s)
        .plan(&cs, s.start().position(), s.goal())
        .expect("a path on the known map")
        .waypoints;
    // The planner takes the short lower corridor, through the closure.
    assert!(path.iter().all(|p| p.y < 2.2), "{path:?}");
    let mut sim = Simulator::new(s, seed).expect("sim");
    let config = NavigatorConfig::default();
    let nav = Navigator::new(Pilot::thesis(), &path, s.start(), config).expect("navigator");
    let mut rn = if replan {
        let map = LocalMap::new(
            s.arena.bounds(),
            LocalMapConfig {
                robot_radius: s.robot.radius,
                ..LocalMapConfig::default()
            },
        );
        let replanner = Replanner::new(
            s.known.clone(),
            s.arena.clone(),
            CSpaceSettings::from_scenario(s),
            planner(s),
            s.goal(),
        );
        Ok(ReplanningNavigator::new(
            nav,
            config,
            map,
            MonitorConfig::default(),
            replanner,
            3,
        ))
    } else {
        Err(nav)
    };
    let (mut max_x, mut max_y) = (0.0f64, 0.0f64);
    loop {
        let report: Result<CycleReport, NavError> = match &mut rn {
            Ok(r) => r.step(&mut sim),
            Err(n) => n.step(&mut sim),
        };
        let report = report.expect("cycle");
        let p = sim.true_pose();
        max_x = max_x.max(p.x);
        max_y = max_y.max(p.y);
        if report.arrived || !sim.collisions().is_empty() || sim.time() > LIMIT_S {
            return Run {
                arrived: report.arrived,
                collisions: sim.collisions().len(),
                time_s: sim.time(),
                max_x,
                max_y,
                goal_error_m: p.position().distance(s.goal()),
                replans: rn.as_ref().map_or(0, |r| r.events().len()),
                events: rn.as_ref().map_or(Vec::new(), |r| {
                    r.events()
                        .iter()
                        .map(|e| match &e.result {
                            Ok(p) => {
                                format!("{:.1} s {}: {} way-points", e.time_s, e.blockage, p.len())
                            }
                            Err(m) => format!("{:.1} s {}: {m}", e.time_s, e.blockage),
                        })
                        .collect()
                }),
            };
        }
    }
}

#[test]
fn without_replanning_the_pilot_cannot_pass_the_closure() {
    let s = scenario();
    for seed in [s.seed, 1, 3, 7] {
        let r = run(&s, false, seed);
        eprintln!(
            "without: arrived {} collisions {} t {:.1} max x {:.2} max y {:.2}",
            r.arrived, r.collisions, r.time_s, r.max_x, r.max_y
        );
        assert!(!r.arrived);
        // It never got past the closure (x = 6).
        assert!(r.max_x < 6.0);
    }
}

#[test]
fn with_replanning_the_robot_turns_back_and_takes_the_other_route() {
    let s = scenario();
    // Every sonar seed 1–10 reaches the goal. Before the turn back pivoted
    // about a standing track and let the tracks settle (docs/replanning.md)
    // seeds 1, 4, 6, 9 and 10 came round through the upper corridor too,
    // but with their dead-reckoned heading 10–20° off after the
    // counter-rotating turn (encoders count pulses without a direction):
    // they stopped short of the goal or hunted for it.
    for seed in 1..=10 {
        let r = run(&s, true, seed);
        eprintln!(
            "with: arrived {} collisions {} t {:.1} max x {:.2} max y {:.2} replans {}",
            r.arrived, r.collisions, r.time_s, r.max_x, r.max_y, r.replans
        );
        eprintln!("{:#?}", r.events);
        assert!(r.arrived, "did not reach the goal");
        assert_eq!(r.collisions, 0);
        // Truly there: within the mission's 0.3 m goal tolerance.
        assert!(r.goal_error_m < 0.3, "goal error {:.2} m", r.goal_error_m);
        assert!(r.replans >= 1);
        // It went round through the upper corridor (above the block, y > 5.8).
        assert!(r.max_y > 5.8, "max y {}", r.max_y);
        // And came down the far side, past the closure, to the goal's end.
        // (Arrival is the robot's own judgement, on its dead-reckoned pose;
        // the detour's odometry drift is in docs/replanning.md.)
        assert!(r.max_x > 10.0, "max x {}", r.max_x);
    }
}
