//! The BARN benchmark (Perille et al. 2020) driven end to end: every world
//! of a folder converted to a scenario ([`fuzzynav_world::barn`]), run
//! with the fuzzy pilot, and scored as the BARN Challenge scores a run.
//!
//! **Scoring.** A run succeeds when the robot ends within the (scaled)
//! success radius of the goal with no collision, within the (scaled) time
//! limit; its metric is `success · T_opt / clip(T, 2·T_opt, 8·T_opt)` with
//! `T_opt = reference_length / v_max`, at most 0.5. Times scale as the
//! README says: the challenge's 100 s becomes `100 · s · 2 / v_max`
//! seconds for our robot (`v_max` = the Tag's top speed), so a world at
//! scale `s` gives the Tag the time the Jackal had.
//!
//! **Maps.** With [`BarnMap::Known`] the cylinders are on the map and the
//! path is planned round them; with [`BarnMap::Unknown`] the robot plans
//! on an empty arena and re-plans from its sonar local map
//! ([`Mission::enable_replanning`]) — the challenge's setting.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use fuzzynav_hal::constants::MAX_SPEED;
use fuzzynav_nav::Pilot;
use fuzzynav_world::barn::{BarnMap, BarnOptions, BarnWorld};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::{Mission, MissionOptions, Outcome};

/// The challenge's time limit at scale 1 for the Jackal (2 m/s), seconds.
pub const CHALLENGE_TIME_LIMIT: f64 = 100.0;
/// The Jackal's top speed, m/s: times scale by `s · JACKAL_SPEED / v_max`.
pub const JACKAL_SPEED: f64 = 2.0;

/// How to run the benchmark.
#[derive(Debug, Clone)]
pub struct BarnBench {
    /// Folder of `world_NNN.json` files.
    pub dir: PathBuf,
    /// Scale of every length (1: as published; 0.605: the Tag's width in
    /// the Jackal's proportion to the gaps).
    pub scale: f64,
    /// Cylinders on the map, or found by sonar alone.
    pub map: BarnMap,
    /// Runs per world (simulator seeds `seed + run`).
    pub runs: u32,
    /// Seed of the first run.
    pub seed: u64,
    /// The pilot.
    pub pilot: Pilot,
    /// Which system drives the robot (`--profile`); the thesis profile
    /// never re-plans, also on an unknown map.
    pub profile: fuzzynav_nav::Profile,
    /// Keep the trajectories of failed runs (for the contact sheet).
    pub keep_failures: bool,
    /// Only this many worlds, evenly spaced through the folder's file-name
    /// order (easy and hard alike: BARN orders worlds by difficulty).
    pub sample: Option<usize>,
}

/// How one run ended, in the challenge's terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BarnStatus {
    /// Ended within the success radius, no collision, in time.
    Success,
    /// Touched a cylinder (or anything else).
    Collision,
    /// Not at the goal when the time ran out (or given up as stuck).
    Timeout,
    /// No path could be planned on the map.
    NoPath,
}

impl BarnStatus {
    /// The status as a word.
    pub fn name(self) -> &'static str {
        match self {
            BarnStatus::Success => "success",
            BarnStatus::Collision => "collision",
            BarnStatus::Timeout => "timeout",
            BarnStatus::NoPath => "no-path",
        }
    }
}

/// One run of one world (read back from its JSON when shards that ran
/// elsewhere are merged).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BarnRun {
    /// BARN's world index.
    pub world: u32,
    /// Run number (0-based).
    pub run: u32,
    /// The challenge's outcome.
    pub status: BarnStatus,
    /// The mission's own outcome (reached, stuck, collided, …).
    pub outcome: String,
    /// One sentence on what happened.
    pub cause: String,
    /// Simulated time, seconds.
    pub time_s: f64,
    /// `T_opt`, seconds.
    pub optimal_time_s: f64,
    /// The challenge's metric (0 … 0.5).
    pub metric: f64,
    /// True distance from the goal at the end, metres.
    pub goal_error_m: f64,
    /// Re-plannings made (unknown map).
    pub replans: usize,
    /// The run figure (SVG) of a failed run, when asked for.
    #[serde(skip)]
    pub figure: Option<String>,
}

/// The challenge's metric of one run.
pub fn metric(success: bool, time_s: f64, optimal_time_s: f64) -> f64 {
    if !success || optimal_time_s.is_nan() || optimal_time_s <= 0.0 {
        return 0.0;
    }
    optimal_time_s / time_s.clamp(2.0 * optimal_time_s, 8.0 * optimal_time_s)
}

/// The time limit of a world at scale `scale` for the Tag robot, seconds.
pub fn time_limit(scale: f64) -> f64 {
    CHALLENGE_TIME_LIMIT * scale * JACKAL_SPEED / MAX_SPEED
}

/// The world files of `dir`, sorted by name.
pub fn world_files(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let entries = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read the BARN folder {}", dir.display()))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    if files.is_empty() {
        bail!(
            "{}: no BARN world files (world_NNN.json) in this folder",
            dir.display()
        );
    }
    Ok(files)
}

/// `n` of `files`, evenly spaced (the first always among them); all of
/// them when `n` is `None` or not smaller.
pub fn sample<T>(files: Vec<T>, n: Option<usize>) -> Vec<T> {
    match n {
        Some(n) if n < files.len() => {
            let len = files.len();
            let picks: Vec<usize> = (0..n).map(|i| i * len / n).collect();
            files
                .into_iter()
                .enumerate()
                .filter(|(i, _)| picks.binary_search(i).is_ok())
                .map(|(_, f)| f)
                .collect()
        }
        _ => files,
    }
}

/// Run `world` once with simulator seed `seed`.
pub fn run_world(world: &BarnWorld, run: u32, seed: u64, bench: &BarnBench) -> BarnRun {
    let optimal_time_s = world.reference_length / MAX_SPEED;
    let limit = time_limit(world.scale);
    let result = |status, outcome: &str, cause: String, time_s, goal_error_m, replans| BarnRun {
        world: world.index,
        run,
        status,
        outcome: outcome.to_string(),
        cause,
        time_s,
        optimal_time_s,
        metric: metric(status == BarnStatus::Success, time_s, optimal_time_s),
        goal_error_m,
        replans,
        figure: None,
    };
    let options = MissionOptions {
        seed: Some(seed),
        max_time_s: Some(limit),
        // The challenge waits out its whole limit; so does a robot that
        // may still find its way.
        stuck_after_s: limit,
        record: bench.keep_failures,
        profile: Some(bench.profile),
        settings: None,
        guard: true,
        // Enabled below for an unknown map, where a failure to set it up
        // is scored as no path.
        replan: false,
        map_matching: None,
    };
    let name = format!("BARN world {} (scale {})", world.index, world.scale);
    let no_path = |e: anyhow::Error| {
        result(
            BarnStatus::NoPath,
            "no-path",
            format!("{e:#}"),
            0.0,
            f64::NAN,
            0,
        )
    };
    let mut m = match Mission::new(&world.scenario, &name, bench.pilot.clone(), options) {
        Ok(m) => m,
        Err(e) => return no_path(e),
    };
    let may_replan = fuzzynav_nav::ProfileSettings::of(bench.profile).replanning;
    if bench.map == BarnMap::Unknown && may_replan {
        if let Err(e) = m.enable_replanning() {
            return no_path(e);
        }
    }
    while !m.finished() {
        // The challenge counts a run that ends near the goal, whether or
        // not the robot itself believes it has arrived.
        if m.step().is_err() {
            break;
        }
    }
    let s = m.summary();
    let status = match (&s.outcome, s.collisions) {
        (Outcome::Collided { .. }, _) | (_, 1..) => BarnStatus::Collision,
        _ if s.goal_error_m <= world.success_radius => BarnStatus::Success,
        _ => BarnStatus::Timeout,
    };
    let mut r = result(
        status,
        s.outcome.name(),
        s.outcome.describe(),
        s.time_s,
        s.goal_error_m,
        m.replan_events().len(),
    );
    if bench.keep_failures && status != BarnStatus::Success {
        r.figure = Some(crate::run_svg(&m));
    }
    r
}

/// Tallies of a set of runs.
#[derive(Debug, Clone, Serialize)]
pub struct BarnSummary {
    /// Worlds run.
    pub worlds: usize,
    /// Runs in all.
    pub runs: usize,
    /// Scale.
    pub scale: f64,
    /// "known" or "unknown".
    pub map: &'static str,
    /// Share of runs that succeeded.
    pub success: f64,
    /// Share that collided.
    pub collision: f64,
    /// Share that timed out (or were given up).
    pub timeout: f64,
    /// Share with no path on the map.
    pub no_path: f64,
    /// Mean time of the successful runs, seconds.
    pub mean_time_s: f64,
    /// The challenge's score: the mean over worlds of the mean metric.
    pub metric: f64,
    /// The time limit used, seconds.
    pub time_limit_s: f64,
}

impl BarnSummary {
    /// Summarise `runs` of the benchmark `bench`.
    pub fn of(runs: &[BarnRun], bench: &BarnBench) -> BarnSummary {
        let n = runs.len().max(1) as f64;
        let share = |s: BarnStatus| runs.iter().filter(|r| r.status == s).count() as f64 / n;
        let ok: Vec<f64> = runs
            .iter()
            .filter(|r| r.status == BarnStatus::Success)
            .map(|r| r.time_s)
            .collect();
        let mut worlds: Vec<u32> = runs.iter().map(|r| r.world).collect();
        worlds.sort_unstable();
        worlds.dedup();
        let per_world: Vec<f64> = worlds
            .iter()
            .map(|w| {
                let m: Vec<f64> = runs
                    .iter()
                    .filter(|r| r.world == *w)
                    .map(|r| r.metric)
                    .collect();
                m.iter().sum::<f64>() / m.len() as f64
            })
            .collect();
        BarnSummary {
            worlds: worlds.len(),
            runs: runs.len(),
            scale: bench.scale,
            map: match bench.map {
                BarnMap::Known => "known",
                BarnMap::Unknown => "unknown",
            },
            success: share(BarnStatus::Success),
            collision: share(BarnStatus::Collision),
            timeout: share(BarnStatus::Timeout),
            no_path: share(BarnStatus::NoPath),
            mean_time_s: if ok.is_empty() {
                f64::NAN
            } else {
                ok.iter().sum::<f64>() / ok.len() as f64
            },
            metric: if per_world.is_empty() {
                0.0
            } else {
                per_world.iter().sum::<f64>() / per_world.len() as f64
            },
            time_limit_s: time_limit(bench.scale),
        }
    }
}

impl BarnBench {
    /// Convert every world of [`BarnBench::dir`] (failing on the first bad
    /// file, before anything runs), then run them all on the calling rayon
    /// pool, calling `each` as runs end; results in world and run order.
    pub fn run(&self, each: &(dyn Fn(&BarnRun) + Sync)) -> anyhow::Result<Vec<BarnRun>> {
        let worlds = self.load_worlds()?;
        let jobs = self.jobs(worlds.len());
        Ok(self.run_jobs(&worlds, 0..jobs, each))
    }

    /// Check the settings, then read and convert the worlds this bench runs
    /// ([`BarnBench::sample`] of the folder), failing on the first bad file.
    pub fn load_worlds(&self) -> anyhow::Result<Vec<BarnWorld>> {
        self.check()?;
        let options = self.options();
        sample(world_files(&self.dir)?, self.sample)
            .iter()
            .map(|f| BarnWorld::load(f, &options).map_err(anyhow::Error::from))
            .collect()
    }

    /// Convert the worlds given as `(source name, JSON text)` pairs, as
    /// [`BarnBench::load_worlds`] converts files: for a shard that runs
    /// where the folder is not (a worker of a cluster).
    pub fn worlds_from_texts(&self, texts: &[(String, String)]) -> anyhow::Result<Vec<BarnWorld>> {
        self.check()?;
        let options = self.options();
        texts
            .iter()
            .map(|(name, text)| {
                BarnWorld::from_json_str(text, name, &options).map_err(anyhow::Error::from)
            })
            .collect()
    }

    /// How many runs `worlds` worlds make: [`BarnBench::runs`] each. Job `j`
    /// is run `j % runs` of world `j / runs`.
    pub fn jobs(&self, worlds: usize) -> usize {
        worlds * self.runs as usize
    }

    /// Run jobs `range` of `worlds` (see [`BarnBench::jobs`]) on the calling
    /// rayon pool, calling `each` as runs end; results in job order. Each
    /// run is a pure function of its world, run number and seed, so a
    /// bench split into contiguous ranges — threads here, processes or
    /// machines elsewhere — and concatenated gives the same runs as one.
    pub fn run_jobs(
        &self,
        worlds: &[BarnWorld],
        range: std::ops::Range<usize>,
        each: &(dyn Fn(&BarnRun) + Sync),
    ) -> Vec<BarnRun> {
        let runs = self.runs.max(1) as usize;
        let end = range.end.min(worlds.len() * runs);
        (range.start.min(end)..end)
            .into_par_iter()
            .map(|j| {
                let (w, r) = (j / runs, (j % runs) as u32);
                let run = run_world(&worlds[w], r, self.seed.wrapping_add(u64::from(r)), self);
                each(&run);
                run
            })
            .collect()
    }

    fn check(&self) -> anyhow::Result<()> {
        if !(self.scale.is_finite() && self.scale > 0.0 && self.scale <= 10.0) {
            bail!("--scale must be in (0, 10], got {}", self.scale);
        }
        if self.runs == 0 {
            bail!("--runs must be at least 1");
        }
        if self.sample == Some(0) {
            bail!("--sample must be at least 1");
        }
        Ok(())
    }

    fn options(&self) -> BarnOptions {
        BarnOptions {
            scale: self.scale,
            map: self.map,
        }
    }
}

/// Write one CSV row per run.
pub fn write_csv(runs: &[BarnRun], path: &Path) -> anyhow::Result<()> {
    let mut out = String::from(
        "world,run,status,outcome,time_s,optimal_time_s,metric,goal_error_m,replans,cause\n",
    );
    for r in runs {
        out += &format!(
            "{},{},{},{},{:.1},{:.2},{:.4},{:.3},{},\"{}\"\n",
            r.world,
            r.run,
            r.status.name(),
            r.outcome,
            r.time_s,
            r.optimal_time_s,
            r.metric,
            r.goal_error_m,
            r.replans,
            r.cause.replace('"', "'")
        );
    }
    std::fs::write(path, out).with_context(|| format!("cannot write {}", path.display()))
}

/// The failed runs' figures side by side (at most `max` of them), as SVG.
pub fn contact_sheet(runs: &[BarnRun], max: usize) -> Option<String> {
    let panels: Vec<String> = runs
        .iter()
        .filter_map(|r| r.figure.clone())
        .take(max)
        .collect();
    (!panels.is_empty()).then(|| fuzzynav_figure::plan::side_by_side(&panels, 5))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_metric_is_the_challenges() {
        // T_opt = 10 s: fastest credited time 20 s (0.5), slowest 80 s.
        assert_eq!(metric(true, 5.0, 10.0), 0.5);
        assert_eq!(metric(true, 40.0, 10.0), 0.25);
        assert_eq!(metric(true, 500.0, 10.0), 0.125);
        assert_eq!(metric(false, 20.0, 10.0), 0.0);
    }

    #[test]
    fn a_sample_spreads_over_the_whole_folder() {
        let all: Vec<u32> = (0..250).collect();
        let s = sample(all.clone(), Some(30));
        assert_eq!(s.len(), 30);
        assert_eq!(s[0], 0);
        assert!(*s.last().unwrap() >= 240, "{s:?}");
        assert_eq!(sample(all.clone(), None), all);
        assert_eq!(sample(all.clone(), Some(300)), all);
    }

    #[test]
    fn times_scale_with_the_world_and_the_robot() {
        // At scale 1 the Tag (0.28 m/s) gets 100 s × 2 / 0.28.
        assert!((time_limit(1.0) - 714.285_714).abs() < 1e-3);
        assert!((time_limit(0.5) - time_limit(1.0) / 2.0).abs() < 1e-9);
    }

    fn tiny_world(dir: &Path) {
        // A pen of cylinders open to the north, one cylinder on the way.
        let mut cyl = Vec::new();
        for i in 0..8 {
            cyl.push(format!("[{:.3}, 0.0]", -3.0 + 0.15 * i as f64));
        }
        cyl.push("[-2.0, 6.0]".to_string());
        let json = format!(
            r#"{{"world": 3, "radius": 0.075, "cylinders": [{}],
               "start": [-2, 3, 90], "goal": [-2, 13],
               "reference_path": [[-2, 3], [-2, 13]], "reference_length_m": 10.0}}"#,
            cyl.join(", ")
        );
        std::fs::create_dir_all(dir).unwrap();
        std::fs::write(dir.join("world_003.json"), json).unwrap();
    }

    fn bench(dir: PathBuf, map: BarnMap) -> BarnBench {
        BarnBench {
            dir,
            scale: 0.5,
            map,
            runs: 1,
            seed: 1,
            pilot: Pilot::thesis(),
            profile: fuzzynav_nav::Profile::Fuzzynav,
            keep_failures: true,
            sample: None,
        }
    }

    #[test]
    fn an_open_world_is_driven_and_scored() {
        let dir = std::env::temp_dir().join(format!("fuzzynav-barn-{}", std::process::id()));
        tiny_world(&dir);
        let b = bench(dir.clone(), BarnMap::Known);
        let runs = b.run(&|_| {}).unwrap();
        assert_eq!(runs.len(), 1);
        let r = &runs[0];
        assert_eq!(r.status, BarnStatus::Success, "{}", r.cause);
        assert!(r.metric > 0.0 && r.metric <= 0.5);
        let s = BarnSummary::of(&runs, &b);
        assert_eq!(s.success, 1.0);
        assert_eq!(s.worlds, 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn job_ranges_run_the_same_runs_as_the_whole_bench() {
        let dir = std::env::temp_dir().join(format!("fuzzynav-barn-jobs-{}", std::process::id()));
        tiny_world(&dir);
        let mut b = bench(dir.clone(), BarnMap::Known);
        b.runs = 3;
        b.keep_failures = false;
        let whole = b.run(&|_| {}).unwrap();
        let worlds = b.load_worlds().unwrap();
        assert_eq!(b.jobs(worlds.len()), 3);
        let mut parts = b.run_jobs(&worlds, 0..1, &|_| {});
        parts.extend(b.run_jobs(&worlds, 1..9, &|_| {}));
        let key = |r: &BarnRun| {
            (
                r.world,
                r.run,
                r.status,
                r.time_s.to_bits(),
                r.cause.clone(),
            )
        };
        assert_eq!(
            parts.iter().map(key).collect::<Vec<_>>(),
            whole.iter().map(key).collect::<Vec<_>>()
        );
        assert_eq!(whole.iter().map(|r| r.run).collect::<Vec<_>>(), [0, 1, 2]);
        let text = std::fs::read_to_string(dir.join("world_003.json")).unwrap();
        let from_text = b
            .worlds_from_texts(&[("world_003.json".into(), text)])
            .unwrap();
        let again = b.run_jobs(&from_text, 0..3, &|_| {});
        assert_eq!(
            again.iter().map(key).collect::<Vec<_>>(),
            whole.iter().map(key).collect::<Vec<_>>()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_folder_without_worlds_is_one_clear_error() {
        let dir = std::env::temp_dir().join(format!("fuzzynav-barn-empty-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let e = bench(dir.clone(), BarnMap::Known).run(&|_| {}).unwrap_err();
        assert!(e.to_string().contains("no BARN world files"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
