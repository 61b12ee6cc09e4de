//! Sonar transfer function: echo range → 8-bit reading, by thesis table 1.
//!
//! The thesis measured the Tag robot's sonars with a box moved out from the
//! robot in 15 cm steps (ch. 5 §2.3.1, table 1). A reading is 255 up to
//! 0.62 m, falls roughly linearly from 0.77 m to 1.40 m and settles at about
//! 6 beyond 1.67 m; at one range the readings vary within about 20 counts.
//! The model interpolates the table's lower and upper bounds linearly
//! between its rows and draws each reading uniformly inside that band, so
//! both the mean curve and the spread are the measured ones. A missing echo
//! (nothing within range, or an echo lost to specular reflection) reads as
//! the far floor, [`NO_ECHO_READING`].

/// Thesis table 1 (shared with the robot side: [`fuzzynav_hal::sonar`]).
pub use fuzzynav_hal::sonar::TABLE_1;

/// Reading when no echo returns (the table's value at 1.97 m).
pub const NO_ECHO_READING: u8 = 6;

/// Lowest and highest reading (fractional) the table gives at `range` m.
///
/// Linear between rows; 255 below the first row, the last row's value
/// beyond it.
pub fn reading_band(range: f64) -> (f64, f64) {
    let first = TABLE_1[0];
    if range.is_nan() || range <= first.0 {
        return (f64::from(first.1), f64::from(first.2));
    }
    for pair in TABLE_1.windows(2) {
        let (r0, lo0, hi0) = pair[0];
        let (r1, lo1, hi1) = pair[1];
        if range <= r1 {
            let u = (range - r0) / (r1 - r0);
            let lerp = |a: u8, b: u8| f64::from(a) + u * (f64::from(b) - f64::from(a));
            return (lerp(lo0, lo1), lerp(hi0, hi1));
        }
    }
    let last = TABLE_1[TABLE_1.len() - 1];
    (f64::from(last.1), f64::from(last.2))
}

/// The spread of table 1 in counts, which [`reading_for_range`]'s `spread`
/// is measured against ("within a bound of 20 units", ch. 5 §2.3.1).
pub const TABLE_SPREAD: f64 = 20.0;

/// The reading for an echo at `range` metres, given a uniform draw
/// `u ∈ [0, 1)` that places it across the band, and the `spread` in counts:
/// [`TABLE_SPREAD`] gives the table's own band, 0 its middle (a noise-free
/// sonar), other values scale the band about its middle.
pub fn reading_for_range(range: f64, u: f64, spread: f64) -> u8 {
    let (lo, hi) = reading_band(range);
    let mid = 0.5 * (lo + hi);
    let r = mid + (u.clamp(0.0, 1.0) - 0.5) * (hi - lo) * (spread / TABLE_SPREAD);
    r.round().clamp(0.0, 255.0) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_reproduce_the_table() {
        for &(r, lo, hi) in TABLE_1.iter() {
            assert_eq!(reading_for_range(r, 0.0, TABLE_SPREAD), lo);
            assert_eq!(reading_for_range(r, 0.999_999, TABLE_SPREAD), hi);
            let mid = (f64::from(lo) + f64::from(hi)) / 2.0;
            assert_eq!(
                reading_for_range(r, 0.1, 0.0),
                mid.round() as u8,
                "no spread"
            );
        }
    }

    #[test]
    fn near_is_high_far_is_low() {
        assert_eq!(reading_for_range(0.05, 0.3, TABLE_SPREAD), 255);
        assert_eq!(reading_for_range(1.99, 0.7, TABLE_SPREAD), NO_ECHO_READING);
        // Strictly decreasing mid-band over the linear part.
        let mut last = 256.0;
        for i in 0..=60 {
            let r = 0.77 + 0.01 * i as f64;
            let (lo, hi) = reading_band(r);
            let mid = 0.5 * (lo + hi);
            assert!(mid < last, "at {r}");
            last = mid;
        }
    }

    #[test]
    fn spread_is_about_twenty_counts() {
        for i in 0..=100 {
            let (lo, hi) = reading_band(0.2 + 0.018 * i as f64);
            assert!(hi - lo <= 24.0 + 1e-9);
        }
    }
}
