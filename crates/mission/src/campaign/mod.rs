//! Campaigns: many random scenes, each driven to the end, with statistics
//! and every failure named by the seed that replays it.

mod runner;
mod scene;

pub use runner::{run_scene, thread_pool, Campaign, Report, SceneResult, Stats, MAX_JOBS};
pub use scene::{scene, KNOWN_GAP, UNMAPPED_PASSAGE};
