//! FCL term shapes in both dialects, to and from the engine's [`Term`].
//!
//! jFuzzyLogic writes upper-case keywords with its own parameter order;
//! fuzzylite writes its class names with fuzzylite's order. The names differ
//! except `COSINE`/`Cosine`, which also differ in meaning (jFuzzyLogic's
//! `COSINE net_max offset` is fuzzylite's `Cosine offset 2·net_max`): the
//! exact spelling `Cosine` is read as fuzzylite's, any other spelling
//! (`COSINE`, `cosine`) as jFuzzyLogic's.

use crate::registry::TermKind;
use crate::term::Term;

/// A jFuzzyLogic keyword: its name, parameter count, and how its parameters
/// map to fuzzylite's order.
struct JflShape {
    keyword: &'static str,
    kind: TermKind,
    arity: usize,
    /// jFuzzyLogic parameters → fuzzylite parameters.
    to_fuzzylite: fn(&[f64]) -> Vec<f64>,
}

const JFL_SHAPES: &[JflShape] = &[
    JflShape {
        keyword: "TRIAN",
        kind: TermKind::Triangle,
        arity: 3,
        to_fuzzylite: |p| p.to_vec(),
    },
    JflShape {
        keyword: "TRAPE",
        kind: TermKind::Trapezoid,
        arity: 4,
        to_fuzzylite: |p| p.to_vec(),
    },
    JflShape {
        keyword: "GAUSS",
        kind: TermKind::Gaussian,
        arity: 2,
        to_fuzzylite: |p| p.to_vec(),
    },
    JflShape {
        keyword: "GAUSS2",
        kind: TermKind::GaussianProduct,
        arity: 4,
        to_fuzzylite: |p| p.to_vec(),
    },
    // GBELL a b mean → Bell center width slope.
    JflShape {
        keyword: "GBELL",
        kind: TermKind::Bell,
        arity: 3,
        to_fuzzylite: |p| vec![p[2], p[0], p[1]],
    },
    // SIGM gain center → Sigmoid inflection slope.
    JflShape {
        keyword: "SIGM",
        kind: TermKind::Sigmoid,
        arity: 2,
        to_fuzzylite: |p| vec![p[1], p[0]],
    },
    // DSIGM a1 c1 a2 c2 → SigmoidDifference left rising falling right.
    JflShape {
        keyword: "DSIGM",
        kind: TermKind::SigmoidDifference,
        arity: 4,
        to_fuzzylite: |p| vec![p[1], p[0], p[2], p[3]],
    },
    // COSINE net_max offset → Cosine center width.
    JflShape {
        keyword: "COSINE",
        kind: TermKind::Cosine,
        arity: 2,
        to_fuzzylite: |p| vec![p[1], 2.0 * p[0]],
    },
];

/// How a term reads in an FCL file: a class name and parameters (fuzzylite
/// order), with an optional trailing height.
pub(crate) enum Resolved {
    /// A term kind with fuzzylite-order parameters (height included if given).
    Kind(TermKind, Vec<f64>),
    /// A jFuzzyLogic `DSIGM` whose sigmoids cross: jFuzzyLogic clips the
    /// difference at 0 where fuzzylite takes its absolute value, so it is
    /// built as a formula to keep jFuzzyLogic's meaning.
    ClippedSigmoidDifference { a1: f64, c1: f64, a2: f64, c2: f64 },
}

/// Resolve a class name and its parameters.
pub(crate) fn resolve(class: &str, params: &[f64]) -> Result<Resolved, String> {
    if class != "Cosine" {
        if let Some(shape) = JFL_SHAPES
            .iter()
            .find(|s| s.keyword.eq_ignore_ascii_case(class))
        {
            if params.len() != shape.arity {
                return Err(format!(
                    "{} takes {} parameters (jFuzzyLogic order), found {}",
                    shape.keyword,
                    shape.arity,
                    params.len()
                ));
            }
            if shape.kind == TermKind::SigmoidDifference && !dsigm_never_negative(params) {
                return Ok(Resolved::ClippedSigmoidDifference {
                    a1: params[0],
                    c1: params[1],
                    a2: params[2],
                    c2: params[3],
                });
            }
            return Ok(Resolved::Kind(shape.kind, (shape.to_fuzzylite)(params)));
        }
    }
    let kind = TermKind::ALL
        .iter()
        .copied()
        .find(|k| k.name().eq_ignore_ascii_case(class))
        .ok_or_else(|| {
            let mut known: Vec<&str> = JFL_SHAPES.iter().map(|s| s.keyword).collect();
            known.extend(TermKind::ALL.iter().map(|k| k.name()));
            format!(
                "unknown membership function `{class}` (known: {})",
                known.join(", ")
            )
        })?;
    Ok(Resolved::Kind(kind, params.to_vec()))
}

/// True when `sig(a1, c1) − sig(a2, c2)` is ≥ 0 everywhere, so clipping at 0
/// (jFuzzyLogic) and taking the absolute value (fuzzylite) agree.
fn dsigm_never_negative(p: &[f64]) -> bool {
    let (a1, c1, a2, c2) = (p[0], p[1], p[2], p[3]);
    a1 == a2 && ((a1 > 0.0 && c1 <= c2) || (a1 < 0.0 && c1 >= c2) || a1 == 0.0)
}

/// The formula of a clipped jFuzzyLogic `DSIGM`.
pub(crate) fn clipped_dsigm_formula(a1: f64, c1: f64, a2: f64, c2: f64) -> String {
    format!("max(0, 1/(1+exp(-({a1})*(x-({c1})))) - 1/(1+exp(-({a2})*(x-({c2})))))")
}

/// Write a term in jFuzzyLogic's dialect, if it has one there.
pub(crate) fn jfl_text(term: &Term, height: f64) -> Option<String> {
    if height != 1.0 {
        return None;
    }
    let p = term.parameters();
    let n = |v: f64| crate::fcl::writer::number(v);
    let join = |values: &[f64]| values.iter().map(|v| n(*v)).collect::<Vec<_>>().join(" ");
    Some(match term {
        Term::Triangle { .. } => format!("TRIAN {}", join(&p)),
        Term::Trapezoid { .. } => format!("TRAPE {}", join(&p)),
        Term::Gaussian { .. } => format!("GAUSS {}", join(&p)),
        Term::GaussianProduct { .. } => format!("GAUSS2 {}", join(&p)),
        Term::Bell {
            center,
            width,
            slope,
        } => format!("GBELL {}", join(&[*width, *slope, *center])),
        Term::Sigmoid { inflection, slope } => format!("SIGM {}", join(&[*slope, *inflection])),
        Term::Cosine { center, width } => format!("COSINE {}", join(&[*width / 2.0, *center])),
        Term::SigmoidDifference { .. } if dsigm_never_negative(&[p[1], p[0], p[2], p[3]]) => {
            format!("DSIGM {}", join(&[p[1], p[0], p[2], p[3]]))
        }
        Term::Discrete { points } => points_text(points),
        Term::Singleton { value } | Term::Constant { value } => n(*value),
        _ => return None,
    })
}

/// `(x, y) (x, y) ...`
pub(crate) fn points_text(points: &[(f64, f64)]) -> String {
    points
        .iter()
        .map(|(x, y)| {
            format!(
                "({}, {})",
                crate::fcl::writer::number(*x),
                crate::fcl::writer::number(*y)
            )
        })
        .collect::<Vec<_>>()
        .join(" ")
}
