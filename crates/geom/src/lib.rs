//! 2-D geometry for navigation: vectors, poses, segments, polygons, circles, ray casts, obstacle growth.
//!
//! (Being built: see the crate's issue.)
#![deny(missing_docs)]
