//! Hedges: the thesis's set concentration (`very`), dilation (`somewhat`),
//! intensification (`extremely`) and complement (`not`), plus fuzzylite's
//! `seldom` and `any`.

use crate::op;

/// A linguistic modifier applied to a membership degree.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Hedge {
    /// Always 1: "A is any" holds for every value.
    Any,
    /// Intensification (thesis): `2μ²` for `μ ≤ ½`, else `1 − 2(1 − μ)²`.
    Extremely,
    /// Complement: `1 − μ`.
    Not,
    /// Inverse of intensification: `√(μ/2)` for `μ ≤ ½`, else `1 − √((1 − μ)/2)`.
    Seldom,
    /// Dilation (thesis): `√μ`.
    Somewhat,
    /// Concentration (thesis): `μ²`.
    Very,
}

impl Hedge {
    /// Applies the hedge to a degree.
    #[inline]
    pub fn apply(self, mu: f64) -> f64 {
        match self {
            Hedge::Any => 1.0,
            Hedge::Extremely => {
                if op::is_le(mu, 0.5) {
                    2.0 * mu * mu
                } else {
                    1.0 - 2.0 * (1.0 - mu) * (1.0 - mu)
                }
            }
            Hedge::Not => 1.0 - mu,
            Hedge::Seldom => {
                if op::is_le(mu, 0.5) {
                    (0.5 * mu).sqrt()
                } else {
                    1.0 - (0.5 * (1.0 - mu)).sqrt()
                }
            }
            Hedge::Somewhat => mu.sqrt(),
            Hedge::Very => mu * mu,
        }
    }
}
