//! Why a shape could not be built.

use thiserror::Error;

/// A shape's data does not describe a valid shape. Messages name the
/// offending vertex or edge (0-based) so callers can point at the input.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeomError {
    /// A polygon needs at least three distinct vertices.
    #[error("a polygon needs at least 3 vertices, got {count}")]
    TooFewVertices {
        /// How many were given (after dropping a repeated closing vertex).
        count: usize,
    },
    /// A vertex has a NaN or infinite coordinate.
    #[error("vertex {index} has a non-finite coordinate")]
    NonFiniteVertex {
        /// Index of the vertex.
        index: usize,
    },
    /// A number that must be finite is not.
    #[error("{what} is not a finite number")]
    NonFinite {
        /// Which number.
        what: &'static str,
    },
    /// Two consecutive vertices coincide (a zero-length edge).
    #[error("vertices {index} and {next} are the same point (zero-length edge)")]
    DuplicateVertex {
        /// Index of the first vertex.
        index: usize,
        /// Index of the vertex equal to it.
        next: usize,
    },
    /// All vertices are collinear: the polygon encloses no area.
    #[error("the polygon encloses no area (all vertices are collinear)")]
    ZeroArea,
    /// Two edges cross or overlap: the polygon is not simple.
    #[error(
        "edges {edge_a} and {edge_b} intersect at ({x:.3}, {y:.3}): the polygon crosses itself"
    )]
    SelfIntersection {
        /// Index of the first edge (edge i runs from vertex i to i+1).
        edge_a: usize,
        /// Index of the second edge.
        edge_b: usize,
        /// Where they meet, x.
        x: f64,
        /// Where they meet, y.
        y: f64,
    },
    /// A radius is zero or negative.
    #[error("radius must be positive, got {radius}")]
    NonPositiveRadius {
        /// The radius given.
        radius: f64,
    },
    /// A rectangle has zero or negative width or height.
    #[error("rectangle has no area: width {width}, height {height}")]
    EmptyRect {
        /// Width given.
        width: f64,
        /// Height given.
        height: f64,
    },
    /// A direction vector is zero or not finite.
    #[error("direction vector is zero or not finite")]
    ZeroDirection,
}
