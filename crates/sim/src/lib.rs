//! Simulator of the thesis's Tag robot (work in progress).
#![deny(missing_docs)]

pub mod config;
pub mod drive;
pub mod encoder;
mod error;
mod geo;
pub mod log;
pub mod motor;
mod scene;
mod sensors;
mod simulator;
pub mod sonar;

pub use config::{
    DriveParams, InfraredParams, Mapping, MovingObstacle, MovingPath, RobotBody, SimConfig,
    SonarParams, Specular, StaticObstacle,
};
pub use error::SimError;
pub use scene::{ObstacleId, ObstacleKind};
pub use simulator::{Collision, Simulator};
