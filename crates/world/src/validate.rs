//! From the file's text to a validated [`Scenario`], naming every problem.

use crate::error::{Location, Problem, ScenarioError};
use crate::limits::*;
use crate::model::*;
use crate::number::num;
use crate::pods;
use crate::raw::*;
use crate::spans::Spans;
use fuzzynav_geom::{Circle, GeomError, Polygon, Pose, Rect, Shape, ShapeQuery, Vec2};
use std::collections::HashMap;

/// Tolerance for "on the footprint" checks of pods placed on its outline.
const ON_OUTLINE: f64 = 1e-9;

pub(crate) fn load(text: &str, source: &str) -> Result<Scenario, ScenarioError> {
    let invalid = |problems| ScenarioError::Invalid {
        source_name: source.to_string(),
        problems,
    };
    let spans = Spans::parse(text).map_err(|e| {
        invalid(vec![Problem {
            path: String::new(),
            location: e.span().map(|s| Location::of_offset(text, s.start)),
            message: first_line(e.message()),
            hint: Some("the file is not valid TOML; see docs/scenario.md".into()),
        }])
    })?;
    let mut v = Validator {
        spans: &spans,
        problems: Vec::new(),
    };
    for path in spans.non_finite() {
        v.problem(
            &path,
            "NaN or infinite numbers are not allowed".into(),
            "give a finite number (metres, degrees or seconds)",
        );
    }
    for (path, n) in spans.long_pairs() {
        v.problem(
            &path,
            format!("a point is two numbers [x, y], got {n}"),
            "write [x, y] in metres; a list of points is [[x, y], …]",
        );
    }
    if !v.problems.is_empty() {
        return Err(invalid(v.finish()));
    }
    let raw: RawScenario = toml::from_str(text).map_err(|e| {
        let message = first_line(e.message());
        let hint = if message.contains("unknown field") {
            "check the spelling; docs/scenario.md lists every key"
        } else if message.contains("missing field") {
            "add the key; docs/scenario.md lists the required keys"
        } else {
            "see docs/scenario.md for the expected type"
        };
        invalid(vec![Problem {
            path: String::new(),
            location: e.span().map(|s| Location::of_offset(text, s.start)),
            message,
            hint: Some(hint.into()),
        }])
    })?;
    let scenario = v.build(raw, source);
    match scenario {
        Some(s) if v.problems.is_empty() => Ok(s),
        _ => Err(invalid(v.finish())),
    }
}

fn first_line(s: &str) -> String {
    s.trim().lines().next().unwrap_or("").trim().to_string()
}

struct Validator<'s, 'a> {
    spans: &'s Spans<'a>,
    problems: Vec<Problem>,
}

impl Validator<'_, '_> {
    fn problem(&mut self, path: &str, message: String, hint: &str) {
        self.problems.push(Problem {
            path: path.to_string(),
            location: self.spans.locate(path),
            message,
            hint: (!hint.is_empty()).then(|| hint.to_string()),
        });
    }

    fn finish(&mut self) -> Vec<Problem> {
        let mut p = std::mem::take(&mut self.problems);
        p.sort_by_key(|p| p.location.map(|l| (l.line, l.column)));
        p
    }

    /// `value > 0` or a problem at `path`.
    fn positive(&mut self, path: &str, what: &str, value: f64, hint: &str) -> bool {
        if value > 0.0 {
            true
        } else {
            self.problem(
                path,
                format!("{what} must be positive, got {}", num(value)),
                hint,
            );
            false
        }
    }

    /// An angle in degrees within one turn either way, or a problem at
    /// `path`: 1e300° is finite but is no heading anyone meant, and its
    /// sine is noise.
    fn angle(&mut self, path: &str, what: &str, degrees: f64, hint: &str) -> bool {
        if degrees.abs() <= 360.0 + 1e-9 {
            true
        } else {
            self.problem(
                path,
                format!(
                    "{what} {}° is more than one turn (must be within [-360°, 360°])",
                    num(degrees)
                ),
                hint,
            );
            false
        }
    }

    /// `lo ≤ value ≤ hi`, or a problem at `path` naming the range (the
    /// limits of [`crate::limits`]).
    fn within(&mut self, path: &str, what: &str, value: f64, lo: f64, hi: f64, unit: &str) -> bool {
        if (lo..=hi).contains(&value) {
            true
        } else {
            self.problem(
                path,
                format!(
                    "{what} {}{unit} is out of range: must be in [{}, {}]{unit}",
                    num(value),
                    num(lo),
                    num(hi)
                ),
                "docs/scenario.md (\"Limits\") gives the range of every value",
            );
            false
        }
    }

    /// A name that is not blank and has no control character, or a
    /// problem at `path`.
    fn named(&mut self, path: &str, what: &str, name: &str, hint: &str) -> bool {
        if name.trim().is_empty() {
            self.problem(path, format!("{what} is empty"), hint);
            false
        } else {
            self.printable(path, what, name)
        }
    }

    /// Text with no control character (figures, CSV and logs carry names
    /// and ids; XML cannot hold most control characters at all), or a
    /// problem at `path` saying which character and where.
    fn printable(&mut self, path: &str, what: &str, text: &str) -> bool {
        match bad_character(text) {
            None => true,
            Some((i, c)) => {
                self.problem(
                    path,
                    format!(
                        "{what} holds the control character U+{:04X} at character {}",
                        u32::from(c),
                        i + 1
                    ),
                    "use printable characters only (no \\u0001-style escapes)",
                );
                false
            }
        }
    }

    fn build(&mut self, raw: RawScenario, source: &str) -> Option<Scenario> {
        if let Some(n) = &raw.name {
            self.named(
                "name",
                "the scenario's name",
                n,
                "give a short name (it titles figures and reports), or leave `name` out to use the file's name",
            );
        }
        if let Some(d) = &raw.description {
            // Free text may span lines; other control characters are refused.
            let flat: String = d
                .chars()
                .map(|c| {
                    if matches!(c, '\n' | '\r' | '\t') {
                        ' '
                    } else {
                        c
                    }
                })
                .collect();
            self.printable("description", "the description", &flat);
        }
        let vertices = self.counts(&raw);
        let arena = self.arena(&raw.arena);
        let mut ids: HashMap<String, String> = HashMap::new();
        let known = self.obstacles("known", &raw.known, &mut ids, arena.as_ref());
        let unmapped = self.obstacles("unmapped", &raw.unmapped, &mut ids, arena.as_ref());
        let moving = self.moving(&raw.moving, &mut ids, arena.as_ref());
        let robot = self.robot(&raw.robot);
        let planner = self.planner(&raw.planner);
        let navigator = self.navigator(&raw.navigator);
        for (field, message, hint) in raw.sim.check() {
            self.problem(&format!("sim.{field}"), message, hint);
        }
        let waypoints = self.waypoints(&raw);

        let (arena, robot, planner, navigator) = (arena?, robot?, planner?, navigator?);
        // With an adaptive margin the margin gives way round starts and
        // way-points: they need the robot's clearance only.
        let (growth, growth_name) = if planner.adaptive_margin {
            (robot.radius, "the robot radius")
        } else {
            (robot.radius + planner.margin, "robot radius + margin")
        };
        let places = Places {
            growth_name,
            arena: &arena,
            known: &known,
            unmapped: &unmapped,
            moving: &moving,
            growth,
            radius: robot.radius,
        };
        self.grown_circles(&known, growth, planner.chord_error, vertices);
        self.check_start(&places, &robot.start);
        for (path, p) in &waypoints {
            self.check_waypoint(&places, path, *p);
        }
        if waypoints.is_empty() {
            return None;
        }
        let name = raw.name.unwrap_or_else(|| {
            std::path::Path::new(source)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| source.to_string())
        });
        Some(Scenario {
            source: source.to_string(),
            name,
            description: raw.description.unwrap_or_default(),
            seed: raw.seed,
            arena,
            known,
            unmapped,
            moving,
            robot,
            waypoints: waypoints.into_iter().map(|(_, p)| p).collect(),
            planner,
            navigator,
            sim: raw.sim,
        })
    }

    /// Counts that bound the work of everything after validation: the
    /// number of obstacles, of polygon vertices, of way-points. Checked on
    /// the raw file, before any polygon is built (a million-vertex polygon
    /// must be refused, not tested for self-intersection).
    fn counts(&mut self, raw: &RawScenario) -> usize {
        let obstacles = raw.known.len() + raw.unmapped.len() + raw.moving.len();
        if obstacles > MAX_OBSTACLES {
            // Point at the first obstacle past the limit.
            let (k, u) = (raw.known.len(), raw.unmapped.len());
            let at = match MAX_OBSTACLES {
                n if n < k => format!("known[{n}]"),
                n if n < k + u => format!("unmapped[{}]", n - k),
                n => format!("moving[{}]", n - k - u),
            };
            self.problem(
                &at,
                format!(
                    "{obstacles} obstacles (known, unmapped and moving); at most {MAX_OBSTACLES}"
                ),
                "merge neighbouring obstacles into polygons",
            );
        }
        let mut total = 0;
        let mut reported = false;
        let footprint = raw
            .robot
            .footprint
            .as_ref()
            .and_then(|f| f.polygon.as_ref());
        let mut count = |v: &mut Self, path: String, n: usize| {
            total += n;
            if total > MAX_TOTAL_VERTICES && !reported {
                reported = true;
                v.problem(
                    &path,
                    format!(
                        "the scenario's polygons have more than {MAX_TOTAL_VERTICES} vertices in all (reached here)"
                    ),
                    "simplify the outlines: a vertex every few centimetres is plenty",
                );
            }
        };
        count(
            self,
            "robot.footprint.polygon".into(),
            footprint.map_or(4, Vec::len),
        );
        for (table, list) in [("known", &raw.known), ("unmapped", &raw.unmapped)] {
            for (i, o) in list.iter().enumerate() {
                let n = o.polygon.as_ref().map_or(4, Vec::len);
                count(self, format!("{table}[{i}]"), n);
            }
        }
        for (i, m) in raw.moving.iter().enumerate() {
            count(
                self,
                format!("moving[{i}]"),
                m.polygon.as_ref().map_or(4, Vec::len),
            );
            if let Some(w) = &m.waypoints {
                if w.len() > MAX_WAYPOINTS {
                    self.problem(
                        &format!("moving[{i}].waypoints"),
                        format!("{} way-points; at most {MAX_WAYPOINTS}", w.len()),
                        "a moving obstacle's route needs only its corners",
                    );
                }
            }
        }
        if let Some(w) = &raw.waypoints {
            if w.len() > MAX_WAYPOINTS {
                self.problem(
                    "waypoints",
                    format!("{} way-points; at most {MAX_WAYPOINTS}", w.len()),
                    "the planner finds the path between way-points; list only the places to visit",
                );
            }
        }
        total
    }

    /// Known circles become polygons when grown, with more sides the
    /// larger they are and the finer the chord error: counted with the
    /// rest of the vertices (`vertices` so far) against
    /// [`MAX_TOTAL_VERTICES`].
    fn grown_circles(
        &mut self,
        known: &[Obstacle],
        growth: f64,
        chord_error: f64,
        mut vertices: usize,
    ) {
        for (i, o) in known.iter().enumerate() {
            if let Shape::Circle(c) = &o.shape {
                let sides = Circle::sides_for_error(c.radius + growth, chord_error);
                vertices += sides.saturating_sub(4);
                if vertices > MAX_TOTAL_VERTICES {
                    self.problem(
                        &format!("known[{i}].circle"),
                        format!(
                            "grown, the known circles and polygons have more than {MAX_TOTAL_VERTICES} vertices in all (this circle becomes a {sides}-gon at chord error {} m)",
                            num(chord_error)
                        ),
                        "raise planner.chord_error, or use fewer or smaller circles",
                    );
                    return;
                }
            }
        }
    }

    /// A point within ±[`MAX_COORDINATE`], or a problem at `path`.
    fn point(&mut self, path: &str, what: &str, p: Pt) -> bool {
        if coordinate_ok(p) {
            true
        } else {
            self.problem(
                path,
                format!(
                    "{what} ({}, {}) is beyond ±{} m",
                    num(p[0]),
                    num(p[1]),
                    num(MAX_COORDINATE)
                ),
                "coordinates are metres from the arena's south-west corner; docs/scenario.md (\"Limits\")",
            );
            false
        }
    }

    fn navigator(&mut self, n: &crate::raw::RawNavigator) -> Option<crate::NavigatorSettings> {
        let profile = match n.profile.as_deref() {
            None => crate::Profile::default(),
            Some(name) => match crate::Profile::from_name(name) {
                Some(p) => p,
                None => {
                    self.problem(
                        "navigator.profile",
                        format!("unknown profile `{name}`"),
                        "use \"thesis\" (the thesis's system exactly) or \"fuzzynav\" (the improved one, the default)",
                    );
                    return None;
                }
            },
        };
        Some(crate::NavigatorSettings { profile })
    }

    fn arena(&mut self, a: &RawArena) -> Option<Arena> {
        let hint = "the arena spans [0, width] × [0, height] metres";
        let w = self.positive("arena.width", "arena width", a.width, hint)
            && self.within(
                "arena.width",
                "arena width",
                a.width,
                MIN_SIZE,
                MAX_ARENA_SIDE,
                " m",
            );
        let h = self.positive("arena.height", "arena height", a.height, hint)
            && self.within(
                "arena.height",
                "arena height",
                a.height,
                MIN_SIZE,
                MAX_ARENA_SIDE,
                " m",
            );
        (w && h).then_some(Arena {
            width: a.width,
            height: a.height,
            walls: a.walls,
        })
    }

    /// The one shape of an obstacle entry, or a problem.
    fn shape(
        &mut self,
        path: &str,
        polygon: &Option<Vec<Pt>>,
        circle: &Option<RawCircle>,
        rectangle: &Option<RawRect>,
    ) -> Option<Shape> {
        let given = polygon.is_some() as u8 + circle.is_some() as u8 + rectangle.is_some() as u8;
        if given != 1 {
            self.problem(
                path,
                if given == 0 {
                    "no shape given".into()
                } else {
                    "more than one shape given".into()
                },
                "give exactly one of `polygon = [[x, y], …]`, `circle = { center = [x, y], radius = r }` or `rectangle = { center = [x, y], size = [w, h], angle = deg }`",
            );
            return None;
        }
        let key = if polygon.is_some() {
            "polygon"
        } else if circle.is_some() {
            "circle"
        } else {
            "rectangle"
        };
        let shape = if let Some(pts) = polygon {
            self.polygon(&format!("{path}.polygon"), pts)
                .map(Shape::Polygon)?
        } else if let Some(c) = circle {
            self.circle(path, c)?
        } else {
            self.rectangle(path, rectangle.as_ref()?)?
        };
        // The whole outline, not just its centre, must lie within the limits.
        let b = shape.bounding_box();
        if !(coordinate_ok(b.min.into()) && coordinate_ok(b.max.into())) {
            let far = if b.min.x.abs().max(b.min.y.abs()) > b.max.x.abs().max(b.max.y.abs()) {
                b.min
            } else {
                b.max
            };
            self.problem(
                &format!("{path}.{key}"),
                format!(
                    "the {key} reaches ({}, {}), beyond ±{} m",
                    num(far.x),
                    num(far.y),
                    num(MAX_COORDINATE)
                ),
                "coordinates are metres from the arena's south-west corner; docs/scenario.md (\"Limits\")",
            );
            return None;
        }
        Some(shape)
    }

    fn circle(&mut self, path: &str, c: &RawCircle) -> Option<Shape> {
        let p = format!("{path}.circle.radius");
        if !(self.point(&format!("{path}.circle.center"), "circle centre", c.center)
            & self.positive(&p, "circle radius", c.radius, "the radius is in metres")
            && self.within(
                &p,
                "circle radius",
                c.radius,
                MIN_SIZE,
                MAX_COORDINATE,
                " m",
            ))
        {
            return None;
        }
        match Circle::new(c.center.into(), c.radius) {
            Ok(c) => Some(Shape::Circle(c)),
            Err(e) => {
                self.problem(&p, format!("invalid circle: {e}"), "");
                None
            }
        }
    }

    fn rectangle(&mut self, path: &str, r: &RawRect) -> Option<Shape> {
        let p = format!("{path}.rectangle.size");
        if !(r.size[0] > 0.0 && r.size[1] > 0.0) {
            self.problem(
                &p,
                format!(
                    "rectangle size [{}, {}] must be positive",
                    num(r.size[0]),
                    num(r.size[1])
                ),
                "size = [width, height] in metres, before rotation",
            );
            return None;
        }
        let longest = 2.0 * MAX_COORDINATE;
        if !(self.point(
            &format!("{path}.rectangle.center"),
            "rectangle centre",
            r.center,
        ) & self.within(&p, "rectangle width", r.size[0], MIN_SIZE, longest, " m")
            & self.within(&p, "rectangle height", r.size[1], MIN_SIZE, longest, " m"))
        {
            return None;
        }
        if !self.angle(
            &format!("{path}.rectangle.angle"),
            "rectangle angle",
            r.angle,
            "degrees CCW, e.g. 30",
        ) {
            return None;
        }
        let built =
            Rect::from_center_size(r.center.into(), r.size[0], r.size[1]).and_then(|rect| {
                if r.angle.rem_euclid(360.0) == 0.0 {
                    Ok(Shape::Rect(rect))
                } else {
                    let turned = Polygon::from_rect(&rect)?
                        .rotated_about(rect.center(), r.angle.to_radians());
                    // Rotation rounds the corners: check the turned outline afresh.
                    Polygon::new(turned.vertices().to_vec()).map(Shape::Polygon)
                }
            });
        match built {
            Ok(shape) => Some(shape),
            Err(e) => {
                self.problem(
                    &p,
                    format!("invalid rectangle: {e}"),
                    "size = [width, height] in metres, before rotation",
                );
                None
            }
        }
    }

    fn polygon(&mut self, path: &str, pts: &[Pt]) -> Option<Polygon> {
        if pts.len() > MAX_POLYGON_VERTICES {
            self.problem(
                path,
                format!(
                    "a polygon of {} vertices; at most {MAX_POLYGON_VERTICES}",
                    pts.len()
                ),
                "simplify the outline, or split it into several obstacles",
            );
            return None;
        }
        if let Some(i) = pts.iter().position(|&p| !coordinate_ok(p)) {
            let p = pts[i];
            self.problem(
                &format!("{path}[{i}]"),
                format!(
                    "vertex ({}, {}) is beyond ±{} m",
                    num(p[0]),
                    num(p[1]),
                    num(MAX_COORDINATE)
                ),
                "coordinates are metres from the arena's south-west corner; docs/scenario.md (\"Limits\")",
            );
            return None;
        }
        let vertices: Vec<Vec2> = pts.iter().map(|&p| p.into()).collect();
        match Polygon::new(vertices) {
            Ok(p) => {
                // Thinner than this, the clipper's grid flattens the outline
                // to a line and the obstacle would vanish when grown.
                let thickness = 2.0 * p.area() / p.perimeter();
                if thickness >= MIN_THICKNESS {
                    Some(p)
                } else {
                    self.problem(
                        path,
                        format!(
                            "the polygon is degenerate: {} m² over a {} m outline, {} m thick (2 × area / perimeter); at least {} m",
                            num(p.area()),
                            num(p.perimeter()),
                            num(thickness),
                            num(MIN_THICKNESS)
                        ),
                        "give the outline of an area at least a millimetre across",
                    );
                    None
                }
            }
            Err(e) => {
                let (at, hint) = match &e {
                    GeomError::TooFewVertices { .. } => (
                        path.to_string(),
                        "a polygon needs at least 3 [x, y] points",
                    ),
                    GeomError::DuplicateVertex { next, .. } => (
                        format!("{path}[{next}]"),
                        "remove the repeated point",
                    ),
                    GeomError::ZeroArea => (
                        path.to_string(),
                        "the points lie on one line; give the outline of an area",
                    ),
                    GeomError::SelfIntersection { edge_b, .. } => (
                        format!("{path}[{edge_b}]"),
                        "list the vertices in order around the outline (either direction) so that no edges cross",
                    ),
                    _ => (path.to_string(), "give finite coordinates in metres"),
                };
                // geom prints the crossing in full; keep absurd coordinates short.
                let what = match e {
                    GeomError::SelfIntersection {
                        edge_a,
                        edge_b,
                        x,
                        y,
                    } if x.is_finite() && y.is_finite() => format!(
                        "edges {edge_a} and {edge_b} intersect at ({:.3}, {:.3}): the polygon crosses itself",
                        num(x),
                        num(y)
                    ),
                    // The crossing's coordinates overflowed: say only which edges.
                    GeomError::SelfIntersection { edge_a, edge_b, .. } => {
                        format!("edges {edge_a} and {edge_b} intersect: the polygon crosses itself")
                    }
                    e => e.to_string(),
                };
                self.problem(&at, format!("invalid polygon: {what}"), hint);
                None
            }
        }
    }

    fn claim_id(&mut self, ids: &mut HashMap<String, String>, id: &str, path: &str) {
        let id_path = format!("{path}.id");
        if id.trim().is_empty() {
            self.problem(
                &id_path,
                "empty id".into(),
                "give every obstacle a unique name",
            );
        } else if !self.printable(&id_path, "the id", id) {
            // Reported; such an id is not claimed.
        } else if let Some(first) = ids.get(id) {
            let msg = format!("duplicate id `{id}` (already used by {first})");
            self.problem(
                &id_path,
                msg,
                "ids must be unique across known, unmapped and moving obstacles",
            );
        } else {
            ids.insert(id.to_string(), path.to_string());
        }
    }

    fn obstacles(
        &mut self,
        table: &str,
        raw: &[RawObstacle],
        ids: &mut HashMap<String, String>,
        arena: Option<&Arena>,
    ) -> Vec<Obstacle> {
        let mut out = Vec::new();
        for (i, o) in raw.iter().enumerate() {
            let path = format!("{table}[{i}]");
            self.claim_id(ids, &o.id, &path);
            let Some(shape) = self.shape(&path, &o.polygon, &o.circle, &o.rectangle) else {
                continue;
            };
            self.inside_arena(&path, &o.id, &shape, arena);
            out.push(Obstacle {
                id: o.id.clone(),
                shape,
            });
        }
        out
    }

    /// A problem unless `shape` overlaps the arena (an obstacle wholly
    /// outside can never matter and is most likely a mistyped coordinate).
    fn inside_arena(&mut self, path: &str, id: &str, shape: &Shape, arena: Option<&Arena>) {
        if let Some(a) = arena {
            if !shape.bounding_box().intersects(&a.bounds()) {
                self.problem(
                    path,
                    format!(
                        "obstacle `{id}` lies entirely outside the {} × {} m arena",
                        num(a.width),
                        num(a.height)
                    ),
                    "coordinates are metres from the arena's south-west corner",
                );
            }
        }
    }

    fn moving(
        &mut self,
        raw: &[RawMoving],
        ids: &mut HashMap<String, String>,
        arena: Option<&Arena>,
    ) -> Vec<MovingObstacle> {
        let mut out = Vec::new();
        for (i, m) in raw.iter().enumerate() {
            let path = format!("moving[{i}]");
            self.claim_id(ids, &m.id, &path);
            let shape = self.shape(&path, &m.polygon, &m.circle, &m.rectangle);
            if let Some(shape) = &shape {
                self.inside_arena(&path, &m.id, shape, arena);
            }
            if let Some(v) = m.velocity {
                let speed = Vec2::from(v).length();
                if speed > MAX_SPEED {
                    self.problem(
                        &format!("{path}.velocity"),
                        format!(
                            "a speed of {} m/s; at most {} m/s",
                            num(speed),
                            num(MAX_SPEED)
                        ),
                        "the velocity is in m/s (a walking person: about 1)",
                    );
                }
            }
            if let Some(s) = m.speed {
                if s > MAX_SPEED {
                    self.within(
                        &format!("{path}.speed"),
                        "way-point speed",
                        s,
                        0.0,
                        MAX_SPEED,
                        " m/s",
                    );
                }
            }
            for (k, &p) in m.waypoints.iter().flatten().enumerate() {
                if !self.point(&format!("{path}.waypoints[{k}]"), "way-point", p) {
                    break;
                }
            }
            let motion = match (&m.velocity, &m.waypoints) {
                (Some(v), None) => {
                    if m.speed.is_some() || m.repeat.is_some() {
                        self.problem(
                            &path,
                            "`speed` and `repeat` go with `waypoints`, not `velocity`".into(),
                            "remove them, or give way-points instead of a velocity",
                        );
                    }
                    Some(Motion::Constant {
                        velocity: (*v).into(),
                    })
                }
                (None, Some(points)) => {
                    let speed = m.speed.unwrap_or(0.0);
                    let ok_pts = if points.is_empty() {
                        self.problem(
                            &format!("{path}.waypoints"),
                            "no way-points given".into(),
                            "list at least one [x, y] point",
                        );
                        false
                    } else {
                        true
                    };
                    let ok_speed = self.positive(
                        &format!("{path}.speed"),
                        "way-point speed",
                        speed,
                        "give `speed = …` in m/s",
                    );
                    (ok_pts && ok_speed).then(|| Motion::Waypoints {
                        points: points.iter().map(|&p| p.into()).collect(),
                        speed,
                        repeat: match m.repeat.unwrap_or(RawRepeat::Stop) {
                            RawRepeat::Stop => Repeat::Stop,
                            RawRepeat::Loop => Repeat::Loop,
                            RawRepeat::Reverse => Repeat::Reverse,
                        },
                    })
                }
                _ => {
                    self.problem(
                        &path,
                        "a moving obstacle needs exactly one of `velocity` or `waypoints`".into(),
                        "e.g. `velocity = [0.1, 0.0]` (m/s) or `waypoints = [[x, y], …]` with `speed`",
                    );
                    None
                }
            };
            if let (Some(shape), Some(motion)) = (shape, motion) {
                out.push(MovingObstacle {
                    id: m.id.clone(),
                    shape,
                    motion,
                });
            }
        }
        out
    }

    fn robot(&mut self, r: &RawRobot) -> Option<Robot> {
        let mut ok = true;
        let footprint = match &r.footprint {
            None => Some(pods::tag_footprint()),
            Some(f) => match (&f.polygon, f.length, f.width) {
                (Some(pts), None, None) => self.polygon("robot.footprint.polygon", pts),
                (None, Some(l), Some(w)) => {
                    let a = self.positive(
                        "robot.footprint.length",
                        "footprint length",
                        l,
                        "metres, along the heading",
                    );
                    let b = self.positive(
                        "robot.footprint.width",
                        "footprint width",
                        w,
                        "metres, across the heading",
                    );
                    let a = a
                        && self.within(
                            "robot.footprint.length",
                            "footprint length",
                            l,
                            MIN_SIZE,
                            2.0 * MAX_ROBOT_SIZE,
                            " m",
                        );
                    let b = b
                        && self.within(
                            "robot.footprint.width",
                            "footprint width",
                            w,
                            MIN_SIZE,
                            2.0 * MAX_ROBOT_SIZE,
                            " m",
                        );
                    if a && b {
                        Rect::from_center_size(Vec2::ZERO, l, w)
                            .ok()
                            .and_then(|r| Polygon::from_rect(&r).ok())
                    } else {
                        None
                    }
                }
                _ => {
                    self.problem(
                        "robot.footprint",
                        "give either `length` and `width`, or `polygon`".into(),
                        "e.g. footprint = { length = 0.30, width = 0.26 } (metres, centred on the robot)",
                    );
                    None
                }
            },
        };
        if let Some(f) = &footprint {
            if !f.contains(Vec2::ZERO) {
                self.problem(
                    "robot.footprint",
                    "the footprint does not contain the robot centre (0, 0)".into(),
                    "footprint coordinates are in the robot frame: x forward, y left, from the point midway between the tracks",
                );
                ok = false;
            }
        }
        let footprint = footprint.filter(|f| {
            let reach = f.vertices().iter().map(|v| v.length()).fold(0.0, f64::max);
            reach <= MAX_ROBOT_SIZE || {
                self.problem(
                    "robot.footprint",
                    format!(
                        "the footprint reaches {} m from the robot centre; at most {} m",
                        num(reach),
                        num(MAX_ROBOT_SIZE)
                    ),
                    "footprint coordinates are metres in the robot frame",
                );
                false
            }
        });
        let track_width = r.track_width.unwrap_or(pods::TAG_TRACK_WIDTH);
        ok &= self.positive(
            "robot.track_width",
            "track width",
            track_width,
            "the distance between the track centre lines, metres (Tag robot: 0.205)",
        );
        if let Some(f) = &footprint {
            let bb = f.bounding_box();
            if track_width > bb.height() + ON_OUTLINE {
                self.problem(
                    "robot.track_width",
                    format!(
                        "track width {} m is wider than the footprint ({:.3} m)",
                        num(track_width),
                        num(bb.height())
                    ),
                    "the tracks must lie within the footprint",
                );
                ok = false;
            }
        }
        let max_speed = r.max_speed.unwrap_or(pods::TAG_MAX_SPEED);
        ok &= self.positive(
            "robot.max_speed",
            "top speed",
            max_speed,
            "m/s (Tag robot: 0.28)",
        ) && self.within(
            "robot.max_speed",
            "top speed",
            max_speed,
            0.0,
            MAX_SPEED,
            " m/s",
        );
        let max_turn_rate = match r.max_turn_rate {
            Some(d) => {
                ok &= self.positive(
                    "robot.max_turn_rate",
                    "top turning rate",
                    d,
                    "degrees per second",
                ) && self.within(
                    "robot.max_turn_rate",
                    "top turning rate",
                    d,
                    0.0,
                    MAX_TURN_RATE_DEG,
                    " deg/s",
                );
                d.to_radians()
            }
            None => 2.0 * max_speed / track_width,
        };
        let reach = footprint.as_ref().map_or(0.0, |f| {
            f.vertices().iter().map(|v| v.length()).fold(0.0, f64::max)
        });
        let radius = match r.radius {
            Some(rad) => {
                if !(self.positive("robot.radius", "robot radius", rad, "metres")
                    && self.within(
                        "robot.radius",
                        "robot radius",
                        rad,
                        MIN_SIZE,
                        MAX_ROBOT_SIZE,
                        " m",
                    ))
                {
                    ok = false;
                } else if rad + ON_OUTLINE < reach {
                    self.problem(
                        "robot.radius",
                        format!(
                            "radius {} m does not enclose the footprint (it reaches {:.3} m from the centre)",
                            num(rad),
                            num(reach)
                        ),
                        "leave `radius` out to use the enclosing radius, or enlarge it",
                    );
                    ok = false;
                }
                rad
            }
            None => reach,
        };
        ok &= self.angle(
            "robot.start.heading",
            "start heading",
            r.start.heading,
            "degrees CCW from +x (east): 0 faces east, 90 north, -90 or 270 south",
        );
        let heading = r.start.heading.to_radians();
        let start = Pose::new(
            r.start.x,
            r.start.y,
            fuzzynav_geom::normalize_angle(heading),
        );
        let footprint = footprint?;
        let pods = self.pods(&r.pods, &footprint)?;
        (ok && radius > 0.0).then_some(Robot {
            start,
            footprint,
            track_width,
            max_speed,
            max_turn_rate,
            radius,
            pods,
        })
    }

    fn pods(&mut self, raw: &Option<RawPods>, footprint: &Polygon) -> Option<Vec<SensorPod>> {
        let pods = match raw {
            None => pods::tag_pods(footprint),
            Some(RawPods::Preset(name)) if name == "tag" => pods::tag_pods(footprint),
            Some(RawPods::Preset(name)) => {
                self.problem(
                    "robot.pods",
                    format!("unknown pod preset `{name}`"),
                    "use \"tag\" (the thesis robot's three pods), `{ ring = 16 }`, or a list of [[robot.pods]] tables",
                );
                return None;
            }
            Some(RawPods::Table(v)) => match v.clone().try_into::<RawRing>() {
                Ok(ring) => {
                    if !(1..=64).contains(&ring.ring) {
                        self.problem(
                            "robot.pods.ring",
                            format!("a ring of {} pods", ring.ring),
                            "use 1 … 64 pods (12–16 is common)",
                        );
                        return None;
                    }
                    pods::ring(
                        footprint,
                        ring.ring,
                        ring.beam_width.map(f64::to_radians),
                        ring.range,
                        ring.infrared_range,
                    )
                }
                Err(e) => {
                    self.problem(
                        "robot.pods",
                        first_line(e.message()),
                        "a ring is `pods = { ring = 16, beam_width = 30, range = 2.0, infrared_range = 0.35 }`",
                    );
                    return None;
                }
            },
            Some(RawPods::List(list)) => {
                let mut out = Vec::new();
                for (i, v) in list.iter().enumerate() {
                    match v.clone().try_into::<RawPod>() {
                        Ok(p)
                            if !self.angle(
                                &format!("robot.pods[{i}].direction"),
                                "pod direction",
                                p.direction,
                                "degrees CCW from the robot's heading: 0 ahead, 90 left, -90 right",
                            ) => {}
                        Ok(p) => out.push(SensorPod {
                            name: p.name.unwrap_or_else(|| format!("pod{i}")),
                            position: Vec2::new(p.x, p.y),
                            direction: p.direction.to_radians(),
                            beam_width: p
                                .beam_width
                                .unwrap_or(pods::TAG_BEAM_WIDTH_DEG)
                                .to_radians(),
                            range: p.range.unwrap_or(pods::TAG_SONAR_RANGE),
                            infrared_range: p.infrared_range.unwrap_or(pods::TAG_INFRARED_RANGE),
                        }),
                        Err(e) => {
                            self.problem(
                                &format!("robot.pods[{i}]"),
                                first_line(e.message()),
                                "a pod has x, y (metres, robot frame), direction (degrees) and optional beam_width, range, infrared_range, name",
                            );
                        }
                    }
                }
                out
            }
        };
        let mut ok = true;
        let many = matches!(raw, Some(RawPods::List(_)));
        for (i, p) in pods.iter().enumerate() {
            let at = |k: &str| {
                if many {
                    format!("robot.pods[{i}].{k}")
                } else {
                    "robot.pods".to_string()
                }
            };
            ok &= self.named(
                &at("name"),
                "pod name",
                &p.name,
                "name the pod (e.g. \"front\") or leave `name` out",
            );
            let bw = p.beam_width.to_degrees();
            if !(bw > 0.0 && bw < 360.0) {
                self.problem(
                    &at("beam_width"),
                    format!(
                        "pod `{}`: beam width {}° must be between 0° and 360°",
                        p.name,
                        num(bw)
                    ),
                    "the full width of the sonar cone, degrees (typically 15–30)",
                );
                ok = false;
            }
            ok &= self.positive(
                &at("range"),
                &format!("pod `{}`: sonar range", p.name),
                p.range,
                "metres (Tag robot: 2.0)",
            ) && self.within(
                &at("range"),
                &format!("pod `{}`: sonar range", p.name),
                p.range,
                0.0,
                MAX_DISTANCE,
                " m",
            );
            if p.infrared_range > MAX_DISTANCE {
                ok &= self.within(
                    &at("infrared_range"),
                    &format!("pod `{}`: infrared range", p.name),
                    p.infrared_range,
                    0.0,
                    MAX_DISTANCE,
                    " m",
                );
            }
            if p.infrared_range < 0.0 {
                self.problem(
                    &at("infrared_range"),
                    format!(
                        "pod `{}`: infrared range {} m is negative",
                        p.name,
                        num(p.infrared_range)
                    ),
                    "metres; 0 means no infrared detector",
                );
                ok = false;
            }
            if footprint.distance_to_point(p.position) > ON_OUTLINE {
                self.problem(
                    &at("x"),
                    format!(
                        "pod `{}` at ({}, {}) lies outside the robot's footprint",
                        p.name,
                        num(p.position.x),
                        num(p.position.y)
                    ),
                    "pod positions are in the robot frame (x forward, y left, metres) and must be on or inside the footprint",
                );
                ok = false;
            }
        }
        ok.then_some(pods)
    }

    fn planner(&mut self, p: &RawPlanner) -> Option<PlannerSettings> {
        let name = match p.name.as_deref() {
            None => PlannerKind::Warren,
            Some(n) => match PlannerKind::from_name(n) {
                Some(k) => k,
                None => {
                    let names: Vec<&str> = PlannerKind::ALL.iter().map(|k| k.name()).collect();
                    self.problem(
                        "planner.name",
                        format!("unknown planner `{n}`"),
                        &format!("use one of: {}", names.join(", ")),
                    );
                    return None;
                }
            },
        };
        let mut s = PlannerSettings::new(name);
        let mut ok = true;
        if let Some(m) = p.margin {
            if m < 0.0 {
                self.problem(
                    "planner.margin",
                    format!("margin {} m is negative", num(m)),
                    "the safety margin added to the robot radius, metres",
                );
                ok = false;
            }
            s.margin = m;
        }
        if let Some(e) = p.epsilon {
            if e < 0.0 {
                self.problem(
                    "planner.epsilon",
                    format!("epsilon {} m is negative", num(e)),
                    "how far past an obstacle intermediate goals are pushed, metres",
                );
                ok = false;
            }
            s.epsilon = e;
            s.merge_gap = e;
        }
        if let Some(g) = p.merge_gap {
            if g < 0.0 {
                self.problem(
                    "planner.merge_gap",
                    format!("merge gap {} m is negative", num(g)),
                    "grown obstacles closer than this are merged; 0 merges only overlapping ones",
                );
                ok = false;
            }
            s.merge_gap = g;
        }
        for (key, what, value) in [
            ("planner.margin", "margin", p.margin),
            ("planner.epsilon", "epsilon", p.epsilon),
            ("planner.merge_gap", "merge gap", p.merge_gap),
        ] {
            if let Some(v) = value.filter(|&v| v > MAX_DISTANCE) {
                ok &= self.within(key, what, v, 0.0, MAX_DISTANCE, " m");
            }
        }
        if let Some(a) = p.adaptive_margin {
            s.adaptive_margin = a;
        }
        if let Some(r) = p.resolution {
            ok &= self.positive(
                "planner.resolution",
                "resolution",
                r,
                "grid cell size, metres",
            ) && self.within(
                "planner.resolution",
                "resolution",
                r,
                MIN_RESOLUTION,
                MAX_RESOLUTION,
                " m",
            );
            s.resolution = r;
        }
        if let Some(c) = p.chord_error {
            ok &= self.positive(
                "planner.chord_error",
                "chord error",
                c,
                "how far rounded corners may be off, metres (e.g. 0.005)",
            ) && self.within(
                "planner.chord_error",
                "chord error",
                c,
                MIN_CHORD_ERROR,
                MAX_CHORD_ERROR,
                " m",
            );
            s.chord_error = c;
        }
        match p.circle_growth.as_deref() {
            None | Some("round") => {}
            Some("eight-point") => s.circle_growth = CircleGrowth::EightPoint,
            Some(other) => {
                self.problem(
                    "planner.circle_growth",
                    format!("unknown circle growth `{other}`"),
                    "use \"round\" (true offset) or \"eight-point\" (the thesis's octagon)",
                );
                ok = false;
            }
        }
        for key in p.options.keys() {
            ok &= self.printable(&format!("planner.options.{key}"), "an option name", key);
        }
        s.options = p.options.clone();
        ok.then_some(s)
    }

    fn waypoints(&mut self, raw: &RawScenario) -> Vec<(String, Vec2)> {
        match (&raw.goal, &raw.waypoints) {
            (Some(g), None) => vec![("goal".to_string(), (*g).into())],
            (None, Some(w)) if !w.is_empty() => w
                .iter()
                .enumerate()
                .map(|(i, &p)| (format!("waypoints[{i}]"), p.into()))
                .collect(),
            (None, Some(_)) => {
                self.problem(
                    "waypoints",
                    "no way-points given".into(),
                    "list at least one [x, y] point; the last is the goal",
                );
                Vec::new()
            }
            (None, None) => {
                self.problem(
                    "",
                    "no goal given".into(),
                    "add `goal = [x, y]` or `waypoints = [[x, y], …]` at the top of the file",
                );
                Vec::new()
            }
            (Some(_), Some(_)) => {
                self.problem(
                    "waypoints",
                    "both `goal` and `waypoints` given".into(),
                    "use one: the last way-point is the goal",
                );
                Vec::new()
            }
        }
    }

    fn check_start(&mut self, pl: &Places, start: &Pose) {
        let path = "robot.start";
        let p = start.position();
        if !pl.arena.contains(p) {
            self.problem(
                path,
                format!("start ({}, {}) is outside the arena", num(p.x), num(p.y)),
                "coordinates are metres from the arena's south-west corner",
            );
            return;
        }
        if pl.arena.walls && pl.arena.distance_to_wall(p) < pl.growth {
            self.problem(
                path,
                format!(
                    "start is {:.3} m from the arena wall, inside the grown wall ({} = {:.3} m)",
                    num(pl.arena.distance_to_wall(p)),
                    pl.growth_name,
                    num(pl.growth)
                ),
                "move the start away from the wall",
            );
        }
        for o in pl.known {
            self.near_known(path, "start", p, o, pl.growth, pl.growth_name);
        }
        for o in pl.unmapped {
            let d = o.shape.distance_to_point(p);
            if d == 0.0 {
                self.problem(
                    path,
                    format!("start lies inside unmapped obstacle `{}`", o.id),
                    "move the start or the obstacle",
                );
            } else if d < pl.radius {
                self.problem(path, format!("the robot would start overlapping unmapped obstacle `{}` ({:.3} m away, robot radius {:.3} m)", o.id, num(d), num(pl.radius)), "move the start or the obstacle");
            }
        }
        for m in pl.moving {
            if m.shape.distance_to_point(p) < pl.radius {
                self.problem(
                    path,
                    format!(
                        "the robot would start overlapping moving obstacle `{}`",
                        m.id
                    ),
                    "move the start or the obstacle's t = 0 place",
                );
            }
        }
    }

    fn near_known(
        &mut self,
        path: &str,
        what: &str,
        p: Vec2,
        o: &Obstacle,
        growth: f64,
        growth_name: &str,
    ) {
        let d = o.shape.distance_to_point(p);
        if d == 0.0 {
            self.problem(
                path,
                format!("{what} lies inside known obstacle `{}`", o.id),
                &format!("move the {what} out of the obstacle"),
            );
        } else if d < growth {
            self.problem(
                path,
                format!("{what} lies inside the grown obstacle `{}`: {:.3} m from it, closer than {growth_name} ({:.3} m)", o.id, num(d), num(growth)),
                &format!("move the {what} away, or lower planner.margin"),
            );
        }
    }

    fn check_waypoint(&mut self, pl: &Places, path: &str, p: Vec2) {
        let what = if path == "goal" { "goal" } else { "way-point" };
        if !pl.arena.contains(p) {
            self.problem(
                path,
                format!(
                    "{what} ({}, {}) is outside the {} × {} m arena",
                    num(p.x),
                    num(p.y),
                    num(pl.arena.width),
                    num(pl.arena.height)
                ),
                "coordinates are metres from the arena's south-west corner",
            );
            return;
        }
        if pl.arena.walls && pl.arena.distance_to_wall(p) < pl.growth {
            self.problem(
                path,
                format!(
                    "{what} is {:.3} m from the arena wall, inside the grown wall ({} = {:.3} m)",
                    num(pl.arena.distance_to_wall(p)),
                    pl.growth_name,
                    num(pl.growth)
                ),
                &format!("move the {what} away from the wall"),
            );
        }
        for o in pl.known {
            self.near_known(path, what, p, o, pl.growth, pl.growth_name);
        }
        for o in pl.unmapped {
            if o.shape.contains_point(p) {
                self.problem(
                    path,
                    format!("{what} lies inside unmapped obstacle `{}`", o.id),
                    &format!("move the {what} or the obstacle"),
                );
            }
        }
    }
}

struct Places<'a> {
    arena: &'a Arena,
    known: &'a [Obstacle],
    unmapped: &'a [Obstacle],
    moving: &'a [MovingObstacle],
    growth: f64,
    /// What `growth` is, for messages.
    growth_name: &'static str,
    radius: f64,
}
