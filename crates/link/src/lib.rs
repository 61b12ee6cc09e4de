//! PC-robot link: the thesis's packet protocol (v1) and a robust v2, ARQ, transports.
//!
//! (Being built: see the crate's issue.)
#![deny(missing_docs)]
