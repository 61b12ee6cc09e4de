//! The figure of a run, in the style of thesis figs. 23–32: a 1 m grid, the
//! known and the unmapped obstacles, the planned path, and the robot drawn
//! as a line as wide as the robot, centred on the robot and square to its
//! heading, at fixed time steps — so closely spaced lines mean the robot
//! was slow (thesis ch. 5 §5: "this can be observed from the proximity of
//! the points taken over constant time intervals").

use std::fmt::Write;

use fuzzynav_geom::{Shape, Vec2};
use fuzzynav_nav::Mode;

use crate::mission::Mission;

/// Pixels per metre.
const SCALE: f64 = 80.0;
/// Margin round the arena, pixels.
const MARGIN: f64 = 40.0;
/// Space for the title, pixels.
const TITLE: f64 = 46.0;
/// Draw the robot every this many control cycles (1 s at 200 ms).
const EVERY: usize = 5;

struct Canvas {
    height_m: f64,
}

impl Canvas {
    fn x(&self, x: f64) -> f64 {
        MARGIN + x * SCALE
    }
    fn y(&self, y: f64) -> f64 {
        TITLE + MARGIN + (self.height_m - y) * SCALE
    }
    fn pt(&self, p: Vec2) -> String {
        format!("{:.1},{:.1}", self.x(p.x), self.y(p.y))
    }
}

fn shape_svg(c: &Canvas, shape: &Shape, style: &str) -> String {
    match shape {
        Shape::Circle(circle) => format!(
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{:.1}\" {style}/>",
            c.x(circle.center.x),
            c.y(circle.center.y),
            circle.radius * SCALE
        ),
        other => {
            let poly = other.to_polygon(1e-3);
            let pts: Vec<String> = poly.vertices().iter().map(|&v| c.pt(v)).collect();
            format!("<polygon points=\"{}\" {style}/>", pts.join(" "))
        }
    }
}

/// The figure as SVG text.
pub fn svg(mission: &Mission) -> String {
    let s = mission.scenario();
    let (w, h) = (s.arena.width, s.arena.height);
    let c = Canvas { height_m: h };
    let width = 2.0 * MARGIN + w * SCALE;
    let height = TITLE + 2.0 * MARGIN + h * SCALE + 30.0;
    let mut out = String::new();
    let _ = write!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" \
         viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"DejaVu Sans\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <defs><pattern id=\"hatch\" width=\"8\" height=\"8\" patternUnits=\"userSpaceOnUse\" \
         patternTransform=\"rotate(45)\"><line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"8\" stroke=\"#c0392b\" \
         stroke-width=\"2\"/></pattern></defs>\n"
    );
    let summary = mission.summary();
    let _ = writeln!(
        out,
        "<text x=\"{MARGIN}\" y=\"24\" font-size=\"17\">{}</text>\n\
         <text x=\"{MARGIN}\" y=\"42\" font-size=\"12\" fill=\"#555\">{} · {:.1} s · {} · 1 m grid · robot drawn every {:.1} s</text>",
        xml(&s.name),
        xml(&summary.outcome.describe()),
        summary.time_s,
        xml(&summary.planner),
        EVERY as f64 * fuzzynav_hal::constants::CONTROL_PERIOD
    );
    // 1 m grid.
    for i in 0..=(w.floor() as i64) {
        let x = c.x(i as f64);
        let _ = writeln!(
            out,
            "<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"#ddd\" stroke-width=\"1\"/>",
            c.y(0.0),
            c.y(h)
        );
    }
    for j in 0..=(h.floor() as i64) {
        let y = c.y(j as f64);
        let _ = writeln!(
            out,
            "<line x1=\"{:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"#ddd\" stroke-width=\"1\"/>",
            c.x(0.0),
            c.x(w)
        );
    }
    let _ = writeln!(
        out,
        "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"#222\" stroke-width=\"2\"/>",
        c.x(0.0),
        c.y(h),
        w * SCALE,
        h * SCALE
    );
    for o in &s.known {
        out += &shape_svg(
            &c,
            &o.shape,
            "fill=\"#9aa5b1\" stroke=\"#3d4852\" stroke-width=\"1.5\"",
        );
        out.push('\n');
    }
    for o in &s.unmapped {
        out += &shape_svg(
            &c,
            &o.shape,
            "fill=\"url(#hatch)\" stroke=\"#c0392b\" stroke-width=\"2\"",
        );
        out.push('\n');
    }
    for m in &s.moving {
        out += &shape_svg(
            &c,
            &m.shape,
            "fill=\"none\" stroke=\"#8e44ad\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\"",
        );
        out.push('\n');
    }
    // Planned path.
    let pts: Vec<String> = mission.path().iter().map(|&p| c.pt(p)).collect();
    let _ = writeln!(
        out,
        "<polyline points=\"{}\" fill=\"none\" stroke=\"#2471a3\" stroke-width=\"2\" stroke-dasharray=\"8 4\"/>",
        pts.join(" ")
    );
    for &p in mission.path() {
        let _ = writeln!(
            out,
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3.5\" fill=\"#2471a3\"/>",
            c.x(p.x),
            c.y(p.y)
        );
    }
    // The robot's own estimate of its track, thin.
    let est: Vec<String> = mission
        .rows()
        .iter()
        .map(|r| c.pt(r.report.pose.position()))
        .collect();
    if est.len() > 1 {
        let _ = writeln!(
            out,
            "<polyline points=\"{}\" fill=\"none\" stroke=\"#27ae60\" stroke-width=\"1\" opacity=\"0.8\"/>",
            est.join(" ")
        );
    }
    // The robot as a line of its width, every EVERY cycles (true pose).
    let half = 0.5 * robot_width(s);
    for (i, r) in mission.rows().iter().enumerate() {
        if i % EVERY != 0 {
            continue;
        }
        let p = r.truth;
        let left = Vec2::new(p.x - half * p.theta.sin(), p.y + half * p.theta.cos());
        let right = Vec2::new(p.x + half * p.theta.sin(), p.y - half * p.theta.cos());
        let colour = match r.report.mode {
            Mode::Avoiding => "#d35400",
            _ => "#111",
        };
        let _ = writeln!(
            out,
            "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{colour}\" stroke-width=\"2\"/>",
            c.x(left.x),
            c.y(left.y),
            c.x(right.x),
            c.y(right.y)
        );
    }
    if let Some(last) = mission.rows().last() {
        let p = last.truth;
        let _ = writeln!(
            out,
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"4\" fill=\"#111\"/>",
            c.x(p.x),
            c.y(p.y)
        );
    }
    // Start and goal.
    let start = s.start();
    let tip = Vec2::new(
        start.x + 0.35 * start.theta.cos(),
        start.y + 0.35 * start.theta.sin(),
    );
    let _ = writeln!(
        out,
        "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#27ae60\" stroke-width=\"3\"/>\n\
         <circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"6\" fill=\"none\" stroke=\"#27ae60\" stroke-width=\"2.5\"/>",
        c.x(start.x),
        c.y(start.y),
        c.x(tip.x),
        c.y(tip.y),
        c.x(start.x),
        c.y(start.y)
    );
    let g = s.goal();
    let _ = writeln!(
        out,
        "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{:.1}\" fill=\"none\" stroke=\"#c0392b\" stroke-width=\"2\"/>\n\
         <circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"#c0392b\"/>",
        c.x(g.x),
        c.y(g.y),
        0.2 * SCALE,
        c.x(g.x),
        c.y(g.y)
    );
    // Legend.
    let ly = height - 16.0;
    let items = [
        ("<rect x=\"0\" y=\"-9\" width=\"14\" height=\"10\" fill=\"#9aa5b1\" stroke=\"#3d4852\"/>", "known obstacle"),
        ("<rect x=\"0\" y=\"-9\" width=\"14\" height=\"10\" fill=\"url(#hatch)\" stroke=\"#c0392b\"/>", "unmapped obstacle"),
        ("<line x1=\"0\" y1=\"-4\" x2=\"18\" y2=\"-4\" stroke=\"#2471a3\" stroke-width=\"2\" stroke-dasharray=\"6 3\"/>", "planned path"),
        ("<line x1=\"8\" y1=\"-10\" x2=\"8\" y2=\"2\" stroke=\"#111\" stroke-width=\"2\"/>", "robot (tracing)"),
        ("<line x1=\"8\" y1=\"-10\" x2=\"8\" y2=\"2\" stroke=\"#d35400\" stroke-width=\"2\"/>", "robot (avoiding)"),
        ("<line x1=\"0\" y1=\"-4\" x2=\"18\" y2=\"-4\" stroke=\"#27ae60\" stroke-width=\"1\"/>", "odometry estimate"),
    ];
    let mut lx = MARGIN;
    for (icon, label) in items {
        let _ = writeln!(
            out,
            "<g transform=\"translate({lx:.0},{ly:.0})\">{icon}<text x=\"22\" y=\"0\" font-size=\"11\">{label}</text></g>"
        );
        lx += 30.0 + 6.2 * label.len() as f64;
    }
    out.push_str("</svg>\n");
    out
}

/// Width of the robot across its tracks (the footprint's extent along the
/// robot's y axis).
fn robot_width(s: &fuzzynav_world::Scenario) -> f64 {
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

fn xml(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
