//! The `.fis` files fuzzynav writes for other programs load in GNU
//! Octave's fuzzy-logic-toolkit (MATLAB's `readfis` and `evalfis`) and
//! compute the same outputs on a grid of inputs: this project's tipper
//! (from FCL, FIS and FLL) and every fuzzylite conformance engine whose
//! `.fis` needs nothing MATLAB lacks (`fuzzy convert` names what it loses;
//! the pilot's rule bases use fuzzylite's `discretemf`, so they are not
//! among them).
//!
//! Needs `octave-cli` with the toolkit (Debian's `octave` and
//! `octave-fuzzy-logic-toolkit`; `scripts/install-test-deps` installs
//! them); without it the test skips with a note.

use fuzzynav_fuzzy::{load_file, load_str, save_str_for_peers, Engine, Format};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// `octave-cli` with the fuzzy-logic-toolkit, or `None` after a note.
fn octave() -> Option<&'static str> {
    let ok = Command::new("octave-cli")
        .args(["--quiet", "--eval", "pkg load fuzzy-logic-toolkit"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        eprintln!(
            "skipped: no octave-cli with the fuzzy-logic-toolkit (scripts/install-test-deps installs Debian's octave-fuzzy-logic-toolkit)"
        );
        return None;
    }
    Some("octave-cli")
}

/// MATLAB samples a centroid at 101 points of the output's range, fuzzynav
/// integrates exactly: the two differ by a fraction of one sample step
/// (1 % of the range). Measured: 2.5e-4 of the range on the tipper (tuned
/// there), at most that on the conformance engines.
const TOLERANCE: f64 = 2e-3;

/// Engines whose `.fis` MATLAB reads but Octave's fuzzy-logic-toolkit
/// 0.4.6 refuses, with the toolkit's message and why; for these the test
/// checks that Octave fails for exactly that reason (or, once it no longer
/// does, agrees).
const OCTAVE_LIMITS: &[(&str, &str, &str)] = &[
    (
        "mamdani-tipper",
        "trapmf's second argument must be a parameter vector",
        "the toolkit wants a < b and c < d in trapmf; MATLAB allows shoulders (a = b)",
    ),
    (
        "takagi-sugeno-invkine1",
        "gbellmf's second argument must be a parameter vector",
        "the toolkit wants an integer b in gbellmf; MATLAB allows any b",
    ),
    (
        "takagi-sugeno-membrn1",
        "gbellmf's second argument must be a parameter vector",
        "the toolkit wants an integer b in gbellmf; MATLAB allows any b",
    ),
    (
        "mamdani-mamdani_tip_calculator",
        "unable to find function for @probor",
        "the toolkit has no probor (MATLAB's probabilistic or, fuzzylite's AlgebraicSum)",
    ),
    (
        "takagi-sugeno-SimpleDimmer",
        "out of bound",
        "the toolkit fails on a Sugeno engine where no rule fires (at the range's ends); MATLAB returns the middle of the range",
    ),
];

/// A grid over every input's range: a few points per axis, at most ~300.
fn grid(engine: &Engine) -> Vec<Vec<f64>> {
    let n = engine.inputs().len().max(1);
    let k = ((300f64).powf(1.0 / n as f64).floor() as usize).clamp(2, 9);
    let mut rows = vec![vec![]];
    for v in engine.inputs() {
        rows = rows
            .iter()
            .flat_map(|r| {
                (0..k).map(move |i| {
                    let mut r = r.clone();
                    // Exactly the range's ends: Octave refuses inputs
                    // outside the range by a rounding error.
                    let x = v.minimum + (v.maximum - v.minimum) * i as f64 / (k - 1) as f64;
                    r.push(if i == k - 1 { v.maximum } else { x });
                    r
                })
            })
            .collect();
    }
    rows
}

/// Whether the written `.fis` asks for anything MATLAB cannot do (then
/// `convert` said so, and Octave is not asked).
fn beyond_matlab(notes: &[String]) -> bool {
    notes.iter().any(|n| {
        n.contains("MATLAB cannot") || n.contains("MATLAB does not") || n.contains("MATLAB reads")
    })
}

/// Write `engine` as `.fis`, evaluate it in fuzzynav and in Octave on the
/// same grid; the mismatches, or `None` when the file is beyond MATLAB.
fn compare(octave: &str, name: &str, engine: &Engine, dir: &Path) -> Option<Vec<String>> {
    let (text, notes) = save_str_for_peers(engine, Format::Fis).ok()?;
    if beyond_matlab(&notes) {
        return None;
    }
    let fis = dir.join(format!("{name}.fis"));
    std::fs::write(&fis, &text).unwrap();
    let mut ours = load_str(&text, Format::Fis).expect("reads back");
    let rows = grid(&ours);
    let header: Vec<&str> = ours.inputs().iter().map(|v| v.name.as_str()).collect();
    let mut csv = header.join(",") + "\n";
    for r in &rows {
        let cells: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
        csv += &(cells.join(",") + "\n");
    }
    let grid_file = dir.join(format!("{name}.csv"));
    std::fs::write(&grid_file, csv).unwrap();
    let out = Command::new(octave)
        .arg("--quiet")
        .arg(root().join("scripts/octave-fis-eval.m"))
        .arg(&fis)
        .arg(&grid_file)
        .output()
        .expect("octave runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() || stdout.trim().is_empty() {
        return Some(vec![format!(
            "{name}: Octave cannot load or run the file: {}",
            String::from_utf8_lossy(&out.stderr)
        )]);
    }
    let mut lines = stdout.lines();
    let names: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let expected: Vec<&str> = ours.outputs().iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, expected, "{name}: output order");
    let mut bad = Vec::new();
    let mut got = vec![0.0; ours.outputs().len()];
    let mut worst = 0.0f64;
    for (r, line) in rows.iter().zip(lines) {
        ours.evaluate(r, &mut got).unwrap();
        let theirs: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        for ((a, b), v) in got.iter().zip(&theirs).zip(ours.outputs()) {
            let range = (v.maximum - v.minimum).max(1e-12);
            // No rule fires: both give no value.
            let error = if a.is_nan() && b.is_nan() {
                0.0
            } else {
                (a - b).abs() / range
            };
            worst = worst.max(error);
            if (error.is_nan() || error > TOLERANCE) && bad.len() < 5 {
                bad.push(format!(
                    "{name}: {} at {r:?}: fuzzynav {a}, Octave {b}",
                    v.name
                ));
            }
        }
    }
    eprintln!("{name}: largest difference {worst:.1e} of the range");
    Some(bad)
}

#[test]
fn fis_written_by_fuzzynav_runs_the_same_in_octave() {
    let Some(octave) = octave() else { return };
    let dir = std::env::temp_dir().join(format!("fuzzynav-octave-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fixtures = root().join("crates/fuzzynav/tests/fixtures");
    let mut engines: Vec<(String, PathBuf)> = ["fcl", "fis", "fll"]
        .iter()
        .map(|ext| {
            (
                format!("tipper-{ext}"),
                fixtures.join(format!("tipper.{ext}")),
            )
        })
        .collect();
    if let Some(data) = fuzzynav_fuzzy::conformance::for_test("fuzzylite") {
        for sub in ["mamdani", "takagi-sugeno"] {
            for f in fuzzynav_fuzzy::conformance::files(&data.join(sub), "fll").unwrap() {
                let stem = f.file_stem().unwrap().to_string_lossy();
                engines.push((format!("{sub}-{stem}"), f));
            }
        }
    }
    let mut bad = Vec::new();
    let mut checked = Vec::new();
    for (name, file) in &engines {
        let Ok(engine) = load_file(file) else {
            continue;
        };
        let Some(found) = compare(octave, name, &engine, &dir) else {
            continue;
        };
        checked.push(name.clone());
        match OCTAVE_LIMITS.iter().find(|(n, _, _)| n == name) {
            Some((_, message, why)) => {
                for f in found {
                    if f.contains(message) {
                        eprintln!("{name}: Octave's known limit: {why}");
                    } else {
                        bad.push(f);
                    }
                }
            }
            None => bad.extend(found),
        }
    }
    eprintln!(
        "{} engines compared with Octave: {}",
        checked.len(),
        checked.join(", ")
    );
    assert!(checked.iter().filter(|n| n.starts_with("tipper")).count() == 3);
    assert!(
        bad.is_empty(),
        "{} mismatches:\n{}",
        bad.len(),
        bad.join("\n")
    );
    let _ = std::fs::remove_dir_all(&dir);
}
