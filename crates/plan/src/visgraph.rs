//! A* over a visibility graph that is never built in full (Lozano-Pérez &
//! Wesley's method, ch. 3 §3.2): the graph's vertices are given, and an edge
//! is tested only when the search wants it.
//!
//! Why lazy: a full visibility graph costs O(n²) segment tests before the
//! first step, while A* with the Euclidean heuristic touches few vertices.
//! Edges are offered in a cheap-to-expensive order: the *tangent* filter
//! (reduced visibility graph: a shortest path only bends round an obstacle
//! vertex along lines that touch the obstacle there without entering it), then
//! a bound test against the best cost known, and only then the segment test.
//! Exhausting the queue is a proof that no path exists in the graph.

use crate::budget::{Budget, BudgetExceeded};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The result of a search: vertex indices from start to goal and the length.
pub type VisPath = (Vec<usize>, f64);

/// What a visibility graph offers the search.
pub trait VisibilityGraph {
    /// Vertex positions (start and goal included).
    fn positions(&self) -> &[[f64; 2]];
    /// Whether a shortest path may use the line through vertices `at` and
    /// `other` while bending at `at` (the tangent test; `true` for start and
    /// goal). Must be cheap.
    fn tangent_at(&self, at: usize, other: usize) -> bool;
    /// Whether the segment between two vertices lies in free space; `a` is
    /// always a vertex the search has reached (so itself free).
    fn visible(&mut self, a: usize, b: usize) -> bool;
    /// Index ranges of the vertices worth offering as successors of `u`
    /// (a superset of those passing [`VisibilityGraph::tangent_at`]`(u, ·)`
    /// when `reduced`, and of those `v` with `|uv| + |v goal| < reach`);
    /// by default all of them.
    fn candidates(&self, _u: usize, _reduced: bool, _reach: f64, out: &mut Vec<(usize, usize)>) {
        out.push((0, self.positions().len()));
    }
}

#[derive(Clone, Copy, PartialEq)]
struct Node {
    f: f64,
    g: f64,
    idx: usize,
}
impl Eq for Node {}
impl Ord for Node {
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f).then(self.g.total_cmp(&o.g))
    }
}
impl PartialOrd for Node {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Shortest path from vertex `start` to vertex `goal`; `Ok(None)` means the
/// whole reachable graph was searched and the goal is not in it.
/// `reduced` applies the tangent filter; `upper_bound` is the length of
/// some known path (or infinity) and prunes everything longer.
pub fn shortest_path<G: VisibilityGraph + ?Sized>(
    graph: &mut G,
    start: usize,
    goal: usize,
    reduced: bool,
    upper_bound: f64,
    budget: &Budget,
) -> Result<Option<VisPath>, BudgetExceeded> {
    let slack = 1e-9 * (1.0 + upper_bound.abs());
    let n = graph.positions().len();
    let pos = graph.positions().to_vec();
    let mut g = vec![f64::INFINITY; n];
    let mut parent = vec![usize::MAX; n];
    let mut closed = vec![false; n];
    let mut heap = BinaryHeap::new();
    let h = |i: usize| dist(pos[i], pos[goal]);
    g[start] = 0.0;
    heap.push(Node {
        f: h(start),
        g: 0.0,
        idx: start,
    });
    let mut iterations = 0usize;
    let mut ranges = Vec::new();
    while let Some(Node { g: gu, idx: u, .. }) = heap.pop() {
        if closed[u] || gu > g[u] {
            continue;
        }
        closed[u] = true;
        if u == goal {
            let mut path = vec![goal];
            let mut v = goal;
            while v != start {
                v = parent[v];
                path.push(v);
            }
            path.reverse();
            return Ok(Some((path, g[goal])));
        }
        iterations += 1;
        budget.check(iterations)?;
        let pu = pos[u];
        ranges.clear();
        graph.candidates(
            u,
            reduced,
            g[goal].min(upper_bound + slack) - gu,
            &mut ranges,
        );
        for v in ranges.iter().flat_map(|&(a, b)| a..b) {
            if closed[v] {
                continue;
            }
            // Most selective first: leaving u along a tangent.
            if reduced && !graph.tangent_at(u, v) {
                continue;
            }
            let step = dist(pu, pos[v]);
            let gv = gu + step;
            // Bound: no better than what v has, or than the goal already has.
            if gv >= g[v] || gv + h(v) >= g[goal] || gv + h(v) > upper_bound + slack {
                continue;
            }
            if reduced && !graph.tangent_at(v, u) {
                continue;
            }
            if !graph.visible(u, v) {
                continue;
            }
            g[v] = gv;
            parent[v] = u;
            heap.push(Node {
                f: gv + h(v),
                g: gv,
                idx: v,
            });
        }
    }
    Ok(None)
}
