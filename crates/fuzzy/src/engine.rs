//! The engine: variables, rule blocks, validation, and the evaluation entry
//! points. Evaluation runs a compiled, flat program (see `program.rs`) that
//! is built once, on first use or by [`Engine::build`], and then evaluates
//! without allocating.

use crate::activation::Activation;
use crate::norm::{SNorm, TNorm};
use crate::program::Program;
use crate::rule::{Expression, Rule};
use crate::term::{Term, TermError};
use crate::variable::{InputVariable, OutputVariable};
use thiserror::Error;

/// A set of rules sharing operators and an activation method.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleBlock {
    /// Name (may be empty).
    pub name: String,
    /// Free text.
    pub description: String,
    /// Disabled blocks are skipped.
    pub enabled: bool,
    /// T-norm for `and` (`None` if no rule needs it).
    pub conjunction: Option<TNorm>,
    /// S-norm for `or` (`None` if no rule needs it).
    pub disjunction: Option<SNorm>,
    /// T-norm that clips (Minimum: Mamdani) or scales (AlgebraicProduct:
    /// Larsen) the consequent sets; `None` for Takagi–Sugeno.
    pub implication: Option<TNorm>,
    /// Which rules fire.
    pub activation: Activation,
    /// The rules, in order (order matters when rules read outputs).
    pub rules: Vec<Rule>,
}

impl RuleBlock {
    /// A Mamdani max-min block: `and` = Minimum, `or` = Maximum,
    /// implication = Minimum, General activation, no rules.
    pub fn mamdani(name: impl Into<String>) -> RuleBlock {
        RuleBlock {
            name: name.into(),
            description: String::new(),
            enabled: true,
            conjunction: Some(TNorm::Minimum),
            disjunction: Some(SNorm::Maximum),
            implication: Some(TNorm::Minimum),
            activation: Activation::General,
            rules: Vec::new(),
        }
    }
    /// A Larsen max-dot block (implication = AlgebraicProduct).
    pub fn larsen(name: impl Into<String>) -> RuleBlock {
        RuleBlock {
            implication: Some(TNorm::AlgebraicProduct),
            ..RuleBlock::mamdani(name)
        }
    }
    /// Parses and appends a rule (builder style).
    pub fn with_rule(mut self, text: &str) -> Result<RuleBlock, crate::rule::RuleParseError> {
        self.rules.push(Rule::parse(text)?);
        Ok(self)
    }
}

/// Why an engine cannot be built or evaluated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EngineError {
    /// Two variables share a name.
    #[error("two variables are called `{0}`")]
    DuplicateVariable(String),
    /// Two terms of a variable share a name.
    #[error("variable `{variable}` has two terms called `{term}`")]
    DuplicateTerm {
        /// Variable.
        variable: String,
        /// Term.
        term: String,
    },
    /// A variable's range is not `minimum ≤ maximum` (NaN, reversed).
    #[error("variable `{variable}`: range [{minimum}, {maximum}] is not ordered")]
    BadRange {
        /// Variable.
        variable: String,
        /// Minimum.
        minimum: f64,
        /// Maximum.
        maximum: f64,
    },
    /// A term's parameters are invalid.
    #[error("variable `{variable}`, term `{term}`: {source}")]
    Term {
        /// Variable.
        variable: String,
        /// Term.
        term: String,
        /// Why.
        source: TermError,
    },
    /// A `Function` term reads a name that is no variable.
    #[error("variable `{variable}`, term `{term}`: formula reads unknown variable `{name}`")]
    FormulaVariable {
        /// Variable.
        variable: String,
        /// Term.
        term: String,
        /// Unknown name.
        name: String,
    },
    /// A rule names a variable that does not exist (or an input in a conclusion).
    #[error("rule block `{block}`, rule {rule} (`{text}`), column {column}: {message}")]
    Rule {
        /// Block name.
        block: String,
        /// 1-based rule index.
        rule: usize,
        /// Rule text.
        text: String,
        /// 1-based column of the offending name.
        column: usize,
        /// What is wrong (names the unknown variable or term).
        message: String,
    },
    /// A block lacks an operator its rules need.
    #[error("rule block `{block}`: {message}")]
    Block {
        /// Block name.
        block: String,
        /// What is missing.
        message: String,
    },
    /// An output lacks a defuzzifier or aggregation it needs.
    #[error("output variable `{variable}`: {message}")]
    Output {
        /// Output name.
        variable: String,
        /// What is wrong.
        message: String,
    },
    /// Slice length passed to [`Engine::evaluate`] does not match.
    #[error("expected {expected} {what}, got {found}")]
    Arity {
        /// "inputs" or "outputs".
        what: &'static str,
        /// Number of variables.
        expected: usize,
        /// Slice length.
        found: usize,
    },
    /// No variable of that name.
    #[error("no {what} variable called `{name}`")]
    NoSuchVariable {
        /// "input" or "output".
        what: &'static str,
        /// The name asked for.
        name: String,
    },
}

/// A fuzzy inference engine (Mamdani, Larsen, Takagi–Sugeno, Tsukamoto or a mix).
#[derive(Debug, Clone)]
pub struct Engine {
    name: String,
    description: String,
    inputs: Vec<InputVariable>,
    outputs: Vec<OutputVariable>,
    blocks: Vec<RuleBlock>,
    program: Option<Box<Program>>,
    input_values: Vec<f64>,
}

impl PartialEq for Engine {
    fn eq(&self, other: &Engine) -> bool {
        self.name == other.name
            && self.description == other.description
            && self.inputs == other.inputs
            && self.outputs == other.outputs
            && self.blocks == other.blocks
    }
}

impl Engine {
    /// An empty engine.
    pub fn new(name: impl Into<String>) -> Engine {
        Engine {
            name: name.into(),
            description: String::new(),
            inputs: Vec::new(),
            outputs: Vec::new(),
            blocks: Vec::new(),
            program: None,
            input_values: Vec::new(),
        }
    }
    /// Engine name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Renames the engine.
    pub fn set_name(&mut self, name: impl Into<String>) {
        self.name = name.into();
    }
    /// Free-text description.
    pub fn description(&self) -> &str {
        &self.description
    }
    /// Sets the description.
    pub fn set_description(&mut self, d: impl Into<String>) {
        self.description = d.into();
    }
    /// Input variables, in order (the order of [`Engine::evaluate`]'s inputs).
    pub fn inputs(&self) -> &[InputVariable] {
        &self.inputs
    }
    /// Output variables, in order.
    pub fn outputs(&self) -> &[OutputVariable] {
        &self.outputs
    }
    /// Rule blocks, in evaluation order.
    pub fn rule_blocks(&self) -> &[RuleBlock] {
        &self.blocks
    }
    /// Mutable inputs; the compiled program is rebuilt on next evaluation.
    pub fn inputs_mut(&mut self) -> &mut Vec<InputVariable> {
        self.invalidate();
        &mut self.inputs
    }
    /// Mutable outputs; the compiled program is rebuilt on next evaluation.
    pub fn outputs_mut(&mut self) -> &mut Vec<OutputVariable> {
        self.invalidate();
        &mut self.outputs
    }
    /// Mutable rule blocks; the compiled program is rebuilt on next evaluation.
    pub fn rule_blocks_mut(&mut self) -> &mut Vec<RuleBlock> {
        self.invalidate();
        &mut self.blocks
    }
    /// Appends an input (builder style).
    pub fn with_input(mut self, v: InputVariable) -> Engine {
        self.inputs_mut().push(v);
        self
    }
    /// Appends an output (builder style).
    pub fn with_output(mut self, v: OutputVariable) -> Engine {
        self.outputs_mut().push(v);
        self
    }
    /// Appends a rule block (builder style).
    pub fn with_rule_block(mut self, b: RuleBlock) -> Engine {
        self.rule_blocks_mut().push(b);
        self
    }
    fn invalidate(&mut self) {
        self.program = None;
    }
    /// Index of the input called `name`.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|v| v.name == name)
    }
    /// Index of the output called `name`.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|v| v.name == name)
    }

    /// Checks everything evaluation relies on: unique names, ordered ranges,
    /// valid term parameters, every rule's variables and terms known (errors
    /// name the rule, column and name), operators present where rules need
    /// them, defuzzifiers and aggregations present.
    pub fn validate(&self) -> Result<(), EngineError> {
        Program::compile(self).map(|_| ())
    }

    /// Compiles the evaluation program now (otherwise done on first use).
    pub fn build(&mut self) -> Result<(), EngineError> {
        if self.program.is_none() {
            self.program = Some(Box::new(Program::compile(self)?));
            self.input_values = vec![f64::NAN; self.inputs.len()];
        }
        Ok(())
    }

    /// Evaluates the engine: `inputs` in input order, `outputs` in output
    /// order. Allocation-free once built. Inputs outside a variable's range
    /// are clamped when its `lock_range` is set, otherwise used as given.
    /// **A NaN input makes every output NaN** (nothing else changes, so
    /// `lock_previous` state survives). Outputs keep state between calls:
    /// `lock_previous` reuses the last finite value when no rule fires.
    pub fn evaluate(&mut self, inputs: &[f64], outputs: &mut [f64]) -> Result<(), EngineError> {
        if inputs.len() != self.inputs.len() {
            return Err(EngineError::Arity {
                what: "inputs",
                expected: self.inputs.len(),
                found: inputs.len(),
            });
        }
        if outputs.len() != self.outputs.len() {
            return Err(EngineError::Arity {
                what: "outputs",
                expected: self.outputs.len(),
                found: outputs.len(),
            });
        }
        self.build()?;
        let program = self.program.as_mut().expect("built");
        program.run(inputs, outputs);
        Ok(())
    }

    /// Sets an input by name for [`Engine::process`].
    pub fn set_input(&mut self, name: &str, value: f64) -> Result<(), EngineError> {
        let i = self
            .input_index(name)
            .ok_or_else(|| EngineError::NoSuchVariable {
                what: "input",
                name: name.to_string(),
            })?;
        self.build()?;
        self.input_values[i] = value;
        Ok(())
    }

    /// Evaluates with the inputs given by [`Engine::set_input`]; read results
    /// with [`Engine::output`].
    pub fn process(&mut self) -> Result<(), EngineError> {
        self.build()?;
        let program = self.program.as_mut().expect("built");
        program.run_in_place(&self.input_values);
        Ok(())
    }

    /// The last computed value of the output called `name`.
    pub fn output(&self, name: &str) -> Result<f64, EngineError> {
        let i = self
            .output_index(name)
            .ok_or_else(|| EngineError::NoSuchVariable {
                what: "output",
                name: name.to_string(),
            })?;
        Ok(self
            .program
            .as_ref()
            .map_or(f64::NAN, |p| p.output_value(i)))
    }

    /// Convenience: evaluates from `(name, value)` pairs and returns the
    /// outputs in order (allocates; for scripts and tests).
    pub fn evaluate_named(&mut self, inputs: &[(&str, f64)]) -> Result<Vec<f64>, EngineError> {
        for (n, v) in inputs {
            self.set_input(n, *v)?;
        }
        self.process()?;
        Ok((0..self.outputs.len())
            .map(|i| {
                self.program
                    .as_ref()
                    .map_or(f64::NAN, |p| p.output_value(i))
            })
            .collect())
    }

    /// Forgets previous output values (state kept for `lock_previous`).
    pub fn reset(&mut self) {
        if let Some(p) = self.program.as_mut() {
            p.reset();
        }
    }

    /// The engine's kind by its operators: what fuzzylite would call it.
    pub fn kind(&self) -> EngineKind {
        use crate::defuzz::{Defuzzifier as D, WeightedKind as W};
        let mut integral = false;
        let mut ts = false;
        let mut tsukamoto = false;
        for o in &self.outputs {
            match o.defuzzifier {
                Some(D::WeightedAverage(k)) | Some(D::WeightedSum(k)) => {
                    let monotonic = o.terms.iter().all(|t| {
                        matches!(
                            t.term,
                            Term::Ramp { .. }
                                | Term::Sigmoid { .. }
                                | Term::SShape { .. }
                                | Term::ZShape { .. }
                                | Term::Concave { .. }
                        )
                    });
                    match k {
                        W::Tsukamoto => tsukamoto = true,
                        W::Automatic if monotonic && !o.terms.is_empty() => tsukamoto = true,
                        _ => ts = true,
                    }
                }
                Some(_) => integral = true,
                None => {}
            }
        }
        let larsen = self
            .blocks
            .iter()
            .all(|b| b.implication == Some(TNorm::AlgebraicProduct));
        match (integral, ts, tsukamoto) {
            (true, false, false) if larsen && !self.blocks.is_empty() => EngineKind::Larsen,
            (true, false, false) => EngineKind::Mamdani,
            (false, true, false) => EngineKind::TakagiSugeno,
            (false, false, true) => EngineKind::Tsukamoto,
            (false, false, false) => EngineKind::Unknown,
            _ => EngineKind::Hybrid,
        }
    }
}

/// Classification of an engine by its operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EngineKind {
    /// Integral defuzzifiers, min implication (thesis §3.2 max-min).
    Mamdani,
    /// Integral defuzzifiers, product implication (thesis §3.2 max-dot).
    Larsen,
    /// Weighted defuzzifiers over constant/linear/function terms.
    TakagiSugeno,
    /// Weighted defuzzifiers over monotonic terms.
    Tsukamoto,
    /// A mix of the above across outputs.
    Hybrid,
    /// No outputs with defuzzifiers.
    Unknown,
}

pub(crate) fn walk_propositions<'a>(
    e: &'a Expression,
    f: &mut dyn FnMut(&'a crate::rule::Proposition),
) {
    match e {
        Expression::Proposition(p) => f(p),
        Expression::And(a, b) | Expression::Or(a, b) => {
            walk_propositions(a, f);
            walk_propositions(b, f);
        }
        Expression::Not(a) => walk_propositions(a, f),
    }
}
