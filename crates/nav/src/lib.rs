//! Robot-side navigation: dead reckoning, input processing, fuzzy pilot, navigator.
//!
//! (Being built: see the crate's issue.)
#![deny(missing_docs)]
