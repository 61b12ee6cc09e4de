//! Grid A* and Theta* on an occupancy grid rasterised from the
//! configuration space at a chosen resolution.
//!
//! A cell is blocked when any grown obstacle comes within half a cell
//! diagonal of its centre (conservative), so moves between free cell centres
//! are collision-free; the true start and goal are joined to their cells'
//! centres by a checked segment.

use crate::budget::Budget;
use crate::error::PlanError;
use crate::grid::OccupancyGrid;
use crate::grid_search::GridSearch;
use crate::planner::{PlanOptions, Planner};
use crate::space::PlanSpace;
use fuzzynav_geom::{PointLocation, Vec2};

/// A configuration space rasterised to cells of `resolution` metres.
pub struct Raster {
    /// The grid (y index increases north).
    pub grid: OccupancyGrid,
    /// South-west corner of cell (0, 0).
    pub origin: Vec2,
    /// Cell size, metres.
    pub resolution: f64,
}

impl Raster {
    /// Rasterise `space`; fails on a non-positive resolution or one giving
    /// more than 16 million cells.
    pub fn new(space: &PlanSpace, resolution: f64) -> Result<Raster, PlanError> {
        Raster::new_within(space, resolution, &Budget::unlimited(), "grid")
    }

    /// [`Raster::new`], stopping with [`PlanError::Budget`] (for
    /// `planner`) once `budget`'s time is up: a large arena with
    /// thousand-vertex obstacles can take longer to rasterise than the
    /// whole planning call may (issue #15).
    pub fn new_within(
        space: &PlanSpace,
        resolution: f64,
        budget: &Budget,
        planner: &'static str,
    ) -> Result<Raster, PlanError> {
        let b = space.bounds();
        if !(resolution > 0.0 && resolution.is_finite()) {
            return Err(PlanError::BadParameter(format!(
                "grid resolution must be > 0 m, got {resolution}"
            )));
        }
        let w = (b.width() / resolution).floor().max(1.0);
        let h = (b.height() / resolution).floor().max(1.0);
        if w * h > 16e6 {
            return Err(PlanError::BadParameter(format!(
                "grid resolution {resolution} m gives {w}×{h} cells (limit 16 million)"
            )));
        }
        let (w, h) = (w as u32, h as u32);
        let mut grid = OccupancyGrid::new(w, h);
        let half_diag = resolution * std::f64::consts::FRAC_1_SQRT_2;
        let origin = b.min;
        for poly in space.obstacles() {
            let bb = poly.bounding_box().expanded(half_diag);
            let x0 = ((bb.min.x - origin.x) / resolution).floor().max(0.0) as u32;
            let y0 = ((bb.min.y - origin.y) / resolution).floor().max(0.0) as u32;
            let x1 = (((bb.max.x - origin.x) / resolution).ceil().max(0.0) as u32).min(w);
            let y1 = (((bb.max.y - origin.y) / resolution).ceil().max(0.0) as u32).min(h);
            for y in y0..y1 {
                budget
                    .check_time()
                    .map_err(|source| PlanError::Budget { planner, source })?;
                for x in x0..x1 {
                    let c = origin
                        + Vec2::new((x as f64 + 0.5) * resolution, (y as f64 + 0.5) * resolution);
                    if poly.locate(c) == PointLocation::Inside
                        || poly.distance_to_boundary(c) < half_diag
                    {
                        grid.set_blocked((x, y), true);
                    }
                }
            }
        }
        Ok(Raster {
            grid,
            origin,
            resolution,
        })
    }

    /// Centre of a cell.
    pub fn center(&self, (x, y): (u32, u32)) -> Vec2 {
        self.origin
            + Vec2::new(
                (x as f64 + 0.5) * self.resolution,
                (y as f64 + 0.5) * self.resolution,
            )
    }

    /// The free cell, among the one holding `p` and its neighbours, whose
    /// centre `p` sees (nearest first).
    fn entry_cell(&self, space: &PlanSpace, p: Vec2) -> Option<(u32, u32)> {
        let cx = ((p.x - self.origin.x) / self.resolution).floor() as i64;
        let cy = ((p.y - self.origin.y) / self.resolution).floor() as i64;
        let mut cands: Vec<(f64, (u32, u32))> = Vec::new();
        for dy in -1..=1 {
            for dx in -1..=1 {
                let (x, y) = (cx + dx, cy + dy);
                if !self.grid.is_blocked(x, y) {
                    let c = (x as u32, y as u32);
                    cands.push((self.center(c).distance(p), c));
                }
            }
        }
        cands.sort_by(|a, b| a.0.total_cmp(&b.0));
        cands
            .into_iter()
            .find(|(_, c)| space.is_segment_free(p, self.center(*c)))
            .map(|(_, c)| c)
    }
}

/// Grid A* (or Theta* with `any_angle`) on a rasterised configuration space.
#[derive(Clone, Debug)]
pub struct GridPlanner {
    /// Cell size, metres.
    pub resolution: f64,
    /// Theta* instead of A*.
    pub any_angle: bool,
    /// Budgets and post-processing.
    pub options: PlanOptions,
}

impl GridPlanner {
    /// Grid A* at `resolution` metres.
    pub fn astar(resolution: f64) -> Self {
        GridPlanner {
            resolution,
            any_angle: false,
            options: PlanOptions::default(),
        }
    }

    /// Theta* at `resolution` metres.
    pub fn theta(resolution: f64) -> Self {
        GridPlanner {
            any_angle: true,
            ..Self::astar(resolution)
        }
    }
}

impl Planner for GridPlanner {
    fn name(&self) -> &'static str {
        if self.any_angle {
            "theta"
        } else {
            "grid"
        }
    }

    fn options(&self) -> &PlanOptions {
        &self.options
    }

    fn search(
        &self,
        space: &PlanSpace,
        start: Vec2,
        goal: Vec2,
        budget: &Budget,
    ) -> Result<Vec<Vec2>, PlanError> {
        if space.is_segment_free(start, goal) {
            return Ok(vec![start, goal]);
        }
        let raster = Raster::new_within(space, self.resolution, budget, self.name())?;
        let no_cell = |what: &str| PlanError::NoPath {
            planner: self.name(),
            proof: format!(
                "no free cell next to the {what} at resolution {} m; try a finer grid",
                self.resolution
            ),
        };
        let s = raster
            .entry_cell(space, start)
            .ok_or_else(|| no_cell("start"))?;
        let g = raster
            .entry_cell(space, goal)
            .ok_or_else(|| no_cell("goal"))?;
        let mut search = GridSearch::new(&raster.grid);
        let found = search
            .search_within(s, g, self.any_angle, budget)
            .map_err(|source| PlanError::Budget {
                planner: self.name(),
                source,
            })?;
        let found = found.ok_or_else(|| PlanError::NoPath {
            planner: self.name(),
            proof: format!(
                "searched every free cell reachable from the start on the {}×{} grid at {} m",
                raster.grid.width(),
                raster.grid.height(),
                self.resolution
            ),
        })?;
        let mut pts = vec![start];
        pts.extend(found.cells.iter().map(|&c| raster.center(c)));
        pts.push(goal);
        Ok(pts)
    }
}
