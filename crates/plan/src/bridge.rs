//! From a scenario to the planners' [`PlanSpace`].
//!
//! Interim: until the configuration-space module lands, each known obstacle
//! is grown conservatively to the convex hull of its Minkowski sum with a
//! circumscribed 16-gon of the growth radius (exact for convex obstacles,
//! over-cautious for concave ones), and no merging is done.

use crate::space::PlanSpace;
use fuzzynav_geom::{Polygon, Rect, Vec2};
use fuzzynav_world::Scenario;

fn convex_hull(mut pts: Vec<Vec2>) -> Vec<Vec2> {
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut lower: Vec<Vec2> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2
            && fuzzynav_geom::orient(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0
        {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<Vec2> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2
            && fuzzynav_geom::orient(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0
        {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// Grow a polygon by `r` (conservatively, see the module docs).
pub fn grow_hull(p: &Polygon, r: f64) -> Polygon {
    if r <= 0.0 {
        return p.clone();
    }
    let n = 16;
    let rc = r / (std::f64::consts::PI / n as f64).cos();
    let mut pts = Vec::with_capacity(p.len() * n);
    for &v in p.vertices() {
        for k in 0..n {
            pts.push(
                v + Vec2::from_angle(2.0 * std::f64::consts::PI * (k as f64 + 0.5) / n as f64) * rc,
            );
        }
    }
    Polygon::new(convex_hull(pts)).unwrap_or_else(|_| p.clone())
}

/// The planning space of a scenario's known obstacles, robot radius plus
/// margin.
pub fn space_from_scenario(s: &Scenario) -> PlanSpace {
    let g = s.growth();
    let polys: Vec<Polygon> = s
        .known
        .iter()
        .map(|o| grow_hull(&o.shape.to_polygon(s.planner.chord_error.max(1e-4)), g))
        .collect();
    let labels = s
        .known
        .iter()
        .map(|o| format!("obstacle `{}`", o.id))
        .collect();
    let b = s.arena.bounds();
    let bounds = if s.arena.walls && b.width() > 2.0 * g && b.height() > 2.0 * g {
        Rect::from_corners(b.min + Vec2::new(g, g), b.max - Vec2::new(g, g))
    } else {
        b
    };
    PlanSpace::new(polys, labels, bounds)
}

/// The planning space of workspace obstacles in a walled arena, grown by `growth`.
pub fn space_from_obstacles(obstacles: &[Polygon], arena: Rect, growth: f64) -> PlanSpace {
    let polys: Vec<Polygon> = obstacles.iter().map(|o| grow_hull(o, growth)).collect();
    let labels = (0..polys.len()).map(|i| format!("obstacle #{i}")).collect();
    let g = growth.max(0.0);
    let bounds = if arena.width() > 2.0 * g && arena.height() > 2.0 * g {
        Rect::from_corners(arena.min + Vec2::new(g, g), arena.max - Vec2::new(g, g))
    } else {
        arena
    };
    PlanSpace::new(polys, labels, bounds)
}
