//! The websocket API between the page and the server: every message, and
//! the checks a message must pass before the server acts on it.
//!
//! Messages are JSON objects tagged by `"type"`. Incoming messages are
//! parsed with `deny_unknown_fields` (a misspelt field is an error, not a
//! silent default), then [`ClientMsg::validate`] checks what serde cannot:
//! finite numbers, sane counts and sizes. A message that fails either step
//! gets an [`ServerMsg::Error`] reply and changes nothing.

use fuzzynav_world::number::num;
use serde::{Deserialize, Serialize};

/// Largest text message the server accepts, in bytes. Larger messages get
/// an error reply (up to [`WS_FRAME_LIMIT`], after which the websocket
/// layer closes the connection).
pub const MAX_MESSAGE_BYTES: usize = 256 * 1024;
/// Hard limit handed to the websocket layer.
pub const WS_FRAME_LIMIT: usize = 1024 * 1024;
/// Most obstacles a scene may hold.
pub const MAX_OBSTACLES: usize = 500;
/// Most vertices one polygon may have.
pub const MAX_VERTICES: usize = 256;
/// Largest coordinate magnitude accepted, metres (a 2 km square).
pub const MAX_COORD: f64 = 1000.0;
/// Simulation speed-up range: real time is 1.
pub const SPEED_RANGE: (f64, f64) = (0.1, 100.0);

/// A point `[x, y]` in metres, world frame (x east, y north).
pub type Point = [f64; 2];

/// The part of a scenario the page edits. Everything else (robot, sensor
/// pods, simulator settings, moving obstacles) stays as the loaded scenario
/// file says.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Scenario name (shown in the title, used for the file name).
    pub name: String,
    /// Arena corners, metres: lower-left and upper-right.
    pub arena: Arena,
    /// Static obstacles, each known to the planner (`mapped`) or not.
    pub obstacles: Vec<Obstacle>,
    /// Start pose.
    pub start: PoseMsg,
    /// Goal position.
    pub goal: Point,
    /// Planner name (`warren`, `visibility`, ...).
    pub planner: String,
    /// Moving obstacles at t = 0, for display only: they come from the
    /// scenario file, and what a page sends back here is ignored.
    #[serde(default)]
    pub moving: Vec<ShapeMsg>,
}

/// An axis-aligned arena.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arena {
    /// Lower-left corner.
    pub min: Point,
    /// Upper-right corner.
    pub max: Point,
}

/// One static obstacle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Identifier in the scenario file; empty for a new drawing (the
    /// server then names it).
    #[serde(default)]
    pub id: String,
    /// On the planner's map (true) or only in the real world (false).
    pub mapped: bool,
    /// Its outline.
    pub shape: ShapeMsg,
}

/// An obstacle outline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeMsg {
    /// A simple polygon, vertices in order (either winding).
    Polygon {
        /// The vertices.
        points: Vec<Point>,
    },
    /// A circle (a cylinder on the floor).
    Circle {
        /// Centre.
        center: Point,
        /// Radius, metres.
        radius: f64,
    },
}

/// A pose: position in metres, heading in radians CCW from +x.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseMsg {
    /// East, metres.
    pub x: f64,
    /// North, metres.
    pub y: f64,
    /// Heading, radians.
    pub theta: f64,
}

/// Messages from the page.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ClientMsg {
    /// Plan a path on the scene's mapped obstacles.
    Plan {
        /// The scene as edited.
        scene: Scene,
    },
    /// Plan, then drive the robot along the path.
    Run {
        /// The scene as edited.
        scene: Scene,
        /// Simulation speed-up (1 = real time); ignored for a real robot.
        speed: f64,
        /// `thesis` or `fuzzynav`; absent: the scene's own (default
        /// fuzzynav).
        #[serde(default)]
        profile: Option<String>,
    },
    /// Stop the robot.
    Stop {},
    /// Turn the scene into scenario TOML (for "Save").
    ExportToml {
        /// The scene as edited.
        scene: Scene,
    },
    /// Read scenario TOML (for "Load"); errors come back with line/column.
    ImportToml {
        /// File name, for error messages.
        name: String,
        /// The file's text.
        text: String,
    },
    /// Ask for a fuzzy controller's membership functions and surface.
    Fuzzy {
        /// Controller name as listed in the snapshot (`tracing`, ...).
        controller: String,
        /// Surface resolution per axis (2..=81).
        resolution: usize,
        /// Inputs on the surfaces' x and y axes (default: the first two).
        #[serde(default)]
        axes: Option<[usize; 2]>,
    },
}

impl ClientMsg {
    /// Parse and check one text message from the page.
    pub fn parse(text: &str) -> Result<ClientMsg, String> {
        if text.len() > MAX_MESSAGE_BYTES {
            return Err(format!(
                "message of {} bytes is over the {} byte limit",
                text.len(),
                MAX_MESSAGE_BYTES
            ));
        }
        let msg: ClientMsg = serde_json::from_str(text).map_err(|e| format!("bad message: {e}"))?;
        msg.validate()?;
        Ok(msg)
    }

    /// The message's `type`, for error replies.
    pub fn kind(&self) -> &'static str {
        match self {
            ClientMsg::Plan { .. } => "plan",
            ClientMsg::Run { .. } => "run",
            ClientMsg::Stop {} => "stop",
            ClientMsg::ExportToml { .. } => "export_toml",
            ClientMsg::ImportToml { .. } => "import_toml",
            ClientMsg::Fuzzy { .. } => "fuzzy",
        }
    }

    /// Checks serde cannot make: finite numbers, counts, ranges.
    pub fn validate(&self) -> Result<(), String> {
        match self {
            ClientMsg::Plan { scene } | ClientMsg::ExportToml { scene } => scene.validate(),
            ClientMsg::Run {
                scene,
                speed,
                profile,
            } => {
                scene.validate()?;
                if let Some(p) = profile {
                    if fuzzynav_nav::Profile::from_name(p).is_none() {
                        return Err(format!(
                            "unknown profile `{}` (use thesis or fuzzynav)",
                            p.chars().take(32).collect::<String>()
                        ));
                    }
                }
                if !(SPEED_RANGE.0..=SPEED_RANGE.1).contains(speed) {
                    return Err(format!(
                        "speed {} is outside {}..={}",
                        num(*speed),
                        SPEED_RANGE.0,
                        SPEED_RANGE.1
                    ));
                }
                Ok(())
            }
            ClientMsg::Stop {} => Ok(()),
            ClientMsg::ImportToml { name, .. } => {
                if name.len() > 256 {
                    return Err("file name is longer than 256 bytes".into());
                }
                Ok(())
            }
            ClientMsg::Fuzzy {
                controller,
                resolution,
                axes,
            } => {
                if axes.is_some_and(|[x, y]| x == y || x > 64 || y > 64) {
                    return Err("surface axes must be two different inputs".into());
                }
                if controller.is_empty() || controller.len() > 64 {
                    return Err("controller name must be 1..=64 bytes".into());
                }
                if !(2..=81).contains(resolution) {
                    return Err(format!("resolution {resolution} is outside 2..=81"));
                }
                Ok(())
            }
        }
    }
}

fn check_point(what: &str, p: Point) -> Result<(), String> {
    if p.iter().all(|v| v.is_finite() && v.abs() <= MAX_COORD) {
        Ok(())
    } else {
        Err(format!(
            "{what} ({}, {}) is not a finite point within ±{MAX_COORD} m",
            num(p[0]),
            num(p[1])
        ))
    }
}

impl Scene {
    /// Check numbers and counts (geometry itself, e.g. self-intersecting
    /// polygons, is the world crate's job when the scene is converted).
    pub fn validate(&self) -> Result<(), String> {
        if self.name.len() > 128 {
            return Err("scene name is longer than 128 bytes".into());
        }
        if self.planner.is_empty() || self.planner.len() > 32 {
            return Err("planner name must be 1..=32 bytes".into());
        }
        check_point("arena min", self.arena.min)?;
        check_point("arena max", self.arena.max)?;
        if !(self.arena.min[0] < self.arena.max[0] && self.arena.min[1] < self.arena.max[1]) {
            return Err("arena min must be below and left of arena max".into());
        }
        check_point("start", [self.start.x, self.start.y])?;
        if !self.start.theta.is_finite() {
            return Err("start heading is not a finite number".into());
        }
        check_point("goal", self.goal)?;
        if self.obstacles.len() > MAX_OBSTACLES || self.moving.len() > MAX_OBSTACLES {
            return Err(format!(
                "{} obstacles is over the limit of {MAX_OBSTACLES}",
                self.obstacles.len()
            ));
        }
        for (i, o) in self.obstacles.iter().enumerate() {
            let what = format!("obstacle {}", i + 1);
            match &o.shape {
                ShapeMsg::Polygon { points } => {
                    if points.len() < 3 || points.len() > MAX_VERTICES {
                        return Err(format!(
                            "{what}: a polygon needs 3..={MAX_VERTICES} vertices, not {}",
                            points.len()
                        ));
                    }
                    for p in points {
                        check_point(&what, *p)?;
                    }
                }
                ShapeMsg::Circle { center, radius } => {
                    check_point(&what, *center)?;
                    if !(radius.is_finite() && *radius > 0.0 && *radius <= MAX_COORD) {
                        return Err(format!(
                            "{what}: radius {} must be positive and at most {MAX_COORD} m",
                            num(*radius)
                        ));
                    }
                }
            }
        }
        Ok(())
    }
}

/// One sensor pod's mounting, sent once per run so the page can draw cones.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PodMsg {
    /// Forward offset from the robot centre, metres.
    pub x: f64,
    /// Leftward offset, metres.
    pub y: f64,
    /// Looking direction relative to the heading, radians.
    pub direction: f64,
    /// Full beam width, radians.
    pub beam_width: f64,
    /// Maximum range, metres.
    pub max_range: f64,
}

/// One control cycle of a run, as streamed to every page.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Frame {
    /// Cycle number from 0.
    pub cycle: u64,
    /// Time since the start of the run, seconds.
    pub t: f64,
    /// The robot's own pose estimate (dead reckoning): the thesis's trail.
    pub pose: PoseMsg,
    /// Ground-truth pose (simulator only).
    pub true_pose: Option<PoseMsg>,
    /// One 8-bit sonar reading per pod, in pod order (255 = very close):
    /// the pilot's input for the pod's side.
    pub sonar: Vec<u8>,
    /// Some infrared detector sees something.
    pub infrared: bool,
    /// Some tactile switch is pressed.
    pub touching: bool,
    /// Weight K (0 = tracing, 1 = avoiding).
    pub k: f64,
    /// Steering S (thesis units, about ±85).
    pub s: f64,
    /// Speed V (thesis units, about 0..30).
    pub v: f64,
    /// Pilot input A, degrees.
    pub a: f64,
    /// Pilot input D, centimetres.
    pub d: f64,
    /// `tracing`, `avoiding` or (last frame) `arrived`.
    pub mode: String,
    /// Index of the path segment being traced.
    pub segment: usize,
    /// Collisions so far (simulator ground truth).
    pub collisions: u32,
    /// Moving obstacles where they are now (simulator ground truth).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub moving: Vec<ShapeMsg>,
    /// The map matcher's position uncertainty round `pose`, when map
    /// matching is on (drawn as an ellipse).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ellipse: Option<EllipseMsg>,
}

/// The map matcher's position ellipse: one standard deviation along its
/// principal axes, and where the estimate came from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EllipseMsg {
    /// Standard deviation along the major axis, metres.
    pub major: f64,
    /// Standard deviation along the minor axis, metres.
    pub minor: f64,
    /// Angle of the major axis, radians (CCW from +x).
    pub angle: f64,
    /// `map`, `partial` or `odometry` (`fuzzynav_nav::localise::PoseSource`).
    pub source: &'static str,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// `reached`, `collided`, `stuck`, `timeout` (the mission's verdicts),
    /// `stopped` or `failed`.
    pub outcome: String,
    /// Human-readable detail.
    pub detail: String,
    /// Simulated (or real) time, seconds.
    pub time: f64,
    /// Distance driven, metres.
    pub distance: f64,
    /// Collisions (simulator ground truth).
    pub collisions: u32,
    /// Final distance to the goal, metres (ground truth when known).
    pub goal_error: f64,
}

/// A planned path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanMsg {
    /// Planner that made it.
    pub planner: String,
    /// Way-points from start to goal.
    pub points: Vec<Point>,
    /// Path length, metres.
    pub length: f64,
    /// Grown (and merged) obstacles the planner saw, as polygons.
    pub grown: Vec<Vec<Point>>,
    /// Where the robot's centre may be (the arena shrunk by the grown
    /// walls): lower-left and upper-right corners.
    pub free_bounds: [Point; 2],
    /// Planning time, milliseconds.
    pub millis: f64,
}

/// A membership function sampled for plotting.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TermMsg {
    /// Term name (NB, ZZ, PS, ...).
    pub name: String,
    /// `[x, membership]` samples.
    pub points: Vec<Point>,
}

/// A fuzzy variable with its terms.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariableMsg {
    /// Variable name.
    pub name: String,
    /// Range `[min, max]`.
    pub range: Point,
    /// Its terms.
    pub terms: Vec<TermMsg>,
}

/// A control surface: one output over two inputs (others held mid-range).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SurfaceMsg {
    /// Input on the horizontal axis.
    pub x: String,
    /// Input on the vertical axis.
    pub y: String,
    /// Output plotted.
    pub z: String,
    /// Sample positions along x.
    pub xs: Vec<f64>,
    /// Sample positions along y.
    pub ys: Vec<f64>,
    /// `values[j][i]` = output at `(xs[i], ys[j])`.
    pub values: Vec<Vec<f64>>,
    /// Output range, for the colour scale.
    pub z_range: Point,
}

/// State of the robot as a page joining late needs it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunState {
    /// A run is in progress.
    pub running: bool,
    /// Pod mountings of the current or last run.
    pub pods: Vec<PodMsg>,
    /// Robot track width, metres (for the width-segment trail).
    pub track_width: f64,
    /// Frames of the current or last run so far.
    pub frames: Vec<Frame>,
    /// Summary of the last finished run.
    pub summary: Option<RunSummary>,
}

/// Messages to the page.
// Each message is built, serialised once and dropped: its size is no cost.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ServerMsg {
    /// Sent on connect: everything a page needs to show the shared state.
    Snapshot {
        /// Current scene.
        scene: Scene,
        /// Planners the server knows.
        planners: Vec<String>,
        /// Fuzzy controllers the viewer can show.
        controllers: Vec<String>,
        /// Last plan, if any.
        plan: Option<PlanMsg>,
        /// The robot.
        run: RunState,
        /// `simulator` or the robot's address.
        robot: String,
    },
    /// The shared scene changed (another tab planned, ran or loaded).
    Scene {
        /// The new scene.
        scene: Scene,
    },
    /// A new path (sent to every page).
    Plan {
        /// The path.
        plan: PlanMsg,
    },
    /// A run began (sent to every page).
    RunStarted {
        /// Pod mountings.
        pods: Vec<PodMsg>,
        /// Track width, metres.
        track_width: f64,
        /// Speed-up.
        speed: f64,
    },
    /// One control cycle (sent to every page).
    Telemetry {
        /// The cycle.
        frame: Frame,
    },
    /// The run ended (sent to every page).
    RunFinished {
        /// How.
        summary: RunSummary,
    },
    /// Scenario TOML, reply to `export_toml`.
    Toml {
        /// Suggested file name.
        name: String,
        /// File text.
        text: String,
    },
    /// Reply to `fuzzy`.
    Fuzzy {
        /// Controller name.
        controller: String,
        /// Inputs.
        inputs: Vec<VariableMsg>,
        /// Outputs.
        outputs: Vec<VariableMsg>,
        /// One surface per output over the two chosen inputs.
        surfaces: Vec<SurfaceMsg>,
        /// The inputs on the surfaces' axes.
        axes: [usize; 2],
    },
    /// A request failed; nothing changed.
    Error {
        /// The request's `type` when known.
        request: Option<String>,
        /// What went wrong, and where.
        message: String,
    },
}

/// Most frames one `frames` message carries: a long run's trail reaches a
/// page in pieces of this many (about 50 KB each), each put together only
/// when the page has taken the one before, so a page that does not read
/// holds one piece on the server, not the whole trail.
pub const FRAMES_PER_MESSAGE: usize = 256;

/// The `frames` message: consecutive frames of the current run, oldest
/// first, sent after a snapshot (whose `run.frames` is then empty).
pub fn frames_json(frames: &[Frame]) -> String {
    #[derive(Serialize)]
    struct FramesMsg<'a> {
        r#type: &'static str,
        frames: &'a [Frame],
    }
    serde_json::to_string(&FramesMsg {
        r#type: "frames",
        frames,
    })
    .unwrap_or_else(|e| format!(r#"{{"type":"error","request":null,"message":"internal: {e}"}}"#))
}

impl ServerMsg {
    /// The message as JSON text. Serialising these types cannot fail
    /// except on non-finite floats, which serde_json writes as `null`.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| {
            format!(r#"{{"type":"error","request":null,"message":"internal: {e}"}}"#)
        })
    }

    /// An error reply.
    pub fn error(request: Option<&str>, message: impl Into<String>) -> ServerMsg {
        ServerMsg::Error {
            request: request.map(str::to_owned),
            message: message.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene_json() -> String {
        r#"{"name":"t","arena":{"min":[0,0],"max":[10,8]},
            "obstacles":[{"mapped":true,"shape":{"kind":"polygon","points":[[1,1],[2,1],[2,2]]}},
                         {"mapped":false,"shape":{"kind":"circle","center":[5,5],"radius":0.3}}],
            "start":{"x":1,"y":4,"theta":0},"goal":[9,4],"planner":"warren"}"#
            .to_string()
    }

    #[test]
    fn a_well_formed_plan_request_parses() {
        let msg =
            ClientMsg::parse(&format!(r#"{{"type":"plan","scene":{}}}"#, scene_json())).unwrap();
        let ClientMsg::Plan { scene } = msg else {
            panic!("wrong variant")
        };
        assert_eq!(scene.obstacles.len(), 2);
        assert!(!scene.obstacles[1].mapped);
        assert_eq!(scene.goal, [9.0, 4.0]);
    }

    #[test]
    fn unknown_fields_are_rejected_at_every_level() {
        let top = format!(r#"{{"type":"plan","scene":{},"extra":1}}"#, scene_json());
        assert!(ClientMsg::parse(&top)
            .unwrap_err()
            .contains("unknown field"));
        let nested = format!(
            r#"{{"type":"plan","scene":{}}}"#,
            scene_json().replace(r#""radius":0.3"#, r#""radius":0.3,"colour":"red""#)
        );
        assert!(ClientMsg::parse(&nested)
            .unwrap_err()
            .contains("unknown field"));
        assert!(ClientMsg::parse(r#"{"type":"stop","now":true}"#).is_err());
    }

    #[test]
    fn unknown_types_and_garbage_are_rejected() {
        assert!(ClientMsg::parse(r#"{"type":"format_disk"}"#).is_err());
        assert!(ClientMsg::parse("not json").is_err());
        assert!(ClientMsg::parse("[]").is_err());
        assert!(ClientMsg::parse(r#"{"scene":{}}"#).is_err());
        assert_eq!(
            ClientMsg::parse(r#"{"type":"stop"}"#),
            Ok(ClientMsg::Stop {})
        );
    }

    #[test]
    fn oversized_messages_are_rejected_before_parsing() {
        let big = format!(
            r#"{{"type":"import_toml","name":"x","text":"{}"}}"#,
            "a".repeat(MAX_MESSAGE_BYTES)
        );
        assert!(ClientMsg::parse(&big).unwrap_err().contains("limit"));
    }

    #[test]
    fn numbers_out_of_range_are_rejected() {
        let run = |speed: &str, scene: String| {
            ClientMsg::parse(&format!(
                r#"{{"type":"run","scene":{scene},"speed":{speed}}}"#
            ))
        };
        assert!(run("1", scene_json()).is_ok());
        assert!(run("0", scene_json()).unwrap_err().contains("speed"));
        assert!(run("1e9", scene_json()).is_err());
        assert!(run(
            "1",
            scene_json().replace(r#""radius":0.3"#, r#""radius":-1"#)
        )
        .unwrap_err()
        .contains("radius"));
        // Absurd numbers come back as typed, not as 301 digits.
        let e = run("1", scene_json().replace("[9,4]", "[1e300,4]")).unwrap_err();
        assert!(e.contains("goal (1e300, 4)"), "{e}");
        let e = run("1e300", scene_json()).unwrap_err();
        assert!(e.contains("speed 1e300 is outside"), "{e}");
        let e = run(
            "1",
            scene_json().replace(r#""radius":0.3"#, r#""radius":1e300"#),
        )
        .unwrap_err();
        assert!(e.contains("radius 1e300 must be positive"), "{e}");
        assert!(run(
            "1",
            scene_json().replace(r#""max":[10,8]"#, r#""max":[-1,8]"#)
        )
        .unwrap_err()
        .contains("arena"));
        let two_vertices = scene_json().replace("[[1,1],[2,1],[2,2]]", "[[1,1],[2,1]]");
        assert!(run("1", two_vertices).unwrap_err().contains("vertices"));
    }

    #[test]
    fn too_many_obstacles_are_rejected() {
        let one = r#"{"mapped":true,"shape":{"kind":"circle","center":[5,5],"radius":0.3}}"#;
        let many = vec![one; MAX_OBSTACLES + 1].join(",");
        let scene = format!(
            r#"{{"name":"t","arena":{{"min":[0,0],"max":[10,8]}},"obstacles":[{many}],
                "start":{{"x":1,"y":4,"theta":0}},"goal":[9,4],"planner":"warren"}}"#
        );
        let err = ClientMsg::parse(&format!(r#"{{"type":"plan","scene":{scene}}}"#)).unwrap_err();
        assert!(err.contains("obstacles"), "{err}");
    }

    #[test]
    fn fuzzy_requests_check_resolution() {
        assert!(
            ClientMsg::parse(r#"{"type":"fuzzy","controller":"tracing","resolution":41}"#).is_ok()
        );
        assert!(
            ClientMsg::parse(r#"{"type":"fuzzy","controller":"tracing","resolution":100000}"#)
                .is_err()
        );
    }

    #[test]
    fn server_messages_are_tagged_json() {
        let text = ServerMsg::error(Some("plan"), "no path").to_json();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["type"], "error");
        assert_eq!(v["request"], "plan");
        assert_eq!(v["message"], "no path");
    }
}
