//! `fuzzynav bench barn DIR`: the BARN benchmark's worlds driven end to end
//! (`fuzzynav_mission::barn`) and scored as the BARN Challenge scores them;
//! a per-run CSV and a contact sheet of the failed runs.

use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

use fuzzynav_mission::barn::{contact_sheet, write_csv, BarnBench, BarnStatus, BarnSummary};
use fuzzynav_world::barn::BarnMap;

/// Which map the robot is given.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum MapArg {
    /// Cylinders on the planner's map.
    Known,
    /// No map: sonar, local map and re-planning.
    Unknown,
}

/// Arguments of `bench barn`.
#[derive(clap::Args)]
pub struct BarnArgs {
    /// Folder of BARN world files (`world_NNN.json`).
    pub dir: PathBuf,
    /// Scale of every length (0.605: the Tag's width in the Jackal's
    /// proportion to the gaps).
    #[arg(long, default_value_t = 1.0)]
    pub scale: f64,
    /// Known map, or none (sonar only, re-planning).
    #[arg(long, value_enum, default_value = "known")]
    pub map: MapArg,
    /// Runs per world.
    #[arg(long, default_value_t = 1)]
    pub runs: u32,
    /// Simulator seed of the first run.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads (default: one per core).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Only N worlds, evenly spaced through the folder (BARN orders its
    /// worlds by difficulty, so a sample holds easy and hard ones).
    #[arg(long, value_name = "N")]
    pub sample: Option<usize>,
    /// Print one JSON object (summary and runs) instead of text.
    #[arg(long)]
    pub json: bool,
    /// Folder for `barn.csv` and `failures.png` (the failed runs).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Folder with tracing.fcl, avoidance.fcl and weight.fcl instead of the
    /// built-in thesis controllers.
    #[arg(long, value_name = "DIR")]
    pub controller: Option<PathBuf>,
    /// Which system drives the robot: `thesis` (never re-plans, also with
    /// no map) or `fuzzynav` (the default).
    #[arg(long, value_name = "thesis|fuzzynav", default_value = "fuzzynav")]
    pub profile: fuzzynav_nav::Profile,
}

/// Run `bench barn`.
pub fn run_barn(a: BarnArgs) -> anyhow::Result<()> {
    if let Some(out) = &a.out {
        fuzzynav_figure::files::check_out_dir(out, "--out")?;
    }
    let bench = BarnBench {
        dir: a.dir.clone(),
        scale: a.scale,
        map: match a.map {
            MapArg::Known => BarnMap::Known,
            MapArg::Unknown => BarnMap::Unknown,
        },
        runs: a.runs,
        seed: a.seed,
        pilot: fuzzynav_mission::load_pilot(a.controller.as_deref())?,
        profile: a.profile,
        keep_failures: a.out.is_some(),
        sample: a.sample,
    };
    let pool = fuzzynav_mission::campaign::thread_pool(a.jobs, usize::MAX)?;
    let done = AtomicU64::new(0);
    let quiet = a.json;
    let started = std::time::Instant::now();
    let runs = pool.install(|| {
        bench.run(&|r| {
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            if !quiet && r.status != BarnStatus::Success {
                eprintln!(
                    "  world {:>3} run {}: {:<9} {}",
                    r.world,
                    r.run,
                    r.status.name(),
                    r.cause
                );
            }
            if !quiet && n % 50 == 0 {
                eprintln!("  {n} runs done");
            }
        })
    })?;
    let wall_s = started.elapsed().as_secs_f64();
    let s = BarnSummary::of(&runs, &bench);
    if let Some(out) = &a.out {
        std::fs::create_dir_all(out)?;
        write_csv(&runs, &out.join("barn.csv"))?;
        if let Some(svg) = contact_sheet(&runs, 40) {
            fuzzynav_figure::save::save(&svg, &out.join("failures.png"))?;
        }
    }
    if a.json {
        let v = serde_json::json!({"summary": s, "wall_s": wall_s, "runs": runs});
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!(
        "BARN, {} worlds × {} runs, scale {}, {} map: success {:.1} %, collision {:.1} %, timeout {:.1} %, no path {:.1} %",
        s.worlds,
        a.runs,
        s.scale,
        s.map,
        100.0 * s.success,
        100.0 * s.collision,
        100.0 * s.timeout,
        100.0 * s.no_path
    );
    println!(
        "  metric {:.4} (published move_base + DWA baseline: 0.1693), mean time {:.1} s of {:.0} s allowed, {:.1} s wall",
        s.metric, s.mean_time_s, s.time_limit_s, wall_s
    );
    Ok(())
}
