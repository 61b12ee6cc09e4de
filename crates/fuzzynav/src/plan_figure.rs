//! Figures of planned paths: the configuration space (grown obstacles over
//! the real ones), start, goal and one path per panel, panels side by side.
//! Plain SVG text, saved by `figure::save`.

use fuzzynav_geom::{Polygon, Rect, Vec2};
use std::fmt::Write;

/// One panel: a title, a path (or a failure message), and a colour.
pub struct Panel {
    /// Heading, e.g. the planner's name.
    pub title: String,
    /// Second line: length and time, or the error.
    pub note: String,
    /// Way-points, empty when planning failed.
    pub path: Vec<Vec2>,
    /// Stroke colour.
    pub color: &'static str,
}

/// Colours for panels, in `PlannerKind::ALL` order.
pub const COLORS: [&str; 6] = [
    "#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
];

/// What every panel shows under its path.
pub struct Backdrop<'a> {
    /// Arena bounds.
    pub arena: Rect,
    /// Real (workspace) obstacles.
    pub obstacles: &'a [Polygon],
    /// Grown configuration-space obstacles.
    pub grown: &'a [Polygon],
    /// Start point.
    pub start: Vec2,
    /// Goal point.
    pub goal: Vec2,
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Draw `panels` in a grid of `columns`, each `panel_px` wide.
pub fn draw(backdrop: &Backdrop, panels: &[Panel], columns: usize, panel_px: f64) -> String {
    let columns = columns.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(columns).max(1);
    let a = backdrop.arena;
    let scale = panel_px / a.width().max(a.height());
    let (pw, ph) = (a.width() * scale, a.height() * scale);
    let head = 46.0;
    let gap = 16.0;
    let width = columns as f64 * (pw + gap) + gap;
    let height = rows as f64 * (ph + head + gap) + gap;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.1} {height:.1}" font-family="DejaVu Sans">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    for (k, panel) in panels.iter().enumerate() {
        let ox = gap + (k % columns) as f64 * (pw + gap);
        let oy = gap + (k / columns) as f64 * (ph + head + gap) + head;
        let tx = |p: Vec2| (ox + (p.x - a.min.x) * scale, oy + (a.max.y - p.y) * scale);
        let poly_path = |poly: &Polygon| {
            let mut d = String::new();
            for (i, &p) in poly.vertices().iter().enumerate() {
                let (x, y) = tx(p);
                let _ = write!(d, "{}{x:.2},{y:.2} ", if i == 0 { "M" } else { "L" });
            }
            d.push('Z');
            d
        };
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="15" font-weight="bold">{}</text>"#,
            ox,
            oy - 26.0,
            escape(&panel.title)
        );
        // The note in up to two lines that fit the panel.
        let per_line = (pw / 6.3) as usize;
        let chars: Vec<char> = panel.note.chars().collect();
        let lines: Vec<String> = chars
            .chunks(per_line.max(10))
            .take(2)
            .map(|c| c.iter().collect())
            .collect();
        for (li, line) in lines.iter().enumerate() {
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" font-size="10" fill="{}">{}</text>"#,
                ox,
                oy - 16.0 + 12.0 * li as f64 - if lines.len() > 1 { 0.0 } else { -10.0 },
                if panel.path.is_empty() {
                    "#b00"
                } else {
                    "#333"
                },
                escape(line)
            );
        }
        let _ = writeln!(
            s,
            r##"<rect x="{ox:.1}" y="{oy:.1}" width="{pw:.1}" height="{ph:.1}" fill="#fafafa" stroke="#444"/>"##
        );
        for g in backdrop.grown {
            let _ = writeln!(
                s,
                r##"<path d="{}" fill="#f3d9a4" stroke="#d9a441" stroke-width="0.8"/>"##,
                poly_path(g)
            );
        }
        for o in backdrop.obstacles {
            let _ = writeln!(s, r##"<path d="{}" fill="#555"/>"##, poly_path(o));
        }
        if panel.path.len() >= 2 {
            let pts: Vec<String> = panel
                .path
                .iter()
                .map(|&p| {
                    let (x, y) = tx(p);
                    format!("{x:.2},{y:.2}")
                })
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="2.2" stroke-linejoin="round"/>"#,
                pts.join(" "),
                panel.color
            );
            for &p in &panel.path[1..panel.path.len() - 1] {
                let (x, y) = tx(p);
                let _ = writeln!(
                    s,
                    r#"<circle cx="{x:.2}" cy="{y:.2}" r="2.5" fill="{}"/>"#,
                    panel.color
                );
            }
        }
        let (sx, sy) = tx(backdrop.start);
        let (gx, gy) = tx(backdrop.goal);
        let _ = writeln!(
            s,
            r##"<circle cx="{sx:.2}" cy="{sy:.2}" r="5" fill="#2a2" stroke="black"/><text x="{:.1}" y="{:.1}" font-size="11">S</text>"##,
            sx + 7.0,
            sy + 4.0
        );
        let _ = writeln!(
            s,
            r##"<rect x="{:.2}" y="{:.2}" width="10" height="10" fill="#c22" stroke="black"/><text x="{:.1}" y="{:.1}" font-size="11">G</text>"##,
            gx - 5.0,
            gy - 5.0,
            gx + 7.0,
            gy + 4.0
        );
    }
    s.push_str("</svg>\n");
    s
}

/// A grouped bar chart: one group per category, one bar per series, values
/// in `0..=max`. Used for the planner benchmark's success rates.
pub fn bar_chart(
    title: &str,
    categories: &[String],
    series: &[(String, &'static str, Vec<f64>)],
    max: f64,
    unit: &str,
) -> String {
    let (w, h) = (900.0, 380.0);
    let (left, right, top, bottom) = (60.0, 160.0, 40.0, 50.0);
    let pw = w - left - right;
    let ph = h - top - bottom;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{left}" y="24" font-size="15" font-weight="bold">{}</text>"#,
        escape(title)
    );
    for k in 0..=4 {
        let v = max * k as f64 / 4.0;
        let y = top + ph - ph * k as f64 / 4.0;
        let _ = writeln!(
            s,
            r##"<line x1="{left}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{v:.0}{unit}</text>"##,
            left + pw,
            left - 6.0,
            y + 4.0
        );
    }
    let groups = categories.len().max(1) as f64;
    let gw = pw / groups;
    let bw = gw * 0.8 / series.len().max(1) as f64;
    for (ci, cat) in categories.iter().enumerate() {
        let gx = left + ci as f64 * gw + gw * 0.1;
        for (si, (_, color, values)) in series.iter().enumerate() {
            let v = values.get(ci).copied().unwrap_or(0.0).clamp(0.0, max);
            let bh = ph * v / max;
            let _ = writeln!(
                s,
                r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{bh:.1}" fill="{color}"/>"#,
                gx + si as f64 * bw,
                top + ph - bh,
                bw * 0.92
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"#,
            left + ci as f64 * gw + gw / 2.0,
            top + ph + 18.0,
            escape(cat)
        );
    }
    for (si, (name, color, _)) in series.iter().enumerate() {
        let y = top + 10.0 + si as f64 * 20.0;
        let x = left + pw + 20.0;
        let _ = writeln!(
            s,
            r#"<rect x="{x:.1}" y="{:.1}" width="12" height="12" fill="{color}"/><text x="{:.1}" y="{:.1}" font-size="12">{}</text>"#,
            y - 10.0,
            x + 18.0,
            y,
            escape(name)
        );
    }
    s.push_str("</svg>\n");
    s
}
