//! The Tag robot's build constants (thesis ch. 5 §2 and appendix C).
//!
//! Everything the robot side needs to turn raw counts into SI units lives
//! here, in one place, so a different robot changes one file.

/// Distance between the centre lines of the two tracks, metres.
pub const TRACK_SEPARATION: f64 = 0.205;

/// Radius of the encoder wheel that rides on each track, metres.
pub const ENCODER_WHEEL_RADIUS: f64 = 0.015;

/// Encoder pulses per revolution of the encoder wheel (`NUMSEG`).
pub const PULSES_PER_REVOLUTION: u32 = 3;

/// Track travel per encoder pulse, metres: 2π·r / NUMSEG ≈ 0.0314 m.
pub const METRES_PER_PULSE: f64 =
    2.0 * std::f64::consts::PI * ENCODER_WHEEL_RADIUS / PULSES_PER_REVOLUTION as f64;

/// Length of one control cycle of the pilot, seconds.
pub const CONTROL_PERIOD: f64 = 0.2;

/// Maximum speed of the robot, m/s (thesis ch. 5 §2).
pub const MAX_SPEED: f64 = 0.28;

/// DAC count at which a motor channel gives no motion.
pub const DAC_STOP: u8 = 0x20;

/// DAC count at which a motor channel gives full speed.
pub const DAC_FULL: u8 = 0x55;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metres_per_pulse_is_a_third_of_the_wheel_circumference() {
        let circumference = 2.0 * std::f64::consts::PI * 0.015;
        assert!((METRES_PER_PULSE * 3.0 - circumference).abs() < 1e-15);
    }
}
