//! IEC 61131-7 FCL (Fuzzy Control Language), with the jFuzzyLogic and
//! fuzzylite dialects real files use.
//!
//! # Reading
//! [`parse`] reads either dialect, or a mix: keywords in any case; comments
//! `(* *)`, `/* */`, `//` and `#`; the `;` ending a statement may be left
//! out (fuzzylite writes rules without it). What is understood:
//!
//! - `VAR_INPUT`/`VAR_OUTPUT` with `name : REAL;` (optionally followed by
//!   `RANGE := (a .. b);`), `FUZZIFY`, `DEFUZZIFY`, `RULEBLOCK`; `OPTION`
//!   blocks are skipped.
//! - `RANGE := (min .. max);` (when absent, the range is computed from the
//!   terms as jFuzzyLogic does: feet of linear shapes, mean ± 4σ of
//!   Gaussians, centre ± 4 widths of bells, inflection ± 9/|slope| of
//!   sigmoids); `ENABLED : TRUE|FALSE;`; `LOCK : PREVIOUS | RANGE;`.
//! - Terms: jFuzzyLogic's `TRIAN a b c`, `TRAPE a b c d`, `GAUSS mean σ`,
//!   `GAUSS2 m1 σ1 m2 σ2`, `GBELL a b mean`, `SIGM gain centre`, `DSIGM a1 c1
//!   a2 c2`, `COSINE net_max offset`, point lists `(x, y) ...`, singletons
//!   `TERM t := 5;` and `SINGLETONS (x, w)`; fuzzylite's class names with its
//!   parameter order (`Triangle`, `Bell`, `Cosine centre width`, ... any
//!   term kind of this crate, with an optional trailing height) and
//!   `Function <formula>`. A lone number is a singleton on an input and a
//!   Takagi–Sugeno constant on an output. jFuzzyLogic clips `DSIGM` at 0
//!   where fuzzylite takes the absolute value; a `DSIGM` whose sigmoids
//!   cross is therefore built as an equivalent formula term.
//! - `METHOD : COG | COGS | COGSS | COA | LM | RM | MM | COS | NONE`
//!   (`COGF` reads as `COGS`); `ACCU` in `DEFUZZIFY` (fuzzylite) or in
//!   `RULEBLOCK` (IEC, jFuzzyLogic); `DEFAULT := value | NC`.
//! - `AND`/`OR` (`MIN PROD BDIF DPROD EPROD HPROD NMIN`, `MAX ASUM BSUM NSUM
//!   DSUM ESUM HSUM NMAX SUM`, jFuzzyLogic's `DMIN NIPMIN HAMACHER EINSTEIN
//!   PROBOR DMAX NIPMAX`), `ACT`; when only one of AND/OR is given the other
//!   is its De Morgan dual (IEC); a missing `ACT` is `MIN` for engines with
//!   integral defuzzifiers.
//! - Rules: `RULE n : IF cond THEN out IS term, out2 IS term2 WITH w;` —
//!   `AND` binds tighter than `OR`, `NOT` before a condition or as a hedge
//!   after `IS`, any hedges of this crate (`very`, `somewhat`, `extremely`,
//!   `seldom`, `not`, `any`), conclusions joined by `,` or `and`.
//!
//! fuzzynav extensions, written only when an engine needs them so that a
//! round trip loses nothing: a resolution after an integral method
//! (`METHOD : COG 200;`, `METHOD : COG EXACT;`; without one, fuzzylite's
//! default of 100 samples), `ACTIVATION : Threshold >= 0.5;` (fuzzylite's
//! activation methods), and `LOCK : RANGE;` in `FUZZIFY`.
//!
//! Errors give the line and column, what was found and what was expected;
//! names are resolved with their positions (an unknown variable, term or
//! hedge is reported where it is written, with the names that would fit).
//!
//! # Writing
//! [`write`] writes fuzzylite's dialect (every engine can be written);
//! [`write_with`] with [`Dialect::JFuzzyLogic`] writes jFuzzyLogic's and
//! refuses engines that use something jFuzzyLogic lacks, naming it.

mod ast;
mod lexer;
mod lower;
mod parser;
mod terms;
pub(crate) mod writer;

pub use writer::{write_with, Dialect};

use crate::engine::Engine;
use crate::syntax::{FormatError, WriteError};

/// Read the first function block of FCL `text` as an engine.
pub fn parse(text: &str) -> Result<Engine, FormatError> {
    let blocks = parser::parse_blocks(text)?;
    lower::lower(&blocks[0])
}

/// Read every function block of FCL `text` (a file may hold several).
pub fn parse_all(text: &str) -> Result<Vec<Engine>, FormatError> {
    parser::parse_blocks(text)?
        .iter()
        .map(lower::lower)
        .collect()
}

/// Write `engine` as FCL in fuzzylite's dialect (with fuzzynav extensions
/// only where the engine needs them).
pub fn write(engine: &Engine) -> Result<String, WriteError> {
    write_with(engine, Dialect::Fuzzylite)
}
