//! Issue #15 item 12: `run --out` killed (SIGKILL) at random moments into
//! a folder holding an earlier run. 4 of 40 such kills used to leave a
//! truncated `trajectory.csv` beside the old summary and the new figure.
//! Now every file is the old run's or the new run's, whole, and a summary
//! means a complete run: with the new summary every file is new, with the
//! old one every file is old. `FUZZYNAV_KILL_TRIALS` sets the number of
//! trials (default 40); the outcomes are printed (`--nocapture`).

/// The binary under test.
const BIN: &str = env!("CARGO_BIN_EXE_fuzzynav");

use rand::{Rng, SeedableRng};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const FILES: [&str; 4] = ["figure.svg", "figure.png", "trajectory.csv", "summary.json"];

fn run_into(dir: &Path, max_time: Option<&str>) -> Command {
    let mut c = Command::new(BIN);
    c.args(["run", "--quiet", "--out", dir.to_str().unwrap()]);
    if let Some(t) = max_time {
        c.args(["--max-time", t]);
    }
    c.stdout(Stdio::null()).stderr(Stdio::null());
    c
}

fn contents(dir: &Path) -> BTreeMap<&'static str, Option<Vec<u8>>> {
    FILES
        .iter()
        .map(|f| (*f, std::fs::read(dir.join(f)).ok()))
        .collect()
}

#[test]
fn a_killed_run_leaves_the_old_run_or_the_new_one_file_by_file() {
    let trials: usize = std::env::var("FUZZYNAV_KILL_TRIALS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(40);
    let root = std::env::temp_dir().join(format!("fuzzynav-killed-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let old_dir = root.join("old");
    let new_dir = root.join("new");
    // The earlier run: cut short by a 4 s limit (it exits 1, files written).
    run_into(&old_dir, Some("4")).status().unwrap();
    let t0 = Instant::now();
    assert!(run_into(&new_dir, None).status().unwrap().success());
    let full = t0.elapsed();
    let old = contents(&old_dir);
    let new = contents(&new_dir);
    for f in FILES {
        assert!(
            old[f].is_some() && new[f].is_some(),
            "{f} written by both runs"
        );
        assert_ne!(old[f], new[f], "{f}: the two runs must differ");
    }

    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
    let mut outcomes: BTreeMap<&str, usize> = BTreeMap::new();
    let mut strays = 0;
    for trial in 0..trials {
        let dir: PathBuf = root.join(format!("t{trial}"));
        std::fs::create_dir_all(&dir).unwrap();
        for f in FILES {
            std::fs::copy(old_dir.join(f), dir.join(f)).unwrap();
        }
        let mut child = run_into(&dir, None).spawn().unwrap();
        // Most kills fall late, where the files are written.
        let at = full.mul_f64(rng.gen_range(0.5..1.5));
        let waited = Instant::now();
        while waited.elapsed() < at {
            if child.try_wait().unwrap().is_some() {
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        let _ = child.kill(); // SIGKILL
        let _ = child.wait();
        let now = contents(&dir);
        for f in FILES {
            let ok = match &now[f] {
                None => f == "summary.json",
                Some(b) => Some(b) == old[f].as_ref() || Some(b) == new[f].as_ref(),
            };
            assert!(
                ok,
                "trial {trial}: {f} is neither the old nor the new run's (or missing)"
            );
        }
        let outcome = match &now["summary.json"] {
            Some(s) if Some(s) == new["summary.json"].as_ref() => {
                assert!(
                    FILES.iter().all(|f| now[f] == new[f]),
                    "trial {trial}: new summary, old files"
                );
                "new run"
            }
            Some(_) => {
                assert!(
                    FILES.iter().all(|f| now[f] == old[f]),
                    "trial {trial}: old summary, new files"
                );
                "old run"
            }
            None => "unfinished (no summary)",
        };
        *outcomes.entry(outcome).or_default() += 1;
        strays += std::fs::read_dir(&dir)
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .contains(".tmp-")
            })
            .count();
    }
    eprintln!(
        "run --out killed: {trials} trials (full run {:.2} s): {outcomes:?}, {strays} stray temporary files",
        full.as_secs_f64()
    );
    let _ = std::fs::remove_dir_all(&root);
}
