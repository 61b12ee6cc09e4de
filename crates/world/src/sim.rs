//! The `[sim]` table: settings of the simulated world.
//!
//! The simulator's engineer owns the meaning of these fields and may add
//! fields to [`SimSettings`] (each with a serde default, so older files
//! still load). Angles are degrees in the file and radians here (see
//! [`degrees`]).

use serde::{Deserialize, Serialize};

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
        }
    }
}

impl SimSettings {
    /// Problems with the values, as `(field, message, hint)`. Called when a
    /// scenario is loaded; the field names are keys of the `[sim]` table.
    pub fn check(&self) -> Vec<(&'static str, String, &'static str)> {
        let mut out = Vec::new();
        if !(self.physics_step > 0.0 && self.physics_step <= 0.2) {
            out.push((
                "physics_step",
                format!("physics step {} s must be in (0, 0.2]", self.physics_step),
                "use a step no longer than the 0.2 s control cycle, e.g. 0.01",
            ));
        }
        if self.motor_time_constant < 0.0 {
            out.push((
                "motor_time_constant",
                format!(
                    "motor time constant {} s is negative",
                    self.motor_time_constant
                ),
                "use 0 for an ideal motor or a small positive value",
            ));
        }
        if !(0.0..1.0).contains(&self.slip) {
            out.push((
                "slip",
                format!("slip {} must be in [0, 1)", self.slip),
                "slip is the fraction of track travel lost, e.g. 0.02",
            ));
        }
        if self.sonar_noise < 0.0 {
            out.push((
                "sonar_noise",
                format!("sonar noise {} counts is negative", self.sonar_noise),
                "use 0 for noise-free sonars",
            ));
        }
        if !(self.specular_angle >= 0.0 && self.specular_angle <= std::f64::consts::FRAC_PI_2) {
            out.push((
                "specular_angle",
                format!(
                    "specular angle {:.1}° must be in [0°, 90°]",
                    self.specular_angle.to_degrees()
                ),
                "90 turns specular reflection off",
            ));
        }
        out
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
