//! fuzzylite's tolerant comparisons (absolute tolerance 1e-6, "macheps").
//!
//! fuzzylite 6.0 compares with this tolerance almost everywhere (term
//! vertices, "a rule fires if its activation exceeds 0", plateaus of the
//! maxima defuzzifiers). Reproducing its published datasets to 1e-6 needs the
//! same comparisons, so they live here, in one place.

/// The tolerance of every tolerant comparison.
pub const MACHEPS: f64 = 1e-6;

#[inline]
pub(crate) fn is_eq(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() < MACHEPS || (a.is_nan() && b.is_nan())
}
#[inline]
pub(crate) fn is_lt(a: f64, b: f64) -> bool {
    !(a == b || (a - b).abs() < MACHEPS || (a.is_nan() && b.is_nan())) && a < b
}
#[inline]
pub(crate) fn is_le(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() < MACHEPS || (a.is_nan() && b.is_nan()) || a < b
}
#[inline]
pub(crate) fn is_gt(a: f64, b: f64) -> bool {
    !(a == b || (a - b).abs() < MACHEPS || (a.is_nan() && b.is_nan())) && a > b
}
#[inline]
pub(crate) fn is_ge(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() < MACHEPS || (a.is_nan() && b.is_nan()) || a > b
}
/// fuzzylite's `Op::min`: a NaN operand is ignored.
#[inline]
pub(crate) fn min(a: f64, b: f64) -> f64 {
    if a.is_nan() || (!b.is_nan() && b <= a) {
        b
    } else {
        a
    }
}
/// fuzzylite's `Op::max`: a NaN operand is ignored.
#[inline]
pub(crate) fn max(a: f64, b: f64) -> f64 {
    if a.is_nan() || (!b.is_nan() && b >= a) {
        b
    } else {
        a
    }
}
/// Linear map of `x` from `[from_min, from_max]` onto `[to_min, to_max]`.
#[inline]
pub(crate) fn scale(x: f64, from_min: f64, from_max: f64, to_min: f64, to_max: f64) -> f64 {
    (to_max - to_min) / (from_max - from_min) * (x - from_min) + to_min
}
