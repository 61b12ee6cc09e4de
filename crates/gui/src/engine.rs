//! The real [`Backend`]: scenario files through `fuzzynav-world`; planning
//! and runs through the binary's `Mission` (configuration space, planner,
//! simulator, navigator and pilot), so the GUI plans and drives exactly as
//! `fuzzynav run` does.

use super::backend::{Backend, Drive};
use super::drive::MissionDrive;
use super::link::LinkDrive;
use super::protocol::{PlanMsg, Scene, ServerMsg};
use super::scene::{scene_of, to_scenario};
use anyhow::Context;
use fuzzynav_geom::Vec2;
use fuzzynav_mission::{load_pilot, plan_path, plan_space};
use fuzzynav_nav::Pilot;
use fuzzynav_plan::PlanSpace;
use fuzzynav_world::{PlannerKind, Scenario};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

/// What the page shows of a plan: the path and the configuration space it
/// was planned in (grown, merged obstacles; the free region).
pub fn plan_msg(s: &Scenario, space: &PlanSpace, path: &[Vec2], millis: f64) -> PlanMsg {
    let b = space.bounds();
    PlanMsg {
        planner: s.planner.name.name().to_owned(),
        points: path.iter().map(|p| [p.x, p.y]).collect(),
        length: path.windows(2).map(|w| w[0].distance(w[1])).sum(),
        grown: space
            .obstacles()
            .iter()
            .map(|g| g.vertices().iter().map(|v| [v.x, v.y]).collect())
            .collect(),
        free_bounds: [[b.min.x, b.min.y], [b.max.x, b.max.y]],
        millis,
    }
}

/// Plan as a run does ([`fuzzynav_mission::plan_space`] and
/// [`fuzzynav_mission::plan_path`]: start, way-points, goal).
pub fn plan_scenario(s: &Scenario) -> Result<PlanMsg, String> {
    let t0 = Instant::now();
    let space = plan_space(s).map_err(|e| format!("{e:#}"))?;
    let (_, path) = plan_path(s, &space).map_err(|e| format!("{e:#}"))?;
    Ok(plan_msg(s, &space, &path, t0.elapsed().as_secs_f64() * 1e3))
}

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

/// The pilot's three rule bases, as the viewer names them (the order of
/// `Pilot::engines`).
const CONTROLLERS: [&str; 3] = ["tracing", "avoidance", "weight"];

/// The backend of `fuzzynav gui`.
pub struct Engine {
    base: Mutex<Base>,
    pilot: Pilot,
    robot: Option<String>,
}

impl Engine {
    /// Open on a scenario file (or the default scenario), with the pilot's
    /// rule bases from `controller` (a folder with tracing.fcl,
    /// avoidance.fcl and weight.fcl) or the built-in thesis ones.
    pub fn open(
        path: Option<PathBuf>,
        controller: Option<&Path>,
    ) -> anyhow::Result<(Engine, Scene)> {
        let pilot = load_pilot(controller)?;
        let path = match path {
            Some(p) => p,
            None => default_scenario().context(
                "no scenario given and no default scenario (scenarios/example.toml) found: \
                 pass a scenario file",
            )?,
        };
        let text = fuzzynav_figure::files::read_text(&path, "scenario")?;
        let scenario = Scenario::from_toml_str(&text, &path.display().to_string())
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        Ok((
            Engine {
                base: Mutex::new(Base { text }),
                pilot,
                robot: None,
            },
            scene_of(&scenario),
        ))
    }

    /// Drive a robot daemon at `tcp://HOST:PORT` instead of the simulator.
    pub fn with_robot(mut self, addr: &str) -> anyhow::Result<Engine> {
        let well_formed = addr.strip_prefix("tcp://").is_some_and(|rest| {
            rest.rsplit_once(':')
                .is_some_and(|(host, port)| !host.is_empty() && port.parse::<u16>().is_ok())
        });
        if !well_formed {
            anyhow::bail!("--robot {addr}: expected tcp://HOST:PORT");
        }
        self.robot = Some(addr.to_owned());
        Ok(self)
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

impl Backend for Engine {
    fn robot_name(&self) -> String {
        self.robot.clone().unwrap_or_else(|| "simulator".into())
    }
    fn planners(&self) -> Vec<String> {
        PlannerKind::ALL
            .iter()
            .map(|k| k.name().to_owned())
            .collect()
    }
    fn controllers(&self) -> Vec<String> {
        CONTROLLERS.iter().map(|c| c.to_string()).collect()
    }
    fn plan(&self, scene: &Scene) -> Result<PlanMsg, String> {
        plan_scenario(&self.scenario(scene)?)
    }
    fn start(&self, scene: &Scene) -> Result<(PlanMsg, Box<dyn Drive>), String> {
        self.start_as(scene, None)
    }
    fn start_as(
        &self,
        scene: &Scene,
        profile: Option<fuzzynav_nav::Profile>,
    ) -> Result<(PlanMsg, Box<dyn Drive>), String> {
        // The profile's planner settings; the mission (or the robot's
        // daemon) applies the rest.
        let s = fuzzynav_mission::with_profile(&self.scenario(scene)?, profile);
        let t0 = Instant::now();
        if let Some(addr) = &self.robot {
            // The PC plans; the robot gets the known map and the path.
            let space = plan_space(&s).map_err(|e| format!("{e:#}"))?;
            let (_, path) = plan_path(&s, &space).map_err(|e| format!("{e:#}"))?;
            let plan = plan_msg(&s, &space, &path, t0.elapsed().as_secs_f64() * 1e3);
            let drive = LinkDrive::connect(addr, &s, &path)?;
            return Ok((plan, Box::new(drive)));
        }
        let drive = MissionDrive::new(&s, self.pilot.clone())?;
        let m = drive.mission();
        let plan = plan_msg(&s, m.space(), m.path(), t0.elapsed().as_secs_f64() * 1e3);
        Ok((plan, Box::new(drive)))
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
    fn fuzzy(
        &self,
        controller: &str,
        resolution: usize,
        axes: Option<[usize; 2]>,
    ) -> Result<ServerMsg, String> {
        // By name only: a page cannot make the server read any file.
        let i = CONTROLLERS
            .iter()
            .position(|c| *c == controller)
            .ok_or_else(|| format!("no controller named `{controller}`"))?;
        let mut engine = self.pilot.engines()[i].clone();
        super::fuzzyview::view(controller, &mut engine, resolution, axes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::{Obstacle, PoseMsg, ShapeMsg};

    #[test]
    fn opens_the_default_scenario() {
        let (engine, scene) = Engine::open(None, None).unwrap();
        assert!(!scene.name.is_empty());
        assert!(engine.scenario(&scene).is_ok());
    }

    #[test]
    fn plans_around_a_mapped_obstacle_and_not_an_unmapped_one() {
        let (engine, mut scene) = Engine::open(None, None).unwrap();
        scene.obstacles.clear();
        scene.arena.max = [8.0, 5.0];
        scene.start = PoseMsg {
            x: 1.0,
            y: 2.5,
            theta: 0.0,
        };
        scene.goal = [7.0, 2.5];
        scene.planner = "visibility".into();
        let straight = engine.plan(&scene).unwrap();
        assert!((straight.length - 6.0).abs() < 1e-9, "{}", straight.length);
        assert!(straight.grown.is_empty());
        let box_at = |mapped| Obstacle {
            id: "box".into(),
            mapped,
            shape: ShapeMsg::Polygon {
                points: vec![[3.8, 2.2], [4.2, 2.2], [4.2, 2.8], [3.8, 2.8]],
            },
        };
        scene.obstacles.push(box_at(false));
        assert!((engine.plan(&scene).unwrap().length - 6.0).abs() < 1e-9);
        scene.obstacles[0] = box_at(true);
        let around = engine.plan(&scene).unwrap();
        assert!(around.length > 6.0 + 1e-3, "{}", around.length);
        assert_eq!(around.grown.len(), 1);
        for planner in ["warren", "grid", "theta", "quadtree"] {
            scene.planner = planner.into();
            let p = engine.plan(&scene).unwrap();
            assert!(p.length > 6.0, "{planner}: {}", p.length);
        }
    }

    #[test]
    fn planner_failures_come_back_as_messages() {
        let (engine, mut scene) = Engine::open(None, None).unwrap();
        scene.obstacles.clear();
        scene.arena.max = [8.0, 5.0];
        scene.start = PoseMsg {
            x: 1.0,
            y: 2.5,
            theta: 0.0,
        };
        scene.goal = [7.0, 2.5];
        // A wall across the room, floor to ceiling: no path.
        scene.obstacles.push(Obstacle {
            id: "wall".into(),
            mapped: true,
            shape: ShapeMsg::Polygon {
                points: vec![[3.9, 0.0], [4.1, 0.0], [4.1, 5.0], [3.9, 5.0]],
            },
        });
        scene.planner = "visibility".into();
        let err = engine.plan(&scene).unwrap_err();
        assert!(err.contains("no path"), "{err}");
        scene.planner = "nonsense".into();
        assert!(engine.plan(&scene).is_err());
    }

    #[test]
    fn the_pilot_viewer_reads_the_three_rule_bases() {
        let (engine, _) = Engine::open(None, None).unwrap();
        let names = engine.controllers();
        for name in ["avoidance", "tracing", "weight"] {
            assert!(names.contains(&name.to_string()), "{names:?}");
            let ServerMsg::Fuzzy {
                inputs, surfaces, ..
            } = engine.fuzzy(name, 9, None).unwrap()
            else {
                panic!()
            };
            assert!(!inputs.is_empty() && !surfaces.is_empty(), "{name}");
        }
        assert!(engine.fuzzy("../Cargo", 9, None).is_err());
    }

    #[test]
    fn robot_addresses_are_checked_at_start() {
        let ok = |a: &str| Engine::open(None, None).unwrap().0.with_robot(a).is_ok();
        assert!(ok("tcp://127.0.0.1:7070") && ok("tcp://robot.local:7070"));
        assert!(!ok("127.0.0.1:7070") && !ok("tcp://:7070") && !ok("tcp://host:port"));
        let e = Engine::open(None, None).unwrap().0;
        assert_eq!(e.with_robot("tcp://r:1").unwrap().robot_name(), "tcp://r:1");
    }

    #[test]
    fn a_missing_controller_folder_is_refused_at_start() {
        let err = Engine::open(None, Some(Path::new("/nonexistent/controllers")))
            .err()
            .unwrap();
        assert!(err.to_string().contains("--controller"), "{err}");
    }

    #[test]
    fn a_malformed_import_is_refused_with_its_place_and_keeps_the_base() {
        let (engine, scene) = Engine::open(None, None).unwrap();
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
