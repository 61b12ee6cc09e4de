//! Fuzzy logic engine: sets, hedges, norms, rules, inference, defuzzification, FCL/FIS/FLL interchange.
//!
//! (Being built: see the crate's issue.)
#![deny(missing_docs)]

pub mod fcl;
pub mod syntax;
pub mod fis;
