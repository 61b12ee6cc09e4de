//! Figures of planning results: several scene figures (one per planner,
//! drawn with [`crate::scene::SceneFigure`]) side by side, and the
//! planner benchmark's bar chart. Plain SVG text, saved by `figure::save`.

use crate::save::escape;
use std::fmt::Write;

/// Colours for planners' paths, in `PlannerKind::ALL` order.
pub const COLORS: [&str; 6] = [
    "#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
];

/// The `width`/`height` attribute of an SVG document's root element.
fn root_size(svg: &str) -> (f64, f64) {
    let root = &svg[..svg.find('>').unwrap_or(svg.len())];
    let attr = |name: &str| {
        root.split(&format!(" {name}=\""))
            .nth(1)
            .and_then(|r| r.split('"').next())
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    (attr("width"), attr("height"))
}

/// Lay complete SVG documents out in a grid of `columns`, as nested SVGs.
pub fn side_by_side(panels: &[String], columns: usize) -> String {
    if panels.len() == 1 {
        return panels[0].clone();
    }
    let columns = columns.clamp(1, panels.len().max(1));
    let sizes: Vec<(f64, f64)> = panels.iter().map(|p| root_size(p)).collect();
    let cw = sizes.iter().map(|s| s.0).fold(0.0, f64::max);
    let ch = sizes.iter().map(|s| s.1).fold(0.0, f64::max);
    let rows = panels.len().div_ceil(columns);
    let (width, height) = (cw * columns as f64, ch * rows as f64);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="DejaVu Sans">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    for (k, p) in panels.iter().enumerate() {
        let (x, y) = ((k % columns) as f64 * cw, (k / columns) as f64 * ch);
        let body = p
            .trim_start_matches("<?xml version=\"1.0\" encoding=\"UTF-8\"?>")
            .trim_start();
        let nested = body.replacen("<svg ", &format!(r#"<svg x="{x:.0}" y="{y:.0}" "#), 1);
        s.push_str(&nested);
        s.push('\n');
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
