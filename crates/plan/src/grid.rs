//! Occupancy grids: the discrete map the grid planners (A*, Theta*) and the
//! any-angle conformance runs search.
//!
//! Cell `(x, y)` is the unit square `[x, x+1] × [y, y+1]` in grid units;
//! everything outside the grid counts as blocked, so searches never leave it.

/// A grid cell, `(x, y)`; `(0, 0)` is the first cell of the first row.
pub type Cell = (u32, u32);

/// A rectangular grid of free / blocked cells.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OccupancyGrid {
    width: u32,
    height: u32,
    blocked: Vec<bool>,
}

impl OccupancyGrid {
    /// An all-free grid of `width × height` cells.
    pub fn new(width: u32, height: u32) -> Self {
        OccupancyGrid {
            width,
            height,
            blocked: vec![false; width as usize * height as usize],
        }
    }

    /// Build a grid from row-major blocked flags; `None` if the length is not
    /// `width × height`.
    pub fn from_cells(width: u32, height: u32, blocked: Vec<bool>) -> Option<Self> {
        (blocked.len() == width as usize * height as usize).then_some(OccupancyGrid {
            width,
            height,
            blocked,
        })
    }

    /// Number of columns.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Number of rows.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Row-major index of an in-grid cell.
    #[inline]
    pub fn index(&self, (x, y): Cell) -> usize {
        y as usize * self.width as usize + x as usize
    }

    /// Whether `(x, y)` is blocked; cells outside the grid are blocked.
    #[inline]
    pub fn is_blocked(&self, x: i64, y: i64) -> bool {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 {
            return true;
        }
        self.blocked[y as usize * self.width as usize + x as usize]
    }

    /// Whether an in-grid cell is free.
    #[inline]
    pub fn is_free(&self, cell: Cell) -> bool {
        !self.is_blocked(cell.0 as i64, cell.1 as i64)
    }

    /// Mark a cell blocked or free (ignored outside the grid).
    pub fn set_blocked(&mut self, (x, y): Cell, blocked: bool) {
        if x < self.width && y < self.height {
            let i = self.index((x, y));
            self.blocked[i] = blocked;
        }
    }

    /// Number of blocked cells.
    pub fn blocked_count(&self) -> usize {
        self.blocked.iter().filter(|b| **b).count()
    }

    /// Row-major blocked flags.
    pub fn cells(&self) -> &[bool] {
        &self.blocked
    }

    /// Whether the straight segment between two points given in *half-cell
    /// units* (grid coordinate × 2, so corners are even and cell centres odd)
    /// stays clear of blocked cells.
    ///
    /// The rule is the any-angle benchmark's: a segment is blocked where it
    /// crosses the open interior of a blocked cell, or runs along a grid line
    /// with blocked cells on both sides; touching a blocked cell's edge or
    /// corner is allowed, so a segment may pass through the point where two
    /// blocked cells meet diagonally. Integer arithmetic throughout: the
    /// answer is exact.
    pub fn segment_clear_half(&self, a: (i64, i64), b: (i64, i64)) -> bool {
        const S: i64 = 2;
        let (x0, y0) = a;
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        if dx == 0 && dy == 0 {
            return true;
        }
        if dy == 0 || dx == 0 {
            // Axis-aligned: along a grid line, or through a row/column of cells.
            let (fixed, lo, hi, horizontal) = if dy == 0 {
                (y0, x0.min(b.0), x0.max(b.0), true)
            } else {
                (x0, y0.min(b.1), y0.max(b.1), false)
            };
            let first = lo.div_euclid(S);
            let last = (hi + S - 1).div_euclid(S) - 1;
            let blocked = |along: i64, across: i64| {
                if horizontal {
                    self.is_blocked(along, across)
                } else {
                    self.is_blocked(across, along)
                }
            };
            if fixed.rem_euclid(S) == 0 {
                let (c0, c1) = (fixed / S - 1, fixed / S);
                (first..=last).all(|k| !(blocked(k, c0) && blocked(k, c1)))
            } else {
                let c = fixed.div_euclid(S);
                (first..=last).all(|k| !blocked(k, c))
            }
        } else {
            let (sx, sy) = (dx.signum(), dy.signum());
            let (adx, ady) = (dx.abs(), dy.abs());
            // The cell the segment enters first.
            let cell_of = |v: i64, s: i64| {
                if v.rem_euclid(S) == 0 && s < 0 {
                    v.div_euclid(S) - 1
                } else {
                    v.div_euclid(S)
                }
            };
            let (mut cx, mut cy) = (cell_of(x0, sx), cell_of(y0, sy));
            loop {
                if self.is_blocked(cx, cy) {
                    return false;
                }
                // Distances (along each axis) from the start to the next lines.
                let nx = if sx > 0 {
                    S * (cx + 1) - x0
                } else {
                    x0 - S * cx
                };
                let ny = if sy > 0 {
                    S * (cy + 1) - y0
                } else {
                    y0 - S * cy
                };
                if nx >= adx && ny >= ady {
                    return true;
                }
                // Compare the crossing parameters nx/adx and ny/ady exactly.
                let (lx, ly) = (nx as i128 * ady as i128, ny as i128 * adx as i128);
                if lx == ly {
                    cx += sx;
                    cy += sy;
                } else if lx < ly {
                    cx += sx;
                } else {
                    cy += sy;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(rows: &[&str]) -> OccupancyGrid {
        let h = rows.len() as u32;
        let w = rows[0].len() as u32;
        let cells = rows
            .iter()
            .flat_map(|r| r.chars().map(|c| c == '@'))
            .collect();
        OccupancyGrid::from_cells(w, h, cells).unwrap()
    }

    #[test]
    fn diagonal_pinch_is_passable_but_interior_is_not() {
        let g = grid(&["@.", ".@"]);
        // Corner (0,2) to (2,0) passes through the pinch point (1,1).
        assert!(g.segment_clear_half((0, 4), (4, 0)));
        // Corner (0,0) to (2,2) crosses both blocked cells.
        assert!(!g.segment_clear_half((0, 0), (4, 4)));
    }

    #[test]
    fn grid_line_between_two_blocked_cells_is_blocked() {
        let g = grid(&["@@", "..", "@."]);
        // y = 1 line: above row 0 blocked, below row 1 free: allowed.
        assert!(g.segment_clear_half((0, 2), (4, 2)));
        // x = 1 line through rows 0: cells (0,0),(1,0) both blocked.
        assert!(!g.segment_clear_half((2, 0), (2, 2)));
        // x = 0 line (the map's edge) by row 2: outside blocked, (0,2) blocked.
        assert!(!g.segment_clear_half((0, 4), (0, 6)));
        // x = 0 line by row 1: (0,1) free.
        assert!(g.segment_clear_half((0, 2), (0, 4)));
    }

    #[test]
    fn leaving_the_grid_is_blocked() {
        let g = grid(&["..", ".."]);
        assert!(!g.segment_clear_half((1, 1), (5, 3)));
        assert!(g.segment_clear_half((1, 1), (3, 3)));
    }
}
