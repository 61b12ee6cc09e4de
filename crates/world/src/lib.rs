//! Scenario files: arena, known and unmapped obstacles, robot, sensors, start, goal.
//!
//! (Being built: see the crate's issue.)
#![deny(missing_docs)]
