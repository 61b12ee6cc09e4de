//! The footprint guard with its remembered infrared contacts
//! (`fuzzynav_nav::guard`) and the infrared reflex
//! (`NavigatorConfig::infrared_reflex`), end to end: campaign scenes in
//! which the thesis's pilot alone (`--no-guard`) collides with an unmapped
//! obstacle are reached, collision-free, with the default robot.

use std::path::PathBuf;
use std::process::Command;

struct Outcome {
    reached: bool,
    collisions: u64,
    guarded_cycles: usize,
    reflex_cycles: usize,
}

fn replay(seed: u64, no_guard: bool) -> Outcome {
    let out: PathBuf = std::env::temp_dir().join(format!(
        "fuzzynav-guard-{seed}-{no_guard}-{}",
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
    .arg(&out);
    if no_guard {
        cmd.arg("--no-guard");
    }
    let status = cmd.output().expect("fuzzynav runs");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("{name} column"))
    };
    let (guarded, reflex) = (column("guarded"), column("reflex"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let count = |col: usize| rows.iter().filter(|r| r.get(col) == Some(&"1")).count();
    let (guarded_cycles, reflex_cycles) = (count(guarded), count(reflex));
    std::fs::remove_dir_all(&out).ok();
    let reached = summary["reached"].as_bool().unwrap();
    assert_eq!(reached, status.status.success());
    Outcome {
        reached,
        collisions: summary["collisions"].as_u64().unwrap(),
        guarded_cycles,
        reflex_cycles,
    }
}

#[test]
fn the_guard_turns_collisions_of_the_thesis_pilot_into_arrivals() {
    // 118 and 17: the swept-footprint check replaces commands that would
    // have put the robot into an unmapped obstacle; 19: the guard never
    // has to act — the infrared reflex (and an obstacle felt once staying
    // in the pilot's readings) keeps the robot off it. (32 and 16 were the
    // guard's scenes until the map-explained echoes, which changed every
    // run near known obstacles: 32 no longer needs the guard, 16 now does.
    // 122 was one until paths were pushed clear of the known obstacles
    // (`mission::setup::PATH_CLEARANCE`): the thesis's pilot alone then
    // reaches it, and 17, the first such scene of seed 1, took its place;
    // in 32 the reflex no longer has to act either, and 19 took its place.)
    for (seed, overrides) in [(118, true), (17, true), (19, false)] {
        let alone = replay(seed, true);
        assert!(
            !alone.reached && alone.collisions > 0,
            "scene {seed} without the guard no longer collides: pick another"
        );
        assert_eq!(alone.guarded_cycles, 0, "scene {seed}: --no-guard guarded");
        assert_eq!(alone.reflex_cycles, 0, "scene {seed}: --no-guard reflex");
        let guarded = replay(seed, false);
        assert!(guarded.reached, "scene {seed} not reached with the guard");
        assert_eq!(guarded.collisions, 0);
        if overrides {
            assert!(
                guarded.guarded_cycles > 0,
                "scene {seed}: guard never acted"
            );
        } else {
            assert_eq!(guarded.guarded_cycles, 0, "scene {seed}: guard acted");
            assert!(
                guarded.reflex_cycles > 0,
                "scene {seed}: reflex never acted"
            );
        }
    }
}
