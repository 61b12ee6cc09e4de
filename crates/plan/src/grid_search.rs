//! Grid A* (8-connected, octile heuristic, diagonal cost √2, no corner
//! cutting) and Theta* (any-angle A* with line-of-sight parents) on an
//! [`OccupancyGrid`].
//!
//! One [`GridSearch`] is built per grid and reused for many queries: it pads
//! the grid with a blocked border (no bounds checks in the inner loop) and
//! keeps its per-cell arrays between searches, invalidated by a generation
//! stamp instead of being cleared, so a query costs only the cells it touches.

use crate::budget::{Budget, BudgetExceeded};
use crate::grid::{Cell, OccupancyGrid};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

const SQRT2: f64 = std::f64::consts::SQRT_2;

/// A path found on a grid.
#[derive(Clone, Debug, PartialEq)]
pub struct GridPath {
    /// Cells from start to goal (for Theta*, only the turning cells).
    pub cells: Vec<Cell>,
    /// Length in cell units (Euclidean between consecutive cells).
    pub length: f64,
    /// Number of cells expanded by the search.
    pub expanded: usize,
}

/// Octile distance: the 8-connected shortest length on an empty grid.
#[inline]
pub fn octile(a: Cell, b: Cell) -> f64 {
    let dx = (a.0 as f64 - b.0 as f64).abs();
    let dy = (a.1 as f64 - b.1 as f64).abs();
    let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
    hi - lo + SQRT2 * lo
}

#[derive(Clone, Copy, PartialEq)]
struct Node {
    f: f64,
    g: f64,
    idx: u32,
}
impl Eq for Node {}
impl Ord for Node {
    fn cmp(&self, o: &Self) -> Ordering {
        // Max-heap: smallest f first; among equal f, the deepest (largest g).
        o.f.total_cmp(&self.f).then(self.g.total_cmp(&o.g))
    }
}
impl PartialOrd for Node {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// Reusable A* / Theta* searcher for one grid.
pub struct GridSearch<'a> {
    grid: &'a OccupancyGrid,
    /// Padded width (grid width + 2).
    pw: usize,
    free: Vec<bool>,
    g: Vec<f64>,
    parent: Vec<u32>,
    seen: Vec<u32>,
    closed: Vec<u32>,
    generation: u32,
    heap: BinaryHeap<Node>,
}

impl<'a> GridSearch<'a> {
    /// Prepare searches on `grid`.
    pub fn new(grid: &'a OccupancyGrid) -> Self {
        let pw = grid.width() as usize + 2;
        let ph = grid.height() as usize + 2;
        let mut free = vec![false; pw * ph];
        for y in 0..grid.height() {
            for x in 0..grid.width() {
                free[(y as usize + 1) * pw + x as usize + 1] = grid.is_free((x, y));
            }
        }
        let n = pw * ph;
        GridSearch {
            grid,
            pw,
            free,
            g: vec![0.0; n],
            parent: vec![0; n],
            seen: vec![0; n],
            closed: vec![0; n],
            generation: 0,
            heap: BinaryHeap::new(),
        }
    }

    #[inline]
    fn pidx(&self, (x, y): Cell) -> usize {
        (y as usize + 1) * self.pw + x as usize + 1
    }

    #[inline]
    fn cell(&self, i: usize) -> Cell {
        ((i % self.pw - 1) as u32, (i / self.pw - 1) as u32)
    }

    fn begin(&mut self) -> u32 {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.seen.iter_mut().for_each(|s| *s = 0);
            self.closed.iter_mut().for_each(|s| *s = 0);
            self.generation = 1;
        }
        self.heap.clear();
        self.generation
    }

    fn in_grid(&self, c: Cell) -> bool {
        c.0 < self.grid.width() && c.1 < self.grid.height()
    }

    /// Shortest 8-connected path (diagonal √2, no corner cutting), or `None`
    /// if the goal cannot be reached or either end is blocked or off the grid.
    pub fn astar(&mut self, start: Cell, goal: Cell) -> Option<GridPath> {
        self.search(start, goal, false, None).unwrap_or(None)
    }

    /// Theta*: A* whose nodes may take any visible ancestor as parent, giving
    /// shorter any-angle paths (not always the shortest). Line of sight
    /// follows [`OccupancyGrid::segment_clear_half`] between cell centres.
    pub fn theta_star(&mut self, start: Cell, goal: Cell) -> Option<GridPath> {
        self.search(start, goal, true, None).unwrap_or(None)
    }

    /// A* (or Theta* with `any_angle`) counting expansions against `budget`.
    pub fn search_within(
        &mut self,
        start: Cell,
        goal: Cell,
        any_angle: bool,
        budget: &Budget,
    ) -> Result<Option<GridPath>, BudgetExceeded> {
        self.search(start, goal, any_angle, Some(budget))
    }

    fn search(
        &mut self,
        start: Cell,
        goal: Cell,
        any_angle: bool,
        budget: Option<&Budget>,
    ) -> Result<Option<GridPath>, BudgetExceeded> {
        if !self.in_grid(start) || !self.in_grid(goal) {
            return Ok(None);
        }
        let (s, t) = (self.pidx(start), self.pidx(goal));
        if !self.free[s] || !self.free[t] {
            return Ok(None);
        }
        let gen = self.begin();
        let pw = self.pw as isize;
        // Orthogonal moves first (indices 0..4), then diagonals with the two
        // orthogonal moves they need free.
        let ortho = [1isize, -1, pw, -pw];
        let diag = [
            (1 + pw, 0, 2),
            (1 - pw, 0, 3),
            (-1 + pw, 1, 2),
            (-1 - pw, 1, 3),
        ];
        let heuristic = |i: usize, me: &Self| {
            if any_angle {
                let (a, b) = (me.cell(i), goal);
                ((a.0 as f64 - b.0 as f64).powi(2) + (a.1 as f64 - b.1 as f64).powi(2)).sqrt()
            } else {
                octile(me.cell(i), goal)
            }
        };
        self.g[s] = 0.0;
        self.parent[s] = s as u32;
        self.seen[s] = gen;
        let h0 = heuristic(s, self);
        self.heap.push(Node {
            f: h0,
            g: 0.0,
            idx: s as u32,
        });
        let mut expanded = 0usize;
        while let Some(Node { g, idx, .. }) = self.heap.pop() {
            let u = idx as usize;
            if self.closed[u] == gen || g > self.g[u] {
                continue;
            }
            self.closed[u] = gen;
            expanded += 1;
            if u == t {
                return Ok(Some(self.reconstruct(s, t, expanded)));
            }
            if let Some(b) = budget {
                b.check(expanded)?;
            }
            let relax = |me: &mut Self, v: usize, step: f64| {
                if me.closed[v] == gen {
                    return;
                }
                let (mut p, mut gv) = (u, g + step);
                if any_angle {
                    let pu = me.parent[u] as usize;
                    if pu != u && me.line_of_sight(pu, v) {
                        let gp = me.g[pu] + me.dist(pu, v);
                        if gp < gv {
                            p = pu;
                            gv = gp;
                        }
                    }
                }
                if me.seen[v] != gen || gv < me.g[v] {
                    me.seen[v] = gen;
                    me.g[v] = gv;
                    me.parent[v] = p as u32;
                    let f = gv + heuristic(v, me);
                    me.heap.push(Node {
                        f,
                        g: gv,
                        idx: v as u32,
                    });
                }
            };
            let mut open = [false; 4];
            for (k, d) in ortho.iter().enumerate() {
                let v = (u as isize + d) as usize;
                if self.free[v] {
                    open[k] = true;
                    relax(self, v, 1.0);
                }
            }
            for &(d, a, b) in &diag {
                if open[a] && open[b] {
                    let v = (u as isize + d) as usize;
                    if self.free[v] {
                        relax(self, v, SQRT2);
                    }
                }
            }
        }
        Ok(None)
    }

    fn dist(&self, a: usize, b: usize) -> f64 {
        let (ca, cb) = (self.cell(a), self.cell(b));
        ((ca.0 as f64 - cb.0 as f64).powi(2) + (ca.1 as f64 - cb.1 as f64).powi(2)).sqrt()
    }

    fn line_of_sight(&self, a: usize, b: usize) -> bool {
        let (ca, cb) = (self.cell(a), self.cell(b));
        let h = |c: Cell| (2 * c.0 as i64 + 1, 2 * c.1 as i64 + 1);
        self.grid.segment_clear_half(h(ca), h(cb))
    }

    fn reconstruct(&self, s: usize, t: usize, expanded: usize) -> GridPath {
        let mut idx = vec![t];
        let mut v = t;
        while v != s {
            v = self.parent[v] as usize;
            idx.push(v);
        }
        idx.reverse();
        let cells: Vec<Cell> = idx.iter().map(|&i| self.cell(i)).collect();
        let length = idx.windows(2).map(|w| self.dist(w[0], w[1])).sum();
        GridPath {
            cells,
            length,
            expanded,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::movingai::parse_map;

    fn map(rows: &[&str]) -> OccupancyGrid {
        let text = format!(
            "type octile\nheight {}\nwidth {}\nmap\n{}\n",
            rows.len(),
            rows[0].len(),
            rows.join("\n")
        );
        parse_map(&text, "test").unwrap()
    }

    #[test]
    fn no_corner_cutting() {
        // Going from (0,0) to (1,1) diagonally would cut the corner of (1,0).
        let g = map(&[".@", ".."]);
        let mut s = GridSearch::new(&g);
        let p = s.astar((0, 0), (1, 1)).unwrap();
        assert_eq!(p.length, 2.0);
        assert_eq!(p.cells, vec![(0, 0), (0, 1), (1, 1)]);
    }

    #[test]
    fn octile_length_on_open_grid_and_unreachable_goal() {
        let g = map(&["....", "....", "...."]);
        let mut s = GridSearch::new(&g);
        let p = s.astar((0, 0), (3, 2)).unwrap();
        assert!((p.length - (1.0 + 2.0 * SQRT2)).abs() < 1e-12);
        let walled = map(&[".@.", ".@.", ".@."]);
        let mut s = GridSearch::new(&walled);
        assert!(s.astar((0, 0), (2, 2)).is_none());
        assert!(s.astar((0, 0), (1, 1)).is_none(), "blocked goal");
        assert!(s.astar((0, 0), (7, 1)).is_none(), "off-grid goal");
        // Reuse after a failed search still finds paths.
        assert_eq!(s.astar((0, 0), (0, 2)).unwrap().length, 2.0);
    }

    #[test]
    fn theta_star_goes_straight_where_a_star_zigzags() {
        let g = map(&[".....", ".....", "....."]);
        let mut s = GridSearch::new(&g);
        let p = s.theta_star((0, 0), (4, 1)).unwrap();
        assert_eq!(p.cells, vec![(0, 0), (4, 1)]);
        assert!((p.length - 17f64.sqrt()).abs() < 1e-12);
        let a = s.astar((0, 0), (4, 1)).unwrap();
        assert!(a.length > p.length);
    }
}
