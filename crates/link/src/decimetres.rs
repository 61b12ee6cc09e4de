//! Metres to the link's decimetres: the one conversion every sender of a
//! path or a map uses (the PC client, the GUI's link code), so the robot
//! gets the same points whichever program planned them.
//!
//! The thesis's PC converts with `xval = (unsigned int)(pathptr->x*10)`:
//! truncation towards zero, into an unsigned integer ([`Rounding::Truncate`],
//! the thesis profile). The improved system rounds to the nearest
//! decimetre ([`Rounding::Round`]), which halves the worst error of a
//! way-point (5 cm instead of 10 cm, always towards the origin).

use crate::message::WirePoint;

/// How metres become whole decimetres.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Rounding {
    /// To the nearest decimetre (the default).
    #[default]
    Round,
    /// Towards zero, as the thesis's `(unsigned int)(x*10)`; negative
    /// values are refused (the thesis's coordinates are unsigned).
    Truncate,
}

/// A value that has no decimetre form on the wire.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DecimetreError {
    /// NaN or infinite, or beyond the 16-bit field.
    #[error("{what} = {value} m does not fit the link's 16-bit decimetres (±3276.7 m)")]
    OutOfRange {
        /// What the value is (e.g. "path point 3").
        what: String,
        /// The value, metres.
        value: f64,
    },
    /// Negative, where the thesis's unsigned coordinates cannot hold it.
    #[error("{what} = {value} m is negative: the thesis's link carries unsigned decimetres (put the arena's origin at its south-west corner)")]
    Negative {
        /// What the value is.
        what: String,
        /// The value, metres.
        value: f64,
    },
}

/// Metres to wire decimetres, or an error naming the value.
pub fn to_decimetres(value: f64, rounding: Rounding, what: &str) -> Result<i16, DecimetreError> {
    let d = match rounding {
        Rounding::Round => (value * 10.0).round(),
        Rounding::Truncate => (value * 10.0).trunc(),
    };
    if !(d.is_finite() && d >= f64::from(i16::MIN) && d <= f64::from(i16::MAX)) {
        return Err(DecimetreError::OutOfRange {
            what: what.to_string(),
            value,
        });
    }
    if rounding == Rounding::Truncate && value < 0.0 {
        return Err(DecimetreError::Negative {
            what: what.to_string(),
            value,
        });
    }
    Ok(d as i16)
}

/// A point `[x, y]` in metres as a wire point.
pub fn wire_point(
    p: [f64; 2],
    rounding: Rounding,
    what: &str,
) -> Result<WirePoint, DecimetreError> {
    Ok(WirePoint::new(
        to_decimetres(p[0], rounding, what)?,
        to_decimetres(p[1], rounding, what)?,
    ))
}

/// The planned path (metres, start first) as DOWNLOAD_PATH points. Way-points
/// that fall on the same decimetre are sent once.
pub fn wire_path(
    path: impl IntoIterator<Item = [f64; 2]>,
    rounding: Rounding,
) -> Result<Vec<WirePoint>, DecimetreError> {
    let mut out: Vec<WirePoint> = Vec::new();
    for (i, p) in path.into_iter().enumerate() {
        let w = wire_point(p, rounding, &format!("path point {i}"))?;
        if out.last() != Some(&w) {
            out.push(w);
        }
    }
    Ok(out)
}

/// A wire point back in metres.
pub fn to_metres(p: WirePoint) -> [f64; 2] {
    [f64::from(p.x) / 10.0, f64::from(p.y) / 10.0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_and_truncation_differ_as_the_thesis_and_the_default_do() {
        assert_eq!(to_decimetres(1.04, Rounding::Round, "x").unwrap(), 10);
        assert_eq!(to_decimetres(1.06, Rounding::Round, "x").unwrap(), 11);
        assert_eq!(to_decimetres(1.06, Rounding::Truncate, "x").unwrap(), 10);
        assert_eq!(to_decimetres(1.99, Rounding::Truncate, "x").unwrap(), 19);
        assert_eq!(to_decimetres(-0.26, Rounding::Round, "x").unwrap(), -3);
        let e = to_decimetres(-0.26, Rounding::Truncate, "path point 2").unwrap_err();
        assert!(matches!(e, DecimetreError::Negative { .. }));
        assert!(e.to_string().contains("path point 2"), "{e}");
        assert!(to_decimetres(4000.0, Rounding::Round, "x").is_err());
        assert!(to_decimetres(f64::NAN, Rounding::Truncate, "x").is_err());
    }

    #[test]
    fn points_on_the_same_decimetre_are_sent_once() {
        let p = wire_path([[1.0, 1.0], [1.04, 1.0], [2.0, 1.0]], Rounding::Round).unwrap();
        assert_eq!(p, vec![WirePoint::new(10, 10), WirePoint::new(20, 10)]);
        let p = wire_path([[1.0, 1.0], [1.09, 1.0], [2.0, 1.0]], Rounding::Truncate).unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(to_metres(p[1]), [2.0, 1.0]);
    }
}
