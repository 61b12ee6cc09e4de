//! MATLAB Fuzzy Logic Toolbox `.fis` files, with fuzzylite's extensions.
//!
//! # Reading
//! [`parse`] reads the `[System]`, `[InputN]`, `[OutputN]` and `[Rules]`
//! sections. Membership functions use MATLAB's names and parameter orders
//! (`trimf`, `trapmf`, `gaussmf [σ c]`, `gauss2mf [σ1 c1 σ2 c2]`, `gbellmf
//! [a b c]`, `sigmf [a c]`, `dsigmf`, `psigmf`, `smf`, `zmf`, `pimf`,
//! `constant`, `linear`) and fuzzylite's additions (`rampmf`, `rectmf`,
//! `spikemf`, `cosinemf`, `concavemf`, `binarymf`, `discretemf [x y x y
//! ...]`, `function [formula]`); any term kind of this crate may also be
//! named by its fuzzylite class name with fuzzylite's parameter order.
//! Rules are `inputs, outputs (weight) : connective`; a negative code is
//! `not`; fuzzylite's hedge codes are read from the fraction (`.01` seldom,
//! `.05` somewhat, `.2` very, `.3` extremely, `.4` very very, `.99` any).
//! Output keys `Default`, `LockPrevious`, `LockRange`, `Enabled`
//! (fuzzylite) and `Resolution` (fuzzynav: samples of the integral
//! defuzzifier, or `exact`) are honoured.
//!
//! A rule whose inputs are all 0 has no condition; fuzzylite writes rules
//! over output variables (chained engines) that way because FIS cannot
//! express them. Such rules are skipped and reported by
//! [`parse_with_warnings`].
//!
//! When no rule fires, MATLAB returns the middle of the output range;
//! fuzzylite and this crate return the output's default value (NaN unless
//! `Default` says otherwise).
//!
//! # Writing
//! [`write`] writes what FIS can hold and refuses the rest, naming it:
//! one set of operators and one defuzzifier kind for the whole engine,
//! antecedents over input variables only, each rule a flat conjunction or
//! disjunction with at most one proposition per variable, and only the
//! hedge combinations listed above.

mod syntax;

use self::syntax::{bracketed_numbers, parse_fis_syntax, FisFile, MfDef, VarSection};
use crate::defuzz::{Defuzzifier, Resolution, WeightedKind};
use crate::engine::{Engine, RuleBlock};
use crate::hedge::Hedge;
use crate::norm::{SNorm, TNorm};
use crate::registry::{DefuzzifierKind, TermKind};
use crate::rule::{Conclusion, Expression, Proposition, Rule};
use crate::syntax::{quote, FormatError, Pos, WriteError};
use crate::term::Term;
use crate::variable::{InputVariable, NamedTerm, OutputVariable};
use std::fmt::Write as _;

/// Something read but not used, with where it was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// Where.
    pub pos: Pos,
    /// What was skipped, and why.
    pub message: String,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.pos, self.message)
    }
}

/// Read a `.fis` text as an engine (warnings dropped; see [`parse_with_warnings`]).
pub fn parse(text: &str) -> Result<Engine, FormatError> {
    parse_with_warnings(text).map(|(engine, _)| engine)
}

/// Read a `.fis` text as an engine, with what was read but skipped.
pub fn parse_with_warnings(text: &str) -> Result<(Engine, Vec<Warning>), FormatError> {
    let file = parse_fis_syntax(text)?;
    lower(&file)
}

const SYSTEM_KEYS: &[&str] = &[
    "Name",
    "Type",
    "Version",
    "NumInputs",
    "NumOutputs",
    "NumRules",
    "AndMethod",
    "OrMethod",
    "ImpMethod",
    "AggMethod",
    "DefuzzMethod",
];

fn lower(file: &FisFile) -> Result<(Engine, Vec<Warning>), FormatError> {
    let mut warnings = Vec::new();
    let Some(system_pos) = file.system_pos else {
        return Err(FormatError::syntax(
            Pos { line: 1, column: 1 },
            "no `[System]` section",
            "a `[System]` section",
        ));
    };
    for kv in &file.system {
        if !SYSTEM_KEYS.iter().any(|k| k.eq_ignore_ascii_case(&kv.key)) {
            return Err(FormatError::unknown(
                kv.key_pos,
                "[System] key",
                &kv.key,
                SYSTEM_KEYS.iter().map(|s| s.to_string()).collect(),
            ));
        }
    }
    let value = |key: &str| file.system_value(key);
    let name = value("Name").map(|kv| kv.value.clone()).unwrap_or_default();
    let kind = value("Type").map(|kv| kv.value.to_ascii_lowercase());
    if let Some(kv) = value("Type") {
        if !matches!(
            kv.value.to_ascii_lowercase().as_str(),
            "mamdani" | "sugeno" | "tsukamoto" | "larsen" | "hybrid"
        ) {
            return Err(FormatError::syntax(
                kv.value_pos,
                quote(&kv.value),
                "`mamdani` or `sugeno`",
            ));
        }
    }
    check_count(file, "NumInputs", file.inputs.len(), "[InputN] sections")?;
    check_count(file, "NumOutputs", file.outputs.len(), "[OutputN] sections")?;
    check_count(file, "NumRules", file.rules.len(), "rule lines")?;
    check_numbering(&file.inputs, "Input")?;
    check_numbering(&file.outputs, "Output")?;

    let conjunction = value("AndMethod")
        .map(|kv| tnorm(&kv.value, kv.value_pos))
        .transpose()?;
    let disjunction = value("OrMethod")
        .map(|kv| snorm(&kv.value, kv.value_pos))
        .transpose()?;
    let implication = value("ImpMethod")
        .map(|kv| tnorm(&kv.value, kv.value_pos))
        .transpose()?;
    let aggregation = value("AggMethod")
        .map(|kv| snorm(&kv.value, kv.value_pos))
        .transpose()?;
    let defuzz_kind = match value("DefuzzMethod") {
        Some(kv) => Some((defuzzifier_kind(&kv.value, kv.value_pos)?, kv.value_pos)),
        None => None,
    };

    let mut inputs = Vec::new();
    for section in &file.inputs {
        let (name, minimum, maximum, terms) = variable(section, "Input")?;
        let mut v = InputVariable::new(name, minimum, maximum);
        v.terms = terms;
        for kv in &section.extra {
            match kv.key.to_ascii_lowercase().as_str() {
                "enabled" => v.enabled = flag(kv)?,
                "lockrange" => v.lock_range = flag(kv)?,
                _ => {
                    return Err(FormatError::unknown(
                        kv.key_pos,
                        "[Input] key",
                        &kv.key,
                        ["Name", "Range", "NumMFs", "MFn", "Enabled", "LockRange"]
                            .map(String::from)
                            .to_vec(),
                    ))
                }
            }
        }
        inputs.push(v);
    }
    let sugeno = kind.as_deref() == Some("sugeno");
    let mut outputs = Vec::new();
    for section in &file.outputs {
        let (name, minimum, maximum, terms) = variable(section, "Output")?;
        let mut v = OutputVariable::new(name, minimum, maximum);
        v.terms = terms;
        let mut resolution = Resolution::Exact;
        for kv in &section.extra {
            match kv.key.to_ascii_lowercase().as_str() {
                "enabled" => v.enabled = flag(kv)?,
                "lockrange" => v.lock_range = flag(kv)?,
                "lockprevious" => v.lock_previous = flag(kv)?,
                "default" => {
                    v.default_value = syntax::parse_number(&kv.value).ok_or_else(|| {
                        FormatError::syntax(kv.value_pos, quote(&kv.value), "a number")
                    })?
                }
                "resolution" => {
                    resolution = if kv.value.eq_ignore_ascii_case("exact") {
                        Resolution::Exact
                    } else {
                        match kv.value.trim().parse::<u32>() {
                            Ok(n) if (1..=crate::syntax::MAX_RESOLUTION).contains(&n) => {
                                Resolution::Samples(n)
                            }
                            _ => {
                                return Err(FormatError::syntax(
                                    kv.value_pos,
                                    quote(&kv.value),
                                    "a number of samples from 1 to 10000000, or `exact`",
                                ))
                            }
                        }
                    }
                }
                _ => {
                    return Err(FormatError::unknown(
                        kv.key_pos,
                        "[Output] key",
                        &kv.key,
                        [
                            "Name",
                            "Range",
                            "NumMFs",
                            "MFn",
                            "Enabled",
                            "Default",
                            "LockPrevious",
                            "LockRange",
                            "Resolution",
                        ]
                        .map(String::from)
                        .to_vec(),
                    ))
                }
            }
        }
        let kind = match defuzz_kind {
            Some((k, _)) => k,
            None if sugeno => DefuzzifierKind::WeightedAverage,
            None => DefuzzifierKind::Centroid,
        };
        v.defuzzifier = Defuzzifier::integral(kind, resolution)
            .or_else(|| Defuzzifier::weighted(kind, WeightedKind::Automatic));
        // MATLAB ignores AggMethod for weighted (Sugeno) outputs: every
        // rule counts on its own (fuzzylite would group repeated terms).
        v.aggregation = if v.defuzzifier.is_some_and(|d| d.resolution().is_none()) {
            None
        } else {
            aggregation.unwrap_or(Some(SNorm::Maximum))
        };
        outputs.push(v);
    }

    let mut rules = Vec::new();
    for (index, line) in file.rules.iter().enumerate() {
        if line.inputs.len() != inputs.len() {
            return Err(FormatError::invalid(
                line.pos,
                format!(
                    "rule {} has {} input codes, the engine has {} inputs",
                    index + 1,
                    line.inputs.len(),
                    inputs.len()
                ),
            ));
        }
        if line.outputs.len() != outputs.len() {
            return Err(FormatError::invalid(
                line.pos,
                format!(
                    "rule {} has {} output codes, the engine has {} outputs",
                    index + 1,
                    line.outputs.len(),
                    outputs.len()
                ),
            ));
        }
        let and = match line.connective.value {
            1.0 => true,
            2.0 => false,
            _ => {
                return Err(FormatError::syntax(
                    line.connective.pos,
                    quote(&line.connective.value.to_string()),
                    "connective 1 (and) or 2 (or)",
                ))
            }
        };
        let mut antecedent: Option<Expression> = None;
        for (code, v) in line.inputs.iter().zip(&inputs) {
            if code.value == 0.0 {
                continue;
            }
            let (hedges, term) = decode(code.value, code.pos, &v.name, &v.terms)?;
            let prop = Expression::Proposition(Proposition {
                variable: v.name.clone(),
                hedges,
                term,
                at: 0,
            });
            antecedent = Some(match antecedent {
                None => prop,
                Some(left) if and => Expression::And(Box::new(left), Box::new(prop)),
                Some(left) => Expression::Or(Box::new(left), Box::new(prop)),
            });
        }
        let mut conclusions = Vec::new();
        for (code, v) in line.outputs.iter().zip(&outputs) {
            if code.value == 0.0 {
                continue;
            }
            let (hedges, term) = decode(code.value, code.pos, &v.name, &v.terms)?;
            let Some(term) = term else {
                return Err(FormatError::invalid(
                    code.pos,
                    "a conclusion cannot be `any`",
                ));
            };
            conclusions.push(Conclusion {
                variable: v.name.clone(),
                hedges,
                term,
                at: 0,
            });
        }
        let Some(antecedent) = antecedent else {
            warnings.push(Warning {
                pos: line.pos,
                message: format!(
                    "rule {} has no condition (all input codes 0; fuzzylite writes rules over output variables so): skipped",
                    index + 1
                ),
            });
            continue;
        };
        if conclusions.is_empty() {
            warnings.push(Warning {
                pos: line.pos,
                message: format!(
                    "rule {} concludes nothing (all output codes 0): skipped",
                    index + 1
                ),
            });
            continue;
        }
        let weight = line.weight.value;
        if !(0.0..=1.0).contains(&weight) {
            return Err(FormatError::invalid(
                line.weight.pos,
                format!("rule weight {weight} is outside [0, 1]"),
            ));
        }
        let mut rule = Rule {
            antecedent,
            conclusions,
            weight,
            enabled: true,
            source: String::new(),
        };
        rule.source = rule.to_string();
        rules.push(rule);
    }

    // MATLAB ignores ImpMethod when no output is integrated (Sugeno).
    let integral = outputs
        .iter()
        .any(|o| o.defuzzifier.is_some_and(|d| d.resolution().is_some()));
    let implication = if integral {
        implication.unwrap_or(Some(TNorm::Minimum))
    } else {
        None
    };
    let block = RuleBlock {
        name: String::new(),
        description: String::new(),
        enabled: true,
        conjunction: conjunction.unwrap_or(Some(TNorm::Minimum)),
        disjunction: disjunction.unwrap_or(Some(SNorm::Maximum)),
        implication,
        activation: Default::default(),
        rules,
    };
    let mut engine = Engine::new(name);
    for v in inputs {
        engine = engine.with_input(v);
    }
    for v in outputs {
        engine = engine.with_output(v);
    }
    engine = engine.with_rule_block(block);
    engine
        .validate()
        .map_err(|e| FormatError::invalid(system_pos, e.to_string()))?;
    Ok((engine, warnings))
}

fn check_count(file: &FisFile, key: &str, actual: usize, what: &str) -> Result<(), FormatError> {
    if let Some(kv) = file.system_value(key) {
        let n: usize = kv
            .value
            .trim()
            .parse()
            .map_err(|_| FormatError::syntax(kv.value_pos, quote(&kv.value), "a count"))?;
        if n != actual {
            return Err(FormatError::invalid(
                kv.value_pos,
                format!("{key}={n}, but the file has {actual} {what}"),
            ));
        }
    }
    Ok(())
}

fn check_numbering(sections: &[VarSection], what: &str) -> Result<(), FormatError> {
    for (i, s) in sections.iter().enumerate() {
        if s.index != i + 1 {
            return Err(FormatError::invalid(
                s.pos,
                format!(
                    "[{what}{}] where [{what}{}] was expected (sections in order from 1)",
                    s.index,
                    i + 1
                ),
            ));
        }
    }
    Ok(())
}

fn flag(kv: &syntax::KeyValue) -> Result<bool, FormatError> {
    match syntax::parse_number(&kv.value) {
        Some(1.0) => Ok(true),
        Some(0.0) => Ok(false),
        _ => match kv.value.to_ascii_lowercase().as_str() {
            "true" => Ok(true),
            "false" => Ok(false),
            _ => Err(FormatError::syntax(
                kv.value_pos,
                quote(&kv.value),
                "1 or 0",
            )),
        },
    }
}

fn variable(
    section: &VarSection,
    what: &str,
) -> Result<(String, f64, f64, Vec<NamedTerm>), FormatError> {
    let Some(name) = &section.name else {
        return Err(FormatError::invalid(
            section.pos,
            format!("[{what}{}] has no Name", section.index),
        ));
    };
    if name.value.is_empty() {
        return Err(FormatError::invalid(name.value_pos, "empty variable name"));
    }
    let Some((minimum, maximum, _)) = section.range else {
        return Err(FormatError::invalid(
            section.pos,
            format!("`{}` has no Range=[min max]", name.value),
        ));
    };
    if let Some((n, pos)) = section.num_mfs {
        if n != section.mfs.len() {
            return Err(FormatError::invalid(
                pos,
                format!(
                    "NumMFs={n}, but `{}` has {} MF lines",
                    name.value,
                    section.mfs.len()
                ),
            ));
        }
    }
    let mut terms: Vec<NamedTerm> = Vec::new();
    for mf in &section.mfs {
        if terms.iter().any(|t| t.name == mf.name) {
            return Err(FormatError::invalid(
                mf.name_pos,
                format!("`{}` has two terms called `{}`", name.value, mf.name),
            ));
        }
        terms.push(term(mf)?);
    }
    Ok((name.value.clone(), minimum, maximum, terms))
}

/// MATLAB name → (kind, MATLAB order → fuzzylite order).
const MATLAB_TERMS: &[(&str, TermKind)] = &[
    ("trimf", TermKind::Triangle),
    ("trapmf", TermKind::Trapezoid),
    ("gaussmf", TermKind::Gaussian),
    ("gauss2mf", TermKind::GaussianProduct),
    ("gbellmf", TermKind::Bell),
    ("sigmf", TermKind::Sigmoid),
    ("dsigmf", TermKind::SigmoidDifference),
    ("psigmf", TermKind::SigmoidProduct),
    ("smf", TermKind::SShape),
    ("zmf", TermKind::ZShape),
    ("pimf", TermKind::PiShape),
    ("rampmf", TermKind::Ramp),
    ("rectmf", TermKind::Rectangle),
    ("spikemf", TermKind::Spike),
    ("cosinemf", TermKind::Cosine),
    ("concavemf", TermKind::Concave),
    ("binarymf", TermKind::Binary),
    ("discretemf", TermKind::Discrete),
    ("constant", TermKind::Constant),
    ("linear", TermKind::Linear),
    ("function", TermKind::Function),
];

/// Reorder MATLAB parameters (height, if any, stays last).
fn matlab_to_fuzzylite(kind: TermKind, p: &[f64]) -> Vec<f64> {
    let mut out = p.to_vec();
    match kind {
        TermKind::Gaussian if p.len() >= 2 => out.swap(0, 1),
        TermKind::GaussianProduct if p.len() >= 4 => {
            out.swap(0, 1);
            out.swap(2, 3);
        }
        TermKind::Bell if p.len() >= 3 => {
            out[0] = p[2];
            out[1] = p[0];
            out[2] = p[1];
        }
        TermKind::Sigmoid if p.len() >= 2 => out.swap(0, 1),
        TermKind::SigmoidDifference | TermKind::SigmoidProduct if p.len() >= 4 => out.swap(0, 1),
        _ => {}
    }
    out
}

fn fuzzylite_to_matlab(kind: TermKind, p: &[f64]) -> Vec<f64> {
    let mut out = p.to_vec();
    match kind {
        TermKind::Gaussian if p.len() >= 2 => out.swap(0, 1),
        TermKind::GaussianProduct if p.len() >= 4 => {
            out.swap(0, 1);
            out.swap(2, 3);
        }
        TermKind::Bell if p.len() >= 3 => {
            out[0] = p[1];
            out[1] = p[2];
            out[2] = p[0];
        }
        TermKind::Sigmoid if p.len() >= 2 => out.swap(0, 1),
        TermKind::SigmoidDifference | TermKind::SigmoidProduct if p.len() >= 4 => out.swap(0, 1),
        _ => {}
    }
    out
}

fn term(mf: &MfDef) -> Result<NamedTerm, FormatError> {
    let bad = |message: String| {
        FormatError::invalid(mf.params_pos, format!("term `{}`: {message}", mf.name))
    };
    let (kind, matlab) = match MATLAB_TERMS
        .iter()
        .find(|(n, _)| n.eq_ignore_ascii_case(&mf.kind))
    {
        Some((_, kind)) => (*kind, true),
        None => match TermKind::ALL
            .iter()
            .find(|k| k.name().eq_ignore_ascii_case(&mf.kind))
        {
            Some(kind) => (*kind, false),
            None => {
                let mut known: Vec<String> =
                    MATLAB_TERMS.iter().map(|(n, _)| n.to_string()).collect();
                known.extend(TermKind::ALL.iter().map(|k| k.name().to_string()));
                return Err(FormatError::unknown(
                    mf.kind_pos,
                    "membership function type",
                    &mf.kind,
                    known,
                ));
            }
        },
    };
    if kind == TermKind::Function {
        let text = mf.params.trim();
        let term = Term::function(text).map_err(|e| bad(e.to_string()))?;
        return Ok(NamedTerm::new(mf.name.clone(), term));
    }
    let params = bracketed_numbers(&mf.params, mf.params_pos)?;
    let (term, height) = if kind == TermKind::Discrete {
        if params.len() % 2 != 0 || params.is_empty() {
            return Err(bad(format!(
                "discretemf takes pairs `x y`, found {} numbers",
                params.len()
            )));
        }
        let points = params.chunks(2).map(|c| (c[0], c[1])).collect();
        (Term::discrete(points).map_err(|e| bad(e.to_string()))?, 1.0)
    } else if kind == TermKind::Linear {
        (Term::linear(params).map_err(|e| bad(e.to_string()))?, 1.0)
    } else {
        let ordered = if matlab {
            matlab_to_fuzzylite(kind, &params)
        } else {
            params
        };
        Term::from_parameters(kind, &ordered).map_err(|e| bad(e.to_string()))?
    };
    Ok(NamedTerm {
        name: mf.name.clone(),
        term,
        height,
    })
}

/// A rule code → (hedges, term): `±(index + fraction)`.
fn decode(
    code: f64,
    pos: Pos,
    variable: &str,
    terms: &[NamedTerm],
) -> Result<(Vec<Hedge>, Option<String>), FormatError> {
    let magnitude = code.abs();
    let fraction = magnitude.fract();
    let index = magnitude.trunc();
    let close = |v: f64| (fraction - v).abs() < 1e-6;
    let mut hedges = Vec::new();
    if code < 0.0 {
        hedges.push(Hedge::Not);
    }
    if close(0.99) {
        hedges.push(Hedge::Any);
        return Ok((hedges, None));
    } else if close(0.01) {
        hedges.push(Hedge::Seldom);
    } else if close(0.05) {
        hedges.push(Hedge::Somewhat);
    } else if close(0.2) {
        hedges.push(Hedge::Very);
    } else if close(0.3) {
        hedges.push(Hedge::Extremely);
    } else if close(0.4) {
        hedges.extend([Hedge::Very, Hedge::Very]);
    } else if !close(0.0) && !close(1.0) {
        return Err(FormatError::syntax(
            pos,
            quote(&code.to_string()),
            "a term number, optionally with a hedge fraction (.01 seldom, .05 somewhat, .2 very, .3 extremely, .4 very very, .99 any)",
        ));
    }
    let index = if close(1.0) { index + 1.0 } else { index };
    if !(index >= 1.0 && index <= terms.len() as f64) {
        return Err(FormatError::unknown(
            pos,
            format!("term number of `{variable}` (it has {})", terms.len()),
            index.to_string(),
            terms
                .iter()
                .enumerate()
                .map(|(i, t)| format!("{}={}", i + 1, t.name))
                .collect(),
        ));
    }
    Ok((hedges, Some(terms[index as usize - 1].name.clone())))
}

fn tnorm(name: &str, pos: Pos) -> Result<Option<TNorm>, FormatError> {
    let found = match name.to_ascii_lowercase().as_str() {
        "" | "none" => return Ok(None),
        "min" => TNorm::Minimum,
        "prod" => TNorm::AlgebraicProduct,
        "bounded_difference" => TNorm::BoundedDifference,
        "drastic_product" => TNorm::DrasticProduct,
        "einstein_product" => TNorm::EinsteinProduct,
        "hamacher_product" => TNorm::HamacherProduct,
        "nilpotent_minimum" => TNorm::NilpotentMinimum,
        _ => TNorm::from_name(name).ok_or_else(|| {
            FormatError::unknown(
                pos,
                "T-norm",
                name,
                [
                    "min",
                    "prod",
                    "bounded_difference",
                    "drastic_product",
                    "einstein_product",
                    "hamacher_product",
                    "nilpotent_minimum",
                ]
                .map(String::from)
                .to_vec(),
            )
        })?,
    };
    Ok(Some(found))
}

fn snorm(name: &str, pos: Pos) -> Result<Option<SNorm>, FormatError> {
    let found = match name.to_ascii_lowercase().as_str() {
        "" | "none" => return Ok(None),
        "max" => SNorm::Maximum,
        "probor" => SNorm::AlgebraicSum,
        "bounded_sum" => SNorm::BoundedSum,
        "normalized_sum" => SNorm::NormalizedSum,
        "drastic_sum" => SNorm::DrasticSum,
        "einstein_sum" => SNorm::EinsteinSum,
        "hamacher_sum" => SNorm::HamacherSum,
        "nilpotent_maximum" => SNorm::NilpotentMaximum,
        "sum" => SNorm::UnboundedSum,
        _ => SNorm::from_name(name).ok_or_else(|| {
            FormatError::unknown(
                pos,
                "S-norm",
                name,
                [
                    "max",
                    "probor",
                    "bounded_sum",
                    "normalized_sum",
                    "drastic_sum",
                    "einstein_sum",
                    "hamacher_sum",
                    "nilpotent_maximum",
                    "sum",
                ]
                .map(String::from)
                .to_vec(),
            )
        })?,
    };
    Ok(Some(found))
}

fn defuzzifier_kind(name: &str, pos: Pos) -> Result<DefuzzifierKind, FormatError> {
    Ok(match name.to_ascii_lowercase().as_str() {
        "centroid" => DefuzzifierKind::Centroid,
        "bisector" => DefuzzifierKind::Bisector,
        "lom" => DefuzzifierKind::LargestOfMaximum,
        "mom" => DefuzzifierKind::MeanOfMaximum,
        "som" => DefuzzifierKind::SmallestOfMaximum,
        "wtaver" => DefuzzifierKind::WeightedAverage,
        "wtsum" => DefuzzifierKind::WeightedSum,
        _ => DefuzzifierKind::from_name(name).ok_or_else(|| {
            FormatError::unknown(
                pos,
                "defuzzification method",
                name,
                [
                    "centroid", "bisector", "lom", "mom", "som", "wtaver", "wtsum",
                ]
                .map(String::from)
                .to_vec(),
            )
        })?,
    })
}

// ---------------------------------------------------------------- writing

fn number(v: f64) -> String {
    crate::fcl::writer::number(v)
}

fn tnorm_name(t: Option<TNorm>) -> &'static str {
    match t {
        None | Some(TNorm::Minimum) => "min",
        Some(TNorm::AlgebraicProduct) => "prod",
        Some(TNorm::BoundedDifference) => "bounded_difference",
        Some(TNorm::DrasticProduct) => "drastic_product",
        Some(TNorm::EinsteinProduct) => "einstein_product",
        Some(TNorm::HamacherProduct) => "hamacher_product",
        Some(TNorm::NilpotentMinimum) => "nilpotent_minimum",
    }
}

fn snorm_name(s: Option<SNorm>) -> &'static str {
    match s {
        None | Some(SNorm::Maximum) => "max",
        Some(SNorm::AlgebraicSum) => "probor",
        Some(SNorm::BoundedSum) => "bounded_sum",
        Some(SNorm::NormalizedSum) => "normalized_sum",
        Some(SNorm::DrasticSum) => "drastic_sum",
        Some(SNorm::EinsteinSum) => "einstein_sum",
        Some(SNorm::HamacherSum) => "hamacher_sum",
        Some(SNorm::NilpotentMaximum) => "nilpotent_maximum",
        Some(SNorm::UnboundedSum) => "sum",
    }
}

fn defuzz_name(kind: DefuzzifierKind) -> Result<&'static str, WriteError> {
    Ok(match kind {
        DefuzzifierKind::Centroid => "centroid",
        DefuzzifierKind::Bisector => "bisector",
        DefuzzifierKind::LargestOfMaximum => "lom",
        DefuzzifierKind::MeanOfMaximum => "mom",
        DefuzzifierKind::SmallestOfMaximum => "som",
        DefuzzifierKind::WeightedAverage => "wtaver",
        DefuzzifierKind::WeightedSum => "wtsum",
        other => {
            return Err(WriteError::new(format!(
                "FIS has no defuzzifier {}",
                other.name()
            )))
        }
    })
}

/// One value shared by every item, or an error naming the conflict.
fn shared<T: PartialEq + Copy>(
    values: impl Iterator<Item = T>,
    what: &str,
) -> Result<Option<T>, WriteError> {
    let mut first = None;
    for v in values {
        match first {
            None => first = Some(v),
            Some(f) if f == v => {}
            Some(_) => {
                return Err(WriteError::new(format!(
                    "FIS holds one {what} for the whole engine; this engine uses several"
                )))
            }
        }
    }
    Ok(first)
}

/// Write `engine` as a `.fis` text, or say what FIS cannot express.
pub fn write(engine: &Engine) -> Result<String, WriteError> {
    write_with(engine, true).map(|(text, _)| text)
}

/// Writes what MATLAB and fuzzylite read, leaving out this crate's
/// `Resolution` key, and returns with the text one note per feature a
/// reader loses: fuzzylite's term kinds and keys that MATLAB does not know,
/// hedge codes, and how each reader integrates the centroid.
pub fn write_for_peers(engine: &Engine) -> Result<(String, Vec<String>), WriteError> {
    write_with(engine, false)
}

/// Term kinds MATLAB's Fuzzy Logic Toolbox reads (the rest of
/// [`MATLAB_TERMS`] are fuzzylite's additions).
const MATLAB_ONLY: &[TermKind] = &[
    TermKind::Triangle,
    TermKind::Trapezoid,
    TermKind::Gaussian,
    TermKind::GaussianProduct,
    TermKind::Bell,
    TermKind::Sigmoid,
    TermKind::SigmoidDifference,
    TermKind::SigmoidProduct,
    TermKind::SShape,
    TermKind::ZShape,
    TermKind::PiShape,
    TermKind::Constant,
    TermKind::Linear,
];

/// What a peer reader of the FIS written for `engine` loses.
fn peer_notes(engine: &Engine) -> Vec<String> {
    let mut notes = Vec::new();
    let vars = engine
        .inputs()
        .iter()
        .map(|v| (&v.name, &v.terms))
        .chain(engine.outputs().iter().map(|v| (&v.name, &v.terms)));
    // One note per term kind, naming its first few terms.
    let mut by_kind: Vec<(&str, Vec<String>)> = Vec::new();
    for (name, terms) in vars {
        for t in terms
            .iter()
            .filter(|t| !MATLAB_ONLY.contains(&t.term.kind()))
        {
            let kind = t.term.kind();
            let fis = MATLAB_TERMS
                .iter()
                .find(|(_, k)| *k == kind)
                .map_or(kind.name(), |(n, _)| n);
            let who = format!("{name}.{}", t.name);
            match by_kind.iter_mut().find(|(k, _)| *k == fis) {
                Some((_, list)) => list.push(who),
                None => by_kind.push((fis, vec![who])),
            }
        }
    }
    for (fis, terms) in by_kind {
        let shown: Vec<&str> = terms.iter().take(4).map(String::as_str).collect();
        let more = if terms.len() > shown.len() {
            format!(", … ({} terms)", terms.len())
        } else {
            String::new()
        };
        notes.push(format!(
            "`{fis}` is a fuzzylite extension that MATLAB cannot read: {}{more}",
            shown.join(", ")
        ));
    }
    let keys = engine.inputs().iter().any(|v| !v.enabled || v.lock_range)
        || engine
            .outputs()
            .iter()
            .any(|v| !v.enabled || v.lock_range || v.lock_previous || !v.default_value.is_nan());
    if keys {
        notes.push(
            "`Enabled`, `Default`, `LockPrevious` and `LockRange` are fuzzylite keys that MATLAB does not know (MATLAB returns the middle of the range when no rule fires)".into(),
        );
    }
    for o in engine.outputs() {
        match o.defuzzifier.and_then(|d| d.resolution()) {
            Some(Resolution::Exact) => notes.push(format!(
                "output `{}`: exact integration is a fuzzynav extension; MATLAB samples the centroid at 101 points, fuzzylite at 1000",
                o.name
            )),
            Some(Resolution::Samples(n)) => notes.push(format!(
                "output `{}`: the resolution of {n} samples is a fuzzynav key, not written; MATLAB samples 101 points, fuzzylite 1000",
                o.name
            )),
            None => {}
        }
    }
    let hedged = engine.rule_blocks().iter().flat_map(|b| &b.rules).any(|r| {
        let mut props = Vec::new();
        let _ = flatten(&r.antecedent, &mut props, None);
        props.iter().any(|(_, p)| !p.hedges.is_empty())
            || r.conclusions.iter().any(|c| !c.hedges.is_empty())
    });
    if hedged {
        notes.push("hedges are written as fuzzylite's fractional rule codes, which MATLAB reads as plain terms".into());
    }
    notes
}

fn write_with(engine: &Engine, extensions: bool) -> Result<(String, Vec<String>), WriteError> {
    let mut notes = if extensions {
        Vec::new()
    } else {
        peer_notes(engine)
    };
    let blocks: Vec<&RuleBlock> = engine.rule_blocks().iter().filter(|b| b.enabled).collect();
    for b in &blocks {
        if b.activation != Default::default() {
            return Err(WriteError::new(format!(
                "rule block `{}`: FIS has no activation method {}",
                b.name,
                b.activation.kind().name()
            )));
        }
    }
    let conjunction = shared(blocks.iter().map(|b| b.conjunction), "AndMethod")?.flatten();
    let disjunction = shared(blocks.iter().map(|b| b.disjunction), "OrMethod")?.flatten();
    let implication = shared(blocks.iter().map(|b| b.implication), "ImpMethod")?.flatten();
    for o in engine.outputs() {
        let weighted = o.defuzzifier.is_some_and(|d| d.resolution().is_none());
        if weighted && !matches!(o.aggregation, None | Some(SNorm::UnboundedSum)) {
            return Err(WriteError::new(format!(
                "output `{}`: FIS (MATLAB) Sugeno outputs count every rule on its own; this one aggregates repeated terms with {}",
                o.name,
                o.aggregation.map_or("none", |a| a.name())
            )));
        }
    }
    let aggregation = shared(
        engine
            .outputs()
            .iter()
            .filter(|o| o.defuzzifier.is_some_and(|d| d.resolution().is_some()))
            .map(|o| o.aggregation),
        "AggMethod",
    )?
    .flatten();
    let defuzz = shared(
        engine
            .outputs()
            .iter()
            .map(|o| o.defuzzifier.map(|d| d.kind())),
        "DefuzzMethod",
    )?
    .flatten();
    let sugeno = matches!(
        defuzz,
        Some(DefuzzifierKind::WeightedAverage | DefuzzifierKind::WeightedSum)
    );
    let rules: Vec<&Rule> = blocks
        .iter()
        .flat_map(|b| b.rules.iter())
        .filter(|r| r.enabled)
        .collect();
    let splittable =
        !sugeno && disjunction == Some(SNorm::Maximum) && aggregation == Some(SNorm::Maximum);
    let mut lines = Vec::new();
    for (index, rule) in rules.iter().enumerate() {
        let (mut split, was_split) = rule_lines(engine, rule, splittable).map_err(|why| {
            WriteError::new(format!(
                "rule {} (`{rule}`) cannot be written in FIS: {why}",
                index + 1
            ))
        })?;
        if was_split {
            notes.push(format!(
                "rule {} (`{rule}`) is written as {} FIS rules, one per `or` term (the same outputs: `or` and the aggregation are both the maximum)",
                index + 1,
                split.len()
            ));
        }
        lines.append(&mut split);
    }

    let mut out = String::new();
    let _ = writeln!(
        out,
        "% Written by fuzzynav {}.\n",
        env!("CARGO_PKG_VERSION")
    );
    out.push_str("[System]\n");
    let _ = writeln!(out, "Name='{}'", fis_text(engine.name(), "engine name")?);
    let _ = writeln!(out, "Type='{}'", if sugeno { "sugeno" } else { "mamdani" });
    out.push_str("Version=2.0\n");
    let _ = writeln!(out, "NumInputs={}", engine.inputs().len());
    let _ = writeln!(out, "NumOutputs={}", engine.outputs().len());
    let _ = writeln!(out, "NumRules={}", lines.len());
    let _ = writeln!(out, "AndMethod='{}'", tnorm_name(conjunction));
    let _ = writeln!(out, "OrMethod='{}'", snorm_name(disjunction));
    let _ = writeln!(out, "ImpMethod='{}'", tnorm_name(implication));
    // For Sugeno outputs `sum` is exact in both MATLAB and fuzzylite.
    let _ = writeln!(
        out,
        "AggMethod='{}'",
        if sugeno {
            "sum"
        } else {
            snorm_name(aggregation)
        }
    );
    let _ = writeln!(
        out,
        "DefuzzMethod='{}'",
        match defuzz {
            Some(k) => defuzz_name(k)?,
            None => "centroid",
        }
    );

    for (i, v) in engine.inputs().iter().enumerate() {
        let _ = writeln!(out, "\n[Input{}]", i + 1);
        write_variable(&mut out, &v.name, v.minimum, v.maximum, &v.terms)?;
        if !v.enabled {
            out.push_str("Enabled=0\n");
        }
        if v.lock_range {
            out.push_str("LockRange=1\n");
        }
    }
    for (i, v) in engine.outputs().iter().enumerate() {
        let _ = writeln!(out, "\n[Output{}]", i + 1);
        write_variable(&mut out, &v.name, v.minimum, v.maximum, &v.terms)?;
        if !v.enabled {
            out.push_str("Enabled=0\n");
        }
        if !v.default_value.is_nan() {
            let _ = writeln!(out, "Default={}", number(v.default_value));
        }
        if v.lock_previous {
            out.push_str("LockPrevious=1\n");
        }
        if v.lock_range {
            out.push_str("LockRange=1\n");
        }
        if let Some(Resolution::Samples(n)) = v.defuzzifier.and_then(|d| d.resolution()) {
            if extensions {
                let _ = writeln!(out, "Resolution={n}");
            }
        }
    }

    out.push_str("\n[Rules]\n");
    for line in &lines {
        out.push_str(line);
        out.push('\n');
    }
    Ok((out, notes))
}

/// The FIS lines of one rule. A pure disjunction that names a variable
/// twice (`if A is NB or A is NM`), which a FIS line cannot hold, is split
/// into one rule per proposition when that changes no output: `or` and the
/// aggregation are both the maximum, so max(a, b) clipped is the union of
/// a and b clipped (for every monotone implication and a weight ≥ 0).
fn rule_lines(
    engine: &Engine,
    rule: &Rule,
    splittable: bool,
) -> Result<(Vec<String>, bool), String> {
    let whole = match rule_line(engine, rule) {
        Ok(line) => return Ok((vec![line], false)),
        Err(why) => why,
    };
    let mut props = Vec::new();
    let connective = flatten(&rule.antecedent, &mut props, None);
    if !(splittable && connective == Ok(Some(false)) && rule.weight >= 0.0) {
        return Err(whole);
    }
    let mut lines = Vec::new();
    for (negated, p) in props {
        let leaf = Expression::Proposition(p.clone());
        let part = Rule {
            antecedent: if negated {
                Expression::Not(Box::new(leaf))
            } else {
                leaf
            },
            ..rule.clone()
        };
        lines.push(rule_line(engine, &part)?);
    }
    Ok((lines, true))
}

fn fis_text<'a>(text: &'a str, what: &str) -> Result<&'a str, WriteError> {
    if text.contains(['\'', '\n', '#', '%']) || text.contains("//") {
        Err(WriteError::new(format!(
            "{what} `{text}` holds a character FIS cannot quote"
        )))
    } else {
        Ok(text)
    }
}

fn write_variable(
    out: &mut String,
    name: &str,
    minimum: f64,
    maximum: f64,
    terms: &[NamedTerm],
) -> Result<(), WriteError> {
    let _ = writeln!(out, "Name='{}'", fis_text(name, "variable name")?);
    let _ = writeln!(out, "Range=[{} {}]", number(minimum), number(maximum));
    let _ = writeln!(out, "NumMFs={}", terms.len());
    for (i, t) in terms.iter().enumerate() {
        let kind = t.term.kind();
        let type_name = MATLAB_TERMS
            .iter()
            .find(|(_, k)| *k == kind)
            .map(|(n, _)| *n)
            .unwrap_or(kind.name());
        let params = match &t.term {
            Term::Function(formula) => {
                if formula.text().contains([']', '\'']) {
                    return Err(WriteError::new(format!(
                        "term `{}`: formula holds `]` or `'`",
                        t.name
                    )));
                }
                formula.text().to_string()
            }
            term => {
                let mut p = fuzzylite_to_matlab(kind, &term.parameters());
                if t.height != 1.0 {
                    if matches!(
                        kind,
                        TermKind::Discrete | TermKind::Linear | TermKind::Constant
                    ) {
                        return Err(WriteError::new(format!(
                            "term `{}`: FIS cannot hold a {} with a height",
                            t.name,
                            kind.name()
                        )));
                    }
                    p.push(t.height);
                }
                p.into_iter().map(number).collect::<Vec<_>>().join(" ")
            }
        };
        let _ = writeln!(
            out,
            "MF{}='{}':'{}',[{}]",
            i + 1,
            fis_text(&t.name, "term name")?,
            type_name,
            params
        );
    }
    Ok(())
}

/// The code of `[hedges] term` of variable `terms`.
fn encode(hedges: &[Hedge], term: Option<&str>, terms: &[NamedTerm]) -> Result<f64, String> {
    let (negated, rest) = match hedges.split_first() {
        Some((Hedge::Not, rest)) => (true, rest),
        _ => (false, hedges),
    };
    let (fraction, any) = match rest {
        [] => (0.0, false),
        [Hedge::Seldom] => (0.01, false),
        [Hedge::Somewhat] => (0.05, false),
        [Hedge::Very] => (0.2, false),
        [Hedge::Extremely] => (0.3, false),
        [Hedge::Very, Hedge::Very] => (0.4, false),
        [Hedge::Any] => (0.99, true),
        other => {
            let names: Vec<&str> = other.iter().map(|h| h.name()).collect();
            return Err(format!("no FIS code for the hedges `{}`", names.join(" ")));
        }
    };
    let index = match (term, any) {
        (_, true) => 0.0,
        (Some(name), false) => {
            (terms
                .iter()
                .position(|t| t.name == name)
                .ok_or_else(|| format!("unknown term `{name}`"))?
                + 1) as f64
        }
        (None, false) => return Err("a proposition without a term".to_string()),
    };
    let code = index + fraction;
    Ok(if negated { -code } else { code })
}

fn rule_line(engine: &Engine, rule: &Rule) -> Result<String, String> {
    let mut props = Vec::new();
    let connective = flatten(&rule.antecedent, &mut props, None)?;
    let mut input_codes = vec![0.0; engine.inputs().len()];
    for (negated, p) in props {
        let Some(index) = engine.input_index(&p.variable) else {
            return Err(format!(
                "`{}` is not an input (FIS conditions are over inputs only)",
                p.variable
            ));
        };
        if input_codes[index] != 0.0 {
            return Err(format!("`{}` appears twice in the condition", p.variable));
        }
        let mut hedges = p.hedges.clone();
        if negated {
            hedges.insert(0, Hedge::Not);
        }
        input_codes[index] = encode(&hedges, p.term.as_deref(), &engine.inputs()[index].terms)?;
    }
    let mut output_codes = vec![0.0; engine.outputs().len()];
    for c in &rule.conclusions {
        let index = engine
            .output_index(&c.variable)
            .ok_or_else(|| format!("`{}` is not an output", c.variable))?;
        if output_codes[index] != 0.0 {
            return Err(format!("`{}` is concluded twice", c.variable));
        }
        output_codes[index] = encode(&c.hedges, Some(&c.term), &engine.outputs()[index].terms)?;
    }
    let join = |codes: &[f64]| {
        codes
            .iter()
            .map(|c| number(*c))
            .collect::<Vec<_>>()
            .join(" ")
    };
    Ok(format!(
        "{}, {} ({}) : {}",
        join(&input_codes),
        join(&output_codes),
        number(rule.weight),
        if connective == Some(false) { 2 } else { 1 }
    ))
}

/// Collect the propositions of a flat `and` or `or` chain; returns the connective.
fn flatten<'a>(
    e: &'a Expression,
    out: &mut Vec<(bool, &'a Proposition)>,
    connective: Option<bool>,
) -> Result<Option<bool>, String> {
    match e {
        Expression::Proposition(p) => {
            out.push((false, p));
            Ok(connective)
        }
        Expression::Not(inner) => match &**inner {
            Expression::Proposition(p) => {
                out.push((true, p));
                Ok(connective)
            }
            _ => Err("`not` over a compound condition".to_string()),
        },
        Expression::And(a, b) | Expression::Or(a, b) => {
            let and = matches!(e, Expression::And(..));
            if connective.is_some_and(|c| c != and) {
                return Err("it mixes `and` and `or`".to_string());
            }
            let c = flatten(a, out, Some(and))?;
            flatten(b, out, c)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FIS: &str = "[System]
Name='t'
Type='mamdani'
NumInputs=2
NumOutputs=1
NumRules=3
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='a'
Range=[0 10]
NumMFs=2
MF1='lo':'trimf',[0 0 10]
MF2='hi':'gaussmf',[2 10]

[Input2]
Name='b'
Range=[0 1]
NumMFs=1
MF1='mid':'gbellmf',[0.2 2 0.5]

[Output1]
Name='y'
Range=[0 1]
NumMFs=2
MF1='small':'trimf',[0 0 1]
MF2='big':'trimf',[0 1 1]

[Rules]
1 1, 1 (1) : 1
-2.2 0, 2 (0.5) : 1
2.3 -1.05, 2 (1) : 2
";

    #[test]
    fn matlab_orders_and_hedge_codes() {
        let engine = parse(FIS).unwrap();
        assert_eq!(
            engine.inputs()[1].terms[0].term,
            Term::Bell {
                center: 0.5,
                width: 0.2,
                slope: 2.0
            }
        );
        assert_eq!(
            engine.inputs()[0].terms[1].term,
            Term::Gaussian {
                mean: 10.0,
                sd: 2.0
            }
        );
        let rules: Vec<String> = engine.rule_blocks()[0]
            .rules
            .iter()
            .map(|r| r.to_string())
            .collect();
        assert_eq!(rules[1], "if a is not very hi then y is big with 0.5");
        assert_eq!(
            rules[2],
            "if a is extremely hi or b is not somewhat mid then y is big"
        );
    }

    #[test]
    fn writes_what_it_reads() {
        let engine = parse(FIS).unwrap();
        let text = write(&engine).unwrap();
        // Debug text: NaN defaults make `==` false on equal engines.
        assert_eq!(
            format!("{:?}", parse(&text).unwrap()),
            format!("{engine:?}"),
            "{text}"
        );
    }

    #[test]
    fn errors_name_the_place() {
        let err = parse(&FIS.replace("NumMFs=1", "NumMFs=2")).unwrap_err();
        assert!(err.to_string().contains("NumMFs=2, but `b` has 1"), "{err}");
        let err = parse(&FIS.replace("-2.2 0, 2", "-3.2 0, 2")).unwrap_err();
        assert_eq!(err.pos().line, 35);
        assert!(err.to_string().contains("term number of `a`"), "{err}");
        let err = parse(&FIS.replace("'gbellmf'", "'gbelmf'")).unwrap_err();
        assert!(
            err.to_string()
                .contains("unknown membership function type `gbelmf`"),
            "{err}"
        );
        assert_eq!(err.pos().line, 24);
        let err = parse(&FIS.replace("1 1, 1 (1) : 1", "1 1 1, 1 (1) : 1")).unwrap_err();
        assert!(err.to_string().contains("3 input codes"), "{err}");
        let err = parse(&FIS.replace("AndMethod", "AndMetod")).unwrap_err();
        assert!(err.to_string().contains("[System] key `AndMetod`"), "{err}");
    }

    #[test]
    fn refuses_rules_fis_cannot_hold() {
        let mut engine = parse(FIS).unwrap();
        let rule = Rule::parse("if a is lo and (b is mid or a is hi) then y is small").unwrap();
        engine.rule_blocks_mut()[0].rules.push(rule);
        let err = write(&engine).unwrap_err();
        assert!(err.to_string().contains("mixes `and` and `or`"), "{err}");
    }
}
