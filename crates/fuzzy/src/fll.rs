//! FuzzyLite Language (`.fll`) reader and writer.
//!
//! The reader accepts what fuzzylite 6/7 write: `Engine:`, `InputVariable:`,
//! `OutputVariable:` and `RuleBlock:` sections with their `key: value`
//! properties, `#` comments, `nan`/`inf` numbers and `none` operators. Our
//! one extension: `defuzzifier: Centroid exact` selects exact integration.
//! Names are looked up in [`crate::registry`]. Errors carry line, column,
//! what was found and what was expected.
//!
//! The writer prints every number in Rust's shortest round-trip form, so
//! reading a written engine gives back the same engine.

use crate::activation::{Activation, Comparison};
use crate::defuzz::{Defuzzifier, Resolution, WeightedKind};
use crate::engine::{Engine, RuleBlock};
use crate::norm::{SNorm, TNorm};
use crate::registry::{ActivationKind, DefuzzifierKind, TermKind};
use crate::rule::Rule;
use crate::term::Term;
use crate::variable::{InputVariable, NamedTerm, OutputVariable};
use std::fmt::Write as _;
use std::path::Path;
use thiserror::Error;

/// An FLL syntax or content error.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{}line {line}, column {column}: {message}", file.as_ref().map(|f| format!("{f}: ")).unwrap_or_default())]
pub struct FllError {
    /// File name, when read from a file.
    pub file: Option<String>,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What was found and what was expected.
    pub message: String,
}

/// Reading an FLL file failed.
#[derive(Debug, Error)]
pub enum FllFileError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The text is not valid FLL.
    #[error(transparent)]
    Syntax(#[from] FllError),
}

/// Reads an FLL file.
pub fn read_file(path: impl AsRef<Path>) -> Result<Engine, FllFileError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|source| FllFileError::Io {
        path: path.display().to_string(),
        source,
    })?;
    parse(&text).map_err(|mut e| {
        e.file = Some(path.display().to_string());
        FllFileError::Syntax(e)
    })
}

enum Section {
    None,
    Engine,
    Input(usize),
    Output(usize),
    Block(usize),
}

/// Parses FLL text into an engine (validated: unknown names in rules are errors).
pub fn parse(text: &str) -> Result<Engine, FllError> {
    let mut engine = Engine::new("");
    let mut section = Section::None;
    let mut rule_lines: Vec<(usize, usize, usize)> = Vec::new();
    for (ln, raw) in text.lines().enumerate() {
        let line_no = ln + 1;
        let content = match raw.find('#') {
            Some(i) => &raw[..i],
            None => raw,
        };
        if content.trim().is_empty() {
            continue;
        }
        let indent = content.len() - content.trim_start().len();
        let trimmed = content.trim();
        let err = |col: usize, message: String| FllError {
            file: None,
            line: line_no,
            column: col,
            message,
        };
        let Some(colon) = trimmed.find(':') else {
            return Err(err(
                indent + 1,
                format!("expected `key: value`, found `{trimmed}`"),
            ));
        };
        let key = trimmed[..colon].trim();
        let value = trimmed[colon + 1..].trim();
        let vcol = indent
            + colon
            + 2
            + (trimmed[colon + 1..].len() - trimmed[colon + 1..].trim_start().len());
        let e = |message: String| err(vcol, message);
        match key {
            "Engine" => {
                engine.set_name(value);
                section = Section::Engine;
            }
            "InputVariable" => {
                engine
                    .inputs_mut()
                    .push(InputVariable::new(value, f64::NEG_INFINITY, f64::INFINITY));
                section = Section::Input(engine.inputs().len() - 1);
            }
            "OutputVariable" => {
                let mut o = OutputVariable::new(value, f64::NEG_INFINITY, f64::INFINITY);
                o.aggregation = None;
                o.defuzzifier = None;
                engine.outputs_mut().push(o);
                section = Section::Output(engine.outputs().len() - 1);
            }
            "RuleBlock" => {
                let mut b = RuleBlock::mamdani(value);
                b.conjunction = None;
                b.disjunction = None;
                b.implication = None;
                engine.rule_blocks_mut().push(b);
                section = Section::Block(engine.rule_blocks().len() - 1);
            }
            _ => match section {
                Section::None => {
                    return Err(err(
                        indent + 1,
                        format!("expected a section (`Engine:`, `InputVariable:`, `OutputVariable:`, `RuleBlock:`), found `{key}`"),
                    ))
                }
                Section::Engine => match key {
                    "description" => engine.set_description(value),
                    _ => return Err(err(indent + 1, format!("unknown Engine property `{key}` (expected `description`)"))),
                },
                Section::Input(i) => {
                    let v = &mut engine.inputs_mut()[i];
                    match key {
                        "description" => v.description = value.to_string(),
                        "enabled" => v.enabled = boolean(value).map_err(e)?,
                        "range" => (v.minimum, v.maximum) = range(value).map_err(e)?,
                        "lock-range" => v.lock_range = boolean(value).map_err(e)?,
                        "term" => v.terms.push(term(value).map_err(e)?),
                        _ => return Err(err(indent + 1, format!("unknown InputVariable property `{key}` (expected description, enabled, range, lock-range or term)"))),
                    }
                }
                Section::Output(i) => {
                    let v = &mut engine.outputs_mut()[i];
                    match key {
                        "description" => v.description = value.to_string(),
                        "enabled" => v.enabled = boolean(value).map_err(e)?,
                        "range" => (v.minimum, v.maximum) = range(value).map_err(e)?,
                        "lock-range" => v.lock_range = boolean(value).map_err(e)?,
                        "aggregation" | "accumulation" => v.aggregation = snorm(value).map_err(e)?,
                        "defuzzifier" => v.defuzzifier = defuzzifier(value).map_err(e)?,
                        "default" => v.default_value = number(value).map_err(e)?,
                        "lock-previous" | "lock-valid" => v.lock_previous = boolean(value).map_err(e)?,
                        "term" => v.terms.push(term(value).map_err(e)?),
                        _ => return Err(err(indent + 1, format!("unknown OutputVariable property `{key}` (expected description, enabled, range, lock-range, aggregation, defuzzifier, default, lock-previous or term)"))),
                    }
                }
                Section::Block(i) => {
                    let b = &mut engine.rule_blocks_mut()[i];
                    match key {
                        "description" => b.description = value.to_string(),
                        "enabled" => b.enabled = boolean(value).map_err(e)?,
                        "conjunction" => b.conjunction = tnorm(value).map_err(e)?,
                        "disjunction" => b.disjunction = snorm(value).map_err(e)?,
                        "implication" => {
                            b.implication = tnorm(value).map_err(e)?
                        }
                        "activation" => b.activation = activation(value).map_err(e)?,
                        "rule" => {
                            let rule = Rule::parse(value).map_err(|pe| {
                                err(vcol + pe.column - 1, format!("expected {}, found {}", pe.expected, pe.found))
                            })?;
                            b.rules.push(rule);
                            rule_lines.push((line_no, vcol, i));
                        }
                        _ => return Err(err(indent + 1, format!("unknown RuleBlock property `{key}` (expected description, enabled, conjunction, disjunction, implication, activation or rule)"))),
                    }
                }
            },
        }
    }
    if let Err(ve) = engine.validate() {
        // Point rule errors at their line.
        if let crate::EngineError::Rule {
            block,
            rule,
            column,
            ..
        } = &ve
        {
            let bi = engine
                .rule_blocks()
                .iter()
                .position(|b| &b.name == block)
                .unwrap_or(0);
            if let Some(&(line, vcol, _)) = rule_lines.iter().filter(|r| r.2 == bi).nth(rule - 1) {
                return Err(FllError {
                    file: None,
                    line,
                    column: vcol + column - 1,
                    message: ve.to_string(),
                });
            }
        }
        return Err(FllError {
            file: None,
            line: text.lines().count().max(1),
            column: 1,
            message: ve.to_string(),
        });
    }
    Ok(engine)
}

fn boolean(v: &str) -> Result<bool, String> {
    match v {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(format!("expected `true` or `false`, found `{v}`")),
    }
}

/// Parses an FLL number (`nan`, `inf`, `-inf` allowed).
pub fn number(v: &str) -> Result<f64, String> {
    match v.to_ascii_lowercase().as_str() {
        "nan" | "-nan" => Ok(f64::NAN),
        "inf" | "+inf" | "infinity" => Ok(f64::INFINITY),
        "-inf" | "-infinity" => Ok(f64::NEG_INFINITY),
        _ => v
            .parse::<f64>()
            .map_err(|_| format!("expected a number, found `{v}`")),
    }
}

fn range(v: &str) -> Result<(f64, f64), String> {
    let parts: Vec<&str> = v.split_whitespace().collect();
    if parts.len() != 2 {
        return Err(format!("expected `minimum maximum`, found `{v}`"));
    }
    Ok((number(parts[0])?, number(parts[1])?))
}

fn tnorm(v: &str) -> Result<Option<TNorm>, String> {
    if v.is_empty() || v == "none" {
        return Ok(None);
    }
    TNorm::from_name(v).map(Some).ok_or_else(|| {
        format!(
            "unknown T-norm `{v}` (expected none or one of {})",
            TNorm::ALL
                .iter()
                .map(|t| t.name())
                .collect::<Vec<_>>()
                .join(", ")
        )
    })
}

fn snorm(v: &str) -> Result<Option<SNorm>, String> {
    if v.is_empty() || v == "none" {
        return Ok(None);
    }
    SNorm::from_name(v).map(Some).ok_or_else(|| {
        format!(
            "unknown S-norm `{v}` (expected none or one of {})",
            SNorm::ALL
                .iter()
                .map(|t| t.name())
                .collect::<Vec<_>>()
                .join(", ")
        )
    })
}

fn defuzzifier(v: &str) -> Result<Option<Defuzzifier>, String> {
    let parts: Vec<&str> = v.split_whitespace().collect();
    let Some(&name) = parts.first() else {
        return Ok(None);
    };
    if name == "none" {
        return Ok(None);
    }
    let kind = DefuzzifierKind::from_name(name).ok_or_else(|| {
        format!(
            "unknown defuzzifier `{name}` (expected none or one of {})",
            DefuzzifierKind::ALL
                .iter()
                .map(|t| t.name())
                .collect::<Vec<_>>()
                .join(", ")
        )
    })?;
    if parts.len() > 2 {
        return Err(format!("expected `{name} [setting]`, found `{v}`"));
    }
    if matches!(
        kind,
        DefuzzifierKind::WeightedAverage | DefuzzifierKind::WeightedSum
    ) {
        let w = match parts.get(1) {
            None => WeightedKind::Automatic,
            Some(s) => WeightedKind::from_name(s).ok_or_else(|| {
                format!("expected Automatic, TakagiSugeno or Tsukamoto, found `{s}`")
            })?,
        };
        return Ok(Defuzzifier::weighted(kind, w));
    }
    let res = match parts.get(1) {
        None => Resolution::default(),
        Some(s) if s.eq_ignore_ascii_case("exact") => Resolution::Exact,
        Some(s) => match s.parse::<u32>() {
            Ok(n) if n > 0 => Resolution::Samples(n),
            _ => {
                return Err(format!(
                    "expected a resolution (positive integer) or `exact`, found `{s}`"
                ))
            }
        },
    };
    Ok(Defuzzifier::integral(kind, res))
}

fn activation(v: &str) -> Result<Activation, String> {
    let parts: Vec<&str> = v.split_whitespace().collect();
    let Some(&name) = parts.first() else {
        return Ok(Activation::General);
    };
    if name == "none" {
        return Ok(Activation::General);
    }
    let kind = ActivationKind::from_name(name).ok_or_else(|| {
        format!(
            "unknown activation `{name}` (expected one of {})",
            ActivationKind::ALL
                .iter()
                .map(|t| t.name())
                .collect::<Vec<_>>()
                .join(", ")
        )
    })?;
    let count = |i: usize, default: usize| -> Result<usize, String> {
        match parts.get(i) {
            None => Ok(default),
            Some(s) => s
                .parse::<usize>()
                .map_err(|_| format!("expected a number of rules, found `{s}`")),
        }
    };
    let num = |i: usize, default: f64| -> Result<f64, String> {
        parts.get(i).map_or(Ok(default), |s| number(s))
    };
    Ok(match kind {
        ActivationKind::General => Activation::General,
        ActivationKind::Proportional => Activation::Proportional,
        ActivationKind::First => Activation::First {
            rules: count(1, 1)?,
            threshold: num(2, 0.0)?,
        },
        ActivationKind::Last => Activation::Last {
            rules: count(1, 1)?,
            threshold: num(2, 0.0)?,
        },
        ActivationKind::Highest => Activation::Highest {
            rules: count(1, 1)?,
        },
        ActivationKind::Lowest => Activation::Lowest {
            rules: count(1, 1)?,
        },
        ActivationKind::Threshold => {
            let (comparison, value) = match (parts.get(1), parts.get(2)) {
                (Some(c), Some(v)) => (
                    Comparison::from_symbol(c).ok_or_else(|| {
                        format!("expected a comparison (<, <=, ==, !=, >=, >), found `{c}`")
                    })?,
                    number(v)?,
                ),
                (Some(v), None) => (Comparison::GreaterOrEqual, number(v)?),
                _ => (Comparison::GreaterOrEqual, 0.0),
            };
            Activation::Threshold { comparison, value }
        }
    })
}

fn term(v: &str) -> Result<NamedTerm, String> {
    let mut it = v.split_whitespace();
    let name = it
        .next()
        .ok_or_else(|| "expected `name Kind parameters…`, found nothing".to_string())?;
    let kind_name = it
        .next()
        .ok_or_else(|| format!("expected a term kind after `{name}`"))?;
    let kind = TermKind::from_name(kind_name).ok_or_else(|| {
        format!(
            "unknown term kind `{kind_name}` (expected one of {})",
            TermKind::ALL
                .iter()
                .map(|t| t.name())
                .collect::<Vec<_>>()
                .join(", ")
        )
    })?;
    if kind == TermKind::Function {
        let start = v.find(kind_name).expect("present") + kind_name.len();
        let formula = v[start..].trim();
        let t = Term::function(formula).map_err(|e| e.to_string())?;
        return Ok(NamedTerm::new(name, t));
    }
    let params = it.map(number).collect::<Result<Vec<f64>, String>>()?;
    let (t, height) = Term::from_parameters(kind, &params).map_err(|e| e.to_string())?;
    Ok(NamedTerm {
        name: name.to_string(),
        term: t,
        height,
    })
}

/// Formats a number for FLL: shortest round-trip form, `nan`, `inf`, `-inf`.
pub fn fmt_number(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x == f64::INFINITY {
        "inf".into()
    } else if x == f64::NEG_INFINITY {
        "-inf".into()
    } else {
        format!("{x}")
    }
}

fn term_line(t: &NamedTerm) -> String {
    let kind = t.term.kind().name();
    if let Term::Function(f) = &t.term {
        return format!("{} {} {}", t.name, kind, f.text());
    }
    let mut s = format!("{} {}", t.name, kind);
    for p in t.term.parameters() {
        s.push(' ');
        s.push_str(&fmt_number(p));
    }
    let has_height = !matches!(t.term, Term::Constant { .. } | Term::Linear { .. });
    if has_height && t.height != 1.0 {
        s.push(' ');
        s.push_str(&fmt_number(t.height));
    }
    s
}

/// The resolution fuzzylite 7/8 (and pyfuzzylite) give an integral
/// defuzzifier when none is written: what an exact defuzzifier becomes in a
/// file for fuzzylite.
pub const FUZZYLITE_RESOLUTION: usize = 1000;

fn defuzzifier_text(d: &Option<Defuzzifier>, extensions: bool) -> String {
    match d {
        None => "none".into(),
        Some(d) => match (d.resolution(), d) {
            (Some(Resolution::Samples(n)), _) => format!("{} {n}", d.kind().name()),
            (Some(Resolution::Exact), _) if extensions => {
                format!("{} exact", d.kind().name())
            }
            (Some(Resolution::Exact), _) => {
                format!("{} {FUZZYLITE_RESOLUTION}", d.kind().name())
            }
            (None, Defuzzifier::WeightedAverage(w) | Defuzzifier::WeightedSum(w)) => {
                format!("{} {}", d.kind().name(), w.name())
            }
            (None, _) => d.kind().name().to_string(),
        },
    }
}

fn activation_text(a: &Activation) -> String {
    match *a {
        Activation::General => "General".into(),
        Activation::Proportional => "Proportional".into(),
        Activation::Threshold { comparison, value } => {
            format!("Threshold {} {}", comparison.symbol(), fmt_number(value))
        }
        Activation::First { rules, threshold } => {
            format!("First {rules} {}", fmt_number(threshold))
        }
        Activation::Last { rules, threshold } => format!("Last {rules} {}", fmt_number(threshold)),
        Activation::Highest { rules } => format!("Highest {rules}"),
        Activation::Lowest { rules } => format!("Lowest {rules}"),
    }
}

/// Writes an engine as FLL text, losslessly: an exact integral
/// defuzzifier is written with this crate's extension `Centroid exact`,
/// which fuzzylite cannot read (see [`write_for_fuzzylite`]).
pub fn write(engine: &Engine) -> String {
    write_with(engine, true)
}

/// Writes an engine as FLL text that fuzzylite (C++ 6–7, pyfuzzylite 8)
/// reads: an exact integral defuzzifier becomes fuzzylite's default
/// [`FUZZYLITE_RESOLUTION`] samples. Returns the text and one note per
/// feature the file loses.
pub fn write_for_fuzzylite(engine: &Engine) -> (String, Vec<String>) {
    let notes = engine
        .outputs()
        .iter()
        .filter(|o| matches!(o.defuzzifier.and_then(|d| d.resolution()), Some(Resolution::Exact)))
        .map(|o| {
            format!(
                "output `{}`: exact integration is a fuzzynav extension; written as {FUZZYLITE_RESOLUTION} samples, fuzzylite's default (outputs move by up to about 1/{FUZZYLITE_RESOLUTION} of the range; `--extensions` keeps `exact`)",
                o.name
            )
        })
        .collect();
    (write_with(engine, false), notes)
}

fn write_with(engine: &Engine, extensions: bool) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "Engine: {}", engine.name());
    if !engine.description().is_empty() {
        let _ = writeln!(s, "  description: {}", engine.description());
    }
    for v in engine.inputs() {
        let _ = writeln!(s, "InputVariable: {}", v.name);
        if !v.description.is_empty() {
            let _ = writeln!(s, "  description: {}", v.description);
        }
        let _ = writeln!(s, "  enabled: {}", v.enabled);
        let _ = writeln!(
            s,
            "  range: {} {}",
            fmt_number(v.minimum),
            fmt_number(v.maximum)
        );
        let _ = writeln!(s, "  lock-range: {}", v.lock_range);
        for t in &v.terms {
            let _ = writeln!(s, "  term: {}", term_line(t));
        }
    }
    for v in engine.outputs() {
        let _ = writeln!(s, "OutputVariable: {}", v.name);
        if !v.description.is_empty() {
            let _ = writeln!(s, "  description: {}", v.description);
        }
        let _ = writeln!(s, "  enabled: {}", v.enabled);
        let _ = writeln!(
            s,
            "  range: {} {}",
            fmt_number(v.minimum),
            fmt_number(v.maximum)
        );
        let _ = writeln!(s, "  lock-range: {}", v.lock_range);
        let _ = writeln!(
            s,
            "  aggregation: {}",
            v.aggregation.map_or("none", |a| a.name())
        );
        let _ = writeln!(
            s,
            "  defuzzifier: {}",
            defuzzifier_text(&v.defuzzifier, extensions)
        );
        let _ = writeln!(s, "  default: {}", fmt_number(v.default_value));
        let _ = writeln!(s, "  lock-previous: {}", v.lock_previous);
        for t in &v.terms {
            let _ = writeln!(s, "  term: {}", term_line(t));
        }
    }
    for b in engine.rule_blocks() {
        let _ = writeln!(s, "RuleBlock: {}", b.name);
        if !b.description.is_empty() {
            let _ = writeln!(s, "  description: {}", b.description);
        }
        let _ = writeln!(s, "  enabled: {}", b.enabled);
        let _ = writeln!(
            s,
            "  conjunction: {}",
            b.conjunction.map_or("none", |a| a.name())
        );
        let _ = writeln!(
            s,
            "  disjunction: {}",
            b.disjunction.map_or("none", |a| a.name())
        );
        let _ = writeln!(
            s,
            "  implication: {}",
            b.implication.map_or("none", |a| a.name())
        );
        let _ = writeln!(s, "  activation: {}", activation_text(&b.activation));
        for r in &b.rules {
            let _ = writeln!(s, "  rule: {r}");
        }
    }
    s
}
