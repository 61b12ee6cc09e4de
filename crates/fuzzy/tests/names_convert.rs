//! Names one format holds and another cannot (issue #15 item 14): a
//! MATLAB term `in0.0mf1` converted to FCL gave "internal error … does not
//! read back". Through every converter pair, `names::legal_names` must give
//! text the target reads back, computing the same outputs.

use fuzzynav_fuzzy::fcl::{self, Dialect};
use fuzzynav_fuzzy::names::{is_legal, legal_names};
use fuzzynav_fuzzy::{load_str, save_str, Engine, Format};

/// A Mamdani FIS with MATLAB-style names: dots, a space, a digit first, a
/// hedge and a keyword as term names.
const FIS: &str = "[System]
Name='tipper 2.0'
Type='mamdani'
NumInputs=2
NumOutputs=1
NumRules=3
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='service quality'
Range=[0 10]
NumMFs=2
MF1='in0.0mf1':'trimf',[-5 0 10]
MF2='in0.0mf2':'trimf',[0 10 15]

[Input2]
Name='0food'
Range=[0 10]
NumMFs=2
MF1='very':'trimf',[-5 0 10]
MF2='if':'trimf',[0 10 15]

[Output1]
Name='tip.pct'
Range=[0 30]
NumMFs=2
MF1='out1.mf1':'trimf',[0 5 15]
MF2='TERM':'trimf',[10 25 30]

[Rules]
1 1, 1 (1) : 1
2 0, 2 (1) : 1
1 2, 2 (0.5) : 2
";

/// An FLL engine with names FCL cannot hold.
const FLL: &str = "Engine: e.1
InputVariable: a.b
  enabled: true
  range: 0.000 1.000
  term: lo.w Triangle -1.000 0.000 1.000
  term: hi.gh Triangle 0.000 1.000 2.000
OutputVariable: y.z
  enabled: true
  range: 0.000 1.000
  aggregation: Maximum
  defuzzifier: Centroid 200
  default: nan
  term: small.1 Triangle -1.000 0.000 1.000
  term: large.1 Triangle 0.000 1.000 2.000
RuleBlock: rb.1
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if a.b is lo.w then y.z is small.1
  rule: if a.b is hi.gh then y.z is large.1
";

/// The targets: each format, and FCL in both dialects.
fn write(engine: &Engine, target: (Format, Dialect)) -> String {
    let text = match target {
        (Format::Fcl, d) => fcl::write_with(engine, d),
        (f, _) => save_str(engine, f),
    };
    text.unwrap_or_else(|e| panic!("cannot write as {}: {e}", target.0))
}

fn outputs(engine: &mut Engine) -> Vec<f64> {
    let n = engine.inputs().len();
    let mut all = Vec::new();
    let mut out = vec![0.0; engine.outputs().len()];
    for k in 0..25 {
        let inputs: Vec<f64> = (0..n)
            .map(|i| {
                let v = &engine.inputs()[i];
                let f = ((k * (i + 2)) % 11) as f64 / 10.0;
                v.minimum + f * (v.maximum - v.minimum)
            })
            .collect();
        engine.evaluate(&inputs, &mut out).unwrap();
        all.extend_from_slice(&out);
    }
    all
}

/// The same outputs, up to the sampling a format may impose on an integral
/// defuzzifier (jFuzzyLogic's FCL has no "200 samples"): names are what
/// is tested here, the numbers of each format elsewhere.
fn close(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() <= 1e-4, "{what}: {x} vs {y}");
    }
}

fn every_name(e: &Engine) -> Vec<String> {
    let mut names = vec![];
    for v in e.inputs() {
        names.push(v.name.clone());
        names.extend(v.terms.iter().map(|t| t.name.clone()));
    }
    for v in e.outputs() {
        names.push(v.name.clone());
        names.extend(v.terms.iter().map(|t| t.name.clone()));
    }
    names
}

#[test]
fn every_converter_pair_reads_back_with_the_same_outputs() {
    let targets = [
        (Format::Fcl, Dialect::Fuzzylite),
        (Format::Fcl, Dialect::JFuzzyLogic),
        (Format::Fis, Dialect::Fuzzylite),
        (Format::Fll, Dialect::Fuzzylite),
    ];
    let mut pairs = 0;
    for (source, text) in [(Format::Fis, FIS), (Format::Fll, FLL)] {
        let mut original = load_str(text, source).unwrap();
        let expected = outputs(&mut original);
        for first in targets {
            let (renamed, notes) = legal_names(&original, first.0);
            let written = write(&renamed, first);
            let mut back = load_str(&written, first.0)
                .unwrap_or_else(|e| panic!("{source} → {}: {e}\n{written}", first.0));
            close(
                &outputs(&mut back),
                &expected,
                &format!("{source} → {}", first.0),
            );
            assert!(every_name(&back).iter().all(|n| is_legal(n, first.0)));
            if source != first.0 && first.0 == Format::Fcl {
                assert!(
                    notes.iter().any(|r| r.from.contains('.')),
                    "renames are reported: {notes:?}"
                );
            }
            // And on to every other target.
            for second in targets {
                let (again, _) = legal_names(&back, second.0);
                let text2 = write(&again, second);
                let mut back2 = load_str(&text2, second.0).unwrap_or_else(|e| {
                    panic!("{source} → {} → {}: {e}\n{text2}", first.0, second.0)
                });
                close(
                    &outputs(&mut back2),
                    &expected,
                    &format!("{source} → {} → {}", first.0, second.0),
                );
                pairs += 1;
            }
        }
    }
    assert_eq!(pairs, 32);
}

#[test]
fn an_fis_term_like_in0_0mf1_is_renamed_for_fcl_and_said_so() {
    let e = load_str(FIS, Format::Fis).unwrap();
    let (fcl_engine, notes) = legal_names(&e, Format::Fcl);
    let text = write(&fcl_engine, (Format::Fcl, Dialect::Fuzzylite));
    assert!(text.contains("TERM in0_0mf1 :="), "{text}");
    let shown: Vec<String> = notes.iter().map(|r| r.to_string()).collect();
    assert!(
        shown.contains(&"term of input `service_quality` `in0.0mf1` written as `in0_0mf1`".into()),
        "{shown:?}"
    );
    assert!(shown
        .iter()
        .any(|s| s.contains("`very` written as `very_`")));
    assert!(shown
        .iter()
        .any(|s| s.contains("`0food` written as `_0food`")));
    // FIS itself holds every one of these names: nothing renamed.
    assert!(legal_names(&e, Format::Fis).1.is_empty());
}
