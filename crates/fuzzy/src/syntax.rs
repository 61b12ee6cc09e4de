//! Errors shared by the FCL and FIS readers: every one carries the line and
//! column where it was found, so a user can go straight to the mistake.

use std::fmt;

/// The largest sampling resolution the FCL, FIS and FLL readers accept:
/// more would make one evaluation take tens of milliseconds and a control
/// surface minutes (a file from elsewhere should not be able to stall a
/// controller or `fuzzy plot`); exact integration needs no samples.
/// fuzzylite's default is 100, the largest in the conformance data 500.
pub const MAX_RESOLUTION: u32 = 100_000;

/// A position in a text file: 1-based line and column (columns count
/// characters, not bytes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default)]
pub struct Pos {
    /// Line number, from 1.
    pub line: u32,
    /// Column number, from 1, in characters.
    pub column: u32,
}

impl fmt::Display for Pos {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// What went wrong while reading an engine from FCL or FIS text.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FormatError {
    /// The text does not follow the format's grammar.
    #[error("{pos}: expected {expected}, found {found}")]
    Syntax {
        /// Where the unexpected text starts.
        pos: Pos,
        /// What the reader found there (quoted text, or "end of file").
        found: String,
        /// What the grammar allows there.
        expected: String,
    },
    /// A rule or block names a variable, term or hedge the engine does not have.
    #[error("{pos}: unknown {kind} `{name}`{}{}", owner.as_ref().map(|o| format!(" of `{o}`")).unwrap_or_default(), known_list(.known))]
    Unknown {
        /// Where the name appears.
        pos: Pos,
        /// "variable", "input variable", "output variable", "term", "hedge", ...
        kind: String,
        /// The name as written.
        name: String,
        /// The variable a term was looked up in, if any.
        owner: Option<String>,
        /// The names that would have been accepted there (may be empty).
        known: Vec<String>,
    },
    /// The text is well formed but describes something invalid (bad term
    /// parameters, a duplicate name, an engine that fails validation...).
    #[error("{pos}: {message}")]
    Invalid {
        /// Where the offending item starts.
        pos: Pos,
        /// What is wrong, in words.
        message: String,
    },
}

fn known_list(known: &[String]) -> String {
    if known.is_empty() {
        String::new()
    } else {
        let shown: Vec<&str> = known.iter().take(12).map(String::as_str).collect();
        let more = if known.len() > shown.len() {
            ", ..."
        } else {
            ""
        };
        format!(" (known: {}{more})", shown.join(", "))
    }
}

impl FormatError {
    /// The position the error refers to.
    pub fn pos(&self) -> Pos {
        match self {
            FormatError::Syntax { pos, .. }
            | FormatError::Unknown { pos, .. }
            | FormatError::Invalid { pos, .. } => *pos,
        }
    }

    pub(crate) fn syntax(pos: Pos, found: impl Into<String>, expected: impl Into<String>) -> Self {
        FormatError::Syntax {
            pos,
            found: found.into(),
            expected: expected.into(),
        }
    }

    pub(crate) fn invalid(pos: Pos, message: impl Into<String>) -> Self {
        FormatError::Invalid {
            pos,
            message: message.into(),
        }
    }

    pub(crate) fn unknown(
        pos: Pos,
        kind: impl Into<String>,
        name: impl Into<String>,
        known: Vec<String>,
    ) -> Self {
        FormatError::Unknown {
            pos,
            kind: kind.into(),
            name: name.into(),
            owner: None,
            known,
        }
    }

    pub(crate) fn unknown_term(pos: Pos, name: &str, variable: &str, known: Vec<String>) -> Self {
        FormatError::Unknown {
            pos,
            kind: "term".into(),
            name: name.into(),
            owner: Some(variable.into()),
            known,
        }
    }
}

/// Quote a piece of source text for an error message, shortened if long.
pub(crate) fn quote(text: &str) -> String {
    let mut shown: String = text.chars().take(40).collect();
    if text.chars().count() > 40 {
        shown.push('…');
    }
    format!("`{shown}`")
}

/// Why an engine could not be written in a format: something in it the
/// format cannot express (named in the message). Nothing is written then.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct WriteError {
    /// What cannot be expressed, naming the variable, term or rule.
    pub message: String,
}

impl WriteError {
    pub(crate) fn new(message: impl Into<String>) -> Self {
        WriteError {
            message: message.into(),
        }
    }
}
