//! `fuzzynav campaign`: many random scenes of one class or several (default
//! `rooms`), each driven to the end, in parallel
//! (`fuzzynav_mission::campaign`); success rate, collisions, time and
//! deviation statistics, every failure named with the seed that replays it
//! (`fuzzynav run --campaign-seed S --class C`), and with `--class` a table
//! of how each class's scenes ended.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};

use fuzzynav_mission::campaign::{Campaign, ClassTable, Report, SceneClass, Stats};

/// Arguments of this subcommand.
#[derive(clap::Args)]
pub struct CampaignArgs {
    /// Number of random scenes.
    #[arg(long, default_value_t = 100)]
    pub n: u64,
    /// Campaign seed: scene i uses scene seed `S + i`.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Scene class: rooms (the default), open, corridors, shapes, clutter,
    /// moving, barn, long; a comma-separated list, or `all`. With it, a table of
    /// how each class's scenes ended follows the reports.
    #[arg(long, value_name = "NAME|all")]
    pub class: Option<String>,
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
    /// Which system drives the robot: `thesis` or `fuzzynav` (the default).
    #[arg(long, value_name = "thesis|fuzzynav", default_value = "fuzzynav")]
    pub profile: fuzzynav_nav::Profile,
    /// Exactly the profile minus the footprint guard (as `run --no-guard`).
    #[arg(long)]
    pub no_guard: bool,
    /// Map matching on (as `run --map-matching`).
    #[arg(long, conflicts_with = "no_map_matching")]
    pub map_matching: bool,
    /// Exactly the profile minus map matching (as `run --no-map-matching`).
    #[arg(long)]
    pub no_map_matching: bool,
}

/// Run the subcommand.
pub fn run(args: CampaignArgs) -> anyhow::Result<()> {
    anyhow::ensure!(args.n > 0, "--n must be at least 1");
    let classes = match &args.class {
        Some(c) => SceneClass::parse_list(c).map_err(|e| anyhow::anyhow!("--class: {e}"))?,
        None => vec![SceneClass::default()],
    };
    let mut campaign = Campaign {
        class: classes[0],
        seed: args.seed,
        scenes: args.n,
        pilot: fuzzynav_mission::load_pilot(args.controller.as_deref())?,
        guard: !args.no_guard,
        profile: args.profile,
        map_matching: super::map_matching_choice(args.map_matching, args.no_map_matching),
        jobs: args.jobs,
    };
    let bar = if args.quiet || args.json {
        indicatif::ProgressBar::hidden()
    } else {
        let bar = indicatif::ProgressBar::new(args.n * classes.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} scenes, {msg} failed, {elapsed} (eta {eta})",
            )
            .expect("valid template"),
        );
        bar
    };
    let failures = AtomicU64::new(0);
    let mut reports = Vec::new();
    for &class in &classes {
        campaign.class = class;
        reports.push(campaign.run(|r| {
            if !r.reached {
                let f = failures.fetch_add(1, Ordering::Relaxed) + 1;
                bar.set_message(f.to_string());
            }
            bar.inc(1);
        })?);
    }
    bar.finish_and_clear();
    let tables: Vec<ClassTable> = reports.iter().map(ClassTable::of).collect();
    match (args.class.is_some(), args.json) {
        (false, true) => println!("{}", serde_json::to_string_pretty(&reports[0])?),
        (false, false) => print_report(&reports[0]),
        (true, true) => {
            let json = serde_json::json!({ "classes": tables, "reports": reports });
            println!("{}", serde_json::to_string_pretty(&json)?);
        }
        (true, false) => {
            for r in &reports {
                println!("class {}:", r.class);
                print_report(r);
                println!();
            }
            print_tables(&tables);
        }
    }
    Ok(())
}

fn print_tables(tables: &[ClassTable]) {
    println!(
        "{:<10} {:>6} {:>15} {:>6} {:>8} {:>6} {:>5} {:>6} {:>8} {:>7} {:>6} {:>8}",
        "class",
        "scenes",
        "reached",
        "known",
        "unmapped",
        "moving",
        "wall",
        "stuck",
        "off-goal",
        "timeout",
        "other",
        "wall s"
    );
    println!(
        "{:<10} {:>6} {:>15} {:-^29} {:>6} {:>8} {:>7}",
        "", "", "", " collided ", "", "", ""
    );
    for t in tables {
        let pct = 100.0 * t.reached as f64 / t.scenes.max(1) as f64;
        println!(
            "{:<10} {:>6} {:>15} {:>6} {:>8} {:>6} {:>5} {:>6} {:>8} {:>7} {:>6} {:>8.1}",
            t.class.name(),
            t.scenes,
            format!("{} ({pct:.1} %)", t.reached),
            t.collided_known,
            t.collided_unmapped,
            t.collided_moving,
            t.collided_wall,
            t.stuck,
            t.off_goal,
            t.timeout,
            t.other,
            t.wall_s
        );
    }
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
        let class = if r.class.is_default() {
            String::new()
        } else {
            format!(" --class {}", r.class)
        };
        println!("failures (replay with `fuzzynav run --campaign-seed SEED{class}`):");
        for f in &r.failures {
            println!("  seed {:>8}  {:<10} {}", f.seed, f.outcome, f.cause);
        }
    }
}
