//! `run --mcap` writes a file that the `mcap` Python package (from PyPI,
//! the reader of Foxglove's Python tools) reads: every channel with its
//! schema, one message per recorded cycle where the docs say so, every
//! message JSON with the fields its schema requires.
//!
//! The Python check needs a Python with `mcap`, named by
//! `FUZZYNAV_TEST_PYTHON` (`scripts/test` creates one in `.venv-test`);
//! without it that test skips with a note. The file's own checks (the Rust
//! `mcap` crate reading it back) are `fuzzynav-mission`'s unit tests.

use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_fuzzynav");

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// A short run past a known box, an unmapped post and a walker.
const SCENARIO: &str = "goal = [5.0, 1.5]\n[arena]\nwidth = 6.0\nheight = 3.0\n\
     [robot]\nstart = { x = 1.0, y = 1.5, heading = 0 }\n[planner]\nname = \"visibility\"\n\
     [[known]]\nid = \"box\"\nrectangle = { center = [3.1, 0.4], size = [0.6, 0.4], angle = 0 }\n\
     [[unmapped]]\nid = \"post\"\ncircle = { center = [3.0, 2.6], radius = 0.1 }\n\
     [[moving]]\nid = \"walker\"\ncircle = { center = [0.5, 2.7], radius = 0.15 }\n\
     waypoints = [[5.5, 2.7]]\nspeed = 0.2\n";

/// Run the scenario with `--mcap` into a fresh folder `name`; returns the
/// folder, the MCAP file and `run --json`'s output.
fn run_mcap(name: &str) -> (PathBuf, PathBuf, serde_json::Value) {
    let d = std::env::temp_dir().join(format!("fuzzynav-mcap-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("s.toml"), SCENARIO).unwrap();
    let mcap = d.join("replay/run.mcap");
    let o = Command::new(BIN)
        .current_dir(&d)
        .args(["run", "s.toml", "--json", "--out", "out", "--mcap"])
        .arg(&mcap)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("run --json prints JSON");
    (d, mcap, v)
}

/// Data rows of the run's `trajectory.csv`.
fn trajectory_rows(dir: &Path) -> usize {
    let csv = std::fs::read_to_string(dir.join("out/trajectory.csv")).unwrap();
    csv.lines().count() - 1
}

#[test]
fn run_mcap_writes_an_mcap_file_whole_and_lists_it() {
    let (d, mcap, v) = run_mcap("file");
    let bytes = std::fs::read(&mcap).unwrap();
    // MCAP's magic at both ends: the file was finished, not cut short.
    let magic = b"\x89MCAP0\r\n";
    assert_eq!(&bytes[..8], magic);
    assert_eq!(&bytes[bytes.len() - 8..], magic);
    let written: Vec<&str> = v["written"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert!(
        written.iter().any(|w| w.ends_with("run.mcap")),
        "{written:?}"
    );
    // No temporary file is left beside it.
    let names: Vec<String> = std::fs::read_dir(mcap.parent().unwrap())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["run.mcap"]);
    std::fs::remove_dir_all(d).unwrap();
}

#[test]
fn the_mcap_python_package_reads_every_channel() {
    let py = match std::env::var_os("FUZZYNAV_TEST_PYTHON") {
        Some(p) if !p.is_empty() => PathBuf::from(p),
        _ => {
            eprintln!(
                "skipped: set FUZZYNAV_TEST_PYTHON to a Python with mcap (scripts/test makes .venv-test)"
            );
            return;
        }
    };
    let (d, mcap, summary) = run_mcap("python");
    let o = Command::new(&py)
        .arg(root().join("scripts/mcap-check.py"))
        .arg(&mcap)
        .output()
        .expect("python runs");
    assert!(
        o.status.success(),
        "mcap-check.py failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = trajectory_rows(&d);
    let expected = [
        ("/tf", "foxglove.FrameTransform", Some(rows)),
        ("/robot/pose", "foxglove.PoseInFrame", Some(rows)),
        ("/robot/estimate", "foxglove.PoseInFrame", Some(rows)),
        ("/robot/trail", "foxglove.PosesInFrame", None),
        ("/plan/path", "foxglove.PosesInFrame", Some(1)),
        ("/scene", "foxglove.SceneUpdate", Some(1)),
        ("/scene/moving", "foxglove.SceneUpdate", Some(rows)),
        ("/sonar", "fuzzynav.Sonar", Some(rows)),
        ("/sonar/cones", "foxglove.SceneUpdate", Some(rows)),
        ("/pilot", "fuzzynav.Pilot", Some(rows)),
    ];
    let topics = v["topics"].as_object().unwrap();
    assert_eq!(topics.len(), expected.len(), "{v}");
    for (topic, schema, count) in expected {
        let t = &topics[topic];
        assert_eq!(t["schema"], schema, "{topic}");
        assert_eq!(t["schema_encoding"], "jsonschema", "{topic}");
        assert_eq!(t["message_encoding"], "json", "{topic}");
        let n = t["count"].as_u64().unwrap() as usize;
        match count {
            Some(c) => assert_eq!(n, c, "{topic}"),
            // One a simulated second (5 cycles), and the last.
            None => assert!(
                n == rows.div_ceil(5) || n == rows.div_ceil(5) + 1,
                "{topic}: {n}"
            ),
        }
    }
    let meta = &v["metadata"]["fuzzynav.run"];
    assert_eq!(meta["scenario"], summary["scenario"], "{v}");
    assert_eq!(meta["reached"], summary["reached"].to_string());
    std::fs::remove_dir_all(d).unwrap();
}
