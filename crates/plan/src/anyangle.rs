//! Exact any-angle shortest paths over a grid's blocked cells: the
//! visibility planner with robot radius 0, as the any-angle benchmark defines
//! blocking (see [`OccupancyGrid::segment_clear_half`]).
//!
//! A shortest Euclidean path among the blocked cells bends only at convex
//! corners of the blocked region: grid corners with exactly one blocked cell
//! around them, or two blocked cells meeting diagonally. Those corners are
//! the visibility graph's vertices; the search is [`crate::visgraph`]'s A*
//! over a graph never built in full, with the tangent filter, and every
//! segment test is exact integer arithmetic, so lengths agree with the
//! reference to rounding. Edges are tested when found rather than when
//! popped: these integer walks cost less than queueing every candidate.
//! To scale to large maps the search is pruned by an upper bound — the
//! length of the 8-connected grid A* path through cell centres, itself a
//! valid any-angle path — and corners are grouped in 16 × 16-cell blocks so
//! whole blocks outside the bounding ellipse are skipped.
//! Points are given in half-cell units (corners even, cell centres odd) so a
//! Moving AI problem's cell centres and the benchmark's corners both fit.

use crate::budget::{Budget, BudgetExceeded};
use crate::grid::OccupancyGrid;
use crate::grid_search::GridSearch;
use crate::visgraph::{shortest_path, VisibilityGraph};

/// The any-angle map: a grid and its convex corners.
pub struct AnyAngleMap<'g> {
    grid: &'g OccupancyGrid,
    corners: Vec<(i64, i64)>,
    masks: Vec<u8>,
    /// Corners are stored block by block; per block its index range (into
    /// the query's vertex list, i.e. offset by 2) and its square.
    blocks: Vec<((usize, usize), [f64; 4])>,
    search: GridSearch<'g>,
}

/// A convex corner while sorting: block, position, quadrant mask.
type Found = ((i64, i64), (i64, i64), u8);

/// Side of the square blocks corners are grouped in, cells.
const BLOCK: i64 = 16;

/// An any-angle path, in grid units.
#[derive(Clone, Debug, PartialEq)]
pub struct AnyAnglePath {
    /// Way-points from start to goal.
    pub points: Vec<[f64; 2]>,
    /// Euclidean length.
    pub length: f64,
}

// Quadrant bits: which of the four cells around a corner are blocked, with
// their direction from the corner.
const QUADS: [(i64, i64, i64, i64); 4] = [
    (0, 0, 1, 1),
    (-1, 0, -1, 1),
    (-1, -1, -1, -1),
    (0, -1, 1, -1),
];

impl<'g> AnyAngleMap<'g> {
    /// Find the convex corners of `grid`'s blocked region.
    pub fn new(grid: &'g OccupancyGrid) -> Self {
        // (block row and column, corner in half-cell units, quadrant mask)
        let mut found: Vec<Found> = Vec::new();
        for y in 0..=grid.height() as i64 {
            for x in 0..=grid.width() as i64 {
                let mut mask = 0u8;
                for (k, (ox, oy, _, _)) in QUADS.iter().enumerate() {
                    if grid.is_blocked(x + ox, y + oy) {
                        mask |= 1 << k;
                    }
                }
                // One blocked cell, or two diagonal ones (0b0101, 0b1010).
                if mask.count_ones() == 1 || mask == 0b0101 || mask == 0b1010 {
                    found.push(((y / BLOCK, x / BLOCK), (2 * x, 2 * y), mask));
                }
            }
        }
        found.sort_by_key(|f| f.0);
        let mut blocks = Vec::new();
        let mut i = 0;
        while i < found.len() {
            let key = found[i].0;
            let j = i + found[i..].iter().take_while(|f| f.0 == key).count();
            let (by, bx) = key;
            let r = [
                (bx * BLOCK) as f64,
                (by * BLOCK) as f64,
                ((bx + 1) * BLOCK) as f64,
                ((by + 1) * BLOCK) as f64,
            ];
            blocks.push(((i + 2, j + 2), r));
            i = j;
        }
        AnyAngleMap {
            grid,
            corners: found.iter().map(|f| f.1).collect(),
            masks: found.iter().map(|f| f.2).collect(),
            blocks,
            search: GridSearch::new(grid),
        }
    }

    /// The length of a valid (8-connected, cell-centre) path between the
    /// two points, or infinity: an upper bound that prunes the search.
    fn upper_bound(&mut self, start: (i64, i64), goal: (i64, i64)) -> f64 {
        let cell_near = |grid: &OccupancyGrid, p: (i64, i64)| -> Option<((u32, u32), f64)> {
            let xs: Vec<i64> = if p.0 % 2 == 0 {
                vec![p.0 / 2 - 1, p.0 / 2]
            } else {
                vec![p.0 / 2]
            };
            let ys: Vec<i64> = if p.1 % 2 == 0 {
                vec![p.1 / 2 - 1, p.1 / 2]
            } else {
                vec![p.1 / 2]
            };
            for &y in &ys {
                for &x in &xs {
                    if !grid.is_blocked(x, y) {
                        let d = (((2 * x + 1 - p.0) as f64).powi(2)
                            + ((2 * y + 1 - p.1) as f64).powi(2))
                        .sqrt()
                            / 2.0;
                        return Some(((x as u32, y as u32), d));
                    }
                }
            }
            None
        };
        let (Some((cs, ds)), Some((cg, dg))) =
            (cell_near(self.grid, start), cell_near(self.grid, goal))
        else {
            return f64::INFINITY;
        };
        match self.search.astar(cs, cg) {
            Some(p) => ds + p.length + dg,
            None => f64::INFINITY,
        }
    }

    /// Number of convex corners (graph vertices besides start and goal).
    pub fn corner_count(&self) -> usize {
        self.corners.len()
    }

    /// Shortest any-angle path between two points in half-cell units;
    /// `Ok(None)` when none exists (proved by exhausting the graph).
    pub fn shortest(
        &mut self,
        start: (i64, i64),
        goal: (i64, i64),
        budget: &Budget,
    ) -> Result<Option<AnyAnglePath>, BudgetExceeded> {
        let mut half = Vec::with_capacity(self.corners.len() + 2);
        half.push(start);
        half.push(goal);
        half.extend_from_slice(&self.corners);
        let positions = half
            .iter()
            .map(|&(x, y)| [x as f64 / 2.0, y as f64 / 2.0])
            .collect();
        let upper = self.upper_bound(start, goal);
        let graph = Query {
            map: self,
            half,
            positions,
        };
        Ok(
            shortest_path(&graph, 0, 1, true, upper, budget)?.map(|(idx, length)| AnyAnglePath {
                points: idx.iter().map(|&i| graph.positions[i]).collect(),
                length,
            }),
        )
    }
}

struct Query<'m, 'g> {
    map: &'m AnyAngleMap<'g>,
    half: Vec<(i64, i64)>,
    positions: Vec<[f64; 2]>,
}

impl VisibilityGraph for Query<'_, '_> {
    fn positions(&self) -> &[[f64; 2]] {
        &self.positions
    }

    fn tangent_at(&self, at: usize, other: usize) -> bool {
        if at < 2 {
            return true;
        }
        let mask = self.map.masks[at - 2];
        let (dx, dy) = (
            self.half[other].0 - self.half[at].0,
            self.half[other].1 - self.half[at].1,
        );
        QUADS.iter().enumerate().all(|(k, &(_, _, qx, qy))| {
            mask & (1 << k) == 0 || {
                let (a, b) = ((qx * dx).signum(), (qy * dy).signum());
                !(a != 0 && a == b)
            }
        })
    }

    fn visible(&self, a: usize, b: usize) -> bool {
        self.map.grid.segment_clear_half(self.half[a], self.half[b])
    }

    /// Exact integer segment walks are cheap next to queueing every edge.
    fn lazy(&self) -> bool {
        false
    }

    fn candidates(
        &self,
        u: usize,
        _from: Option<usize>,
        _reduced: bool,
        reach: f64,
        out: &mut Vec<(usize, usize)>,
    ) {
        out.push((0, 2));
        let (p, g) = (self.positions[u], self.positions[1]);
        let d = |q: [f64; 2], r: &[f64; 4]| {
            let dx = (r[0] - q[0]).max(q[0] - r[2]).max(0.0);
            let dy = (r[1] - q[1]).max(q[1] - r[3]).max(0.0);
            (dx * dx + dy * dy).sqrt()
        };
        for (range, r) in &self.map.blocks {
            if d(p, r) + d(g, r) <= reach {
                out.push(*range);
            }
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
    fn bends_round_a_block_corner() {
        let g = map(&["....", ".@@.", "...."]);
        let mut m = AnyAngleMap::new(&g);
        let b = Budget::unlimited();
        // (0,2) → (4,1): the straight line crosses the block [1,3]×[1,2];
        // over the top via (1,1) or along its lower edge to (3,2): 3 + √2.
        let p = m.shortest((0, 4), (8, 2), &b).unwrap().unwrap();
        assert!((p.length - (3.0 + 2f64.sqrt())).abs() < 1e-12, "{p:?}");
    }

    #[test]
    fn slips_through_a_diagonal_pinch_and_proves_no_path() {
        let g = map(&["@.", ".@"]);
        let mut m = AnyAngleMap::new(&g);
        let b = Budget::unlimited();
        let p = m.shortest((0, 4), (4, 0), &b).unwrap().unwrap();
        assert!((p.length - 8f64.sqrt()).abs() < 1e-12);
        let walled = map(&[".@.", ".@.", ".@."]);
        let mut m = AnyAngleMap::new(&walled);
        assert!(m.shortest((0, 0), (6, 6), &b).unwrap().is_none());
    }
}
