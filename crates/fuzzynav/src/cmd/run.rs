//! `fuzzynav run`: plan on the known map, drive the simulated robot to the
//! goal, and write the figure, the trajectory and the summary.

use std::path::{Path, PathBuf};

use anyhow::Context;

use fuzzynav_mission::{self as mission, Mission, MissionOptions};

/// Arguments of this subcommand.
#[derive(clap::Args)]
pub struct RunArgs {
    /// Scenario file (TOML). Without one, the built-in thesis fig. 24
    /// scenario runs (an unmapped box on the planned path).
    pub scenario: Option<PathBuf>,
    /// Folder for the figure, trajectory and summary.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Folder with tracing.fcl, avoidance.fcl and weight.fcl to use instead
    /// of the built-in thesis controllers.
    #[arg(long, value_name = "DIR")]
    pub controller: Option<PathBuf>,
    /// Print only the one-line result (no progress bar, no table).
    #[arg(long)]
    pub quiet: bool,
    /// Print the summary as JSON (the contents of `summary.json`, with
    /// the files written), and no progress bar.
    #[arg(long, conflicts_with = "quiet")]
    pub json: bool,
    /// Replay the random scene `fuzzynav campaign` generated from this seed.
    #[arg(long, value_name = "S", conflicts_with = "scenario")]
    pub campaign_seed: Option<u64>,
    /// The scene class of `--campaign-seed` (default rooms; see
    /// `fuzzynav campaign --class`).
    #[arg(long, value_name = "NAME", requires = "campaign_seed")]
    pub class: Option<String>,
    /// Simulator seed (default: the scenario's own).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Give up after this many simulated seconds (default: from the path
    /// length, at least 120 s).
    #[arg(long, value_name = "SECONDS")]
    pub max_time: Option<f64>,
    /// Beyond the thesis: map the sonar echoes and re-plan when the robot
    /// is blocked (docs/replanning.md).
    #[arg(long)]
    pub replan: bool,
    /// Also write an animated GIF of the run (robot, sonar cones, trail,
    /// moving obstacles where they are, K/S/V; one frame per simulated
    /// second, five times real time).
    #[arg(long, value_name = "FILE")]
    pub gif: Option<PathBuf>,
    /// Also write the run as an MCAP file for Foxglove (true and estimated
    /// pose, trail, planned path, scene with moving obstacles where they
    /// are, sonar beams, K/S/V; docs/outputs.md lists the channels).
    #[arg(long, value_name = "FILE")]
    pub mcap: Option<PathBuf>,
    /// Which system drives the robot: `thesis` (the thesis's, exactly) or
    /// `fuzzynav` (the improved one); default: the scenario's
    /// `[navigator] profile`, else fuzzynav (docs/pilot.md).
    #[arg(long, value_name = "thesis|fuzzynav")]
    pub profile: Option<fuzzynav_nav::Profile>,
    /// Exactly the profile minus the footprint guard (and the
    /// map-explained echoes, which apply only with it); the infrared
    /// reflex stays (docs/pilot.md).
    #[arg(long)]
    pub no_guard: bool,
    /// Map matching on: the navigator (and re-planning) drive on the dead
    /// reckoning corrected against the known map (docs/localisation.md;
    /// off by default in both profiles).
    #[arg(long, conflicts_with = "no_map_matching")]
    pub map_matching: bool,
    /// Exactly the profile minus map matching: the navigator (and
    /// re-planning) drive on dead reckoning alone (docs/localisation.md).
    #[arg(long)]
    pub no_map_matching: bool,
}

/// Run the subcommand.
pub fn run(args: RunArgs) -> anyhow::Result<()> {
    let class = match &args.class {
        Some(c) => c.parse()?,
        None => mission::campaign::SceneClass::default(),
    };
    let campaign = args.campaign_seed.map(|s| (class, s));
    let (scenario, name) = mission::load_scenario(args.scenario.as_deref(), campaign)?;
    let pilot = mission::load_pilot(args.controller.as_deref())?;
    let options = MissionOptions {
        seed: args.seed,
        max_time_s: args.max_time,
        guard: !args.no_guard,
        profile: args.profile,
        // A campaign scene replays as the campaign ran it.
        replan: !args.replan && campaign.is_some_and(|(c, _)| c.replans()),
        map_matching: super::map_matching_choice(args.map_matching, args.no_map_matching),
        ..MissionOptions::default()
    };
    // Everything that can be wrong with the input fails here, before any
    // file is written.
    let mut mission = Mission::new(&scenario, &name, pilot, options)?;
    fuzzynav_figure::files::check_out_dir(&args.out, "--out")?;
    if args.replan && !fuzzynav_nav::ProfileSettings::of(mission.profile()).replanning {
        anyhow::bail!("--replan: the thesis profile never re-plans (use --profile fuzzynav)");
    }
    for (flag, file, ext) in [("--gif", &args.gif, "gif"), ("--mcap", &args.mcap, "mcap")] {
        if let Some(f) = file {
            if f.extension().and_then(|e| e.to_str()) != Some(ext) {
                anyhow::bail!("{flag} {}: use a .{ext} file name", f.display());
            }
            fuzzynav_figure::files::check_out_file(f, flag)?;
        }
    }
    if args.replan {
        mission.enable_replanning()?;
    }

    let bar = progress_bar(args.quiet || args.json, mission.path_length());
    while !mission.finished() {
        mission.step()?;
        if let Some(bar) = &bar {
            bar.set_position((mission.progress_m() * 100.0) as u64);
        }
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }

    let summary = mission.summary();
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create the output folder {}", args.out.display()))?;
    let mut written = mission.write_outputs(&args.out)?;
    if let Some(g) = &args.gif {
        let bytes = mission::replay::replay_gif(&mission, &Default::default())?;
        write_file(g, &bytes, &mut written)?;
    }
    if let Some(m) = &args.mcap {
        let bytes = mission::mcap::run_mcap(&mission, &Default::default())?;
        write_file(m, &bytes, &mut written)?;
    }

    if args.json {
        let mut v = serde_json::to_value(&summary)?;
        v["written"] = written.iter().map(|p| p.display().to_string()).collect();
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else if args.quiet {
        println!("{}: {}", summary.scenario, summary.outcome.describe());
    } else {
        print!("{}", mission::format_summary(&summary));
        for e in mission.replan_events() {
            match &e.result {
                Ok(path) => println!(
                    "  re-planned at {:.1} s ({}): {} way-points",
                    e.time_s,
                    e.blockage,
                    path.len()
                ),
                Err(why) => println!("  re-planning at {:.1} s failed: {why}", e.time_s),
            }
        }
        for p in &written {
            println!("  wrote {}", p.display());
        }
    }
    if summary.reached {
        Ok(())
    } else {
        anyhow::bail!(
            "the robot did not reach the goal: {}",
            summary.outcome.describe()
        )
    }
}

/// Write one of the run's single-file outputs whole or not at all (its
/// folder made if need be), and note it among the files written.
fn write_file(path: &Path, bytes: &[u8], written: &mut Vec<PathBuf>) -> anyhow::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create the folder {}", dir.display()))?;
    }
    fuzzynav_figure::files::write_atomically(path, bytes)
        .with_context(|| format!("cannot write {}", path.display()))?;
    written.push(path.to_path_buf());
    Ok(())
}

fn progress_bar(quiet: bool, path_length_m: f64) -> Option<indicatif::ProgressBar> {
    if quiet {
        return None;
    }
    let bar = indicatif::ProgressBar::new((path_length_m * 100.0).max(1.0) as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} driving {bar:30} {msg} {elapsed}")
            .expect("valid template"),
    );
    Some(bar)
}
