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
/// more than [`TURN_UNTIL_RAD`] away from the heading, the re-planning
/// navigator counter-rotates the tracks (the one manoeuvre the pilot lacks)
/// until it faces the leg, dead-reckoning as the navigator does, then hands
/// over to a fresh navigator.
#[derive(Debug, Clone)]
struct TurnBack {
    odometry: Odometry,
    path: Vec<Vec2>,
    command: MotorCommand,
    until_s: f64,
}

/// Heading error, radians, below which the turn back ends.
pub const TURN_UNTIL_RAD: f64 = 0.35;
/// Longest turn back, seconds.
pub const TURN_MAX_S: f64 = 15.0;
/// Track DAC counts above stop used for the turn back.
const TURN_COUNTS: u8 = 20;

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
}

impl std::fmt::Debug for Replanner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Replanner")
            .field("known", &self.known.len())
            .field("planner", &self.planner.name())
            .field("goal", &self.goal)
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
        }
    }

    /// The configuration space of the known map plus the local map's
    /// occupied cells (ids `local-0`, `local-1`, …).
    pub fn cspace(&self, map: &LocalMap) -> Result<ConfigSpace, CSpaceError> {
        let mut obstacles = self.known.clone();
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
                    c.distance(self.goal) > keep_off && !by_wall
                })
                .enumerate()
                .map(|(i, r)| Obstacle {
                    id: format!("local-{i}"),
                    shape: Shape::Rect(r),
                }),
        );
        ConfigSpace::new(&obstacles, &self.arena, &self.settings)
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
        let cs = self.cspace(map)?;
        let mut path = vec![from];
        let start = if cs.is_point_free(from) {
            from
        } else {
            let back = trail
                .iter()
                .rev()
                .copied()
                .find(|&p| cs.is_point_free(p))
                .ok_or(ReplanError::NoFreeStart)?;
            path.push(back);
            back
        };
        let leg = self.planner.plan(&cs, start, self.goal)?;
        path.extend(leg.waypoints.into_iter().skip(1));
        path.dedup();
        Ok(path)
    }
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
        }
    }

    /// Whether the robot is turning back in place after a re-plan.
    pub fn is_turning_back(&self) -> bool {
        self.turning.is_some()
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
        turn.odometry.update(counts, &turn.command);
        let pose = turn.odometry.pose();
        let t = io.now().as_secs_f64();
        let target = turn.path.get(1).copied().unwrap_or(pose.position());
        let err = wrap_angle((target - pose.position()).angle() - pose.theta);
        if err.abs() < TURN_UNTIL_RAD || t >= turn.until_s {
            let turn = self.turning.take().expect("checked");
            let mut path = turn.path;
            path[0] = pose.position();
            path.dedup();
            io.write_motors(MotorCommand::STOP)?;
            if path.len() >= 2 {
                *nav = Navigator::new(nav.pilot().clone(), &path, pose, self.config)?
                    .keeping_guard_of(nav);
            }
            self.monitor.reset(t);
            return Ok(None);
        }
        let on = fuzzynav_hal::constants::DAC_STOP + TURN_COUNTS;
        let stop = fuzzynav_hal::constants::DAC_STOP;
        // Counter-rotate: CCW (err > 0) is left back, right forward.
        turn.command = if err > 0.0 {
            MotorCommand {
                left_forward: stop,
                left_reverse: on,
                right_forward: on,
                right_reverse: stop,
            }
        } else {
            MotorCommand {
                left_forward: on,
                left_reverse: stop,
                right_forward: stop,
                right_reverse: on,
            }
        };
        let command = turn.command;
        io.write_motors(command)?;
        self.readings.clear();
        for i in 0..io.pod_count() {
            let r = io.read_pod(i)?;
            self.readings.push(r);
        }
        self.map.update(pose, io.pod_mounts(), &self.readings);
        io.wait(self.config.cycle)?;
        let mut report = self
            .last
            .unwrap_or_else(|| panic!("a turn back follows a cycle"));
        report.cycle += 1;
        report.time = io.now();
        report.pose = pose;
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
        let progress = progress_along(nav.path(), here);
        let avoiding = report.mode == Mode::Avoiding;
        let Some(blockage) = self.monitor.observe(t, progress, avoiding) else {
            return Ok(report);
        };
        self.monitor.reset(t);
        if self.events.len() >= self.max_replans {
            return Ok(report);
        }
        let result = self
            .replanner
            .replan(&self.map, here, &self.trail)
            .and_then(|path| {
                let fresh = Navigator::new(nav.pilot().clone(), &path, report.pose, self.config)?
                    .keeping_guard_of(nav);
                Ok((fresh, path))
            });
        let result = match result {
            Ok((fresh, path)) => {
                let first = path[1] - path[0];
                if wrap_angle(first.angle() - report.pose.theta).abs() > std::f64::consts::FRAC_PI_2
                {
                    self.turning = Some(TurnBack {
                        odometry: Odometry::new(report.pose, self.config.odometry),
                        path: path.clone(),
                        command: MotorCommand::STOP,
                        until_s: t + TURN_MAX_S,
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
}
