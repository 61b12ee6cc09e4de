//! A run as an MCAP file that opens in Foxglove: the true and the
//! estimated pose, the trail, the planned path, the scene (moving
//! obstacles where they are at each moment), the sonar beams and the
//! pilot's K, S, V — JSON messages described by JSON Schemas
//! ([`schema`]), stamped with simulated time in nanoseconds.
//!
//! Frames: `world` (x east, y north, metres; DESIGN.md) and `base_link`,
//! the robot's true pose, published on `/tf` so Foxglove's 3-D panel can
//! follow the robot.

pub mod schema;

use std::collections::BTreeMap;
use std::io::Cursor;

use anyhow::Context;
use fuzzynav_geom::{Pose, Shape, Vec2};
use serde_json::{json, Value};

use crate::Mission;

/// The fixed frame everything is drawn in.
pub const WORLD_FRAME: &str = "world";
/// The robot's frame (its true pose), child of [`WORLD_FRAME`] on `/tf`.
pub const ROBOT_FRAME: &str = "base_link";

/// Every topic written, with its schema name; a topic of
/// [`PER_CYCLE_TOPICS`] has one message per recorded cycle.
pub const TOPICS: [(&str, &str); 10] = [
    ("/tf", schema::FRAME_TRANSFORM),
    ("/robot/pose", schema::POSE_IN_FRAME),
    ("/robot/estimate", schema::POSE_IN_FRAME),
    ("/robot/trail", schema::POSES_IN_FRAME),
    ("/plan/path", schema::POSES_IN_FRAME),
    ("/scene", schema::SCENE_UPDATE),
    ("/scene/moving", schema::SCENE_UPDATE),
    ("/sonar", schema::SONAR),
    ("/sonar/cones", schema::SCENE_UPDATE),
    ("/pilot", schema::PILOT),
];

/// The map matcher's covariance, one message per cycle; written only
/// when the run matched its map (`run --map-matching`), since
/// foxglove.PoseInFrame has no covariance.
pub const ESTIMATE_SPREAD_TOPIC: &str = "/robot/estimate_spread";

/// The topics with one message per recorded cycle (`/scene/moving` too,
/// when the scenario has moving obstacles).
pub const PER_CYCLE_TOPICS: [&str; 6] = [
    "/tf",
    "/robot/pose",
    "/robot/estimate",
    "/sonar",
    "/sonar/cones",
    "/pilot",
];

/// How much of the trail is written.
#[derive(Debug, Clone)]
pub struct McapOptions {
    /// Control cycles between trail messages (5 = one per simulated
    /// second); farther apart when that would make more than
    /// `max_trail_messages`. The last cycle always has one.
    pub trail_every: usize,
    /// Most `/robot/trail` messages.
    pub max_trail_messages: usize,
    /// Most poses in one trail message (earlier poses are thinned evenly;
    /// the newest is always there).
    pub max_trail_poses: usize,
}

impl Default for McapOptions {
    fn default() -> Self {
        McapOptions {
            trail_every: 5,
            max_trail_messages: 300,
            max_trail_poses: 500,
        }
    }
}

/// The cycles (indices into the rows) that get a `/robot/trail` message.
pub fn trail_indices(rows: usize, options: &McapOptions) -> Vec<usize> {
    crate::replay::frame_indices(rows, options.trail_every, options.max_trail_messages)
}

/// The MCAP bytes of `mission`'s recorded run (after `run_to_end`).
pub fn run_mcap(mission: &Mission, options: &McapOptions) -> anyhow::Result<Vec<u8>> {
    let rows = mission.rows();
    anyhow::ensure!(!rows.is_empty(), "the run has no recorded cycle to write");
    let write_options = ::mcap::WriteOptions::new().compression(None);
    let mut w = Log {
        writer: write_options
            .create(Cursor::new(Vec::new()))
            .context("cannot start the MCAP file")?,
        channels: BTreeMap::new(),
    };
    for (topic, name) in TOPICS {
        w.add(topic, name)?;
    }
    let matched = rows.iter().any(|r| r.report.localisation.is_some());
    if matched {
        w.add(ESTIMATE_SPREAD_TOPIC, schema::ESTIMATE_SPREAD)?;
    }
    let summary = mission.summary();
    let meta = BTreeMap::from([
        ("scenario".to_string(), summary.scenario.clone()),
        ("seed".to_string(), summary.seed.to_string()),
        ("profile".to_string(), mission.profile().to_string()),
        ("planner".to_string(), summary.planner.clone()),
        ("outcome".to_string(), summary.outcome.describe()),
        ("reached".to_string(), summary.reached.to_string()),
    ]);
    w.writer
        .write_metadata(&::mcap::records::Metadata {
            name: "fuzzynav.run".into(),
            metadata: meta,
        })
        .context("cannot write the run's metadata")?;

    let scenario = mission.scenario();
    w.put("/scene", 0, &static_scene(mission))?;
    w.put(
        "/plan/path",
        0,
        &poses_in_frame(0, &path_poses(mission.planned_path())),
    )?;
    // Each new path when the robot re-planned, in time order with the rest.
    let mut replans = mission
        .replan_events()
        .iter()
        .filter_map(|e| Some((nanos(e.time_s), e.result.as_ref().ok()?)))
        .peekable();
    let trail_at = trail_indices(rows.len(), options);
    let mut next_trail = trail_at.iter().peekable();
    for (i, row) in rows.iter().enumerate() {
        let t_s = row.report.time.as_secs_f64();
        let t = nanos(t_s);
        while let Some((at, path)) = replans.next_if(|(at, _)| *at <= t) {
            w.put("/plan/path", at, &poses_in_frame(at, &path_poses(path)))?;
        }
        let truth = &row.truth;
        w.put(
            "/tf",
            t,
            &json!({
                "timestamp": stamp(t),
                "parent_frame_id": WORLD_FRAME,
                "child_frame_id": ROBOT_FRAME,
                "translation": { "x": truth.x, "y": truth.y, "z": 0.0 },
                "rotation": yaw(truth.theta)
            }),
        )?;
        w.put("/robot/pose", t, &pose_in_frame(t, truth))?;
        // The robot's estimate: what it navigates by (the dead reckoning,
        // or with map matching the corrected pose, whose spread follows).
        w.put("/robot/estimate", t, &pose_in_frame(t, &row.report.pose))?;
        if let Some(e) = row.report.localisation.as_ref().filter(|_| matched) {
            let c = &e.covariance;
            let spread = json!({
                "timestamp": stamp(t), "frame_id": WORLD_FRAME,
                "xx": c.xx, "xy": c.xy, "yy": c.yy, "tt": c.tt, "xt": c.xt, "yt": c.yt,
                "source": e.source.as_str(), "informed": e.informed,
                "mean": pose(&e.mean), "odometry": pose(&e.odometry)
            });
            w.put(ESTIMATE_SPREAD_TOPIC, t, &spread)?;
        }
        if next_trail.peek() == Some(&&i) {
            next_trail.next();
            let trail = thinned(&rows[..=i], options.max_trail_poses);
            w.put("/robot/trail", t, &poses_in_frame(t, &trail))?;
        }
        if !scenario.moving.is_empty() {
            w.put("/scene/moving", t, &moving_scene(mission, t, t_s))?;
        }
        let beams = crate::beams::beams(&scenario.robot.pods, &row.report.sonar);
        w.put("/sonar", t, &sonar(t, &beams)?)?;
        w.put("/sonar/cones", t, &cones(t, truth, &beams))?;
        w.put("/pilot", t, &pilot(t, row))?;
    }
    for (at, path) in replans {
        w.put("/plan/path", at, &poses_in_frame(at, &path_poses(path)))?;
    }
    w.writer.finish().context("cannot finish the MCAP file")?;
    Ok(w.writer.into_inner().into_inner())
}

/// The writer and its channels (id and the next sequence number by
/// topic).
struct Log {
    writer: ::mcap::Writer<Cursor<Vec<u8>>>,
    channels: BTreeMap<&'static str, (u16, u32)>,
}

impl Log {
    fn add(&mut self, topic: &'static str, name: &str) -> anyhow::Result<()> {
        let text = schema::schema(name).with_context(|| format!("no schema {name}"))?;
        let id = self
            .writer
            .add_schema(name, "jsonschema", text.as_bytes())
            .with_context(|| format!("cannot add the schema {name}"))?;
        let channel = self
            .writer
            .add_channel(id, topic, "json", &BTreeMap::new())
            .with_context(|| format!("cannot add the channel {topic}"))?;
        self.channels.insert(topic, (channel, 0));
        Ok(())
    }

    fn put(&mut self, topic: &str, t: u64, message: &Value) -> anyhow::Result<()> {
        let (channel_id, sequence) = self
            .channels
            .get_mut(topic)
            .with_context(|| format!("no channel {topic}"))?;
        let header = ::mcap::records::MessageHeader {
            channel_id: *channel_id,
            sequence: *sequence,
            log_time: t,
            publish_time: t,
        };
        *sequence += 1;
        self.writer
            .write_to_known_channel(&header, message.to_string().as_bytes())
            .with_context(|| format!("cannot write a message on {topic}"))
    }
}

/// Simulated seconds as nanoseconds (negative and non-finite times as 0).
fn nanos(t_s: f64) -> u64 {
    if t_s.is_finite() && t_s > 0.0 {
        (t_s * 1e9).round() as u64
    } else {
        0
    }
}

fn stamp(t: u64) -> Value {
    json!({ "sec": t / 1_000_000_000, "nsec": t % 1_000_000_000 })
}

fn yaw(theta: f64) -> Value {
    let h = theta / 2.0;
    json!({ "x": 0.0, "y": 0.0, "z": h.sin(), "w": h.cos() })
}

fn pose(p: &Pose) -> Value {
    json!({ "position": { "x": p.x, "y": p.y, "z": 0.0 }, "orientation": yaw(p.theta) })
}

fn pose_in_frame(t: u64, p: &Pose) -> Value {
    json!({ "timestamp": stamp(t), "frame_id": WORLD_FRAME, "pose": pose(p) })
}

fn poses_in_frame(t: u64, poses: &[Pose]) -> Value {
    let poses: Vec<Value> = poses.iter().map(pose).collect();
    json!({ "timestamp": stamp(t), "frame_id": WORLD_FRAME, "poses": poses })
}

/// The way-points of a path, each facing along the segment it starts (the
/// last along the segment it ends).
fn path_poses(path: &[Vec2]) -> Vec<Pose> {
    path.iter()
        .enumerate()
        .map(|(i, &p)| {
            let (a, b) = match (path.get(i.wrapping_sub(1)), path.get(i + 1)) {
                (_, Some(&next)) => (p, next),
                (Some(&prev), None) => (prev, p),
                (None, None) => (p, p),
            };
            Pose::at(p, (b.y - a.y).atan2(b.x - a.x))
        })
        .collect()
}

/// The true poses of `rows`, at most `max` of them, evenly spaced: the
/// first and the newest always among them.
fn thinned(rows: &[crate::TrajectoryRow], max: usize) -> Vec<Pose> {
    let n = rows.len();
    let k = n.min(max.max(1));
    if k <= 1 {
        return rows.last().map(|r| r.truth).into_iter().collect();
    }
    (0..k).map(|j| rows[j * (n - 1) / (k - 1)].truth).collect()
}

fn rgba(hex: u32, a: f64) -> Value {
    let c = |shift: u32| f64::from((hex >> shift) & 0xff) / 255.0;
    json!({ "r": c(16), "g": c(8), "b": c(0), "a": a })
}

/// A closed outline, `points` in `frame` coordinates.
fn line_loop(points: &[Vec2], color: Value) -> Value {
    let points: Vec<Value> = points
        .iter()
        .map(|p| json!({ "x": p.x, "y": p.y, "z": 0.0 }))
        .collect();
    json!({
        "type": 1,
        "pose": pose(&Pose::at(Vec2::ZERO, 0.0)),
        "thickness": 2.0,
        "scale_invariant": true,
        "points": points,
        "color": color,
        "colors": [],
        "indices": []
    })
}

fn outline(shape: &Shape) -> Vec<Vec2> {
    shape.to_polygon(0.005).vertices().to_vec()
}

/// One entity of line loops; `kind` goes in its metadata.
fn entity(t: u64, frame: &str, id: &str, kind: &str, lines: Vec<Value>) -> Value {
    json!({
        "timestamp": stamp(t),
        "frame_id": frame,
        "id": id,
        "lifetime": { "sec": 0, "nsec": 0 },
        "frame_locked": frame != WORLD_FRAME,
        "metadata": [{ "key": "kind", "value": kind }],
        "lines": lines,
        "arrows": [], "cubes": [], "spheres": [], "cylinders": [],
        "triangles": [], "texts": [], "models": []
    })
}

fn scene_update(entities: Vec<Value>) -> Value {
    json!({ "deletions": [], "entities": entities })
}

/// Colours (as the figures draw them): walls and known obstacles dark
/// grey, unmapped red, moving orange, the robot green, cones blue.
const KNOWN: u32 = 0x505050;
const UNMAPPED: u32 = 0xc0392b;
const MOVING: u32 = 0xd35400;
const ROBOT: u32 = 0x1e8449;
const CONE: u32 = 0x2e86de;
const GOAL: u32 = 0x2471a3;

/// What does not move, at t = 0: the arena, known and unmapped
/// obstacles, the goal, and the robot's footprint in its own frame.
fn static_scene(mission: &Mission) -> Value {
    let s = mission.scenario();
    let a = &s.arena;
    let corners = [
        Vec2::ZERO,
        Vec2::new(a.width, 0.0),
        Vec2::new(a.width, a.height),
        Vec2::new(0.0, a.height),
    ];
    let arena_kind = if a.walls { "walls" } else { "arena" };
    let mut entities = vec![entity(
        0,
        WORLD_FRAME,
        "arena",
        arena_kind,
        vec![line_loop(
            &corners,
            rgba(KNOWN, if a.walls { 1.0 } else { 0.4 }),
        )],
    )];
    for (list, kind, color) in [
        (&s.known, "known", KNOWN),
        (&s.unmapped, "unmapped", UNMAPPED),
    ] {
        for o in list {
            entities.push(entity(
                0,
                WORLD_FRAME,
                &format!("{kind}/{}", o.id),
                kind,
                vec![line_loop(&outline(&o.shape), rgba(color, 1.0))],
            ));
        }
    }
    if let Some(&goal) = mission.planned_path().last() {
        let mark = fuzzynav_geom::Circle::new(goal, 0.05)
            .map(|c| outline(&Shape::Circle(c)))
            .unwrap_or_else(|_| vec![goal]);
        entities.push(entity(
            0,
            WORLD_FRAME,
            "goal",
            "goal",
            vec![line_loop(&mark, rgba(GOAL, 1.0))],
        ));
    }
    let footprint = s.robot.footprint.vertices().to_vec();
    entities.push(entity(
        0,
        ROBOT_FRAME,
        "robot",
        "robot",
        vec![line_loop(&footprint, rgba(ROBOT, 1.0))],
    ));
    scene_update(entities)
}

/// The moving obstacles where they are at `t_s`.
fn moving_scene(mission: &Mission, t: u64, t_s: f64) -> Value {
    let entities = mission
        .scenario()
        .moving
        .iter()
        .map(|m| {
            entity(
                t,
                WORLD_FRAME,
                &format!("moving/{}", m.id),
                "moving",
                vec![line_loop(&outline(&m.shape_at(t_s)), rgba(MOVING, 1.0))],
            )
        })
        .collect();
    scene_update(entities)
}

fn sonar(t: u64, beams: &[crate::beams::Beam]) -> anyhow::Result<Value> {
    let mut v = json!({ "timestamp": stamp(t) });
    for side in ["front", "left", "right"] {
        let b = beams
            .iter()
            .find(|b| b.side == side)
            .with_context(|| format!("the robot has no {side} sonar pod"))?;
        v[side] = json!({
            "pod": b.pod.name,
            "reading": b.reading,
            "range_m": b.range_m,
            "heard": b.heard,
            "direction_deg": b.pod.direction.to_degrees(),
            "beam_width_deg": b.pod.beam_width.to_degrees()
        });
    }
    Ok(v)
}

fn cones(t: u64, truth: &Pose, beams: &[crate::beams::Beam]) -> Value {
    let entities = beams
        .iter()
        .filter_map(|b| {
            let cone = b.cone(truth)?;
            let alpha = if b.heard { 0.9 } else { 0.3 };
            Some(entity(
                t,
                WORLD_FRAME,
                &format!("sonar/{}", b.side),
                "sonar",
                vec![line_loop(cone.vertices(), rgba(CONE, alpha))],
            ))
        })
        .collect();
    scene_update(entities)
}

fn pilot(t: u64, row: &crate::TrajectoryRow) -> Value {
    let c = &row.report;
    let p = &c.pilot;
    let m = &c.motors;
    json!({
        "timestamp": stamp(t),
        "cycle": c.cycle,
        "t_s": c.time.as_secs_f64(),
        "mode": c.mode.as_str(),
        "segment": c.segment,
        "a_deg": c.path.a_deg,
        "d_cm": c.path.d_cm,
        "df": c.sonar.df,
        "dl": c.sonar.dl,
        "dr": c.sonar.dr,
        "df2": c.sonar.df2,
        "k": p.k,
        "st": p.st,
        "vt": p.vt,
        "sa": p.sa,
        "va": p.va,
        "s": p.s,
        "v": p.v,
        "left_dac": crate::trajectory::dac(m.left_forward, m.left_reverse),
        "right_dac": crate::trajectory::dac(m.right_forward, m.right_reverse),
        "guarded": c.guarded,
        "reflex": c.reflex,
        "deviation_m": row.deviation,
        "est_deviation_m": row.estimated_deviation,
        "clearance_m": row.clearance,
        "collisions": row.collisions
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{load_pilot, MissionOptions};
    use fuzzynav_world::Scenario;
    use std::collections::HashMap;

    /// A short run past a known box, an unmapped post and a walker.
    fn mission() -> Mission {
        mission_with(MissionOptions::default())
    }

    /// [`mission`] with `options`.
    fn mission_with(options: MissionOptions) -> Mission {
        let text = "goal = [5.0, 1.5]\n[arena]\nwidth = 6.0\nheight = 3.0\n\
             [robot]\nstart = { x = 1.0, y = 1.5, heading = 0 }\n[planner]\nname = \"visibility\"\n\
             [[known]]\nid = \"box\"\nrectangle = { center = [3.1, 0.4], size = [0.6, 0.4], angle = 0 }\n\
             [[unmapped]]\nid = \"post\"\ncircle = { center = [3.0, 2.6], radius = 0.1 }\n\
             [[moving]]\nid = \"walker\"\ncircle = { center = [0.5, 2.7], radius = 0.15 }\n\
             waypoints = [[5.5, 2.7]]\nspeed = 0.2\n";
        let s = Scenario::from_toml_str(text, "t.toml").unwrap();
        let mut m = Mission::new(&s, "t", load_pilot(None).unwrap(), options).unwrap();
        m.run_to_end(|_| {}).unwrap();
        m
    }

    #[test]
    fn map_matching_adds_its_spread_one_message_a_cycle_and_only_then() {
        let plain = read(&run_mcap(&mission(), &McapOptions::default()).unwrap());
        assert!(!plain.channels.contains_key(ESTIMATE_SPREAD_TOPIC));
        let m = mission_with(MissionOptions {
            map_matching: Some(true),
            ..MissionOptions::default()
        });
        let r = read(&run_mcap(&m, &McapOptions::default()).unwrap());
        let (name, schema, _) = &r.channels[ESTIMATE_SPREAD_TOPIC];
        assert_eq!(name, schema::ESTIMATE_SPREAD);
        let spread = &r.messages[ESTIMATE_SPREAD_TOPIC];
        assert_eq!(spread.len(), m.rows().len());
        for ((i, (_, v)), row) in spread.iter().enumerate().zip(m.rows()) {
            conforms(v, schema, &format!("spread[{i}]")).unwrap();
            let e = row.report.localisation.as_ref().unwrap();
            // serde_json reads floats back to within an ulp.
            let close = |key: &str, want: f64| {
                let got = v[key].as_f64().unwrap();
                assert!(
                    (got - want).abs() <= 1e-12 * want.abs(),
                    "{key}: {got} {want}"
                );
            };
            close("xx", e.covariance.xx);
            close("tt", e.covariance.tt);
            assert_eq!(v["source"], e.source.as_str());
        }
    }

    /// Whether `v` has every field `schema` requires, of the type it
    /// says, all the way down (the subset of JSON Schema the schemas use).
    fn conforms(v: &Value, schema: &Value, at: &str) -> Result<(), String> {
        let bad = |what: &str| Err(format!("{at}: {what}: {v}"));
        match schema["type"].as_str() {
            Some("object") => {
                let Some(o) = v.as_object() else {
                    return bad("not an object");
                };
                for r in schema["required"].as_array().into_iter().flatten() {
                    let r = r.as_str().unwrap();
                    if !o.contains_key(r) {
                        return bad(&format!("no field {r}"));
                    }
                }
                if let Some(props) = schema["properties"].as_object() {
                    for (k, sub) in props {
                        if let Some(x) = o.get(k) {
                            conforms(x, sub, &format!("{at}.{k}"))?;
                        }
                    }
                }
            }
            Some("array") => {
                let Some(a) = v.as_array() else {
                    return bad("not an array");
                };
                if schema.get("items").is_some() {
                    for (i, x) in a.iter().enumerate() {
                        conforms(x, &schema["items"], &format!("{at}[{i}]"))?;
                    }
                }
            }
            Some("number") if !v.is_number() => return bad("not a number"),
            Some("integer") if !(v.is_u64() || v.is_i64()) => return bad("not an integer"),
            Some("string") if !v.is_string() => return bad("not a string"),
            Some("boolean") if !v.is_boolean() => return bad("not a boolean"),
            _ => {}
        }
        if let (Some(min), Some(x)) = (schema["minimum"].as_f64(), v.as_f64()) {
            if x < min {
                return bad("below its minimum");
            }
        }
        if let (Some(max), Some(x)) = (schema["maximum"].as_f64(), v.as_f64()) {
            if x > max {
                return bad("above its maximum");
            }
        }
        Ok(())
    }

    struct Read {
        /// Topic → (schema name, schema, message encoding).
        channels: HashMap<String, (String, Value, String)>,
        /// Topic → (log time, message) in file order.
        messages: HashMap<String, Vec<(u64, Value)>>,
    }

    fn read(bytes: &[u8]) -> Read {
        let summary = ::mcap::Summary::read(bytes).unwrap().expect("a summary");
        let channels = summary
            .channels
            .values()
            .map(|c| {
                let s = c.schema.as_ref().expect("every channel has a schema");
                assert_eq!(s.encoding, "jsonschema");
                let schema: Value = serde_json::from_slice(&s.data).unwrap();
                (
                    c.topic.clone(),
                    (s.name.clone(), schema, c.message_encoding.clone()),
                )
            })
            .collect();
        let mut messages: HashMap<String, Vec<(u64, Value)>> = HashMap::new();
        for m in ::mcap::MessageStream::new(bytes).unwrap() {
            let m = m.unwrap();
            let v: Value = serde_json::from_slice(&m.data).unwrap();
            messages
                .entry(m.channel.topic.clone())
                .or_default()
                .push((m.log_time, v));
        }
        Read { channels, messages }
    }

    #[test]
    fn a_run_reads_back_with_every_channel_its_schema_and_a_message_per_cycle() {
        let m = mission();
        let rows = m.rows();
        let options = McapOptions::default();
        let r = read(&run_mcap(&m, &options).unwrap());
        assert_eq!(r.channels.len(), TOPICS.len());
        for (topic, name) in TOPICS {
            let (schema_name, schema, encoding) = &r.channels[topic];
            assert_eq!((schema_name.as_str(), encoding.as_str()), (name, "json"));
            let messages = r.messages.get(topic).map_or(&[][..], |v| v);
            for (i, (t, v)) in messages.iter().enumerate() {
                conforms(v, schema, &format!("{topic}[{i}]")).unwrap();
                // The message's own stamp is its log time.
                let stamps: Vec<&Value> = match v.get("timestamp") {
                    Some(s) => vec![s],
                    None => v["entities"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|e| &e["timestamp"])
                        .collect(),
                };
                for s in stamps {
                    let ns =
                        s["sec"].as_u64().unwrap() * 1_000_000_000 + s["nsec"].as_u64().unwrap();
                    assert_eq!(ns, *t, "{topic}[{i}]");
                }
            }
        }
        let count = |topic: &str| r.messages.get(topic).map_or(0, Vec::len);
        for topic in PER_CYCLE_TOPICS {
            assert_eq!(count(topic), rows.len(), "{topic}");
        }
        assert_eq!(count("/scene/moving"), rows.len());
        assert_eq!(count("/scene"), 1);
        assert_eq!(count("/plan/path"), 1);
        assert_eq!(
            count("/robot/trail"),
            trail_indices(rows.len(), &options).len()
        );
        // Stamped with simulated time in nanoseconds, cycle by cycle.
        for ((t, v), row) in r.messages["/pilot"].iter().zip(rows) {
            assert_eq!(*t, row.report.time.as_nanos() as u64);
            assert_eq!(v["k"].as_f64().unwrap(), row.report.pilot.k);
            assert_eq!(v["cycle"].as_u64().unwrap(), row.report.cycle);
        }
        // The true pose drives /tf; the estimate is the robot's own.
        let last = rows.last().unwrap();
        let (_, tf) = r.messages["/tf"].last().unwrap();
        assert_eq!(tf["translation"]["x"].as_f64().unwrap(), last.truth.x);
        let (_, est) = r.messages["/robot/estimate"].last().unwrap();
        assert_eq!(
            est["pose"]["position"]["y"].as_f64().unwrap(),
            last.report.pose.y
        );
        let (_, trail) = r.messages["/robot/trail"].last().unwrap();
        let newest = trail["poses"].as_array().unwrap().last().unwrap();
        assert_eq!(newest["position"]["x"].as_f64().unwrap(), last.truth.x);
        // The path is the planned one, way-point by way-point.
        let (_, path) = &r.messages["/plan/path"][0];
        assert_eq!(
            path["poses"].as_array().unwrap().len(),
            m.planned_path().len()
        );
        // The static scene has the arena, both obstacles, the goal and the robot.
        let (_, scene) = &r.messages["/scene"][0];
        let ids: Vec<&str> = scene["entities"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["id"].as_str().unwrap())
            .collect();
        assert_eq!(
            ids,
            ["arena", "known/box", "unmapped/post", "goal", "robot"]
        );
        // Three sonar beams a cycle, as the pilot saw them.
        let (_, sonar) = &r.messages["/sonar"][0];
        assert_eq!(
            sonar["front"]["reading"].as_f64().unwrap(),
            rows[0].report.sonar.df
        );
    }

    #[test]
    fn the_moving_obstacle_is_where_it_is_at_each_moment() {
        let m = mission();
        let r = read(&run_mcap(&m, &McapOptions::default()).unwrap());
        let walker = &m.scenario().moving[0];
        let centre = |v: &Value| {
            let e = &v["entities"][0];
            assert_eq!(e["id"], "moving/walker");
            let pts = e["lines"][0]["points"].as_array().unwrap();
            let n = pts.len() as f64;
            let x: f64 = pts.iter().map(|p| p["x"].as_f64().unwrap()).sum::<f64>() / n;
            let y: f64 = pts.iter().map(|p| p["y"].as_f64().unwrap()).sum::<f64>() / n;
            Vec2::new(x, y)
        };
        let moving = &r.messages["/scene/moving"];
        let first = centre(&moving[0].1);
        let (t_last, last) = moving.last().unwrap();
        let last = centre(last);
        assert!(first.distance(last) > 0.5, "{first:?} → {last:?}");
        let expected = walker.shape_at(*t_last as f64 / 1e9).centroid();
        assert!(last.distance(expected) < 0.01, "{last:?} vs {expected:?}");
    }

    #[test]
    fn the_trail_is_capped_in_messages_and_poses() {
        let m = mission();
        let options = McapOptions {
            trail_every: 1,
            max_trail_messages: 4,
            max_trail_poses: 7,
        };
        let r = read(&run_mcap(&m, &options).unwrap());
        let trail = &r.messages["/robot/trail"];
        assert!(trail.len() <= 5, "{}", trail.len());
        for (_, v) in trail {
            assert!(v["poses"].as_array().unwrap().len() <= 7);
        }
        let (_, last) = trail.last().unwrap();
        let poses = last["poses"].as_array().unwrap();
        assert_eq!(poses.len(), 7);
        let start = m.rows()[0].truth;
        assert_eq!(poses[0]["position"]["x"].as_f64().unwrap(), start.x);
    }

    #[test]
    fn each_re_plan_publishes_its_path_in_time_order() {
        let file = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/blocked_corridor.toml"
        );
        let (s, name) = crate::load_scenario(Some(std::path::Path::new(file)), None).unwrap();
        let mut m = Mission::new(
            &s,
            &name,
            load_pilot(None).unwrap(),
            MissionOptions::default(),
        )
        .unwrap();
        m.enable_replanning().unwrap();
        m.run_to_end(|_| {}).unwrap();
        let replans: Vec<_> = m
            .replan_events()
            .iter()
            .filter(|e| e.result.is_ok())
            .collect();
        assert!(
            !replans.is_empty(),
            "the corridor is blocked: the robot re-plans"
        );
        let bytes = run_mcap(&m, &McapOptions::default()).unwrap();
        let paths: Vec<(u64, usize)> = ::mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(|msg| msg.unwrap())
            .filter(|msg| msg.channel.topic == "/plan/path")
            .map(|msg| {
                let v: Value = serde_json::from_slice(&msg.data).unwrap();
                (msg.log_time, v["poses"].as_array().unwrap().len())
            })
            .collect();
        assert_eq!(paths.len(), 1 + replans.len());
        assert_eq!(paths[0], (0, m.planned_path().len()));
        for (p, e) in paths[1..].iter().zip(&replans) {
            assert_eq!(p.0, nanos(e.time_s));
            assert_eq!(p.1, e.result.as_ref().unwrap().len());
        }
        // Written in time order, as a player reads them.
        let times: Vec<u64> = ::mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(|msg| msg.unwrap().log_time)
            .collect();
        assert!(times.windows(2).all(|w| w[0] <= w[1]));
    }

    #[test]
    fn a_path_faces_along_its_segments() {
        let p = path_poses(&[
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 2.0),
            Vec2::new(1.0, 2.0),
        ]);
        let headings: Vec<f64> = p.iter().map(|p| p.theta).collect();
        assert_eq!(headings, [std::f64::consts::FRAC_PI_2, 0.0, 0.0]);
        assert_eq!(nanos(1.2), 1_200_000_000);
        assert_eq!(nanos(f64::NAN), 0);
    }
}
