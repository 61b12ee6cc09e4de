//! `fuzzynav bench ...`: benchmarks and conformance runs.
//!
//! Each benchmark is one variant of [`BenchCommand`] with its own argument
//! struct and `run_*` function; to add one, add a variant and a match arm.

use anyhow::{bail, Context};
use fuzzynav_mission::bench::{build_profile, PlannersBench};
use fuzzynav_plan::anyangle::AnyAngleMap;
use fuzzynav_plan::budget::Budget;
use fuzzynav_plan::grid_search::GridSearch;
use fuzzynav_plan::movingai;
use fuzzynav_plan::scenes::SceneKind;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

/// The `bench` subcommands.
#[derive(clap::Subcommand)]
pub enum BenchCommand {
    /// Grid A* on every problem of a Moving AI scenario: mismatches against
    /// the optimal lengths (tolerance 1e-6) and time per problem.
    Grid(GridArgs),
    /// Any-angle shortest paths (visibility planner, robot radius 0, over the
    /// map's blocked cells) on a `.tsv` of reference lengths (tolerance 1e-4)
    /// or on a `.scen` (cell centres; checked against the octile bound).
    Anyangle(AnyAngleArgs),
    /// Every planner on random scenes (convex, concave, merged clusters,
    /// corridors, mazes, spirals): success rate, length relative to the
    /// visibility optimum, planning-time percentiles.
    Planners(PlannersArgs),
    /// Link throughput, protocols v1 and v2, over the simulated 1200 bit/s radio.
    Link(super::bench_link::LinkArgs),
    /// The BARN benchmark: every world of a folder driven and scored as
    /// the BARN Challenge does (success, collision, timeout, metric).
    Barn(super::bench_barn::BarnArgs),
}

/// Arguments of `bench grid`.
#[derive(clap::Args)]
pub struct GridArgs {
    /// Moving AI `.map` file.
    pub map: PathBuf,
    /// Moving AI `.scen` file of problems on that map.
    pub scen: PathBuf,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `bench anyangle`.
#[derive(clap::Args)]
pub struct AnyAngleArgs {
    /// Moving AI `.map` file.
    pub map: PathBuf,
    /// Problems: an any-angle `.tsv` (corners, reference lengths) or a `.scen`.
    pub problems: PathBuf,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Run a `bench` subcommand.
pub fn run(command: BenchCommand) -> anyhow::Result<()> {
    match command {
        BenchCommand::Grid(a) => run_grid(a),
        BenchCommand::Anyangle(a) => run_anyangle(a),
        BenchCommand::Planners(a) => run_planners(a),
        BenchCommand::Link(a) => super::bench_link::run_link(a),
        BenchCommand::Barn(a) => super::bench_barn::run_barn(a),
    }
}

/// Times in microseconds: mean, median, 95th percentile, max.
pub(crate) fn summary_us(times: &mut [f64]) -> serde_json::Value {
    if times.is_empty() {
        return json!(null);
    }
    times.sort_by(f64::total_cmp);
    let q = |p: f64| times[((times.len() - 1) as f64 * p).round() as usize];
    json!({
        "mean": times.iter().sum::<f64>() / times.len() as f64,
        "median": q(0.5),
        "p95": q(0.95),
        "max": times[times.len() - 1],
    })
}

fn print_times(label: &str, t: &serde_json::Value) {
    if t.is_null() {
        return;
    }
    println!(
        "{label}: mean {:.1} µs, median {:.1} µs, p95 {:.1} µs, max {:.1} µs",
        t["mean"].as_f64().unwrap_or(0.0),
        t["median"].as_f64().unwrap_or(0.0),
        t["p95"].as_f64().unwrap_or(0.0),
        t["max"].as_f64().unwrap_or(0.0)
    );
}

fn run_grid(a: GridArgs) -> anyhow::Result<()> {
    let grid = movingai::load_map(&a.map)?;
    let problems = movingai::load_scen(&a.scen)?;
    let scen_name = a.scen.display().to_string();
    for p in &problems {
        movingai::check_problem(&grid, p, &scen_name)?;
    }
    let mut search = GridSearch::new(&grid);
    let mut times = Vec::with_capacity(problems.len());
    let mut mismatches = Vec::new();
    for p in &problems {
        let t0 = Instant::now();
        let found = search.astar(p.start, p.goal);
        times.push(t0.elapsed().as_secs_f64() * 1e6);
        let length = found.map(|f| f.length);
        let ok = length.is_some_and(|l| (l - p.optimal_length).abs() <= 1e-6);
        if !ok {
            mismatches.push(json!({
                "line": p.line, "start": [p.start.0, p.start.1], "goal": [p.goal.0, p.goal.1],
                "expected": p.optimal_length, "found": length,
            }));
        }
    }
    let t = summary_us(&mut times);
    report(
        a.json,
        json!({
            "benchmark": "grid-astar", "map": a.map.display().to_string(), "problems": problems.len(),
            "tolerance": 1e-6, "mismatches": mismatches.len(), "mismatch_details": mismatches,
            "time_per_problem_us": t, "build": build_profile(),
        }),
        |v| {
            println!(
                "grid A* on {} ({}×{}): {} problems, {} mismatches (tolerance 1e-6)",
                a.map.display(),
                grid.width(),
                grid.height(),
                problems.len(),
                v["mismatches"]
            );
            print_times("time per problem", &v["time_per_problem_us"]);
            print_mismatches(v);
        },
    )
}

/// Start and goal in half-cell units, the reference length, whether it is
/// exact (tsv) or an upper bound (scen), and the file line.
type AnyAngleRow = ((i64, i64), (i64, i64), f64, bool, usize);

fn run_anyangle(a: AnyAngleArgs) -> anyhow::Result<()> {
    let grid = movingai::load_map(&a.map)?;
    let name = a.problems.display().to_string();
    // (start, goal) in half-cell units, the reference, whether it is exact.
    let problems: Vec<AnyAngleRow> = match a.problems.extension().and_then(|e| e.to_str()) {
        Some("tsv") => {
            let ps = movingai::load_anyangle_tsv(&a.problems)?;
            for p in &ps {
                for (what, (x, y)) in [("start", p.start), ("goal", p.goal)] {
                    if x > grid.width() || y > grid.height() {
                        bail!(
                            "{name}:{}: {what} corner ({x}, {y}) lies outside the {}×{} map",
                            p.line,
                            grid.width(),
                            grid.height()
                        );
                    }
                }
            }
            ps.iter()
                .map(|p| {
                    let h = |c: (u32, u32)| (2 * c.0 as i64, 2 * c.1 as i64);
                    (h(p.start), h(p.goal), p.euclid_length, true, p.line)
                })
                .collect()
        }
        Some("scen") => {
            let ps = movingai::load_scen(&a.problems)?;
            for p in &ps {
                movingai::check_problem(&grid, p, &name)?;
            }
            ps.iter()
                .map(|p| {
                    let h = |c: (u32, u32)| (2 * c.0 as i64 + 1, 2 * c.1 as i64 + 1);
                    (h(p.start), h(p.goal), p.optimal_length, false, p.line)
                })
                .collect()
        }
        _ => bail!("{name}: problems must be a .tsv (any-angle references) or a .scen file"),
    };
    let mut map = AnyAngleMap::new(&grid);
    let budget = Budget::unlimited();
    let mut times = Vec::with_capacity(problems.len());
    let mut mismatches = Vec::new();
    let mut ratio_sum = 0.0;
    for &(s, g, reference, exact, line) in &problems {
        let t0 = Instant::now();
        let found = map.shortest(s, g, &budget).context("unlimited budget")?;
        times.push(t0.elapsed().as_secs_f64() * 1e6);
        let length = found.as_ref().map(|f| f.length);
        let straight = (((s.0 - g.0) as f64).powi(2) + ((s.1 - g.1) as f64).powi(2)).sqrt() / 2.0;
        let ok = match length {
            Some(l) if exact => (l - reference).abs() <= 1e-4,
            // Octile paths are any-angle paths too: never longer, never
            // shorter than the straight line.
            Some(l) => l <= reference + 1e-6 && l >= straight - 1e-9,
            None => false,
        };
        if let (Some(l), true) = (length, reference > 0.0) {
            ratio_sum += l / reference;
        } else if reference == 0.0 {
            ratio_sum += 1.0;
        }
        if !ok {
            mismatches.push(json!({
                "line": line, "start": [s.0 as f64 / 2.0, s.1 as f64 / 2.0],
                "goal": [g.0 as f64 / 2.0, g.1 as f64 / 2.0], "expected": reference, "found": length,
            }));
        }
    }
    let t = summary_us(&mut times);
    let n = problems.len().max(1) as f64;
    let kind = if a.problems.extension().is_some_and(|e| e == "tsv") {
        "euclidean reference (tolerance 1e-4)"
    } else {
        "octile upper bound (scen: cell centres)"
    };
    report(
        a.json,
        json!({
            "benchmark": "anyangle-visibility", "map": a.map.display().to_string(),
            "problems": problems.len(), "checked_against": kind, "corners": map.corner_count(),
            "mismatches": mismatches.len(), "mismatch_details": mismatches,
            "mean_length_ratio": ratio_sum / n, "time_per_problem_us": t, "build": build_profile(),
        }),
        |v| {
            println!(
                "any-angle visibility (radius 0) on {} ({}×{}, {} convex corners): {} problems, \
                 {} mismatches against the {kind}",
                a.map.display(),
                grid.width(),
                grid.height(),
                map.corner_count(),
                problems.len(),
                v["mismatches"]
            );
            println!(
                "mean length / reference: {:.5}",
                v["mean_length_ratio"].as_f64().unwrap_or(0.0)
            );
            print_times("time per problem", &v["time_per_problem_us"]);
            print_mismatches(v);
        },
    )
}

fn print_mismatches(v: &serde_json::Value) {
    for m in v["mismatch_details"]
        .as_array()
        .into_iter()
        .flatten()
        .take(20)
    {
        println!(
            "  mismatch at line {}: {} → {}: expected {}, found {}",
            m["line"], m["start"], m["goal"], m["expected"], m["found"]
        );
    }
}

/// Print as JSON or as text, then fail (non-zero exit) if there were
/// mismatches, so the command can gate CI.
fn report(
    as_json: bool,
    v: serde_json::Value,
    text: impl FnOnce(&serde_json::Value),
) -> anyhow::Result<()> {
    if as_json {
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        text(&v);
    }
    let bad = v["mismatches"].as_u64().unwrap_or(0);
    if bad > 0 {
        bail!("{bad} mismatches");
    }
    Ok(())
}

/// Arguments of `bench planners`.
#[derive(clap::Args)]
pub struct PlannersArgs {
    /// Number of random scenes.
    #[arg(long, default_value_t = 500)]
    pub n: usize,
    /// Seed of the scene generator.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Robot radius plus margin the obstacles are grown by, metres.
    #[arg(long, default_value_t = 0.2)]
    pub growth: f64,
    /// Grown obstacles closer than this are merged, metres.
    #[arg(long, default_value_t = 0.1)]
    pub merge_gap: f64,
    /// Cell size of the grid, Theta* and quadtree planners, metres.
    #[arg(long, default_value_t = 0.1)]
    pub resolution: f64,
    /// Time limit per planning call, seconds.
    #[arg(long, default_value_t = 5.0)]
    pub time_limit: f64,
    /// Write the success-rate plot here (.svg or .png).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print one JSON object instead of tables.
    #[arg(long)]
    pub json: bool,
}

fn run_planners(a: PlannersArgs) -> anyhow::Result<()> {
    if let Some(f) = &a.plot {
        fuzzynav_figure::save::check_figure(f, "--plot")?;
    }
    let bench = PlannersBench {
        n: a.n,
        seed: a.seed,
        growth: a.growth,
        merge_gap: a.merge_gap,
        resolution: a.resolution,
        time_limit: a.time_limit,
    };
    let progress = indicatif::ProgressBar::new(a.n as u64);
    progress.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} scenes, {elapsed} elapsed, ~{eta} left",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let v = fuzzynav_mission::bench::planners(&bench, &mut || progress.inc(1))?;
    progress.finish_and_clear();
    let per_planner = v["planners"].as_array().cloned().unwrap_or_default();
    let scenes = v["scenes"].as_u64().unwrap_or(0);
    let solvable = v["solvable"].as_u64().unwrap_or(0);
    let skipped = v["skipped_no_free_start_or_goal"].as_u64().unwrap_or(0);
    if let Some(f) = &a.plot {
        let cats: Vec<String> = SceneKind::ALL
            .iter()
            .map(|k| k.name().to_string())
            .collect();
        let series: Vec<(String, &'static str, Vec<f64>)> = per_planner
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let vals = SceneKind::ALL
                    .iter()
                    .map(|k| p["success_by_scene"][k.name()].as_f64().unwrap_or(0.0) * 100.0)
                    .collect();
                (
                    p["planner"].as_str().unwrap_or("?").to_string(),
                    fuzzynav_figure::plan::COLORS[i],
                    vals,
                )
            })
            .collect();
        let title = format!(
            "Planner success rate by scene kind ({} scenes, seed {}, growth {} m)",
            scenes, a.seed, a.growth
        );
        fuzzynav_figure::save::save(
            &fuzzynav_figure::plan::bar_chart(&title, &cats, &series, 100.0, "%"),
            f,
        )?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!(
        "{} scenes ({} solvable, {} skipped: no free start/goal), seed {}, growth {} m, resolution {} m, {} build",
        scenes,
        solvable,
        skipped,
        a.seed,
        a.growth,
        a.resolution,
        build_profile()
    );
    println!(
        "{:<11} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}  failures",
        "planner", "success", "no-path", "len/opt", "len p95", "t p50 ms", "t p90 ms", "t p99 ms"
    );
    for p in &per_planner {
        let f = |x: &serde_json::Value| x.as_f64().unwrap_or(f64::NAN);
        let failures: Vec<String> = p["failures"]
            .as_object()
            .map(|m| m.iter().map(|(k, n)| format!("{k} {n}")).collect())
            .unwrap_or_default();
        println!(
            "{:<11} {:>7.1}% {:>9} {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>9.3}  {}",
            p["planner"].as_str().unwrap_or("?"),
            f(&p["success_rate"]) * 100.0,
            p["no_path_proved"].as_str().unwrap_or("?"),
            f(&p["length_ratio"]["mean"]),
            f(&p["length_ratio"]["p95"]),
            f(&p["time_ms"]["p50"]),
            f(&p["time_ms"]["p90"]),
            f(&p["time_ms"]["p99"]),
            failures.join(", ")
        );
    }
    println!("\nsuccess rate by scene kind (solvable scenes):");
    print!("{:<11}", "planner");
    for k in SceneKind::ALL {
        print!(" {:>10}", k.name());
    }
    println!();
    for p in &per_planner {
        print!("{:<11}", p["planner"].as_str().unwrap_or("?"));
        for k in SceneKind::ALL {
            print!(
                " {:>9.1}%",
                p["success_by_scene"][k.name()].as_f64().unwrap_or(f64::NAN) * 100.0
            );
        }
        println!();
    }
    Ok(())
}
