//! The navigator (thesis ch. 5 §4, appendix C `run_controller`): hands the
//! path's segments to the pilot one at a time, decides when a segment is
//! done and when the goal is reached, and switches between tracing and
//! avoidance mode.
//!
//! One [`Navigator::step`] is one 200 ms control cycle of the robot code:
//!
//! 1. read and clear the encoders, update the dead-reckoning pose;
//! 2. segment switching ([`SegmentSwitching`]): the next way-point is
//!    reached when the robot is within the arrival radius (0.2 m, the
//!    listing's `2.0` decimetres) of it, or has passed the end of the
//!    current segment (the thesis profile: the listing's own test, on the
//!    previous cycle's pose);
//! 3. when the last way-point is reached: stop the motors, report arrival.
//!    A robot pushed aside that passes the end of the final segment outside
//!    the arrival radius gets one extra leg from where it is back to the
//!    goal; passing the end of that one counts as arrival, as the listing
//!    counts any pass of the end;
//! 4. in avoidance mode: resume from the nearest path segment
//!    (`fndnearstseg`), and leave avoidance once K < 0.4;
//! 5. read the pods, compute A, D and the sonar inputs;
//! 6. enter avoidance mode when K > 0.6 and |A| > 40° (K as left by the
//!    previous cycle, as in `test_controller`);
//! 7. run the pilot;
//! 8. beyond the thesis: apply the reflexes ([`crate::reflex`]) and the
//!    footprint guard ([`crate::guard`]) to the pilot's S and V, write the
//!    motor DACs, wait out the cycle.
//!
//! The listing's `if (avoidance = 1)` is an assignment (always true); the
//! evident intent, a test, is implemented. `fndnearstseg` compares the
//! robot with the segments' start points only; we use the distance to each
//! whole segment from the current one onwards (never backwards), which is
//! what "the nearest path segment" means and cannot pick a segment whose
//! start is near but which runs away from the robot.

use std::time::Duration;

use fuzzynav_geom::{Pose, Vec2};
use fuzzynav_hal::{constants, HalError, MotorCommand, PodReading, RobotIo};

use crate::expected::{self, MapEchoConfig};
use crate::guard::{Guard, GuardConfig, KnownMap};
use crate::input::{
    path_inputs, EchoHold, PathInputs, SonarInputs, SonarLayout, DEFAULT_ECHO_HOLD_FALL,
};
use crate::localise::{Estimate, LocaliseConfig, LocaliseError, Localiser};
use crate::motor::calc_motor_value;
use crate::odometry::{Odometry, OdometryConfig};
use crate::pilot::{Pilot, PilotInputs, PilotOutputs};
use crate::reflex::{infrared_reflex, DEFAULT_INFRARED_REFLEX};

/// Tunable constants of the navigator. The defaults are the improved
/// profile's; [`crate::ProfileSettings::navigator_config`] gives either
/// profile's (the thesis's has every addition off).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavigatorConfig {
    /// A way-point (and the goal) counts as reached within this distance of
    /// the estimated position, metres (the listing's 2 dm).
    pub arrival_radius: f64,
    /// Avoidance mode starts when K exceeds this …
    pub avoid_enter_k: f64,
    /// … and |A| exceeds this many degrees.
    pub avoid_enter_a_deg: f64,
    /// Avoidance mode ends when K falls below this.
    pub avoid_exit_k: f64,
    /// Length of one control cycle.
    pub cycle: Duration,
    /// Robot geometry for dead reckoning.
    pub odometry: OdometryConfig,
    /// How fast a held sonar reading falls, counts per cycle (see
    /// [`EchoHold`]; `f64::INFINITY` feeds the raw readings as the thesis
    /// did).
    pub echo_hold_fall: f64,
    /// The footprint guard (see [`crate::guard`]); `None` writes the
    /// pilot's commands unchecked, as the thesis did.
    pub guard: Option<GuardConfig>,
    /// The infrared reflex (beyond the thesis, [`crate::reflex`]): while a
    /// side pod's infrared detector sees something and the other side's
    /// does not, the steering S is held at least this far (0…85) *away*
    /// from that side. `None` drives the pilot's S as it is.
    pub infrared_reflex: Option<f64>,
    /// Map-explained echoes (beyond the thesis, [`crate::expected`]): while
    /// the robot follows its path, a pod's echo that the downloaded map
    /// explains (a known obstacle or wall, which the planned path already
    /// clears) reads "nothing" to the rule bases. Applied only while the
    /// footprint guard is on (it keeps the robot off what it is no longer
    /// shown). `None` feeds every echo to the pilot, as the thesis did.
    pub map_echoes: Option<MapEchoConfig>,
    /// Infrared fusion (beyond the thesis, [`crate::input::fused_reading`]):
    /// a pod whose infrared detector sees something reads 255 to the rule
    /// bases. `false` gives them the sonar alone, as the thesis did (the
    /// guard and the reflex still use the detectors).
    pub infrared_fusion: bool,
    /// When the navigator moves on to the next segment.
    pub segment_switching: SegmentSwitching,
    /// Map matching (beyond the thesis, [`crate::localise`]): the pose the
    /// navigator — and re-planning — uses is the dead reckoning corrected
    /// against the downloaded map by the pods' readings. `None` uses the
    /// dead reckoning alone, as the thesis did (so does a navigator given
    /// no map, or an empty one).
    pub localise: Option<LocaliseConfig>,
}

/// When the navigator leaves a segment for the next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SegmentSwitching {
    /// Within the arrival radius of the segment's end, or once the
    /// robot's projection onto the segment has passed its end; tested on
    /// this cycle's pose. A robot pushed aside past the end of the final
    /// segment gets one extra leg back to the goal.
    Projection,
    /// The listing's `run_controller`: within the arrival radius (2 dm)
    /// of the next point, or nearer the next point than the current one
    /// *and* farther from the current one than the segment is long;
    /// tested at the top of the loop, on the pose of the previous cycle's
    /// `updateposn`. Leaving the final segment is arrival, wherever the
    /// robot is.
    Listing,
}

impl SegmentSwitching {
    /// Lower-case name, as in docs and tables.
    pub fn name(self) -> &'static str {
        match self {
            SegmentSwitching::Projection => "projection",
            SegmentSwitching::Listing => "listing",
        }
    }
}

impl Default for NavigatorConfig {
    fn default() -> Self {
        NavigatorConfig {
            arrival_radius: 0.2,
            avoid_enter_k: 0.6,
            avoid_enter_a_deg: 40.0,
            avoid_exit_k: 0.4,
            cycle: Duration::from_secs_f64(constants::CONTROL_PERIOD),
            odometry: OdometryConfig::default(),
            echo_hold_fall: DEFAULT_ECHO_HOLD_FALL,
            guard: Some(GuardConfig::default()),
            infrared_reflex: Some(DEFAULT_INFRARED_REFLEX),
            map_echoes: Some(MapEchoConfig::default()),
            infrared_fusion: true,
            segment_switching: SegmentSwitching::Projection,
            // Off, as in the fuzzynav profile (docs/localisation.md).
            localise: None,
        }
    }
}

/// What the navigator is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Mode {
    /// Following the path (the weighted pilot output, K mostly small).
    Tracing,
    /// Going round an obstacle; the segment is re-chosen every cycle.
    Avoiding,
    /// The goal is reached; the motors are stopped.
    Arrived,
}

impl Mode {
    /// Lower-case name, as written in logs.
    pub fn as_str(self) -> &'static str {
        match self {
            Mode::Tracing => "tracing",
            Mode::Avoiding => "avoiding",
            Mode::Arrived => "arrived",
        }
    }
}

impl std::fmt::Display for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Why the navigator cannot start or go on.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum NavError {
    /// A path needs a start and a goal.
    #[error("a path needs at least 2 way-points, got {0}")]
    PathTooShort(usize),
    /// A way-point or the start pose is NaN or infinite.
    #[error("the path or start pose has a non-finite coordinate (way-point {0})")]
    NonFinite(usize),
    /// The robot lacks a front, a left or a right sonar.
    #[error("the pilot needs sonars looking front, left and right; this robot's {0} pod(s) do not cover all three")]
    SensorLayout(usize),
    /// The hardware failed.
    #[error(transparent)]
    Hal(#[from] HalError),
    /// A map-matching setting is out of range.
    #[error(transparent)]
    Localise(#[from] LocaliseError),
}

/// Everything one control cycle saw and did: the telemetry of the robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleReport {
    /// Cycle number, from 0.
    pub cycle: u64,
    /// Robot clock at the start of the cycle.
    pub time: Duration,
    /// Dead-reckoning pose estimate after this cycle's encoder update.
    pub pose: Pose,
    /// Index of the path segment being traced (segment i runs from
    /// way-point i to i + 1).
    pub segment: usize,
    /// A, D (and the unclipped offset) against that segment.
    pub path: PathInputs,
    /// DF, DL, DR, DF2 as given to the pilot.
    pub sonar: SonarInputs,
    /// Any tactile switch pressed.
    pub touching: bool,
    /// Any infrared detector sees something.
    pub infrared: bool,
    /// K, the two rule bases' outputs and the blended S, V.
    pub pilot: PilotOutputs,
    /// The DAC values written this cycle.
    pub motors: MotorCommand,
    /// The infrared reflex ([`crate::reflex`]) changed the pilot's steering
    /// this cycle; `pilot` holds the pilot's own outputs, `motors` what was
    /// driven.
    pub reflex: bool,
    /// The footprint guard replaced the pilot's command this cycle.
    pub guarded: bool,
    /// How many pods' echoes the known map explained and the pilot was
    /// not shown this cycle ([`NavigatorConfig::map_echoes`]).
    pub explained: usize,
    /// Mode after this cycle.
    pub mode: Mode,
    /// The goal has been reached (the motors are stopped).
    pub arrived: bool,
    /// The map matcher's estimate — covariance, source of `pose`, and the
    /// odometry-only pose — when map matching is on
    /// ([`NavigatorConfig::localise`]); `pose` is then its
    /// [`Estimate::pose`].
    pub localisation: Option<Estimate>,
}

/// The navigator: path, pose estimate, mode, and the pilot it drives.
#[derive(Debug, Clone)]
pub struct Navigator {
    config: NavigatorConfig,
    pilot: Pilot,
    path: Vec<Vec2>,
    segment: usize,
    odometry: Odometry,
    mode: Mode,
    k: f64,
    command: MotorCommand,
    layout: Option<SonarLayout>,
    mounts: Vec<fuzzynav_hal::PodMount>,
    readings: Vec<PodReading>,
    guard: Option<Guard>,
    map: KnownMap,
    hold: EchoHold,
    homing: bool,
    cycle: u64,
    localiser: Option<Localiser>,
}

impl Navigator {
    /// A navigator that will take the robot from `start` along `path`
    /// (way-points in metres; the first is normally the start position).
    pub fn new(
        pilot: Pilot,
        path: &[Vec2],
        start: Pose,
        config: NavigatorConfig,
    ) -> Result<Navigator, NavError> {
        if path.len() < 2 {
            return Err(NavError::PathTooShort(path.len()));
        }
        if let Some(i) = path
            .iter()
            .position(|p| !(p.x.is_finite() && p.y.is_finite()))
        {
            return Err(NavError::NonFinite(i));
        }
        if !(start.x.is_finite() && start.y.is_finite() && start.theta.is_finite()) {
            return Err(NavError::NonFinite(0));
        }
        if let Some(c) = &config.localise {
            c.validate()?;
        }
        Ok(Navigator {
            config,
            pilot,
            path: path.to_vec(),
            segment: 0,
            odometry: Odometry::new(start, config.odometry),
            mode: Mode::Tracing,
            k: 0.0,
            command: MotorCommand::STOP,
            layout: None,
            mounts: Vec::new(),
            readings: Vec::new(),
            guard: config.guard.map(|g| Guard::new(KnownMap::default(), g)),
            map: KnownMap::default(),
            hold: EchoHold::new(config.echo_hold_fall),
            homing: false,
            cycle: 0,
            localiser: None,
        })
    }

    /// Give the navigator the downloaded map (known obstacles and walls):
    /// the guard, so the robot never sweeps its footprint into what it
    /// knows is there, and the map-explained echoes
    /// ([`NavigatorConfig::map_echoes`]).
    pub fn with_known_map(mut self, map: KnownMap) -> Navigator {
        if let Some(g) = &mut self.guard {
            *g = Guard::new(map.clone(), *g.config());
        }
        // An empty map gives the matcher nothing: dead reckoning alone.
        self.localiser = self
            .config
            .localise
            .and_then(|c| Localiser::new(&map, self.odometry.pose(), c).ok());
        self.map = map;
        self
    }

    /// Carry `old`'s downloaded map and footprint guard — with the
    /// contacts it has felt — over to this navigator (a re-planned path
    /// does not make the robot forget what it knows). The guard is carried
    /// only when both have one.
    pub fn keeping_guard_of(mut self, old: &Navigator) -> Navigator {
        if let (Some(mine), Some(theirs)) = (&mut self.guard, &old.guard) {
            *mine = theirs.clone();
        }
        self.map = old.map.clone();
        // The map matcher's cloud goes on too (its pose is this one's start).
        if self.config.localise.is_some() {
            self.localiser = old.localiser.clone();
        }
        self
    }

    /// The map matcher, when map matching is on and the map holds something.
    pub fn localiser(&self) -> Option<&Localiser> {
        self.localiser.as_ref()
    }

    /// Follow a manoeuvre driven outside [`Navigator::step`] (the re-planner's
    /// turn back): the map matcher, when on, moves by the manoeuvre's
    /// odometry (ΔD, Δθ) and its pose is returned; without one,
    /// `dead_reckoned` (the manoeuvre's own dead reckoning) is.
    pub fn follow_manoeuvre(&mut self, dead_reckoned: Pose, dd: f64, dtheta: f64) -> Pose {
        match &mut self.localiser {
            Some(l) => {
                l.predict(dd, dtheta);
                l.estimate().pose
            }
            None => dead_reckoned,
        }
    }

    /// The map matcher's latest estimate, when on.
    pub fn localisation(&self) -> Option<Estimate> {
        self.localiser.as_ref().map(Localiser::estimate)
    }

    /// The downloaded map the navigator was given.
    pub fn known_map(&self) -> &KnownMap {
        &self.map
    }

    /// The footprint guard, when on.
    pub fn guard(&self) -> Option<&Guard> {
        self.guard.as_ref()
    }

    /// The path being followed.
    pub fn path(&self) -> &[Vec2] {
        &self.path
    }

    /// The current pose estimate: the map matcher's when on, else the
    /// dead reckoning.
    pub fn pose(&self) -> Pose {
        match &self.localiser {
            Some(l) => l.estimate().pose,
            None => self.odometry.pose(),
        }
    }

    /// The dead reckoning.
    pub fn odometry(&self) -> &Odometry {
        &self.odometry
    }

    /// The current mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Index of the segment being traced.
    pub fn segment(&self) -> usize {
        self.segment
    }

    /// The pilot.
    pub fn pilot(&self) -> &Pilot {
        &self.pilot
    }

    /// The configuration in use.
    pub fn config(&self) -> &NavigatorConfig {
        &self.config
    }

    /// Whether the goal has been reached.
    pub fn arrived(&self) -> bool {
        self.mode == Mode::Arrived
    }

    /// Run one control cycle against the robot (see the module docs).
    pub fn step(&mut self, io: &mut dyn RobotIo) -> Result<CycleReport, NavError> {
        let time = io.now();
        if self.layout.is_none() {
            let layout = SonarLayout::new(io.pod_mounts());
            if !layout.covers_front_left_right() {
                return Err(NavError::SensorLayout(layout.len()));
            }
            self.readings = vec![PodReading::default(); layout.len()];
            self.mounts = io.pod_mounts().to_vec();
            self.layout = Some(layout);
        }

        // The listing switches segments (and re-chooses the nearest one in
        // avoidance) at the top of its loop, on the pose of the previous
        // cycle's `updateposn`.
        let listing = self.config.segment_switching == SegmentSwitching::Listing;
        let previous = self.pose();
        if listing && self.mode != Mode::Arrived {
            self.switch_segment(previous);
        }

        // 1. Position estimation (the pods are read now, as before, with
        // nothing between: the map matcher weighs their raw readings).
        let counts = io.read_and_clear_encoders()?;
        let (dd, dtheta) = self.odometry.update(counts, &self.command);
        let (mut touching, mut infrared) = (false, false);
        for (i, slot) in self.readings.iter_mut().enumerate() {
            *slot = io.read_pod(i)?;
            touching |= slot.tactile;
            infrared |= slot.infrared;
        }
        let (pose, localisation) = match &mut self.localiser {
            Some(l) => {
                l.predict(dd, dtheta);
                let moved = counts.left > 0 || counts.right > 0 || l.still_due();
                // While the pilot avoids an obstacle the map does not hold,
                // the pods hear mostly that: dead reckoning only.
                let weigh =
                    moved && (self.mode != Mode::Avoiding || l.config().weigh_while_avoiding);
                let e = l.correct(&self.mounts, &self.readings, weigh);
                (e.pose, Some(e))
            }
            None => (self.odometry.pose(), None),
        };

        // 2.–3. Segment switching and goal arrival.
        if !listing && self.mode != Mode::Arrived {
            self.switch_segment(pose);
        }
        let switch_pose = if listing { previous } else { pose };

        // 5. Sensors (read above, even after arrival, for the telemetry).
        let layout = self.layout.as_ref().expect("layout set above");
        if let Some(g) = &mut self.guard {
            g.observe(pose, time.as_secs_f64(), &self.mounts, &self.readings);
            let c = g.config();
            if c.contact_readings || c.map_readings {
                for (m, r) in self.mounts.iter().zip(self.readings.iter_mut()) {
                    r.sonar = r.sonar.max(g.virtual_reading(pose, m));
                }
            }
        }
        // Beyond the thesis: echoes the known map explains are not shown to
        // the pilot while it follows its path.
        let mut explained = 0;
        // Only with the guard, which keeps the robot off the known surfaces
        // the pilot is no longer shown.
        let echo_config = self.config.map_echoes.filter(|_| self.guard.is_some());
        if let (Some(c), false) = (&echo_config, self.map.is_empty()) {
            let (from, to) = self.segment_ends();
            let p = path_inputs(pose, from, to);
            if self.mode != Mode::Arrived && expected::on_path(c, p.offset_m, p.a_deg) {
                let ir_range = self
                    .guard
                    .as_ref()
                    .map_or(DEFAULT_INFRARED_RANGE, |g| g.config().infrared_range);
                for (m, r) in self.mounts.iter().zip(self.readings.iter_mut()) {
                    if r.sonar <= SILENT && !r.infrared {
                        continue;
                    }
                    let known = expected::expected_range(
                        &self.map,
                        pose,
                        m,
                        c.rays,
                        c.heading_slack_deg.to_radians(),
                    );
                    if expected::explained(r.sonar, r.infrared, known, ir_range, c.tolerance) {
                        r.sonar = 0;
                        r.infrared = false;
                        explained += 1;
                    }
                }
            }
        }
        let (left_sees, right_sees) = layout.infrared_sides(&self.readings);
        if !self.config.infrared_fusion {
            // The rule bases get the sonar alone (the thesis's pilot).
            for r in &mut self.readings {
                r.infrared = false;
            }
        }
        self.hold.apply(&mut self.readings);
        let sonar = layout.inputs(&self.readings);

        let report = if self.mode == Mode::Arrived {
            self.command = MotorCommand::STOP;
            io.write_motors(self.command)?;
            let (from, to) = self.segment_ends();
            CycleReport {
                cycle: self.cycle,
                time,
                pose,
                segment: self.segment,
                path: path_inputs(pose, from, to),
                sonar,
                touching,
                infrared,
                pilot: PilotOutputs::default(),
                motors: self.command,
                reflex: false,
                guarded: false,
                explained,
                mode: Mode::Arrived,
                arrived: true,
                localisation,
            }
        } else {
            // 4. Avoidance: resume from the nearest segment; leave at K < 0.4.
            if self.mode == Mode::Avoiding {
                self.segment = self.nearest_segment(switch_pose);
                if self.k < self.config.avoid_exit_k {
                    self.mode = Mode::Tracing;
                }
            }
            let (from, to) = self.segment_ends();
            let path = path_inputs(pose, from, to);
            // 6. Entry into avoidance, with the previous cycle's K.
            if self.k > self.config.avoid_enter_k
                && path.a_deg.abs() > self.config.avoid_enter_a_deg
            {
                self.mode = Mode::Avoiding;
            }
            // 7. Pilot.
            let outputs = self.pilot.evaluate(&PilotInputs {
                a_deg: path.a_deg,
                d_cm: path.d_cm,
                sonar,
            });
            self.k = outputs.k;
            // 8. The infrared reflex, then the guard.
            let s = match self.config.infrared_reflex {
                Some(least) => infrared_reflex(outputs.s, least, left_sees, right_sees),
                None => outputs.s,
            };
            let reflex = s != outputs.s;
            let mut guarded = false;
            self.command = match &self.guard {
                Some(g) => {
                    let verdict = g.check(pose, s, outputs.v);
                    guarded = verdict.overridden;
                    verdict.command
                }
                None => calc_motor_value(s, outputs.v),
            };
            io.write_motors(self.command)?;
            CycleReport {
                cycle: self.cycle,
                time,
                pose,
                segment: self.segment,
                path,
                sonar,
                touching,
                infrared,
                pilot: outputs,
                motors: self.command,
                reflex,
                guarded,
                explained,
                mode: self.mode,
                arrived: false,
                localisation,
            }
        };
        self.cycle += 1;
        io.wait(self.config.cycle)?;
        Ok(report)
    }

    fn segment_ends(&self) -> (Vec2, Vec2) {
        let i = self.segment.min(self.path.len() - 2);
        (self.path[i], self.path[i + 1])
    }

    /// Advance past way-points that are reached; mark arrival at the last.
    fn switch_segment(&mut self, pose: Pose) {
        let here = Vec2::new(pose.x, pose.y);
        let last = self.path.len() - 1;
        while self.segment < last {
            let (a, b) = (self.path[self.segment], self.path[self.segment + 1]);
            let near = dist(here, b) < self.config.arrival_radius;
            if self.config.segment_switching == SegmentSwitching::Listing {
                let beyond = dist(here, b) < dist(here, a) && dist(here, a) > dist(a, b);
                if !(near || beyond) {
                    break;
                }
                self.segment += 1;
                continue;
            }
            let passed = projection(here, a, b) > 1.0;
            if !(near || passed) {
                break;
            }
            if self.segment + 1 == last && !near {
                if self.homing {
                    // Past the goal a second time: done, as the listing
                    // (which counts any pass of the end as arrival).
                    self.segment = last;
                    break;
                }
                // Past the end of the final segment but not within the
                // arrival radius (an obstacle or a wall pushed the robot
                // aside): one more leg, from here back to the goal.
                self.path.insert(last, here);
                self.segment = last;
                self.homing = true;
                break;
            }
            self.segment += 1;
        }
        let last = self.path.len() - 1;
        if self.segment >= last {
            self.segment = last - 1;
            self.mode = Mode::Arrived;
        }
    }

    /// The segment, from the current one on, nearest to `pose`.
    fn nearest_segment(&self, pose: Pose) -> usize {
        let here = Vec2::new(pose.x, pose.y);
        let mut best = (f64::INFINITY, self.segment);
        for i in self.segment..self.path.len() - 1 {
            let d = dist_to_segment(here, self.path[i], self.path[i + 1]);
            if d < best.0 {
                best = (d, i);
            }
        }
        best.1
    }
}

/// Infrared range assumed when the guard (which knows the robot's) is off:
/// the Tag robot's 0.35 m.
const DEFAULT_INFRARED_RANGE: f64 = 0.35;
/// A sonar reading at or below this hears nothing worth explaining.
const SILENT: u8 = 10;

fn dist(a: Vec2, b: Vec2) -> f64 {
    (a.x - b.x).hypot(a.y - b.y)
}

/// Position of `p` along `a → b` as a fraction of its length (0 at a, 1 at b).
fn projection(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len2 = dx * dx + dy * dy;
    if len2 == 0.0 {
        return 1.0;
    }
    ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2
}

fn dist_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let t = projection(p, a, b).clamp(0.0, 1.0);
    dist(p, Vec2::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use fuzzynav_hal::{EncoderCounts, PodMount};
    use std::f64::consts::FRAC_PI_2;

    /// A scripted robot: an ideal tracked vehicle whose track speed is
    /// linear in the DAC count (0x20 → 0, 0x55 → 0.28 m/s), with encoders
    /// that count whole pulses, and sonar readings set by the test.
    struct FakeRobot {
        mounts: Vec<PodMount>,
        pose: Pose,
        command: MotorCommand,
        carry: (f64, f64),
        counts: EncoderCounts,
        sonar: [u8; 3],
        infrared: [bool; 3],
        time: Duration,
        /// A wall across the world at this x, heard by the sonars at the
        /// mid-band reading of table 1 (overrides `sonar`).
        wall_x: Option<f64>,
    }

    impl FakeRobot {
        fn new(pose: Pose) -> FakeRobot {
            let m = |direction| PodMount {
                x: 0.1,
                y: 0.0,
                direction,
                beam_width: 0.5,
                max_range: 2.0,
            };
            FakeRobot {
                mounts: vec![m(FRAC_PI_2), m(0.0), m(-FRAC_PI_2)],
                pose,
                command: MotorCommand::STOP,
                carry: (0.0, 0.0),
                counts: EncoderCounts::default(),
                sonar: [6; 3],
                infrared: [false; 3],
                time: Duration::ZERO,
                wall_x: None,
            }
        }

        fn track_speed(forward: u8, reverse: u8) -> f64 {
            let net = f64::from(forward) - f64::from(reverse);
            net / f64::from(constants::DAC_FULL - constants::DAC_STOP) * constants::MAX_SPEED
        }
    }

    impl RobotIo for FakeRobot {
        fn pod_mounts(&self) -> &[PodMount] {
            &self.mounts
        }
        fn read_pod(&mut self, index: usize) -> Result<PodReading, HalError> {
            if let Some(x) = self.wall_x {
                let m = self.mounts[index];
                let (s, c) = self.pose.theta.sin_cos();
                let px = self.pose.x + c * m.x - s * m.y;
                let along = (self.pose.theta + m.direction).cos();
                let range = if along > 1e-6 {
                    (x - px) / along
                } else {
                    f64::INFINITY
                };
                self.sonar[index] = if range <= m.max_range {
                    let (lo, hi) = crate::local_map::reading_band(range.max(0.0));
                    (0.5 * (lo + hi)).round() as u8
                } else {
                    6
                };
            }
            Ok(PodReading {
                sonar: self.sonar[index],
                infrared: self.infrared[index],
                ..Default::default()
            })
        }
        fn read_and_clear_encoders(&mut self) -> Result<EncoderCounts, HalError> {
            Ok(std::mem::take(&mut self.counts))
        }
        fn write_motors(&mut self, command: MotorCommand) -> Result<(), HalError> {
            self.command = command;
            Ok(())
        }
        fn now(&self) -> Duration {
            self.time
        }
        fn wait(&mut self, duration: Duration) -> Result<(), HalError> {
            let c = self.command;
            let vl = Self::track_speed(c.left_forward, c.left_reverse);
            let vr = Self::track_speed(c.right_forward, c.right_reverse);
            let dt = duration.as_secs_f64();
            let mut odo = Odometry::new(self.pose, OdometryConfig::default());
            odo.advance(vl * dt, vr * dt);
            self.pose = odo.pose();
            // Whole pulses only; the remainder carries to the next cycle.
            let per = constants::METRES_PER_PULSE;
            self.carry.0 += (vl * dt).abs() / per;
            self.carry.1 += (vr * dt).abs() / per;
            self.counts.left += self.carry.0.floor() as u32;
            self.counts.right += self.carry.1.floor() as u32;
            self.carry.0 = self.carry.0.fract();
            self.carry.1 = self.carry.1.fract();
            self.time += duration;
            Ok(())
        }
    }

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    fn drive(nav: &mut Navigator, robot: &mut FakeRobot, max_cycles: usize) -> Vec<CycleReport> {
        let mut out = Vec::new();
        for _ in 0..max_cycles {
            let r = nav.step(robot).unwrap();
            out.push(r);
            if r.arrived {
                break;
            }
        }
        out
    }

    #[test]
    fn a_right_detector_keeps_the_path_follower_from_turning_into_it() {
        // The robot is 0.5 m left of the path, heading along it, with a
        // wall about 0.9 m off on its left (sonar 190): the pilot turns
        // right, towards the path — and towards whatever the right pod's
        // infrared detector feels within 0.35 m.
        let path = [v(0.0, 0.0), v(10.0, 0.0)];
        let start = Pose::new(0.0, 0.5, 0.0);
        for reflex in [None, Some(DEFAULT_INFRARED_REFLEX)] {
            let config = NavigatorConfig {
                infrared_reflex: reflex,
                guard: None,
                ..NavigatorConfig::default()
            };
            let mut nav = Navigator::new(Pilot::thesis(), &path, start, config).unwrap();
            let mut robot = FakeRobot::new(start);
            robot.infrared = [false, false, true];
            robot.sonar = [190, 6, 6];
            let r = nav.step(&mut robot).unwrap();
            assert!(r.pilot.s < -10.0, "the pilot steers right: {:?}", r.pilot);
            let (left, right) = (r.motors.left_forward, r.motors.right_forward);
            match reflex {
                None => {
                    assert!(left > right, "{:?}", r.motors);
                    assert!(!r.reflex);
                }
                Some(_) => {
                    assert!(right > left, "turns left, away: {:?}", r.motors);
                    assert!(r.reflex);
                }
            }
        }
    }

    #[test]
    fn an_echo_the_map_explains_is_not_avoided_while_the_robot_follows_its_path() {
        use crate::guard::KnownMap;
        use fuzzynav_geom::Rect;
        // A walled 8 × 3 m corridor; the goal 0.3 m in front of the end
        // wall; the robot on the path 0.4 m short of the goal, its front
        // pod 0.6 m from the wall, which it hears (255: within 0.62 m).
        let corridor = Rect::new(v(0.0, 0.0), v(8.0, 3.0)).unwrap();
        let hall = Rect::new(v(0.0, -10.0), v(20.0, 10.0)).unwrap();
        let path = [v(1.0, 1.5), v(7.7, 1.5)];
        let first_cycle = |start: Pose, config: NavigatorConfig, walls: Rect| {
            let mut nav = Navigator::new(Pilot::thesis(), &path, start, config)
                .unwrap()
                .with_known_map(KnownMap::new([], Some(walls)));
            let mut robot = FakeRobot::new(start);
            robot.sonar = [6, 255, 6];
            nav.step(&mut robot).unwrap()
        };
        let on = Pose::new(7.3, 1.5, 0.0);
        let cfg = NavigatorConfig::default();
        // Explained: the pilot is shown nothing ahead and drives on.
        let r = first_cycle(on, cfg, corridor);
        assert_eq!(r.explained, 1);
        assert_eq!(r.sonar.df, 0.0);
        assert!(r.pilot.k < 0.05 && r.pilot.v > 25.0, "{:?}", r.pilot);
        // The thesis's pilot (setting off) hears the wall and stops.
        let thesis = NavigatorConfig {
            map_echoes: None,
            ..cfg
        };
        let r = first_cycle(on, thesis, corridor);
        assert_eq!(r.explained, 0);
        assert!(r.pilot.k > 0.9 && r.pilot.v < 5.0, "{:?}", r.pilot);
        // The same echo with the nearest known wall 8 m away is something
        // the map does not hold: avoided.
        let r = first_cycle(on, cfg, hall);
        assert_eq!(r.explained, 0);
        assert!(r.pilot.k > 0.9, "{:?}", r.pilot);
        // Off the path (0.5 m aside) the path's clearance no longer
        // protects the robot: the wall is avoided as ever.
        let r = first_cycle(Pose::new(7.3, 2.0, 0.0), cfg, corridor);
        assert_eq!(r.explained, 0);
        assert!(r.pilot.k > 0.9, "{:?}", r.pilot);
        // Without the guard, nothing keeps a drifting robot off what it is
        // not shown: every echo goes to the pilot.
        let bare = NavigatorConfig { guard: None, ..cfg };
        let r = first_cycle(on, bare, corridor);
        assert_eq!(r.explained, 0);
        assert!(r.pilot.k > 0.9, "{:?}", r.pilot);
    }

    #[test]
    fn a_goal_half_a_metre_before_a_known_wall_is_reached() {
        use crate::guard::KnownMap;
        use fuzzynav_geom::Rect;
        // Closed loop: a walled 8 × 3 m corridor, the goal 0.5 m in front of
        // the end wall, which the front sonar hears. The thesis's pilot
        // turns away from the echo and never arrives; with the map
        // explained it drives on to the goal.
        let corridor = Rect::new(v(0.0, 0.0), v(8.0, 3.0)).unwrap();
        let path = [v(1.0, 1.5), v(7.5, 1.5)];
        let start = Pose::new(1.0, 1.5, 0.0);
        for map_echoes in [None, Some(MapEchoConfig::default())] {
            // The scripted sonar hears only the end wall, not the side
            // walls the map holds: no map to match.
            let config = NavigatorConfig {
                map_echoes,
                localise: None,
                ..NavigatorConfig::default()
            };
            let mut nav = Navigator::new(Pilot::thesis(), &path, start, config)
                .unwrap()
                .with_known_map(KnownMap::new([], Some(corridor)));
            let mut robot = FakeRobot::new(start);
            robot.wall_x = Some(8.0);
            let reports = drive(&mut nav, &mut robot, 600);
            let heard = reports.iter().any(|r| r.explained > 0);
            match map_echoes {
                None => {
                    assert!(!nav.arrived() && !heard);
                    assert!(robot.pose.x < 7.3, "{:?}", robot.pose);
                }
                Some(_) => {
                    assert!(nav.arrived() && heard, "{:?}", robot.pose);
                    assert!((robot.pose.x - 7.5).hypot(robot.pose.y - 1.5) < 0.25);
                    assert!(robot.pose.x < 7.85, "into the wall: {:?}", robot.pose);
                }
            }
        }
    }

    #[test]
    fn the_thesis_profile_never_matches_its_map_and_map_matching_does_every_cycle() {
        use crate::guard::KnownMap;
        use crate::{Profile, ProfileSettings};
        use fuzzynav_geom::Rect;
        let walls = Rect::new(v(-1.0, -1.5), v(4.0, 1.5)).unwrap();
        let path = [v(0.0, 0.0), v(3.0, 0.0)];
        let start = Pose::new(0.0, 0.0, 0.0);
        assert!(!ProfileSettings::of(Profile::Fuzzynav).map_matching);
        for profile in [Profile::Thesis, Profile::Fuzzynav] {
            let mut settings = ProfileSettings::of(profile);
            // The improved profile with its map matching turned on.
            settings.map_matching = profile == Profile::Fuzzynav;
            let config = settings.navigator_config();
            let mut nav = Navigator::new(Pilot::thesis(), &path, start, config)
                .unwrap()
                .with_known_map(KnownMap::new([], Some(walls)));
            let mut robot = FakeRobot::new(start);
            let reports = drive(&mut nav, &mut robot, 30);
            let matched = reports.iter().filter(|r| r.localisation.is_some()).count();
            match profile {
                Profile::Thesis => {
                    assert!(nav.localiser().is_none() && matched == 0);
                    // Its pose is the dead reckoning, exactly.
                    assert_eq!(nav.pose(), nav.odometry().pose());
                }
                Profile::Fuzzynav => {
                    assert!(nav.localiser().is_some());
                    assert_eq!(matched, reports.len());
                    let last = reports.last().unwrap();
                    assert_eq!(last.pose, last.localisation.unwrap().pose);
                }
            }
        }
    }

    #[test]
    fn follows_a_dogleg_and_stops_at_the_goal() {
        let path = [v(0.0, 0.0), v(2.0, 0.0), v(2.0, 2.0)];
        let start = Pose::new(0.0, 0.0, 0.0);
        let mut nav =
            Navigator::new(Pilot::thesis(), &path, start, NavigatorConfig::default()).unwrap();
        let mut robot = FakeRobot::new(start);
        let reports = drive(&mut nav, &mut robot, 400);
        let last = reports.last().unwrap();
        assert!(last.arrived, "not arrived after {} cycles", reports.len());
        assert_eq!(last.motors, MotorCommand::STOP);
        assert_eq!(nav.mode(), Mode::Arrived);
        // The segment index only ever moves forward, through both segments.
        assert!(reports.windows(2).all(|w| w[0].segment <= w[1].segment));
        assert!(reports.iter().any(|r| r.segment == 1 && !r.arrived));
        // Arrived within the radius of the goal (by the estimate).
        let p = nav.pose();
        assert!((p.x - 2.0).hypot(p.y - 2.0) < 0.2);
        // Ideal robot, ideal encoders up to whole pulses: the estimate and
        // the truth agree closely.
        assert!((robot.pose.x - p.x).hypot(robot.pose.y - p.y) < 0.05);
        // A further step keeps the robot stopped.
        let again = nav.step(&mut robot).unwrap();
        assert!(again.arrived && again.motors == MotorCommand::STOP);
    }

    #[test]
    fn avoidance_mode_needs_high_k_and_a_large_angle_and_ends_below_0_4() {
        let path = [v(0.0, 0.0), v(10.0, 0.0)];
        // Rotated 60° from the path, obstacle very close ahead.
        let start = Pose::new(0.0, 0.0, 60f64.to_radians());
        let mut nav =
            Navigator::new(Pilot::thesis(), &path, start, NavigatorConfig::default()).unwrap();
        let mut robot = FakeRobot::new(start);
        robot.sonar = [6, 255, 6];
        let first = nav.step(&mut robot).unwrap();
        // K was 0 before the first cycle, so no avoidance yet.
        assert_eq!(first.mode, Mode::Tracing);
        assert!(first.pilot.k > 0.9);
        let second = nav.step(&mut robot).unwrap();
        assert_eq!(second.mode, Mode::Avoiding, "A = {}", second.path.a_deg);
        // Obstacle gone: the held echo fades over about a second, K drops
        // below 0.4, and the next cycle leaves avoidance.
        robot.sonar = [6, 6, 6];
        let mut faded = None;
        for i in 0..20 {
            let r = nav.step(&mut robot).unwrap();
            if r.pilot.k < 0.4 {
                faded = Some(i);
                break;
            }
            assert_eq!(r.mode, Mode::Avoiding);
        }
        let faded = faded.expect("K never fell below 0.4");
        assert!(faded >= 3, "the echo hold bridged only {faded} cycles");
        let after = nav.step(&mut robot).unwrap();
        assert_eq!(after.mode, Mode::Tracing);
    }

    #[test]
    fn high_k_with_a_small_angle_stays_in_tracing() {
        let path = [v(0.0, 0.0), v(10.0, 0.0)];
        let start = Pose::new(0.0, 0.0, 0.0);
        let mut nav =
            Navigator::new(Pilot::thesis(), &path, start, NavigatorConfig::default()).unwrap();
        let mut robot = FakeRobot::new(start);
        robot.sonar = [6, 150, 6];
        let a = nav.step(&mut robot).unwrap();
        let b = nav.step(&mut robot).unwrap();
        assert!(a.pilot.k > 0.6 && b.path.a_deg.abs() < 40.0);
        assert_eq!(b.mode, Mode::Tracing);
    }

    #[test]
    fn resumes_from_the_nearest_segment_after_avoidance() {
        let path = [
            v(0.0, 0.0),
            v(1.0, 0.0),
            v(2.0, 0.0),
            v(3.0, 0.0),
            v(4.0, 0.0),
        ];
        let nav = Navigator::new(
            Pilot::thesis(),
            &path,
            Pose::new(0.0, 0.0, 0.0),
            NavigatorConfig::default(),
        )
        .unwrap();
        assert_eq!(nav.nearest_segment(Pose::new(2.6, 0.7, 0.0)), 2);
        assert_eq!(nav.nearest_segment(Pose::new(-1.0, 0.7, 0.0)), 0);
    }

    #[test]
    fn a_fresh_navigator_for_a_new_path_keeps_what_the_guard_knew() {
        use crate::guard::KnownMap;
        use fuzzynav_geom::{Rect, Shape};
        let box_ahead = Shape::Rect(Rect::new(v(0.3, -0.5), v(0.6, 0.5)).unwrap());
        let start = Pose::new(0.0, 0.0, 0.0);
        let cfg = NavigatorConfig::default();
        let old = Navigator::new(Pilot::thesis(), &[v(0.0, 0.0), v(3.0, 0.0)], start, cfg)
            .unwrap()
            .with_known_map(KnownMap::new([&box_ahead], None));
        let full_ahead = calc_motor_value(0.0, 30.0);
        assert!(!old.guard().unwrap().is_clear(start, full_ahead));
        let path = [v(0.0, 0.0), v(0.0, 3.0)];
        let forgetful = Navigator::new(Pilot::thesis(), &path, start, cfg).unwrap();
        assert!(forgetful.guard().unwrap().is_clear(start, full_ahead));
        let fresh = Navigator::new(Pilot::thesis(), &path, start, cfg)
            .unwrap()
            .keeping_guard_of(&old);
        assert!(!fresh.guard().unwrap().is_clear(start, full_ahead));
    }

    #[test]
    fn bad_paths_and_robots_are_rejected() {
        let p = Pilot::thesis;
        let start = Pose::new(0.0, 0.0, 0.0);
        let cfg = NavigatorConfig::default();
        assert_eq!(
            Navigator::new(p(), &[v(0.0, 0.0)], start, cfg).unwrap_err(),
            NavError::PathTooShort(1)
        );
        assert_eq!(
            Navigator::new(p(), &[v(0.0, 0.0), v(f64::NAN, 1.0)], start, cfg).unwrap_err(),
            NavError::NonFinite(1)
        );
        let mut nav = Navigator::new(p(), &[v(0.0, 0.0), v(1.0, 0.0)], start, cfg).unwrap();
        let mut robot = FakeRobot::new(start);
        robot.mounts.truncate(2);
        assert!(matches!(
            nav.step(&mut robot),
            Err(NavError::SensorLayout(2))
        ));
    }
}
