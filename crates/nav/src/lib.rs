//! Robot-side navigation of the Tag robot (Hunt 1998, ch. 5 §4): the
//! navigator, the fuzzy pilot, position estimation and input processing.
//!
//! The crate is the thesis's picture of the pilot (figs. 16–18), one module
//! per box:
//!
//! ```text
//!            path (way-points)
//!                  │
//!            ┌─────▼──────┐  segment, mode (tracing / avoiding)
//!            │ navigator  │───────────────────────────┐
//!            └─────▲──────┘                           │
//!   encoder  ┌─────┴──────┐ pose  ┌───────────┐ A, D  │   ┌──────────────────┐
//!   pulses ─►│ odometry   │──────►│  input    │──────────►│ pilot            │
//!            │ (eqs I–III)│       │ processing│ DF,DL,│   │  tracing  → St,Vt│
//!   sonar  ─────────────────────► │           │ DR,DF2───►│  avoidance→ Sa,Va│
//!   readings                      └───────────┘       │   │  weight   → K    │
//!                                                     │   │  S, V = blend    │
//!                                                     │   └────────┬─────────┘
//!                                                     │   ┌────────▼─────────┐
//!                                                     └──►│ motor            │──► DAC values
//!                                                         │ (calc_motor_value)│
//!                                                         └──────────────────┘
//! ```
//!
//! * [`navigator`] — segment switching, goal arrival and avoidance mode, as
//!   the robot code's `run_controller`; one [`Navigator::step`] is one
//!   200 ms control cycle and returns a [`CycleReport`] (the telemetry).
//! * [`odometry`] — dead reckoning from the encoder pulses, equations I–III.
//! * [`input`] — A and D against the current segment, the sonar readings
//!   as DF, DL, DR, DF2, and an echo hold that bridges lost echoes.
//! * [`pilot`] — the three rule bases (FCL files in `controllers/`) and the
//!   blend `S = Sa·K + St·(1−K)`, `V = Va·K + Vt·(1−K)`.
//! * [`motor`] — S and V to the four DAC values.
//! * [`guard`] — beyond the thesis: remembered infrared contacts fused into
//!   the pod readings, and a swept-footprint check of every command against
//!   the downloaded map and those contacts (on by default;
//!   [`NavigatorConfig::guard`]).
//! * [`expected`] — beyond the thesis: expected readings from the known
//!   map; echoes it explains are not shown to the pilot while the robot
//!   follows its path (on by default; [`NavigatorConfig::map_echoes`]).
//! * [`profile`] — the two systems, the thesis's and the improved one:
//!   every setting in which they differ, by name.
//! * [`localise`] — beyond the thesis: map matching, Monte Carlo
//!   localisation of the robot against the downloaded map from the pods'
//!   sonar and infrared readings (on by default;
//!   [`NavigatorConfig::localise`]).
//! * [`reflex`] — beyond the thesis: the infrared reflex, never steering
//!   towards a side whose infrared detector sees something (on by default;
//!   [`NavigatorConfig::infrared_reflex`]).
//!
//! **Key design decision: the robot side sees the world only through
//! [`fuzzynav_hal::RobotIo`]**, never through the simulator. The navigator
//! reads pods and encoders, writes motors and waits for the cycle through
//! that trait, so the same code drives the simulator, a robot daemon behind
//! a radio link, or real hardware; nothing here can peek at the true pose.
//! The second decision: **the controller is data.** The rule bases are FCL
//! files read by the fuzzy engine; the crate only knows their variable
//! names, so a user swaps controllers without recompiling.
//!
//! Units: SI inside (metres, radians); the thesis's raw units only at the
//! pilot's boundary (A in degrees, D in centimetres, raw 8-bit sonar, S ±85,
//! V 0…30) — the conversion happens in [`input`] and [`motor`].
//!
//! ```
//! use fuzzynav_nav::{Pilot, PilotInputs, input::SonarInputs};
//!
//! let mut pilot = Pilot::thesis();
//! // On the path, aligned, nothing in sight: full speed, straight on.
//! let out = pilot.evaluate(&PilotInputs {
//!     a_deg: 0.0,
//!     d_cm: 0.0,
//!     sonar: SonarInputs { df: 6.0, dl: 6.0, dr: 6.0, df2: 6.0 },
//! });
//! assert!(out.k < 1e-9 && (out.v - 30.0).abs() < 1e-6 && out.s.abs() < 1e-6);
//! // Something very close ahead and something on the right: turn hard left.
//! let out = pilot.evaluate(&PilotInputs {
//!     a_deg: 0.0,
//!     d_cm: 0.0,
//!     sonar: SonarInputs { df: 255.0, dl: 6.0, dr: 200.0, df2: 255.0 },
//! });
//! assert!(out.k > 0.9 && out.s > 60.0 && out.v < 5.0);
//! ```
#![deny(missing_docs)]

pub mod expected;
pub mod guard;
pub mod input;
pub mod local_map;
pub mod localise;
pub mod motor;
pub mod navigator;
pub mod odometry;
pub mod pilot;
pub mod profile;
pub mod reflex;
pub mod replan;

pub use navigator::{CycleReport, Mode, NavError, Navigator, NavigatorConfig, SegmentSwitching};
pub use pilot::{Pilot, PilotError, PilotInputs, PilotOutputs};
pub use profile::{Profile, ProfileSettings};
