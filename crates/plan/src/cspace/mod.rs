//! The configuration space: the known obstacles grown by the robot's
//! radius plus a safety margin (less where a passage needs the room),
//! merged where the robot could not pass between them, and the arena walls — so the robot can be planned for as
//! a point (thesis ch. 3 §3.2, ch. 5 §3, fig. 9).
//!
//! # What is built
//!
//! * **Growth.** Every known obstacle is grown by the robot radius `r` plus
//!   a margin of at most `m`: a true offset (Minkowski sum with a disc)
//!   whose rounded corners are polygon segments placed so that the grown
//!   obstacle contains every point within the growth of the obstacle and
//!   none farther than that plus the chord error
//!   ([`fuzzynav_geom::grow`]). Circles can instead use the thesis's
//!   eight-point extent (appendix C, `calc_circle_extent`), an octagon with
//!   its corners on the grown circle — it cuts inside the true offset by up
//!   to 7.6 % of the grown radius, as the thesis's did.
//! * **Adaptive margin** (the default, [`CSpaceSettings::adaptive`]). The
//!   radius is never given up; the margin is. For each pair of obstacles
//!   (and obstacle and wall) the *spare room* is their gap less the
//!   robot's diameter and the outlines' chord errors; where it is positive
//!   but too small for full margins, both keep
//!   `min(m, (spare − band) / 2)` with the band left free
//!   `max(spare / 2, min(merge_gap, spare))`, and each obstacle keeps the
//!   smallest margin its pairs allow ([`GrownObstacle::growth`]). Points to
//!   keep free (start, way-points: [`ConfigSpace::with_free_points`]) with
//!   the robot's clearance limit the margins round them the same way.
//!   Why this never closes a passage the robot fits through: any free
//!   point of the bare robot (radius only) retracts onto the obstacles'
//!   Voronoi diagram without losing clearance, and a Voronoi point `δ > r`
//!   from obstacles `i` and `j` has `gap(i, j) ≤ 2δ`, so each margin there
//!   is at most `(δ − r) / 2`: the point stays free. Chord errors are made
//!   finer (down to 10 µm) near tight passages so the polygons' corners do
//!   not eat the band. See `docs/planners.md` for the measurements.
//! * **Merging.** Adaptive: obstacles the robot cannot pass between (bare
//!   growths overlapping) or whose grown outlines touch are joined into
//!   the union of their outlines, keeping the free holes the union walls
//!   in as [`GrownObstacle::pockets`]. Thesis construction (`adaptive =
//!   false`): full margin everywhere, and grown obstacles that overlap or
//!   are within `merge_gap` of each other are joined into one (a
//!   morphological closing by half the gap, which bridges the gap and
//!   fills notches narrower than it), repeatedly until no two are that
//!   close. Each result lists the ids of the source obstacles it came from
//!   ([`GrownObstacle::sources`]).
//! * **Walls.** With `arena.walls`, the walls grown by the radius plus
//!   their own margin (adapting like an obstacle's,
//!   [`ConfigSpace::wall_growth`]) leave the rectangle
//!   [`ConfigSpace::free_bounds`] for the robot's centre. Walls are
//!   not merged with obstacles: an obstacle bridged to two walls would turn
//!   the arena into a polygon with a hole; the free-space queries are exact
//!   either way, and [`ConfigSpace::nearest_obstacle`] reports walls.
//!
//! # Queries and their convention
//!
//! Grown obstacles are **open** sets: a point on a grown outline is free,
//! and a segment may touch or slide along an outline (shortest paths do)
//! but never pass through an interior. The free bounds are closed. Since
//! the outline is at least the radius from the real obstacle, touching it
//! is safe.
//!
//! Point and segment queries use a uniform grid holding the obstacle edges
//! per cell, so a segment query costs in proportion to the cells the
//! segment crosses; orientation tests are exact (a float filter backed by
//! adaptive-precision arithmetic). See `docs/benchmarks/cspace.md`.
//!
//! # Example
//!
//! ```
//! use fuzzynav_plan::cspace::ConfigSpace;
//! use fuzzynav_world::Scenario;
//! use fuzzynav_geom::Vec2;
//!
//! let s = Scenario::from_toml_str(r#"
//! goal = [4.0, 2.0]
//! [arena]
//! width = 5.0
//! height = 4.0
//! [robot]
//! start = { x = 0.5, y = 2.0 }
//! radius = 0.2
//! [planner]
//! margin = 0.05
//! [[known]]
//! id = "a"
//! rectangle = { center = [2.5, 1.0], size = [0.4, 1.6] }
//! [[known]]
//! id = "b"
//! rectangle = { center = [2.5, 3.0], size = [0.4, 1.6] }
//! "#, "doc.toml").unwrap();
//! let cs = ConfigSpace::from_scenario(&s).unwrap();
//! // The 0.4 m gap between a and b is narrower than the robot (0.5 m grown):
//! // the grown obstacles overlap and are merged into one.
//! assert_eq!(cs.obstacles().len(), 1);
//! assert_eq!(cs.obstacles()[0].sources, ["a", "b"]);
//! assert!(!cs.is_segment_free(s.start().position(), s.goal()));
//! // 0.55 m from the grown obstacles (within the chord error), 1.25 m
//! // from the grown west wall.
//! let p = Vec2::new(1.5, 1.0);
//! assert!(cs.is_point_free(p));
//! assert!((cs.clearance(p) - 0.55).abs() <= cs.chord_error());
//! ```

mod build;
mod index;
mod margin;
#[cfg(test)]
mod tests;

use fuzzynav_geom::{GeomError, Polygon, Rect, Segment, Vec2};
use fuzzynav_world::{Arena, CircleGrowth, Obstacle, Scenario};
use thiserror::Error;

/// How to build a configuration space.
#[derive(Debug, Clone, PartialEq)]
pub struct CSpaceSettings {
    /// Radius of the circle enclosing the robot, metres.
    pub robot_radius: f64,
    /// Safety margin added to the radius, metres.
    pub margin: f64,
    /// Grown obstacles closer than this are merged, metres (thesis: ε).
    pub merge_gap: f64,
    /// Largest outward error of rounded corners, metres.
    pub chord_error: f64,
    /// True offset or the thesis's octagon for circles.
    pub circle_growth: CircleGrowth,
    /// Whether the margin adapts to the room there is (the default; see
    /// the module docs). `false`: the thesis's construction, the full
    /// margin everywhere and grown obstacles closer than `merge_gap`
    /// merged.
    pub adaptive: bool,
}

impl CSpaceSettings {
    /// The settings a scenario asks for (robot radius, `[planner]` table).
    pub fn from_scenario(s: &Scenario) -> CSpaceSettings {
        CSpaceSettings {
            robot_radius: s.robot.radius,
            margin: s.planner.margin,
            merge_gap: s.planner.merge_gap,
            chord_error: s.planner.chord_error,
            circle_growth: s.planner.circle_growth,
            adaptive: s.planner.adaptive_margin,
        }
    }

    /// How far obstacles are grown at most: radius + margin (with an
    /// adaptive margin, obstacles beside narrow passages are grown less,
    /// down to the radius).
    pub fn growth(&self) -> f64 {
        self.robot_radius + self.margin
    }
}

/// Why a configuration space could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CSpaceError {
    /// Growing or merging an obstacle produced invalid geometry.
    #[error("growing obstacle `{id}` failed: {source}")]
    Geometry {
        /// The obstacle (or `a+b` for a merge).
        id: String,
        /// What went wrong.
        #[source]
        source: GeomError,
    },
    /// A setting is out of range.
    #[error("invalid configuration-space setting: {0}")]
    Settings(String),
    /// Growing an obstacle gave no outline at all (too thin, or too large
    /// for the clipper's grid): refused rather than silently planned
    /// through. Scenario validation keeps such obstacles out.
    #[error("growing obstacle `{id}` gave no outline: it is too thin or too large to grow")]
    Vanished {
        /// The obstacle.
        id: String,
    },
}

/// One obstacle of the configuration space.
#[derive(Debug, Clone, PartialEq)]
pub struct GrownObstacle {
    /// The grown (and possibly merged) outline, counter-clockwise.
    pub polygon: Polygon,
    /// Ids of the known obstacles it was grown from, sorted; more than
    /// one when obstacles were merged.
    pub sources: Vec<String>,
    /// How far its sources were grown (robot radius plus the margin they
    /// kept; the smallest among them when merged), metres.
    pub growth: f64,
    /// Free regions the merged outline walls in on every side (holes of
    /// the union). They are unreachable from outside, so the outline is
    /// solid for planning; they are kept so a start or goal in one is
    /// reported as walled in, not as inside an obstacle. Empty in the
    /// thesis's construction.
    pub pockets: Vec<Polygon>,
}

/// How many source ids a label lists before it abbreviates.
pub const LABEL_IDS: usize = 3;

/// `a, b, c` for up to [`LABEL_IDS`] ids, `a, b, c, …` beyond.
fn id_list(ids: &[String], sep: &str) -> String {
    let mut out = ids
        .iter()
        .take(LABEL_IDS)
        .map(String::as_str)
        .collect::<Vec<_>>()
        .join(sep);
    if ids.len() > LABEL_IDS {
        out.push_str(sep);
        out.push('…');
    }
    out
}

/// A short name for a group of ids: `a+b+c`, or `412 obstacles (c0, c1,
/// c10, …)` for more than [`LABEL_IDS`].
pub(crate) fn short_list(ids: &[String]) -> String {
    if ids.len() <= LABEL_IDS {
        ids.join("+")
    } else {
        format!("{} obstacles ({})", ids.len(), id_list(ids, ", "))
    }
}

impl GrownObstacle {
    /// Whether it came from more than one known obstacle.
    pub fn is_merged(&self) -> bool {
        self.sources.len() > 1
    }

    /// A label: the source ids joined by `+` (`desk+cabinet`); for more
    /// than [`LABEL_IDS`] sources the first few and the count
    /// (`c0+c1+c10+… (412 obstacles)`), so messages stay readable however
    /// much was merged.
    pub fn label(&self) -> String {
        if self.sources.len() <= LABEL_IDS {
            self.sources.join("+")
        } else {
            format!(
                "{} ({} obstacles)",
                id_list(&self.sources, "+"),
                self.sources.len()
            )
        }
    }

    /// How messages name it: ``obstacle `crate` ``, ``merged obstacle of 2
    /// (`desk`, `cabinet`)``, or `merged obstacle of 412 (`c0`, `c1`, `c10`,
    /// …)` — never more than [`LABEL_IDS`] ids.
    pub fn describe(&self) -> String {
        match self.sources.as_slice() {
            [one] => format!("obstacle `{one}`"),
            ids => {
                let quoted: Vec<String> = ids
                    .iter()
                    .take(LABEL_IDS + 1)
                    .map(|i| format!("`{i}`"))
                    .collect();
                let mut list = quoted[..quoted.len().min(LABEL_IDS)].join(", ");
                if ids.len() > LABEL_IDS {
                    list.push_str(", …");
                }
                format!("merged obstacle of {} ({list})", ids.len())
            }
        }
    }
}

/// One of the four arena walls.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wall {
    /// y = 0.
    South,
    /// x = width.
    East,
    /// y = height.
    North,
    /// x = 0.
    West,
}

/// What [`ConfigSpace::nearest_obstacle`] found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Nearby {
    /// Grown obstacle number `i` of [`ConfigSpace::obstacles`].
    Obstacle(usize),
    /// A grown arena wall.
    Wall(Wall),
}

/// The nearest grown obstacle or wall to a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nearest {
    /// Which one.
    pub what: Nearby,
    /// Distance from the point to its grown outline (0 when inside).
    pub distance: f64,
    /// The nearest point of that outline.
    pub point: Vec2,
}

/// The configuration space (see the module docs).
#[derive(Debug, Clone)]
pub struct ConfigSpace {
    obstacles: Vec<GrownObstacle>,
    arena: Rect,
    walls: bool,
    wall_growth: [f64; 4],
    separated: bool,
    free: Rect,
    settings: CSpaceSettings,
    chord_error: f64,
    grid: index::Grid,
}

impl ConfigSpace {
    /// The configuration space of a scenario's known obstacles and arena;
    /// with an adaptive margin its start and way-points are kept free
    /// where they have the robot's clearance
    /// ([`ConfigSpace::with_free_points`]).
    pub fn from_scenario(s: &Scenario) -> Result<ConfigSpace, CSpaceError> {
        let mut points = vec![s.start().position()];
        points.extend_from_slice(&s.waypoints);
        ConfigSpace::with_free_points(
            &s.known,
            &s.arena,
            &CSpaceSettings::from_scenario(s),
            &points,
        )
    }

    /// Grow and merge `known` inside `arena`.
    pub fn new(
        known: &[Obstacle],
        arena: &Arena,
        settings: &CSpaceSettings,
    ) -> Result<ConfigSpace, CSpaceError> {
        ConfigSpace::with_free_points(known, arena, settings, &[])
    }

    /// Grow and merge `known` inside `arena`, and with an adaptive margin
    /// let the margin give way round `free_points` (a start, way-points, a
    /// goal): each that is at least the robot radius from every obstacle
    /// and wall is free, with a path out to the rest of the free space.
    /// Without an adaptive margin the points are ignored.
    pub fn with_free_points(
        known: &[Obstacle],
        arena: &Arena,
        settings: &CSpaceSettings,
        free_points: &[Vec2],
    ) -> Result<ConfigSpace, CSpaceError> {
        let d = settings.growth();
        let finite = [
            d,
            settings.merge_gap,
            settings.chord_error,
            arena.width,
            arena.height,
        ]
        .iter()
        .all(|v| v.is_finite());
        if !finite || d < 0.0 || settings.merge_gap < 0.0 || settings.chord_error <= 0.0 {
            return Err(CSpaceError::Settings(format!(
                "growth {d} and merge gap {} must be ≥ 0 and chord error {} > 0",
                settings.merge_gap, settings.chord_error
            )));
        }
        if !(arena.width > 0.0 && arena.height > 0.0) {
            return Err(CSpaceError::Settings("the arena has no area".into()));
        }
        let bounds = arena.bounds();
        let r = settings.robot_radius;
        let (obstacles, walls, separated) = if settings.adaptive {
            let mg = margin::adaptive(known, arena, settings, free_points);
            let mut pieces = Vec::new();
            let mut owner = Vec::new();
            for (i, o) in known.iter().enumerate() {
                let g = r + mg.obstacle[i];
                for polygon in build::grow_one(o, g, mg.chord[i], settings)? {
                    pieces.push(GrownObstacle {
                        polygon,
                        sources: vec![o.id.clone()],
                        growth: g,
                        pockets: Vec::new(),
                    });
                    owner.push(i);
                }
            }
            let (merged, apart) =
                build::merge_touching(pieces, &owner, known.len(), &mg.blocked, &mg.close)?;
            (merged, mg.walls.map(|m| r + m), apart)
        } else {
            let mut pieces = Vec::new();
            for o in known {
                for polygon in build::grow_one(o, d, settings.chord_error, settings)? {
                    pieces.push(GrownObstacle {
                        polygon,
                        sources: vec![o.id.clone()],
                        growth: d,
                        pockets: Vec::new(),
                    });
                }
            }
            // Merging leaves grown obstacles more than the gap apart.
            (
                build::merge(pieces, settings)?,
                [d; 4],
                settings.merge_gap > 0.0,
            )
        };
        let free = if arena.walls {
            let [south, east, north, west] = walls;
            let lo = bounds.min + Vec2::new(west, south);
            Rect::from_corners(lo, (bounds.max - Vec2::new(east, north)).max(lo))
        } else {
            bounds
        };
        let grid = index::Grid::new(bounds, &obstacles);
        Ok(ConfigSpace {
            obstacles,
            arena: bounds,
            walls: arena.walls,
            wall_growth: if arena.walls { walls } else { [0.0; 4] },
            separated,
            free,
            settings: settings.clone(),
            chord_error: fuzzynav_geom::grow::effective_chord_error(d, settings.chord_error),
            grid,
        })
    }

    /// The grown (and merged) obstacles; walls are not among them.
    pub fn obstacles(&self) -> &[GrownObstacle] {
        &self.obstacles
    }

    /// The arena rectangle.
    pub fn arena(&self) -> Rect {
        self.arena
    }

    /// The closed rectangle the robot's centre must stay in: the arena
    /// less the grown walls (the arena itself when it has no walls).
    pub fn free_bounds(&self) -> Rect {
        self.free
    }

    /// Whether the arena edges are walls.
    pub fn has_walls(&self) -> bool {
        self.walls
    }

    /// The grown walls as strips inside the arena (empty without walls),
    /// south, east, north, west — for drawing.
    pub fn wall_strips(&self) -> Vec<(Wall, Rect)> {
        if !self.walls {
            return Vec::new();
        }
        let (a, f) = (self.arena, self.free);
        vec![
            (
                Wall::South,
                Rect::from_corners(a.min, Vec2::new(a.max.x, f.min.y)),
            ),
            (
                Wall::East,
                Rect::from_corners(Vec2::new(f.max.x, a.min.y), a.max),
            ),
            (
                Wall::North,
                Rect::from_corners(Vec2::new(a.min.x, f.max.y), a.max),
            ),
            (
                Wall::West,
                Rect::from_corners(a.min, Vec2::new(f.min.x, a.max.y)),
            ),
        ]
    }

    /// Whether no two grown obstacles touch or overlap (merging joined
    /// every pair that did), so the planners may prune by it
    /// ([`crate::PlanSpace::obstacles_separated`]).
    pub fn obstacles_apart(&self) -> bool {
        self.separated
    }

    /// The settings it was built with.
    pub fn settings(&self) -> &CSpaceSettings {
        &self.settings
    }

    /// How far obstacles were grown at most (robot radius + margin); see
    /// [`GrownObstacle::growth`] for each one's.
    pub fn growth(&self) -> f64 {
        self.settings.growth()
    }

    /// How far each wall was grown (robot radius plus the margin it kept),
    /// south, east, north, west; zeros without walls.
    pub fn wall_growth(&self) -> [f64; 4] {
        self.wall_growth
    }

    /// The chord error achieved (the requested one, unless smaller than
    /// the polygon clipper's finest arc allows).
    pub fn chord_error(&self) -> f64 {
        self.chord_error
    }

    /// Whether the robot's centre may be at `p`: inside the free bounds
    /// and in no grown obstacle's interior.
    pub fn is_point_free(&self, p: Vec2) -> bool {
        self.free.contains(p) && !self.grid.inside_any(p, &self.obstacles)
    }

    /// The grown obstacle whose interior holds `p`, if any.
    pub fn obstacle_at(&self, p: Vec2) -> Option<usize> {
        if !self.arena.contains(p) || !self.grid.inside_any(p, &self.obstacles) {
            return None;
        }
        self.obstacles.iter().position(|o| {
            o.polygon.bounding_box().contains(p)
                && o.polygon.locate(p) == fuzzynav_geom::PointLocation::Inside
        })
    }

    /// Whether the robot's centre can move straight from `a` to `b`: both
    /// in the free bounds and the segment through no grown obstacle's
    /// interior (touching an outline is allowed).
    pub fn is_segment_free(&self, a: Vec2, b: Vec2) -> bool {
        if !(self.free.contains(a) && self.free.contains(b)) {
            return false;
        }
        if a == b {
            return !self.grid.inside_any(a, &self.obstacles);
        }
        self.grid.segment_free(a, b, &self.obstacles)
    }

    /// Grown obstacles the segment touches or passes through, by index.
    pub fn obstacles_on_segment(&self, a: Vec2, b: Vec2) -> Vec<usize> {
        if self.arena.contains(a) && self.arena.contains(b) {
            return self.grid.segment_touches(a, b, &self.obstacles);
        }
        // The index covers the arena only.
        let s = Segment::new(a, b);
        (0..self.obstacles.len())
            .filter(|&k| self.obstacles[k].polygon.intersects_segment(&s))
            .collect()
    }

    /// How far the robot's centre at `p` can move in any direction before
    /// it reaches a grown obstacle or grown wall, metres (0 when `p` is not
    /// free). The robot's surface is then about `clearance` plus the margin
    /// that obstacle kept from it ([`GrownObstacle::growth`] less the
    /// radius).
    pub fn clearance(&self, p: Vec2) -> f64 {
        if !self.is_point_free(p) {
            return 0.0;
        }
        self.nearest_obstacle(p)
            .map_or(f64::INFINITY, |n| n.distance)
    }

    /// The nearest grown obstacle or grown wall to `p` (distance 0 when `p`
    /// is inside one). `None` only for an empty arena without walls.
    pub fn nearest_obstacle(&self, p: Vec2) -> Option<Nearest> {
        let mut best: Option<Nearest> = None;
        if self.walls {
            let f = self.free;
            // Signed distance from p to each grown wall's inner edge
            // (negative: p is in that wall), and the nearest edge point.
            let sides = [
                (
                    Wall::South,
                    p.y - f.min.y,
                    Vec2::new(p.x.clamp(f.min.x, f.max.x), f.min.y),
                ),
                (
                    Wall::East,
                    f.max.x - p.x,
                    Vec2::new(f.max.x, p.y.clamp(f.min.y, f.max.y)),
                ),
                (
                    Wall::North,
                    f.max.y - p.y,
                    Vec2::new(p.x.clamp(f.min.x, f.max.x), f.max.y),
                ),
                (
                    Wall::West,
                    p.x - f.min.x,
                    Vec2::new(f.min.x, p.y.clamp(f.min.y, f.max.y)),
                ),
            ];
            let (w, signed, point) = sides
                .into_iter()
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("four walls");
            best = Some(Nearest {
                what: Nearby::Wall(w),
                distance: signed.max(0.0),
                point: if signed > 0.0 { point } else { p },
            });
        }
        if let Some(b) = best.filter(|b| b.distance > 0.0) {
            // Walled arena, p free of the walls: the nearest obstacle, if
            // nearer than the wall, has an edge inside the arena — use the
            // index. Inside an obstacle, fall through to the scan below.
            if !self.grid.inside_any(p, &self.obstacles) {
                return Some(match self.grid.nearest_edge(p, b.distance) {
                    Some((k, distance, point)) if distance < b.distance => Nearest {
                        what: Nearby::Obstacle(k),
                        distance,
                        point,
                    },
                    _ => b,
                });
            }
        }
        for (k, o) in self.obstacles.iter().enumerate() {
            let bb = o.polygon.bounding_box();
            if best.is_some_and(|b| bb.distance_to_point(p) > b.distance) {
                continue;
            }
            let inside = o.polygon.locate(p) == fuzzynav_geom::PointLocation::Inside;
            let point = if inside {
                p
            } else {
                o.polygon.closest_boundary_point(p)
            };
            let distance = if inside { 0.0 } else { point.distance(p) };
            if best.is_none_or(|b| distance < b.distance) {
                best = Some(Nearest {
                    what: Nearby::Obstacle(k),
                    distance,
                    point,
                });
            }
        }
        best
    }
}
