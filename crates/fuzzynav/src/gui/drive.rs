//! The simulated robot behind "Run": the navigator and fuzzy pilot
//! (`fuzzynav-nav`) driving the simulator (`fuzzynav-sim`) through the
//! hardware interface, one 200 ms control cycle per [`Drive::step`].
//!
//! The navigator only sees the robot through `RobotIo`, so the telemetry
//! the page shows splits as on the real system: the pose *estimate*, mode,
//! K, S, V come from the navigator's cycle report; the true pose,
//! collisions and moving obstacles are simulator ground truth. The raw pod
//! readings are recorded as the navigator reads them ([`Recorder`]) rather
//! than read again, which would draw extra sensor noise and change the run.

use super::backend::{Drive, Step};
use super::protocol::{Frame, PodMsg, PoseMsg, RunSummary, SonarMsg};
use super::scene::shape_msg;
use fuzzynav_geom::{Pose, Vec2};
use fuzzynav_hal::{EncoderCounts, HalError, MotorCommand, PodMount, PodReading, RobotIo};
use fuzzynav_nav::navigator::{Navigator, NavigatorConfig};
use fuzzynav_nav::pilot::Pilot;
use fuzzynav_sim::Simulator;
use fuzzynav_world::Scenario;
use std::path::Path;
use std::time::Duration;

/// A `RobotIo` that passes everything to the simulator and keeps the last
/// reading of each pod.
pub struct Recorder {
    /// The simulated robot.
    pub sim: Simulator,
    /// Last reading per pod, as the navigator saw it.
    pub last: Vec<PodReading>,
}

impl RobotIo for Recorder {
    fn pod_mounts(&self) -> &[PodMount] {
        self.sim.pod_mounts()
    }
    fn read_pod(&mut self, index: usize) -> Result<PodReading, HalError> {
        let r = self.sim.read_pod(index)?;
        if let Some(slot) = self.last.get_mut(index) {
            *slot = r;
        }
        Ok(r)
    }
    fn read_and_clear_encoders(&mut self) -> Result<EncoderCounts, HalError> {
        self.sim.read_and_clear_encoders()
    }
    fn write_motors(&mut self, command: MotorCommand) -> Result<(), HalError> {
        self.sim.write_motors(command)
    }
    fn now(&self) -> Duration {
        self.sim.now()
    }
    fn wait(&mut self, duration: Duration) -> Result<(), HalError> {
        self.sim.wait(duration)
    }
}

fn pose_msg(p: Pose) -> PoseMsg {
    PoseMsg {
        x: p.x,
        y: p.y,
        theta: p.theta,
    }
}

/// The navigator driving the simulator along a path.
pub struct SimDrive {
    io: Recorder,
    nav: Navigator,
    goal: Vec2,
    time_limit: f64,
    distance: f64,
    last_true: Pose,
    moving: bool,
    done: Option<RunSummary>,
}

impl SimDrive {
    /// Set up the simulator (seeded by the scenario) and the navigator with
    /// the pilot's rule bases from `controllers`, to drive `path`.
    pub fn new(s: &Scenario, path: &[Vec2], controllers: &Path) -> Result<SimDrive, String> {
        let sim = Simulator::new(s, s.seed).map_err(|e| format!("simulator: {e}"))?;
        let pilot = Pilot::load_dir(controllers).map_err(|e| format!("pilot: {e}"))?;
        let mut config = NavigatorConfig::default();
        config.odometry.track_separation = s.robot.track_width;
        let nav = Navigator::new(pilot, path, s.start(), config)
            .map_err(|e| format!("navigator: {e}"))?;
        let length: f64 = path.windows(2).map(|w| (w[1] - w[0]).length()).sum();
        let pods = sim.pod_mounts().len();
        let last_true = sim.true_pose();
        Ok(SimDrive {
            io: Recorder {
                sim,
                last: vec![PodReading::default(); pods],
            },
            nav,
            goal: s.goal(),
            // Generous: four times the path at full speed, plus a minute.
            time_limit: 60.0 + 4.0 * length / s.robot.max_speed.max(0.01),
            distance: 0.0,
            last_true,
            moving: !s.moving.is_empty(),
            done: None,
        })
    }

    fn summary(&self, outcome: &str, detail: String) -> RunSummary {
        let p = self.io.sim.true_pose();
        RunSummary {
            outcome: outcome.into(),
            detail,
            time: self.io.sim.time(),
            distance: self.distance,
            collisions: self.io.sim.collisions().len() as u32,
            goal_error: (p.position() - self.goal).length(),
        }
    }
}

impl Drive for SimDrive {
    fn pods(&self) -> Vec<PodMsg> {
        self.io
            .sim
            .pod_mounts()
            .iter()
            .map(|m| PodMsg {
                x: m.x,
                y: m.y,
                direction: m.direction,
                beam_width: m.beam_width,
                max_range: m.max_range,
            })
            .collect()
    }

    fn track_width(&self) -> f64 {
        self.nav.config().odometry.track_separation
    }

    fn cycle_seconds(&self) -> f64 {
        self.nav.config().cycle.as_secs_f64()
    }

    fn step(&mut self) -> Step {
        if let Some(s) = self.done.take() {
            return Step::Done(s);
        }
        if self.io.sim.time() >= self.time_limit {
            let _ = self.io.write_motors(MotorCommand::STOP);
            return Step::Done(self.summary(
                "timeout",
                format!("not at the goal after {:.0} s", self.time_limit),
            ));
        }
        let report = match self.nav.step(&mut self.io) {
            Ok(r) => r,
            Err(e) => {
                let _ = self.io.write_motors(MotorCommand::STOP);
                return Step::Done(self.summary("failed", e.to_string()));
            }
        };
        let truth = self.io.sim.true_pose();
        self.distance += (truth.position() - self.last_true.position()).length();
        self.last_true = truth;
        let t = self.io.sim.time();
        if report.arrived {
            self.done = Some(self.summary("arrived", String::new()));
        }
        Step::Frame(Frame {
            cycle: report.cycle,
            t,
            pose: pose_msg(report.pose),
            true_pose: Some(pose_msg(truth)),
            sonar: self
                .io
                .last
                .iter()
                .map(|r| SonarMsg {
                    reading: r.sonar,
                    infrared: r.infrared,
                    tactile: r.tactile,
                })
                .collect(),
            k: report.pilot.k,
            s: report.pilot.s,
            v: report.pilot.v,
            a: report.path.a_deg,
            d: report.path.d_cm,
            mode: report.mode.as_str().into(),
            segment: report.segment,
            collisions: self.io.sim.collisions().len() as u32,
            moving: if self.moving {
                self.io
                    .sim
                    .moving_obstacles_at(t)
                    .iter()
                    .map(shape_msg)
                    .collect()
            } else {
                Vec::new()
            },
        })
    }

    fn stop(&mut self) -> RunSummary {
        let _ = self.io.write_motors(MotorCommand::STOP);
        self.summary("stopped", "stopped from the page".into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gui::engine::{controllers_dir, plan_scenario};

    const ROOM: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/browser/fixtures/open_room.toml"
    );

    fn room_with_box() -> Scenario {
        let text = std::fs::read_to_string(ROOM).unwrap()
            + "\n[[unmapped]]\nid = \"box\"\nrectangle = { center = [4.0, 2.5], size = [0.4, 0.6] }\n";
        Scenario::from_toml_str(&text, "room.toml").unwrap()
    }

    #[test]
    fn the_robot_passes_an_unmapped_box_and_arrives() {
        let s = room_with_box();
        let planned = plan_scenario(&s).unwrap();
        let mut drive =
            SimDrive::new(&s, &planned.path.waypoints, &controllers_dir().unwrap()).unwrap();
        assert_eq!(drive.pods().len(), 3);
        let mut modes = std::collections::BTreeSet::new();
        let mut frames = 0;
        let summary = loop {
            match drive.step() {
                Step::Frame(f) => {
                    frames += 1;
                    assert_eq!(f.sonar.len(), 3);
                    assert!(f.true_pose.is_some());
                    modes.insert(f.mode);
                }
                Step::Done(s) => break s,
            }
        };
        assert_eq!(summary.outcome, "arrived", "{summary:?}");
        assert_eq!(summary.collisions, 0);
        assert!(summary.goal_error < 0.3, "{summary:?}");
        assert!(summary.distance > 6.0);
        assert!(modes.contains("avoiding"), "{modes:?}");
        assert!((summary.time - frames as f64 * 0.2).abs() < 0.21);
    }

    #[test]
    fn stop_ends_the_run_where_it_is() {
        let s = room_with_box();
        let planned = plan_scenario(&s).unwrap();
        let mut drive =
            SimDrive::new(&s, &planned.path.waypoints, &controllers_dir().unwrap()).unwrap();
        for _ in 0..10 {
            assert!(matches!(drive.step(), Step::Frame(_)));
        }
        let summary = drive.stop();
        assert_eq!(summary.outcome, "stopped");
        assert!(summary.goal_error > 4.0);
    }
}
