//! Motor model: DAC count → amplifier voltage → track speed, with lag.
//!
//! Three stages, each calibrated in one place:
//!
//! 1. [`DacCalibration`] — the D/A card and amplifier. The thesis does not
//!    describe the amplifier, so the simulator assumes a linear map from
//!    `DAC_STOP` (0x20) → 2 V (the last voltage of table 2 with no motion)
//!    to `DAC_FULL` (0x55) → 12 V, clamped to 0…12 V. Change
//!    [`DacCalibration::TAG`] (or pass another calibration) to recalibrate.
//! 2. [`track_speed_at_voltage`] — thesis table 2 (ch. 5 §2.3.2), speed
//!    versus motor voltage, interpolated piecewise-linearly: 0 m/s up to 2 V,
//!    the measured averages at 3…10 V and 12 V, saturated above 12 V.
//! 3. [`Motor`] — a first-order lag towards that speed (time constant τ),
//!    integrated exactly over each physics step.
//!
//! **Channel rule.** Each track has a forward and a reverse DAC channel
//! ([`fuzzynav_hal::MotorCommand`]). Each channel drives the track through its own dead
//! band, and the two speeds subtract: `v = speed(V(fwd)) − speed(V(rev))`.
//! The robot code disables the unused channel by writing 0x00 (below 0x20,
//! so inside the dead band); [`fuzzynav_hal::MotorCommand::STOP`] writes 0x20, also no
//! motion. Driving both channels at once is legal and gives the difference.
//!
//! Stages 1 and 2 are the robot's calibration, shared with the robot side:
//! they live in [`fuzzynav_hal::motor`] and are re-exported here.

pub use fuzzynav_hal::motor::{track_speed_at_voltage, DacCalibration, MAX_MOTOR_VOLTAGE, TABLE_2};

/// One track's motor: its speed follows the target with a first-order lag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motor {
    /// Current track speed, m/s (signed).
    speed: f64,
    /// Time constant of the lag, seconds (0: the speed jumps at once).
    time_constant: f64,
}

impl Motor {
    /// A motor at rest with lag time constant `time_constant` (seconds, ≥ 0).
    pub fn new(time_constant: f64) -> Motor {
        Motor {
            speed: 0.0,
            time_constant: time_constant.max(0.0),
        }
    }

    /// Current track speed, m/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Stop the track at once (a collision holds it).
    pub fn halt(&mut self) {
        self.speed = 0.0;
    }

    /// The factor `e^(−h/τ)` for a step `h`; precompute it for fixed steps.
    pub fn decay(&self, h: f64) -> f64 {
        if self.time_constant > 0.0 {
            (-h / self.time_constant).exp()
        } else {
            0.0
        }
    }

    /// Advance the lag by `h` seconds towards `target` (m/s), given
    /// `decay = self.decay(h)`; returns the exact track travel (m) over the
    /// step: `∫ v dt = target·h + (v₀ − target)·τ·(1 − e^(−h/τ))`.
    pub fn advance(&mut self, target: f64, h: f64, decay: f64) -> f64 {
        let excess = self.speed - target;
        let travel = target * h + excess * self.time_constant * (1.0 - decay);
        self.speed = target + excess * decay;
        travel
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_voltages_give_table_speeds() {
        for &(v, s) in TABLE_2.iter() {
            assert!((track_speed_at_voltage(v) - s).abs() < 1e-12, "{v} V");
        }
    }

    #[test]
    fn dead_band_and_saturation() {
        assert_eq!(track_speed_at_voltage(-3.0), 0.0);
        assert_eq!(track_speed_at_voltage(f64::NAN), 0.0);
        assert_eq!(track_speed_at_voltage(1.9), 0.0);
        assert_eq!(track_speed_at_voltage(20.0), 0.2778);
        // Between rows: linear.
        let mid = track_speed_at_voltage(11.0);
        assert!((mid - (0.2654 + 0.2778) / 2.0).abs() < 1e-12);
    }

    #[test]
    fn speed_is_monotonic_in_dac_count() {
        let cal = DacCalibration::TAG;
        let mut last = -1.0;
        for c in 0..=255u8 {
            let s = cal.track_speed(c, 0);
            assert!(s >= last, "count {c}");
            last = s;
        }
    }

    #[test]
    fn dac_map_endpoints() {
        let cal = DacCalibration::TAG;
        assert_eq!(cal.volts(0x20), 2.0);
        assert_eq!(cal.volts(0x55), 12.0);
        assert_eq!(cal.volts(0x00), 0.0);
        assert_eq!(cal.volts(0xFF), 12.0);
        assert!((cal.count_for_volts(7.0) - (32.0 + 26.5)).abs() < 1e-12);
        assert_eq!(cal.track_speed(0x20, 0x20), 0.0);
        assert_eq!(cal.track_speed(0x55, 0x00), 0.2778);
        assert_eq!(cal.track_speed(0x00, 0x55), -0.2778);
    }

    #[test]
    fn lag_travel_matches_fine_integration() {
        let mut exact = Motor::new(0.1);
        let h = 0.05;
        let travel = exact.advance(0.2, h, exact.decay(h));
        // Euler with tiny steps.
        let (mut v, mut x) = (0.0, 0.0);
        let n = 100_000;
        let dt = h / n as f64;
        for _ in 0..n {
            x += v * dt;
            v += (0.2 - v) / 0.1 * dt;
        }
        assert!((travel - x).abs() < 1e-6, "{travel} vs {x}");
        assert!((exact.speed() - v).abs() < 1e-5);
    }

    #[test]
    fn zero_time_constant_jumps() {
        let mut m = Motor::new(0.0);
        let t = m.advance(0.1, 0.5, m.decay(0.5));
        assert_eq!(m.speed(), 0.1);
        assert!((t - 0.05).abs() < 1e-15);
    }
}
