//! Engines whose outputs feed later engines' inputs (hierarchical fuzzy
//! systems, e.g. a pilot whose weight `K` engine feeds a blending stage).
//!
//! Wiring is by name: an input of engine `n` is fed by the most recent
//! earlier engine's output of the same name; inputs no earlier engine
//! produces become the chain's external inputs (first appearance order,
//! shared by name). Evaluation is allocation-free once built.
//!
//! ```
//! use fuzzynav_fuzzy::{fll, Chain};
//! let first = fll::parse("Engine: a
//! InputVariable: x
//!   range: 0 1
//!   term: hi Ramp 0 1
//! OutputVariable: y
//!   range: 0 1
//!   aggregation: none
//!   defuzzifier: WeightedAverage TakagiSugeno
//!   term: one Constant 1
//! RuleBlock: r
//!   rule: if x is hi then y is one")?;
//! let second = fll::parse("Engine: b
//! InputVariable: y
//!   range: 0 1
//!   term: hi Ramp 0 1
//! OutputVariable: z
//!   range: 0 10
//!   aggregation: none
//!   defuzzifier: WeightedAverage TakagiSugeno
//!   term: ten Constant 10
//! RuleBlock: r
//!   rule: if y is hi then z is ten")?;
//! let mut chain = Chain::new(vec![first, second])?;
//! assert_eq!(chain.input_names(), ["x"]);
//! let mut out = [0.0; 2];
//! chain.evaluate(&[0.5], &mut out)?;
//! assert_eq!(out, [1.0, 10.0]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::engine::{Engine, EngineError};

#[derive(Debug, Clone, Copy)]
enum Source {
    External(usize),
    Output { engine: usize, index: usize },
}

/// A pipeline of engines wired by variable name.
#[derive(Debug, Clone)]
pub struct Chain {
    engines: Vec<Engine>,
    sources: Vec<Vec<Source>>,
    inputs: Vec<String>,
    outputs: Vec<String>,
    in_buf: Vec<Vec<f64>>,
    out_buf: Vec<Vec<f64>>,
}

impl Chain {
    /// Wires and builds the engines (each is validated).
    pub fn new(mut engines: Vec<Engine>) -> Result<Chain, EngineError> {
        let mut inputs: Vec<String> = Vec::new();
        let mut sources = Vec::with_capacity(engines.len());
        for e in engines.iter_mut() {
            e.build()?;
            sources.push(vec![Source::External(0); e.inputs().len()]);
        }
        // The most recent earlier producer of a name feeds the input.
        for n in 0..engines.len() {
            for (k, v) in engines[n].inputs().iter().enumerate() {
                let producer = (0..n).rev().find_map(|m| {
                    engines[m]
                        .output_index(&v.name)
                        .map(|index| Source::Output { engine: m, index })
                });
                sources[n][k] = match producer {
                    Some(p) => p,
                    None => {
                        let i = match inputs.iter().position(|x| x == &v.name) {
                            Some(i) => i,
                            None => {
                                inputs.push(v.name.clone());
                                inputs.len() - 1
                            }
                        };
                        Source::External(i)
                    }
                };
            }
        }
        let outputs = engines
            .iter()
            .flat_map(|e| e.outputs().iter().map(|o| o.name.clone()))
            .collect();
        let in_buf = engines
            .iter()
            .map(|e| vec![0.0; e.inputs().len()])
            .collect();
        let out_buf = engines
            .iter()
            .map(|e| vec![0.0; e.outputs().len()])
            .collect();
        Ok(Chain {
            engines,
            sources,
            inputs,
            outputs,
            in_buf,
            out_buf,
        })
    }

    /// The chain's external inputs, in the order [`Chain::evaluate`] takes them.
    pub fn input_names(&self) -> &[String] {
        &self.inputs
    }

    /// Every engine's outputs, engine by engine, in [`Chain::evaluate`] order.
    pub fn output_names(&self) -> &[String] {
        &self.outputs
    }

    /// The engines.
    pub fn engines(&self) -> &[Engine] {
        &self.engines
    }

    /// Evaluates the engines in order (a NaN input propagates downstream).
    pub fn evaluate(&mut self, inputs: &[f64], outputs: &mut [f64]) -> Result<(), EngineError> {
        if inputs.len() != self.inputs.len() {
            return Err(EngineError::Arity {
                what: "inputs",
                expected: self.inputs.len(),
                found: inputs.len(),
            });
        }
        if outputs.len() != self.outputs.len() {
            return Err(EngineError::Arity {
                what: "outputs",
                expected: self.outputs.len(),
                found: outputs.len(),
            });
        }
        let mut at = 0;
        for n in 0..self.engines.len() {
            for (k, s) in self.sources[n].iter().enumerate() {
                self.in_buf[n][k] = match *s {
                    Source::External(i) => inputs[i],
                    Source::Output { engine, index } => self.out_buf[engine][index],
                };
            }
            let out = &mut self.out_buf[n];
            self.engines[n].evaluate(&self.in_buf[n], out)?;
            let m = out.len();
            outputs[at..at + m].copy_from_slice(out);
            at += m;
        }
        Ok(())
    }
}
