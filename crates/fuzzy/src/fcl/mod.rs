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
//! A plain integral method (`METHOD : COG;`) means the true centroid and is
//! integrated exactly (fuzzylite would sample 100 points). fuzzynav
//! extensions, written only when an engine needs them so that a round trip
//! loses nothing: a resolution after an integral method (`METHOD : COG
//! 200;`: fuzzylite's midpoint sampling with 200 samples; `EXACT` is also
//! accepted), `ACTIVATION : Threshold >= 0.5;` (fuzzylite's activation
//! methods), and `LOCK : RANGE;` in `FUZZIFY`.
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
pub(crate) mod lower;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::Pos;

    const TIPPER: &str = "FUNCTION_BLOCK tipper
VAR_INPUT
    service : REAL;
    food : REAL;
END_VAR
VAR_OUTPUT
    tip : REAL;
END_VAR
FUZZIFY service
    TERM poor := TRIAN 0 0 4;
    TERM good := TRAPE 1 4 6 9;
END_FUZZIFY
FUZZIFY food
    TERM rancid := (0, 1) (3, 0);
END_FUZZIFY
DEFUZZIFY tip
    TERM cheap := TRIAN 0 5 10;
    TERM generous := TRIAN 20 25 30;
    METHOD : COG;
    DEFAULT := 0;
END_DEFUZZIFY
RULEBLOCK No1
    AND : MIN;
    ACT : MIN;
    ACCU : MAX;
    RULE 1 : IF service IS poor OR food IS rancid THEN tip IS cheap;
    RULE 2 : IF service IS good THEN tip IS generous WITH 0.5;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

    fn error_for(from: &str, to: &str) -> FormatError {
        let text = TIPPER.replacen(from, to, 1);
        assert_ne!(text, TIPPER, "`{from}` must occur");
        parse(&text).expect_err("must be rejected")
    }

    #[test]
    fn reads_jfuzzylogic_defaults() {
        let engine = parse(TIPPER).unwrap();
        // No RANGE: the universe spans the terms.
        let tip = &engine.outputs()[0];
        assert_eq!((tip.minimum, tip.maximum), (0.0, 30.0));
        assert_eq!(engine.inputs()[1].maximum, 3.0);
        let block = &engine.rule_blocks()[0];
        // OR is the dual of AND.
        assert_eq!(block.disjunction, Some(crate::SNorm::Maximum));
        assert_eq!(block.rules[1].weight, 0.5);
        assert_eq!(tip.default_value, 0.0);
    }

    #[test]
    fn unknown_names_are_reported_where_written() {
        let err = error_for("food IS rancid", "fod IS rancid");
        let FormatError::Unknown {
            pos, name, known, ..
        } = &err
        else {
            panic!("{err}")
        };
        assert_eq!((pos.line, name.as_str()), (26, "fod"));
        assert!(known.contains(&"food".to_string()), "{err}");

        let err = error_for("tip IS cheap", "tip IS cheep");
        assert!(
            err.to_string()
                .contains("unknown term `cheep` of `tip` (known: cheap, generous)"),
            "{err}"
        );

        let err = error_for("service IS good THEN", "service IS rather good THEN");
        assert!(
            err.to_string().contains("hedge") && err.to_string().contains("rather"),
            "{err}"
        );
        assert_eq!(err.pos().line, 27);

        let err = error_for("FUZZIFY food", "FUZZIFY drink");
        assert!(
            err.to_string().contains("unknown input variable `drink`"),
            "{err}"
        );

        let err = error_for("THEN tip IS cheap", "THEN food IS rancid");
        assert!(
            err.to_string().contains("unknown output variable `food`"),
            "{err}"
        );

        let err = error_for("AND : MIN", "AND : MINIMAL");
        assert!(err.to_string().contains("T-norm `MINIMAL`"), "{err}");
    }

    #[test]
    fn bad_terms_and_duplicates_are_rejected() {
        let err = error_for("TRIAN 0 0 4", "TRIAN 4 0 0");
        assert_eq!(
            err.pos(),
            Pos {
                line: 10,
                column: 18
            }
        );
        assert!(err.to_string().contains("term `poor`"), "{err}");
        let err = error_for("TRIAN 0 0 4", "TRIAN 0 0");
        assert!(err.to_string().contains("3 parameters"), "{err}");
        let err = error_for("TERM good", "TERM poor");
        assert!(err.to_string().contains("two terms called `poor`"), "{err}");
        let err = error_for("TRIAN 0 5 10", "BLOB 0 5 10");
        assert!(
            err.to_string()
                .contains("unknown membership function `BLOB`"),
            "{err}"
        );
        let err = error_for("WITH 0.5", "WITH 1.5");
        assert!(err.to_string().contains("outside [0, 1]"), "{err}");
    }

    #[test]
    fn writes_both_dialects_and_reads_them_back() {
        let engine = parse(TIPPER).unwrap();
        for dialect in [Dialect::Fuzzylite, Dialect::JFuzzyLogic] {
            let text = write_with(&engine, dialect).unwrap();
            assert_eq!(parse(&text).unwrap(), engine, "{dialect:?}:\n{text}");
        }
        let jfl = write_with(&engine, Dialect::JFuzzyLogic).unwrap();
        assert!(
            jfl.contains("TERM poor := TRIAN 0 0 4;") && jfl.contains("ACCU : MAX;"),
            "{jfl}"
        );
        let fl = write(&engine).unwrap();
        assert!(
            fl.contains("TERM poor := Triangle 0 0 4;") && !fl.contains("WITH 0.5"),
            "{fl}"
        );
        assert!(fl.contains("with 0.5"), "{fl}");
    }

    #[test]
    fn jfuzzylogic_dialect_refuses_what_it_cannot_say() {
        let mut engine = parse(TIPPER).unwrap();
        engine.inputs_mut()[0].terms[0].term = crate::Term::ramp(0.0, 4.0).unwrap();
        let err = write_with(&engine, Dialect::JFuzzyLogic).unwrap_err();
        assert!(
            err.to_string().contains("term `poor` of `service`")
                && err.to_string().contains("Ramp"),
            "{err}"
        );
        // fuzzylite's dialect holds it.
        assert_eq!(parse(&write(&engine).unwrap()).unwrap(), engine);
    }

    #[test]
    fn crossing_dsigm_keeps_jfuzzylogic_meaning() {
        let text = TIPPER.replace("TRIAN 0 0 4", "DSIGM 1 8 5 9");
        let engine = parse(&text).unwrap();
        let term = &engine.inputs()[0].terms[0];
        // Past the crossing (x = 9.25) jFuzzyLogic gives 0, not |difference|.
        assert_eq!(term.membership(9.8), 0.0);
        assert!((term.membership(9.0) - 0.2311).abs() < 1e-3);
    }
}
