//! Configuration space and path planners (Warren, visibility graph, grid A*, Theta*, potential field, quadtree).
#![deny(missing_docs)]

pub mod anyangle;
pub mod budget;
pub mod cspace;
pub mod grid;
pub mod grid_search;
pub mod movingai;
pub mod visgraph;
