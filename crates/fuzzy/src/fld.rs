//! FuzzyLite Dataset (`.fld`) reader and an engine-vs-dataset checker.
//!
//! Format: a header of variable names (inputs, then outputs), then rows of
//! whitespace-separated numbers (`nan`, `inf` allowed); `#` starts a comment.

use crate::engine::{Engine, EngineError};
use std::path::Path;
use thiserror::Error;

/// A dataset: column names and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// Column names.
    pub names: Vec<String>,
    /// Rows, each as long as `names`.
    pub rows: Vec<Vec<f64>>,
}

/// An FLD syntax error.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{}line {line}, column {column}: {message}", file.as_ref().map(|f| format!("{f}: ")).unwrap_or_default())]
pub struct FldError {
    /// File name, when read from a file.
    pub file: Option<String>,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What was found and expected.
    pub message: String,
}

/// Parses FLD text.
pub fn parse(text: &str) -> Result<Dataset, FldError> {
    let mut names: Option<Vec<String>> = None;
    let mut rows = Vec::new();
    for (ln, raw) in text.lines().enumerate() {
        let content = raw.split('#').next().unwrap_or("");
        if content.trim().is_empty() {
            continue;
        }
        match &names {
            None => names = Some(content.split_whitespace().map(str::to_string).collect()),
            Some(n) => {
                let mut row = Vec::with_capacity(n.len());
                let mut col = 0;
                for tok in content.split_whitespace() {
                    let at = raw[col..].find(tok).map_or(col, |i| col + i);
                    col = at + tok.len();
                    let v = crate::fll::number(tok).map_err(|m| FldError {
                        file: None,
                        line: ln + 1,
                        column: at + 1,
                        message: m,
                    })?;
                    row.push(v);
                }
                if row.len() != n.len() {
                    return Err(FldError {
                        file: None,
                        line: ln + 1,
                        column: 1,
                        message: format!(
                            "expected {} values (one per header column), found {}",
                            n.len(),
                            row.len()
                        ),
                    });
                }
                rows.push(row);
            }
        }
    }
    Ok(Dataset {
        names: names.ok_or(FldError {
            file: None,
            line: 1,
            column: 1,
            message: "expected a header line of variable names, found an empty file".into(),
        })?,
        rows,
    })
}

/// Reads an FLD file.
pub fn read_file(path: impl AsRef<Path>) -> Result<Dataset, FldError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| FldError {
        file: Some(path.display().to_string()),
        line: 0,
        column: 0,
        message: e.to_string(),
    })?;
    parse(&text).map_err(|mut e| {
        e.file = Some(path.display().to_string());
        e
    })
}

/// Result of evaluating an engine on every row of a dataset.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    /// Output names, in dataset column order.
    pub outputs: Vec<String>,
    /// Largest relative error `|got − ref| / max(1, |ref|)` per output
    /// (NaN/inf mismatches count as infinite).
    pub max_error: Vec<f64>,
    /// Row index (0-based) of the worst error per output.
    pub worst_row: Vec<usize>,
    /// Rows evaluated.
    pub rows: usize,
}

impl CheckReport {
    /// Largest error over all outputs.
    pub fn worst(&self) -> f64 {
        self.max_error.iter().copied().fold(0.0, f64::max)
    }
}

/// `|got − reference| / max(1, |reference|)`, with NaN = NaN and inf = inf
/// counting as equal and any other mismatch as infinite.
pub fn relative_error(got: f64, reference: f64) -> f64 {
    if got.is_nan() || reference.is_nan() {
        return if got.is_nan() && reference.is_nan() {
            0.0
        } else {
            f64::INFINITY
        };
    }
    if got.is_infinite() || reference.is_infinite() {
        return if got == reference { 0.0 } else { f64::INFINITY };
    }
    (got - reference).abs() / reference.abs().max(1.0)
}

/// Evaluates `engine` on each row in order (state carries over, as when
/// fuzzylite wrote the file) and compares with the dataset's outputs.
/// Columns are matched to the engine's variables by name.
pub fn check(engine: &mut Engine, data: &Dataset) -> Result<CheckReport, EngineError> {
    let mut in_cols = Vec::new();
    for v in engine.inputs() {
        let c = data
            .names
            .iter()
            .position(|n| n == &v.name)
            .ok_or_else(|| EngineError::NoSuchVariable {
                what: "dataset column for input",
                name: v.name.clone(),
            })?;
        in_cols.push(c);
    }
    let mut out_cols = Vec::new();
    for (i, v) in engine.outputs().iter().enumerate() {
        if let Some(c) = data.names.iter().position(|n| n == &v.name) {
            out_cols.push((i, c, v.name.clone()));
        }
    }
    let mut inputs = vec![0.0; in_cols.len()];
    let mut outputs = vec![0.0; engine.outputs().len()];
    let mut report = CheckReport {
        outputs: out_cols.iter().map(|c| c.2.clone()).collect(),
        max_error: vec![0.0; out_cols.len()],
        worst_row: vec![0; out_cols.len()],
        rows: data.rows.len(),
    };
    for (r, row) in data.rows.iter().enumerate() {
        for (k, &c) in in_cols.iter().enumerate() {
            inputs[k] = row[c];
        }
        engine.evaluate(&inputs, &mut outputs)?;
        for (k, (oi, c, _)) in out_cols.iter().enumerate() {
            let e = relative_error(outputs[*oi], row[*c]);
            if e > report.max_error[k] || (e.is_nan() && !report.max_error[k].is_nan()) {
                report.max_error[k] = e;
                report.worst_row[k] = r;
            }
        }
    }
    Ok(report)
}
