//! The two programs at the ends of fuzzynav's radio link, as the thesis
//! built them: the robot daemon (the Tag robot's `main()`: packets in, the
//! navigator and fuzzy pilot driving the simulated robot, telemetry out)
//! and the PC client (`start()`: plan, download path and map, poll the
//! robot's position and draw its trail).
//!
//! Owns their behaviour; the command line only parses their arguments and
//! prints. Sits above `fuzzynav-mission` (planning, the pilot's rule bases)
//! and `fuzzynav-link` (frames, ARQ, transports); the GUI and the command
//! line sit above it. It must never depend on either of them.
//!
//! - [`wire`]: SI ↔ wire units, endpoint arguments.
//! - [`robot`]: the robot the daemon drives ([`robot::Robot`]).
//! - [`daemon`]: serving it: control loop, connections, sessions,
//!   watchdog ([`robot::serve`]).
//! - [`pc`]: the PC client ([`pc::run`], reporting [`pc::PcEvent`]s).
//!
//! ```
//! use fuzzynav_link::{Message, WirePoint};
//! use fuzzynav_station::robot::Robot;
//!
//! let (scenario, _) = fuzzynav_mission::load_scenario(None, None)?;
//! let mut robot = Robot::new(scenario, None, None, false)?;
//! // A path that does not start where the robot stands is refused.
//! let reply = robot.handle(Message::DownloadPath(vec![
//!     WirePoint::new(90, 90),
//!     WirePoint::new(95, 90),
//! ]));
//! assert!(matches!(reply, Message::Refused(_)), "{reply:?}");
//! # Ok::<(), anyhow::Error>(())
//! ```

#![deny(missing_docs)]

pub mod daemon;
pub mod pc;
pub mod robot;
pub mod wire;
