//! The validated scenario: what the rest of the system reads.

use crate::sim::SimSettings;
use fuzzynav_geom::{Polygon, Pose, Rect, Segment, Shape, Vec2};
use std::collections::BTreeMap;

/// The rectangular arena `[0, width] × [0, height]`, metres.
#[derive(Debug, Clone, PartialEq)]
pub struct Arena {
    /// Extent along x (east), metres.
    pub width: f64,
    /// Extent along y (north), metres.
    pub height: f64,
    /// Whether the arena's edges are walls (obstacles for the planner,
    /// sonar targets and collision surfaces for the simulator).
    pub walls: bool,
}

impl Arena {
    /// The arena as a rectangle.
    pub fn bounds(&self) -> Rect {
        Rect::from_corners(Vec2::ZERO, Vec2::new(self.width, self.height))
    }

    /// Whether `p` lies inside the arena (boundary included).
    pub fn contains(&self, p: Vec2) -> bool {
        self.bounds().contains(p)
    }

    /// Distance from `p` (inside) to the nearest edge of the arena.
    pub fn distance_to_wall(&self, p: Vec2) -> f64 {
        p.x.min(p.y).min(self.width - p.x).min(self.height - p.y)
    }

    /// The four walls as segments, counter-clockwise from the south wall.
    pub fn wall_segments(&self) -> [Segment; 4] {
        let c = self.bounds().corners();
        [
            Segment::new(c[0], c[1]),
            Segment::new(c[1], c[2]),
            Segment::new(c[2], c[3]),
            Segment::new(c[3], c[0]),
        ]
    }
}

/// A static obstacle with the id it has in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Unique id (across known, unmapped and moving obstacles).
    pub id: String,
    /// Outline.
    pub shape: Shape,
}

/// What a moving obstacle does after the start (t = 0).
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// Moves at a constant velocity, m/s, for ever.
    Constant {
        /// Velocity, m/s.
        velocity: Vec2,
    },
    /// Its centroid visits these points in order at `speed`, starting from
    /// where it is at t = 0.
    Waypoints {
        /// Points to visit (world frame).
        points: Vec<Vec2>,
        /// Speed along the way, m/s.
        speed: f64,
        /// What happens at the last point.
        repeat: Repeat,
    },
}

/// What a way-point mover does after its last point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Repeat {
    /// Stays there.
    Stop,
    /// Goes back to its start and round again.
    Loop,
    /// Retraces its way back, and forth again (ping-pong).
    Reverse,
}

/// An obstacle that moves (never on the planner's map).
#[derive(Debug, Clone, PartialEq)]
pub struct MovingObstacle {
    /// Unique id.
    pub id: String,
    /// Outline at t = 0.
    pub shape: Shape,
    /// How it moves.
    pub motion: Motion,
}

impl MovingObstacle {
    /// How far it has moved from its t = 0 place at time `t` seconds.
    pub fn offset_at(&self, t: f64) -> Vec2 {
        let t = t.max(0.0);
        match &self.motion {
            Motion::Constant { velocity } => *velocity * t,
            Motion::Waypoints {
                points,
                speed,
                repeat,
            } => {
                let start = self.shape.centroid();
                let mut way = Vec::with_capacity(points.len() + 1);
                way.push(start);
                way.extend_from_slice(points);
                if *repeat == Repeat::Loop {
                    way.push(start);
                }
                let legs: Vec<f64> = way.windows(2).map(|w| w[0].distance(w[1])).collect();
                let total: f64 = legs.iter().sum();
                if total <= 0.0 {
                    return Vec2::ZERO;
                }
                let mut s = t * speed;
                match repeat {
                    Repeat::Stop => s = s.min(total),
                    Repeat::Loop => s %= total,
                    Repeat::Reverse => {
                        s %= 2.0 * total;
                        if s > total {
                            s = 2.0 * total - s;
                        }
                    }
                }
                for (i, &l) in legs.iter().enumerate() {
                    if s <= l || i == legs.len() - 1 {
                        let f = if l > 0.0 { (s / l).min(1.0) } else { 1.0 };
                        return way[i].lerp(way[i + 1], f) - start;
                    }
                    s -= l;
                }
                Vec2::ZERO
            }
        }
    }

    /// Its outline at time `t` seconds.
    pub fn shape_at(&self, t: f64) -> Shape {
        self.shape.translated(self.offset_at(t))
    }
}

/// One sensor pod: an ultrasonic, an infrared and a tactile sensor looking
/// the same way (thesis ch. 5 §2). Robot frame: x forward, y left.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorPod {
    /// Name (`left`, `front`, `right`, or `ring3` …).
    pub name: String,
    /// Mounting point in the robot frame, metres.
    pub position: Vec2,
    /// Looking direction relative to the heading, radians CCW.
    pub direction: f64,
    /// Full sonar beam width, radians.
    pub beam_width: f64,
    /// Maximum sonar range, metres.
    pub range: f64,
    /// Range of the infrared proximity detector, metres.
    pub infrared_range: f64,
}

/// The robot: where it starts and what it is like.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// Start pose (heading in radians; degrees in the file).
    pub start: Pose,
    /// Outline in the robot frame (x forward, y left), centred on the
    /// point the pose refers to (midway between the tracks).
    pub footprint: Polygon,
    /// Distance between the centre lines of the tracks, metres.
    pub track_width: f64,
    /// Top speed, m/s.
    pub max_speed: f64,
    /// Top turning rate, rad/s (degrees/s in the file).
    pub max_turn_rate: f64,
    /// Radius of the circle enclosing the robot, used to grow obstacles.
    pub radius: f64,
    /// Sensor pods.
    pub pods: Vec<SensorPod>,
}

impl Robot {
    /// The thesis's Tag robot at `start`, with every default a scenario
    /// file gets when `[robot]` gives only the start: the footprint, track
    /// width, top speed and pods of [`crate::pods`], the turning rate the
    /// tracks allow (2 · speed / track width), and the footprint's
    /// enclosing radius.
    pub fn tag(start: Pose) -> Robot {
        let footprint = crate::pods::tag_footprint();
        let radius = footprint
            .vertices()
            .iter()
            .map(|v| v.length())
            .fold(0.0, f64::max);
        let pods = crate::pods::tag_pods(&footprint);
        Robot {
            start,
            footprint,
            track_width: crate::pods::TAG_TRACK_WIDTH,
            max_speed: crate::pods::TAG_MAX_SPEED,
            max_turn_rate: 2.0 * crate::pods::TAG_MAX_SPEED / crate::pods::TAG_TRACK_WIDTH,
            radius,
            pods,
        }
    }

    /// The footprint placed at `pose` in the world.
    pub fn footprint_at(&self, pose: &Pose) -> Polygon {
        self.footprint
            .rotated_about(Vec2::ZERO, pose.theta)
            .translated(pose.position())
    }
}

/// Which planner to run (the planners live in `fuzzynav-plan`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlannerKind {
    /// Warren's method with the thesis's changes (ch. 5 §3).
    Warren,
    /// Shortest paths on the visibility graph of the grown obstacles.
    Visibility,
    /// A* on an occupancy grid.
    Grid,
    /// Theta* (any-angle A*) on an occupancy grid.
    Theta,
    /// Potential field descent.
    Potential,
    /// A* on a quadtree decomposition.
    Quadtree,
}

impl PlannerKind {
    /// Every planner, in the order the docs list them.
    pub const ALL: [PlannerKind; 6] = [
        PlannerKind::Warren,
        PlannerKind::Visibility,
        PlannerKind::Grid,
        PlannerKind::Theta,
        PlannerKind::Potential,
        PlannerKind::Quadtree,
    ];

    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Warren => "warren",
            PlannerKind::Visibility => "visibility",
            PlannerKind::Grid => "grid",
            PlannerKind::Theta => "theta",
            PlannerKind::Potential => "potential",
            PlannerKind::Quadtree => "quadtree",
        }
    }

    /// The planner called `name` (as in files).
    pub fn from_name(name: &str) -> Option<PlannerKind> {
        PlannerKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// Whether the planner finds a path whenever one exists (at its
    /// resolution) and proves it when none does; Warren's method and the
    /// potential field can fail on solvable maps (thesis ch. 5 §3).
    pub fn is_complete(self) -> bool {
        !matches!(self, PlannerKind::Warren | PlannerKind::Potential)
    }
}

impl std::fmt::Display for PlannerKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A planner name that is none of [`PlannerKind::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown planner `{0}` (expected one of warren, visibility, grid, theta, potential, quadtree)"
)]
pub struct UnknownPlanner(pub String);

impl std::str::FromStr for PlannerKind {
    type Err = UnknownPlanner;
    /// Parse a name as typed on a command line: surrounding blanks and
    /// letter case are ignored (files use [`PlannerKind::from_name`], which
    /// is exact).
    fn from_str(s: &str) -> Result<Self, UnknownPlanner> {
        PlannerKind::ALL
            .into_iter()
            .find(|k| k.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| UnknownPlanner(s.to_owned()))
    }
}

/// How circles are grown into configuration-space obstacles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CircleGrowth {
    /// A true offset (a larger circle), approximated by a circumscribed
    /// polygon within the chord error.
    Round,
    /// The thesis's eight-point extent (appendix C, `calc_circle_extent`).
    EightPoint,
}

/// The `[planner]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerSettings {
    /// Which planner.
    pub name: PlannerKind,
    /// Safety margin added to the robot radius when growing obstacles, m.
    pub margin: f64,
    /// Warren's ε: how far beyond an obstacle intermediate goals are pushed, m.
    pub epsilon: f64,
    /// With [`PlannerSettings::adaptive_margin`]: the free width the
    /// margin gives way to keep between grown obstacles where a passage
    /// needs it; without: grown obstacles closer than this are merged into
    /// one (thesis fig. 9), m.
    pub merge_gap: f64,
    /// Whether the margin adapts to the room there is (the default): every
    /// obstacle is grown by the robot radius plus up to `margin`, less
    /// where a passage the robot fits through (or a start or way-point
    /// with the robot's clearance) would otherwise close, and only
    /// obstacles the robot cannot pass between are merged. `false` is the
    /// thesis's construction: the full margin everywhere and grown
    /// obstacles closer than `merge_gap` merged (`planner.adaptive_margin`
    /// in files; see `docs/planners.md`).
    pub adaptive_margin: bool,
    /// Cell size of grid-based planners, m.
    pub resolution: f64,
    /// Largest distance the polygonal approximation of a rounded corner
    /// may stand off the true offset, m.
    pub chord_error: f64,
    /// How circles are grown.
    pub circle_growth: CircleGrowth,
    /// Planner-specific numbers (`[planner.options]`), passed through.
    pub options: BTreeMap<String, f64>,
}

impl PlannerSettings {
    /// Default settings for planner `name`.
    pub fn new(name: PlannerKind) -> PlannerSettings {
        PlannerSettings {
            name,
            margin: DEFAULT_MARGIN,
            epsilon: DEFAULT_EPSILON,
            merge_gap: DEFAULT_EPSILON,
            adaptive_margin: true,
            resolution: 0.05,
            chord_error: 0.005,
            circle_growth: CircleGrowth::Round,
            options: BTreeMap::new(),
        }
    }
}

pub(crate) const DEFAULT_MARGIN: f64 = 0.05;
pub(crate) const DEFAULT_EPSILON: f64 = 0.1;

/// A complete, validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Where it was loaded from (a path, or the name given).
    pub source: String,
    /// Title.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Seed for every random process of a run.
    pub seed: u64,
    /// The arena.
    pub arena: Arena,
    /// Obstacles on the planner's map.
    pub known: Vec<Obstacle>,
    /// Obstacles in the world but not on the map (the pilot must avoid them).
    pub unmapped: Vec<Obstacle>,
    /// Moving obstacles (never on the map).
    pub moving: Vec<MovingObstacle>,
    /// The robot.
    pub robot: Robot,
    /// Way-points to visit in order; the last is the goal. Never empty.
    pub waypoints: Vec<Vec2>,
    /// Planner choice and parameters.
    pub planner: PlannerSettings,
    /// Navigator settings (`[navigator]`: the profile).
    pub navigator: crate::NavigatorSettings,
    /// Simulator settings.
    pub sim: SimSettings,
}

impl Scenario {
    /// The final goal.
    pub fn goal(&self) -> Vec2 {
        *self.waypoints.last().expect("validated: never empty")
    }

    /// The start pose.
    pub fn start(&self) -> Pose {
        self.robot.start
    }

    /// How far obstacles are grown at most: robot radius plus safety
    /// margin (with an adaptive margin, less near narrow passages).
    pub fn growth(&self) -> f64 {
        self.robot.radius + self.planner.margin
    }

    /// The clearance a start or way-point needs from known obstacles and
    /// walls: the robot radius with an adaptive margin (the margin gives
    /// way round such points), radius plus margin without.
    pub fn required_clearance(&self) -> f64 {
        if self.planner.adaptive_margin {
            self.robot.radius
        } else {
            self.growth()
        }
    }

    /// Every static obstacle in the world (known, then unmapped).
    pub fn static_obstacles(&self) -> impl Iterator<Item = &Obstacle> {
        self.known.iter().chain(self.unmapped.iter())
    }

    /// The obstacle (of any kind) with this id, as its t = 0 shape.
    pub fn obstacle(&self, id: &str) -> Option<&Shape> {
        self.static_obstacles()
            .find(|o| o.id == id)
            .map(|o| &o.shape)
            .or_else(|| self.moving.iter().find(|m| m.id == id).map(|m| &m.shape))
    }
}
