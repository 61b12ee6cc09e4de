//! The limits of `fuzzynav_world::limits`: absurd but finite numbers, huge
//! counts and control characters are refused at validation, each with its
//! place — the inputs of issue #15 that used to pass and then panic,
//! vanish from the map or run for ever.

use fuzzynav_world::limits::*;
use fuzzynav_world::{Scenario, ScenarioError};
use std::time::{Duration, Instant};

const BASE: &str = r#"
goal = [4.0, 3.0]
[arena]
width = 5.0
height = 4.0
[robot]
start = { x = 1.0, y = 1.0, heading = 0 }
"#;

fn load(text: &str) -> Result<Scenario, ScenarioError> {
    Scenario::from_toml_str(text, "t.toml")
}

/// The error text, which must name `key` at the line holding `needle`.
fn refused_at(text: &str, key: &str, needle: &str) -> String {
    let err = load(text).expect_err("should be refused").to_string();
    let line = text
        .lines()
        .position(|l| l.contains(needle))
        .expect("needle in text")
        + 1;
    assert!(
        err.contains(&format!("t.toml:{line}:")) && err.contains(key),
        "expected {key} at line {line}: {err}"
    );
    err
}

fn obstacle(table: &str, shape: &str) -> String {
    let motion = if table == "moving" {
        "velocity = [0.1, 0.0]\n"
    } else {
        ""
    };
    format!("{BASE}[[{table}]]\nid = \"o\"\n{shape}\n{motion}")
}

#[test]
fn rectangles_of_absurd_size_are_refused_in_every_table() {
    // Issue #15 item 9: these panicked in check/plan/draw/run (ZeroArea,
    // i_overlay CoordinatesOutOfRange); item 10: these vanished.
    let shapes = [
        "rectangle = { center = [2.5, 2.0], size = [1.0, 1e308] }",
        "rectangle = { center = [2.5, 2.0], size = [1.0, 1e300] }",
        "rectangle = { center = [2.5, 2.0], size = [1e308, 0.5] }",
        "rectangle = { center = [2.5, 2.0], size = [1.0, 1e10] }",
        "rectangle = { center = [2.5, 2.0], size = [1e308, 1e308], angle = 45 }",
        "rectangle = { center = [2.5, 2.0], size = [1e-300, 1e-300] }",
        "rectangle = { center = [1e308, 1.0], size = [1.0, 1.0] }",
    ];
    for table in ["known", "unmapped", "moving"] {
        for shape in shapes {
            let text = obstacle(table, shape);
            let err = refused_at(&text, &format!("{table}[0].rectangle"), "rectangle =");
            assert!(
                err.contains("out of range") || err.contains("beyond ±10000 m"),
                "{err}"
            );
            assert!(err.len() < 400, "{err}");
        }
    }
}

#[test]
fn circles_and_polygons_beyond_the_limits_are_refused() {
    for table in ["known", "unmapped", "moving"] {
        for (shape, key) in [
            (
                "circle = { center = [2.5, 2.0], radius = 1e-300 }",
                "circle.radius",
            ),
            (
                "circle = { center = [2.5, 2.0], radius = 1e300 }",
                "circle.radius",
            ),
            (
                "circle = { center = [2.5, 1e9], radius = 1.0 }",
                "circle.center",
            ),
            ("circle = { center = [9999.5, 2.0], radius = 1.0 }", "] "),
            ("polygon = [[0, 0], [1e10, 0], [1e10, 1]]", "polygon[1]"),
        ] {
            let text = obstacle(table, shape);
            let key = if key == "] " {
                format!("{table}[0].circle: the circle reaches")
            } else {
                format!("{table}[0].{key}")
            };
            refused_at(
                &text,
                &key,
                if shape.starts_with("circle") {
                    "circle ="
                } else {
                    "polygon ="
                },
            );
        }
    }
}

#[test]
fn a_sliver_polygon_is_refused_as_degenerate() {
    // 1e-9 m thick: the clipper's grid flattens it and growth drops it.
    let text = obstacle(
        "known",
        "polygon = [[1.0, 1.0], [4.0, 3.0], [4.0, 3.000000001]]",
    );
    let err = refused_at(&text, "known[0].polygon", "polygon =");
    assert!(err.contains("degenerate"), "{err}");
}

#[test]
fn every_obstacle_outside_the_arena_is_an_error_moving_ones_too() {
    for table in ["known", "unmapped", "moving"] {
        let text = obstacle(table, "circle = { center = [50.0, 50.0], radius = 1.0 }");
        let err = refused_at(&text, &format!("{table}[0]"), &format!("[[{table}]]"));
        assert!(err.contains("entirely outside"), "{err}");
    }
}

#[test]
fn a_huge_arena_and_absurd_robot_and_planner_values_are_refused() {
    let cases = [
        (BASE.replace("width = 5.0", "width = 1e9"), "arena.width", "width ="),
        (BASE.replace("height = 4.0", "height = 0.0001"), "arena.height", "height ="),
        (
            format!("{BASE}max_speed = 1e300\n"),
            "robot.max_speed",
            "max_speed",
        ),
        (
            format!("{BASE}radius = 1e300\n"),
            "robot.radius",
            "radius",
        ),
        (
            format!("{BASE}footprint = {{ length = 1e6, width = 0.2 }}\ntrack_width = 0.1\n"),
            "robot.footprint.length",
            "footprint",
        ),
        (
            format!("{BASE}[planner]\nmargin = 1e300\n"),
            "planner.margin",
            "margin",
        ),
        (
            format!("{BASE}[planner]\nresolution = 1e-300\n"),
            "planner.resolution",
            "resolution",
        ),
        (
            format!("{BASE}[planner]\nchord_error = 1e-9\n"),
            "planner.chord_error",
            "chord_error",
        ),
        (
            format!("{BASE}[[moving]]\nid = \"m\"\ncircle = {{ center = [3.0, 3.0], radius = 0.2 }}\nvelocity = [1e300, 0.0]\n"),
            "moving[0].velocity",
            "velocity",
        ),
        (
            format!("{BASE}[[moving]]\nid = \"m\"\ncircle = {{ center = [3.0, 3.0], radius = 0.2 }}\nwaypoints = [[1e300, 0.0]]\nspeed = 0.1\n"),
            "moving[0].waypoints[0]",
            "waypoints",
        ),
    ];
    for (text, key, needle) in &cases {
        refused_at(text, key, needle);
    }
}

#[test]
fn values_at_the_limits_are_accepted() {
    let text = format!(
        "{}[[known]]\nid = \"thin\"\nrectangle = {{ center = [2.5, 3.5], size = [{MIN_SIZE}, 0.5] }}\n[[known]]\nid = \"dot\"\ncircle = {{ center = [4.5, 0.5], radius = {MIN_SIZE} }}\n[planner]\nresolution = {MIN_RESOLUTION}\nchord_error = {MIN_CHORD_ERROR}\n",
        BASE.replace("width = 5.0", &format!("width = {MAX_ARENA_SIDE}"))
    );
    let s = load(&text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.known.len(), 2);
}

#[test]
fn huge_polygons_are_refused_quickly_by_count() {
    // Issue #15 item 11: a 10⁵-vertex star as a known obstacle kept
    // `check` busy past 60 s (3.1 GB).
    // (The 10⁶-vertex file, slow only to parse, is in the CLI test.)
    for n in [100_000usize, MAX_POLYGON_VERTICES + 1] {
        let pts: Vec<String> = (0..n)
            .map(|i| {
                let a = i as f64 / n as f64 * std::f64::consts::TAU;
                let r = if i % 2 == 0 { 1.0 } else { 0.5 };
                format!("[{:.9}, {:.9}]", 2.5 + r * a.cos(), 2.0 + r * a.sin())
            })
            .collect();
        let text = format!(
            "{BASE}[[known]]\nid = \"star\"\npolygon = [{}]\n",
            pts.join(", ")
        );
        let t0 = Instant::now();
        let err = refused_at(&text, "known[0].polygon", "polygon =");
        assert!(err.contains(&format!("a polygon of {n} vertices")), "{err}");
        assert!(t0.elapsed() < Duration::from_secs(20), "{:?}", t0.elapsed());
    }
}

#[test]
fn too_many_vertices_or_obstacles_in_all_are_refused() {
    let mut text = BASE.to_string();
    // 11 polygons of 1000 vertices: each allowed, together too many.
    for k in 0..11 {
        let pts: Vec<String> = (0..1000)
            .map(|i| {
                let a = i as f64 / 1000.0 * std::f64::consts::TAU;
                format!(
                    "[{:.6}, {:.6}]",
                    20.0 + 3.0 * k as f64 + a.cos(),
                    20.0 + a.sin()
                )
            })
            .collect();
        text += &format!(
            "[[unmapped]]\nid = \"p{k}\"\npolygon = [{}]\n",
            pts.join(", ")
        );
    }
    let text = text
        .replace("width = 5.0", "width = 60.0")
        .replace("height = 4.0", "height = 30.0");
    let err = load(&text).expect_err("too many vertices").to_string();
    assert!(
        err.contains(&format!("more than {MAX_TOTAL_VERTICES} vertices in all")),
        "{err}"
    );

    let mut text = BASE.replace("width = 5.0", "width = 500.0");
    for k in 0..=MAX_OBSTACLES {
        text += &format!(
            "[[unmapped]]\nid = \"c{k}\"\ncircle = {{ center = [{}.5, 3.5], radius = 0.1 }}\n",
            10 + k / 3
        );
    }
    let err = load(&text).expect_err("too many obstacles").to_string();
    assert!(err.contains(&format!("at most {MAX_OBSTACLES}")), "{err}");
    assert!(
        err.contains(&format!(
            "unmapped[{MAX_OBSTACLES}]: {} obstacles",
            MAX_OBSTACLES + 1
        )),
        "{err}"
    );
}

#[test]
fn control_characters_in_names_and_ids_are_refused_with_their_place() {
    // Issue #15 item 13: `name = "ctl\u0001name"` passed check, and the run
    // failed at the very end writing its SVG, losing every result.
    let cases = [
        (
            format!("name = \"ctl\\u0001name\"\n{BASE}"),
            "name: the scenario's name holds the control character U+0001 at character 4",
            "name =",
        ),
        (
            obstacle("known", "circle = { center = [2.5, 2.0], radius = 0.2 }")
                .replace("id = \"o\"", "id = \"o\\u001b[31m\""),
            "known[0].id: the id holds the control character U+001B at character 2",
            "id =",
        ),
        (
            format!("description = \"bell\\u0007\"\n{BASE}"),
            "description: the description holds the control character U+0007",
            "description",
        ),
        (
            format!(
                "{BASE}[[robot.pods]]\nname = \"f\\u0000\"\nx = 0.15\ny = 0.0\ndirection = 0\n"
            ),
            "robot.pods[0].name: pod name holds the control character U+0000",
            "name = \"f",
        ),
    ];
    for (text, what, needle) in &cases {
        refused_at(text, what, needle);
    }
    // Line breaks and tabs are fine in the free-text description.
    assert!(load(&format!(
        "description = \"two\\nlines\\tand a tab\"\n{BASE}"
    ))
    .is_ok());
}
