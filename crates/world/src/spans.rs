//! Finding a key path's place in the file.

use crate::error::Location;
use toml_edit::{ImDocument, Item};

/// The parsed document, kept to look up where values are.
pub(crate) struct Spans<'a> {
    text: &'a str,
    doc: ImDocument<&'a str>,
}

enum Seg<'p> {
    Key(&'p str),
    Index(usize),
}

fn segments(path: &str) -> Vec<Seg<'_>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !key.is_empty() {
            out.push(Seg::Key(key));
        }
        while let Some(end) = rest.find(']') {
            if let Ok(i) = rest[1..end].parse() {
                out.push(Seg::Index(i));
            }
            rest = &rest[end + 1..];
        }
    }
    out
}

impl<'a> Spans<'a> {
    pub(crate) fn parse(text: &'a str) -> Result<Spans<'a>, toml_edit::TomlError> {
        Ok(Spans {
            text,
            doc: ImDocument::parse(text)?,
        })
    }

    /// Line and column of the value at `path` (`known[2].circle.radius`);
    /// if that key is absent, of the nearest enclosing value that exists.
    pub(crate) fn locate(&self, path: &str) -> Option<Location> {
        let mut item: &Item = self.doc.as_item();
        let mut best = None;
        for seg in segments(path) {
            let next = match seg {
                Seg::Key(k) => item.get(k),
                Seg::Index(i) => item.get(i),
            };
            match next {
                Some(n) => {
                    item = n;
                    if let Some(s) = n.span() {
                        best = Some(s.start);
                    }
                }
                None => break,
            }
        }
        best.map(|o| Location::of_offset(self.text, o))
    }

    /// Paths of every NaN or infinite number in the file.
    pub(crate) fn non_finite(&self) -> Vec<String> {
        self.findings().non_finite
    }

    /// Paths and lengths of arrays of more than two numbers. Every array
    /// of numbers in a scenario is an `[x, y]` pair, and serde would
    /// silently ignore the extra numbers (`[1, 2, 3]` read as `[1, 2]`).
    pub(crate) fn long_pairs(&self) -> Vec<(String, usize)> {
        self.findings().long_pairs
    }

    fn findings(&self) -> Findings {
        let mut out = Findings::default();
        walk(self.doc.as_item(), String::new(), &mut out);
        out
    }
}

/// What the walk over the document collects.
#[derive(Default)]
struct Findings {
    non_finite: Vec<String>,
    long_pairs: Vec<(String, usize)>,
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

fn walk(item: &Item, path: String, out: &mut Findings) {
    match item {
        Item::None => {}
        Item::Value(v) => walk_value(v, path, out),
        Item::Table(t) => {
            for (k, v) in t.iter() {
                walk(v, join(&path, k), out);
            }
        }
        Item::ArrayOfTables(a) => {
            for (i, t) in a.iter().enumerate() {
                for (k, v) in t.iter() {
                    walk(v, join(&format!("{path}[{i}]"), k), out);
                }
            }
        }
    }
}

fn walk_value(v: &toml_edit::Value, path: String, out: &mut Findings) {
    match v {
        toml_edit::Value::Float(f) if !f.value().is_finite() => out.non_finite.push(path),
        toml_edit::Value::Array(a) => {
            let number = |x: &toml_edit::Value| x.is_float() || x.is_integer();
            if a.len() > 2 && a.iter().all(number) {
                out.long_pairs.push((path.clone(), a.len()));
            }
            for (i, x) in a.iter().enumerate() {
                walk_value(x, format!("{path}[{i}]"), out);
            }
        }
        toml_edit::Value::InlineTable(t) => {
            for (k, x) in t.iter() {
                walk_value(x, join(&path, k), out);
            }
        }
        _ => {}
    }
}
