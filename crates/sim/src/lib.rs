//! Simulator of the thesis's Tag robot: tracked dynamics, motors, sonar/IR/tactile pods, encoders.
//!
//! (Being built: see the crate's issue.)
#![deny(missing_docs)]
