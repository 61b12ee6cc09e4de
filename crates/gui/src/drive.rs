//! The simulated robot behind "Run": the binary's [`Mission`] (scenario →
//! configuration space → planner → simulator → navigator and fuzzy pilot),
//! the same one `fuzzynav run` and `campaign` drive, stepped one 200 ms
//! control cycle per [`Drive::step`].
//!
//! The telemetry splits as on the real system: the pose *estimate*, mode,
//! A, D, K, S, V and the sonar inputs come from the navigator's cycle
//! report; the true pose, collisions and moving obstacles are simulator
//! ground truth. Each pod's reading is the pilot's input for the side the
//! pod looks to (DF, DL, DR: the nearest echo on that side after the echo
//! hold) — for the Tag robot's three pods, exactly each pod's own reading.

use super::backend::{Drive, Step};
use super::protocol::{Frame, PodMsg, PoseMsg, RunSummary};
use super::scene::shape_msg;
use fuzzynav_geom::Pose;
use fuzzynav_hal::RobotIo;
use fuzzynav_mission::{Mission, MissionOptions, Outcome};
use fuzzynav_nav::input::Side;
use fuzzynav_nav::Pilot;
use fuzzynav_world::Scenario;

fn pose_msg(p: Pose) -> PoseMsg {
    PoseMsg {
        x: p.x,
        y: p.y,
        theta: p.theta,
    }
}

/// A [`Mission`] as the GUI drives it.
pub struct MissionDrive {
    mission: Mission,
    sides: Vec<Side>,
    moving: bool,
    done: bool,
}

impl MissionDrive {
    /// Plan and set up the simulated robot (seeded by the scenario) with
    /// this pilot.
    pub fn new(s: &Scenario, pilot: Pilot) -> Result<MissionDrive, String> {
        let options = MissionOptions {
            // The page keeps the frames; the mission need not.
            record: false,
            ..MissionOptions::default()
        };
        let mission = Mission::new(s, &s.name, pilot, options).map_err(|e| format!("{e:#}"))?;
        let sides = mission
            .simulator()
            .pod_mounts()
            .iter()
            .map(|m| Side::of(m.direction))
            .collect();
        Ok(MissionDrive {
            mission,
            sides,
            moving: !s.moving.is_empty(),
            done: false,
        })
    }

    /// The mission (path, plan space).
    pub fn mission(&self) -> &Mission {
        &self.mission
    }

    fn summary(&self, outcome: &str, detail: String) -> RunSummary {
        let sum = self.mission.summary();
        RunSummary {
            outcome: outcome.into(),
            detail,
            time: self.mission.time_s(),
            distance: sum.distance_m,
            collisions: sum.collisions as u32,
            goal_error: sum.goal_error_m,
        }
    }
}

impl Drive for MissionDrive {
    fn pods(&self) -> Vec<PodMsg> {
        self.mission
            .simulator()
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
        self.mission.scenario().robot.track_width
    }

    fn cycle_seconds(&self) -> f64 {
        self.mission.navigator().config().cycle.as_secs_f64()
    }

    fn step(&mut self) -> Step {
        if self.done || self.mission.finished() {
            let outcome = self.mission.outcome().clone();
            let name = match outcome {
                Outcome::Running => "stopped",
                ref o => o.name(),
            };
            let detail = match outcome {
                Outcome::Reached => String::new(),
                ref o => o.describe(),
            };
            return Step::Done(self.summary(name, detail));
        }
        let row = match self.mission.step() {
            Ok(Some(row)) => *row,
            Ok(None) => {
                self.done = true;
                return self.step();
            }
            Err(e) => {
                self.done = true;
                return Step::Done(self.summary("failed", format!("{e:#}")));
            }
        };
        let r = row.report;
        let sim = self.mission.simulator();
        let t = sim.time();
        let reading = |side: &Side| -> u8 {
            let v = match side {
                Side::Front => r.sonar.df,
                Side::Left => r.sonar.dl,
                Side::Right => r.sonar.dr,
                Side::Rear => 0.0,
            };
            v.clamp(0.0, 255.0).round() as u8
        };
        Step::Frame(Frame {
            cycle: r.cycle,
            t,
            pose: pose_msg(r.pose),
            true_pose: Some(pose_msg(sim.true_pose())),
            sonar: self.sides.iter().map(reading).collect(),
            infrared: r.infrared,
            touching: r.touching,
            k: r.pilot.k,
            s: r.pilot.s,
            v: r.pilot.v,
            a: r.path.a_deg,
            d: r.path.d_cm,
            mode: r.mode.as_str().into(),
            segment: r.segment,
            collisions: row.collisions as u32,
            moving: if self.moving {
                sim.moving_obstacles_at(t).iter().map(shape_msg).collect()
            } else {
                Vec::new()
            },
            ellipse: r.localisation.map(|l| {
                let (major, minor, angle) = l.covariance.ellipse();
                crate::protocol::EllipseMsg {
                    major,
                    minor,
                    angle,
                    source: l.source.as_str(),
                }
            }),
        })
    }

    fn stop(&mut self) -> RunSummary {
        // A simulated robot stops when its world is no longer stepped.
        self.done = true;
        self.summary("stopped", "stopped from the page".into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let mut drive = MissionDrive::new(&s, Pilot::thesis()).unwrap();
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
        assert_eq!(summary.outcome, "reached", "{summary:?}");
        assert_eq!(summary.collisions, 0);
        assert!(summary.goal_error < 0.3, "{summary:?}");
        assert!(summary.distance > 6.0);
        assert!(modes.contains("avoiding"), "{modes:?}");
        assert!((summary.time - frames as f64 * 0.2).abs() < 0.21);
    }

    #[test]
    fn stop_ends_the_run_where_it_is() {
        let s = room_with_box();
        let mut drive = MissionDrive::new(&s, Pilot::thesis()).unwrap();
        for _ in 0..10 {
            assert!(matches!(drive.step(), Step::Frame(_)));
        }
        let summary = drive.stop();
        assert_eq!(summary.outcome, "stopped");
        assert!(summary.goal_error > 4.0);
        // Nothing moves after a stop.
        assert!(matches!(drive.step(), Step::Done(s) if s.outcome == "stopped"));
    }
}
