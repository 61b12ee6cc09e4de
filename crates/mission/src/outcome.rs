//! How a mission ended, judged from the ground truth: reached, off-goal,
//! collided (with what, and which part of the robot touched), stuck or
//! timed out.

use fuzzynav_geom::{Pose, Rect, Vec2};
use fuzzynav_world::Scenario;
use serde::Serialize;

/// How a mission ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Outcome {
    /// Still running.
    Running,
    /// The navigator reached the goal.
    Reached,
    /// The robot touched an obstacle or a wall.
    Collided {
        /// When, seconds.
        time_s: f64,
        /// Where (true position), metres.
        at: [f64; 2],
        /// What it hit.
        obstacle: String,
        /// The point of the obstacle that touched the robot, metres.
        touched: [f64; 2],
        /// Which part of the robot touched it ("front-right corner",
        /// "left flank", …): where the pilot was blind.
        part: String,
    },
    /// The navigator arrived by its own (dead-reckoned) estimate, but the
    /// true robot is more than [`GOAL_TOLERANCE`] from the goal: odometry
    /// drift, which a user of the robot would not call arriving.
    OffGoal {
        /// True distance from the goal, metres.
        goal_error_m: f64,
        /// Distance between the estimated and the true position, metres.
        odometry_error_m: f64,
    },
    /// The robot made no progress for too long.
    Stuck {
        /// When the run was given up, seconds.
        time_s: f64,
        /// How long without progress, seconds.
        for_s: f64,
    },
    /// The time limit ran out.
    Timeout {
        /// The limit, seconds.
        limit_s: f64,
    },
}

impl Outcome {
    /// Short name: running, reached, off-goal, collided, stuck, timeout.
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::Running => "running",
            Outcome::Reached => "reached",
            Outcome::OffGoal { .. } => "off-goal",
            Outcome::Collided { .. } => "collided",
            Outcome::Stuck { .. } => "stuck",
            Outcome::Timeout { .. } => "timeout",
        }
    }

    /// One sentence saying what happened.
    pub fn describe(&self) -> String {
        match self {
            Outcome::Running => "still running".to_string(),
            Outcome::Reached => "reached the goal".to_string(),
            Outcome::OffGoal {
                goal_error_m,
                odometry_error_m,
            } => format!(
                "arrived by its own estimate, but {goal_error_m:.2} m from the goal \
                 (dead-reckoning error {odometry_error_m:.2} m)"
            ),
            Outcome::Collided {
                time_s,
                at,
                obstacle,
                part,
                ..
            } => format!(
                "collided with {obstacle} at t = {time_s:.1} s near ({:.2}, {:.2}) m ({part})",
                at[0], at[1]
            ),
            Outcome::Stuck { time_s, for_s } => format!(
                "stuck: no progress along the path for {for_s:.0} s (given up at t = {time_s:.1} s)"
            ),
            Outcome::Timeout { limit_s } => {
                format!("timed out: the goal was not reached within {limit_s:.0} s")
            }
        }
    }
}

/// Name the part of the robot's outline nearest `point` (world frame) when
/// the robot, whose footprint's bounding box is `bb` (robot frame), stands
/// at `pose`: front, rear, a flank, or a corner — the box cut in three
/// along each axis.
pub(crate) fn robot_part(bb: Rect, pose: Pose, point: Vec2) -> String {
    let local = pose.inverse_transform_point(point);
    let third = |v: f64, lo: f64, hi: f64| {
        let u = (v - lo) / (hi - lo);
        if u < 1.0 / 3.0 {
            0
        } else if u > 2.0 / 3.0 {
            2
        } else {
            1
        }
    };
    let along = third(local.x, bb.min.x, bb.max.x);
    let across = third(local.y, bb.min.y, bb.max.y);
    match (along, across) {
        (2, 1) => "front".into(),
        (0, 1) => "rear".into(),
        (1, 2) => "left flank".into(),
        (1, 0) => "right flank".into(),
        (2, 2) => "front-left corner".into(),
        (2, 0) => "front-right corner".into(),
        (0, 2) => "rear-left corner".into(),
        (0, 0) => "rear-right corner".into(),
        _ => "underside".into(),
    }
}

/// How near the goal the true robot must end for a run to count as
/// reached, metres: the navigator's arrival radius (0.2 m, appendix C's
/// `2.0` decimetres) plus 0.1 m of dead-reckoning error. The navigator can
/// only judge arrival from its estimate; the mission judges it from the
/// truth.
pub const GOAL_TOLERANCE: f64 = 0.3;

/// The kind of obstacle a collision names, from the name
/// [`Outcome::Collided`]'s `obstacle` holds: "known", "unmapped",
/// "moving" or "wall" ("other" for a name of no kind, which the simulator
/// never gives).
pub fn obstacle_kind(obstacle: &str) -> &'static str {
    for kind in ["known", "unmapped", "moving"] {
        if obstacle
            .strip_prefix(kind)
            .is_some_and(|rest| rest.starts_with(" obstacle"))
        {
            return kind;
        }
    }
    if obstacle.starts_with("the arena wall") {
        "wall"
    } else {
        "other"
    }
}

/// "unmapped obstacle `box`", "the wall", … for an obstacle the simulator names.
pub(crate) fn obstacle_name(scenario: &Scenario, id: &fuzzynav_sim::ObstacleId) -> String {
    use fuzzynav_sim::ObstacleKind;
    let named = |kind: &str, list: Option<&str>| match list {
        Some(n) => format!("{kind} obstacle `{n}`"),
        None => format!("{kind} obstacle #{}", id.index),
    };
    match id.kind {
        ObstacleKind::Known => named("known", scenario.known.get(id.index).map(|o| o.id.as_str())),
        ObstacleKind::Unmapped => named(
            "unmapped",
            scenario.unmapped.get(id.index).map(|o| o.id.as_str()),
        ),
        ObstacleKind::Moving => named(
            "moving",
            scenario.moving.get(id.index).map(|o| o.id.as_str()),
        ),
        ObstacleKind::Wall => format!("the arena wall ({id})"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_collision_names_the_part_of_the_robot_that_touched() {
        let bb = Rect::new(Vec2::new(-0.15, -0.13), Vec2::new(0.15, 0.13)).unwrap();
        // Facing north (+y): the robot's left is west (−x).
        let pose = Pose::new(2.0, 1.0, std::f64::consts::FRAC_PI_2);
        let at = |x: f64, y: f64| robot_part(bb, pose, Vec2::new(2.0 + x, 1.0 + y));
        assert_eq!(at(0.0, 0.15), "front");
        assert_eq!(at(0.0, -0.15), "rear");
        assert_eq!(at(-0.13, 0.0), "left flank");
        assert_eq!(at(0.13, 0.0), "right flank");
        assert_eq!(at(-0.13, 0.15), "front-left corner");
        assert_eq!(at(0.13, 0.15), "front-right corner");
        assert_eq!(at(-0.12, -0.14), "rear-left corner");
        assert_eq!(at(0.12, -0.14), "rear-right corner");
    }

    #[test]
    fn every_obstacle_name_has_its_kind() {
        use fuzzynav_sim::{ObstacleId, ObstacleKind};
        let (scenario, _) = crate::load_scenario(None, None).unwrap();
        for (kind, name) in [
            (ObstacleKind::Known, "known"),
            (ObstacleKind::Unmapped, "unmapped"),
            (ObstacleKind::Wall, "wall"),
            (ObstacleKind::Moving, "moving"),
        ] {
            for index in [0, 99] {
                let n = obstacle_name(&scenario, &ObstacleId { kind, index });
                assert_eq!(obstacle_kind(&n), name, "{n}");
            }
        }
        assert_eq!(obstacle_kind("a cat"), "other");
    }
}
