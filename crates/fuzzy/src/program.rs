//! The compiled evaluation program: rules flattened to a postfix op list
//! over precomputed input memberships, outputs with preallocated buffers
//! of activated terms. Built once by `Engine::build`; `run` never allocates.
//!
//! Shortcuts, each exact for any rule base (the tests compare every one
//! with the plain path, `Program::reference`):
//! - every input term's membership is computed once per evaluation, and so
//!   is every distinct hedged or negated proposition (`DF is not
//!   VeryClose`), into one array the rules read;
//! - a rule that is one operator over input propositions — `and` under
//!   Minimum, `or` under Maximum — is a fold over that array, no stack;
//! - in a General block, the flat `and` rules that read a membership of 0
//!   cannot fire: per block and per membership a bitset of such rules
//!   strikes them all at once, and only the rest are visited, in order;
//! - under Maximum aggregation, repeated activations of an output term
//!   are merged into one at the highest degree (see `merges`), so the
//!   defuzzifier sees one activated set per term.

use crate::activation::Activation;
use crate::defuzz::{Defuzzifier, Resolution, WeightedKind};
use crate::engine::{walk_propositions, Engine, EngineError};
use crate::function::{self, FOp};
use crate::hedge::Hedge;
use crate::integrate::{self, Activated, Scratch};
use crate::norm::{SNorm, TNorm};
use crate::op;
use crate::rule::Expression;
use crate::term::{self, Term};

/// Deepest rule expression the evaluation stack holds.
const STACK: usize = 64;

#[derive(Debug, Clone, Copy)]
enum ROp {
    /// Push hedged membership `mu[mu]`.
    Input {
        mu: u32,
        h0: u32,
        h1: u32,
    },
    /// Push hedged activation degree of an output's term so far.
    Output {
        out: u32,
        term: u32,
        h0: u32,
        h1: u32,
    },
    /// `is [hedges] any`: 1 with the remaining hedges applied.
    Any {
        h0: u32,
        h1: u32,
    },
    And,
    Or,
    Not,
}

#[derive(Debug, Clone)]
struct InTerm {
    input: usize,
    term: Term,
    height: f64,
    formula: Option<Vec<FOp>>,
}

/// The input term shapes with a membership cheaper than the general
/// `Term::membership` (see [`Shape::membership`]).
#[derive(Debug, Clone, Copy)]
enum Shape {
    Triangle { a: f64, b: f64, c: f64 },
    Trapezoid { a: f64, b: f64, c: f64, d: f64 },
    Other,
}

impl Shape {
    fn of(t: &Term) -> Shape {
        match *t {
            Term::Triangle { a, b, c } => Shape::Triangle { a, b, c },
            Term::Trapezoid { a, b, c, d } => Shape::Trapezoid { a, b, c, d },
            _ => Shape::Other,
        }
    }

    /// `Term::membership`, bit for bit, for finite `x`, with fuzzylite's
    /// tolerant comparisons as single comparisons of differences: for
    /// finite `x`, `is_lt(x, a)` ⟺ `x − a ≤ −ε`, `is_gt(x, c)` ⟺
    /// `x − c ≥ ε`, `is_eq(x, b)` ⟺ `|x − b| < ε` and `is_le(x, c)` ⟺
    /// `x − c < ε` (the rounded difference has the sign of the exact one
    /// and is 0 only when `x` is the vertex). `None` for other terms and
    /// non-finite `x`.
    #[inline(always)]
    fn membership(self, x: f64) -> Option<f64> {
        const EPS: f64 = op::MACHEPS;
        if !x.is_finite() {
            return None;
        }
        Some(match self {
            Shape::Triangle { a, b, c } => {
                if x - a <= -EPS || x - c >= EPS {
                    0.0
                } else if (x - b).abs() < EPS {
                    1.0
                } else if x - b <= -EPS {
                    if a == f64::NEG_INFINITY {
                        1.0
                    } else {
                        (x - a) / (b - a)
                    }
                } else if c == f64::INFINITY {
                    1.0
                } else {
                    (c - x) / (c - b)
                }
            }
            Shape::Trapezoid { a, b, c, d } => {
                if x - a <= -EPS || x - d >= EPS {
                    0.0
                } else if x - b <= -EPS {
                    if a == f64::NEG_INFINITY {
                        1.0
                    } else {
                        ((x - a) / (b - a)).min(1.0)
                    }
                } else if x - c < EPS {
                    1.0
                } else if x - d <= -EPS {
                    if d == f64::INFINITY {
                        1.0
                    } else {
                        (d - x) / (d - c)
                    }
                } else if d == f64::INFINITY {
                    1.0
                } else {
                    0.0
                }
            }
            Shape::Other => return None,
        })
    }
}

/// One input proposition of a flat rule: hedged membership `mu[mu]`,
/// complemented if `not` (the rule's `NOT (A is x)`).
#[derive(Debug, Clone, Copy)]
struct Lit {
    mu: u32,
    h0: u32,
    h1: u32,
    not: bool,
}

/// A rule whose antecedent is one operator over input propositions:
/// `and` under Minimum or `or` under Maximum (exact in any order), so it
/// is a fold over `mu[lit_ix[l0..l1]]` with no stack.
#[derive(Debug, Clone, Copy)]
struct Flat {
    or: bool,
    l0: u32,
    l1: u32,
}

#[derive(Debug, Clone)]
struct CRule {
    op0: u32,
    op1: u32,
    /// The flat form, when the antecedent has one.
    fast: Option<Flat>,
    c0: u32,
    c1: u32,
    weight: f64,
    enabled: bool,
}

#[derive(Debug, Clone, Copy)]
struct CConc {
    out: u32,
    term: u32,
    h0: u32,
    h1: u32,
    /// Merge with an earlier activation of the same term (see `merges`).
    merge: bool,
}

#[derive(Debug, Clone, Copy)]
struct CBlock {
    enabled: bool,
    conj: TNorm,
    disj: SNorm,
    imp: Option<TNorm>,
    activation: Activation,
    r0: usize,
    r1: usize,
    /// Rule bitsets of this block, `words` u64 per set: the enabled rules
    /// at `masks[m0..]`, then per `mu` slot the flat `and` rules reading
    /// it (any of them is dead when that slot is 0).
    m0: usize,
    words: usize,
}

/// A term of an output, ready for evaluation.
#[derive(Debug, Clone)]
pub(crate) struct OTerm {
    pub(crate) term: Term,
    pub(crate) height: f64,
    pub(crate) formula: Option<Vec<FOp>>,
    /// Piecewise-linear shape (with height) for exact integration.
    pub(crate) pl: Option<term::Polyline>,
}

#[derive(Debug, Clone)]
struct COut {
    enabled: bool,
    min: f64,
    max: f64,
    lock_range: bool,
    agg: Option<SNorm>,
    defuzz: Option<Defuzzifier>,
    default: f64,
    lock_previous: bool,
    value: f64,
    previous: f64,
    terms: Vec<OTerm>,
    act: Vec<Activated>,
    /// Per term: where in `act` its activation was last put.
    slot: Vec<u32>,
    scratch: Scratch,
}

#[derive(Debug, Clone)]
pub(crate) struct Program {
    n_in: usize,
    env: Vec<f64>,
    x_slot: usize,
    in_enabled: Vec<bool>,
    in_lock: Vec<Option<(f64, f64)>>,
    in_terms: Vec<InTerm>,
    /// Per input term: its cheaper form, if any (same order as `in_terms`).
    shapes: Vec<Shape>,
    mu: Vec<f64>,
    ops: Vec<ROp>,
    hedges: Vec<Hedge>,
    concl: Vec<CConc>,
    rules: Vec<CRule>,
    blocks: Vec<CBlock>,
    outs: Vec<COut>,
    /// Per flat-rule proposition: where its value is in `mu` (plain ones
    /// are term memberships; hedged or negated ones follow them).
    lit_ix: Vec<u32>,
    /// The distinct hedged or negated propositions, valued once per
    /// evaluation into `mu[in_terms.len()..]`.
    derived: Vec<Lit>,
    /// The blocks' rule bitsets (see `CBlock::m0`).
    masks: Vec<u64>,
    /// The rules of the block being run that may fire.
    alive: Vec<u64>,
    /// Visit every rule of a General block (no bitsets): the reference.
    visit_all_rules: bool,
    stack: Vec<f64>,
    degrees: Vec<f64>,
    chosen: Vec<bool>,
}

fn rule_err(block: &str, ri: usize, text: &str, at: usize, message: String) -> EngineError {
    EngineError::Rule {
        block: block.to_string(),
        rule: ri + 1,
        text: text.to_string(),
        column: text.get(..at).map_or(1, |s| s.chars().count() + 1),
        message,
    }
}

impl Program {
    pub(crate) fn compile(e: &Engine) -> Result<Program, EngineError> {
        let inputs = e.inputs();
        let outputs = e.outputs();
        let n_in = inputs.len();
        let n_out = outputs.len();
        // Names unique across all variables.
        let mut names: Vec<&str> = Vec::new();
        for n in inputs
            .iter()
            .map(|v| v.name.as_str())
            .chain(outputs.iter().map(|v| v.name.as_str()))
        {
            if names.contains(&n) {
                return Err(EngineError::DuplicateVariable(n.to_string()));
            }
            names.push(n);
        }
        let slot_of = |name: &str| names.iter().position(|n| *n == name);
        let x_slot = n_in + n_out;
        let check_terms = |vname: &str,
                           terms: &[crate::NamedTerm],
                           min: f64,
                           max: f64|
         -> Result<(), EngineError> {
            if min.is_nan() || max.is_nan() || min > max {
                return Err(EngineError::BadRange {
                    variable: vname.to_string(),
                    minimum: min,
                    maximum: max,
                });
            }
            for (i, t) in terms.iter().enumerate() {
                if terms[..i].iter().any(|u| u.name == t.name) {
                    return Err(EngineError::DuplicateTerm {
                        variable: vname.to_string(),
                        term: t.name.clone(),
                    });
                }
                t.term.validate().map_err(|source| EngineError::Term {
                    variable: vname.to_string(),
                    term: t.name.clone(),
                    source,
                })?;
                if !t.height.is_finite() {
                    return Err(EngineError::Term {
                        variable: vname.to_string(),
                        term: t.name.clone(),
                        source: crate::TermError::NotFinite {
                            kind: t.term.kind().name(),
                            param: "height",
                            value: t.height,
                        },
                    });
                }
            }
            Ok(())
        };
        let compile_formula =
            |vname: &str, tname: &str, t: &Term| -> Result<Option<Vec<FOp>>, EngineError> {
                match t {
                    Term::Function(f) => f.compile(x_slot, &slot_of).map(Some).map_err(|name| {
                        EngineError::FormulaVariable {
                            variable: vname.to_string(),
                            term: tname.to_string(),
                            name,
                        }
                    }),
                    _ => Ok(None),
                }
            };

        let mut in_terms = Vec::new();
        let mut in_offset = Vec::with_capacity(n_in);
        for (i, v) in inputs.iter().enumerate() {
            check_terms(&v.name, &v.terms, v.minimum, v.maximum)?;
            in_offset.push(in_terms.len());
            for t in &v.terms {
                in_terms.push(InTerm {
                    input: i,
                    term: t.term.clone(),
                    height: t.height,
                    formula: compile_formula(&v.name, &t.name, &t.term)?,
                });
            }
        }
        let mut outs = Vec::with_capacity(n_out);
        for v in outputs {
            check_terms(&v.name, &v.terms, v.minimum, v.maximum)?;
            let mut terms = Vec::new();
            for t in &v.terms {
                if let Term::Linear { coefficients } = &t.term {
                    if coefficients.len() != n_in && coefficients.len() != n_in + 1 {
                        return Err(EngineError::Output {
                            variable: v.name.clone(),
                            message: format!(
                                "Linear term `{}` has {} coefficients; the engine has {} inputs (give {} or {})",
                                t.name,
                                coefficients.len(),
                                n_in,
                                n_in,
                                n_in + 1
                            ),
                        });
                    }
                }
                terms.push(OTerm {
                    term: t.term.clone(),
                    height: t.height,
                    formula: compile_formula(&v.name, &t.name, &t.term)?,
                    pl: t.term.breakpoints(t.height),
                });
            }
            if let Some(d) = v.defuzzifier {
                if let Some(r) = d.resolution() {
                    if r == Resolution::Samples(0) {
                        return Err(EngineError::Output {
                            variable: v.name.clone(),
                            message: "resolution must be at least 1".into(),
                        });
                    }
                    if v.aggregation.is_none() && !matches!(d, Defuzzifier::CenterOfSums(_)) {
                        return Err(EngineError::Output {
                            variable: v.name.clone(),
                            message: format!(
                                "defuzzifier {} needs an aggregation operator",
                                d.kind().name()
                            ),
                        });
                    }
                }
            }
            outs.push(COut {
                enabled: v.enabled,
                min: v.minimum,
                max: v.maximum,
                lock_range: v.lock_range,
                agg: v.aggregation,
                defuzz: v.defuzzifier,
                default: v.default_value,
                lock_previous: v.lock_previous,
                value: f64::NAN,
                previous: f64::NAN,
                terms,
                act: Vec::new(),
                slot: Vec::new(),
                scratch: Scratch::default(),
            });
        }

        let mut ops = Vec::new();
        let mut hedges = Vec::new();
        let mut concl = Vec::new();
        let mut rules = Vec::new();
        let mut blocks = Vec::new();
        let mut max_depth = 1;
        let mut lits: Vec<Lit> = Vec::new();
        let mut max_rules = 0;
        for b in e.rule_blocks() {
            let r0 = rules.len();
            let mut needs_and = false;
            let mut needs_or = false;
            for (ri, rule) in b.rules.iter().enumerate() {
                let text = rule.source.as_str();
                // Resolve names first, for good errors.
                let mut err = None;
                walk_propositions(&rule.antecedent, &mut |p| {
                    if err.is_some() {
                        return;
                    }
                    let known = inputs
                        .iter()
                        .map(|v| (&v.name, &v.terms))
                        .chain(outputs.iter().map(|v| (&v.name, &v.terms)))
                        .find(|(n, _)| **n == p.variable);
                    match known {
                        None => {
                            err = Some(rule_err(
                                &b.name,
                                ri,
                                text,
                                p.at,
                                format!("unknown variable `{}`", p.variable),
                            ))
                        }
                        Some((_, terms)) => {
                            if let Some(t) = &p.term {
                                if !terms.iter().any(|x| &x.name == t) {
                                    err = Some(rule_err(
                                        &b.name,
                                        ri,
                                        text,
                                        p.at,
                                        format!("variable `{}` has no term `{t}`", p.variable),
                                    ))
                                }
                            }
                        }
                    }
                });
                if let Some(e) = err {
                    return Err(e);
                }
                let op0 = ops.len() as u32;
                let mut depth = 0usize;
                emit(
                    &rule.antecedent,
                    e,
                    &in_offset,
                    &mut ops,
                    &mut hedges,
                    &mut depth,
                    &mut max_depth,
                    &mut needs_and,
                    &mut needs_or,
                );
                let op1 = ops.len() as u32;
                let fast = flatten(
                    &ops[op0 as usize..op1 as usize],
                    b.conjunction,
                    b.disjunction,
                    &mut lits,
                );
                let c0 = concl.len() as u32;
                for c in &rule.conclusions {
                    let Some(oi) = e.output_index(&c.variable) else {
                        let message = if e.input_index(&c.variable).is_some() {
                            format!("`{}` is an input; conclusions need an output", c.variable)
                        } else {
                            format!("unknown output variable `{}`", c.variable)
                        };
                        return Err(rule_err(&b.name, ri, text, c.at, message));
                    };
                    let Some(ti) = outputs[oi].terms.iter().position(|t| t.name == c.term) else {
                        return Err(rule_err(
                            &b.name,
                            ri,
                            text,
                            c.at,
                            format!("output `{}` has no term `{}`", c.variable, c.term),
                        ));
                    };
                    if b.implication.is_none()
                        && outputs[oi]
                            .defuzzifier
                            .is_some_and(|d| d.resolution().is_some())
                    {
                        return Err(EngineError::Block {
                            block: b.name.clone(),
                            message: format!(
                                "an implication operator is needed: rule {} concludes on `{}`, which has an integral defuzzifier",
                                ri + 1,
                                c.variable
                            ),
                        });
                    }
                    let h0 = hedges.len() as u32;
                    hedges.extend(c.hedges.iter().rev().copied());
                    concl.push(CConc {
                        out: oi as u32,
                        term: ti as u32,
                        h0,
                        h1: hedges.len() as u32,
                        merge: merges(
                            outputs[oi].aggregation,
                            outputs[oi].defuzzifier,
                            b.implication,
                        ),
                    });
                }
                rules.push(CRule {
                    op0,
                    op1,
                    fast,
                    c0,
                    c1: concl.len() as u32,
                    weight: rule.weight,
                    enabled: rule.enabled,
                });
            }
            if needs_and && b.conjunction.is_none() {
                return Err(EngineError::Block {
                    block: b.name.clone(),
                    message: "rules use `and` but the block has no conjunction operator".into(),
                });
            }
            if needs_or && b.disjunction.is_none() {
                return Err(EngineError::Block {
                    block: b.name.clone(),
                    message: "rules use `or` but the block has no disjunction operator".into(),
                });
            }
            max_rules = max_rules.max(b.rules.len());
            blocks.push(CBlock {
                enabled: b.enabled,
                conj: b.conjunction.unwrap_or(TNorm::Minimum),
                disj: b.disjunction.unwrap_or(SNorm::Maximum),
                imp: b.implication,
                activation: b.activation,
                r0,
                r1: rules.len(),
                m0: 0,
                words: 0,
            });
        }
        let mut per_out = vec![0usize; n_out];
        for c in &concl {
            per_out[c.out as usize] += 1;
        }
        for (o, &n) in outs.iter_mut().zip(&per_out) {
            o.act = Vec::with_capacity(n);
            o.slot = vec![u32::MAX; o.terms.len()];
            let points: usize = o
                .terms
                .iter()
                .map(|t| t.pl.as_ref().map_or(0, |p| p.0.len()))
                .max()
                .unwrap_or(0);
            o.scratch = Scratch::new(n, points, &o.terms, o.defuzz, o.min, o.max);
        }
        if max_depth > STACK {
            return Err(EngineError::Block {
                block: String::new(),
                message: format!("a rule is nested too deeply ({max_depth} > {STACK} levels)"),
            });
        }
        // Each distinct hedged or negated proposition gets one slot after
        // the memberships, so rules sharing it (`DF is not VeryClose`)
        // read one value.
        let mut derived: Vec<Lit> = Vec::new();
        let lit_ix: Vec<u32> = lits
            .iter()
            .map(|l| {
                if l.h0 == l.h1 && !l.not {
                    return l.mu;
                }
                let hs = |l: &Lit| &hedges[l.h0 as usize..l.h1 as usize];
                let j = match derived
                    .iter()
                    .position(|d| d.mu == l.mu && d.not == l.not && hs(d) == hs(l))
                {
                    Some(j) => j,
                    None => {
                        derived.push(*l);
                        derived.len() - 1
                    }
                };
                (in_terms.len() + j) as u32
            })
            .collect();
        let mu = vec![0.0; in_terms.len() + derived.len()];
        let mut masks: Vec<u64> = Vec::new();
        let mut max_words = 0;
        for b in &mut blocks {
            let n = b.r1 - b.r0;
            b.words = n.div_ceil(64);
            b.m0 = masks.len();
            max_words = max_words.max(b.words);
            masks.resize(masks.len() + b.words * (1 + mu.len()), 0);
            for (k, rule) in rules[b.r0..b.r1].iter().enumerate() {
                let bit = 1u64 << (k % 64);
                if rule.enabled {
                    masks[b.m0 + k / 64] |= bit;
                }
                if let Some(f) = rule.fast.filter(|f| !f.or) {
                    for &slot in &lit_ix[f.l0 as usize..f.l1 as usize] {
                        masks[b.m0 + b.words * (1 + slot as usize) + k / 64] |= bit;
                    }
                }
            }
        }
        Ok(Program {
            n_in,
            env: vec![f64::NAN; n_in + n_out + 1],
            x_slot,
            in_enabled: inputs.iter().map(|v| v.enabled).collect(),
            in_lock: inputs
                .iter()
                .map(|v| v.lock_range.then_some((v.minimum, v.maximum)))
                .collect(),
            shapes: in_terms
                .iter()
                .map(|t| {
                    if t.formula.is_none() && inputs[t.input].enabled {
                        Shape::of(&t.term)
                    } else {
                        Shape::Other
                    }
                })
                .collect(),
            in_terms,
            mu,
            ops,
            hedges,
            concl,
            rules,
            blocks,
            outs,
            lit_ix,
            derived,
            masks,
            alive: vec![0; max_words],
            visit_all_rules: false,
            stack: vec![0.0; max_depth],
            degrees: vec![0.0; max_rules],
            chosen: vec![false; max_rules],
        })
    }

    /// Turns every shortcut off: rules run on the stack, activations are
    /// not merged and the envelope uses the reference sweep. What the
    /// tests compare the fast paths with.
    #[cfg(test)]
    pub(crate) fn reference(mut self) -> Program {
        for r in &mut self.rules {
            r.fast = None;
        }
        self.visit_all_rules = true;
        for c in &mut self.concl {
            c.merge = false;
        }
        for o in &mut self.outs {
            o.scratch.reference = true;
        }
        self
    }

    pub(crate) fn output_value(&self, i: usize) -> f64 {
        self.outs[i].value
    }

    pub(crate) fn reset(&mut self) {
        for o in &mut self.outs {
            o.value = f64::NAN;
            o.previous = f64::NAN;
        }
        for v in &mut self.env {
            *v = f64::NAN;
        }
    }

    pub(crate) fn run(&mut self, inputs: &[f64], outputs: &mut [f64]) {
        self.run_in_place(inputs);
        for (o, c) in outputs.iter_mut().zip(&self.outs) {
            *o = c.value;
        }
    }

    pub(crate) fn run_in_place(&mut self, inputs: &[f64]) {
        // NaN in → NaN out.
        if inputs
            .iter()
            .zip(&self.in_enabled)
            .any(|(v, &en)| en && v.is_nan())
        {
            for o in &mut self.outs {
                o.value = f64::NAN;
            }
            return;
        }
        for (i, &v) in inputs.iter().enumerate() {
            self.env[i] = match self.in_lock[i] {
                Some((lo, hi)) => v.clamp(lo, hi),
                None => v,
            };
        }
        for (k, t) in self.in_terms.iter().enumerate() {
            let x = self.env[t.input];
            if let Some(m) = self.shapes[k].membership(x) {
                self.mu[k] = t.height * m;
                continue;
            }
            self.mu[k] = if !self.in_enabled[t.input] {
                0.0
            } else {
                match &t.formula {
                    Some(f) => {
                        self.env[self.x_slot] = x;
                        t.height * function::run(f, &self.env)
                    }
                    None => t.height * t.term.membership(x),
                }
            };
        }
        let n = self.in_terms.len();
        for j in 0..self.derived.len() {
            let l = self.derived[j];
            let m = self.hedge(self.mu[l.mu as usize], l.h0, l.h1);
            self.mu[n + j] = if l.not { 1.0 - m } else { m };
        }
        for o in &mut self.outs {
            o.act.clear();
        }
        for bi in 0..self.blocks.len() {
            if self.blocks[bi].enabled {
                self.activate_block(bi);
            }
        }
        for oi in 0..self.outs.len() {
            self.defuzzify(oi);
        }
    }

    #[inline]
    fn hedge(&self, mut v: f64, h0: u32, h1: u32) -> f64 {
        for h in &self.hedges[h0 as usize..h1 as usize] {
            v = h.apply(v);
        }
        v
    }

    /// A flat rule's antecedent. min and max are associative and
    /// (NaN-ignoring) order-free: the same value as the tree of pairwise
    /// operations the stack would compute. `f64::min`/`max` ignore a NaN
    /// operand as fuzzylite's `Op::min`/`max` do and differ from them only
    /// in the sign of a zero result, which no activation method can see
    /// (a zero degree never fires; thresholds compare −0 equal to 0); they
    /// compile without branches.
    #[inline(always)]
    fn flat(&self, f: Flat) -> f64 {
        let mut v = f64::NAN;
        for &i in &self.lit_ix[f.l0 as usize..f.l1 as usize] {
            let m = self.mu[i as usize];
            v = if f.or { v.max(m) } else { v.min(m) };
        }
        v
    }

    #[inline(never)]
    fn antecedent(&mut self, r: usize, conj: TNorm, disj: SNorm) -> f64 {
        let rule = &self.rules[r];
        if let Some(f) = rule.fast {
            return self.flat(f);
        }
        let (op0, op1) = (rule.op0 as usize, rule.op1 as usize);
        // Sized to the deepest rule at build time; taken out and put back
        // so the loop can read `self` (no allocation).
        let mut stack = std::mem::take(&mut self.stack);
        let v = self.run_stack(op0, op1, conj, disj, &mut stack);
        self.stack = stack;
        v
    }

    fn run_stack(
        &self,
        op0: usize,
        op1: usize,
        conj: TNorm,
        disj: SNorm,
        stack: &mut [f64],
    ) -> f64 {
        let mut sp = 0usize;
        for k in op0..op1 {
            let v = match self.ops[k] {
                ROp::Input { mu, h0, h1 } => self.hedge(self.mu[mu as usize], h0, h1),
                ROp::Output { out, term, h0, h1 } => {
                    let o = &self.outs[out as usize];
                    let d = if o.enabled {
                        activation_degree(o, term)
                    } else {
                        0.0
                    };
                    self.hedge(d, h0, h1)
                }
                ROp::Any { h0, h1 } => self.hedge(1.0, h0, h1),
                ROp::And => {
                    sp -= 2;
                    conj.compute(stack[sp], stack[sp + 1])
                }
                ROp::Or => {
                    sp -= 2;
                    disj.compute(stack[sp], stack[sp + 1])
                }
                ROp::Not => {
                    sp -= 1;
                    1.0 - stack[sp]
                }
            };
            stack[sp] = v;
            sp += 1;
        }
        if sp == 0 {
            f64::NAN
        } else {
            stack[sp - 1]
        }
    }

    #[inline(always)]
    fn degree(&mut self, r: usize, conj: TNorm, disj: SNorm) -> f64 {
        let rule = &self.rules[r];
        let w = rule.weight;
        match rule.fast {
            Some(f) => w * self.flat(f),
            None => w * self.antecedent(r, conj, disj),
        }
    }

    fn trigger(&mut self, r: usize, mut degree: f64, imp: Option<TNorm>) {
        if !op::is_gt(degree, 0.0) {
            return;
        }
        let (c0, c1) = (self.rules[r].c0 as usize, self.rules[r].c1 as usize);
        for k in c0..c1 {
            let c = self.concl[k];
            if !self.outs[c.out as usize].enabled {
                continue;
            }
            // fuzzylite applies a conclusion's hedges to the running degree.
            degree = self.hedge(degree, c.h0, c.h1);
            let o = &mut self.outs[c.out as usize];
            if c.merge {
                let s = o.slot[c.term as usize] as usize;
                if let Some(a) = o.act.get_mut(s) {
                    if a.term == c.term && a.implication == imp {
                        if degree > a.degree {
                            a.degree = degree;
                        }
                        continue;
                    }
                }
                o.slot[c.term as usize] = o.act.len() as u32;
            }
            o.act.push(Activated {
                term: c.term,
                degree,
                implication: imp,
            });
        }
    }

    fn activate_block(&mut self, bi: usize) {
        let b = self.blocks[bi];
        let (conj, disj, imp) = (b.conj, b.disj, b.imp);
        match b.activation {
            Activation::General if self.visit_all_rules => {
                for r in b.r0..b.r1 {
                    if self.rules[r].enabled {
                        let d = self.degree(r, conj, disj);
                        self.trigger(r, d, imp);
                    }
                }
            }
            Activation::General => {
                // Only whether a rule fires matters here, and a flat `and`
                // with a proposition of degree 0 has degree 0 (or NaN, for
                // a NaN weight): neither fires. So the rules left are the
                // enabled ones less those reading a zero slot, found with
                // a few bitset operations per slot instead of a visit per
                // rule; they run in order, as the loop over all would.
                let (m0, words) = (b.m0, b.words);
                if words == 1 {
                    // Up to 64 rules: one word, no branch per slot.
                    let masks = &self.masks[m0 + 1..m0 + 1 + self.mu.len()];
                    let dead = self.mu.iter().zip(masks).fold(0, |dead, (&m, &d)| {
                        dead | (d & 0u64.wrapping_sub(u64::from(m == 0.0)))
                    });
                    self.alive[0] = self.masks[m0] & !dead;
                } else {
                    self.alive[..words].copy_from_slice(&self.masks[m0..m0 + words]);
                    for (slot, &m) in self.mu.iter().enumerate() {
                        if m == 0.0 {
                            let dead = &self.masks[m0 + words * (1 + slot)..][..words];
                            for (a, &d) in self.alive[..words].iter_mut().zip(dead) {
                                *a &= !d;
                            }
                        }
                    }
                }
                for w in 0..words {
                    let mut bits = self.alive[w];
                    while bits != 0 {
                        let r = b.r0 + 64 * w + bits.trailing_zeros() as usize;
                        bits &= bits - 1;
                        let d = self.degree(r, conj, disj);
                        // `d ≥ ε` is `is_gt(d, 0)` (NaN fails both).
                        if d >= op::MACHEPS {
                            self.trigger(r, d, imp);
                        }
                    }
                }
            }
            Activation::Threshold { comparison, value } => {
                for r in b.r0..b.r1 {
                    if self.rules[r].enabled {
                        let d = self.degree(r, conj, disj);
                        if comparison.holds(d, value) {
                            self.trigger(r, d, imp);
                        }
                    }
                }
            }
            Activation::First { rules, threshold } | Activation::Last { rules, threshold } => {
                let reverse = matches!(b.activation, Activation::Last { .. });
                let mut fired = 0;
                for k in 0..(b.r1 - b.r0) {
                    let r = if reverse { b.r1 - 1 - k } else { b.r0 + k };
                    if !self.rules[r].enabled {
                        continue;
                    }
                    let d = self.degree(r, conj, disj);
                    if fired < rules && op::is_gt(d, 0.0) && op::is_ge(d, threshold) {
                        self.trigger(r, d, imp);
                        fired += 1;
                    }
                }
            }
            Activation::Highest { rules } | Activation::Lowest { rules } => {
                let highest = matches!(b.activation, Activation::Highest { .. });
                let n = b.r1 - b.r0;
                for k in 0..n {
                    let r = b.r0 + k;
                    self.degrees[k] = if self.rules[r].enabled {
                        self.degree(r, conj, disj)
                    } else {
                        f64::NAN
                    };
                    self.chosen[k] = false;
                }
                for _ in 0..rules.min(n) {
                    let mut best: Option<usize> = None;
                    for k in 0..n {
                        let d = self.degrees[k];
                        if self.chosen[k] || !op::is_gt(d, 0.0) {
                            continue;
                        }
                        let better = match best {
                            None => true,
                            Some(j) => {
                                if highest {
                                    d > self.degrees[j]
                                } else {
                                    d < self.degrees[j]
                                }
                            }
                        };
                        if better {
                            best = Some(k);
                        }
                    }
                    let Some(k) = best else { break };
                    self.chosen[k] = true;
                    let d = self.degrees[k];
                    self.trigger(b.r0 + k, d, imp);
                }
            }
            Activation::Proportional => {
                let n = b.r1 - b.r0;
                let mut sum = 0.0;
                for k in 0..n {
                    let r = b.r0 + k;
                    self.degrees[k] = if self.rules[r].enabled {
                        let d = self.degree(r, conj, disj);
                        sum += d;
                        d
                    } else {
                        f64::NAN
                    };
                }
                for k in 0..n {
                    if self.rules[b.r0 + k].enabled {
                        let d = self.degrees[k] / sum;
                        self.trigger(b.r0 + k, d, imp);
                    }
                }
            }
        }
    }

    fn defuzzify(&mut self, oi: usize) {
        let n_in = self.n_in;
        let x_slot = self.x_slot;
        let o = &mut self.outs[oi];
        if !o.enabled {
            return;
        }
        if o.value.is_finite() {
            o.previous = o.value;
        }
        let mut result = if o.act.is_empty() {
            if o.lock_previous && !o.previous.is_nan() {
                o.previous
            } else {
                o.default
            }
        } else {
            match o.defuzz {
                None => f64::NAN,
                Some(Defuzzifier::WeightedAverage(k)) => {
                    weighted(o, k, true, n_in, &mut self.env, x_slot)
                }
                Some(Defuzzifier::WeightedSum(k)) => {
                    weighted(o, k, false, n_in, &mut self.env, x_slot)
                }
                Some(d) => {
                    let COut {
                        terms,
                        act,
                        scratch,
                        agg,
                        min,
                        max,
                        ..
                    } = o;
                    integrate::defuzzify(d, terms, act, *agg, *min, *max, scratch)
                }
            }
        };
        let o = &mut self.outs[oi];
        if o.lock_range {
            result = op::max(o.min, op::min(o.max, result));
            if result.is_nan() {
                result = f64::NAN;
            }
        }
        o.value = result;
        self.env[n_in + oi] = result;
    }
}

/// Whether an output may merge repeated activations of a term into one at
/// the highest degree without changing any result. With Maximum
/// aggregation, `max(imp(μ, d₁), imp(μ, d₂)) = imp(μ, max(d₁, d₂))` for
/// Minimum and AlgebraicProduct implication, bit for bit (both are
/// monotone in `d` in floating point), and a term's activation degree and
/// the weighted defuzzifiers' grouped weights are that same maximum.
/// Every other case keeps each activation: centre of sums adds them up,
/// other S-norms are not idempotent, and no aggregation means sums.
/// Other implications are not merged for integral defuzzifiers: their
/// floating-point forms need not be monotone.
fn merges(agg: Option<SNorm>, d: Option<Defuzzifier>, imp: Option<TNorm>) -> bool {
    agg == Some(SNorm::Maximum)
        && match d {
            None | Some(Defuzzifier::WeightedAverage(_) | Defuzzifier::WeightedSum(_)) => true,
            Some(Defuzzifier::CenterOfSums(_)) => false,
            Some(_) => matches!(imp, Some(TNorm::Minimum | TNorm::AlgebraicProduct)),
        }
}

/// Degree of `term` in an output's fuzzy result so far (fuzzylite
/// `Aggregated::activationDegree`): aggregation of the matching entries.
fn activation_degree(o: &COut, term: u32) -> f64 {
    let mut result = 0.0;
    for a in &o.act {
        if a.term == term {
            result = match o.agg {
                Some(s) => s.compute(result, a.degree),
                None => result + a.degree,
            };
        }
    }
    result
}

/// Weighted average / sum over activated terms; with an aggregation set,
/// repeated terms are first grouped (degree = aggregation of their degrees).
fn weighted(
    o: &COut,
    kind: WeightedKind,
    average: bool,
    n_in: usize,
    env: &mut [f64],
    x_slot: usize,
) -> f64 {
    let kind = match kind {
        WeightedKind::Automatic => {
            let first = &o.terms[o.act[0].term as usize].term;
            if is_monotonic(first) {
                WeightedKind::Tsukamoto
            } else {
                WeightedKind::TakagiSugeno
            }
        }
        k => k,
    };
    let mut sum = 0.0;
    let mut weights = 0.0;
    for (i, a) in o.act.iter().enumerate() {
        let w = if o.agg.is_some() {
            if o.act[..i].iter().any(|b| b.term == a.term) {
                continue;
            }
            activation_degree(o, a.term)
        } else {
            a.degree
        };
        let t = &o.terms[a.term as usize];
        let z = match kind {
            WeightedKind::Tsukamoto => tsukamoto(&t.term, t.height, w, o.min, o.max),
            _ => match (&t.term, &t.formula) {
                (Term::Constant { value }, _) | (Term::Singleton { value }, _) => *value,
                (Term::Linear { coefficients }, _) => term::linear(coefficients, &env[..n_in]),
                (Term::Function(_), Some(f)) => {
                    env[x_slot] = w;
                    function::run(f, env)
                }
                (other, _) => t.height * other.membership(w),
            },
        };
        sum += w * z;
        weights += w;
    }
    if average {
        sum / weights
    } else {
        sum
    }
}

pub(crate) fn is_monotonic(t: &Term) -> bool {
    matches!(
        t,
        Term::Ramp { .. }
            | Term::Sigmoid { .. }
            | Term::SShape { .. }
            | Term::ZShape { .. }
            | Term::Concave { .. }
    )
}

/// The x at which a monotonic term's membership equals `w` (Tsukamoto).
///
/// A sigmoid is inverted as fuzzylite 7 does, without clamping: a degree
/// within about 1e-6 of 1 gives an x beyond the output's range and a degree
/// of exactly 1 gives ±∞ (fuzzylite 6 and earlier fuzzynav returned the
/// range's end instead). Use a ramp where a bounded answer matters.
pub(crate) fn tsukamoto(t: &Term, height: f64, w: f64, _min: f64, _max: f64) -> f64 {
    let y = w / height;
    match *t {
        Term::Ramp { start, end } => start + (end - start) * y.clamp(0.0, 1.0),
        Term::Sigmoid { inflection, slope } => inflection + (1.0 / y - 1.0).ln() / -slope,
        Term::SShape { start, end } => {
            let d = end - start;
            if y <= 0.5 {
                start + d * (y / 2.0).sqrt()
            } else {
                end - d * ((1.0 - y) / 2.0).sqrt()
            }
        }
        Term::ZShape { start, end } => {
            let d = end - start;
            if y <= 0.5 {
                end - d * (y / 2.0).sqrt()
            } else {
                start + d * ((1.0 - y) / 2.0).sqrt()
            }
        }
        Term::Concave { inflection, end } => {
            if inflection <= end {
                2.0 * end - inflection - (end - inflection) / y
            } else {
                (inflection - end) / y - inflection + 2.0 * end
            }
        }
        _ => t.membership(w) * height,
    }
}

#[allow(clippy::too_many_arguments)]
fn emit(
    e: &Expression,
    engine: &Engine,
    in_offset: &[usize],
    ops: &mut Vec<ROp>,
    hedges: &mut Vec<Hedge>,
    depth: &mut usize,
    max_depth: &mut usize,
    needs_and: &mut bool,
    needs_or: &mut bool,
) {
    match e {
        Expression::Proposition(p) => {
            let h0 = hedges.len() as u32;
            let op = match &p.term {
                None => {
                    // `is [h…] any`: any gives 1, then the other hedges.
                    let rest = &p.hedges[..p.hedges.len().saturating_sub(1)];
                    hedges.extend(rest.iter().rev().copied());
                    ROp::Any {
                        h0,
                        h1: hedges.len() as u32,
                    }
                }
                Some(t) => {
                    hedges.extend(p.hedges.iter().rev().copied());
                    let h1 = hedges.len() as u32;
                    if let Some(i) = engine.input_index(&p.variable) {
                        let ti = engine.inputs()[i]
                            .terms
                            .iter()
                            .position(|x| &x.name == t)
                            .expect("checked");
                        ROp::Input {
                            mu: (in_offset[i] + ti) as u32,
                            h0,
                            h1,
                        }
                    } else {
                        let oi = engine.output_index(&p.variable).expect("checked");
                        let ti = engine.outputs()[oi]
                            .terms
                            .iter()
                            .position(|x| &x.name == t)
                            .expect("checked");
                        ROp::Output {
                            out: oi as u32,
                            term: ti as u32,
                            h0,
                            h1,
                        }
                    }
                }
            };
            ops.push(op);
            *depth += 1;
            *max_depth = (*max_depth).max(*depth);
        }
        Expression::And(a, b) | Expression::Or(a, b) => {
            emit(
                a, engine, in_offset, ops, hedges, depth, max_depth, needs_and, needs_or,
            );
            emit(
                b, engine, in_offset, ops, hedges, depth, max_depth, needs_and, needs_or,
            );
            if matches!(e, Expression::And(..)) {
                *needs_and = true;
                ops.push(ROp::And);
            } else {
                *needs_or = true;
                ops.push(ROp::Or);
            }
            *depth -= 1;
        }
        Expression::Not(a) => {
            emit(
                a, engine, in_offset, ops, hedges, depth, max_depth, needs_and, needs_or,
            );
            ops.push(ROp::Not);
        }
    }
}

/// The flat form of a rule's postfix `body`, with its propositions appended
/// to `lits`: only input propositions (any hedges, at most one `NOT` each)
/// joined by one operator that is exact in any order — `and` under
/// Minimum or `or` under Maximum. `None` otherwise (the stack runs it).
fn flatten(
    body: &[ROp],
    conj: Option<TNorm>,
    disj: Option<SNorm>,
    lits: &mut Vec<Lit>,
) -> Option<Flat> {
    let l0 = lits.len();
    let mut or = None;
    let mut ok = true;
    let mut last_input = false;
    for o in body {
        match *o {
            ROp::Input { mu, h0, h1 } => {
                lits.push(Lit {
                    mu,
                    h0,
                    h1,
                    not: false,
                });
                last_input = true;
                continue;
            }
            ROp::Not if last_input => {
                let l = lits.last_mut().expect("an input was pushed");
                if l.not {
                    ok = false;
                }
                l.not = true;
                continue;
            }
            ROp::And if conj == Some(TNorm::Minimum) && or != Some(true) => or = Some(false),
            ROp::Or if disj == Some(SNorm::Maximum) && or != Some(false) => or = Some(true),
            _ => ok = false,
        }
        last_input = false;
    }
    if !ok {
        lits.truncate(l0);
        return None;
    }
    Some(Flat {
        or: or == Some(true),
        l0: l0 as u32,
        l1: lits.len() as u32,
    })
}

#[cfg(test)]
mod tests {
    //! The fast paths (flat rules, merged activations, the merged sweep)
    //! against the reference paths, on the pilot's rule bases, every
    //! fuzzylite conformance engine and random rule bases.
    use super::Program;
    use crate::{Defuzzifier, Engine, Resolution};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Same value: equal, both NaN, or (for exact integration) within
    /// `tol` of each other.
    fn same(a: f64, b: f64, tol: f64) -> bool {
        a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() <= tol
    }

    /// Evaluates `e` fast and by the reference paths on `n` random inputs
    /// (a tenth of them outside the ranges) and asserts the same outputs:
    /// bit for bit where `exact_tol` is 0.
    fn compare(name: &str, e: &Engine, n: usize, seed: u64, tol_of: &dyn Fn(usize) -> f64) {
        let mut fast = Program::compile(e).unwrap();
        let mut reference = Program::compile(e).unwrap().reference();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n_in = e.inputs().len();
        let mut x = vec![0.0; n_in];
        let (mut a, mut b) = (vec![0.0; e.outputs().len()], vec![0.0; e.outputs().len()]);
        for row in 0..n {
            for (xi, v) in x.iter_mut().zip(e.inputs()) {
                let (lo, hi) = (v.minimum, v.maximum);
                let w = if row % 10 == 9 { 0.2 * (hi - lo) } else { 0.0 };
                *xi = rng.gen_range(lo - w..=hi + w);
            }
            fast.run(&x, &mut a);
            reference.run(&x, &mut b);
            for (k, (&fa, &rb)) in a.iter().zip(&b).enumerate() {
                assert!(
                    same(fa, rb, tol_of(k)),
                    "{name}: output {} at {x:?}: fast {fa}, reference {rb}",
                    e.outputs()[k].name
                );
            }
        }
    }

    /// Exact integration: rounding differs between the two sweeps, by
    /// far less than 1e-9 of the output's range.
    fn exact_tol(e: &Engine) -> impl Fn(usize) -> f64 + '_ {
        |k| {
            let o = &e.outputs()[k];
            1e-9 * (o.maximum - o.minimum).abs().max(1.0)
        }
    }

    fn with_resolution(mut e: Engine, r: Resolution) -> Engine {
        for o in e.outputs_mut() {
            if let Some(d) = o.defuzzifier {
                if d.resolution().is_some() {
                    o.defuzzifier = Defuzzifier::integral(d.kind(), r);
                }
            }
        }
        e
    }

    #[test]
    fn pilot_rule_bases_fast_equals_reference() {
        for (name, text) in [
            ("tracing", include_str!("../../../controllers/tracing.fcl")),
            (
                "avoidance",
                include_str!("../../../controllers/avoidance.fcl"),
            ),
            ("weight", include_str!("../../../controllers/weight.fcl")),
        ] {
            // FCL's COG is the exact centroid.
            let e = crate::fcl::parse(text).unwrap();
            compare(name, &e, 3000, 7, &exact_tol(&e));
            // Sampled as fuzzylite would: bit for bit.
            let e = with_resolution(e, Resolution::Samples(100));
            compare(name, &e, 500, 8, &|_| 0.0);
        }
    }

    #[test]
    fn conformance_engines_fast_equals_reference() {
        let Some(dir) = crate::conformance::for_test("fuzzylite") else {
            return;
        };
        let files = crate::conformance::files(&dir, "fll").unwrap();
        assert!(files.len() > 20, "too few engines in {}", dir.display());
        for (i, path) in files.iter().enumerate() {
            let e = crate::fll::read_file(path).unwrap();
            let name = path.display().to_string();
            // fuzzylite sampling: merging and flat rules change no bit.
            compare(&name, &e, 200, i as u64, &|_| 0.0);
            let all_pl = e.outputs().iter().all(|o| {
                o.defuzzifier.is_none_or(|d| d.resolution().is_none())
                    || o.terms.iter().all(|t| t.term.is_piecewise_linear())
            });
            if all_pl {
                let e = with_resolution(e, Resolution::Exact);
                compare(&name, &e, 200, 100 + i as u64, &exact_tol(&e));
            }
        }
    }

    /// A random rule base: piecewise-linear terms of every kind, rules with
    /// `and`, `or`, `not`, hedges and repeated conclusions, Mamdani or
    /// Larsen, under each exact integral defuzzifier.
    fn random_engine(rng: &mut ChaCha8Rng, defuzz: Defuzzifier) -> Engine {
        let term = |rng: &mut ChaCha8Rng, lo: f64, hi: f64| -> String {
            let mut p: Vec<f64> = (0..4).map(|_| rng.gen_range(lo..hi)).collect();
            p.sort_by(f64::total_cmp);
            match rng.gen_range(0..5) {
                0 => format!("Triangle {} {} {}", p[0], p[1], p[3]),
                1 => format!("Trapezoid {} {} {} {}", p[0], p[1], p[2], p[3]),
                2 => format!("Rectangle {} {}", p[0], p[2]),
                3 => format!("Ramp {} {}", p[1], p[3]),
                _ => format!(
                    "Discrete {} 0 {} {} {} {} {} 0",
                    p[0],
                    p[1],
                    rng.gen_range(0.0..1.0),
                    p[2],
                    rng.gen_range(0.0..1.0),
                    p[3]
                ),
            }
        };
        let n_in = rng.gen_range(1..4);
        let n_terms = rng.gen_range(2..6);
        let mut fll = String::from("Engine: random\n");
        for i in 0..n_in {
            fll += &format!("InputVariable: in{i}\n  range: 0 10\n");
            for t in 0..n_terms {
                fll += &format!("  term: t{t} {}\n", term(rng, -1.0, 11.0));
            }
        }
        let n_out_terms = rng.gen_range(2..7);
        fll += "OutputVariable: out\n  range: 0 10\n  aggregation: Maximum\n";
        fll += "  defuzzifier: Centroid 100\n  default: nan\n";
        for t in 0..n_out_terms {
            fll += &format!("  term: o{t} {}\n", term(rng, -1.0, 11.0));
        }
        let larsen = rng.gen_bool(0.5);
        fll += &format!(
            "RuleBlock: rules\n  conjunction: Minimum\n  disjunction: Maximum\n  implication: {}\n  activation: General\n",
            if larsen { "AlgebraicProduct" } else { "Minimum" }
        );
        // Now and then more rules than one 64-bit word of a rule bitset.
        let n_rules = if rng.gen_bool(0.15) {
            rng.gen_range(65..150)
        } else {
            rng.gen_range(3..20)
        };
        for _ in 0..n_rules {
            let prop = |rng: &mut ChaCha8Rng| {
                let hedge = ["", "not ", "very ", "somewhat "][rng.gen_range(0..4)];
                format!(
                    "in{} is {hedge}t{}",
                    rng.gen_range(0..n_in),
                    rng.gen_range(0..n_terms)
                )
            };
            let mut ante = prop(rng);
            for _ in 0..rng.gen_range(0..3) {
                let op = ["and", "or"][rng.gen_range(0..2)];
                ante = format!("{ante} {op} {}", prop(rng));
            }
            if rng.gen_bool(0.2) {
                ante = format!("not ({ante})");
            }
            fll += &format!(
                "  rule: if {ante} then out is o{}\n",
                rng.gen_range(0..n_out_terms)
            );
        }
        let mut e = crate::fll::parse(&fll).unwrap_or_else(|err| panic!("{err}\n{fll}"));
        e.outputs_mut()[0].defuzzifier = Some(defuzz);
        e
    }

    #[test]
    fn shapes_equal_term_membership_bit_for_bit() {
        use super::Shape;
        use crate::Term;
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let eps = crate::op::MACHEPS;
        for case in 0..2000 {
            let mut p: Vec<f64> = (0..4).map(|_| rng.gen_range(-50.0..50.0)).collect();
            p.sort_by(f64::total_cmp);
            if case % 5 == 0 {
                p[1] = p[0]; // shoulders and degenerate sides
            }
            if case % 7 == 0 {
                p[3] = p[2];
            }
            if case % 11 == 0 {
                p[0] = f64::NEG_INFINITY;
            }
            if case % 13 == 0 {
                p[3] = f64::INFINITY;
            }
            for term in [
                Term::Triangle {
                    a: p[0],
                    b: p[1],
                    c: p[3],
                },
                Term::Trapezoid {
                    a: p[0],
                    b: p[1],
                    c: p[2],
                    d: p[3],
                },
            ] {
                let shape = Shape::of(&term);
                // Random points, every vertex, and points within and just
                // outside the tolerance around it.
                let mut xs: Vec<f64> = (0..20).map(|_| rng.gen_range(-60.0..60.0)).collect();
                for &v in p.iter().filter(|v| v.is_finite()) {
                    for off in [0.0, 0.5 * eps, -0.5 * eps, eps, -eps, 2.0 * eps, -2.0 * eps] {
                        xs.push(v + off);
                    }
                }
                for x in xs {
                    let want = term.membership(x);
                    let got = shape.membership(x).unwrap();
                    assert_eq!(got.to_bits(), want.to_bits(), "{term:?} at {x}");
                }
                assert!(shape.membership(f64::INFINITY).is_none());
            }
        }
    }

    #[test]
    fn random_rule_bases_fast_equals_reference() {
        use crate::DefuzzifierKind as K;
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for case in 0..120 {
            let kind = [
                K::Centroid,
                K::Bisector,
                K::MeanOfMaximum,
                K::SmallestOfMaximum,
                K::LargestOfMaximum,
                K::CenterOfSums,
            ][case % 6];
            let d = Defuzzifier::integral(kind, Resolution::Exact).unwrap();
            let e = random_engine(&mut rng, d);
            compare(
                &format!("random {case} ({kind:?})"),
                &e,
                100,
                case as u64,
                &|_| 1e-8,
            );
            let d = Defuzzifier::integral(kind, Resolution::Samples(200)).unwrap();
            let mut e = e;
            e.outputs_mut()[0].defuzzifier = Some(d);
            compare(
                &format!("random {case} ({kind:?}, sampled)"),
                &e,
                50,
                case as u64,
                &|_| 0.0,
            );
        }
    }
}
