//! Membership functions ("terms"): one enum, one `match`, validated builders.
//!
//! Every shape of fuzzylite 6.0 is here with fuzzylite's parameter order and
//! formulas (including its 1e-6 tolerant comparisons at vertices), so engines
//! written for fuzzylite evaluate identically. The thesis's own shapes (ch. 2
//! §2) are [`Term::SFunction`] and [`Term::PiFunction`]; [`Term::Singleton`]
//! covers FCL/jFuzzyLogic singletons.
//!
//! The thesis prints the S-function's third branch as `1 − 2[(x − a)/(c − a)]²`,
//! which gives −1 at `x = c`; this crate implements the standard (Zadeh) form
//! `1 − 2[(x − c)/(c − a)]²` with `b = (a + c)/2`, continuous and monotone.

use crate::function::Formula;
use crate::op;
use crate::registry::TermKind;
use thiserror::Error;

/// Why a term's parameters were rejected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TermError {
    /// A parameter is NaN (or infinite where that has no meaning).
    #[error("{kind}: parameter `{param}` must be a finite number, found {value}")]
    NotFinite {
        /// Term kind (registry name).
        kind: &'static str,
        /// Parameter name.
        param: &'static str,
        /// Offending value.
        value: f64,
    },
    /// Parameters violate an ordering or sign constraint.
    #[error("{kind}: {message}")]
    Invalid {
        /// Term kind (registry name).
        kind: &'static str,
        /// What is wrong, in words.
        message: String,
    },
    /// Wrong number of parameters for the term kind.
    #[error("{kind}: expected {expected} parameters, found {found}")]
    ParameterCount {
        /// Term kind (registry name).
        kind: &'static str,
        /// Expected count, in words (e.g. "3 or 4").
        expected: &'static str,
        /// Number given.
        found: usize,
    },
    /// The term kind's name is not in the registry.
    #[error("unknown term kind `{0}`")]
    UnknownKind(String),
    /// A `Function` formula could not be parsed.
    #[error("Function: {0}")]
    Formula(#[from] crate::function::FormulaError),
}

/// A membership function over the real line (fuzzylite parameter order).
///
/// Build with the validating constructors ([`Term::triangle`] …) or
/// [`Term::from_parameters`]; a hand-built variant can be checked with
/// [`Term::validate`]. Heights are not part of the shape: they live in
/// [`crate::NamedTerm`].
#[derive(Debug, Clone, PartialEq)]
pub enum Term {
    /// Triangle with feet `a`, `c` and peak `b` (`a ≤ b ≤ c`; `a = −∞` / `c = +∞` make a shoulder).
    Triangle {
        /// Left foot.
        a: f64,
        /// Peak.
        b: f64,
        /// Right foot.
        c: f64,
    },
    /// Trapezoid with feet `a`, `d` and plateau `[b, c]`.
    Trapezoid {
        /// Left foot.
        a: f64,
        /// Plateau start.
        b: f64,
        /// Plateau end.
        c: f64,
        /// Right foot.
        d: f64,
    },
    /// 1 on `[start, end]`, else 0.
    Rectangle {
        /// Start.
        start: f64,
        /// End.
        end: f64,
    },
    /// `exp(−(x − mean)² / (2 sd²))`.
    Gaussian {
        /// Mean.
        mean: f64,
        /// Standard deviation (> 0).
        sd: f64,
    },
    /// Two-sided gaussian: left half of one, flat top, right half of another.
    GaussianProduct {
        /// Left mean.
        mean_a: f64,
        /// Left standard deviation.
        sd_a: f64,
        /// Right mean.
        mean_b: f64,
        /// Right standard deviation.
        sd_b: f64,
    },
    /// Generalised bell `1 / (1 + |(x − center)/width|^(2 slope))`.
    Bell {
        /// Centre.
        center: f64,
        /// Width (≠ 0).
        width: f64,
        /// Slope.
        slope: f64,
    },
    /// `1 / (1 + exp(−slope (x − inflection)))`.
    Sigmoid {
        /// Inflection point.
        inflection: f64,
        /// Slope (negative: decreasing).
        slope: f64,
    },
    /// `|s(rising, left) − s(falling, right)|` of two sigmoids.
    SigmoidDifference {
        /// Left inflection.
        left: f64,
        /// Left slope.
        rising: f64,
        /// Right slope.
        falling: f64,
        /// Right inflection.
        right: f64,
    },
    /// Product of two sigmoids.
    SigmoidProduct {
        /// Left inflection.
        left: f64,
        /// Left slope.
        rising: f64,
        /// Right slope.
        falling: f64,
        /// Right inflection.
        right: f64,
    },
    /// Thesis S-function `S(x; a, b, c)`, standard Zadeh form, `b = (a + c)/2`.
    SFunction {
        /// Where it leaves 0.
        a: f64,
        /// Where it reaches 1 (`a < c`).
        c: f64,
    },
    /// Thesis Π-function `Π(x; b, c)`: bandwidth `b`, centre `c`, built from the S-function.
    PiFunction {
        /// Bandwidth (> 0): the function is 0 beyond `c ± b`, ½ at `c ± b/2`.
        b: f64,
        /// Centre (membership 1).
        c: f64,
    },
    /// fuzzylite S-shape spline from `start` (0) to `end` (1).
    SShape {
        /// Start.
        start: f64,
        /// End.
        end: f64,
    },
    /// fuzzylite Z-shape spline from `start` (1) to `end` (0).
    ZShape {
        /// Start.
        start: f64,
        /// End.
        end: f64,
    },
    /// fuzzylite Π-shape: S-shape up then Z-shape down.
    PiShape {
        /// Left foot.
        bottom_left: f64,
        /// Left shoulder.
        top_left: f64,
        /// Right shoulder.
        top_right: f64,
        /// Right foot.
        bottom_right: f64,
    },
    /// Linear from 0 at `start` to 1 at `end` (decreasing when `end < start`).
    Ramp {
        /// Where membership is 0.
        start: f64,
        /// Where membership is 1.
        end: f64,
    },
    /// `exp(−|10/width · (x − center)|)`.
    Spike {
        /// Centre.
        center: f64,
        /// Width (> 0).
        width: f64,
    },
    /// Raised cosine of total `width` around `center`.
    Cosine {
        /// Centre.
        center: f64,
        /// Width (> 0).
        width: f64,
    },
    /// fuzzylite concave: `(end − inflection)/(2 end − inflection − x)` before `end`.
    Concave {
        /// Where membership is ½.
        inflection: f64,
        /// Where membership reaches 1.
        end: f64,
    },
    /// 1 from `start` towards `direction` (±∞ typically), else 0.
    Binary {
        /// Edge.
        start: f64,
        /// Side that is 1: greater than `start` means right.
        direction: f64,
    },
    /// Takagi–Sugeno constant output.
    Constant {
        /// The value.
        value: f64,
    },
    /// Takagi–Sugeno linear output `Σ cᵢ·inputᵢ (+ c₀)` over the engine's inputs in order.
    Linear {
        /// One coefficient per input variable, optionally followed by a constant.
        coefficients: Vec<f64>,
    },
    /// Piecewise-linear through points sorted by `x`; constant beyond the ends.
    Discrete {
        /// `(x, μ)` points, `x` non-decreasing.
        points: Vec<(f64, f64)>,
    },
    /// 1 at exactly `value`, else 0 (FCL singletons); its Takagi–Sugeno value is `value`.
    Singleton {
        /// Location.
        value: f64,
    },
    /// fuzzylite `Function`: a formula over `x` and the engine's variables by name.
    Function(Formula),
}

fn finite(kind: &'static str, param: &'static str, value: f64) -> Result<(), TermError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(TermError::NotFinite { kind, param, value })
    }
}
fn not_nan(kind: &'static str, param: &'static str, value: f64) -> Result<(), TermError> {
    if value.is_nan() {
        Err(TermError::NotFinite { kind, param, value })
    } else {
        Ok(())
    }
}
fn invalid(kind: &'static str, message: impl Into<String>) -> TermError {
    TermError::Invalid {
        kind,
        message: message.into(),
    }
}
fn ordered(kind: &'static str, names: &str, values: &[f64]) -> Result<(), TermError> {
    if values.windows(2).all(|w| w[0] <= w[1]) {
        Ok(())
    } else {
        Err(invalid(
            kind,
            format!("vertices must satisfy {names}, found {values:?}"),
        ))
    }
}

impl Term {
    /// Triangle `a ≤ b ≤ c` (infinite `a`/`c` allowed for shoulders).
    pub fn triangle(a: f64, b: f64, c: f64) -> Result<Term, TermError> {
        Term::Triangle { a, b, c }.validated()
    }
    /// Trapezoid `a ≤ b ≤ c ≤ d`.
    pub fn trapezoid(a: f64, b: f64, c: f64, d: f64) -> Result<Term, TermError> {
        Term::Trapezoid { a, b, c, d }.validated()
    }
    /// Rectangle `start ≤ end`.
    pub fn rectangle(start: f64, end: f64) -> Result<Term, TermError> {
        Term::Rectangle { start, end }.validated()
    }
    /// Gaussian with `sd > 0`.
    pub fn gaussian(mean: f64, sd: f64) -> Result<Term, TermError> {
        Term::Gaussian { mean, sd }.validated()
    }
    /// Thesis S-function with `a < c`.
    pub fn s_function(a: f64, c: f64) -> Result<Term, TermError> {
        Term::SFunction { a, c }.validated()
    }
    /// Thesis Π-function with bandwidth `b > 0` and centre `c`.
    pub fn pi_function(b: f64, c: f64) -> Result<Term, TermError> {
        Term::PiFunction { b, c }.validated()
    }
    /// Ramp from `start` (0) to `end` (1), `start ≠ end`.
    pub fn ramp(start: f64, end: f64) -> Result<Term, TermError> {
        Term::Ramp { start, end }.validated()
    }
    /// Discrete points, sorted by `x`.
    pub fn discrete(points: Vec<(f64, f64)>) -> Result<Term, TermError> {
        Term::Discrete { points }.validated()
    }
    /// Takagi–Sugeno constant.
    pub fn constant(value: f64) -> Result<Term, TermError> {
        Term::Constant { value }.validated()
    }
    /// Takagi–Sugeno linear function.
    pub fn linear(coefficients: Vec<f64>) -> Result<Term, TermError> {
        Term::Linear { coefficients }.validated()
    }
    /// Singleton at `value`.
    pub fn singleton(value: f64) -> Result<Term, TermError> {
        Term::Singleton { value }.validated()
    }
    /// fuzzylite `Function` from formula text, e.g. `sin(x)/x`.
    pub fn function(text: &str) -> Result<Term, TermError> {
        Ok(Term::Function(Formula::parse(text)?))
    }

    /// Builds a term from its registry kind and numeric parameters in
    /// fuzzylite order. A trailing extra parameter, where fuzzylite allows
    /// one, is the height and is returned separately (default 1).
    ///
    /// `Function` takes text, not numbers: use [`Term::function`].
    pub fn from_parameters(kind: TermKind, params: &[f64]) -> Result<(Term, f64), TermError> {
        let name = kind.name();
        let n = params.len();
        let fixed = |k: usize| -> Result<f64, TermError> {
            if n == k {
                Ok(1.0)
            } else if n == k + 1 {
                Ok(params[k])
            } else {
                Err(TermError::ParameterCount {
                    kind: name,
                    expected: PARAM_COUNTS[kind as usize],
                    found: n,
                })
            }
        };
        let p = params;
        let (term, height) = match kind {
            TermKind::Triangle => (
                Term::Triangle {
                    a: p.first().copied().unwrap_or(f64::NAN),
                    b: p.get(1).copied().unwrap_or(f64::NAN),
                    c: p.get(2).copied().unwrap_or(f64::NAN),
                },
                fixed(3)?,
            ),
            TermKind::Trapezoid => {
                let h = fixed(4)?;
                (
                    Term::Trapezoid {
                        a: p[0],
                        b: p[1],
                        c: p[2],
                        d: p[3],
                    },
                    h,
                )
            }
            TermKind::Rectangle => {
                let h = fixed(2)?;
                (
                    Term::Rectangle {
                        start: p[0],
                        end: p[1],
                    },
                    h,
                )
            }
            TermKind::Gaussian => {
                let h = fixed(2)?;
                (
                    Term::Gaussian {
                        mean: p[0],
                        sd: p[1],
                    },
                    h,
                )
            }
            TermKind::GaussianProduct => {
                let h = fixed(4)?;
                (
                    Term::GaussianProduct {
                        mean_a: p[0],
                        sd_a: p[1],
                        mean_b: p[2],
                        sd_b: p[3],
                    },
                    h,
                )
            }
            TermKind::Bell => {
                let h = fixed(3)?;
                (
                    Term::Bell {
                        center: p[0],
                        width: p[1],
                        slope: p[2],
                    },
                    h,
                )
            }
            TermKind::Sigmoid => {
                let h = fixed(2)?;
                (
                    Term::Sigmoid {
                        inflection: p[0],
                        slope: p[1],
                    },
                    h,
                )
            }
            TermKind::SigmoidDifference => {
                let h = fixed(4)?;
                (
                    Term::SigmoidDifference {
                        left: p[0],
                        rising: p[1],
                        falling: p[2],
                        right: p[3],
                    },
                    h,
                )
            }
            TermKind::SigmoidProduct => {
                let h = fixed(4)?;
                (
                    Term::SigmoidProduct {
                        left: p[0],
                        rising: p[1],
                        falling: p[2],
                        right: p[3],
                    },
                    h,
                )
            }
            TermKind::SFunction => {
                let h = fixed(2)?;
                (Term::SFunction { a: p[0], c: p[1] }, h)
            }
            TermKind::PiFunction => {
                let h = fixed(2)?;
                (Term::PiFunction { b: p[0], c: p[1] }, h)
            }
            TermKind::SShape => {
                let h = fixed(2)?;
                (
                    Term::SShape {
                        start: p[0],
                        end: p[1],
                    },
                    h,
                )
            }
            TermKind::ZShape => {
                let h = fixed(2)?;
                (
                    Term::ZShape {
                        start: p[0],
                        end: p[1],
                    },
                    h,
                )
            }
            TermKind::PiShape => {
                let h = fixed(4)?;
                (
                    Term::PiShape {
                        bottom_left: p[0],
                        top_left: p[1],
                        top_right: p[2],
                        bottom_right: p[3],
                    },
                    h,
                )
            }
            TermKind::Ramp => {
                let h = fixed(2)?;
                (
                    Term::Ramp {
                        start: p[0],
                        end: p[1],
                    },
                    h,
                )
            }
            TermKind::Spike => {
                let h = fixed(2)?;
                (
                    Term::Spike {
                        center: p[0],
                        width: p[1],
                    },
                    h,
                )
            }
            TermKind::Cosine => {
                let h = fixed(2)?;
                (
                    Term::Cosine {
                        center: p[0],
                        width: p[1],
                    },
                    h,
                )
            }
            TermKind::Concave => {
                let h = fixed(2)?;
                (
                    Term::Concave {
                        inflection: p[0],
                        end: p[1],
                    },
                    h,
                )
            }
            TermKind::Binary => {
                let h = fixed(2)?;
                (
                    Term::Binary {
                        start: p[0],
                        direction: p[1],
                    },
                    h,
                )
            }
            TermKind::Constant => {
                if n != 1 {
                    return Err(TermError::ParameterCount {
                        kind: name,
                        expected: "1",
                        found: n,
                    });
                }
                (Term::Constant { value: p[0] }, 1.0)
            }
            TermKind::Singleton => {
                let h = fixed(1)?;
                (Term::Singleton { value: p[0] }, h)
            }
            TermKind::Linear => (
                Term::Linear {
                    coefficients: p.to_vec(),
                },
                1.0,
            ),
            TermKind::Discrete => {
                if n == 0 {
                    return Err(TermError::ParameterCount {
                        kind: name,
                        expected: "an even number (x y pairs), at least 2",
                        found: n,
                    });
                }
                let (pairs, h) = if n % 2 == 1 {
                    (&p[..n - 1], p[n - 1])
                } else {
                    (p, 1.0)
                };
                if pairs.is_empty() {
                    return Err(TermError::ParameterCount {
                        kind: name,
                        expected: "an even number (x y pairs), at least 2",
                        found: n,
                    });
                }
                (
                    Term::Discrete {
                        points: pairs.chunks(2).map(|c| (c[0], c[1])).collect(),
                    },
                    h,
                )
            }
            TermKind::Function => {
                return Err(invalid(
                    name,
                    "a Function takes a formula, not numbers (use Term::function)",
                ))
            }
        };
        if !height.is_finite() {
            return Err(TermError::NotFinite {
                kind: name,
                param: "height",
                value: height,
            });
        }
        Ok((term.validated()?, height))
    }

    fn validated(self) -> Result<Term, TermError> {
        self.validate()?;
        Ok(self)
    }

    /// Checks the parameter invariants the constructors enforce.
    pub fn validate(&self) -> Result<(), TermError> {
        let k = self.kind().name();
        match *self {
            Term::Triangle { a, b, c } => {
                not_nan(k, "a", a)?;
                finite(k, "b", b)?;
                not_nan(k, "c", c)?;
                ordered(k, "a ≤ b ≤ c", &[a, b, c])
            }
            Term::Trapezoid { a, b, c, d } => {
                not_nan(k, "a", a)?;
                not_nan(k, "b", b)?;
                not_nan(k, "c", c)?;
                not_nan(k, "d", d)?;
                ordered(k, "a ≤ b ≤ c ≤ d", &[a, b, c, d])
            }
            Term::Rectangle { start, end } => {
                not_nan(k, "start", start)?;
                not_nan(k, "end", end)?;
                ordered(k, "start ≤ end", &[start, end])
            }
            Term::Gaussian { mean, sd } => {
                finite(k, "mean", mean)?;
                finite(k, "sd", sd)?;
                if sd <= 0.0 {
                    return Err(invalid(k, format!("sd must be > 0, found {sd}")));
                }
                Ok(())
            }
            Term::GaussianProduct {
                mean_a,
                sd_a,
                mean_b,
                sd_b,
            } => {
                finite(k, "mean_a", mean_a)?;
                finite(k, "sd_a", sd_a)?;
                finite(k, "mean_b", mean_b)?;
                finite(k, "sd_b", sd_b)?;
                if sd_a <= 0.0 || sd_b <= 0.0 {
                    return Err(invalid(k, "standard deviations must be > 0"));
                }
                Ok(())
            }
            Term::Bell {
                center,
                width,
                slope,
            } => {
                finite(k, "center", center)?;
                finite(k, "width", width)?;
                finite(k, "slope", slope)?;
                if width == 0.0 {
                    return Err(invalid(k, "width must not be 0"));
                }
                Ok(())
            }
            Term::Sigmoid { inflection, slope } => {
                finite(k, "inflection", inflection)?;
                not_nan(k, "slope", slope)
            }
            Term::SigmoidDifference {
                left,
                rising,
                falling,
                right,
            }
            | Term::SigmoidProduct {
                left,
                rising,
                falling,
                right,
            } => {
                finite(k, "left", left)?;
                not_nan(k, "rising", rising)?;
                not_nan(k, "falling", falling)?;
                finite(k, "right", right)
            }
            Term::SFunction { a, c } => {
                finite(k, "a", a)?;
                finite(k, "c", c)?;
                if a >= c {
                    return Err(invalid(k, format!("need a < c, found a={a}, c={c}")));
                }
                Ok(())
            }
            Term::PiFunction { b, c } => {
                finite(k, "b", b)?;
                finite(k, "c", c)?;
                if b <= 0.0 {
                    return Err(invalid(k, format!("bandwidth b must be > 0, found {b}")));
                }
                Ok(())
            }
            Term::SShape { start, end } | Term::ZShape { start, end } => {
                finite(k, "start", start)?;
                finite(k, "end", end)?;
                if start >= end {
                    return Err(invalid(
                        k,
                        format!("need start < end, found {start} and {end}"),
                    ));
                }
                Ok(())
            }
            Term::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => {
                finite(k, "bottom_left", bottom_left)?;
                finite(k, "top_left", top_left)?;
                finite(k, "top_right", top_right)?;
                finite(k, "bottom_right", bottom_right)?;
                ordered(
                    k,
                    "bottom_left ≤ top_left ≤ top_right ≤ bottom_right",
                    &[bottom_left, top_left, top_right, bottom_right],
                )
            }
            Term::Ramp { start, end } => {
                finite(k, "start", start)?;
                finite(k, "end", end)?;
                if start == end {
                    return Err(invalid(k, "start and end must differ"));
                }
                Ok(())
            }
            Term::Spike { center, width } | Term::Cosine { center, width } => {
                finite(k, "center", center)?;
                finite(k, "width", width)?;
                if width <= 0.0 {
                    return Err(invalid(k, format!("width must be > 0, found {width}")));
                }
                Ok(())
            }
            Term::Concave { inflection, end } => {
                finite(k, "inflection", inflection)?;
                finite(k, "end", end)?;
                if inflection == end {
                    return Err(invalid(k, "inflection and end must differ"));
                }
                Ok(())
            }
            Term::Binary { start, direction } => {
                finite(k, "start", start)?;
                not_nan(k, "direction", direction)?;
                if direction == start {
                    return Err(invalid(k, "direction must differ from start"));
                }
                Ok(())
            }
            Term::Constant { value } | Term::Singleton { value } => not_nan(k, "value", value),
            Term::Linear { ref coefficients } => {
                for &c in coefficients {
                    finite(k, "coefficient", c)?;
                }
                Ok(())
            }
            Term::Discrete { ref points } => {
                if points.is_empty() {
                    return Err(invalid(k, "needs at least one (x, y) point"));
                }
                for &(x, y) in points {
                    finite(k, "x", x)?;
                    finite(k, "y", y)?;
                }
                if points.windows(2).any(|w| w[0].0 > w[1].0) {
                    return Err(invalid(k, "points must be sorted by x"));
                }
                Ok(())
            }
            Term::Function(_) => Ok(()),
        }
    }

    /// The registry kind of this term.
    pub fn kind(&self) -> TermKind {
        match self {
            Term::Triangle { .. } => TermKind::Triangle,
            Term::Trapezoid { .. } => TermKind::Trapezoid,
            Term::Rectangle { .. } => TermKind::Rectangle,
            Term::Gaussian { .. } => TermKind::Gaussian,
            Term::GaussianProduct { .. } => TermKind::GaussianProduct,
            Term::Bell { .. } => TermKind::Bell,
            Term::Sigmoid { .. } => TermKind::Sigmoid,
            Term::SigmoidDifference { .. } => TermKind::SigmoidDifference,
            Term::SigmoidProduct { .. } => TermKind::SigmoidProduct,
            Term::SFunction { .. } => TermKind::SFunction,
            Term::PiFunction { .. } => TermKind::PiFunction,
            Term::SShape { .. } => TermKind::SShape,
            Term::ZShape { .. } => TermKind::ZShape,
            Term::PiShape { .. } => TermKind::PiShape,
            Term::Ramp { .. } => TermKind::Ramp,
            Term::Spike { .. } => TermKind::Spike,
            Term::Cosine { .. } => TermKind::Cosine,
            Term::Concave { .. } => TermKind::Concave,
            Term::Binary { .. } => TermKind::Binary,
            Term::Constant { .. } => TermKind::Constant,
            Term::Linear { .. } => TermKind::Linear,
            Term::Discrete { .. } => TermKind::Discrete,
            Term::Singleton { .. } => TermKind::Singleton,
            Term::Function(_) => TermKind::Function,
        }
    }

    /// Numeric parameters in fuzzylite order (without height), as written
    /// by the file writers. Empty for `Function` (see [`Formula::text`]).
    pub fn parameters(&self) -> Vec<f64> {
        match *self {
            Term::Triangle { a, b, c } => vec![a, b, c],
            Term::Trapezoid { a, b, c, d } => vec![a, b, c, d],
            Term::Rectangle { start, end }
            | Term::SShape { start, end }
            | Term::ZShape { start, end }
            | Term::Ramp { start, end } => vec![start, end],
            Term::Gaussian { mean, sd } => vec![mean, sd],
            Term::GaussianProduct {
                mean_a,
                sd_a,
                mean_b,
                sd_b,
            } => vec![mean_a, sd_a, mean_b, sd_b],
            Term::Bell {
                center,
                width,
                slope,
            } => vec![center, width, slope],
            Term::Sigmoid { inflection, slope } => vec![inflection, slope],
            Term::SigmoidDifference {
                left,
                rising,
                falling,
                right,
            }
            | Term::SigmoidProduct {
                left,
                rising,
                falling,
                right,
            } => vec![left, rising, falling, right],
            Term::SFunction { a, c } => vec![a, c],
            Term::PiFunction { b, c } => vec![b, c],
            Term::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => vec![bottom_left, top_left, top_right, bottom_right],
            Term::Spike { center, width } | Term::Cosine { center, width } => vec![center, width],
            Term::Concave { inflection, end } => vec![inflection, end],
            Term::Binary { start, direction } => vec![start, direction],
            Term::Constant { value } | Term::Singleton { value } => vec![value],
            Term::Linear { ref coefficients } => coefficients.clone(),
            Term::Discrete { ref points } => points.iter().flat_map(|&(x, y)| [x, y]).collect(),
            Term::Function(_) => Vec::new(),
        }
    }

    /// Membership degree of `x` (height 1). NaN gives NaN.
    ///
    /// `Constant` returns its value and `Singleton` 1 at its location (else 0);
    /// `Linear` needs the engine's inputs and returns NaN here (see
    /// [`Term::linear_value`]); `Function` is evaluated with only `x` bound.
    #[inline]
    pub fn membership(&self, x: f64) -> f64 {
        if x.is_nan() {
            return f64::NAN;
        }
        match *self {
            Term::Triangle { a, b, c } => {
                if op::is_lt(x, a) || op::is_gt(x, c) {
                    0.0
                } else if op::is_eq(x, b) {
                    1.0
                } else if op::is_lt(x, b) {
                    if a == f64::NEG_INFINITY {
                        1.0
                    } else {
                        (x - a) / (b - a)
                    }
                } else if c == f64::INFINITY {
                    1.0
                } else {
                    (c - x) / (c - b)
                }
            }
            Term::Trapezoid { a, b, c, d } => {
                if op::is_lt(x, a) || op::is_gt(x, d) {
                    0.0
                } else if op::is_lt(x, b) {
                    if a == f64::NEG_INFINITY {
                        1.0
                    } else {
                        ((x - a) / (b - a)).min(1.0)
                    }
                } else if op::is_le(x, c) {
                    1.0
                } else if op::is_lt(x, d) {
                    if d == f64::INFINITY {
                        1.0
                    } else {
                        (d - x) / (d - c)
                    }
                } else if d == f64::INFINITY {
                    1.0
                } else {
                    0.0
                }
            }
            Term::Rectangle { start, end } => {
                if op::is_lt(x, start) || op::is_gt(x, end) {
                    0.0
                } else {
                    1.0
                }
            }
            Term::Gaussian { mean, sd } => (-(x - mean) * (x - mean) / (2.0 * sd * sd)).exp(),
            Term::GaussianProduct {
                mean_a,
                sd_a,
                mean_b,
                sd_b,
            } => {
                let a = if op::is_lt(x, mean_a) {
                    (-(x - mean_a) * (x - mean_a) / (2.0 * sd_a * sd_a)).exp()
                } else {
                    1.0
                };
                let b = if op::is_gt(x, mean_b) {
                    (-(x - mean_b) * (x - mean_b) / (2.0 * sd_b * sd_b)).exp()
                } else {
                    1.0
                };
                a * b
            }
            Term::Bell {
                center,
                width,
                slope,
            } => 1.0 / (1.0 + ((x - center) / width).abs().powf(2.0 * slope)),
            Term::Sigmoid { inflection, slope } => 1.0 / (1.0 + (-slope * (x - inflection)).exp()),
            Term::SigmoidDifference {
                left,
                rising,
                falling,
                right,
            } => {
                let a = 1.0 / (1.0 + (-rising * (x - left)).exp());
                let b = 1.0 / (1.0 + (-falling * (x - right)).exp());
                (a - b).abs()
            }
            Term::SigmoidProduct {
                left,
                rising,
                falling,
                right,
            } => {
                let a = 1.0 + (-rising * (x - left)).exp();
                let b = 1.0 + (-falling * (x - right)).exp();
                1.0 / (a * b)
            }
            Term::SFunction { a, c } => s_function(x, a, c),
            Term::PiFunction { b, c } => {
                if x <= c {
                    s_function(x, c - b, c)
                } else {
                    1.0 - s_function(x, c, c + b)
                }
            }
            Term::SShape { start, end } => {
                if op::is_le(x, start) {
                    0.0
                } else if op::is_le(x, 0.5 * (start + end)) {
                    2.0 * ((x - start) / (end - start)).powi(2)
                } else if op::is_lt(x, end) {
                    1.0 - 2.0 * ((x - end) / (end - start)).powi(2)
                } else {
                    1.0
                }
            }
            Term::ZShape { start, end } => {
                if op::is_le(x, start) {
                    1.0
                } else if op::is_le(x, 0.5 * (start + end)) {
                    1.0 - 2.0 * ((x - start) / (end - start)).powi(2)
                } else if op::is_lt(x, end) {
                    2.0 * ((x - end) / (end - start)).powi(2)
                } else {
                    0.0
                }
            }
            Term::PiShape {
                bottom_left: bl,
                top_left: tl,
                top_right: tr,
                bottom_right: br,
            } => {
                let s = if op::is_le(x, bl) {
                    0.0
                } else if op::is_le(x, 0.5 * (bl + tl)) {
                    2.0 * ((x - bl) / (tl - bl)).powi(2)
                } else if op::is_lt(x, tl) {
                    1.0 - 2.0 * ((x - tl) / (tl - bl)).powi(2)
                } else {
                    1.0
                };
                let z = if op::is_le(x, tr) {
                    1.0
                } else if op::is_le(x, 0.5 * (tr + br)) {
                    1.0 - 2.0 * ((x - tr) / (br - tr)).powi(2)
                } else if op::is_lt(x, br) {
                    2.0 * ((x - br) / (br - tr)).powi(2)
                } else {
                    0.0
                };
                s * z
            }
            Term::Ramp { start, end } => {
                if op::is_eq(start, end) {
                    0.0
                } else if op::is_lt(start, end) {
                    if op::is_le(x, start) {
                        0.0
                    } else if op::is_ge(x, end) {
                        1.0
                    } else {
                        (x - start) / (end - start)
                    }
                } else if op::is_ge(x, start) {
                    0.0
                } else if op::is_le(x, end) {
                    1.0
                } else {
                    (start - x) / (start - end)
                }
            }
            Term::Spike { center, width } => (-(10.0 / width * (x - center)).abs()).exp(),
            Term::Cosine { center, width } => {
                if op::is_lt(x, center - 0.5 * width) || op::is_gt(x, center + 0.5 * width) {
                    0.0
                } else {
                    0.5 * (1.0 + (2.0 / width * std::f64::consts::PI * (x - center)).cos())
                }
            }
            Term::Concave { inflection, end } => {
                if op::is_le(inflection, end) {
                    if op::is_lt(x, end) {
                        return (end - inflection) / (2.0 * end - inflection - x);
                    }
                } else if op::is_gt(x, end) {
                    return (inflection - end) / (inflection - 2.0 * end + x);
                }
                1.0
            }
            Term::Binary { start, direction } => {
                if (direction > start && op::is_ge(x, start))
                    || (direction < start && op::is_le(x, start))
                {
                    1.0
                } else {
                    0.0
                }
            }
            Term::Constant { value } => value,
            Term::Singleton { value } => {
                if op::is_eq(x, value) {
                    1.0
                } else {
                    0.0
                }
            }
            Term::Linear { .. } => f64::NAN,
            Term::Discrete { ref points } => discrete(points, x),
            Term::Function(ref f) => f.eval_x(x),
        }
    }

    /// Value of a `Linear` term for the engine's input values (in order):
    /// `Σ cᵢ·inputᵢ`, plus the trailing constant when there is one more
    /// coefficient than inputs. Other terms: their membership of NaN.
    pub fn linear_value(&self, inputs: &[f64]) -> f64 {
        match self {
            Term::Linear { coefficients } => linear(coefficients, inputs),
            other => other.membership(f64::NAN),
        }
    }

    /// True for terms that are piecewise linear (exactly integrable).
    pub fn is_piecewise_linear(&self) -> bool {
        self.breakpoints(1.0).is_some()
    }

    /// The term scaled by `height` as a piecewise-linear polyline:
    /// `(points, left, right)` where `left`/`right` are the constant values
    /// before the first and after the last point. Repeated `x` values encode
    /// jumps. `None` when the term is curved or unbounded.
    pub(crate) fn breakpoints(&self, h: f64) -> Option<Polyline> {
        match *self {
            Term::Triangle { a, b, c } if a.is_finite() && c.is_finite() => {
                Some((vec![(a, 0.0), (b, h), (c, 0.0)], 0.0, 0.0))
            }
            Term::Trapezoid { a, b, c, d } if a.is_finite() && d.is_finite() => {
                Some((vec![(a, 0.0), (b, h), (c, h), (d, 0.0)], 0.0, 0.0))
            }
            Term::Rectangle { start, end } if start.is_finite() && end.is_finite() => Some((
                vec![(start, 0.0), (start, h), (end, h), (end, 0.0)],
                0.0,
                0.0,
            )),
            Term::Ramp { start, end } => {
                if start < end {
                    Some((vec![(start, 0.0), (end, h)], 0.0, h))
                } else {
                    Some((vec![(end, h), (start, 0.0)], h, 0.0))
                }
            }
            Term::Binary { start, direction } => {
                if direction > start {
                    Some((vec![(start, 0.0), (start, h)], 0.0, h))
                } else {
                    Some((vec![(start, h), (start, 0.0)], h, 0.0))
                }
            }
            Term::Discrete { ref points } => {
                let pts: Vec<(f64, f64)> = points.iter().map(|&(x, y)| (x, y * h)).collect();
                let left = pts[0].1;
                let right = pts[pts.len() - 1].1;
                Some((pts, left, right))
            }
            _ => None,
        }
    }
}

/// A piecewise-linear shape: points (repeated x = jump), value before, value after.
pub(crate) type Polyline = (Vec<(f64, f64)>, f64, f64);

/// Thesis S-function, standard form, with `b = (a + c)/2`.
#[inline]
fn s_function(x: f64, a: f64, c: f64) -> f64 {
    let b = 0.5 * (a + c);
    if x <= a {
        0.0
    } else if x <= b {
        2.0 * ((x - a) / (c - a)).powi(2)
    } else if x <= c {
        1.0 - 2.0 * ((x - c) / (c - a)).powi(2)
    } else {
        1.0
    }
}

#[inline]
fn discrete(points: &[(f64, f64)], x: f64) -> f64 {
    let first = points[0];
    let last = points[points.len() - 1];
    if op::is_le(x, first.0) {
        return first.1;
    }
    if op::is_ge(x, last.0) {
        return last.1;
    }
    // First point with px >= x (points sorted); exact hits return the point.
    let upper = points.partition_point(|&(px, _)| px < x);
    let (ux, uy) = points[upper];
    if op::is_eq(ux, x) {
        return uy;
    }
    let (lx, ly) = points[upper - 1];
    if op::is_eq(lx, x) {
        return ly;
    }
    op::scale(x, lx, ux, ly, uy)
}

#[inline]
pub(crate) fn linear(coefficients: &[f64], inputs: &[f64]) -> f64 {
    let mut sum = 0.0;
    for (c, v) in coefficients.iter().zip(inputs) {
        sum += c * v;
    }
    if coefficients.len() > inputs.len() {
        sum += coefficients[inputs.len()];
    }
    sum
}

/// Parameter counts in words, indexed by [`TermKind`] discriminant.
const PARAM_COUNTS: [&str; 24] = [
    "3 (+ height)",
    "4 (+ height)",
    "2 (+ height)",
    "2 (+ height)",
    "4 (+ height)",
    "3 (+ height)",
    "2 (+ height)",
    "4 (+ height)",
    "4 (+ height)",
    "2 (+ height)",
    "2 (+ height)",
    "2 (+ height)",
    "2 (+ height)",
    "4 (+ height)",
    "2 (+ height)",
    "2 (+ height)",
    "2 (+ height)",
    "2 (+ height)",
    "2 (+ height)",
    "1",
    "any number",
    "x y pairs (+ height)",
    "1 (+ height)",
    "a formula",
];
