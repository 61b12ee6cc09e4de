//! `fuzzynav plan` and `fuzzynav bench grid|anyangle|planners|link` from the
//! outside: exit codes, output, files written (or not).

use std::path::PathBuf;
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fuzzynav"))
}

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// The conformance folder; tests that need it call [`no_data`] first.
fn conformance() -> PathBuf {
    fuzzynav_fuzzy::conformance::root()
}

/// True (after a note) when the Moving AI data is absent and not required
/// (`FUZZYNAV_CONFORMANCE` unset): the test then skips.
fn no_data() -> bool {
    fuzzynav_fuzzy::conformance::for_test("movingai").is_none()
}

fn run(cmd: &mut Command) -> (Output, String, String) {
    let out = cmd.output().expect("binary runs");
    let so = String::from_utf8_lossy(&out.stdout).to_string();
    let se = String::from_utf8_lossy(&out.stderr).to_string();
    (out, so, se)
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fuzzynav-cli-plan-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn plan_prints_waypoints_length_and_time() {
    let (out, so, se) = run(bin()
        .arg("plan")
        .arg(root().join("scenarios/example.toml"))
        .args(["--planner", "visibility"]));
    assert!(out.status.success(), "{se}");
    assert!(so.starts_with("visibility: "), "{so}");
    assert!(so.contains("length") && so.contains(" ms"), "{so}");
    assert!(
        so.lines().filter(|l| l.starts_with("  ")).count() >= 2,
        "{so}"
    );
}

#[test]
fn plan_all_draws_every_planner() {
    let f = tmp("all.svg");
    let (out, so, se) = run(bin()
        .arg("plan")
        .arg(root().join("scenarios/example.toml"))
        .arg("--all")
        .arg("--out")
        .arg(&f));
    assert!(out.status.success(), "{se}");
    let svg = std::fs::read_to_string(&f).unwrap();
    for name in [
        "warren",
        "visibility",
        "grid",
        "theta",
        "potential",
        "quadtree",
    ] {
        assert!(so.contains(&format!("{name}:")), "{so}");
        assert!(svg.contains(&format!(">{name}: ")), "{name} panel missing");
    }
}

#[test]
fn plan_json_is_parseable() {
    let (out, so, se) = run(bin()
        .arg("plan")
        .arg(root().join("scenarios/example.toml"))
        .args(["--planner", "grid", "--set", "resolution=0.1", "--json"]));
    assert!(out.status.success(), "{se}");
    let v: serde_json::Value = serde_json::from_str(&so).unwrap();
    assert_eq!(v["plans"][0]["planner"], "grid");
    assert!(v["plans"][0]["length"].as_f64().unwrap() > 6.0);
}

#[test]
fn bad_input_fails_with_one_message_and_writes_nothing() {
    let f = tmp("never.svg");
    let (out, _, se) = run(bin()
        .arg("plan")
        .arg(root().join("scenarios/example.toml"))
        .args(["--planner", "dijkstra", "--out"])
        .arg(&f));
    assert!(!out.status.success());
    assert!(se.contains("unknown planner `dijkstra`"), "{se}");
    assert!(!f.exists());
    let (out, _, se) = run(bin()
        .arg("plan")
        .arg(root().join("scenarios/example.toml"))
        .args(["--planner", "grid", "--set", "resolutoin=0.1"]));
    assert!(!out.status.success());
    assert!(se.contains("resolutoin"), "{se}");
    let (out, _, se) = run(bin()
        .arg("plan")
        .arg(root().join("scenarios/example.toml"))
        .args(["--svg", "figure.txt"]));
    assert!(!out.status.success());
    assert!(se.contains("figure.txt"), "{se}");
}

#[test]
fn bench_grid_reports_zero_mismatches_on_moving_ai() {
    if no_data() {
        return;
    }
    let d = conformance().join("movingai");
    let (out, so, se) = run(bin()
        .args(["bench", "grid"])
        .arg(d.join("arena.map"))
        .arg(d.join("arena.map.scen"))
        .arg("--json"));
    assert!(out.status.success(), "{se}");
    let v: serde_json::Value = serde_json::from_str(&so).unwrap();
    assert_eq!(v["mismatches"], 0);
    assert_eq!(v["problems"], 130);
    assert!(v["time_per_problem_us"]["median"].as_f64().unwrap() > 0.0);
}

#[test]
fn bench_grid_fails_on_a_wrong_optimal_length_and_names_bad_lines() {
    if no_data() {
        return;
    }
    let d = conformance().join("movingai");
    let scen = tmp("wrong.scen");
    std::fs::write(
        &scen,
        "version 1\n0\tarena.map\t49\t49\t19\t26\t19\t29\t3.5\n",
    )
    .unwrap();
    let (out, so, _) = run(bin()
        .args(["bench", "grid"])
        .arg(d.join("arena.map"))
        .arg(&scen));
    assert!(!out.status.success());
    assert!(so.contains("1 mismatches") && so.contains("line 2"), "{so}");
    std::fs::write(&scen, "version 1\n0\tarena.map\t49\t49\t19\t26\t19\n").unwrap();
    let (out, _, se) = run(bin()
        .args(["bench", "grid"])
        .arg(d.join("arena.map"))
        .arg(&scen));
    assert!(!out.status.success());
    assert!(se.contains("wrong.scen:2:"), "{se}");
}

#[test]
fn bench_anyangle_matches_the_reference_lengths() {
    if no_data() {
        return;
    }
    let d = conformance();
    let (out, so, se) = run(bin()
        .args(["bench", "anyangle"])
        .arg(d.join("movingai/arena.map"))
        .arg(d.join("anyangle/arena_euclid_vs_octile.tsv"))
        .arg("--json"));
    assert!(out.status.success(), "{se}");
    let v: serde_json::Value = serde_json::from_str(&so).unwrap();
    assert_eq!(v["mismatches"], 0);
    assert_eq!(v["problems"], 160);
    // And on a .scen: never longer than the octile optimum.
    let (out, so, se) = run(bin()
        .args(["bench", "anyangle"])
        .arg(d.join("movingai/arena.map"))
        .arg(d.join("movingai/arena.map.scen")));
    assert!(out.status.success(), "{se}");
    assert!(so.contains("0 mismatches"), "{so}");
}

#[test]
fn bench_planners_covers_every_planner_and_scene_kind() {
    let (out, so, se) = run(bin().args(["bench", "planners", "--n", "6", "--seed", "3", "--json"]));
    assert!(out.status.success(), "{se}");
    let v: serde_json::Value = serde_json::from_str(&so).unwrap();
    let planners = v["planners"].as_array().unwrap();
    assert_eq!(planners.len(), 6);
    let vis = planners
        .iter()
        .find(|p| p["planner"] == "visibility")
        .unwrap();
    assert_eq!(vis["success_rate"], 1.0);
    assert_eq!(vis["length_ratio"]["max"], 1.0);
    assert_eq!(vis["success_by_scene"].as_object().unwrap().len(), 6);
}

/// A room cut in two by a known wall: start on one side, goal on the other.
fn unreachable_scenario() -> PathBuf {
    let f = tmp("unreachable.toml");
    std::fs::write(
        &f,
        r#"name = "cut in two"
goal = [5.0, 2.0]
[arena]
width = 6.0
height = 4.0
[robot]
start = { x = 1.0, y = 2.0, heading = 0 }
[[known]]
id = "partition"
rectangle = { center = [3.0, 2.0], size = [0.2, 4.0] }
"#,
    )
    .unwrap();
    f
}

#[test]
fn a_failed_plan_is_said_once_and_fails_the_command() {
    let f = unreachable_scenario();
    let (out, so, se) = run(bin().arg("plan").arg(&f).args(["--planner", "visibility"]));
    assert!(!out.status.success());
    assert!(
        !so.contains("no path"),
        "the error went to stdout too: {so}"
    );
    assert_eq!(se.matches("no path").count(), 1, "{se}");
    // `--all`: one line per planner, and the command fails when none found
    // a path.
    let (out, so, se) = run(bin().arg("plan").arg(&f).arg("--all"));
    assert!(!out.status.success(), "{so}");
    for name in [
        "warren",
        "visibility",
        "grid",
        "theta",
        "potential",
        "quadtree",
    ] {
        assert_eq!(
            so.matches(&format!("{name}: failed")).count(),
            1,
            "{name}: {so}"
        );
    }
    assert!(se.contains("no planner found a path"), "{se}");
    assert_eq!(se.lines().count(), 1, "{se}");
}

#[test]
fn check_refuses_a_goal_no_planner_reaches() {
    let f = unreachable_scenario();
    let (out, so, se) = run(bin().arg("check").arg(&f));
    assert!(!out.status.success(), "{so}");
    assert!(se.contains("the goal cannot be reached"), "{se}");
    assert!(!so.contains("ok"), "{so}");
    // The example is reachable, and `--json` says how.
    let (out, so, se) = run(bin()
        .arg("check")
        .arg(root().join("scenarios/example.toml"))
        .arg("--json"));
    assert!(out.status.success(), "{se}");
    let v: serde_json::Value = serde_json::from_str(&so).unwrap();
    assert_eq!(v["ok"], true);
    assert!(v["path"]["length"].as_f64().unwrap() > 6.0, "{so}");
}

#[test]
fn bench_link_json_has_every_cell_and_a_clean_channel_loses_nothing() {
    let (out, so, se) = run(bin().args(["bench", "link", "--messages", "2", "--json"]));
    assert!(out.status.success(), "{se}");
    let v: serde_json::Value = serde_json::from_str(&so).expect("one JSON object");
    assert_eq!(v["limit_bit_s"], 960.0);
    let cells = v["cells"].as_array().unwrap();
    // 3 channels × 3 payloads × 4 protocol settings.
    assert_eq!(cells.len(), 36);
    for c in cells {
        assert_eq!(
            c["completed"].as_u64().unwrap() + c["failed"].as_u64().unwrap(),
            2,
            "{c}"
        );
        let f = c["fraction_of_limit"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&f), "{c}");
        // Both protocols carry every path over a clean line (v1 up to the
        // thesis's 200 points, non-negative coordinates).
        if c["channel"] == "clean" {
            assert_eq!(c["failed"], 0, "{c}");
            assert_eq!(c["corrupt_accepted"], 0, "{c}");
            assert!(f > 0.5, "{c}");
        }
    }
}
