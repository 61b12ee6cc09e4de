//! JSON Schemas (`jsonschema` encoding) of the messages `run --mcap`
//! writes: Foxglove's well-known message types by their names, so
//! Foxglove's panels know what to draw, and two of fuzzynav's own for the
//! pilot and the sonar.
//!
//! Each schema lists as `required` every field fuzzynav always writes, so
//! a reader can check a message against its schema. The Foxglove types
//! are described only as far as fuzzynav fills them.

use serde_json::{json, Value};

/// Schema name of a pose in a frame (`/robot/pose`, `/robot/estimate`).
pub const POSE_IN_FRAME: &str = "foxglove.PoseInFrame";
/// Schema name of a list of poses (`/robot/trail`, `/plan/path`).
pub const POSES_IN_FRAME: &str = "foxglove.PosesInFrame";
/// Schema name of a frame's pose in its parent (`/tf`).
pub const FRAME_TRANSFORM: &str = "foxglove.FrameTransform";
/// Schema name of 3-D scene entities (`/scene`, `/scene/moving`,
/// `/sonar/cones`).
pub const SCENE_UPDATE: &str = "foxglove.SceneUpdate";
/// Schema name of the pilot's inputs and outputs per cycle (`/pilot`).
pub const PILOT: &str = "fuzzynav.Pilot";
/// Schema name of the three sonar beams per cycle (`/sonar`).
pub const SONAR: &str = "fuzzynav.Sonar";
/// The map matcher's spread: covariance and where the pose came from.
pub const ESTIMATE_SPREAD: &str = "fuzzynav.EstimateSpread";

fn object(title: &str, properties: Value) -> Value {
    let required: Vec<Value> = properties
        .as_object()
        .map(|m| m.keys().map(|k| Value::from(k.as_str())).collect())
        .unwrap_or_default();
    json!({ "title": title, "type": "object", "properties": properties, "required": required })
}

fn number(description: &str) -> Value {
    json!({ "type": "number", "description": description })
}

fn integer(description: &str) -> Value {
    json!({ "type": "integer", "description": description })
}

fn string(description: &str) -> Value {
    json!({ "type": "string", "description": description })
}

fn boolean(description: &str) -> Value {
    json!({ "type": "boolean", "description": description })
}

fn array(items: Value) -> Value {
    json!({ "type": "array", "items": items })
}

fn time() -> Value {
    object(
        "time",
        json!({
            "sec": { "type": "integer", "minimum": 0 },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 }
        }),
    )
}

fn vector3(title: &str) -> Value {
    object(
        title,
        json!({ "x": number("x, metres"), "y": number("y, metres"), "z": number("z, metres") }),
    )
}

fn quaternion() -> Value {
    object(
        "foxglove.Quaternion",
        json!({ "x": number("x"), "y": number("y"), "z": number("z"), "w": number("w") }),
    )
}

fn pose() -> Value {
    object(
        "foxglove.Pose",
        json!({ "position": vector3("foxglove.Vector3"), "orientation": quaternion() }),
    )
}

fn color() -> Value {
    object(
        "foxglove.Color",
        json!({ "r": number("red, 0-1"), "g": number("green, 0-1"), "b": number("blue, 0-1"), "a": number("alpha, 0-1") }),
    )
}

fn line_primitive() -> Value {
    object(
        "foxglove.LinePrimitive",
        json!({
            "type": integer("0 line strip, 1 line loop, 2 line list"),
            "pose": pose(),
            "thickness": number("line width (pixels when scale_invariant)"),
            "scale_invariant": boolean("thickness in pixels, not metres"),
            "points": array(vector3("foxglove.Point3")),
            "color": color(),
            "colors": array(color()),
            "indices": array(integer("index into points"))
        }),
    )
}

fn key_value() -> Value {
    object(
        "foxglove.KeyValuePair",
        json!({ "key": string("key"), "value": string("value") }),
    )
}

fn scene_entity() -> Value {
    let mut e = object(
        "foxglove.SceneEntity",
        json!({
            "timestamp": time(),
            "frame_id": string("frame of reference"),
            "id": string("replaces an earlier entity of this id on the topic"),
            "lifetime": object("duration", json!({ "sec": integer("seconds"), "nsec": integer("nanoseconds") })),
            "frame_locked": boolean("follows frame_id as it moves"),
            "metadata": array(key_value()),
            "lines": array(line_primitive())
        }),
    );
    // fuzzynav draws with lines only; the other primitive lists are
    // written empty (Foxglove reads them) and described as plain arrays.
    for list in [
        "arrows",
        "cubes",
        "spheres",
        "cylinders",
        "triangles",
        "texts",
        "models",
    ] {
        e["properties"][list] = json!({ "type": "array" });
        if let Some(r) = e["required"].as_array_mut() {
            r.push(list.into());
        }
    }
    e
}

/// The schema of `name` as JSON text, or `None` for a name fuzzynav does
/// not write.
pub fn schema(name: &str) -> Option<String> {
    let v = match name {
        POSE_IN_FRAME => object(
            POSE_IN_FRAME,
            json!({ "timestamp": time(), "frame_id": string("frame of reference"), "pose": pose() }),
        ),
        POSES_IN_FRAME => object(
            POSES_IN_FRAME,
            json!({ "timestamp": time(), "frame_id": string("frame of reference"), "poses": array(pose()) }),
        ),
        FRAME_TRANSFORM => object(
            FRAME_TRANSFORM,
            json!({
                "timestamp": time(),
                "parent_frame_id": string("parent frame"),
                "child_frame_id": string("child frame"),
                "translation": vector3("foxglove.Vector3"),
                "rotation": quaternion()
            }),
        ),
        SCENE_UPDATE => object(
            SCENE_UPDATE,
            json!({
                "deletions": array(object("foxglove.SceneEntityDeletion", json!({
                    "timestamp": time(), "type": integer("0 matching id, 1 all"), "id": string("id")
                }))),
                "entities": array(scene_entity())
            }),
        ),
        PILOT => object(
            PILOT,
            json!({
                "timestamp": time(),
                "cycle": integer("control cycle, from 0"),
                "t_s": number("simulated time, s"),
                "mode": string("tracing, avoiding or arrived"),
                "segment": integer("path segment traced, from 0"),
                "a_deg": number("input A: heading relative to the segment, degrees"),
                "d_cm": number("input D: signed distance from the segment, cm (+ left)"),
                "df": number("input DF: front reading, 0-255"),
                "dl": number("input DL: left reading, 0-255"),
                "dr": number("input DR: right reading, 0-255"),
                "df2": number("DF again, as the avoidance speed rules see it"),
                "k": number("K: weight of avoidance, 0-1"),
                "st": number("tracing steering, +-85"),
                "vt": number("tracing speed, 0-30"),
                "sa": number("avoidance steering, +-85"),
                "va": number("avoidance speed, 0-30"),
                "s": number("blended steering S, +-85 (+ counter-clockwise)"),
                "v": number("blended speed V, 0-30"),
                "left_dac": integer("left track's DAC count (negative: reverse)"),
                "right_dac": integer("right track's DAC count (negative: reverse)"),
                "guarded": boolean("the footprint guard replaced the pilot's command"),
                "reflex": boolean("the infrared reflex changed the steering"),
                "deviation_m": number("true position's distance from the path, m"),
                "est_deviation_m": number("estimated position's distance from the path, m"),
                "clearance_m": number("footprint's clearance from the true world, m"),
                "collisions": integer("collisions so far")
            }),
        ),
        SONAR => {
            let beam = object(
                "fuzzynav.SonarBeam",
                json!({
                    "pod": string("pod name"),
                    "reading": number("raw 8-bit reading given to the pilot (255 nearest, 6 no echo)"),
                    "range_m": number("range the reading stands for, m (the pod's range when nothing heard)"),
                    "heard": boolean("an echo, not the no-echo floor"),
                    "direction_deg": number("pod direction in the robot frame, degrees (+ left)"),
                    "beam_width_deg": number("beam width, degrees")
                }),
            );
            object(
                SONAR,
                json!({ "timestamp": time(), "front": beam.clone(), "left": beam.clone(), "right": beam }),
            )
        }
        ESTIMATE_SPREAD => object(
            ESTIMATE_SPREAD,
            json!({
                "timestamp": time(),
                "frame_id": string("frame of reference"),
                "xx": number("Var(x), m^2"),
                "xy": number("Cov(x, y), m^2"),
                "yy": number("Var(y), m^2"),
                "tt": number("Var(heading), rad^2"),
                "xt": number("Cov(x, heading), m rad"),
                "yt": number("Cov(y, heading), m rad"),
                "source": string("where the pose came from: map, partial or odometry"),
                "informed": boolean("this cycle's readings told the particles apart"),
                "mean": pose(),
                "odometry": pose()
            }),
        ),
        _ => return None,
    };
    Some(v.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_schema_is_json_titled_with_its_name_and_requires_its_fields() {
        for name in [
            POSE_IN_FRAME,
            POSES_IN_FRAME,
            FRAME_TRANSFORM,
            SCENE_UPDATE,
            PILOT,
            SONAR,
            ESTIMATE_SPREAD,
        ] {
            let v: Value = serde_json::from_str(&schema(name).unwrap()).unwrap();
            assert_eq!(v["title"], name);
            let props = v["properties"].as_object().unwrap();
            let required = v["required"].as_array().unwrap();
            assert_eq!(props.len(), required.len(), "{name}");
        }
        assert!(schema("foxglove.Nothing").is_none());
    }
}
