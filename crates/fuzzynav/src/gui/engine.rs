//! The real [`Backend`]: scenario files through `fuzzynav-world`, planning
//! through `fuzzynav-plan`, runs through the binary's `Mission`.

use super::backend::{Backend, Drive};
use super::protocol::{PlanMsg, Scene, ServerMsg};
use super::scene::{scene_of, to_scenario};
use anyhow::Context;
use fuzzynav_world::{PlannerKind, Scenario};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Scenarios tried, in order, when none is given.
const DEFAULT_SCENARIOS: [&str; 2] = [
    "scenarios/fig24_unmapped_box.toml",
    "scenarios/example.toml",
];

/// The default scenario: looked up in `./scenarios/`, then in the source
/// tree the binary was built from.
pub fn default_scenario() -> Option<PathBuf> {
    let source_tree = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    [Path::new("."), source_tree.as_path()]
        .iter()
        .flat_map(|root| DEFAULT_SCENARIOS.iter().map(move |f| root.join(f)))
        .find(|p| p.is_file())
}

/// The scenario text that a scene is written into (see [`super::scene`]).
struct Base {
    text: String,
}

/// The backend of `fuzzynav gui`.
pub struct Engine {
    base: Mutex<Base>,
}

impl Engine {
    /// Open on a scenario file (or the default scenario).
    pub fn open(path: Option<PathBuf>) -> anyhow::Result<(Engine, Scene)> {
        let path = match path {
            Some(p) => p,
            None => default_scenario().context(
                "no scenario given and no default scenario (scenarios/example.toml) found: \
                 pass a scenario file",
            )?,
        };
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read scenario {}", path.display()))?;
        let scenario = Scenario::from_toml_str(&text, &path.display().to_string())
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        Ok((
            Engine {
                base: Mutex::new(Base { text }),
            },
            scene_of(&scenario),
        ))
    }

    fn base_text(&self) -> String {
        self.base
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .text
            .clone()
    }

    /// The scene as a validated scenario.
    pub fn scenario(&self, scene: &Scene) -> Result<Scenario, String> {
        to_scenario(&self.base_text(), scene).map(|(s, _)| s)
    }
}

const NOT_YET: &str = "not available in this build yet";

impl Backend for Engine {
    fn robot_name(&self) -> String {
        "simulator".into()
    }
    fn planners(&self) -> Vec<String> {
        PlannerKind::ALL
            .iter()
            .map(|k| k.name().to_owned())
            .collect()
    }
    fn controllers(&self) -> Vec<String> {
        vec![]
    }
    fn plan(&self, scene: &Scene) -> Result<PlanMsg, String> {
        self.scenario(scene)?;
        Err(format!("planning is {NOT_YET}"))
    }
    fn start(&self, scene: &Scene) -> Result<Box<dyn Drive>, String> {
        self.scenario(scene)?;
        Err(format!("running is {NOT_YET}"))
    }
    fn import_toml(&self, name: &str, text: &str) -> Result<Scene, String> {
        let scenario = Scenario::from_toml_str(text, name).map_err(|e| e.to_string())?;
        self.base.lock().unwrap_or_else(|p| p.into_inner()).text = text.to_owned();
        Ok(scene_of(&scenario))
    }
    fn export_toml(&self, scene: &Scene) -> Result<String, String> {
        // Validated before it is offered for saving.
        to_scenario(&self.base_text(), scene).map(|(_, text)| text)
    }
    fn fuzzy(&self, _controller: &str, _resolution: usize) -> Result<ServerMsg, String> {
        Err(format!("the fuzzy viewer is {NOT_YET}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opens_the_default_scenario() {
        let (engine, scene) = Engine::open(None).unwrap();
        assert!(!scene.name.is_empty());
        assert!(engine.scenario(&scene).is_ok());
    }

    #[test]
    fn a_malformed_import_is_refused_with_its_place_and_keeps_the_base() {
        let (engine, scene) = Engine::open(None).unwrap();
        let err = engine
            .import_toml("broken.toml", "goal = [1.0, \n[arena]\nwidth = 3")
            .unwrap_err();
        assert!(err.contains("broken.toml"), "{err}");
        let err = engine
            .import_toml(
                "typo.toml",
                "goal = [1, 1]\n[arena]\nwidht = 3.0\nheight = 2.0\n",
            )
            .unwrap_err();
        assert!(err.contains("typo.toml:3"), "{err}");
        // The base is unchanged: the scene still exports.
        assert!(engine.export_toml(&scene).is_ok());
    }
}
