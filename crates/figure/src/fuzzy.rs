//! Figures of fuzzy engines, as SVG text: every variable's membership
//! functions (one panel per variable, terms labelled), and a control surface
//! as a heat map with a colour bar, like MATLAB's `gensurf`.
//!
//! The drawing code takes plain data ([`VariablePlot`], [`SurfacePlot`]);
//! the `from_engine` adapters sample an engine into that data, so the
//! layout code knows nothing of the engine and is easy to test.

use crate::save::escape;
use anyhow::{bail, Context};
use fuzzynav_fuzzy::{Engine, Term};
use std::fmt::Write as _;

/// One term's curve, sampled: `(x, μ)` points, or a spike at `x` of height `μ`.
pub struct TermCurve {
    /// The term's name (drawn as its label).
    pub name: String,
    /// What to draw.
    pub shape: CurveShape,
}

/// How a term is drawn.
pub enum CurveShape {
    /// A polyline through sampled points.
    Line(Vec<(f64, f64)>),
    /// A vertical stick (singletons, Takagi-Sugeno constants).
    Spike {
        /// Where.
        x: f64,
        /// How high (the term's height).
        height: f64,
    },
    /// Nothing to draw (e.g. a Takagi-Sugeno linear function); listed by name.
    Unplottable(String),
}

/// One panel: a variable's range and terms.
pub struct VariablePlot {
    /// Variable name.
    pub name: String,
    /// "input" or "output".
    pub role: &'static str,
    /// Range drawn on the x axis.
    pub min: f64,
    /// Range drawn on the x axis.
    pub max: f64,
    /// Its terms.
    pub terms: Vec<TermCurve>,
}

/// A control surface: `z[j][i]` is the output at `xs[i]`, `ys[j]`.
pub struct SurfacePlot {
    /// Name of the x input.
    pub x_name: String,
    /// Name of the y input.
    pub y_name: String,
    /// Name of the output.
    pub z_name: String,
    /// Sample positions along x (increasing).
    pub xs: Vec<f64>,
    /// Sample positions along y (increasing).
    pub ys: Vec<f64>,
    /// Output values (NaN where no rule fired).
    pub z: Vec<Vec<f64>>,
    /// Values the other inputs were held at, for the caption.
    pub held: Vec<(String, f64)>,
}

const PALETTE: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];
const FONT: &str = "font-family=\"DejaVu Sans\"";

/// "Nice" tick positions covering `[min, max]` with about `target` ticks.
pub fn nice_ticks(min: f64, max: f64, target: usize) -> Vec<f64> {
    if !(min.is_finite() && max.is_finite()) || max <= min {
        return vec![min];
    }
    let raw = (max - min) / target.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * magnitude);
    let first = (min / step).ceil() * step;
    let mut ticks = Vec::new();
    let mut k = 0.0;
    loop {
        let t = first + k * step;
        if t > max + step * 1e-9 {
            break;
        }
        // Avoid printing -0.
        ticks.push(if t.abs() < step * 1e-9 { 0.0 } else { t });
        k += 1.0;
        if ticks.len() > 50 {
            break;
        }
    }
    ticks
}

/// A tick label: as few decimals as the tick step needs.
pub(crate) fn tick_label(value: f64, ticks: &[f64]) -> String {
    let step = if ticks.len() > 1 {
        (ticks[1] - ticks[0]).abs()
    } else {
        1.0
    };
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10()).ceil().clamp(0.0, 6.0) as usize
    };
    let decimals = if decimals > 0 && (step * 10f64.powi(decimals as i32)).fract().abs() > 1e-6 {
        decimals + 1
    } else {
        decimals
    };
    format!("{value:.decimals$}")
}

/// Membership functions of every variable, one panel each, two columns.
pub fn memberships_svg(title: &str, variables: &[VariablePlot]) -> String {
    let (panel_w, panel_h) = (460.0, 250.0);
    let columns = if variables.len() > 1 { 2 } else { 1 };
    let rows = variables.len().div_ceil(columns).max(1);
    let width = panel_w * columns as f64;
    let height = 40.0 + panel_h * rows as f64;
    let mut svg = String::new();
    let _ = write!(
        svg,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" viewBox=\"0 0 {width} {height}\" {FONT}>\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"{}\" y=\"26\" font-size=\"18\" text-anchor=\"middle\">{}</text>\n",
        width / 2.0,
        escape(title)
    );
    for (index, variable) in variables.iter().enumerate() {
        let ox = panel_w * (index % columns) as f64;
        let oy = 40.0 + panel_h * (index / columns) as f64;
        panel(&mut svg, variable, ox, oy, panel_w, panel_h);
    }
    svg.push_str("</svg>\n");
    svg
}

fn panel(svg: &mut String, var: &VariablePlot, ox: f64, oy: f64, w: f64, h: f64) {
    let (left, right, top, bottom) = (ox + 50.0, ox + w - 20.0, oy + 46.0, oy + h - 45.0);
    let (min, max) = if var.max > var.min {
        (var.min, var.max)
    } else {
        (var.min - 0.5, var.min + 0.5)
    };
    let sx = |x: f64| left + (x - min) / (max - min) * (right - left);
    let sy = |mu: f64| bottom - mu.clamp(-0.05, 1.1) * (bottom - top) / 1.1;
    let _ = writeln!(
        svg,
        "<text x=\"{}\" y=\"{}\" font-size=\"14\" text-anchor=\"middle\">{} ({})</text>",
        (left + right) / 2.0,
        oy + 14.0,
        escape(&var.name),
        var.role
    );
    // Axes with ticks.
    let _ = writeln!(
        svg,
        "<rect x=\"{left}\" y=\"{top}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\" stroke-width=\"1\"/>",
        right - left,
        bottom - top
    );
    let x_ticks = nice_ticks(min, max, 6);
    for &t in &x_ticks {
        let x = sx(t);
        let _ = writeln!(
            svg,
            "<line x1=\"{x:.2}\" y1=\"{bottom}\" x2=\"{x:.2}\" y2=\"{}\" stroke=\"black\"/>\
             <text x=\"{x:.2}\" y=\"{}\" font-size=\"11\" text-anchor=\"middle\">{}</text>",
            bottom + 5.0,
            bottom + 18.0,
            tick_label(t, &x_ticks)
        );
    }
    for t in [0.0, 0.5, 1.0] {
        let y = sy(t);
        let _ = writeln!(
            svg,
            "<line x1=\"{}\" y1=\"{y:.2}\" x2=\"{left}\" y2=\"{y:.2}\" stroke=\"black\"/>\
             <line x1=\"{left}\" y1=\"{y:.2}\" x2=\"{right}\" y2=\"{y:.2}\" stroke=\"#dddddd\" stroke-dasharray=\"3,3\"/>\
             <text x=\"{}\" y=\"{:.2}\" font-size=\"11\" text-anchor=\"end\">{t}</text>",
            left - 5.0,
            left - 8.0,
            y + 4.0
        );
    }
    let _ = writeln!(
        svg,
        "<text x=\"{}\" y=\"{}\" font-size=\"12\" text-anchor=\"middle\">{}</text>\
         <text x=\"{}\" y=\"{}\" font-size=\"12\" text-anchor=\"middle\" transform=\"rotate(-90 {} {})\">μ</text>",
        (left + right) / 2.0,
        bottom + 34.0,
        escape(&var.name),
        ox + 16.0,
        (top + bottom) / 2.0,
        ox + 16.0,
        (top + bottom) / 2.0
    );
    let mut unplottable = Vec::new();
    let mut labels: Vec<(f64, f64, &str, &str)> = Vec::new();
    for (k, term) in var.terms.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let label_at = match &term.shape {
            CurveShape::Line(points) => {
                let mut path = String::new();
                for (i, &(x, mu)) in points.iter().filter(|(_, m)| m.is_finite()).enumerate() {
                    let _ = write!(
                        path,
                        "{}{:.2},{:.2} ",
                        if i == 0 { "M" } else { "L" },
                        sx(x),
                        sy(mu)
                    );
                }
                let _ = writeln!(
                    svg,
                    "<path d=\"{path}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\"/>"
                );
                // Label over the middle of the highest plateau.
                let top = points
                    .iter()
                    .map(|p| p.1)
                    .filter(|m| m.is_finite())
                    .fold(f64::NEG_INFINITY, f64::max);
                let at_top: Vec<f64> = points
                    .iter()
                    .filter(|(_, m)| m.is_finite() && *m >= top - 1e-9)
                    .map(|p| p.0)
                    .collect();
                match (at_top.first(), at_top.last()) {
                    (Some(a), Some(b)) => Some(((a + b) / 2.0, top)),
                    _ => None,
                }
            }
            CurveShape::Spike { x, height } => {
                let _ = writeln!(
                    svg,
                    "<line x1=\"{0:.2}\" y1=\"{1:.2}\" x2=\"{0:.2}\" y2=\"{2:.2}\" stroke=\"{colour}\" stroke-width=\"3\"/>",
                    sx(*x),
                    sy(0.0),
                    sy(*height)
                );
                Some((*x, *height))
            }
            CurveShape::Unplottable(why) => {
                unplottable.push(format!("{}: {why}", term.name));
                None
            }
        };
        if let Some((x, mu)) = label_at {
            labels.push((
                sx(x.clamp(min, max)),
                sy(mu) - 5.0,
                term.name.as_str(),
                colour,
            ));
        }
    }
    // Labels that would overlap go up a row (greedy, left to right).
    labels.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut placed: Vec<(f64, f64, usize)> = Vec::new();
    for (x, y, name, colour) in labels {
        let half = 3.3 * name.chars().count() as f64 + 3.0;
        let x = x.clamp(left + half, right - half);
        let row = (0..4)
            .find(|r| {
                !placed
                    .iter()
                    .any(|(a, b, pr)| pr == r && x - half < *b && x + half > *a)
            })
            .unwrap_or(3);
        placed.push((x - half, x + half, row));
        let _ = writeln!(
            svg,
            "<text x=\"{x:.2}\" y=\"{:.2}\" font-size=\"11\" text-anchor=\"middle\" fill=\"{colour}\">{}</text>",
            y - 11.0 * row as f64,
            escape(name)
        );
    }
    for (i, line) in unplottable.iter().enumerate() {
        let _ = writeln!(
            svg,
            "<text x=\"{}\" y=\"{}\" font-size=\"11\" fill=\"#555555\">{}</text>",
            left + 6.0,
            top + 14.0 + 13.0 * i as f64,
            escape(line)
        );
    }
}

/// Viridis-like colour for `t` in [0, 1].
pub fn colour(t: f64) -> (u8, u8, u8) {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let scaled = t * (STOPS.len() - 1) as f64;
    let i = (scaled.floor() as usize).min(STOPS.len() - 2);
    let f = scaled - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The control surface as a heat map with a colour bar and axes.
pub fn surface_svg(title: &str, surface: &SurfacePlot) -> String {
    let (width, height) = (640.0, 560.0);
    let (left, right, top, bottom) = (70.0, 500.0, 50.0, 480.0);
    let nx = surface.xs.len().max(1);
    let ny = surface.ys.len().max(1);
    let finite: Vec<f64> = surface
        .z
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    let (zmin, zmax) = match (
        finite.iter().copied().reduce(f64::min),
        finite.iter().copied().reduce(f64::max),
    ) {
        (Some(a), Some(b)) if b > a => (a, b),
        (Some(a), _) => (a - 0.5, a + 0.5),
        _ => (0.0, 1.0),
    };
    let (xmin, xmax) = (surface.xs[0], surface.xs[nx - 1]);
    let (ymin, ymax) = (surface.ys[0], surface.ys[ny - 1]);
    let cell_w = (right - left) / nx as f64;
    let cell_h = (bottom - top) / ny as f64;
    let mut svg = String::new();
    let _ = write!(
        svg,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" viewBox=\"0 0 {width} {height}\" {FONT}>\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"{}\" y=\"28\" font-size=\"17\" text-anchor=\"middle\">{}</text>\n",
        width / 2.0,
        escape(title)
    );
    let mut any_nan = false;
    for (j, row) in surface.z.iter().enumerate() {
        for (i, &v) in row.iter().enumerate() {
            let fill = if v.is_finite() {
                let (r, g, b) = colour((v - zmin) / (zmax - zmin));
                format!("rgb({r},{g},{b})")
            } else {
                any_nan = true;
                "#bbbbbb".to_string()
            };
            // Row j is y = ys[j]; y grows upwards.
            let _ = writeln!(
                svg,
                "<rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{fill}\" shape-rendering=\"crispEdges\"/>",
                left + i as f64 * cell_w,
                bottom - (j + 1) as f64 * cell_h,
                cell_w + 0.3,
                cell_h + 0.3
            );
        }
    }
    let _ = writeln!(
        svg,
        "<rect x=\"{left}\" y=\"{top}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>",
        right - left,
        bottom - top
    );
    // Cell centres are at the sample positions.
    let sx = |x: f64| {
        left + cell_w / 2.0
            + (x - xmin) / (xmax - xmin).max(f64::MIN_POSITIVE) * (right - left - cell_w)
    };
    let sy = |y: f64| {
        bottom
            - cell_h / 2.0
            - (y - ymin) / (ymax - ymin).max(f64::MIN_POSITIVE) * (bottom - top - cell_h)
    };
    let x_ticks = nice_ticks(xmin, xmax, 6);
    for &t in &x_ticks {
        let x = sx(t);
        let _ = writeln!(
            svg,
            "<line x1=\"{x:.2}\" y1=\"{bottom}\" x2=\"{x:.2}\" y2=\"{}\" stroke=\"black\"/>\
             <text x=\"{x:.2}\" y=\"{}\" font-size=\"12\" text-anchor=\"middle\">{}</text>",
            bottom + 5.0,
            bottom + 19.0,
            tick_label(t, &x_ticks)
        );
    }
    let y_ticks = nice_ticks(ymin, ymax, 6);
    for &t in &y_ticks {
        let y = sy(t);
        let _ = writeln!(
            svg,
            "<line x1=\"{}\" y1=\"{y:.2}\" x2=\"{left}\" y2=\"{y:.2}\" stroke=\"black\"/>\
             <text x=\"{}\" y=\"{:.2}\" font-size=\"12\" text-anchor=\"end\">{}</text>",
            left - 5.0,
            left - 8.0,
            y + 4.0,
            tick_label(t, &y_ticks)
        );
    }
    let _ = writeln!(
        svg,
        "<text x=\"{}\" y=\"{}\" font-size=\"14\" text-anchor=\"middle\">{}</text>\
         <text x=\"18\" y=\"{}\" font-size=\"14\" text-anchor=\"middle\" transform=\"rotate(-90 18 {})\">{}</text>",
        (left + right) / 2.0,
        bottom + 40.0,
        escape(&surface.x_name),
        (top + bottom) / 2.0,
        (top + bottom) / 2.0,
        escape(&surface.y_name)
    );
    // Colour bar.
    let (bar_left, bar_w) = (530.0, 22.0);
    let steps = 64;
    for k in 0..steps {
        let t0 = k as f64 / steps as f64;
        let (r, g, b) = colour(t0 + 0.5 / steps as f64);
        let y = bottom - (k + 1) as f64 * (bottom - top) / steps as f64;
        let _ = writeln!(
            svg,
            "<rect x=\"{bar_left}\" y=\"{y:.2}\" width=\"{bar_w}\" height=\"{:.2}\" fill=\"rgb({r},{g},{b})\" shape-rendering=\"crispEdges\"/>",
            (bottom - top) / steps as f64 + 0.3
        );
    }
    let _ = writeln!(
        svg,
        "<rect x=\"{bar_left}\" y=\"{top}\" width=\"{bar_w}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\
         <text x=\"{}\" y=\"{}\" font-size=\"13\" text-anchor=\"middle\">{}</text>",
        bottom - top,
        bar_left + bar_w / 2.0,
        top - 8.0,
        escape(&surface.z_name)
    );
    let z_ticks = nice_ticks(zmin, zmax, 6);
    for &t in &z_ticks {
        let y = bottom - (t - zmin) / (zmax - zmin) * (bottom - top);
        let _ = writeln!(
            svg,
            "<line x1=\"{0}\" y1=\"{y:.2}\" x2=\"{1}\" y2=\"{y:.2}\" stroke=\"black\"/>\
             <text x=\"{2}\" y=\"{3:.2}\" font-size=\"12\">{4}</text>",
            bar_left + bar_w,
            bar_left + bar_w + 5.0,
            bar_left + bar_w + 8.0,
            y + 4.0,
            tick_label(t, &z_ticks)
        );
    }
    let mut caption = String::new();
    if !surface.held.is_empty() {
        let held: Vec<String> = surface
            .held
            .iter()
            .map(|(n, v)| format!("{n} = {v}"))
            .collect();
        caption.push_str(&format!("other inputs held at {}", held.join(", ")));
    }
    if any_nan {
        if !caption.is_empty() {
            caption.push_str("; ");
        }
        caption.push_str("grey: no rule fired (NaN)");
    }
    if !caption.is_empty() {
        let _ = writeln!(
            svg,
            "<text x=\"{left}\" y=\"{}\" font-size=\"12\" fill=\"#333333\">{}</text>",
            height - 12.0,
            escape(&caption)
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// `term` sampled for drawing between `min` and `max` (its corners exactly),
/// scaled to `height`; spikes for singletons, a note for what cannot be drawn.
pub fn sample_term(term: &Term, height: f64, min: f64, max: f64) -> CurveShape {
    match term {
        Term::Singleton { value } => CurveShape::Spike { x: *value, height },
        Term::Constant { value } => CurveShape::Spike { x: *value, height },
        Term::Linear { .. } => CurveShape::Unplottable("linear function of the inputs".to_string()),
        Term::Function(f) if !f.variables().is_empty() => {
            CurveShape::Unplottable(format!("function of other variables: {}", f.text()))
        }
        _ => {
            let n = 400;
            let mut xs: Vec<f64> = (0..=n)
                .map(|i| min + (max - min) * i as f64 / n as f64)
                .collect();
            // Corners of piece-wise linear shapes exactly.
            for p in term.parameters() {
                if p > min && p < max {
                    xs.push(p);
                }
            }
            xs.sort_by(f64::total_cmp);
            xs.dedup();
            CurveShape::Line(
                xs.into_iter()
                    .map(|x| (x, height * term.membership(x)))
                    .collect(),
            )
        }
    }
}

/// Every input and output variable of `engine`, with its terms sampled.
pub fn variable_plots(engine: &Engine) -> Vec<VariablePlot> {
    let mut plots = Vec::new();
    let mut add = |name: &str,
                   role: &'static str,
                   min: f64,
                   max: f64,
                   terms: &[fuzzynav_fuzzy::NamedTerm]| {
        plots.push(VariablePlot {
            name: name.to_string(),
            role,
            min,
            max,
            terms: terms
                .iter()
                .map(|t| TermCurve {
                    name: t.name.clone(),
                    shape: sample_term(&t.term, t.height, min, max),
                })
                .collect(),
        });
    };
    for v in engine.inputs() {
        add(&v.name, "input", v.minimum, v.maximum, &v.terms);
    }
    for v in engine.outputs() {
        add(&v.name, "output", v.minimum, v.maximum, &v.terms);
    }
    plots
}

/// Most defuzzifier samples a control surface may take in all (points ×
/// samples per point): about ten seconds of evaluation.
pub const MAX_SURFACE_SAMPLES: u64 = 1_000_000_000;

/// The control surface of output `z` over inputs `x` and `y` (`samples`
/// per axis), the other inputs held at `held` or mid-range. Errors name the
/// variable that does not exist (as `--surface`/`--set` arguments).
pub fn surface(
    engine: &mut Engine,
    x: &str,
    y: &str,
    z: &str,
    samples: usize,
    held: &[(usize, f64)],
) -> anyhow::Result<SurfacePlot> {
    let names: Vec<String> = engine.inputs().iter().map(|v| v.name.clone()).collect();
    let find = |name: &str| {
        engine.input_index(name).with_context(|| {
            format!(
                "--surface: the engine has no input `{name}` (inputs: {})",
                names.join(", ")
            )
        })
    };
    let xi = find(x)?;
    let yi = find(y)?;
    if xi == yi {
        bail!("--surface: X and Y must be two different inputs");
    }
    let Some(zi) = engine.output_index(z) else {
        let outputs: Vec<&str> = engine.outputs().iter().map(|v| v.name.as_str()).collect();
        bail!(
            "--surface: the engine has no output `{z}` (outputs: {})",
            outputs.join(", ")
        );
    };
    // Every output is computed at every point: bound the samples all
    // sampled defuzzifiers take together, so a huge resolution is refused
    // at once instead of running for minutes.
    let per_point: u64 = engine
        .outputs()
        .iter()
        .filter_map(|o| match o.defuzzifier.and_then(|d| d.resolution()) {
            Some(fuzzynav_fuzzy::Resolution::Samples(n)) => Some(u64::from(n)),
            _ => None,
        })
        .sum();
    let work = (samples as u64).pow(2).saturating_mul(per_point.max(1));
    if work > MAX_SURFACE_SAMPLES {
        bail!(
            "--surface: {samples}² points × {per_point} defuzzifier samples each is {work} samples, more than {MAX_SURFACE_SAMPLES}; lower --samples or the defuzzifiers' resolution"
        );
    }
    let axis = |i: usize| {
        let v = &engine.inputs()[i];
        (0..samples)
            .map(|k| v.minimum + (v.maximum - v.minimum) * k as f64 / (samples - 1) as f64)
            .collect::<Vec<f64>>()
    };
    let xs = axis(xi);
    let ys = axis(yi);
    let mut inputs: Vec<f64> = engine
        .inputs()
        .iter()
        .map(|v| (v.minimum + v.maximum) / 2.0)
        .collect();
    for &(i, v) in held {
        if i == xi || i == yi {
            bail!("--set {}: that input is an axis of the surface", names[i]);
        }
        inputs[i] = v;
    }
    let held_names: Vec<(String, f64)> = (0..inputs.len())
        .filter(|&i| i != xi && i != yi)
        .map(|i| (names[i].clone(), inputs[i]))
        .collect();
    let mut outputs = vec![0.0; engine.outputs().len()];
    let mut grid = Vec::with_capacity(ys.len());
    for &yv in &ys {
        let mut row = Vec::with_capacity(xs.len());
        for &xv in &xs {
            inputs[xi] = xv;
            inputs[yi] = yv;
            engine.reset();
            engine.evaluate(&inputs, &mut outputs)?;
            row.push(outputs[zi]);
        }
        grid.push(row);
    }
    Ok(SurfacePlot {
        x_name: x.to_string(),
        y_name: y.to_string(),
        z_name: z.to_string(),
        xs,
        ys,
        z: grid,
        held: held_names,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        assert_eq!(
            nice_ticks(0.0, 10.0, 5),
            vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
        );
        assert_eq!(nice_ticks(-1.0, 1.0, 4), vec![-1.0, -0.5, 0.0, 0.5, 1.0]);
        let t = nice_ticks(0.0, 6.5, 6);
        assert!(t.first() == Some(&0.0) && *t.last().unwrap() <= 6.5);
    }

    #[test]
    fn colour_map_runs_dark_to_bright() {
        let (r0, g0, b0) = colour(0.0);
        let (r1, g1, b1) = colour(1.0);
        assert!(
            u32::from(r0) + u32::from(g0) + u32::from(b0)
                < u32::from(r1) + u32::from(g1) + u32::from(b1)
        );
    }
}
