//! Rules and their parser.
//!
//! Accepts the thesis/FCL style `IF (A is NS) AND (D is PB) THEN (St is NM)`
//! and the fuzzylite style `if A is NS and D is very PB then St is NM with
//! 0.5`: keywords in any case, `AND` binding tighter than `OR`, `NOT` before
//! a parenthesised expression or as a hedge after `is`, any number of hedges,
//! several conclusions joined by `and` or `,`, an optional `WITH w` weight
//! and a trailing `;`. Parsing is purely syntactic (hedge names are checked
//! against the registry); variable and term names are resolved, with
//! position, by [`crate::Engine::validate`].

use crate::hedge::Hedge;
use std::fmt;
use thiserror::Error;

/// A rule syntax error.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("column {column}: expected {expected}, found {found}")]
pub struct RuleParseError {
    /// 1-based character column in the rule text.
    pub column: usize,
    /// What was there (quoted token or "end of rule").
    pub found: String,
    /// What the parser wanted.
    pub expected: String,
}

/// `variable is [hedges] term` in an antecedent.
#[derive(Debug, Clone, PartialEq)]
pub struct Proposition {
    /// Variable name (input, or output of an earlier rule: chaining).
    pub variable: String,
    /// Hedges in written order (`very not X` → `[Very, Not]`; applied right to left).
    pub hedges: Vec<Hedge>,
    /// Term name; `None` only for `is any`.
    pub term: Option<String>,
    /// Byte offset of the variable name in the rule text.
    pub at: usize,
}

/// Antecedent expression tree.
#[derive(Debug, Clone, PartialEq)]
pub enum Expression {
    /// A leaf.
    Proposition(Proposition),
    /// Conjunction (the block's T-norm).
    And(Box<Expression>, Box<Expression>),
    /// Disjunction (the block's S-norm).
    Or(Box<Expression>, Box<Expression>),
    /// Complement of a sub-expression.
    Not(Box<Expression>),
}

/// `output is [hedges] term` in a consequent.
#[derive(Debug, Clone, PartialEq)]
pub struct Conclusion {
    /// Output variable name.
    pub variable: String,
    /// Hedges applied to the rule's activation degree (fuzzylite semantics).
    pub hedges: Vec<Hedge>,
    /// Term name.
    pub term: String,
    /// Byte offset of the variable name in the rule text.
    pub at: usize,
}

/// One rule: antecedent, conclusions, weight.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// The IF part.
    pub antecedent: Expression,
    /// The THEN part (at least one).
    pub conclusions: Vec<Conclusion>,
    /// Multiplies the activation degree (default 1).
    pub weight: f64,
    /// Disabled rules never fire.
    pub enabled: bool,
    /// The text the rule was parsed from (for error messages).
    pub source: String,
}

impl Rule {
    /// Parses one rule.
    pub fn parse(text: &str) -> Result<Rule, RuleParseError> {
        let tokens = lex(text)?;
        let mut p = P {
            text,
            tokens,
            i: 0,
            depth: 0,
        };
        p.keyword("if")?;
        let antecedent = p.or_expr()?;
        p.keyword("then")?;
        let mut conclusions = vec![p.conclusion()?];
        while p.peek_kw("and") || p.peek_sym(',') {
            p.i += 1;
            conclusions.push(p.conclusion()?);
        }
        let mut weight = 1.0;
        if p.peek_kw("with") {
            p.i += 1;
            weight = p.number()?;
            if !(0.0..=1.0).contains(&weight) {
                return Err(p.err_prev("a weight between 0 and 1"));
            }
        }
        if p.peek_sym(';') {
            p.i += 1;
        }
        if p.i < p.tokens.len() {
            return Err(p.err("end of rule"));
        }
        Ok(Rule {
            antecedent,
            conclusions,
            weight,
            enabled: true,
            source: text.trim().to_string(),
        })
    }
}

fn hedges_str(f: &mut fmt::Formatter<'_>, hedges: &[Hedge]) -> fmt::Result {
    for h in hedges {
        write!(f, "{} ", h.name())?;
    }
    Ok(())
}

impl fmt::Display for Proposition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} is ", self.variable)?;
        match &self.term {
            Some(t) => {
                hedges_str(f, &self.hedges)?;
                f.write_str(t)
            }
            None => match self.hedges.split_last() {
                Some((last, rest)) if *last == Hedge::Any => {
                    hedges_str(f, rest)?;
                    f.write_str(last.name())
                }
                _ => {
                    hedges_str(f, &self.hedges)?;
                    f.write_str("any")
                }
            },
        }
    }
}

impl fmt::Display for Expression {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Expression::Proposition(p) => p.fmt(f),
            Expression::And(a, b) => {
                let wrap = |e: &Expression| matches!(e, Expression::Or(..));
                write_wrapped(f, a, wrap(a))?;
                f.write_str(" and ")?;
                write_wrapped(f, b, wrap(b) || matches!(**b, Expression::And(..)))
            }
            Expression::Or(a, b) => {
                write_wrapped(f, a, false)?;
                f.write_str(" or ")?;
                write_wrapped(f, b, matches!(**b, Expression::Or(..)))
            }
            Expression::Not(e) => {
                f.write_str("not ")?;
                write_wrapped(f, e, true)
            }
        }
    }
}

fn write_wrapped(f: &mut fmt::Formatter<'_>, e: &Expression, wrap: bool) -> fmt::Result {
    if wrap {
        write!(f, "({e})")
    } else {
        write!(f, "{e}")
    }
}

impl fmt::Display for Conclusion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} is ", self.variable)?;
        hedges_str(f, &self.hedges)?;
        f.write_str(&self.term)
    }
}

/// fuzzylite style: `if A is NS and D is very PB then St is NM with 0.5`.
impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "if {} then ", self.antecedent)?;
        for (i, c) in self.conclusions.iter().enumerate() {
            if i > 0 {
                f.write_str(" and ")?;
            }
            write!(f, "{c}")?;
        }
        if self.weight != 1.0 {
            write!(f, " with {}", self.weight)?;
        }
        Ok(())
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Word(String),
    Num(f64),
    Sym(char),
}

fn lex(text: &str) -> Result<Vec<(Tok, usize)>, RuleParseError> {
    let mut out = Vec::new();
    let chars: Vec<(usize, char)> = text.char_indices().collect();
    let mut i = 0;
    while i < chars.len() {
        let (at, c) = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if "(),;".contains(c) {
            out.push((Tok::Sym(c), at));
            i += 1;
        } else if c.is_ascii_digit() || ((c == '-' || c == '+' || c == '.') && i + 1 < chars.len())
        {
            let start = i;
            i += 1;
            while i < chars.len()
                && (chars[i].1.is_ascii_alphanumeric() || ".+-".contains(chars[i].1))
            {
                i += 1;
            }
            let end = chars.get(i).map_or(text.len(), |c| c.0);
            let s = &text[at..end];
            match s.parse::<f64>() {
                Ok(v) => out.push((Tok::Num(v), at)),
                Err(_) => {
                    return Err(RuleParseError {
                        column: start + 1,
                        found: format!("`{s}`"),
                        expected: "a number".into(),
                    })
                }
            }
        } else if c.is_alphanumeric() || c == '_' {
            let start = at;
            while i < chars.len()
                && (chars[i].1.is_alphanumeric() || chars[i].1 == '_' || chars[i].1 == '.')
            {
                i += 1;
            }
            let end = chars.get(i).map_or(text.len(), |c| c.0);
            out.push((Tok::Word(text[start..end].to_string()), start));
        } else {
            return Err(RuleParseError {
                column: i + 1,
                found: format!("`{c}`"),
                expected: "a name, number or one of `( ) , ;`".into(),
            });
        }
    }
    Ok(out)
}

const KEYWORDS: [&str; 7] = ["if", "then", "is", "and", "or", "with", "not"];

struct P<'a> {
    text: &'a str,
    tokens: Vec<(Tok, usize)>,
    i: usize,
    depth: usize,
}

impl P<'_> {
    fn column(&self, at: usize) -> usize {
        self.text[..at].chars().count() + 1
    }
    fn describe(&self, i: usize) -> String {
        match self.tokens.get(i) {
            None => "end of rule".into(),
            Some((Tok::Word(w), _)) => format!("`{w}`"),
            Some((Tok::Num(n), _)) => format!("`{n}`"),
            Some((Tok::Sym(c), _)) => format!("`{c}`"),
        }
    }
    fn err_at(&self, i: usize, expected: &str) -> RuleParseError {
        let at = self.tokens.get(i).map_or(self.text.len(), |t| t.1);
        RuleParseError {
            column: self.column(at),
            found: self.describe(i),
            expected: expected.into(),
        }
    }
    fn err(&self, expected: &str) -> RuleParseError {
        self.err_at(self.i, expected)
    }
    fn err_prev(&self, expected: &str) -> RuleParseError {
        self.err_at(self.i.saturating_sub(1), expected)
    }
    fn peek_kw(&self, kw: &str) -> bool {
        matches!(self.tokens.get(self.i), Some((Tok::Word(w), _)) if w.eq_ignore_ascii_case(kw))
    }
    fn peek_sym(&self, c: char) -> bool {
        matches!(self.tokens.get(self.i), Some((Tok::Sym(s), _)) if *s == c)
    }
    fn keyword(&mut self, kw: &str) -> Result<(), RuleParseError> {
        if self.peek_kw(kw) {
            self.i += 1;
            Ok(())
        } else {
            Err(self.err(&format!("`{kw}`")))
        }
    }
    fn number(&mut self) -> Result<f64, RuleParseError> {
        match self.tokens.get(self.i) {
            Some((Tok::Num(v), _)) => {
                self.i += 1;
                Ok(*v)
            }
            _ => Err(self.err("a number")),
        }
    }
    fn name(&mut self, what: &str) -> Result<(String, usize), RuleParseError> {
        match self.tokens.get(self.i) {
            Some((Tok::Word(w), at)) if !KEYWORDS.iter().any(|k| w.eq_ignore_ascii_case(k)) => {
                let r = (w.clone(), *at);
                self.i += 1;
                Ok(r)
            }
            _ => Err(self.err(what)),
        }
    }
    fn or_expr(&mut self) -> Result<Expression, RuleParseError> {
        self.depth += 1;
        if self.depth > 100 {
            return Err(self.err("less deeply nested parentheses"));
        }
        let mut l = self.and_expr()?;
        while self.peek_kw("or") {
            self.i += 1;
            let r = self.and_expr()?;
            l = Expression::Or(Box::new(l), Box::new(r));
        }
        self.depth -= 1;
        Ok(l)
    }
    fn and_expr(&mut self) -> Result<Expression, RuleParseError> {
        let mut l = self.unary()?;
        while self.peek_kw("and") {
            self.i += 1;
            let r = self.unary()?;
            l = Expression::And(Box::new(l), Box::new(r));
        }
        Ok(l)
    }
    fn unary(&mut self) -> Result<Expression, RuleParseError> {
        if self.peek_kw("not") {
            self.i += 1;
            let e = self.unary()?;
            return Ok(Expression::Not(Box::new(e)));
        }
        if self.peek_sym('(') {
            self.i += 1;
            let e = self.or_expr()?;
            if !self.peek_sym(')') {
                return Err(self.err("`)`"));
            }
            self.i += 1;
            return Ok(e);
        }
        let (variable, at) = self.name("a variable name, `not` or `(`")?;
        self.keyword("is")?;
        let (hedges, term) = self.hedged_term(true)?;
        Ok(Expression::Proposition(Proposition {
            variable,
            hedges,
            term,
            at,
        }))
    }
    /// `[hedge …] term` — the last word is the term unless it is `any`.
    fn hedged_term(
        &mut self,
        allow_any: bool,
    ) -> Result<(Vec<Hedge>, Option<String>), RuleParseError> {
        let mut words: Vec<(String, usize)> = Vec::new();
        while let Some((Tok::Word(w), _)) = self.tokens.get(self.i) {
            let is_kw = ["if", "then", "is", "and", "or", "with"]
                .iter()
                .any(|k| w.eq_ignore_ascii_case(k));
            if is_kw {
                break;
            }
            words.push((w.clone(), self.i));
            self.i += 1;
        }
        let Some((last, last_i)) = words.pop() else {
            return Err(self.err("a term name"));
        };
        let mut hedges = Vec::new();
        for (w, i) in &words {
            match Hedge::from_name(w) {
                Some(h) => hedges.push(h),
                None => {
                    return Err(RuleParseError {
                        expected: "a hedge (any, extremely, not, seldom, somewhat, very)".into(),
                        ..self.err_at(*i, "")
                    })
                }
            }
        }
        if last.eq_ignore_ascii_case("any") && allow_any {
            hedges.push(Hedge::Any);
            return Ok((hedges, None));
        }
        if last.eq_ignore_ascii_case("not") || Hedge::from_name(&last) == Some(Hedge::Any) {
            return Err(self.err_at(last_i + 1, "a term name"));
        }
        Ok((hedges, Some(last)))
    }
    fn conclusion(&mut self) -> Result<Conclusion, RuleParseError> {
        if self.peek_sym('(') {
            self.i += 1;
            let c = self.conclusion()?;
            if !self.peek_sym(')') {
                return Err(self.err("`)`"));
            }
            self.i += 1;
            return Ok(c);
        }
        let (variable, at) = self.name("an output variable name")?;
        self.keyword("is")?;
        let (hedges, term) = self.hedged_term(false)?;
        Ok(Conclusion {
            variable,
            hedges,
            term: term.expect("term required"),
            at,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_style() {
        let r = Rule::parse("IF (A is NS) AND (D is PB) THEN (St is NM)").unwrap();
        assert_eq!(r.to_string(), "if A is NS and D is PB then St is NM");
        assert_eq!(r.conclusions[0].variable, "St");
    }

    #[test]
    fn fuzzylite_style_with_hedges_weight_and_several_conclusions() {
        let r =
            Rule::parse("if A is NS and D is very PB then St is NM and Vt is somewhat Z with 0.5")
                .unwrap();
        assert_eq!(r.weight, 0.5);
        assert_eq!(r.conclusions.len(), 2);
        assert_eq!(r.conclusions[1].hedges, vec![Hedge::Somewhat]);
        let Expression::And(_, b) = &r.antecedent else {
            panic!()
        };
        let Expression::Proposition(p) = &**b else {
            panic!()
        };
        assert_eq!(p.hedges, vec![Hedge::Very]);
        assert_eq!(p.term.as_deref(), Some("PB"));
    }

    #[test]
    fn precedence_not_any_and_round_trip() {
        let r = Rule::parse("IF a IS x OR b IS y AND NOT (c IS z) THEN o IS p;").unwrap();
        assert!(matches!(r.antecedent, Expression::Or(..)));
        let text = r.to_string();
        assert_eq!(text, "if a is x or b is y and not (c is z) then o is p");
        assert_eq!(Rule::parse(&text).unwrap().antecedent, r.antecedent);
        let any = Rule::parse("if x is any then y is z").unwrap();
        assert_eq!(any.to_string(), "if x is any then y is z");
        let r = Rule::parse("if (a is x or b is y) and c is not z then o is p").unwrap();
        assert_eq!(
            r.to_string(),
            "if (a is x or b is y) and c is not z then o is p"
        );
    }

    #[test]
    fn errors_name_position_found_and_expected() {
        let e = Rule::parse("if A is NS and then St is NM").unwrap_err();
        assert_eq!(e.column, 16);
        assert_eq!(e.found, "`then`");
        let e = Rule::parse("if A is totally NS then St is NM").unwrap_err();
        assert_eq!(e.found, "`totally`");
        assert!(e.expected.contains("hedge"));
        let e = Rule::parse("if A is NS").unwrap_err();
        assert_eq!(e.found, "end of rule");
        assert_eq!(e.expected, "`then`");
        assert!(Rule::parse("if A is NS then St is NM with 2").is_err());
        assert!(Rule::parse("if A is NS then St is NM extra").is_err());
        assert!(Rule::parse("if A is not then St is NM").is_err());
    }
}
