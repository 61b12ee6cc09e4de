//! Inference and defuzzification behaviour: exact vs sampled integration,
//! Mamdani vs Larsen, Takagi–Sugeno, Tsukamoto, activation methods, rule
//! weights, hedges, NaN and range handling, and rule-name errors.

use fuzzynav_fuzzy::*;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// One input `x` on [0, 1] with ramps, one output `y` with `terms`, rules
/// `if x is hi then y is <t>` for each output term and the given degrees.
fn single_output(terms: Vec<(&str, Term)>, d: Defuzzifier, larsen: bool) -> Engine {
    let mut out = OutputVariable::new("y", 0.0, 3.0);
    out.defuzzifier = Some(d);
    for (n, t) in &terms {
        out = out.with_term(*n, t.clone());
    }
    let input = InputVariable::new("x", 0.0, 1.0)
        .with_term("hi", Term::ramp(0.0, 1.0).unwrap())
        .with_term("lo", Term::ramp(1.0, 0.0).unwrap());
    let mut block = if larsen {
        RuleBlock::larsen("b")
    } else {
        RuleBlock::mamdani("b")
    };
    block = block
        .with_rule(&format!("if x is hi then y is {}", terms[0].0))
        .unwrap();
    if terms.len() > 1 {
        block = block
            .with_rule(&format!("if x is lo then y is {}", terms[1].0))
            .unwrap();
    }
    Engine::new("t")
        .with_input(input)
        .with_output(out)
        .with_rule_block(block)
}

fn eval1(e: &mut Engine, x: f64) -> f64 {
    let mut y = [0.0];
    e.evaluate(&[x], &mut y).unwrap();
    y[0]
}

#[test]
fn exact_centroid_and_bisector_of_a_right_triangle() {
    // μ(y) = (3 − y)/3 on [0, 3]: centroid 1, half area at 3 − √4.5.
    let tri = Term::triangle(0.0, 0.0, 3.0).unwrap();
    let mut c = single_output(
        vec![("t", tri.clone())],
        Defuzzifier::Centroid(Resolution::Exact),
        false,
    );
    assert!(close(eval1(&mut c, 1.0), 1.0, 1e-12));
    let mut b = single_output(
        vec![("t", tri)],
        Defuzzifier::Bisector(Resolution::Exact),
        false,
    );
    assert!(close(eval1(&mut b, 1.0), 3.0 - 4.5f64.sqrt(), 1e-12));
}

#[test]
fn exact_clipped_and_scaled_sets() {
    // Triangle (0, 1, 3) clipped at 0.5 (x = 0.5, Mamdani) is the trapezoid
    // (0, 0.5, 2, 3) at height 0.5: centroid by hand = 17/12.
    let tri = Term::triangle(0.0, 1.0, 3.0).unwrap();
    let mut m = single_output(
        vec![("t", tri.clone())],
        Defuzzifier::Centroid(Resolution::Exact),
        false,
    );
    let trapezoid_centroid = {
        // Pieces: rise 0..0.5, flat 0.5..2, fall 2..3 (height 0.5).
        let area = 0.5 * 0.5 * 0.5 + 1.5 * 0.5 + 0.5 * 1.0 * 0.5;
        let moment = 0.5 * 0.5 * 0.5 * (2.0 / 3.0 * 0.5)
            + 1.5 * 0.5 * 1.25
            + 0.5 * 1.0 * 0.5 * (2.0 + 1.0 / 3.0);
        moment / area
    };
    assert!(close(eval1(&mut m, 0.5), trapezoid_centroid, 1e-12));
    // Larsen scales instead: the centroid of a scaled triangle is unchanged, (0+1+3)/3.
    let mut l = single_output(
        vec![("t", tri)],
        Defuzzifier::Centroid(Resolution::Exact),
        true,
    );
    assert!(close(eval1(&mut l, 0.5), 4.0 / 3.0, 1e-12));
    assert!(close(eval1(&mut l, 0.2), 4.0 / 3.0, 1e-12));
}

#[test]
fn sampled_converges_to_exact() {
    let terms = vec![
        ("a", Term::triangle(0.0, 0.7, 1.9).unwrap()),
        ("b", Term::trapezoid(1.0, 1.6, 2.2, 3.0).unwrap()),
    ];
    for kind in [
        DefuzzifierKind::Centroid,
        DefuzzifierKind::Bisector,
        DefuzzifierKind::CenterOfSums,
    ] {
        for larsen in [false, true] {
            let mut exact = single_output(
                terms.clone(),
                Defuzzifier::integral(kind, Resolution::Exact).unwrap(),
                larsen,
            );
            let mut last_err = f64::INFINITY;
            for x in [0.13, 0.5, 0.77] {
                let e = eval1(&mut exact, x);
                let mut errs = Vec::new();
                for n in [100u32, 1_000, 10_000, 100_000] {
                    let mut s = single_output(
                        terms.clone(),
                        Defuzzifier::integral(kind, Resolution::Samples(n)).unwrap(),
                        larsen,
                    );
                    errs.push((eval1(&mut s, x) - e).abs());
                }
                // fuzzylite's bisector walks sample by sample: O(1/N) error.
                let tol = if kind == DefuzzifierKind::Bisector {
                    5e-5
                } else {
                    1e-6
                };
                assert!(errs[3] < tol, "{kind} larsen={larsen} x={x}: {errs:?}");
                assert!(errs[3] < errs[1], "{kind}: not converging {errs:?}");
                assert!(
                    errs[3] < errs[0] || errs[0] < 1e-9,
                    "{kind}: no convergence {errs:?}"
                );
                last_err = errs[3];
            }
            assert!(last_err.is_finite());
        }
    }
}

#[test]
fn maxima_defuzzifiers() {
    // Trapezoid plateau [1, 2] (full activation at x = 1).
    let trap = Term::trapezoid(0.5, 1.0, 2.0, 2.5).unwrap();
    for (kind, want) in [
        (DefuzzifierKind::SmallestOfMaximum, 1.0),
        (DefuzzifierKind::MeanOfMaximum, 1.5),
        (DefuzzifierKind::LargestOfMaximum, 2.0),
    ] {
        let mut e = single_output(
            vec![("t", trap.clone())],
            Defuzzifier::integral(kind, Resolution::Exact).unwrap(),
            false,
        );
        assert!(close(eval1(&mut e, 1.0), want, 1e-12), "{kind} exact");
        let mut s = single_output(
            vec![("t", trap.clone())],
            Defuzzifier::integral(kind, Resolution::Samples(3000)).unwrap(),
            false,
        );
        assert!(close(eval1(&mut s, 1.0), want, 1e-3), "{kind} sampled");
    }
    // fuzzylite 6.0 MeanOfMaximum takes the FIRST plateau only.
    let two = vec![
        ("a", Term::trapezoid(0.0, 0.2, 0.8, 1.0).unwrap()),
        ("b", Term::trapezoid(2.0, 2.2, 2.8, 3.0).unwrap()),
    ];
    let mut mom = single_output(two, Defuzzifier::MeanOfMaximum(Resolution::Exact), false);
    // x = 0.5: both rules fire at 0.5; first plateau is [0.1, 0.9].
    assert!(close(eval1(&mut mom, 0.5), 0.5, 1e-12));
}

#[test]
fn centre_of_sums_counts_overlaps_twice() {
    // Larsen: degrees 0.75 and 0.25 on triangles with centroids 1 and 2 (area 1 each).
    let terms = vec![
        ("a", Term::triangle(0.0, 1.0, 2.0).unwrap()),
        ("b", Term::triangle(1.0, 2.0, 3.0).unwrap()),
    ];
    let mut cos = single_output(
        terms.clone(),
        Defuzzifier::CenterOfSums(Resolution::Exact),
        true,
    );
    let want = (0.75 * 1.0 + 0.25 * 2.0) / (0.75 + 0.25);
    assert!(close(eval1(&mut cos, 0.75), want, 1e-12));
    let mut centroid = single_output(terms, Defuzzifier::Centroid(Resolution::Exact), true);
    assert!(
        (eval1(&mut centroid, 0.75) - want).abs() > 1e-3,
        "max-aggregation differs"
    );
}

fn ts_engine(activation: Activation, d: Defuzzifier) -> Engine {
    let x = InputVariable::new("x", 0.0, 1.0)
        .with_term("a", Term::triangle(0.0, 0.0, 1.0).unwrap())
        .with_term("b", Term::triangle(0.0, 0.5, 1.0).unwrap())
        .with_term("c", Term::triangle(0.0, 1.0, 1.0).unwrap());
    let mut y = OutputVariable::new("y", -10.0, 10.0)
        .with_term("one", Term::constant(1.0).unwrap())
        .with_term("two", Term::constant(2.0).unwrap())
        .with_term("lin", Term::linear(vec![4.0, 3.0]).unwrap());
    y.aggregation = None;
    y.defuzzifier = Some(d);
    let mut b = RuleBlock::mamdani("ts")
        .with_rule("if x is a then y is one")
        .unwrap()
        .with_rule("if x is b then y is two")
        .unwrap()
        .with_rule("if x is c then y is lin")
        .unwrap();
    b.implication = None;
    b.activation = activation;
    Engine::new("ts")
        .with_input(x)
        .with_output(y)
        .with_rule_block(b)
}

#[test]
fn takagi_sugeno_and_activation_methods() {
    // x = 0.25: degrees a 0.75, b 0.5, c 0.25; lin = 4·0.25 + 3 = 4.
    let wa = Defuzzifier::WeightedAverage(WeightedKind::TakagiSugeno);
    let ws = Defuzzifier::WeightedSum(WeightedKind::TakagiSugeno);
    let x = 0.25;
    let mut general = ts_engine(Activation::General, wa);
    let want = (0.75 * 1.0 + 0.5 * 2.0 + 0.25 * 4.0) / 1.5;
    assert!(close(eval1(&mut general, x), want, 1e-12));
    let mut highest = ts_engine(Activation::Highest { rules: 1 }, wa);
    assert!(close(eval1(&mut highest, x), 1.0, 1e-12));
    let mut lowest = ts_engine(Activation::Lowest { rules: 1 }, wa);
    assert!(close(eval1(&mut lowest, x), 4.0, 1e-12));
    let mut first = ts_engine(
        Activation::First {
            rules: 2,
            threshold: 0.0,
        },
        wa,
    );
    assert!(close(eval1(&mut first, x), (0.75 + 1.0) / 1.25, 1e-12));
    let mut last = ts_engine(
        Activation::Last {
            rules: 1,
            threshold: 0.0,
        },
        wa,
    );
    assert!(close(eval1(&mut last, x), 4.0, 1e-12));
    let mut thr = ts_engine(
        Activation::Threshold {
            comparison: Comparison::GreaterOrEqual,
            value: 0.5,
        },
        wa,
    );
    assert!(close(eval1(&mut thr, x), (0.75 + 1.0) / 1.25, 1e-12));
    // Weighted sum of proportional degrees equals the weighted average.
    let mut prop = ts_engine(Activation::Proportional, ws);
    assert!(close(eval1(&mut prop, x), want, 1e-12));
    let mut sum = ts_engine(Activation::General, ws);
    assert!(close(eval1(&mut sum, x), 0.75 + 1.0 + 1.0, 1e-12));
    assert_eq!(general.kind(), EngineKind::TakagiSugeno);
}

#[test]
fn tsukamoto_inverts_monotonic_terms() {
    let x = InputVariable::new("x", 0.0, 1.0).with_term("hi", Term::ramp(0.0, 1.0).unwrap());
    let mut y = OutputVariable::new("y", 0.0, 10.0).with_term("up", Term::ramp(2.0, 6.0).unwrap());
    y.aggregation = None;
    y.defuzzifier = Some(Defuzzifier::WeightedAverage(WeightedKind::Automatic));
    let mut b = RuleBlock::mamdani("b")
        .with_rule("if x is hi then y is up")
        .unwrap();
    b.implication = None;
    let mut e = Engine::new("tsukamoto")
        .with_input(x)
        .with_output(y)
        .with_rule_block(b);
    assert_eq!(e.kind(), EngineKind::Tsukamoto);
    // Degree 0.25 → the ramp reaches 0.25 at 2 + 0.25·4 = 3.
    assert!(close(eval1(&mut e, 0.25), 3.0, 1e-12));
    assert!(close(eval1(&mut e, 0.75), 5.0, 1e-12));
}

#[test]
fn weights_hedges_and_any() {
    let x = InputVariable::new("x", 0.0, 1.0).with_term("hi", Term::ramp(0.0, 1.0).unwrap());
    let mut y = OutputVariable::new("y", 0.0, 1.0)
        .with_term("one", Term::constant(1.0).unwrap())
        .with_term("zero", Term::constant(0.0).unwrap());
    y.aggregation = None;
    y.defuzzifier = Some(Defuzzifier::WeightedAverage(WeightedKind::TakagiSugeno));
    let mut b = RuleBlock::mamdani("b")
        .with_rule("if x is very hi then y is one with 0.5")
        .unwrap()
        .with_rule("if x is any then y is zero with 0.1")
        .unwrap();
    b.implication = None;
    let mut e = Engine::new("w")
        .with_input(x)
        .with_output(y)
        .with_rule_block(b);
    // x = 0.8: w1 = 0.5·0.64 = 0.32, w2 = 0.1.
    assert!(close(eval1(&mut e, 0.8), 0.32 / 0.42, 1e-12));
    let text = fll::write(&e);
    assert!(
        text.contains("rule: if x is very hi then y is one with 0.5"),
        "{text}"
    );
    assert!(text.contains("rule: if x is any then y is zero with 0.1"));
}

#[test]
fn nan_lock_range_and_lock_previous() {
    let tri = Term::triangle(0.0, 1.0, 3.0).unwrap();
    let mut e = single_output(
        vec![("t", tri)],
        Defuzzifier::Centroid(Resolution::Samples(100)),
        false,
    );
    assert!(eval1(&mut e, f64::NAN).is_nan(), "NaN in, NaN out");
    // Out of range without lock: the ramp saturates anyway; x = 0 fires nothing → default NaN.
    assert!(eval1(&mut e, 0.0).is_nan());
    e.outputs_mut()[0].default_value = 7.0;
    assert_eq!(eval1(&mut e, 0.0), 7.0);
    e.outputs_mut()[0].lock_previous = true;
    let v = eval1(&mut e, 0.6);
    assert_eq!(eval1(&mut e, 0.0), v, "lock-previous keeps the last value");
    // Input lock-range clamps: -5 behaves as 0 and 5 as 1.
    let mut ts = ts_engine(
        Activation::General,
        Defuzzifier::WeightedAverage(WeightedKind::TakagiSugeno),
    );
    ts.inputs_mut()[0].lock_range = true;
    let at_one = eval1(&mut ts, 1.0);
    assert_eq!(eval1(&mut ts, 5.0), at_one);
    // Output lock-range clamps the result.
    ts.inputs_mut()[0].lock_range = false;
    ts.outputs_mut()[0].minimum = 0.0;
    ts.outputs_mut()[0].maximum = 1.5;
    ts.outputs_mut()[0].lock_range = true;
    assert_eq!(eval1(&mut ts, 1.0), 1.5);
}

#[test]
fn rules_naming_unknown_things_are_rejected_by_name() {
    let base = || {
        Engine::new("e")
            .with_input(
                InputVariable::new("A", -1.0, 1.0).with_term("NS", Term::ramp(0.0, -1.0).unwrap()),
            )
            .with_output(
                OutputVariable::new("St", -1.0, 1.0)
                    .with_term("NM", Term::triangle(-1.0, -0.5, 0.0).unwrap()),
            )
    };
    for (rule, needle) in [
        ("IF (B is NS) THEN (St is NM)", "unknown variable `B`"),
        ("IF (A is PB) THEN (St is NM)", "no term `PB`"),
        (
            "IF (A is NS) THEN (Vt is NM)",
            "unknown output variable `Vt`",
        ),
        ("IF (A is NS) THEN (St is ZZ)", "no term `ZZ`"),
        ("IF (A is NS) THEN (A is NS)", "is an input"),
    ] {
        let e = base().with_rule_block(RuleBlock::mamdani("r").with_rule(rule).unwrap());
        let err = e.validate().unwrap_err().to_string();
        assert!(err.contains(needle), "{rule}: {err}");
        assert!(err.contains("column"), "{err}");
    }
    let e = RuleBlock::mamdani("r")
        .with_rule("IF (A is kinda NS) THEN (St is NM)")
        .unwrap_err();
    assert_eq!(e.found, "`kinda`");
    assert!(e.expected.contains("hedge"));
}

#[test]
fn outputs_feed_later_rules() {
    // SimpleDimmerChained-style: a second rule set reads the first output's fuzzy value.
    let text = "Engine: chain
InputVariable: a
  range: 0 1
  term: lo Ramp 1 0
  term: hi Ramp 0 1
OutputVariable: b
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid exact
  default: nan
  term: lo Triangle 0 0 1
  term: hi Triangle 0 1 1
OutputVariable: c
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid exact
  default: nan
  term: lo Triangle 0 0 1
  term: hi Triangle 0 1 1
RuleBlock: r
  implication: Minimum
  rule: if a is hi then b is hi
  rule: if a is lo then b is lo
  rule: if b is hi then c is lo
  rule: if b is lo then c is hi
";
    let mut e = fll::parse(text).unwrap();
    let mut out = [0.0; 2];
    e.evaluate(&[1.0], &mut out).unwrap();
    assert!(
        close(out[0], 2.0 / 3.0, 1e-12) && close(out[1], 1.0 / 3.0, 1e-12),
        "{out:?}"
    );
    // Written and read back: same behaviour, `exact` survives.
    let mut again = fll::parse(&fll::write(&e)).unwrap();
    let mut out2 = [0.0; 2];
    again.evaluate(&[1.0], &mut out2).unwrap();
    assert_eq!(out, out2);
    assert!(fll::write(&e).contains("defuzzifier: Centroid exact"));
}

#[test]
fn fll_errors_name_line_and_column() {
    let e = fll::parse("Engine: x\nInputVariable: a\n  range: 0 one\n").unwrap_err();
    assert_eq!((e.line, e.column), (3, 10));
    assert!(e.message.contains("expected a number, found `one`"), "{e}");
    let e = fll::parse("Engine: x\nInputVariable: a\n  term: t Triangl 0 1 2\n").unwrap_err();
    assert!(e.message.contains("unknown term kind `Triangl`"), "{e}");
    let e = fll::parse(
        "Engine: x\nInputVariable: a\n  range: 0 1\n  term: t Triangle 0 1 2\nOutputVariable: y\n  range: 0 1\n  term: u Constant 1\nRuleBlock: b\n  rule: if a is t then y is v\n",
    )
    .unwrap_err();
    assert_eq!(e.line, 9);
    assert!(e.message.contains("no term `v`"), "{e}");
    let e = fll::parse("Engine: x\nInputVariable: a\n  term: t Triangle 2 1 0\n").unwrap_err();
    assert!(e.message.contains("a ≤ b ≤ c"), "{e}");
}

#[test]
fn hybrid_engine_mixes_mamdani_and_takagi_sugeno_outputs() {
    let text = "Engine: hybrid
InputVariable: x
  range: 0 1
  term: lo Ramp 1 0
  term: hi Ramp 0 1
OutputVariable: mamdani
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid exact
  term: lo Triangle 0 0 1
  term: hi Triangle 0 1 1
OutputVariable: sugeno
  range: 0 10
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  term: lo Constant 0
  term: hi Linear 10 0
RuleBlock: r
  conjunction: Minimum
  implication: Minimum
  rule: if x is lo then mamdani is lo and sugeno is lo
  rule: if x is hi then mamdani is hi and sugeno is hi
";
    let mut e = fll::parse(text).unwrap();
    assert_eq!(e.kind(), EngineKind::Hybrid);
    let mut out = [0.0; 2];
    e.evaluate(&[1.0], &mut out).unwrap();
    assert!(close(out[0], 2.0 / 3.0, 1e-12), "{out:?}");
    assert!(close(out[1], 10.0, 1e-12), "{out:?}");
    e.evaluate(&[0.5], &mut out).unwrap();
    assert!(
        close(out[0], 0.5, 1e-12) && close(out[1], 2.5, 1e-12),
        "{out:?}"
    );
}

#[test]
fn tsukamoto_inverts_a_sigmoid_as_fuzzylite_7_without_clamping() {
    let x = InputVariable::new("x", 0.0, 1.0).with_term("hi", Term::ramp(0.0, 1.0).unwrap());
    let mut y = OutputVariable::new("y", 0.0, 10.0).with_term(
        "up",
        Term::Sigmoid {
            inflection: 5.0,
            slope: 2.0,
        },
    );
    y.aggregation = None;
    y.defuzzifier = Some(Defuzzifier::WeightedAverage(WeightedKind::Tsukamoto));
    let mut b = RuleBlock::mamdani("b")
        .with_rule("if x is hi then y is up")
        .unwrap();
    b.implication = None;
    let mut e = Engine::new("sigmoid")
        .with_input(x)
        .with_output(y)
        .with_rule_block(b);
    // Degree 0.5 is the inflection; 0.8 inverts to 5 + ln(4)/2.
    assert!(close(eval1(&mut e, 0.5), 5.0, 1e-12));
    assert!(close(eval1(&mut e, 0.8), 5.0 + 4f64.ln() / 2.0, 1e-12));
    // Within 1e-6 of 1: beyond the range (fuzzylite 6 gave 10), and at 1
    // exactly: +∞, as fuzzylite 7.
    let near = eval1(&mut e, 1.0 - 1e-7);
    assert!(near > 10.0, "{near}");
    assert_eq!(eval1(&mut e, 1.0), f64::INFINITY);
}
