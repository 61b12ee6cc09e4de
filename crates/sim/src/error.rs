//! Why a simulator could not be built.

use crate::scene::ObstacleId;

/// A simulator cannot be built from this configuration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A model parameter makes no physical sense.
    #[error("simulator setting `{name}` = {value} makes no sense: expected {expected}")]
    Setting {
        /// The parameter's name (as in the scenario's `[sim]` table).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What would be accepted.
        expected: String,
    },
    /// The DAC calibration's points are not increasing.
    #[error("the DAC calibration needs full_count > stop_count and volts_at_full > volts_at_stop")]
    Dac,
    /// The start pose is not finite.
    #[error("the robot's start pose is not finite")]
    StartPose,
    /// A sensor pod's mount is not physical.
    #[error("sensor pod {index}: position and direction must be finite, beam width in (0, 360)°, max range > the sonar's min range")]
    Pod {
        /// Which pod.
        index: usize,
    },
    /// The robot's footprint is unusable.
    #[error("the robot footprint must contain the robot's reference point (midway between the tracks): {0}")]
    Footprint(String),
    /// The arena is not a polygon.
    #[error("the arena must be a polygon of at least 3 finite vertices")]
    Arena,
    /// A moving obstacle's path is unusable.
    #[error("moving obstacle {index}: its velocity must be finite, its way-points finite and non-empty, its speed > 0")]
    MovingPath {
        /// Which moving obstacle.
        index: usize,
    },
    /// The robot starts overlapping an obstacle or a wall.
    #[error("the robot's start pose puts its footprint on {0}")]
    StartInCollision(ObstacleId),
    /// The robot starts outside the arena.
    #[error("the robot's start position is outside the arena")]
    StartOutsideArena,
}
