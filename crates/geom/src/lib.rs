//! 2-D geometry for navigation: points and vectors, poses, segments,
//! polygons, circles and rectangles, ray casts, and obstacle growth.
//!
//! Everything is in SI units in the world frame (x east, y north, angles
//! in radians counter-clockwise from +x).
//!
//! # Design
//!
//! * **Validated shapes.** [`Polygon::new`], [`Circle::new`] and
//!   [`Rect::new`] check their input (at least three vertices, finite, no
//!   zero-length edge, positive area, no edge crossing or touching another)
//!   and return a typed [`GeomError`] naming the vertex or edge at fault.
//!   Polygons are stored counter-clockwise, so the interior is always on the
//!   left of each edge and the code that follows never checks orientation.
//! * **One query per question, implemented by every shape** (the idea of
//!   parry's `query` module): [`RayCast`] answers "nearest hit along this
//!   ray, with its surface normal" — all the sonar model needs —
//!   and [`ShapeQuery`] answers containment, distance, bounding box and
//!   segment contact. The [`Shape`] enum dispatches statically.
//! * **Exact predicates.** Orientation tests use the adaptive-precision
//!   `orient2d` of the small, well-kept [`robust`](https://docs.rs/robust)
//!   crate (Shewchuk's predicates), so point-in-polygon and
//!   segment-intersection decisions are exact for the given coordinates:
//!   points on an edge or vertex are classified as boundary, never
//!   misjudged by rounding.
//! * **Why not `geo` or `parry2d`?** They would cover most of this, but
//!   both are large (geo pulls in num-traits, rstar, geographiclib… and
//!   parry2d nalgebra/simba) and slow to build on the project's 2 cores,
//!   while the plain formulas needed here are short. The one hard piece —
//!   polygon union and offsetting for growing and merging obstacles — uses
//!   [`i_overlay`](https://docs.rs/i_overlay) (in [`grow`]), a focused,
//!   well-kept crate with no heavy dependencies.
//! * Area and centroid use the exact shoelace formulas. The thesis's own
//!   area method (ch. 5 §3, fig. 13) is kept as [`thesis_area`]; the tests
//!   check that the two agree.
//!
//! # Example
//!
//! ```
//! use fuzzynav_geom::{Polygon, Ray, RayCast, ShapeQuery, Vec2};
//!
//! // An L-shaped (concave) obstacle, given clockwise: stored CCW.
//! let l = Polygon::new(vec![
//!     Vec2::new(0.0, 0.0), Vec2::new(0.0, 2.0), Vec2::new(1.0, 2.0),
//!     Vec2::new(1.0, 1.0), Vec2::new(2.0, 1.0), Vec2::new(2.0, 0.0),
//! ]).unwrap();
//! assert!((l.area() - 3.0).abs() < 1e-12);
//! assert!(!l.contains_point(Vec2::new(1.5, 1.5)));
//!
//! // A sonar ray from the west hits the west face head-on.
//! let ray = Ray::from_angle(Vec2::new(-1.0, 0.5), 0.0);
//! let hit = l.cast_ray(&ray, 5.0).unwrap();
//! assert!((hit.distance - 1.0).abs() < 1e-12);
//! assert_eq!(hit.normal, Vec2::new(-1.0, 0.0));
//!
//! // Self-intersecting input is refused with the edges named.
//! let bow_tie = Polygon::new(vec![
//!     Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0),
//! ]);
//! assert!(bow_tie.is_err());
//! ```
#![deny(missing_docs)]

mod area;
mod circle;
mod error;
pub mod grow;
mod polygon;
mod pose;
mod ray;
mod rect;
mod segment;
mod shape;
mod vec2;

pub use area::thesis_area;
pub use circle::Circle;
pub use error::GeomError;
pub use polygon::{signed_area, PointLocation, Polygon};
pub use pose::Pose;
pub use ray::{Ray, RayCast, RayHit};
pub use rect::Rect;
pub use segment::{Segment, SegmentIntersection};
pub use shape::{cast_ray_all, Shape, ShapeQuery};
pub use vec2::{normalize_angle, orient, Vec2};
