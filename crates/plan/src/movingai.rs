//! Reader for the Moving AI Lab grid benchmark (Sturtevant 2012): `.map`
//! files (octile grids) and `.scen` problem lists.
//!
//! `.map`: `type octile`, `height H`, `width W`, `map`, then `H` rows of `W`
//! characters; `.`, `G` and `S` are passable, `@`, `O`, `T` and `W` are not.
//! `.scen`: `version 1`, then tab-separated rows `bucket map width height
//! start_x start_y goal_x goal_y optimal_length`. Every error names the file
//! and the line.

use crate::grid::{Cell, OccupancyGrid};
use std::path::Path;

/// What went wrong reading a Moving AI file.
#[derive(Debug, thiserror::Error)]
pub enum MovingAiError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file's text is malformed.
    #[error("{file}:{line}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong there.
        message: String,
    },
}

/// One problem of a `.scen` file.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Difficulty bucket.
    pub bucket: u32,
    /// Map file name as written in the scenario.
    pub map: String,
    /// Start cell.
    pub start: Cell,
    /// Goal cell.
    pub goal: Cell,
    /// Optimal 8-connected length (diagonal √2, no corner cutting).
    pub optimal_length: f64,
    /// 1-based line of the problem in its file (for reports).
    pub line: usize,
}

fn syntax(file: &str, line: usize, message: impl Into<String>) -> MovingAiError {
    MovingAiError::Syntax {
        file: file.to_string(),
        line,
        message: message.into(),
    }
}

fn read(path: &Path) -> Result<String, MovingAiError> {
    std::fs::read_to_string(path).map_err(|source| MovingAiError::Io {
        file: path.display().to_string(),
        source,
    })
}

/// Read a `.map` file.
pub fn load_map(path: &Path) -> Result<OccupancyGrid, MovingAiError> {
    parse_map(&read(path)?, &path.display().to_string())
}

/// Parse `.map` text; `file` names the source in errors.
pub fn parse_map(text: &str, file: &str) -> Result<OccupancyGrid, MovingAiError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end()));
    let mut header = |key: &str| -> Result<Option<String>, MovingAiError> {
        let (no, l) = lines
            .next()
            .ok_or_else(|| syntax(file, 0, format!("file ends before the `{key}` header")))?;
        let mut parts = l.split_whitespace();
        match parts.next() {
            Some(k) if k.eq_ignore_ascii_case(key) => Ok(parts.next().map(str::to_string)),
            _ => Err(syntax(file, no, format!("expected `{key}`, found `{l}`"))),
        }
    };
    let ty = header("type")?;
    if ty.as_deref() != Some("octile") {
        return Err(syntax(
            file,
            1,
            format!("map type must be `octile`, found {ty:?}"),
        ));
    }
    let dim = |v: Option<String>, line: usize, what: &str| -> Result<u32, MovingAiError> {
        v.as_deref()
            .and_then(|s| s.parse::<u32>().ok())
            .filter(|n| *n > 0 && *n <= 1 << 16)
            .ok_or_else(|| {
                syntax(
                    file,
                    line,
                    format!("{what} must be an integer in 1..=65536"),
                )
            })
    };
    let height = dim(header("height")?, 2, "height")?;
    let width = dim(header("width")?, 3, "width")?;
    header("map")?;
    let mut cells = Vec::with_capacity(width as usize * height as usize);
    let mut rows = 0u32;
    for (no, row) in lines {
        if rows == height {
            if row.is_empty() {
                continue;
            }
            return Err(syntax(
                file,
                no,
                format!("more than the {height} rows the header declares"),
            ));
        }
        if row.len() != width as usize {
            return Err(syntax(
                file,
                no,
                format!(
                    "row has {} characters, the header says width {width}",
                    row.len()
                ),
            ));
        }
        for (col, c) in row.chars().enumerate() {
            cells.push(match c {
                '.' | 'G' | 'S' => false,
                '@' | 'O' | 'T' | 'W' => true,
                other => {
                    return Err(syntax(
                        file,
                        no,
                        format!("unknown terrain `{other}` in column {}", col + 1),
                    ))
                }
            });
        }
        rows += 1;
    }
    if rows != height {
        return Err(syntax(
            file,
            4 + rows as usize,
            format!("only {rows} rows, the header says height {height}"),
        ));
    }
    Ok(OccupancyGrid::from_cells(width, height, cells).expect("size checked row by row"))
}

/// Read a `.scen` file.
pub fn load_scen(path: &Path) -> Result<Vec<Problem>, MovingAiError> {
    parse_scen(&read(path)?, &path.display().to_string())
}

/// Parse `.scen` text; `file` names the source in errors.
pub fn parse_scen(text: &str, file: &str) -> Result<Vec<Problem>, MovingAiError> {
    let mut out = Vec::new();
    let mut seen_version = false;
    for (i, l) in text.lines().enumerate() {
        let no = i + 1;
        let l = l.trim_end_matches('\r');
        if l.trim().is_empty() {
            continue;
        }
        if !seen_version {
            let mut p = l.split_whitespace();
            if p.next() != Some("version") {
                return Err(syntax(file, no, "expected a `version` line first"));
            }
            seen_version = true;
            continue;
        }
        let f: Vec<&str> = l.split('\t').collect();
        if f.len() != 9 {
            return Err(syntax(
                file,
                no,
                format!("expected 9 tab-separated fields, found {}", f.len()),
            ));
        }
        let int = |k: usize, what: &str| -> Result<u32, MovingAiError> {
            f[k].trim().parse::<u32>().map_err(|_| {
                syntax(
                    file,
                    no,
                    format!("{what} `{}` is not a non-negative integer", f[k]),
                )
            })
        };
        let (w, h) = (int(2, "width")?, int(3, "height")?);
        let start = (int(4, "start_x")?, int(5, "start_y")?);
        let goal = (int(6, "goal_x")?, int(7, "goal_y")?);
        for (what, (x, y)) in [("start", start), ("goal", goal)] {
            if x >= w || y >= h {
                return Err(syntax(
                    file,
                    no,
                    format!("{what} ({x}, {y}) lies outside the {w}×{h} map"),
                ));
            }
        }
        let optimal_length = f[8]
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| {
                syntax(
                    file,
                    no,
                    format!("optimal length `{}` is not a number ≥ 0", f[8]),
                )
            })?;
        out.push(Problem {
            bucket: int(0, "bucket")?,
            map: f[1].to_string(),
            start,
            goal,
            optimal_length,
            line: no,
        });
    }
    if !seen_version {
        return Err(syntax(file, 1, "empty scenario file (no `version` line)"));
    }
    Ok(out)
}

/// Check that a problem fits a map (same size as the scenario declares).
pub fn check_problem(grid: &OccupancyGrid, p: &Problem, file: &str) -> Result<(), MovingAiError> {
    for (what, (x, y)) in [("start", p.start), ("goal", p.goal)] {
        if x >= grid.width() || y >= grid.height() {
            return Err(syntax(
                file,
                p.line,
                format!(
                    "{what} ({x}, {y}) lies outside the {}×{} map",
                    grid.width(),
                    grid.height()
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_a_small_map() {
        let g = parse_map("type octile\nheight 2\nwidth 3\nmap\n.@T\nG.S\n", "m").unwrap();
        assert_eq!((g.width(), g.height()), (3, 2));
        assert!(g.is_blocked(1, 0) && g.is_blocked(2, 0));
        assert!(!g.is_blocked(0, 1) && !g.is_blocked(2, 1));
    }

    #[test]
    fn errors_name_file_and_line() {
        let e = parse_map("type octile\nheight 2\nwidth 3\nmap\n...\n..\n", "a.map").unwrap_err();
        assert_eq!(
            e.to_string(),
            "a.map:6: row has 2 characters, the header says width 3"
        );
        let e = parse_map("type octile\nheight 2\nwidth 3\nmap\n.x.\n...\n", "a.map").unwrap_err();
        assert!(
            e.to_string().starts_with("a.map:5: unknown terrain `x`"),
            "{e}"
        );
        let e = parse_scen("version 1\n0\tm\t3\t2\t0\t0\t9\t0\t1.0\n", "s.scen").unwrap_err();
        assert!(e.to_string().starts_with("s.scen:2: goal (9, 0)"), "{e}");
        let e = parse_scen("version 1\n0\tm\t3\t2\t0\t0\t1\t0\n", "s.scen").unwrap_err();
        assert!(e.to_string().starts_with("s.scen:2: expected 9"), "{e}");
    }

    #[test]
    fn parses_scen_rows() {
        let p = parse_scen("version 1\n3\tm.map\t3\t2\t0\t1\t2\t0\t2.41421356\n", "s").unwrap();
        assert_eq!(p.len(), 1);
        assert_eq!(
            (p[0].bucket, p[0].start, p[0].goal, p[0].line),
            (3, (0, 1), (2, 0), 2)
        );
    }
}

/// One any-angle reference problem: start and goal grid corners and the
/// shortest Euclidean length.
#[derive(Clone, Debug, PartialEq)]
pub struct AnyAngleProblem {
    /// Start corner `(x, y)`.
    pub start: (u32, u32),
    /// Goal corner `(x, y)`.
    pub goal: (u32, u32),
    /// Reference shortest Euclidean length.
    pub euclid_length: f64,
    /// 1-based line in its file.
    pub line: usize,
}

/// Read an any-angle reference `.tsv` (`start_x start_y goal_x goal_y
/// euclid_len ...`, `#` comment lines).
pub fn load_anyangle_tsv(path: &Path) -> Result<Vec<AnyAngleProblem>, MovingAiError> {
    parse_anyangle_tsv(&read(path)?, &path.display().to_string())
}

/// Parse any-angle reference text; `file` names the source in errors.
pub fn parse_anyangle_tsv(text: &str, file: &str) -> Result<Vec<AnyAngleProblem>, MovingAiError> {
    let mut out = Vec::new();
    for (i, l) in text.lines().enumerate() {
        let no = i + 1;
        if l.trim().is_empty() || l.trim_start().starts_with('#') {
            continue;
        }
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.len() < 5 {
            return Err(syntax(
                file,
                no,
                format!("expected at least 5 fields, found {}", f.len()),
            ));
        }
        let int = |k: usize| -> Result<u32, MovingAiError> {
            f[k].parse::<u32>().map_err(|_| {
                syntax(
                    file,
                    no,
                    format!("field {} `{}` is not a corner coordinate", k + 1, f[k]),
                )
            })
        };
        let euclid_length = f[4]
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| syntax(file, no, format!("length `{}` is not a number ≥ 0", f[4])))?;
        out.push(AnyAngleProblem {
            start: (int(0)?, int(1)?),
            goal: (int(2)?, int(3)?),
            euclid_length,
            line: no,
        });
    }
    Ok(out)
}
