//! Measuring a run against its path and its world: distance from the
//! path, progress along it, clearance of the footprint; and walking a
//! polyline by arc length (the campaign's scene generator puts obstacles
//! on the path with these).

use fuzzynav_geom::{Pose, Segment, Shape, ShapeQuery, Vec2};
use fuzzynav_world::Scenario;

/// Distance from `p` to the polyline `path`.
pub fn distance_to_path(path: &[Vec2], p: Vec2) -> f64 {
    match path {
        [] => f64::INFINITY,
        [only] => only.distance(p),
        _ => path
            .windows(2)
            .map(|w| Segment::new(w[0], w[1]).distance_to_point(p))
            .fold(f64::INFINITY, f64::min),
    }
}

/// Arc length along `path` of the path's point nearest to `p`.
pub fn arc_length_at(path: &[Vec2], p: Vec2) -> f64 {
    let mut best = (f64::INFINITY, 0.0);
    let mut s0 = 0.0;
    for w in path.windows(2) {
        let seg = Segment::new(w[0], w[1]);
        let t = seg.closest_parameter(p);
        let d = seg.at(t).distance(p);
        if d < best.0 - 1e-12 {
            best = (d, s0 + t * seg.length());
        }
        s0 += seg.length();
    }
    best.1
}

/// Clearance between the robot's footprint at `pose` and the true world
/// (known, unmapped and moving obstacles at time `t`, and the walls).
pub fn clearance(scenario: &Scenario, pose: &Pose, t: f64) -> f64 {
    let footprint = scenario.robot.footprint_at(pose);
    let verts = footprint.vertices();
    let mut best = f64::INFINITY;
    if scenario.arena.walls {
        for &v in verts {
            best = best.min(scenario.arena.distance_to_wall(v));
        }
    }
    let reach = scenario.robot.radius;
    let mut consider = |shape: &Shape| {
        // Cheap reject: the shape's box is farther than the best so far.
        let bb = shape.bounding_box();
        let c = pose.position();
        let dx = (bb.min.x - c.x).max(c.x - bb.max.x).max(0.0);
        let dy = (bb.min.y - c.y).max(c.y - bb.max.y).max(0.0);
        if dx.hypot(dy) - reach > best {
            return;
        }
        let d = match shape {
            Shape::Circle(circle) => {
                (footprint.distance_to_point(circle.center) - circle.radius).max(0.0)
            }
            other => {
                let poly = other.to_polygon(1e-3);
                let a = verts
                    .iter()
                    .map(|&v| other.distance_to_point(v))
                    .fold(f64::INFINITY, f64::min);
                let b = poly
                    .vertices()
                    .iter()
                    .map(|&v| footprint.distance_to_point(v))
                    .fold(f64::INFINITY, f64::min);
                a.min(b)
            }
        };
        best = best.min(d);
    };
    for o in scenario.static_obstacles() {
        consider(&o.shape);
    }
    for m in &scenario.moving {
        consider(&m.shape_at(t));
    }
    best
}

/// Length of a polyline, metres.
pub fn path_length(path: &[Vec2]) -> f64 {
    path.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// The point at arc length `s` along `path` (clamped to its ends).
pub fn point_at(path: &[Vec2], s: f64) -> Vec2 {
    let mut left = s.max(0.0);
    for w in path.windows(2) {
        let l = w[0].distance(w[1]);
        if left <= l && l > 0.0 {
            return w[0].lerp(w[1], left / l);
        }
        left -= l;
    }
    *path.last().expect("a path has points")
}

/// Unit direction of the path at arc length `s`.
pub fn direction_at(path: &[Vec2], s: f64) -> Vec2 {
    let mut left = s.max(0.0);
    for w in path.windows(2) {
        let l = w[0].distance(w[1]);
        if left <= l && l > 0.0 {
            return (w[1] - w[0]) / l;
        }
        left -= l;
    }
    let n = path.len();
    (path[n - 1] - path[n - 2])
        .normalized()
        .unwrap_or(Vec2::new(1.0, 0.0))
}
