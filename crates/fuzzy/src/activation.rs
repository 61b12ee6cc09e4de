//! Activation methods: which rules of a block fire, and with what degree
//! (fuzzylite's `General`, `Threshold`, `First`, `Last`, `Highest`,
//! `Lowest`, `Proportional`). A rule fires only if its degree exceeds 0 by
//! more than 1e-6, as in fuzzylite.

use crate::registry::ActivationKind;

/// Comparison operator of [`Activation::Threshold`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Comparison {
    /// `<`
    Less,
    /// `<=`
    LessOrEqual,
    /// `==`
    Equal,
    /// `!=`
    NotEqual,
    /// `>=`
    GreaterOrEqual,
    /// `>`
    Greater,
}

impl Comparison {
    /// The operator as written (`>=` …).
    pub fn symbol(self) -> &'static str {
        match self {
            Comparison::Less => "<",
            Comparison::LessOrEqual => "<=",
            Comparison::Equal => "==",
            Comparison::NotEqual => "!=",
            Comparison::GreaterOrEqual => ">=",
            Comparison::Greater => ">",
        }
    }
    /// Parses an operator symbol.
    pub fn from_symbol(s: &str) -> Option<Comparison> {
        [
            Comparison::Less,
            Comparison::LessOrEqual,
            Comparison::Equal,
            Comparison::NotEqual,
            Comparison::GreaterOrEqual,
            Comparison::Greater,
        ]
        .into_iter()
        .find(|c| c.symbol() == s)
    }
    /// `a ⋄ b` with fuzzylite's 1e-6 tolerance.
    pub fn holds(self, a: f64, b: f64) -> bool {
        use crate::op;
        match self {
            Comparison::Less => op::is_lt(a, b),
            Comparison::LessOrEqual => op::is_le(a, b),
            Comparison::Equal => op::is_eq(a, b),
            Comparison::NotEqual => !op::is_eq(a, b),
            Comparison::GreaterOrEqual => op::is_ge(a, b),
            Comparison::Greater => op::is_gt(a, b),
        }
    }
}

/// How a rule block activates its rules.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Activation {
    /// Every rule with degree > 0 fires, in order.
    #[default]
    General,
    /// Rules whose degree satisfies `degree ⋄ value` fire.
    Threshold {
        /// The operator.
        comparison: Comparison,
        /// The threshold.
        value: f64,
    },
    /// The first `rules` rules (in order) with degree > 0 and ≥ `threshold` fire.
    First {
        /// How many rules.
        rules: usize,
        /// Minimum degree.
        threshold: f64,
    },
    /// The last `rules` rules (in reverse order) with degree > 0 and ≥ `threshold` fire.
    Last {
        /// How many rules.
        rules: usize,
        /// Minimum degree.
        threshold: f64,
    },
    /// The `rules` rules of highest degree fire.
    Highest {
        /// How many rules.
        rules: usize,
    },
    /// The `rules` rules of lowest (positive) degree fire.
    Lowest {
        /// How many rules.
        rules: usize,
    },
    /// Degrees are divided by their sum before firing.
    Proportional,
}

impl Activation {
    /// Registry kind (for the name).
    pub fn kind(&self) -> ActivationKind {
        match self {
            Activation::General => ActivationKind::General,
            Activation::Threshold { .. } => ActivationKind::Threshold,
            Activation::First { .. } => ActivationKind::First,
            Activation::Last { .. } => ActivationKind::Last,
            Activation::Highest { .. } => ActivationKind::Highest,
            Activation::Lowest { .. } => ActivationKind::Lowest,
            Activation::Proportional => ActivationKind::Proportional,
        }
    }
}
