//! The planners' view of the configuration space: grown (and merged)
//! obstacle polygons inside the region the robot's centre may occupy, with
//! the exact queries the planners need — which obstacle contains a point,
//! where a segment enters an obstacle's interior, the chord it cuts.
//!
//! Paths may touch an obstacle's boundary (a shortest path does) but never
//! cross its open interior; the arena region is closed. Decisions use the
//! geometry crate's exact orientation predicates.

use fuzzynav_geom::{PointLocation, Polygon, Rect, Segment, SegmentIntersection, Vec2};

/// Obstacles and free region for planning.
#[derive(Clone, Debug)]
pub struct PlanSpace {
    obstacles: Vec<Polygon>,
    boxes: Vec<Rect>,
    labels: Vec<String>,
    /// Per obstacle, the free pockets it walls in (see
    /// [`crate::cspace::GrownObstacle::pockets`]).
    pub(crate) pockets: Vec<Vec<Polygon>>,
    bounds: Rect,
    index: EdgeIndex,
    /// Whether no two obstacles touch or overlap (see
    /// [`PlanSpace::obstacles_separated`]).
    pub(crate) separated: bool,
}

/// A uniform grid over the obstacles' extent holding, per cell, the
/// obstacle edges whose boxes overlap it: a segment test looks only at the
/// edges near the segment. Cells are one flat array (offsets per cell) of
/// the edges themselves, so a walk reads them in order.
#[derive(Clone, Debug)]
struct EdgeIndex {
    origin: Vec2,
    cell: f64,
    inv_cell: f64,
    nx: usize,
    ny: usize,
    /// Per cell `c`: its edges are `edges[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    edges: Vec<IndexedEdge>,
}

/// An obstacle edge `p → q` of obstacle `obstacle`.
#[derive(Clone, Copy, Debug)]
struct IndexedEdge {
    p: Vec2,
    q: Vec2,
    obstacle: u32,
}

impl EdgeIndex {
    fn new(obstacles: &[Polygon]) -> EdgeIndex {
        let edges: usize = obstacles.iter().map(|p| p.len()).sum();
        let ext = Rect::bounding(obstacles.iter().flat_map(|p| p.vertices().iter().copied()));
        let Some(ext) = ext.filter(|_| edges > 0) else {
            return EdgeIndex {
                origin: Vec2::ZERO,
                cell: 1.0,
                inv_cell: 1.0,
                nx: 0,
                ny: 0,
                start: vec![0],
                edges: Vec::new(),
            };
        };
        let side = ((edges as f64).sqrt() * 1.5).clamp(1.0, 256.0);
        let cell = (ext.width().max(ext.height()) / side).max(1e-9);
        let nx = ((ext.width() / cell).floor() as usize + 1).min(512);
        let ny = ((ext.height() / cell).floor() as usize + 1).min(512);
        let mut index = EdgeIndex {
            origin: ext.min,
            cell,
            inv_cell: 1.0 / cell,
            nx,
            ny,
            start: Vec::new(),
            edges: Vec::new(),
        };
        // Counting sort into cells: count, offsets, fill (each cell keeps
        // the outlines' order).
        let cells_of = |index: &EdgeIndex, p: Vec2, q: Vec2| {
            let (x0, y0) = index.coord(p.min(q));
            let (x1, y1) = index.coord(p.max(q));
            (y0..=y1).flat_map(move |y| (x0..=x1).map(move |x| y * nx + x))
        };
        let edges_of = || {
            obstacles.iter().enumerate().flat_map(|(i, poly)| {
                let v = poly.vertices();
                (0..v.len()).map(move |k| (i, v[k], v[if k + 1 == v.len() { 0 } else { k + 1 }]))
            })
        };
        let mut start = vec![0u32; nx * ny + 1];
        for (_, p, q) in edges_of() {
            for c in cells_of(&index, p, q) {
                start[c + 1] += 1;
            }
        }
        for c in 0..nx * ny {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let blank = IndexedEdge {
            p: Vec2::ZERO,
            q: Vec2::ZERO,
            obstacle: 0,
        };
        let mut cells = vec![blank; start[nx * ny] as usize];
        for (i, p, q) in edges_of() {
            for c in cells_of(&index, p, q) {
                cells[fill[c] as usize] = IndexedEdge {
                    p,
                    q,
                    obstacle: i as u32,
                };
                fill[c] += 1;
            }
        }
        index.start = start;
        index.edges = cells;
        index
    }

    /// The cell of `p`, clamped to the grid (the same function places
    /// edges and walks segments, so both agree at cell boundaries).
    #[inline]
    fn coord(&self, p: Vec2) -> (usize, usize) {
        (self.column_of(p.x), self.row_of(p.y))
    }

    #[inline]
    fn column_of(&self, x: f64) -> usize {
        Self::to_cell((x - self.origin.x) * self.inv_cell, self.nx)
    }

    #[inline]
    fn row_of(&self, y: f64) -> usize {
        Self::to_cell((y - self.origin.y) * self.inv_cell, self.ny)
    }

    #[inline]
    fn to_cell(v: f64, n: usize) -> usize {
        // Clamp in floats, then truncate (= floor for v ≥ 0); NaN gives 0.
        if v > 0.0 {
            v.min((n - 1) as f64) as u32 as usize
        } else {
            0
        }
    }

    /// Visit the edges in the cells the segment crosses, column by column
    /// from `a` towards `b` (an edge may be visited more than once); stop
    /// when `visit` returns `true`. Returns whether it stopped.
    fn walk(&self, a: Vec2, b: Vec2, mut visit: impl FnMut(&IndexedEdge) -> bool) -> bool {
        if self.nx == 0 {
            return false;
        }
        let (lo, hi) = (a.min(b), a.max(b));
        let (x0, x1) = (self.column_of(lo.x), self.column_of(hi.x));
        let d = b - a;
        let slack = 1e-9 * (1.0 + self.cell);
        let column = |x: usize| {
            let cx0 = self.origin.x + x as f64 * self.cell - slack;
            let cx1 = cx0 + self.cell + 2.0 * slack;
            let (ya, yb) = if d.x.abs() < 1e-300 {
                (lo.y, hi.y)
            } else {
                let ta = ((cx0 - a.x) / d.x).clamp(0.0, 1.0);
                let tb = ((cx1 - a.x) / d.x).clamp(0.0, 1.0);
                let (p, q) = (a.y + d.y * ta, a.y + d.y * tb);
                (p.min(q) - slack, p.max(q) + slack)
            };
            (self.row_of(ya), self.row_of(yb))
        };
        let forward = a.x <= b.x;
        for step in 0..=(x1 - x0) {
            let x = if forward { x0 + step } else { x1 - step };
            let (y0, y1) = column(x);
            let (c0, c1) = (y0 * self.nx + x, y1 * self.nx + x);
            for c in (c0..=c1).step_by(self.nx) {
                let cell = &self.edges[self.start[c] as usize..self.start[c + 1] as usize];
                for e in cell {
                    if visit(e) {
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// Float orientation with a bound on its rounding error: `Some(sign)` when
/// the sign is certain, `None` when the exact predicate must decide.
#[inline]
fn quick_orient(p: Vec2, q: Vec2, r: Vec2) -> Option<f64> {
    let (u, v) = (q - p, r - p);
    let det = u.x * v.y - u.y * v.x;
    let bound = 1e-12 * (u.x.abs() + u.y.abs()) * (v.x.abs() + v.y.abs());
    if det > bound {
        Some(1.0)
    } else if det < -bound {
        Some(-1.0)
    } else {
        None
    }
}

/// Whether two segments certainly do not meet (decided in floats).
#[inline]
fn surely_apart(a: Vec2, b: Vec2, p: Vec2, q: Vec2) -> bool {
    matches!((quick_orient(p, q, a), quick_orient(p, q, b)), (Some(x), Some(y)) if x == y)
        || matches!((quick_orient(a, b, p), quick_orient(a, b, q)), (Some(x), Some(y)) if x == y)
}

/// Where a segment first runs into an obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blocking {
    /// Index of the obstacle.
    pub obstacle: usize,
    /// Where the segment first enters the obstacle's interior.
    pub entry: Vec2,
    /// Where it last leaves it (the chord is entry → exit).
    pub exit: Vec2,
    /// Segment parameter (0…1) of `entry`.
    pub entry_t: f64,
}

fn param(a: Vec2, b: Vec2, p: Vec2) -> f64 {
    let d = b - a;
    let l2 = d.length_squared();
    if l2 == 0.0 {
        0.0
    } else {
        ((p - a).dot(d) / l2).clamp(0.0, 1.0)
    }
}

impl PlanSpace {
    /// A space from obstacle polygons (labels name them in errors) and the
    /// region the robot's centre must stay in.
    pub fn new(obstacles: Vec<Polygon>, labels: Vec<String>, bounds: Rect) -> Self {
        let boxes = obstacles.iter().map(|p| p.bounding_box()).collect();
        let mut labels = labels;
        for i in labels.len()..obstacles.len() {
            labels.push(format!("obstacle #{i}"));
        }
        let index = EdgeIndex::new(&obstacles);
        PlanSpace {
            pockets: vec![Vec::new(); obstacles.len()],
            obstacles,
            boxes,
            labels,
            bounds,
            index,
            separated: false,
        }
    }

    /// Whether the obstacles are known to be apart: no two touch or
    /// overlap, so every convex corner has free space all round its
    /// outside. A configuration space with a positive merge gap guarantees
    /// it ([`PlanSpace::from_cspace`]); bare polygons ([`PlanSpace::new`])
    /// are not assumed to. The visibility planner prunes harder when it
    /// holds.
    pub fn obstacles_separated(&self) -> bool {
        self.separated
    }

    /// The obstacle polygons.
    pub fn obstacles(&self) -> &[Polygon] {
        &self.obstacles
    }

    /// The name of obstacle `i` for messages.
    pub fn label(&self, i: usize) -> &str {
        &self.labels[i]
    }

    /// The region the robot's centre must stay in.
    pub fn bounds(&self) -> Rect {
        self.bounds
    }

    /// Whether `p` is inside the closed arena region.
    pub fn in_bounds(&self, p: Vec2) -> bool {
        self.bounds.contains(p)
    }

    /// The obstacle whose open interior contains `p`, if any.
    pub fn obstacle_at(&self, p: Vec2) -> Option<usize> {
        (0..self.obstacles.len()).find(|&i| {
            self.boxes[i].contains(p) && self.obstacles[i].locate(p) == PointLocation::Inside
        })
    }

    /// Where `p` lies among the obstacles, pockets aside: `Ok(None)` when
    /// it is in no obstacle, `Ok(Some(i))` when it is inside obstacle `i`
    /// proper, `Err(i)` when every obstacle holding it holds it in one of
    /// its walled-in free pockets (`i` the first of them).
    pub fn locate_solid(&self, p: Vec2) -> Result<Option<usize>, usize> {
        let mut enclosing = None;
        for i in 0..self.obstacles.len() {
            if !(self.boxes[i].contains(p) && self.obstacles[i].locate(p) == PointLocation::Inside)
            {
                continue;
            }
            let in_pocket = self.pockets[i]
                .iter()
                .any(|h| h.locate(p) != PointLocation::Outside);
            if !in_pocket {
                return Ok(Some(i));
            }
            enclosing.get_or_insert(i);
        }
        match enclosing {
            Some(i) => Err(i),
            None => Ok(None),
        }
    }

    /// Whether `p` is a valid robot position (in bounds, in no obstacle).
    pub fn is_point_free(&self, p: Vec2) -> bool {
        self.in_bounds(p) && self.obstacle_at(p).is_none()
    }

    /// Parameter intervals (0…1) of `a→b` that lie in the open interior of
    /// obstacle `i`, in order.
    pub fn interior_intervals(&self, i: usize, a: Vec2, b: Vec2) -> Vec<(f64, f64)> {
        let poly = &self.obstacles[i];
        let seg = Segment::new(a, b);
        if !self.boxes[i].intersects(&seg.bounding_box()) {
            return Vec::new();
        }
        let (lo, hi) = (a.min(b), a.max(b));
        let mut ts = vec![0.0, 1.0];
        let v = poly.vertices();
        for k in 0..v.len() {
            let (p, q) = (v[k], v[(k + 1) % v.len()]);
            // Cheap box rejection before the exact intersection.
            if p.x.max(q.x) < lo.x
                || p.x.min(q.x) > hi.x
                || p.y.max(q.y) < lo.y
                || p.y.min(q.y) > hi.y
            {
                continue;
            }
            let e = Segment::new(p, q);
            match seg.intersection(&e) {
                SegmentIntersection::None => {}
                SegmentIntersection::Point(p) => ts.push(param(a, b, p)),
                SegmentIntersection::Overlap(s) => {
                    ts.push(param(a, b, s.a));
                    ts.push(param(a, b, s.b));
                }
            }
        }
        ts.sort_by(f64::total_cmp);
        ts.dedup();
        let mut out: Vec<(f64, f64)> = Vec::new();
        for w in ts.windows(2) {
            if w[1] - w[0] <= 1e-12 {
                continue;
            }
            let mid = a.lerp(b, 0.5 * (w[0] + w[1]));
            if poly.locate(mid) == PointLocation::Inside {
                match out.last_mut() {
                    Some(last) if last.1 == w[0] => last.1 = w[1],
                    _ => out.push((w[0], w[1])),
                }
            }
        }
        out
    }

    /// The first obstacle the segment `a→b` enters, with its chord; `None`
    /// if the segment is clear of every obstacle.
    pub fn first_blocking(&self, a: Vec2, b: Vec2) -> Option<Blocking> {
        let mut best: Option<Blocking> = None;
        for i in 0..self.obstacles.len() {
            let iv = self.interior_intervals(i, a, b);
            if let (Some(first), Some(last)) = (iv.first(), iv.last()) {
                if best.is_none_or(|bb| first.0 < bb.entry_t) {
                    best = Some(Blocking {
                        obstacle: i,
                        entry: a.lerp(b, first.0),
                        exit: a.lerp(b, last.1),
                        entry_t: first.0,
                    });
                }
            }
        }
        best
    }

    /// Whether `a→b` stays in bounds and out of every obstacle's interior.
    pub fn is_segment_free(&self, a: Vec2, b: Vec2) -> bool {
        self.in_bounds(a) && self.in_bounds(b) && self.blocking_obstacle(a, b).is_none()
    }

    /// Some obstacle whose interior `a→b` enters (not necessarily the first).
    ///
    /// Uses the edge index: a proper crossing of an edge is a hit at once;
    /// obstacles only touched get the exact interval test; a segment that
    /// meets no edge is inside an obstacle only if its midpoint is.
    pub fn blocking_obstacle(&self, a: Vec2, b: Vec2) -> Option<usize> {
        self.blocking(a, b, false)
    }

    /// [`PlanSpace::is_segment_free`] for a segment whose start `a` is
    /// already known to be free (in bounds, in no obstacle): a segment
    /// that meets no outline then cannot be inside one, which saves the
    /// point-in-polygon test.
    pub fn is_segment_free_from_free(&self, a: Vec2, b: Vec2) -> bool {
        self.in_bounds(b) && self.blocking(a, b, true).is_none()
    }

    /// [`PlanSpace::blocking_obstacle`] for a segment whose start `a` is
    /// known to be free.
    pub fn blocking_obstacle_from_free(&self, a: Vec2, b: Vec2) -> Option<usize> {
        self.blocking(a, b, true)
    }

    fn blocking(&self, a: Vec2, b: Vec2, a_free: bool) -> Option<usize> {
        let seg = Segment::new(a, b);
        let (lo, hi) = (a.min(b), a.max(b));
        let mut touched: Vec<usize> = Vec::new();
        let mut crossed = None;
        self.index.walk(a, b, |e| {
            let (p, q) = (e.p, e.q);
            if p.x.max(q.x) < lo.x
                || p.x.min(q.x) > hi.x
                || p.y.max(q.y) < lo.y
                || p.y.min(q.y) > hi.y
            {
                return false;
            }
            if surely_apart(a, b, p, q) {
                return false;
            }
            let i = e.obstacle;
            let e = Segment::new(p, q);
            if seg.crosses_properly(&e) {
                crossed = Some(i as usize);
                return true;
            }
            if seg.intersects(&e) && !touched.contains(&(i as usize)) {
                touched.push(i as usize);
            }
            false
        });
        if crossed.is_some() {
            return crossed;
        }
        for &i in &touched {
            if !self.interior_intervals(i, a, b).is_empty() {
                return Some(i);
            }
        }
        if a_free {
            return None;
        }
        let mid = a.lerp(b, 0.5);
        (0..self.obstacles.len()).find(|&i| {
            !touched.contains(&i)
                && self.boxes[i].contains(mid)
                && self.obstacles[i].locate(mid) == PointLocation::Inside
        })
    }

    /// Distance from `p` to the nearest obstacle boundary or arena edge
    /// (0 inside an obstacle).
    pub fn clearance(&self, p: Vec2) -> f64 {
        let b = self.bounds;
        let mut d = (p.x - b.min.x)
            .min(b.max.x - p.x)
            .min(p.y - b.min.y)
            .min(b.max.y - p.y);
        for (i, poly) in self.obstacles.iter().enumerate() {
            if self.boxes[i].distance_to_point(p) >= d {
                continue;
            }
            if poly.locate(p) == PointLocation::Inside {
                return 0.0;
            }
            d = d.min(poly.distance_to_boundary(p));
        }
        d.max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x: f64, y: f64, s: f64) -> Polygon {
        Polygon::new(vec![
            Vec2::new(x, y),
            Vec2::new(x + s, y),
            Vec2::new(x + s, y + s),
            Vec2::new(x, y + s),
        ])
        .unwrap()
    }

    fn space() -> PlanSpace {
        let bounds = Rect::new(Vec2::new(0.0, 0.0), Vec2::new(10.0, 10.0)).unwrap();
        PlanSpace::new(
            vec![square(2.0, 2.0, 2.0), square(6.0, 2.0, 2.0)],
            vec![],
            bounds,
        )
    }

    #[test]
    fn touching_is_free_crossing_is_not() {
        let s = space();
        // Along the top edge of the first square.
        assert!(s.is_segment_free(Vec2::new(1.0, 4.0), Vec2::new(5.0, 4.0)));
        // Through a corner only.
        assert!(s.is_segment_free(Vec2::new(3.0, 5.0), Vec2::new(5.0, 3.0)));
        assert!(!s.is_segment_free(Vec2::new(1.0, 3.0), Vec2::new(9.0, 3.0)));
        assert!(!s.is_segment_free(Vec2::new(1.0, 3.0), Vec2::new(11.0, 3.0)));
    }

    #[test]
    fn first_blocking_gives_the_nearer_obstacle_and_its_chord() {
        let s = space();
        let b = s
            .first_blocking(Vec2::new(9.0, 3.0), Vec2::new(1.0, 3.0))
            .unwrap();
        assert_eq!(b.obstacle, 1);
        assert!(b.entry.distance(Vec2::new(8.0, 3.0)) < 1e-12);
        assert!(b.exit.distance(Vec2::new(6.0, 3.0)) < 1e-12);
        assert_eq!(s.obstacle_at(Vec2::new(3.0, 3.0)), Some(0));
        assert_eq!(s.obstacle_at(Vec2::new(4.0, 3.0)), None, "boundary is free");
        assert!((s.clearance(Vec2::new(5.0, 3.0)) - 1.0).abs() < 1e-12);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig { cases: 64, ..Default::default() })]
        /// The indexed segment test agrees with the brute-force exact one.
        #[test]
        fn indexed_segment_test_matches_brute_force(
            seed in 0u64..1000,
            a in (0.0f64..10.0, 0.0f64..10.0),
            b in (0.0f64..10.0, 0.0f64..10.0),
        ) {
            use rand::{Rng, SeedableRng};
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let polys: Vec<Polygon> = (0..12)
                .filter_map(|_| {
                    let c = Vec2::new(rng.gen_range(1.0..9.0), rng.gen_range(1.0..9.0));
                    Polygon::regular(c, rng.gen_range(0.2..1.5), rng.gen_range(3..12), rng.gen_range(0.0..6.0)).ok()
                })
                .collect();
            let bounds = Rect::new(Vec2::new(0.0, 0.0), Vec2::new(10.0, 10.0)).unwrap();
            let s = PlanSpace::new(polys, vec![], bounds);
            let (a, b) = (Vec2::new(a.0, a.1), Vec2::new(b.0, b.1));
            // Also segments between polygon vertices (touching cases).
            let v0 = s.obstacles()[0].vertices()[0];
            for (p, q) in [(a, b), (a, v0), (v0, b)] {
                let brute = (0..s.obstacles().len()).any(|i| !s.interior_intervals(i, p, q).is_empty());
                proptest::prop_assert_eq!(s.blocking_obstacle(p, q).is_some(), brute);
            }
        }
    }
}
