//! Between the page's [`Scene`] and scenario files.
//!
//! **Design decision:** a scene is never turned into a `Scenario` struct
//! directly. It is written into the TOML text of the scenario it came from
//! (with `toml_edit`, so the file's comments, robot, sensor and simulator
//! settings survive), and that text is read back by
//! `Scenario::from_toml_str`. So what the page plans and runs is exactly
//! what "Save" writes, and every check the world crate makes on files
//! (simple polygons, free start and goal, unique ids) applies to drawings.

use super::protocol::{Arena, Obstacle, PoseMsg, Scene, ShapeMsg};
use fuzzynav_geom::Shape;
use fuzzynav_world::{Scenario, ScenarioError};
use toml_edit::{value, Array, ArrayOfTables, DocumentMut, InlineTable, Item, Table};

/// The editable part of a scenario.
pub fn scene_of(s: &Scenario) -> Scene {
    let obstacle = |o: &fuzzynav_world::Obstacle, mapped: bool| Obstacle {
        id: o.id.clone(),
        mapped,
        shape: shape_msg(&o.shape),
    };
    let goal = s.goal();
    Scene {
        name: s.name.clone(),
        arena: Arena {
            min: [0.0, 0.0],
            max: [s.arena.width, s.arena.height],
        },
        obstacles: s
            .known
            .iter()
            .map(|o| obstacle(o, true))
            .chain(s.unmapped.iter().map(|o| obstacle(o, false)))
            .collect(),
        start: PoseMsg {
            x: s.robot.start.x,
            y: s.robot.start.y,
            theta: s.robot.start.theta,
        },
        goal: [goal.x, goal.y],
        planner: s.planner.name.name().to_owned(),
        moving: s.moving.iter().map(|m| shape_msg(&m.shape)).collect(),
    }
}

/// A shape as the page draws it (rectangles as polygons).
pub fn shape_msg(shape: &Shape) -> ShapeMsg {
    match shape {
        Shape::Circle(c) => ShapeMsg::Circle {
            center: [c.center.x, c.center.y],
            radius: c.radius,
        },
        Shape::Polygon(p) => ShapeMsg::Polygon {
            points: p.vertices().iter().map(|v| [v.x, v.y]).collect(),
        },
        Shape::Rect(r) => ShapeMsg::Polygon {
            points: r.corners().iter().map(|v| [v.x, v.y]).collect(),
        },
    }
}

fn mm(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

fn point(p: [f64; 2]) -> Array {
    Array::from_iter([mm(p[0]), mm(p[1])])
}

fn obstacle_table(id: &str, shape: &ShapeMsg) -> Table {
    let mut t = Table::new();
    t["id"] = value(id);
    match shape {
        ShapeMsg::Polygon { points } => {
            t["polygon"] = value(Array::from_iter(points.iter().map(|p| point(*p))));
        }
        ShapeMsg::Circle { center, radius } => {
            let mut c = InlineTable::new();
            c.insert("center", point(*center).into());
            c.insert("radius", mm(*radius).into());
            t["circle"] = value(c);
        }
    }
    t
}

/// Unique ids: keep the page's, fill in missing or repeated ones.
fn ids(scene: &Scene) -> Vec<String> {
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::with_capacity(scene.obstacles.len());
    for (i, o) in scene.obstacles.iter().enumerate() {
        let ok = !o.id.is_empty()
            && o.id
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
        let mut id = if ok {
            o.id.clone()
        } else {
            format!("obstacle-{}", i + 1)
        };
        let mut n = 2;
        while seen.contains(&id) {
            id = format!("{}-{n}", if ok { &o.id } else { "obstacle" });
            n += 1;
        }
        seen.insert(id.clone());
        out.push(id);
    }
    out
}

/// Write `scene` into the scenario text `base`. The result is not yet
/// validated: see [`to_scenario`].
pub fn to_toml(base: &str, scene: &Scene) -> Result<String, String> {
    let mut doc: DocumentMut = base
        .parse()
        .map_err(|e| format!("the base scenario is not TOML: {e}"))?;
    if scene.arena.min != [0.0, 0.0] {
        return Err("the arena must start at (0, 0)".into());
    }
    doc["name"] = value(scene.name.as_str());
    // A multi-way-point scenario keeps its way-points; the page moves the last.
    match doc.get_mut("waypoints").and_then(|w| w.as_array_mut()) {
        Some(w) if !w.is_empty() => {
            let last = w.len() - 1;
            w.replace(last, point(scene.goal));
        }
        _ => {
            doc.remove("waypoints");
            doc["goal"] = value(point(scene.goal));
        }
    }
    doc["arena"]["width"] = value(mm(scene.arena.max[0]));
    doc["arena"]["height"] = value(mm(scene.arena.max[1]));
    let mut start = InlineTable::new();
    start.insert("x", mm(scene.start.x).into());
    start.insert("y", mm(scene.start.y).into());
    let heading = scene.start.theta.to_degrees();
    start.insert("heading", ((heading * 1e4).round() / 1e4).into());
    doc["robot"]["start"] = value(start);
    doc["planner"]["name"] = value(scene.planner.as_str());
    let ids = ids(scene);
    for (key, mapped) in [("known", true), ("unmapped", false)] {
        let mut aot = ArrayOfTables::new();
        for (o, id) in scene.obstacles.iter().zip(&ids) {
            if o.mapped == mapped {
                aot.push(obstacle_table(id, &o.shape));
            }
        }
        if aot.is_empty() {
            doc.remove(key);
        } else {
            doc[key] = Item::ArrayOfTables(aot);
        }
    }
    Ok(doc.to_string())
}

/// One line per problem, naming obstacles by id rather than file position
/// (the page has no file positions to show for a drawing).
pub fn describe(err: &ScenarioError, scene: Option<&Scene>) -> String {
    let problems = err.problems();
    if problems.is_empty() || scene.is_none() {
        return err.to_string();
    }
    let scene = scene.expect("checked");
    let ids = ids(scene);
    let name_of = |path: &str| -> String {
        for (key, mapped) in [("known", true), ("unmapped", false)] {
            if let Some(rest) = path.strip_prefix(&format!("{key}[")) {
                let (n, tail) = rest.split_once(']').unwrap_or((rest, ""));
                if let Ok(n) = n.parse::<usize>() {
                    let id = scene
                        .obstacles
                        .iter()
                        .zip(&ids)
                        .filter(|(o, _)| o.mapped == mapped)
                        .nth(n)
                        .map(|(_, id)| id.as_str())
                        .unwrap_or("?");
                    let kind = if mapped { "mapped" } else { "unmapped" };
                    return format!("{kind} obstacle `{id}`{tail}");
                }
            }
        }
        path.to_owned()
    };
    problems
        .iter()
        .map(|p| {
            let mut s = format!("{}: {}", name_of(&p.path), p.message);
            if let Some(h) = &p.hint {
                s.push_str(&format!(" (hint: {h})"));
            }
            s
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The scene as a validated scenario, and the TOML text it came from.
pub fn to_scenario(base: &str, scene: &Scene) -> Result<(Scenario, String), String> {
    let text = to_toml(base, scene)?;
    match Scenario::from_toml_str(&text, &scene.name) {
        Ok(s) => Ok((s, text)),
        Err(e) => Err(describe(&e, Some(scene))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = r#"# A comment that must survive.
name = "base"
goal = [4.0, 3.0]
seed = 3
[arena]
width = 5.0
height = 4.0
[robot]
start = { x = 1.0, y = 1.0, heading = 90 }
track_width = 0.205
[sim]
slip = 0.01
[[known]]
id = "crate"
rectangle = { center = [2.5, 2.0], size = [1.0, 0.6] }
[[unmapped]]
id = "ball"
circle = { center = [3.5, 1.0], radius = 0.2 }
"#;

    fn base() -> Scenario {
        Scenario::from_toml_str(BASE, "base.toml").unwrap()
    }

    #[test]
    fn a_scenario_round_trips_through_a_scene() {
        let s = base();
        let scene = scene_of(&s);
        assert_eq!(scene.obstacles.len(), 2);
        assert!(scene.obstacles[0].mapped && !scene.obstacles[1].mapped);
        assert_eq!(scene.arena.max, [5.0, 4.0]);
        let (back, text) = to_scenario(BASE, &scene).unwrap();
        assert!(text.starts_with("# A comment that must survive."));
        assert_eq!(back.known.len(), 1);
        assert_eq!(back.unmapped.len(), 1);
        assert_eq!(back.unmapped[0].id, "ball");
        assert_eq!(back.seed, 3);
        assert_eq!(back.sim.slip, 0.01);
        assert!((back.robot.start.theta - s.robot.start.theta).abs() < 1e-9);
        assert_eq!(back.known[0].shape.area(), s.known[0].shape.area());
    }

    #[test]
    fn drawn_obstacles_and_moves_reach_the_scenario() {
        let mut scene = scene_of(&base());
        scene.obstacles.push(Obstacle {
            id: String::new(),
            mapped: false,
            shape: ShapeMsg::Polygon {
                points: vec![[1.0, 3.0], [1.5, 3.0], [1.5, 3.5], [1.0, 3.5]],
            },
        });
        scene.obstacles[0].mapped = false;
        scene.goal = [4.5, 3.5];
        scene.start.theta = 0.0;
        scene.planner = "visibility".into();
        let (s, _) = to_scenario(BASE, &scene).unwrap();
        assert_eq!(s.known.len(), 0);
        assert_eq!(s.unmapped.len(), 3);
        assert_eq!(s.unmapped[2].id, "obstacle-3");
        assert_eq!(s.goal(), fuzzynav_geom::Vec2::new(4.5, 3.5));
        assert_eq!(s.robot.start.theta, 0.0);
        assert_eq!(s.planner.name.name(), "visibility");
    }

    #[test]
    fn invalid_drawings_are_reported_by_obstacle_id() {
        let mut scene = scene_of(&base());
        scene.goal = [2.5, 2.0]; // inside the crate
        let err = to_scenario(BASE, &scene).unwrap_err();
        assert!(err.contains("goal"), "{err}");
        let mut scene = scene_of(&base());
        scene.obstacles.push(Obstacle {
            id: "bow".into(),
            mapped: true,
            shape: ShapeMsg::Polygon {
                points: vec![[0.5, 3.0], [1.0, 3.5], [1.0, 3.0], [0.5, 3.5]],
            },
        });
        let err = to_scenario(BASE, &scene).unwrap_err();
        assert!(err.contains("mapped obstacle `bow`"), "{err}");
    }

    #[test]
    fn repeated_ids_are_made_unique() {
        let mut scene = scene_of(&base());
        let copy = scene.obstacles[1].clone();
        scene.obstacles.push(copy);
        scene.obstacles[2].shape = ShapeMsg::Circle {
            center: [4.0, 1.0],
            radius: 0.1,
        };
        let (s, _) = to_scenario(BASE, &scene).unwrap();
        assert_eq!(s.unmapped[0].id, "ball");
        assert_eq!(s.unmapped[1].id, "ball-2");
    }

    #[test]
    fn the_arena_must_start_at_the_origin() {
        let mut scene = scene_of(&base());
        scene.arena.min = [-1.0, 0.0];
        assert!(to_toml(BASE, &scene).unwrap_err().contains("arena"));
    }
}
