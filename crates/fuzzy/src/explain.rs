//! Why an engine gave its outputs: every rule's firing strength at one
//! point, as MATLAB's `ruleview` and fuzzylite's rule activation show it.
//!
//! The strengths are computed here from the rule text and the block's
//! operators (weight × antecedent degree), independently of the compiled
//! program that [`Engine::evaluate`] runs, so a test can hold one against
//! the other.
//!
//! ```
//! let text = "Engine: e\nInputVariable: x\n  range: 0 1\n  term: hi Ramp 0 1\n\
//!     OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n\
//!     term: up Ramp 0 1\nRuleBlock: b\n  conjunction: Minimum\n  implication: Minimum\n\
//!     rule: if x is very hi then y is up\n";
//! let engine = fuzzynav_fuzzy::fll::parse(text).unwrap();
//! let fired = fuzzynav_fuzzy::explain::rule_firings(&engine, &[0.5]).unwrap();
//! assert!((fired[0].strength - 0.25).abs() < 1e-12);
//! ```

use crate::engine::Engine;
use crate::rule::{Expression, Proposition};

/// One rule at one point.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleFiring {
    /// The rule block's name.
    pub block: String,
    /// The rule's place in its block, from 1.
    pub number: usize,
    /// The rule as text.
    pub rule: String,
    /// Weight × the antecedent's degree (0 for a disabled rule or block).
    pub strength: f64,
    /// Each conclusion: output variable and term.
    pub conclusions: Vec<(String, String)>,
}

/// Why a rule cannot be explained.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExplainError {
    /// `inputs` does not have one value per input variable.
    #[error("{expected} input values expected, {found} given")]
    Arity {
        /// Inputs of the engine.
        expected: usize,
        /// Values given.
        found: usize,
    },
    /// A proposition over something that is not an input (chained engines).
    #[error("rule {number} of block `{block}`: `{variable}` is not an input (rules over outputs of other rules are not explained)")]
    NotAnInput {
        /// The block.
        block: String,
        /// The rule, from 1.
        number: usize,
        /// The variable.
        variable: String,
    },
    /// A term the variable does not have.
    #[error("rule {number} of block `{block}`: `{variable}` has no term `{term}`")]
    UnknownTerm {
        /// The block.
        block: String,
        /// The rule, from 1.
        number: usize,
        /// The variable.
        variable: String,
        /// The term.
        term: String,
    },
}

/// Every rule's firing strength with `inputs` given in input order.
pub fn rule_firings(engine: &Engine, inputs: &[f64]) -> Result<Vec<RuleFiring>, ExplainError> {
    if inputs.len() != engine.inputs().len() {
        return Err(ExplainError::Arity {
            expected: engine.inputs().len(),
            found: inputs.len(),
        });
    }
    let mut out = Vec::new();
    for block in engine.rule_blocks() {
        for (i, rule) in block.rules.iter().enumerate() {
            let at = |p: &Proposition| -> Result<f64, ExplainError> {
                let Some(v) = engine.input_index(&p.variable) else {
                    return Err(ExplainError::NotAnInput {
                        block: block.name.clone(),
                        number: i + 1,
                        variable: p.variable.clone(),
                    });
                };
                let var = &engine.inputs()[v];
                let mut mu = match &p.term {
                    None => 1.0,
                    Some(name) => match var.term(name) {
                        Some(t) => t.membership(inputs[v]),
                        None => {
                            return Err(ExplainError::UnknownTerm {
                                block: block.name.clone(),
                                number: i + 1,
                                variable: p.variable.clone(),
                                term: name.clone(),
                            })
                        }
                    },
                };
                // Hedges apply right to left: `very not x` is very(not(x)).
                for h in p.hedges.iter().rev() {
                    mu = h.apply(mu);
                }
                Ok(mu)
            };
            let degree = degree(&rule.antecedent, &at, block)?;
            let on = block.enabled && rule.enabled;
            out.push(RuleFiring {
                block: block.name.clone(),
                number: i + 1,
                rule: rule.to_string(),
                strength: if on { rule.weight * degree } else { 0.0 },
                conclusions: rule
                    .conclusions
                    .iter()
                    .map(|c| (c.variable.clone(), c.term.clone()))
                    .collect(),
            });
        }
    }
    Ok(out)
}

fn degree(
    e: &Expression,
    at: &dyn Fn(&Proposition) -> Result<f64, ExplainError>,
    block: &crate::engine::RuleBlock,
) -> Result<f64, ExplainError> {
    Ok(match e {
        Expression::Proposition(p) => at(p)?,
        Expression::Not(inner) => 1.0 - degree(inner, at, block)?,
        Expression::And(a, b) => {
            let (a, b) = (degree(a, at, block)?, degree(b, at, block)?);
            block.conjunction.map_or(f64::NAN, |t| t.compute(a, b))
        }
        Expression::Or(a, b) => {
            let (a, b) = (degree(a, at, block)?, degree(b, at, block)?);
            block.disjunction.map_or(f64::NAN, |s| s.compute(a, b))
        }
    })
}
