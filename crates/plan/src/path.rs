//! Paths and the post-processing every planner shares: loop removal and
//! shortcutting by visibility (the thesis's `removeloops`, generalised),
//! optional corner smoothing that stays in free space, and the final
//! collision check no path escapes.

use crate::error::PlanError;
use crate::space::PlanSpace;
use fuzzynav_geom::Vec2;

/// A planned path: way-points from start to goal.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// Way-points, start first, goal last.
    pub waypoints: Vec<Vec2>,
    /// Total length, metres.
    pub length: f64,
}

impl Path {
    /// A path through `waypoints` (consecutive duplicates dropped).
    pub fn new(mut waypoints: Vec<Vec2>) -> Path {
        waypoints.dedup();
        let length = polyline_length(&waypoints);
        Path { waypoints, length }
    }

    /// Number of straight segments.
    pub fn segment_count(&self) -> usize {
        self.waypoints.len().saturating_sub(1)
    }
}

/// Sum of segment lengths.
pub fn polyline_length(points: &[Vec2]) -> f64 {
    points.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// Shortcut by visibility: from each kept way-point jump to the farthest
/// later one it can see. Removes loops (fig. 11's path reversal) and the
/// staircase of grid paths; never lengthens a path.
pub fn shortcut(space: &PlanSpace, points: &[Vec2]) -> Vec<Vec2> {
    let points = &drop_collinear(points);
    if points.len() <= 2 {
        return points.to_vec();
    }
    let mut out = vec![points[0]];
    let mut i = 0;
    while i < points.len() - 1 {
        let mut j = points.len() - 1;
        while j > i + 1 && !space.is_segment_free(points[i], points[j]) {
            j -= 1;
        }
        out.push(points[j]);
        i = j;
    }
    out
}

/// Drop interior way-points that lie exactly on the segment joining their
/// neighbours (grid paths are full of them).
pub fn drop_collinear(points: &[Vec2]) -> Vec<Vec2> {
    let mut out: Vec<Vec2> = Vec::with_capacity(points.len());
    for &p in points {
        if out.last() == Some(&p) {
            continue;
        }
        while out.len() >= 2 {
            let (a, b) = (out[out.len() - 2], out[out.len() - 1]);
            if fuzzynav_geom::orient(a, b, p) == 0.0 && (b - a).dot(p - b) >= 0.0 {
                out.pop();
            } else {
                break;
            }
        }
        out.push(p);
    }
    out
}

/// Round each corner with a parabolic blend of `radius` (cut back to fit
/// the legs), sampled in `steps` pieces; a corner whose blend would leave
/// free space is tried with half the radius, then kept sharp.
pub fn smooth_corners(space: &PlanSpace, points: &[Vec2], radius: f64, steps: usize) -> Vec<Vec2> {
    if points.len() <= 2 || radius <= 0.0 || steps < 2 {
        return points.to_vec();
    }
    let mut out = vec![points[0]];
    for k in 1..points.len() - 1 {
        let (prev, c, next) = (*out.last().expect("non-empty"), points[k], points[k + 1]);
        let (l_in, l_out) = (prev.distance(c), c.distance(next));
        let mut r = radius.min(0.5 * l_in).min(0.5 * l_out);
        let mut placed = false;
        for _ in 0..3 {
            if r <= 1e-9 {
                break;
            }
            let a = c + (prev - c) * (r / l_in);
            let b = c + (next - c) * (r / l_out);
            // Quadratic Bézier a → (control c) → b.
            let blend: Vec<Vec2> = (0..=steps)
                .map(|s| {
                    let t = s as f64 / steps as f64;
                    a * ((1.0 - t) * (1.0 - t)) + c * (2.0 * t * (1.0 - t)) + b * (t * t)
                })
                .collect();
            let ok = space.is_segment_free(prev, a)
                && blend.windows(2).all(|w| space.is_segment_free(w[0], w[1]))
                && space.is_segment_free(b, next);
            if ok {
                out.extend(blend);
                placed = true;
                break;
            }
            r *= 0.5;
        }
        if !placed {
            out.push(c);
        }
    }
    out.push(points[points.len() - 1]);
    out.dedup();
    out
}

/// Check every segment against the space; the error names the first
/// segment that leaves free space and what it enters.
pub fn validate(
    space: &PlanSpace,
    planner: &'static str,
    points: &[Vec2],
) -> Result<(), PlanError> {
    for (k, w) in points.windows(2).enumerate() {
        if !space.in_bounds(w[0]) || !space.in_bounds(w[1]) {
            return Err(PlanError::CollidingPath {
                planner,
                segment: k,
                obstacle: "the arena boundary".into(),
            });
        }
        if let Some(o) = space.blocking_obstacle(w[0], w[1]) {
            return Err(PlanError::CollidingPath {
                planner,
                segment: k,
                obstacle: space.label(o).to_string(),
            });
        }
    }
    Ok(())
}
