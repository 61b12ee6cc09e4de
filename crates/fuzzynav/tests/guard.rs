//! The footprint guard and the remembered infrared contacts
//! (`fuzzynav_nav::guard`), end to end: campaign scenes in which the
//! thesis's pilot alone (`--no-guard`) collides with an unmapped obstacle
//! are reached, collision-free, with the default robot; and campaign
//! scenes in which the guarded robot is stuck without re-planning
//! (`--no-replan`) are reached with the default re-planning.

use std::path::PathBuf;
use std::process::Command;

struct Outcome {
    reached: bool,
    collisions: u64,
    guarded_cycles: usize,
}

/// Replay campaign scene `seed` with extra `flags` (`--no-guard`,
/// `--no-replan`).
fn replay(seed: u64, flags: &[&str]) -> Outcome {
    let out: PathBuf = std::env::temp_dir().join(format!(
        "fuzzynav-guard-{seed}-{}-{}",
        flags.join(""),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&out);
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_fuzzynav"));
    cmd.args([
        "run",
        "--campaign-seed",
        &seed.to_string(),
        "--quiet",
        "--out",
    ])
    .arg(&out)
    .args(flags);
    let status = cmd.output().expect("fuzzynav runs");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "guarded")
        .expect("guarded column");
    let guarded_cycles = lines.filter(|l| l.split(',').nth(col) == Some("1")).count();
    std::fs::remove_dir_all(&out).ok();
    let reached = summary["reached"].as_bool().unwrap();
    assert_eq!(reached, status.status.success());
    Outcome {
        reached,
        collisions: summary["collisions"].as_u64().unwrap(),
        guarded_cycles,
    }
}

#[test]
fn the_guard_turns_collisions_of_the_thesis_pilot_into_arrivals() {
    // 190 and 195: the swept-footprint check replaces commands that would
    // have put the robot into an unmapped obstacle; 69: an obstacle felt once
    // stays in the pilot's readings (contact readings) while it is passed.
    // Re-planning is off on both sides, so that only the guard differs.
    for (seed, overrides) in [(190, true), (195, true), (69, false)] {
        let alone = replay(seed, &["--no-guard", "--no-replan"]);
        assert!(
            !alone.reached && alone.collisions > 0,
            "scene {seed} without the guard no longer collides: pick another"
        );
        assert_eq!(alone.guarded_cycles, 0, "scene {seed}: --no-guard guarded");
        let guarded = replay(seed, &["--no-replan"]);
        assert!(guarded.reached, "scene {seed} not reached with the guard");
        assert_eq!(guarded.collisions, 0);
        if overrides {
            assert!(
                guarded.guarded_cycles > 0,
                "scene {seed}: guard never acted"
            );
        }
    }
}

#[test]
fn re_planning_turns_robots_stuck_behind_the_guard_into_arrivals() {
    // 441: the guard stops the robot in front of an unmapped box the pilot
    // keeps steering at; 348: avoidance leads the robot off the path into
    // the corner between a known box and the west wall. With
    // the blockage monitor and a re-plan round what the sonar has mapped
    // (on by default, as in the campaign) both reach the goal.
    for seed in [348, 441] {
        let stuck = replay(seed, &["--no-replan"]);
        assert!(
            !stuck.reached && stuck.collisions == 0,
            "scene {seed} without re-planning is no longer stuck: pick another"
        );
        let replanned = replay(seed, &[]);
        assert!(
            replanned.reached,
            "scene {seed} not reached with re-planning"
        );
        assert_eq!(replanned.collisions, 0);
    }
}
