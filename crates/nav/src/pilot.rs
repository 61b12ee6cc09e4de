//! The fuzzy pilot (thesis ch. 5 §4.1, fig. 16–18): three rule bases and
//! the blend of their outputs.
//!
//! ```text
//!   A, D ───────────► tracing   ──► St, Vt ─┐
//!   DF, DL, DR, DF2 ─► avoidance ──► Sa, Va ─┼─► S = Sa·K + St·(1−K)
//!   DF, DL, DR ─────► weight    ──► K ──────┘   V = Va·K + Vt·(1−K)
//! ```
//!
//! The rule bases are data: FCL files, by default the thesis's
//! (`controllers/tracing.fcl`, `avoidance.fcl`, `weight.fcl`, built into
//! the crate); [`Pilot::load_dir`] takes another folder with the same three
//! file names, so a user can swap controllers without recompiling.
//!
//! The variables are found by name once, when the pilot is built; each
//! cycle then evaluates the three engines through fixed-size input and
//! output buffers, with no allocation.

use std::path::{Path, PathBuf};

use fuzzynav_fuzzy::Engine;

use crate::input::SonarInputs;
use crate::motor::{S_MAX, V_MAX};

/// The thesis's tracing rule base (ch. 5 §4.4), as shipped.
pub const TRACING_FCL: &str = include_str!("../controllers/tracing.fcl");
/// The thesis's avoidance rule base (ch. 5 §4.4), as shipped.
pub const AVOIDANCE_FCL: &str = include_str!("../controllers/avoidance.fcl");
/// The thesis's weight (K) rule base (ch. 5 §4.4), as shipped.
pub const WEIGHT_FCL: &str = include_str!("../controllers/weight.fcl");

/// The thesis profile's tracing rule base (`controllers/thesis/`).
pub const THESIS_TRACING_FCL: &str = include_str!("../controllers/thesis/tracing.fcl");
/// The thesis profile's avoidance rule base (`controllers/thesis/`).
pub const THESIS_AVOIDANCE_FCL: &str = include_str!("../controllers/thesis/avoidance.fcl");
/// The thesis profile's weight rule base: the same families of sets as
/// its avoidance rule base (`controllers/thesis/`).
pub const THESIS_WEIGHT_FCL: &str = include_str!("../controllers/thesis/weight.fcl");
/// What [`Pilot::source`] says of the improved profile's built-in rule bases.
pub const BUILT_IN: &str = "built-in controllers";
/// What [`Pilot::source`] says of the thesis profile's built-in rule bases.
pub const BUILT_IN_THESIS: &str = "built-in controllers/thesis";

/// File names a controller folder must hold.
pub const FILE_NAMES: [&str; 3] = ["tracing.fcl", "avoidance.fcl", "weight.fcl"];

/// Why a pilot could not be built.
#[derive(Debug, thiserror::Error)]
pub enum PilotError {
    /// A rule-base file could not be read or parsed.
    #[error("cannot load the {role} rule base: {message}")]
    Load {
        /// tracing, avoidance or weight.
        role: &'static str,
        /// Where it was looked for.
        path: PathBuf,
        /// What went wrong: the reader's message, which starts with the
        /// file and the line and column (written once, not twice).
        message: String,
    },
    /// A rule base loaded but cannot be evaluated (unknown term in a rule,
    /// missing defuzzifier, ...).
    #[error("the {role} rule base is not usable: {message}")]
    Invalid {
        /// tracing, avoidance or weight.
        role: &'static str,
        /// The engine's complaint.
        message: String,
    },
    /// A rule base lacks a variable the pilot feeds or reads.
    #[error("the {role} rule base has no {kind} variable named `{name}` (it needs {needs})")]
    MissingVariable {
        /// tracing, avoidance or weight.
        role: &'static str,
        /// "input" or "output".
        kind: &'static str,
        /// The missing name.
        name: &'static str,
        /// All the names that rule base must have.
        needs: &'static str,
    },
}

/// What the pilot is given each cycle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PilotInputs {
    /// Heading relative to the path, degrees (+ = CCW).
    pub a_deg: f64,
    /// Distance from the path, cm, clipped ±40 (+ = left).
    pub d_cm: f64,
    /// Raw sonar readings.
    pub sonar: SonarInputs,
}

/// What the pilot decided, with the intermediate outputs for telemetry.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PilotOutputs {
    /// The weight of avoidance, 0…1.
    pub k: f64,
    /// Tracing steering.
    pub st: f64,
    /// Tracing speed.
    pub vt: f64,
    /// Avoidance steering.
    pub sa: f64,
    /// Avoidance speed.
    pub va: f64,
    /// Blended steering, ±85 (+ = CCW).
    pub s: f64,
    /// Blended speed, 0…30.
    pub v: f64,
}

#[derive(Debug, Clone)]
struct Block<const I: usize, const O: usize> {
    engine: Engine,
    inputs: [usize; I],
    outputs: [usize; O],
    in_buf: Vec<f64>,
    out_buf: Vec<f64>,
}

impl<const I: usize, const O: usize> Block<I, O> {
    fn new(
        engine: Engine,
        role: &'static str,
        input_names: [&'static str; I],
        output_names: [&'static str; O],
        needs: &'static str,
    ) -> Result<Self, PilotError> {
        let mut inputs = [0; I];
        for (slot, name) in inputs.iter_mut().zip(input_names) {
            *slot = engine
                .input_index(name)
                .ok_or(PilotError::MissingVariable {
                    role,
                    kind: "input",
                    name,
                    needs,
                })?;
        }
        let mut outputs = [0; O];
        for (slot, name) in outputs.iter_mut().zip(output_names) {
            *slot = engine
                .output_index(name)
                .ok_or(PilotError::MissingVariable {
                    role,
                    kind: "output",
                    name,
                    needs,
                })?;
        }
        let mut engine = engine;
        exact_integration(&mut engine);
        simple_shapes(&mut engine);
        engine.build().map_err(|e| PilotError::Invalid {
            role,
            message: e.to_string(),
        })?;
        let in_buf = vec![0.0; engine.inputs().len()];
        let out_buf = vec![0.0; engine.outputs().len()];
        Ok(Block {
            engine,
            inputs,
            outputs,
            in_buf,
            out_buf,
        })
    }

    fn eval(&mut self, values: [f64; I]) -> [f64; O] {
        for (&i, v) in self.inputs.iter().zip(values) {
            self.in_buf[i] = v;
        }
        if self
            .engine
            .evaluate(&self.in_buf, &mut self.out_buf)
            .is_err()
        {
            // Cannot happen: the buffers are sized from the engine and the
            // engine was built when the pilot was. Fail safe regardless.
            self.out_buf.fill(f64::NAN);
        }
        let mut out = [0.0; O];
        for (o, &i) in out.iter_mut().zip(&self.outputs) {
            *o = self.out_buf[i];
        }
        out
    }
}

/// The fuzzy pilot: tracing, avoidance and weight rule bases.
#[derive(Debug, Clone)]
pub struct Pilot {
    tracing: Block<2, 2>,
    avoidance: Block<4, 2>,
    weight: Block<3, 1>,
    source: String,
}

impl Pilot {
    /// The improved profile's pilot: the thesis's rules with the sets of
    /// `controllers/` (built into the crate). The thesis profile's own
    /// sets are [`Pilot::of_profile`]`(Profile::Thesis)`.
    pub fn thesis() -> Pilot {
        Pilot::from_fcl(TRACING_FCL, AVOIDANCE_FCL, WEIGHT_FCL, BUILT_IN)
            .expect("the shipped controllers load (tested)")
    }

    /// The built-in rule bases of `profile`: `controllers/thesis/` (one
    /// family of sets per input, shared by the rule bases) for the thesis
    /// profile, `controllers/` for the improved one.
    pub fn of_profile(profile: crate::Profile) -> Pilot {
        match profile {
            crate::Profile::Fuzzynav => Pilot::thesis(),
            crate::Profile::Thesis => Pilot::from_fcl(
                THESIS_TRACING_FCL,
                THESIS_AVOIDANCE_FCL,
                THESIS_WEIGHT_FCL,
                BUILT_IN_THESIS,
            )
            .expect("the shipped thesis controllers load (tested)"),
        }
    }

    /// Whether these are one of the built-in sets of rule bases (not a
    /// `--controller` folder).
    pub fn is_built_in(&self) -> bool {
        self.source == BUILT_IN || self.source == BUILT_IN_THESIS
    }

    /// Build a pilot from the three rule bases' FCL texts.
    pub fn from_fcl(
        tracing: &str,
        avoidance: &str,
        weight: &str,
        source: &str,
    ) -> Result<Pilot, PilotError> {
        let parse = |role: &'static str, name: &str, text: &str| {
            fuzzynav_fuzzy::fcl::parse(text).map_err(|e| {
                let path = PathBuf::from(format!("{source}/{name}"));
                PilotError::Load {
                    role,
                    message: format!("{}:{e}", path.display()),
                    path,
                }
            })
        };
        Pilot::from_engines(
            parse("tracing", FILE_NAMES[0], tracing)?,
            parse("avoidance", FILE_NAMES[1], avoidance)?,
            parse("weight", FILE_NAMES[2], weight)?,
            source,
        )
    }

    /// Load `tracing.fcl`, `avoidance.fcl` and `weight.fcl` from `dir`
    /// (the `--controller DIR` of the command line).
    pub fn load_dir(dir: &Path) -> Result<Pilot, PilotError> {
        let load = |role: &'static str, name: &str| {
            let path = dir.join(name);
            fuzzynav_fuzzy::load_file(&path).map_err(|e| PilotError::Load {
                role,
                path: path.clone(),
                message: e.to_string(),
            })
        };
        Pilot::from_engines(
            load("tracing", FILE_NAMES[0])?,
            load("avoidance", FILE_NAMES[1])?,
            load("weight", FILE_NAMES[2])?,
            &dir.display().to_string(),
        )
    }

    /// Build a pilot from three engines with the thesis's variable names.
    pub fn from_engines(
        tracing: Engine,
        avoidance: Engine,
        weight: Engine,
        source: &str,
    ) -> Result<Pilot, PilotError> {
        Ok(Pilot {
            tracing: Block::new(
                tracing,
                "tracing",
                ["A", "D"],
                ["St", "Vt"],
                "inputs A, D and outputs St, Vt",
            )?,
            avoidance: Block::new(
                avoidance,
                "avoidance",
                ["DF", "DL", "DR", "DF2"],
                ["Sa", "Va"],
                "inputs DF, DL, DR, DF2 and outputs Sa, Va",
            )?,
            weight: Block::new(
                weight,
                "weight",
                ["DF", "DL", "DR"],
                ["K"],
                "inputs DF, DL, DR and output K",
            )?,
            source: source.to_string(),
        })
    }

    /// Where the rule bases came from (a folder, or "built-in controllers").
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The three engines (tracing, avoidance, weight), e.g. for plotting.
    pub fn engines(&self) -> [&Engine; 3] {
        [
            &self.tracing.engine,
            &self.avoidance.engine,
            &self.weight.engine,
        ]
    }

    /// One pilot cycle: K, (St, Vt), (Sa, Va) and the blend. Outputs are
    /// clamped to the thesis's ranges (K 0…1, S ±85, V 0…30); a rule base
    /// that gives NaN (no rule fired and no default) counts as 0.
    pub fn evaluate(&mut self, inputs: &PilotInputs) -> PilotOutputs {
        let s = &inputs.sonar;
        let [k] = self.weight.eval([s.df, s.dl, s.dr]);
        let [st, vt] = self.tracing.eval([inputs.a_deg, inputs.d_cm]);
        let [sa, va] = self.avoidance.eval([s.df, s.dl, s.dr, s.df2]);
        let k = finite_or_zero(k).clamp(0.0, 1.0);
        let (st, vt) = (finite_or_zero(st), finite_or_zero(vt));
        let (sa, va) = (finite_or_zero(sa), finite_or_zero(va));
        let s = (sa * k + st * (1.0 - k)).clamp(-S_MAX, S_MAX);
        let v = (va * k + vt * (1.0 - k)).clamp(0.0, V_MAX);
        PilotOutputs {
            k,
            st,
            vt,
            sa,
            va,
            s,
            v,
        }
    }
}

/// Integrate centroids exactly: the rule bases are piecewise linear, so the
/// exact centroid costs less than sampling and has no sampling error. (An
/// FCL `METHOD : COG` names the true centre of gravity; the 100-sample
/// midpoint rule is only fuzzylite's way of approximating it.)
fn exact_integration(engine: &mut Engine) {
    use fuzzynav_fuzzy::{Defuzzifier, Resolution};
    for output in engine.outputs_mut() {
        if let Some(Defuzzifier::Centroid(r)) = &mut output.defuzzifier {
            *r = Resolution::Exact;
        }
    }
}

/// Replace point-list terms that are triangles or trapezoids by those
/// shapes (same membership everywhere inside the variable's range): FCL
/// writes every set as a point list, and the engine evaluates and
/// integrates its named shapes faster than general point lists.
fn simple_shapes(engine: &mut Engine) {
    use fuzzynav_fuzzy::Term;
    fn convert(term: &Term, lo: f64, hi: f64) -> Option<Term> {
        let Term::Discrete { points } = term else {
            return None;
        };
        let mu: Vec<f64> = points.iter().map(|p| p.1).collect();
        let x: Vec<f64> = points.iter().map(|p| p.0).collect();
        match (mu.as_slice(), x.as_slice()) {
            ([m0, m1, m2], [a, b, c]) if *m0 == 0.0 && *m1 == 1.0 && *m2 == 0.0 => {
                Term::triangle(*a, *b, *c).ok()
            }
            ([m0, m1, m2, m3], [a, b, c, d])
                if *m0 == 0.0 && *m1 == 1.0 && *m2 == 1.0 && *m3 == 0.0 =>
            {
                Term::trapezoid(*a, *b, *c, *d).ok()
            }
            // Left shoulder starting at the range's minimum.
            ([m0, m1, m2], [a, b, c]) if *m0 == 1.0 && *m1 == 1.0 && *m2 == 0.0 && *a <= lo => {
                Term::trapezoid(*a, *a, *b, *c).ok()
            }
            // Right shoulder (or ramp) ending at the range's maximum.
            ([m0, m1, m2], [a, b, c]) if *m0 == 0.0 && *m1 == 1.0 && *m2 == 1.0 && *c >= hi => {
                Term::trapezoid(*a, *b, *c, *c).ok()
            }
            ([m0, m1], [a, b]) if *m0 == 0.0 && *m1 == 1.0 && *b >= hi => {
                Term::trapezoid(*a, *b, *b, *b).ok()
            }
            _ => None,
        }
    }
    for v in engine.inputs_mut() {
        let (lo, hi) = (v.minimum, v.maximum);
        for t in &mut v.terms {
            if let Some(new) = convert(&t.term, lo, hi) {
                t.term = new;
            }
        }
    }
    for v in engine.outputs_mut() {
        let (lo, hi) = (v.minimum, v.maximum);
        for t in &mut v.terms {
            if let Some(new) = convert(&t.term, lo, hi) {
                t.term = new;
            }
        }
    }
}

fn finite_or_zero(x: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}
