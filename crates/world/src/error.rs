//! What is wrong with a scenario file, and where.

use std::fmt;
use std::path::PathBuf;
use thiserror::Error;

/// A place in the file: 1-based line and column (in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// Line, counting from 1.
    pub line: usize,
    /// Column, counting from 1, in characters.
    pub column: usize,
}

impl Location {
    /// The line and column of byte offset `offset` in `text`.
    pub fn of_offset(text: &str, offset: usize) -> Location {
        let offset = offset.min(text.len());
        let before = &text[..floor_char_boundary(text, offset)];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before[line_start..].chars().count() + 1;
        Location { line, column }
    }
}

fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    while i > 0 && !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// One problem found in a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Key path of the offending value, e.g. `known[3].polygon`; empty
    /// when only the position is known (syntax errors).
    pub path: String,
    /// Line and column of the value, when it could be found.
    pub location: Option<Location>,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub hint: Option<String>,
}

impl Problem {
    /// The problem as one line, prefixed by `source:line:column:`.
    pub fn with_source(&self, source: &str) -> String {
        match self.location {
            Some(l) => format!("{source}:{}:{}: {}", l.line, l.column, self.what()),
            None => format!("{source}: {}", self.what()),
        }
    }

    fn what(&self) -> String {
        let mut s = String::new();
        if !self.path.is_empty() {
            s.push_str(&self.path);
            s.push_str(": ");
        }
        s.push_str(&self.message);
        if let Some(h) = &self.hint {
            s.push_str(" (hint: ");
            s.push_str(h);
            s.push(')');
        }
        s
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(l) = self.location {
            write!(f, "{}:{}: ", l.line, l.column)?;
        }
        f.write_str(&self.what())
    }
}

/// Why a scenario could not be loaded.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// The file could not be read.
    // The reason is in the message and deliberately not an error `source`:
    // callers that print the whole chain (anyhow's `{:#}`) would show it
    // twice, callers that print only `{}` would lose it.
    #[error("cannot read scenario {}: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        error: std::io::Error,
    },
    /// The file was read but is not a valid scenario. Every problem found
    /// is listed, each with its place in the file.
    #[error("{}", render(source_name, problems))]
    Invalid {
        /// The name the text was loaded under (usually its path).
        source_name: String,
        /// The problems, in file order where known.
        problems: Vec<Problem>,
    },
}

impl ScenarioError {
    /// The problems found (empty for I/O errors).
    pub fn problems(&self) -> &[Problem] {
        match self {
            ScenarioError::Io { .. } => &[],
            ScenarioError::Invalid { problems, .. } => problems,
        }
    }
}

fn render(source: &str, problems: &[Problem]) -> String {
    match problems {
        [one] => one.with_source(source),
        many => {
            let mut out = format!("{source}: {} problems in the scenario", many.len());
            for p in many {
                out.push_str("\n  ");
                out.push_str(&p.with_source(source));
            }
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_become_lines_and_columns() {
        let t = "a = 1\nbé = 2\n";
        assert_eq!(Location::of_offset(t, 0), Location { line: 1, column: 1 });
        assert_eq!(Location::of_offset(t, 6), Location { line: 2, column: 1 });
        assert_eq!(Location::of_offset(t, 9), Location { line: 2, column: 3 });
    }
}
