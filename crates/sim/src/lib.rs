//! Simulator of the thesis's Tag robot (Hunt 1998, ch. 5), calibrated to
//! the thesis's own measurements, behind the robot's hardware interface.
//!
//! [`Simulator`] implements [`fuzzynav_hal::RobotIo`]: the robot-side
//! software reads three (or 12–16) sensor pods, reads and clears two encoder
//! counters, writes four motor DAC values and waits — exactly as on the
//! real robot. It cannot see the true pose; the ground-truth accessors
//! ([`Simulator::true_pose`], [`Simulator::collisions`],
//! [`Simulator::moving_obstacles_at`]) are for logs, figures and tests.
//!
//! # Key decisions
//!
//! * **Calibrated to the thesis, not tuned.** Track speed follows table 2
//!   (speed versus motor voltage) through a DAC → voltage map stated once
//!   ([`motor::DacCalibration::TAG`], recalibratable from the scenario's
//!   `[sim]` table); sonar readings follow table 1 (reading versus range),
//!   band and spread included ([`sonar`]). `tests/calibration.rs` repeats
//!   the thesis's experiments — timing a 5 m run at each voltage, a box at
//!   each range — against the simulator.
//! * **Time is driven through the interface.** `wait(dt)` advances fixed
//!   physics steps (default 10 ms; exact arc integration of the track
//!   travel, [`drive`]), so runs are as fast as the CPU allows and
//!   **deterministic**: every random process draws from a ChaCha8 stream
//!   seeded by the `seed` argument — motion noise and sensor noise from
//!   separate streams, so reading a sensor more often never changes the
//!   trajectory. Same scenario, seed and calls: same run, bit for bit.
//! * **Never through a wall.** Motion is checked by conservative advancement
//!   against the footprint's clearance (a step is free when the clearance
//!   exceeds the farthest any footprint point can move), and a blocked step
//!   is bisected to the moment of contact: the robot stops there, the
//!   tactile switch of the pod facing the contact closes, and the
//!   collision is recorded. Once touching, it may scrape along the surface
//!   but never into it.
//! * **Fast.** The world is compiled into flat segments and circles in a
//!   uniform grid; each sonar cone gathers its candidates once; no
//!   allocation per step (see `docs/benchmarks/sim.md`).
//!
//! The robot side cannot see: the true pose, track slip (the encoder wheels
//! ride on the tracks), which obstacles are unmapped, or whether a sonar
//! echo came by a multi-path bounce. The models, their parameters and their
//! calibration are described in `docs/simulator.md`; [`SimConfig`] builds
//! worlds without a scenario file (tests, experiments).
//!
//! # Example
//!
//! ```
//! use std::time::Duration;
//! use fuzzynav_hal::{MotorCommand, RobotIo};
//! use fuzzynav_sim::Simulator;
//! use fuzzynav_world::Scenario;
//!
//! let scenario = Scenario::from_toml_str(r#"
//!     goal = [4.0, 1.0]
//!     [arena]
//!     width = 5.0
//!     height = 2.0
//!     [robot]
//!     start = { x = 1.0, y = 1.0, heading = 0 }
//! "#, "inline.toml").unwrap();
//! let mut robot = Simulator::new(&scenario, 7).unwrap();
//! robot.write_motors(MotorCommand::forward(0x55, 0x55)).unwrap(); // full speed
//! for _ in 0..50 {
//!     robot.wait(Duration::from_millis(200)).unwrap(); // 10 s
//! }
//! assert!(robot.read_and_clear_encoders().unwrap().left > 80);
//! // The front pod is now about 1.11 m from the east wall: table 1 puts
//! // the reading between 124 and 145 there.
//! let front = robot.read_pod(1).unwrap();
//! assert!((124..=145).contains(&front.sonar), "{}", front.sonar);
//! assert!(robot.collisions().is_empty());
//! ```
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
    DriveParams, InfraredParams, Mapping, MovingObstacle, MovingPath, Repeat, RobotBody, SimConfig,
    SimPod, SonarParams, Specular, StaticObstacle,
};
pub use error::SimError;
pub use scene::{ObstacleId, ObstacleKind};
pub use simulator::{Collision, Simulator};
