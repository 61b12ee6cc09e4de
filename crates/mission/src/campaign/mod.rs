//! Campaigns: many random scenes, each driven to the end, with statistics
//! and every failure named by the seed (and class) that replays it.
//!
//! Scenes come in classes ([`SceneClass`]): `rooms`, the original campaign
//! room (the default, bit for bit as before classes existed), and `open`,
//! `corridors`, `shapes`, `clutter`, `moving`, `barn` and `long`. A class's scene
//! is a pure function of the class and the scene seed ([`scene_of`]).

mod build;
mod classes;
mod gen;
mod long;
mod runner;
mod scene;

pub use build::{passable, scene_clearance, CLEARANCE, ROBOT_RADIUS};
pub use classes::{scene_of, SceneClass, UnknownClass};
pub use gen::{CLUTTER_GAP, CORRIDOR_PASSAGE, GOAL_WALL, OPEN_GAP, TYPICAL_SPEED, UNMAPPED_CLEAR};
pub use long::{LONG_PASSAGE, LONG_PATH, LONG_SLIP, LONG_SLIP_NOISE, LONG_SPEED_NOISE};
pub use runner::{
    run_scene, run_scene_matching, run_scene_of, thread_pool, Campaign, ClassTable, Report,
    SceneResult, Stats, MAX_JOBS,
};
pub use scene::{scene, KNOWN_GAP, UNMAPPED_PASSAGE};
