//! The figure of a run, in the style of thesis figs. 23–32: a 1 m grid, the
//! known and the unmapped obstacles, the planned path, and the robot drawn
//! as a line as wide as the robot, centred on the robot and square to its
//! heading, at fixed time steps — so closely spaced lines mean the robot
//! was slow (thesis ch. 5 §5: "this can be observed from the proximity of
//! the points taken over constant time intervals").
//!
//! Drawn on the scene figure of the scenario ([`SceneFigure::of_scenario`]),
//! so a run figure has the scale, grid and obstacle styles of `draw` and
//! `plan`: it fits a bounded size and its grid coarsens past 50 lines, so a
//! huge arena gives a figure of ordinary size. The simulated run
//! (`fuzzynav_mission::run_svg`) and the PC's view over the link
//! (`fuzzynav_station::pc`) both go through [`draw`], with plain inputs
//! ([`RunDrawing`]), so this crate needs nothing of the mission.

use fuzzynav_geom::{Pose, Vec2};
use fuzzynav_world::Scenario;

use crate::scene::{styles, Layer, SceneFigure, Style, Swatch};

/// Draw the robot every this many control cycles (1 s at 200 ms).
pub const EVERY: usize = 5;

/// What a run figure shows, from whichever side recorded the run.
pub struct RunDrawing<'a> {
    /// The scenario run.
    pub scenario: &'a Scenario,
    /// The line under the title (outcome, time, planner, sampling).
    pub subtitle: String,
    /// The planned path.
    pub path: &'a [Vec2],
    /// The robot at fixed time steps, and whether it was avoiding.
    pub robot: Vec<(Pose, bool)>,
    /// A thin track (the odometry estimate, or the positions reported
    /// over the link) and its legend label.
    pub track: (Vec<Vec2>, &'a str),
    /// A second thin track and its label (the odometry alone, when the
    /// track is the map-matched estimate); empty for none.
    pub second_track: (Vec<Vec2>, &'a str),
    /// Where the robot ended, marked with a dot.
    pub end: Option<Vec2>,
}

/// The run figure as SVG text.
pub fn draw(d: &RunDrawing) -> String {
    let s = d.scenario;
    let mut f = SceneFigure::of_scenario(s, None).with_subtitle(&d.subtitle);
    f.add_path(d.path, &styles::path());
    f.add_legend("planned path", &styles::path(), Swatch::Line);
    let (points, label) = &d.track;
    if points.len() > 1 {
        f.add_polyline(Layer::Robot, points, &styles::track());
        f.add_legend(label, &styles::track(), Swatch::Line);
    }
    let (points, label) = &d.second_track;
    if points.len() > 1 {
        f.add_polyline(Layer::Robot, points, &styles::second_track());
        f.add_legend(label, &styles::second_track(), Swatch::Line);
    }
    let width = robot_width(s);
    for (avoid, style, label) in [
        (false, styles::trail(), "robot (tracing)"),
        (true, styles::avoiding(), "robot (avoiding)"),
    ] {
        let poses: Vec<Pose> = d
            .robot
            .iter()
            .filter(|(_, a)| *a == avoid)
            .map(|(p, _)| *p)
            .collect();
        if !poses.is_empty() {
            f.add_robot_trail(&poses, width, &style);
            f.add_legend(label, &style, Swatch::Line);
        }
    }
    if let Some(last) = d.end {
        let r = 4.0 / f.scale();
        f.add_circle(Layer::Robot, last, r, &Style::filled("#111", "none", 0.0));
    }
    f.to_svg()
}

/// Width of the robot across its tracks (the footprint's extent along the
/// robot's y axis).
pub fn robot_width(s: &Scenario) -> f64 {
    let ys = s.robot.footprint.vertices().iter().map(|v| v.y);
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
        (lo.min(y), hi.max(y))
    });
    if hi > lo {
        hi - lo
    } else {
        s.robot.track_width
    }
}
