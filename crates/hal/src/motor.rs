//! The Tag robot's motor calibration: DAC count → amplifier voltage →
//! track speed (thesis table 2, ch. 5 §2.3.2).
//!
//! It lives in `hal` because both sides need the same numbers: the
//! simulator drives its tracks by it, and the robot side (the navigator's
//! footprint guard) predicts the motion a command will make by it. Stated
//! once, here, a recalibration changes both.
//!
//! The thesis does not describe the D/A card and amplifier, so
//! [`DacCalibration::TAG`] assumes DESIGN.md's linear map from
//! [`DAC_STOP`] (0x20) → 2 V (the last voltage of table 2 with no motion)
//! to [`DAC_FULL`] (0x55) → 12 V, clamped to 0…12 V.
//!
//! ```
//! use fuzzynav_hal::motor::{track_speed_at_voltage, DacCalibration};
//! assert_eq!(track_speed_at_voltage(2.0), 0.0); // dead band
//! let full = DacCalibration::TAG.track_speed(0x55, 0x00);
//! assert!((full - 0.2778).abs() < 1e-12); // 12 V, table 2's last row
//! ```

use crate::constants::{DAC_FULL, DAC_STOP};
use crate::MotorCommand;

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
