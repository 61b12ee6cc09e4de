//! # fuzzynav-fuzzy — a complete, exact and fast fuzzy logic engine
//!
//! The engine behind fuzzynav's pilot (thesis ch. 2 and ch. 5 §4), usable on
//! its own as a replacement for fuzzylite, scikit-fuzzy or MATLAB's Fuzzy
//! Logic Toolbox: every membership function, hedge, T-norm/S-norm,
//! activation method and defuzzifier of fuzzylite 6.0 plus the thesis's
//! S- and Π-functions and centre of sums; Mamdani (max-min), Larsen
//! (max-dot), Takagi–Sugeno, Tsukamoto and hybrid engines; rules read in
//! the thesis/FCL and the fuzzylite styles; FLL files and FLD datasets;
//! fuzzy relational identification (thesis ch. 2 §4).
//!
//! ## Key design decisions
//!
//! * **Enums, not objects.** [`Term`], [`TNorm`], [`SNorm`], [`Hedge`],
//!   [`Defuzzifier`] and [`Activation`] are plain enums dispatched by
//!   `match`: static, exhaustive, inlinable. Term constructors validate
//!   their parameters (vertices in order, positive widths) and return a
//!   typed [`TermError`] instead of silently accepting nonsense.
//! * **One name registry.** Every kind is known by exactly one canonical
//!   (fuzzylite) name plus aliases in [`registry`]; the FLL, FCL and FIS
//!   readers and writers all look names up there, so a name means the same
//!   thing in every format.
//! * **Compile once, evaluate without allocating.** [`Engine::build`] (or
//!   the first evaluation) flattens the rules into a postfix program over
//!   precomputed input memberships and sizes every buffer; after that
//!   [`Engine::evaluate`] performs no heap allocation. Rules that cannot
//!   fire are skipped by bitsets and repeated activations of a term are
//!   merged where that changes no result: the thesis pilot's whole cycle
//!   (three rule bases, exact centroids) takes under a microsecond of
//!   CPU time.
//! * **Exact where possible, bit-compatible where asked.** Integral
//!   defuzzifiers take a [`Resolution`]: `Samples(n)` reproduces fuzzylite
//!   6.0's midpoint sampling (and its 1e-6 tolerant comparisons) so its
//!   published datasets match to 1e-6; `Exact` integrates the clipped or
//!   scaled piecewise-linear sets analytically, with no sampling error.
//!
//! ## Map of the crate
//!
//! | concept (thesis ch. 2) | where |
//! |---|---|
//! | membership functions, S/Π-functions (§2) | [`Term`], [`NamedTerm`] |
//! | union, intersection, complement; T/S-norms | [`TNorm`], [`SNorm`] |
//! | concentration, dilation, intensification (hedges) | [`Hedge`] |
//! | linguistic variables | [`InputVariable`], [`OutputVariable`] |
//! | rules `IF … THEN …` and their parser | [`rule`], [`Rule`] |
//! | inference: max-min, max-dot (§3.2), Takagi–Sugeno, Tsukamoto | [`Engine`], [`RuleBlock`], [`Activation`] |
//! | defuzzification (§3.3) | [`Defuzzifier`], [`Resolution`] |
//! | hierarchical engines (outputs feeding inputs) | [`Chain`] |
//! | relational identification (§4) | [`relational`] |
//! | names shared by every file format | [`registry`] |
//! | fuzzylite files and datasets | [`fll`], [`fld`] |
//! | `Function` term formulas | [`function`] |
//!
//! ## Semantics worth knowing
//!
//! * A rule fires only if its activation degree (weight × antecedent)
//!   exceeds 0 by more than 1e-6 (fuzzylite). `and` binds tighter than `or`.
//! * **NaN in, NaN out**: if any enabled input is NaN, every output of that
//!   evaluation is NaN and no state changes.
//! * `lock_range` clamps inputs when set and outputs after defuzzification;
//!   `lock_previous` keeps an output's last finite value when no rule fires,
//!   otherwise the output's `default_value` (often NaN) is used.
//! * Rules may read outputs (`if Power is LOW then …`): the degree is that of
//!   the output's fuzzy result built so far (chaining inside one engine).
//! * The thesis's S-function is implemented in the standard Zadeh form (the
//!   printed third branch has a typo), see [`Term::SFunction`].
//! * As in fuzzylite, hedges in a conclusion (`then y is very z`) modify the
//!   rule's activation degree, and that modified degree carries on to the
//!   rule's following conclusions.
//! * fuzzylite compatibility is checked, not assumed: the conformance test
//!   runs all 28 engines of fuzzylite's example set against the datasets
//!   fuzzylite 6.0 wrote (worst relative error about 5e-9, the datasets'
//!   printing precision).
//!
//! ## Example
//!
//! ```
//! use fuzzynav_fuzzy::{Engine, InputVariable, OutputVariable, RuleBlock, Term};
//!
//! let mut engine = Engine::new("tracing")
//!     .with_input(
//!         InputVariable::new("D", -40.0, 40.0)
//!             .with_term("NB", Term::ramp(0.0, -40.0)?)
//!             .with_term("ZZ", Term::triangle(-20.0, 0.0, 20.0)?)
//!             .with_term("PB", Term::ramp(0.0, 40.0)?),
//!     )
//!     .with_output(
//!         OutputVariable::new("St", -85.0, 85.0)
//!             .with_term("NM", Term::triangle(-85.0, -42.5, 0.0)?)
//!             .with_term("ZZ", Term::triangle(-42.5, 0.0, 42.5)?)
//!             .with_term("PM", Term::triangle(0.0, 42.5, 85.0)?),
//!     )
//!     .with_rule_block(
//!         RuleBlock::mamdani("rules")
//!             .with_rule("IF (D is NB) THEN (St is PM)")?
//!             .with_rule("IF (D is ZZ) THEN (St is ZZ)")?
//!             .with_rule("if D is PB then St is NM")?,
//!     );
//! engine.validate()?;
//! let mut steer = [0.0];
//! engine.evaluate(&[30.0], &mut steer)?; // left of the path: steer right
//! assert!(steer[0] < -20.0);
//! engine.evaluate(&[0.0], &mut steer)?; // on the path: straight on
//! assert!(steer[0].abs() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod activation;
mod chain;
#[doc(hidden)]
pub mod conformance;
mod defuzz;
mod engine;
pub mod explain;
pub mod fld;
pub mod fll;
pub mod function;
mod hedge;
mod integrate;
mod norm;
pub mod op;
mod program;
pub mod registry;
pub mod relational;
pub mod rule;
mod term;
mod variable;

pub use activation::{Activation, Comparison};
pub use chain::Chain;
pub use defuzz::{Defuzzifier, Resolution, WeightedKind, DEFAULT_RESOLUTION};
pub use engine::{Engine, EngineError, EngineKind, RuleBlock};
pub use function::{Formula, FormulaError};
pub use hedge::Hedge;
pub use norm::{SNorm, TNorm};
pub use registry::{ActivationKind, DefuzzifierKind, TermKind};
pub use rule::{Conclusion, Expression, Proposition, Rule, RuleParseError};
pub use term::{Term, TermError};
pub use variable::{InputVariable, NamedTerm, OutputVariable};

pub mod fcl;
pub mod fis;
mod interchange;
pub mod syntax;

pub use interchange::{
    load_file, load_str, save_file, save_str, save_str_for_peers, Format, LoadError, SaveError,
};
pub use syntax::{FormatError, Pos, WriteError};
