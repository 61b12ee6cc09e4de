//! Potential-field planner in the virtual-force-field style (Borenstein &
//! Koren; thesis ch. 3 §3.4): the goal pulls with a constant force, every
//! grown obstacle within the influence distance pushes away from its nearest
//! boundary point with a force growing as the gap closes, and the path
//! follows the resultant in fixed steps.
//!
//! The method is local: where the forces cancel (in front of a wall, inside
//! a U) it stalls, and that is reported as [`PlanError::LocalMinimum`]
//! rather than a path that goes nowhere.

use crate::budget::Budget;
use crate::error::PlanError;
use crate::planner::{PlanOptions, Planner};
use crate::space::PlanSpace;
use fuzzynav_geom::{PointLocation, Vec2};

/// Virtual-force-field planner.
#[derive(Clone, Debug)]
pub struct PotentialPlanner {
    /// Step length, metres.
    pub step: f64,
    /// Obstacles farther than this exert no force, metres.
    pub influence: f64,
    /// Repulsion gain relative to the unit attraction.
    pub repulsion: f64,
    /// Steps without getting a half step closer to the goal before the
    /// descent is declared stuck.
    pub patience: usize,
    /// Budgets and post-processing.
    pub options: PlanOptions,
}

impl Default for PotentialPlanner {
    fn default() -> Self {
        PotentialPlanner {
            step: 0.05,
            influence: 0.5,
            repulsion: 0.05,
            patience: 100,
            options: PlanOptions {
                max_iterations: 20_000,
                ..PlanOptions::default()
            },
        }
    }
}

impl PotentialPlanner {
    fn force(&self, space: &PlanSpace, p: Vec2, goal: Vec2) -> Vec2 {
        let mut f = (goal - p).normalized().unwrap_or(Vec2::ZERO);
        // As in the VFF's certainty grid, every piece of obstacle boundary
        // within reach pushes (not only the nearest point), so a flat face
        // seen off-centre pushes sideways too and the path slides round.
        let h = self.influence / 8.0;
        for poly in space.obstacles() {
            if poly.bounding_box().distance_to_point(p) > self.influence {
                continue;
            }
            if poly.locate(p) == PointLocation::Inside {
                continue;
            }
            for e in poly.edges() {
                if e.distance_to_point(p) >= self.influence {
                    continue;
                }
                let n = (e.length() / h).ceil().max(1.0) as usize;
                let w = e.length() / n as f64;
                for k in 0..n {
                    let q = e.at((k as f64 + 0.5) / n as f64);
                    let d = q.distance(p);
                    if d < self.influence && d > 1e-12 {
                        let mag = w * self.repulsion * (1.0 / d - 1.0 / self.influence) / (d * d);
                        f += (p - q) * (mag / d);
                    }
                }
            }
        }
        // The arena walls repel too.
        let b = space.bounds();
        for (d, n) in [
            (p.x - b.min.x, Vec2::new(1.0, 0.0)),
            (b.max.x - p.x, Vec2::new(-1.0, 0.0)),
            (p.y - b.min.y, Vec2::new(0.0, 1.0)),
            (b.max.y - p.y, Vec2::new(0.0, -1.0)),
        ] {
            if d < self.influence && d > 1e-12 {
                f += n * (self.repulsion * (1.0 / d - 1.0 / self.influence) / (d * d));
            }
        }
        f
    }
}

impl Planner for PotentialPlanner {
    fn name(&self) -> &'static str {
        "potential"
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
        if !(self.step > 0.0 && self.influence > 0.0 && self.repulsion >= 0.0) {
            return Err(PlanError::BadParameter(
                "potential: step and influence must be > 0, repulsion ≥ 0".into(),
            ));
        }
        let mut pts = vec![start];
        let mut p = start;
        // Progress check: within `patience` steps the descent must get half
        // a step closer to the goal than ever before.
        let window = self.patience;
        let mut best = p.distance(goal);
        let mut since_best = 0usize;
        let mut it = 0usize;
        loop {
            if p.distance(goal) <= self.step && space.is_segment_free(p, goal) {
                pts.push(goal);
                return Ok(pts);
            }
            it += 1;
            budget.check(it).map_err(|source| PlanError::Budget {
                planner: "potential",
                source,
            })?;
            let f = self.force(space, p, goal);
            let Some(dir) = f.normalized() else {
                return Err(PlanError::LocalMinimum {
                    at: p,
                    distance: p.distance(goal),
                });
            };
            // Take the step, shortened if it would enter an obstacle.
            let mut s = self.step;
            let mut next = None;
            while s > self.step * 1e-3 {
                let q = p + dir * s;
                if space.is_segment_free(p, q) {
                    next = Some(q);
                    break;
                }
                s *= 0.5;
            }
            let Some(q) = next else {
                return Err(PlanError::LocalMinimum {
                    at: p,
                    distance: p.distance(goal),
                });
            };
            p = q;
            pts.push(p);
            let d = p.distance(goal);
            if d < best - self.step * 0.5 {
                best = d;
                since_best = 0;
            } else {
                since_best += 1;
                if since_best > window {
                    return Err(PlanError::LocalMinimum { at: p, distance: d });
                }
            }
        }
    }
}
