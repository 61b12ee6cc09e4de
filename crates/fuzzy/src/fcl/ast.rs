//! The FCL syntax tree: what the text says, with positions, before any
//! meaning is given to names (that happens in `lower`).

use crate::syntax::Pos;

/// A name as written, with where it was written.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Ident {
    pub name: String,
    pub pos: Pos,
}

impl Ident {
    /// Case-insensitive keyword comparison.
    pub fn is(&self, keyword: &str) -> bool {
        self.name.eq_ignore_ascii_case(keyword)
    }
}

/// `FUNCTION_BLOCK name ... END_FUNCTION_BLOCK`.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct FunctionBlock {
    pub name: Option<Ident>,
    pub pos: Pos,
    pub inputs: Vec<VarDecl>,
    pub outputs: Vec<VarDecl>,
    pub fuzzify: Vec<Fuzzify>,
    pub defuzzify: Vec<Defuzzify>,
    pub rule_blocks: Vec<RuleBlock>,
}

/// `name : REAL;` in a `VAR_INPUT`/`VAR_OUTPUT` block, with an optional
/// `RANGE := (a .. b);` after it (jFuzzyLogic).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct VarDecl {
    pub name: Ident,
    pub range: Option<RangeDef>,
}

/// `RANGE := (min .. max)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RangeDef {
    pub min: f64,
    pub max: f64,
    pub pos: Pos,
}

/// `TERM name := shape;`
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TermDef {
    pub name: Ident,
    pub shape: Shape,
    /// Where the shape starts.
    pub pos: Pos,
}

/// The right-hand side of a `TERM` definition.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Shape {
    /// A class name followed by numbers: `TRIAN 0 1 2`, `Triangle 0 1 2`.
    Class { class: Ident, params: Vec<f64> },
    /// A piece-wise linear point list `(x, y) (x, y) ...`.
    Points(Vec<(f64, f64)>),
    /// A lone number: a singleton (inputs) or a constant (outputs).
    Number(f64),
    /// `SINGLETONS (x, w) (x, w) ...` (jFuzzyLogic).
    Singletons(Vec<(f64, f64)>),
    /// `Function <expression>` (fuzzylite) / `FUNCTION <expression>` (jFuzzyLogic).
    Function(String),
}

/// `FUZZIFY name ... END_FUZZIFY`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Fuzzify {
    pub var: Ident,
    pub range: Option<RangeDef>,
    pub enabled: Option<bool>,
    pub lock_range: Option<bool>,
    pub terms: Vec<TermDef>,
}

/// `DEFUZZIFY name ... END_DEFUZZIFY`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Defuzzify {
    pub var: Ident,
    pub range: Option<RangeDef>,
    pub terms: Vec<TermDef>,
    pub method: Option<Ident>,
    /// Optional resolution after the method (`METHOD : COG 200;`, a fuzzynav extension).
    pub resolution: Option<(f64, Pos)>,
    pub accu: Option<Ident>,
    /// `DEFAULT := value [| NC]`: the value (NaN when only `NC`) and the NC flag.
    pub default: Option<(f64, bool)>,
    pub lock_previous: Option<bool>,
    pub lock_range: Option<bool>,
    pub enabled: Option<bool>,
}

/// `RULEBLOCK name ... END_RULEBLOCK`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RuleBlock {
    pub name: Option<Ident>,
    pub pos: Pos,
    pub and: Option<Ident>,
    pub or: Option<Ident>,
    pub act: Option<Ident>,
    pub accu: Option<Ident>,
    /// `ACTIVATION : Threshold >= 0.5;` (fuzzynav extension: fuzzylite's
    /// activation methods): name, comparison symbol, numbers.
    pub activation: Option<(Ident, Option<String>, Vec<f64>)>,
    pub enabled: Option<bool>,
    pub rules: Vec<RuleDef>,
}

/// `RULE label : IF condition THEN conclusions [WITH weight];`
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RuleDef {
    pub pos: Pos,
    pub condition: Cond,
    pub conclusions: Vec<Prop>,
    pub weight: Option<(f64, Pos)>,
}

/// A rule's condition.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Cond {
    Prop(Prop),
    Not(Box<Cond>),
    And(Box<Cond>, Box<Cond>),
    Or(Box<Cond>, Box<Cond>),
}

/// `variable IS [hedges] term` (term absent only after the hedge `any`).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Prop {
    pub var: Ident,
    pub hedges: Vec<Ident>,
    pub term: Option<Ident>,
}
