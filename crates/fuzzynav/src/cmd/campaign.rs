//! `fuzzynav campaign`: many random rooms, each driven to the end, in
//! parallel (`fuzzynav_mission::campaign`); success rate, collisions, time
//! and deviation statistics, and every failure named with the seed that
//! replays it (`fuzzynav run --campaign-seed S`).

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};

use fuzzynav_mission::campaign::{Campaign, Report, Stats};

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

/// Run the subcommand.
pub fn run(args: CampaignArgs) -> anyhow::Result<()> {
    anyhow::ensure!(args.n > 0, "--n must be at least 1");
    let campaign = Campaign {
        seed: args.seed,
        scenes: args.n,
        pilot: fuzzynav_mission::load_pilot(args.controller.as_deref())?,
        guard: !args.no_guard,
        jobs: args.jobs,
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
    let report = campaign.run(|r| {
        if !r.reached {
            let f = failures.fetch_add(1, Ordering::Relaxed) + 1;
            bar.set_message(f.to_string());
        }
        bar.inc(1);
    })?;
    bar.finish_and_clear();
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
