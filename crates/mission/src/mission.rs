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

use anyhow::{bail, Context};
use fuzzynav_geom::{Pose, Vec2};
use fuzzynav_nav::{Mode, Navigator, Pilot};
use fuzzynav_plan::PlanSpace;
use fuzzynav_sim::Simulator;
use fuzzynav_world::Scenario;

use crate::measure::{arc_length_at, clearance, distance_to_path};
use crate::outcome::{obstacle_name, robot_part};
use crate::setup::{known_map, plan_path, plan_space, scenario_planner};
use crate::{Outcome, Summary, TrajectoryRow, GOAL_TOLERANCE};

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
    /// Which system drives the robot; `None`: the scenario's
    /// `[navigator] profile` (default fuzzynav). The profile's settings
    /// ([`fuzzynav_nav::ProfileSettings`]) set up the planner, the
    /// navigator and — where the pilot passed in is a built-in one — its
    /// rule bases (a `--controller` folder is used as given).
    pub profile: Option<fuzzynav_nav::Profile>,
    /// Settings that replace the profile's (one setting changed, to
    /// measure what it does: `fuzzynav reproduce --ablation`); `None`: the
    /// profile's own.
    pub settings: Option<fuzzynav_nav::ProfileSettings>,
    /// The footprint guard with its remembered infrared contacts
    /// (`fuzzynav_nav::guard`), where the profile has it. `false` is
    /// exactly the profile minus the guard (`--no-guard`); the
    /// map-explained echoes, which apply only with the guard, go with it.
    pub guard: bool,
    /// Beyond the thesis: the sonar local map and re-planning when the
    /// robot is blocked ([`Mission::enable_replanning`],
    /// `docs/replanning.md`), applied only together with
    /// [`MissionOptions::guard`]. Off by default: measured on campaigns it
    /// does not help (seeds 1 and 1001: +0.2 and 0 points, collisions 1 → 2;
    /// held-out seed 2001: −0.6 points) and costs about 4× the wall time;
    /// `run --replan` turns it on, and so do the campaign classes with no
    /// map of their obstacles (`campaign::SceneClass::replans`).
    pub replan: bool,
    /// Map matching (`fuzzynav_nav::localise`): `None` as the profile has
    /// it (off in both profiles today); `Some(true)` turns it on
    /// (`--map-matching`), `Some(false)` off (`--no-map-matching`: the
    /// navigator drives on dead reckoning alone).
    pub map_matching: Option<bool>,
}

impl Default for MissionOptions {
    fn default() -> Self {
        MissionOptions {
            seed: None,
            max_time_s: None,
            stuck_after_s: 40.0,
            record: true,
            profile: None,
            settings: None,
            guard: true,
            replan: false,
            map_matching: None,
        }
    }
}

/// Time limit for a path: generous enough for detours round unmapped
/// obstacles, short enough that a lost robot does not run forever — and
/// never more than [`MAX_DEFAULT_TIME_LIMIT_S`], so that a huge arena
/// cannot make a run go on for days.
pub fn default_time_limit(path_length_m: f64) -> f64 {
    (120.0 + 8.0 * path_length_m / fuzzynav_hal::constants::MAX_SPEED)
        .clamp(120.0, MAX_DEFAULT_TIME_LIMIT_S)
}

/// Longest default time limit, simulated seconds: two hours, in which the
/// Tag robot drives 2 km, more than the longest path a 1000 m arena
/// (`fuzzynav_world::limits::MAX_ARENA_SIDE`) holds without detours.
pub const MAX_DEFAULT_TIME_LIMIT_S: f64 = 7200.0;

/// Longest time limit a caller may ask for, simulated seconds (a day).
pub const MAX_TIME_LIMIT_S: f64 = 86_400.0;

/// Most rows a mission keeps in memory. Past it every other row is
/// dropped and only every second cycle (then fourth …) is recorded, so a
/// long run keeps its whole trail at a coarser step in bounded memory;
/// the first and the last cycle are always kept.
pub const MAX_RECORDED_ROWS: usize = 50_000;

/// A mission in progress.
pub struct Mission {
    name: String,
    scenario: Scenario,
    planner: String,
    space: PlanSpace,
    path: Vec<Vec2>,
    /// The path planned before the start (`path` changes on a re-plan).
    planned_path: Vec<Vec2>,
    path_length: f64,
    sim: Simulator,
    navigator: Navigator,
    options: MissionOptions,
    seed: u64,
    time_limit: f64,
    rows: Vec<TrajectoryRow>,
    /// Record every `stride`-th cycle (doubles each time the rows reach
    /// [`MAX_RECORDED_ROWS`]).
    stride: u64,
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
    /// Successful re-plans taken over so far (a homing leg the navigator
    /// adds is no re-plan).
    replans: usize,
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
        let profile = options.profile.unwrap_or(scenario.navigator.profile);
        let settings = options
            .settings
            .unwrap_or_else(|| fuzzynav_nav::ProfileSettings::of(profile));
        let mut owned = scenario.clone();
        owned.navigator.profile = settings.profile;
        settings.apply_to_planner(&mut owned.planner);
        let scenario = &owned;
        let pilot = match (pilot.is_built_in(), settings.shared_sets) {
            (false, _) => pilot,
            (true, true) => Pilot::of_profile(fuzzynav_nav::Profile::Thesis),
            (true, false) => Pilot::of_profile(fuzzynav_nav::Profile::Fuzzynav),
        };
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
        let mut config = crate::setup::navigator_config_with(scenario, &settings);
        if !options.guard {
            config.guard = None;
        }
        match options.map_matching {
            Some(false) => config.localise = None,
            Some(true) if config.localise.is_none() => {
                config.localise = Some(fuzzynav_nav::localise::LocaliseConfig::default());
            }
            _ => {}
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
        if time_limit > MAX_TIME_LIMIT_S {
            bail!(
                "the time limit {time_limit} s is more than a day of simulated time (at most {MAX_TIME_LIMIT_S} s)"
            );
        }
        let truth = sim.true_pose();
        let replan = options.replan && options.guard && settings.replanning;
        let mut mission = Mission {
            name: name.to_string(),
            scenario: scenario.clone(),
            planner,
            space,
            planned_path: path.clone(),
            path,
            path_length,
            sim,
            navigator,
            options,
            seed,
            time_limit,
            rows: Vec::new(),
            stride: 1,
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
            replans: 0,
        };
        if replan {
            mission.enable_replanning()?;
        }
        Ok(mission)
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
        let replanned = self
            .replanning
            .as_ref()
            .is_some_and(|r| r.events().iter().filter(|e| e.result.is_ok()).count() > self.replans);
        if replanned {
            self.replans += 1;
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
            self.record(row);
        } else {
            self.rows.clear();
            self.rows.push(row);
        }
        Ok(self.rows.last())
    }

    /// Keep `row` in the bounded record ([`record_bounded`]).
    fn record(&mut self, row: TrajectoryRow) {
        record_bounded(
            &mut self.rows,
            &mut self.stride,
            row,
            MAX_RECORDED_ROWS,
            |r| r.report.cycle,
        );
    }

    /// Beyond the thesis: build a sonar local map as the robot drives and
    /// re-plan (scenario's planner, known map + local map) when the robot
    /// is blocked; see `docs/replanning.md`. Call before the first step
    /// ([`Mission::new`] calls it when [`MissionOptions::replan`] and
    /// [`MissionOptions::guard`] are on).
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

    /// The profile driving the robot.
    pub fn profile(&self) -> fuzzynav_nav::Profile {
        self.scenario.navigator.profile
    }

    /// The scenario, with the profile's planner settings applied.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The planned path (way-points, metres).
    pub fn path(&self) -> &[Vec2] {
        &self.path
    }

    /// The path planned on the known map before the start; the same as
    /// [`Mission::path`] unless the robot re-planned.
    pub fn planned_path(&self) -> &[Vec2] {
        &self.planned_path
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
            profile: self.scenario.navigator.profile.name().to_string(),
            seed: self.seed,
        }
    }
}

/// Push `row` onto `rows`, keeping at most `cap` of them: every
/// `stride`-th cycle and the latest (a row kept only for being the latest
/// is replaced by the next). On reaching `cap` the stride doubles and the
/// rows off it are dropped, the first and the latest always kept. With
/// fewer than `cap` cycles every row is kept, as before the cap.
fn record_bounded<T>(
    rows: &mut Vec<T>,
    stride: &mut u64,
    row: T,
    cap: usize,
    cycle: impl Fn(&T) -> u64,
) {
    let on_stride = |c: u64, s: u64| c % s == 0;
    if rows.len() > 1 && rows.last().is_some_and(|l| !on_stride(cycle(l), *stride)) {
        rows.pop();
    }
    rows.push(row);
    if rows.len() >= cap.max(3) {
        *stride *= 2;
        let last = rows.len() - 1;
        let mut i = 0;
        rows.retain(|r| {
            let keep = i == 0 || i == last || on_stride(cycle(r), *stride);
            i += 1;
            keep
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_record_stays_bounded_and_keeps_the_whole_run_coarser() {
        let (mut rows, mut stride) = (Vec::new(), 1);
        for c in 0..10_000u64 {
            record_bounded(&mut rows, &mut stride, c, 64, |&c| c);
            assert!(rows.len() < 64, "{} rows at cycle {c}", rows.len());
            assert_eq!(rows[0], 0);
            assert_eq!(*rows.last().unwrap(), c);
            assert!(rows.windows(2).all(|w| w[0] < w[1]));
        }
        assert_eq!(stride, 256);
        // Evenly spread: every kept row but the last on the stride.
        assert!(rows[..rows.len() - 1].iter().all(|c| c % stride == 0));
        // Below the cap nothing is dropped.
        let (mut few, mut s) = (Vec::new(), 1);
        for c in 0..63u64 {
            record_bounded(&mut few, &mut s, c, 64, |&c| c);
        }
        assert_eq!(few, (0..63).collect::<Vec<_>>());
    }

    #[test]
    fn the_default_time_limit_is_capped() {
        // Issue #15 item 11: a 1.27e9 m path gave a limit of 3.6e10 s.
        assert_eq!(default_time_limit(1.27e9), MAX_DEFAULT_TIME_LIMIT_S);
        assert_eq!(default_time_limit(0.0), 120.0);
        let ordinary = default_time_limit(10.0);
        assert!(
            (ordinary - (120.0 + 80.0 / 0.28)).abs() < 1e-9,
            "{ordinary}"
        );
    }
}
