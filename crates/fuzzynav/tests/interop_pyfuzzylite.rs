//! The FLL files fuzzynav writes for other programs load in the real
//! pyfuzzylite (from PyPI) and compute the same outputs on a grid of
//! inputs: every fuzzylite conformance engine (read from FLL, FCL and FIS)
//! and the pilot's three rule bases.
//!
//! Needs a Python with pyfuzzylite, named by `FUZZYNAV_TEST_PYTHON`
//! (`scripts/test` creates one in `.venv-test`); without it the test skips
//! with a note, as tests of the external conformance data do.

use fuzzynav_fuzzy::{load_file, load_str, save_str_for_peers, Engine, Format};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// The Python to run, or `None` (after a note) when none is configured.
fn python() -> Option<PathBuf> {
    match std::env::var_os("FUZZYNAV_TEST_PYTHON") {
        Some(p) if !p.is_empty() => Some(PathBuf::from(p)),
        _ => {
            eprintln!(
                "skipped: set FUZZYNAV_TEST_PYTHON to a Python with pyfuzzylite (scripts/test makes .venv-test)"
            );
            None
        }
    }
}

/// A grid over every input's range: the same few points per axis, about
/// 300 evaluations in all.
fn grid(engine: &Engine) -> Vec<Vec<f64>> {
    let n = engine.inputs().len();
    let k = ((300f64).powf(1.0 / n as f64).floor() as usize).clamp(2, 9);
    let mut rows = vec![vec![]];
    for v in engine.inputs() {
        let mut next = Vec::new();
        for r in &rows {
            for i in 0..k {
                let x = v.minimum + (v.maximum - v.minimum) * i as f64 / (k - 1) as f64;
                let mut r = r.clone();
                r.push(x);
                next.push(r);
            }
        }
        rows = next;
        if rows.len() > 2000 {
            rows.truncate(2000);
        }
    }
    rows
}

/// Equal, up to the one difference between the two programs on every
/// engine: fuzzynav, as fuzzylite's C++ (whose datasets it reproduces),
/// counts a rule as fired only when its activation exceeds 1e-6
/// (`fl::macheps`); pyfuzzylite 8 counts every positive activation. Rules
/// that fire below 1e-6 (Gaussian tails) move an output by well under
/// 1e-6 of its range — except where nothing else fires (see
/// [`KNOWN_DIFFERENCES`]).
fn same(a: f64, b: f64, range: f64) -> bool {
    (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-6 * range.max(1.0)
}

/// Engines on which pyfuzzylite 8 and fuzzylite's C++ (whose datasets
/// fuzzynav reproduces, and which it follows) compute differently; for
/// these the test checks only that pyfuzzylite loads and runs the file.
const KNOWN_DIFFERENCES: &[(&str, &str)] = &[
    (
        "Laundry",
        "MeanOfMaximum: pyfuzzylite 8 samples the maxima at other points than fuzzylite 6/7 (one sample step apart, and a split plateau's mean moves far)",
    ),
    (
        "invkine1",
        "fuzzylite's C++ fires a rule only above 1e-6 (fl::macheps); pyfuzzylite 8 fires every positive activation, and at the range's edge every activation of this engine is that small",
    ),
];

/// Write `engine` for peers, evaluate the written file in fuzzynav and in
/// pyfuzzylite on the same grid, and return the mismatches.
fn compare(py: &Path, name: &str, engine: &Engine, dir: &Path) -> Vec<String> {
    let (text, _notes) = save_str_for_peers(engine, Format::Fll).expect("FLL holds every engine");
    assert!(!text.contains(" exact"), "{name}: an extension was written");
    let fll = dir.join(format!("{name}.fll"));
    std::fs::write(&fll, &text).unwrap();
    let mut ours = load_str(&text, Format::Fll).expect("reads back");
    let rows = grid(&ours);
    let header: Vec<&str> = ours.inputs().iter().map(|v| v.name.as_str()).collect();
    let mut csv = header.join(",") + "\n";
    for r in &rows {
        let cells: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
        csv += &(cells.join(",") + "\n");
    }
    let grid_file = dir.join(format!("{name}.csv"));
    std::fs::write(&grid_file, csv).unwrap();
    let out = Command::new(py)
        .arg(root().join("scripts/pyfuzzylite-eval.py"))
        .arg(&fll)
        .arg(&grid_file)
        .output()
        .expect("python runs");
    if !out.status.success() {
        return vec![format!(
            "{name}: pyfuzzylite cannot load or run the file: {}",
            String::from_utf8_lossy(&out.stderr)
        )];
    }
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    let names: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let expected_names: Vec<&str> = ours.outputs().iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, expected_names, "{name}: output order");
    let mut bad = Vec::new();
    let mut got = vec![0.0; ours.outputs().len()];
    for (r, line) in rows.iter().zip(lines) {
        ours.evaluate(r, &mut got).unwrap();
        let theirs: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        for (((o, a), b), v) in names.iter().zip(&got).zip(&theirs).zip(ours.outputs()) {
            if !same(*a, *b, v.maximum - v.minimum) && bad.len() < 5 {
                bad.push(format!(
                    "{name}: {o} at {r:?}: fuzzynav {a}, pyfuzzylite {b}"
                ));
            }
        }
    }
    bad
}

#[test]
fn fll_written_by_fuzzynav_runs_the_same_in_pyfuzzylite() {
    let Some(py) = python() else { return };
    let dir = std::env::temp_dir().join(format!("fuzzynav-interop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut engines: Vec<(String, PathBuf)> = ["tracing", "avoidance", "weight"]
        .iter()
        .map(|n| {
            (
                format!("pilot-{n}"),
                root().join(format!("controllers/{n}.fcl")),
            )
        })
        .collect();
    if let Some(data) = fuzzynav_fuzzy::conformance::for_test("fuzzylite") {
        for sub in ["mamdani", "takagi-sugeno"] {
            for ext in ["fll", "fcl", "fis"] {
                for f in fuzzynav_fuzzy::conformance::files(&data.join(sub), ext).unwrap() {
                    let stem = f.file_stem().unwrap().to_string_lossy();
                    engines.push((format!("{sub}-{stem}-{ext}"), f));
                }
            }
        }
    }
    let mut bad = Vec::new();
    let mut checked = 0;
    for (name, file) in &engines {
        let engine = match load_file(file) {
            Ok(e) => e,
            // Files fuzzynav itself refuses are the conformance tests'
            // business, not this one's.
            Err(_) => continue,
        };
        checked += 1;
        let found = compare(&py, name, &engine, &dir);
        let known = KNOWN_DIFFERENCES
            .iter()
            .any(|(k, _)| name.contains(&format!("-{k}-")));
        if known {
            // Loading and running must still work.
            bad.extend(found.into_iter().filter(|m| m.contains("cannot load")));
        } else {
            bad.extend(found);
        }
    }
    eprintln!("{checked} engines compared with pyfuzzylite");
    assert!(checked >= 3);
    assert!(
        bad.is_empty(),
        "{} mismatches:\n{}",
        bad.len(),
        bad.join("\n")
    );
}
