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
#[derive(Clone, Debug, Default)]
pub struct VisibilityPlanner {
    /// Search only the tangent (reduced) graph.
    pub full_graph: bool,
    /// Budgets and post-processing.
    pub options: PlanOptions,
}

struct Graph<'s> {
    space: &'s PlanSpace,
    positions: Vec<[f64; 2]>,
    /// For obstacle vertices: (previous, vertex, next) of the polygon.
    corner: Vec<Option<(Vec2, Vec2, Vec2)>>,
}

impl VisibilityGraph for Graph<'_> {
    fn positions(&self) -> &[[f64; 2]] {
        &self.positions
    }

    fn tangent_at(&self, at: usize, other: usize) -> bool {
        match self.corner[at] {
            None => true,
            Some((prev, v, next)) => {
                let o = Vec2::from(self.positions[other]);
                orient(v, o, prev) * orient(v, o, next) >= 0.0
            }
        }
    }

    fn visible(&mut self, a: usize, b: usize) -> bool {
        self.space
            .is_segment_free(self.positions[a].into(), self.positions[b].into())
    }
}

impl VisibilityPlanner {
    fn graph<'s>(space: &'s PlanSpace, start: Vec2, goal: Vec2) -> Graph<'s> {
        let mut positions = vec![[start.x, start.y], [goal.x, goal.y]];
        let mut corner = vec![None, None];
        for poly in space.obstacles() {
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
                if space.is_point_free(at) {
                    positions.push([at.x, at.y]);
                    corner.push(Some((p, c, q)));
                }
            }
        }
        Graph {
            space,
            positions,
            corner,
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
        match shortest_path(&mut g, 0, 1, !self.full_graph, budget) {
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
