//! The `[sim]` table: settings of the simulated world.
//!
//! The simulator's engineer owns the meaning of these fields and may add
//! fields to [`SimSettings`] (each with a serde default, so older files
//! still load). Angles are degrees in the file and radians here (see
//! [`degrees`]).

use crate::number::num;
use serde::{Deserialize, Serialize};

/// Shortest physics step accepted, seconds: below 0.1 ms a run takes
/// thousands of steps per control cycle (10⁻³⁰⁰ s would never finish) for
/// no gain in accuracy. The simulator's own validation uses the same bound.
pub const MIN_PHYSICS_STEP: f64 = 1e-4;
/// Longest physics step accepted, seconds: the pilot's 0.2 s control cycle.
pub const MAX_PHYSICS_STEP: f64 = 0.2;

/// Whether `step` (seconds) lies in [[`MIN_PHYSICS_STEP`],
/// [`MAX_PHYSICS_STEP`]] (false for NaN).
pub fn physics_step_ok(step: f64) -> bool {
    (MIN_PHYSICS_STEP..=MAX_PHYSICS_STEP).contains(&step)
}

/// Settings of the simulator (`[sim]` table). Every field has a default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimSettings {
    /// Physics integration step, seconds (the pilot's cycle is 0.2 s).
    pub physics_step: f64,
    /// First-order time constant of each track motor, seconds.
    pub motor_time_constant: f64,
    /// Fraction of commanded track travel lost to slip, 0 … 1.
    pub slip: f64,
    /// Spread of the sonar readings at one range, raw counts (thesis
    /// table 1: readings vary within about 20 counts).
    pub sonar_noise: f64,
    /// Incidence angle beyond which a smooth surface reflects the sonar
    /// away (specular reflection), radians (degrees in the file).
    #[serde(with = "degrees")]
    pub specular_angle: f64,
    /// Whether a pod can hear another pod's echo (crosstalk).
    pub crosstalk: bool,
    // Fields below added by the simulator (fuzzynav-sim documents their
    // models in docs/simulator.md).
    /// Chance per read that a pod hears a neighbour's echo, when
    /// `crosstalk` is on, 0 … 1.
    pub crosstalk_probability: f64,
    /// Rays cast across each sonar beam (edges included), 1 … 64.
    pub sonar_rays: usize,
    /// Echoes nearer than this are lost in the transducer's ring-down, m.
    pub sonar_min_range: f64,
    /// What a specular reflection does: `"multipath"` (the ray mirrors and
    /// may return from another surface: a longer range) or `"lost"` (no
    /// echo from that ray).
    pub specular: SpecularMode,
    /// Reflections a multi-path sonar ray may take, 0 … 8.
    pub sonar_bounces: usize,
    /// Full infrared beam width, radians (degrees in the file).
    #[serde(with = "degrees")]
    pub infrared_beam_width: f64,
    /// Rays across the infrared beam, 1 … 16.
    pub infrared_rays: usize,
    /// Spread (standard deviation) of the slip fraction per track and step.
    pub slip_noise: f64,
    /// Relative standard deviation of each track's target speed, drawn per
    /// step (the motor lag smooths it).
    pub speed_noise: f64,
    /// Motor voltage at DAC count 0x20 (no motion), volts: the one
    /// assumption about the unknown amplifier (DESIGN.md), recalibratable.
    pub dac_volts_at_stop: f64,
    /// Motor voltage at DAC count 0x55 (full speed), volts.
    pub dac_volts_at_full: f64,
    /// Cell size of the simulator's spatial grid, m.
    pub grid_cell: f64,
}

/// What a sonar ray does on a surface struck beyond the specular angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SpecularMode {
    /// The ray mirrors off and may return from a second surface.
    Multipath,
    /// The echo is reflected away: no echo from that ray.
    Lost,
}

impl Default for SimSettings {
    fn default() -> Self {
        SimSettings {
            physics_step: 0.01,
            motor_time_constant: 0.15,
            slip: 0.0,
            sonar_noise: 20.0,
            specular_angle: 30f64.to_radians(),
            crosstalk: false,
            crosstalk_probability: 0.1,
            sonar_rays: 5,
            sonar_min_range: 0.0,
            specular: SpecularMode::Multipath,
            sonar_bounces: 1,
            infrared_beam_width: 5f64.to_radians(),
            infrared_rays: 3,
            slip_noise: 0.0,
            speed_noise: 0.0,
            dac_volts_at_stop: 2.0,
            dac_volts_at_full: 12.0,
            grid_cell: 0.5,
        }
    }
}

impl SimSettings {
    /// Problems with the values, as `(field, message, hint)`. Called when a
    /// scenario is loaded; the field names are keys of the `[sim]` table.
    pub fn check(&self) -> Vec<(&'static str, String, &'static str)> {
        let mut out = Vec::new();
        if !physics_step_ok(self.physics_step) {
            out.push((
                "physics_step",
                format!(
                    "physics step {} s must be in [{MIN_PHYSICS_STEP}, {MAX_PHYSICS_STEP}]",
                    num(self.physics_step)
                ),
                "use a step no longer than the 0.2 s control cycle, e.g. 0.01",
            ));
        }
        if self.motor_time_constant < 0.0 {
            out.push((
                "motor_time_constant",
                format!(
                    "motor time constant {} s is negative",
                    num(self.motor_time_constant)
                ),
                "use 0 for an ideal motor or a small positive value",
            ));
        }
        if !(0.0..1.0).contains(&self.slip) {
            out.push((
                "slip",
                format!("slip {} must be in [0, 1)", num(self.slip)),
                "slip is the fraction of track travel lost, e.g. 0.02",
            ));
        }
        if self.sonar_noise < 0.0 {
            out.push((
                "sonar_noise",
                format!("sonar noise {} counts is negative", num(self.sonar_noise)),
                "use 0 for noise-free sonars",
            ));
        }
        if !(self.specular_angle >= 0.0 && self.specular_angle <= std::f64::consts::FRAC_PI_2) {
            out.push((
                "specular_angle",
                format!(
                    "specular angle {:.1}° must be in [0°, 90°]",
                    num(self.specular_angle.to_degrees())
                ),
                "90 turns specular reflection off",
            ));
        }
        self.check_sim_models(&mut out);
        out
    }

    /// The checks of the fields the simulator added.
    fn check_sim_models(&self, out: &mut Vec<(&'static str, String, &'static str)>) {
        let mut bad = |field, message: String, hint| out.push((field, message, hint));
        if !(0.0..=1.0).contains(&self.crosstalk_probability) {
            bad(
                "crosstalk_probability",
                format!(
                    "crosstalk probability {} must be in [0, 1]",
                    num(self.crosstalk_probability)
                ),
                "a chance per read, e.g. 0.1",
            );
        }
        if !(1..=64).contains(&self.sonar_rays) {
            bad(
                "sonar_rays",
                format!("{} sonar rays per beam; must be 1 … 64", self.sonar_rays),
                "5 rays resolve a 30° beam well",
            );
        }
        if !(self.sonar_min_range >= 0.0 && self.sonar_min_range.is_finite()) {
            bad(
                "sonar_min_range",
                format!(
                    "sonar minimum range {} m must be ≥ 0",
                    num(self.sonar_min_range)
                ),
                "0 for no blind zone",
            );
        }
        if self.sonar_bounces > 8 {
            bad(
                "sonar_bounces",
                format!("{} sonar bounces; at most 8", self.sonar_bounces),
                "1 models the thesis's ghost echoes (ch. 4 §3)",
            );
        }
        if !(self.infrared_beam_width > 0.0 && self.infrared_beam_width < std::f64::consts::TAU) {
            bad(
                "infrared_beam_width",
                format!(
                    "infrared beam width {:.1}° must be in (0°, 360°)",
                    num(self.infrared_beam_width.to_degrees())
                ),
                "infrared beams are narrow, e.g. 5",
            );
        }
        if !(1..=16).contains(&self.infrared_rays) {
            bad(
                "infrared_rays",
                format!("{} infrared rays; must be 1 … 16", self.infrared_rays),
                "3 rays cover a narrow beam",
            );
        }
        if !(0.0..=0.5).contains(&self.slip_noise) {
            bad(
                "slip_noise",
                format!("slip noise {} must be in [0, 0.5]", num(self.slip_noise)),
                "a standard deviation of the slip fraction, e.g. 0.01",
            );
        }
        if !(0.0..=0.5).contains(&self.speed_noise) {
            bad(
                "speed_noise",
                format!("speed noise {} must be in [0, 0.5]", num(self.speed_noise)),
                "a relative standard deviation, e.g. 0.02",
            );
        }
        if !(self.dac_volts_at_stop.is_finite()
            && self.dac_volts_at_full.is_finite()
            && self.dac_volts_at_stop >= 0.0
            && self.dac_volts_at_full > self.dac_volts_at_stop)
        {
            bad(
                "dac_volts_at_full",
                format!(
                    "DAC calibration {} V at 0x20 to {} V at 0x55 must rise from ≥ 0 V",
                    num(self.dac_volts_at_stop),
                    num(self.dac_volts_at_full)
                ),
                "the thesis assumption is 2 V at 0x20 and 12 V at 0x55",
            );
        }
        if !(self.grid_cell > 0.0 && self.grid_cell.is_finite()) {
            bad(
                "grid_cell",
                format!("grid cell {} m must be > 0", num(self.grid_cell)),
                "about the size of a typical obstacle, e.g. 0.5",
            );
        }
    }
}

/// Serde helper: a value stored in radians, written in degrees.
///
/// Use as `#[serde(with = "fuzzynav_world::degrees")]` on an `f64` field.
pub mod degrees {
    use serde::{Deserialize, Deserializer, Serializer};

    /// Write radians as degrees.
    pub fn serialize<S: Serializer>(radians: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_f64(radians.to_degrees())
    }

    /// Read degrees as radians.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        f64::deserialize(d).map(f64::to_radians)
    }
}
