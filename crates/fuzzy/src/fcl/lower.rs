//! FCL syntax tree → [`Engine`]: names resolved (with positions), dialect
//! term shapes translated, IEC defaults filled in.

use super::ast::*;
use super::terms::{clipped_dsigm_formula, resolve, Resolved};
use crate::activation::{Activation, Comparison};
use crate::defuzz::{Defuzzifier, Resolution, WeightedKind};
use crate::engine::{Engine, RuleBlock as ModelBlock};
use crate::hedge::Hedge;
use crate::norm::{SNorm, TNorm};
use crate::registry::{ActivationKind, DefuzzifierKind, TermKind};
use crate::rule::{Conclusion, Expression, Proposition, Rule};
use crate::syntax::{FormatError, Pos};
use crate::term::Term;
use crate::variable::{InputVariable, NamedTerm, OutputVariable};

/// Build the engine a function block describes.
pub(crate) fn lower(block: &FunctionBlock) -> Result<Engine, FormatError> {
    let name = block
        .name
        .as_ref()
        .map(|n| n.name.clone())
        .unwrap_or_default();
    let mut inputs: Vec<(InputVariable, Pos)> = Vec::new();
    let mut outputs: Vec<(OutputVariable, Pos)> = Vec::new();
    let mut seen: Vec<&Ident> = Vec::new();
    for decl in block.inputs.iter().chain(&block.outputs) {
        if let Some(first) = seen.iter().find(|s| s.name == decl.name.name) {
            return Err(FormatError::invalid(
                decl.name.pos,
                format!(
                    "variable `{}` is declared twice (first at {})",
                    decl.name.name, first.pos
                ),
            ));
        }
        seen.push(&decl.name);
    }
    for decl in &block.inputs {
        let mut v = InputVariable::new(decl.name.name.clone(), f64::NAN, f64::NAN);
        if let Some(r) = decl.range {
            (v.minimum, v.maximum) = (r.min, r.max);
        }
        inputs.push((v, decl.name.pos));
    }
    for decl in &block.outputs {
        let mut v = OutputVariable::new(decl.name.name.clone(), f64::NAN, f64::NAN);
        if let Some(r) = decl.range {
            (v.minimum, v.maximum) = (r.min, r.max);
        }
        outputs.push((v, decl.name.pos));
    }
    let input_names: Vec<String> = inputs.iter().map(|(v, _)| v.name.clone()).collect();
    let output_names: Vec<String> = outputs.iter().map(|(v, _)| v.name.clone()).collect();

    let mut fuzzified: Vec<&Ident> = Vec::new();
    for fz in &block.fuzzify {
        let Some(index) = input_names.iter().position(|n| *n == fz.var.name) else {
            let kind = if output_names.contains(&fz.var.name) {
                "input variable (it is an output: use DEFUZZIFY)"
            } else {
                "input variable"
            };
            return Err(FormatError::unknown(
                fz.var.pos,
                kind,
                &fz.var.name,
                input_names.clone(),
            ));
        };
        if let Some(first) = fuzzified.iter().find(|f| f.name == fz.var.name) {
            return Err(FormatError::invalid(
                fz.var.pos,
                format!(
                    "`{}` is fuzzified twice (first at {})",
                    fz.var.name, first.pos
                ),
            ));
        }
        fuzzified.push(&fz.var);
        let v = &mut inputs[index].0;
        v.terms = lower_terms(&fz.terms, &fz.var.name, false)?;
        if let Some(r) = fz.range {
            (v.minimum, v.maximum) = (r.min, r.max);
        }
        if let Some(e) = fz.enabled {
            v.enabled = e;
        }
        if let Some(l) = fz.lock_range {
            v.lock_range = l;
        }
    }

    let mut defuzzified: Vec<&Ident> = Vec::new();
    // Outputs' ACCU, and whether DEFUZZIFY set one, for rule-block ACCU defaults.
    let mut accu_set = vec![false; outputs.len()];
    for dz in &block.defuzzify {
        let Some(index) = output_names.iter().position(|n| *n == dz.var.name) else {
            let kind = if input_names.contains(&dz.var.name) {
                "output variable (it is an input: use FUZZIFY)"
            } else {
                "output variable"
            };
            return Err(FormatError::unknown(
                dz.var.pos,
                kind,
                &dz.var.name,
                output_names.clone(),
            ));
        };
        if let Some(first) = defuzzified.iter().find(|f| f.name == dz.var.name) {
            return Err(FormatError::invalid(
                dz.var.pos,
                format!(
                    "`{}` is defuzzified twice (first at {})",
                    dz.var.name, first.pos
                ),
            ));
        }
        defuzzified.push(&dz.var);
        let v = &mut outputs[index].0;
        v.terms = lower_terms(&dz.terms, &dz.var.name, true)?;
        if let Some(r) = dz.range {
            (v.minimum, v.maximum) = (r.min, r.max);
        }
        let weighted_terms = !v.terms.is_empty()
            && v.terms.iter().all(|t| {
                matches!(
                    t.term.kind(),
                    TermKind::Constant | TermKind::Linear | TermKind::Function
                )
            });
        v.defuzzifier = match &dz.method {
            Some(method) => defuzzifier(method, dz.resolution)?,
            None if weighted_terms => Some(Defuzzifier::WeightedAverage(WeightedKind::Automatic)),
            None => Some(Defuzzifier::Centroid(Resolution::Exact)),
        };
        let integral = v.defuzzifier.is_some_and(|d| d.resolution().is_some());
        v.aggregation = match &dz.accu {
            Some(accu) => {
                accu_set[index] = true;
                snorm(accu, "accumulation")?
            }
            None if integral => Some(SNorm::Maximum),
            None => None,
        };
        if let Some((value, nc)) = dz.default {
            v.default_value = value;
            if nc {
                v.lock_previous = true;
            }
        }
        if let Some(p) = dz.lock_previous {
            v.lock_previous = v.lock_previous || p;
        }
        if let Some(r) = dz.lock_range {
            v.lock_range = r;
        }
        if let Some(e) = dz.enabled {
            v.enabled = e;
        }
    }

    // Ranges left open: from the terms (jFuzzyLogic computes its universe so).
    for (v, pos) in &mut inputs {
        if v.minimum.is_nan() || v.maximum.is_nan() {
            (v.minimum, v.maximum) = inferred_range(&v.terms, &v.name, *pos)?;
        }
    }
    for (v, pos) in &mut outputs {
        if v.minimum.is_nan() || v.maximum.is_nan() {
            (v.minimum, v.maximum) = inferred_range(&v.terms, &v.name, *pos)?;
        }
    }

    let any_integral = outputs
        .iter()
        .any(|(v, _)| v.defuzzifier.is_some_and(|d| d.resolution().is_some()));
    let mut blocks = Vec::new();
    for rb in &block.rule_blocks {
        let rules = rb
            .rules
            .iter()
            .map(|r| lower_rule(r, &inputs, &outputs))
            .collect::<Result<Vec<_>, _>>()?;
        let uses_and = rb.rules.iter().any(|r| uses(&r.condition, true));
        let uses_or = rb.rules.iter().any(|r| uses(&r.condition, false));
        let and_given = rb.and.as_ref().map(tnorm).transpose()?;
        let or_given = rb.or.as_ref().map(|i| snorm(i, "OR")).transpose()?;
        // IEC: AND and OR are De Morgan duals when only one is given; an
        // operator no rule uses stays unset.
        let conjunction = match (and_given, or_given) {
            (Some(a), _) => a,
            _ if !uses_and => None,
            (None, Some(Some(o))) => Some(dual_of_snorm(o)),
            _ => Some(TNorm::Minimum),
        };
        let disjunction = match (or_given, and_given) {
            (Some(o), _) => o,
            _ if !uses_or => None,
            (None, Some(Some(a))) => Some(dual_of_tnorm(a)),
            _ => Some(SNorm::Maximum),
        };
        let implication = match &rb.act {
            Some(act) => tnorm(act)?,
            None if any_integral => Some(TNorm::Minimum),
            None => None,
        };
        if let Some(accu) = &rb.accu {
            // jFuzzyLogic/IEC put ACCU in the rule block: it applies to the
            // outputs whose DEFUZZIFY block did not set one.
            let aggregation = snorm(accu, "accumulation")?;
            for (index, (v, _)) in outputs.iter_mut().enumerate() {
                let concluded = rb
                    .rules
                    .iter()
                    .any(|r| r.conclusions.iter().any(|c| c.var.name == v.name));
                if concluded && !accu_set[index] {
                    v.aggregation = aggregation;
                }
            }
        }
        let activation = match &rb.activation {
            Some((name, comparison, params)) => activation(name, comparison.as_deref(), params)?,
            None => Activation::General,
        };
        blocks.push(ModelBlock {
            name: rb.name.as_ref().map(|n| n.name.clone()).unwrap_or_default(),
            description: String::new(),
            enabled: rb.enabled.unwrap_or(true),
            conjunction,
            disjunction,
            implication,
            activation,
            rules,
        });
    }

    let mut engine = Engine::new(name);
    for (v, _) in inputs {
        engine = engine.with_input(v);
    }
    for (v, _) in outputs {
        engine = engine.with_output(v);
    }
    for b in blocks {
        engine = engine.with_rule_block(b);
    }
    engine
        .validate()
        .map_err(|e| FormatError::invalid(block.pos, e.to_string()))?;
    Ok(engine)
}

fn uses(cond: &Cond, and: bool) -> bool {
    match cond {
        Cond::Prop(_) => false,
        Cond::Not(c) => uses(c, and),
        Cond::And(a, b) => and || uses(a, and) || uses(b, and),
        Cond::Or(a, b) => !and || uses(a, and) || uses(b, and),
    }
}

fn lower_terms(
    terms: &[TermDef],
    variable: &str,
    output: bool,
) -> Result<Vec<NamedTerm>, FormatError> {
    let mut out: Vec<NamedTerm> = Vec::new();
    for (i, t) in terms.iter().enumerate() {
        if let Some(first) = terms[..i].iter().find(|o| o.name.name == t.name.name) {
            return Err(FormatError::invalid(
                t.name.pos,
                format!(
                    "variable `{variable}` has two terms called `{}` (first at {})",
                    t.name.name, first.name.pos
                ),
            ));
        }
        let bad = |message: String| {
            FormatError::invalid(t.pos, format!("term `{}`: {message}", t.name.name))
        };
        let (term, height) = match &t.shape {
            Shape::Number(value) => {
                // jFuzzyLogic singletons on inputs; Takagi-Sugeno constants on outputs.
                let term = if output {
                    Term::constant(*value)
                } else {
                    Term::singleton(*value)
                };
                (term.map_err(|e| bad(e.to_string()))?, 1.0)
            }
            Shape::Points(points) => (
                Term::discrete(points.clone()).map_err(|e| bad(e.to_string()))?,
                1.0,
            ),
            Shape::Singletons(points) => {
                let [(x, w)] = points[..] else {
                    return Err(bad(
                        "SINGLETONS with several points is not supported: define one term per singleton".to_string(),
                    ));
                };
                (Term::singleton(x).map_err(|e| bad(e.to_string()))?, w)
            }
            Shape::Function(text) => (Term::function(text).map_err(|e| bad(e.to_string()))?, 1.0),
            Shape::Class { class, params } => match resolve(&class.name, params) {
                Ok(Resolved::Kind(TermKind::Function, _)) => {
                    return Err(bad("a Function term needs a formula".to_string()))
                }
                Ok(Resolved::Kind(kind, params)) => {
                    Term::from_parameters(kind, &params).map_err(|e| bad(e.to_string()))?
                }
                Ok(Resolved::ClippedSigmoidDifference { a1, c1, a2, c2 }) => (
                    Term::function(&clipped_dsigm_formula(a1, c1, a2, c2))
                        .map_err(|e| bad(e.to_string()))?,
                    1.0,
                ),
                Err(message) => return Err(FormatError::invalid(class.pos, message)),
            },
        };
        out.push(NamedTerm {
            name: t.name.name.clone(),
            term,
            height,
        });
    }
    Ok(out)
}

/// The range jFuzzyLogic would compute from a variable's terms.
pub(crate) fn inferred_range(
    terms: &[NamedTerm],
    variable: &str,
    pos: Pos,
) -> Result<(f64, f64), FormatError> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for t in terms {
        if let Some((a, b)) = support(&t.term) {
            lo = lo.min(a);
            hi = hi.max(b);
        }
    }
    if lo.is_finite() && hi.is_finite() && lo <= hi {
        Ok((lo, hi))
    } else {
        Err(FormatError::invalid(
            pos,
            format!("variable `{variable}` has no RANGE and its terms do not bound one: add `RANGE := (min .. max);`"),
        ))
    }
}

/// Where a term is (practically) non-zero.
pub(crate) fn support(term: &Term) -> Option<(f64, f64)> {
    let p = term.parameters();
    let finite = |values: &[f64]| -> Option<(f64, f64)> {
        let v: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        let lo = v.iter().copied().reduce(f64::min)?;
        let hi = v.iter().copied().reduce(f64::max)?;
        Some((lo, hi))
    };
    match term {
        Term::Gaussian { mean, sd } => Some((mean - 4.0 * sd.abs(), mean + 4.0 * sd.abs())),
        Term::GaussianProduct {
            mean_a,
            sd_a,
            mean_b,
            sd_b,
        } => Some((
            (mean_a - 4.0 * sd_a.abs()).min(mean_b - 4.0 * sd_b.abs()),
            (mean_a + 4.0 * sd_a.abs()).max(mean_b + 4.0 * sd_b.abs()),
        )),
        Term::Bell { center, width, .. } => {
            Some((center - 4.0 * width.abs(), center + 4.0 * width.abs()))
        }
        Term::Sigmoid { inflection, slope } if *slope != 0.0 => Some((
            inflection - 9.0 / slope.abs(),
            inflection + 9.0 / slope.abs(),
        )),
        Term::Cosine { center, width } => Some((center - width / 2.0, center + width / 2.0)),
        Term::Discrete { points } => finite(&points.iter().map(|p| p.0).collect::<Vec<_>>()),
        Term::Linear { .. } | Term::Function(_) => None,
        _ => finite(&p),
    }
}

fn lower_rule(
    rule: &RuleDef,
    inputs: &[(InputVariable, Pos)],
    outputs: &[(OutputVariable, Pos)],
) -> Result<Rule, FormatError> {
    let antecedent = lower_cond(&rule.condition, inputs, outputs)?;
    let mut conclusions = Vec::new();
    for prop in &rule.conclusions {
        let Some((v, _)) = outputs.iter().find(|(v, _)| v.name == prop.var.name) else {
            let names = outputs.iter().map(|(v, _)| v.name.clone()).collect();
            return Err(FormatError::unknown(
                prop.var.pos,
                "output variable",
                &prop.var.name,
                names,
            ));
        };
        let hedges = hedges(&prop.hedges)?;
        let Some(term) = &prop.term else {
            return Err(FormatError::invalid(
                prop.var.pos,
                "a conclusion needs a term (`any` is only for conditions)",
            ));
        };
        check_term(term, &v.name, &v.terms)?;
        conclusions.push(Conclusion {
            variable: v.name.clone(),
            hedges,
            term: term.name.clone(),
            at: 0,
        });
    }
    let weight = match rule.weight {
        Some((w, pos)) => {
            if !(0.0..=1.0).contains(&w) {
                return Err(FormatError::invalid(
                    pos,
                    format!("rule weight {w} is outside [0, 1]"),
                ));
            }
            w
        }
        None => 1.0,
    };
    let mut lowered = Rule {
        antecedent,
        conclusions,
        weight,
        enabled: true,
        source: String::new(),
    };
    lowered.source = lowered.to_string();
    Ok(lowered)
}

fn lower_cond(
    cond: &Cond,
    inputs: &[(InputVariable, Pos)],
    outputs: &[(OutputVariable, Pos)],
) -> Result<Expression, FormatError> {
    Ok(match cond {
        Cond::Not(c) => Expression::Not(Box::new(lower_cond(c, inputs, outputs)?)),
        Cond::And(a, b) => Expression::And(
            Box::new(lower_cond(a, inputs, outputs)?),
            Box::new(lower_cond(b, inputs, outputs)?),
        ),
        Cond::Or(a, b) => Expression::Or(
            Box::new(lower_cond(a, inputs, outputs)?),
            Box::new(lower_cond(b, inputs, outputs)?),
        ),
        Cond::Prop(prop) => {
            let terms = if let Some((v, _)) = inputs.iter().find(|(v, _)| v.name == prop.var.name) {
                &v.terms
            } else if let Some((v, _)) = outputs.iter().find(|(v, _)| v.name == prop.var.name) {
                &v.terms
            } else {
                let names = inputs
                    .iter()
                    .map(|(v, _)| v.name.clone())
                    .chain(outputs.iter().map(|(v, _)| v.name.clone()))
                    .collect();
                return Err(FormatError::unknown(
                    prop.var.pos,
                    "variable",
                    &prop.var.name,
                    names,
                ));
            };
            let hedges = hedges(&prop.hedges)?;
            if let Some(term) = &prop.term {
                check_term(term, &prop.var.name, terms)?;
            }
            Expression::Proposition(Proposition {
                variable: prop.var.name.clone(),
                hedges,
                term: prop.term.as_ref().map(|t| t.name.clone()),
                at: 0,
            })
        }
    })
}

fn check_term(term: &Ident, variable: &str, terms: &[NamedTerm]) -> Result<(), FormatError> {
    if terms.iter().any(|t| t.name == term.name) {
        Ok(())
    } else {
        Err(FormatError::unknown_term(
            term.pos,
            &term.name,
            variable,
            terms.iter().map(|t| t.name.clone()).collect(),
        ))
    }
}

fn hedges(words: &[Ident]) -> Result<Vec<Hedge>, FormatError> {
    words
        .iter()
        .map(|w| {
            Hedge::from_name(&w.name).ok_or_else(|| {
                FormatError::unknown(
                    w.pos,
                    "hedge (or a term name followed by another word)",
                    &w.name,
                    Hedge::ALL.iter().map(|h| h.name().to_string()).collect(),
                )
            })
        })
        .collect()
}

/// IEC / fuzzylite / jFuzzyLogic T-norm names, then the registry's names.
fn tnorm(name: &Ident) -> Result<Option<TNorm>, FormatError> {
    let n = name.name.to_ascii_uppercase();
    let found = match n.as_str() {
        "NONE" => return Ok(None),
        "MIN" => TNorm::Minimum,
        "PROD" => TNorm::AlgebraicProduct,
        "BDIF" => TNorm::BoundedDifference,
        "DPROD" | "DMIN" => TNorm::DrasticProduct,
        "EPROD" | "EINSTEIN" => TNorm::EinsteinProduct,
        "HPROD" | "HAMACHER" => TNorm::HamacherProduct,
        "NMIN" | "NIPMIN" => TNorm::NilpotentMinimum,
        _ => TNorm::from_name(&name.name).ok_or_else(|| {
            FormatError::unknown(
                name.pos,
                "T-norm",
                &name.name,
                [
                    "MIN", "PROD", "BDIF", "DPROD", "EPROD", "HPROD", "NMIN", "NONE",
                ]
                .map(String::from)
                .to_vec(),
            )
        })?,
    };
    Ok(Some(found))
}

/// S-norm names (OR, ACCU), then the registry's names.
fn snorm(name: &Ident, what: &str) -> Result<Option<SNorm>, FormatError> {
    let n = name.name.to_ascii_uppercase();
    let found = match n.as_str() {
        "NONE" => return Ok(None),
        "MAX" => SNorm::Maximum,
        "ASUM" | "PROBOR" => SNorm::AlgebraicSum,
        "BSUM" => SNorm::BoundedSum,
        "NSUM" => SNorm::NormalizedSum,
        "DSUM" | "DMAX" => SNorm::DrasticSum,
        "ESUM" | "EINSTEIN" => SNorm::EinsteinSum,
        "HSUM" | "HAMACHER" => SNorm::HamacherSum,
        "NMAX" | "NIPMAX" => SNorm::NilpotentMaximum,
        "SUM" => SNorm::UnboundedSum,
        _ => SNorm::from_name(&name.name).ok_or_else(|| {
            FormatError::unknown(
                name.pos,
                format!("S-norm ({what})"),
                &name.name,
                [
                    "MAX", "ASUM", "BSUM", "NSUM", "DSUM", "ESUM", "HSUM", "NMAX", "SUM", "NONE",
                ]
                .map(String::from)
                .to_vec(),
            )
        })?,
    };
    Ok(Some(found))
}

fn dual_of_tnorm(t: TNorm) -> SNorm {
    match t {
        TNorm::Minimum => SNorm::Maximum,
        TNorm::AlgebraicProduct => SNorm::AlgebraicSum,
        TNorm::BoundedDifference => SNorm::BoundedSum,
        TNorm::DrasticProduct => SNorm::DrasticSum,
        TNorm::EinsteinProduct => SNorm::EinsteinSum,
        TNorm::HamacherProduct => SNorm::HamacherSum,
        TNorm::NilpotentMinimum => SNorm::NilpotentMaximum,
    }
}

fn dual_of_snorm(s: SNorm) -> TNorm {
    match s {
        SNorm::Maximum | SNorm::NormalizedSum | SNorm::UnboundedSum => TNorm::Minimum,
        SNorm::AlgebraicSum => TNorm::AlgebraicProduct,
        SNorm::BoundedSum => TNorm::BoundedDifference,
        SNorm::DrasticSum => TNorm::DrasticProduct,
        SNorm::EinsteinSum => TNorm::EinsteinProduct,
        SNorm::HamacherSum => TNorm::HamacherProduct,
        SNorm::NilpotentMaximum => TNorm::NilpotentMinimum,
    }
}

/// `METHOD : name [resolution]`.
fn defuzzifier(
    method: &Ident,
    resolution: Option<(f64, Pos)>,
) -> Result<Option<Defuzzifier>, FormatError> {
    let n = method.name.to_ascii_uppercase();
    let kind = match n.as_str() {
        "NONE" => return Ok(None),
        "COG" => DefuzzifierKind::Centroid,
        "COGS" | "COGF" => DefuzzifierKind::WeightedAverage,
        "COGSS" => DefuzzifierKind::WeightedSum,
        "COA" => DefuzzifierKind::Bisector,
        "LM" => DefuzzifierKind::SmallestOfMaximum,
        "RM" => DefuzzifierKind::LargestOfMaximum,
        "MM" => DefuzzifierKind::MeanOfMaximum,
        "COS" => DefuzzifierKind::CenterOfSums,
        _ => DefuzzifierKind::from_name(&method.name).ok_or_else(|| {
            FormatError::unknown(
                method.pos,
                "defuzzification method",
                &method.name,
                [
                    "COG", "COGS", "COGSS", "COA", "LM", "RM", "MM", "COS", "NONE",
                ]
                .map(String::from)
                .to_vec(),
            )
        })?,
    };
    let resolution = match resolution {
        // IEC 61131-7 means the true centroid: no stated resolution is exact.
        None => Resolution::Exact,
        Some((0.0, _)) => Resolution::Exact,
        Some((r, pos)) => {
            if !(r >= 1.0 && r <= f64::from(crate::syntax::MAX_RESOLUTION) && r.fract() == 0.0) {
                return Err(FormatError::invalid(
                    pos,
                    format!(
                        "resolution {r} must be a whole number of samples from 1 to {} (or EXACT)",
                        crate::syntax::MAX_RESOLUTION
                    ),
                ));
            }
            Resolution::Samples(r as u32)
        }
    };
    if let Some(d) = Defuzzifier::integral(kind, resolution) {
        return Ok(Some(d));
    }
    Defuzzifier::weighted(kind, WeightedKind::Automatic)
        .map(Some)
        .ok_or_else(|| {
            FormatError::invalid(
                method.pos,
                format!("`{}` is not a defuzzifier", method.name),
            )
        })
}

/// `ACTIVATION : General;`, `Threshold >= 0.5`, `First 1 0`, `Highest 2`...
fn activation(
    name: &Ident,
    comparison: Option<&str>,
    params: &[f64],
) -> Result<Activation, FormatError> {
    let kind = ActivationKind::from_name(&name.name).ok_or_else(|| {
        FormatError::unknown(
            name.pos,
            "activation method",
            &name.name,
            ActivationKind::ALL
                .iter()
                .map(|k| k.name().to_string())
                .collect(),
        )
    })?;
    let count = |i: usize, default: usize| -> Result<usize, FormatError> {
        match params.get(i) {
            None => Ok(default),
            Some(v) if *v >= 0.0 && v.fract() == 0.0 && *v < 1e9 => Ok(*v as usize),
            Some(v) => Err(FormatError::invalid(
                name.pos,
                format!("{v} is not a number of rules"),
            )),
        }
    };
    let value = |i: usize, default: f64| params.get(i).copied().unwrap_or(default);
    Ok(match kind {
        ActivationKind::General => Activation::General,
        ActivationKind::Proportional => Activation::Proportional,
        ActivationKind::Threshold => Activation::Threshold {
            comparison: match comparison {
                None => Comparison::GreaterOrEqual,
                Some(symbol) => Comparison::from_symbol(symbol).ok_or_else(|| {
                    FormatError::invalid(
                        name.pos,
                        format!("`{symbol}` is not a comparison (<, <=, ==, !=, >=, >)"),
                    )
                })?,
            },
            value: value(0, 0.0),
        },
        ActivationKind::First => Activation::First {
            rules: count(0, 1)?,
            threshold: value(1, 0.0),
        },
        ActivationKind::Last => Activation::Last {
            rules: count(0, 1)?,
            threshold: value(1, 0.0),
        },
        ActivationKind::Highest => Activation::Highest {
            rules: count(0, 1)?,
        },
        ActivationKind::Lowest => Activation::Lowest {
            rules: count(0, 1)?,
        },
    })
}
