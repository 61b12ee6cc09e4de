//! Simulator of the thesis's Tag robot (work in progress).
#![deny(missing_docs)]

pub mod drive;
pub mod encoder;
#[allow(dead_code)] // wired into the simulator next
mod geo;
pub mod motor;
#[allow(dead_code)] // wired into the simulator next
mod scene;
pub mod sonar;

pub use scene::{ObstacleId, ObstacleKind};
