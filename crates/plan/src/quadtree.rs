//! Quadtree planner (thesis ch. 3 §3.6): the arena is split recursively
//! into quadrants until each is wholly free, wholly inside an obstacle, or
//! as small as the resolution allows (then counted blocked); A* runs over
//! the free leaves, moving between neighbours through the midpoint of the
//! edge they share, so every move stays inside two convex free cells.
//!
//! Big free cells make the graph small in open space, fine cells follow the
//! obstacles: the representation adapts where a uniform grid cannot.

use crate::budget::Budget;
use crate::error::PlanError;
use crate::planner::{PlanOptions, Planner};
use crate::space::PlanSpace;
use fuzzynav_geom::{PointLocation, Rect, Segment, Vec2};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Quadtree decomposition + A*.
#[derive(Clone, Debug)]
pub struct QuadtreePlanner {
    /// Smallest cell side, metres.
    pub min_cell: f64,
    /// Budgets and post-processing.
    pub options: PlanOptions,
}

impl Default for QuadtreePlanner {
    fn default() -> Self {
        QuadtreePlanner {
            min_cell: 0.05,
            options: PlanOptions::default(),
        }
    }
}

#[derive(PartialEq)]
enum Occupancy {
    Free,
    Full,
    Mixed,
}

fn classify(space: &PlanSpace, r: &Rect) -> Occupancy {
    let c = r.center();
    let inner = r.expanded(-1e-12 * (1.0 + r.width()));
    let corners = r.corners();
    let mut touched = false;
    for poly in space.obstacles() {
        if !poly.bounding_box().intersects(r) {
            continue;
        }
        let edge_inside = poly.vertices().iter().any(|v| {
            v.x > inner.min.x && v.x < inner.max.x && v.y > inner.min.y && v.y < inner.max.y
        }) || poly
            .edges()
            .any(|e| rect_edges(&inner).iter().any(|s| s.intersects(&e)));
        if edge_inside {
            return Occupancy::Mixed;
        }
        if poly.locate(c) == PointLocation::Inside {
            // No boundary inside the cell and the centre inside: all inside.
            if corners.iter().all(|&k| poly.contains(k)) {
                return Occupancy::Full;
            }
            touched = true;
        }
    }
    if touched {
        Occupancy::Mixed
    } else {
        Occupancy::Free
    }
}

fn rect_edges(r: &Rect) -> [Segment; 4] {
    let [a, b, c, d] = r.corners();
    [
        Segment::new(a, b),
        Segment::new(b, c),
        Segment::new(c, d),
        Segment::new(d, a),
    ]
}

#[derive(PartialEq)]
struct Node(f64, usize);
impl Eq for Node {}
impl Ord for Node {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0)
    }
}
impl PartialOrd for Node {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// The free leaves of a quadtree decomposition of `space`.
pub fn free_leaves(
    space: &PlanSpace,
    min_cell: f64,
    budget: &Budget,
) -> Result<Vec<Rect>, PlanError> {
    let mut out = Vec::new();
    let mut todo = vec![space.bounds()];
    let mut it = 0;
    while let Some(r) = todo.pop() {
        it += 1;
        budget.check(it).map_err(|source| PlanError::Budget {
            planner: "quadtree",
            source,
        })?;
        match classify(space, &r) {
            Occupancy::Free => out.push(r),
            Occupancy::Full => {}
            Occupancy::Mixed => {
                if r.width().max(r.height()) > min_cell {
                    let c = r.center();
                    for (lo, hi) in [
                        (r.min, c),
                        (Vec2::new(c.x, r.min.y), Vec2::new(r.max.x, c.y)),
                        (Vec2::new(r.min.x, c.y), Vec2::new(c.x, r.max.y)),
                        (c, r.max),
                    ] {
                        todo.push(Rect::from_corners(lo, hi));
                    }
                }
            }
        }
    }
    Ok(out)
}

/// The shared edge of two cells, if they share a piece of positive length.
fn portal(a: &Rect, b: &Rect) -> Option<Vec2> {
    let tol = 1e-9 * (1.0 + a.width().max(b.width()));
    let ox = (a.min.x.max(b.min.x), a.max.x.min(b.max.x));
    let oy = (a.min.y.max(b.min.y), a.max.y.min(b.max.y));
    if (ox.1 - ox.0).abs() <= tol && oy.1 - oy.0 > tol {
        Some(Vec2::new(ox.0, 0.5 * (oy.0 + oy.1)))
    } else if (oy.1 - oy.0).abs() <= tol && ox.1 - ox.0 > tol {
        Some(Vec2::new(0.5 * (ox.0 + ox.1), oy.0))
    } else {
        None
    }
}

impl Planner for QuadtreePlanner {
    fn name(&self) -> &'static str {
        "quadtree"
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
        if self.min_cell.is_nan() || self.min_cell <= 0.0 {
            return Err(PlanError::BadParameter(
                "quadtree min_cell must be > 0".into(),
            ));
        }
        if space.is_segment_free(start, goal) {
            return Ok(vec![start, goal]);
        }
        let leaves = free_leaves(space, self.min_cell, budget)?;
        let n = leaves.len();
        // Neighbours by a sweep over sorted x extents (cells touch only if
        // their x ranges meet).
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| leaves[a].min.x.total_cmp(&leaves[b].min.x));
        let mut adj: Vec<Vec<(usize, Vec2)>> = vec![Vec::new(); n];
        for (k, &i) in order.iter().enumerate() {
            for &j in &order[k + 1..] {
                if leaves[j].min.x > leaves[i].max.x + 1e-9 {
                    break;
                }
                if let Some(p) = portal(&leaves[i], &leaves[j]) {
                    adj[i].push((j, p));
                    adj[j].push((i, p));
                }
            }
        }
        // The free leaf holding p, else the nearest free leaf p can see
        // (p may sit in a blocked minimum-size cell next to an obstacle).
        let cell_of = |p: Vec2| -> Option<(usize, bool)> {
            if let Some(i) = (0..n).find(|&i| leaves[i].contains(p)) {
                return Some((i, true));
            }
            let mut near: Vec<usize> = (0..n).collect();
            near.sort_by(|&a, &b| {
                leaves[a]
                    .distance_to_point(p)
                    .total_cmp(&leaves[b].distance_to_point(p))
            });
            near.into_iter()
                .take(16)
                .find(|&i| space.is_segment_free(p, leaves[i].center()))
                .map(|i| (i, false))
        };
        let not_in_cell = |what: &str| PlanError::NoPath {
            planner: "quadtree",
            proof: format!(
                "the {what} sees no free cell at min_cell {} m",
                self.min_cell
            ),
        };
        let (s, s_in) = cell_of(start).ok_or_else(|| not_in_cell("start"))?;
        let (t, t_in) = cell_of(goal).ok_or_else(|| not_in_cell("goal"))?;
        // A* over cells; a cell's position is where the path enters it.
        let mut g = vec![f64::INFINITY; n];
        let mut at = vec![Vec2::ZERO; n];
        let mut parent = vec![usize::MAX; n];
        let mut heap = BinaryHeap::new();
        g[s] = 0.0;
        at[s] = if s_in { start } else { leaves[s].center() };
        heap.push(Node(start.distance(goal), s));
        let mut it = 0;
        while let Some(Node(_, u)) = heap.pop() {
            if u == t {
                let mut pts = vec![goal];
                if !t_in {
                    pts.push(leaves[t].center());
                }
                pts.push(at[t]);
                let mut v = t;
                while v != s {
                    v = parent[v];
                    pts.push(at[v]);
                }
                pts.push(start);
                pts.reverse();
                return Ok(pts);
            }
            it += 1;
            budget.check(it).map_err(|source| PlanError::Budget {
                planner: "quadtree",
                source,
            })?;
            for &(v, p) in &adj[u] {
                let gv = g[u] + at[u].distance(p);
                if gv < g[v] {
                    g[v] = gv;
                    at[v] = p;
                    parent[v] = u;
                    heap.push(Node(gv + p.distance(goal), v));
                }
            }
        }
        Err(PlanError::NoPath {
            planner: "quadtree",
            proof: format!(
                "searched every free cell reachable from the start ({n} free leaves, min_cell {} m)",
                self.min_cell
            ),
        })
    }
}
