//! Numbers in messages, written compactly: `1e300`, not three hundred
//! digits. A user who typed an absurd value should see it as typed.

use std::fmt;

/// An `f64` that displays in plain notation between 10⁻⁴ and 10⁹ (honouring
/// a precision such as `{:.3}`) and in scientific notation outside it
/// (`1e300`, `-2.5e-7`), always in the fewest digits that read back to the
/// same value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

/// Shorthand for [`Num`].
pub fn num(v: f64) -> Num {
    Num(v)
}

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        let plain = !v.is_finite() || v == 0.0 || (1e-4..1e9).contains(&v.abs());
        match (plain, f.precision()) {
            (true, Some(p)) => write!(f, "{v:.p$}"),
            (true, None) => write!(f, "{v}"),
            (false, _) => write!(f, "{v:e}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn extreme_numbers_are_short_and_ordinary_ones_plain() {
        assert_eq!(num(1e300).to_string(), "1e300");
        assert_eq!(format!("{:.3}", num(-1e300)), "-1e300");
        assert_eq!(num(1e-300).to_string(), "1e-300");
        assert_eq!(num(2.5e-7).to_string(), "2.5e-7");
        assert_eq!(num(0.0001).to_string(), "0.0001");
        assert_eq!(num(0.205).to_string(), "0.205");
        assert_eq!(format!("{:.3}", num(0.2049)), "0.205");
        assert_eq!(num(-3.0).to_string(), "-3");
        assert_eq!(num(123456789.0).to_string(), "123456789");
        assert_eq!(num(0.0).to_string(), "0");
        assert_eq!(num(f64::NAN).to_string(), "NaN");
        assert_eq!(num(f64::INFINITY).to_string(), "inf");
        for v in [1e300, 7.25e-12, -4.5e21] {
            assert_eq!(num(v).to_string().parse::<f64>().unwrap(), v);
        }
    }
}
