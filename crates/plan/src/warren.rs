//! Warren's planner as the thesis built it (ch. 5 §3; appendix C
//! `pathplanner`, `findig`, `calcig`, `removeloops`).
//!
//! A trial vector runs from the current start to the goal on top of a FILO
//! stack. When it cuts an obstacle, the chord's midpoint `m` is found and an
//! intermediate goal is pushed out from the obstacle's centroid through `m`,
//! ε beyond the grown obstacle (`findig`/`calcig`); the goal is stacked and
//! the trial repeated. While the trial keeps cutting the *same* obstacle the
//! push continues in the first direction, from the previous midpoint through
//! the new one (the thesis's fix for concave obstacles, figs. 3–7). If the
//! centroid lies on the trial line a direction at 90° is chosen at random
//! (seeded). Obstacles are dealt with as they are met (fig. 10). When a goal
//! is reached it becomes the new start, and the intermediate goals of the
//! same forcing chain are dropped (fig. 4: B¹…B⁵ are not used); the next
//! goal down the stack is tried. Loop removal and shortening (fig. 11,
//! `removeloops`) are the shared shortcut post-processing.
//!
//! The method is incomplete: concave obstacles whose centroid lies outside
//! (fig. 2), mazes (fig. 8) and spirals defeat it. Here each of those ends in
//! a [`WarrenFailure`] naming what happened, after a bounded number of
//! intermediate goals: never a hang.

use crate::budget::Budget;
use crate::error::PlanError;
use crate::planner::{PlanOptions, Planner};
use crate::space::PlanSpace;
use fuzzynav_geom::{PointLocation, Vec2};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How Warren's method failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WarrenFailure {
    /// Successive intermediate goals converge on a point without clearing
    /// the obstacle (the endless search of thesis fig. 2).
    #[error("intermediate goals converge at ({:.3}, {:.3}) against {obstacle} without clearing it{}", .at.x, .at.y,
        if *.centroid_outside { " (its centroid lies outside it: concave obstacle, thesis fig. 2)" } else { "" })]
    Converged {
        /// The obstacle.
        obstacle: String,
        /// Where the goals converge.
        at: Vec2,
        /// Whether the obstacle's centroid lies outside the obstacle.
        centroid_outside: bool,
    },
    /// The path came back to a point it had already reached with the same
    /// goals pending: the method is cycling (a maze or spiral, thesis fig. 8).
    #[error("the path returns to ({:.3}, {:.3}) with the same goals pending, going round {obstacle}: the method cycles (maze or spiral, thesis fig. 8)", .at.x, .at.y)]
    Cycle {
        /// The obstacle being rounded.
        obstacle: String,
        /// The repeated point.
        at: Vec2,
    },
    /// An intermediate goal pushed out of one obstacle lands in another (or
    /// outside the arena) in both directions.
    #[error("found no way past {obstacle}: pushed out of it to either side, the intermediate goal lands in {other} (the method stops here; a complete planner such as visibility tells whether a path exists)")]
    GoalBlocked {
        /// The obstacle pushed from.
        obstacle: String,
        /// Where the goal landed.
        other: String,
    },
    /// Too many intermediate goals without reaching the goal.
    #[error("no path after {goals} intermediate goals (last rounding {obstacle}): maze- or spiral-like obstacles defeat the method")]
    TooManyGoals {
        /// The count.
        goals: usize,
        /// The obstacle being rounded last.
        obstacle: String,
    },
}

/// Warren's planner.
#[derive(Clone, Debug)]
pub struct WarrenPlanner {
    /// Distance pushed beyond the grown obstacle, metres.
    pub epsilon: f64,
    /// Keep forcing with the previous midpoint on the same obstacle (the
    /// thesis's concave variant). `false` is Warren's original rule: always
    /// from the centroid.
    pub forcing: bool,
    /// Seed of the random 90° push.
    pub seed: u64,
    /// Most intermediate goals per plan.
    pub max_goals: usize,
    /// Budgets and post-processing.
    pub options: PlanOptions,
}

impl Default for WarrenPlanner {
    fn default() -> Self {
        WarrenPlanner {
            epsilon: 0.02,
            forcing: true,
            seed: 0,
            max_goals: 2000,
            options: PlanOptions::default(),
        }
    }
}

#[derive(Clone, Copy)]
struct Goal {
    at: Vec2,
    chain: u32,
}

impl WarrenPlanner {
    /// Push out of obstacle `o` from `m` along `dir` until free, plus ε
    /// (`calcig`): the end of the first interior stretch of the ray.
    fn push_out(&self, space: &PlanSpace, o: usize, m: Vec2, dir: Vec2) -> Vec2 {
        let b = space.obstacles()[o].bounding_box();
        let reach = (b.width() + b.height()) * 2.0 + m.distance(b.center()) + 1.0;
        let far = m + dir * reach;
        let iv = space.interior_intervals(o, m, far);
        let t = iv.first().map_or(0.0, |i| i.1);
        m.lerp(far, t) + dir * self.epsilon
    }
}

impl Planner for WarrenPlanner {
    fn name(&self) -> &'static str {
        "warren"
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
        if !(self.epsilon > 0.0 && self.epsilon.is_finite()) {
            return Err(PlanError::BadParameter(format!(
                "warren epsilon must be > 0, got {}",
                self.epsilon
            )));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut path = vec![start];
        let mut cur = start;
        let mut stack = vec![Goal { at: goal, chain: 0 }];
        let mut next_chain = 1u32;
        // (obstacle, previous midpoint, chain) while forcing round one obstacle.
        let mut forcing: Option<(usize, Vec2, u32)> = None;
        let mut chain_goals: Vec<Vec2> = Vec::new();
        let mut arrivals: Vec<(Vec2, Vec<Vec2>)> = Vec::new();
        let mut goals = 0usize;
        let mut iterations = 0usize;
        let tol = self.epsilon * 0.05;
        while let Some(&target) = stack.last() {
            iterations += 1;
            budget
                .check(iterations)
                .map_err(|source| PlanError::Budget {
                    planner: "warren",
                    source,
                })?;
            let Some(block) = space.first_blocking(cur, target.at) else {
                // Visible: the goal becomes the new start.
                path.push(target.at);
                cur = target.at;
                stack.pop();
                while stack
                    .last()
                    .is_some_and(|g| g.chain == target.chain && g.chain != 0)
                {
                    stack.pop();
                }
                // The method is deterministic in (position, goal stack): if
                // that state recurs, it will go round for ever. (Merely
                // passing an earlier point again, as in the path reversal
                // of fig. 11, is not a cycle.)
                let state: Vec<Vec2> = stack.iter().map(|g| g.at).collect();
                let same = |(p, st): &(Vec2, Vec<Vec2>)| {
                    p.distance(cur) < tol
                        && st.len() == state.len()
                        && st.iter().zip(&state).all(|(a, b)| a.distance(*b) < tol)
                };
                if arrivals.iter().any(same) {
                    let o = forcing.map_or(String::from("the obstacles"), |f| {
                        space.label(f.0).to_string()
                    });
                    return Err(WarrenFailure::Cycle {
                        obstacle: o,
                        at: cur,
                    }
                    .into());
                }
                arrivals.push((cur, state));
                forcing = None;
                chain_goals.clear();
                continue;
            };
            let o = block.obstacle;
            let poly = &space.obstacles()[o];
            let centroid = poly.centroid();
            let m = block.entry.lerp(block.exit, 0.5);
            let (from, chain) = match forcing {
                Some((fo, prev_m, chain)) if fo == o && self.forcing => (prev_m, chain),
                Some((fo, _, chain)) if fo == o => (centroid, chain),
                _ => {
                    next_chain += 1;
                    chain_goals.clear();
                    (centroid, next_chain)
                }
            };
            let trial = target.at - cur;
            let dir = match (m - from).normalized() {
                Some(d) if (m - from).length() > 1e-9 * (1.0 + trial.length()) => d,
                // The centroid (or previous midpoint) is on the trial line:
                // push at 90° to it, one way or the other at random.
                _ => {
                    let side = if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
                    trial.perp().normalized().unwrap_or(Vec2::new(1.0, 0.0)) * side
                }
            };
            // findig's second try: if the goal lands in another obstacle or
            // outside the arena, push the other way.
            let mut ig = self.push_out(space, o, m, dir);
            if !space.is_point_free(ig) {
                let first = ig;
                ig = self.push_out(space, o, m, -dir);
                if !space.is_point_free(ig) {
                    let other = match space.obstacle_at(first) {
                        Some(k) => space.label(k).to_string(),
                        None => "the area outside the arena".to_string(),
                    };
                    return Err(WarrenFailure::GoalBlocked {
                        obstacle: space.label(o).to_string(),
                        other,
                    }
                    .into());
                }
            }
            if chain_goals.iter().any(|g| g.distance(ig) < tol) {
                let centroid_outside = poly.locate(centroid) != PointLocation::Inside;
                return Err(WarrenFailure::Converged {
                    obstacle: space.label(o).to_string(),
                    at: ig,
                    centroid_outside,
                }
                .into());
            }
            goals += 1;
            if goals > self.max_goals {
                return Err(WarrenFailure::TooManyGoals {
                    goals: self.max_goals,
                    obstacle: space.label(o).to_string(),
                }
                .into());
            }
            chain_goals.push(ig);
            stack.push(Goal { at: ig, chain });
            forcing = Some((o, m, chain));
        }
        Ok(path)
    }
}
