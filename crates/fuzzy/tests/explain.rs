//! The rule viewer's firing strengths agree with what the engine computes.

use fuzzynav_fuzzy::explain::rule_firings;

const SUGENO: &str = "Engine: s
InputVariable: x
  range: 0 1
  term: lo Ramp 1 0
  term: hi Ramp 0 1
InputVariable: z
  range: 0 1
  term: hi Ramp 0 1
OutputVariable: y
  range: 0 10
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  term: zero Constant 0
  term: ten Constant 10
  term: five Constant 5
RuleBlock: b
  conjunction: AlgebraicProduct
  disjunction: Maximum
  implication: none
  rule: if x is lo then y is zero
  rule: if x is very hi and z is hi then y is ten with 0.5
  rule: if x is not lo or z is somewhat hi then y is five
";

#[test]
fn strengths_reproduce_the_weighted_average() {
    let mut e = fuzzynav_fuzzy::fll::parse(SUGENO).unwrap();
    for x in [0.1, 0.35, 0.5, 0.8, 0.95] {
        for z in [0.0, 0.3, 0.9] {
            let f = rule_firings(&e, &[x, z]).unwrap();
            assert_eq!(f.len(), 3);
            // Hand-checked degrees: hedges, product, weight, not, max.
            assert!((f[1].strength - 0.5 * x * x * z).abs() < 1e-12);
            assert!((f[2].strength - x.max(z.sqrt())).abs() < 1e-12);
            let z_of = [0.0, 10.0, 5.0];
            let num: f64 = f.iter().zip(z_of).map(|(r, c)| r.strength * c).sum();
            let den: f64 = f.iter().map(|r| r.strength).sum();
            let y = e.evaluate_named(&[("x", x), ("z", z)]).unwrap()[0];
            assert!(
                (num / den - y).abs() < 1e-9,
                "x={x} z={z}: {} vs {y}",
                num / den
            );
        }
    }
    assert!(rule_firings(&e, &[0.5]).is_err());
}
