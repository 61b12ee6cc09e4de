//! `fuzzynav plan SCENARIO`: plan a path on a scenario's known map with one
//! planner (or all of them) and print way-points, length and planning time;
//! optionally draw the result.

use anyhow::{bail, Context};
use fuzzynav_figure::plan as plan_figure;
use fuzzynav_figure::scene::{SceneFigure, Style};
use fuzzynav_geom::Vec2;
use fuzzynav_plan::cspace::ConfigSpace;
use fuzzynav_plan::planner::{parameter_names, planner_from_settings, PlannerKind};
use fuzzynav_plan::{Path, Planner};
use fuzzynav_world::Scenario;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `fuzzynav plan`.
#[derive(clap::Args)]
pub struct PlanArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// Planner: warren, visibility, grid, theta, potential or quadtree
    /// (default: the scenario's `[planner] name`).
    #[arg(long)]
    pub planner: Option<String>,
    /// Plan with every planner and draw them side by side.
    #[arg(long, conflicts_with = "planner")]
    pub all: bool,
    /// Write a figure: SVG or PNG, chosen by the extension (`--svg` is an
    /// older name of this option).
    #[arg(long, short, alias = "svg", value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Planner parameter, `NAME=VALUE` (repeatable), e.g. `--set smoothing=0.2`.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

fn parse_sets(sets: &[String]) -> anyhow::Result<Vec<(String, f64)>> {
    sets.iter()
        .map(|s| {
            let (k, v) = s
                .split_once('=')
                .with_context(|| format!("--set `{s}`: expected NAME=VALUE"))?;
            if k.trim().is_empty() {
                anyhow::bail!("--set `{s}`: the parameter name is missing (NAME=VALUE)");
            }
            let v: f64 = v
                .trim()
                .parse()
                .with_context(|| format!("--set `{s}`: `{v}` is not a number"))?;
            Ok((k.trim().to_string(), v))
        })
        .collect()
}

/// One planner's outcome.
pub(crate) struct Outcome {
    pub kind: PlannerKind,
    pub result: Result<Path, String>,
    pub seconds: f64,
}

fn planner_for(
    kind: PlannerKind,
    scenario: &Scenario,
    sets: &[(String, f64)],
    strict: bool,
) -> anyhow::Result<Box<dyn Planner>> {
    let mut settings = scenario.planner.clone();
    let names = parameter_names(kind);
    for (k, v) in sets {
        if names.contains(&k.as_str()) {
            settings.options.insert(k.clone(), *v);
        } else if strict {
            bail!(
                "--set {k}: {kind} takes no such parameter (it takes: {})",
                names.join(", ")
            );
        }
    }
    Ok(planner_from_settings(
        kind,
        &settings,
        scenario.seed,
        strict,
    )?)
}

/// Run the subcommand.
pub fn run(args: PlanArgs) -> anyhow::Result<()> {
    let scenario = Scenario::load(&args.scenario)?;
    if let Some(f) = &args.out {
        fuzzynav_figure::save::check_figure(f, "--out")?;
    }
    let sets = parse_sets(&args.set)?;
    let kinds: Vec<PlannerKind> = if args.all {
        PlannerKind::ALL.to_vec()
    } else if let Some(name) = &args.planner {
        vec![name.parse::<PlannerKind>()?]
    } else {
        vec![scenario.planner.name]
    };
    // Build every planner first so bad parameters fail before any work.
    let strict = !args.all;
    let planners = kinds
        .iter()
        .map(|&k| planner_for(k, &scenario, &sets, strict))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let (cspace, _) = fuzzynav_plan::bridge::space_from_scenario(&scenario)
        .with_context(|| format!("{}: building the configuration space", scenario.source))?;
    let start = scenario.start().position();
    let outcomes: Vec<Outcome> = kinds
        .iter()
        .zip(&planners)
        .map(|(&kind, p)| {
            let t0 = Instant::now();
            let result = plan_via(&cspace, p.as_ref(), start, &scenario.waypoints);
            Outcome {
                kind,
                result: result.map_err(|e| e.to_string()),
                seconds: t0.elapsed().as_secs_f64(),
            }
        })
        .collect();
    print_outcomes(&args, &scenario, &outcomes)?;
    if let Some(f) = &args.out {
        let svg = figure(&scenario, &cspace, &outcomes);
        fuzzynav_figure::save::save(&svg, f)?;
        if !args.json {
            println!("figure written to {}", f.display());
        }
    }
    // The exit status says whether a path was found: with one planner its
    // error is the one message (printed on stderr only, by `main`); with
    // `--all` each planner's line is printed above and the command fails
    // when none of them found a path.
    if !args.all {
        if let Err(e) = &outcomes[0].result {
            bail!("{e}");
        }
    } else if outcomes.iter().all(|o| o.result.is_err()) {
        bail!("no planner found a path (each planner's reason is above)");
    }
    Ok(())
}

/// Plan through the scenario's way-points in turn.
fn plan_via(
    cspace: &ConfigSpace,
    planner: &dyn Planner,
    start: Vec2,
    waypoints: &[Vec2],
) -> Result<Path, fuzzynav_plan::PlanError> {
    let mut pts = vec![start];
    let mut from = start;
    for &w in waypoints {
        let leg = planner.plan(cspace, from, w)?;
        pts.extend_from_slice(&leg.waypoints[1..]);
        from = w;
    }
    Ok(Path::new(pts))
}

fn print_outcomes(
    args: &PlanArgs,
    scenario: &Scenario,
    outcomes: &[Outcome],
) -> anyhow::Result<()> {
    if args.json {
        let v: Vec<_> = outcomes
            .iter()
            .map(|o| match &o.result {
                Ok(p) => json!({
                    "planner": o.kind.name(), "ok": true, "length": p.length,
                    "waypoints": p.waypoints.iter().map(|w| [w.x, w.y]).collect::<Vec<_>>(),
                    "seconds": o.seconds,
                }),
                Err(e) => {
                    json!({"planner": o.kind.name(), "ok": false, "error": e, "seconds": o.seconds})
                }
            })
            .collect();
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({"scenario": scenario.source, "plans": v}))?
        );
        return Ok(());
    }
    for o in outcomes {
        match &o.result {
            Ok(p) => {
                println!(
                    "{}: {} way-points, length {:.3} m, planned in {:.3} ms",
                    o.kind,
                    p.waypoints.len(),
                    p.length,
                    o.seconds * 1e3
                );
                for w in &p.waypoints {
                    println!("  {:.3} {:.3}", w.x, w.y);
                }
            }
            // One planner: its error is the command's error, printed once
            // on stderr.
            Err(_) if !args.all => {}
            Err(e) => println!("{}: failed after {:.3} ms: {e}", o.kind, o.seconds * 1e3),
        }
    }
    Ok(())
}

fn figure(scenario: &Scenario, cspace: &ConfigSpace, outcomes: &[Outcome]) -> String {
    let panels: Vec<String> = outcomes
        .iter()
        .map(|o| {
            let color = plan_figure::COLORS[PlannerKind::ALL
                .iter()
                .position(|k| *k == o.kind)
                .unwrap_or(0)];
            let title = match &o.result {
                Ok(p) => format!("{}: {:.2} m, {:.2} ms", o.kind, p.length, o.seconds * 1e3),
                Err(_) => format!("{}: failed", o.kind),
            };
            let mut f = SceneFigure::of_scenario(scenario, Some(cspace)).with_title(&title);
            match &o.result {
                Ok(p) => f.add_path(&p.waypoints, &Style::line(color, 2.5)),
                Err(e) => {
                    // The error, wrapped to a few lines, over the arena.
                    let a = scenario.arena.bounds();
                    let words: Vec<&str> = e.split(' ').collect();
                    let mut lines = vec![String::new()];
                    for w in words {
                        if lines.last().is_some_and(|l| l.len() + w.len() > 48) {
                            lines.push(String::new());
                        }
                        let l = lines.last_mut().expect("non-empty");
                        if !l.is_empty() {
                            l.push(' ');
                        }
                        l.push_str(w);
                    }
                    for (i, l) in lines.iter().take(4).enumerate() {
                        f.add_text(
                            Vec2::new(a.min.x, a.max.y),
                            l,
                            12.0,
                            (8.0, 18.0 + 15.0 * i as f64),
                            "#b00000",
                        );
                    }
                }
            }
            f.to_svg()
        })
        .collect();
    plan_figure::side_by_side(&panels, 3)
}
