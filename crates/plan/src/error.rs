//! Why planning failed: one typed error for every planner.

use crate::budget::BudgetExceeded;
use crate::warren::WarrenFailure;
use fuzzynav_geom::Vec2;

/// A planner's failure.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The start lies inside a grown obstacle.
    #[error("start ({:.3}, {:.3}) is not in free space: it lies inside {obstacle}", .at.x, .at.y)]
    StartInObstacle {
        /// The start.
        at: Vec2,
        /// The obstacle it is in.
        obstacle: String,
    },
    /// The goal lies inside a grown obstacle.
    #[error("goal ({:.3}, {:.3}) is not in free space: it lies inside {obstacle}", .at.x, .at.y)]
    GoalInObstacle {
        /// The goal.
        at: Vec2,
        /// The obstacle it is in.
        obstacle: String,
    },
    /// Start or goal is free but walled in: it lies in a pocket that a
    /// merged obstacle encloses on every side, so no path leaves or
    /// reaches it.
    #[error("{what} ({:.3}, {:.3}) is walled in: it is free, but {obstacle} encloses it on every side", .at.x, .at.y)]
    WalledIn {
        /// `"start"` or `"goal"`.
        what: &'static str,
        /// The point.
        at: Vec2,
        /// The obstacle round it.
        obstacle: String,
    },
    /// Start or goal is outside the region the robot's centre may occupy.
    #[error("{what} ({:.3}, {:.3}) lies outside the arena (shrunk by the robot's radius)", .at.x, .at.y)]
    OutsideArena {
        /// `"start"` or `"goal"`.
        what: &'static str,
        /// The point.
        at: Vec2,
    },
    /// A point is not finite.
    #[error("{what} is not a finite point")]
    NotFinite {
        /// `"start"` or `"goal"`.
        what: &'static str,
    },
    /// No path exists; `proof` says how the planner knows (complete
    /// planners searched everything reachable).
    #[error("{planner}: no path from start to goal ({proof})")]
    NoPath {
        /// The planner.
        planner: &'static str,
        /// How the planner knows.
        proof: String,
    },
    /// The planner ran out of its time or iteration budget.
    #[error("{planner}: {source}")]
    Budget {
        /// The planner.
        planner: &'static str,
        /// Which limit.
        source: BudgetExceeded,
    },
    /// Warren's method failed in one of its known ways (thesis ch. 5 §3).
    #[error("warren: {0}")]
    Warren(#[from] WarrenFailure),
    /// The potential field trapped the robot in a local minimum.
    #[error("potential: stuck in a local minimum at ({:.3}, {:.3}), {distance:.3} m from the goal", .at.x, .at.y)]
    LocalMinimum {
        /// Where the descent stalled.
        at: Vec2,
        /// Remaining distance to the goal.
        distance: f64,
    },
    /// The planner produced a path that enters an obstacle; it is withheld.
    #[error("{planner}: path segment {segment} enters {obstacle}; path withheld")]
    CollidingPath {
        /// The planner.
        planner: &'static str,
        /// Index of the bad segment.
        segment: usize,
        /// The obstacle it enters (or "the arena boundary").
        obstacle: String,
    },
    /// A planner parameter is out of range.
    #[error("bad planner parameter: {0}")]
    BadParameter(String),
}
