//! The control "surface" of a one-input engine: the output over the input,
//! as a line chart (what MATLAB's `gensurf` draws for one input).

use crate::fuzzy::{nice_ticks, tick_label};
use crate::save::escape;
use anyhow::{bail, Context};
use fuzzynav_fuzzy::Engine;
use std::fmt::Write as _;

/// Output `z` over input `x`, sampled.
pub struct CurvePlot {
    /// The input's name.
    pub x_name: String,
    /// The output's name.
    pub z_name: String,
    /// `(x, output)` samples, in increasing x (output NaN where no rule fired).
    pub points: Vec<(f64, f64)>,
    /// The output's range, for the y axis.
    pub range: (f64, f64),
}

/// Sample output `z` over input `x` (`samples` points); any other inputs
/// are held at `held` or mid-range.
pub fn curve(
    engine: &mut Engine,
    x: &str,
    z: &str,
    samples: usize,
    held: &[(usize, f64)],
) -> anyhow::Result<CurvePlot> {
    let names: Vec<String> = engine.inputs().iter().map(|v| v.name.clone()).collect();
    let xi = engine.input_index(x).with_context(|| {
        format!(
            "--surface: the engine has no input `{x}` (inputs: {})",
            names.join(", ")
        )
    })?;
    let Some(zi) = engine.output_index(z) else {
        let outputs: Vec<&str> = engine.outputs().iter().map(|v| v.name.as_str()).collect();
        bail!(
            "--surface: the engine has no output `{z}` (outputs: {})",
            outputs.join(", ")
        );
    };
    let mut inputs: Vec<f64> = engine
        .inputs()
        .iter()
        .map(|v| (v.minimum + v.maximum) / 2.0)
        .collect();
    for &(i, v) in held {
        if i == xi {
            bail!("--set {}: that input is the curve's axis", names[i]);
        }
        inputs[i] = v;
    }
    let (lo, hi) = (engine.inputs()[xi].minimum, engine.inputs()[xi].maximum);
    let mut outputs = vec![0.0; engine.outputs().len()];
    let mut points = Vec::with_capacity(samples);
    for k in 0..samples {
        let xv = lo + (hi - lo) * k as f64 / (samples.max(2) - 1) as f64;
        inputs[xi] = xv;
        engine.reset();
        engine.evaluate(&inputs, &mut outputs)?;
        points.push((xv, outputs[zi]));
    }
    let o = &engine.outputs()[zi];
    Ok(CurvePlot {
        x_name: x.to_string(),
        z_name: z.to_string(),
        points,
        range: (o.minimum, o.maximum),
    })
}

/// The curve as SVG: axes with round ticks, the output as a line (broken
/// where no rule fired).
pub fn curve_svg(title: &str, c: &CurvePlot) -> String {
    let (w, h) = (640.0, 400.0);
    let (l, r, t, b) = (64.0, 20.0, 40.0, 50.0);
    let (x0, x1) = c
        .points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, z), p| {
            (a.min(p.0), z.max(p.0))
        });
    let (y0, y1) = c.range;
    let span = |a: f64, b: f64| if b > a { b - a } else { 1.0 };
    let px = |x: f64| l + (w - l - r) * (x - x0) / span(x0, x1);
    let py = |y: f64| h - b - (h - t - b) * (y - y0) / span(y0, y1);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"DejaVu Sans\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{:.1}\" y=\"24\" font-size=\"15\" text-anchor=\"middle\">{}</text>\n",
        w / 2.0,
        escape(title)
    );
    let xt = nice_ticks(x0, x1, 8);
    for v in &xt {
        let _ = writeln!(
            s,
            "<line x1=\"{0:.1}\" y1=\"{1:.1}\" x2=\"{0:.1}\" y2=\"{2:.1}\" stroke=\"#e3e3e3\"/><text x=\"{0:.1}\" y=\"{3:.1}\" font-size=\"11\" text-anchor=\"middle\">{4}</text>",
            px(*v), t, h - b, h - b + 16.0, tick_label(*v, &xt)
        );
    }
    let yt = nice_ticks(y0, y1, 6);
    for v in &yt {
        let _ = writeln!(
            s,
            "<line x1=\"{0:.1}\" y1=\"{1:.1}\" x2=\"{2:.1}\" y2=\"{1:.1}\" stroke=\"#e3e3e3\"/><text x=\"{3:.1}\" y=\"{4:.1}\" font-size=\"11\" text-anchor=\"end\">{5}</text>",
            l, py(*v), w - r, l - 6.0, py(*v) + 4.0, tick_label(*v, &yt)
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"middle\">{}</text><text x=\"16\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"middle\" transform=\"rotate(-90 16 {:.1})\">{}</text>",
        (l + w - r) / 2.0, h - 12.0, escape(&c.x_name), (t + h - b) / 2.0, (t + h - b) / 2.0, escape(&c.z_name)
    );
    // One polyline per run of defined values.
    let mut run: Vec<String> = Vec::new();
    let flush = |run: &mut Vec<String>, s: &mut String| {
        if run.len() > 1 {
            let _ = writeln!(
                s,
                "<polyline points=\"{}\" fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"2\"/>",
                run.join(" ")
            );
        }
        run.clear();
    };
    for &(x, y) in &c.points {
        if y.is_finite() {
            run.push(format!(
                "{:.1},{:.1}",
                px(x),
                py(y.clamp(y0.min(y1), y1.max(y0)))
            ));
        } else {
            flush(&mut run, &mut s);
        }
    }
    flush(&mut run, &mut s);
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_one_input_engine_gives_a_curve() {
        let text = "Engine: e\nInputVariable: x\n  range: 0 1\n  term: hi Ramp 0 1\n\
            OutputVariable: y\n  range: 0 10\n  aggregation: none\n  defuzzifier: WeightedAverage TakagiSugeno\n\
            term: ten Constant 10\nRuleBlock: b\n  rule: if x is hi then y is ten\n";
        let mut e = fuzzynav_fuzzy::fll::parse(text).unwrap();
        let c = curve(&mut e, "x", "y", 11, &[]).unwrap();
        assert_eq!(c.points.len(), 11);
        // x = 0 fires nothing (NaN); elsewhere the one constant.
        assert!(c.points[0].1.is_nan());
        assert!(c.points[1..].iter().all(|p| (p.1 - 10.0).abs() < 1e-12));
        let svg = curve_svg("t", &c);
        assert_eq!(svg.matches("<polyline").count(), 1);
        assert!(crate::save::render_png(&svg).is_ok());
        assert!(curve(&mut e, "nope", "y", 11, &[]).is_err());
    }
}
