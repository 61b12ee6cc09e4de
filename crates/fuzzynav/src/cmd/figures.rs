//! `fuzzynav figures`: run every thesis experiment in `scenarios/` and
//! write its figure (thesis figs. 23–32) into a folder, `docs/figures` by
//! default, as SVG and PNG.

use std::path::PathBuf;

use anyhow::Context;

use fuzzynav_mission::{Mission, MissionOptions};

/// The thesis experiments, as shipped in `scenarios/`.
pub const THESIS_SCENARIOS: [(&str, &str); 10] = [
    (
        "fig23_room",
        include_str!("../../scenarios/fig23_room.toml"),
    ),
    (
        "fig24_unmapped_box",
        include_str!("../../scenarios/fig24_unmapped_box.toml"),
    ),
    (
        "fig25_two_unmapped",
        include_str!("../../scenarios/fig25_two_unmapped.toml"),
    ),
    (
        "fig26_unmapped_box_room",
        include_str!("../../scenarios/fig26_unmapped_box_room.toml"),
    ),
    (
        "fig27_unmapped_cylinder",
        include_str!("../../scenarios/fig27_unmapped_cylinder.toml"),
    ),
    (
        "fig28_room",
        include_str!("../../scenarios/fig28_room.toml"),
    ),
    (
        "fig29_room",
        include_str!("../../scenarios/fig29_room.toml"),
    ),
    (
        "fig30_room",
        include_str!("../../scenarios/fig30_room.toml"),
    ),
    (
        "fig31_start_145",
        include_str!("../../scenarios/fig31_start_145.toml"),
    ),
    (
        "fig32_room_start_over_90",
        include_str!("../../scenarios/fig32_room_start_over_90.toml"),
    ),
];

/// Arguments of this subcommand.
#[derive(clap::Args)]
pub struct FiguresArgs {
    /// Folder for the figures.
    #[arg(long, default_value = "out/figures")]
    pub out: PathBuf,
    /// Write into the repository's `docs/figures` instead (run from the
    /// repository's root), refreshing the figures the documentation shows.
    #[arg(long, conflicts_with = "out")]
    pub docs: bool,
    /// Print one JSON object per experiment run (summary and files) as a
    /// JSON array, instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Folder with tracing.fcl, avoidance.fcl and weight.fcl to use instead
    /// of the built-in thesis controllers.
    #[arg(long, value_name = "DIR")]
    pub controller: Option<PathBuf>,
    /// Which system drives the robot: `thesis` or `fuzzynav` (default:
    /// each scenario's `[navigator] profile`, else fuzzynav).
    #[arg(long, value_name = "thesis|fuzzynav")]
    pub profile: Option<fuzzynav_nav::Profile>,
}

/// Arguments of `fuzzynav reproduce`.
#[derive(clap::Args)]
pub struct ReproduceArgs {
    /// Simulator seeds 0 … N−1 for every experiment and profile.
    #[arg(long, default_value_t = 10)]
    pub seeds: u64,
    /// Worker threads (default: one per core).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Instead: each profile setting switched alone, both ways, over all
    /// ten experiments (docs/pilot.md's settings table).
    #[arg(long)]
    pub ablation: bool,
    /// Instead: the thesis profile on figs. 24–27 with each model
    /// assumption probed (specular model, pod angles, membership
    /// functions).
    #[arg(long, conflicts_with = "ablation")]
    pub probes: bool,
    /// Print the table's numbers as one JSON array instead of Markdown.
    #[arg(long)]
    pub json: bool,
}

/// The thesis experiments, parsed.
fn thesis_scenarios() -> anyhow::Result<Vec<fuzzynav_world::Scenario>> {
    THESIS_SCENARIOS
        .iter()
        .map(|(name, text)| {
            fuzzynav_world::Scenario::from_toml_str(text, &format!("scenarios/{name}.toml"))
                .map_err(|e| anyhow::anyhow!("{e}"))
        })
        .collect()
}

/// `fuzzynav reproduce`: figs. 23–32 with both profiles over `--seeds`
/// seeds, printed as the reproduction table of `docs/pilot.md`.
pub fn reproduce(args: ReproduceArgs) -> anyhow::Result<()> {
    anyhow::ensure!(args.seeds > 0, "--seeds must be at least 1");
    let experiments = thesis_scenarios()?;
    let pool = fuzzynav_mission::campaign::thread_pool(args.jobs, usize::MAX)?;
    use fuzzynav_mission::reproduce as r;
    let json = args.json;
    let table = pool.install(|| -> anyhow::Result<String> {
        if args.ablation {
            let rows = r::ablation(&experiments, args.seeds)?;
            if json {
                let v: Vec<_> = rows
                    .iter()
                    .map(|a| {
                        serde_json::json!({
                            "setting": a.setting,
                            "fuzzynav_without": totals_json(&a.fuzzynav_without),
                            "thesis_with": totals_json(&a.thesis_with),
                        })
                    })
                    .collect();
                return Ok(serde_json::to_string_pretty(&v)? + "\n");
            }
            Ok(r::ablation_table(&rows))
        } else if args.probes {
            let unmapped: Vec<_> = experiments
                .into_iter()
                .filter(|e| !e.unmapped.is_empty())
                .collect();
            let rows = r::probe_assumptions(&unmapped, args.seeds)?;
            if json {
                let v: Vec<_> = rows
                    .iter()
                    .map(|(a, per)| {
                        let by: serde_json::Map<_, _> = unmapped
                            .iter()
                            .zip(per)
                            .map(|(e, t)| (e.name.clone(), totals_json(t)))
                            .collect();
                        serde_json::json!({ "probe": a.describe(), "experiments": by })
                    })
                    .collect();
                return Ok(serde_json::to_string_pretty(&v)? + "\n");
            }
            Ok(r::probe_table(&unmapped, &rows))
        } else {
            let rows = r::reproduce(&experiments, args.seeds)?;
            if json {
                let v: Vec<_> = rows
                    .iter()
                    .map(|e| {
                        serde_json::json!({
                            "experiment": e.name,
                            "profile": e.profile.name(),
                            "runs": e.runs.len(),
                            "reached": e.reached(),
                            "collided": e.collided(),
                            "mean_max_deviation_m": e.mean_max_deviation_m(),
                            "mean_slow_down": e.mean_slow_down(),
                            "mean_back_on_path_m": e.mean_back_on_path_m(),
                            "thesis_reports": r::thesis_reports(&e.name),
                        })
                    })
                    .collect();
                return Ok(serde_json::to_string_pretty(&v)? + "\n");
            }
            Ok(r::markdown_table(&rows))
        }
    })?;
    print!("{table}");
    Ok(())
}

/// Totals of runs as JSON, as the tables give them.
fn totals_json(t: &fuzzynav_mission::reproduce::Totals) -> serde_json::Value {
    serde_json::json!({
        "runs": t.runs,
        "reached": t.reached,
        "collided": t.collided,
        "mean_max_deviation_m": t.mean_max_deviation_m,
    })
}

/// Run the subcommand.
pub fn run(mut args: FiguresArgs) -> anyhow::Result<()> {
    if args.docs {
        if !std::path::Path::new("docs/figures").is_dir() {
            anyhow::bail!("--docs: no docs/figures folder here; run from the repository's root");
        }
        args.out = PathBuf::from("docs/figures");
    }
    fuzzynav_figure::files::check_out_dir(&args.out, "--out")?;
    let pilot = fuzzynav_mission::load_pilot(args.controller.as_deref())?;
    // Plan every scenario first: a broken one stops the command before any
    // figure is written.
    let mut missions = Vec::new();
    for ((name, _), scenario) in THESIS_SCENARIOS.iter().zip(thesis_scenarios()?) {
        let options = MissionOptions {
            profile: args.profile,
            ..MissionOptions::default()
        };
        missions.push(Mission::new(&scenario, name, pilot.clone(), options)?);
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let mut failed = Vec::new();
    let mut results = Vec::new();
    for mut m in missions {
        m.run_to_end(|_| {})?;
        let svg = fuzzynav_mission::run_svg(&m);
        let [svg_path, png_path] =
            fuzzynav_figure::save::save_svg_and_png(&svg, &args.out.join(m.name()))?;
        let s = m.summary();
        if args.json {
            let mut v = serde_json::to_value(&s)?;
            v["experiment"] = m.name().into();
            v["written"] = serde_json::json!([
                svg_path.display().to_string(),
                png_path.display().to_string()
            ]);
            results.push(v);
        } else {
            println!(
                "{:<26} {:<40} {} {}",
                m.name(),
                s.outcome.describe(),
                svg_path.display(),
                png_path.display()
            );
        }
        if !s.reached {
            failed.push(m.name().to_string());
        }
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&results)?);
    }
    if failed.is_empty() {
        Ok(())
    } else {
        anyhow::bail!(
            "not every experiment reached its goal: {}",
            failed.join(", ")
        )
    }
}
