//! The footprint guard with its remembered infrared contacts
//! (`fuzzynav_nav::guard`) and the infrared reflex
//! (`NavigatorConfig::infrared_reflex`), end to end: campaign scenes in
//! which the improved system without its guard (`--no-guard`), or the
//! thesis's system (`--profile thesis`), collides are reached,
//! collision-free, with the default robot (map matching off: these scenes
//! were picked before it, and it is not what they test).

use std::path::PathBuf;
use std::process::Command;

struct Outcome {
    reached: bool,
    collisions: u64,
    guarded_cycles: usize,
    reflex_cycles: usize,
}

fn replay(seed: u64, flags: &[&str]) -> Outcome {
    let out: PathBuf = std::env::temp_dir().join(format!(
        "fuzzynav-guard-{seed}-{}-{}",
        flags.join("").replace('-', ""),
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
fn the_guard_turns_collisions_without_it_into_arrivals() {
    // 118 and 17: the swept-footprint check replaces commands that would
    // have put the robot into an obstacle; without it (`--no-guard`, which
    // is exactly the default minus the guard: the reflex still acts) the
    // robot collides. (122 was one until paths were pushed clear of the
    // known obstacles, `mission::setup::PATH_CLEARANCE`.)
    for seed in [118, 17] {
        let bare = replay(seed, &["--no-guard"]);
        assert!(
            !bare.reached && bare.collisions > 0,
            "scene {seed} without the guard no longer collides: pick another"
        );
        assert_eq!(bare.guarded_cycles, 0, "scene {seed}: --no-guard guarded");
        assert!(
            bare.reflex_cycles > 0,
            "scene {seed}: --no-guard lost the reflex"
        );
        let guarded = replay(seed, &[]);
        assert!(guarded.reached, "scene {seed} not reached with the guard");
        assert_eq!(guarded.collisions, 0);
        assert!(
            guarded.guarded_cycles > 0,
            "scene {seed}: guard never acted"
        );
    }
}

#[test]
fn the_reflex_turns_a_collision_of_the_thesis_system_into_an_arrival() {
    // 19: the thesis's system collides; the improved one without its
    // guard reaches the goal, the infrared reflex (and an obstacle felt
    // once staying in the pilot's readings) keeping the robot off it, and
    // with the guard the guard never has to act. (32 was this scene until
    // paths were pushed clear of the known obstacles.)
    let thesis = replay(19, &["--profile", "thesis"]);
    assert!(
        !thesis.reached && thesis.collisions > 0,
        "scene 19: pick another"
    );
    assert_eq!((thesis.guarded_cycles, thesis.reflex_cycles), (0, 0));
    for flags in [&["--no-guard"][..], &[]] {
        let r = replay(19, flags);
        assert!(r.reached && r.collisions == 0, "scene 19 {flags:?}");
        assert_eq!(r.guarded_cycles, 0, "scene 19 {flags:?}: guard acted");
        assert!(
            r.reflex_cycles > 0,
            "scene 19 {flags:?}: reflex never acted"
        );
    }
}
