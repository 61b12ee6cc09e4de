//! Motor model: DAC count → amplifier voltage → track speed, with lag.
//!
//! Three stages, each calibrated in one place:
//!
//! 1. [`DacCalibration`] — the D/A card and amplifier. The thesis does not
//!    describe the amplifier, so the simulator assumes a linear map from
//!    [`DAC_STOP`] (0x20) → 2 V (the last voltage of table 2 with no motion)
//!    to [`DAC_FULL`] (0x55) → 12 V, clamped to 0…12 V. Change
//!    [`DacCalibration::TAG`] (or pass another calibration) to recalibrate.
//! 2. [`track_speed_at_voltage`] — thesis table 2 (ch. 5 §2.3.2), speed
//!    versus motor voltage, interpolated piecewise-linearly: 0 m/s up to 2 V,
//!    the measured averages at 3…10 V and 12 V, saturated above 12 V.
//! 3. [`Motor`] — a first-order lag towards that speed (time constant τ),
//!    integrated exactly over each physics step.
//!
//! **Channel rule.** Each track has a forward and a reverse DAC channel
//! ([`MotorCommand`]). Each channel drives the track through its own dead
//! band, and the two speeds subtract: `v = speed(V(fwd)) − speed(V(rev))`.
//! The robot code disables the unused channel by writing 0x00 (below 0x20,
//! so inside the dead band); [`MotorCommand::STOP`] writes 0x20, also no
//! motion. Driving both channels at once is legal and gives the difference.

use fuzzynav_hal::constants::{DAC_FULL, DAC_STOP};
use fuzzynav_hal::MotorCommand;

/// Thesis table 2: motor voltage (V) versus average track speed (m/s).
///
/// The 1 V and 2 V rows (no motion) and the 0 V origin make the dead band;
/// 11 V was not measured and is interpolated between 10 V and 12 V.
pub const TABLE_2: [(f64, f64); 12] = [
    (0.0, 0.0),
    (1.0, 0.0),
    (2.0, 0.0),
    (3.0, 0.0466),
    (4.0, 0.0781),
    (5.0, 0.1111),
    (6.0, 0.15),
    (7.0, 0.1851),
    (8.0, 0.2174),
    (9.0, 0.25),
    (10.0, 0.2654),
    (12.0, 0.2778),
];

/// Highest motor voltage; the speed saturates beyond it.
pub const MAX_MOTOR_VOLTAGE: f64 = 12.0;

/// Track speed (m/s, ≥ 0) for a motor voltage, by table 2.
///
/// Piecewise-linear between the table's rows; 0 at or below 2 V (and for
/// negative or NaN input), saturated at the 12 V speed above 12 V.
pub fn track_speed_at_voltage(volts: f64) -> f64 {
    if volts.is_nan() || volts <= TABLE_2[0].0 {
        return 0.0;
    }
    let last = TABLE_2[TABLE_2.len() - 1];
    if volts >= last.0 {
        return last.1;
    }
    for pair in TABLE_2.windows(2) {
        let (v0, s0) = pair[0];
        let (v1, s1) = pair[1];
        if volts <= v1 {
            return s0 + (s1 - s0) * (volts - v0) / (v1 - v0);
        }
    }
    last.1
}

/// The D/A card and amplifier: a linear map from DAC counts to volts.
///
/// `volts = volts_at_stop + (count − stop_count)·(volts_at_full −
/// volts_at_stop)/(full_count − stop_count)`, clamped to 0…12 V.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DacCalibration {
    /// DAC count at the calibration's lower point (0x20 on the Tag robot).
    pub stop_count: u8,
    /// Voltage at `stop_count`.
    pub volts_at_stop: f64,
    /// DAC count at the calibration's upper point (0x55 on the Tag robot).
    pub full_count: u8,
    /// Voltage at `full_count`.
    pub volts_at_full: f64,
}

impl DacCalibration {
    /// The assumption of DESIGN.md: 0x20 → 2 V, 0x55 → 12 V. This is the
    /// one place the simulator states it.
    pub const TAG: DacCalibration = DacCalibration {
        stop_count: DAC_STOP,
        volts_at_stop: 2.0,
        full_count: DAC_FULL,
        volts_at_full: MAX_MOTOR_VOLTAGE,
    };

    /// Motor voltage for one channel's DAC count, clamped to 0…12 V.
    pub fn volts(&self, count: u8) -> f64 {
        let per_count = (self.volts_at_full - self.volts_at_stop)
            / (f64::from(self.full_count) - f64::from(self.stop_count));
        let v = self.volts_at_stop + (f64::from(count) - f64::from(self.stop_count)) * per_count;
        v.clamp(0.0, MAX_MOTOR_VOLTAGE)
    }

    /// The (fractional) DAC count that gives `volts` — the inverse map, for
    /// experiments and tests that think in volts.
    pub fn count_for_volts(&self, volts: f64) -> f64 {
        let per_count = (self.volts_at_full - self.volts_at_stop)
            / (f64::from(self.full_count) - f64::from(self.stop_count));
        f64::from(self.stop_count) + (volts - self.volts_at_stop) / per_count
    }

    /// Net speed (m/s, signed, + forward) of one track driven by a forward
    /// and a reverse channel: the two channels' speeds subtract.
    pub fn track_speed(&self, forward: u8, reverse: u8) -> f64 {
        track_speed_at_voltage(self.volts(forward)) - track_speed_at_voltage(self.volts(reverse))
    }

    /// Target speeds (left, right) in m/s for a full motor command.
    pub fn target_speeds(&self, command: &MotorCommand) -> (f64, f64) {
        (
            self.track_speed(command.left_forward, command.left_reverse),
            self.track_speed(command.right_forward, command.right_reverse),
        )
    }
}

impl Default for DacCalibration {
    fn default() -> Self {
        DacCalibration::TAG
    }
}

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
