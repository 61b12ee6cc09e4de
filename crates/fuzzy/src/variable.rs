//! Linguistic variables: a range, named terms, and (for outputs) how the
//! fuzzy result is aggregated and defuzzified.

use crate::defuzz::Defuzzifier;
use crate::norm::SNorm;
use crate::term::Term;

/// A term with its linguistic name and height (fuzzylite's optional last parameter).
#[derive(Debug, Clone, PartialEq)]
pub struct NamedTerm {
    /// Name used in rules (e.g. `NS`).
    pub name: String,
    /// The membership function.
    pub term: Term,
    /// Scale of the membership function (default 1).
    pub height: f64,
}

impl NamedTerm {
    /// A term of height 1.
    pub fn new(name: impl Into<String>, term: Term) -> NamedTerm {
        NamedTerm {
            name: name.into(),
            term,
            height: 1.0,
        }
    }
    /// Membership of `x` including the height.
    pub fn membership(&self, x: f64) -> f64 {
        self.height * self.term.membership(x)
    }
}

/// An input variable.
#[derive(Debug, Clone, PartialEq)]
pub struct InputVariable {
    /// Name used in rules.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Disabled inputs make propositions on them 0.
    pub enabled: bool,
    /// Range minimum.
    pub minimum: f64,
    /// Range maximum.
    pub maximum: f64,
    /// Clamp values into the range when set (fuzzylite `lock-range`).
    pub lock_range: bool,
    /// Terms, in order.
    pub terms: Vec<NamedTerm>,
}

impl InputVariable {
    /// An enabled input over `[minimum, maximum]` without terms.
    pub fn new(name: impl Into<String>, minimum: f64, maximum: f64) -> InputVariable {
        InputVariable {
            name: name.into(),
            description: String::new(),
            enabled: true,
            minimum,
            maximum,
            lock_range: false,
            terms: Vec::new(),
        }
    }
    /// Adds a term (builder style).
    pub fn with_term(mut self, name: impl Into<String>, term: Term) -> InputVariable {
        self.terms.push(NamedTerm::new(name, term));
        self
    }
    /// The term called `name`.
    pub fn term(&self, name: &str) -> Option<&NamedTerm> {
        self.terms.iter().find(|t| t.name == name)
    }
}

/// An output variable.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputVariable {
    /// Name used in rules.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Disabled outputs are not computed (their value stays as it was).
    pub enabled: bool,
    /// Range minimum (integration bound of integral defuzzifiers).
    pub minimum: f64,
    /// Range maximum.
    pub maximum: f64,
    /// Clamp the defuzzified value into the range (fuzzylite `lock-range`).
    pub lock_range: bool,
    /// How activated terms are combined (`None` for Takagi–Sugeno).
    pub aggregation: Option<SNorm>,
    /// How the fuzzy result becomes a number.
    pub defuzzifier: Option<Defuzzifier>,
    /// Value when no rule fires (fuzzylite `default`, often NaN).
    pub default_value: f64,
    /// When no rule fires, keep the last finite value instead of the default.
    pub lock_previous: bool,
    /// Terms, in order.
    pub terms: Vec<NamedTerm>,
}

impl OutputVariable {
    /// An enabled output over `[minimum, maximum]`, max aggregation,
    /// fuzzylite-sampled centroid, default NaN.
    pub fn new(name: impl Into<String>, minimum: f64, maximum: f64) -> OutputVariable {
        OutputVariable {
            name: name.into(),
            description: String::new(),
            enabled: true,
            minimum,
            maximum,
            lock_range: false,
            aggregation: Some(SNorm::Maximum),
            defuzzifier: Some(Defuzzifier::Centroid(Default::default())),
            default_value: f64::NAN,
            lock_previous: false,
            terms: Vec::new(),
        }
    }
    /// Adds a term (builder style).
    pub fn with_term(mut self, name: impl Into<String>, term: Term) -> OutputVariable {
        self.terms.push(NamedTerm::new(name, term));
        self
    }
    /// The term called `name`.
    pub fn term(&self, name: &str) -> Option<&NamedTerm> {
        self.terms.iter().find(|t| t.name == name)
    }
}
