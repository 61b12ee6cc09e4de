//! One mission, end to end: scenario → configuration space → planner →
//! simulated robot → navigator and pilot, cycle by cycle.
//!
//! `fuzzynav run`, `fuzzynav campaign`, the robot daemon and the GUI all
//! drive this same type, so a robot behaves the same whichever front end
//! watches it. [`Mission::new`] does everything that can fail on bad input
//! (loading, planning, building the simulator and the navigator) before a
//! single cycle runs; [`Mission::step`] runs one 200 ms control cycle and
//! records it; the mission ends when the goal is reached, the robot
//! collides, makes no progress for [`MissionOptions::stuck_after_s`], or the
//! time limit runs out. [`Mission::summary`] judges the run.

// The robot daemon and the GUI use parts of this API that `run` does not.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use fuzzynav_geom::{Pose, Rect, Segment, Shape, ShapeQuery, Vec2};
use fuzzynav_nav::{CycleReport, Mode, Navigator, NavigatorConfig, Pilot};
use fuzzynav_plan::PlanSpace;
use fuzzynav_sim::Simulator;
use fuzzynav_world::Scenario;
use serde::Serialize;

/// Settings of a mission that are not part of the scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionOptions {
    /// Simulator seed; `None`: the scenario's own.
    pub seed: Option<u64>,
    /// Give up after this much simulated time; `None`: from the path
    /// length (four times the time at a tenth of top speed... see
    /// [`default_time_limit`]).
    pub max_time_s: Option<f64>,
    /// Give up when the robot has not got closer along the path for this
    /// long (simulated seconds).
    pub stuck_after_s: f64,
    /// Keep every cycle's row (figures and CSV need it; campaigns do not).
    pub record: bool,
    /// The footprint guard with its remembered infrared contacts
    /// (`fuzzynav_nav::guard`) and the infrared reflex
    /// (`fuzzynav_nav::reflex`), all beyond the thesis. `false` runs the
    /// thesis's pilot alone (`--no-guard`).
    pub guard: bool,
}

impl Default for MissionOptions {
    fn default() -> Self {
        MissionOptions {
            seed: None,
            max_time_s: None,
            stuck_after_s: 40.0,
            record: true,
            guard: true,
        }
    }
}

/// Time limit for a path: generous enough for detours round unmapped
/// obstacles, short enough that a lost robot does not run forever.
pub fn default_time_limit(path_length_m: f64) -> f64 {
    (120.0 + 8.0 * path_length_m / fuzzynav_hal::constants::MAX_SPEED).max(120.0)
}

/// One control cycle, as recorded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryRow {
    /// The navigator's report for the cycle.
    pub report: CycleReport,
    /// Ground truth at the start of the cycle (from the simulator).
    pub truth: Pose,
    /// Distance of the true position from the planned path, metres.
    pub deviation: f64,
    /// Distance of the estimated position from the planned path, metres.
    pub estimated_deviation: f64,
    /// Clearance of the robot's footprint from the true world, metres.
    pub clearance: f64,
    /// Collisions counted so far.
    pub collisions: usize,
}

/// How a mission ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Outcome {
    /// Still running.
    Running,
    /// The navigator reached the goal.
    Reached,
    /// The robot touched an obstacle or a wall.
    Collided {
        /// When, seconds.
        time_s: f64,
        /// Where (true position), metres.
        at: [f64; 2],
        /// What it hit.
        obstacle: String,
        /// The point of the obstacle that touched the robot, metres.
        touched: [f64; 2],
        /// Which part of the robot touched it ("front-right corner",
        /// "left flank", …): where the pilot was blind.
        part: String,
    },
    /// The navigator arrived by its own (dead-reckoned) estimate, but the
    /// true robot is more than [`GOAL_TOLERANCE`] from the goal: odometry
    /// drift, which a user of the robot would not call arriving.
    OffGoal {
        /// True distance from the goal, metres.
        goal_error_m: f64,
        /// Distance between the estimated and the true position, metres.
        odometry_error_m: f64,
    },
    /// The robot made no progress for too long.
    Stuck {
        /// When the run was given up, seconds.
        time_s: f64,
        /// How long without progress, seconds.
        for_s: f64,
    },
    /// The time limit ran out.
    Timeout {
        /// The limit, seconds.
        limit_s: f64,
    },
}

impl Outcome {
    /// Short name: running, reached, off-goal, collided, stuck, timeout.
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::Running => "running",
            Outcome::Reached => "reached",
            Outcome::OffGoal { .. } => "off-goal",
            Outcome::Collided { .. } => "collided",
            Outcome::Stuck { .. } => "stuck",
            Outcome::Timeout { .. } => "timeout",
        }
    }

    /// One sentence saying what happened.
    pub fn describe(&self) -> String {
        match self {
            Outcome::Running => "still running".to_string(),
            Outcome::Reached => "reached the goal".to_string(),
            Outcome::OffGoal {
                goal_error_m,
                odometry_error_m,
            } => format!(
                "arrived by its own estimate, but {goal_error_m:.2} m from the goal \
                 (dead-reckoning error {odometry_error_m:.2} m)"
            ),
            Outcome::Collided {
                time_s,
                at,
                obstacle,
                part,
                ..
            } => format!(
                "collided with {obstacle} at t = {time_s:.1} s near ({:.2}, {:.2}) m ({part})",
                at[0], at[1]
            ),
            Outcome::Stuck { time_s, for_s } => format!(
                "stuck: no progress along the path for {for_s:.0} s (given up at t = {time_s:.1} s)"
            ),
            Outcome::Timeout { limit_s } => {
                format!("timed out: the goal was not reached within {limit_s:.0} s")
            }
        }
    }
}

/// Name the part of the robot's outline nearest `point` (world frame) when
/// the robot, whose footprint's bounding box is `bb` (robot frame), stands
/// at `pose`: front, rear, a flank, or a corner — the box cut in three
/// along each axis.
fn robot_part(bb: Rect, pose: Pose, point: Vec2) -> String {
    let local = pose.inverse_transform_point(point);
    let third = |v: f64, lo: f64, hi: f64| {
        let u = (v - lo) / (hi - lo);
        if u < 1.0 / 3.0 {
            0
        } else if u > 2.0 / 3.0 {
            2
        } else {
            1
        }
    };
    let along = third(local.x, bb.min.x, bb.max.x);
    let across = third(local.y, bb.min.y, bb.max.y);
    match (along, across) {
        (2, 1) => "front".into(),
        (0, 1) => "rear".into(),
        (1, 2) => "left flank".into(),
        (1, 0) => "right flank".into(),
        (2, 2) => "front-left corner".into(),
        (2, 0) => "front-right corner".into(),
        (0, 2) => "rear-left corner".into(),
        (0, 0) => "rear-right corner".into(),
        _ => "underside".into(),
    }
}

/// How near the goal the true robot must end for a run to count as
/// reached, metres: the navigator's arrival radius (0.2 m, appendix C's
/// `2.0` decimetres) plus 0.1 m of dead-reckoning error. The navigator can
/// only judge arrival from its estimate; the mission judges it from the
/// truth.
pub const GOAL_TOLERANCE: f64 = 0.3;

/// The judged result of a mission (written as `summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Whether the goal was reached with no collision.
    pub reached: bool,
    /// How the run ended.
    pub outcome: Outcome,
    /// Simulated time, seconds.
    pub time_s: f64,
    /// Distance the robot really travelled, metres.
    pub distance_m: f64,
    /// Length of the planned path, metres.
    pub path_length_m: f64,
    /// Largest distance of the true position from the path while tracing
    /// (outside avoidance mode), metres.
    pub max_deviation_m: f64,
    /// Mean of the same, metres.
    pub mean_deviation_m: f64,
    /// Largest distance of the *estimated* position from the path while
    /// tracing — what the robot itself believes (and what the thesis's
    /// figures plot), metres.
    pub max_estimated_deviation_m: f64,
    /// Smallest clearance between the footprint and the true world, metres.
    pub min_clearance_m: f64,
    /// Collisions counted by the simulator.
    pub collisions: usize,
    /// Distance between the final estimated and true positions, metres.
    pub final_odometry_error_m: f64,
    /// Difference between the final estimated and true headings, degrees.
    pub final_heading_error_deg: f64,
    /// Distance between the final true position and the goal, metres.
    pub goal_error_m: f64,
    /// Control cycles run.
    pub cycles: u64,
    /// Fraction of cycles spent in avoidance mode.
    pub avoidance_fraction: f64,
    /// Mean commanded speed V (0…30) over the run.
    pub mean_v: f64,
    /// The planner that made the path.
    pub planner: String,
    /// The planned way-points, metres.
    pub path: Vec<[f64; 2]>,
    /// Where the rule bases came from.
    pub controllers: String,
    /// Simulator seed.
    pub seed: u64,
}

/// A mission in progress.
pub struct Mission {
    name: String,
    scenario: Scenario,
    planner: String,
    space: PlanSpace,
    path: Vec<Vec2>,
    path_length: f64,
    sim: Simulator,
    navigator: Navigator,
    options: MissionOptions,
    seed: u64,
    time_limit: f64,
    rows: Vec<TrajectoryRow>,
    outcome: Outcome,
    // Running statistics (kept even when rows are not recorded).
    cycles: u64,
    avoiding_cycles: u64,
    v_sum: f64,
    dev_max: f64,
    dev_sum: f64,
    dev_n: u64,
    est_dev_max: f64,
    min_clearance: f64,
    distance: f64,
    last_truth: Pose,
    best_progress: f64,
    last_progress_time: f64,
    /// Beyond the thesis: local map and re-planning (`run --replan`).
    replanning: Option<fuzzynav_nav::replan::Replanning>,
}

impl Mission {
    /// Plan on the scenario's known map and set up the simulated robot and
    /// the navigator. Fails — before anything runs — when the scenario has
    /// no path to its goal or the robot cannot be built.
    pub fn new(
        scenario: &Scenario,
        name: &str,
        pilot: Pilot,
        options: MissionOptions,
    ) -> anyhow::Result<Mission> {
        let space = plan_space(scenario)?;
        let (planner, path) = plan_path(scenario, &space)?;
        let path_length = path.windows(2).map(|w| w[0].distance(w[1])).sum::<f64>();
        let seed = options.seed.unwrap_or(scenario.seed);
        let sim = Simulator::new(scenario, seed)
            .with_context(|| format!("cannot simulate the robot of {name}"))?;
        {
            use fuzzynav_hal::RobotIo;
            let layout = fuzzynav_nav::input::SonarLayout::new(sim.pod_mounts());
            if !layout.covers_front_left_right() {
                bail!(
                    "{name}: the pilot needs sonar pods looking ahead (within 25°), to the left and to the right; this robot's {} pod(s) do not cover all three",
                    layout.len()
                );
            }
        }
        let start = scenario.start();
        let mut config = navigator_config(scenario);
        if !options.guard {
            config.guard = None;
            config.infrared_reflex = None;
        }
        let navigator = Navigator::new(pilot, &path, start, config)
            .with_context(|| format!("cannot start the navigator on {name}"))?
            .with_known_map(known_map(scenario));
        let time_limit = options
            .max_time_s
            .unwrap_or_else(|| default_time_limit(path_length));
        if !(time_limit.is_finite() && time_limit > 0.0) {
            bail!("the time limit must be a positive number of seconds, got {time_limit}");
        }
        let truth = sim.true_pose();
        Ok(Mission {
            name: name.to_string(),
            scenario: scenario.clone(),
            planner,
            space,
            path,
            path_length,
            sim,
            navigator,
            options,
            seed,
            time_limit,
            rows: Vec::new(),
            outcome: Outcome::Running,
            cycles: 0,
            avoiding_cycles: 0,
            v_sum: 0.0,
            dev_max: 0.0,
            dev_sum: 0.0,
            dev_n: 0,
            est_dev_max: 0.0,
            min_clearance: f64::INFINITY,
            distance: 0.0,
            last_truth: truth,
            best_progress: 0.0,
            last_progress_time: 0.0,
            replanning: None,
        })
    }

    /// Run one control cycle (nothing happens once the mission is over).
    pub fn step(&mut self) -> anyhow::Result<Option<&TrajectoryRow>> {
        if self.finished() {
            return Ok(None);
        }
        let truth = self.sim.true_pose();
        let collisions_before = self.sim.collisions().len();
        let report = match &mut self.replanning {
            Some(r) => r.step(&mut self.navigator, &mut self.sim),
            None => self.navigator.step(&mut self.sim),
        }
        .context("the robot's hardware failed")?;
        let t = self.sim.time();
        if self.replanning.is_some() && self.navigator.path() != self.path.as_slice() {
            // Re-planned: deviation and progress are measured on the new path.
            self.path = self.navigator.path().to_vec();
            self.best_progress = arc_length_at(&self.path, self.sim.true_pose().position());
            self.last_progress_time = t;
        }

        let deviation = distance_to_path(&self.path, truth.position());
        let estimated_deviation = distance_to_path(&self.path, report.pose.position());
        let clearance = clearance(&self.scenario, &truth, report.time.as_secs_f64());
        self.cycles += 1;
        self.v_sum += report.pilot.v;
        if report.mode == Mode::Avoiding {
            self.avoiding_cycles += 1;
        } else if report.mode == Mode::Tracing {
            self.dev_max = self.dev_max.max(deviation);
            self.est_dev_max = self.est_dev_max.max(estimated_deviation);
            self.dev_sum += deviation;
            self.dev_n += 1;
        }
        self.min_clearance = self.min_clearance.min(clearance);
        let now = self.sim.true_pose();
        self.distance += now.position().distance(self.last_truth.position());
        self.last_truth = now;

        // Progress: how far along the path the nearest point of the path is.
        let progress = arc_length_at(&self.path, now.position());
        if progress > self.best_progress + 0.05 {
            self.best_progress = progress;
            self.last_progress_time = t;
        }

        let collisions = self.sim.collisions();
        self.outcome = if collisions.len() > collisions_before {
            let c = &collisions[collisions_before];
            let pose = Pose::new(c.x, c.y, c.theta);
            Outcome::Collided {
                time_s: c.time,
                at: [c.x, c.y],
                obstacle: obstacle_name(&self.scenario, &c.obstacle),
                touched: c.point,
                part: robot_part(
                    self.scenario.robot.footprint.bounding_box(),
                    pose,
                    Vec2::new(c.point[0], c.point[1]),
                ),
            }
        } else if report.arrived {
            let truth = self.sim.true_pose().position();
            let goal_error_m = truth.distance(self.scenario.goal());
            if goal_error_m <= GOAL_TOLERANCE {
                Outcome::Reached
            } else {
                Outcome::OffGoal {
                    goal_error_m,
                    odometry_error_m: truth.distance(report.pose.position()),
                }
            }
        } else if t - self.last_progress_time > self.options.stuck_after_s {
            Outcome::Stuck {
                time_s: t,
                for_s: t - self.last_progress_time,
            }
        } else if t >= self.time_limit {
            Outcome::Timeout {
                limit_s: self.time_limit,
            }
        } else {
            Outcome::Running
        };
        if self.outcome != Outcome::Running && self.outcome != Outcome::Reached {
            // Stop the robot where it is, as the PC's stop command would.
            use fuzzynav_hal::RobotIo;
            let _ = self.sim.write_motors(fuzzynav_hal::MotorCommand::STOP);
        }

        let row = TrajectoryRow {
            report,
            truth,
            deviation,
            estimated_deviation,
            clearance,
            collisions: self.sim.collisions().len(),
        };
        if self.options.record {
            self.rows.push(row);
            Ok(self.rows.last())
        } else {
            self.rows.clear();
            self.rows.push(row);
            Ok(self.rows.last())
        }
    }

    /// Beyond the thesis: build a sonar local map as the robot drives and
    /// re-plan (scenario's planner, known map + local map) when the robot
    /// is blocked; see `docs/replanning.md`. Call before the first step.
    pub fn enable_replanning(&mut self) -> anyhow::Result<()> {
        use fuzzynav_nav::local_map::{LocalMap, LocalMapConfig};
        use fuzzynav_nav::replan::{MonitorConfig, Replanner, Replanning};
        let s = &self.scenario;
        let map = LocalMap::new(
            s.arena.bounds(),
            LocalMapConfig {
                robot_radius: s.robot.radius,
                ..LocalMapConfig::default()
            },
        );
        let replanner = Replanner::new(
            s.known.clone(),
            s.arena.clone(),
            fuzzynav_plan::cspace::CSpaceSettings::from_scenario(s),
            scenario_planner(s)?,
            s.goal(),
        );
        self.replanning = Some(Replanning::new(
            self.navigator.pose().position(),
            *self.navigator.config(),
            map,
            MonitorConfig::default(),
            replanner,
            3,
        ));
        Ok(())
    }

    /// The re-plannings so far (empty without [`Mission::enable_replanning`]).
    pub fn replan_events(&self) -> &[fuzzynav_nav::replan::ReplanEvent] {
        self.replanning.as_ref().map_or(&[], |r| r.events())
    }

    /// Run cycles until the mission ends, calling `each` after every cycle.
    pub fn run_to_end(&mut self, mut each: impl FnMut(&Mission)) -> anyhow::Result<()> {
        while !self.finished() {
            self.step()?;
            each(self);
        }
        Ok(())
    }

    /// Whether the mission is over.
    pub fn finished(&self) -> bool {
        self.outcome != Outcome::Running
    }

    /// How it ended (or [`Outcome::Running`]).
    pub fn outcome(&self) -> &Outcome {
        &self.outcome
    }

    /// The scenario's name (or the name the mission was given).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The planned path (way-points, metres).
    pub fn path(&self) -> &[Vec2] {
        &self.path
    }

    /// Length of the planned path, metres.
    pub fn path_length(&self) -> f64 {
        self.path_length
    }

    /// The configuration space the path was planned in.
    pub fn space(&self) -> &PlanSpace {
        &self.space
    }

    /// Furthest point along the path reached so far, metres.
    pub fn progress_m(&self) -> f64 {
        self.best_progress
    }

    /// Recorded cycles.
    pub fn rows(&self) -> &[TrajectoryRow] {
        &self.rows
    }

    /// The simulated robot (ground truth, for figures and logs).
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }

    /// The navigator.
    pub fn navigator(&self) -> &Navigator {
        &self.navigator
    }

    /// Simulated time, seconds.
    pub fn time_s(&self) -> f64 {
        self.sim.time()
    }

    /// The judged result so far.
    pub fn summary(&self) -> Summary {
        let truth = self.sim.true_pose();
        let est = self.navigator.pose();
        let heading_err = fuzzynav_nav::odometry::wrap_angle(est.theta - truth.theta);
        Summary {
            scenario: self.name.clone(),
            reached: self.outcome == Outcome::Reached && self.sim.collisions().is_empty(),
            outcome: self.outcome.clone(),
            time_s: self.sim.time(),
            distance_m: self.distance,
            path_length_m: self.path_length,
            max_deviation_m: self.dev_max,
            mean_deviation_m: if self.dev_n == 0 {
                0.0
            } else {
                self.dev_sum / self.dev_n as f64
            },
            max_estimated_deviation_m: self.est_dev_max,
            min_clearance_m: if self.min_clearance.is_finite() {
                self.min_clearance
            } else {
                0.0
            },
            collisions: self.sim.collisions().len(),
            final_odometry_error_m: est.position().distance(truth.position()),
            final_heading_error_deg: heading_err.to_degrees(),
            goal_error_m: truth.position().distance(self.scenario.goal()),
            cycles: self.cycles,
            avoidance_fraction: if self.cycles == 0 {
                0.0
            } else {
                self.avoiding_cycles as f64 / self.cycles as f64
            },
            mean_v: if self.cycles == 0 {
                0.0
            } else {
                self.v_sum / self.cycles as f64
            },
            planner: self.planner.clone(),
            path: self.path.iter().map(|p| [p.x, p.y]).collect(),
            controllers: self.navigator.pilot().source().to_string(),
            seed: self.seed,
        }
    }

    /// Write the figure (SVG and PNG), `trajectory.csv` and `summary.json`
    /// into `dir` (which must exist); returns the paths written.
    pub fn write_outputs(&self, dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
        let mut written = Vec::new();
        let svg = crate::run_figure::svg(self);
        let [svg_path, png_path] = crate::figure::save_svg_and_png(&svg, &dir.join("figure"))?;
        written.push(svg_path);
        written.push(png_path);
        let csv = dir.join("trajectory.csv");
        write_trajectory(&self.rows, &csv)
            .with_context(|| format!("cannot write {}", csv.display()))?;
        written.push(csv);
        let json = dir.join("summary.json");
        std::fs::write(&json, serde_json::to_string_pretty(&self.summary())? + "\n")
            .with_context(|| format!("cannot write {}", json.display()))?;
        written.push(json);
        Ok(written)
    }
}

/// The configuration space of the scenario's known map
/// ([`fuzzynav_plan::cspace::ConfigSpace`]: every known obstacle grown by
/// the robot radius plus the planner's margin, merged where the robot could
/// not pass between them, inside the arena shrunk by the same growth), in
/// the form the planners search.
pub fn plan_space(scenario: &Scenario) -> anyhow::Result<PlanSpace> {
    let cs = fuzzynav_plan::cspace::ConfigSpace::from_scenario(scenario).with_context(|| {
        format!(
            "cannot build the configuration space of `{}`",
            scenario.name
        )
    })?;
    let polygons = cs.obstacles().iter().map(|g| g.polygon.clone()).collect();
    let labels = cs
        .obstacles()
        .iter()
        .map(|g| {
            if g.is_merged() {
                format!("merged known obstacles `{}` (grown)", g.label())
            } else {
                format!("known obstacle `{}` (grown)", g.label())
            }
        })
        .collect();
    Ok(PlanSpace::new(polygons, labels, cs.free_bounds()))
}

/// Plan start → way-points → goal with the scenario's planner.
pub fn plan_path(scenario: &Scenario, space: &PlanSpace) -> anyhow::Result<(String, Vec<Vec2>)> {
    let planner = scenario_planner(scenario)?;
    let mut points = vec![scenario.start().position()];
    for (i, &goal) in scenario.waypoints.iter().enumerate() {
        let from = *points.last().expect("never empty");
        let leg = planner.plan_in(space, from, goal).with_context(|| {
            if scenario.waypoints.len() == 1 {
                format!("no path to the goal of scenario `{}`", scenario.name)
            } else {
                format!(
                    "no path to way-point {} of scenario `{}`",
                    i + 1,
                    scenario.name
                )
            }
        })?;
        points.extend(leg.waypoints.into_iter().skip(1));
    }
    points.dedup();
    if points.len() < 2 {
        bail!(
            "scenario `{}`: the robot already stands on its goal",
            scenario.name
        );
    }
    Ok((planner.name().to_string(), points))
}

/// The scenario's planner with its settings, as [`plan_path`] builds it
/// (for re-planning).
pub fn scenario_planner(scenario: &Scenario) -> anyhow::Result<Box<dyn fuzzynav_plan::Planner>> {
    use fuzzynav_plan::planner::PlannerKind;
    let settings = &scenario.planner;
    let kind = settings.name;
    let mut params: Vec<(String, f64)> = settings
        .options
        .iter()
        .map(|(k, v)| (k.clone(), *v))
        .collect();
    let has = |k: &str, params: &Vec<(String, f64)>| params.iter().any(|(n, _)| n == k);
    match kind {
        PlannerKind::Warren if !has("epsilon", &params) => {
            params.push(("epsilon".into(), settings.epsilon));
        }
        PlannerKind::Grid | PlannerKind::Theta if !has("resolution", &params) => {
            params.push(("resolution".into(), settings.resolution));
        }
        _ => {}
    }
    fuzzynav_plan::planner::build_planner(kind, &params)
        .with_context(|| format!("cannot build the {} planner", kind.name()))
}

/// Distance from `p` to the polyline `path`.
pub fn distance_to_path(path: &[Vec2], p: Vec2) -> f64 {
    match path {
        [] => f64::INFINITY,
        [only] => only.distance(p),
        _ => path
            .windows(2)
            .map(|w| Segment::new(w[0], w[1]).distance_to_point(p))
            .fold(f64::INFINITY, f64::min),
    }
}

/// Arc length along `path` of the path's point nearest to `p`.
pub fn arc_length_at(path: &[Vec2], p: Vec2) -> f64 {
    let mut best = (f64::INFINITY, 0.0);
    let mut s0 = 0.0;
    for w in path.windows(2) {
        let seg = Segment::new(w[0], w[1]);
        let t = seg.closest_parameter(p);
        let d = seg.at(t).distance(p);
        if d < best.0 - 1e-12 {
            best = (d, s0 + t * seg.length());
        }
        s0 += seg.length();
    }
    best.1
}

/// Clearance between the robot's footprint at `pose` and the true world
/// (known, unmapped and moving obstacles at time `t`, and the walls).
pub fn clearance(scenario: &Scenario, pose: &Pose, t: f64) -> f64 {
    let footprint = scenario.robot.footprint_at(pose);
    let verts = footprint.vertices();
    let mut best = f64::INFINITY;
    if scenario.arena.walls {
        for &v in verts {
            best = best.min(scenario.arena.distance_to_wall(v));
        }
    }
    let reach = scenario.robot.radius;
    let mut consider = |shape: &Shape| {
        // Cheap reject: the shape's box is farther than the best so far.
        let bb = shape.bounding_box();
        let c = pose.position();
        let dx = (bb.min.x - c.x).max(c.x - bb.max.x).max(0.0);
        let dy = (bb.min.y - c.y).max(c.y - bb.max.y).max(0.0);
        if dx.hypot(dy) - reach > best {
            return;
        }
        let d = match shape {
            Shape::Circle(circle) => {
                (footprint.distance_to_point(circle.center) - circle.radius).max(0.0)
            }
            other => {
                let poly = other.to_polygon(1e-3);
                let a = verts
                    .iter()
                    .map(|&v| other.distance_to_point(v))
                    .fold(f64::INFINITY, f64::min);
                let b = poly
                    .vertices()
                    .iter()
                    .map(|&v| footprint.distance_to_point(v))
                    .fold(f64::INFINITY, f64::min);
                a.min(b)
            }
        };
        best = best.min(d);
    };
    for o in scenario.static_obstacles() {
        consider(&o.shape);
    }
    for m in &scenario.moving {
        consider(&m.shape_at(t));
    }
    best
}

/// "unmapped obstacle `box`", "the wall", … for an obstacle the simulator names.
fn obstacle_name(scenario: &Scenario, id: &fuzzynav_sim::ObstacleId) -> String {
    use fuzzynav_sim::ObstacleKind;
    let named = |kind: &str, list: Option<&str>| match list {
        Some(n) => format!("{kind} obstacle `{n}`"),
        None => format!("{kind} obstacle #{}", id.index),
    };
    match id.kind {
        ObstacleKind::Known => named("known", scenario.known.get(id.index).map(|o| o.id.as_str())),
        ObstacleKind::Unmapped => named(
            "unmapped",
            scenario.unmapped.get(id.index).map(|o| o.id.as_str()),
        ),
        ObstacleKind::Moving => named(
            "moving",
            scenario.moving.get(id.index).map(|o| o.id.as_str()),
        ),
        ObstacleKind::Wall => format!("the arena wall ({id})"),
    }
}

/// CSV header of the trajectory file; units in the names.
pub const TRAJECTORY_HEADER: &str = "cycle,t_s,true_x_m,true_y_m,true_theta_rad,est_x_m,est_y_m,est_theta_rad,\
segment,a_deg,d_cm,df,dl,dr,df2,k,st,vt,sa,va,s,v,left_dac,right_dac,mode,deviation_m,est_deviation_m,clearance_m,collisions,guarded,reflex";

/// A track's DAC count for the trajectory: the forward channel's, or the
/// reverse channel's negated while that one drives (the footprint guard
/// backs off that way when `GuardConfig::back_off` is on).
fn dac(forward: u8, reverse: u8) -> i32 {
    if reverse > forward {
        -i32::from(reverse)
    } else {
        i32::from(forward)
    }
}

/// Write the trajectory as CSV (one row per cycle; `guarded` is 1 where the
/// footprint guard replaced the pilot's command, `reflex` 1 where the
/// infrared reflex changed its steering; `s`, `v` are the pilot's own).
pub fn write_trajectory(rows: &[TrajectoryRow], path: &Path) -> std::io::Result<()> {
    use std::io::Write;
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(out, "{TRAJECTORY_HEADER}")?;
    for r in rows {
        let c = &r.report;
        let p = &c.pilot;
        writeln!(
            out,
            "{},{:.1},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{},{:.2},{:.2},{},{},{},{},{:.4},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{},{},{},{:.4},{:.4},{:.4},{},{},{}",
            c.cycle,
            c.time.as_secs_f64(),
            r.truth.x,
            r.truth.y,
            r.truth.theta,
            c.pose.x,
            c.pose.y,
            c.pose.theta,
            c.segment,
            c.path.a_deg,
            c.path.d_cm,
            c.sonar.df,
            c.sonar.dl,
            c.sonar.dr,
            c.sonar.df2,
            p.k,
            p.st,
            p.vt,
            p.sa,
            p.va,
            p.s,
            p.v,
            dac(c.motors.left_forward, c.motors.left_reverse),
            dac(c.motors.right_forward, c.motors.right_reverse),
            c.mode,
            r.deviation,
            r.estimated_deviation,
            r.clearance,
            r.collisions,
            u8::from(c.guarded),
            u8::from(c.reflex)
        )?;
    }
    out.flush()
}

/// A one-screen summary for people.
pub fn format_summary(s: &Summary) -> String {
    let mut out = String::new();
    let line = |out: &mut String, k: &str, v: String| {
        out.push_str(&format!("  {k:<28} {v}\n"));
    };
    out.push_str(&format!("{}: {}\n", s.scenario, s.outcome.describe()));
    line(
        &mut out,
        "time",
        format!("{:.1} s ({} cycles)", s.time_s, s.cycles),
    );
    line(
        &mut out,
        "distance travelled",
        format!(
            "{:.2} m (path {:.2} m, {} way-points, {})",
            s.distance_m,
            s.path_length_m,
            s.path.len(),
            s.planner
        ),
    );
    line(&mut out, "goal error", format!("{:.3} m", s.goal_error_m));
    line(
        &mut out,
        "deviation while tracing",
        format!(
            "max {:.3} m, mean {:.3} m (estimate: max {:.3} m)",
            s.max_deviation_m, s.mean_deviation_m, s.max_estimated_deviation_m
        ),
    );
    line(
        &mut out,
        "minimum clearance",
        format!("{:.3} m", s.min_clearance_m),
    );
    line(&mut out, "collisions", s.collisions.to_string());
    line(
        &mut out,
        "final odometry error",
        format!(
            "{:.3} m, {:.1}°",
            s.final_odometry_error_m, s.final_heading_error_deg
        ),
    );
    line(
        &mut out,
        "avoidance",
        format!(
            "{:.0} % of cycles; mean V {:.1} of 30",
            100.0 * s.avoidance_fraction,
            s.mean_v
        ),
    );
    line(&mut out, "controllers", s.controllers.clone());
    out
}

/// The built-in default scenario: thesis fig. 24, an unmapped box on the
/// planned path.
pub const DEFAULT_SCENARIO: &str = include_str!("../../../scenarios/fig24_unmapped_box.toml");

/// The scenario a run asks for: a file, a campaign scene, or the default.
/// Returns the scenario and the name to report it by.
pub fn load_scenario(
    file: Option<&Path>,
    campaign_seed: Option<u64>,
) -> anyhow::Result<(Scenario, String)> {
    match (file, campaign_seed) {
        (Some(path), _) => {
            let s = Scenario::load(path).map_err(|e| anyhow::anyhow!("{e}"))?;
            let name = s.name.clone();
            Ok((s, name))
        }
        (None, Some(seed)) => {
            let s = crate::cmd::campaign::scene(seed)?;
            Ok((s, format!("campaign scene {seed}")))
        }
        (None, None) => {
            let s = Scenario::from_toml_str(DEFAULT_SCENARIO, "built-in fig24_unmapped_box.toml")
                .map_err(|e| anyhow::anyhow!("{e}"))?;
            let name = s.name.clone();
            Ok((s, name))
        }
    }
}

/// The pilot: the built-in thesis controllers, or the three rule bases in
/// `dir`.
pub fn load_pilot(dir: Option<&Path>) -> anyhow::Result<Pilot> {
    match dir {
        None => Ok(Pilot::thesis()),
        Some(d) => {
            if !d.is_dir() {
                bail!(
                    "--controller {}: not a folder (it must hold tracing.fcl, avoidance.fcl and weight.fcl)",
                    d.display()
                );
            }
            Pilot::load_dir(d).map_err(|e| anyhow::anyhow!("{e}"))
        }
    }
}

/// Length of a polyline, metres.
pub fn path_length(path: &[Vec2]) -> f64 {
    path.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// The point at arc length `s` along `path` (clamped to its ends).
pub fn point_at(path: &[Vec2], s: f64) -> Vec2 {
    let mut left = s.max(0.0);
    for w in path.windows(2) {
        let l = w[0].distance(w[1]);
        if left <= l && l > 0.0 {
            return w[0].lerp(w[1], left / l);
        }
        left -= l;
    }
    *path.last().expect("a path has points")
}

/// Unit direction of the path at arc length `s`.
pub fn direction_at(path: &[Vec2], s: f64) -> Vec2 {
    let mut left = s.max(0.0);
    for w in path.windows(2) {
        let l = w[0].distance(w[1]);
        if left <= l && l > 0.0 {
            return (w[1] - w[0]) / l;
        }
        left -= l;
    }
    let n = path.len();
    (path[n - 1] - path[n - 2])
        .normalized()
        .unwrap_or(Vec2::new(1.0, 0.0))
}

/// What the robot is given of the world: the known obstacles and, if the
/// arena is walled, its walls (the thesis downloads the map with the path).
pub fn known_map(scenario: &Scenario) -> fuzzynav_nav::guard::KnownMap {
    let walls = scenario.arena.walls.then(|| scenario.arena.bounds());
    fuzzynav_nav::guard::KnownMap::new(scenario.known.iter().map(|o| &o.shape), walls)
}

/// The navigator's settings for this scenario's robot: the Tag robot's
/// defaults, with dead reckoning using the robot's own track width (a
/// robot knows its build; the simulator drives with the same width).
pub fn navigator_config(scenario: &Scenario) -> NavigatorConfig {
    let mut config = NavigatorConfig::default();
    config.odometry.track_separation = scenario.robot.track_width;
    if let Some(g) = &mut config.guard {
        g.footprint = scenario.robot.footprint.bounding_box();
        if let Some(ir) = scenario
            .robot
            .pods
            .iter()
            .map(|p| p.infrared_range)
            .filter(|&r| r > 0.0)
            .reduce(f64::min)
        {
            g.infrared_range = ir;
        }
    }
    config
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dead_reckoning_uses_the_scenarios_track_width() {
        let (mut scenario, _) = load_scenario(None, None).unwrap();
        assert_eq!(
            navigator_config(&scenario).odometry.track_separation,
            fuzzynav_hal::constants::TRACK_SEPARATION
        );
        scenario.robot.track_width = 0.3;
        assert_eq!(navigator_config(&scenario).odometry.track_separation, 0.3);
    }

    #[test]
    fn a_collision_names_the_part_of_the_robot_that_touched() {
        let bb = Rect::new(Vec2::new(-0.15, -0.13), Vec2::new(0.15, 0.13)).unwrap();
        // Facing north (+y): the robot's left is west (−x).
        let pose = Pose::new(2.0, 1.0, std::f64::consts::FRAC_PI_2);
        let at = |x: f64, y: f64| robot_part(bb, pose, Vec2::new(2.0 + x, 1.0 + y));
        assert_eq!(at(0.0, 0.15), "front");
        assert_eq!(at(0.0, -0.15), "rear");
        assert_eq!(at(-0.13, 0.0), "left flank");
        assert_eq!(at(0.13, 0.0), "right flank");
        assert_eq!(at(-0.13, 0.15), "front-left corner");
        assert_eq!(at(0.13, 0.15), "front-right corner");
        assert_eq!(at(-0.12, -0.14), "rear-left corner");
        assert_eq!(at(0.12, -0.14), "rear-right corner");
    }
}
