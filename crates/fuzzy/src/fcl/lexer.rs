//! FCL tokens: identifiers, numbers and punctuation, with their positions.
//!
//! Comments of every dialect in use are skipped: IEC `(* *)`, C `/* */`,
//! `//` and fuzzylite's `#` line comments.

use crate::syntax::{quote, FormatError, Pos};

/// One kind of FCL token.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Tok {
    /// A name or keyword (keywords are recognised case-insensitively later).
    Ident(String),
    /// An unsigned number as written (signs are separate tokens).
    Number(f64),
    /// `:=`
    Assign,
    /// `:`
    Colon,
    /// `;`
    Semi,
    /// `,`
    Comma,
    /// `(`
    LParen,
    /// `)`
    RParen,
    /// `..`
    DotDot,
    /// `|`
    Pipe,
    /// Any other single character (operators of function terms, stray text).
    Char(char),
    /// End of the text.
    Eof,
}

/// A token with where it starts (and its byte span, for raw function text).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Token {
    pub tok: Tok,
    pub pos: Pos,
    pub start: usize,
    pub end: usize,
}

impl Token {
    /// How the token reads in an error message.
    pub fn describe(&self, text: &str) -> String {
        match &self.tok {
            Tok::Eof => "end of file".to_string(),
            _ => quote(&text[self.start..self.end]),
        }
    }
}

/// Split `text` into tokens (ending with one `Eof`).
pub(crate) fn tokenize(text: &str) -> Result<Vec<Token>, FormatError> {
    let mut lexer = Lexer {
        text,
        bytes: text.as_bytes(),
        i: 0,
        line: 1,
        column: 1,
    };
    let mut tokens = Vec::new();
    loop {
        let token = lexer.next_token()?;
        let eof = token.tok == Tok::Eof;
        tokens.push(token);
        if eof {
            return Ok(tokens);
        }
    }
}

struct Lexer<'a> {
    text: &'a str,
    bytes: &'a [u8],
    i: usize,
    line: u32,
    column: u32,
}

impl Lexer<'_> {
    fn pos(&self) -> Pos {
        Pos {
            line: self.line,
            column: self.column,
        }
    }

    fn peek(&self, ahead: usize) -> Option<u8> {
        self.bytes.get(self.i + ahead).copied()
    }

    /// Advance over one character (UTF-8 aware for the column count).
    fn bump(&mut self) {
        let Some(c) = self.text[self.i..].chars().next() else {
            return;
        };
        self.i += c.len_utf8();
        if c == '\n' {
            self.line += 1;
            self.column = 1;
        } else {
            self.column += 1;
        }
    }

    fn skip_trivia(&mut self) -> Result<(), FormatError> {
        loop {
            match (self.peek(0), self.peek(1)) {
                (Some(c), _) if c.is_ascii_whitespace() => self.bump(),
                (Some(b'/'), Some(b'/')) | (Some(b'#'), _) => {
                    while let Some(c) = self.peek(0) {
                        if c == b'\n' {
                            break;
                        }
                        self.bump();
                    }
                }
                (Some(b'/'), Some(b'*')) => self.block_comment(b'/', b'*', "*/")?,
                (Some(b'('), Some(b'*')) => self.block_comment(b'*', b')', "*)")?,
                _ => return Ok(()),
            }
        }
    }

    /// Skip a block comment whose closing pair is `close_a close_b`.
    fn block_comment(&mut self, _open: u8, _second: u8, close: &str) -> Result<(), FormatError> {
        let start = self.pos();
        let closing = close.as_bytes();
        self.bump();
        self.bump();
        loop {
            match (self.peek(0), self.peek(1)) {
                (Some(a), Some(b)) if a == closing[0] && b == closing[1] => {
                    self.bump();
                    self.bump();
                    return Ok(());
                }
                (Some(_), _) => self.bump(),
                (None, _) => {
                    return Err(FormatError::syntax(
                        start,
                        "a comment that is never closed",
                        format!("`{close}` to close it"),
                    ))
                }
            }
        }
    }

    fn next_token(&mut self) -> Result<Token, FormatError> {
        self.skip_trivia()?;
        let pos = self.pos();
        let start = self.i;
        let Some(c) = self.peek(0) else {
            return Ok(Token {
                tok: Tok::Eof,
                pos,
                start,
                end: start,
            });
        };
        let tok = if c.is_ascii_alphabetic() || c == b'_' {
            while matches!(self.peek(0), Some(c) if c.is_ascii_alphanumeric() || c == b'_') {
                self.bump();
            }
            Tok::Ident(self.text[start..self.i].to_string())
        } else if c.is_ascii_digit()
            || (c == b'.' && matches!(self.peek(1), Some(d) if d.is_ascii_digit()))
        {
            self.number(pos, start)?
        } else {
            let two = (c, self.peek(1));
            let (tok, len) = match two {
                (b':', Some(b'=')) => (Tok::Assign, 2),
                (b'.', Some(b'.')) => (Tok::DotDot, 2),
                (b':', _) => (Tok::Colon, 1),
                (b';', _) => (Tok::Semi, 1),
                (b',', _) => (Tok::Comma, 1),
                (b'(', _) => (Tok::LParen, 1),
                (b')', _) => (Tok::RParen, 1),
                (b'|', _) => (Tok::Pipe, 1),
                _ => {
                    let ch = self.text[self.i..].chars().next().unwrap_or('?');
                    (Tok::Char(ch), 1)
                }
            };
            for _ in 0..len {
                self.bump();
            }
            tok
        };
        Ok(Token {
            tok,
            pos,
            start,
            end: self.i,
        })
    }

    fn number(&mut self, pos: Pos, start: usize) -> Result<Tok, FormatError> {
        while matches!(self.peek(0), Some(c) if c.is_ascii_digit()) {
            self.bump();
        }
        // A fraction, unless the dot starts a `..` range separator.
        if self.peek(0) == Some(b'.') && self.peek(1) != Some(b'.') {
            self.bump();
            while matches!(self.peek(0), Some(c) if c.is_ascii_digit()) {
                self.bump();
            }
        }
        if matches!(self.peek(0), Some(b'e' | b'E')) {
            let digits_at = match self.peek(1) {
                Some(b'+' | b'-') => 2,
                _ => 1,
            };
            if matches!(self.peek(digits_at), Some(c) if c.is_ascii_digit()) {
                for _ in 0..digits_at {
                    self.bump();
                }
                while matches!(self.peek(0), Some(c) if c.is_ascii_digit()) {
                    self.bump();
                }
            }
        }
        let written = &self.text[start..self.i];
        written
            .parse::<f64>()
            .map(Tok::Number)
            .map_err(|_| FormatError::syntax(pos, quote(written), "a number"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<Tok> {
        tokenize(text).unwrap().into_iter().map(|t| t.tok).collect()
    }

    #[test]
    fn ranges_and_numbers() {
        assert_eq!(
            kinds("RANGE := (0..6.5e-1);"),
            vec![
                Tok::Ident("RANGE".into()),
                Tok::Assign,
                Tok::LParen,
                Tok::Number(0.0),
                Tok::DotDot,
                Tok::Number(0.65),
                Tok::RParen,
                Tok::Semi,
                Tok::Eof
            ]
        );
    }

    #[test]
    fn all_comment_styles_are_skipped() {
        let text = "(* iec *) a /* c\nblock */ b // line\n c # fuzzylite\n d";
        let toks = tokenize(text).unwrap();
        let names: Vec<_> = toks
            .iter()
            .filter_map(|t| match &t.tok {
                Tok::Ident(s) => Some((s.as_str(), t.pos.line, t.pos.column)),
                _ => None,
            })
            .collect();
        assert_eq!(
            names,
            vec![("a", 1, 11), ("b", 2, 10), ("c", 3, 2), ("d", 4, 2)]
        );
    }

    #[test]
    fn unclosed_comment_is_reported_where_it_opens() {
        let err = tokenize("a\n  (* never closed").unwrap_err();
        assert_eq!(err.pos(), Pos { line: 2, column: 3 });
        assert!(err.to_string().contains("*)"), "{err}");
    }
}
