//! A rule viewer, like MATLAB's `ruleview`: one row per rule, one column
//! per variable. An input cell draws the term the rule reads, the input's
//! value as a red line and the degree it gives, filled; an output cell
//! draws the concluded term clipped at the rule's firing strength. The last
//! row shows each output's clipped terms together and its value.

use crate::fuzzy::{sample_term, CurveShape};
use crate::save::escape;
use fuzzynav_fuzzy::explain::RuleFiring;
use fuzzynav_fuzzy::{Engine, OutputVariable};
use std::fmt::Write as _;

const CELL_W: f64 = 150.0;
const CELL_H: f64 = 46.0;
const LABEL_W: f64 = 56.0;
const TOP: f64 = 46.0;
const FONT: &str = "font-family=\"DejaVu Sans\"";

/// The rule view of `engine` at `inputs` (input order), with the rules'
/// `firings` and the engine's `outputs` there.
pub fn rule_view_svg(
    engine: &Engine,
    inputs: &[f64],
    firings: &[RuleFiring],
    outputs: &[f64],
) -> String {
    let n_in = engine.inputs().len();
    let cols = n_in + engine.outputs().len();
    let w = LABEL_W + CELL_W * cols as f64 + 10.0;
    let h = TOP + CELL_H * (firings.len() + 1) as f64 + 30.0;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\" {FONT}>\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    // Column heads: the variable and its value.
    let heads = engine
        .inputs()
        .iter()
        .zip(inputs)
        .map(|(v, x)| (v.name.as_str(), *x))
        .chain(
            engine
                .outputs()
                .iter()
                .zip(outputs)
                .map(|(v, y)| (v.name.as_str(), *y)),
        );
    for (c, (name, value)) in heads.enumerate() {
        let _ = writeln!(
            svg,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"middle\">{} = {}</text>",
            LABEL_W + CELL_W * (c as f64 + 0.5),
            TOP - 14.0,
            escape(name),
            short(value)
        );
    }
    for (r, f) in firings.iter().enumerate() {
        let y0 = TOP + CELL_H * r as f64;
        let _ = writeln!(
            svg,
            "<text x=\"4\" y=\"{:.1}\" font-size=\"10\"><title>{}</title>{} {}</text>",
            y0 + CELL_H * 0.55,
            escape(&f.rule),
            f.number,
            short(f.strength)
        );
        for (c, v) in engine.inputs().iter().enumerate() {
            let read = read_term(&f.rule, &v.name);
            let term = read.as_deref().and_then(|t| v.term(t));
            let x0 = LABEL_W + CELL_W * c as f64;
            frame(&mut svg, x0, y0);
            if let Some(t) = term {
                let shape = sample_term(&t.term, t.height, v.minimum, v.maximum);
                // Filled up to the degree the input's value gives.
                let mu = t.membership(inputs[c]);
                curve(&mut svg, &shape, (v.minimum, v.maximum), x0, y0, Some(mu));
                value_line(&mut svg, inputs[c], (v.minimum, v.maximum), x0, y0, 1.2);
            }
        }
        for (k, v) in engine.outputs().iter().enumerate() {
            let x0 = LABEL_W + CELL_W * (n_in + k) as f64;
            frame(&mut svg, x0, y0);
            conclusions(&mut svg, f, v, x0, y0);
        }
    }
    // The last row: every output's clipped terms together, and its value.
    let y0 = TOP + CELL_H * firings.len() as f64 + 6.0;
    for (k, v) in engine.outputs().iter().enumerate() {
        let x0 = LABEL_W + CELL_W * (n_in + k) as f64;
        frame(&mut svg, x0, y0);
        for f in firings.iter().filter(|f| f.strength > 0.0) {
            conclusions(&mut svg, f, v, x0, y0);
        }
        if outputs[k].is_finite() {
            value_line(&mut svg, outputs[k], (v.minimum, v.maximum), x0, y0, 2.0);
        }
    }
    svg.push_str("</svg>\n");
    svg
}

/// The terms rule `f` concludes of output `v`, clipped at its strength,
/// in the cell at (`x0`, `y0`).
fn conclusions(svg: &mut String, f: &RuleFiring, v: &OutputVariable, x0: f64, y0: f64) {
    for (var, term) in &f.conclusions {
        if let (true, Some(t)) = (var == &v.name, v.term(term)) {
            let shape = sample_term(&t.term, t.height, v.minimum, v.maximum);
            curve(
                svg,
                &shape,
                (v.minimum, v.maximum),
                x0,
                y0,
                Some(f.strength),
            );
        }
    }
}

/// A variable's value as a red line across the cell at (`x0`, `y0`).
fn value_line(svg: &mut String, value: f64, (min, max): (f64, f64), x0: f64, y0: f64, width: f64) {
    let px = x0 + 2.0 + (CELL_W - 4.0) * (value.clamp(min, max) - min) / span(min, max);
    let _ = writeln!(
        svg,
        "<line x1=\"{px:.1}\" y1=\"{:.1}\" x2=\"{px:.1}\" y2=\"{:.1}\" stroke=\"#c00\" stroke-width=\"{width}\"/>",
        y0 + 2.0,
        y0 + CELL_H - 2.0
    );
}

fn span(min: f64, max: f64) -> f64 {
    if max > min {
        max - min
    } else {
        1.0
    }
}

fn short(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else {
        format!("{v:.3}")
    }
}

fn frame(svg: &mut String, x0: f64, y0: f64) {
    let _ = writeln!(
        svg,
        "<rect x=\"{x0:.1}\" y=\"{y0:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"#bbb\"/>",
        CELL_W,
        CELL_H
    );
}

/// The term name a rule reads of `variable` (`variable is [hedges] term`),
/// found in the rule's text.
fn read_term(rule: &str, variable: &str) -> Option<String> {
    let words: Vec<&str> = rule
        .split(|c: char| c.is_whitespace() || c == '(' || c == ')')
        .filter(|w| !w.is_empty())
        .collect();
    let then = words
        .iter()
        .position(|w| *w == "then")
        .unwrap_or(words.len());
    let i = words[..then].iter().position(|w| *w == variable)?;
    // Skip `is` and any hedges: the term is the last word before the next
    // connective.
    words[i + 1..then]
        .iter()
        .take_while(|w| !matches!(**w, "and" | "or"))
        .last()
        .map(|w| w.to_string())
}

/// Draw a term's curve in a cell, filled up to `clip` when given (the
/// output's clipped set), outlined otherwise.
fn curve(
    svg: &mut String,
    shape: &CurveShape,
    (min, max): (f64, f64),
    x0: f64,
    y0: f64,
    clip: Option<f64>,
) {
    let px = |x: f64| x0 + 2.0 + (CELL_W - 4.0) * (x - min) / span(min, max);
    let py = |mu: f64| y0 + CELL_H - 3.0 - (CELL_H - 8.0) * mu.clamp(0.0, 1.0);
    match shape {
        CurveShape::Line(points) => {
            let outline: Vec<String> = points
                .iter()
                .map(|&(x, mu)| format!("{:.1},{:.1}", px(x), py(mu)))
                .collect();
            let _ = writeln!(
                svg,
                "<polyline points=\"{}\" fill=\"none\" stroke=\"#335\" stroke-width=\"0.8\"/>",
                outline.join(" ")
            );
            if let Some(c) = clip {
                let mut fill: Vec<String> = points
                    .iter()
                    .map(|&(x, mu)| format!("{:.1},{:.1}", px(x), py(mu.min(c))))
                    .collect();
                if let (Some(&(a, _)), Some(&(b, _))) = (points.first(), points.last()) {
                    fill.push(format!("{:.1},{:.1}", px(b), py(0.0)));
                    fill.push(format!("{:.1},{:.1}", px(a), py(0.0)));
                }
                let _ = writeln!(
                    svg,
                    "<polygon points=\"{}\" fill=\"#3a7bd5\" fill-opacity=\"0.55\" stroke=\"none\"/>",
                    fill.join(" ")
                );
            }
        }
        CurveShape::Spike { x, height } => {
            let top = clip.map_or(*height, |c| height.min(c));
            let _ = writeln!(
                svg,
                "<line x1=\"{0:.1}\" y1=\"{1:.1}\" x2=\"{0:.1}\" y2=\"{2:.1}\" stroke=\"#3a7bd5\" stroke-width=\"3\"/>",
                px(*x),
                py(0.0),
                py(top)
            );
        }
        CurveShape::Unplottable(_) => {}
    }
}
