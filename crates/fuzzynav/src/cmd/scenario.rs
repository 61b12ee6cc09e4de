//! `fuzzynav check` (validate a scenario and summarise it) and
//! `fuzzynav draw` (draw it as SVG or PNG).
//!
//! Both validate the whole file first; nothing is written for a file that
//! does not pass.

use anyhow::{bail, Context};
use fuzzynav_figure::scene::SceneFigure;
use fuzzynav_geom::Vec2;
use fuzzynav_plan::cspace::{ConfigSpace, Nearby};
use fuzzynav_plan::planner::PlannerKind;
use fuzzynav_world::number::num;
use fuzzynav_world::Scenario;
use std::path::PathBuf;

/// Largest side of a figure drawn with `--scale`, pixels (a PNG this size
/// already takes 1.6 GB to render).
const MAX_SCALED_PX: f64 = 20000.0;

/// Arguments of `check`.
#[derive(clap::Args)]
pub struct CheckArgs {
    /// The scenario file (TOML; see docs/scenario.md).
    pub scenario: PathBuf,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `draw`.
#[derive(clap::Args)]
pub struct DrawArgs {
    /// The scenario file (TOML; see docs/scenario.md).
    pub scenario: PathBuf,
    /// Where to write the figure: `.svg` or `.png`.
    #[arg(long, short)]
    pub out: PathBuf,
    /// Leave out the grown (configuration-space) obstacles.
    #[arg(long)]
    pub no_grown: bool,
    /// Pixels per metre (default: the larger arena side is about 800 px).
    #[arg(long)]
    pub scale: Option<f64>,
}

/// Load and validate, then build the configuration space.
fn load(path: &std::path::Path) -> anyhow::Result<(Scenario, ConfigSpace)> {
    let s = Scenario::load(path)?;
    // `[planner.options]` are the planner's to judge: build it, so `check`
    // refuses what `run` would.
    fuzzynav_plan::planner::planner_from_settings(s.planner.name, &s.planner, s.seed, true)
        .map_err(|e| anyhow::anyhow!("{}: [planner]: {e}", path.display()))?;
    let cs = ConfigSpace::from_scenario(&s)
        .with_context(|| format!("{}: cannot build the configuration space", path.display()))?;
    // The scenario checks use exact distances; the configuration space
    // approximates rounded corners, so confirm start and goal there too.
    let mut where_ = vec![("start", s.start().position())];
    where_.extend(s.waypoints.iter().map(|&p| ("goal / way-point", p)));
    for (what, p) in where_ {
        if !cs.is_point_free(p) {
            let by = match cs.nearest_obstacle(p).map(|n| n.what) {
                Some(Nearby::Obstacle(i)) => {
                    format!("grown obstacle `{}`", cs.obstacles()[i].label())
                }
                Some(Nearby::Wall(w)) => format!("the grown {w:?} wall"),
                None => "the arena edge".into(),
            };
            bail!(
                "{}: the {what} ({:.3}, {:.3}) is not free in the configuration space (inside {by}, within the {:.3} m chord error of its rounded corners); move it a little farther away",
                path.display(),
                p.x,
                p.y,
                cs.chord_error()
            );
        }
    }
    Ok((s, cs))
}

/// The path the scenario's planner finds, or why the goal cannot be
/// reached: `check` refuses what `run` would refuse. When the scenario's
/// planner fails, the visibility planner (complete on the polygonal
/// configuration space) tells "this planner fails" from "no path exists".
fn reachable(path: &std::path::Path, s: &Scenario) -> anyhow::Result<(String, Vec<Vec2>)> {
    let space = fuzzynav_mission::plan_space(s)?;
    let err = match fuzzynav_mission::plan_path(s, &space) {
        Ok(found) => return Ok(found),
        Err(e) => e,
    };
    let mut vis = s.clone();
    vis.planner.name = PlannerKind::Visibility;
    vis.planner.options.clear();
    match fuzzynav_mission::plan_path(&vis, &space) {
        Ok((_, pts)) if s.planner.name != PlannerKind::Visibility => bail!(
            "{}: the scenario's planner ({}) finds no path ({}), although one exists: the visibility planner finds {:.2} m (hint: `[planner] name = \"visibility\"`)",
            path.display(),
            s.planner.name,
            crate::one_line(&err),
            polyline_length(&pts)
        ),
        _ => bail!(
            "{}: the goal cannot be reached: no path exists in the configuration space ({})",
            path.display(),
            crate::one_line(&err)
        ),
    }
}

fn polyline_length(pts: &[Vec2]) -> f64 {
    fuzzynav_plan::Path::new(pts.to_vec()).length
}

/// Validate a scenario and print a summary.
pub fn check(args: CheckArgs) -> anyhow::Result<()> {
    let (s, cs) = load(&args.scenario)?;
    let (planner, path) = reachable(&args.scenario, &s)?;
    if args.json {
        return print_check_json(&args, &s, &cs, &planner, &path);
    }
    let r = &s.robot;
    let fb = r.footprint.bounding_box();
    println!("scenario  {} ({})", s.name, args.scenario.display());
    if !s.description.is_empty() {
        println!("          {}", s.description);
    }
    println!(
        "arena     {} × {} m, {}",
        num(s.arena.width),
        num(s.arena.height),
        if s.arena.walls {
            "walled"
        } else {
            "open (no walls)"
        }
    );
    println!(
        "obstacles {} known, {} unmapped, {} moving",
        s.known.len(),
        s.unmapped.len(),
        s.moving.len()
    );
    println!(
        "robot     start ({:.2}, {:.2}) heading {:.1}°, footprint {:.2} × {:.2} m, track {:.3} m, max {:.2} m/s, {:.0}°/s, radius {:.3} m",
        r.start.x,
        r.start.y,
        r.start.theta.to_degrees(),
        fb.width(),
        fb.height(),
        r.track_width,
        r.max_speed,
        r.max_turn_rate.to_degrees(),
        r.radius
    );
    let pods: Vec<String> = r
        .pods
        .iter()
        .map(|p| format!("{} {:+.0}°", p.name, p.direction.to_degrees()))
        .collect();
    let shown = if pods.len() > 6 {
        format!("{} …", pods[..6].join(", "))
    } else {
        pods.join(", ")
    };
    println!("pods      {}: {}", r.pods.len(), shown);
    if let Some(p) = r.pods.first() {
        println!(
            "          beam {:.0}°, sonar {:.2} m, infrared {:.2} m",
            p.beam_width.to_degrees(),
            p.range,
            p.infrared_range
        );
    }
    println!(
        "goal      ({:.2}, {:.2}){}",
        s.goal().x,
        s.goal().y,
        if s.waypoints.len() > 1 {
            format!(" after {} way-points", s.waypoints.len() - 1)
        } else {
            String::new()
        }
    );
    println!(
        "planner   {}, margin {:.3} m, ε {:.3} m, merge gap {:.3} m, seed {}",
        s.planner.name, s.planner.margin, s.planner.epsilon, s.planner.merge_gap, s.seed
    );
    let merged: Vec<String> = cs
        .obstacles()
        .iter()
        .filter(|o| o.is_merged())
        .map(|o| o.label())
        .collect();
    println!(
        "c-space   grown by {:.3} m (chord error {:.4} m): {} known → {} grown obstacles{}",
        cs.growth(),
        cs.chord_error(),
        s.known.len(),
        cs.obstacles().len(),
        if merged.is_empty() {
            String::new()
        } else {
            format!(", merged: {}", merged.join(", "))
        }
    );
    println!(
        "clearance start {:.3} m, goal {:.3} m (in the configuration space)",
        cs.clearance(s.start().position()),
        cs.clearance(s.goal())
    );
    println!(
        "path      {planner}: {} way-points, {:.2} m",
        path.len(),
        polyline_length(&path)
    );
    println!("ok");
    Ok(())
}

/// `check --json`: the same facts as the text summary, for scripts.
fn print_check_json(
    args: &CheckArgs,
    s: &Scenario,
    cs: &ConfigSpace,
    planner: &str,
    path: &[Vec2],
) -> anyhow::Result<()> {
    let r = &s.robot;
    let fb = r.footprint.bounding_box();
    let v = serde_json::json!({
        "scenario": args.scenario.display().to_string(),
        "name": s.name,
        "arena": {"width": s.arena.width, "height": s.arena.height, "walls": s.arena.walls},
        "obstacles": {"known": s.known.len(), "unmapped": s.unmapped.len(), "moving": s.moving.len()},
        "robot": {
            "start": [r.start.x, r.start.y, r.start.theta],
            "footprint": [fb.width(), fb.height()],
            "radius": r.radius,
            "pods": r.pods.iter().map(|p| serde_json::json!({"name": p.name, "direction": p.direction})).collect::<Vec<_>>(),
        },
        "goal": [s.goal().x, s.goal().y],
        "waypoints": s.waypoints.iter().map(|w| [w.x, w.y]).collect::<Vec<_>>(),
        "cspace": {
            "growth": cs.growth(),
            "grown_obstacles": cs.obstacles().len(),
            "merged": cs.obstacles().iter().filter(|o| o.is_merged()).map(|o| o.label()).collect::<Vec<_>>(),
            "clearance_start": cs.clearance(s.start().position()),
            "clearance_goal": cs.clearance(s.goal()),
        },
        "path": {
            "planner": planner,
            "length": polyline_length(path),
            "waypoints": path.iter().map(|w| [w.x, w.y]).collect::<Vec<_>>(),
        },
        "ok": true,
    });
    println!("{}", serde_json::to_string_pretty(&v)?);
    Ok(())
}

/// Draw a scenario.
pub fn draw(args: DrawArgs) -> anyhow::Result<()> {
    fuzzynav_figure::save::check_figure(&args.out, "--out")?;
    if let Some(k) = args.scale {
        if !(k.is_finite() && k > 0.0) {
            bail!(
                "--scale must be a positive number of pixels per metre, got {}",
                num(k)
            );
        }
    }
    let (s, cs) = load(&args.scenario)?;
    let mut fig = SceneFigure::of_scenario(&s, (!args.no_grown).then_some(&cs));
    if let Some(k) = args.scale {
        let side = s.arena.width.max(s.arena.height) * k;
        if side > MAX_SCALED_PX {
            bail!(
                "--scale {} px/m would draw the {} × {} m arena {:.0} px wide; at most {MAX_SCALED_PX} px (hint: use --scale {:.3} or less)",
                num(k),
                num(s.arena.width),
                num(s.arena.height),
                num(side),
                num(MAX_SCALED_PX / s.arena.width.max(s.arena.height))
            );
        }
        fig = fig.with_scale(k);
    }
    fuzzynav_figure::save::save(&fig.to_svg(), &args.out)?;
    println!("wrote {}", args.out.display());
    Ok(())
}
