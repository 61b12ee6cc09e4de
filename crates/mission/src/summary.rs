//! The judged result of a mission (`summary.json`) and its one-screen form
//! for people.

use serde::Serialize;

use crate::Outcome;

/// The judged result of a mission (written as `summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Whether the goal was reached with no collision.
    pub reached: bool,
    /// How the run ended.
    pub outcome: Outcome,
    /// Simulated time, seconds.
    pub time_s: f64,
    /// Distance the robot really travelled, metres.
    pub distance_m: f64,
    /// Length of the planned path, metres.
    pub path_length_m: f64,
    /// Largest distance of the true position from the path while tracing
    /// (outside avoidance mode), metres.
    pub max_deviation_m: f64,
    /// Mean of the same, metres.
    pub mean_deviation_m: f64,
    /// Largest distance of the *estimated* position from the path while
    /// tracing — what the robot itself believes (and what the thesis's
    /// figures plot), metres.
    pub max_estimated_deviation_m: f64,
    /// Smallest clearance between the footprint and the true world, metres.
    pub min_clearance_m: f64,
    /// Collisions counted by the simulator.
    pub collisions: usize,
    /// Distance between the final estimated and true positions, metres.
    pub final_odometry_error_m: f64,
    /// Difference between the final estimated and true headings, degrees.
    pub final_heading_error_deg: f64,
    /// Distance between the final true position and the goal, metres.
    pub goal_error_m: f64,
    /// Control cycles run.
    pub cycles: u64,
    /// Fraction of cycles spent in avoidance mode.
    pub avoidance_fraction: f64,
    /// Mean commanded speed V (0…30) over the run.
    pub mean_v: f64,
    /// The planner that made the path.
    pub planner: String,
    /// The planned way-points, metres.
    pub path: Vec<[f64; 2]>,
    /// Where the rule bases came from.
    pub controllers: String,
    /// The profile that drove the robot (`thesis` or `fuzzynav`).
    pub profile: String,
    /// Simulator seed.
    pub seed: u64,
}

/// A one-screen summary for people.
pub fn format_summary(s: &Summary) -> String {
    let mut out = String::new();
    let line = |out: &mut String, k: &str, v: String| {
        out.push_str(&format!("  {k:<28} {v}\n"));
    };
    out.push_str(&format!("{}: {}\n", s.scenario, s.outcome.describe()));
    line(
        &mut out,
        "time",
        format!("{:.1} s ({} cycles)", s.time_s, s.cycles),
    );
    line(
        &mut out,
        "distance travelled",
        format!(
            "{:.2} m (path {:.2} m, {} way-points, {})",
            s.distance_m,
            s.path_length_m,
            s.path.len(),
            s.planner
        ),
    );
    line(&mut out, "goal error", format!("{:.3} m", s.goal_error_m));
    line(
        &mut out,
        "deviation while tracing",
        format!(
            "max {:.3} m, mean {:.3} m (estimate: max {:.3} m)",
            s.max_deviation_m, s.mean_deviation_m, s.max_estimated_deviation_m
        ),
    );
    line(
        &mut out,
        "minimum clearance",
        format!("{:.3} m", s.min_clearance_m),
    );
    line(&mut out, "collisions", s.collisions.to_string());
    line(
        &mut out,
        "final odometry error",
        format!(
            "{:.3} m, {:.1}°",
            s.final_odometry_error_m, s.final_heading_error_deg
        ),
    );
    line(
        &mut out,
        "avoidance",
        format!(
            "{:.0} % of cycles; mean V {:.1} of 30",
            100.0 * s.avoidance_fraction,
            s.mean_v
        ),
    );
    line(&mut out, "controllers", s.controllers.clone());
    out
}
