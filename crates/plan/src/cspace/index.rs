//! A uniform grid over the arena holding, per cell, copies of the obstacle
//! edges that touch it and the obstacles whose boxes overlap it.
//!
//! Segment queries walk only the cells the segment passes (Amanatides–Woo
//! traversal) and test only the edges stored there, so their cost grows
//! with the segment's length, not with the number of obstacles. Point
//! queries start from the cell centre, whose status is precomputed.

use super::GrownObstacle;
use fuzzynav_geom::{orient, PointLocation, Rect, Segment, SegmentIntersection, ShapeQuery, Vec2};

#[derive(Clone, Copy, Debug)]
struct EdgeRec {
    a: Vec2,
    b: Vec2,
    obstacle: u32,
}

/// The grid index (see the module docs).
#[derive(Clone, Debug)]
pub(super) struct Grid {
    origin: Vec2,
    cell: f64,
    inv_cell: f64,
    nx: usize,
    ny: usize,
    edge_start: Vec<u32>,
    edges: Vec<EdgeRec>,
    obs_start: Vec<u32>,
    obs: Vec<u32>,
    /// The cell centre lies in no obstacle (closed).
    center_outside: Vec<bool>,
    /// Tolerance of the fast floating-point orientation filter.
    tol: f64,
}

/// Outcome of testing a segment against the edges of the cells it crosses.
enum Contact {
    /// It crosses an edge properly (or enters a solid cell): blocked.
    Blocked,
    /// It only touches some obstacles' boundaries: these need a closer look.
    Touches(Vec<u32>),
    /// It meets no edge.
    Clear,
}

impl Grid {
    pub(super) fn new(bounds: Rect, obstacles: &[GrownObstacle]) -> Grid {
        let pad = 1e-6 * (bounds.width() + bounds.height());
        let bounds = bounds.expanded(pad);
        let total_edges: usize = obstacles.iter().map(|o| o.polygon.len()).sum();
        let area = bounds.area();
        let diag = bounds.width().hypot(bounds.height());
        // About one edge per cell, within sane limits.
        let mut cell = (area / total_edges.max(1) as f64).sqrt() * 1.5;
        cell = cell.clamp(diag / 2048.0, diag / 4.0);
        let mut nx = (bounds.width() / cell).ceil().max(1.0) as usize;
        let mut ny = (bounds.height() / cell).ceil().max(1.0) as usize;
        while nx * ny > 4_000_000 {
            cell *= 1.5;
            nx = (bounds.width() / cell).ceil().max(1.0) as usize;
            ny = (bounds.height() / cell).ceil().max(1.0) as usize;
        }
        let scale = bounds
            .min
            .x
            .abs()
            .max(bounds.min.y.abs())
            .max(bounds.max.x.abs())
            .max(bounds.max.y.abs())
            + diag;
        let mut g = Grid {
            origin: bounds.min,
            cell,
            inv_cell: 1.0 / cell,
            nx,
            ny,
            edge_start: Vec::new(),
            edges: Vec::new(),
            obs_start: Vec::new(),
            obs: Vec::new(),
            center_outside: vec![true; nx * ny],
            tol: 1e-13 * scale * scale,
        };
        let eps = cell * 1e-7;
        let mut edge_pairs: Vec<(u32, EdgeRec)> = Vec::new();
        let mut obs_pairs: Vec<(u32, u32)> = Vec::new();
        for (k, o) in obstacles.iter().enumerate() {
            let bb = o.polygon.bounding_box();
            if let Some((x0, y0, x1, y1)) = g.cell_range(&bb.expanded(eps)) {
                for y in y0..=y1 {
                    for x in x0..=x1 {
                        obs_pairs.push(((y * nx + x) as u32, k as u32));
                    }
                }
            }
            for e in o.polygon.edges() {
                let Some((x0, y0, x1, y1)) = g.cell_range(&e.bounding_box().expanded(eps)) else {
                    continue;
                };
                let single = x0 == x1 && y0 == y1;
                for y in y0..=y1 {
                    for x in x0..=x1 {
                        if single || g.cell_rect(x, y).expanded(eps).intersects_segment(&e) {
                            edge_pairs.push((
                                (y * nx + x) as u32,
                                EdgeRec {
                                    a: e.a,
                                    b: e.b,
                                    obstacle: k as u32,
                                },
                            ));
                        }
                    }
                }
            }
        }
        edge_pairs.sort_by_key(|p| p.0);
        obs_pairs.sort_unstable();
        obs_pairs.dedup();
        g.edge_start = csr_starts(nx * ny, edge_pairs.iter().map(|p| p.0));
        g.edges = edge_pairs.into_iter().map(|p| p.1).collect();
        g.obs_start = csr_starts(nx * ny, obs_pairs.iter().map(|p| p.0));
        g.obs = obs_pairs.into_iter().map(|p| p.1).collect();
        for c in 0..nx * ny {
            let center = g.cell_rect(c % nx, c / nx).center();
            g.center_outside[c] = !g
                .cell_obstacles(c)
                .iter()
                .any(|&k| obstacles[k as usize].polygon.contains_point(center));
        }
        g
    }

    fn cell_rect(&self, x: usize, y: usize) -> Rect {
        let min = self.origin + Vec2::new(x as f64, y as f64) * self.cell;
        Rect {
            min,
            max: min + Vec2::new(self.cell, self.cell),
        }
    }

    fn cell_range(&self, r: &Rect) -> Option<(usize, usize, usize, usize)> {
        let lo = (r.min - self.origin) * self.inv_cell;
        let hi = (r.max - self.origin) * self.inv_cell;
        if hi.x < 0.0 || hi.y < 0.0 || lo.x >= self.nx as f64 || lo.y >= self.ny as f64 {
            return None;
        }
        let clamp = |v: f64, n: usize| (v.floor().max(0.0) as usize).min(n - 1);
        Some((
            clamp(lo.x, self.nx),
            clamp(lo.y, self.ny),
            clamp(hi.x, self.nx),
            clamp(hi.y, self.ny),
        ))
    }

    #[inline]
    fn cell_of(&self, p: Vec2) -> (usize, usize) {
        let q = (p - self.origin) * self.inv_cell;
        let x = (q.x.floor().max(0.0) as usize).min(self.nx - 1);
        let y = (q.y.floor().max(0.0) as usize).min(self.ny - 1);
        (x, y)
    }

    #[inline]
    fn cell_edges(&self, c: usize) -> &[EdgeRec] {
        &self.edges[self.edge_start[c] as usize..self.edge_start[c + 1] as usize]
    }

    #[inline]
    fn cell_obstacles(&self, c: usize) -> &[u32] {
        &self.obs[self.obs_start[c] as usize..self.obs_start[c + 1] as usize]
    }

    /// Side of `p` relative to the line a→b: +1, −1, or 0 when on it
    /// (exact: a float filter first, adaptive-precision arithmetic when
    /// the filter cannot decide).
    #[inline]
    fn side(&self, a: Vec2, b: Vec2, p: Vec2) -> i8 {
        let d = (b - a).cross(p - a);
        if d > self.tol {
            1
        } else if d < -self.tol {
            -1
        } else {
            let o = orient(a, b, p);
            (o > 0.0) as i8 - (o < 0.0) as i8
        }
    }

    /// Test `a→b` against the edges of every cell it passes.
    fn contacts(&self, a: Vec2, b: Vec2) -> Contact {
        let mut touched: Vec<u32> = Vec::new();
        let seg_box = Rect::from_corners(a, b);
        let blocked = !self.walk(a, b, |c| {
            let edges = self.cell_edges(c);
            if edges.is_empty() {
                // A cell far from every edge is wholly in or out.
                return self.center_outside[c];
            }
            for e in edges {
                if e.a.x.max(e.b.x) < seg_box.min.x
                    || e.a.x.min(e.b.x) > seg_box.max.x
                    || e.a.y.max(e.b.y) < seg_box.min.y
                    || e.a.y.min(e.b.y) > seg_box.max.y
                {
                    continue;
                }
                let s1 = self.side(a, b, e.a);
                let s2 = self.side(a, b, e.b);
                if s1 == s2 && s1 != 0 {
                    continue;
                }
                let s3 = self.side(e.a, e.b, a);
                let s4 = self.side(e.a, e.b, b);
                if s3 == s4 && s3 != 0 {
                    continue;
                }
                if s1 * s2 < 0 && s3 * s4 < 0 {
                    return false; // proper crossing: enters the interior
                }
                if !touched.contains(&e.obstacle) {
                    touched.push(e.obstacle);
                }
            }
            true
        });
        if blocked {
            Contact::Blocked
        } else if touched.is_empty() {
            Contact::Clear
        } else {
            Contact::Touches(touched)
        }
    }

    /// Visit the cells `a→b` passes, in order, while `f` returns true.
    /// Returns false if `f` stopped the walk.
    fn walk(&self, a: Vec2, b: Vec2, mut f: impl FnMut(usize) -> bool) -> bool {
        let (mut x, mut y) = self.cell_of(a);
        let (ex, ey) = self.cell_of(b);
        let d = b - a;
        let (step_x, step_y) = (
            if d.x > 0.0 { 1isize } else { -1 },
            if d.y > 0.0 { 1isize } else { -1 },
        );
        let next_boundary = |i: usize, step: isize, o: f64| {
            o + (i as f64 + if step > 0 { 1.0 } else { 0.0 }) * self.cell
        };
        let mut t_max_x = if d.x != 0.0 {
            (next_boundary(x, step_x, self.origin.x) - a.x) / d.x
        } else {
            f64::INFINITY
        };
        let mut t_max_y = if d.y != 0.0 {
            (next_boundary(y, step_y, self.origin.y) - a.y) / d.y
        } else {
            f64::INFINITY
        };
        let t_dx = if d.x != 0.0 {
            self.cell / d.x.abs()
        } else {
            f64::INFINITY
        };
        let t_dy = if d.y != 0.0 {
            self.cell / d.y.abs()
        } else {
            f64::INFINITY
        };
        let limit = self.nx + self.ny + 2;
        for _ in 0..limit {
            if !f(y * self.nx + x) {
                return false;
            }
            if x == ex && y == ey {
                break;
            }
            if t_max_x < t_max_y {
                let nx = x as isize + step_x;
                if nx < 0 || nx >= self.nx as isize {
                    break;
                }
                x = nx as usize;
                t_max_x += t_dx;
            } else {
                let ny = y as isize + step_y;
                if ny < 0 || ny >= self.ny as isize {
                    break;
                }
                y = ny as usize;
                t_max_y += t_dy;
            }
        }
        true
    }

    /// Whether `p` is in the open interior of some obstacle.
    pub(super) fn inside_any(&self, p: Vec2, obstacles: &[GrownObstacle]) -> bool {
        let (x, y) = self.cell_of(p);
        let c = y * self.nx + x;
        let list = self.cell_obstacles(c);
        if list.is_empty() {
            return false;
        }
        if self.center_outside[c] {
            let center = self.cell_rect(x, y).center();
            let edges = self.cell_edges(c);
            if edges.is_empty() {
                return false;
            }
            let s = Segment::new(center, p);
            if !edges.iter().any(|e| Segment::new(e.a, e.b).intersects(&s)) {
                return false;
            }
        }
        list.iter()
            .any(|&k| obstacles[k as usize].polygon.locate(p) == PointLocation::Inside)
    }

    /// Whether `a→b` stays out of every obstacle's open interior.
    pub(super) fn segment_free(&self, a: Vec2, b: Vec2, obstacles: &[GrownObstacle]) -> bool {
        match self.contacts(a, b) {
            Contact::Blocked => false,
            Contact::Clear => !self.inside_any(a, obstacles),
            Contact::Touches(list) => {
                if list
                    .iter()
                    .any(|&k| enters_interior(&obstacles[k as usize], a, b))
                {
                    return false;
                }
                // Untouched obstacles: the segment is wholly in or out of
                // each, and `a` (on none of their boundaries) decides.
                let (x, y) = self.cell_of(a);
                !self
                    .cell_obstacles(y * self.nx + x)
                    .iter()
                    .filter(|k| !list.contains(k))
                    .any(|&k| obstacles[k as usize].polygon.locate(a) == PointLocation::Inside)
            }
        }
    }

    /// The obstacle edge nearest `p` among those no farther than `limit`
    /// (obstacle index, distance, nearest point), searching rings of cells
    /// outwards from `p`'s cell. Only edges inside the indexed rectangle
    /// are seen, so callers bound `limit` by the distance to its edge.
    pub(super) fn nearest_edge(&self, p: Vec2, limit: f64) -> Option<(usize, f64, Vec2)> {
        let (cx, cy) = self.cell_of(p);
        let mut best: Option<(usize, f64, Vec2)> = None;
        let mut best_d = limit;
        let max_ring = self.nx.max(self.ny);
        for r in 0..=max_ring {
            // Cells of ring r are at least (r - 1) cells away from p.
            if r >= 1 && (r - 1) as f64 * self.cell > best_d {
                break;
            }
            let (x0, x1) = (cx as isize - r as isize, cx as isize + r as isize);
            let (y0, y1) = (cy as isize - r as isize, cy as isize + r as isize);
            for y in y0..=y1 {
                if y < 0 || y >= self.ny as isize {
                    continue;
                }
                let on_edge_row = y == y0 || y == y1;
                let mut x = x0;
                while x <= x1 {
                    if x >= 0 && x < self.nx as isize {
                        let c = y as usize * self.nx + x as usize;
                        for e in self.cell_edges(c) {
                            let seg = Segment::new(e.a, e.b);
                            let q = seg.closest_point(p);
                            let d = q.distance(p);
                            if d < best_d || (best.is_none() && d <= best_d) {
                                best_d = d;
                                best = Some((e.obstacle as usize, d, q));
                            }
                        }
                    }
                    // Inner rows: only the two end cells belong to the ring.
                    x = if on_edge_row || x == x1 { x + 1 } else { x1 };
                }
            }
        }
        best
    }

    /// Obstacles the segment touches or enters (boundary contact included).
    pub(super) fn segment_touches(
        &self,
        a: Vec2,
        b: Vec2,
        obstacles: &[GrownObstacle],
    ) -> Vec<usize> {
        let s = Segment::new(a, b);
        let mut seen: Vec<usize> = Vec::new();
        self.walk(a, b, |c| {
            for &k in self.cell_obstacles(c) {
                let k = k as usize;
                if !seen.contains(&k) && obstacles[k].polygon.intersects_segment(&s) {
                    seen.push(k);
                }
            }
            true
        });
        seen.sort_unstable();
        seen
    }
}

/// Whether `a→b` passes through the open interior of `o` (not merely
/// touching its boundary): split the segment at every boundary contact and
/// test the middle of each piece.
pub(super) fn enters_interior(o: &GrownObstacle, a: Vec2, b: Vec2) -> bool {
    let seg = Segment::new(a, b);
    let d = b - a;
    let l2 = d.length_squared();
    let param = |p: Vec2| {
        if l2 == 0.0 {
            0.0
        } else {
            ((p - a).dot(d) / l2).clamp(0.0, 1.0)
        }
    };
    let mut ts = vec![0.0, 1.0];
    for e in o.polygon.edges() {
        match seg.intersection(&e) {
            SegmentIntersection::None => {}
            SegmentIntersection::Point(p) => ts.push(param(p)),
            SegmentIntersection::Overlap(s) => {
                ts.push(param(s.a));
                ts.push(param(s.b));
            }
        }
    }
    ts.sort_by(f64::total_cmp);
    ts.windows(2).any(|w| {
        w[1] > w[0] && o.polygon.locate(a.lerp(b, 0.5 * (w[0] + w[1]))) == PointLocation::Inside
    })
}

fn csr_starts(cells: usize, keys: impl Iterator<Item = u32>) -> Vec<u32> {
    let mut counts = vec![0u32; cells + 1];
    for k in keys {
        counts[k as usize + 1] += 1;
    }
    for i in 0..cells {
        counts[i + 1] += counts[i];
    }
    counts
}
