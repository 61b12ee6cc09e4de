//! The FLL, FLD, rule and formula parsers never panic: arbitrary text and
//! mutations of a valid engine give either a value or a typed error, and
//! whatever parses also builds and evaluates without panicking.

use fuzzynav_fuzzy::{fld, fll, Formula, Rule};
use proptest::prelude::*;

const ENGINE: &str = "Engine: e
InputVariable: a
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: lo Ramp 1 0
  term: mid Triangle 0 0.5 1
  term: hi Discrete 0 0 0.5 0.2 1 1
OutputVariable: y
  enabled: true
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 50
  default: nan
  lock-previous: false
  term: lo Gaussian 0 0.2
  term: hi Function x*x
RuleBlock: r
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: AlgebraicProduct
  activation: Highest 2
  rule: if a is very lo or a is not hi then y is lo
  rule: if (a is mid and a is any) then y is hi with 0.5
";

fn exercise(text: &str) {
    if let Ok(mut e) = fll::parse(text) {
        let n = e.inputs().len();
        let mut out = vec![0.0; e.outputs().len()];
        for x in [0.0, 0.3, 1.0, -5.0, f64::NAN] {
            let _ = e.evaluate(&vec![x; n], &mut out);
        }
        let _ = fll::parse(&fll::write(&e));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1500, failure_persistence: None, .. ProptestConfig::default() })]

    #[test]
    fn arbitrary_text(s in "\\PC{0,200}") {
        exercise(&s);
        let _ = fld::parse(&s);
        let _ = Rule::parse(&s);
        let _ = Formula::parse(&s);
    }

    #[test]
    fn mutated_engine(pos in 0usize..ENGINE.len(), len in 0usize..12, insert in "[ -~\\n]{0,12}") {
        let mut text = ENGINE.to_string();
        let start = pos.min(text.len());
        let end = (start + len).min(text.len());
        if text.is_char_boundary(start) && text.is_char_boundary(end) {
            text.replace_range(start..end, &insert);
            exercise(&text);
        }
    }

    #[test]
    fn rule_like_text(s in "(if|IF|\\(|\\)| |a|is|very|not|any|and|or|then|y|lo|with|0\\.5|,|;){0,30}") {
        let _ = Rule::parse(&s).map(|r| Rule::parse(&r.to_string()).expect("printed rules reparse"));
    }
}

#[test]
fn the_seed_engine_parses() {
    let mut e = fll::parse(ENGINE).unwrap();
    let mut out = [0.0];
    e.evaluate(&[0.3], &mut out).unwrap();
    assert!(out[0].is_finite());
}
