//! `fuzzynav campaign`: many random rooms, each driven to the end, in
//! parallel; success rate, collisions, time and deviation statistics, and
//! every failure named with the seed that replays it
//! (`fuzzynav run --campaign-seed S`).

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::Context;
use rayon::prelude::*;
use serde::Serialize;

use crate::mission::{self, Mission, MissionOptions};

/// Arguments of this subcommand.
#[derive(clap::Args)]
pub struct CampaignArgs {
    /// Number of random scenes.
    #[arg(long, default_value_t = 100)]
    pub n: u64,
    /// Campaign seed: scene i uses scene seed `S + i`.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads (default: one per core).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// Folder with tracing.fcl, avoidance.fcl and weight.fcl to use instead
    /// of the built-in thesis controllers.
    #[arg(long, value_name = "DIR")]
    pub controller: Option<std::path::PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// The thesis's pilot alone: no footprint guard, no remembered
    /// infrared contacts, no infrared reflex (as `run --no-guard`).
    #[arg(long)]
    pub no_guard: bool,
}

/// The result of one scene.
#[derive(Debug, Clone, Serialize)]
pub struct SceneResult {
    /// Scene seed (replay with `fuzzynav run --campaign-seed`).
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

/// Summary statistics of a series.
#[derive(Debug, Clone, Serialize)]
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
    fn of(mut v: Vec<f64>) -> Option<Stats> {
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
#[derive(Debug, Clone, Serialize)]
pub struct Report {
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

/// Run one scene of a campaign (also what `run --campaign-seed` replays).
pub fn run_scene(seed: u64, pilot: &fuzzynav_nav::Pilot, guard: bool) -> SceneResult {
    let failed = |outcome: &str, cause: String| SceneResult {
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
    let scenario = match scene(seed) {
        Ok(s) => s,
        Err(e) => return failed("invalid-scene", format!("{e:#}")),
    };
    let name = format!("campaign-{seed}");
    let options = MissionOptions {
        record: false,
        guard,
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
            crate::mission::Outcome::Collided { part, .. } => Some(part.clone()),
            _ => None,
        },
    }
}

/// Most worker threads `--jobs` may ask for (each is a whole simulation).
const MAX_JOBS: usize = 1024;

/// Run the subcommand.
pub fn run(args: CampaignArgs) -> anyhow::Result<()> {
    anyhow::ensure!(args.n > 0, "--n must be at least 1");
    let pilot = mission::load_pilot(args.controller.as_deref())?;
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(j) = args.jobs {
            anyhow::ensure!(
                (1..=MAX_JOBS).contains(&j),
                "--jobs must be between 1 and {MAX_JOBS} (got {j})"
            );
            // More threads than scenes would only start idle threads.
            b = b.num_threads(j.min(usize::try_from(args.n).unwrap_or(usize::MAX)));
        }
        b.build().context("cannot start the worker threads")?
    };
    let bar = if args.quiet || args.json {
        indicatif::ProgressBar::hidden()
    } else {
        let bar = indicatif::ProgressBar::new(args.n);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} scenes, {msg} failed, {elapsed} (eta {eta})",
            )
            .expect("valid template"),
        );
        bar
    };
    let failures = AtomicU64::new(0);
    let started = std::time::Instant::now();
    let mut results: Vec<SceneResult> = pool.install(|| {
        (0..args.n)
            .into_par_iter()
            .map(|i| {
                let r = run_scene(args.seed.wrapping_add(i), &pilot, !args.no_guard);
                if !r.reached {
                    let f = failures.fetch_add(1, Ordering::Relaxed) + 1;
                    bar.set_message(f.to_string());
                }
                bar.inc(1);
                r
            })
            .collect()
    });
    bar.finish_and_clear();
    results.sort_by_key(|r| r.seed);
    let wall_s = started.elapsed().as_secs_f64();

    let ok: Vec<&SceneResult> = results.iter().filter(|r| r.reached).collect();
    let pick = |f: fn(&SceneResult) -> f64| Stats::of(ok.iter().map(|r| f(r)).collect());
    let failures: Vec<SceneResult> = results.iter().filter(|r| !r.reached).cloned().collect();
    let (failures_by_outcome, collisions_by_part) = tally(&failures);
    let report = Report {
        scenes: args.n,
        seed: args.seed,
        reached: ok.len() as u64,
        success_rate: ok.len() as f64 / args.n as f64,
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
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_report(&report);
    }
    Ok(())
}

fn print_report(r: &Report) {
    println!(
        "{} scenes (seed {}): {} reached ({:.1} %), {} with collisions ({} collisions), {:.1} s wall",
        r.scenes,
        r.seed,
        r.reached,
        100.0 * r.success_rate,
        r.scenes_with_collisions,
        r.collisions,
        r.wall_s
    );
    let row = |name: &str, s: &Option<Stats>, unit: &str| {
        if let Some(s) = s {
            println!(
                "  {name:<24} mean {:>8.3}  median {:>8.3}  p95 {:>8.3}  max {:>8.3} {unit}",
                s.mean, s.median, s.p95, s.max
            );
        }
    };
    row("time to goal", &r.time_s, "s");
    row("max deviation", &r.max_deviation_m, "m");
    row("mean deviation", &r.mean_deviation_m, "m");
    row("final odometry error", &r.final_odometry_error_m, "m");
    row("true goal error", &r.goal_error_m, "m");
    if !r.failures.is_empty() {
        let list = |m: &BTreeMap<String, u64>| {
            m.iter()
                .map(|(k, n)| format!("{k} {n}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        println!(
            "  failures                 {}",
            list(&r.failures_by_outcome)
        );
        if !r.collisions_by_part.is_empty() {
            println!("  collisions, touched at   {}", list(&r.collisions_by_part));
        }
        println!("failures (replay with `fuzzynav run --campaign-seed SEED`):");
        for f in &r.failures {
            println!("  seed {:>8}  {:<10} {}", f.seed, f.outcome, f.cause);
        }
    }
}

// ---------------------------------------------------------------------------
// Random scenes.

/// Smallest gap between an unmapped obstacle and anything else (other
/// obstacles, walls), metres: the passage the pilot needs to go round it on
/// its sonars alone.
pub const UNMAPPED_PASSAGE: f64 = 1.0;
/// Smallest gap between two known obstacles, and between a known obstacle
/// and a wall, metres. The planner would happily use narrower gaps (it
/// needs twice the robot radius plus margins); a three-sonar pilot, whose
/// side pods saturate within 0.62 m, threads them unreliably.
pub const KNOWN_GAP: f64 = 0.9;

/// The random scene of campaign seed `seed`: a room with known obstacles,
/// start on the west side (heading east, as in all the thesis's runs), goal
/// on the east side, and unmapped obstacles put on the planned path with a
/// passage round them. Deterministic: the same seed gives the same scene.
pub fn scene(seed: u64) -> anyhow::Result<fuzzynav_world::Scenario> {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_f022_7a11_0001);
    for attempt in 0..200 {
        if let Some(s) = try_scene(seed, attempt, &mut rng)? {
            return Ok(s);
        }
    }
    anyhow::bail!("campaign seed {seed}: no valid scene in 200 attempts")
}

#[derive(Clone)]
enum Piece {
    Rect {
        c: [f64; 2],
        size: [f64; 2],
        angle: f64,
    },
    Circle {
        c: [f64; 2],
        r: f64,
    },
}

impl Piece {
    fn toml(&self) -> String {
        match self {
            Piece::Rect { c, size, angle } => format!(
                "rectangle = {{ center = [{:.3}, {:.3}], size = [{:.3}, {:.3}], angle = {:.1} }}",
                c[0], c[1], size[0], size[1], angle
            ),
            Piece::Circle { c, r } => {
                format!(
                    "circle = {{ center = [{:.3}, {:.3}], radius = {:.3} }}",
                    c[0], c[1], r
                )
            }
        }
    }
    fn shape(&self) -> fuzzynav_geom::Shape {
        use fuzzynav_geom::{Circle, Polygon, Shape, Vec2};
        match self {
            Piece::Circle { c, r } => {
                Shape::Circle(Circle::new(Vec2::new(c[0], c[1]), *r).expect("r > 0"))
            }
            Piece::Rect { c, size, angle } => {
                let (hw, hh) = (size[0] / 2.0, size[1] / 2.0);
                let a = angle.to_radians();
                let pts: Vec<Vec2> = [(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh)]
                    .iter()
                    .map(|&(x, y)| Vec2::new(c[0], c[1]) + Vec2::new(x, y).rotated(a))
                    .collect();
                Shape::Polygon(Polygon::new(pts).expect("a rectangle"))
            }
        }
    }
}

fn shape_gap(a: &fuzzynav_geom::Shape, b: &fuzzynav_geom::Shape) -> f64 {
    use fuzzynav_geom::ShapeQuery;
    let pa = a.to_polygon(1e-3);
    let pb = b.to_polygon(1e-3);
    let ab = pa
        .vertices()
        .iter()
        .map(|&v| b.distance_to_point(v))
        .fold(f64::INFINITY, f64::min);
    let ba = pb
        .vertices()
        .iter()
        .map(|&v| a.distance_to_point(v))
        .fold(f64::INFINITY, f64::min);
    ab.min(ba)
}

fn wall_gap(shape: &fuzzynav_geom::Shape, w: f64, h: f64) -> f64 {
    let bb = fuzzynav_geom::ShapeQuery::bounding_box(shape);
    bb.min.x.min(bb.min.y).min(w - bb.max.x).min(h - bb.max.y)
}

fn random_piece(rng: &mut impl rand::Rng, c: [f64; 2], small: bool) -> Piece {
    if rng.gen_bool(0.35) {
        let r = if small {
            rng.gen_range(0.1..0.25)
        } else {
            rng.gen_range(0.15..0.45)
        };
        Piece::Circle { c, r }
    } else {
        let (lo, hi) = if small { (0.2, 0.5) } else { (0.3, 1.4) };
        Piece::Rect {
            c,
            size: [rng.gen_range(lo..hi), rng.gen_range(lo..hi)],
            angle: rng.gen_range(0.0..90.0),
        }
    }
}

fn scene_text(
    seed: u64,
    w: f64,
    h: f64,
    start: [f64; 2],
    goal: [f64; 2],
    known: &[Piece],
    unmapped: &[Piece],
) -> String {
    // TOML integers are i64: the simulator's seed is the campaign seed's
    // low 63 bits (every u64 campaign seed still names one scene).
    let sim_seed = seed & i64::MAX as u64;
    let mut t = format!(
        "name = \"campaign-{seed}\"\n\
         description = \"Random room of campaign seed {seed} (fuzzynav run --campaign-seed {seed})\"\n\
         seed = {sim_seed}\n\
         goal = [{:.3}, {:.3}]\n\n\
         [arena]\nwidth = {w:.2}\nheight = {h:.2}\n\n\
         [robot]\nstart = {{ x = {:.3}, y = {:.3}, heading = 0 }}\n\n\
         [planner]\nname = \"visibility\"\nmargin = 0.1\n",
        goal[0], goal[1], start[0], start[1]
    );
    for (i, k) in known.iter().enumerate() {
        t += &format!("\n[[known]]\nid = \"k{i}\"\n{}\n", k.toml());
    }
    for (i, u) in unmapped.iter().enumerate() {
        t += &format!("\n[[unmapped]]\nid = \"u{i}\"\n{}\n", u.toml());
    }
    t
}

fn try_scene(
    seed: u64,
    attempt: u32,
    rng: &mut rand_chacha::ChaCha8Rng,
) -> anyhow::Result<Option<fuzzynav_world::Scenario>> {
    use fuzzynav_geom::Vec2;
    use rand::Rng;
    let w = rng.gen_range(7.0..10.0f64);
    let h = rng.gen_range(5.0..7.5f64);
    let start = [1.0, rng.gen_range(1.0..h - 1.0)];
    let goal = [w - 1.0, rng.gen_range(1.0..h - 1.0)];
    let n_known = rng.gen_range(1..=6);
    let mut known: Vec<Piece> = Vec::new();
    for _ in 0..60 {
        if known.len() >= n_known {
            break;
        }
        let c = [rng.gen_range(1.0..w - 1.0), rng.gen_range(0.8..h - 0.8)];
        let p = random_piece(rng, c, false);
        let shape = p.shape();
        let clear_of = |q: [f64; 2]| {
            fuzzynav_geom::ShapeQuery::distance_to_point(&shape, Vec2::new(q[0], q[1])) > 0.9
        };
        if !clear_of(start) || !clear_of(goal) || wall_gap(&shape, w, h) < KNOWN_GAP {
            continue;
        }
        if known
            .iter()
            .any(|k| shape_gap(&k.shape(), &shape) < KNOWN_GAP)
        {
            continue;
        }
        known.push(p);
    }
    let text = scene_text(seed, w, h, start, goal, &known, &[]);
    let Ok(base) = fuzzynav_world::Scenario::from_toml_str(&text, "campaign") else {
        return Ok(None);
    };
    let Ok(space) = crate::mission::plan_space(&base) else {
        return Ok(None);
    };
    let Ok((_, path)) = crate::mission::plan_path(&base, &space) else {
        return Ok(None);
    };
    let length = crate::mission::path_length(&path);
    // Unmapped obstacles on the path, at least 1.8 m from start and goal and
    // 2.5 m apart along it.
    let n_unmapped = rng.gen_range(1..=2);
    let mut unmapped: Vec<Piece> = Vec::new();
    let mut used: Vec<f64> = Vec::new();
    for _ in 0..40 {
        if unmapped.len() >= n_unmapped || length < 4.0 {
            break;
        }
        let s = rng.gen_range(1.8..length - 1.8);
        if used.iter().any(|&u| (u - s).abs() < 2.5) {
            continue;
        }
        let on = crate::mission::point_at(&path, s);
        let off = rng.gen_range(-0.15..0.15);
        let dir = crate::mission::direction_at(&path, s);
        let c = on + dir.perp() * off;
        let p = random_piece(rng, [c.x, c.y], true);
        let shape = p.shape();
        if wall_gap(&shape, w, h) < UNMAPPED_PASSAGE {
            continue;
        }
        if known
            .iter()
            .chain(unmapped.iter())
            .any(|k| shape_gap(&k.shape(), &shape) < UNMAPPED_PASSAGE)
        {
            continue;
        }
        let clear_of = |q: [f64; 2]| {
            fuzzynav_geom::ShapeQuery::distance_to_point(&shape, Vec2::new(q[0], q[1])) > 1.0
        };
        if !clear_of(start) || !clear_of(goal) {
            continue;
        }
        used.push(s);
        unmapped.push(p);
    }
    if unmapped.is_empty() {
        return Ok(None);
    }
    let _ = attempt;
    let text = scene_text(seed, w, h, start, goal, &known, &unmapped);
    match fuzzynav_world::Scenario::from_toml_str(&text, &format!("campaign scene {seed}")) {
        Ok(s) => Ok(Some(s)),
        Err(_) => Ok(None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failures_are_tallied_by_outcome_and_by_the_part_touched() {
        let r = |outcome: &str, part: Option<&str>| SceneResult {
            seed: 1,
            reached: false,
            outcome: outcome.into(),
            cause: String::new(),
            time_s: 0.0,
            collisions: 0,
            max_deviation_m: 0.0,
            mean_deviation_m: 0.0,
            final_odometry_error_m: 0.0,
            goal_error_m: 0.0,
            part: part.map(Into::into),
        };
        let (outcomes, parts) = tally(&[
            r("collided", Some("rear")),
            r("stuck", None),
            r("collided", Some("front-left corner")),
            r("collided", Some("rear")),
        ]);
        assert_eq!(outcomes["collided"], 3);
        assert_eq!(outcomes["stuck"], 1);
        assert_eq!(parts["rear"], 2);
        assert_eq!(parts["front-left corner"], 1);
        assert_eq!(parts.len(), 2);
    }

    #[test]
    fn every_u64_seed_names_a_valid_scene() {
        // Seeds past i64::MAX gave "no valid scene": the scenario's TOML
        // seed cannot hold them.
        for seed in [0, 1, i64::MAX as u64, i64::MAX as u64 + 1, u64::MAX] {
            let s = scene(seed).unwrap_or_else(|e| panic!("seed {seed}: {e:#}"));
            assert_eq!(s.name, format!("campaign-{seed}"));
            assert!(!s.unmapped.is_empty(), "seed {seed}");
        }
        assert_eq!(
            scene(u64::MAX).unwrap().seed,
            scene(i64::MAX as u64).unwrap().seed
        );
    }
}
