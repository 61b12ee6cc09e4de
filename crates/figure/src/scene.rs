//! A reusable drawing of a scene: arena, 1 m grid, obstacles, grown
//! obstacles, start and goal — and layers that other commands draw on
//! (planned paths, the robot's trail as in thesis figs. 23–32).
//!
//! World coordinates (metres, y north) are mapped to screen pixels with y
//! flipped, in one place ([`SceneFigure::to_screen`]), when the SVG is
//! written — so a scale or title set after drawing still holds for every
//! element. Elements go into [`Layer`]s drawn in a fixed order, so an overlay added late still lands
//! above the obstacles and below the legend. Output is SVG text, saved
//! with `crate::save::save` as `.svg` or `.png`.

use crate::save::escape;
use fuzzynav_geom::{Polygon, Pose, Rect, Shape, Vec2};
use fuzzynav_plan::cspace::ConfigSpace;
use fuzzynav_world::{Motion, Scenario};
use std::fmt::Write as _;
use std::rc::Rc;

/// Drawing order, bottom to top.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Layer {
    /// The 1 m grid and axis labels.
    Grid,
    /// Grown (configuration-space) obstacles.
    Grown,
    /// Obstacles on the map.
    Known,
    /// Obstacles not on the map.
    Unmapped,
    /// Moving obstacles and their routes.
    Moving,
    /// Planned paths.
    Paths,
    /// The robot's trail and poses.
    Robot,
    /// Start, goal, way-points, labels.
    Markers,
}

const LAYERS: [Layer; 8] = [
    Layer::Grid,
    Layer::Grown,
    Layer::Known,
    Layer::Unmapped,
    Layer::Moving,
    Layer::Paths,
    Layer::Robot,
    Layer::Markers,
];

/// How a shape or line is painted.
#[derive(Debug, Clone, PartialEq)]
pub struct Style {
    /// Outline colour (SVG colour), or `none`.
    pub stroke: String,
    /// Outline width in pixels.
    pub width: f64,
    /// Fill (SVG colour or `url(#…)`), or `none`.
    pub fill: String,
    /// Dash pattern in pixels (`"6 4"`), if dashed.
    pub dash: Option<String>,
    /// Overall opacity, 0 … 1.
    pub opacity: f64,
}

impl Style {
    /// A solid line of `width` px.
    pub fn line(stroke: &str, width: f64) -> Style {
        Style {
            stroke: stroke.into(),
            width,
            fill: "none".into(),
            dash: None,
            opacity: 1.0,
        }
    }

    /// A filled shape with an outline.
    pub fn filled(fill: &str, stroke: &str, width: f64) -> Style {
        Style {
            fill: fill.into(),
            ..Style::line(stroke, width)
        }
    }

    /// The same style dashed.
    pub fn dashed(mut self, pattern: &str) -> Style {
        self.dash = Some(pattern.into());
        self
    }

    /// The same style at `opacity`.
    pub fn with_opacity(mut self, opacity: f64) -> Style {
        self.opacity = opacity;
        self
    }

    fn attrs(&self) -> String {
        let mut s = format!(
            r#"stroke="{}" stroke-width="{:.2}" fill="{}" stroke-linejoin="round" stroke-linecap="round""#,
            self.stroke, self.width, self.fill
        );
        if let Some(d) = &self.dash {
            let _ = write!(s, r#" stroke-dasharray="{d}""#);
        }
        if self.opacity < 1.0 {
            let _ = write!(s, r#" opacity="{:.3}""#, self.opacity);
        }
        s
    }
}

/// The styles of a scenario drawing, shared so overlays match.
pub mod styles {
    use super::Style;

    /// Obstacles on the map: filled grey.
    pub fn known() -> Style {
        Style::filled("#b8b8b8", "#505050", 1.2)
    }
    /// Obstacles not on the map: red outline, hatched.
    pub fn unmapped() -> Style {
        Style::filled("url(#hatch)", "#c0392b", 1.8)
    }
    /// Moving obstacles at t = 0: orange outline, light fill.
    pub fn moving() -> Style {
        Style::filled("#f5cba7", "#d35400", 1.5)
    }
    /// A moving obstacle's route.
    pub fn route() -> Style {
        Style::line("#d35400", 1.2).dashed("2 4")
    }
    /// Grown obstacles: dashed blue outline.
    pub fn grown() -> Style {
        Style::line("#1f5fbf", 1.2).dashed("6 4")
    }
    /// A planned path: dashed blue.
    pub fn path() -> Style {
        Style::line("#2471a3", 2.0).dashed("8 4")
    }
    /// The robot's footprint and heading.
    pub fn robot() -> Style {
        Style::filled("#abebc6", "#1e8449", 1.5)
    }
    /// The robot's trail (thesis figs. 23–32: the robot drawn as a line of
    /// its width at fixed time steps), black while tracing the path.
    pub fn trail() -> Style {
        Style::line("#111", 2.0)
    }
    /// The trail while avoiding an obstacle: orange.
    pub fn avoiding() -> Style {
        Style::line("#d35400", 2.0)
    }
    /// A track of positions (odometry estimate, reported positions): thin.
    pub fn track() -> Style {
        Style::line("#27ae60", 1.0).with_opacity(0.8)
    }
    /// A second track (the odometry alone, beside the map-matched
    /// estimate): thin, purple.
    pub fn second_track() -> Style {
        Style::line("#8e44ad", 1.0).with_opacity(0.8)
    }
}

/// What a legend entry shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Swatch {
    /// A short line.
    Line,
    /// A filled box.
    Area,
    /// A marker symbol (the goal cross).
    Cross,
}

/// Most known obstacles whose ids a scene figure writes beside them.
pub const MAX_LABELLED: usize = 36;

/// Most grid lines [`SceneFigure::add_grid`] draws across the larger side.
pub const MAX_GRID_LINES: usize = 1000;

/// Largest side, in pixels, of a figure at its default scale.
const MAX_DEFAULT_PX: f64 = 4000.0;

/// The grid step for a scene: 1 m, or the next 2–5–10 step that draws
/// at most about 50 lines across the larger side of a big arena.
pub fn grid_step(world: Rect) -> f64 {
    let side = world.width().max(world.height());
    let mut k = 0;
    loop {
        let step = [1.0, 2.0, 5.0][k % 3] * 10f64.powi((k / 3) as i32);
        // A NaN side (never from a valid scenario) also ends the search.
        if side.is_nan() || side / step <= 50.0 {
            return step;
        }
        k += 1;
    }
}

/// Where the world lands on the page: fixed only when the SVG is written,
/// so a scale or title set after drawing still moves every element.
#[derive(Debug, Clone, Copy)]
struct Frame {
    world: Rect,
    scale: f64,
    pad: f64,
    top: f64,
}

impl Frame {
    fn screen(&self, p: Vec2) -> (f64, f64) {
        (
            self.pad + (p.x - self.world.min.x) * self.scale,
            self.top + (self.world.max.y - p.y) * self.scale,
        )
    }

    fn points_attr(&self, pts: &[Vec2]) -> String {
        let mut s = String::new();
        for p in pts {
            let (x, y) = self.screen(*p);
            let _ = write!(s, "{x:.2},{y:.2} ");
        }
        s.trim_end().to_string()
    }
}

/// An element, written to SVG in the final frame.
type Element = Rc<dyn Fn(&Frame) -> String>;

/// A scene drawing under construction.
#[derive(Clone)]
pub struct SceneFigure {
    world: Rect,
    scale: f64,
    pad: f64,
    legend_width: f64,
    title: Option<String>,
    subtitle: Option<String>,
    layers: Vec<(Layer, Element)>,
    legend: Vec<(String, Style, Swatch)>,
}

impl std::fmt::Debug for SceneFigure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SceneFigure")
            .field("world", &self.world)
            .field("scale", &self.scale)
            .field("title", &self.title)
            .field("elements", &self.layers.len())
            .finish_non_exhaustive()
    }
}

impl SceneFigure {
    /// A figure of the world rectangle `world` (usually the arena) at a
    /// scale chosen so the larger side is about 800 px.
    pub fn new(world: Rect) -> SceneFigure {
        let side = world.width().max(world.height()).max(1e-3);
        SceneFigure {
            world,
            // At least 10 px/m so small things stay visible, but never a
            // figure much larger than the screen (a 1 km arena is 4000 px).
            scale: (800.0 / side).clamp(10.0, 400.0).min(MAX_DEFAULT_PX / side),
            pad: 40.0,
            legend_width: 190.0,
            title: None,
            subtitle: None,
            layers: Vec::new(),
            legend: Vec::new(),
        }
    }

    /// Pixels per metre.
    pub fn with_scale(mut self, px_per_metre: f64) -> SceneFigure {
        if px_per_metre.is_finite() && px_per_metre > 0.0 {
            self.scale = px_per_metre;
        }
        self
    }

    /// A title above the drawing.
    pub fn with_title(mut self, title: &str) -> SceneFigure {
        self.title = Some(title.to_string());
        self
    }

    /// A line of smaller text under the title (what a run did, say).
    pub fn with_subtitle(mut self, subtitle: &str) -> SceneFigure {
        self.subtitle = Some(subtitle.to_string());
        self
    }

    /// Pixels per metre.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    fn top(&self) -> f64 {
        self.pad
            + if self.title.is_some() { 24.0 } else { 0.0 }
            + if self.subtitle.is_some() { 18.0 } else { 0.0 }
    }

    fn frame(&self) -> Frame {
        Frame {
            world: self.world,
            scale: self.scale,
            pad: self.pad,
            top: self.top(),
        }
    }

    /// World point → screen pixel (y flipped: north is up), in the frame
    /// as it stands now.
    pub fn to_screen(&self, p: Vec2) -> (f64, f64) {
        self.frame().screen(p)
    }

    fn push(&mut self, layer: Layer, element: impl Fn(&Frame) -> String + 'static) {
        self.layers.push((layer, Rc::new(element)));
    }

    /// A closed polygon.
    pub fn add_polygon(&mut self, layer: Layer, polygon: &Polygon, style: &Style) {
        let (pts, attrs) = (polygon.vertices().to_vec(), style.attrs());
        self.push(layer, move |f| {
            format!(r#"<polygon points="{}" {attrs}/>"#, f.points_attr(&pts))
        });
    }

    /// A circle (radius in metres).
    pub fn add_circle(&mut self, layer: Layer, center: Vec2, radius: f64, style: &Style) {
        let attrs = style.attrs();
        self.push(layer, move |f| {
            let (x, y) = f.screen(center);
            format!(
                r#"<circle cx="{x:.2}" cy="{y:.2}" r="{:.2}" {attrs}/>"#,
                radius * f.scale
            )
        });
    }

    /// An axis-aligned rectangle.
    pub fn add_rect(&mut self, layer: Layer, r: &Rect, style: &Style) {
        let (r, attrs) = (*r, style.attrs());
        self.push(layer, move |f| {
            let (x, y) = f.screen(Vec2::new(r.min.x, r.max.y));
            format!(
                r#"<rect x="{x:.2}" y="{y:.2}" width="{:.2}" height="{:.2}" {attrs}/>"#,
                r.width() * f.scale,
                r.height() * f.scale
            )
        });
    }

    /// Any obstacle shape.
    pub fn add_shape(&mut self, layer: Layer, shape: &Shape, style: &Style) {
        match shape {
            Shape::Polygon(p) => self.add_polygon(layer, p, style),
            Shape::Circle(c) => self.add_circle(layer, c.center, c.radius, style),
            Shape::Rect(r) => self.add_rect(layer, r, style),
        }
    }

    /// An open polyline.
    pub fn add_polyline(&mut self, layer: Layer, points: &[Vec2], style: &Style) {
        if points.len() < 2 {
            return;
        }
        let pts = points.to_vec();
        let attrs = Style {
            fill: "none".into(),
            ..style.clone()
        }
        .attrs();
        self.push(layer, move |f| {
            format!(r#"<polyline points="{}" {attrs}/>"#, f.points_attr(&pts))
        });
    }

    /// A planned path: the polyline with a dot at every way-point.
    pub fn add_path(&mut self, points: &[Vec2], style: &Style) {
        self.add_polyline(Layer::Paths, points, style);
        let attrs = Style::filled(&style.stroke, "none", 0.0).attrs();
        let r = (style.width * 1.4).max(2.5);
        for &p in points {
            let attrs = attrs.clone();
            self.push(Layer::Paths, move |f| {
                let (x, y) = f.screen(p);
                format!(r#"<circle cx="{x:.2}" cy="{y:.2}" r="{r:.2}" {attrs}/>"#)
            });
        }
    }

    /// The robot at `pose` drawn as a line of its `width` across its
    /// heading (one step of the thesis-style trail).
    pub fn add_robot_line(&mut self, pose: &Pose, width: f64, style: &Style) {
        let half = pose.heading().perp() * (width / 2.0);
        let c = pose.position();
        self.add_polyline(Layer::Robot, &[c - half, c + half], style);
    }

    /// A thesis-style trail: [`add_robot_line`](Self::add_robot_line) at
    /// each pose (sampled at fixed time steps by the caller).
    pub fn add_robot_trail(&mut self, poses: &[Pose], width: f64, style: &Style) {
        for p in poses {
            self.add_robot_line(p, width, style);
        }
    }

    /// The robot's footprint at `pose` with a heading arrow.
    pub fn add_robot(&mut self, pose: &Pose, footprint: &Polygon, style: &Style) {
        let placed = footprint
            .rotated_about(Vec2::ZERO, pose.theta)
            .translated(pose.position());
        self.add_polygon(Layer::Robot, &placed, style);
        let reach = footprint
            .vertices()
            .iter()
            .map(|v| v.length())
            .fold(0.0, f64::max);
        let tip = pose.position() + pose.heading() * (reach * 1.8).max(0.25);
        let arrow = Style::line(&style.stroke, style.width.max(1.5));
        self.add_polyline(Layer::Robot, &[pose.position(), tip], &arrow);
        let back = pose.heading() * -(reach * 0.5).max(0.08);
        let side = pose.heading().perp() * (reach * 0.3).max(0.05);
        let head = Style::filled(&style.stroke, &style.stroke, 1.0);
        let tri = [tip, tip + back + side, tip + back - side];
        let attrs = head.attrs();
        self.push(Layer::Robot, move |f| {
            format!(r#"<polygon points="{}" {attrs}/>"#, f.points_attr(&tri))
        });
    }

    /// A cross marker with an optional label.
    pub fn add_cross(&mut self, p: Vec2, size_px: f64, label: Option<&str>, style: &Style) {
        let h = size_px / 2.0;
        let attrs = style.attrs();
        self.push(Layer::Markers, move |f| {
            let (x, y) = f.screen(p);
            format!(
                r#"<path d="M{:.2},{:.2} L{:.2},{:.2} M{:.2},{:.2} L{:.2},{:.2}" {attrs}/>"#,
                x - h,
                y - h,
                x + h,
                y + h,
                x - h,
                y + h,
                x + h,
                y - h
            )
        });
        if let Some(l) = label {
            self.add_text(p, l, 12.0, (h + 3.0, -h - 3.0), &style.stroke);
        }
    }

    /// Text at a world point, offset by `(dx, dy)` pixels.
    pub fn add_text(
        &mut self,
        p: Vec2,
        text: &str,
        size_px: f64,
        offset: (f64, f64),
        colour: &str,
    ) {
        let (text, colour) = (escape(text), colour.to_string());
        self.push(Layer::Markers, move |f| {
            let (x, y) = f.screen(p);
            format!(
                r#"<text x="{:.2}" y="{:.2}" font-size="{size_px:.1}" fill="{colour}" font-family="DejaVu Sans">{text}</text>"#,
                x + offset.0,
                y + offset.1
            )
        });
    }

    /// Grid lines every `step` metres with labels on the axes.
    ///
    /// A step that would draw more than [`MAX_GRID_LINES`] lines across the
    /// world is coarsened tenfold until it does not (a huge arena must not
    /// make a huge figure).
    pub fn add_grid(&mut self, step: f64) {
        if !(step.is_finite() && step > 0.0) {
            return;
        }
        let w = self.world;
        let mut step = step;
        while w.width().max(w.height()) / step > MAX_GRID_LINES as f64 {
            step *= 10.0;
        }
        let style = Style::line("#e3e3e3", 0.8);
        let label_every = (((w.width().max(w.height()) / step) / 20.0).ceil() as usize).max(1);
        let mut k = (w.min.x / step).ceil() as i64;
        while k as f64 * step <= w.max.x + 1e-9 {
            let x = k as f64 * step;
            self.add_polyline(
                Layer::Grid,
                &[Vec2::new(x, w.min.y), Vec2::new(x, w.max.y)],
                &style,
            );
            if k.unsigned_abs() as usize % label_every == 0 {
                let label = trim_num(x);
                let at = Vec2::new(x, w.min.y);
                // On the Markers layer: outside the clipped world.
                self.push(Layer::Markers, move |f| {
                    let (sx, sy) = f.screen(at);
                    format!(
                        r##"<text x="{sx:.2}" y="{:.2}" font-size="11" fill="#666" text-anchor="middle" font-family="DejaVu Sans">{label}</text>"##,
                        sy + 15.0
                    )
                });
            }
            k += 1;
        }
        let mut k = (w.min.y / step).ceil() as i64;
        while k as f64 * step <= w.max.y + 1e-9 {
            let y = k as f64 * step;
            self.add_polyline(
                Layer::Grid,
                &[Vec2::new(w.min.x, y), Vec2::new(w.max.x, y)],
                &style,
            );
            if k.unsigned_abs() as usize % label_every == 0 {
                let label = trim_num(y);
                let at = Vec2::new(w.min.x, y);
                self.push(Layer::Markers, move |f| {
                    let (sx, sy) = f.screen(at);
                    format!(
                        r##"<text x="{:.2}" y="{:.2}" font-size="11" fill="#666" text-anchor="end" font-family="DejaVu Sans">{label}</text>"##,
                        sx - 5.0,
                        sy + 4.0
                    )
                });
            }
            k += 1;
        }
    }

    /// An entry in the legend.
    pub fn add_legend(&mut self, label: &str, style: &Style, swatch: Swatch) {
        if !self.legend.iter().any(|(l, _, _)| l == label) {
            self.legend.push((label.to_string(), style.clone(), swatch));
        }
    }

    /// The finished SVG document.
    pub fn to_svg(&self) -> String {
        let (w_px, h_px) = (
            self.world.width() * self.scale,
            self.world.height() * self.scale,
        );
        let width = self.pad * 2.0 + w_px + self.legend_width;
        let height = self.top() + h_px + self.pad;
        let mut s = String::new();
        let _ = write!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="DejaVu Sans">"#
        );
        s.push_str(concat!(
            r##"<defs><pattern id="hatch" width="8" height="8" patternUnits="userSpaceOnUse" patternTransform="rotate(45)">"##,
            r##"<rect width="8" height="8" fill="#fbe3e0"/><line x1="0" y1="0" x2="0" y2="8" stroke="#c0392b" stroke-width="2"/></pattern></defs>"##
        ));
        let _ = write!(
            s,
            r#"<rect width="{width:.0}" height="{height:.0}" fill="white"/>"#
        );
        if let Some(t) = &self.title {
            let _ = write!(
                s,
                r#"<text x="{:.1}" y="{:.1}" font-size="16" font-weight="bold">{}</text>"#,
                self.pad,
                self.pad - 4.0,
                escape(t)
            );
        }
        if let Some(t) = &self.subtitle {
            let y = self.pad + if self.title.is_some() { 14.0 } else { -4.0 };
            let _ = write!(
                s,
                r##"<text x="{:.1}" y="{y:.1}" font-size="12" fill="#555">{}</text>"##,
                self.pad,
                escape(t)
            );
        }
        // Clip everything drawn in world coordinates to the world rectangle.
        let (x0, y0) = self.to_screen(Vec2::new(self.world.min.x, self.world.max.y));
        let _ = write!(
            s,
            r#"<clipPath id="world"><rect x="{x0:.2}" y="{y0:.2}" width="{w_px:.2}" height="{h_px:.2}"/></clipPath>"#
        );
        let frame = self.frame();
        for layer in LAYERS {
            let clip = if layer == Layer::Markers {
                ""
            } else {
                r#" clip-path="url(#world)""#
            };
            let _ = write!(s, r#"<g id="{layer:?}"{clip}>"#);
            for (_, e) in self.layers.iter().filter(|(l, _)| *l == layer) {
                s.push_str(&e(&frame));
            }
            s.push_str("</g>");
        }
        // The arena's border.
        let _ = write!(
            s,
            r##"<rect x="{x0:.2}" y="{y0:.2}" width="{w_px:.2}" height="{h_px:.2}" fill="none" stroke="#222" stroke-width="2"/>"##
        );
        self.legend_svg(&mut s, self.pad * 1.5 + w_px, self.top());
        s.push_str("</svg>");
        s
    }

    fn legend_svg(&self, s: &mut String, x: f64, y: f64) {
        if self.legend.is_empty() {
            return;
        }
        let row = 22.0;
        let _ = write!(
            s,
            r##"<g id="legend"><rect x="{x:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="white" stroke="#999" stroke-width="0.8"/>"##,
            self.legend_width - 10.0,
            row * self.legend.len() as f64 + 10.0
        );
        for (i, (label, style, swatch)) in self.legend.iter().enumerate() {
            let cy = y + 5.0 + row * i as f64 + row / 2.0;
            let sx = x + 8.0;
            match swatch {
                Swatch::Line => {
                    let _ = write!(
                        s,
                        r#"<line x1="{sx:.1}" y1="{cy:.1}" x2="{:.1}" y2="{cy:.1}" {}/>"#,
                        sx + 28.0,
                        style.attrs()
                    );
                }
                Swatch::Area => {
                    let _ = write!(
                        s,
                        r#"<rect x="{sx:.1}" y="{:.1}" width="28" height="12" {}/>"#,
                        cy - 6.0,
                        style.attrs()
                    );
                }
                Swatch::Cross => {
                    let _ = write!(
                        s,
                        r#"<path d="M{:.1},{:.1} L{:.1},{:.1} M{:.1},{:.1} L{:.1},{:.1}" {}/>"#,
                        sx + 8.0,
                        cy - 6.0,
                        sx + 20.0,
                        cy + 6.0,
                        sx + 8.0,
                        cy + 6.0,
                        sx + 20.0,
                        cy - 6.0,
                        style.attrs()
                    );
                }
            }
            let _ = write!(
                s,
                r##"<text x="{:.1}" y="{:.1}" font-size="12" fill="#222">{}</text>"##,
                sx + 36.0,
                cy + 4.0,
                escape(label)
            );
        }
        s.push_str("</g>");
    }

    /// A scenario's figure: grid, grown obstacles (dashed, when `cspace`
    /// is given), mapped (grey), unmapped (hatched red) and moving (orange,
    /// with their routes) obstacles, the start pose and the goal, legend.
    pub fn of_scenario(s: &Scenario, cspace: Option<&ConfigSpace>) -> SceneFigure {
        let mut f = SceneFigure::new(s.arena.bounds()).with_title(&s.name);
        let step = grid_step(s.arena.bounds());
        f.add_grid(step);
        f.add_legend(
            &format!("{} m grid", trim_num(step)),
            &Style::line("#cfcfcf", 1.0),
            Swatch::Line,
        );
        if let Some(cs) = cspace {
            let g = styles::grown();
            for o in cs.obstacles() {
                f.add_polygon(Layer::Grown, &o.polygon, &g);
            }
            for (_, strip) in cs.wall_strips() {
                f.add_rect(Layer::Grown, &strip, &g);
            }
            f.add_legend("grown obstacle", &g, Swatch::Line);
        }
        let known = styles::known();
        // Past a few dozen obstacles (a BARN field of 400 cylinders) their
        // ids only make an unreadable smear.
        let labelled = s.known.len() <= MAX_LABELLED;
        for o in &s.known {
            f.add_shape(Layer::Known, &o.shape, &known);
            if labelled {
                f.add_text(o.shape.centroid(), &o.id, 10.0, (-10.0, 4.0), "#333");
            }
        }
        if !s.known.is_empty() {
            f.add_legend("mapped obstacle", &known, Swatch::Area);
        }
        let unmapped = styles::unmapped();
        for o in &s.unmapped {
            f.add_shape(Layer::Unmapped, &o.shape, &unmapped);
        }
        if !s.unmapped.is_empty() {
            f.add_legend("unmapped obstacle", &unmapped, Swatch::Area);
        }
        let moving = styles::moving();
        for m in &s.moving {
            f.add_shape(Layer::Moving, &m.shape, &moving);
            let c = m.shape.centroid();
            let route: Vec<Vec2> = match &m.motion {
                // Ten seconds of a constant velocity.
                Motion::Constant { velocity } => vec![c, c + *velocity * 10.0],
                Motion::Waypoints { points, .. } => {
                    std::iter::once(c).chain(points.iter().copied()).collect()
                }
            };
            f.add_polyline(Layer::Moving, &route, &styles::route());
        }
        if !s.moving.is_empty() {
            f.add_legend("moving obstacle (t = 0)", &moving, Swatch::Area);
            f.add_legend("its route", &styles::route(), Swatch::Line);
        }
        f.add_robot(&s.robot.start, &s.robot.footprint, &styles::robot());
        f.add_legend("start pose", &styles::robot(), Swatch::Area);
        let goal = Style::line("#c0392b", 2.5);
        let n = s.waypoints.len();
        for (i, p) in s.waypoints.iter().enumerate() {
            if i + 1 == n {
                f.add_cross(*p, 14.0, Some("goal"), &goal);
            } else {
                f.add_cross(
                    *p,
                    9.0,
                    Some(&format!("{}", i + 1)),
                    &Style::line("#7d3c98", 2.0),
                );
            }
        }
        f.add_legend("goal", &goal, Swatch::Cross);
        if n > 1 {
            f.add_legend("way-point", &Style::line("#7d3c98", 2.0), Swatch::Cross);
        }
        f
    }
}

fn trim_num(v: f64) -> String {
    let s = format!("{v:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_field_of_many_obstacles_is_drawn_without_their_ids() {
        let few = "goal = [4.0, 1.0]\n[arena]\nwidth = 5.0\nheight = 2.0\n\
                   [robot]\nstart = { x = 1.0, y = 1.0, heading = 0 }\n\
                   [[known]]\nid = \"crate7\"\ncircle = { center = [2.5, 0.3], radius = 0.1 }\n";
        let s = Scenario::from_toml_str(few, "few.toml").unwrap();
        assert!(SceneFigure::of_scenario(&s, None)
            .to_svg()
            .contains(">crate7<"));
        let mut many = few.to_string();
        for i in 0..MAX_LABELLED {
            many += &format!(
                "[[known]]\nid = \"c{i}\"\ncircle = {{ center = [{:.2}, 1.8], radius = 0.05 }}\n",
                0.2 + 0.12 * i as f64
            );
        }
        let s = Scenario::from_toml_str(&many, "many.toml").unwrap();
        let svg = SceneFigure::of_scenario(&s, None).to_svg();
        assert!(!svg.contains(">crate7<") && !svg.contains(">c3<"));
    }

    use super::*;

    #[test]
    fn screen_transform_flips_y() {
        let f =
            SceneFigure::new(Rect::from_corners(Vec2::ZERO, Vec2::new(8.0, 4.0))).with_scale(100.0);
        let (x0, y0) = f.to_screen(Vec2::new(0.0, 4.0));
        let (x1, y1) = f.to_screen(Vec2::new(8.0, 0.0));
        assert_eq!((x1 - x0, y1 - y0), (800.0, 400.0));
    }

    #[test]
    fn a_scale_or_title_set_after_drawing_moves_what_was_drawn() {
        // `draw --scale` set the scale after the scene was drawn, and a run
        // figure's subtitle came after it: both left the early elements
        // where the old frame put them.
        let world = Rect::from_corners(Vec2::ZERO, Vec2::new(8.0, 4.0));
        let mut f = SceneFigure::new(world);
        f.add_circle(Layer::Known, Vec2::new(2.0, 1.0), 0.5, &styles::known());
        let f = f.with_scale(40.0).with_title("t").with_subtitle("s");
        let (x, y) = f.to_screen(Vec2::new(2.0, 1.0));
        let svg = f.to_svg();
        assert!(
            svg.contains(&format!(r#"<circle cx="{x:.2}" cy="{y:.2}" r="20.00""#)),
            "{svg}"
        );
        assert!(svg.contains(">s</text>"));
    }

    #[test]
    fn overlays_land_in_their_layers_and_render() {
        let mut f = SceneFigure::new(Rect::from_corners(Vec2::ZERO, Vec2::new(4.0, 3.0)));
        f.add_grid(1.0);
        f.add_path(&[Vec2::new(0.5, 0.5), Vec2::new(3.5, 2.5)], &styles::path());
        f.add_robot_trail(
            &[Pose::new(1.0, 1.0, 0.3), Pose::new(1.2, 1.1, 0.4)],
            0.26,
            &styles::trail(),
        );
        f.add_text(Vec2::new(1.0, 1.0), "a<b", 10.0, (0.0, 0.0), "#000");
        let svg = f.to_svg();
        let paths = svg.find(r#"<g id="Paths""#).unwrap();
        let robot = svg.find(r#"<g id="Robot""#).unwrap();
        let grid = svg.find(r#"<g id="Grid""#).unwrap();
        assert!(grid < paths && paths < robot);
        assert!(svg.contains("a&lt;b"));
        // 1 m grid over 4 × 3 m: 5 + 4 lines; one path; two trail lines.
        assert_eq!(svg.matches("<polyline").count(), 9 + 1 + 2);
        let png = crate::save::render_png(&svg).unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }
}
