//! Conformance with fuzzylite 6.0: every engine under
//! `$FUZZYNAV_CONFORMANCE/fuzzylite`, loaded from `.fll`, reproduces its
//! `.fld` on every row within 1e-6·max(1, |ref|); and survives an FLL
//! write → read round trip with identical outputs.

use fuzzynav_fuzzy::{fld, fll};
use std::path::PathBuf;

const TOLERANCE: f64 = 1e-6;

fn conformance_dir() -> PathBuf {
    fuzzynav_fuzzy::conformance::folder("fuzzylite").unwrap_or_else(|e| panic!("{e}"))
}

fn engines() -> Vec<(PathBuf, PathBuf)> {
    let flls = fuzzynav_fuzzy::conformance::files(&conformance_dir(), "fll").unwrap();
    assert!(
        flls.len() >= 20,
        "expected the fuzzylite engines, found {}",
        flls.len()
    );
    flls.into_iter()
        .map(|p| {
            let d = p.with_extension("fld");
            assert!(d.is_file(), "{} has no .fld", p.display());
            (p, d)
        })
        .collect()
}

#[test]
fn every_engine_reproduces_its_dataset() {
    if fuzzynav_fuzzy::conformance::for_test("fuzzylite").is_none() {
        return;
    }
    let mut failures = Vec::new();
    let mut checked = 0;
    for (fll_path, fld_path) in engines() {
        let mut engine = fll::read_file(&fll_path).unwrap_or_else(|e| panic!("{e}"));
        let data = fld::read_file(&fld_path).unwrap_or_else(|e| panic!("{e}"));
        let report = fld::check(&mut engine, &data).unwrap_or_else(|e| panic!("{e}"));
        assert!(report.rows > 0 && !report.outputs.is_empty());
        checked += report.rows;
        eprintln!(
            "{}: worst error {:e} over {} rows",
            fll_path.display(),
            report.worst(),
            report.rows
        );
        for (k, name) in report.outputs.iter().enumerate() {
            if report.max_error[k].is_nan() || report.max_error[k] > TOLERANCE {
                failures.push(format!(
                    "{}: output {name}: error {:e} at row {}",
                    fll_path.display(),
                    report.max_error[k],
                    report.worst_row[k] + 1
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(checked > 20_000);
}

#[test]
fn fll_round_trip_gives_identical_outputs() {
    if fuzzynav_fuzzy::conformance::for_test("fuzzylite").is_none() {
        return;
    }
    for (fll_path, fld_path) in engines() {
        let mut original = fll::read_file(&fll_path).unwrap_or_else(|e| panic!("{e}"));
        let text = fll::write(&original);
        let mut reread = fll::parse(&text).unwrap_or_else(|e| {
            panic!("{}: rereading written FLL: {e}\n{text}", fll_path.display())
        });
        assert_eq!(
            fll::write(&reread),
            text,
            "{}: writer not stable",
            fll_path.display()
        );
        let data = fld::read_file(&fld_path).unwrap();
        let n_in = original.inputs().len();
        let mut a = vec![0.0; original.outputs().len()];
        let mut b = a.clone();
        for row in &data.rows {
            original.evaluate(&row[..n_in], &mut a).unwrap();
            reread.evaluate(&row[..n_in], &mut b).unwrap();
            for (x, y) in a.iter().zip(&b) {
                assert!(
                    x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
                    "{}: {x} vs {y}",
                    fll_path.display()
                );
            }
        }
    }
}

/// Exact integration agrees with very fine fuzzylite-style sampling on
/// every conformance engine whose outputs are piecewise linear.
#[test]
fn exact_integration_matches_fine_sampling_on_real_engines() {
    if fuzzynav_fuzzy::conformance::for_test("fuzzylite").is_none() {
        return;
    }
    use fuzzynav_fuzzy::{Defuzzifier, Resolution};
    let mut compared = 0;
    for (fll_path, fld_path) in engines() {
        let engine = fll::read_file(&fll_path).unwrap();
        let integral: Vec<usize> = (0..engine.outputs().len())
            .filter(|&i| {
                engine.outputs()[i]
                    .defuzzifier
                    .is_some_and(|d| d.resolution().is_some())
            })
            .collect();
        if integral.is_empty()
            || !integral.iter().all(|&i| {
                engine.outputs()[i]
                    .terms
                    .iter()
                    .all(|t| t.term.is_piecewise_linear())
            })
        {
            continue;
        }
        let with = |r: Resolution| {
            let mut e = engine.clone();
            for &i in &integral {
                let d = e.outputs()[i].defuzzifier.unwrap();
                e.outputs_mut()[i].defuzzifier = Defuzzifier::integral(d.kind(), r);
            }
            e
        };
        let (mut exact, mut fine) = (with(Resolution::Exact), with(Resolution::Samples(20_000)));
        let data = fld::read_file(&fld_path).unwrap();
        let n_in = engine.inputs().len();
        let mut a = vec![0.0; engine.outputs().len()];
        let mut b = a.clone();
        for row in data.rows.iter().step_by(9) {
            exact.evaluate(&row[..n_in], &mut a).unwrap();
            fine.evaluate(&row[..n_in], &mut b).unwrap();
            for &i in &integral {
                let o = &engine.outputs()[i];
                let tol = 1e-3 * (o.maximum - o.minimum);
                assert!(
                    (a[i] - b[i]).abs() <= tol || (a[i].is_nan() && b[i].is_nan()),
                    "{}: output {} at {:?}: exact {} vs sampled {}",
                    fll_path.display(),
                    o.name,
                    &row[..n_in],
                    a[i],
                    b[i]
                );
                compared += 1;
            }
        }
    }
    assert!(compared > 500, "compared {compared}");
}
