//! Visibility-graph planner (Lozano-Pérez & Wesley; thesis ch. 3 §3.2): the
//! shortest path in the configuration space bends only at convex vertices of
//! the grown obstacles, so A* over those vertices finds it.
//!
//! Vertices are moved outward by a hair ([`VERTEX_OFFSET`]) so that the path
//! runs just outside the grown obstacles rather than along their boundary:
//! any collision checker, however it treats touching, accepts it, and the
//! length differs from the true optimum by less than a micrometre per bend.
//! The reduced graph keeps only edges tangent at both ends (the default,
//! and much faster); `reduced = false` searches the full graph.

use crate::budget::Budget;
use crate::error::PlanError;
use crate::planner::{PlanOptions, Planner};
use crate::space::PlanSpace;
use crate::visgraph::{shortest_path, VisibilityGraph};
use fuzzynav_geom::{orient, Vec2};
/// Outward offset of graph vertices from the grown obstacles, metres.
pub const VERTEX_OFFSET: f64 = 1e-7;

/// Visibility graph + A*.
#[derive(Clone, Debug)]
pub struct VisibilityPlanner {
    /// Test every edge instead of only the tangent (reduced) graph's.
    pub full_graph: bool,
    /// Budgets and post-processing (no shortcutting by default: the path is
    /// already the shortest).
    pub options: PlanOptions,
}

impl Default for VisibilityPlanner {
    fn default() -> Self {
        VisibilityPlanner {
            full_graph: false,
            options: PlanOptions {
                shortcut: false,
                ..PlanOptions::default()
            },
        }
    }
}

struct Graph<'s> {
    space: &'s PlanSpace,
    positions: Vec<[f64; 2]>,
    /// For obstacle vertices: the vertex and the vectors to its polygon
    /// neighbours (previous, next); NaN for start and goal.
    corner: Vec<[f64; 6]>,
    /// Per obstacle: its vertex index range and bounding circle.
    groups: Vec<Group>,
}

struct Group {
    range: (usize, usize),
    center: Vec2,
    radius: f64,
}

/// Distance from `c` to the cone of rays from the origin turning CCW from
/// unit direction `a` to unit direction `b` (less than a half turn).
fn cone_distance(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    if a.cross(c) >= 0.0 && c.cross(b) >= 0.0 {
        return 0.0;
    }
    let ray = |d: Vec2| {
        if c.dot(d) <= 0.0 {
            c.length()
        } else {
            d.cross(c).abs()
        }
    };
    ray(a).min(ray(b))
}

impl VisibilityGraph for Graph<'_> {
    fn positions(&self) -> &[[f64; 2]] {
        &self.positions
    }

    #[inline]
    fn tangent_at(&self, at: usize, other: usize) -> bool {
        let [vx, vy, e1x, e1y, e2x, e2y] = self.corner[at];
        if vx.is_nan() {
            return true;
        }
        // A pruning filter, so plain floats with a little slack in favour
        // of keeping the edge (a wrong "keep" costs one segment test; only
        // a wrong "drop" could lengthen a path).
        let o = self.positions[other];
        let (dx, dy) = (o[0] - vx, o[1] - vy);
        let a = dx * e1y - dy * e1x;
        let b = dx * e2y - dy * e2x;
        let scale2 = (dx * dx + dy * dy) * (e1x * e1x + e1y * e1y).max(e2x * e2x + e2y * e2y);
        a * b >= -1e-12 * scale2
    }

    fn candidates(&self, u: usize, reduced: bool, _reach: f64, out: &mut Vec<(usize, usize)>) {
        let [vx, vy, e1x, e1y, e2x, e2y] = self.corner[u];
        out.push((0, 2));
        if !reduced || vx.is_nan() {
            out.push((2, self.positions.len()));
            return;
        }
        // Lines tangent at u have directions from -e1 turning CCW to e2,
        // or the opposite: a double cone. Offer only obstacles whose
        // bounding circle comes within reach of it.
        let (Some(ca), Some(cb)) = (
            Vec2::new(-e1x, -e1y).normalized(),
            Vec2::new(e2x, e2y).normalized(),
        ) else {
            out.push((2, self.positions.len()));
            return;
        };
        let v = Vec2::new(vx, vy);
        for g in &self.groups {
            let c = g.center - v;
            let r = g.radius * (1.0 + 1e-9) + 1e-9;
            if cone_distance(ca, cb, c) <= r || cone_distance(ca, cb, -c) <= r {
                out.push(g.range);
            }
        }
    }

    fn visible(&mut self, a: usize, b: usize) -> bool {
        // The search only asks from vertices it has reached along free
        // segments (or the checked start), so `a` is free.
        self.space
            .is_segment_free_from_free(self.positions[a].into(), self.positions[b].into())
    }
}

impl VisibilityPlanner {
    fn graph<'s>(space: &'s PlanSpace, start: Vec2, goal: Vec2) -> Graph<'s> {
        let mut positions = vec![[start.x, start.y], [goal.x, goal.y]];
        let mut corner = vec![[f64::NAN; 6]; 2];
        let mut groups = Vec::with_capacity(space.obstacles().len());
        for poly in space.obstacles() {
            let first = positions.len();
            let v = poly.vertices();
            let n = v.len();
            for i in 0..n {
                let (p, c, q) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
                // Convex vertex of a CCW polygon: a left turn.
                if orient(p, c, q) <= 0.0 {
                    continue;
                }
                let n1 = (c - p).perp().normalized();
                let n2 = (q - c).perp().normalized();
                let (Some(n1), Some(n2)) = (n1, n2) else {
                    continue;
                };
                // perp() of a CCW edge points inward (left); go the other way.
                let Some(out) = (n1 + n2).normalized() else {
                    continue;
                };
                let at = c - out * VERTEX_OFFSET;
                // A vertex inside another obstacle is harmless (no segment
                // from it is free), so only the cheap bounds test here.
                if space.in_bounds(at) {
                    positions.push([at.x, at.y]);
                    corner.push([c.x, c.y, p.x - c.x, p.y - c.y, q.x - c.x, q.y - c.y]);
                }
            }
            let bb = poly.bounding_box();
            groups.push(Group {
                range: (first, positions.len()),
                center: bb.center(),
                radius: 0.5 * (bb.width().hypot(bb.height())) + 2.0 * VERTEX_OFFSET,
            });
        }
        Graph {
            space,
            positions,
            corner,
            groups,
        }
    }
}

impl Planner for VisibilityPlanner {
    fn name(&self) -> &'static str {
        "visibility"
    }

    fn options(&self) -> &PlanOptions {
        &self.options
    }

    fn search(
        &self,
        space: &PlanSpace,
        start: Vec2,
        goal: Vec2,
        budget: &Budget,
    ) -> Result<Vec<Vec2>, PlanError> {
        let mut g = Self::graph(space, start, goal);
        let n = g.positions.len();
        match shortest_path(&mut g, 0, 1, !self.full_graph, f64::INFINITY, budget) {
            Ok(Some((idx, _))) => Ok(idx.iter().map(|&i| Vec2::from(g.positions[i])).collect()),
            Ok(None) => Err(PlanError::NoPath {
                planner: self.name(),
                proof: format!(
                    "A* exhausted every vertex reachable in the {} visibility graph ({} vertices)",
                    if self.full_graph { "full" } else { "tangent" },
                    n
                ),
            }),
            Err(source) => Err(PlanError::Budget {
                planner: self.name(),
                source,
            }),
        }
    }
}
