//! BARN worlds whose shortest path turns tightly round a cylinder just past
//! the narrow exit at the top of the course (worlds 213, 284 and 290 of the
//! shared set, scale 1, known map). With the path touching the grown
//! cylinders the pilot, cutting the corner and pivoting about one track,
//! took a cylinder with a corner of the robot in all three; with the path
//! pushed clear of them (`setup::PATH_CLEARANCE`) all three are reached.
//! Skips (with a message) when the shared data is not there; required when
//! `FUZZYNAV_CONFORMANCE` is set.

use std::path::PathBuf;

use fuzzynav_mission::barn::{run_world, BarnBench, BarnStatus};
use fuzzynav_world::barn::{BarnMap, BarnOptions, BarnWorld};

fn worlds_dir() -> Option<PathBuf> {
    let set = std::env::var_os("FUZZYNAV_CONFORMANCE");
    let root = set.clone().map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/conformance"
        ))
    });
    let dir = root.join("barn").join("worlds");
    if dir.is_dir() {
        return Some(dir);
    }
    assert!(set.is_none(), "no BARN worlds at {}", dir.display());
    eprintln!(
        "skipped: no BARN worlds at {} (set FUZZYNAV_CONFORMANCE)",
        dir.display()
    );
    None
}

#[test]
fn tight_turns_past_the_narrow_exit_are_driven_without_touching_a_cylinder() {
    let Some(dir) = worlds_dir() else { return };
    let bench = BarnBench {
        dir: dir.clone(),
        scale: 1.0,
        map: BarnMap::Known,
        runs: 1,
        seed: 1,
        pilot: fuzzynav_nav::Pilot::thesis(),
        profile: fuzzynav_nav::Profile::Fuzzynav,
        keep_failures: false,
        sample: None,
    };
    for index in [213, 284, 290] {
        let file = dir.join(format!("world_{index:03}.json"));
        let world = BarnWorld::load(&file, &BarnOptions::default()).expect("a valid BARN world");
        let run = run_world(&world, 0, 1, &bench);
        assert_eq!(
            run.status,
            BarnStatus::Success,
            "world {index}: {} ({})",
            run.outcome,
            run.cause
        );
    }
}
