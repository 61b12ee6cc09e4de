//! What the GUI server asks of the rest of fuzzynav, as two small traits.
//!
//! The server (websocket handling, the shared robot, access control) is
//! written against [`Backend`] and [`Drive`] only, so it can be tested with
//! a scripted robot, and so a simulated robot and a robot behind the link
//! are the same to it. The real implementation is in `gui::engine`.

use super::protocol::{Frame, PlanMsg, PodMsg, RunSummary, Scene, ServerMsg};

/// One call of [`Drive::step`].
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// One control cycle went by.
    Frame(Frame),
    /// The run is over (arrived, failed, timed out).
    Done(RunSummary),
}

/// A robot being driven along a planned path, one control cycle at a time.
pub trait Drive: Send {
    /// Sensor pod mountings, for drawing cones.
    fn pods(&self) -> Vec<PodMsg>;
    /// Track width, metres (the trail's segment length).
    fn track_width(&self) -> f64;
    /// Length of one control cycle, seconds of robot time.
    fn cycle_seconds(&self) -> f64;
    /// Run one control cycle.
    fn step(&mut self) -> Step;
    /// Stop the robot now (motors off) and sum up.
    fn stop(&mut self) -> RunSummary;
    /// A real robot keeps its own time: runs go at 1× whatever the page
    /// asks.
    fn realtime(&self) -> bool {
        false
    }
}

/// Scenario conversion, planning, robots and the fuzzy viewer.
pub trait Backend: Send + Sync {
    /// `simulator`, or the robot daemon's address.
    fn robot_name(&self) -> String;
    /// Planner names the page may pick.
    fn planners(&self) -> Vec<String>;
    /// Fuzzy controllers the viewer can show.
    fn controllers(&self) -> Vec<String>;
    /// Plan a path on the scene's mapped obstacles.
    fn plan(&self, scene: &Scene) -> Result<PlanMsg, String>;
    /// Plan and set up a robot to drive the path; returns the path it
    /// will drive.
    fn start(&self, scene: &Scene) -> Result<(PlanMsg, Box<dyn Drive>), String>;
    /// As [`Backend::start`], driven by `profile` (`None`: the scene's own,
    /// default fuzzynav). A backend with one system ignores it.
    fn start_as(
        &self,
        scene: &Scene,
        profile: Option<fuzzynav_nav::Profile>,
    ) -> Result<(PlanMsg, Box<dyn Drive>), String> {
        let _ = profile;
        self.start(scene)
    }
    /// Read scenario TOML into a scene (it becomes the base for the parts
    /// of a scenario the page does not edit).
    fn import_toml(&self, name: &str, text: &str) -> Result<Scene, String>;
    /// Write the scene as scenario TOML.
    fn export_toml(&self, scene: &Scene) -> Result<String, String>;
    /// Membership functions and control surfaces of one controller
    /// (a [`ServerMsg::Fuzzy`]).
    fn fuzzy(
        &self,
        controller: &str,
        resolution: usize,
        axes: Option<[usize; 2]>,
    ) -> Result<ServerMsg, String>;
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::protocol::{Arena, Obstacle, PoseMsg, ShapeMsg};

    /// A small scene for tests.
    pub fn scene() -> Scene {
        Scene {
            name: "test".into(),
            arena: Arena {
                min: [0.0, 0.0],
                max: [10.0, 8.0],
            },
            obstacles: vec![Obstacle {
                id: "ball".into(),
                mapped: false,
                shape: ShapeMsg::Circle {
                    center: [5.0, 4.0],
                    radius: 0.3,
                },
            }],
            start: PoseMsg {
                x: 1.0,
                y: 4.0,
                theta: 0.0,
            },
            goal: [9.0, 4.0],
            planner: "straight".into(),
            moving: vec![],
        }
    }

    /// A backend whose robot drives straight for a set number of cycles.
    pub struct FakeBackend {
        cycles: u64,
        cycle_s: f64,
        pub realtime: bool,
        /// After this many frames, each further step takes this long (a
        /// long run's trail made at once, then live telemetry).
        pub slow_after: Option<(u64, std::time::Duration)>,
    }

    impl FakeBackend {
        pub fn new(cycles: u64) -> FakeBackend {
            FakeBackend {
                cycles,
                cycle_s: 0.2,
                realtime: false,
                slow_after: None,
            }
        }

        /// Cycles of 0.2 ms instead of 200 ms, for long runs in tests.
        pub fn fast(cycles: u64) -> FakeBackend {
            FakeBackend {
                cycles,
                cycle_s: 0.0002,
                realtime: false,
                slow_after: None,
            }
        }
    }

    struct FakeDrive {
        left: u64,
        n: u64,
        cycle_s: f64,
        realtime: bool,
        slow_after: Option<(u64, std::time::Duration)>,
    }

    impl FakeDrive {
        fn summary(&self, outcome: &str) -> RunSummary {
            RunSummary {
                outcome: outcome.into(),
                detail: String::new(),
                time: self.n as f64 * 0.2,
                distance: 0.0,
                collisions: 0,
                goal_error: 0.0,
            }
        }
    }

    impl Drive for FakeDrive {
        fn pods(&self) -> Vec<PodMsg> {
            vec![]
        }
        fn track_width(&self) -> f64 {
            0.205
        }
        fn cycle_seconds(&self) -> f64 {
            self.cycle_s
        }
        fn realtime(&self) -> bool {
            self.realtime
        }
        fn step(&mut self) -> Step {
            if self.left == 0 {
                return Step::Done(self.summary("reached"));
            }
            self.left -= 1;
            self.n += 1;
            if let Some((after, wait)) = self.slow_after {
                if self.n > after {
                    std::thread::sleep(wait);
                }
            }
            Step::Frame(Frame {
                cycle: self.n,
                t: self.n as f64 * 0.2,
                pose: PoseMsg {
                    x: self.n as f64 * 0.05,
                    y: 4.0,
                    theta: 0.0,
                },
                true_pose: None,
                sonar: vec![6],
                infrared: false,
                touching: false,
                k: 0.0,
                s: 0.0,
                v: 20.0,
                a: 0.0,
                d: 0.0,
                mode: "tracing".into(),
                segment: 0,
                collisions: 0,
                moving: vec![],
                ellipse: None,
            })
        }
        fn stop(&mut self) -> RunSummary {
            self.summary("stopped")
        }
    }

    impl Backend for FakeBackend {
        fn robot_name(&self) -> String {
            "fake".into()
        }
        fn planners(&self) -> Vec<String> {
            vec!["straight".into()]
        }
        fn controllers(&self) -> Vec<String> {
            vec![]
        }
        fn plan(&self, scene: &Scene) -> Result<PlanMsg, String> {
            if scene.planner != "straight" {
                return Err(format!("unknown planner {}", scene.planner));
            }
            let a = [scene.start.x, scene.start.y];
            Ok(PlanMsg {
                planner: scene.planner.clone(),
                points: vec![a, scene.goal],
                length: ((scene.goal[0] - a[0]).powi(2) + (scene.goal[1] - a[1]).powi(2)).sqrt(),
                grown: vec![],
                free_bounds: [scene.arena.min, scene.arena.max],
                millis: 0.0,
            })
        }
        fn start(&self, scene: &Scene) -> Result<(PlanMsg, Box<dyn Drive>), String> {
            let plan = self.plan(scene)?;
            Ok((
                plan,
                Box::new(FakeDrive {
                    left: self.cycles,
                    n: 0,
                    cycle_s: self.cycle_s,
                    realtime: self.realtime,
                    slow_after: self.slow_after,
                }),
            ))
        }
        fn import_toml(&self, _name: &str, text: &str) -> Result<Scene, String> {
            if text.contains("bad") {
                Err("line 1, column 1: bad".into())
            } else {
                Ok(scene())
            }
        }
        fn export_toml(&self, scene: &Scene) -> Result<String, String> {
            Ok(format!("name = {:?}\n", scene.name))
        }
        fn fuzzy(
            &self,
            controller: &str,
            _resolution: usize,
            _axes: Option<[usize; 2]>,
        ) -> Result<ServerMsg, String> {
            Err(format!("no controller {controller}"))
        }
    }
}
