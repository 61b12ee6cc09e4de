//! FCL grammar: tokens → syntax tree.
//!
//! One grammar serves IEC 61131-7 and the jFuzzyLogic and fuzzylite
//! dialects: keywords are case-insensitive, the `;` that ends a statement
//! may be left out (fuzzylite writes rules without it), `ACCU` may sit in a
//! `DEFUZZIFY` block (fuzzylite) or a `RULEBLOCK` (IEC, jFuzzyLogic), and
//! `RANGE` may follow a variable declaration or open a (de)fuzzify block.
//! Operator precedence in conditions: `NOT` binds tighter than `AND`, which
//! binds tighter than `OR`; parentheses group.

use super::ast::*;
use super::lexer::{tokenize, Tok, Token};
use crate::syntax::{FormatError, Pos};

/// Parse every function block in `text`.
pub(crate) fn parse_blocks(text: &str) -> Result<Vec<FunctionBlock>, FormatError> {
    let tokens = tokenize(text)?;
    let mut parser = Parser {
        text,
        tokens,
        at: 0,
    };
    let mut blocks = Vec::new();
    loop {
        if parser.peek().tok == Tok::Eof {
            if blocks.is_empty() {
                return Err(parser.unexpected("`FUNCTION_BLOCK`"));
            }
            return Ok(blocks);
        }
        blocks.push(parser.function_block()?);
    }
}

/// Keywords that end a statement whose `;` was left out.
const STATEMENT_KEYWORDS: &[&str] = &[
    "TERM",
    "RANGE",
    "METHOD",
    "ACCU",
    "ACT",
    "DEFAULT",
    "LOCK",
    "ENABLED",
    "RULE",
    "ACTIVATION",
    "END_FUZZIFY",
    "END_DEFUZZIFY",
    "END_RULEBLOCK",
    "END_VAR",
    "END_FUNCTION_BLOCK",
];

struct Parser<'a> {
    text: &'a str,
    tokens: Vec<Token>,
    at: usize,
}

impl Parser<'_> {
    fn peek(&self) -> &Token {
        &self.tokens[self.at.min(self.tokens.len() - 1)]
    }

    fn peek_at(&self, ahead: usize) -> &Token {
        &self.tokens[(self.at + ahead).min(self.tokens.len() - 1)]
    }

    fn next(&mut self) -> Token {
        let token = self.peek().clone();
        if token.tok != Tok::Eof {
            self.at += 1;
        }
        token
    }

    fn unexpected(&self, expected: &str) -> FormatError {
        let token = self.peek();
        FormatError::syntax(token.pos, token.describe(self.text), expected)
    }

    fn peek_keyword(&self, keyword: &str) -> bool {
        matches!(&self.peek().tok, Tok::Ident(name) if name.eq_ignore_ascii_case(keyword))
    }

    fn eat_keyword(&mut self, keyword: &str) -> bool {
        if self.peek_keyword(keyword) {
            self.at += 1;
            true
        } else {
            false
        }
    }

    fn expect_keyword(&mut self, keyword: &str) -> Result<Pos, FormatError> {
        let pos = self.peek().pos;
        if self.eat_keyword(keyword) {
            Ok(pos)
        } else {
            Err(self.unexpected(&format!("`{keyword}`")))
        }
    }

    fn eat(&mut self, tok: &Tok) -> bool {
        if &self.peek().tok == tok {
            self.at += 1;
            true
        } else {
            false
        }
    }

    fn expect(&mut self, tok: &Tok, what: &str) -> Result<(), FormatError> {
        if self.eat(tok) {
            Ok(())
        } else {
            Err(self.unexpected(what))
        }
    }

    fn ident(&mut self, what: &str) -> Result<Ident, FormatError> {
        match &self.peek().tok {
            Tok::Ident(name) => {
                let ident = Ident {
                    name: name.clone(),
                    pos: self.peek().pos,
                };
                self.at += 1;
                Ok(ident)
            }
            _ => Err(self.unexpected(what)),
        }
    }

    /// The optional `;` ending a statement.
    fn end_statement(&mut self) {
        self.eat(&Tok::Semi);
    }

    fn is_number_start(&self) -> bool {
        match &self.peek().tok {
            Tok::Number(_) => true,
            Tok::Char('-' | '+') => {
                matches!(self.peek_at(1).tok, Tok::Number(_))
                    || matches!(&self.peek_at(1).tok, Tok::Ident(n) if is_special_number(n))
            }
            Tok::Ident(name) => is_special_number(name),
            _ => false,
        }
    }

    /// A signed number, also `nan`, `inf`, `-inf`.
    fn number(&mut self, what: &str) -> Result<f64, FormatError> {
        let sign = match self.peek().tok {
            Tok::Char('-') => {
                self.at += 1;
                -1.0
            }
            Tok::Char('+') => {
                self.at += 1;
                1.0
            }
            _ => 1.0,
        };
        match &self.peek().tok {
            Tok::Number(value) => {
                let value = *value;
                self.at += 1;
                Ok(sign * value)
            }
            Tok::Ident(name) if is_special_number(name) => {
                let value = if name.eq_ignore_ascii_case("nan") {
                    f64::NAN
                } else {
                    f64::INFINITY
                };
                self.at += 1;
                Ok(sign * value)
            }
            _ => Err(self.unexpected(what)),
        }
    }

    fn function_block(&mut self) -> Result<FunctionBlock, FormatError> {
        let pos = self.expect_keyword("FUNCTION_BLOCK")?;
        let mut block = FunctionBlock {
            pos,
            ..FunctionBlock::default()
        };
        if let Tok::Ident(name) = &self.peek().tok {
            if !is_block_keyword(name) {
                block.name = Some(self.ident("a function block name")?);
            }
        }
        loop {
            let token = self.peek().clone();
            let Tok::Ident(word) = &token.tok else {
                return Err(self.unexpected(
                    "`VAR_INPUT`, `VAR_OUTPUT`, `FUZZIFY`, `DEFUZZIFY`, `RULEBLOCK` or `END_FUNCTION_BLOCK`",
                ));
            };
            let word = word.to_ascii_uppercase();
            match word.as_str() {
                "END_FUNCTION_BLOCK" => {
                    self.at += 1;
                    return Ok(block);
                }
                "VAR_INPUT" => {
                    self.at += 1;
                    block.inputs.extend(self.var_block()?);
                }
                "VAR_OUTPUT" => {
                    self.at += 1;
                    block.outputs.extend(self.var_block()?);
                }
                "FUZZIFY" => {
                    self.at += 1;
                    block.fuzzify.push(self.fuzzify()?);
                }
                "DEFUZZIFY" => {
                    self.at += 1;
                    block.defuzzify.push(self.defuzzify()?);
                }
                "RULEBLOCK" => {
                    self.at += 1;
                    block.rule_blocks.push(self.rule_block(token.pos)?);
                }
                "OPTION" => {
                    // IEC 61131-7 manufacturer options: no meaning here.
                    self.at += 1;
                    while !self.peek_keyword("END_OPTION") {
                        if self.peek().tok == Tok::Eof {
                            return Err(self.unexpected("`END_OPTION`"));
                        }
                        self.at += 1;
                    }
                    self.at += 1;
                }
                _ => {
                    return Err(self.unexpected(
                        "`VAR_INPUT`, `VAR_OUTPUT`, `FUZZIFY`, `DEFUZZIFY`, `RULEBLOCK` or `END_FUNCTION_BLOCK`",
                    ))
                }
            }
        }
    }

    fn var_block(&mut self) -> Result<Vec<VarDecl>, FormatError> {
        let mut vars = Vec::new();
        loop {
            if self.eat_keyword("END_VAR") {
                return Ok(vars);
            }
            let name = self.ident("a variable name or `END_VAR`")?;
            self.expect(&Tok::Colon, "`:` and a type (REAL)")?;
            let type_name = self.ident("a type (REAL)")?;
            if !type_name.is("REAL") {
                return Err(FormatError::syntax(
                    type_name.pos,
                    format!("`{}`", type_name.name),
                    "the type `REAL`",
                ));
            }
            self.end_statement();
            let range = if self.peek_keyword("RANGE") {
                Some(self.range()?)
            } else {
                None
            };
            vars.push(VarDecl { name, range });
        }
    }

    /// `RANGE := (min .. max);` (also `RANGE (min .. max)`).
    fn range(&mut self) -> Result<RangeDef, FormatError> {
        let pos = self.expect_keyword("RANGE")?;
        self.eat(&Tok::Assign);
        self.expect(&Tok::LParen, "`(` opening the range")?;
        let min = self.number("the range's minimum")?;
        self.expect(&Tok::DotDot, "`..` between the range's ends")?;
        let max = self.number("the range's maximum")?;
        self.expect(&Tok::RParen, "`)` closing the range")?;
        self.end_statement();
        Ok(RangeDef { min, max, pos })
    }

    fn boolean(&mut self) -> Result<bool, FormatError> {
        self.expect(&Tok::Colon, "`:`")?;
        let value = if self.eat_keyword("TRUE") {
            true
        } else if self.eat_keyword("FALSE") {
            false
        } else {
            return Err(self.unexpected("`TRUE` or `FALSE`"));
        };
        self.end_statement();
        Ok(value)
    }

    /// `LOCK : PREVIOUS | RANGE;` → (previous, range).
    fn lock(&mut self) -> Result<(bool, bool), FormatError> {
        self.expect_keyword("LOCK")?;
        self.expect(&Tok::Colon, "`:`")?;
        let (mut previous, mut range) = (false, false);
        loop {
            if self.eat_keyword("PREVIOUS") {
                previous = true;
            } else if self.eat_keyword("RANGE") {
                range = true;
            } else if self.eat_keyword("NONE") {
            } else {
                return Err(self.unexpected("`PREVIOUS`, `RANGE` or `NONE`"));
            }
            if !self.eat(&Tok::Pipe) {
                break;
            }
        }
        self.end_statement();
        Ok((previous, range))
    }

    fn fuzzify(&mut self) -> Result<Fuzzify, FormatError> {
        let var = self.ident("the name of the input variable to fuzzify")?;
        let mut block = Fuzzify {
            var,
            range: None,
            enabled: None,
            lock_range: None,
            terms: Vec::new(),
        };
        loop {
            if self.eat_keyword("END_FUZZIFY") {
                return Ok(block);
            } else if self.peek_keyword("TERM") {
                block.terms.push(self.term()?);
            } else if self.peek_keyword("RANGE") {
                block.range = Some(self.range()?);
            } else if self.eat_keyword("ENABLED") {
                block.enabled = Some(self.boolean()?);
            } else if self.peek_keyword("LOCK") {
                block.lock_range = Some(self.lock()?.1);
            } else {
                return Err(self.unexpected("`TERM`, `RANGE`, `ENABLED`, `LOCK` or `END_FUZZIFY`"));
            }
        }
    }

    fn defuzzify(&mut self) -> Result<Defuzzify, FormatError> {
        let var = self.ident("the name of the output variable to defuzzify")?;
        let mut block = Defuzzify {
            var,
            range: None,
            terms: Vec::new(),
            method: None,
            resolution: None,
            accu: None,
            default: None,
            lock_previous: None,
            lock_range: None,
            enabled: None,
        };
        loop {
            if self.eat_keyword("END_DEFUZZIFY") {
                return Ok(block);
            } else if self.peek_keyword("TERM") {
                block.terms.push(self.term()?);
            } else if self.peek_keyword("RANGE") {
                block.range = Some(self.range()?);
            } else if self.eat_keyword("METHOD") {
                self.expect(&Tok::Colon, "`:` and a defuzzification method")?;
                block.method =
                    Some(self.ident("a defuzzification method (COG, COGS, COA, LM, RM, MM...)")?);
                let pos = self.peek().pos;
                if self.eat_keyword("EXACT") {
                    block.resolution = Some((0.0, pos));
                } else if self.is_number_start() {
                    block.resolution = Some((self.number("a resolution")?, pos));
                }
                self.end_statement();
            } else if self.eat_keyword("ACCU") {
                self.expect(&Tok::Colon, "`:` and an accumulation method")?;
                block.accu = Some(self.ident("an accumulation method (MAX, BSUM, NSUM...)")?);
                self.end_statement();
            } else if self.eat_keyword("DEFAULT") {
                self.expect(&Tok::Assign, "`:=` and a default value")?;
                let (value, mut nc) = if self.eat_keyword("NC") {
                    (f64::NAN, true)
                } else {
                    (self.number("a default value or `NC`")?, false)
                };
                if self.eat(&Tok::Pipe) {
                    self.expect_keyword("NC")?;
                    nc = true;
                }
                block.default = Some((value, nc));
                self.end_statement();
            } else if self.peek_keyword("LOCK") {
                let (previous, range) = self.lock()?;
                block.lock_previous = Some(previous);
                block.lock_range = Some(range);
            } else if self.eat_keyword("ENABLED") {
                block.enabled = Some(self.boolean()?);
            } else {
                return Err(self.unexpected(
                    "`TERM`, `RANGE`, `METHOD`, `ACCU`, `DEFAULT`, `LOCK`, `ENABLED` or `END_DEFUZZIFY`",
                ));
            }
        }
    }

    fn term(&mut self) -> Result<TermDef, FormatError> {
        self.expect_keyword("TERM")?;
        let name = self.ident("a term name")?;
        self.expect(&Tok::Assign, "`:=` and the term's membership function")?;
        let pos = self.peek().pos;
        let shape = if self.peek().tok == Tok::LParen {
            Shape::Points(self.points()?)
        } else if self.is_number_start() {
            Shape::Number(self.number("a number")?)
        } else if self.peek_keyword("SINGLETONS") {
            self.at += 1;
            Shape::Singletons(self.points()?)
        } else if self.peek_keyword("FUNCTION") {
            let keyword_line = self.peek().pos.line;
            self.at += 1;
            Shape::Function(self.raw_until_statement_end(keyword_line)?)
        } else {
            let class = self.ident(
                "a membership function: a class name and parameters, a number, or points `(x, y)`",
            )?;
            let mut params = Vec::new();
            while self.is_number_start() {
                params.push(self.number("a parameter")?);
            }
            Shape::Class { class, params }
        };
        if !self.eat(&Tok::Semi) && !self.at_statement_start() {
            return Err(self.unexpected("`;` ending the term"));
        }
        Ok(TermDef { name, shape, pos })
    }

    fn at_statement_start(&self) -> bool {
        match &self.peek().tok {
            Tok::Ident(word) => STATEMENT_KEYWORDS
                .iter()
                .any(|k| word.eq_ignore_ascii_case(k)),
            Tok::Eof => true,
            _ => false,
        }
    }

    /// The raw text of a function expression: up to `;` or the end of the line.
    fn raw_until_statement_end(&mut self, line: u32) -> Result<String, FormatError> {
        let first = self.peek().clone();
        let mut last_end = first.start;
        while self.peek().tok != Tok::Semi
            && self.peek().tok != Tok::Eof
            && !(self.peek().pos.line > line && self.at_statement_start())
        {
            last_end = self.next().end;
        }
        let expression = self.text[first.start..last_end].trim().to_string();
        if expression.is_empty() {
            return Err(FormatError::syntax(
                first.pos,
                first.describe(self.text),
                "a function expression",
            ));
        }
        Ok(expression)
    }

    /// `(x, y) (x, y) ...`: at least one point.
    fn points(&mut self) -> Result<Vec<(f64, f64)>, FormatError> {
        let mut points = Vec::new();
        while self.eat(&Tok::LParen) {
            let x = self.number("the point's x")?;
            self.expect(&Tok::Comma, "`,` between x and y")?;
            let y = self.number("the point's y")?;
            self.expect(&Tok::RParen, "`)` closing the point")?;
            points.push((x, y));
        }
        if points.is_empty() {
            return Err(self.unexpected("a point `(x, y)`"));
        }
        Ok(points)
    }

    fn rule_block(&mut self, pos: Pos) -> Result<RuleBlock, FormatError> {
        let mut block = RuleBlock {
            name: None,
            pos,
            and: None,
            or: None,
            act: None,
            accu: None,
            activation: None,
            enabled: None,
            rules: Vec::new(),
        };
        // A name, unless the block starts right away (fuzzylite writes `RULEBLOCK ` alone).
        if let Tok::Ident(word) = &self.peek().tok {
            let starts_item = self.peek_at(1).tok == Tok::Colon
                || STATEMENT_KEYWORDS
                    .iter()
                    .any(|k| word.eq_ignore_ascii_case(k));
            if !starts_item {
                block.name = Some(self.ident("a rule block name")?);
            }
        }
        loop {
            let token = self.peek().clone();
            let Tok::Ident(word) = &token.tok else {
                return Err(
                    self.unexpected("`RULE`, `AND`, `OR`, `ACT`, `ACCU` or `END_RULEBLOCK`")
                );
            };
            match word.to_ascii_uppercase().as_str() {
                "END_RULEBLOCK" => {
                    self.at += 1;
                    return Ok(block);
                }
                "AND" | "OR" | "ACT" | "ACCU" => {
                    self.at += 1;
                    self.expect(&Tok::Colon, "`:` and an operator name")?;
                    let op = self.ident("an operator name (MIN, PROD, MAX, ...)")?;
                    self.end_statement();
                    let slot = match word.to_ascii_uppercase().as_str() {
                        "AND" => &mut block.and,
                        "OR" => &mut block.or,
                        "ACT" => &mut block.act,
                        _ => &mut block.accu,
                    };
                    *slot = Some(op);
                }
                "ACTIVATION" => {
                    self.at += 1;
                    self.expect(&Tok::Colon, "`:` and an activation method")?;
                    let name = self.ident("an activation method (General, Threshold, First...)")?;
                    let mut comparison = String::new();
                    while let Tok::Char(c @ ('<' | '>' | '=' | '!')) = self.peek().tok {
                        comparison.push(c);
                        self.at += 1;
                    }
                    let comparison = (!comparison.is_empty()).then_some(comparison);
                    let mut params = Vec::new();
                    while self.is_number_start() {
                        params.push(self.number("a parameter")?);
                    }
                    self.end_statement();
                    block.activation = Some((name, comparison, params));
                }
                "ENABLED" => {
                    self.at += 1;
                    block.enabled = Some(self.boolean()?);
                }
                "RULE" => {
                    self.at += 1;
                    block.rules.push(self.rule(token.pos)?);
                }
                _ => {
                    return Err(
                        self.unexpected("`RULE`, `AND`, `OR`, `ACT`, `ACCU` or `END_RULEBLOCK`")
                    )
                }
            }
        }
    }

    fn rule(&mut self, pos: Pos) -> Result<RuleDef, FormatError> {
        // Label: a number or a name, then `:`.
        match self.peek().tok {
            Tok::Number(_) | Tok::Ident(_) => {
                self.at += 1;
            }
            _ => return Err(self.unexpected("a rule number or name")),
        }
        self.expect(&Tok::Colon, "`:` after the rule's label")?;
        self.expect_keyword("IF")?;
        let condition = self.or_condition()?;
        self.expect_keyword("THEN")?;
        let mut conclusions = vec![self.proposition()?];
        loop {
            if self.eat(&Tok::Comma) {
                conclusions.push(self.proposition()?);
            } else if self.peek_keyword("AND") && self.peek_at(1).tok != Tok::Colon {
                self.at += 1;
                conclusions.push(self.proposition()?);
            } else {
                break;
            }
        }
        let weight = if self.eat_keyword("WITH") {
            let pos = self.peek().pos;
            Some((self.number("the rule's weight")?, pos))
        } else {
            None
        };
        if !self.eat(&Tok::Semi) && !self.at_statement_start() {
            return Err(self.unexpected("`;`, `,`, `AND` or `WITH` after the conclusion"));
        }
        Ok(RuleDef {
            pos,
            condition,
            conclusions,
            weight,
        })
    }

    fn or_condition(&mut self) -> Result<Cond, FormatError> {
        let mut left = self.and_condition()?;
        while self.eat_keyword("OR") {
            let right = self.and_condition()?;
            left = Cond::Or(Box::new(left), Box::new(right));
        }
        Ok(left)
    }

    fn and_condition(&mut self) -> Result<Cond, FormatError> {
        let mut left = self.unary_condition()?;
        while self.eat_keyword("AND") {
            let right = self.unary_condition()?;
            left = Cond::And(Box::new(left), Box::new(right));
        }
        Ok(left)
    }

    fn unary_condition(&mut self) -> Result<Cond, FormatError> {
        if self.eat_keyword("NOT") {
            return Ok(Cond::Not(Box::new(self.unary_condition()?)));
        }
        if self.eat(&Tok::LParen) {
            let inner = self.or_condition()?;
            self.expect(&Tok::RParen, "`)`")?;
            return Ok(inner);
        }
        Ok(Cond::Prop(self.proposition()?))
    }

    /// `variable IS [hedge ...] term`, or `variable IS [hedge ...] any`.
    fn proposition(&mut self) -> Result<Prop, FormatError> {
        let var = self.ident("a variable name")?;
        self.expect_keyword("IS")?;
        let mut words = Vec::new();
        while let Tok::Ident(word) = &self.peek().tok {
            if is_rule_keyword(word) {
                break;
            }
            words.push(self.ident("a term")?);
        }
        let Some(last) = words.pop() else {
            return Err(self.unexpected(&format!("a term of `{}`", var.name)));
        };
        if last.is("any") {
            words.push(last);
            return Ok(Prop {
                var,
                hedges: words,
                term: None,
            });
        }
        Ok(Prop {
            var,
            hedges: words,
            term: Some(last),
        })
    }
}

fn is_special_number(word: &str) -> bool {
    ["nan", "inf", "infinity"]
        .iter()
        .any(|k| word.eq_ignore_ascii_case(k))
}

fn is_block_keyword(word: &str) -> bool {
    [
        "VAR_INPUT",
        "VAR_OUTPUT",
        "FUZZIFY",
        "DEFUZZIFY",
        "RULEBLOCK",
        "END_FUNCTION_BLOCK",
        "OPTION",
    ]
    .iter()
    .any(|k| word.eq_ignore_ascii_case(k))
}

fn is_rule_keyword(word: &str) -> bool {
    ["AND", "OR", "THEN", "WITH", "IF", "RULE", "END_RULEBLOCK"]
        .iter()
        .any(|k| word.eq_ignore_ascii_case(k))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(text: &str) -> FunctionBlock {
        let mut blocks = parse_blocks(text).unwrap();
        assert_eq!(blocks.len(), 1);
        blocks.remove(0)
    }

    #[test]
    fn fuzzylite_rules_without_semicolons() {
        let fb = one(
            "FUNCTION_BLOCK x\nRULEBLOCK \n  AND : MIN;\n  RULE 1 : if a is b and c is not d then e is f and g is very h\n  RULE 2 : if a is any then e is f with 0.5\nEND_RULEBLOCK\nEND_FUNCTION_BLOCK\n",
        );
        let rb = &fb.rule_blocks[0];
        assert!(rb.name.is_none());
        assert_eq!(rb.and.as_ref().unwrap().name, "MIN");
        assert_eq!(rb.rules.len(), 2);
        assert_eq!(rb.rules[0].conclusions.len(), 2);
        assert_eq!(rb.rules[0].conclusions[1].hedges[0].name, "very");
        assert_eq!(rb.rules[1].weight.unwrap().0, 0.5);
        let Cond::Prop(any) = &rb.rules[1].condition else {
            panic!("expected a proposition")
        };
        assert!(any.term.is_none());
    }

    #[test]
    fn precedence_and_over_or_and_parentheses() {
        let fb = one("FUNCTION_BLOCK\nRULEBLOCK r\nRULE 1: IF a IS x OR b IS y AND NOT (c IS z) THEN o IS p, q IS r;\nEND_RULEBLOCK\nEND_FUNCTION_BLOCK");
        let rule = &fb.rule_blocks[0].rules[0];
        let Cond::Or(_, right) = &rule.condition else {
            panic!("OR must be the root: {:?}", rule.condition)
        };
        assert!(matches!(**right, Cond::And(_, ref r) if matches!(**r, Cond::Not(_))));
    }

    #[test]
    fn jfuzzylogic_terms() {
        let fb = one(
            "FUNCTION_BLOCK t\nVAR_INPUT x : REAL; END_VAR\nFUZZIFY x\nTERM a := TRIAN 0 2.5 5;\nTERM b := (0,1) (2, 1) (4, 0) ;\nTERM c := 2;\nTERM d := SIGM -4 3;\nEND_FUZZIFY\nEND_FUNCTION_BLOCK",
        );
        let terms = &fb.fuzzify[0].terms;
        assert!(
            matches!(&terms[0].shape, Shape::Class { class, params } if class.name == "TRIAN" && params == &vec![0.0, 2.5, 5.0])
        );
        assert_eq!(
            terms[1].shape,
            Shape::Points(vec![(0.0, 1.0), (2.0, 1.0), (4.0, 0.0)])
        );
        assert_eq!(terms[2].shape, Shape::Number(2.0));
        assert!(
            matches!(&terms[3].shape, Shape::Class { params, .. } if params == &vec![-4.0, 3.0])
        );
    }

    #[test]
    fn defaults_and_function_terms() {
        let fb = one(
            "FUNCTION_BLOCK\nDEFUZZIFY y\nRANGE := (-1.000 .. 1.000);\nTERM fx := Function sin(x)/x;\nMETHOD : COGS;\nDEFAULT := nan | NC;\nLOCK : PREVIOUS | RANGE;\nEND_DEFUZZIFY\nEND_FUNCTION_BLOCK",
        );
        let d = &fb.defuzzify[0];
        assert_eq!(d.terms[0].shape, Shape::Function("sin(x)/x".into()));
        let (value, nc) = d.default.unwrap();
        assert!(value.is_nan() && nc);
        assert_eq!((d.lock_previous, d.lock_range), (Some(true), Some(true)));
        assert_eq!(d.range.unwrap().min, -1.0);
    }

    #[test]
    fn errors_say_where_what_and_what_was_expected() {
        let err = parse_blocks(
            "FUNCTION_BLOCK f\nFUZZIFY x\n  TERM a = TRIAN 0 1 2;\nEND_FUZZIFY\nEND_FUNCTION_BLOCK",
        )
        .unwrap_err();
        assert_eq!(
            err.pos(),
            Pos {
                line: 3,
                column: 10
            }
        );
        let message = err.to_string();
        assert!(
            message.contains("`=`") && message.contains(":="),
            "{message}"
        );

        let err = parse_blocks("FUNCTION_BLOCK f\nVAR_INPUT\n x : REAL;\n").unwrap_err();
        assert!(err.to_string().contains("end of file"), "{err}");
    }
}
