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
    /// Folder with tracing.fcl, avoidance.fcl and weight.fcl to use instead
    /// of the built-in thesis controllers.
    #[arg(long, value_name = "DIR")]
    pub controller: Option<PathBuf>,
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
    for (name, text) in THESIS_SCENARIOS {
        let scenario =
            fuzzynav_world::Scenario::from_toml_str(text, &format!("scenarios/{name}.toml"))
                .map_err(|e| anyhow::anyhow!("{e}"))?;
        missions.push(Mission::new(
            &scenario,
            name,
            pilot.clone(),
            MissionOptions::default(),
        )?);
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let mut failed = Vec::new();
    for mut m in missions {
        m.run_to_end(|_| {})?;
        let svg = fuzzynav_mission::run_svg(&m);
        let [svg_path, png_path] =
            fuzzynav_figure::save::save_svg_and_png(&svg, &args.out.join(m.name()))?;
        let s = m.summary();
        println!(
            "{:<26} {:<40} {} {}",
            m.name(),
            s.outcome.describe(),
            svg_path.display(),
            png_path.display()
        );
        if !s.reached {
            failed.push(m.name().to_string());
        }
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
