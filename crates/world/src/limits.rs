//! The ranges a scenario's numbers must lie in.
//!
//! A finite number can still be absurd: a wall 10¹⁰ m long, a rectangle
//! 10⁻³⁰⁰ m wide, an arena of 10⁹ m. Such values used to pass validation
//! and then panic in the polygon clipper, vanish from the configuration
//! space or run for ever. These limits are far beyond anything a small
//! indoor robot meets (the Tag robot is 0.30 m long; the thesis's rooms
//! are a few metres) and well inside what double-precision geometry and
//! the clipper's integer grid handle exactly, so every scenario that
//! validates can be grown, planned and simulated in bounded time and
//! memory. `docs/scenario.md` ("Limits") states them for users.

/// Largest coordinate magnitude of any point, m: obstacle outlines (every
/// vertex, the whole extent of circles and rectangles), start, way-points
/// and the points moving obstacles visit.
pub const MAX_COORDINATE: f64 = 1e4;

/// Smallest size of anything, m: arena sides, rectangle sides, circle
/// radii, footprint sides, robot radius, resolutions. Below a millimetre a
/// shape is a rounding error, not an obstacle.
pub const MIN_SIZE: f64 = 1e-3;

/// Smallest thickness of a polygon, m, measured as twice its area over
/// its perimeter (a 1 mm square has 0.5 mm, a long strip about its
/// width): thinner outlines collapse to a line in the clipper.
pub const MIN_THICKNESS: f64 = 0.5 * MIN_SIZE;

/// Largest arena side, m. The default time limit, the simulator's grid
/// and the grid planners all scale with the arena.
pub const MAX_ARENA_SIDE: f64 = 1000.0;

/// Largest extent of the robot from its centre, m (footprint vertices,
/// radius, pod positions).
pub const MAX_ROBOT_SIZE: f64 = 10.0;

/// Largest length of the planner's distances (margin, epsilon, merge gap)
/// and of sensor ranges, m.
pub const MAX_DISTANCE: f64 = 100.0;

/// Largest speed of the robot or a moving obstacle, m/s (the Tag robot
/// drives at 0.28 m/s).
pub const MAX_SPEED: f64 = 10.0;

/// Largest turning rate, degrees per second (ten turns a second).
pub const MAX_TURN_RATE_DEG: f64 = 3600.0;

/// Most vertices of one polygon (obstacle outline or footprint).
pub const MAX_POLYGON_VERTICES: usize = 1000;

/// Most polygon vertices in the whole scenario (every obstacle and the
/// footprint together); growth, merging and the visibility graph cost
/// grows with it.
pub const MAX_TOTAL_VERTICES: usize = 10_000;

/// Most obstacles (known, unmapped and moving together).
pub const MAX_OBSTACLES: usize = 1000;

/// Most way-points of the robot, and of one moving obstacle.
pub const MAX_WAYPOINTS: usize = 1000;

/// Grid planners' cell size, m: from [`MIN_RESOLUTION`] to
/// [`MAX_RESOLUTION`].
pub const MIN_RESOLUTION: f64 = 1e-3;

/// Largest grid cell, m.
pub const MAX_RESOLUTION: f64 = 10.0;

/// Chord error of grown outlines, m: from [`MIN_CHORD_ERROR`] (finer
/// needs thousands of segments per corner) to [`MAX_CHORD_ERROR`].
pub const MIN_CHORD_ERROR: f64 = 1e-4;

/// Largest chord error, m.
pub const MAX_CHORD_ERROR: f64 = 0.1;

/// Whether every coordinate of `p` lies within ±[`MAX_COORDINATE`].
pub fn coordinate_ok(p: [f64; 2]) -> bool {
    p.iter().all(|c| c.abs() <= MAX_COORDINATE)
}

/// The first character of `text` that may not appear in a name or id: a
/// control character (U+0000–U+001F, U+007F–U+009F) or one XML forbids
/// (U+FFFE, U+FFFF), with its character index.
pub fn bad_character(text: &str) -> Option<(usize, char)> {
    text.chars()
        .enumerate()
        .find(|(_, c)| c.is_control() || matches!(c, '\u{FFFE}' | '\u{FFFF}'))
}
