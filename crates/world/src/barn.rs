//! The BARN benchmark's worlds (Perille, Truong, Xiao & Stone, 2020) as
//! [`Scenario`]s.
//!
//! A BARN world is a JSON file (see `shared/conformance/barn/README.md`):
//! cylinders of one radius on a 0.15 m grid forming a U-shaped pen open to
//! the north with an obstacle course inside, a start pose in the pen, a
//! goal 10 m north of it past the open end, and the challenge's reference
//! path and its length. [`BarnWorld::load`] reads one such file into a
//! scenario for the Tag robot, by library code (no TOML in between).
//!
//! # Conversion
//!
//! * **Scale.** [`BarnOptions::scale`] `s` multiplies every coordinate, the
//!   cylinder radius, the reference path and its length, and the 1 m
//!   success radius. `s = 1` is the course as published (roomy for the Tag
//!   robot); [`TAG_SCALE`] (0.605) keeps the Tag robot's width in the same
//!   proportion to the gaps as the Jackal's.
//! * **Frame.** BARN's Gazebo frame is already ours up to a shift: x east,
//!   y north (the goal is +10 m in y, "north"), heading counter-clockwise
//!   from +x, so BARN's 90° is our π/2. Our arenas span `[0, w] × [0, h]`,
//!   so every point is translated by [`BarnWorld::offset`] after scaling:
//!   `ours = s · barn + offset` ([`BarnWorld::to_scenario`]).
//! * **Arena.** BARN has no walls beyond the cylinders (the pen's outer
//!   columns and first row are cylinders, everything else is open floor),
//!   so the arena has `walls = false`: it only bounds where the robot's
//!   centre may go. It is the bounding box of the cylinders, the start and
//!   the goal, padded by [`ARENA_PAD`] × `s` on every side — room to leave
//!   the pen's open end, reach the goal from any side and stop past it,
//!   and, as the pen's walls are cylinders, room outside them too.
//! * **Map.** [`BarnMap::Known`] puts the cylinders on the planner's map
//!   (as the challenge's global planners never have them, this is the
//!   "known map" variant); [`BarnMap::Unknown`] makes them unmapped
//!   obstacles the pilot must find with its sensors (the challenge's
//!   setting: no map), leaving the known map empty.
//! * **Ids.** Cylinder `k` of the file (0-based) is `c{k}`.
//! * **Robot and the rest.** The Tag robot with its defaults
//!   ([`crate::Robot::tag`]); the visibility planner (complete and
//!   shortest; a benchmark runner may set another) with the default
//!   settings; default simulator settings; the world's index as seed.
//!
//! # Scoring
//!
//! [`BarnWorld::reference_length`] and [`BarnWorld::success_radius`] are
//! scaled with the world, so a runner can compute the challenge's metric
//! `success · T_opt / clip(T, 2 T_opt, 8 T_opt)` with
//! `T_opt = reference_length / v_max` for the robot that drives it.
//!
//! # Example
//!
//! ```
//! use fuzzynav_world::barn::{BarnMap, BarnOptions, BarnWorld};
//!
//! let json = r#"{"world": 7, "radius": 0.075,
//!   "cylinders": [[-0.075, 0.075], [-4.425, 0.075], [-2.0, 6.0]],
//!   "start": [-2, 3, 90], "goal": [-2, 13],
//!   "reference_path": [[-2, 3], [-2, 13]], "reference_length_m": 10.0}"#;
//! let w = BarnWorld::from_json_str(json, "inline.json", &BarnOptions::tag()).unwrap();
//! assert_eq!(w.scenario.known.len(), 3);
//! assert_eq!(w.scenario.known[2].id, "c2");
//! assert!((w.reference_length - 6.05).abs() < 1e-12);
//! assert!((w.success_radius - 0.605).abs() < 1e-12);
//! // The start faces north, 10 m × 0.605 south of the goal.
//! let start = w.scenario.start();
//! assert!((start.theta - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
//! assert!((w.scenario.goal().y - start.y - 6.05).abs() < 1e-12);
//!
//! // Unknown map: the cylinders are there, but not on the planner's map.
//! let opts = BarnOptions { map: BarnMap::Unknown, ..BarnOptions::tag() };
//! let u = BarnWorld::from_json_str(json, "inline.json", &opts).unwrap();
//! assert!(u.scenario.known.is_empty() && u.scenario.unmapped.len() == 3);
//!
//! // Bad input: one message naming the file and what is wrong.
//! let e = BarnWorld::from_json_str("{\"world\": 1}", "w.json", &BarnOptions::default());
//! assert!(e.unwrap_err().to_string().starts_with("BARN world w.json: "));
//! ```

use crate::model::{Arena, Obstacle, PlannerKind, PlannerSettings, Robot, Scenario};
use crate::sim::SimSettings;
use fuzzynav_geom::{Circle, Pose, Rect, Shape, Vec2};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The scale that gives the Tag robot (0.26 m wide) the Jackal's (0.430 m)
/// proportion to BARN's gaps: 0.26 / 0.430 ≈ 0.605.
pub const TAG_SCALE: f64 = 0.605;

/// The challenge's success radius round the goal, metres at scale 1.
pub const SUCCESS_RADIUS: f64 = 1.0;

/// Free floor added round the course, start and goal on every side,
/// metres at scale 1 (scaled with the world).
pub const ARENA_PAD: f64 = 2.0;

/// Where the cylinders go.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BarnMap {
    /// On the planner's map (known obstacles).
    #[default]
    Known,
    /// In the world only (unmapped obstacles); the known map is empty.
    Unknown,
}

/// How to convert a BARN world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarnOptions {
    /// Scale `s` for every length (coordinates, radius, reference length,
    /// success radius). Default 1 (the course as published).
    pub scale: f64,
    /// Known or unknown map. Default known.
    pub map: BarnMap,
}

impl Default for BarnOptions {
    fn default() -> Self {
        BarnOptions {
            scale: 1.0,
            map: BarnMap::Known,
        }
    }
}

impl BarnOptions {
    /// Scale [`TAG_SCALE`], known map.
    pub fn tag() -> BarnOptions {
        BarnOptions {
            scale: TAG_SCALE,
            ..BarnOptions::default()
        }
    }
}

/// Why a BARN world could not be converted. The message names the file.
#[derive(Debug, thiserror::Error)]
pub enum BarnError {
    /// The file could not be read.
    #[error("cannot read BARN world {}: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        error: std::io::Error,
    },
    /// The text is not a valid BARN world (or the options are not valid).
    #[error("BARN world {source_name}: {message}")]
    Invalid {
        /// The name the text was loaded under (usually its path).
        source_name: String,
        /// What is wrong.
        message: String,
    },
}

/// The file as written (unknown keys are ignored, so added keys do not
/// break old readers).
#[derive(Debug, Deserialize)]
struct RawBarn {
    world: u32,
    radius: f64,
    cylinders: Vec<[f64; 2]>,
    start: [f64; 3],
    goal: [f64; 2],
    reference_path: Vec<[f64; 2]>,
    reference_length_m: f64,
}

/// One BARN world converted to a scenario, with what a runner needs to
/// score runs in it.
#[derive(Debug, Clone, PartialEq)]
pub struct BarnWorld {
    /// The world's index in BARN (0–299; higher is harder).
    pub index: u32,
    /// The scale it was converted at.
    pub scale: f64,
    /// The translation applied after scaling: `ours = s · barn + offset`.
    pub offset: Vec2,
    /// The scenario (arena, cylinders, Tag robot at the start, goal).
    pub scenario: Scenario,
    /// BARN's reference path, scaled and translated into the scenario.
    pub reference_path: Vec<Vec2>,
    /// The challenge's reference length (start → reference path → goal),
    /// scaled, metres.
    pub reference_length: f64,
    /// Success radius round the goal: 1 m × scale.
    pub success_radius: f64,
}

impl BarnWorld {
    /// Read and convert the BARN world file at `path`.
    pub fn load(path: impl AsRef<Path>, options: &BarnOptions) -> Result<BarnWorld, BarnError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|error| BarnError::Io {
            path: path.to_path_buf(),
            error,
        })?;
        BarnWorld::from_json_str(&text, &path.display().to_string(), options)
    }

    /// Convert a BARN world from its JSON text; `source_name` (usually the
    /// file's path) names it in errors.
    pub fn from_json_str(
        text: &str,
        source_name: &str,
        options: &BarnOptions,
    ) -> Result<BarnWorld, BarnError> {
        let invalid = |message: String| BarnError::Invalid {
            source_name: source_name.to_string(),
            message,
        };
        let s = options.scale;
        if !(s.is_finite() && s > 0.0) {
            return Err(invalid(format!("scale {s} must be a positive number")));
        }
        let raw: RawBarn = serde_json::from_str(text).map_err(|e| invalid(e.to_string()))?;
        if !(raw.radius.is_finite() && raw.radius > 0.0) {
            return Err(invalid(format!(
                "`radius` {} must be a positive number of metres",
                raw.radius
            )));
        }
        let finite = |p: &[f64]| p.iter().all(|v| v.is_finite());
        if let Some(k) = raw.cylinders.iter().position(|c| !finite(c)) {
            return Err(invalid(format!("`cylinders[{k}]` is not a finite point")));
        }
        if let Some(k) = raw.reference_path.iter().position(|c| !finite(c)) {
            return Err(invalid(format!(
                "`reference_path[{k}]` is not a finite point"
            )));
        }
        if !finite(&raw.start) || !finite(&raw.goal) {
            return Err(invalid("`start` or `goal` is not finite".into()));
        }
        if !(raw.reference_length_m.is_finite() && raw.reference_length_m > 0.0) {
            return Err(invalid(format!(
                "`reference_length_m` {} must be a positive number of metres",
                raw.reference_length_m
            )));
        }
        let radius = raw.radius * s;
        let start = Vec2::new(raw.start[0], raw.start[1]) * s;
        let goal = Vec2::new(raw.goal[0], raw.goal[1]) * s;
        let centres: Vec<Vec2> = raw
            .cylinders
            .iter()
            .map(|c| Vec2::new(c[0], c[1]) * s)
            .collect();

        // The arena: everything's bounding box, padded.
        let r = Vec2::new(radius, radius);
        let mut lo = start.min(goal);
        let mut hi = start.max(goal);
        for &c in &centres {
            lo = lo.min(c - r);
            hi = hi.max(c + r);
        }
        let pad = Vec2::new(ARENA_PAD * s, ARENA_PAD * s);
        let offset = pad - lo;
        let size = hi - lo + pad * 2.0;
        let arena = Arena {
            width: size.x,
            height: size.y,
            walls: false,
        };

        let robot = Robot::tag(Pose::new(
            start.x + offset.x,
            start.y + offset.y,
            fuzzynav_geom::normalize_angle(raw.start[2].to_radians()),
        ));
        let goal = goal + offset;
        let mut cylinders = Vec::with_capacity(centres.len());
        for (k, &c) in centres.iter().enumerate() {
            let circle = Circle::new(c + offset, radius)
                .map_err(|e| invalid(format!("`cylinders[{k}]`: {e}")))?;
            let start_gap = circle.center.distance(robot.start.position()) - radius;
            if start_gap < robot.radius {
                return Err(invalid(format!(
                    "at scale {s} the robot (radius {:.3} m) would start overlapping cylinder c{k} ({:.3} m from the start)",
                    robot.radius,
                    start_gap.max(0.0)
                )));
            }
            if circle.center.distance(goal) <= radius {
                return Err(invalid(format!("the goal lies inside cylinder c{k}")));
            }
            cylinders.push(Obstacle {
                id: format!("c{k}"),
                shape: Shape::Circle(circle),
            });
        }
        let (known, unmapped) = match options.map {
            BarnMap::Known => (cylinders, Vec::new()),
            BarnMap::Unknown => (Vec::new(), cylinders),
        };
        let reference_path = raw
            .reference_path
            .iter()
            .map(|p| Vec2::new(p[0], p[1]) * s + offset)
            .collect();
        let map = match options.map {
            BarnMap::Known => "known",
            BarnMap::Unknown => "unknown",
        };
        let scenario = Scenario {
            source: source_name.to_string(),
            name: format!("BARN world {:03} (scale {s}, {map} map)", raw.world),
            description: format!(
                "BARN benchmark world {} ({} cylinders of radius {:.4} m), converted from {source_name}",
                raw.world,
                known.len() + unmapped.len(),
                radius
            ),
            seed: u64::from(raw.world),
            arena,
            known,
            unmapped,
            moving: Vec::new(),
            robot,
            waypoints: vec![goal],
            planner: PlannerSettings::new(PlannerKind::Visibility),
            navigator: crate::NavigatorSettings::default(),
            sim: SimSettings::default(),
        };
        Ok(BarnWorld {
            index: raw.world,
            scale: s,
            offset,
            scenario,
            reference_path,
            reference_length: raw.reference_length_m * s,
            success_radius: SUCCESS_RADIUS * s,
        })
    }

    /// A point of BARN's frame (metres, unscaled) in the scenario's frame.
    pub fn to_scenario(&self, barn: Vec2) -> Vec2 {
        barn * self.scale + self.offset
    }

    /// The arena as a rectangle (for drawing or bounds checks).
    pub fn bounds(&self) -> Rect {
        self.scenario.arena.bounds()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WORLD: &str = r#"{"world": 3, "radius": 0.075,
        "cylinders": [[-0.075, 0.075], [-4.425, 0.075], [-2.0, 6.0], [-1.0, 9.525]],
        "start": [-2, 3, 90], "goal": [-2, 13],
        "reference_path": [[-2, 3], [-1.5, 6], [-2, 13]], "reference_length_m": 10.2,
        "extra": "ignored"}"#;

    fn load(opts: BarnOptions) -> BarnWorld {
        BarnWorld::from_json_str(WORLD, "w.json", &opts).unwrap()
    }

    #[test]
    fn scale_one_keeps_lengths_and_shifts_into_the_arena() {
        let w = load(BarnOptions::default());
        let s = &w.scenario;
        assert_eq!(w.index, 3);
        assert_eq!(s.seed, 3);
        assert!(!s.arena.walls);
        // Cylinders x from -4.5 to 0, start/goal y from 0 to 13, pad 2.
        assert!((s.arena.width - (4.5 + 4.0)).abs() < 1e-12);
        assert!((s.arena.height - (13.0 + 4.0)).abs() < 1e-12);
        assert_eq!(w.offset, Vec2::new(6.5, 2.0));
        let Shape::Circle(c) = &s.known[2].shape else {
            panic!("a circle")
        };
        assert_eq!(c.center, Vec2::new(4.5, 8.0));
        assert_eq!(c.radius, 0.075);
        assert_eq!(s.start().position(), Vec2::new(4.5, 5.0));
        assert_eq!(s.goal(), Vec2::new(4.5, 15.0));
        assert_eq!(w.reference_path[1], Vec2::new(5.0, 8.0));
        assert_eq!(w.to_scenario(Vec2::new(-1.5, 6.0)), w.reference_path[1]);
        assert_eq!(w.reference_length, 10.2);
        assert_eq!(w.success_radius, 1.0);
        // Everything lies inside the arena, with the pad to spare.
        for o in &s.known {
            let b = fuzzynav_geom::ShapeQuery::bounding_box(&o.shape);
            assert!(b.min.x >= 2.0 - 1e-9 && b.min.y >= 2.0 - 1e-9);
            assert!(b.max.x <= s.arena.width - 2.0 + 1e-9);
        }
        assert!(s.arena.height - s.goal().y >= 2.0 - 1e-9);
        let ids: Vec<&str> = s.known.iter().map(|o| o.id.as_str()).collect();
        assert_eq!(ids, ["c0", "c1", "c2", "c3"]);
    }

    #[test]
    fn scale_shrinks_every_length() {
        let w = load(BarnOptions {
            scale: 0.5,
            map: BarnMap::Known,
        });
        let Shape::Circle(c) = &w.scenario.known[0].shape else {
            panic!("a circle")
        };
        assert_eq!(c.radius, 0.0375);
        assert!((w.scenario.arena.width - 8.5 * 0.5).abs() < 1e-12);
        assert!((w.reference_length - 5.1).abs() < 1e-12);
        assert_eq!(w.success_radius, 0.5);
        let d = w.scenario.goal() - w.scenario.start().position();
        assert!((d - Vec2::new(0.0, 5.0)).length() < 1e-12);
        // Headings: BARN's degrees CCW from +x are ours.
        let t = WORLD.replace("[-2, 3, 90]", "[-2, 3, 180]");
        let w = BarnWorld::from_json_str(&t, "w.json", &BarnOptions::default()).unwrap();
        assert!((w.scenario.start().theta.abs() - std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn unknown_map_moves_the_cylinders_off_the_map() {
        let w = load(BarnOptions {
            scale: 1.0,
            map: BarnMap::Unknown,
        });
        assert!(w.scenario.known.is_empty());
        assert_eq!(w.scenario.unmapped.len(), 4);
        assert_eq!(w.scenario.unmapped[3].id, "c3");
    }

    #[test]
    fn bad_input_is_one_message_naming_the_file() {
        let err = |text: &str, opts: BarnOptions| {
            BarnWorld::from_json_str(text, "bad.json", &opts)
                .unwrap_err()
                .to_string()
        };
        let d = BarnOptions::default();
        let e = err("not json", d);
        assert!(
            e.starts_with("BARN world bad.json: expected") && e.contains("line 1 column"),
            "{e}"
        );
        let e = err(r#"{"world": 1, "radius": 0.075}"#, d);
        assert!(e.contains("missing field `cylinders`"), "{e}");
        let e = err(&WORLD.replace("0.075,\n", "-1,\n"), d);
        assert!(e.contains("`radius` -1 must be a positive"), "{e}");
        let e = err(&WORLD.replace("[-2.0, 6.0]", "[-2.0, 3.1]"), d);
        assert!(e.contains("start overlapping cylinder c2"), "{e}");
        let e = err(&WORLD.replace("[-1.0, 9.525]", "[-2.0, 13.0]"), d);
        assert!(e.contains("goal lies inside cylinder c3"), "{e}");
        let e = err(&WORLD[..60], d);
        assert!(e.starts_with("BARN world bad.json: "), "{e}");
        let e = err(
            WORLD,
            BarnOptions {
                scale: f64::NAN,
                map: BarnMap::Known,
            },
        );
        assert!(e.contains("scale NaN must be a positive number"), "{e}");
        let e = BarnWorld::load("/nonexistent/w.json", &d).unwrap_err();
        assert!(e
            .to_string()
            .starts_with("cannot read BARN world /nonexistent/w.json"));
    }
}

#[cfg(test)]
mod robot_tests {
    use crate::{Robot, Scenario};
    use fuzzynav_geom::Pose;

    #[test]
    fn the_tag_robot_is_the_default_robot_of_a_file() {
        let s = Scenario::from_toml_str(
            "goal = [4.0, 3.0]\n[arena]\nwidth = 5.0\nheight = 4.0\n[robot]\nstart = { x = 1.0, y = 1.0, heading = 90 }\n",
            "t.toml",
        )
        .unwrap();
        assert_eq!(Robot::tag(s.robot.start), s.robot);
        assert_eq!(Robot::tag(Pose::new(0.0, 0.0, 0.0)).pods.len(), 3);
    }
}
