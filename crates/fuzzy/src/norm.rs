//! T-norms (AND, implication) and S-norms (OR, aggregation), fuzzylite formulas.
//!
//! Names live in [`crate::registry`]. `Minimum`/`Maximum` ignore a NaN
//! operand like fuzzylite's `Op::min`/`Op::max`; the engine itself never
//! feeds NaN (NaN inputs short-circuit to NaN outputs).

use crate::op;

/// Triangular norm: fuzzy intersection / conjunction / implication.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TNorm {
    /// `min(a, b)` (thesis set intersection, Mamdani implication).
    Minimum,
    /// `a·b` (Larsen implication).
    AlgebraicProduct,
    /// `max(0, a + b − 1)` (Łukasiewicz).
    BoundedDifference,
    /// `min(a, b)` if `max(a, b) = 1`, else 0.
    DrasticProduct,
    /// `ab / (2 − (a + b − ab))`.
    EinsteinProduct,
    /// `ab / (a + b − ab)` (0 when `a = b = 0`).
    HamacherProduct,
    /// `min(a, b)` if `a + b > 1`, else 0.
    NilpotentMinimum,
}

impl TNorm {
    /// Applies the norm.
    #[inline]
    pub fn compute(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Minimum => op::min(a, b),
            TNorm::AlgebraicProduct => a * b,
            TNorm::BoundedDifference => op::max(0.0, a + b - 1.0),
            TNorm::DrasticProduct => {
                if op::is_eq(op::max(a, b), 1.0) {
                    op::min(a, b)
                } else {
                    0.0
                }
            }
            TNorm::EinsteinProduct => (a * b) / (2.0 - (a + b - a * b)),
            TNorm::HamacherProduct => {
                if a + b == 0.0 {
                    0.0
                } else {
                    (a * b) / (a + b - a * b)
                }
            }
            TNorm::NilpotentMinimum => {
                if op::is_gt(a + b, 1.0) {
                    op::min(a, b)
                } else {
                    0.0
                }
            }
        }
    }
}

/// Triangular conorm: fuzzy union / disjunction / aggregation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SNorm {
    /// `max(a, b)` (thesis set union, Mamdani aggregation).
    Maximum,
    /// `a + b − ab` (probabilistic OR).
    AlgebraicSum,
    /// `min(1, a + b)`.
    BoundedSum,
    /// `max(a, b)` if `min(a, b) = 0`, else 1.
    DrasticSum,
    /// `(a + b) / (1 + ab)`.
    EinsteinSum,
    /// `(a + b − 2ab) / (1 − ab)` (1 when `a = b = 1`).
    HamacherSum,
    /// `max(a, b)` if `a + b < 1`, else 1.
    NilpotentMaximum,
    /// `(a + b) / max(1, a + b)` (fuzzylite 6.0).
    NormalizedSum,
    /// `a + b` (centre of sums style aggregation).
    UnboundedSum,
}

impl SNorm {
    /// Applies the norm.
    #[inline]
    pub fn compute(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Maximum => op::max(a, b),
            SNorm::AlgebraicSum => a + b - a * b,
            SNorm::BoundedSum => op::min(1.0, a + b),
            SNorm::DrasticSum => {
                if op::is_eq(op::min(a, b), 0.0) {
                    op::max(a, b)
                } else {
                    1.0
                }
            }
            SNorm::EinsteinSum => (a + b) / (1.0 + a * b),
            SNorm::HamacherSum => {
                if a * b == 1.0 {
                    1.0
                } else {
                    (a + b - 2.0 * a * b) / (1.0 - a * b)
                }
            }
            SNorm::NilpotentMaximum => {
                if op::is_lt(a + b, 1.0) {
                    op::max(a, b)
                } else {
                    1.0
                }
            }
            SNorm::NormalizedSum => (a + b) / op::max(1.0, a + b),
            SNorm::UnboundedSum => a + b,
        }
    }
}
