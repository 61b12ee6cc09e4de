//! The real [`Backend`]: scenario files through `fuzzynav-world`, planning
//! through `fuzzynav-plan`, runs through the binary's `Mission`.
//!
//! (Being wired as those crates land; until then every request that needs
//! them answers with an error saying so.)

use super::backend::{Backend, Drive};
use super::protocol::{Arena, PlanMsg, PoseMsg, Scene, ServerMsg};
use std::path::PathBuf;

/// The backend of `fuzzynav gui`.
pub struct Engine {
    /// Scenario file the server opened on.
    pub scenario_path: Option<PathBuf>,
}

const NOT_YET: &str = "not available in this build yet";

impl Engine {
    /// Open on a scenario file (or the default scenario).
    pub fn open(scenario_path: Option<PathBuf>) -> anyhow::Result<(Engine, Scene)> {
        let scene = Scene {
            name: "empty".into(),
            arena: Arena {
                min: [0.0, 0.0],
                max: [10.0, 8.0],
            },
            obstacles: vec![],
            start: PoseMsg {
                x: 1.0,
                y: 4.0,
                theta: 0.0,
            },
            goal: [9.0, 4.0],
            planner: "warren".into(),
        };
        Ok((Engine { scenario_path }, scene))
    }
}

impl Backend for Engine {
    fn robot_name(&self) -> String {
        "simulator".into()
    }
    fn planners(&self) -> Vec<String> {
        vec!["warren".into()]
    }
    fn controllers(&self) -> Vec<String> {
        vec![]
    }
    fn plan(&self, _scene: &Scene) -> Result<PlanMsg, String> {
        Err(format!("planning is {NOT_YET}"))
    }
    fn start(&self, _scene: &Scene) -> Result<Box<dyn Drive>, String> {
        Err(format!("running is {NOT_YET}"))
    }
    fn import_toml(&self, _name: &str, _text: &str) -> Result<Scene, String> {
        Err(format!("loading scenarios is {NOT_YET}"))
    }
    fn export_toml(&self, _scene: &Scene) -> Result<String, String> {
        Err(format!("saving scenarios is {NOT_YET}"))
    }
    fn fuzzy(&self, _controller: &str, _resolution: usize) -> Result<ServerMsg, String> {
        Err(format!("the fuzzy viewer is {NOT_YET}"))
    }
}
