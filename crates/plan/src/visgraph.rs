//! A* over a visibility graph that is never built in full (Lozano-Pérez &
//! Wesley's method, ch. 3 §3.2): the graph's vertices are given, and an edge
//! is tested only when the search wants it.
//!
//! Why lazy: a full visibility graph costs O(n²) segment tests before the
//! first step, while A* with the Euclidean heuristic touches few vertices.
//! Edges are offered in a cheap-to-expensive order: the graph's own
//! candidate ranges (whole groups of vertices ruled out at once), the
//! *tangent* filter (reduced visibility graph: a shortest path only bends
//! round an obstacle vertex along lines that touch the obstacle there
//! without entering it; graphs may add the *taut* test), a bound test, and
//! the segment test last — only when the edge is popped from the queue, so
//! edges that never could settle a vertex are never tested (graphs with
//! very cheap segment tests may ask for them when found instead).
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
    /// Whether a shortest path that came to `at` from `from` (`None` at the
    /// start) may go on to `to`. By default the tangent test; a graph may
    /// also demand that the path stays *taut* — bends round the obstacle at
    /// `at`, not away from it. One parent per vertex is enough for that:
    /// were the bend at `at` not taut for another, equally short parent,
    /// cutting that corner would give a path shorter than the optimum.
    fn leaves(&self, from: Option<usize>, at: usize, to: usize) -> bool {
        let _ = from;
        self.tangent_at(at, to)
    }
    /// Whether edges are tested when popped (lazy, the default) rather
    /// than when found. Lazy tests fewer edges but queues more; eager pays
    /// where segment tests are cheaper than queue traffic (exact integer
    /// walks on a grid).
    fn lazy(&self) -> bool {
        true
    }
    /// Whether the segment between two vertices lies in free space; `a` is
    /// always a vertex the search has reached (so itself free).
    fn visible(&self, a: usize, b: usize) -> bool;
    /// Index ranges of the vertices worth offering as successors of `u`
    /// reached from `from` (a superset of those passing
    /// [`VisibilityGraph::leaves`]`(from, u, ·)` when `reduced`, and of
    /// those `v` with `|uv| + |v goal| < reach`); by default all of them.
    fn candidates(
        &self,
        _u: usize,
        _from: Option<usize>,
        _reduced: bool,
        _reach: f64,
        out: &mut Vec<(usize, usize)>,
    ) {
        out.push((0, self.positions().len()));
    }
}

/// A queued edge: reach `to` from the closed vertex `from` with cost `g`.
#[derive(Clone, Copy, PartialEq)]
struct Entry {
    f: f64,
    g: f64,
    from: usize,
    to: usize,
}
impl Eq for Entry {}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f).then(self.g.total_cmp(&o.g))
    }
}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

#[inline]
fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Shortest path from vertex `start` to vertex `goal`; `Ok(None)` means the
/// whole reachable graph was searched and the goal is not in it.
/// `reduced` applies the tangent filter; `upper_bound` is the length of
/// some known path (or infinity) and prunes everything longer.
///
/// The queue holds *edges*, not vertices (lazy A*, as in LazySP / lazy
/// weighted A*): an edge is tested for collision only when it is popped,
/// i.e. when it would close its end vertex with the least `g + h` left.
/// With a consistent heuristic the first free edge popped into a vertex
/// gives its shortest distance, so the result is exact, while edges that
/// are never popped (longer than the optimum, or into vertices reached
/// some other way first) are never tested.
pub fn shortest_path<G: VisibilityGraph + ?Sized>(
    graph: &G,
    start: usize,
    goal: usize,
    reduced: bool,
    upper_bound: f64,
    budget: &Budget,
) -> Result<Option<VisPath>, BudgetExceeded> {
    let slack = 1e-9 * (1.0 + upper_bound.abs());
    let limit = upper_bound + slack;
    let n = graph.positions().len();
    let pos = graph.positions();
    let lazy = graph.lazy();
    let mut g = vec![f64::INFINITY; n];
    // Eager search: the best verified distance pushed per vertex.
    let mut best = if lazy {
        Vec::new()
    } else {
        vec![f64::INFINITY; n]
    };
    let mut parent = vec![usize::MAX; n];
    let mut closed = vec![false; n];
    let mut heap = BinaryHeap::new();
    let pg = pos[goal];
    let h = |p: [f64; 2]| dist(p, pg);
    heap.push(Entry {
        f: h(pos[start]),
        g: 0.0,
        from: usize::MAX,
        to: start,
    });
    let mut iterations = 0usize;
    let mut ranges = Vec::new();
    while let Some(Entry {
        g: gu, from, to: u, ..
    }) = heap.pop()
    {
        if closed[u] {
            continue;
        }
        // The one collision test an edge ever gets, and only if it would
        // settle its end vertex now (eager: tested when pushed).
        if lazy {
            if from != usize::MAX && !graph.visible(from, u) {
                continue;
            }
        } else if gu > best[u] {
            continue;
        }
        closed[u] = true;
        g[u] = gu;
        parent[u] = from;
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
        let (gu, pu) = (g[u], pos[u]);
        let came = (from != usize::MAX).then_some(from);
        ranges.clear();
        graph.candidates(u, came, reduced, limit - gu, &mut ranges);
        for &(a, b) in &ranges {
            for v in a..b {
                if closed[v] {
                    continue;
                }
                // Arriving at v along a tangent, then leaving u as a
                // shortest path may.
                if reduced && !(graph.tangent_at(v, u) && graph.leaves(came, u, v)) {
                    continue;
                }
                let pv = pos[v];
                let gv = gu + dist(pu, pv);
                let f = gv + h(pv);
                if f > limit {
                    continue;
                }
                if !lazy {
                    if gv >= best[v] || f >= best[goal] || !graph.visible(u, v) {
                        continue;
                    }
                    best[v] = gv;
                }
                heap.push(Entry {
                    f,
                    g: gv,
                    from: u,
                    to: v,
                });
            }
        }
    }
    Ok(None)
}
