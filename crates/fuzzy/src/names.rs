//! Names every target format can read back.
//!
//! The three formats spell names differently: FIS quotes them (any text
//! without `'`, `#`, `%`, `//` or a line break), FLL takes words of
//! letters, digits, `_` and `.` not starting with a digit, FCL only ASCII
//! letters, digits and `_` starting with a letter or `_`; neither FLL nor
//! FCL can use a keyword or hedge as a name. So a MATLAB term `in0.0mf1`
//! is fine in FIS and FLL but not in FCL. [`legal_names`] gives the engine
//! with every name the target cannot hold rewritten (characters it cannot
//! hold become `_`, a clash gets `_2`, `_3` …), rules following, and says
//! what it renamed, so a converter warns instead of writing text that
//! does not read back.

use crate::engine::Engine;
use crate::hedge::Hedge;
use crate::interchange::Format;
use crate::rule::Expression;
use std::collections::{HashMap, HashSet};
use std::fmt;

/// One name changed for a format.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Renamed {
    /// What carries the name: `input variable`, `term of output tip`, …
    pub what: String,
    /// The name as it was.
    pub from: String,
    /// The name written.
    pub to: String,
}

impl fmt::Display for Renamed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} `{}` written as `{}`", self.what, self.from, self.to)
    }
}

/// Words the FCL reader takes as keywords (ASCII case ignored).
const FCL_KEYWORDS: &[&str] = &[
    "ACCU",
    "ACT",
    "ACTIVATION",
    "AND",
    "DEFAULT",
    "DEFUZZIFY",
    "ENABLED",
    "END_DEFUZZIFY",
    "END_FUNCTION_BLOCK",
    "END_FUZZIFY",
    "END_OPTION",
    "END_RULEBLOCK",
    "END_VAR",
    "EXACT",
    "FALSE",
    "FUNCTION",
    "FUNCTION_BLOCK",
    "FUZZIFY",
    "IF",
    "IS",
    "LOCK",
    "METHOD",
    "NC",
    "NONE",
    "NOT",
    "OPTION",
    "OR",
    "PREVIOUS",
    "RANGE",
    "REAL",
    "RULE",
    "RULEBLOCK",
    "SINGLETONS",
    "TERM",
    "THEN",
    "TRUE",
    "VAR_INPUT",
    "VAR_OUTPUT",
    "WITH",
];

/// Words rules use (FLL and FCL), ASCII case ignored.
const RULE_KEYWORDS: &[&str] = &["if", "then", "is", "and", "or", "with", "not", "any"];

/// Whether `name` can be written as a name in `format` and read back.
pub fn is_legal(name: &str, format: Format) -> bool {
    !name.is_empty() && sanitized(name, format) == name
}

/// `name` rewritten with only what `format` can hold (not yet unique).
fn sanitized(name: &str, format: Format) -> String {
    let mut s: String = match format {
        Format::Fis => {
            let s: String = name
                .chars()
                .map(|c| {
                    if matches!(c, '\'' | '#' | '%') || c.is_control() {
                        '_'
                    } else {
                        c
                    }
                })
                .collect();
            s.replace("//", "_/")
        }
        Format::Fll => name
            .chars()
            .map(|c| {
                if c.is_alphanumeric() || c == '_' || c == '.' {
                    c
                } else {
                    '_'
                }
            })
            .collect(),
        Format::Fcl => name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect(),
    };
    if format == Format::Fis {
        return if s.trim().is_empty() { "_".into() } else { s };
    }
    let starts_ok = s.chars().next().is_some_and(|c| match format {
        Format::Fcl => c.is_ascii_alphabetic() || c == '_',
        _ => c.is_alphabetic() || c == '_',
    });
    if !starts_ok {
        s.insert(0, '_');
    }
    let reserved = RULE_KEYWORDS.iter().any(|k| k.eq_ignore_ascii_case(&s))
        || Hedge::from_name(&s).is_some()
        || (format == Format::Fcl && FCL_KEYWORDS.iter().any(|k| k.eq_ignore_ascii_case(&s)));
    if reserved {
        s.push('_');
    }
    s
}

/// Unique legal names for `names` in `format`: legal names are kept;
/// others are sanitized and, on a clash, numbered.
fn assign(names: &[String], format: Format) -> Vec<String> {
    let mut taken: HashSet<String> = names
        .iter()
        .filter(|n| is_legal(n, format))
        .cloned()
        .collect();
    let mut kept: HashSet<&str> = HashSet::new();
    names
        .iter()
        .map(|n| {
            // A legal name is kept once; a repeat (it cannot be: the engine
            // validated) would be renumbered like any clash.
            if is_legal(n, format) && kept.insert(n.as_str()) {
                return n.clone();
            }
            let base = sanitized(n, format);
            let mut candidate = base.clone();
            let mut k = 2;
            while taken.contains(&candidate) {
                candidate = format!("{base}_{k}");
                k += 1;
            }
            taken.insert(candidate.clone());
            candidate
        })
        .collect()
}

/// `engine` with every name `format` cannot read back rewritten (rules
/// follow the new names), and the list of what was renamed; the engine
/// is returned unchanged, with an empty list, when every name is legal.
/// Names inside formulas of `Function` terms are not rewritten.
pub fn legal_names(engine: &Engine, format: Format) -> (Engine, Vec<Renamed>) {
    let mut e = engine.clone();
    let mut renamed = Vec::new();
    let mut note = |what: String, from: &str, to: &str| {
        if from != to {
            renamed.push(Renamed {
                what,
                from: from.to_string(),
                to: to.to_string(),
            });
        }
    };
    if !e.name().is_empty() && !is_legal(e.name(), format) {
        let to = sanitized(e.name(), format);
        note("engine".into(), engine.name(), &to);
        e.set_name(to);
    }

    // Variables share one namespace; terms are per variable.
    let var_names: Vec<String> = e
        .inputs()
        .iter()
        .map(|v| v.name.clone())
        .chain(e.outputs().iter().map(|v| v.name.clone()))
        .collect();
    let new_vars = assign(&var_names, format);
    let mut var_map: HashMap<String, String> = HashMap::new();
    let mut term_maps: HashMap<String, HashMap<String, String>> = HashMap::new();
    let inputs = e.inputs().len();
    for (i, v) in e.inputs_mut().iter_mut().enumerate() {
        let to = &new_vars[i];
        note("input variable".into(), &v.name, to);
        let terms: Vec<String> = v.terms.iter().map(|t| t.name.clone()).collect();
        let new_terms = assign(&terms, format);
        let mut map = HashMap::new();
        for (t, n) in v.terms.iter_mut().zip(&new_terms) {
            note(format!("term of input `{to}`"), &t.name, n);
            map.insert(t.name.clone(), n.clone());
            t.name = n.clone();
        }
        term_maps.insert(v.name.clone(), map);
        var_map.insert(v.name.clone(), to.clone());
        v.name = to.clone();
    }
    for (i, v) in e.outputs_mut().iter_mut().enumerate() {
        let to = &new_vars[inputs + i];
        note("output variable".into(), &v.name, to);
        let terms: Vec<String> = v.terms.iter().map(|t| t.name.clone()).collect();
        let new_terms = assign(&terms, format);
        let mut map = HashMap::new();
        for (t, n) in v.terms.iter_mut().zip(&new_terms) {
            note(format!("term of output `{to}`"), &t.name, n);
            map.insert(t.name.clone(), n.clone());
            t.name = n.clone();
        }
        term_maps.insert(v.name.clone(), map);
        var_map.insert(v.name.clone(), to.clone());
        v.name = to.clone();
    }

    // Rules need rewriting only when a variable or term name changed.
    let renaming =
        var_map.iter().any(|(a, b)| a != b) || term_maps.values().flatten().any(|(a, b)| a != b);
    let block_names: Vec<String> = e.rule_blocks().iter().map(|b| b.name.clone()).collect();
    let nonempty: Vec<String> = block_names
        .iter()
        .filter(|n| !n.is_empty())
        .cloned()
        .collect();
    let mut new_blocks = assign(&nonempty, format).into_iter();
    for b in e.rule_blocks_mut() {
        if !b.name.is_empty() {
            let to = new_blocks.next().unwrap_or_else(|| b.name.clone());
            note("rule block".into(), &b.name, &to);
            b.name = to;
        }
        if !renaming {
            continue;
        }
        for rule in &mut b.rules {
            rename_expression(&mut rule.antecedent, &var_map, &term_maps);
            for c in &mut rule.conclusions {
                if let Some(t) = term_maps.get(&c.variable).and_then(|m| m.get(&c.term)) {
                    c.term = t.clone();
                }
                if let Some(v) = var_map.get(&c.variable) {
                    c.variable = v.clone();
                }
            }
            rule.source = rule.to_string();
        }
    }
    (e, renamed)
}

fn rename_expression(
    e: &mut Expression,
    vars: &HashMap<String, String>,
    terms: &HashMap<String, HashMap<String, String>>,
) {
    match e {
        Expression::Proposition(p) => {
            if let Some(t) = p.term.as_mut() {
                if let Some(n) = terms.get(&p.variable).and_then(|m| m.get(t.as_str())) {
                    *t = n.clone();
                }
            }
            if let Some(v) = vars.get(&p.variable) {
                p.variable = v.clone();
            }
        }
        Expression::And(a, b) | Expression::Or(a, b) => {
            rename_expression(a, vars, terms);
            rename_expression(b, vars, terms);
        }
        Expression::Not(a) => rename_expression(a, vars, terms),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_format_keeps_what_it_can_read() {
        assert!(is_legal("in0.0mf1", Format::Fis));
        assert!(is_legal("in0.0mf1", Format::Fll));
        assert!(!is_legal("in0.0mf1", Format::Fcl));
        assert_eq!(sanitized("in0.0mf1", Format::Fcl), "in0_0mf1");
        assert_eq!(sanitized("0.5", Format::Fll), "_0.5");
        assert_eq!(sanitized("very", Format::Fll), "very_");
        assert_eq!(sanitized("TERM", Format::Fcl), "TERM_");
        assert_eq!(sanitized("it's", Format::Fis), "it_s");
        assert_eq!(sanitized("tip quality", Format::Fis), "tip quality");
        assert_eq!(sanitized("tip quality", Format::Fcl), "tip_quality");
    }

    #[test]
    fn clashes_are_numbered() {
        let names = vec!["a.b".to_string(), "a_b".to_string(), "a-b".to_string()];
        assert_eq!(assign(&names, Format::Fcl), ["a_b_2", "a_b", "a_b_3"]);
    }
}
