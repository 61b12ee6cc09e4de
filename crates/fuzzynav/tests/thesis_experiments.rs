//! The thesis's experiments (ch. 5 §5, figs. 23–32), run end to end through
//! `fuzzynav run` with both profiles: plan on the known map, drive the
//! simulated Tag robot, and check what the thesis reports — which the
//! improved profile (`fuzzynav`) does throughout, and the thesis's own
//! system (`--profile thesis`) does except round unmapped obstacles, where
//! the simulator's specular drop-outs make it collide (docs/pilot.md,
//! "Reproducing the thesis's experiments").

use std::path::{Path, PathBuf};
use std::process::Command;

use fuzzynav_geom::{Segment, Vec2};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

struct Run {
    summary: serde_json::Value,
    rows: Vec<std::collections::HashMap<String, f64>>,
    modes: Vec<String>,
    path: Vec<Vec2>,
}

const PROFILES: [&str; 2] = ["fuzzynav", "thesis"];

fn run(scenario: &Path, tag: &str) -> Run {
    run_as(scenario, tag, "fuzzynav")
}

fn run_as(scenario: &Path, tag: &str, profile: &str) -> Run {
    let out = std::env::temp_dir().join(format!(
        "fuzzynav-thesis-{tag}-{profile}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&out);
    let status = Command::new(env!("CARGO_BIN_EXE_fuzzynav"))
        .arg("run")
        .arg(scenario)
        .args(["--profile", profile])
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .output()
        .expect("fuzzynav runs");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["profile"], profile, "{tag}");
    assert_eq!(
        status.status.success(),
        summary["reached"] == true,
        "{tag}: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (mut rows, mut modes) = (Vec::new(), Vec::new());
    for line in lines {
        let mut row = std::collections::HashMap::new();
        for (k, v) in header.iter().zip(line.split(',')) {
            if *k == "mode" {
                modes.push(v.to_string());
            } else if *k == "pose_source" {
                // Map matching's one text column (docs/outputs.md).
                continue;
            } else {
                row.insert(k.to_string(), v.parse::<f64>().unwrap());
            }
        }
        rows.push(row);
    }
    let path = summary["path"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| Vec2::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect();
    std::fs::remove_dir_all(&out).ok();
    Run {
        summary,
        rows,
        modes,
        path,
    }
}

/// Arc length along `path` of the path point nearest to `p`.
fn arc(path: &[Vec2], p: Vec2) -> f64 {
    let (mut best, mut s0, mut at) = (f64::INFINITY, 0.0, 0.0);
    for w in path.windows(2) {
        let seg = Segment::new(w[0], w[1]);
        let t = seg.closest_parameter(p);
        let d = seg.at(t).distance(p);
        if d < best {
            best = d;
            at = s0 + t * seg.length();
        }
        s0 += seg.length();
    }
    at
}

fn reached(r: &Run, tag: &str) {
    let s = &r.summary;
    assert_eq!(s["reached"], true, "{tag}: {}", s["outcome"]);
    assert_eq!(s["collisions"], 0, "{tag}");
    let goal_error = s["goal_error_m"].as_f64().unwrap();
    assert!(goal_error <= 0.2, "{tag}: {goal_error} m from the goal");
}

fn scenario(name: &str) -> PathBuf {
    root().join("scenarios").join(format!("{name}.toml"))
}

const ROOMS_AND_STARTS: [&str; 6] = [
    "fig23_room",
    "fig28_room",
    "fig29_room",
    "fig30_room",
    "fig31_start_145",
    "fig32_room_start_over_90",
];
const UNMAPPED: [&str; 4] = [
    "fig24_unmapped_box",
    "fig25_two_unmapped",
    "fig26_unmapped_box_room",
    "fig27_unmapped_cylinder",
];

#[test]
fn every_thesis_scenario_reaches_its_goal_without_collision() {
    for name in ROOMS_AND_STARTS.iter().chain(&UNMAPPED) {
        let r = run(&scenario(name), name);
        reached(&r, name);
    }
}

/// The thesis's own system reaches every goal where no unmapped obstacle
/// stands on the path, but collides with the unmapped boxes of figs.
/// 24–26 (the simulator's specular drop-outs: a lost echo drops K and the
/// path follower turns the robot into the box).
#[test]
fn the_thesis_profile_reaches_the_rooms_and_collides_with_unmapped_boxes() {
    for name in ROOMS_AND_STARTS {
        let r = run_as(&scenario(name), name, "thesis");
        reached(&r, &format!("{name} (thesis profile)"));
        // Beside known obstacles it swings further off the path than the
        // improved profile, which ignores the echoes the map explains.
        let thesis = r.summary["max_deviation_m"].as_f64().unwrap();
        let improved = run(&scenario(name), name).summary["max_deviation_m"]
            .as_f64()
            .unwrap();
        assert!(thesis + 0.01 >= improved, "{name}: {thesis} < {improved}");
    }
    for name in &UNMAPPED[..3] {
        let r = run_as(&scenario(name), name, "thesis");
        assert_eq!(r.summary["reached"], false, "{name}: now reached");
        assert_eq!(r.summary["outcome"]["kind"], "collided", "{name}");
        assert!(
            r.summary["outcome"]["obstacle"]
                .as_str()
                .unwrap()
                .contains("unmapped"),
            "{name}: {}",
            r.summary["outcome"]
        );
    }
}

/// The likely model assumption behind those collisions is the specular
/// model: with it off, the thesis's system passes each unmapped obstacle.
#[test]
fn without_specular_drop_outs_the_thesis_profile_passes_the_unmapped_obstacles() {
    for name in UNMAPPED {
        let text = std::fs::read_to_string(scenario(name)).unwrap();
        assert!(!text.contains("[sim]"), "{name} has its own [sim]");
        let file = std::env::temp_dir().join(format!(
            "fuzzynav-nospecular-{name}-{}.toml",
            std::process::id()
        ));
        std::fs::write(&file, format!("{text}\n[sim]\nspecular_angle = 90\n")).unwrap();
        let r = run_as(&file, &format!("{name}-nospecular"), "thesis");
        std::fs::remove_file(&file).ok();
        reached(&r, &format!("{name} (thesis profile, no specular model)"));
    }
}

/// Thesis: "the robot slows down slightly when going around an unexpected
/// obstacle", and once past it "the robot converged on the path once
/// again". Checked: mean V while passing below mean V on the approach, and
/// 1.5 m beyond the obstacle the robot is within 5 cm of the path (by its
/// own estimate, which is what the thesis's figures plot; the true
/// position within 10 cm, odometry drift included).
#[test]
fn slows_down_round_unmapped_obstacles_and_is_back_on_the_path_within_1_5_m() {
    for (name, profile) in UNMAPPED
        .iter()
        .flat_map(|n| PROFILES.iter().map(move |p| (*n, *p)))
    {
        let sc = fuzzynav_world::Scenario::load(scenario(name)).unwrap();
        let r = run_as(&scenario(name), name, profile);
        // The thesis profile slows down too, but collides in figs. 24–26
        // (above): only the slow-down is checked where it does not arrive.
        let arrived = r.summary["reached"] == true;
        if profile == "fuzzynav" {
            reached(&r, name);
        }
        let length = r.summary["path_length_m"].as_f64().unwrap();
        let along: Vec<f64> = r
            .rows
            .iter()
            .map(|row| arc(&r.path, Vec2::new(row["true_x_m"], row["true_y_m"])))
            .collect();
        let obstacles: Vec<f64> = sc
            .unmapped
            .iter()
            .map(|o| arc(&r.path, o.shape.centroid()))
            .collect();
        // How far along the path a run that collided got.
        let furthest = along.iter().copied().fold(0.0, f64::max);
        for (i, o) in sc.unmapped.iter().enumerate() {
            let s_obs = obstacles[i];
            if !arrived && s_obs - 1.0 >= furthest {
                // Collided before it came near this one.
                continue;
            }
            let next = obstacles
                .iter()
                .copied()
                .filter(|&s| s > s_obs)
                .fold(length, f64::min);
            let mean_v = |lo: f64, hi: f64| {
                let v: Vec<f64> = r
                    .rows
                    .iter()
                    .zip(&along)
                    .filter(|(_, &s)| s > lo && s < hi)
                    .map(|(row, _)| row["v"])
                    .collect();
                assert!(!v.is_empty(), "{name}: no cycles between {lo} and {hi} m");
                v.iter().sum::<f64>() / v.len() as f64
            };
            let approach = mean_v(s_obs - 3.0, s_obs - 1.5);
            let passing = mean_v(s_obs - 1.0, s_obs + 0.5);
            assert!(
                passing < 0.8 * approach,
                "{name}/{} ({profile}): V {passing:.1} while passing, {approach:.1} on the approach",
                o.id
            );
            if !arrived {
                continue;
            }
            let back = s_obs + 0.35 + 1.5;
            let upto = if next < length {
                next - 1.5
            } else {
                length - 0.3
            };
            let mut checked = 0;
            for ((row, &s), mode) in r.rows.iter().zip(&along).zip(&r.modes) {
                if s > back && s < upto && mode != "arrived" {
                    checked += 1;
                    assert!(
                        row["est_deviation_m"] < 0.05 && row["deviation_m"] < 0.10,
                        "{name}/{}: {:.3} m (estimate) / {:.3} m (true) off the path {:.2} m past the obstacle",
                        o.id,
                        row["est_deviation_m"],
                        row["deviation_m"],
                        s - s_obs
                    );
                }
            }
            assert!(
                checked > 3,
                "{name}/{}: too few cycles past the obstacle",
                o.id
            );
        }
    }
}

/// Thesis: from 145° (fig. 31) "initially there are much greater
/// deviations around the path before the robot converges".
#[test]
fn from_a_start_rotated_145_degrees_the_robot_converges() {
    for profile in PROFILES {
        let r = run_as(&scenario("fig31_start_145"), "fig31", profile);
        reached(&r, "fig31");
        let early = r.rows[..25]
            .iter()
            .map(|row| row["deviation_m"])
            .fold(0.0, f64::max);
        assert!(early > 0.1, "no initial excursion from 145°: {early}");
        // After the first 2.5 m along the path the robot stays within 5 cm.
        let length = r.summary["path_length_m"].as_f64().unwrap();
        for (row, mode) in r.rows.iter().zip(&r.modes) {
            let s = arc(&r.path, Vec2::new(row["true_x_m"], row["true_y_m"]));
            if s > 2.5 && s < length - 0.3 && mode != "arrived" {
                assert!(
                    row["est_deviation_m"] < 0.05,
                    "{profile}: {} m off at {s:.2} m",
                    row["est_deviation_m"]
                );
            }
        }
    }
}

/// Thesis: "where the initial orientation of the path from the robot is
/// less than about ninety degrees the controller converges on the path
/// very quickly with little or no deviation from the path."
#[test]
fn from_starts_under_90_degrees_the_robot_converges_with_little_deviation() {
    for (angle, profile) in [0, 30, 60, 85]
        .into_iter()
        .flat_map(|a| PROFILES.map(|p| (a, p)))
    {
        // Robot heading 0 (as in the thesis); the path leaves at `angle`.
        let a = f64::from(angle).to_radians();
        let (sx, sy) = (1.0, 1.0);
        let (gx, gy) = (sx + 7.0 * a.cos(), sy + 7.0 * a.sin());
        let text = format!(
            "name = \"start_{angle}\"\nseed = {angle}\ngoal = [{gx:.3}, {gy:.3}]\n\
             [arena]\nwidth = 10.0\nheight = 10.0\n\
             [robot]\nstart = {{ x = {sx}, y = {sy}, heading = 0 }}\n"
        );
        let file = std::env::temp_dir().join(format!(
            "fuzzynav-start-{angle}-{profile}-{}.toml",
            std::process::id()
        ));
        std::fs::write(&file, text).unwrap();
        let r = run_as(&file, &format!("start{angle}"), profile);
        std::fs::remove_file(&file).ok();
        reached(&r, &format!("start {angle}° ({profile})"));
        let max = r.summary["max_deviation_m"].as_f64().unwrap();
        assert!(
            max < 0.15,
            "start {angle}° ({profile}): deviated {max:.3} m"
        );
        // Converged within the first 1.5 m of path.
        for row in &r.rows {
            let s = arc(&r.path, Vec2::new(row["true_x_m"], row["true_y_m"]));
            if s > 1.5 && s < 6.5 {
                assert!(
                    row["est_deviation_m"] < 0.05,
                    "start {angle}° ({profile}): {} m at {s:.2} m",
                    row["est_deviation_m"]
                );
            }
        }
    }
}

#[test]
fn bad_input_stops_before_anything_is_written() {
    let out = std::env::temp_dir().join(format!("fuzzynav-bad-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    // Controllers that do not load.
    let o = Command::new(env!("CARGO_BIN_EXE_fuzzynav"))
        .args(["run", "--controller"])
        .arg(std::env::temp_dir())
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    // The file is named once, with the reason.
    assert_eq!(err.matches("tracing.fcl").count(), 1, "{err}");
    assert!(err.contains("cannot load the tracing rule base"), "{err}");
    assert!(!out.exists());
    // No path: the goal walled off by a known obstacle across the room.
    let file = std::env::temp_dir().join(format!("fuzzynav-nopath-{}.toml", std::process::id()));
    std::fs::write(
        &file,
        "goal = [7.0, 2.0]\n[arena]\nwidth = 8.0\nheight = 4.0\n[robot]\nstart = { x = 1.0, y = 2.0, heading = 0 }\n\
         [planner]\nname = \"visibility\"\n[[known]]\nid = \"wall\"\nrectangle = { center = [4.0, 2.0], size = [0.4, 4.0] }\n",
    )
    .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_fuzzynav"))
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    std::fs::remove_file(&file).ok();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("no path"), "{err}");
    assert!(!out.exists());
}

#[test]
fn arriving_by_the_estimate_alone_is_not_reaching_the_goal() {
    // With 30 % track slip the encoders overstate the travel: the navigator
    // believes it has arrived short of the goal. The run must say so and
    // fail, not count it as reached.
    let dir = std::env::temp_dir().join(format!("fuzzynav-slip-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("slip.toml");
    std::fs::write(
        &file,
        "goal = [7.0, 2.0]\n[arena]\nwidth = 8.0\nheight = 4.0\n[robot]\nstart = { x = 1.0, y = 2.0, heading = 0 }\n\
         [planner]\nname = \"visibility\"\n[sim]\nslip = 0.3\n",
    )
    .unwrap();
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_fuzzynav"))
        .arg("run")
        .arg(&file)
        .args(["--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(s["reached"], false);
    assert_eq!(s["outcome"]["kind"], "off_goal", "{}", s["outcome"]);
    assert!(s["goal_error_m"].as_f64().unwrap() > 0.3);
}

#[test]
fn reproduce_json_has_every_experiment_with_both_profiles() {
    let out = Command::new(env!("CARGO_BIN_EXE_fuzzynav"))
        .args(["reproduce", "--seeds", "1", "--json"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("one JSON array");
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 2 * 10, "ten experiments, two profiles");
    for profile in PROFILES {
        assert_eq!(
            rows.iter().filter(|r| r["profile"] == profile).count(),
            10,
            "{profile}"
        );
    }
    for r in rows {
        assert_eq!(r["runs"], 1, "{r}");
        // Reached means reached without a collision.
        assert!(!(r["reached"] == 1 && r["collided"] == 1), "{r}");
        assert!(r["mean_max_deviation_m"].as_f64().unwrap() >= 0.0, "{r}");
        assert!(r["thesis_reports"].is_string(), "{r}");
    }
    // The improved profile reaches every goal of the thesis's experiments.
    assert!(rows
        .iter()
        .filter(|r| r["profile"] == "fuzzynav")
        .all(|r| r["reached"] == 1));
}
