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
//! ([`svg`]) and the PC's view over the link (`cmd::pc`) both go through
//! [`draw`].

use fuzzynav_geom::{Pose, Vec2};
use fuzzynav_nav::Mode;
use fuzzynav_world::Scenario;

use crate::mission::Mission;
use crate::scene_figure::{styles, Layer, SceneFigure, Style, Swatch};

/// Draw the robot every this many control cycles (1 s at 200 ms).
const EVERY: usize = 5;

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

/// The figure of a simulated run: true poses every second, the odometry
/// estimate as a thin line.
pub fn svg(mission: &Mission) -> String {
    let summary = mission.summary();
    draw(&RunDrawing {
        scenario: mission.scenario(),
        subtitle: format!(
            "{} · {:.1} s · {} · robot drawn every {:.1} s",
            summary.outcome.describe(),
            summary.time_s,
            summary.planner,
            EVERY as f64 * fuzzynav_hal::constants::CONTROL_PERIOD
        ),
        path: mission.path(),
        robot: mission
            .rows()
            .iter()
            .step_by(EVERY)
            .map(|r| (r.truth, r.report.mode == Mode::Avoiding))
            .collect(),
        track: (
            mission
                .rows()
                .iter()
                .map(|r| r.report.pose.position())
                .collect(),
            "odometry estimate",
        ),
        end: mission.rows().last().map(|r| r.truth.position()),
    })
}

/// Width of the robot across its tracks (the footprint's extent along the
/// robot's y axis).
fn robot_width(s: &Scenario) -> f64 {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::{load_pilot, MissionOptions};

    fn run_in(width: f64, height: f64) -> String {
        let text = format!(
            "goal = [3.0, 1.0]\n[arena]\nwidth = {width}\nheight = {height}\n\
             [robot]\nstart = {{ x = 1.0, y = 1.0, heading = 0 }}\n[planner]\nname = \"visibility\"\n"
        );
        let s = Scenario::from_toml_str(&text, "t.toml").unwrap();
        let mut m = Mission::new(
            &s,
            "t",
            load_pilot(None).unwrap(),
            MissionOptions::default(),
        )
        .unwrap();
        m.run_to_end(|_| {}).unwrap();
        assert!(m.summary().reached);
        svg(&m)
    }

    fn root_size(svg: &str) -> (f64, f64) {
        let attr = |n: &str| -> f64 {
            let at = svg.find(&format!(" {n}=\"")).unwrap() + n.len() + 3;
            svg[at..at + svg[at..].find('"').unwrap()].parse().unwrap()
        };
        (attr("width"), attr("height"))
    }

    fn grid_lines(svg: &str) -> usize {
        let g = svg.find(r#"<g id="Grid""#).unwrap();
        svg[g..svg[g..].find("</g>").unwrap() + g]
            .matches("<polyline")
            .count()
    }

    #[test]
    fn a_run_figure_has_the_thesis_look() {
        let svg = run_in(6.0, 4.0);
        // 1 m grid: 7 + 5 lines; the legend says so.
        assert_eq!(grid_lines(&svg), 12);
        assert!(svg.contains(">1 m grid<"), "{svg}");
        for label in [
            "planned path",
            "robot (tracing)",
            "odometry estimate",
            "goal",
        ] {
            assert!(svg.contains(&format!(">{label}<")), "{label}");
        }
        assert!(svg.contains("reached the goal"));
        assert!(svg.contains("robot drawn every 1.0 s"));
        // Robot lines (at least one per second of the run) on the Robot layer.
        let robot = svg.find(r#"<g id="Robot""#).unwrap();
        assert!(svg[robot..].matches("stroke=\"#111\"").count() >= 3);
        let png = crate::figure::render_png(&svg).unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }

    #[test]
    fn a_huge_arena_gives_a_figure_of_ordinary_size() {
        // At the old fixed 80 px/m this was 160,000 px wide with 4,002 lines.
        let svg = run_in(2000.0, 1500.0);
        let (w, h) = root_size(&svg);
        assert!(w <= 4500.0 && h <= 4500.0, "{w} × {h} px");
        assert!(
            grid_lines(&svg) <= 2 * 51,
            "{} grid lines",
            grid_lines(&svg)
        );
        assert!(!svg.contains(">1 m grid<"));
        assert!(svg.len() < 200_000, "{} bytes", svg.len());
    }
}
