//! The compiled evaluation program: rules flattened to a postfix op list
//! over precomputed input memberships, outputs with preallocated buffers
//! of activated terms. Built once by `Engine::build`; `run` never allocates.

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

#[derive(Debug, Clone)]
struct CRule {
    op0: u32,
    op1: u32,
    /// Pure `and`-of-inputs rules under Minimum: range into `fast_mu`.
    fast: Option<(u32, u32)>,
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
    mu: Vec<f64>,
    ops: Vec<ROp>,
    hedges: Vec<Hedge>,
    concl: Vec<CConc>,
    rules: Vec<CRule>,
    blocks: Vec<CBlock>,
    outs: Vec<COut>,
    fast_mu: Vec<u32>,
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
                scratch: Scratch::default(),
            });
        }

        let mut ops = Vec::new();
        let mut hedges = Vec::new();
        let mut concl = Vec::new();
        let mut rules = Vec::new();
        let mut blocks = Vec::new();
        let mut max_depth = 1;
        let mut fast_mu: Vec<u32> = Vec::new();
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
                let body = &ops[op0 as usize..op1 as usize];
                let has_and = body.iter().any(|o| matches!(o, ROp::And));
                let pure = body.iter().all(|o| match o {
                    ROp::Input { h0, h1, .. } => h0 == h1,
                    ROp::And => true,
                    _ => false,
                });
                let fast =
                    (pure && (!has_and || b.conjunction == Some(TNorm::Minimum))).then(|| {
                        let f0 = fast_mu.len() as u32;
                        for o in body {
                            if let ROp::Input { mu, .. } = o {
                                fast_mu.push(*mu);
                            }
                        }
                        (f0, fast_mu.len() as u32)
                    });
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
            });
        }
        let mut per_out = vec![0usize; n_out];
        for c in &concl {
            per_out[c.out as usize] += 1;
        }
        for (o, &n) in outs.iter_mut().zip(&per_out) {
            o.act = Vec::with_capacity(n);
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
        let mu = vec![0.0; in_terms.len()];
        Ok(Program {
            n_in,
            env: vec![f64::NAN; n_in + n_out + 1],
            x_slot,
            in_enabled: inputs.iter().map(|v| v.enabled).collect(),
            in_lock: inputs
                .iter()
                .map(|v| v.lock_range.then_some((v.minimum, v.maximum)))
                .collect(),
            in_terms,
            mu,
            ops,
            hedges,
            concl,
            rules,
            blocks,
            outs,
            fast_mu,
            degrees: vec![0.0; max_rules],
            chosen: vec![false; max_rules],
        })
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
            self.mu[k] = if !self.in_enabled[t.input] {
                0.0
            } else {
                let x = self.env[t.input];
                match &t.formula {
                    Some(f) => {
                        self.env[self.x_slot] = x;
                        t.height * function::run(f, &self.env)
                    }
                    None => t.height * t.term.membership(x),
                }
            };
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

    fn antecedent(&self, r: usize, conj: TNorm, disj: SNorm) -> f64 {
        let rule = &self.rules[r];
        if let Some((f0, f1)) = rule.fast {
            // min is associative and (NaN-ignoring) order-free: same value
            // as the tree of pairwise conjunctions.
            let mut v = f64::NAN;
            for &m in &self.fast_mu[f0 as usize..f1 as usize] {
                v = crate::op::min(v, self.mu[m as usize]);
            }
            return v;
        }
        let mut stack = [0.0f64; STACK];
        let mut sp = 0usize;
        for k in rule.op0 as usize..rule.op1 as usize {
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

    fn degree(&mut self, r: usize, conj: TNorm, disj: SNorm) -> f64 {
        let w = self.rules[r].weight;
        w * self.antecedent(r, conj, disj)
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
            self.outs[c.out as usize].act.push(Activated {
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
            Activation::General => {
                for r in b.r0..b.r1 {
                    if self.rules[r].enabled {
                        let d = self.degree(r, conj, disj);
                        self.trigger(r, d, imp);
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
pub(crate) fn tsukamoto(t: &Term, height: f64, w: f64, min: f64, max: f64) -> f64 {
    let y = w / height;
    match *t {
        Term::Ramp { start, end } => start + (end - start) * y.clamp(0.0, 1.0),
        Term::Sigmoid { inflection, slope } => {
            if op::is_ge(y, 1.0) {
                if slope > 0.0 {
                    max
                } else {
                    min
                }
            } else if op::is_le(y, 0.0) {
                if slope > 0.0 {
                    min
                } else {
                    max
                }
            } else {
                inflection + (y / (1.0 - y)).ln() / slope
            }
        }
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
