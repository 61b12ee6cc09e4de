//! Interchange conformance, all from `$FUZZYNAV_CONFORMANCE` (default
//! `<workspace>/../shared/conformance`; a missing folder skips the test, or
//! fails it when `FUZZYNAV_CONFORMANCE` is set):
//!
//! 1. fuzzylite: every engine's `.fis` and `.fcl` (as exported by fuzzylite
//!    6.0) loads and reproduces the engine's `.fld` within 1e-6·max(1, |ref|),
//!    once the settings those exporters do not write are taken from the
//!    `.fll` (listed in `LOST_BY_EXPORTERS`); outputs whose rules the
//!    exporter could not express are listed in `LOST_COLUMNS` and must be
//!    exactly those.
//! 2. Round trip: each engine written as FCL, FIS and FLL and read back
//!    gives the same outputs as the original on the whole `.fld` grid (FIS
//!    refuses exactly the engines listed in `FIS_CANNOT_HOLD`, naming why).
//! 3. jFuzzyLogic: every membership-function table and both tipper tables
//!    reproduced as its README says; `robot.fcl` and `tipper_with.fcl` load,
//!    evaluate and survive FCL write/read in both dialects unchanged.

use fuzzynav_fuzzy::fcl::{self, Dialect};
use fuzzynav_fuzzy::fld::{self, relative_error, Dataset};
use fuzzynav_fuzzy::{
    conformance, fll, load_file, load_str, save_str, Defuzzifier, Engine, Format, Resolution,
};
use std::path::{Path, PathBuf};

const TOLERANCE: f64 = 1e-6;

/// (engine, format, output) whose rules fuzzylite's exporter could not write:
/// FIS conditions are over inputs only, so rules reading an output variable
/// (chained engines) are written with all-zero input codes and skipped.
const LOST_COLUMNS: &[(&str, &str, &str)] = &[
    ("mamdani/Laundry", "fis", "Cycle"),
    ("mamdani/SimpleDimmerChained", "fis", "InversePower"),
    ("mamdani/SimpleDimmerInverse", "fis", "InversePower"),
];

/// Engines FIS cannot hold, with a word of the reason our writer must give:
/// chained rules (conditions on outputs), and a Sugeno output that groups
/// repeated terms by an aggregation (MATLAB counts every rule on its own).
const FIS_CANNOT_HOLD: &[(&str, &str)] = &[
    ("mamdani/Laundry", "not an input"),
    ("mamdani/SimpleDimmerChained", "not an input"),
    ("mamdani/SimpleDimmerInverse", "not an input"),
    (
        "takagi-sugeno/ObstacleAvoidance",
        "aggregates repeated terms",
    ),
];

/// The conformance folder, or `None` (the test skips) when its data is
/// absent and not required (see `conformance::for_test`).
fn conformance_root() -> Option<PathBuf> {
    for sub in ["fuzzylite", "jfuzzylogic"] {
        conformance::for_test(sub)?;
    }
    Some(conformance::root())
}

/// Evaluate every row (in order, state carried as fuzzylite did); returns outputs per row.
fn run(engine: &mut Engine, data: &Dataset) -> Vec<Vec<f64>> {
    let columns: Vec<usize> = engine
        .inputs()
        .iter()
        .map(|v| {
            data.names
                .iter()
                .position(|n| *n == v.name)
                .expect("input column")
        })
        .collect();
    let mut inputs = vec![0.0; columns.len()];
    let mut outputs = vec![0.0; engine.outputs().len()];
    data.rows
        .iter()
        .map(|row| {
            for (i, &c) in columns.iter().enumerate() {
                inputs[i] = row[c];
            }
            engine.evaluate(&inputs, &mut outputs).expect("evaluates");
            outputs.clone()
        })
        .collect()
}

/// Copy from `reference` what fuzzylite's FCL/FIS exporters do not write:
/// integral defuzzifiers' resolution, lock-range, lock-previous, enabled
/// flags, the default value, the weighted defuzzifier's kind, activation.
/// Returns what differed, for the failure messages.
fn restore_lost(engine: &mut Engine, reference: &Engine) -> Vec<String> {
    let mut restored = Vec::new();
    assert_eq!(engine.inputs().len(), reference.inputs().len());
    assert_eq!(engine.outputs().len(), reference.outputs().len());
    for (v, r) in engine.inputs_mut().iter_mut().zip(reference.inputs()) {
        assert_eq!(v.name, r.name);
        if v.lock_range != r.lock_range {
            restored.push(format!("{}: lock-range", v.name));
            v.lock_range = r.lock_range;
        }
        v.enabled = r.enabled;
    }
    for (v, r) in engine.outputs_mut().iter_mut().zip(reference.outputs()) {
        assert_eq!(v.name, r.name);
        let (Some(d), Some(rd)) = (v.defuzzifier, r.defuzzifier) else {
            panic!("{}: defuzzifier missing", v.name)
        };
        assert_eq!(d.kind(), rd.kind(), "{}: defuzzifier kind", v.name);
        if d != rd {
            restored.push(format!("{}: defuzzifier {d:?} → {rd:?}", v.name));
            v.defuzzifier = Some(rd);
        }
        if v.lock_previous != r.lock_previous {
            restored.push(format!("{}: lock-previous", v.name));
            v.lock_previous = r.lock_previous;
        }
        v.lock_range = r.lock_range;
        v.enabled = r.enabled;
        if !(v.default_value == r.default_value
            || (v.default_value.is_nan() && r.default_value.is_nan()))
        {
            restored.push(format!("{}: default", v.name));
            v.default_value = r.default_value;
        }
    }
    for (b, r) in engine
        .rule_blocks_mut()
        .iter_mut()
        .zip(reference.rule_blocks())
    {
        b.activation = r.activation;
    }
    restored
}

fn fuzzylite_exported_formats(root: &Path, failures: &mut Vec<String>) {
    let dir = root.join("fuzzylite");
    let engines = conformance::files(&dir, "fll").unwrap();
    assert!(
        engines.len() >= 28,
        "expected the 28 fuzzylite engines, found {}",
        engines.len()
    );
    let mut lost_seen = Vec::new();
    for fll_path in &engines {
        let name = fll_path
            .strip_prefix(&dir)
            .unwrap()
            .with_extension("")
            .display()
            .to_string();
        let reference = fll::read_file(fll_path).unwrap_or_else(|e| panic!("{name}.fll: {e}"));
        let data = fld::read_file(fll_path.with_extension("fld"))
            .unwrap_or_else(|e| panic!("{name}.fld: {e}"));
        for ext in ["fis", "fcl"] {
            let path = fll_path.with_extension(ext);
            let mut engine = match load_file(&path) {
                Ok(e) => e,
                Err(e) => {
                    failures.push(format!("{name}.{ext} does not load: {e}"));
                    continue;
                }
            };
            let restored = restore_lost(&mut engine, &reference);
            let got = run(&mut engine, &data);
            let n_in = engine.inputs().len();
            for (o, v) in engine.outputs().iter().enumerate() {
                let Some(col) = data.names.iter().position(|n| *n == v.name) else {
                    continue;
                };
                let worst = got
                    .iter()
                    .zip(&data.rows)
                    .map(|(g, row)| relative_error(g[o], row[col]))
                    .fold(0.0, f64::max);
                let lost = LOST_COLUMNS
                    .iter()
                    .any(|(e, f, c)| *e == name && *f == ext && *c == v.name);
                if lost {
                    lost_seen.push((name.clone(), ext, v.name.clone()));
                    // The exporter dropped every rule concluding this output.
                    let concluded = engine
                        .rule_blocks()
                        .iter()
                        .flat_map(|b| &b.rules)
                        .any(|r| r.conclusions.iter().any(|c| c.variable == v.name));
                    if concluded {
                        failures.push(format!(
                            "{name}.{ext}: `{}` was listed as lost but has rules",
                            v.name
                        ));
                    }
                } else if worst > TOLERANCE {
                    failures.push(format!(
                        "{name}.{ext}: output `{}` differs from the .fld by {worst:.3e} (restored: {restored:?}; {n_in} inputs)",
                        v.name
                    ));
                }
            }
        }
    }
    let mut expected: Vec<(String, &str, String)> = LOST_COLUMNS
        .iter()
        .map(|(e, f, c)| (e.to_string(), *f, c.to_string()))
        .collect();
    expected.sort();
    lost_seen.sort();
    if lost_seen != expected {
        failures.push(format!(
            "lost columns seen {lost_seen:?}, documented {expected:?}"
        ));
    }
}

fn same_outputs(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| relative_error(*p, *q)))
        .fold(0.0, f64::max)
}

fn round_trips(root: &Path, failures: &mut Vec<String>) {
    let dir = root.join("fuzzylite");
    let engines = conformance::files(&dir, "fll").unwrap();
    let mut refused = Vec::new();
    for fll_path in &engines {
        let name = fll_path
            .strip_prefix(&dir)
            .unwrap()
            .with_extension("")
            .display()
            .to_string();
        let mut reference = fll::read_file(fll_path).unwrap();
        let data = fld::read_file(fll_path.with_extension("fld")).unwrap();
        let expected = run(&mut reference, &data);
        for format in Format::ALL {
            let text = match save_str(&reference, format) {
                Ok(t) => t,
                Err(e) => {
                    refused.push((name.clone(), format, e.to_string()));
                    continue;
                }
            };
            let mut back = match load_str(&text, format) {
                Ok(e) => e,
                Err(e) => {
                    failures.push(format!(
                        "{name} written as {format} does not read back: {e}\n{text}"
                    ));
                    continue;
                }
            };
            let worst = same_outputs(&run(&mut back, &data), &expected);
            if worst > 1e-12 {
                failures.push(format!(
                    "{name}: {format} round trip changes outputs by {worst:.3e}"
                ));
            }
            // A second trip gives the very same text.
            match save_str(&back, format) {
                Ok(again) if again == text => {}
                Ok(_) => failures.push(format!(
                    "{name}: {format} text changes on a second round trip"
                )),
                Err(e) => failures.push(format!("{name}: {format} second write fails: {e}")),
            }
        }
        // jFuzzyLogic's dialect, where the engine fits it. It has no way to
        // state a resolution, so it carries exact integration.
        if let Ok(text) = fcl::write_with(&reference, Dialect::JFuzzyLogic) {
            let mut exact = reference.clone();
            for o in exact.outputs_mut() {
                if let Some(d) = o.defuzzifier {
                    o.defuzzifier =
                        Some(Defuzzifier::integral(d.kind(), Resolution::Exact).unwrap_or(d));
                }
            }
            let expected = run(&mut exact, &data);
            match fcl::parse(&text) {
                Ok(mut back) => {
                    let worst = same_outputs(&run(&mut back, &data), &expected);
                    if worst > 1e-12 {
                        failures.push(format!(
                            "{name}: jFuzzyLogic FCL round trip changes outputs by {worst:.3e}"
                        ));
                    }
                }
                Err(e) => failures.push(format!(
                    "{name}: jFuzzyLogic FCL does not read back: {e}\n{text}"
                )),
            }
        }
    }
    for (name, format, why) in &refused {
        let documented = *format == Format::Fis
            && FIS_CANNOT_HOLD
                .iter()
                .any(|(e, reason)| e == name && why.contains(reason));
        if !documented {
            failures.push(format!("{name}: cannot be written as {format}: {why}"));
        }
    }
    let refused_fis: Vec<&str> = refused
        .iter()
        .filter(|r| r.1 == Format::Fis)
        .map(|r| r.0.as_str())
        .collect();
    for (name, _) in FIS_CANNOT_HOLD {
        if !refused_fis.contains(name) {
            failures.push(format!(
                "{name} was documented as not expressible in FIS but was written"
            ));
        }
    }
}

fn jfl_tables(root: &Path, failures: &mut Vec<String>) {
    let dir = root.join("jfuzzylogic");
    let mut tables = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let stem = path.file_stem().unwrap().to_str().unwrap().to_string();
        if !(stem.starts_with("junit_")
            && stem != "junit_tipper"
            && path.extension().is_some_and(|e| e == "fcl"))
        {
            continue;
        }
        tables += 1;
        let engine = load_file(&path).unwrap_or_else(|e| panic!("{e}"));
        let table = std::fs::read_to_string(path.with_extension("txt")).unwrap();
        let mut lines = table.lines();
        let header: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
        let input = &engine.inputs()[0];
        let mut rows = 0;
        for line in lines {
            let v: Vec<f64> = line
                .split_whitespace()
                .map(|s| s.parse().unwrap())
                .collect();
            let x = v[0] / 100.0;
            for (k, term_name) in header[1..].iter().enumerate() {
                let term = input
                    .term(term_name)
                    .unwrap_or_else(|| panic!("{stem}: no term {term_name}"));
                let got = (term.membership(x) * 100.0).round();
                if got != v[k + 1] {
                    failures.push(format!(
                        "{stem}: {term_name}({x}) ×100 = {got}, jFuzzyLogic {}",
                        v[k + 1]
                    ));
                }
            }
            rows += 1;
        }
        assert!(rows >= 100, "{stem}: only {rows} rows");
    }
    assert_eq!(tables, 9, "expected nine membership-function tables");

    // junit_tipper: ×100 and rounded; one count off allowed only at a rounding boundary.
    let mut engine = load_file(dir.join("junit_tipper.fcl")).unwrap();
    let table = std::fs::read_to_string(dir.join("junit_tipper.txt")).unwrap();
    for line in table.lines().skip(1) {
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|s| s.parse().unwrap())
            .collect();
        let mut tip = [0.0];
        engine
            .evaluate(&[v[0] / 100.0, v[1] / 100.0], &mut tip)
            .unwrap();
        let scaled = tip[0] * 100.0;
        let near_boundary = (scaled.fract().abs() - 0.5).abs() < 0.1;
        if scaled.round() != v[2] && !(near_boundary && (scaled.round() - v[2]).abs() <= 1.0) {
            failures.push(format!(
                "junit_tipper: tip({}, {}) = {}, jFuzzyLogic {}",
                v[0] / 100.0,
                v[1] / 100.0,
                tip[0],
                v[2] / 100.0
            ));
        }
    }
    // tipper: full precision, jFuzzyLogic's own tolerance 1e-3.
    let mut engine = load_file(dir.join("tipper.fcl")).unwrap();
    let table = std::fs::read_to_string(dir.join("tipper.txt")).unwrap();
    let mut rows = 0;
    for line in table.lines() {
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|s| s.parse().unwrap())
            .collect();
        let mut tip = [0.0];
        engine.evaluate(&v[..2], &mut tip).unwrap();
        if (tip[0] - v[2]).abs() > 1e-3 {
            failures.push(format!(
                "tipper: tip({}, {}) = {}, jFuzzyLogic {}",
                v[0], v[1], tip[0], v[2]
            ));
        }
        rows += 1;
    }
    assert!(rows >= 100);
}

fn jfl_round_trips(root: &Path, failures: &mut Vec<String>) {
    let dir = root.join("jfuzzylogic");
    for (file, inputs) in [("robot.fcl", 4usize), ("tipper_with.fcl", 2)] {
        let mut engine = load_file(dir.join(file)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(engine.inputs().len(), inputs, "{file}");
        // Evaluate on a grid over the ranges: outputs finite wherever a rule fires.
        let mut finite = 0;
        let steps = 5;
        let total = (steps + 1usize).pow(inputs as u32);
        let mut grid = Vec::new();
        for k in 0..total {
            let mut rest = k;
            let point: Vec<f64> = engine
                .inputs()
                .iter()
                .map(|v| {
                    let i = rest % (steps + 1);
                    rest /= steps + 1;
                    v.minimum + (v.maximum - v.minimum) * i as f64 / steps as f64
                })
                .collect();
            grid.push(point);
        }
        let mut outputs = vec![0.0; engine.outputs().len()];
        let mut results = Vec::new();
        for p in &grid {
            engine.evaluate(p, &mut outputs).unwrap();
            finite += outputs.iter().filter(|o| o.is_finite()).count();
            results.push(outputs.clone());
        }
        if finite < total {
            failures.push(format!(
                "{file}: only {finite} finite outputs on a {total}-point grid"
            ));
        }
        for dialect in [Dialect::Fuzzylite, Dialect::JFuzzyLogic] {
            let text = fcl::write_with(&engine, dialect)
                .unwrap_or_else(|e| panic!("{file} {dialect:?}: {e}"));
            let mut back = fcl::parse(&text)
                .unwrap_or_else(|e| panic!("{file} {dialect:?} reads back: {e}\n{text}"));
            // Debug text of unevaluated engines, since NaN defaults make `==`
            // false on equal engines.
            let pristine = load_file(dir.join(file)).unwrap();
            if format!("{back:?}") != format!("{pristine:?}") {
                failures.push(format!("{file}: {dialect:?} write/read changes the engine"));
            }
            let again: Vec<Vec<f64>> = grid
                .iter()
                .map(|p| {
                    back.evaluate(p, &mut outputs).unwrap();
                    outputs.clone()
                })
                .collect();
            if same_outputs(&again, &results) != 0.0 {
                failures.push(format!("{file}: {dialect:?} round trip changes outputs"));
            }
        }
    }
    // Rule weights are kept.
    let engine = load_file(dir.join("tipper_with.fcl")).unwrap();
    let weights: Vec<f64> = engine.rule_blocks()[0]
        .rules
        .iter()
        .map(|r| r.weight)
        .collect();
    assert_eq!(weights, vec![0.8, 0.5, 0.9]);
}

#[test]
fn conformance_formats() {
    let Some(root) = conformance_root() else {
        return;
    };
    let mut failures = Vec::new();
    fuzzylite_exported_formats(&root, &mut failures);
    round_trips(&root, &mut failures);
    jfl_tables(&root, &mut failures);
    jfl_round_trips(&root, &mut failures);
    assert!(
        failures.is_empty(),
        "{} conformance failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
