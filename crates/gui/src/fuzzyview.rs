//! The pilot viewer: a fuzzy engine's membership functions sampled for
//! plotting, and its control surfaces (each output over two chosen inputs,
//! by default the first two, the other inputs held at the middle of their
//! ranges).

use super::protocol::{ServerMsg, SurfaceMsg, TermMsg, VariableMsg};
use fuzzynav_fuzzy::{Engine, NamedTerm};

/// Samples per membership curve.
const CURVE_SAMPLES: usize = 241;

fn sample_terms(min: f64, max: f64, terms: &[NamedTerm]) -> Vec<TermMsg> {
    terms
        .iter()
        .map(|t| TermMsg {
            name: t.name.clone(),
            points: (0..CURVE_SAMPLES)
                .map(|i| {
                    let x = min + (max - min) * i as f64 / (CURVE_SAMPLES - 1) as f64;
                    let m = t.membership(x);
                    [x, if m.is_finite() { m } else { 0.0 }]
                })
                .collect(),
        })
        .collect()
}

fn axis(min: f64, max: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| min + (max - min) * i as f64 / (n - 1) as f64)
        .collect()
}

/// Everything the viewer shows of `engine`, as a [`ServerMsg::Fuzzy`].
/// `resolution` samples per surface axis (2..=81, checked by the protocol);
/// `axes` the inputs on the surfaces' x and y axes.
pub fn view(
    controller: &str,
    engine: &mut Engine,
    resolution: usize,
    axes: Option<[usize; 2]>,
) -> Result<ServerMsg, String> {
    engine
        .validate()
        .map_err(|e| format!("{controller}: {e}"))?;
    let inputs: Vec<VariableMsg> = engine
        .inputs()
        .iter()
        .map(|v| VariableMsg {
            name: v.name.clone(),
            range: [v.minimum, v.maximum],
            terms: sample_terms(v.minimum, v.maximum, &v.terms),
        })
        .collect();
    let outputs: Vec<VariableMsg> = engine
        .outputs()
        .iter()
        .map(|v| VariableMsg {
            name: v.name.clone(),
            range: [v.minimum, v.maximum],
            terms: sample_terms(v.minimum, v.maximum, &v.terms),
        })
        .collect();
    let [ax, ay] = axes.unwrap_or([0, 1]);
    let two = inputs.len() > 1;
    if ax >= inputs.len().max(1) || (two && (ay >= inputs.len() || ax == ay)) {
        return Err(format!(
            "{controller} has {} inputs: no surface over inputs {ax} and {ay}",
            inputs.len()
        ));
    }
    let mut surfaces = Vec::new();
    if !inputs.is_empty() && !outputs.is_empty() {
        let xs = axis(inputs[ax].range[0], inputs[ax].range[1], resolution);
        let ys = if two {
            axis(inputs[ay].range[0], inputs[ay].range[1], resolution)
        } else {
            vec![0.0]
        };
        let mut x_in: Vec<f64> = inputs
            .iter()
            .map(|v| (v.range[0] + v.range[1]) / 2.0)
            .collect();
        let mut out = vec![0.0; outputs.len()];
        // values[o][j][i]
        let mut values = vec![vec![vec![f64::NAN; xs.len()]; ys.len()]; outputs.len()];
        for (j, &y) in ys.iter().enumerate() {
            for (i, &x) in xs.iter().enumerate() {
                x_in[ax] = x;
                if two {
                    x_in[ay] = y;
                }
                engine
                    .evaluate(&x_in, &mut out)
                    .map_err(|e| format!("{controller}: {e}"))?;
                for (o, v) in out.iter().enumerate() {
                    values[o][j][i] = *v;
                }
            }
        }
        for (o, vals) in values.into_iter().enumerate() {
            surfaces.push(SurfaceMsg {
                x: inputs[ax].name.clone(),
                y: if two {
                    inputs[ay].name.clone()
                } else {
                    String::new()
                },
                z: outputs[o].name.clone(),
                xs: xs.clone(),
                ys: ys.clone(),
                values: vals,
                z_range: outputs[o].range,
            });
        }
        engine.reset();
    }
    Ok(ServerMsg::Fuzzy {
        controller: controller.to_owned(),
        inputs,
        outputs,
        surfaces,
        axes: [ax, if two { ay } else { ax }],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use fuzzynav_fuzzy::{InputVariable, OutputVariable, RuleBlock, Term};

    fn engine() -> Engine {
        Engine::new("t")
            .with_input(
                InputVariable::new("D", -40.0, 40.0)
                    .with_term("NB", Term::ramp(0.0, -40.0).unwrap())
                    .with_term("PB", Term::ramp(0.0, 40.0).unwrap()),
            )
            .with_input(
                InputVariable::new("A", -180.0, 180.0)
                    .with_term("ZZ", Term::triangle(-180.0, 0.0, 180.0).unwrap()),
            )
            .with_output(
                OutputVariable::new("St", -85.0, 85.0)
                    .with_term("NM", Term::triangle(-85.0, -42.5, 0.0).unwrap())
                    .with_term("PM", Term::triangle(0.0, 42.5, 85.0).unwrap()),
            )
            .with_rule_block(
                RuleBlock::mamdani("r")
                    .with_rule("IF (D is NB) THEN (St is PM)")
                    .unwrap()
                    .with_rule("IF (D is PB) THEN (St is NM)")
                    .unwrap(),
            )
    }

    #[test]
    fn curves_and_surface_follow_the_engine() {
        let mut e = engine();
        let ServerMsg::Fuzzy {
            inputs,
            outputs,
            surfaces,
            ..
        } = view("tracing", &mut e, 5, None).unwrap()
        else {
            panic!()
        };
        assert_eq!(inputs.len(), 2);
        assert_eq!(outputs[0].terms.len(), 2);
        let nb = &inputs[0].terms[0];
        assert_eq!(nb.points.len(), CURVE_SAMPLES);
        assert_eq!(nb.points[0], [-40.0, 1.0]);
        assert_eq!(nb.points[CURVE_SAMPLES - 1][1], 0.0);
        let s = &surfaces[0];
        assert_eq!((s.xs.len(), s.ys.len()), (5, 5));
        // Right of the path (D = -40) steers CCW (positive), left of it CW.
        assert!(s.values[2][0] > 20.0, "{:?}", s.values[2]);
        assert!(s.values[2][4] < -20.0);
        // Axes swapped: D is now along y.
        let ServerMsg::Fuzzy { surfaces, .. } = view("tracing", &mut e, 5, Some([1, 0])).unwrap()
        else {
            panic!()
        };
        assert_eq!(surfaces[0].x, "A");
        assert!(surfaces[0].values[0][2] > 20.0);
        assert!(view("tracing", &mut e, 5, Some([0, 2])).is_err());
    }
}
