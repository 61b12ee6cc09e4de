//! MATLAB `.fis` text → a syntax tree with positions.
//!
//! The format is line-oriented: `[System]`, `[InputN]`, `[OutputN]` and
//! `[Rules]` sections of `Key=value` lines, then rule lines
//! `i1 i2 ..., o1 o2 ... (weight) : connective`. Comments: lines starting
//! with `%` (MATLAB) and text after `#` or `//` (fuzzylite).

use crate::syntax::{quote, FormatError, Pos};

/// `Key=value` with the positions of both.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct KeyValue {
    pub key: String,
    pub key_pos: Pos,
    pub value: String,
    pub value_pos: Pos,
}

/// One membership function line: `MFk='name':'type',[params]`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MfDef {
    pub name: String,
    pub name_pos: Pos,
    pub kind: String,
    pub kind_pos: Pos,
    /// The parameters' text between the brackets.
    pub params: String,
    pub params_pos: Pos,
}

/// An `[InputN]` or `[OutputN]` section.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct VarSection {
    pub index: usize,
    pub pos: Pos,
    pub name: Option<KeyValue>,
    pub range: Option<(f64, f64, Pos)>,
    pub num_mfs: Option<(usize, Pos)>,
    pub mfs: Vec<MfDef>,
    /// Other keys (fuzzylite's `Enabled`, `Default`, `LockPrevious`, `LockRange`).
    pub extra: Vec<KeyValue>,
}

/// A number in a rule line with its position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Code {
    pub value: f64,
    pub pos: Pos,
}

/// One rule line.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RuleLine {
    pub pos: Pos,
    pub inputs: Vec<Code>,
    pub outputs: Vec<Code>,
    pub weight: Code,
    pub connective: Code,
}

/// A whole `.fis` file.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct FisFile {
    pub system: Vec<KeyValue>,
    pub system_pos: Option<Pos>,
    pub inputs: Vec<VarSection>,
    pub outputs: Vec<VarSection>,
    pub rules: Vec<RuleLine>,
    pub rules_pos: Option<Pos>,
}

impl FisFile {
    /// The value of a `[System]` key (case-insensitive), if present.
    pub fn system_value(&self, key: &str) -> Option<&KeyValue> {
        self.system
            .iter()
            .find(|kv| kv.key.eq_ignore_ascii_case(key))
    }
}

enum Section {
    None,
    System,
    Input(usize),
    Output(usize),
    Rules,
}

/// Parse `.fis` text.
pub(crate) fn parse_fis_syntax(text: &str) -> Result<FisFile, FormatError> {
    let mut file = FisFile::default();
    let mut section = Section::None;
    for (index, raw_line) in text.lines().enumerate() {
        let line_no = u32::try_from(index + 1).unwrap_or(u32::MAX);
        let line = strip_comment(raw_line);
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed.starts_with('%') {
            continue;
        }
        let start_col = column_of(raw_line, line.len() - line.trim_start().len());
        let pos = Pos {
            line: line_no,
            column: start_col,
        };
        if trimmed.starts_with('[') {
            let Some(close) = trimmed.find(']') else {
                return Err(FormatError::syntax(
                    pos,
                    quote(trimmed),
                    "a section header such as `[System]`",
                ));
            };
            let header = &trimmed[1..close];
            section = if header.eq_ignore_ascii_case("System") {
                if file.system_pos.is_some() {
                    return Err(FormatError::invalid(pos, "a second [System] section"));
                }
                file.system_pos = Some(pos);
                Section::System
            } else if header.eq_ignore_ascii_case("Rules") {
                file.rules_pos = Some(pos);
                Section::Rules
            } else if let Some(number) = strip_prefix_ci(header, "Input") {
                let n = section_number(number, pos, trimmed)?;
                file.inputs.push(new_var(n, pos));
                Section::Input(file.inputs.len() - 1)
            } else if let Some(number) = strip_prefix_ci(header, "Output") {
                let n = section_number(number, pos, trimmed)?;
                file.outputs.push(new_var(n, pos));
                Section::Output(file.outputs.len() - 1)
            } else {
                return Err(FormatError::syntax(
                    pos,
                    quote(trimmed),
                    "`[System]`, `[InputN]`, `[OutputN]` or `[Rules]`",
                ));
            };
            continue;
        }
        match section {
            Section::None => {
                return Err(FormatError::syntax(
                    pos,
                    quote(trimmed),
                    "a section header `[System]`",
                ))
            }
            Section::System => file.system.push(key_value(raw_line, line, line_no)?),
            Section::Input(i) => var_line(&mut file.inputs[i], raw_line, line, line_no)?,
            Section::Output(i) => var_line(&mut file.outputs[i], raw_line, line, line_no)?,
            Section::Rules => file.rules.push(rule_line(raw_line, line, line_no)?),
        }
    }
    Ok(file)
}

fn new_var(index: usize, pos: Pos) -> VarSection {
    VarSection {
        index,
        pos,
        name: None,
        range: None,
        num_mfs: None,
        mfs: Vec::new(),
        extra: Vec::new(),
    }
}

fn strip_prefix_ci<'a>(text: &'a str, prefix: &str) -> Option<&'a str> {
    if text.len() >= prefix.len()
        && text.is_char_boundary(prefix.len())
        && text[..prefix.len()].eq_ignore_ascii_case(prefix)
    {
        Some(&text[prefix.len()..])
    } else {
        None
    }
}

fn section_number(number: &str, pos: Pos, header: &str) -> Result<usize, FormatError> {
    number
        .trim()
        .parse::<usize>()
        .ok()
        .filter(|n| *n >= 1)
        .ok_or_else(|| {
            FormatError::syntax(
                pos,
                quote(header),
                "a section number from 1, as in `[Input1]`",
            )
        })
}

/// The line without a trailing `#...` or `//...` comment (outside quotes).
fn strip_comment(line: &str) -> &str {
    let bytes = line.as_bytes();
    let mut in_quote = false;
    for (i, &b) in bytes.iter().enumerate() {
        match b {
            b'\'' => in_quote = !in_quote,
            b'#' if !in_quote => return &line[..i],
            b'/' if !in_quote && bytes.get(i + 1) == Some(&b'/') => return &line[..i],
            _ => {}
        }
    }
    line
}

/// 1-based character column of byte offset `at` in `line`.
fn column_of(line: &str, at: usize) -> u32 {
    let at = at.min(line.len());
    let mut boundary = at;
    while !line.is_char_boundary(boundary) {
        boundary -= 1;
    }
    u32::try_from(line[..boundary].chars().count() + 1).unwrap_or(u32::MAX)
}

fn pos_at(raw_line: &str, line_no: u32, at: usize) -> Pos {
    Pos {
        line: line_no,
        column: column_of(raw_line, at),
    }
}

/// Byte offset of `sub` (a slice of `line`) within `line`.
fn offset_in(line: &str, sub: &str) -> usize {
    (sub.as_ptr() as usize).saturating_sub(line.as_ptr() as usize)
}

fn key_value(raw_line: &str, line: &str, line_no: u32) -> Result<KeyValue, FormatError> {
    let Some(eq) = line.find('=') else {
        let start = line.len() - line.trim_start().len();
        return Err(FormatError::syntax(
            pos_at(raw_line, line_no, start),
            quote(line.trim()),
            "`Key=value`",
        ));
    };
    let key = line[..eq].trim();
    let value_raw = &line[eq + 1..];
    let value = value_raw.trim();
    let key_pos = pos_at(raw_line, line_no, offset_in(line, line[..eq].trim_start()));
    let value_pos = pos_at(raw_line, line_no, offset_in(line, value_raw.trim_start()));
    if key.is_empty() {
        return Err(FormatError::syntax(key_pos, "`=`", "a key before `=`"));
    }
    Ok(KeyValue {
        key: key.to_string(),
        key_pos,
        value: unquote(value).to_string(),
        value_pos,
    })
}

fn unquote(value: &str) -> &str {
    let v = value.trim();
    if v.len() >= 2 && v.starts_with('\'') && v.ends_with('\'') {
        &v[1..v.len() - 1]
    } else {
        v
    }
}

fn var_line(
    var: &mut VarSection,
    raw_line: &str,
    line: &str,
    line_no: u32,
) -> Result<(), FormatError> {
    let kv = key_value(raw_line, line, line_no)?;
    let key = kv.key.to_ascii_lowercase();
    if key == "name" {
        var.name = Some(kv);
    } else if key == "range" {
        let numbers = bracketed_numbers(&kv.value, kv.value_pos)?;
        if numbers.len() != 2 {
            return Err(FormatError::syntax(
                kv.value_pos,
                quote(&kv.value),
                "a range `[min max]`",
            ));
        }
        var.range = Some((numbers[0], numbers[1], kv.value_pos));
    } else if key == "nummfs" {
        let n = kv.value.trim().parse::<usize>().map_err(|_| {
            FormatError::syntax(
                kv.value_pos,
                quote(&kv.value),
                "a count of membership functions",
            )
        })?;
        var.num_mfs = Some((n, kv.value_pos));
    } else if key.starts_with("mf") && key[2..].chars().all(|c| c.is_ascii_digit()) && key.len() > 2
    {
        var.mfs.push(mf_def(raw_line, line, line_no)?);
    } else {
        var.extra.push(kv);
    }
    Ok(())
}

/// `MFk='name':'type',[params]`
fn mf_def(raw_line: &str, line: &str, line_no: u32) -> Result<MfDef, FormatError> {
    let eq = line.find('=').unwrap_or(0);
    let rest = &line[eq + 1..];
    let mut cursor = Cursor {
        raw_line,
        line,
        line_no,
        at: eq + 1,
    };
    let _ = rest;
    cursor.skip_space();
    let (name, name_pos) = cursor.word("the membership function's name, as in 'low'")?;
    cursor.skip_space();
    cursor.expect(':', "`:` between the name and the type")?;
    cursor.skip_space();
    let (kind, kind_pos) = cursor.word("the membership function's type, as in 'trimf'")?;
    cursor.skip_space();
    cursor.expect(',', "`,` before the parameters")?;
    cursor.skip_space();
    let params_pos = cursor.pos();
    cursor.expect('[', "`[` opening the parameters")?;
    let inner_start = cursor.at;
    let Some(close) = line.rfind(']').filter(|c| *c >= inner_start) else {
        return Err(FormatError::syntax(
            cursor.pos(),
            quote(&line[inner_start..]),
            "`]` closing the parameters",
        ));
    };
    let trailing = line[close + 1..].trim();
    if !trailing.is_empty() {
        return Err(FormatError::syntax(
            pos_at(
                raw_line,
                line_no,
                close + 1 + (line[close + 1..].len() - line[close + 1..].trim_start().len()),
            ),
            quote(trailing),
            "the end of the line",
        ));
    }
    Ok(MfDef {
        name,
        name_pos,
        kind,
        kind_pos,
        params: line[inner_start..close].to_string(),
        params_pos,
    })
}

struct Cursor<'a> {
    raw_line: &'a str,
    line: &'a str,
    line_no: u32,
    at: usize,
}

impl Cursor<'_> {
    fn pos(&self) -> Pos {
        pos_at(self.raw_line, self.line_no, self.at)
    }

    fn peek(&self) -> Option<char> {
        self.line[self.at..].chars().next()
    }

    fn skip_space(&mut self) {
        while let Some(c) = self.peek() {
            if !c.is_whitespace() {
                break;
            }
            self.at += c.len_utf8();
        }
    }

    fn found(&self) -> String {
        match self.peek() {
            None => "the end of the line".to_string(),
            Some(_) => quote(&self.line[self.at..]),
        }
    }

    fn expect(&mut self, c: char, what: &str) -> Result<(), FormatError> {
        if self.peek() == Some(c) {
            self.at += 1;
            Ok(())
        } else {
            Err(FormatError::syntax(self.pos(), self.found(), what))
        }
    }

    /// A quoted `'word'` or a bare word (up to `:` `,` or space).
    fn word(&mut self, what: &str) -> Result<(String, Pos), FormatError> {
        let pos = self.pos();
        if self.peek() == Some('\'') {
            self.at += 1;
            let start = self.at;
            let Some(end) = self.line[start..].find('\'') else {
                return Err(FormatError::syntax(pos, self.found(), "a closing `'`"));
            };
            self.at = start + end + 1;
            let word = self.line[start..start + end].to_string();
            if word.is_empty() {
                return Err(FormatError::syntax(pos, "`''`", what));
            }
            return Ok((word, pos));
        }
        let start = self.at;
        while let Some(c) = self.peek() {
            if c == ':' || c == ',' || c.is_whitespace() {
                break;
            }
            self.at += c.len_utf8();
        }
        if self.at == start {
            return Err(FormatError::syntax(pos, self.found(), what));
        }
        Ok((self.line[start..self.at].to_string(), pos))
    }
}

/// `[a b c]` (brackets optional) → numbers; `nan`/`inf` accepted.
pub(crate) fn bracketed_numbers(text: &str, pos: Pos) -> Result<Vec<f64>, FormatError> {
    let inner = text.trim();
    let inner = inner.strip_prefix('[').unwrap_or(inner);
    let inner = inner.strip_suffix(']').unwrap_or(inner);
    inner
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
        .map(|s| parse_number(s).ok_or_else(|| FormatError::syntax(pos, quote(s), "a number")))
        .collect()
}

/// A number as MATLAB or fuzzylite write it (also `nan`, `inf`, `-inf`).
pub(crate) fn parse_number(text: &str) -> Option<f64> {
    let t = text.trim();
    let lower = t.to_ascii_lowercase();
    match lower.as_str() {
        "nan" | "+nan" | "-nan" => return Some(f64::NAN),
        "inf" | "+inf" | "infinity" => return Some(f64::INFINITY),
        "-inf" | "-infinity" => return Some(f64::NEG_INFINITY),
        _ => {}
    }
    if !t
        .chars()
        .all(|c| c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E'))
    {
        return None;
    }
    t.parse::<f64>().ok()
}

/// `i1 i2 ..., o1 o2 ... (w) : c`
fn rule_line(raw_line: &str, line: &str, line_no: u32) -> Result<RuleLine, FormatError> {
    let start = line.len() - line.trim_start().len();
    let pos = pos_at(raw_line, line_no, start);
    let expected = "a rule `inputs, outputs (weight) : connective`, as in `1 2, 3 (1) : 1`";
    let Some(comma) = line.find(',') else {
        return Err(FormatError::syntax(pos, quote(line.trim()), expected));
    };
    let inputs = codes(raw_line, line, line_no, 0, comma)?;
    let Some(open) = line[comma..].find('(').map(|i| i + comma) else {
        return Err(FormatError::syntax(
            pos_at(raw_line, line_no, line.trim_end().len()),
            "the end of the line",
            "the rule weight in parentheses, as in `(1)`",
        ));
    };
    let outputs = codes(raw_line, line, line_no, comma + 1, open)?;
    let Some(close) = line[open..].find(')').map(|i| i + open) else {
        return Err(FormatError::syntax(
            pos_at(raw_line, line_no, open),
            quote(&line[open..]),
            "`)` closing the weight",
        ));
    };
    let weight_codes = codes(raw_line, line, line_no, open + 1, close)?;
    let [weight] = weight_codes[..] else {
        return Err(FormatError::syntax(
            pos_at(raw_line, line_no, open),
            quote(&line[open..=close]),
            "one weight, as in `(1)`",
        ));
    };
    let after = &line[close + 1..];
    let Some(colon) = after.find(':').map(|i| i + close + 1) else {
        return Err(FormatError::syntax(
            pos_at(raw_line, line_no, line.trim_end().len()),
            "the end of the line",
            "`:` and the connective (1 = and, 2 = or)",
        ));
    };
    if !line[close + 1..colon].trim().is_empty() {
        let junk = line[close + 1..colon].trim();
        return Err(FormatError::syntax(
            pos_at(raw_line, line_no, offset_in(line, junk)),
            quote(junk),
            "`:`",
        ));
    }
    let connective_codes = codes(raw_line, line, line_no, colon + 1, line.len())?;
    let [connective] = connective_codes[..] else {
        return Err(FormatError::syntax(
            pos_at(raw_line, line_no, colon + 1),
            quote(line[colon + 1..].trim()),
            "one connective: 1 (and) or 2 (or)",
        ));
    };
    Ok(RuleLine {
        pos,
        inputs,
        outputs,
        weight,
        connective,
    })
}

fn codes(
    raw_line: &str,
    line: &str,
    line_no: u32,
    from: usize,
    to: usize,
) -> Result<Vec<Code>, FormatError> {
    let segment = &line[from..to];
    let mut out = Vec::new();
    let mut i = 0;
    let bytes = segment.as_bytes();
    while i < bytes.len() {
        if bytes[i].is_ascii_whitespace() || bytes[i] == b',' {
            i += 1;
            continue;
        }
        let start = i;
        while i < bytes.len() && !bytes[i].is_ascii_whitespace() && bytes[i] != b',' {
            i += 1;
        }
        let word = &segment[start..i];
        let pos = pos_at(raw_line, line_no, from + start);
        let value =
            parse_number(word).ok_or_else(|| FormatError::syntax(pos, quote(word), "a number"))?;
        out.push(Code { value, pos });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TIPPER: &str = "[System]\nName='tipper'\nType='mamdani'\n\n[Input1]\nName='service'\nRange=[0 10]\nNumMFs=2\nMF1='poor':'gaussmf',[1.5 0]\nMF2='good':'gaussmf',[1.5 5]\n\n[Output1]\nName='tip'\nRange=[0 30]\nNumMFs=1\nMF1='cheap':'trimf',[0 5 10]\n\n[Rules]\n1, 1 (1) : 1\n-2.3, 1 (0.5) : 2\n";

    #[test]
    fn sections_terms_and_rules() {
        let file = parse_fis_syntax(TIPPER).unwrap();
        assert_eq!(file.system_value("name").unwrap().value, "tipper");
        assert_eq!(file.inputs[0].mfs[1].kind, "gaussmf");
        assert_eq!(file.inputs[0].mfs[1].params, "1.5 5");
        assert_eq!(file.inputs[0].range.map(|r| (r.0, r.1)), Some((0.0, 10.0)));
        assert_eq!(file.rules.len(), 2);
        assert_eq!(file.rules[1].inputs[0].value, -2.3);
        assert_eq!(file.rules[1].weight.value, 0.5);
        assert_eq!(file.rules[1].connective.value, 2.0);
    }

    #[test]
    fn errors_have_line_and_column() {
        let text = TIPPER.replace(
            "MF2='good':'gaussmf',[1.5 5]",
            "MF2='good' 'gaussmf',[1.5 5]",
        );
        let err = parse_fis_syntax(&text).unwrap_err();
        assert_eq!(
            err.pos(),
            Pos {
                line: 10,
                column: 12
            }
        );
        assert!(err.to_string().contains("`:`"), "{err}");

        let text = TIPPER.replace("1, 1 (1) : 1", "1, 1 (1) 1");
        let err = parse_fis_syntax(&text).unwrap_err();
        assert_eq!(err.pos().line, 19);
        assert!(err.to_string().contains("connective"), "{err}");
    }
}
