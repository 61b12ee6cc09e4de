//! Re-planning when the way is blocked (beyond the thesis, ch. 6): a
//! blockage monitor, a re-planner over the known map plus the sonar
//! [`LocalMap`], and [`ReplanningNavigator`], the [`Navigator`] with both
//! wired in.
//!
//! The thesis's pilot treats an unmapped obstacle locally: avoidance takes
//! over, goes round, and tracing brings the robot back to the path. When
//! the obstacle closes a corridor there is no "round": the pilot stalls,
//! oscillates or scrapes along it. The thesis's conclusion is that the
//! planner must then run again with the obstacle on its map. Here:
//!
//! 1. [`BlockageMonitor`] says *blocked* when the estimated pose has made no
//!    progress along the path for a while (this also catches oscillation,
//!    which goes nowhere), or when the pilot has been avoiding for too long.
//! 2. [`Replanner`] builds a [`ConfigSpace`] from the known obstacles plus
//!    the local map's occupied cells (as extra known obstacles, grown and
//!    merged like the rest) and plans from the estimate to the goal with the
//!    scenario's planner. If the robot stands inside the grown obstacles
//!    (it stalled close to the blockage), the new path first goes back along
//!    the robot's own trail to the nearest free point: the robot turns back.
//! 3. [`ReplanningNavigator`] hands the new path to a fresh [`Navigator`]
//!    that starts from the current estimate.

use fuzzynav_geom::{Shape, Vec2};
use fuzzynav_hal::{MotorCommand, PodReading, PodRecorder, RobotIo};
use fuzzynav_plan::cspace::{CSpaceError, CSpaceSettings, ConfigSpace};
use fuzzynav_plan::{PlanError, Planner};
use fuzzynav_world::{Arena, Obstacle};
use thiserror::Error;

use crate::local_map::LocalMap;
use crate::navigator::{CycleReport, Mode, NavError, Navigator, NavigatorConfig};
use crate::odometry::{wrap_angle, Odometry};

/// Turning back in place before a new path that starts behind the robot.
///
/// The thesis's pilot drives its tracks forward only, so a robot wedged
/// against a blockage (every sonar at 255, avoidance asking for V = 0) can
/// never turn round on its own. After a re-plan whose first leg points
/// more than [`ReplanConfig::turn_above_deg`] away from the heading, the re-planning
/// navigator counter-rotates the tracks (the one manoeuvre the pilot lacks)
/// until it faces the leg, dead-reckoning as the navigator does, then hands
/// over to a fresh navigator.
///
/// The encoders count pulses without a direction, which the dead reckoning
/// takes from the command; a track still coasting the old way after the
/// command reversed is counted the wrong way. So the turn stops the tracks
/// first and lets them settle ([`ReplanConfig::turn_settle_cycles`]), before
/// and after the spin, counting the coasting with the direction that drove
/// it.
#[derive(Debug, Clone)]
struct TurnBack {
    odometry: Odometry,
    path: Vec<Vec2>,
    command: MotorCommand,
    until_s: f64,
    phase: TurnPhase,
}

/// Where a [`TurnBack`] is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum TurnPhase {
    /// Stopped, letting the tracks come to rest; this many cycles left.
    SettleIn(u32),
    /// Turning ([`Turn`]), chosen once, so the tracks never reverse
    /// mid-turn.
    Turning(Turn),
    /// Stopped after the turn; this many cycles left before the hand-over.
    SettleOut(u32),
}

/// One way of turning on the spot.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Turn {
    /// `+1.0` counter-clockwise, `-1.0` clockwise.
    dir: f64,
    /// Pivot about the inner track (it stands, the outer one drives
    /// forward) instead of counter-rotating: no track reverses, so the
    /// encoders, which count pulses without a direction, lose nothing.
    pivot: bool,
    /// The long way round (the heading error starts on the other side).
    long: bool,
}

impl Turn {
    /// The motor command of this turn.
    fn command(self) -> MotorCommand {
        let on = fuzzynav_hal::constants::DAC_STOP + TURN_COUNTS;
        let stop = fuzzynav_hal::constants::DAC_STOP;
        // Counter-clockwise: the right track forward, the left one back
        // (spin) or standing (pivot); clockwise the mirror image.
        let (outer, inner_reverse) = (on, if self.pivot { stop } else { on });
        let (left, right) = if self.dir > 0.0 {
            ((stop, inner_reverse), (outer, stop))
        } else {
            ((outer, stop), (stop, inner_reverse))
        };
        MotorCommand {
            left_forward: left.0,
            left_reverse: left.1,
            right_forward: right.0,
            right_reverse: right.1,
        }
    }
}

/// Heading error, radians, below which the turn back ends.
pub const TURN_UNTIL_RAD: f64 = 0.35;
/// Longest turn back, seconds.
pub const TURN_MAX_S: f64 = 15.0;
/// Track DAC counts above stop used for the turn back.
const TURN_COUNTS: u8 = 20;
/// How far round the robot the sonar local map's occupied cells are
/// checked against a spin, metres (the footprint's corners reach 0.2 m).
const SPIN_CHECK_RADIUS: f64 = 0.5;

/// When the monitor calls the robot blocked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MonitorConfig {
    /// No progress along the path for this long, seconds → blocked.
    pub no_progress_s: f64,
    /// Progress smaller than this, metres, does not count.
    pub min_progress_m: f64,
    /// Avoiding without a break for this long, seconds → blocked.
    pub avoiding_s: f64,
}

impl Default for MonitorConfig {
    fn default() -> Self {
        MonitorConfig {
            no_progress_s: 12.0,
            min_progress_m: 0.15,
            avoiding_s: 30.0,
        }
    }
}

/// How re-planning gets out of dead ends and clutter (issue 14 item 4).
///
/// Every field is a behaviour beyond the first re-planner; each is on by
/// default, [`ReplanConfig::first_version`] turns them all off (the
/// re-planner as it was before, for comparison). Reasons and measured
/// effects are in `docs/replanning.md`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplanConfig {
    /// Turn on the spot before a new path whose first leg points more than
    /// this many degrees away from the heading (the first version: 90°).
    pub turn_above_deg: f64,
    /// The direction of the first leg is taken to the first way-point at
    /// least this far away, metres (0: the next way-point, as at first).
    pub turn_look_m: f64,
    /// A robot standing inside the grown obstacles goes back along its own
    /// trail, point by point, to the nearest free point (`false`: straight
    /// to that point, cutting the trail's corners).
    pub retrace_trail: bool,
    /// What the robot's sensors reported over the last this many seconds —
    /// tactile and infrared contacts, saturated sonar readings ("something
    /// within 0.62 m") — is put on the re-plan's map as felt obstacles, and
    /// the new path's first leg must clear them with the footprint. `None`:
    /// only the local map's occupied cells count.
    pub felt_window_s: Option<f64>,
    /// Local-map cells that, grown and merged, would close the robot's own
    /// trail (where it has driven, so what it has seen open) are left out,
    /// except along the last `trail_recent_m` metres of the trail, where
    /// the blockage is. `None`: every occupied cell is kept.
    pub keep_trail_open: Option<f64>,
    /// When the scenario's planner finds no path on the updated map (Warren's
    /// method cycles round a big concave merged obstacle), plan again with
    /// the visibility planner, which takes any polygon.
    pub fallback_visibility: bool,
    /// Keep the map-explained echoes ([`NavigatorConfig::map_echoes`]) on
    /// the navigators of re-planned paths. Off by default: after a turn on
    /// the spot and a detour the pose estimate has drifted, and a pilot
    /// shown no echo from the known walls then drives along them.
    pub map_echoes_after_replan: bool,
    /// Control cycles the tracks stand stopped before and after a turn on
    /// the spot, so that no pulse of a track coasting against the new
    /// command is counted the wrong way (0: spin at once, as at first).
    pub turn_settle_cycles: u32,
    /// Check every cycle of a turn on the spot with the footprint guard,
    /// against its contacts plus the local map's occupied cells and the
    /// felt points near the robot, and choose the first clear way of
    /// turning: pivoting about the inner track the short way round (no
    /// track reverses, so dead reckoning loses nothing), counter-rotating
    /// the short way, counter-rotating the long way; none clear, do not
    /// turn (`false`: counter-rotate blind the short way, as at first).
    pub guarded_turn: bool,
}

impl Default for ReplanConfig {
    fn default() -> Self {
        ReplanConfig {
            turn_above_deg: 45.0,
            turn_look_m: 0.3,
            retrace_trail: true,
            felt_window_s: Some(3.0),
            keep_trail_open: Some(1.0),
            fallback_visibility: true,
            map_echoes_after_replan: false,
            turn_settle_cycles: 2,
            guarded_turn: true,
        }
    }
}

impl ReplanConfig {
    /// The re-planner as first written: turn only beyond 90°, straight back
    /// to a free trail point, no felt obstacles, every cell kept, no
    /// fallback planner, map-explained echoes kept, turns spun blind with
    /// no settling. (Not bit for bit the first version: in every setting
    /// the turn's dead reckoning now continues the navigator's, and a turn
    /// keeps the direction it started in.)
    pub fn first_version() -> ReplanConfig {
        ReplanConfig {
            turn_above_deg: 90.0,
            turn_look_m: 0.0,
            retrace_trail: false,
            felt_window_s: None,
            keep_trail_open: None,
            fallback_visibility: false,
            map_echoes_after_replan: true,
            turn_settle_cycles: 0,
            guarded_turn: false,
        }
    }
}

/// Range, metres, at which a saturated sonar reading's echo is placed for
/// the felt obstacles: inside table 1's 255 band (up to 0.62 m), where the
/// robot would meet it.
pub const FELT_SONAR_RANGE: f64 = 0.4;
/// A sonar reading at or above this is saturated (table 1: within 0.62 m).
pub const SATURATED: u8 = 250;

/// Where the sensors of one cycle felt something, world frame: tactile
/// contacts at the pod, infrared detections at `infrared_range`,
/// saturated sonars at [`FELT_SONAR_RANGE`] on the beam's axis and edges.
pub fn felt_points(
    pose: fuzzynav_geom::Pose,
    mounts: &[fuzzynav_hal::PodMount],
    readings: &[PodReading],
    infrared_range: f64,
) -> Vec<Vec2> {
    let mut out = Vec::new();
    for (m, r) in mounts.iter().zip(readings) {
        let origin = pose.transform_point(Vec2::new(m.x, m.y));
        let dir = pose.theta + m.direction;
        let at = |range: f64, off: f64| origin + Vec2::from_angle(dir + off) * range;
        if r.tactile {
            out.push(at(0.05, 0.0));
        }
        if r.infrared {
            out.push(at(infrared_range.clamp(0.05, FELT_SONAR_RANGE), 0.0));
        }
        if r.sonar >= SATURATED {
            let half = 0.5 * m.beam_width.abs().min(1.0);
            for off in [-half, 0.0, half] {
                out.push(at(FELT_SONAR_RANGE, off));
            }
        }
    }
    out
}

/// Distance from `p` to the segment `a`–`b`.
fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let d = b - a;
    let len2 = d.dot(d);
    let u = if len2 > 0.0 {
        ((p - a).dot(d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + d * u).distance(p)
}

/// Whether the leg `a`–`b`, swept by a robot of `radius`, clears every
/// felt point (a point within `radius` of `a` itself is where the robot
/// already stands and is ignored when the leg moves away from it).
pub fn leg_clears(a: Vec2, b: Vec2, felt: &[Vec2], radius: f64) -> bool {
    felt.iter().all(|&p| {
        if segment_distance(p, a, b) >= radius {
            return true;
        }
        // Already touching at the start: fine only if the leg leaves it.
        p.distance(a) < radius && (b - a).dot(p - a) <= 0.0
    })
}

/// Why the monitor called the robot blocked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Blockage {
    /// No progress along the path for `for_s` seconds.
    NoProgress {
        /// Seconds since the last progress.
        for_s: f64,
    },
    /// The pilot has been avoiding for `for_s` seconds.
    AvoidingTooLong {
        /// Seconds in avoidance.
        for_s: f64,
    },
}

impl std::fmt::Display for Blockage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Blockage::NoProgress { for_s } => write!(f, "no progress for {for_s:.1} s"),
            Blockage::AvoidingTooLong { for_s } => write!(f, "avoiding for {for_s:.1} s"),
        }
    }
}

/// Watches progress along the path and the pilot's mode.
#[derive(Debug, Clone)]
pub struct BlockageMonitor {
    config: MonitorConfig,
    best: f64,
    best_t: f64,
    avoid_since: Option<f64>,
}

impl BlockageMonitor {
    /// A monitor starting at time `t` with no progress yet.
    pub fn new(config: MonitorConfig, t: f64) -> BlockageMonitor {
        BlockageMonitor {
            config,
            best: f64::NEG_INFINITY,
            best_t: t,
            avoid_since: None,
        }
    }

    /// Forget the history (a new path starts at time `t`).
    pub fn reset(&mut self, t: f64) {
        *self = BlockageMonitor::new(self.config, t);
    }

    /// One cycle: at time `t` the robot is `progress_m` along its path and
    /// the pilot is avoiding or not. Returns the blockage, if any.
    pub fn observe(&mut self, t: f64, progress_m: f64, avoiding: bool) -> Option<Blockage> {
        if self.best == f64::NEG_INFINITY || progress_m > self.best + self.config.min_progress_m {
            self.best = progress_m;
            self.best_t = t;
        }
        self.avoid_since = if avoiding {
            Some(self.avoid_since.unwrap_or(t))
        } else {
            None
        };
        let stalled = t - self.best_t;
        if stalled >= self.config.no_progress_s {
            return Some(Blockage::NoProgress { for_s: stalled });
        }
        match self.avoid_since {
            Some(s) if t - s >= self.config.avoiding_s => {
                Some(Blockage::AvoidingTooLong { for_s: t - s })
            }
            _ => None,
        }
    }
}

/// Arc length along `path` of the point of `path` nearest to `p`.
pub fn progress_along(path: &[Vec2], p: Vec2) -> f64 {
    let mut best = (f64::INFINITY, 0.0);
    let mut s0 = 0.0;
    for w in path.windows(2) {
        let d = w[1] - w[0];
        let len = d.length();
        let u = if len > 0.0 {
            ((p - w[0]).dot(d) / (len * len)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let dist = (w[0] + d * u).distance(p);
        if dist < best.0 {
            best = (dist, s0 + u * len);
        }
        s0 += len;
    }
    best.1
}

/// Why re-planning failed (the robot keeps its old path).
#[derive(Debug, Error)]
pub enum ReplanError {
    /// The configuration space with the local map could not be built.
    #[error("cannot build the configuration space with the local map: {0}")]
    CSpace(#[from] CSpaceError),
    /// The robot is inside the grown obstacles and its trail has no free point.
    #[error("the robot is inside the grown obstacles and no point of its trail is free")]
    NoFreeStart,
    /// The planner found no path on the updated map.
    #[error("no path on the updated map: {0}")]
    Plan(#[from] PlanError),
    /// The new path could not start a navigator.
    #[error(transparent)]
    Nav(#[from] NavError),
}

/// Plans again on the known map plus what the sonars found.
pub struct Replanner {
    known: Vec<Obstacle>,
    arena: Arena,
    settings: CSpaceSettings,
    planner: Box<dyn Planner>,
    goal: Vec2,
    config: ReplanConfig,
}

impl std::fmt::Debug for Replanner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Replanner")
            .field("known", &self.known.len())
            .field("planner", &self.planner.name())
            .field("goal", &self.goal)
            .field("config", &self.config)
            .finish()
    }
}

impl Replanner {
    /// A re-planner to `goal` over `known` in `arena`, growing obstacles by
    /// `settings`, searching with `planner`.
    pub fn new(
        known: Vec<Obstacle>,
        arena: Arena,
        settings: CSpaceSettings,
        planner: Box<dyn Planner>,
        goal: Vec2,
    ) -> Replanner {
        Replanner {
            known,
            arena,
            settings,
            planner,
            goal,
            config: ReplanConfig::default(),
        }
    }

    /// The same re-planner with `config` (default: [`ReplanConfig::default`]).
    pub fn with_config(mut self, config: ReplanConfig) -> Replanner {
        self.config = config;
        self
    }

    /// The settings in use.
    pub fn config(&self) -> &ReplanConfig {
        &self.config
    }

    /// The configuration space of the known map plus the local map's
    /// occupied cells (ids `local-0`, `local-1`, …).
    pub fn cspace(&self, map: &LocalMap) -> Result<ConfigSpace, CSpaceError> {
        self.cspace_with(map, &[], &[])
    }

    /// Trail points the local map may not close
    /// ([`ReplanConfig::keep_trail_open`]): all but the last metres.
    fn protected_trail<'a>(&self, trail: &'a [Vec2]) -> &'a [Vec2] {
        let Some(recent) = self.config.keep_trail_open else {
            return &[];
        };
        let mut walked = 0.0;
        let mut end = trail.len();
        while end > 1 && walked < recent {
            walked += trail[end - 1].distance(trail[end - 2]);
            end -= 1;
        }
        if walked < recent {
            return &[];
        }
        &trail[..end]
    }

    /// [`Replanner::cspace`] with the robot's `trail` (oldest first) kept
    /// open ([`ReplanConfig::keep_trail_open`]) and the `felt` points
    /// ([`ReplanConfig::felt_window_s`]) added as obstacles (`felt-0`, …).
    pub fn cspace_with(
        &self,
        map: &LocalMap,
        trail: &[Vec2],
        felt: &[Vec2],
    ) -> Result<ConfigSpace, CSpaceError> {
        let mut obstacles = self.known.clone();
        let protected = self.protected_trail(trail);
        let open_within = self.settings.growth() + self.settings.merge_gap.max(0.0);
        let half = 0.5 * map.config().cell;
        // Cells that would swallow the goal once grown are sonar smear (a
        // goal is free by definition), and cells at walled edges add nothing.
        let keep_off = self.settings.growth() + map.config().cell;
        let arena = self.arena.bounds();
        let inner = fuzzynav_geom::Rect::from_corners(
            arena.min + Vec2::new(keep_off, keep_off),
            arena.max - Vec2::new(keep_off, keep_off),
        );
        obstacles.extend(
            map.occupied_rects()
                .into_iter()
                .filter(|r| {
                    let c = self.goal.max(r.min).min(r.max);
                    let by_wall = self.arena.walls
                        && (r.max.x < inner.min.x
                            || r.min.x > inner.max.x
                            || r.max.y < inner.min.y
                            || r.min.y > inner.max.y);
                    let closes_trail = protected
                        .iter()
                        .any(|&p| r.distance_to_point(p) < open_within);
                    c.distance(self.goal) > keep_off && !by_wall && !closes_trail
                })
                .enumerate()
                .map(|(i, r)| Obstacle {
                    id: format!("local-{i}"),
                    shape: Shape::Rect(r),
                }),
        );
        obstacles.extend(
            felt.iter()
                .filter(|p| p.distance(self.goal) > keep_off)
                .enumerate()
                .map(|(i, &p)| Obstacle {
                    id: format!("felt-{i}"),
                    shape: Shape::Rect(fuzzynav_geom::Rect::from_corners(
                        p - Vec2::new(half, half),
                        p + Vec2::new(half, half),
                    )),
                }),
        );
        ConfigSpace::new(&obstacles, &self.arena, &self.settings)
    }

    /// The scenario's planner from `start`, then (when it fails and
    /// [`ReplanConfig::fallback_visibility`] is on) the visibility planner.
    fn plan_leg(&self, cs: &ConfigSpace, start: Vec2) -> Result<Vec<Vec2>, PlanError> {
        match self.planner.plan(cs, start, self.goal) {
            Ok(p) => Ok(p.waypoints),
            Err(e) if self.config.fallback_visibility => {
                let kind = fuzzynav_plan::planner::PlannerKind::Visibility;
                let fallback = fuzzynav_plan::planner::build_planner(kind, &[])?;
                fallback
                    .plan(cs, start, self.goal)
                    .map(|p| p.waypoints)
                    .map_err(|_| e)
            }
            Err(e) => Err(e),
        }
    }

    /// A new path from `from` to the goal avoiding the local map's
    /// obstacles. `trail` is where the robot has been, oldest first: when
    /// `from` is not free the path first goes back along it.
    pub fn replan(
        &self,
        map: &LocalMap,
        from: Vec2,
        trail: &[Vec2],
    ) -> Result<Vec<Vec2>, ReplanError> {
        self.replan_felt(map, from, trail, &[])
    }

    /// [`Replanner::replan`] with what the sensors just `felt` (see
    /// [`felt_points`]): on the map, and the first leg of the new path must
    /// clear it with the robot's footprint; when it does not, the path
    /// starts further back along the trail.
    pub fn replan_felt(
        &self,
        map: &LocalMap,
        from: Vec2,
        trail: &[Vec2],
        felt: &[Vec2],
    ) -> Result<Vec<Vec2>, ReplanError> {
        // Without a felt window only the local map's cells count.
        let felt = if self.config.felt_window_s.is_some() {
            felt
        } else {
            &[]
        };
        let cs = self.cspace_with(map, trail, felt)?;
        let radius = self.settings.robot_radius;
        // Candidate starts: here, then the trail's free points, newest first.
        let mut candidates: Vec<Option<usize>> = Vec::new();
        if cs.is_point_free(from) {
            candidates.push(None);
        }
        candidates.extend(
            (0..trail.len())
                .rev()
                .filter(|&k| cs.is_point_free(trail[k]) && trail[k].distance(from) > 0.05)
                .map(Some)
                .take(8),
        );
        if candidates.is_empty() {
            return Err(ReplanError::NoFreeStart);
        }
        let mut first_err = None;
        let mut first_path = None;
        for k in &candidates {
            let mut path = vec![from];
            if let Some(k) = *k {
                if self.config.retrace_trail {
                    path.extend(trail[k..].iter().rev().copied());
                } else {
                    path.push(trail[k]);
                }
            }
            path.dedup();
            let start = *path.last().expect("non-empty");
            let leg = match self.plan_leg(&cs, start) {
                Ok(leg) => leg,
                Err(e) => {
                    first_err.get_or_insert(e);
                    continue;
                }
            };
            path.extend(leg.into_iter().skip(1));
            path.dedup();
            if path.len() < 2
                || leg_clears(path[0], path[1], felt, radius)
                || self.config.felt_window_s.is_none()
            {
                return Ok(path);
            }
            first_path.get_or_insert(path);
        }
        match (first_path, first_err) {
            (Some(path), _) => Ok(path),
            (None, Some(e)) => Err(ReplanError::Plan(e)),
            (None, None) => Err(ReplanError::NoFreeStart),
        }
    }
}

/// The first way-point of `path` (after its start) at least `look_m` away
/// from the start, or the last one.
pub fn look_ahead(path: &[Vec2], look_m: f64) -> Option<Vec2> {
    let start = *path.first()?;
    path.iter()
        .skip(1)
        .copied()
        .find(|p| p.distance(start) >= look_m)
        .or_else(|| path.get(1..).and_then(|r| r.last().copied()))
}

/// One re-planning, for telemetry and figures.
#[derive(Debug, Clone)]
pub struct ReplanEvent {
    /// When, seconds since the start.
    pub time_s: f64,
    /// Why.
    pub blockage: Blockage,
    /// The new path, or why there is none.
    pub result: Result<Vec<Vec2>, String>,
}

/// The local map, the monitor and the re-planner around someone's
/// [`Navigator`]: call [`Replanning::step`] instead of [`Navigator::step`];
/// after a re-plan the navigator is replaced by one on the new path.
#[derive(Debug)]
pub struct Replanning {
    config: NavigatorConfig,
    map: LocalMap,
    monitor: BlockageMonitor,
    replanner: Replanner,
    readings: Vec<PodReading>,
    trail: Vec<Vec2>,
    events: Vec<ReplanEvent>,
    max_replans: usize,
    turning: Option<TurnBack>,
    last: Option<CycleReport>,
    felt: std::collections::VecDeque<(f64, Vec<Vec2>)>,
}

impl Replanning {
    /// Re-planning for a robot starting at `start`, whose navigators use
    /// `config`; re-plan at most `max_replans` times.
    pub fn new(
        start: Vec2,
        config: NavigatorConfig,
        map: LocalMap,
        monitor: MonitorConfig,
        replanner: Replanner,
        max_replans: usize,
    ) -> Replanning {
        Replanning {
            config,
            map,
            monitor: BlockageMonitor::new(monitor, 0.0),
            replanner,
            readings: Vec::new(),
            trail: vec![start],
            events: Vec::new(),
            max_replans,
            turning: None,
            last: None,
            felt: std::collections::VecDeque::new(),
        }
    }

    /// The settings of dead-end and clutter handling (the re-planner's).
    pub fn replan_config(&self) -> &ReplanConfig {
        self.replanner.config()
    }

    /// The configuration of navigators on re-planned paths.
    fn fresh_config(&self) -> NavigatorConfig {
        let mut c = self.config;
        if !self.replanner.config().map_echoes_after_replan {
            c.map_echoes = None;
        }
        c
    }

    /// Every point felt within the window, oldest first.
    fn felt_now(&self) -> Vec<Vec2> {
        self.felt
            .iter()
            .flat_map(|(_, p)| p.iter().copied())
            .collect()
    }

    /// Remember this cycle's felt points; forget those older than the window.
    fn remember_felt(&mut self, t: f64, pose: fuzzynav_geom::Pose, io: &dyn RobotIo) {
        let Some(window) = self.replanner.config().felt_window_s else {
            return;
        };
        let ir = self.config.guard.map_or(0.35, |g| g.infrared_range);
        let points = felt_points(pose, io.pod_mounts(), &self.readings, ir);
        self.felt.push_back((t, points));
        while self.felt.front().is_some_and(|(t0, _)| t - t0 > window) {
            self.felt.pop_front();
        }
    }

    /// Whether the robot is turning back in place after a re-plan.
    pub fn is_turning_back(&self) -> bool {
        self.turning.is_some()
    }

    /// What the turn back checks a spin against besides the guard's own
    /// contacts: the local map's occupied cells and the felt points near
    /// the robot.
    fn spin_obstacles(&self, at: Vec2) -> Vec<Vec2> {
        let mut extra = self.map.occupied_near(at, SPIN_CHECK_RADIUS);
        extra.extend(
            self.felt_now()
                .into_iter()
                .filter(|p| p.distance(at) <= SPIN_CHECK_RADIUS),
        );
        extra
    }

    /// Whether `turn` from `pose` keeps the footprint clear over the
    /// guard's horizon (always without a guard).
    fn turn_clear(&self, nav: &Navigator, pose: fuzzynav_geom::Pose, turn: Turn) -> bool {
        let Some(guard) = nav.guard() else {
            return true;
        };
        guard.is_clear_with(pose, turn.command(), &self.spin_obstacles(pose.position()))
    }

    /// The way to turn towards heading error `err` from `pose`
    /// ([`ReplanConfig::guarded_turn`]), or `None` when no way is clear.
    fn choose_turn(&self, nav: &Navigator, pose: fuzzynav_geom::Pose, err: f64) -> Option<Turn> {
        let short = if err > 0.0 { 1.0 } else { -1.0 };
        let spin = Turn {
            dir: short,
            pivot: false,
            long: false,
        };
        if !self.replanner.config().guarded_turn {
            return Some(spin);
        }
        [
            Turn {
                pivot: true,
                ..spin
            },
            spin,
            Turn {
                dir: -short,
                pivot: false,
                long: true,
            },
        ]
        .into_iter()
        .find(|&t| self.turn_clear(nav, pose, t))
    }

    /// One cycle of the turn back; `None` once it is over (the new
    /// navigator then drives this cycle).
    fn turn_back_step(
        &mut self,
        nav: &mut Navigator,
        io: &mut dyn RobotIo,
    ) -> Result<Option<CycleReport>, NavError> {
        let Some(turn) = self.turning.as_mut() else {
            return Ok(None);
        };
        let counts = io.read_and_clear_encoders()?;
        let (dd, dtheta) = turn.odometry.update(counts, &turn.command);
        // The map matcher, when on, follows the turn (its pose is the one used).
        let pose = nav.follow_manoeuvre(turn.odometry.pose(), dd, dtheta);
        let t = io.now().as_secs_f64();
        let look = self.replanner.config().turn_look_m;
        let settle = self.replanner.config().turn_settle_cycles;
        let target = look_ahead(&turn.path, look).unwrap_or(pose.position());
        let err = wrap_angle((target - pose.position()).angle() - pose.theta);
        let phase = turn.phase;
        let timed_out = t >= turn.until_s;
        let next = match phase {
            TurnPhase::SettleIn(n) if n > 0 && !timed_out => TurnPhase::SettleIn(n - 1),
            TurnPhase::SettleIn(_) if err.abs() < TURN_UNTIL_RAD || timed_out => {
                TurnPhase::SettleOut(settle)
            }
            TurnPhase::SettleIn(_) => match self.choose_turn(nav, pose, err) {
                Some(turn) => TurnPhase::Turning(turn),
                None => TurnPhase::SettleOut(settle),
            },
            TurnPhase::Turning(turn) => {
                // Stop once facing the leg (or just past it), or before the
                // turn would sweep into something (a late contact, a cell
                // just mapped).
                let past = !turn.long && turn.dir * err < 0.0 && err.abs() < 1.0;
                let facing = err.abs() < TURN_UNTIL_RAD || past;
                let guarded = self.replanner.config().guarded_turn;
                if facing || timed_out || (guarded && !self.turn_clear(nav, pose, turn)) {
                    TurnPhase::SettleOut(settle)
                } else {
                    TurnPhase::Turning(turn)
                }
            }
            TurnPhase::SettleOut(n) => TurnPhase::SettleOut(n.saturating_sub(1)),
        };
        let finished = matches!(phase, TurnPhase::SettleOut(0))
            || (settle == 0 && matches!(next, TurnPhase::SettleOut(_)));
        if finished {
            let turn = self.turning.take().expect("checked");
            let mut path = turn.path;
            path[0] = pose.position();
            path.dedup();
            io.write_motors(MotorCommand::STOP)?;
            if path.len() >= 2 {
                *nav = Navigator::new(nav.pilot().clone(), &path, pose, self.fresh_config())?
                    .keeping_guard_of(nav);
            }
            self.monitor.reset(t);
            return Ok(None);
        }
        let command = match next {
            TurnPhase::Turning(turn) => turn.command(),
            _ => MotorCommand::STOP,
        };
        if let Some(turn) = self.turning.as_mut() {
            turn.phase = next;
            turn.command = command;
        }
        io.write_motors(command)?;
        self.readings.clear();
        for i in 0..io.pod_count() {
            let r = io.read_pod(i)?;
            self.readings.push(r);
        }
        self.map.update(pose, io.pod_mounts(), &self.readings);
        self.remember_felt(t, pose, io);
        io.wait(self.config.cycle)?;
        let mut report = self
            .last
            .unwrap_or_else(|| panic!("a turn back follows a cycle"));
        report.cycle += 1;
        report.time = io.now();
        report.pose = pose;
        report.localisation = nav.localisation();
        report.motors = command;
        report.mode = Mode::Avoiding;
        report.arrived = false;
        self.last = Some(report);
        Ok(Some(report))
    }

    /// The local map.
    pub fn map(&self) -> &LocalMap {
        &self.map
    }

    /// Every re-planning so far.
    pub fn events(&self) -> &[ReplanEvent] {
        &self.events
    }

    /// One control cycle: the navigator's, then the map update and, when
    /// the monitor says blocked, a re-plan (which replaces `nav`).
    pub fn step(
        &mut self,
        nav: &mut Navigator,
        io: &mut dyn RobotIo,
    ) -> Result<CycleReport, NavError> {
        if let Some(report) = self.turn_back_step(nav, io)? {
            return Ok(report);
        }
        self.readings.clear();
        let report = {
            let mut rec = PodRecorder {
                inner: io,
                readings: &mut self.readings,
            };
            nav.step(&mut rec)?
        };
        self.map
            .update(report.pose, io.pod_mounts(), &self.readings);
        let here = report.pose.position();
        if self.trail.last().is_none_or(|p| p.distance(here) > 0.1) {
            self.trail.push(here);
        }
        self.last = Some(report);
        if report.arrived {
            return Ok(report);
        }
        let t = io.now().as_secs_f64();
        self.remember_felt(t, report.pose, io);
        let progress = progress_along(nav.path(), here);
        let avoiding = report.mode == Mode::Avoiding;
        let Some(blockage) = self.monitor.observe(t, progress, avoiding) else {
            return Ok(report);
        };
        self.monitor.reset(t);
        if self.events.len() >= self.max_replans {
            return Ok(report);
        }
        let felt = self.felt_now();
        let fresh_config = self.fresh_config();
        let result = self
            .replanner
            .replan_felt(&self.map, here, &self.trail, &felt)
            .and_then(|path| {
                let fresh = Navigator::new(nav.pilot().clone(), &path, report.pose, fresh_config)?
                    .keeping_guard_of(nav);
                Ok((fresh, path))
            });
        let rc = *self.replanner.config();
        let result = match result {
            Ok((fresh, path)) => {
                let target = look_ahead(&path, rc.turn_look_m).unwrap_or(path[1]);
                let first = target - path[0];
                if wrap_angle(first.angle() - report.pose.theta).abs()
                    > rc.turn_above_deg.to_radians()
                {
                    // The navigator's own dead reckoning goes on, with the
                    // directions its last command drove the tracks in.
                    let mut odometry = nav.odometry().clone();
                    odometry.reset(report.pose);
                    self.turning = Some(TurnBack {
                        odometry,
                        path: path.clone(),
                        command: report.motors,
                        until_s: t + TURN_MAX_S,
                        phase: TurnPhase::SettleIn(rc.turn_settle_cycles),
                    });
                }
                *nav = fresh;
                Ok(path)
            }
            Err(e) => Err(e.to_string()),
        };
        self.events.push(ReplanEvent {
            time_s: t,
            blockage,
            result,
        });
        Ok(report)
    }
}

/// A [`Navigator`] with [`Replanning`] built in: a drop-in for
/// [`Navigator::step`] for code that owns no navigator of its own.
#[derive(Debug)]
pub struct ReplanningNavigator {
    navigator: Navigator,
    replanning: Replanning,
}

impl ReplanningNavigator {
    /// Wrap `navigator`, built with `config`.
    pub fn new(
        navigator: Navigator,
        config: NavigatorConfig,
        map: LocalMap,
        monitor: MonitorConfig,
        replanner: Replanner,
        max_replans: usize,
    ) -> ReplanningNavigator {
        let start = navigator.pose().position();
        ReplanningNavigator {
            navigator,
            replanning: Replanning::new(start, config, map, monitor, replanner, max_replans),
        }
    }

    /// The navigator driving the robot now (its path is the latest plan).
    pub fn navigator(&self) -> &Navigator {
        &self.navigator
    }

    /// The re-planning state (local map, events).
    pub fn replanning(&self) -> &Replanning {
        &self.replanning
    }

    /// Every re-planning so far.
    pub fn events(&self) -> &[ReplanEvent] {
        self.replanning.events()
    }

    /// One control cycle (see [`Replanning::step`]).
    pub fn step(&mut self, io: &mut dyn RobotIo) -> Result<CycleReport, NavError> {
        self.replanning.step(&mut self.navigator, io)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn monitor() -> BlockageMonitor {
        BlockageMonitor::new(MonitorConfig::default(), 0.0)
    }

    #[test]
    fn steady_progress_is_never_blocked() {
        let mut m = monitor();
        for i in 0..600 {
            let t = 0.2 * f64::from(i);
            assert_eq!(m.observe(t, 0.1 * t, false), None, "t = {t}");
        }
    }

    #[test]
    fn standing_still_is_blocked_after_the_limit() {
        let mut m = monitor();
        let mut first = None;
        for i in 0..100 {
            let t = 0.2 * f64::from(i);
            let p = if t < 5.0 { 0.1 * t } else { 0.5 };
            if let Some(b) = m.observe(t, p, false) {
                first.get_or_insert((t, b));
            }
        }
        let (t, b) = first.expect("blocked");
        assert!((t - 17.0).abs() < 0.3, "{t}");
        assert!(matches!(b, Blockage::NoProgress { .. }));
    }

    #[test]
    fn oscillating_in_place_is_blocked() {
        let mut m = monitor();
        let mut blocked = false;
        for i in 0..100 {
            let t = 0.2 * f64::from(i);
            let p = 2.0 + 0.1 * (t * 3.0).sin();
            blocked |= m.observe(t, p, i % 2 == 0).is_some();
        }
        assert!(blocked);
    }

    #[test]
    fn long_avoidance_is_blocked_even_while_progressing() {
        let mut m = BlockageMonitor::new(
            MonitorConfig {
                avoiding_s: 10.0,
                ..MonitorConfig::default()
            },
            0.0,
        );
        let hits: Vec<f64> = (0..100)
            .map(|i| 0.2 * f64::from(i))
            .filter_map(|t| m.observe(t, 0.2 * t, t >= 2.0).map(|_| t))
            .collect();
        assert!((hits[0] - 12.0).abs() < 0.3, "{hits:?}");
        assert!(matches!(
            m.observe(20.0, 4.0, true),
            Some(Blockage::AvoidingTooLong { .. })
        ));
    }

    #[test]
    fn a_break_in_avoidance_restarts_its_clock_and_reset_forgets() {
        let mut m = monitor();
        for i in 0..100 {
            let t = 0.2 * f64::from(i);
            // Avoiding for 10 s out of every 12 s, progressing all along.
            let avoiding = (t % 12.0) < 10.0;
            assert_eq!(m.observe(t, 0.3 * t, avoiding), None);
        }
        let mut m = monitor();
        for i in 0..50 {
            m.observe(0.2 * f64::from(i), 1.0, false);
        }
        m.reset(10.0);
        // The clock restarts at the first observation after the reset.
        assert_eq!(m.observe(15.0, 1.0, false), None);
        assert_eq!(m.observe(26.5, 1.0, false), None);
        assert!(m.observe(27.5, 1.0, false).is_some());
    }

    #[test]
    fn progress_is_the_arc_length_of_the_nearest_point() {
        let path = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 3.0),
        ];
        assert!((progress_along(&path, Vec2::new(1.0, 0.3)) - 1.0).abs() < 1e-12);
        assert!((progress_along(&path, Vec2::new(2.4, 1.0)) - 3.0).abs() < 1e-12);
        assert!((progress_along(&path, Vec2::new(-1.0, 0.0))).abs() < 1e-12);
    }

    fn replanner(known: Vec<Obstacle>) -> Replanner {
        let settings = CSpaceSettings {
            robot_radius: 0.2,
            margin: 0.05,
            merge_gap: 0.1,
            chord_error: 0.005,
            circle_growth: fuzzynav_world::CircleGrowth::Round,
            adaptive: true,
        };
        let planner = fuzzynav_plan::planner::build_planner(
            fuzzynav_plan::planner::PlannerKind::Visibility,
            &[],
        )
        .unwrap();
        Replanner::new(
            known,
            Arena {
                width: 10.0,
                height: 6.0,
                walls: true,
            },
            settings,
            planner,
            Vec2::new(9.0, 3.0),
        )
    }

    fn empty_map() -> LocalMap {
        LocalMap::new(
            fuzzynav_geom::Rect::from_corners(Vec2::ZERO, Vec2::new(10.0, 6.0)),
            crate::local_map::LocalMapConfig::default(),
        )
    }

    #[test]
    fn felt_points_place_contacts_and_saturated_echoes_in_front_of_the_pod() {
        use fuzzynav_hal::PodMount;
        let mount = PodMount {
            x: 0.1,
            y: 0.0,
            direction: 0.0,
            beam_width: 0.4,
            max_range: 2.0,
        };
        let pose = fuzzynav_geom::Pose::new(1.0, 1.0, std::f64::consts::FRAC_PI_2);
        let quiet = PodReading {
            sonar: 100,
            infrared: false,
            tactile: false,
        };
        assert!(felt_points(pose, &[mount], &[quiet], 0.35).is_empty());
        let loud = PodReading {
            sonar: 255,
            ..quiet
        };
        let pts = felt_points(pose, &[mount], &[loud], 0.35);
        assert_eq!(pts.len(), 3);
        // Pod at (1, 1.1) looking north: the axis point 0.4 m further on.
        assert!(pts[1].distance(Vec2::new(1.0, 1.5)) < 1e-9, "{pts:?}");
        let touch = PodReading {
            tactile: true,
            ..quiet
        };
        let pts = felt_points(pose, &[mount], &[touch], 0.35);
        assert_eq!(pts.len(), 1);
        assert!(pts[0].distance(Vec2::new(1.0, 1.15)) < 1e-9);
    }

    #[test]
    fn a_leg_through_a_felt_point_does_not_clear_and_one_leaving_it_does() {
        let a = Vec2::new(0.0, 0.0);
        let felt = [Vec2::new(0.5, 0.1)];
        assert!(!leg_clears(a, Vec2::new(1.0, 0.0), &felt, 0.2));
        assert!(leg_clears(a, Vec2::new(-1.0, 0.0), &felt, 0.2));
        assert!(leg_clears(a, Vec2::new(0.0, -1.0), &felt, 0.2));
        // Touching at the start: leaving away is fine, going on is not.
        let touching = [Vec2::new(0.15, 0.0)];
        assert!(leg_clears(a, Vec2::new(-1.0, 0.0), &touching, 0.2));
        assert!(!leg_clears(a, Vec2::new(1.0, 0.2), &touching, 0.2));
    }

    #[test]
    fn look_ahead_skips_way_points_closer_than_the_distance() {
        let path = [
            Vec2::new(0.0, 0.0),
            Vec2::new(0.1, 0.0),
            Vec2::new(0.5, 0.0),
            Vec2::new(0.5, 2.0),
        ];
        assert_eq!(look_ahead(&path, 0.0), Some(Vec2::new(0.1, 0.0)));
        assert_eq!(look_ahead(&path, 0.3), Some(Vec2::new(0.5, 0.0)));
        assert_eq!(look_ahead(&path, 9.0), Some(Vec2::new(0.5, 2.0)));
        assert_eq!(look_ahead(&path[..1], 0.3), None);
    }

    #[test]
    fn the_new_path_never_starts_into_what_was_just_felt() {
        // The robot at (3, 3) heading east, goal at (9, 3) straight ahead;
        // its sensors just felt something 0.4 m ahead and to the north-east
        // (a U's bottom and arm). Without the felt points the path goes
        // straight on; with them its first leg clears them by the radius.
        let r = replanner(Vec::new());
        let map = empty_map();
        let from = Vec2::new(3.0, 3.0);
        let trail: Vec<Vec2> = (0..=20)
            .map(|i| Vec2::new(1.0 + 0.1 * f64::from(i), 3.0))
            .collect();
        let blind = r.replan(&map, from, &trail).unwrap();
        assert_eq!(blind.len(), 2, "{blind:?}");
        let felt = [
            Vec2::new(3.45, 3.0),
            Vec2::new(3.42, 3.15),
            Vec2::new(3.42, 2.85),
            Vec2::new(3.3, 3.35),
            Vec2::new(3.3, 2.65),
        ];
        let path = r.replan_felt(&map, from, &trail, &felt).unwrap();
        assert!(leg_clears(path[0], path[1], &felt, 0.2), "{path:?}");
        // 0.4 m off, the felt points grown by 0.25 m leave the robot free:
        // the path goes round them from where it stands.
        assert!(path.len() > 2, "{path:?}");
        // Contacts right at the front (0.15–0.2 m): the robot stands among
        // the grown felt points and backs out along its trail first.
        let touching = [
            Vec2::new(3.2, 3.0),
            Vec2::new(3.15, 3.15),
            Vec2::new(3.15, 2.85),
        ];
        let path = r.replan_felt(&map, from, &trail, &touching).unwrap();
        assert!(leg_clears(path[0], path[1], &touching, 0.2), "{path:?}");
        assert!(path[1].x < from.x, "{path:?}");
        // Off: the felt points are ignored.
        let off = replanner(Vec::new()).with_config(ReplanConfig::first_version());
        let path = off.replan_felt(&map, from, &trail, &felt).unwrap();
        assert_eq!(path.len(), 2);
    }

    #[test]
    fn local_cells_that_would_close_the_trail_are_left_out() {
        // The robot drove east along y = 3 past a smear of sonar cells
        // 0.25 m north of its track; grown and merged they would cover the
        // trail. Kept open, the cells near the old trail are dropped; those
        // near the last metre (the blockage) are kept.
        let r = replanner(Vec::new());
        let mut map = empty_map();
        let trail: Vec<Vec2> = (0..=40)
            .map(|i| Vec2::new(1.0 + 0.1 * f64::from(i), 3.0))
            .collect();
        let occ = |m: &mut LocalMap, x: f64, y: f64| {
            for _ in 0..6 {
                m.mark_occupied(Vec2::new(x, y));
            }
        };
        occ(&mut map, 2.0, 3.25);
        occ(&mut map, 4.9, 3.25);
        let cs = r.cspace(&map).unwrap();
        assert!(!cs.is_point_free(Vec2::new(2.0, 3.0)));
        let cs = r.cspace_with(&map, &trail, &[]).unwrap();
        assert!(cs.is_point_free(Vec2::new(2.0, 3.0)));
        assert!(!cs.is_point_free(Vec2::new(4.9, 3.0)));
        let off = replanner(Vec::new()).with_config(ReplanConfig::first_version());
        let cs = off.cspace_with(&map, &trail, &[]).unwrap();
        assert!(!cs.is_point_free(Vec2::new(2.0, 3.0)));
    }

    #[test]
    fn a_pivot_reverses_no_track_and_a_spin_one() {
        let stop = fuzzynav_hal::constants::DAC_STOP;
        for dir in [1.0, -1.0] {
            let pivot = Turn {
                dir,
                pivot: true,
                long: false,
            }
            .command();
            assert_eq!((pivot.left_reverse, pivot.right_reverse), (stop, stop));
            let spin = Turn {
                pivot: false,
                ..Turn {
                    dir,
                    pivot: true,
                    long: false,
                }
            }
            .command();
            let (vl, vr) = (
                crate::guard::track_speed(spin.left_forward, spin.left_reverse),
                crate::guard::track_speed(spin.right_forward, spin.right_reverse),
            );
            // Counter-clockwise (dir > 0): right forward, left back.
            assert!(dir * vr > 0.0 && dir * vl < 0.0, "{dir}: {vl} {vr}");
            let (pl, pr) = (
                crate::guard::track_speed(pivot.left_forward, pivot.left_reverse),
                crate::guard::track_speed(pivot.right_forward, pivot.right_reverse),
            );
            assert!(
                pl >= 0.0 && pr >= 0.0 && dir * (pr - pl) > 0.0,
                "{dir}: {pl} {pr}"
            );
        }
    }
}
