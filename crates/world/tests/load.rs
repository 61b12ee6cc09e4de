//! Loading scenario files: the example, and every kind of bad input.

use fuzzynav_world::{Location, Motion, PlannerKind, Scenario};

const BASE: &str = r#"
goal = [4.0, 3.0]
[arena]
width = 5.0
height = 4.0
[robot]
start = { x = 1.0, y = 1.0, heading = 0 }
"#;

fn load(text: &str) -> Result<Scenario, fuzzynav_world::ScenarioError> {
    Scenario::from_toml_str(text, "t.toml")
}

/// The single problem's message, with its location.
fn one_problem(text: &str) -> (String, Option<Location>) {
    let err = load(text).expect_err("should be rejected");
    let p = err.problems();
    assert_eq!(p.len(), 1, "expected one problem, got: {err}");
    (err.to_string(), p[0].location)
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .expect("needle in text")
        + 1
}

#[test]
fn the_example_scenario_loads() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/example.toml");
    let s = Scenario::load(path).unwrap();
    assert_eq!(s.name, "example");
    assert_eq!(s.known.len(), 3);
    assert_eq!(s.unmapped.len(), 1);
    assert_eq!(s.moving.len(), 1);
    assert_eq!(s.planner.name, PlannerKind::Warren);
    assert_eq!(
        s.robot
            .pods
            .iter()
            .map(|p| p.name.as_str())
            .collect::<Vec<_>>(),
        ["left", "front", "right"]
    );
    assert!((s.robot.start.theta - 30f64.to_radians()).abs() < 1e-12);
    assert!((s.sim.specular_angle - 30f64.to_radians()).abs() < 1e-12);
    assert!(matches!(s.moving[0].motion, Motion::Waypoints { .. }));
}

#[test]
fn defaults_are_the_tag_robot() {
    let s = load(BASE).unwrap();
    assert_eq!(s.robot.track_width, 0.205);
    assert_eq!(s.robot.max_speed, 0.28);
    assert!((s.robot.radius - (0.15f64.hypot(0.13))).abs() < 1e-12);
    let front = &s.robot.pods[1];
    assert_eq!(front.position, fuzzynav_geom::Vec2::new(0.15, 0.0));
    assert_eq!(s.goal(), fuzzynav_geom::Vec2::new(4.0, 3.0));
}

#[test]
fn a_ring_of_sixteen_pods_sits_on_the_footprint() {
    let s = load(&BASE.replace(
        "heading = 0 }",
        "heading = 0 }\npods = { ring = 16, range = 3.0 }",
    ))
    .unwrap();
    assert_eq!(s.robot.pods.len(), 16);
    for p in &s.robot.pods {
        assert!(s.robot.footprint.distance_to_boundary(p.position) < 1e-9);
        assert_eq!(p.range, 3.0);
    }
}

#[test]
fn unknown_keys_are_rejected_with_their_line() {
    let text = BASE.replace("height = 4.0", "height = 4.0\nhieght = 4.0");
    let (msg, loc) = one_problem(&text);
    assert!(msg.contains("unknown field `hieght`"), "{msg}");
    assert_eq!(loc.unwrap().line, line_of(&text, "hieght"));
}

#[test]
fn self_intersecting_polygon_names_the_vertex() {
    let text =
        format!("{BASE}[[known]]\nid = \"bow\"\npolygon = [[2, 2], [3, 3], [3, 2], [2, 3]]\n");
    let (msg, loc) = one_problem(&text);
    assert!(msg.contains("known[0].polygon[2]"), "{msg}");
    assert!(msg.contains("crosses itself"), "{msg}");
    assert!(msg.contains("hint:"), "{msg}");
    assert_eq!(loc.unwrap().line, line_of(&text, "polygon ="));
}

#[test]
fn degenerate_and_short_polygons() {
    let (msg, _) = one_problem(&format!(
        "{BASE}[[known]]\nid = \"a\"\npolygon = [[2, 2], [3, 3]]\n"
    ));
    assert!(msg.contains("at least 3 vertices"), "{msg}");
    let (msg, _) = one_problem(&format!(
        "{BASE}[[known]]\nid = \"a\"\npolygon = [[2, 2], [3, 2], [4, 2]]\n"
    ));
    assert!(msg.contains("no area"), "{msg}");
}

#[test]
fn non_finite_numbers_are_rejected() {
    let text = BASE.replace("width = 5.0", "width = inf");
    let (msg, loc) = one_problem(&text);
    assert!(
        msg.contains("arena.width") && msg.contains("NaN or infinite"),
        "{msg}"
    );
    assert_eq!(loc.unwrap().line, line_of(&text, "width = inf"));
    let (msg, _) = one_problem(&format!(
        "{BASE}[[known]]\nid = \"a\"\ncircle = {{ center = [nan, 2], radius = 1 }}\n"
    ));
    assert!(msg.contains("known[0].circle.center[0]"), "{msg}");
}

#[test]
fn negative_radius_and_duplicate_ids() {
    let text = format!(
        "{BASE}[[known]]\nid = \"a\"\ncircle = {{ center = [2, 2], radius = -1 }}\n[[unmapped]]\nid = \"a\"\ncircle = {{ center = [3, 3], radius = 0.1 }}\n"
    );
    let err = load(&text).unwrap_err();
    let msg = err.to_string();
    assert_eq!(err.problems().len(), 2, "{msg}");
    assert!(
        msg.contains("known[0].circle.radius: circle radius must be positive, got -1"),
        "{msg}"
    );
    assert!(
        msg.contains("unmapped[0].id: duplicate id `a` (already used by known[0])"),
        "{msg}"
    );
}

#[test]
fn start_and_goal_inside_obstacles_name_the_obstacle() {
    let crate_ =
        "[[known]]\nid = \"crate\"\nrectangle = { center = [2.5, 2.0], size = [1.0, 0.6] }\n";
    let (msg, _) =
        one_problem(&format!("{BASE}{crate_}").replace("goal = [4.0, 3.0]", "goal = [2.5, 2.0]"));
    assert!(
        msg.contains("goal lies inside known obstacle `crate`"),
        "{msg}"
    );
    // Just outside the crate, but inside its grown outline.
    let (msg, _) =
        one_problem(&format!("{BASE}{crate_}").replace("goal = [4.0, 3.0]", "goal = [3.1, 2.0]"));
    assert!(msg.contains("inside the grown obstacle `crate`"), "{msg}");
    let (msg, loc) =
        one_problem(&format!("{BASE}{crate_}").replace("x = 1.0, y = 1.0", "x = 2.2, y = 2.0"));
    assert!(
        msg.contains("robot.start: start lies inside known obstacle `crate`"),
        "{msg}"
    );
    assert_eq!(loc.unwrap().line, 7);
    let unm = "[[unmapped]]\nid = \"box\"\ncircle = { center = [4.0, 3.0], radius = 0.3 }\n";
    let (msg, _) = one_problem(&format!("{BASE}{unm}"));
    assert!(
        msg.contains("goal lies inside unmapped obstacle `box`"),
        "{msg}"
    );
}

#[test]
fn goal_outside_the_arena_and_near_walls() {
    let (msg, _) = one_problem(&BASE.replace("goal = [4.0, 3.0]", "goal = [6.0, 3.0]"));
    assert!(
        msg.contains("goal (6, 3) is outside the 5 × 4 m arena"),
        "{msg}"
    );
    let (msg, _) = one_problem(&BASE.replace("goal = [4.0, 3.0]", "goal = [4.9, 3.0]"));
    assert!(msg.contains("inside the grown wall"), "{msg}");
    let text = BASE.replace("goal = [4.0, 3.0]", "waypoints = [[2, 2], [9, 9]]");
    let (msg, _) = one_problem(&text);
    assert!(msg.contains("waypoints[1]: way-point (9, 9)"), "{msg}");
}

#[test]
fn meaningless_robot_and_sensor_parameters() {
    let with = |extra: &str| BASE.replace("heading = 0 }", &format!("heading = 0 }}\n{extra}"));
    let (msg, _) = one_problem(&with("track_width = 0"));
    assert!(
        msg.contains("robot.track_width: track width must be positive"),
        "{msg}"
    );
    let (msg, _) = one_problem(&with("track_width = 0.5"));
    assert!(msg.contains("wider than the footprint"), "{msg}");
    let (msg, _) = one_problem(&with("max_speed = -1"));
    assert!(msg.contains("top speed must be positive"), "{msg}");
    let (msg, _) = one_problem(&with("radius = 0.1"));
    assert!(msg.contains("does not enclose the footprint"), "{msg}");
    let pod = |p: &str| with(&format!("[[robot.pods]]\n{p}"));
    let (msg, loc) = one_problem(&pod("x = 0.15\ny = 0\ndirection = 0\nbeam_width = 360"));
    assert!(
        msg.contains("robot.pods[0].beam_width") && msg.contains("between 0° and 360°"),
        "{msg}"
    );
    assert!(loc.is_some());
    let (msg, _) = one_problem(&pod("x = 0.15\ny = 0\ndirection = 0\nrange = -2"));
    assert!(msg.contains("sonar range must be positive"), "{msg}");
    let (msg, _) = one_problem(&pod("x = 0.5\ny = 0\ndirection = 0"));
    assert!(msg.contains("outside the robot's footprint"), "{msg}");
    let (msg, _) = one_problem(&pod("x = 0.1\ny = 0\ndirection = 0\ncolour = 1"));
    assert!(msg.contains("unknown field `colour`"), "{msg}");
}

#[test]
fn planner_names_are_checked() {
    let (msg, loc) = one_problem(&format!("{BASE}[planner]\nname = \"dijkstra\"\n"));
    assert!(
        msg.contains("unknown planner `dijkstra`") && msg.contains("warren, visibility"),
        "{msg}"
    );
    assert!(loc.is_some());
}

#[test]
fn syntax_errors_have_a_location() {
    let (msg, loc) = one_problem("goal = [1, 2\n[arena]\n");
    assert!(msg.starts_with("t.toml:"), "{msg}");
    assert!(loc.is_some());
}

#[test]
fn moving_obstacles_follow_their_waypoints() {
    let text = format!(
        "{BASE}[[moving]]\nid = \"w\"\ncircle = {{ center = [1, 3], radius = 0.1 }}\nwaypoints = [[3, 3]]\nspeed = 0.5\nrepeat = \"reverse\"\n"
    );
    let s = load(&text).unwrap();
    let m = &s.moving[0];
    let at = |t: f64| m.shape_at(t).centroid();
    assert!((at(2.0) - fuzzynav_geom::Vec2::new(2.0, 3.0)).length() < 1e-9);
    assert!((at(4.0) - fuzzynav_geom::Vec2::new(3.0, 3.0)).length() < 1e-9);
    assert!((at(6.0) - fuzzynav_geom::Vec2::new(2.0, 3.0)).length() < 1e-9);
    let (msg, _) = one_problem(&format!(
        "{BASE}[[moving]]\nid = \"w\"\ncircle = {{ center = [1, 3], radius = 0.1 }}\n"
    ));
    assert!(
        msg.contains("exactly one of `velocity` or `waypoints`"),
        "{msg}"
    );
}

/// The annotated example in docs/scenario.md, as a user would copy it.
fn docs_example() -> (String, String) {
    let doc = include_str!("../../../docs/scenario.md");
    let after = doc
        .split_once("## Annotated example")
        .expect("docs/scenario.md has an annotated example")
        .1;
    let block = after
        .split_once("```toml\n")
        .expect("the example is a ```toml block")
        .1
        .split_once("```")
        .expect("the block is closed")
        .0;
    (doc.to_string(), block.to_string())
}

#[test]
fn the_annotated_example_in_the_docs_loads() {
    let (_, block) = docs_example();
    let s = Scenario::from_toml_str(&block, "docs/scenario.md")
        .unwrap_or_else(|e| panic!("the docs example does not load:\n{e}"));
    assert_eq!(s.name, "example");
    assert_eq!(s.known.len(), 3);
    assert_eq!(s.unmapped.len(), 1);
    assert_eq!(s.moving.len(), 1);
    // The example spells out every [sim] key with its default value.
    assert_eq!(s.sim, fuzzynav_world::SimSettings::default());
}

#[test]
fn every_sim_key_is_documented_in_the_scenario_reference() {
    let (doc, block) = docs_example();
    let keys = toml::Value::try_from(fuzzynav_world::SimSettings::default()).unwrap();
    let keys = keys.as_table().unwrap();
    assert!(keys.len() >= 18, "SimSettings has {} keys", keys.len());
    for key in keys.keys() {
        assert!(
            doc.contains(&format!("`sim.{key}`")),
            "docs/scenario.md's key table lacks `sim.{key}`"
        );
        assert!(
            block
                .lines()
                .any(|l| l.trim_start().starts_with(&format!("{key} ="))),
            "docs/scenario.md's annotated example lacks `{key}`"
        );
    }
}

#[test]
fn a_point_with_three_numbers_is_rejected_not_truncated() {
    let text =
        format!("{BASE}[[known]]\nid = \"box\"\npolygon = [[2, 1.5], [3, 1.5, 7], [3, 2.5]]\n");
    let (msg, loc) = one_problem(&text);
    assert!(
        msg.contains("known[0].polygon[1]") && msg.contains("two numbers [x, y], got 3"),
        "{msg}"
    );
    assert_eq!(loc.unwrap().line, line_of(&text, "polygon ="));
    let (msg, _) = one_problem(&BASE.replace("goal = [4.0, 3.0]", "goal = [4.0, 3.0, 0.0]"));
    assert!(msg.contains("goal: a point is two numbers"), "{msg}");
}

#[test]
fn a_physics_step_too_short_to_finish_is_rejected() {
    // 10⁻³⁰⁰ s passed the old (0, 0.2] check and made every run hang.
    for step in ["1e-300", "0.00001"] {
        let (msg, _) = one_problem(&format!("{BASE}[sim]\nphysics_step = {step}\n"));
        assert!(
            msg.contains("sim.physics_step") && msg.contains("[0.0001, 0.2]"),
            "{msg}"
        );
    }
    assert!(load(&format!("{BASE}[sim]\nphysics_step = 0.0001\n")).is_ok());
}

#[test]
fn extreme_numbers_are_written_compactly_in_messages() {
    // `{}` of 1e300 is a 301-digit number; the user typed `1e300`.
    let cases = [
        BASE.replace("goal = [4.0, 3.0]", "goal = [1e300, 3.0]"),
        BASE.replace("width = 5.0", "width = -1e300"),
        format!("{BASE}[planner]\nmargin = -1e300\n"),
        format!("{BASE}[sim]\nphysics_step = 1e300\n"),
        format!("{BASE}[[known]]\nid = \"r\"\nrectangle = {{ center = [1, 1], size = [-1e300, 1] }}\n"),
        format!("{BASE}[[known]]\nid = \"bow\"\npolygon = [[0, 0], [1e150, 1e150], [1e150, 0], [0, 1e150]]\n"),
    ];
    for text in &cases {
        let err = load(text).expect_err("rejected").to_string();
        assert!(
            // The bow tie's vertices are now refused as beyond the limits
            // before its crossing is looked for.
            err.contains("e300") || err.contains("(1e150, 1e150)"),
            "{err}"
        );
        assert!(!err.contains("00000000"), "number written in full: {err}");
        assert!(err.len() < 400, "{} chars: {err}", err.len());
    }
}

#[test]
fn an_empty_name_is_rejected_at_its_key() {
    let text = format!("name = \"\"\n{BASE}");
    let (msg, loc) = one_problem(&text);
    assert!(
        msg.starts_with("t.toml:1:8: name: the scenario's name is empty"),
        "{msg}"
    );
    assert_eq!(loc.map(|l| l.line), Some(1));
    let (msg, _) = one_problem(&format!("name = \"   \"\n{BASE}"));
    assert!(msg.contains("name is empty"), "{msg}");
    assert_eq!(
        load(&format!("name = \"lab\"\n{BASE}")).unwrap().name,
        "lab"
    );
    // Left out, the name is the file's.
    assert_eq!(load(BASE).unwrap().name, "t");

    let pods = format!("{BASE}[[robot.pods]]\nname = \"\"\nx = 0.1\ny = 0.0\ndirection = 0\n");
    let (msg, _) = one_problem(&pods);
    assert!(
        msg.contains("robot.pods[0].name: pod name is empty"),
        "{msg}"
    );
}

#[test]
fn an_angle_beyond_one_turn_is_rejected_at_its_key() {
    let text = BASE.replace("heading = 0", "heading = 1e300");
    let (msg, loc) = one_problem(&text);
    assert!(
        msg.contains("robot.start.heading: start heading 1e300° is more than one turn"),
        "{msg}"
    );
    let l = loc.expect("located");
    assert_eq!(l.line, line_of(&text, "heading = 1e300"));
    assert_eq!(
        l.column,
        text.lines().nth(l.line - 1).unwrap().find("1e300").unwrap() + 1
    );
    // Every heading within one turn either way is fine, and normalised.
    for h in ["-360", "-90", "270", "360", "359.9"] {
        let s = load(&BASE.replace("heading = 0", &format!("heading = {h}"))).unwrap();
        assert!(s.robot.start.theta.abs() <= std::f64::consts::PI, "{h}");
    }
    let rect = format!(
        "{BASE}[[known]]\nid = \"r\"\nrectangle = {{ center = [3, 1], size = [0.2, 0.2], angle = -720.5 }}\n"
    );
    let (msg, _) = one_problem(&rect);
    assert!(
        msg.contains("known[0].rectangle.angle: rectangle angle -720.5°"),
        "{msg}"
    );
    let pod = format!("{BASE}[[robot.pods]]\nx = 0.1\ny = 0.0\ndirection = 1e9\n");
    let (msg, _) = one_problem(&pod);
    assert!(
        msg.contains("robot.pods[0].direction: pod direction 1e9°"),
        "{msg}"
    );
}

#[test]
fn binary_data_and_folders_are_named_not_parsed() {
    let d = std::env::temp_dir().join(format!("fuzzynav-world-bin-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let f = d.join("garbage.toml");
    std::fs::write(&f, b"goal = [1, 2]\nname = \"a\xff\xfe\"\n").unwrap();
    let e = Scenario::load(&f).unwrap_err().to_string();
    assert!(
        e.ends_with(
            "garbage.toml:2:10: not a text file: byte 0xff at offset 23 is not UTF-8 (hint: a scenario is a TOML text file; see docs/scenario.md)"
        ),
        "{e}"
    );
    let e = Scenario::load(&d).unwrap_err().to_string();
    assert!(e.ends_with("it is a folder, not a file"), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn the_navigator_profile_is_read_and_an_unknown_one_is_refused() {
    use fuzzynav_world::Profile;
    assert_eq!(load(BASE).unwrap().navigator.profile, Profile::Fuzzynav);
    let thesis = format!("{BASE}[navigator]\nprofile = \"thesis\"\n");
    assert_eq!(load(&thesis).unwrap().navigator.profile, Profile::Thesis);
    let bad = format!("{BASE}[navigator]\nprofile = \"hunt\"\n");
    let (msg, at) = one_problem(&bad);
    assert!(
        msg.contains("navigator.profile") && msg.contains("`hunt`"),
        "{msg}"
    );
    assert_eq!(at.map(|l| l.line), Some(line_of(&bad, "hunt")));
    let unknown_key = format!("{BASE}[navigator]\nprofil = \"thesis\"\n");
    assert!(load(&unknown_key).is_err());
}
