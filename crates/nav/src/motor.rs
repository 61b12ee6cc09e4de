//! From the pilot's steering S and speed V to the four motor DAC values
//! (appendix C, `calc_motor_value`).
//!
//! Both tracks start at `0x20 + V·53/30` (V 0…30 spans the 53 counts from
//! 0x20, no motion, to 0x55, full speed). Steering moves `48·S/85` counts
//! between the tracks: half added to the right track and half taken from
//! the left, so S > 0 turns counter-clockwise (DESIGN.md's sign). A track
//! pushed past 0x55 (or below 0x20) is held there and the excess is moved to
//! the other track, so the *difference* between the tracks, which sets the
//! turn rate, is kept.
//!
//! The listing tests the overflow of the wrong track in each branch (with
//! S > 0 it checks the left track against 0x55, which cannot overflow); we
//! implement what the comments and the arithmetic intend and say so here.
//! As in the C code the results are truncated to whole counts at the same
//! two points, and the robot only ever drives forward (reverse channels at
//! 0x20, i.e. idle).

use fuzzynav_hal::{constants, MotorCommand};

/// Full-scale speed output of the pilot (V), about cm/s.
pub const V_MAX: f64 = 30.0;
/// Full-scale steering output of the pilot (S), either way.
pub const S_MAX: f64 = 85.0;
/// DAC counts between no motion and full speed (0x55 − 0x20 = 53).
pub const SPEED_COUNTS: f64 = (constants::DAC_FULL - constants::DAC_STOP) as f64;
/// DAC counts full steering moves between the tracks (0x55 − 0x25 = 48).
pub const STEER_COUNTS: f64 = 48.0;

/// DAC counts for the left and right tracks' forward channels.
pub fn track_counts(s: f64, v: f64) -> (u8, u8) {
    let lo = f64::from(constants::DAC_STOP);
    let hi = f64::from(constants::DAC_FULL);
    // NaN from a broken controller stops the robot rather than spinning it.
    let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, V_MAX) };
    let s = if s.is_nan() {
        0.0
    } else {
        s.clamp(-S_MAX, S_MAX)
    };
    let base = (v * SPEED_COUNTS / V_MAX).trunc() + lo;
    let sigm = STEER_COUNTS / S_MAX * s;
    let mut right = (base + sigm / 2.0).trunc();
    let mut left = (base - sigm / 2.0).trunc();
    if right > hi {
        left -= right - hi;
        right = hi;
    } else if left > hi {
        right -= left - hi;
        left = hi;
    }
    if right < lo {
        left += lo - right;
        right = lo;
    } else if left < lo {
        right += lo - left;
        left = lo;
    }
    (left.clamp(lo, hi) as u8, right.clamp(lo, hi) as u8)
}

/// The motor command for steering `s` (±85, + = CCW) and speed `v`
/// (0…30): both tracks forward.
pub fn calc_motor_value(s: f64, v: f64) -> MotorCommand {
    let (left, right) = track_counts(s, v);
    MotorCommand::forward(left, right)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_speed_straight_is_full_dac_on_both_tracks() {
        assert_eq!(track_counts(0.0, 30.0), (0x55, 0x55));
        assert_eq!(track_counts(0.0, 0.0), (0x20, 0x20));
        // Half speed: 15·53/30 = 26.5 → 26 counts (truncated as in C).
        assert_eq!(track_counts(0.0, 15.0), (0x20 + 26, 0x20 + 26));
    }

    #[test]
    fn positive_steering_speeds_up_the_right_track() {
        let (l, r) = track_counts(40.0, 15.0);
        assert!(r > l);
        let (l, r) = track_counts(-40.0, 15.0);
        assert!(l > r);
    }

    #[test]
    fn saturation_keeps_the_difference() {
        // Full speed, full left: the right track cannot go past 0x55, so the
        // whole 48-count difference is taken from the left track.
        assert_eq!(track_counts(85.0, 30.0), (0x55 - 48, 0x55));
        assert_eq!(track_counts(-85.0, 30.0), (0x55, 0x55 - 48));
        // Standing still, full right: pivot on the right track.
        assert_eq!(track_counts(-85.0, 0.0), (0x20 + 48, 0x20));
    }

    #[test]
    fn out_of_range_and_nan_inputs_are_safe() {
        assert_eq!(track_counts(1e9, 1e9), track_counts(85.0, 30.0));
        assert_eq!(track_counts(f64::NAN, f64::NAN), (0x20, 0x20));
        let c = calc_motor_value(0.0, 30.0);
        assert_eq!(c.left_reverse, constants::DAC_STOP);
        assert_eq!(c.right_reverse, constants::DAC_STOP);
    }
}
