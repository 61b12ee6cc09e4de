//! The true world, compiled for fast queries: ray casts and footprint
//! clearance against arena walls and known, unmapped and moving obstacles.
//!
//! Static obstacles become flat lists of segments (polygon edges, walls) and
//! circles, binned into a uniform grid, so a sonar cone or the robot's
//! footprint only looks at the primitives in the cells it overlaps. Moving
//! obstacles are few and translate rigidly: their primitives are stored in
//! their own frame and tested after shifting the query by the obstacle's
//! offset at the current time. Candidate lists are deduplicated with a
//! generation stamp and kept in reused buffers: no allocation per query.

use crate::geo::{self, Aabb, P};

/// Which part of the true world an obstacle belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ObstacleKind {
    /// An obstacle on the planner's map.
    Known,
    /// An obstacle the planner does not know about.
    Unmapped,
    /// A moving obstacle.
    Moving,
    /// A wall of the arena.
    Wall,
}

/// One obstacle of the true world: its kind and its index in the scenario's
/// list of that kind (for walls: the arena edge, counted from its first
/// vertex).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct ObstacleId {
    /// Which list the obstacle is in.
    pub kind: ObstacleKind,
    /// Index in that list.
    pub index: usize,
}

impl std::fmt::Display for ObstacleId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let k = match self.kind {
            ObstacleKind::Known => "known",
            ObstacleKind::Unmapped => "unmapped",
            ObstacleKind::Moving => "moving",
            ObstacleKind::Wall => "wall",
        };
        write!(f, "{k}[{}]", self.index)
    }
}

/// An obstacle's outline, in world coordinates (for a moving obstacle: at
/// time zero).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Outline {
    /// A closed polygon (vertices in order).
    Polygon(Vec<P>),
    /// A circle.
    Circle { centre: P, radius: f64 },
}

/// How a moving obstacle's offset from its time-zero position evolves.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Motion {
    /// Constant velocity (m/s).
    Velocity(P),
    /// Piecewise-linear in time through `(time, offset)` knots, the first at
    /// time 0; holds the last offset after the last knot unless `periodic`,
    /// in which case it starts again (the last knot's offset must equal the
    /// first's for a closed loop).
    Knots {
        knots: Vec<(f64, P)>,
        periodic: bool,
    },
}

impl Motion {
    /// Offset at time `t` seconds.
    pub fn offset(&self, t: f64) -> P {
        match self {
            Motion::Velocity(v) => *v * t,
            Motion::Knots { knots, periodic } => {
                let Some(&(t_end, last)) = knots.last() else {
                    return P::ZERO;
                };
                if knots.len() == 1 || t_end <= 0.0 {
                    return last;
                }
                let t = if *periodic {
                    t.rem_euclid(t_end)
                } else if t >= t_end {
                    return last;
                } else {
                    t.max(0.0)
                };
                // Knots are few; a linear scan is fastest.
                for w in knots.windows(2) {
                    let ((t0, p0), (t1, p1)) = (w[0], w[1]);
                    if t <= t1 {
                        let u = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
                        return p0 + (p1 - p0) * u;
                    }
                }
                last
            }
        }
    }

    /// Highest speed reached, m/s (bounds how fast a gap can close).
    pub fn max_speed(&self) -> f64 {
        match self {
            Motion::Velocity(v) => v.length(),
            Motion::Knots { knots, .. } => knots
                .windows(2)
                .map(|w| {
                    let dt = w[1].0 - w[0].0;
                    if dt > 0.0 {
                        (w[1].1 - w[0].1).length() / dt
                    } else {
                        0.0
                    }
                })
                .fold(0.0, f64::max),
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Seg {
    a: P,
    b: P,
    id: ObstacleId,
}

#[derive(Debug, Clone, Copy)]
struct Circ {
    c: P,
    r: f64,
    id: ObstacleId,
}

/// Primitives of one outline (segments and circles), in some frame.
#[derive(Debug, Clone, Default)]
struct Prims {
    segs: Vec<Seg>,
    circs: Vec<Circ>,
}

impl Prims {
    fn push_outline(&mut self, outline: &Outline, id: ObstacleId) {
        match outline {
            Outline::Polygon(v) => {
                for i in 0..v.len() {
                    let (a, b) = (v[i], v[(i + 1) % v.len()]);
                    self.segs.push(Seg { a, b, id });
                }
            }
            Outline::Circle { centre, radius } => self.circs.push(Circ {
                c: *centre,
                r: *radius,
                id,
            }),
        }
    }

    fn bounds(&self) -> Option<Aabb> {
        let mut bb: Option<Aabb> = None;
        let mut add = |b: Aabb| bb = Some(bb.map_or(b, |x| x.union(b)));
        for s in &self.segs {
            add(Aabb::of_segment(s.a, s.b));
        }
        for c in &self.circs {
            add(Aabb::around(c.c, c.r));
        }
        bb
    }
}

/// The footprint placed in the world, for clearance queries.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Placed<'a> {
    /// A polygon, vertices in world coordinates.
    Polygon(&'a [P]),
    /// A circle.
    Circle(P, f64),
}

impl Placed<'_> {
    fn shift(self, d: P, buf: &mut Vec<P>) -> Placed<'_> {
        match self {
            Placed::Polygon(v) => {
                buf.clear();
                buf.extend(v.iter().map(|&p| p - d));
                Placed::Polygon(buf)
            }
            Placed::Circle(c, r) => Placed::Circle(c - d, r),
        }
    }
}

/// The nearest ray hit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Hit {
    /// Distance along the ray, metres.
    pub distance: f64,
    /// Unit surface normal at the hit, facing the ray's origin.
    pub normal: P,
    /// What was hit.
    pub id: ObstacleId,
}

/// Result of a clearance query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Clearance {
    /// Gap between footprint and nearest obstacle, metres; ≤ 0 means
    /// overlap; capped at the query's look-ahead.
    pub distance: f64,
    /// The nearest obstacle within the look-ahead and the point of it
    /// nearest the footprint's reference point.
    pub nearest: Option<(ObstacleId, P)>,
}

#[derive(Debug, Clone)]
struct Grid {
    origin: P,
    cell: f64,
    nx: usize,
    ny: usize,
    /// CSR layout: items of cell k are `items[starts[k]..starts[k + 1]]`.
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl Grid {
    fn cell_range(&self, bb: &Aabb) -> (usize, usize, usize, usize) {
        let fx = |x: f64| {
            ((x - self.origin.x) / self.cell)
                .floor()
                .clamp(0.0, (self.nx - 1) as f64) as usize
        };
        let fy = |y: f64| {
            ((y - self.origin.y) / self.cell)
                .floor()
                .clamp(0.0, (self.ny - 1) as f64) as usize
        };
        (fx(bb.min.x), fx(bb.max.x), fy(bb.min.y), fy(bb.max.y))
    }
}

#[derive(Debug, Clone)]
struct MovingBody {
    prims: Prims,
    bounds: Aabb,
    motion: Motion,
}

/// The compiled true world.
#[derive(Debug, Clone)]
pub(crate) struct Scene {
    statics: Prims,
    polygons: Vec<(Vec<P>, ObstacleId)>,
    grid: Grid,
    stamps: Vec<u32>,
    generation: u32,
    candidates: Vec<u32>,
    moving: Vec<MovingBody>,
    offsets: Vec<P>,
    moving_max_speed: f64,
    shift_buf: Vec<P>,
}

impl Scene {
    /// Compile a world from its walls (a closed polygon, or empty), the
    /// area the grid must cover, static obstacles and moving obstacles;
    /// `cell` is the grid's cell size in metres.
    pub fn new(
        arena: &[P],
        area: &[P],
        statics: &[(Outline, ObstacleId)],
        moving: &[(Outline, Motion)],
        cell: f64,
    ) -> Scene {
        let mut prims = Prims::default();
        for i in 0..arena.len() {
            let (a, b) = (arena[i], arena[(i + 1) % arena.len()]);
            prims.segs.push(Seg {
                a,
                b,
                id: ObstacleId {
                    kind: ObstacleKind::Wall,
                    index: i,
                },
            });
        }
        let mut polygons = Vec::new();
        for (outline, id) in statics {
            prims.push_outline(outline, *id);
            if let Outline::Polygon(v) = outline {
                polygons.push((v.clone(), *id));
            }
        }
        let mut moving_bodies = Vec::new();
        for (index, (outline, motion)) in moving.iter().enumerate() {
            let mut p = Prims::default();
            let id = ObstacleId {
                kind: ObstacleKind::Moving,
                index,
            };
            p.push_outline(outline, id);
            let bounds = p.bounds().unwrap_or(Aabb::around(P::ZERO, 0.0));
            moving_bodies.push(MovingBody {
                prims: p,
                bounds,
                motion: motion.clone(),
            });
        }
        let cell = if cell > 0.0 && cell.is_finite() {
            cell
        } else {
            0.5
        };
        let mut bounds = prims.bounds().unwrap_or(Aabb::around(P::ZERO, 1.0));
        for &p in area {
            bounds.grow_to(p);
        }
        let bounds = bounds.inflate(cell);
        let nx = (((bounds.max.x - bounds.min.x) / cell).ceil() as usize).clamp(1, 1024);
        let ny = (((bounds.max.y - bounds.min.y) / cell).ceil() as usize).clamp(1, 1024);
        let mut grid = Grid {
            origin: bounds.min,
            cell,
            nx,
            ny,
            starts: vec![0; nx * ny + 1],
            items: Vec::new(),
        };
        let item_boxes: Vec<Aabb> = prims
            .segs
            .iter()
            .map(|s| Aabb::of_segment(s.a, s.b))
            .chain(prims.circs.iter().map(|c| Aabb::around(c.c, c.r)))
            .collect();
        // Two passes: count, then fill.
        let mut counts = vec![0u32; nx * ny];
        for bb in &item_boxes {
            let (x0, x1, y0, y1) = grid.cell_range(bb);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    counts[y * nx + x] += 1;
                }
            }
        }
        for (k, count) in counts.iter().enumerate() {
            grid.starts[k + 1] = grid.starts[k] + count;
        }
        grid.items = vec![0; grid.starts[nx * ny] as usize];
        let mut fill = grid.starts.clone();
        for (i, bb) in item_boxes.iter().enumerate() {
            let (x0, x1, y0, y1) = grid.cell_range(bb);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let k = y * nx + x;
                    grid.items[fill[k] as usize] = i as u32;
                    fill[k] += 1;
                }
            }
        }
        let n_items = item_boxes.len();
        let moving_max_speed = moving_bodies
            .iter()
            .map(|m| m.motion.max_speed())
            .fold(0.0, f64::max);
        let offsets = vec![P::ZERO; moving_bodies.len()];
        Scene {
            statics: prims,
            polygons,
            grid,
            stamps: vec![0; n_items],
            generation: 0,
            candidates: Vec::with_capacity(64),
            moving: moving_bodies,
            offsets,
            moving_max_speed,
            shift_buf: Vec::new(),
        }
    }

    /// Move the moving obstacles to where they are at time `t`.
    pub fn set_time(&mut self, t: f64) {
        for (o, m) in self.offsets.iter_mut().zip(&self.moving) {
            *o = m.motion.offset(t);
        }
    }

    /// Fastest moving obstacle's speed, m/s.
    pub fn moving_max_speed(&self) -> f64 {
        self.moving_max_speed
    }

    /// Number of moving obstacles.
    pub fn moving_count(&self) -> usize {
        self.moving.len()
    }

    /// Is `p` inside a static polygonal obstacle? (Start-pose check.)
    pub fn inside_static_polygon(&self, p: P) -> Option<ObstacleId> {
        self.polygons
            .iter()
            .find(|(v, _)| geo::point_in_polygon(p, v))
            .map(|(_, id)| *id)
            .or_else(|| {
                self.statics
                    .circs
                    .iter()
                    .find(|c| (p - c.c).length_squared() < c.r * c.r)
                    .map(|c| c.id)
            })
    }

    /// Collect the static primitives whose cells overlap `bb` into the
    /// candidate buffer.
    fn gather(&mut self, bb: &Aabb) {
        self.candidates.clear();
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamps.iter_mut().for_each(|s| *s = 0);
            self.generation = 1;
        }
        let (x0, x1, y0, y1) = self.grid.cell_range(bb);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let k = y * self.grid.nx + x;
                let (s, e) = (
                    self.grid.starts[k] as usize,
                    self.grid.starts[k + 1] as usize,
                );
                for &item in &self.grid.items[s..e] {
                    let st = &mut self.stamps[item as usize];
                    if *st != self.generation {
                        *st = self.generation;
                        self.candidates.push(item);
                    }
                }
            }
        }
    }

    /// Prepare for several rays that all stay inside `bb`.
    pub fn prepare_rays(&mut self, bb: &Aabb) {
        self.gather(bb);
    }

    /// Nearest hit of the ray `o + t·d` (d unit, `t ≤ max`) among the
    /// primitives gathered by the last [`Scene::prepare_rays`] (the ray must
    /// lie inside that box) and the moving obstacles.
    pub fn cast_prepared(&self, o: P, d: P, max: f64) -> Option<Hit> {
        // Find the nearest primitive by distance alone; work out the normal
        // of the winner only.
        #[derive(Clone, Copy)]
        enum Won {
            Seg(Seg),
            Circ(Circ, P),
        }
        let mut best: Option<(f64, Won)> = None;
        let mut reach = max;
        let nseg = self.statics.segs.len();
        for &item in &self.candidates {
            let item = item as usize;
            if item < nseg {
                let s = self.statics.segs[item];
                if let Some(t) = geo::ray_segment_t(o, d, reach, s.a, s.b) {
                    if t < reach || best.is_none() {
                        reach = t;
                        best = Some((t, Won::Seg(s)));
                    }
                }
            } else {
                let c = self.statics.circs[item - nseg];
                if let Some(t) = geo::ray_circle_t(o, d, reach, c.c, c.r) {
                    if t < reach || best.is_none() {
                        reach = t;
                        best = Some((t, Won::Circ(c, P::ZERO)));
                    }
                }
            }
        }
        for (m, &off) in self.moving.iter().zip(&self.offsets) {
            let ol = o - off;
            for s in &m.prims.segs {
                if let Some(t) = geo::ray_segment_t(ol, d, reach, s.a, s.b) {
                    if t < reach || best.is_none() {
                        reach = t;
                        best = Some((t, Won::Seg(*s)));
                    }
                }
            }
            for c in &m.prims.circs {
                if let Some(t) = geo::ray_circle_t(ol, d, reach, c.c, c.r) {
                    if t < reach || best.is_none() {
                        reach = t;
                        best = Some((t, Won::Circ(*c, off)));
                    }
                }
            }
        }
        best.map(|(t, won)| match won {
            Won::Seg(s) => Hit {
                distance: t,
                normal: geo::segment_normal(d, s.a, s.b),
                id: s.id,
            },
            Won::Circ(c, off) => Hit {
                distance: t,
                normal: (o + d * t - off - c.c) * (1.0 / c.r),
                id: c.id,
            },
        })
    }

    /// Nearest hit of one ray, gathering its own candidates.
    pub fn cast(&mut self, o: P, d: P, max: f64) -> Option<Hit> {
        let bb = Aabb::of_segment(o, o + d * max);
        self.gather(&bb);
        self.cast_prepared(o, d, max)
    }

    /// Gap between the placed footprint (reference point `centre`, bounding
    /// radius `radius`) and the nearest obstacle, looking at most
    /// `lookahead` metres out.
    pub fn clearance(
        &mut self,
        fp: Placed<'_>,
        centre: P,
        radius: f64,
        lookahead: f64,
    ) -> Clearance {
        let bb = Aabb::around(centre, radius + lookahead);
        self.gather(&bb);
        let mut best = Clearance {
            distance: lookahead,
            nearest: None,
        };
        let nseg = self.statics.segs.len();
        for i in 0..self.candidates.len() {
            let item = self.candidates[i] as usize;
            let (d, id, near) = if item < nseg {
                let s = self.statics.segs[item];
                (
                    gap_to_segment(fp, s.a, s.b),
                    s.id,
                    geo::closest_on_segment(centre, s.a, s.b),
                )
            } else {
                let c = self.statics.circs[item - nseg];
                let toward = c.c - centre;
                let near = c.c - toward * (c.r / toward.length().max(1e-12));
                (gap_to_circle(fp, c.c, c.r), c.id, near)
            };
            if d < best.distance {
                best = Clearance {
                    distance: d,
                    nearest: Some((id, near)),
                };
            }
        }
        let mut buf = std::mem::take(&mut self.shift_buf);
        for (m, &off) in self.moving.iter().zip(&self.offsets) {
            if !m.bounds.translate(off).overlaps(&bb) {
                continue;
            }
            let local = fp.shift(off, &mut buf);
            let cl = centre - off;
            for s in &m.prims.segs {
                let d = gap_to_segment(local, s.a, s.b);
                if d < best.distance {
                    best = Clearance {
                        distance: d,
                        nearest: Some((s.id, geo::closest_on_segment(cl, s.a, s.b) + off)),
                    };
                }
            }
            for c in &m.prims.circs {
                let d = gap_to_circle(local, c.c, c.r);
                if d < best.distance {
                    let toward = c.c - cl;
                    let near = c.c - toward * (c.r / toward.length().max(1e-12));
                    best = Clearance {
                        distance: d,
                        nearest: Some((c.id, near + off)),
                    };
                }
            }
        }
        self.shift_buf = buf;
        best
    }
}

/// Gap between a placed footprint and segment `ab` (0 on contact/overlap).
fn gap_to_segment(fp: Placed<'_>, a: P, b: P) -> f64 {
    match fp {
        Placed::Circle(c, r) => geo::point_segment_dist2(c, a, b).sqrt() - r,
        Placed::Polygon(v) => {
            if geo::point_in_polygon(a, v) {
                return 0.0;
            }
            let mut best = f64::INFINITY;
            let n = v.len();
            for i in 0..n {
                let d = geo::segment_segment_dist(v[i], v[(i + 1) % n], a, b);
                if d < best {
                    best = d;
                    if best == 0.0 {
                        break;
                    }
                }
            }
            best
        }
    }
}

/// Gap between a placed footprint and the circle (c, r) (≤ 0 on overlap).
fn gap_to_circle(fp: Placed<'_>, c: P, r: f64) -> f64 {
    match fp {
        Placed::Circle(fc, fr) => (fc - c).length() - fr - r,
        Placed::Polygon(v) => {
            if geo::point_in_polygon(c, v) {
                return -r;
            }
            let n = v.len();
            let mut best = f64::INFINITY;
            for i in 0..n {
                best = best.min(geo::point_segment_dist2(c, v[i], v[(i + 1) % n]));
            }
            best.sqrt() - r
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: f64, y0: f64, s: f64) -> Outline {
        Outline::Polygon(vec![
            P::new(x0, y0),
            P::new(x0 + s, y0),
            P::new(x0 + s, y0 + s),
            P::new(x0, y0 + s),
        ])
    }

    fn arena() -> Vec<P> {
        vec![
            P::new(0.0, 0.0),
            P::new(10.0, 0.0),
            P::new(10.0, 10.0),
            P::new(0.0, 10.0),
        ]
    }

    fn id(kind: ObstacleKind, index: usize) -> ObstacleId {
        ObstacleId { kind, index }
    }

    #[test]
    fn grid_cast_agrees_with_brute_force() {
        let mut statics = Vec::new();
        for i in 0..30 {
            let x = 0.5 + (i % 6) as f64 * 1.5;
            let y = 0.5 + (i / 6) as f64 * 1.8;
            if i % 3 == 0 {
                statics.push((
                    Outline::Circle {
                        centre: P::new(x + 0.2, y + 0.2),
                        radius: 0.25,
                    },
                    id(ObstacleKind::Known, i),
                ));
            } else {
                statics.push((square(x, y, 0.4), id(ObstacleKind::Unmapped, i)));
            }
        }
        let mut fine = Scene::new(&arena(), &[], &statics, &[], 0.3);
        let mut coarse = Scene::new(&arena(), &[], &statics, &[], 100.0);
        for k in 0..500 {
            let o = P::new(0.1 + (k as f64 * 0.37) % 9.8, 0.1 + (k as f64 * 0.73) % 9.8);
            let d = P::from_angle(k as f64 * 0.1);
            let a = fine.cast(o, d, 3.0);
            let b = coarse.cast(o, d, 3.0);
            assert_eq!(a.map(|h| h.id), b.map(|h| h.id), "ray {k}");
            if let (Some(a), Some(b)) = (a, b) {
                assert!((a.distance - b.distance).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn clearance_to_a_box() {
        let statics = vec![(square(2.0, -0.5, 1.0), id(ObstacleKind::Known, 0))];
        let arena = vec![
            P::new(-5.0, -5.0),
            P::new(5.0, -5.0),
            P::new(5.0, 5.0),
            P::new(-5.0, 5.0),
        ];
        let mut s = Scene::new(&arena, &[], &statics, &[], 0.5);
        let fp = [
            P::new(0.5, -0.2),
            P::new(0.5, 0.2),
            P::new(-0.5, 0.2),
            P::new(-0.5, -0.2),
        ];
        let c = s.clearance(Placed::Polygon(&fp), P::ZERO, 0.6, 2.0);
        assert!((c.distance - 1.5).abs() < 1e-12);
        assert_eq!(c.nearest.unwrap().0, id(ObstacleKind::Known, 0));
        let far = s.clearance(Placed::Polygon(&fp), P::ZERO, 0.6, 0.5);
        assert_eq!(far.distance, 0.5, "capped at the look-ahead");
        let c = s.clearance(
            Placed::Circle(P::new(1.9, 0.0), 0.2),
            P::new(1.9, 0.0),
            0.2,
            1.0,
        );
        assert!(c.distance <= 0.0);
    }

    #[test]
    fn small_obstacle_inside_footprint_is_overlap() {
        let statics = vec![(square(-0.01, -0.01, 0.02), id(ObstacleKind::Unmapped, 0))];
        let mut s = Scene::new(&arena(), &[], &statics, &[], 0.5);
        let fp = [
            P::new(0.5, -0.2),
            P::new(0.5, 0.2),
            P::new(-0.5, 0.2),
            P::new(-0.5, -0.2),
        ];
        assert_eq!(
            s.clearance(Placed::Polygon(&fp), P::ZERO, 0.6, 1.0)
                .distance,
            0.0
        );
    }

    #[test]
    fn moving_obstacle_follows_its_motion() {
        let moving = vec![(
            Outline::Circle {
                centre: P::new(5.0, 2.0),
                radius: 0.2,
            },
            Motion::Velocity(P::new(0.0, 1.0)),
        )];
        let mut s = Scene::new(&arena(), &[], &[], &moving, 0.5);
        s.set_time(3.0);
        let h = s.cast(P::new(1.0, 5.0), P::new(1.0, 0.0), 8.0).unwrap();
        assert_eq!(h.id.kind, ObstacleKind::Moving);
        assert!((h.distance - 3.8).abs() < 1e-12);
    }

    #[test]
    fn knot_motion_interpolates_and_loops() {
        let m = Motion::Knots {
            knots: vec![
                (0.0, P::new(0.0, 0.0)),
                (2.0, P::new(2.0, 0.0)),
                (4.0, P::new(0.0, 0.0)),
            ],
            periodic: true,
        };
        assert_eq!(m.offset(1.0), P::new(1.0, 0.0));
        assert_eq!(m.offset(5.0), P::new(1.0, 0.0));
        assert!((m.max_speed() - 1.0).abs() < 1e-12);
        let once = Motion::Knots {
            knots: vec![(0.0, P::new(0.0, 0.0)), (2.0, P::new(2.0, 0.0))],
            periodic: false,
        };
        assert_eq!(once.offset(9.0), P::new(2.0, 0.0));
    }
}
