//! `fuzzynav robot`: the robot side of the link, as the thesis's robot
//! `main()`: listen for packets (`get_pkt`), and once a path and a map have
//! arrived run the navigator and the fuzzy pilot (`run_controller`), one
//! control cycle every 200 ms, answering sensor requests and obeying stop.
//!
//! The robot is the simulated Tag robot in the world of `--scenario` (its
//! unmapped obstacles included: the robot meets them with its sonars). Its
//! clock runs in real time, or `--speed` times faster.
//!
//! Security: the daemon listens on the loopback interface unless
//! `--allow-remote` is given; every request is checked before it is acted
//! on (a path must lie in the arena and start where the robot stands, a map
//! must lie in the arena), and a refused request never moves the robot.
//! Who may command the robot, sessions, timeouts and the watchdog are the
//! daemon's ([`crate::daemon`]).

pub use crate::daemon::{check_speed, serve, serve_listener, DaemonConfig};
use crate::wire::from_wire;
use fuzzynav_geom::{Pose, Vec2};
use fuzzynav_hal::{MotorCommand, PodReading, PodRecorder, RobotIo};
use fuzzynav_link::{
    MapObject, Message, Mode, Pod, Refusal, RefusalCode, Sensors, Telemetry, WirePoint,
};
use fuzzynav_mission as mission;
use fuzzynav_nav::input::Side;
use fuzzynav_nav::{CycleReport, Navigator};
use fuzzynav_sim::Simulator;
use fuzzynav_world::Scenario;
use std::path::PathBuf;
use std::time::Duration;

/// How far the first path point may be from where the robot stands, m.
const START_TOLERANCE: f64 = 0.3;
/// How far outside the arena a map point may lie (rounding, walls), m.
const ARENA_TOLERANCE: f64 = 0.2;

/// The robot: simulated hardware, and the navigator once it has a job.
pub struct Robot {
    scenario: Scenario,
    controller: Option<PathBuf>,
    sim: Simulator,
    pending_path: Option<Vec<Vec2>>,
    map: Option<Vec<MapObject>>,
    nav: Option<Navigator>,
    mode: Mode,
    pose: Pose,
    last: Option<CycleReport>,
    pods: Vec<PodReading>,
    cycles: u32,
    log: bool,
}

impl Robot {
    /// The simulated robot of `scenario` (seed: the scenario's own unless
    /// given), to drive with the rule bases in `controller` (default: the
    /// thesis's); `log` prints what it does on stderr.
    pub fn new(
        scenario: Scenario,
        controller: Option<PathBuf>,
        seed: Option<u64>,
        log: bool,
    ) -> anyhow::Result<Robot> {
        // Fail at start, not at the first path, on bad controllers.
        mission::load_profile_pilot(controller.as_deref(), scenario.navigator.profile)?;
        let sim = Simulator::new(&scenario, seed.unwrap_or(scenario.seed))
            .map_err(|e| anyhow::anyhow!("cannot simulate the robot: {e}"))?;
        let pose = scenario.start();
        Ok(Robot {
            scenario,
            controller,
            sim,
            pending_path: None,
            map: None,
            nav: None,
            mode: Mode::Idle,
            pose,
            last: None,
            pods: Vec::new(),
            cycles: 0,
            log,
        })
    }

    /// Tell the operator (stderr) what the robot does, when logging.
    /// The control cycle of the robot's profile (`[navigator] profile`):
    /// 200 ms, or the thesis's 200 ms plus its sensor reply at 1200 bit/s.
    pub fn cycle(&self) -> Duration {
        fuzzynav_nav::ProfileSettings::of(self.scenario.navigator.profile).cycle()
    }

    pub(crate) fn say(&self, what: std::fmt::Arguments<'_>) {
        if self.log {
            eprintln!("[robot {:8.1} s] {what}", self.sim.time());
        }
    }

    /// Whether the robot is driving a mission.
    pub fn driving(&self) -> bool {
        self.nav.is_some()
    }

    /// Forget a path and map downloaded but not yet started (their PC has
    /// gone: nobody else's download may complete them). Returns whether
    /// there was one.
    pub fn forget_pending(&mut self) -> bool {
        if self.driving() {
            return false;
        }
        let had = self.pending_path.is_some() || self.map.is_some();
        self.pending_path = None;
        self.map = None;
        had
    }

    /// The link-loss watchdog fired: stop the motors as the PC's stop
    /// command does (mode "stopped"); only a new path moves the robot again.
    pub fn link_lost(&mut self, silence: Duration) {
        self.halt(Mode::Stopped);
        self.map = None;
        self.say(format_args!(
            "link lost: no word from the controlling PC for {:.1} s; motors stopped, \
             waiting for a new path",
            silence.as_secs_f64()
        ));
    }

    /// The link's request handler: one call per distinct, well-formed request.
    pub fn handle(&mut self, msg: Message) -> Message {
        match msg {
            Message::DownloadPath(points) => match self.check_path(&points) {
                Ok(path) => {
                    self.say(format_args!("path received: {} way-points", path.len()));
                    self.pending_path = Some(path);
                    self.maybe_start()
                }
                Err(r) => {
                    self.say(format_args!("path refused: {}", r.reason));
                    Message::Refused(r)
                }
            },
            Message::DownloadMap(objects) => match self.check_map(&objects) {
                Ok(()) => {
                    self.say(format_args!("map received: {} objects", objects.len()));
                    self.map = Some(objects);
                    self.maybe_start()
                }
                Err(r) => {
                    self.say(format_args!("map refused: {}", r.reason));
                    Message::Refused(r)
                }
            },
            Message::DownloadMotors(m) if m.is_stop() => {
                self.halt(Mode::Stopped);
                self.say(format_args!("stopped by the PC"));
                Message::Ack
            }
            Message::DownloadMotors(_) => Message::Refused(Refusal::new(
                RefusalCode::NotNow,
                "only the stop command (all channels 0) is accepted",
            )),
            Message::RequestSensors => Message::Telemetry(self.telemetry()),
            // Replies never reach a robot's handler; answer sanely anyway.
            _ => Message::SendAgain,
        }
    }

    fn check_path(&self, points: &[WirePoint]) -> Result<Vec<Vec2>, Refusal> {
        let refuse = |why: String| Refusal::new(RefusalCode::InvalidPath, why);
        if self.driving() {
            return Err(Refusal::new(
                RefusalCode::NotNow,
                "the robot is driving; stop it before sending a new path",
            ));
        }
        let path: Vec<Vec2> = points.iter().map(|p| from_wire(*p)).collect();
        if let Some((i, p)) = path
            .iter()
            .enumerate()
            .find(|(_, p)| !self.scenario.arena.contains(**p))
        {
            return Err(refuse(format!(
                "way-point {i} ({:.1}, {:.1}) is outside the {} × {} m arena",
                p.x,
                p.y,
                fuzzynav_world::number::num(self.scenario.arena.width),
                fuzzynav_world::number::num(self.scenario.arena.height)
            )));
        }
        let here = self.pose.position();
        let d = path[0].distance(here);
        if d > START_TOLERANCE {
            return Err(refuse(format!(
                "the path starts at ({:.1}, {:.1}), {d:.2} m from the robot at ({:.2}, {:.2})",
                path[0].x, path[0].y, here.x, here.y
            )));
        }
        Ok(path)
    }

    fn check_map(&self, objects: &[MapObject]) -> Result<(), Refusal> {
        let a = &self.scenario.arena;
        for (i, o) in objects.iter().enumerate() {
            for p in &o.points {
                let v = from_wire(*p);
                let t = ARENA_TOLERANCE;
                if v.x < -t || v.y < -t || v.x > a.width + t || v.y > a.height + t {
                    return Err(Refusal::new(
                        RefusalCode::InvalidMap,
                        format!(
                            "object {i} has a point ({:.1}, {:.1}) outside the arena",
                            v.x, v.y
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Start driving once both a new path and a map are there (the thesis
    /// PC sends the path, then the map).
    fn maybe_start(&mut self) -> Message {
        if self.map.is_none() || self.pending_path.is_none() {
            return Message::Ack;
        }
        let Some(path) = self.pending_path.take() else {
            return Message::Ack;
        };
        let profile = self.scenario.navigator.profile;
        let pilot = match mission::load_profile_pilot(self.controller.as_deref(), profile) {
            Ok(p) => p,
            Err(e) => return Message::Refused(Refusal::new(RefusalCode::NotNow, format!("{e:#}"))),
        };
        let known = self.map.as_deref().map(|objects| {
            let walls = self
                .scenario
                .arena
                .walls
                .then(|| self.scenario.arena.bounds());
            downloaded_map(objects, walls)
        });
        match Navigator::new(
            pilot,
            &path,
            self.pose,
            mission::navigator_config(&self.scenario),
        ) {
            Ok(nav) => {
                // The footprint guard checks commands against the map the
                // PC downloaded (as `fuzzynav run` does against the known
                // obstacles), not against the simulated world.
                self.nav = Some(match known {
                    Some(map) => nav.with_known_map(map),
                    None => nav,
                });
                self.mode = Mode::Tracing;
                self.cycles = 0;
                self.say(format_args!("driving"));
                Message::Ack
            }
            Err(e) => Message::Refused(Refusal::new(RefusalCode::InvalidPath, e.to_string())),
        }
    }

    fn halt(&mut self, mode: Mode) {
        let _ = self.sim.write_motors(MotorCommand::default());
        let was_driving = self.nav.take().is_some();
        // A stop after arrival leaves the robot "arrived".
        if was_driving || mode != Mode::Stopped || self.mode != Mode::Arrived {
            self.mode = mode;
        }
    }

    /// One 200 ms control cycle of the robot's clock (nothing when idle).
    /// One control cycle (the navigator's, once it has a job).
    pub fn step(&mut self) -> anyhow::Result<()> {
        // The simulated world's clock runs only while the robot drives, so
        // a mission over the link meets the moving obstacles where `fuzzynav
        // run` would, however long the PC took to connect.
        let Some(nav) = self.nav.as_mut() else {
            return Ok(());
        };
        let mut io = PodRecorder {
            inner: &mut self.sim,
            readings: &mut self.pods,
        };
        match nav.step(&mut io) {
            Ok(report) => {
                self.pose = report.pose;
                self.cycles = self.cycles.wrapping_add(1);
                self.mode = match report.mode {
                    fuzzynav_nav::Mode::Tracing => Mode::Tracing,
                    fuzzynav_nav::Mode::Avoiding => Mode::Avoiding,
                    fuzzynav_nav::Mode::Arrived => Mode::Arrived,
                };
                self.last = Some(report);
                if report.mode == fuzzynav_nav::Mode::Arrived {
                    let p = report.pose;
                    self.halt(Mode::Arrived);
                    self.say(format_args!("arrived at ({:.2}, {:.2})", p.x, p.y));
                }
            }
            Err(e) => {
                self.say(format_args!("navigator failed: {e}"));
                self.halt(Mode::Failed);
            }
        }
        Ok(())
    }

    fn sensors(&self) -> Sensors {
        let mut s = [Pod::default(); 3];
        for (i, r) in self.pods.iter().enumerate() {
            let Some(m) = self.sim.pod_mounts().get(i) else {
                continue;
            };
            let k = match Side::of(m.direction) {
                Side::Left => 0,
                Side::Front => 1,
                Side::Right => 2,
                Side::Rear => continue, // the thesis reply has no rear pod
            };
            s[k].ultra = s[k].ultra.max(r.sonar);
            s[k].infra |= u8::from(r.infrared);
            s[k].touch |= u8::from(r.tactile);
        }
        Sensors {
            left: s[0],
            front: s[1],
            right: s[2],
        }
    }

    /// The v2 telemetry of the last cycle (wire units).
    /// The v2 telemetry of the last cycle.
    pub fn telemetry(&self) -> Telemetry {
        let p = self.pose;
        let clamp = |v: f64, lo: f64, hi: f64| v.round().clamp(lo, hi);
        let (k, s, v, seg) = match &self.last {
            Some(r) => (r.pilot.k, r.pilot.s, r.pilot.v, r.segment),
            None => (0.0, 0.0, 0.0, 0),
        };
        let heading = fuzzynav_nav::odometry::wrap_angle(p.theta);
        Telemetry {
            cycle: self.cycles,
            x_mm: clamp(p.x * 1000.0, f64::from(i32::MIN), f64::from(i32::MAX)) as i32,
            y_mm: clamp(p.y * 1000.0, f64::from(i32::MIN), f64::from(i32::MAX)) as i32,
            heading_mrad: clamp(heading * 1000.0, -3142.0, 3142.0) as i16,
            k_milli: clamp(k * 1000.0, 0.0, 1000.0) as u16,
            s_centi: clamp(s * 100.0, f64::from(i16::MIN), f64::from(i16::MAX)) as i16,
            v_centi: clamp(v * 100.0, f64::from(i16::MIN), f64::from(i16::MAX)) as i16,
            mode: self.mode,
            segment: seg.min(usize::from(u16::MAX)) as u16,
            sensors: self.sensors(),
        }
    }

    /// Whether the last mission has ended (arrived, stopped or failed).
    pub(crate) fn mission_over(&self) -> bool {
        matches!(self.mode, Mode::Arrived | Mode::Stopped | Mode::Failed)
    }
}

/// The robot's own picture of the known obstacles, from the map message:
/// polygons from their vertices, circles from their eight perimeter points
/// (centre their mean, radius their mean distance from it). Decimetre
/// coordinates make it a few centimetres coarser than the PC's map; an
/// object whose points make no valid shape (the thesis PC never sends one)
/// is left out rather than refusing a map the robot can still drive by.
fn downloaded_map(
    objects: &[MapObject],
    walls: Option<fuzzynav_geom::Rect>,
) -> fuzzynav_nav::guard::KnownMap {
    use fuzzynav_geom::{Circle, Polygon, Shape};
    use fuzzynav_link::ObjectKind;
    let shapes: Vec<Shape> = objects
        .iter()
        .filter_map(|o| {
            let mut pts: Vec<Vec2> = o.points.iter().map(|p| from_wire(*p)).collect();
            if pts.len() > 1 && pts.first() == pts.last() {
                pts.pop();
            }
            match o.kind {
                ObjectKind::Polygon => Polygon::new(pts).ok().map(Shape::Polygon),
                ObjectKind::Circle => {
                    if pts.is_empty() {
                        return None;
                    }
                    let n = pts.len() as f64;
                    let c = pts.iter().fold(Vec2::new(0.0, 0.0), |a, p| a + *p) / n;
                    let r = pts.iter().map(|p| (*p - c).length()).sum::<f64>() / n;
                    Circle::new(c, r).ok().map(Shape::Circle)
                }
            }
        })
        .collect();
    fuzzynav_nav::guard::KnownMap::new(shapes.iter(), walls)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fuzzynav_link::{MotorValues, ObjectKind};

    fn robot() -> Robot {
        let (s, _) = mission::load_scenario(None, None).unwrap();
        Robot::new(s, None, None, false).unwrap()
    }

    #[test]
    fn the_guard_drives_by_the_downloaded_map() {
        use fuzzynav_nav::guard::{Guard, GuardConfig};
        let wp = WirePoint::new;
        // A square at x 2.0–2.6 m, y −0.3–0.3 m, and a disc of 0.3 m at (2.0, 3.0).
        let square = MapObject {
            kind: ObjectKind::Polygon,
            points: vec![wp(20, -3), wp(26, -3), wp(26, 3), wp(20, 3)],
        };
        let disc = MapObject::circle(wp(20, 30), 3);
        let guard = Guard::new(
            downloaded_map(&[square, disc], None),
            GuardConfig::default(),
        );
        let full = |pose| guard.check(pose, 0.0, 30.0).overridden;
        // Full speed straight at each object, the robot's front 0.15 m short
        // (the guard looks 0.8 s ahead: 0.22 m): replaced.
        assert!(full(Pose::new(1.7, 0.0, 0.0)));
        assert!(full(Pose::new(2.0, 2.4, std::f64::consts::FRAC_PI_2)));
        // Driving away from them, or far from them: left alone.
        assert!(!full(Pose::new(1.7, 0.0, std::f64::consts::PI)));
        assert!(!full(Pose::new(0.5, 1.5, 0.0)));
        // Nothing downloaded, nothing known.
        assert!(downloaded_map(&[], None).is_empty());
    }

    #[test]
    fn refused_requests_never_start_the_robot() {
        let mut r = robot();
        let start = r.scenario.start().position();
        let here = WirePoint::new((start.x * 10.0) as i16, (start.y * 10.0) as i16);
        // A map point far outside the arena.
        let bad_map = Message::DownloadMap(vec![MapObject {
            kind: ObjectKind::Polygon,
            points: vec![here, WirePoint::new(5000, 0), WirePoint::new(0, 5000)],
        }]);
        assert!(matches!(r.handle(bad_map), Message::Refused(_)));
        // A path leaving the arena.
        let bad_path = Message::DownloadPath(vec![here, WirePoint::new(-50, here.y)]);
        assert!(matches!(r.handle(bad_path), Message::Refused(_)));
        // Driving the motors directly is not allowed; only stop.
        let drive = Message::DownloadMotors(MotorValues {
            right_forward: 0x50,
            ..MotorValues::STOP
        });
        assert!(matches!(r.handle(drive), Message::Refused(_)));
        assert!(!r.driving());
        let Message::Telemetry(t) = r.handle(Message::RequestSensors) else {
            panic!()
        };
        assert_eq!(t.mode, Mode::Idle);
        // A good path and map start it; a stop halts it.
        let goal = r.scenario.goal();
        let to = WirePoint::new((goal.x * 10.0) as i16, (goal.y * 10.0) as i16);
        assert_eq!(
            r.handle(Message::DownloadPath(vec![here, to])),
            Message::Ack
        );
        assert_eq!(r.handle(Message::DownloadMap(vec![])), Message::Ack);
        assert!(r.driving());
        r.step().unwrap();
        assert_eq!(r.handle(Message::stop()), Message::Ack);
        assert!(!r.driving());
        let Message::Telemetry(t) = r.handle(Message::RequestSensors) else {
            panic!()
        };
        assert_eq!((t.mode, t.cycle), (Mode::Stopped, 1));
    }
}
