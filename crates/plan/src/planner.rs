//! The one planner interface, its options, and building planners by name.

use crate::budget::Budget;
use crate::clear::keep_clear;
use crate::cspace::ConfigSpace;
use crate::error::PlanError;
use crate::path::{polyline_length, shortcut, smooth_corners, validate, Path};
use crate::space::PlanSpace;
use fuzzynav_geom::Vec2;
use std::time::Duration;

/// Budgets and post-processing shared by every planner.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanOptions {
    /// Most iterations (expansions, intermediate goals, descent steps).
    pub max_iterations: usize,
    /// Most wall-clock time per call.
    pub time_limit: Option<Duration>,
    /// Shortcut the raw path by visibility (loop removal).
    pub shortcut: bool,
    /// Round corners with this blend radius (metres), staying free.
    pub smoothing: Option<f64>,
    /// Push the way-points up to this far (metres) clear of the grown
    /// outlines where there is room ([`crate::clear::keep_clear`]): a
    /// shortest path touches every corner it turns, and the pilot cuts
    /// corners. `None` (the default) keeps the path as searched.
    pub clearance: Option<f64>,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            max_iterations: 1_000_000,
            time_limit: Some(Duration::from_secs(10)),
            shortcut: true,
            smoothing: None,
            clearance: None,
        }
    }
}

/// A path planner over the configuration space.
///
/// Implementors write [`Planner::search`]; callers use [`Planner::plan_in`]
/// (or `plan` on a [`crate::cspace::ConfigSpace`]), which checks the start
/// and goal, runs the search under the budget, post-processes, and refuses
/// to return any path that enters an obstacle.
pub trait Planner: Send + Sync {
    /// Short name (`warren`, `visibility`, …).
    fn name(&self) -> &'static str;

    /// The planner's budgets and post-processing.
    fn options(&self) -> &PlanOptions;

    /// The raw way-points from `start` to `goal` (both already checked
    /// free), before post-processing.
    fn search(
        &self,
        space: &PlanSpace,
        start: Vec2,
        goal: Vec2,
        budget: &Budget,
    ) -> Result<Vec<Vec2>, PlanError>;

    /// Plan in a [`PlanSpace`]: validate input, search, post-process, check.
    fn plan_in(&self, space: &PlanSpace, start: Vec2, goal: Vec2) -> Result<Path, PlanError> {
        check_endpoints(space, start, goal)?;
        let opts = self.options();
        let budget = Budget::new(opts.max_iterations, opts.time_limit);
        let mut points = self.search(space, start, goal, &budget)?;
        validate(space, self.name(), &points)?;
        if opts.shortcut {
            points = shortcut(space, &points);
        }
        if let Some(r) = opts.smoothing {
            points = smooth_corners(space, &points, r, 8);
        }
        if let Some(c) = opts.clearance {
            points = keep_clear(space, &points, c);
        }
        // Post-processing keeps the path free; check that it did.
        if opts.shortcut || opts.smoothing.is_some() || opts.clearance.is_some() {
            validate(space, self.name(), &points)?;
        }
        debug_assert!(polyline_length(&points).is_finite());
        Ok(Path::new(points))
    }

    /// Plan from `start` to `goal` in a configuration space. The path is
    /// checked once more with the configuration space's own segment test
    /// before it is returned.
    fn plan(&self, cspace: &ConfigSpace, start: Vec2, goal: Vec2) -> Result<Path, PlanError> {
        let space = PlanSpace::from_cspace(cspace);
        let path = self.plan_in(&space, start, goal)?;
        for (k, w) in path.waypoints.windows(2).enumerate() {
            if !cspace.is_segment_free(w[0], w[1]) {
                let obstacle = cspace
                    .obstacles_on_segment(w[0], w[1])
                    .first()
                    .map_or("the arena walls".to_string(), |&o| {
                        space.label(o).to_string()
                    });
                return Err(PlanError::CollidingPath {
                    planner: self.name(),
                    segment: k,
                    obstacle,
                });
            }
        }
        Ok(path)
    }
}

/// Reject a start or goal that is not finite, outside the arena, inside
/// an obstacle (naming it), or walled in by one ([`PlanError::WalledIn`]).
pub fn check_endpoints(space: &PlanSpace, start: Vec2, goal: Vec2) -> Result<(), PlanError> {
    for (what, p) in [("start", start), ("goal", goal)] {
        if !p.is_finite() {
            return Err(PlanError::NotFinite { what });
        }
        if !space.in_bounds(p) {
            return Err(PlanError::OutsideArena { what, at: p });
        }
        if space.obstacle_at(p).is_some() {
            return Err(match space.locate_solid(p) {
                Err(o) => PlanError::WalledIn {
                    what,
                    at: p,
                    obstacle: space.label(o).to_string(),
                },
                Ok(o) => {
                    let obstacle = space.label(o.unwrap_or(0)).to_string();
                    if what == "start" {
                        PlanError::StartInObstacle { at: p, obstacle }
                    } else {
                        PlanError::GoalInObstacle { at: p, obstacle }
                    }
                }
            });
        }
    }
    Ok(())
}

/// The planners, by name: the scenario vocabulary's own type, so a
/// scenario's `[planner] name` needs no conversion.
pub use fuzzynav_world::PlannerKind;

/// The parameter names [`build_planner`] accepts for `kind`.
pub fn parameter_names(kind: PlannerKind) -> &'static [&'static str] {
    match kind {
        PlannerKind::Warren => &[
            "max_iterations",
            "time_limit",
            "shortcut",
            "smoothing",
            "clearance",
            "epsilon",
            "forcing",
            "seed",
            "max_goals",
        ],
        PlannerKind::Visibility => &[
            "max_iterations",
            "time_limit",
            "shortcut",
            "smoothing",
            "clearance",
            "full_graph",
        ],
        PlannerKind::Grid | PlannerKind::Theta => &[
            "max_iterations",
            "time_limit",
            "shortcut",
            "smoothing",
            "clearance",
            "resolution",
        ],
        PlannerKind::Potential => &[
            "max_iterations",
            "time_limit",
            "shortcut",
            "smoothing",
            "clearance",
            "step",
            "influence",
            "repulsion",
            "patience",
        ],
        PlannerKind::Quadtree => &[
            "max_iterations",
            "time_limit",
            "shortcut",
            "smoothing",
            "clearance",
            "min_cell",
        ],
    }
}

/// Build planner `kind` from a scenario's `[planner]` table: Warren's
/// `epsilon`, the grid planners' `resolution` (also the quadtree's smallest
/// cell), the scenario's `seed` for Warren's random push, and
/// `[planner.options]`. With `strict`, an option `kind` does not take is an
/// error; otherwise (planning with a planner other than the scenario's)
/// such options are skipped.
pub fn planner_from_settings(
    kind: PlannerKind,
    settings: &fuzzynav_world::PlannerSettings,
    seed: u64,
    strict: bool,
) -> Result<Box<dyn Planner>, PlanError> {
    let names = parameter_names(kind);
    let mut params: Vec<(String, f64)> = Vec::new();
    match kind {
        PlannerKind::Warren => {
            params.push(("epsilon".into(), settings.epsilon));
            params.push(("seed".into(), seed as f64));
        }
        PlannerKind::Grid | PlannerKind::Theta => {
            params.push(("resolution".into(), settings.resolution))
        }
        PlannerKind::Quadtree => params.push(("min_cell".into(), settings.resolution)),
        _ => {}
    }
    for (k, v) in &settings.options {
        if names.contains(&k.as_str()) {
            params.retain(|(p, _)| p != k);
            params.push((k.clone(), *v));
        } else if strict {
            return Err(PlanError::BadParameter(format!(
                "{kind}: unknown option `{k}` in [planner.options] (it takes: {})",
                names.join(", ")
            )));
        }
    }
    build_planner(kind, &params)
}

/// Build a planner by kind with named numeric parameters (unknown names
/// are an error, so typos in a scenario file are caught):
///
/// * all: `max_iterations`, `time_limit` (s), `shortcut` (0/1), `smoothing` (m),
///   `clearance` (m, 0–1)
/// * warren: `epsilon` (m), `forcing` (0/1), `seed`, `max_goals`
/// * visibility: `full_graph` (0/1)
/// * grid, theta: `resolution` (m)
/// * potential: `step`, `influence` (m), `repulsion`, `patience`
/// * quadtree: `min_cell` (m)
pub fn build_planner(
    kind: PlannerKind,
    params: &[(String, f64)],
) -> Result<Box<dyn Planner>, PlanError> {
    let mut opts = PlanOptions::default();
    let mut rest = Vec::new();
    for (k, v) in params {
        let v = *v;
        let n = fuzzynav_world::number::num(v);
        let bad = || PlanError::BadParameter(format!("{kind}: `{k}` = {n} is out of range"));
        match k.as_str() {
            "max_iterations" if v >= 1.0 => opts.max_iterations = v as usize,
            // try_: 1e300 s (or inf) is no Duration and must not panic.
            "time_limit" if v > 0.0 => {
                opts.time_limit = Some(Duration::try_from_secs_f64(v).map_err(|_| bad())?)
            }
            "shortcut" => opts.shortcut = v != 0.0,
            "smoothing" if v >= 0.0 => opts.smoothing = (v > 0.0).then_some(v),
            "clearance" if (0.0..=1.0).contains(&v) => opts.clearance = (v > 0.0).then_some(v),
            "max_iterations" | "time_limit" | "smoothing" | "clearance" => return Err(bad()),
            _ => rest.push((k.as_str(), v)),
        }
    }
    let unknown = |k: &str| PlanError::BadParameter(format!("{kind}: unknown parameter `{k}`"));
    let positive = |k: &str, v: f64| {
        if v > 0.0 && v.is_finite() {
            Ok(v)
        } else {
            Err(PlanError::BadParameter(format!(
                "{kind}: `{k}` must be > 0, got {}",
                fuzzynav_world::number::num(v)
            )))
        }
    };
    Ok(match kind {
        PlannerKind::Warren => {
            let mut p = crate::warren::WarrenPlanner {
                options: opts,
                ..Default::default()
            };
            for (k, v) in rest {
                match k {
                    "epsilon" => p.epsilon = positive(k, v)?,
                    "forcing" => p.forcing = v != 0.0,
                    "seed" => p.seed = v as u64,
                    "max_goals" => p.max_goals = positive(k, v)? as usize,
                    _ => return Err(unknown(k)),
                }
            }
            Box::new(p)
        }
        PlannerKind::Visibility => {
            // Shortcutting a shortest path is wasted work: off unless asked.
            if !params.iter().any(|(k, _)| k == "shortcut") {
                opts.shortcut = false;
            }
            let mut p = crate::visibility::VisibilityPlanner {
                options: opts,
                ..Default::default()
            };
            for (k, v) in rest {
                match k {
                    "full_graph" => p.full_graph = v != 0.0,
                    _ => return Err(unknown(k)),
                }
            }
            Box::new(p)
        }
        PlannerKind::Grid | PlannerKind::Theta => {
            let mut p = if kind == PlannerKind::Grid {
                crate::raster::GridPlanner::astar(0.05)
            } else {
                crate::raster::GridPlanner::theta(0.05)
            };
            p.options = opts;
            for (k, v) in rest {
                match k {
                    "resolution" => p.resolution = positive(k, v)?,
                    _ => return Err(unknown(k)),
                }
            }
            Box::new(p)
        }
        PlannerKind::Potential => {
            let mut p = crate::potential::PotentialPlanner::default();
            p.options.time_limit = opts.time_limit;
            p.options.shortcut = opts.shortcut;
            p.options.smoothing = opts.smoothing;
            p.options.clearance = opts.clearance;
            if params.iter().any(|(k, _)| k == "max_iterations") {
                p.options.max_iterations = opts.max_iterations;
            }
            for (k, v) in rest {
                match k {
                    "step" => p.step = positive(k, v)?,
                    "influence" => p.influence = positive(k, v)?,
                    "repulsion" if v >= 0.0 => p.repulsion = v,
                    "patience" => p.patience = positive(k, v)? as usize,
                    _ => return Err(unknown(k)),
                }
            }
            Box::new(p)
        }
        PlannerKind::Quadtree => {
            let mut p = crate::quadtree::QuadtreePlanner {
                options: opts,
                ..Default::default()
            };
            for (k, v) in rest {
                match k {
                    "min_cell" => p.min_cell = positive(k, v)?,
                    _ => return Err(unknown(k)),
                }
            }
            Box::new(p)
        }
    })
}
