//! The file's shape, as serde reads it (before validation).

use crate::sim::SimSettings;
use serde::Deserialize;
use std::collections::BTreeMap;

pub(crate) type Pt = [f64; 2];

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawScenario {
    pub name: Option<String>,
    pub description: Option<String>,
    #[serde(default)]
    pub seed: u64,
    pub goal: Option<Pt>,
    pub waypoints: Option<Vec<Pt>>,
    pub arena: RawArena,
    pub robot: RawRobot,
    #[serde(default)]
    pub planner: RawPlanner,
    #[serde(default)]
    pub navigator: RawNavigator,
    #[serde(default)]
    pub sim: SimSettings,
    #[serde(default)]
    pub known: Vec<RawObstacle>,
    #[serde(default)]
    pub unmapped: Vec<RawObstacle>,
    #[serde(default)]
    pub moving: Vec<RawMoving>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawArena {
    pub width: f64,
    pub height: f64,
    #[serde(default = "yes")]
    pub walls: bool,
}

fn yes() -> bool {
    true
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCircle {
    pub center: Pt,
    pub radius: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRect {
    pub center: Pt,
    pub size: Pt,
    /// Degrees CCW.
    #[serde(default)]
    pub angle: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawObstacle {
    pub id: String,
    pub polygon: Option<Vec<Pt>>,
    pub circle: Option<RawCircle>,
    pub rectangle: Option<RawRect>,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawRepeat {
    Stop,
    Loop,
    Reverse,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMoving {
    pub id: String,
    pub polygon: Option<Vec<Pt>>,
    pub circle: Option<RawCircle>,
    pub rectangle: Option<RawRect>,
    pub velocity: Option<Pt>,
    pub waypoints: Option<Vec<Pt>>,
    pub speed: Option<f64>,
    pub repeat: Option<RawRepeat>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawStart {
    pub x: f64,
    pub y: f64,
    /// Degrees CCW from +x.
    #[serde(default)]
    pub heading: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawFootprint {
    pub length: Option<f64>,
    pub width: Option<f64>,
    pub polygon: Option<Vec<Pt>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRobot {
    pub start: RawStart,
    pub footprint: Option<RawFootprint>,
    pub track_width: Option<f64>,
    pub max_speed: Option<f64>,
    /// Degrees per second.
    pub max_turn_rate: Option<f64>,
    pub radius: Option<f64>,
    pub pods: Option<RawPods>,
}

/// `pods = "tag"`, `pods = { ring = 16, … }` or `[[robot.pods]]` entries.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(crate) enum RawPods {
    Preset(String),
    List(Vec<toml::Value>),
    Table(toml::Value),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPod {
    pub name: Option<String>,
    pub x: f64,
    pub y: f64,
    /// Degrees CCW from the robot's heading.
    pub direction: f64,
    /// Degrees, full width.
    pub beam_width: Option<f64>,
    pub range: Option<f64>,
    pub infrared_range: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRing {
    pub ring: usize,
    /// Degrees, full width.
    pub beam_width: Option<f64>,
    pub range: Option<f64>,
    pub infrared_range: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawNavigator {
    pub profile: Option<String>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPlanner {
    pub name: Option<String>,
    pub margin: Option<f64>,
    pub epsilon: Option<f64>,
    pub merge_gap: Option<f64>,
    pub adaptive_margin: Option<bool>,
    pub resolution: Option<f64>,
    pub chord_error: Option<f64>,
    pub circle_growth: Option<String>,
    #[serde(default)]
    pub options: BTreeMap<String, f64>,
}
