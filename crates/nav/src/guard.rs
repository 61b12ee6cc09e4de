//! The footprint guard (beyond the thesis): before a motor command is
//! written, the robot's footprint is swept along the motion that command
//! would make over the next few cycles and checked against what the robot
//! *knows* is there — the downloaded map (thesis: the path **and the map**
//! are downloaded to the robot) and the points where its infrared
//! detectors have touched something. A command that would sweep the
//! footprint into either is replaced by the nearest command that does not.
//!
//! Why: the pilot sees the world through three pods looking ahead and 30°
//! to each side from the front corners, with 30° beams. Nothing looks at
//! the robot's flanks or rear corners, and a face struck more than 30° off
//! its normal returns no echo (specular reflection), so a small box turned
//! 45° is often felt only by an infrared detector (0.35 m) when the robot
//! is nearly on it.
//! The turn the pilot then makes — with these forward-only tracks a pivot
//! about one track — swings the rear corner through the place the box
//! was felt, or the path follower, once the box has left every beam, steers
//! the flank back into it. Nav2's collision monitor and a DWA's
//! admissibility test do the same job for today's robots; here it is the
//! smallest such layer that keeps the thesis's pilot in charge: the guard
//! changes nothing while the pilot's command is safe.
//!
//! The guard works only from the estimated pose, the robot's own
//! calibration and what it has sensed or been given; it never sees the
//! true world.

use std::collections::VecDeque;

use fuzzynav_geom::{Circle, Polygon, Pose, Ray, RayCast, Rect, Segment, Shape, ShapeQuery, Vec2};
use fuzzynav_hal::motor::DacCalibration;
use fuzzynav_hal::{constants, MotorCommand, PodMount, PodReading};

use crate::motor::{calc_motor_value, track_counts};

/// Tunable constants of the guard; the defaults suit the Tag robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuardConfig {
    /// The robot's footprint in its own frame (x forward, y left), metres.
    pub footprint: Rect,
    /// Extra clearance the swept footprint must keep, metres (covers a few
    /// centimetres of odometry drift and of motor lag). A robot already
    /// inside it is checked with the bare footprint, so it can move off
    /// (before, it stopped for good: 10 of the 20 stuck robots of seeds 1
    /// and 1001 in the campaign).
    pub margin: f64,
    /// How far ahead a command is followed, seconds (four control cycles:
    /// 0.6 s and 1.0 s did slightly worse in the campaign, a 5 cm margin
    /// much worse — the robot stopped short of gaps it could pass).
    pub horizon: f64,
    /// Range of the infrared detectors, metres (Tag robot: 0.35 m).
    pub infrared_range: f64,
    /// Where along the infrared beam a contact is remembered, as a fraction
    /// of its range. The detector says only "something within range"; a
    /// robot driving on meets a surface at the edge of that range, so 1.0
    /// (closer guesses, 0.7–0.9, left phantoms that stopped the robot in
    /// front of boxes it could have passed: 84–92 % against 93 % of the
    /// campaign's scenes).
    pub infrared_point: f64,
    /// Fuse each pod's sonar reading with the reading the remembered
    /// contacts in its cone would give (the nearer of the two), so a box
    /// felt once stays "seen" while the robot goes round it, even where its
    /// faces return no echo.
    pub contact_readings: bool,
    /// Fuse the readings with the downloaded map too (ray-cast in each
    /// pod's cone). Off by default: known obstacles are mostly heard
    /// anyway, and hearing them without specular loss made the pilot react
    /// to more of the obstacles the path passes (92.3 % against 93.5 % of
    /// the campaign's scenes).
    pub map_readings: bool,
    /// Contacts older than this are forgotten, seconds.
    pub memory: f64,
    /// When no forward command is clear, back off slowly (the tracks have
    /// reverse channels; the thesis's code never used them). Off by
    /// default: the Tag robot has no sensor looking back, and its encoders
    /// count pulses without a direction, so each reversal also costs dead
    /// reckoning. In the campaign backing off caused 9 of the 22 rear
    /// collisions and all 16 off-goal arrivals per 10 000 scenes; without
    /// it the robot stops instead (collisions 46 → 21, stuck 76 → 107,
    /// reached 98.6 → 98.7 %). Turn it on for a robot that can see behind.
    pub back_off: bool,
}

impl Default for GuardConfig {
    fn default() -> Self {
        GuardConfig {
            footprint: Rect {
                min: Vec2::new(-0.15, -0.13),
                max: Vec2::new(0.15, 0.13),
            },
            margin: 0.03,
            horizon: 0.8,
            infrared_range: 0.35,
            infrared_point: 1.0,
            contact_readings: true,
            map_readings: false,
            memory: 60.0,
            back_off: false,
        }
    }
}

/// What the guard knows of the world: the downloaded map.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct KnownMap {
    polygons: Vec<Polygon>,
    circles: Vec<Circle>,
    /// The arena, when it is walled.
    walls: Option<Rect>,
}

impl KnownMap {
    /// The map of these obstacle outlines, inside `walls` if the arena is
    /// walled.
    pub fn new<'a>(shapes: impl IntoIterator<Item = &'a Shape>, walls: Option<Rect>) -> KnownMap {
        let mut map = KnownMap {
            walls,
            ..KnownMap::default()
        };
        for s in shapes {
            match s {
                Shape::Circle(c) => map.circles.push(*c),
                other => map.polygons.push(other.to_polygon(1e-3)),
            }
        }
        map
    }

    /// Whether the map holds nothing at all.
    pub fn is_empty(&self) -> bool {
        self.polygons.is_empty() && self.circles.is_empty() && self.walls.is_none()
    }

    /// Distance along `ray` to the first known surface — an obstacle's
    /// outline or, from inside a walled arena, its walls — within `limit`
    /// metres, or `None`.
    pub fn cast_ray(&self, ray: &Ray, limit: f64) -> Option<f64> {
        let mut nearest: Option<f64> = None;
        let mut take = |d: f64| {
            if nearest.is_none_or(|n| d < n) {
                nearest = Some(d);
            }
        };
        for poly in &self.polygons {
            if let Some(h) = poly.cast_ray(ray, limit) {
                take(h.distance);
            }
        }
        for c in &self.circles {
            if let Some(h) = c.cast_ray(ray, limit) {
                take(h.distance);
            }
        }
        if let Some(w) = &self.walls {
            if let Some(h) = w.cast_ray(ray, limit) {
                take(h.distance);
            }
        }
        nearest
    }

    /// Whether `p` lies inside a known obstacle or outside the walls: where
    /// the robot's centre cannot be, and a surface the sonar can hear
    /// (the map matcher's occupancy, [`crate::localise`]).
    pub fn is_solid(&self, p: Vec2) -> bool {
        self.walls.is_some_and(|w| !w.contains(p))
            || self.polygons.iter().any(|poly| poly.contains_point(p))
            || self.circles.iter().any(|c| c.contains_point(p))
    }

    /// Mark on a grid (`width` × `height` cells of side `cell`, cell
    /// (i, j)'s centre at `origin + (i, j)·cell`, row-major) each cell whose
    /// centre [`KnownMap::is_solid`] — one pass over each shape's box, not
    /// every shape for every cell.
    pub fn rasterise(&self, origin: Vec2, cell: f64, width: usize, height: usize) -> Vec<bool> {
        let mut solid = vec![false; width * height];
        let centre = |i: usize, j: usize| origin + Vec2::new(i as f64 * cell, j as f64 * cell);
        let span = |lo: f64, hi: f64, o: f64, n: usize| {
            let a = ((lo - o) / cell).floor().max(0.0) as usize;
            let b = (((hi - o) / cell).ceil().max(0.0) as usize).min(n.saturating_sub(1));
            a..=b
        };
        if let Some(w) = &self.walls {
            for j in 0..height {
                for i in 0..width {
                    solid[j * width + i] = !w.contains(centre(i, j));
                }
            }
        }
        let mut mark = |bb: Rect, inside: &dyn Fn(Vec2) -> bool| {
            for j in span(bb.min.y, bb.max.y, origin.y, height) {
                for i in span(bb.min.x, bb.max.x, origin.x, width) {
                    let k = j * width + i;
                    if !solid[k] && inside(centre(i, j)) {
                        solid[k] = true;
                    }
                }
            }
        };
        for poly in &self.polygons {
            mark(poly.bounding_box(), &|p| poly.contains_point(p));
        }
        for c in &self.circles {
            mark(c.bounding_box(), &|p| c.contains_point(p));
        }
        solid
    }

    /// The known surface nearest `p`: its distance and its outward normal
    /// (pointing into free space: out of an obstacle, into the walled
    /// arena), or `None` for an empty map. The map matcher's sonar model
    /// reads the normal to tell a surface that echoes from one the beam
    /// glances off ([`crate::localise`]).
    pub fn nearest_surface(&self, p: Vec2) -> Option<(f64, Vec2)> {
        let mut best: Option<(f64, Vec2)> = None;
        let take = |best: &mut Option<(f64, Vec2)>, d: f64, n: Vec2| {
            if best.is_none_or(|(b, _)| d < b) {
                *best = Some((d, n));
            }
        };
        for poly in &self.polygons {
            for e in poly.edges() {
                let d = e.distance_to_point(p);
                if best.is_some_and(|(b, _)| d >= b) {
                    continue;
                }
                let Some(n) = e.vector().perp().normalized() else {
                    continue;
                };
                let out = if poly.contains_point(e.midpoint() + n * 1e-6) {
                    n * -1.0
                } else {
                    n
                };
                take(&mut best, d, out);
            }
        }
        for c in &self.circles {
            let d = (p.distance(c.center) - c.radius).abs();
            take(
                &mut best,
                d,
                (p - c.center).normalized().unwrap_or(Vec2::new(1.0, 0.0)),
            );
        }
        if let Some(w) = &self.walls {
            for (d, n) in [
                ((p.x - w.min.x).abs(), Vec2::new(1.0, 0.0)),
                ((w.max.x - p.x).abs(), Vec2::new(-1.0, 0.0)),
                ((p.y - w.min.y).abs(), Vec2::new(0.0, 1.0)),
                ((w.max.y - p.y).abs(), Vec2::new(0.0, -1.0)),
            ] {
                take(&mut best, d, n);
            }
        }
        best
    }

    /// The box holding every known surface (the walls, or the obstacles'
    /// outlines), or `None` for an empty map.
    pub fn extent(&self) -> Option<Rect> {
        let boxes = self
            .polygons
            .iter()
            .map(|p| p.bounding_box())
            .chain(self.circles.iter().map(|c| c.bounding_box()))
            .chain(self.walls);
        boxes.reduce(|a, b| a.union(&b))
    }
}

/// The guard: the known map, remembered infrared contacts, and the check.
#[derive(Debug, Clone)]
pub struct Guard {
    config: GuardConfig,
    map: KnownMap,
    contacts: VecDeque<(f64, Vec2)>,
}

/// Speed of one track (m/s, signed) for a forward and a reverse DAC count:
/// the robot's own motor calibration (thesis table 2 through DESIGN.md's
/// DAC map), the same numbers the simulator drives by.
pub fn track_speed(forward: u8, reverse: u8) -> f64 {
    DacCalibration::TAG.track_speed(forward, reverse)
}

/// Speed (V, 0…30) of the guard's backing-off commands: slow, as the robot
/// has no sensor looking back.
const BACK_OFF_V: f64 = 10.0;
/// Added to a backing-off command's cost, so that any clear forward
/// command is preferred.
const BACK_OFF_PENALTY: f64 = 10.0;

/// Forward speed (m/s) and turn rate (rad/s, + = CCW) a command gives.
fn motion(command: MotorCommand) -> (f64, f64) {
    let vl = track_speed(command.left_forward, command.left_reverse);
    let vr = track_speed(command.right_forward, command.right_reverse);
    ((vl + vr) / 2.0, (vr - vl) / constants::TRACK_SEPARATION)
}

/// Steering values the guard tries when the pilot's command is unsafe.
const STEER_CHOICES: [f64; 9] = [-85.0, -60.0, -40.0, -20.0, 0.0, 20.0, 40.0, 60.0, 85.0];

/// What the guard did with one command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verdict {
    /// The command to write.
    pub command: MotorCommand,
    /// The pilot's own command was replaced.
    pub overridden: bool,
}

impl Guard {
    /// A guard that knows `map`.
    pub fn new(map: KnownMap, config: GuardConfig) -> Guard {
        Guard {
            config,
            map,
            contacts: VecDeque::new(),
        }
    }

    /// The configuration in use.
    pub fn config(&self) -> &GuardConfig {
        &self.config
    }

    /// The remembered infrared contacts (world frame, estimated).
    pub fn contacts(&self) -> impl Iterator<Item = Vec2> + '_ {
        self.contacts.iter().map(|&(_, p)| p)
    }

    /// Remember where the pods' infrared detectors touch something, seen
    /// from the estimated `pose` at time `t` (seconds); forget old contacts.
    pub fn observe(&mut self, pose: Pose, t: f64, mounts: &[PodMount], readings: &[PodReading]) {
        while self
            .contacts
            .front()
            .is_some_and(|&(at, _)| t - at > self.config.memory)
        {
            self.contacts.pop_front();
        }
        let range = self.config.infrared_range;
        let at = range * self.config.infrared_point;
        for (m, r) in mounts.iter().zip(readings) {
            if !r.infrared {
                continue;
            }
            let origin = to_world(pose, Vec2::new(m.x, m.y));
            let axis = Vec2::from_angle(pose.theta + m.direction);
            let p = origin + axis * at;
            // One point per 2 cm is enough to outline a face.
            if self.contacts.iter().any(|&(_, q)| q.distance(p) < 0.02) {
                continue;
            }
            self.contacts.push_back((t, p));
            if self.contacts.len() > 2000 {
                self.contacts.pop_front();
            }
        }
    }

    /// What pod `mount`'s sonar would read at the estimated `pose` if it
    /// heard every surface the robot knows of in its cone — the remembered
    /// contacts ([`GuardConfig::contact_readings`]) and the downloaded map
    /// ([`GuardConfig::map_readings`]) — with no specular loss: table 1's
    /// mid-band reading for the nearest, or 0 when there is none.
    pub fn virtual_reading(&self, pose: Pose, mount: &PodMount) -> u8 {
        let map = self.config.map_readings;
        let origin = to_world(pose, Vec2::new(mount.x, mount.y));
        let heading = pose.theta + mount.direction;
        let axis = Vec2::from_angle(heading);
        let half = 0.5 * mount.beam_width;
        let cos_half = half.cos();
        let mut nearest = f64::INFINITY;
        let contacts = if self.config.contact_readings {
            self.contacts.as_slices()
        } else {
            (&[][..], &[][..])
        };
        for &(_, q) in contacts.0.iter().chain(contacts.1) {
            let to = q - origin;
            let d = to.length();
            if d < nearest && d <= mount.max_range && to.dot(axis) >= d * cos_half {
                nearest = d;
            }
        }
        if map {
            let n = VIRTUAL_RAYS;
            for k in 0..n {
                let a = heading - half + mount.beam_width * k as f64 / (n - 1) as f64;
                let ray = Ray::from_angle(origin, a);
                let limit = nearest.min(mount.max_range);
                for poly in &self.map.polygons {
                    if let Some(h) = poly.cast_ray(&ray, limit) {
                        nearest = nearest.min(h.distance);
                    }
                }
                for c in &self.map.circles {
                    if let Some(h) = c.cast_ray(&ray, limit) {
                        nearest = nearest.min(h.distance);
                    }
                }
            }
        }
        if nearest.is_finite() {
            let (lo, hi) = crate::local_map::reading_band(nearest);
            (0.5 * (lo + hi)).round().clamp(0.0, 255.0) as u8
        } else {
            0
        }
    }

    /// Forget every contact.
    pub fn forget(&mut self) {
        self.contacts.clear();
    }

    /// The command to write for the pilot's steering `s` and speed `v` at
    /// the estimated `pose`: the pilot's own when its swept footprint stays
    /// clear; otherwise the clear forward command whose motion is nearest
    /// to it; if no forward command is clear and
    /// [`GuardConfig::back_off`] is on, the nearest clear one backing off
    /// slowly; if nothing is clear, stop.
    pub fn check(&self, pose: Pose, s: f64, v: f64) -> Verdict {
        let wanted = calc_motor_value(s, v);
        let scene = self.near(pose);
        let config = &self.checking(&scene, pose);
        if scene.is_clear(config, pose, wanted) {
            return Verdict {
                command: wanted,
                overridden: false,
            };
        }
        let (want_v, want_w) = motion(wanted);
        let full_v = track_speed(constants::DAC_FULL, 0);
        let full_w = 2.0 * full_v / constants::TRACK_SEPARATION;
        let cost = |cmd: MotorCommand| {
            let (cv, cw) = motion(cmd);
            (cw - want_w).abs() / full_w + 0.5 * (cv - want_v).abs() / full_v
        };
        let mut best: Option<(f64, MotorCommand)> = None;
        let mut consider = |cmd: MotorCommand, penalty: f64| {
            let c = cost(cmd) + penalty;
            if best.is_some_and(|(b, _)| b <= c) || cmd == MotorCommand::STOP {
                return;
            }
            if scene.is_clear(config, pose, cmd) {
                best = Some((c, cmd));
            }
        };
        for &vc in &[v, 0.5 * v, 0.0] {
            for &sc in &STEER_CHOICES {
                consider(calc_motor_value(sc, vc), 0.0);
            }
        }
        for &sc in STEER_CHOICES.iter().filter(|_| self.config.back_off) {
            let (l, r) = track_counts(sc, BACK_OFF_V);
            let back = MotorCommand {
                left_reverse: l,
                right_reverse: r,
                ..MotorCommand::STOP
            };
            consider(back, BACK_OFF_PENALTY);
        }
        Verdict {
            command: best.map_or(MotorCommand::STOP, |(_, c)| c),
            overridden: true,
        }
    }

    /// Whether `command` keeps the footprint clear over the horizon (what
    /// [`Guard::check`] lets through unchanged).
    pub fn is_clear(&self, pose: Pose, command: MotorCommand) -> bool {
        let scene = self.near(pose);
        scene.is_clear(&self.checking(&scene, pose), pose, command)
    }

    /// [`Guard::is_clear`] with `extra` points (world frame) counted as
    /// obstacles besides what the guard remembers: a caller that knows
    /// more than the infrared contacts — the sonar local map's occupied
    /// cells, saturated echoes — checks a manoeuvre the pilot never makes
    /// (a turn on the spot, `nav::replan`) against that too.
    pub fn is_clear_with(&self, pose: Pose, command: MotorCommand, extra: &[Vec2]) -> bool {
        let mut scene = self.near(pose);
        scene.points.extend_from_slice(extra);
        scene.is_clear(&self.checking(&scene, pose), pose, command)
    }

    /// The settings a command at `pose` is checked with. Already inside the
    /// margin (a late contact, a little drift), every command's first step
    /// would "hit" and the robot would stand for good: the bare footprint
    /// is checked instead, so it can still move off — never into what it
    /// knows.
    fn checking(&self, scene: &Nearby<'_>, pose: Pose) -> GuardConfig {
        if scene.hits(&self.config, pose) {
            GuardConfig {
                margin: 0.0,
                ..self.config
            }
        } else {
            self.config
        }
    }

    /// What lies within reach of the robot over the horizon.
    fn near(&self, pose: Pose) -> Nearby<'_> {
        let f = &self.config.footprint;
        let body = [
            f.min,
            f.max,
            Vec2::new(f.min.x, f.max.y),
            Vec2::new(f.max.x, f.min.y),
        ]
        .iter()
        .map(|c| c.length())
        .fold(0.0, f64::max);
        let reach = body + self.config.margin + self.config.horizon * constants::MAX_SPEED + 0.05;
        let c = pose.position();
        let close = |bb: Rect| bb.distance_to_point(c) <= reach;
        Nearby {
            polygons: self
                .map
                .polygons
                .iter()
                .filter(|p| close(p.bounding_box()))
                .collect(),
            circles: self
                .map
                .circles
                .iter()
                .filter(|k| k.center.distance(c) - k.radius <= reach)
                .collect(),
            walls: self.map.walls.filter(|w| {
                c.x - w.min.x < reach
                    || w.max.x - c.x < reach
                    || c.y - w.min.y < reach
                    || w.max.y - c.y < reach
            }),
            points: self
                .contacts
                .iter()
                .map(|&(_, p)| p)
                .filter(|p| p.distance(c) <= reach)
                .collect(),
        }
    }
}

fn to_world(pose: Pose, local: Vec2) -> Vec2 {
    pose.position() + local.rotated(pose.theta)
}

fn to_local(pose: Pose, world: Vec2) -> Vec2 {
    (world - pose.position()).rotated(-pose.theta)
}

struct Nearby<'a> {
    polygons: Vec<&'a Polygon>,
    circles: Vec<&'a Circle>,
    walls: Option<Rect>,
    points: Vec<Vec2>,
}

/// Rays cast across a sonar cone for a virtual reading (as many as the
/// simulator's default sonar).
const VIRTUAL_RAYS: usize = 5;

/// Time step of the swept-footprint check, seconds.
const SWEEP_STEP: f64 = 0.05;

impl Nearby<'_> {
    fn is_empty(&self) -> bool {
        self.polygons.is_empty()
            && self.circles.is_empty()
            && self.walls.is_none()
            && self.points.is_empty()
    }

    fn is_clear(&self, config: &GuardConfig, pose: Pose, command: MotorCommand) -> bool {
        if self.is_empty() {
            return true;
        }
        let (v, omega) = motion(command);
        let steps = (config.horizon / SWEEP_STEP).ceil().max(1.0) as usize;
        let mut p = pose;
        for _ in 0..steps {
            let half = 0.5 * omega * SWEEP_STEP;
            p = Pose::new(
                p.x + v * SWEEP_STEP * (p.theta + half).cos(),
                p.y + v * SWEEP_STEP * (p.theta + half).sin(),
                p.theta + 2.0 * half,
            );
            if self.hits(config, p) {
                return false;
            }
        }
        true
    }

    /// Whether the footprint at `pose`, grown by the margin, touches
    /// anything known.
    fn hits(&self, config: &GuardConfig, pose: Pose) -> bool {
        let m = config.margin;
        let body = Rect {
            min: config.footprint.min - Vec2::new(m, m),
            max: config.footprint.max + Vec2::new(m, m),
        };
        if self
            .points
            .iter()
            .any(|&q| body.contains(to_local(pose, q)))
        {
            return true;
        }
        for k in &self.circles {
            if body.distance_to_point(to_local(pose, k.center)) < k.radius {
                return true;
            }
        }
        let corners = [
            body.min,
            Vec2::new(body.max.x, body.min.y),
            body.max,
            Vec2::new(body.min.x, body.max.y),
        ];
        if let Some(w) = self.walls {
            if corners.iter().any(|&c| !w.contains(to_world(pose, c))) {
                return true;
            }
        }
        for poly in &self.polygons {
            if poly.contains(pose.position()) {
                return true;
            }
            let n = poly.len();
            let v = poly.vertices();
            for i in 0..n {
                let e = Segment::new(to_local(pose, v[i]), to_local(pose, v[(i + 1) % n]));
                if body.intersects_segment(&e) {
                    return true;
                }
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    fn ir(on: bool) -> PodReading {
        PodReading {
            sonar: 6,
            infrared: on,
            tactile: false,
        }
    }

    #[test]
    fn track_speed_follows_table_2() {
        assert_eq!(track_speed(constants::DAC_STOP, 0), 0.0);
        assert!((track_speed(constants::DAC_FULL, 0) - 0.2778).abs() < 1e-9);
        assert!((track_speed(0, constants::DAC_FULL) + 0.2778).abs() < 1e-9);
        // Monotonic.
        let mut last = -1.0;
        for c in constants::DAC_STOP..=constants::DAC_FULL {
            assert!(track_speed(c, 0) >= last);
            last = track_speed(c, 0);
        }
    }

    #[test]
    fn a_clear_command_passes_unchanged() {
        let g = Guard::new(KnownMap::default(), GuardConfig::default());
        let out = g.check(Pose::new(0.0, 0.0, 0.0), 10.0, 30.0);
        assert!(!out.overridden);
        assert_eq!(out.command, calc_motor_value(10.0, 30.0));
    }

    #[test]
    fn driving_into_a_known_box_is_refused() {
        let wall = Shape::Rect(Rect::new(v(0.3, -1.0), v(0.5, 1.0)).unwrap());
        let g = Guard::new(KnownMap::new([&wall], None), GuardConfig::default());
        let pose = Pose::new(0.0, 0.0, 0.0);
        // Full speed ahead would put the nose into the box within 0.6 s.
        assert!(!g.is_clear(pose, calc_motor_value(0.0, 30.0)));
        let out = g.check(pose, 0.0, 30.0);
        assert!(out.overridden);
        assert!(g.is_clear(pose, out.command));
    }

    #[test]
    fn a_pivot_that_sweeps_the_flank_into_a_felt_box_is_replaced() {
        // A detector on the left flank felt something 4 cm from the side.
        // These tracks only drive forward, so a hard right turn pivots
        // about the right track and swings the left flank outwards, into
        // the contact; the hard left turn moves it away.
        let config = GuardConfig {
            infrared_range: 0.1,
            infrared_point: 0.4,
            ..GuardConfig::default()
        };
        let mut g = Guard::new(KnownMap::default(), config);
        let flank = PodMount {
            x: -0.1,
            y: 0.13,
            direction: std::f64::consts::FRAC_PI_2,
            beam_width: 0.5,
            max_range: 2.0,
        };
        let pose = Pose::new(1.0, 1.0, 0.0);
        g.observe(pose, 0.0, &[flank], &[ir(true)]);
        let felt: Vec<Vec2> = g.contacts().collect();
        assert_eq!(felt.len(), 1);
        assert!(felt[0].distance(v(0.9, 1.17)) < 1e-9);
        let pivot_right = calc_motor_value(-85.0, 0.0);
        assert!(!g.is_clear(pose, pivot_right));
        assert!(g.is_clear(pose, calc_motor_value(85.0, 0.0)));
        let out = g.check(pose, -85.0, 0.0);
        assert!(out.overridden);
        assert!(g.is_clear(pose, out.command));
        // Without the contact the pilot's pivot stands.
        g.forget();
        assert!(!g.check(pose, -85.0, 0.0).overridden);
    }

    #[test]
    fn old_contacts_are_forgotten_and_near_ones_merged() {
        let mut g = Guard::new(
            KnownMap::default(),
            GuardConfig {
                memory: 5.0,
                ..GuardConfig::default()
            },
        );
        let mount = PodMount {
            x: 0.15,
            y: 0.0,
            direction: 0.0,
            beam_width: 0.5,
            max_range: 2.0,
        };
        let pose = Pose::new(0.0, 0.0, 0.0);
        g.observe(pose, 0.0, &[mount], &[ir(true)]);
        g.observe(Pose::new(0.005, 0.0, 0.0), 0.2, &[mount], &[ir(true)]);
        assert_eq!(g.contacts().count(), 1);
        g.observe(pose, 10.0, &[mount], &[ir(false)]);
        assert_eq!(g.contacts().count(), 0);
    }

    #[test]
    fn a_felt_contact_reads_on_the_sonars_whose_cone_holds_it() {
        let front = PodMount {
            x: 0.15,
            y: 0.0,
            direction: 0.0,
            beam_width: 30f64.to_radians(),
            max_range: 2.0,
        };
        let left = PodMount {
            direction: std::f64::consts::FRAC_PI_4,
            ..front
        };
        let mut g = Guard::new(KnownMap::default(), GuardConfig::default());
        let pose = Pose::new(0.0, 0.0, 0.0);
        assert_eq!(g.virtual_reading(pose, &front), 0);
        g.observe(pose, 0.0, &[front], &[ir(true)]);
        // 0.35 m ahead of the front pod: table 1's saturated region.
        assert_eq!(g.virtual_reading(pose, &front), 255);
        // Outside the left pod's 30° cone.
        assert_eq!(g.virtual_reading(pose, &left), 0);
        // 0.75 m back along the path it is 1.1 m from the pod: mid-band.
        let back = Pose::new(-0.75, 0.0, 0.0);
        let r = g.virtual_reading(back, &front);
        assert!((120..=150).contains(&r), "{r}");
        // Turned away, the contact leaves the cone.
        assert_eq!(g.virtual_reading(Pose::new(0.0, 0.0, 1.0), &front), 0);
    }

    #[test]
    fn map_readings_hear_a_known_box_with_no_specular_loss() {
        let front = PodMount {
            x: 0.0,
            y: 0.0,
            direction: 0.0,
            beam_width: 30f64.to_radians(),
            max_range: 2.0,
        };
        // A box turned 45° (a diamond) whose corner is 1.0 m ahead: a real
        // sonar hears nothing from its faces; the map reading does.
        let diamond = Shape::Polygon(
            Polygon::new(vec![v(1.0, 0.0), v(1.3, 0.3), v(1.6, 0.0), v(1.3, -0.3)]).unwrap(),
        );
        let map = KnownMap::new([&diamond], None);
        let off = Guard::new(map.clone(), GuardConfig::default());
        assert_eq!(off.virtual_reading(Pose::new(0.0, 0.0, 0.0), &front), 0);
        let on = Guard::new(
            map,
            GuardConfig {
                map_readings: true,
                ..GuardConfig::default()
            },
        );
        let r = on.virtual_reading(Pose::new(0.0, 0.0, 0.0), &front);
        assert!((160..=180).contains(&r), "{r}");
    }

    #[test]
    fn boxed_in_in_front_it_stops_or_backs_off_as_configured() {
        // A wall 2 cm beyond the grown nose and walls close on both
        // flanks: no forward command, not even a pivot, is clear.
        let front = Shape::Rect(Rect::new(v(0.2, -1.0), v(0.4, 1.0)).unwrap());
        let left = Shape::Rect(Rect::new(v(-1.0, 0.18), v(0.2, 0.4)).unwrap());
        let right = Shape::Rect(Rect::new(v(-1.0, -0.4), v(0.2, -0.18)).unwrap());
        let map = KnownMap::new([&front, &left, &right], None);
        let pose = Pose::new(0.0, 0.0, 0.0);
        let stop = Guard::new(map.clone(), GuardConfig::default()).check(pose, 60.0, 0.0);
        assert!(stop.overridden);
        assert_eq!(stop.command, MotorCommand::STOP);
        let config = GuardConfig {
            back_off: true,
            ..GuardConfig::default()
        };
        let back = Guard::new(map, config).check(pose, 60.0, 0.0);
        assert!(back.overridden);
        let c = back.command;
        assert!(c.left_reverse > c.left_forward || c.right_reverse > c.right_forward);
        assert!(motion(c).0 < 0.0, "backs off: {c:?}");
    }

    #[test]
    fn inside_the_margin_it_may_move_off_but_not_closer() {
        // A known wall 1.5 cm from the left flank: inside the 3 cm margin.
        let wall = Shape::Rect(Rect::new(v(-1.0, 0.145), v(1.0, 0.4)).unwrap());
        let g = Guard::new(KnownMap::new([&wall], None), GuardConfig::default());
        let pose = Pose::new(0.0, 0.0, 0.0);
        // Along the wall: allowed (with the grown footprint it was refused,
        // and so was every other command: the robot stopped for good).
        assert!(!g.check(pose, 0.0, 20.0).overridden);
        assert!(g.is_clear(pose, calc_motor_value(0.0, 20.0)));
        // Two centimetres further off, outside the margin, the margin holds:
        // a command that would bring the flank within it is refused.
        let off = Pose::new(0.0, -0.02, 0.0);
        assert!(!g.is_clear(off, calc_motor_value(60.0, 20.0)));
        // Turning right swings the left rear corner towards the wall.
        assert!(g.check(pose, -40.0, 20.0).overridden);
        // A hard left turn swings the left front corner into it: replaced
        // by one that does not (on the spot no pivot is clear: stop).
        let out = g.check(pose, 85.0, 20.0);
        assert!(out.overridden);
        assert_ne!(out.command, calc_motor_value(85.0, 20.0));
        assert_ne!(out.command, MotorCommand::STOP);
        assert_eq!(g.check(pose, 85.0, 0.0).command, MotorCommand::STOP);
    }

    #[test]
    fn walls_are_known() {
        let arena = Rect::new(v(0.0, 0.0), v(5.0, 5.0)).unwrap();
        let g = Guard::new(KnownMap::new([], Some(arena)), GuardConfig::default());
        assert!(!g.is_clear(Pose::new(4.7, 2.5, 0.0), calc_motor_value(0.0, 30.0)));
        assert!(g.is_clear(Pose::new(2.5, 2.5, 0.0), calc_motor_value(0.0, 30.0)));
    }

    #[test]
    fn extra_points_block_a_turn_on_the_spot_that_would_sweep_them() {
        let g = Guard::new(KnownMap::default(), GuardConfig::default());
        let pose = Pose::new(1.0, 1.0, 0.0);
        let on = constants::DAC_STOP + 20;
        let spin = MotorCommand {
            left_forward: constants::DAC_STOP,
            left_reverse: on,
            right_forward: on,
            right_reverse: constants::DAC_STOP,
        };
        // Beside the front-left corner, where a counter-clockwise spin
        // swings the left flank: 0.17 m left of the centre, ahead of it.
        let beside = [v(1.08, 1.17)];
        assert!(g.is_clear(pose, spin));
        assert!(g.is_clear_with(pose, spin, &[]));
        assert!(!g.is_clear_with(pose, spin, &beside));
        // The same point far away changes nothing.
        assert!(g.is_clear_with(pose, spin, &[v(3.0, 3.0)]));
    }
}
