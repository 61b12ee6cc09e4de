//! Benchmark runners: the planners on random scenes (`fuzzynav bench
//! planners`); BARN, which drives whole missions, lives beside it.

use anyhow::{bail, Context};
use fuzzynav_geom::Vec2;
use fuzzynav_plan::bridge;
use fuzzynav_plan::planner::{build_planner, PlannerKind};
use fuzzynav_plan::scenes::{self, SceneKind};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::json;
use std::time::Instant;

/// Settings of the planners benchmark.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannersBench {
    /// Number of random scenes.
    pub n: usize,
    /// Seed of the scene generator.
    pub seed: u64,
    /// Robot radius plus margin the obstacles are grown by, metres.
    pub growth: f64,
    /// Grown obstacles closer than this are merged, metres.
    pub merge_gap: f64,
    /// Cell size of the grid, Theta* and quadtree planners, metres.
    pub resolution: f64,
    /// Time limit per planning call, seconds.
    pub time_limit: f64,
}

/// "debug" or "release": timings are only comparable within one.
pub fn build_profile() -> &'static str {
    if cfg!(debug_assertions) {
        "debug"
    } else {
        "release"
    }
}

struct Trial {
    kind: SceneKind,
    solvable: bool,
    optimum: Option<f64>,
    /// Per planner: length or error class, seconds.
    results: Vec<(Result<f64, String>, f64)>,
}

fn error_class(e: &fuzzynav_plan::PlanError) -> String {
    use fuzzynav_plan::warren::WarrenFailure as W;
    use fuzzynav_plan::PlanError as E;
    match e {
        E::NoPath { .. } => "no path".into(),
        E::Budget { .. } => "budget".into(),
        E::LocalMinimum { .. } => "local minimum".into(),
        E::Warren(W::Converged { .. }) => "converged".into(),
        E::Warren(W::Cycle { .. }) => "cycle".into(),
        E::Warren(W::GoalBlocked { .. }) => "goal blocked".into(),
        E::Warren(W::TooManyGoals { .. }) => "too many goals".into(),
        E::CollidingPath { .. } => "colliding path withheld".into(),
        other => other.to_string(),
    }
}

fn free_point_near(
    space: &fuzzynav_plan::PlanSpace,
    p: Vec2,
    rng: &mut ChaCha8Rng,
) -> Option<Vec2> {
    if space.is_point_free(p) {
        return Some(p);
    }
    let b = space.bounds();
    for k in 0..400 {
        let r = 0.05 * (k as f64 + 1.0);
        let q = p + Vec2::new(rng.gen_range(-r..r), rng.gen_range(-r..r));
        let q = Vec2::new(q.x.clamp(b.min.x, b.max.x), q.y.clamp(b.min.y, b.max.y));
        if space.is_point_free(q) {
            return Some(q);
        }
    }
    None
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

/// Run every planner on `a.n` random scenes (calling `each` after each
/// scene) and report, per planner, the success rate on solvable scenes (by
/// scene kind too), the no-path proofs on unsolvable ones, the length
/// relative to the visibility optimum and planning-time percentiles — as
/// one JSON object (`per_planner` under `"planners"`).
pub fn planners(a: &PlannersBench, each: &mut dyn FnMut()) -> anyhow::Result<serde_json::Value> {
    if a.n == 0 {
        bail!("--n must be at least 1");
    }
    for (flag, v) in [("--growth", a.growth), ("--merge-gap", a.merge_gap)] {
        if !(v.is_finite() && v >= 0.0) {
            bail!(
                "{flag} must be a length ≥ 0 in metres, got {}",
                fuzzynav_world::number::num(v)
            );
        }
    }
    let params = |kind: PlannerKind| -> Vec<(String, f64)> {
        let mut p = vec![("time_limit".to_string(), a.time_limit)];
        match kind {
            PlannerKind::Grid | PlannerKind::Theta => p.push(("resolution".into(), a.resolution)),
            PlannerKind::Quadtree => p.push(("min_cell".into(), a.resolution)),
            _ => {}
        }
        p
    };
    let planners = PlannerKind::ALL
        .iter()
        .map(|&k| build_planner(k, &params(k)))
        .collect::<Result<Vec<_>, _>>()?;
    let vis = PlannerKind::ALL
        .iter()
        .position(|k| *k == PlannerKind::Visibility)
        .expect("listed");
    let mut rng = ChaCha8Rng::seed_from_u64(a.seed);
    let mut trials = Vec::with_capacity(a.n);
    let mut skipped = 0usize;
    for i in 0..a.n {
        each();
        let kind = SceneKind::ALL[i % SceneKind::ALL.len()];
        let count = rng.gen_range(1..=100);
        let scene = scenes::generate(kind, count, rng.gen());
        let (cspace, space) = bridge::space_from_obstacles(
            &scene.obstacles,
            scenes::arena(&scene),
            a.growth,
            a.merge_gap,
        )
        .with_context(|| {
            format!(
                "scene {i} ({}): building the configuration space",
                kind.name()
            )
        })?;
        let (Some(start), Some(goal)) = (
            free_point_near(&space, scene.start, &mut rng),
            free_point_near(&space, scene.goal, &mut rng),
        ) else {
            skipped += 1;
            continue;
        };
        let mut results = Vec::with_capacity(planners.len());
        for p in &planners {
            let t0 = Instant::now();
            let r = p.plan(&cspace, start, goal);
            let dt = t0.elapsed().as_secs_f64();
            results.push((r.map(|p| p.length).map_err(|e| error_class(&e)), dt));
        }
        let optimum = results[vis].0.as_ref().ok().copied();
        let solvable = optimum.is_some() || !matches!(&results[vis].0, Err(c) if c == "no path");
        trials.push(Trial {
            kind,
            solvable,
            optimum,
            results,
        });
    }
    let mut per_planner = Vec::new();
    for (pi, &pk) in PlannerKind::ALL.iter().enumerate() {
        let solvable: Vec<&Trial> = trials.iter().filter(|t| t.solvable).collect();
        let ok = solvable.iter().filter(|t| t.results[pi].0.is_ok()).count();
        let unsolvable: Vec<&Trial> = trials.iter().filter(|t| !t.solvable).collect();
        let proved = unsolvable
            .iter()
            .filter(|t| matches!(&t.results[pi].0, Err(c) if c == "no path"))
            .count();
        let mut ratios: Vec<f64> = trials
            .iter()
            .filter_map(|t| match (&t.results[pi].0, t.optimum) {
                (Ok(l), Some(o)) if o > 0.0 => Some(l / o),
                _ => None,
            })
            .collect();
        ratios.sort_by(f64::total_cmp);
        let mut times: Vec<f64> = trials.iter().map(|t| t.results[pi].1 * 1e3).collect();
        times.sort_by(f64::total_cmp);
        let mut failures = std::collections::BTreeMap::<String, usize>::new();
        for t in trials.iter().filter(|t| t.solvable) {
            if let Err(c) = &t.results[pi].0 {
                *failures.entry(c.clone()).or_default() += 1;
            }
        }
        let by_kind: serde_json::Map<String, serde_json::Value> = SceneKind::ALL
            .iter()
            .map(|&k| {
                let ts: Vec<&&Trial> = solvable.iter().filter(|t| t.kind == k).collect();
                let ok = ts.iter().filter(|t| t.results[pi].0.is_ok()).count();
                let rate = if ts.is_empty() {
                    f64::NAN
                } else {
                    ok as f64 / ts.len() as f64
                };
                (k.name().to_string(), json!(rate))
            })
            .collect();
        per_planner.push(json!({
            "planner": pk.name(),
            "success_rate": if solvable.is_empty() { f64::NAN } else { ok as f64 / solvable.len() as f64 },
            "success_by_scene": by_kind,
            "no_path_proved": format!("{proved}/{}", unsolvable.len()),
            "length_ratio": {"mean": if ratios.is_empty() { f64::NAN } else { ratios.iter().sum::<f64>() / ratios.len() as f64 },
                             "median": percentile(&ratios, 0.5), "p95": percentile(&ratios, 0.95), "max": percentile(&ratios, 1.0)},
            "time_ms": {"p50": percentile(&times, 0.5), "p90": percentile(&times, 0.9), "p99": percentile(&times, 0.99), "max": percentile(&times, 1.0)},
            "failures": failures,
        }));
    }
    let solvable = trials.iter().filter(|t| t.solvable).count();
    let v = json!({
        "benchmark": "planners", "scenes": trials.len(), "skipped_no_free_start_or_goal": skipped,
        "solvable": solvable, "seed": a.seed, "growth": a.growth, "resolution": a.resolution,
        "build": build_profile(), "planners": per_planner,
    });
    Ok(v)
}
