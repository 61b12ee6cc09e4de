//! Path planning for fuzzynav: the configuration space, and planners over
//! it behind one trait — Warren's method exactly as the thesis built it
//! (ch. 5 §3, appendix C), and the planners that do not fail where it does.
//!
//! | name | method | complete? |
//! |---|---|---|
//! | `warren` | trial vector, intermediate goals pushed from the centroid, FILO goal stack ([`warren`]) | no: named [`warren::WarrenFailure`]s |
//! | `visibility` | A* on the (tangent) visibility graph of the grown obstacles ([`visibility`]) | yes, and shortest |
//! | `grid` | 8-connected A*, octile, no corner cutting, on a raster ([`raster`], [`grid_search`]) | at its resolution |
//! | `theta` | Theta* (any-angle A*) on the same raster | at its resolution |
//! | `potential` | virtual force field descent ([`potential`]) | no: [`PlanError::LocalMinimum`] |
//! | `quadtree` | A* over free quadtree leaves ([`quadtree`]) | at its smallest cell |
//!
//! # Design
//!
//! * **One contract, one pipeline.** A planner only writes
//!   [`Planner::search`]; the provided [`Planner::plan_in`] /
//!   [`Planner::plan`] check that start and goal are free (naming the
//!   obstacle otherwise), run the search under a time and iteration
//!   [`budget`], shortcut the path by visibility (the thesis's
//!   `removeloops`), optionally round corners, and check every segment
//!   against the configuration space before returning it. Planners differ
//!   in method, not in guarantees: none can return a path that enters a
//!   grown obstacle, none can hang.
//! * **Exact geometry.** The planners' view of the configuration space
//!   ([`PlanSpace`]) decides point and segment questions with the geometry
//!   crate's exact orientation predicates; grown obstacles are open sets, so
//!   a shortest path may touch an outline. The visibility planner keeps a
//!   hair (0.1 µm) off the outlines so any checker accepts its paths.
//! * **Lazy search.** The visibility graph is never built in full: A* asks
//!   for an edge only when it could improve the search ([`visgraph`]), and
//!   the same engine, with exact integer segment tests, reproduces the
//!   any-angle benchmark's lengths on Moving AI grids ([`anyangle`]).
//! * **Conformance with other people's data.** [`movingai`] reads the Moving
//!   AI benchmark; grid A* reproduces every optimal length and the radius-0
//!   visibility planner every any-angle length (see `tests/conformance.rs`,
//!   `fuzzynav bench grid|anyangle`).
//!
//! # Example
//!
//! ```
//! use fuzzynav_plan::cspace::ConfigSpace;
//! use fuzzynav_plan::planner::{build_planner, PlannerKind};
//! use fuzzynav_plan::{PlanError, Planner};
//! use fuzzynav_world::Scenario;
//! use fuzzynav_geom::Vec2;
//!
//! let s = Scenario::from_toml_str(r#"
//! goal = [5.0, 2.0]
//! [arena]
//! width = 6.0
//! height = 4.0
//! [robot]
//! start = { x = 1.0, y = 2.0 }
//! radius = 0.2
//! [[known]]
//! id = "crate"
//! rectangle = { center = [3.0, 2.0], size = [1.0, 1.0] }
//! "#, "doc.toml").unwrap();
//! let cs = ConfigSpace::from_scenario(&s).unwrap();
//!
//! // The shortest path goes round the grown crate.
//! let vis = build_planner(PlannerKind::Visibility, &[]).unwrap();
//! let path = vis.plan(&cs, s.start().position(), s.goal()).unwrap();
//! assert!(path.length > 4.0 && path.length < 4.6);
//! for w in path.waypoints.windows(2) {
//!     assert!(cs.is_segment_free(w[0], w[1]));
//! }
//!
//! // Warren's method (the thesis's planner) finds a path too, never shorter.
//! let warren = build_planner("warren".parse().unwrap(), &[]).unwrap();
//! let w = warren.plan(&cs, s.start().position(), s.goal()).unwrap();
//! assert!(w.length >= path.length - 1e-9);
//!
//! // A goal inside the crate is refused, naming it.
//! let e = vis.plan(&cs, s.start().position(), Vec2::new(3.0, 2.0)).unwrap_err();
//! assert!(matches!(e, PlanError::GoalInObstacle { .. }));
//! assert!(e.to_string().contains("crate"));
//! ```
#![deny(missing_docs)]

pub mod anyangle;
pub mod bridge;
pub mod budget;
pub mod clear;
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
pub mod scenes;
pub mod space;
pub mod visgraph;
pub mod visibility;
pub mod warren;

pub use error::PlanError;
pub use path::Path;
pub use planner::{PlanOptions, Planner};
pub use space::PlanSpace;
