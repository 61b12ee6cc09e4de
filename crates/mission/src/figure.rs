//! The figure of a simulated run: the mission's recorded cycles turned into
//! the plain drawing inputs of [`fuzzynav_figure::run`].

use fuzzynav_figure::run::{RunDrawing, EVERY};
use fuzzynav_nav::Mode;

use crate::Mission;

/// The figure of a simulated run: true poses every second, the robot's
/// estimate as a thin line — the odometry, or with map matching the
/// corrected estimate and the odometry alone beside it.
pub fn run_svg(mission: &Mission) -> String {
    let summary = mission.summary();
    let matched = mission
        .rows()
        .iter()
        .any(|r| r.report.localisation.is_some());
    fuzzynav_figure::run::draw(&RunDrawing {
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
            if matched {
                "map-matched estimate"
            } else {
                "odometry estimate"
            },
        ),
        second_track: (
            mission
                .rows()
                .iter()
                .filter_map(|r| r.report.localisation.map(|l| l.odometry.position()))
                .collect(),
            "odometry alone",
        ),
        end: mission.rows().last().map(|r| r.truth.position()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{load_pilot, MissionOptions};
    use fuzzynav_world::Scenario;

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
            // With map matching, so the figure also draws its two trails.
            MissionOptions {
                map_matching: Some(true),
                ..MissionOptions::default()
            },
        )
        .unwrap();
        m.run_to_end(|_| {}).unwrap();
        assert!(m.summary().reached);
        run_svg(&m)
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
            "map-matched estimate",
            "odometry alone",
            "goal",
        ] {
            assert!(svg.contains(&format!(">{label}<")), "{label}");
        }
        assert!(svg.contains("reached the goal"));
        assert!(svg.contains("robot drawn every 1.0 s"));
        // Robot lines (at least one per second of the run) on the Robot layer.
        let robot = svg.find(r#"<g id="Robot""#).unwrap();
        assert!(svg[robot..].matches("stroke=\"#111\"").count() >= 3);
        let png = fuzzynav_figure::save::render_png(&svg).unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }

    #[test]
    fn a_huge_arena_gives_a_figure_of_ordinary_size() {
        // At the old fixed 80 px/m a 2000 m arena was 160,000 px wide with
        // 4,002 lines; the largest arena that validates now is 1000 m.
        let side = fuzzynav_world::limits::MAX_ARENA_SIDE;
        let svg = run_in(side, 0.75 * side);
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
