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
/// segment that leaves free space and what it enters. The first point is
/// checked on its own; each segment then starts where the previous one,
/// checked free, ended.
pub fn validate(
    space: &PlanSpace,
    planner: &'static str,
    points: &[Vec2],
) -> Result<(), PlanError> {
    let fail = |segment: usize, obstacle: String| PlanError::CollidingPath {
        planner,
        segment,
        obstacle,
    };
    if let (Some(&p), true) = (points.first(), points.len() > 1) {
        if !space.in_bounds(p) {
            return Err(fail(0, "the arena boundary".into()));
        }
        if let Some(o) = space.obstacle_at(p) {
            return Err(fail(0, space.label(o).to_string()));
        }
    }
    for (k, w) in points.windows(2).enumerate() {
        if !space.in_bounds(w[1]) {
            return Err(fail(k, "the arena boundary".into()));
        }
        if let Some(o) = space.blocking_obstacle_from_free(w[0], w[1]) {
            return Err(fail(k, space.label(o).to_string()));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use fuzzynav_geom::{Polygon, Rect};

    fn space() -> PlanSpace {
        let square = Polygon::new(vec![
            Vec2::new(4.0, 4.0),
            Vec2::new(6.0, 4.0),
            Vec2::new(6.0, 6.0),
            Vec2::new(4.0, 6.0),
        ])
        .unwrap();
        let bounds = Rect::new(Vec2::new(0.0, 0.0), Vec2::new(10.0, 10.0)).unwrap();
        PlanSpace::new(vec![square], vec!["box".into()], bounds)
    }

    fn segment_of(e: PlanError) -> (usize, String) {
        match e {
            PlanError::CollidingPath {
                segment, obstacle, ..
            } => (segment, obstacle),
            e => panic!("{e}"),
        }
    }

    #[test]
    fn validate_names_the_first_segment_that_leaves_free_space() {
        let s = space();
        let v = Vec2::new;
        // Along the boundary and round the corner: free.
        let round = [v(1.0, 4.0), v(4.0, 4.0), v(4.0, 6.0), v(9.0, 9.0)];
        assert!(validate(&s, "t", &round).is_ok());
        // Second segment through the box.
        let through = [v(1.0, 1.0), v(1.0, 5.0), v(9.0, 5.0)];
        assert_eq!(
            segment_of(validate(&s, "t", &through).unwrap_err()),
            (1, "box".into())
        );
        // Starting inside the box, or a segment wholly inside it.
        let inside = [v(5.0, 5.0), v(5.5, 5.5), v(9.0, 9.0)];
        assert_eq!(
            segment_of(validate(&s, "t", &inside).unwrap_err()),
            (0, "box".into())
        );
        // Leaving the arena.
        let out = [v(1.0, 1.0), v(11.0, 1.0)];
        assert_eq!(segment_of(validate(&s, "t", &out).unwrap_err()).0, 0);
    }
}
