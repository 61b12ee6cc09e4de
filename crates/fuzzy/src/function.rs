//! Formulas for fuzzylite's `Function` term: a small arithmetic language.
//!
//! Grammar, from loosest to tightest: `or`; `and`; comparisons
//! (`==`, `!=`, `<`, `<=`, `>`, `>=`; true is 1); `+`, `-`; `*`, `/`, `%`;
//! unary `-`, `+`, `!`; `^` (right-associative); then numbers, names,
//! `name(args…)` and parentheses. Names are `x` (the value the term is
//! evaluated at), `pi`, `e`, or the engine's variables. One-argument
//! functions: sin, cos, tan, asin, acos, atan, sinh, cosh, tanh, exp, log,
//! log10, log2, sqrt, fabs, abs, floor, ceil, round; two-argument: pow,
//! atan2, fmod, min, max.
//!
//! Parsing builds a tree; the engine compiles it to a flat stack program with
//! variable slots so evaluating it allocates nothing.

use std::fmt;
use thiserror::Error;

/// A formula syntax error, with its byte offset in the formula text.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("at column {column} of `{text}`: {message}")]
pub struct FormulaError {
    /// The formula.
    pub text: String,
    /// 1-based column.
    pub column: usize,
    /// What was found and expected.
    pub message: String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Fn1 {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    Ln,
    Log10,
    Log2,
    Sqrt,
    Abs,
    Floor,
    Ceil,
    Round,
    Neg,
    LogicalNot,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Fn2 {
    Add,
    Sub,
    Mul,
    Div,
    Rem,
    Pow,
    Atan2,
    Min,
    Max,
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
    And,
    Or,
}

#[derive(Debug, Clone, PartialEq)]
enum Node {
    Num(f64),
    Var(String),
    Call1(Fn1, Box<Node>),
    Call2(Fn2, Box<Node>, Box<Node>),
}

/// A parsed formula (keeps its source text for writing back).
#[derive(Debug, Clone, PartialEq)]
pub struct Formula {
    text: String,
    root: Node,
}

impl fmt::Display for Formula {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

/// One instruction of a compiled formula.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum FOp {
    Num(f64),
    /// Slot into the evaluation environment (see the engine's program).
    Slot(usize),
    Call1(Fn1),
    Call2(Fn2),
}

/// Largest evaluation stack a compiled formula may need.
pub(crate) const MAX_STACK: usize = 64;

impl Formula {
    /// Parses formula text.
    pub fn parse(text: &str) -> Result<Formula, FormulaError> {
        let mut p = Parser {
            text,
            bytes: text.as_bytes(),
            pos: 0,
            depth: 0,
        };
        let root = p.expr_or()?;
        p.skip_ws();
        if p.pos < p.bytes.len() {
            return Err(p.error("unexpected text after the end of the formula"));
        }
        Ok(Formula {
            text: text.trim().to_string(),
            root,
        })
    }

    /// The formula's text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// Names the formula reads, excluding `x`, `pi` and `e`, deduplicated.
    pub fn variables(&self) -> Vec<String> {
        fn walk(n: &Node, out: &mut Vec<String>) {
            match n {
                Node::Num(_) => {}
                Node::Var(v) => {
                    if !out.contains(v) {
                        out.push(v.clone())
                    }
                }
                Node::Call1(_, a) => walk(a, out),
                Node::Call2(_, a, b) => {
                    walk(a, out);
                    walk(b, out)
                }
            }
        }
        let mut out = Vec::new();
        walk(&self.root, &mut out);
        out
    }

    /// Evaluates with `x` bound and every other variable resolved by `lookup`
    /// (return NaN for unknown names).
    pub fn eval_with(&self, x: f64, lookup: &dyn Fn(&str) -> f64) -> f64 {
        fn ev(n: &Node, x: f64, lookup: &dyn Fn(&str) -> f64) -> f64 {
            match n {
                Node::Num(v) => *v,
                Node::Var(name) if name == "x" => x,
                Node::Var(name) => lookup(name),
                Node::Call1(f, a) => call1(*f, ev(a, x, lookup)),
                Node::Call2(f, a, b) => call2(*f, ev(a, x, lookup), ev(b, x, lookup)),
            }
        }
        ev(&self.root, x, lookup)
    }

    /// Evaluates with only `x` bound (other variables are NaN).
    pub fn eval_x(&self, x: f64) -> f64 {
        self.eval_with(x, &|_| f64::NAN)
    }

    /// Compiles to a stack program; `slot` maps a variable name (never `x`)
    /// to its environment slot, `x_slot` is the slot of `x`.
    pub(crate) fn compile(
        &self,
        x_slot: usize,
        slot: &dyn Fn(&str) -> Option<usize>,
    ) -> Result<Vec<FOp>, String> {
        fn emit(
            n: &Node,
            x_slot: usize,
            slot: &dyn Fn(&str) -> Option<usize>,
            out: &mut Vec<FOp>,
            depth: usize,
            max: &mut usize,
        ) -> Result<(), String> {
            *max = (*max).max(depth + 1);
            match n {
                Node::Num(v) => out.push(FOp::Num(*v)),
                Node::Var(name) if name == "x" => out.push(FOp::Slot(x_slot)),
                Node::Var(name) => match slot(name) {
                    Some(s) => out.push(FOp::Slot(s)),
                    None => return Err(name.clone()),
                },
                Node::Call1(f, a) => {
                    emit(a, x_slot, slot, out, depth, max)?;
                    out.push(FOp::Call1(*f));
                }
                Node::Call2(f, a, b) => {
                    emit(a, x_slot, slot, out, depth, max)?;
                    emit(b, x_slot, slot, out, depth + 1, max)?;
                    out.push(FOp::Call2(*f));
                }
            }
            Ok(())
        }
        let mut out = Vec::new();
        let mut max = 0;
        emit(&self.root, x_slot, slot, &mut out, 0, &mut max)?;
        if max > MAX_STACK {
            return Err(format!("formula too deep (stack {max} > {MAX_STACK})"));
        }
        Ok(out)
    }
}

/// Runs a compiled formula over `env` with a fixed stack (no allocation).
#[inline]
pub(crate) fn run(ops: &[FOp], env: &[f64]) -> f64 {
    let mut stack = [0.0f64; MAX_STACK];
    let mut sp = 0usize;
    for op in ops {
        match *op {
            FOp::Num(v) => {
                stack[sp] = v;
                sp += 1;
            }
            FOp::Slot(s) => {
                stack[sp] = env[s];
                sp += 1;
            }
            FOp::Call1(f) => stack[sp - 1] = call1(f, stack[sp - 1]),
            FOp::Call2(f) => {
                sp -= 1;
                stack[sp - 1] = call2(f, stack[sp - 1], stack[sp]);
            }
        }
    }
    if sp == 0 {
        f64::NAN
    } else {
        stack[sp - 1]
    }
}

fn truth(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

fn call1(f: Fn1, a: f64) -> f64 {
    match f {
        Fn1::Sin => a.sin(),
        Fn1::Cos => a.cos(),
        Fn1::Tan => a.tan(),
        Fn1::Asin => a.asin(),
        Fn1::Acos => a.acos(),
        Fn1::Atan => a.atan(),
        Fn1::Sinh => a.sinh(),
        Fn1::Cosh => a.cosh(),
        Fn1::Tanh => a.tanh(),
        Fn1::Exp => a.exp(),
        Fn1::Ln => a.ln(),
        Fn1::Log10 => a.log10(),
        Fn1::Log2 => a.log2(),
        Fn1::Sqrt => a.sqrt(),
        Fn1::Abs => a.abs(),
        Fn1::Floor => a.floor(),
        Fn1::Ceil => a.ceil(),
        Fn1::Round => a.round(),
        Fn1::Neg => -a,
        Fn1::LogicalNot => truth(a == 0.0),
    }
}

fn call2(f: Fn2, a: f64, b: f64) -> f64 {
    match f {
        Fn2::Add => a + b,
        Fn2::Sub => a - b,
        Fn2::Mul => a * b,
        Fn2::Div => a / b,
        Fn2::Rem => a % b,
        Fn2::Pow => a.powf(b),
        Fn2::Atan2 => a.atan2(b),
        Fn2::Min => a.min(b),
        Fn2::Max => a.max(b),
        Fn2::Eq => truth(a == b),
        Fn2::Ne => truth(a != b),
        Fn2::Lt => truth(a < b),
        Fn2::Le => truth(a <= b),
        Fn2::Gt => truth(a > b),
        Fn2::Ge => truth(a >= b),
        Fn2::And => truth(a != 0.0 && b != 0.0),
        Fn2::Or => truth(a != 0.0 || b != 0.0),
    }
}

struct Parser<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
    depth: usize,
}

impl Parser<'_> {
    fn error(&self, message: impl Into<String>) -> FormulaError {
        FormulaError {
            text: self.text.to_string(),
            column: self.pos + 1,
            message: message.into(),
        }
    }
    fn skip_ws(&mut self) {
        while self.pos < self.bytes.len() && self.bytes[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
    }
    fn eat(&mut self, s: &str) -> bool {
        self.skip_ws();
        if self.text[self.pos..].starts_with(s) {
            self.pos += s.len();
            true
        } else {
            false
        }
    }
    fn eat_word(&mut self, w: &str) -> bool {
        self.skip_ws();
        let rest = &self.bytes[self.pos..];
        if rest.len() >= w.len()
            && rest[..w.len()].eq_ignore_ascii_case(w.as_bytes())
            && !rest
                .get(w.len())
                .is_some_and(|c| c.is_ascii_alphanumeric() || *c == b'_')
        {
            self.pos += w.len();
            true
        } else {
            false
        }
    }
    fn enter(&mut self) -> Result<(), FormulaError> {
        self.depth += 1;
        if self.depth > 200 {
            Err(self.error("formula nested too deeply"))
        } else {
            Ok(())
        }
    }
    fn expr_or(&mut self) -> Result<Node, FormulaError> {
        self.enter()?;
        let mut l = self.expr_and()?;
        while self.eat("||") || self.eat_word("or") {
            let r = self.expr_and()?;
            l = Node::Call2(Fn2::Or, Box::new(l), Box::new(r));
        }
        self.depth -= 1;
        Ok(l)
    }
    fn expr_and(&mut self) -> Result<Node, FormulaError> {
        let mut l = self.expr_cmp()?;
        while self.eat("&&") || self.eat_word("and") {
            let r = self.expr_cmp()?;
            l = Node::Call2(Fn2::And, Box::new(l), Box::new(r));
        }
        Ok(l)
    }
    fn expr_cmp(&mut self) -> Result<Node, FormulaError> {
        let mut l = self.expr_add()?;
        loop {
            let f = if self.eat("==") {
                Fn2::Eq
            } else if self.eat("!=") {
                Fn2::Ne
            } else if self.eat("<=") {
                Fn2::Le
            } else if self.eat(">=") {
                Fn2::Ge
            } else if self.eat("<") {
                Fn2::Lt
            } else if self.eat(">") {
                Fn2::Gt
            } else {
                return Ok(l);
            };
            let r = self.expr_add()?;
            l = Node::Call2(f, Box::new(l), Box::new(r));
        }
    }
    fn expr_add(&mut self) -> Result<Node, FormulaError> {
        let mut l = self.expr_mul()?;
        loop {
            let f = if self.eat("+") {
                Fn2::Add
            } else if self.eat("-") {
                Fn2::Sub
            } else {
                return Ok(l);
            };
            let r = self.expr_mul()?;
            l = Node::Call2(f, Box::new(l), Box::new(r));
        }
    }
    fn expr_mul(&mut self) -> Result<Node, FormulaError> {
        let mut l = self.expr_unary()?;
        loop {
            let f = if self.eat("*") {
                Fn2::Mul
            } else if self.eat("/") {
                Fn2::Div
            } else if self.eat("%") {
                Fn2::Rem
            } else {
                return Ok(l);
            };
            let r = self.expr_unary()?;
            l = Node::Call2(f, Box::new(l), Box::new(r));
        }
    }
    fn expr_unary(&mut self) -> Result<Node, FormulaError> {
        self.enter()?;
        let n = if self.eat("-") {
            Node::Call1(Fn1::Neg, Box::new(self.expr_unary()?))
        } else if self.eat("+") {
            self.expr_unary()?
        } else if self.eat("!") {
            Node::Call1(Fn1::LogicalNot, Box::new(self.expr_unary()?))
        } else {
            self.expr_pow()?
        };
        self.depth -= 1;
        Ok(n)
    }
    fn expr_pow(&mut self) -> Result<Node, FormulaError> {
        let base = self.atom()?;
        if self.eat("^") {
            let exp = self.expr_unary()?;
            return Ok(Node::Call2(Fn2::Pow, Box::new(base), Box::new(exp)));
        }
        Ok(base)
    }
    fn atom(&mut self) -> Result<Node, FormulaError> {
        self.skip_ws();
        let start = self.pos;
        let Some(&c) = self.bytes.get(self.pos) else {
            return Err(self.error("expected a number, name or `(`, found the end"));
        };
        if c == b'(' {
            self.pos += 1;
            let n = self.expr_or()?;
            if !self.eat(")") {
                return Err(self.error("expected `)`"));
            }
            return Ok(n);
        }
        if c.is_ascii_digit() || c == b'.' {
            while self.pos < self.bytes.len()
                && (self.bytes[self.pos].is_ascii_digit() || self.bytes[self.pos] == b'.')
            {
                self.pos += 1;
            }
            if self.pos < self.bytes.len() && (self.bytes[self.pos] | 0x20) == b'e' {
                let save = self.pos;
                self.pos += 1;
                if self.pos < self.bytes.len()
                    && (self.bytes[self.pos] == b'+' || self.bytes[self.pos] == b'-')
                {
                    self.pos += 1;
                }
                if self.pos < self.bytes.len() && self.bytes[self.pos].is_ascii_digit() {
                    while self.pos < self.bytes.len() && self.bytes[self.pos].is_ascii_digit() {
                        self.pos += 1;
                    }
                } else {
                    self.pos = save;
                }
            }
            let s = &self.text[start..self.pos];
            return s.parse::<f64>().map(Node::Num).map_err(|_| {
                self.pos = start;
                self.error(format!("`{s}` is not a number"))
            });
        }
        if c.is_ascii_alphabetic() || c == b'_' {
            while self.pos < self.bytes.len()
                && (self.bytes[self.pos].is_ascii_alphanumeric()
                    || self.bytes[self.pos] == b'_'
                    || self.bytes[self.pos] == b'.')
            {
                self.pos += 1;
            }
            let name = &self.text[start..self.pos];
            if self.eat("(") {
                let a = self.expr_or()?;
                let lower = name.to_ascii_lowercase();
                let f1 = match lower.as_str() {
                    "sin" => Some(Fn1::Sin),
                    "cos" => Some(Fn1::Cos),
                    "tan" => Some(Fn1::Tan),
                    "asin" => Some(Fn1::Asin),
                    "acos" => Some(Fn1::Acos),
                    "atan" => Some(Fn1::Atan),
                    "sinh" => Some(Fn1::Sinh),
                    "cosh" => Some(Fn1::Cosh),
                    "tanh" => Some(Fn1::Tanh),
                    "exp" => Some(Fn1::Exp),
                    "log" | "ln" => Some(Fn1::Ln),
                    "log10" => Some(Fn1::Log10),
                    "log2" => Some(Fn1::Log2),
                    "sqrt" => Some(Fn1::Sqrt),
                    "fabs" | "abs" => Some(Fn1::Abs),
                    "floor" => Some(Fn1::Floor),
                    "ceil" => Some(Fn1::Ceil),
                    "round" => Some(Fn1::Round),
                    _ => None,
                };
                if let Some(f) = f1 {
                    if !self.eat(")") {
                        return Err(self.error(format!("expected `)` closing `{name}(`")));
                    }
                    return Ok(Node::Call1(f, Box::new(a)));
                }
                let f2 = match lower.as_str() {
                    "pow" => Fn2::Pow,
                    "atan2" => Fn2::Atan2,
                    "fmod" => Fn2::Rem,
                    "min" => Fn2::Min,
                    "max" => Fn2::Max,
                    _ => {
                        self.pos = start;
                        return Err(self.error(format!("unknown function `{name}`")));
                    }
                };
                if !self.eat(",") {
                    return Err(self.error(format!("expected `,` in `{name}(a, b)`")));
                }
                let b = self.expr_or()?;
                if !self.eat(")") {
                    return Err(self.error(format!("expected `)` closing `{name}(`")));
                }
                return Ok(Node::Call2(f2, Box::new(a), Box::new(b)));
            }
            return Ok(match name {
                "pi" => Node::Num(std::f64::consts::PI),
                "e" => Node::Num(std::f64::consts::E),
                _ => Node::Var(name.to_string()),
            });
        }
        Err(self.error(format!(
            "expected a number, name or `(`, found `{}`",
            self.text[self.pos..].chars().next().unwrap_or(' ')
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_precedence_and_functions() {
        let f = Formula::parse("1 + 2 * 3 ^ 2 - fabs(-4) / 2").unwrap();
        assert_eq!(f.eval_x(0.0), 1.0 + 18.0 - 2.0);
        let g = Formula::parse("sin(x)/x").unwrap();
        assert!((g.eval_x(1.0) - 1f64.sin()).abs() < 1e-15);
        assert!(g.eval_x(0.0).is_nan());
        let h = Formula::parse("pow(2, 10) + max(x, 3) + -2^2").unwrap();
        assert_eq!(h.eval_x(5.0), 1024.0 + 5.0 - 4.0);
    }

    #[test]
    fn variables_and_compile() {
        let f = Formula::parse("fabs(outputFx-trueFx)").unwrap();
        assert_eq!(f.variables(), vec!["outputFx", "trueFx"]);
        let ops = f
            .compile(0, &|n| match n {
                "outputFx" => Some(1),
                "trueFx" => Some(2),
                _ => None,
            })
            .unwrap();
        assert_eq!(run(&ops, &[0.0, 0.25, 1.0]), 0.75);
        assert_eq!(f.compile(0, &|_| None), Err("outputFx".to_string()));
    }

    #[test]
    fn errors_name_the_column() {
        let e = Formula::parse("1 + * 2").unwrap_err();
        assert_eq!(e.column, 5);
        let e = Formula::parse("foo(1)").unwrap_err();
        assert!(e.message.contains("unknown function `foo`"), "{e}");
        assert!(Formula::parse("(1 + 2").is_err());
    }
}
