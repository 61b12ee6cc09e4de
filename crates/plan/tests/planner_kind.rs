//! The planner vocabulary is the scenario's: one `PlannerKind`, owned by
//! the world crate, used by the planners without conversion.

use fuzzynav_plan::planner::{build_planner, parameter_names, planner_from_settings, PlannerKind};
use fuzzynav_world::Scenario;

const SCENE: &str = r#"
goal = [4.0, 3.0]
[arena]
width = 5.0
height = 4.0
[robot]
start = { x = 1.0, y = 1.0, heading = 0 }
[planner]
name = "theta"
"#;

#[test]
fn a_scenarios_planner_name_is_the_planners_kind() {
    let s = Scenario::from_toml_str(SCENE, "t.toml").unwrap();
    // The scenario's value is passed straight on: same type, no `.into()`.
    let kind: PlannerKind = s.planner.name;
    assert_eq!(kind, PlannerKind::Theta);
    let p = planner_from_settings(kind, &s.planner, s.seed, true).unwrap();
    assert_eq!(p.name(), build_planner(kind, &[]).unwrap().name());
    let world_kind: fuzzynav_world::PlannerKind = PlannerKind::Quadtree;
    assert_eq!(world_kind.name(), "quadtree");
}

#[test]
fn every_kind_has_one_name_that_files_and_the_command_line_share() {
    for k in PlannerKind::ALL {
        assert_eq!(PlannerKind::from_name(k.name()), Some(k));
        assert_eq!(k.name().parse::<PlannerKind>(), Ok(k));
        assert_eq!(format!(" {} ", k.name().to_uppercase()).parse(), Ok(k));
        assert_eq!(k.to_string(), k.name());
        assert!(build_planner(k, &[]).is_ok(), "{k} builds with defaults");
        assert!(parameter_names(k).contains(&"max_iterations"));
    }
    let complete: Vec<&str> = PlannerKind::ALL
        .into_iter()
        .filter(|k| k.is_complete())
        .map(|k| k.name())
        .collect();
    assert_eq!(complete, ["visibility", "grid", "theta", "quadtree"]);
    let e = "astar".parse::<PlannerKind>().unwrap_err();
    assert!(e.to_string().contains("unknown planner `astar`"), "{e}");
    assert!(e.to_string().contains("warren, visibility"), "{e}");
}

#[test]
fn an_absurd_time_limit_is_a_parameter_error_not_a_panic() {
    // 1e300 s is no `Duration`: `from_secs_f64` panicked on it.
    for v in [1e300, f64::INFINITY, f64::NAN, 0.0, -1.0] {
        let e = build_planner(PlannerKind::Visibility, &[("time_limit".into(), v)])
            .err()
            .unwrap_or_else(|| panic!("time_limit = {v} accepted"));
        assert!(e.to_string().contains("`time_limit`"), "{e}");
        assert!(e.to_string().len() < 120, "{e}");
    }
    assert!(build_planner(PlannerKind::Visibility, &[("time_limit".into(), 3600.0)]).is_ok());
}
