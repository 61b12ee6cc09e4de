//! Path planners over the configuration space: Warren's method as the
//! thesis built it (ch. 5 §3), and the planners that do not fail where it
//! does — visibility graph, grid A*, Theta*, potential field, quadtree.
#![deny(missing_docs)]

pub mod anyangle;
pub mod budget;
pub mod cspace;
pub mod error;
pub mod grid;
pub mod grid_search;
pub mod movingai;
pub mod path;
pub mod planner;
pub mod potential;
pub mod quadtree;
pub mod raster;
pub mod space;
pub mod visgraph;
pub mod visibility;
pub mod warren;

pub use error::PlanError;
pub use path::Path;
pub use planner::{PlanOptions, Planner};
pub use space::PlanSpace;
