//! `fuzzynav.Engine`: a fuzzy engine read from `.fll`, `.fis` or `.fcl`
//! (`fuzzynav_fuzzy::load_file`), evaluated one call at a time
//! (`process`) or over a NumPy array of rows in one Rust loop with the GIL
//! released (`evaluate`); its variables, terms and rules readable, its
//! terms editable (what `fuzzynav.tune` searches), and saved back.

use std::collections::HashMap;
use std::path::PathBuf;

use fuzzynav_fuzzy::{Engine, Format, NamedTerm, Term, TermKind};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::error::{message, to_py};

/// A fuzzy inference engine (Mamdani, Larsen, Takagi–Sugeno, Tsukamoto).
#[pyclass(name = "Engine", module = "fuzzynav")]
pub struct PyEngine {
    engine: Engine,
}

/// The format a name such as `"fll"`, `"FCL"` or `".fis"` names.
fn format_of(name: &str) -> PyResult<Format> {
    let ext = name.trim_start_matches('.').to_ascii_lowercase();
    Format::ALL
        .into_iter()
        .find(|f| f.extension() == ext)
        .ok_or_else(|| {
            message(format!(
                "unknown engine format `{name}` (use fcl, fis or fll)"
            ))
        })
}

fn terms_list<'py>(py: Python<'py>, terms: &[NamedTerm]) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty_bound(py);
    for t in terms {
        let d = PyDict::new_bound(py);
        d.set_item("name", &t.name)?;
        d.set_item("kind", t.term.kind().name())?;
        d.set_item("parameters", t.term.parameters())?;
        d.set_item("height", t.height)?;
        list.append(d)?;
    }
    Ok(list)
}

impl PyEngine {
    /// The terms of the variable called `variable` (input or output).
    fn terms_mut(&mut self, variable: &str) -> PyResult<&mut Vec<NamedTerm>> {
        if let Some(i) = self.engine.input_index(variable) {
            return Ok(&mut self.engine.inputs_mut()[i].terms);
        }
        if let Some(i) = self.engine.output_index(variable) {
            return Ok(&mut self.engine.outputs_mut()[i].terms);
        }
        Err(message(format!(
            "engine `{}` has no variable called `{variable}`",
            self.engine.name()
        )))
    }
}

#[pymethods]
impl PyEngine {
    /// Load an engine file; the format comes from the extension (`.fll`,
    /// `.fis`, `.fcl`). Errors carry `path:line:column: message`.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<PyEngine> {
        let engine = fuzzynav_fuzzy::load_file(&path).map_err(to_py)?;
        engine
            .validate()
            .map_err(|e| message(format!("{}: {e}", path.display())))?;
        Ok(PyEngine { engine })
    }

    /// Read an engine from `text` in `format` (`"fll"`, `"fis"` or
    /// `"fcl"`); `source` names the text in errors (`source:line:column`).
    #[staticmethod]
    #[pyo3(signature = (text, format, source = "<string>"))]
    fn from_text(text: &str, format: &str, source: &str) -> PyResult<PyEngine> {
        let engine = fuzzynav_fuzzy::load_str(text, format_of(format)?)
            .map_err(|e| message(format!("{source}:{e}")))?;
        engine
            .validate()
            .map_err(|e| message(format!("{source}: {e}")))?;
        Ok(PyEngine { engine })
    }

    /// Save to `path` in the format its extension names (validated and
    /// rendered whole before the file is touched).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        fuzzynav_fuzzy::save_file(&self.engine, path).map_err(to_py)
    }

    /// The engine as text in `format` (`"fll"`, `"fis"`, `"fcl"`),
    /// losslessly: it reads back as the same engine.
    fn to_text(&self, format: &str) -> PyResult<String> {
        self.engine.validate().map_err(to_py)?;
        fuzzynav_fuzzy::save_str(&self.engine, format_of(format)?).map_err(to_py)
    }

    /// The engine's name.
    #[getter]
    fn name(&self) -> &str {
        self.engine.name()
    }

    /// Its free-text description.
    #[getter]
    fn description(&self) -> &str {
        self.engine.description()
    }

    /// Its kind by its operators: "Mamdani", "Larsen", "TakagiSugeno",
    /// "Tsukamoto", "Hybrid" or "Unknown".
    #[getter]
    fn kind(&self) -> String {
        format!("{:?}", self.engine.kind())
    }

    /// Input names, in the column order of `evaluate`.
    #[getter]
    fn input_names(&self) -> Vec<String> {
        self.engine
            .inputs()
            .iter()
            .map(|v| v.name.clone())
            .collect()
    }

    /// Output names, in the column order of `evaluate`'s result.
    #[getter]
    fn output_names(&self) -> Vec<String> {
        self.engine
            .outputs()
            .iter()
            .map(|v| v.name.clone())
            .collect()
    }

    /// The input variables: name, range, enabled, lock_range and terms
    /// (name, kind, parameters in fuzzylite order, height).
    #[getter]
    fn inputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty_bound(py);
        for v in self.engine.inputs() {
            let d = PyDict::new_bound(py);
            d.set_item("name", &v.name)?;
            d.set_item("minimum", v.minimum)?;
            d.set_item("maximum", v.maximum)?;
            d.set_item("enabled", v.enabled)?;
            d.set_item("lock_range", v.lock_range)?;
            d.set_item("terms", terms_list(py, &v.terms)?)?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// The output variables, as `inputs`, with the defuzzifier and the
    /// default value.
    #[getter]
    fn outputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty_bound(py);
        for v in self.engine.outputs() {
            let d = PyDict::new_bound(py);
            d.set_item("name", &v.name)?;
            d.set_item("minimum", v.minimum)?;
            d.set_item("maximum", v.maximum)?;
            d.set_item("enabled", v.enabled)?;
            d.set_item("lock_range", v.lock_range)?;
            d.set_item(
                "defuzzifier",
                v.defuzzifier.as_ref().map(|f| f.kind().name()),
            )?;
            d.set_item("default_value", v.default_value)?;
            d.set_item("terms", terms_list(py, &v.terms)?)?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// Every rule: its block's name, its text, weight and whether enabled.
    #[getter]
    fn rules<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty_bound(py);
        for b in self.engine.rule_blocks() {
            for r in &b.rules {
                let d = PyDict::new_bound(py);
                d.set_item("block", &b.name)?;
                d.set_item("text", r.source.trim())?;
                d.set_item("weight", r.weight)?;
                d.set_item("enabled", r.enabled)?;
                list.append(d)?;
            }
        }
        Ok(list)
    }

    /// Replace the parameters of term `term` of variable `variable`
    /// (same kind, parameters in the order `inputs`/`outputs` list them);
    /// `height` None keeps the term's height. The rules are untouched.
    #[pyo3(signature = (variable, term, parameters, height = None))]
    fn set_term(
        &mut self,
        variable: &str,
        term: &str,
        parameters: Vec<f64>,
        height: Option<f64>,
    ) -> PyResult<()> {
        let name = self.engine.name().to_string();
        let terms = self.terms_mut(variable)?;
        let t = terms.iter_mut().find(|t| t.name == term).ok_or_else(|| {
            message(format!(
                "engine `{name}`, variable `{variable}`: no term called `{term}`"
            ))
        })?;
        let kind: TermKind = t.term.kind();
        if kind == TermKind::Function {
            return Err(message(format!(
                "engine `{name}`, variable `{variable}`, term `{term}`: a Function term has a formula, not parameters"
            )));
        }
        let (new, h): (Term, f64) = Term::from_parameters(kind, &parameters).map_err(|e| {
            message(format!(
                "engine `{name}`, variable `{variable}`, term `{term}`: {e}"
            ))
        })?;
        t.term = new;
        t.height = height.unwrap_or(if h != 1.0 { h } else { t.height });
        Ok(())
    }

    /// Evaluate once: `inputs` maps input names to values (every input
    /// must be given); returns a dict of output names to values. A NaN
    /// input makes every output NaN.
    fn process(&mut self, py: Python<'_>, inputs: HashMap<String, f64>) -> PyResult<PyObject> {
        let n = self.engine.inputs().len();
        let mut row = vec![f64::NAN; n];
        let mut given = 0;
        for (k, v) in &inputs {
            let i = self.engine.input_index(k).ok_or_else(|| {
                message(format!(
                    "engine `{}` has no input called `{k}` (inputs: {})",
                    self.engine.name(),
                    self.input_names().join(", ")
                ))
            })?;
            row[i] = *v;
            given += 1;
        }
        if given < n {
            let missing: Vec<String> = self
                .engine
                .inputs()
                .iter()
                .filter(|v| !inputs.contains_key(&v.name))
                .map(|v| v.name.clone())
                .collect();
            return Err(message(format!(
                "engine `{}`: no value for input(s) {}",
                self.engine.name(),
                missing.join(", ")
            )));
        }
        let mut out = vec![0.0; self.engine.outputs().len()];
        self.engine.evaluate(&row, &mut out).map_err(to_py)?;
        let d = PyDict::new_bound(py);
        for (v, x) in self.engine.outputs().iter().zip(out) {
            d.set_item(&v.name, x)?;
        }
        Ok(d.into_any().unbind())
    }

    /// Evaluate every row of a 2-D float array (one column per input, in
    /// `input_names` order) in one Rust loop with the GIL released; returns
    /// an array with one column per output. Rows run in order, so state
    /// (lock_previous) carries from row to row as in a loop of `process`.
    fn evaluate<'py>(
        &mut self,
        py: Python<'py>,
        rows: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let view = rows.as_array();
        let (n, cols) = view.dim();
        let inputs = self.engine.inputs().len();
        let outputs = self.engine.outputs().len();
        if cols != inputs {
            return Err(message(format!(
                "engine `{}` has {inputs} input(s) ({}); the array has {cols} column(s)",
                self.engine.name(),
                self.input_names().join(", ")
            )));
        }
        let engine = &mut self.engine;
        let result = py.allow_threads(|| -> Result<Vec<f64>, fuzzynav_fuzzy::EngineError> {
            let mut out = vec![0.0; n * outputs];
            let mut row = vec![0.0; inputs];
            for (i, r) in view.outer_iter().enumerate() {
                for (dst, src) in row.iter_mut().zip(r.iter()) {
                    *dst = *src;
                }
                engine.evaluate(&row, &mut out[i * outputs..(i + 1) * outputs])?;
            }
            Ok(out)
        });
        let out = result.map_err(to_py)?;
        PyArray1::from_vec_bound(py, out).reshape([n, outputs])
    }

    /// Forget the outputs' previous values (lock_previous state).
    fn reset(&mut self) {
        self.engine.reset();
    }

    fn __repr__(&self) -> String {
        format!(
            "Engine({:?}, {:?}, inputs={:?}, outputs={:?})",
            self.engine.name(),
            format!("{:?}", self.engine.kind()),
            self.input_names(),
            self.output_names()
        )
    }
}
