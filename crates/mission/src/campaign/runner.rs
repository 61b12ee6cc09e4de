//! Running a campaign: scenes in parallel (rayon), each a pure function of
//! its seed, so a campaign split into shards — threads here, processes or
//! machines elsewhere — and merged gives the same per-scene results as one
//! run ([`Report::from_results`] takes them in any order).

use std::collections::BTreeMap;
use std::ops::Range;

use anyhow::Context;
use fuzzynav_nav::{Pilot, Profile};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::SceneClass;
use crate::{Mission, MissionOptions, Outcome};

/// The result of one scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneResult {
    /// Scene class. Left out of the JSON for the default class, `rooms`,
    /// so its results read (and hash) as before classes existed.
    #[serde(default, skip_serializing_if = "SceneClass::is_default")]
    pub class: SceneClass,
    /// Scene seed (replay with `fuzzynav run --campaign-seed S --class C`).
    pub seed: u64,
    /// Reached the goal with no collision.
    pub reached: bool,
    /// reached / off-goal / collided / stuck / timeout / no-path.
    pub outcome: String,
    /// One sentence on what happened.
    pub cause: String,
    /// Simulated time, seconds.
    pub time_s: f64,
    /// Collisions counted.
    pub collisions: u64,
    /// Max deviation from the path outside avoidance, metres.
    pub max_deviation_m: f64,
    /// Mean deviation from the path outside avoidance, metres.
    pub mean_deviation_m: f64,
    /// Final odometry error, metres.
    pub final_odometry_error_m: f64,
    /// Distance of the true final position from the goal, metres.
    pub goal_error_m: f64,
    /// For a collision: the part of the robot that touched ("front-left
    /// corner", "rear", …).
    pub part: Option<String>,
}

impl SceneResult {
    /// For a collision, the kind of obstacle hit: "known", "unmapped",
    /// "moving" or "wall" (read from [`SceneResult::cause`], which names
    /// it as [`Outcome::describe`] does).
    pub fn collided_with(&self) -> Option<&'static str> {
        if self.outcome != "collided" {
            return None;
        }
        let what = self.cause.strip_prefix("collided with ").unwrap_or("");
        Some(crate::obstacle_kind(what))
    }
}

/// Summary statistics of a series.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stats {
    /// Mean.
    pub mean: f64,
    /// Median.
    pub median: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest.
    pub max: f64,
}

impl Stats {
    /// The statistics of `v`; `None` for an empty series.
    pub fn of(mut v: Vec<f64>) -> Option<Stats> {
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
        Some(Stats {
            mean: v.iter().sum::<f64>() / v.len() as f64,
            median: q(0.5),
            p95: q(0.95),
            max: v[v.len() - 1],
        })
    }
}

/// The campaign report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// Scene class (left out of the JSON for the default class, `rooms`).
    #[serde(skip_serializing_if = "SceneClass::is_default")]
    pub class: SceneClass,
    /// Scenes run.
    pub scenes: u64,
    /// Campaign seed.
    pub seed: u64,
    /// Scenes whose goal was reached with no collision.
    pub reached: u64,
    /// reached / scenes.
    pub success_rate: f64,
    /// Scenes with at least one collision.
    pub scenes_with_collisions: u64,
    /// All collisions counted.
    pub collisions: u64,
    /// Simulated time to the goal, over the reached scenes, seconds.
    pub time_s: Option<Stats>,
    /// Max deviation from the path outside avoidance, reached scenes, m.
    pub max_deviation_m: Option<Stats>,
    /// Mean deviation from the path outside avoidance, reached scenes, m.
    pub mean_deviation_m: Option<Stats>,
    /// Final odometry error, reached scenes, m.
    pub final_odometry_error_m: Option<Stats>,
    /// True distance from the goal at the end, reached scenes, m.
    pub goal_error_m: Option<Stats>,
    /// Wall-clock time of the campaign, seconds.
    pub wall_s: f64,
    /// Failed scenes by outcome (collided, stuck, off-goal, …).
    pub failures_by_outcome: BTreeMap<String, u64>,
    /// Collided scenes by the part of the robot that touched first.
    pub collisions_by_part: BTreeMap<String, u64>,
    /// Every scene that failed, with its seed and cause.
    pub failures: Vec<SceneResult>,
}

impl Report {
    /// The report of a campaign of seed `seed` from its per-scene results,
    /// in any order (shards merged by concatenation give the same report).
    /// The class is the results' (the default for none).
    pub fn from_results(seed: u64, mut results: Vec<SceneResult>, wall_s: f64) -> Report {
        results.sort_by_key(|r| (r.class, r.seed));
        let class = results.first().map(|r| r.class).unwrap_or_default();
        let ok: Vec<&SceneResult> = results.iter().filter(|r| r.reached).collect();
        let pick = |f: fn(&SceneResult) -> f64| Stats::of(ok.iter().map(|r| f(r)).collect());
        let failures: Vec<SceneResult> = results.iter().filter(|r| !r.reached).cloned().collect();
        let (failures_by_outcome, collisions_by_part) = tally(&failures);
        let n = results.len() as u64;
        Report {
            class,
            scenes: n,
            seed,
            reached: ok.len() as u64,
            success_rate: if n == 0 {
                0.0
            } else {
                ok.len() as f64 / n as f64
            },
            scenes_with_collisions: results.iter().filter(|r| r.collisions > 0).count() as u64,
            collisions: results.iter().map(|r| r.collisions).sum(),
            time_s: pick(|r| r.time_s),
            max_deviation_m: pick(|r| r.max_deviation_m),
            mean_deviation_m: pick(|r| r.mean_deviation_m),
            final_odometry_error_m: pick(|r| r.final_odometry_error_m),
            goal_error_m: pick(|r| r.goal_error_m),
            wall_s,
            failures_by_outcome,
            collisions_by_part,
            failures,
        }
    }
}

/// How many of `failures` ended each way, and where the collided ones were
/// touched: the first thing to read when the success rate falls.
fn tally(failures: &[SceneResult]) -> (BTreeMap<String, u64>, BTreeMap<String, u64>) {
    let mut by_outcome = BTreeMap::new();
    let mut by_part = BTreeMap::new();
    for f in failures {
        *by_outcome.entry(f.outcome.clone()).or_insert(0) += 1;
        if let Some(p) = &f.part {
            *by_part.entry(p.clone()).or_insert(0) += 1;
        }
    }
    (by_outcome, by_part)
}

/// Run one scene of the default class, `rooms` ([`run_scene_of`]).
pub fn run_scene(seed: u64, pilot: &Pilot, guard: bool) -> SceneResult {
    run_scene_of(SceneClass::Rooms, seed, pilot, guard, Profile::Fuzzynav)
}

/// Run scene `seed` of `class` (also what `run --campaign-seed S --class
/// C` replays).
pub fn run_scene_of(
    class: SceneClass,
    seed: u64,
    pilot: &Pilot,
    guard: bool,
    profile: Profile,
) -> SceneResult {
    run_scene_matching(class, seed, pilot, guard, profile, None)
}

/// [`run_scene_of`], with map matching as the profile has it (`None`),
/// forced on or off ([`MissionOptions::map_matching`]).
pub fn run_scene_matching(
    class: SceneClass,
    seed: u64,
    pilot: &Pilot,
    guard: bool,
    profile: Profile,
    map_matching: Option<bool>,
) -> SceneResult {
    let failed = |outcome: &str, cause: String| SceneResult {
        class,
        seed,
        reached: false,
        outcome: outcome.to_string(),
        cause,
        time_s: 0.0,
        collisions: 0,
        max_deviation_m: 0.0,
        mean_deviation_m: 0.0,
        final_odometry_error_m: 0.0,
        goal_error_m: f64::NAN,
        part: None,
    };
    let scenario = match super::scene_of(class, seed) {
        Ok(s) => s,
        Err(e) => return failed("invalid-scene", format!("{e:#}")),
    };
    let name = scenario.name.clone();
    let options = MissionOptions {
        record: false,
        guard,
        profile: Some(profile),
        replan: class.replans(),
        map_matching,
        ..MissionOptions::default()
    };
    let mut m = match Mission::new(&scenario, &name, pilot.clone(), options) {
        Ok(m) => m,
        Err(e) => return failed("no-path", format!("{e:#}")),
    };
    while !m.finished() {
        if let Err(e) = m.step() {
            return failed("error", format!("{e:#}"));
        }
    }
    let s = m.summary();
    SceneResult {
        class,
        seed,
        reached: s.reached,
        outcome: s.outcome.name().to_string(),
        cause: s.outcome.describe(),
        time_s: s.time_s,
        collisions: s.collisions as u64,
        max_deviation_m: s.max_deviation_m,
        mean_deviation_m: s.mean_deviation_m,
        final_odometry_error_m: s.final_odometry_error_m,
        goal_error_m: s.goal_error_m,
        part: match &s.outcome {
            Outcome::Collided { part, .. } => Some(part.clone()),
            _ => None,
        },
    }
}

/// Most worker threads a campaign may ask for (each is a whole simulation).
pub const MAX_JOBS: usize = 1024;

/// A pool of `jobs` worker threads (`None`: one per core), never more than
/// `tasks` (more threads than tasks would only start idle threads).
pub fn thread_pool(jobs: Option<usize>, tasks: usize) -> anyhow::Result<rayon::ThreadPool> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(j) = jobs {
        anyhow::ensure!(
            (1..=MAX_JOBS).contains(&j),
            "--jobs must be between 1 and {MAX_JOBS} (got {j})"
        );
        b = b.num_threads(j.min(tasks.max(1)));
    }
    b.build().context("cannot start the worker threads")
}

/// A campaign: `scenes` random scenes of one class from seed `seed` (scene
/// `i` uses scene seed `seed + i`), driven by one pilot.
#[derive(Debug, Clone)]
pub struct Campaign {
    /// The class of every scene.
    pub class: SceneClass,
    /// Campaign seed.
    pub seed: u64,
    /// Number of scenes.
    pub scenes: u64,
    /// The pilot every scene is driven with.
    pub pilot: Pilot,
    /// The footprint guard on, where the profile has one (see
    /// [`MissionOptions::guard`]).
    pub guard: bool,
    /// Which system drives every scene (`--profile`).
    pub profile: Profile,
    /// Map matching as the profile has it (`None`), or forced on or off
    /// (`--map-matching`, `--no-map-matching`; [`MissionOptions::map_matching`]).
    pub map_matching: Option<bool>,
    /// Worker threads; `None`: one per core.
    pub jobs: Option<usize>,
}

impl Campaign {
    /// A campaign of `scenes` `rooms` scenes from `seed` with the thesis's
    /// pilot, guard on, one thread per core.
    pub fn new(seed: u64, scenes: u64) -> Campaign {
        Campaign {
            class: SceneClass::Rooms,
            seed,
            scenes,
            pilot: Pilot::thesis(),
            guard: true,
            profile: Profile::Fuzzynav,
            map_matching: None,
            jobs: None,
        }
    }

    /// The scene seed of scene `i`.
    pub fn scene_seed(&self, i: u64) -> u64 {
        self.seed.wrapping_add(i)
    }

    /// Run scenes `range` (indices into the campaign) on the calling rayon
    /// pool, calling `each` as every scene ends (from worker threads, in no
    /// particular order); results come back in scene order. A shard of a
    /// distributed campaign is one such range.
    pub fn run_range(
        &self,
        range: Range<u64>,
        each: impl Fn(&SceneResult) + Sync,
    ) -> Vec<SceneResult> {
        range
            .into_par_iter()
            .map(|i| {
                let r = run_scene_matching(
                    self.class,
                    self.scene_seed(i),
                    &self.pilot,
                    self.guard,
                    self.profile,
                    self.map_matching,
                );
                each(&r);
                r
            })
            .collect()
    }

    /// Run the whole campaign on its own pool of [`Campaign::jobs`] threads
    /// and report; `each` as in [`Campaign::run_range`].
    pub fn run(&self, each: impl Fn(&SceneResult) + Sync + Send) -> anyhow::Result<Report> {
        anyhow::ensure!(self.scenes > 0, "a campaign needs at least 1 scene");
        let pool = thread_pool(
            self.jobs,
            usize::try_from(self.scenes).unwrap_or(usize::MAX),
        )?;
        let started = std::time::Instant::now();
        let results = pool.install(|| self.run_range(0..self.scenes, each));
        Ok(Report::from_results(
            self.seed,
            results,
            started.elapsed().as_secs_f64(),
        ))
    }
}

/// One row of the per-class table: how a class's scenes ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClassTable {
    /// The class.
    pub class: SceneClass,
    /// Scenes run.
    pub scenes: u64,
    /// Reached the goal with no collision.
    pub reached: u64,
    /// Collided with a known obstacle.
    pub collided_known: u64,
    /// Collided with an unmapped obstacle.
    pub collided_unmapped: u64,
    /// Collided with a moving obstacle.
    pub collided_moving: u64,
    /// Collided with an arena wall.
    pub collided_wall: u64,
    /// Made no progress for too long.
    pub stuck: u64,
    /// Arrived by its own estimate, truly off the goal.
    pub off_goal: u64,
    /// Ran out of time.
    pub timeout: u64,
    /// Anything else (no path, an invalid scene, an error): never, for
    /// generated scenes, unless something is broken.
    pub other: u64,
    /// Wall-clock time, seconds.
    pub wall_s: f64,
}

impl ClassTable {
    /// The row of `report`.
    pub fn of(report: &Report) -> ClassTable {
        let mut t = ClassTable {
            class: report.class,
            scenes: report.scenes,
            reached: report.reached,
            collided_known: 0,
            collided_unmapped: 0,
            collided_moving: 0,
            collided_wall: 0,
            stuck: 0,
            off_goal: 0,
            timeout: 0,
            other: 0,
            wall_s: report.wall_s,
        };
        for f in &report.failures {
            let n = match (f.outcome.as_str(), f.collided_with()) {
                (_, Some("known")) => &mut t.collided_known,
                (_, Some("unmapped")) => &mut t.collided_unmapped,
                (_, Some("moving")) => &mut t.collided_moving,
                (_, Some("wall")) => &mut t.collided_wall,
                ("stuck", _) => &mut t.stuck,
                ("off-goal", _) => &mut t.off_goal,
                ("timeout", _) => &mut t.timeout,
                _ => &mut t.other,
            };
            *n += 1;
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(seed: u64, outcome: &str, part: Option<&str>) -> SceneResult {
        SceneResult {
            class: SceneClass::Rooms,
            seed,
            reached: outcome == "reached",
            outcome: outcome.into(),
            cause: String::new(),
            time_s: seed as f64,
            collisions: u64::from(part.is_some()),
            max_deviation_m: 0.0,
            mean_deviation_m: 0.0,
            final_odometry_error_m: 0.0,
            goal_error_m: 0.0,
            part: part.map(Into::into),
        }
    }

    #[test]
    fn failures_are_tallied_by_outcome_and_by_the_part_touched() {
        let (outcomes, parts) = tally(&[
            r(1, "collided", Some("rear")),
            r(2, "stuck", None),
            r(3, "collided", Some("front-left corner")),
            r(4, "collided", Some("rear")),
        ]);
        assert_eq!(outcomes["collided"], 3);
        assert_eq!(outcomes["stuck"], 1);
        assert_eq!(parts["rear"], 2);
        assert_eq!(parts["front-left corner"], 1);
        assert_eq!(parts.len(), 2);
    }

    #[test]
    fn the_table_counts_collisions_by_the_kind_hit() {
        let hit = |seed, what: &str| SceneResult {
            cause: format!("collided with {what} at t = 1.0 s near (1.00, 1.00) m (front)"),
            ..r(seed, "collided", Some("front"))
        };
        let results = vec![
            r(1, "reached", None),
            hit(2, "unmapped obstacle `u0`"),
            hit(3, "known obstacle `k1`"),
            hit(4, "moving obstacle `m0`"),
            hit(5, "the arena wall (wall[2])"),
            hit(6, "unmapped obstacle `u3`"),
            r(7, "stuck", None),
            r(8, "off-goal", None),
            r(9, "timeout", None),
            r(10, "no-path", None),
        ];
        let t = ClassTable::of(&Report::from_results(1, results, 0.0));
        assert_eq!(t.scenes, 10);
        assert_eq!(t.reached, 1);
        assert_eq!(
            [
                t.collided_known,
                t.collided_unmapped,
                t.collided_moving,
                t.collided_wall
            ],
            [1, 2, 1, 1]
        );
        assert_eq!([t.stuck, t.off_goal, t.timeout, t.other], [1, 1, 1, 1]);
    }

    #[test]
    fn default_class_results_serialize_as_before_classes() {
        let rooms = r(1, "reached", None);
        let json = serde_json::to_string(&rooms).unwrap();
        assert!(!json.contains("class"), "{json}");
        let barn = SceneResult {
            class: SceneClass::Barn,
            ..rooms
        };
        let json = serde_json::to_string(&barn).unwrap();
        assert!(json.starts_with(r#"{"class":"barn","#), "{json}");
        let back: SceneResult = serde_json::from_str(&json).unwrap();
        assert_eq!(back, barn);
    }

    #[test]
    fn shards_merged_in_any_order_give_the_same_report() {
        let all = vec![
            r(10, "reached", None),
            r(11, "stuck", None),
            r(12, "reached", None),
            r(13, "collided", Some("rear")),
        ];
        let whole = Report::from_results(10, all.clone(), 0.0);
        let mut shuffled = all[2..].to_vec();
        shuffled.extend_from_slice(&all[..2]);
        assert_eq!(Report::from_results(10, shuffled, 0.0), whole);
        assert_eq!(whole.reached, 2);
        assert_eq!(whole.scenes_with_collisions, 1);
        assert_eq!(whole.time_s.as_ref().unwrap().mean, 11.0);
        assert_eq!(
            whole.failures.iter().map(|f| f.seed).collect::<Vec<_>>(),
            [11, 13]
        );
    }

    #[test]
    fn a_range_runs_the_same_scenes_as_the_whole_campaign() {
        let c = Campaign::new(7, 4);
        let whole = c.run(|_| {}).unwrap();
        let mut parts = c.run_range(2..4, |_| {});
        parts.extend(c.run_range(0..2, |_| {}));
        let merged = Report::from_results(7, parts, whole.wall_s);
        // As JSON: a failed scene's goal error is NaN, which is never equal.
        let json = |r: &Report| serde_json::to_string(r).unwrap();
        assert_eq!(json(&merged), json(&whole));
    }
}
