//! Configuration space and path planners (Warren, visibility graph, grid A*, Theta*, potential field, quadtree).
//!
//! (Being built: see the crate's issue.)
#![deny(missing_docs)]
