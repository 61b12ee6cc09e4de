//! Robot-side navigation: dead reckoning, input processing, fuzzy pilot, navigator.
//!
//! (Being built: the pilot and navigator land with the fuzzy engine.)
#![deny(missing_docs)]

pub mod input;
pub mod motor;
pub mod odometry;
