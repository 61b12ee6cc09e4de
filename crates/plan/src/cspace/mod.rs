//! The configuration space: the known obstacles grown by the robot's
//! radius plus a safety margin, merged where the robot could not pass
//! between them, and the arena walls — so the robot can be planned for as
//! a point (thesis ch. 3 §3.2, ch. 5 §3, fig. 9).
//!
//! # What is built
//!
//! * **Growth.** Every known obstacle is grown by `d = radius + margin`: a
//!   true offset (Minkowski sum with a disc) whose rounded corners are
//!   polygon segments placed so that the grown obstacle contains every
//!   point within `d` of the obstacle and none farther than
//!   `d + chord_error` ([`fuzzynav_geom::grow`]). Circles can instead use
//!   the thesis's eight-point extent (appendix C, `calc_circle_extent`), an
//!   octagon with its corners on the grown circle — it cuts inside the true
//!   offset by up to 7.6 % of the grown radius, as the thesis's did.
//! * **Merging.** Grown obstacles that overlap or are within `merge_gap` of
//!   each other are joined into one (a morphological closing by half the
//!   gap, which bridges the gap and fills notches narrower than it),
//!   repeatedly until no two are that close. Each result lists the ids of
//!   the source obstacles it came from ([`GrownObstacle::sources`]).
//! * **Walls.** With `arena.walls`, the walls grown by `d` leave the
//!   rectangle [`ConfigSpace::free_bounds`] for the robot's centre. Walls are
//!   not merged with obstacles: an obstacle bridged to two walls would turn
//!   the arena into a polygon with a hole; the free-space queries are exact
//!   either way, and [`ConfigSpace::nearest_obstacle`] reports walls.
//!
//! # Queries and their convention
//!
//! Grown obstacles are **open** sets: a point on a grown outline is free,
//! and a segment may touch or slide along an outline (shortest paths do)
//! but never pass through an interior. The free bounds are closed. Since
//! the outline is already `radius + margin` from the real obstacle,
//! touching it is safe.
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
        }
    }

    /// How far obstacles are grown: radius + margin.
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
}

/// One obstacle of the configuration space.
#[derive(Debug, Clone, PartialEq)]
pub struct GrownObstacle {
    /// The grown (and possibly merged) outline, counter-clockwise.
    pub polygon: Polygon,
    /// Ids of the known obstacles it was grown from, sorted; more than
    /// one when obstacles were merged.
    pub sources: Vec<String>,
}

impl GrownObstacle {
    /// Whether it came from more than one known obstacle.
    pub fn is_merged(&self) -> bool {
        self.sources.len() > 1
    }

    /// A label for messages: the source ids joined by `+`.
    pub fn label(&self) -> String {
        self.sources.join("+")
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
    free: Rect,
    settings: CSpaceSettings,
    chord_error: f64,
    grid: index::Grid,
}

impl ConfigSpace {
    /// The configuration space of a scenario's known obstacles and arena.
    pub fn from_scenario(s: &Scenario) -> Result<ConfigSpace, CSpaceError> {
        ConfigSpace::new(&s.known, &s.arena, &CSpaceSettings::from_scenario(s))
    }

    /// Grow and merge `known` inside `arena`.
    pub fn new(
        known: &[Obstacle],
        arena: &Arena,
        settings: &CSpaceSettings,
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
        let mut pieces = Vec::new();
        for o in known {
            for polygon in build::grow_one(o, settings)? {
                pieces.push(GrownObstacle {
                    polygon,
                    sources: vec![o.id.clone()],
                });
            }
        }
        let obstacles = build::merge(pieces, settings)?;
        let bounds = arena.bounds();
        let free = if arena.walls {
            let g = Vec2::new(d, d);
            Rect::from_corners(bounds.min + g, (bounds.max - g).max(bounds.min + g))
        } else {
            bounds
        };
        let grid = index::Grid::new(bounds, &obstacles);
        Ok(ConfigSpace {
            obstacles,
            arena: bounds,
            walls: arena.walls,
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

    /// The settings it was built with.
    pub fn settings(&self) -> &CSpaceSettings {
        &self.settings
    }

    /// How far obstacles were grown (robot radius + margin).
    pub fn growth(&self) -> f64 {
        self.settings.growth()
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
    /// free). The robot's surface is then about `clearance + margin` from
    /// the nearest known obstacle.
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
