//! [`Engine`] → FCL text, in fuzzylite's or jFuzzyLogic's dialect.

use super::terms::{jfl_text, points_text};
use crate::activation::Activation;
use crate::defuzz::{Defuzzifier, Resolution};
use crate::engine::{Engine, RuleBlock};
use crate::hedge::Hedge;
use crate::norm::{SNorm, TNorm};
use crate::rule::{Expression, Proposition, Rule};
use crate::syntax::WriteError;
use crate::term::Term;
use crate::variable::NamedTerm;
use std::fmt::Write as _;

/// Which FCL dialect to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Dialect {
    /// fuzzylite's: class names (`Triangle 0 1 2`), `and` between
    /// conclusions, `ACCU` in `DEFUZZIFY`. Every engine can be written;
    /// settings fuzzylite's FCL cannot hold are kept with fuzzynav
    /// extensions (see the crate docs), written only when needed.
    #[default]
    Fuzzylite,
    /// jFuzzyLogic's: `TRIAN`/`TRAPE`/`GAUSS`/`GBELL`/`SIGM`/`DSIGM`/`COSINE`,
    /// point lists and singletons, `,` between conclusions, `ACCU` in the
    /// rule block. Engines using anything jFuzzyLogic lacks are refused.
    JFuzzyLogic,
}

/// Write `engine` as FCL in `dialect`.
pub fn write_with(engine: &Engine, dialect: Dialect) -> Result<String, WriteError> {
    let jfl = dialect == Dialect::JFuzzyLogic;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "// Written by fuzzynav {}.\n",
        env!("CARGO_PKG_VERSION")
    );
    check_name(engine.name(), "engine", true)?;
    let _ = writeln!(out, "FUNCTION_BLOCK {}\n", engine.name());

    // jFuzzyLogic computes an input's range from its terms and reads a
    // RANGE only after the declaration: write it there, and only if needed.
    let input_range = |v: &crate::variable::InputVariable| -> Option<String> {
        let inferred = super::lower::inferred_range(&v.terms, &v.name, Default::default()).ok();
        let range = format!("RANGE := ({} .. {});", number(v.minimum), number(v.maximum));
        match (jfl, inferred) {
            (true, Some(r)) if r == (v.minimum, v.maximum) => None,
            _ => Some(range),
        }
    };
    out.push_str("VAR_INPUT\n");
    for v in engine.inputs() {
        check_name(&v.name, "input variable", false)?;
        match input_range(v) {
            Some(range) if jfl => {
                let _ = writeln!(out, "  {}: REAL; {range}", v.name);
            }
            _ => {
                let _ = writeln!(out, "  {}: REAL;", v.name);
            }
        }
    }
    out.push_str("END_VAR\n\nVAR_OUTPUT\n");
    for v in engine.outputs() {
        check_name(&v.name, "output variable", false)?;
        let _ = writeln!(out, "  {}: REAL;", v.name);
    }
    out.push_str("END_VAR\n\n");

    for v in engine.inputs() {
        let _ = writeln!(out, "FUZZIFY {}", v.name);
        if !jfl {
            let _ = writeln!(
                out,
                "  RANGE := ({} .. {});",
                number(v.minimum),
                number(v.maximum)
            );
        }
        if !v.enabled {
            out.push_str("  ENABLED : FALSE;\n");
        }
        if v.lock_range {
            out.push_str("  LOCK : RANGE;\n");
        }
        for t in &v.terms {
            let _ = writeln!(
                out,
                "  TERM {} := {};",
                t.name,
                term_text(t, &v.name, false, jfl)?
            );
        }
        out.push_str("END_FUZZIFY\n\n");
    }

    // jFuzzyLogic keeps ACCU in the rule block: write it there if all agree.
    let shared_accu = if jfl {
        shared_aggregation(engine)?
    } else {
        None
    };
    for v in engine.outputs() {
        let _ = writeln!(out, "DEFUZZIFY {}", v.name);
        let _ = writeln!(
            out,
            "  RANGE := ({} .. {});",
            number(v.minimum),
            number(v.maximum)
        );
        if !v.enabled {
            out.push_str("  ENABLED : FALSE;\n");
        }
        for t in &v.terms {
            let _ = writeln!(
                out,
                "  TERM {} := {};",
                t.name,
                term_text(t, &v.name, true, jfl)?
            );
        }
        match v.defuzzifier {
            Some(d) => {
                let _ = writeln!(out, "  METHOD : {};", method_text(d, &v.name, jfl)?);
            }
            None if jfl => {
                return Err(WriteError::new(format!(
                    "output `{}` has no defuzzifier; jFuzzyLogic needs one",
                    v.name
                )))
            }
            None => out.push_str("  METHOD : NONE;\n"),
        }
        if !jfl {
            if let Some(a) = v.aggregation {
                let _ = writeln!(out, "  ACCU : {};", snorm_text(a));
            }
        }
        if jfl {
            if v.default_value.is_nan() && v.lock_previous {
                out.push_str("  DEFAULT := NC;\n");
            } else if v.default_value.is_finite() {
                let _ = writeln!(out, "  DEFAULT := {};", number(v.default_value));
                if v.lock_previous {
                    return Err(WriteError::new(format!(
                        "output `{}`: jFuzzyLogic cannot hold both a default value and NC",
                        v.name
                    )));
                }
            } else if v.default_value.is_infinite() {
                return Err(WriteError::new(format!(
                    "output `{}`: jFuzzyLogic's DEFAULT must be finite (this one is {})",
                    v.name,
                    number(v.default_value)
                )));
            }
            // A NaN default is jFuzzyLogic's own: no DEFAULT line.
            if v.lock_range {
                return Err(WriteError::new(format!(
                    "output `{}`: jFuzzyLogic has no LOCK : RANGE",
                    v.name
                )));
            }
        } else {
            let nc = if v.lock_previous { " | NC" } else { "" };
            let _ = writeln!(out, "  DEFAULT := {}{nc};", number(v.default_value));
            if v.lock_range {
                out.push_str("  LOCK : RANGE;\n");
            }
        }
        out.push_str("END_DEFUZZIFY\n\n");
    }

    for block in engine.rule_blocks() {
        write_block(&mut out, block, jfl, shared_accu)?;
    }
    out.push_str("END_FUNCTION_BLOCK\n");
    Ok(out)
}

fn check_name(name: &str, what: &str, may_be_empty: bool) -> Result<(), WriteError> {
    let valid = (may_be_empty && name.is_empty())
        || (name
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'));
    if valid {
        Ok(())
    } else {
        Err(WriteError::new(format!(
            "{what} `{name}`: FCL names are letters, digits and `_`, starting with a letter"
        )))
    }
}

fn shared_aggregation(engine: &Engine) -> Result<Option<SNorm>, WriteError> {
    let mut shared: Option<Option<SNorm>> = None;
    for v in engine.outputs() {
        match shared {
            None => shared = Some(v.aggregation),
            Some(a) if a == v.aggregation => {}
            Some(_) => return Err(WriteError::new(
                "jFuzzyLogic holds one ACCU per rule block; these outputs aggregate differently"
                    .to_string(),
            )),
        }
    }
    Ok(shared.flatten())
}

fn write_block(
    out: &mut String,
    block: &RuleBlock,
    jfl: bool,
    accu: Option<SNorm>,
) -> Result<(), WriteError> {
    check_name(&block.name, "rule block", true)?;
    let name = if block.name.is_empty() && jfl {
        "rules"
    } else {
        &block.name
    };
    let _ = writeln!(out, "RULEBLOCK {name}");
    if let Some(t) = block.conjunction {
        let _ = writeln!(out, "  AND : {};", tnorm_text(t, jfl)?);
    }
    if let Some(s) = block.disjunction {
        let _ = writeln!(out, "  OR : {};", snorm_text_jfl(s, jfl)?);
    }
    if let Some(t) = block.implication {
        if jfl && !matches!(t, TNorm::Minimum | TNorm::AlgebraicProduct) {
            return Err(WriteError::new(format!(
                "rule block `{name}`: jFuzzyLogic's ACT is MIN or PROD, not {}",
                t.name()
            )));
        }
        let _ = writeln!(out, "  ACT : {};", tnorm_text(t, jfl)?);
    }
    if jfl {
        if let Some(a) = accu {
            let text = match a {
                SNorm::Maximum => "MAX",
                SNorm::BoundedSum => "BSUM",
                SNorm::NormalizedSum => "NSUM",
                SNorm::AlgebraicSum => "PROBOR",
                SNorm::UnboundedSum => "SUM",
                other => {
                    return Err(WriteError::new(format!(
                        "jFuzzyLogic has no accumulation {}",
                        other.name()
                    )))
                }
            };
            let _ = writeln!(out, "  ACCU : {text};");
        }
    }
    if block.activation != Activation::General {
        if jfl {
            return Err(WriteError::new(format!(
                "rule block `{name}`: jFuzzyLogic has no activation method {}",
                block.activation.kind().name()
            )));
        }
        let _ = writeln!(
            out,
            "  ACTIVATION : {};",
            activation_text(&block.activation)
        );
    }
    if !block.enabled {
        out.push_str("  ENABLED : FALSE;\n");
    }
    for (i, rule) in block.rules.iter().enumerate() {
        let _ = writeln!(out, "  RULE {} : {};", i + 1, rule_text(rule, jfl)?);
    }
    out.push_str("END_RULEBLOCK\n\n");
    Ok(())
}

fn activation_text(a: &Activation) -> String {
    match *a {
        Activation::General => "General".into(),
        Activation::Proportional => "Proportional".into(),
        Activation::Threshold { comparison, value } => {
            format!("Threshold {} {}", comparison.symbol(), number(value))
        }
        Activation::First { rules, threshold } => format!("First {rules} {}", number(threshold)),
        Activation::Last { rules, threshold } => format!("Last {rules} {}", number(threshold)),
        Activation::Highest { rules } => format!("Highest {rules}"),
        Activation::Lowest { rules } => format!("Lowest {rules}"),
    }
}

/// A number as FCL readers parse it: shortest text that reads back exactly.
pub(crate) fn number(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else if v == v.trunc() && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        let text = format!("{v:?}");
        text.strip_suffix(".0").map(str::to_string).unwrap_or(text)
    }
}

fn term_text(t: &NamedTerm, variable: &str, output: bool, jfl: bool) -> Result<String, WriteError> {
    if jfl {
        return jfl_text(&t.term, t.height).ok_or_else(|| {
            WriteError::new(format!(
                "term `{}` of `{variable}`: jFuzzyLogic has no {}{}",
                t.name,
                t.term.kind().name(),
                if t.height != 1.0 {
                    " with a height"
                } else {
                    ""
                }
            ))
        });
    }
    let height = if t.height != 1.0 {
        format!(" {}", number(t.height))
    } else {
        String::new()
    };
    let text = match &t.term {
        // A lone number means a constant on outputs, a singleton on inputs.
        Term::Constant { value } if output => number(*value),
        Term::Singleton { value } if !output && t.height == 1.0 => number(*value),
        Term::Discrete { points } if t.height == 1.0 => points_text(points),
        Term::Function(formula) => format!("Function {}", formula.text()),
        term => {
            let params: Vec<String> = term.parameters().into_iter().map(number).collect();
            format!("{} {}{height}", term.kind().name(), params.join(" "))
        }
    };
    Ok(text)
}

fn method_text(d: Defuzzifier, variable: &str, jfl: bool) -> Result<String, WriteError> {
    let name = match d {
        Defuzzifier::Centroid(_) => "COG",
        Defuzzifier::Bisector(_) => "COA",
        Defuzzifier::SmallestOfMaximum(_) => "LM",
        Defuzzifier::LargestOfMaximum(_) => "RM",
        Defuzzifier::MeanOfMaximum(_) => "MM",
        Defuzzifier::WeightedAverage(_) => "COGS",
        Defuzzifier::WeightedSum(_) if !jfl => "COGSS",
        Defuzzifier::CenterOfSums(_) if !jfl => "COS",
        other => {
            return Err(WriteError::new(format!(
                "output `{variable}`: jFuzzyLogic has no defuzzifier {}",
                other.kind().name()
            )))
        }
    };
    Ok(match d.resolution() {
        // Exact integration is what a plain method means; sampling is the
        // fuzzynav extension `METHOD : COG 200;`.
        Some(Resolution::Samples(n)) if !jfl => format!("{name} {n}"),
        _ => name.to_string(),
    })
}

fn tnorm_text(t: TNorm, jfl: bool) -> Result<&'static str, WriteError> {
    Ok(match t {
        TNorm::Minimum => "MIN",
        TNorm::AlgebraicProduct => "PROD",
        TNorm::BoundedDifference => "BDIF",
        TNorm::DrasticProduct if jfl => "DMIN",
        TNorm::DrasticProduct => "DPROD",
        TNorm::EinsteinProduct if jfl => "EINSTEIN",
        TNorm::EinsteinProduct => "EPROD",
        TNorm::HamacherProduct if jfl => "HAMACHER",
        TNorm::HamacherProduct => "HPROD",
        TNorm::NilpotentMinimum if jfl => "NIPMIN",
        TNorm::NilpotentMinimum => "NMIN",
    })
}

fn snorm_text(s: SNorm) -> &'static str {
    match s {
        SNorm::Maximum => "MAX",
        SNorm::AlgebraicSum => "ASUM",
        SNorm::BoundedSum => "BSUM",
        SNorm::NormalizedSum => "NSUM",
        SNorm::DrasticSum => "DSUM",
        SNorm::EinsteinSum => "ESUM",
        SNorm::HamacherSum => "HSUM",
        SNorm::NilpotentMaximum => "NMAX",
        SNorm::UnboundedSum => "SUM",
    }
}

fn snorm_text_jfl(s: SNorm, jfl: bool) -> Result<&'static str, WriteError> {
    if !jfl {
        return Ok(snorm_text(s));
    }
    Ok(match s {
        SNorm::Maximum => "MAX",
        SNorm::AlgebraicSum => "ASUM",
        SNorm::BoundedSum => "BSUM",
        SNorm::DrasticSum => "DMAX",
        SNorm::NilpotentMaximum => "NIPMAX",
        SNorm::EinsteinSum => "EINSTEIN",
        other => {
            return Err(WriteError::new(format!(
                "jFuzzyLogic has no OR operator {}",
                other.name()
            )))
        }
    })
}

fn rule_text(rule: &Rule, jfl: bool) -> Result<String, WriteError> {
    let kw = |k: &'static str| {
        if jfl {
            k.to_ascii_uppercase()
        } else {
            k.to_string()
        }
    };
    let mut text = format!(
        "{} {} {} ",
        kw("if"),
        expression_text(&rule.antecedent, None, jfl)?,
        kw("then")
    );
    for (i, c) in rule.conclusions.iter().enumerate() {
        if i > 0 {
            text.push_str(if jfl { ", " } else { " and " });
        }
        let _ = write!(
            text,
            "{} {} {}{}",
            c.variable,
            kw("is"),
            hedges_text(&c.hedges, jfl)?,
            c.term
        );
    }
    if rule.weight != 1.0 {
        let _ = write!(text, " {} {}", kw("with"), number(rule.weight));
    }
    Ok(text)
}

fn hedges_text(hedges: &[Hedge], jfl: bool) -> Result<String, WriteError> {
    let mut text = String::new();
    for h in hedges {
        if jfl && *h != Hedge::Not {
            return Err(WriteError::new(format!(
                "jFuzzyLogic has no hedge `{}`",
                h.name()
            )));
        }
        text.push_str(if jfl { "NOT" } else { h.name() });
        text.push(' ');
    }
    Ok(text)
}

fn proposition_text(p: &Proposition, jfl: bool) -> Result<String, WriteError> {
    let is = if jfl { "IS" } else { "is" };
    match &p.term {
        Some(term) => Ok(format!(
            "{} {is} {}{term}",
            p.variable,
            hedges_text(&p.hedges, jfl)?
        )),
        None => {
            if jfl {
                return Err(WriteError::new(format!(
                    "jFuzzyLogic has no `{} is any`",
                    p.variable
                )));
            }
            let (last, rest) = p.hedges.split_last().ok_or_else(|| {
                WriteError::new(format!("`{}`: proposition without a term", p.variable))
            })?;
            Ok(format!(
                "{} is {}{}",
                p.variable,
                hedges_text(rest, false)?,
                last.name()
            ))
        }
    }
}

/// Parent operator: `Some(true)` = and, `Some(false)` = or.
fn expression_text(e: &Expression, parent: Option<bool>, jfl: bool) -> Result<String, WriteError> {
    let kw = |k: &'static str| {
        if jfl {
            k.to_ascii_uppercase()
        } else {
            k.to_string()
        }
    };
    Ok(match e {
        Expression::Proposition(p) => proposition_text(p, jfl)?,
        Expression::Not(inner) => match &**inner {
            // `x is not t` reads in every dialect; `NOT (...)` only in IEC/jFuzzyLogic.
            Expression::Proposition(p) if p.term.is_some() => {
                let mut negated = p.clone();
                negated.hedges.insert(0, Hedge::Not);
                proposition_text(&negated, jfl)?
            }
            other => format!("{} ({})", kw("not"), expression_text(other, None, jfl)?),
        },
        Expression::And(a, b) | Expression::Or(a, b) => {
            let and = matches!(e, Expression::And(..));
            let text = format!(
                "{} {} {}",
                expression_text(a, Some(and), jfl)?,
                kw(if and { "and" } else { "or" }),
                expression_text(b, Some(and), jfl)?
            );
            // Parenthesise whenever the operator changes: readers disagree on precedence.
            if parent.is_some_and(|p| p != and) {
                format!("({text})")
            } else {
                text
            }
        }
    })
}
