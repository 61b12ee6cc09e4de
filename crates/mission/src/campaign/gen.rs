//! The generators of the scene classes other than `rooms` (which is
//! `scene.rs`, unchanged). Each draws one candidate scene from its class's
//! random stream and returns it if it passes every check ([`finish`]), or
//! `None`, and the caller draws again from the same stream.

use std::f64::consts::PI;

use fuzzynav_geom::{Rect, Segment, ShapeQuery, Vec2};
use fuzzynav_hal::constants::MAX_SPEED;
use fuzzynav_world::Scenario;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::build::{known_path, scene_clearance, way_through, Mover, Spec, CLEARANCE};
use super::scene::{random_piece, shape_gap, wall_gap, Piece, KNOWN_GAP};
use crate::{direction_at, path_length, point_at};

type Rng8 = ChaCha8Rng;

/// Least gap between any two obstacles, and between an obstacle and a
/// wall, in the `open` class, metres: wider than the robot (0.26 m) with
/// room to turn, narrower than `rooms`' 0.9–1 m.
pub const OPEN_GAP: f64 = 0.6;
/// Least distance of an unmapped obstacle from the start and the goal
/// (`open`, `clutter`), metres: room to turn before the first one.
pub const UNMAPPED_CLEAR: f64 = 0.6;
/// Least gap between two obstacles of the `clutter` class, and between
/// one and a wall, metres.
pub const CLUTTER_GAP: f64 = 0.45;
/// The passage an unmapped obstacle leaves on its wider side in a
/// `corridors` scene, at least, metres.
pub const CORRIDOR_PASSAGE: f64 = 0.9;
/// Least distance of the goal from the walls in the `shapes` and `clutter`
/// classes, metres (as in `rooms`): a goal nearer a wall has the front
/// sonar turn the pilot away from it, which would hide what the class
/// measures. `open` keeps goals anywhere, as it promises.
pub const GOAL_WALL: f64 = 1.0;
/// The robot's typical speed along its path, m/s, from which the `moving`
/// class estimates when the robot passes a point: 70 % of the Tag robot's
/// top speed (the pilot slows for turns and obstacles).
pub const TYPICAL_SPEED: f64 = 0.7 * MAX_SPEED;

fn v(p: [f64; 2]) -> Vec2 {
    Vec2::new(p[0], p[1])
}

fn arr(p: Vec2) -> [f64; 2] {
    [p.x, p.y]
}

/// The checks every candidate passes: a valid scenario, start and goal at
/// least [`CLEARANCE`] from everything, a path on the known map, and a way
/// through the true world ([`passable`]). Returns the scenario and its
/// planned path.
pub(super) fn finish(spec: &Spec) -> Option<(Scenario, Vec<Vec2>)> {
    // The cheap checks first: most rejected draws fail one of them.
    if spec.clearance_of(spec.start) < CLEARANCE || spec.clearance_of(spec.goal) < CLEARANCE {
        return None;
    }
    let shapes: Vec<_> = spec
        .known
        .iter()
        .chain(&spec.unmapped)
        .map(Piece::shape)
        .collect();
    if !way_through(spec.size, shapes.iter(), v(spec.start), v(spec.goal)) {
        return None;
    }
    let s = spec.scenario()?;
    if scene_clearance(&s, s.start().position()) < CLEARANCE
        || scene_clearance(&s, s.goal()) < CLEARANCE
    {
        return None;
    }
    let path = known_path(&s)?;
    Some((s, path))
}

/// A point of the arena at least `clear` from the walls and `spec`'s
/// obstacles.
fn free_point(rng: &mut Rng8, spec: &Spec, clear: f64) -> Option<[f64; 2]> {
    let [w, h] = spec.size;
    if w <= 2.0 * clear || h <= 2.0 * clear {
        return None;
    }
    (0..50)
        .map(|_| {
            [
                rng.gen_range(clear..w - clear),
                rng.gen_range(clear..h - clear),
            ]
        })
        .find(|&p| spec.clearance_of(p) >= clear)
}

/// Whether `p` may join `spec`'s obstacles: at least `gap` from each of
/// them, `wall` from the walls, and `clear` from each of `points`.
fn fits(spec: &Spec, p: &Piece, gap: f64, wall: f64, points: &[[f64; 2]], clear: f64) -> bool {
    let shape = p.shape();
    let bb = shape.bounding_box();
    wall_gap(&shape, spec.size[0], spec.size[1]) >= wall
        && points
            .iter()
            .all(|&q| shape.distance_to_point(v(q)) >= clear)
        && spec.known.iter().chain(&spec.unmapped).all(|k| {
            let ks = k.shape();
            // Boxes this far apart hold shapes at least as far apart.
            rect_gap(&bb, &ks.bounding_box()) >= gap || shape_gap(&ks, &shape) >= gap
        })
}

/// `p` moved to centre `c`.
pub(super) fn placed(p: Piece, c: [f64; 2]) -> Piece {
    match p {
        Piece::Rect { size, angle, .. } => Piece::Rect { c, size, angle },
        Piece::Circle { r, .. } => Piece::Circle { c, r },
    }
}

/// `open`: a room 6–10 × 5–8 m, 0–4 known boxes and cylinders, start
/// (any heading) and goal anywhere at least 3 m apart, 1–3 unmapped
/// obstacles, about half of them on the planned path; every gap at least
/// [`OPEN_GAP`].
pub(super) fn open(seed: u64, rng: &mut Rng8) -> Option<Scenario> {
    let size = [rng.gen_range(6.0..10.0), rng.gen_range(5.0..8.0)];
    let mut spec = Spec::new("open", seed, size);
    let n_known = rng.gen_range(0..=4);
    for _ in 0..40 {
        if spec.known.len() >= n_known {
            break;
        }
        let c = [
            rng.gen_range(0.5..size[0] - 0.5),
            rng.gen_range(0.5..size[1] - 0.5),
        ];
        let p = random_piece(rng, c, false);
        if fits(&spec, &p, OPEN_GAP, OPEN_GAP, &[], 0.0) {
            spec.known.push(p);
        }
    }
    // Clear of the grown outlines the planner and the scenario check use.
    let clear = spec.growth() + 0.01;
    spec.start = free_point(rng, &spec, clear)?;
    spec.goal = (0..50)
        .filter_map(|_| free_point(rng, &spec, clear))
        .find(|&g| v(g).distance(v(spec.start)) >= 3.0)?;
    spec.heading_deg = rng.gen_range(-180.0..180.0);
    let (_, path) = finish(&spec)?;
    let length = path_length(&path);
    let n_unmapped = rng.gen_range(1..=3);
    let ends = [spec.start, spec.goal];
    for _ in 0..40 {
        if spec.unmapped.len() >= n_unmapped {
            break;
        }
        let c = if length > 2.0 && rng.gen_bool(0.5) {
            let s = rng.gen_range(1.0..length - 1.0);
            let off = rng.gen_range(-0.2..0.2);
            arr(point_at(&path, s) + direction_at(&path, s).perp() * off)
        } else {
            [
                rng.gen_range(0.3..size[0] - 0.3),
                rng.gen_range(0.3..size[1] - 0.3),
            ]
        };
        let p = random_piece(rng, c, true);
        if fits(&spec, &p, OPEN_GAP, OPEN_GAP, &ends, UNMAPPED_CLEAR) {
            spec.unmapped.push(p);
        }
    }
    finish(&spec).map(|(s, _)| s)
}

/// The unit vector of compass direction `d` (0 east, 1 north, 2 west, 3
/// south), exact.
pub(super) fn compass(d: u8) -> Vec2 {
    match d % 4 {
        0 => Vec2::new(1.0, 0.0),
        1 => Vec2::new(0.0, 1.0),
        2 => Vec2::new(-1.0, 0.0),
        _ => Vec2::new(0.0, -1.0),
    }
}

/// Rounded to 2 cm, so every wall edge lies on a 1 cm grid and prints
/// exactly.
pub(super) fn snap(x: f64) -> f64 {
    (x / 0.02).round() * 0.02
}

pub(super) fn rect_gap(a: &Rect, b: &Rect) -> f64 {
    (a.min.x - b.max.x)
        .max(b.min.x - a.max.x)
        .max(a.min.y - b.max.y)
        .max(b.min.y - a.max.y)
}

/// `corridors`: a corridor 0.6–3 m wide of 2–4 straight legs (2–6 m)
/// joined by right-angle bends, everything else of the arena solid
/// (known rectangles) but for one end, which runs into the arena wall;
/// start at one end heading along it, goal at the far end. In corridors 1.5 m or wider, six in ten get an unmapped obstacle
/// on a leg, away from the bends, with at least [`CORRIDOR_PASSAGE`] on
/// its wider side. The planner's margin is 5 cm (not 10 cm: a 0.6 m
/// corridor would be closed) and its merge gap 5 cm.
pub(super) fn corridors(seed: u64, rng: &mut Rng8) -> Option<Scenario> {
    let width = snap(rng.gen_range(0.6..3.0f64)).max(0.6);
    let half = width / 2.0;
    let legs = rng.gen_range(2..=4usize);
    let first: u8 = rng.gen_range(0..4);
    let mut dirs = vec![first];
    let mut pts = vec![Vec2::ZERO];
    for i in 0..legs {
        if i > 0 {
            let turn = if rng.gen_bool(0.5) { 1 } else { 3 };
            dirs.push((dirs[i - 1] + turn) % 4);
        }
        let lo = (width + 1.0).max(2.0);
        let len = snap(rng.gen_range(lo..lo.max(6.0) + 0.01));
        let last = pts[pts.len() - 1];
        pts.push(last + compass(dirs[i]) * len);
    }
    let (rects, shift, size) = corridor_arena(&pts, &dirs, half)?;
    let mut spec = Spec::new("corridors", seed, size);
    spec.margin = 0.05;
    spec.merge_gap = Some(0.05);
    let moved: Vec<Rect> = rects
        .iter()
        .map(|r| Rect::from_corners(r.min + shift, r.max + shift))
        .collect();
    spec.known = solid_fill(size, &moved);
    spec.start = arr(pts[0] + shift);
    spec.heading_deg = f64::from(first) * 90.0;
    spec.goal = arr(pts[legs] + shift);
    if width >= 1.5 && rng.gen_bool(0.6) {
        let k = rng.gen_range(0..legs);
        let along = compass(dirs[k]);
        let len = pts[k].distance(pts[k + 1]);
        let p = random_piece(rng, [0.0, 0.0], true);
        let bb = p.shape().bounding_box();
        // Its half extent across the leg.
        let e = if along.x != 0.0 {
            bb.height() / 2.0
        } else {
            bb.width() / 2.0
        };
        let room = half - e - 0.05;
        // Strictly longer: 1.3 m clear of both ends leaves a range to draw from.
        if len > 2.6 && room > 0.0 {
            let s = rng.gen_range(1.3..len - 1.3);
            let off = rng.gen_range(-room..room);
            if half - e + off.abs() >= CORRIDOR_PASSAGE {
                let c = pts[k] + shift + along * s + along.perp() * off;
                spec.unmapped.push(placed(p, arr(c)));
            }
        }
    }
    finish(&spec).map(|(s, _)| s)
}

/// The walls of a corridor of legs `pts` (headed `dirs`, half width
/// `half`) and where it sits in its arena: the legs' rectangles, the
/// shift that puts them in the arena and the arena's size. `None` when the
/// corridor touches itself away from its bends or neither end runs into a
/// side of its bounding box. The configuration space keeps no holes:
/// solid all round the corridor would merge into one grown obstacle with
/// the corridor inside it. So one end of the corridor (the start's, else
/// the goal's) must run into the arena wall, which then closes it; the
/// other sides keep 0.3 m of solid between the corridor and the walls.
pub(super) fn corridor_arena(
    pts: &[Vec2],
    dirs: &[u8],
    half: f64,
) -> Option<(Vec<Rect>, Vec2, [f64; 2])> {
    let legs = pts.len() - 1;
    let rects: Vec<Rect> = pts
        .windows(2)
        .map(|p| {
            let r = Rect::from_corners(p[0], p[1]);
            Rect::from_corners(r.min - Vec2::new(half, half), r.max + Vec2::new(half, half))
        })
        .collect();
    // The corridor touches itself only at its bends.
    for i in 0..legs {
        for j in i + 2..legs {
            if rect_gap(&rects[i], &rects[j]) < 0.6 {
                return None;
            }
        }
    }
    let bb = rects.iter().skip(1).fold(rects[0], |a, r| a.union(r));
    let end_side = |p: Vec2, d: Vec2| {
        // Which side of the box the corridor's end beyond `p`, looking
        // along `d`, lies on, if it lies on one: 0 west, 1 east, 2 south, 3 north.
        let e = p + d * half;
        let on = |a: f64, b: f64| (a - b).abs() < 1e-9;
        match (d.x, d.y) {
            (x, _) if x < 0.0 && on(e.x, bb.min.x) => Some(0),
            (x, _) if x > 0.0 && on(e.x, bb.max.x) => Some(1),
            (_, y) if y < 0.0 && on(e.y, bb.min.y) => Some(2),
            (_, y) if y > 0.0 && on(e.y, bb.max.y) => Some(3),
            _ => None,
        }
    };
    let open_side = end_side(pts[0], compass(dirs[0]) * -1.0)
        .or_else(|| end_side(pts[legs], compass(dirs[legs - 1])))?;
    let mut pad = [0.3; 4];
    pad[open_side] = 0.0;
    let shift = Vec2::new(pad[0], pad[2]) - bb.min;
    let size = [bb.width() + pad[0] + pad[1], bb.height() + pad[2] + pad[3]];
    Some((rects, shift, size))
}

/// Everything of the arena `[0, w] × [0, h]` outside the `open` rectangles,
/// as rectangles: the cells between every edge coordinate, merged along
/// each row.
pub(super) fn solid_fill(size: [f64; 2], open: &[Rect]) -> Vec<Piece> {
    let mut xs = vec![0.0, size[0]];
    let mut ys = vec![0.0, size[1]];
    for r in open {
        xs.extend([r.min.x, r.max.x]);
        ys.extend([r.min.y, r.max.y]);
    }
    let clean = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
    };
    clean(&mut xs);
    clean(&mut ys);
    let mut out = Vec::new();
    for y in ys.windows(2) {
        let mut run: Option<f64> = None;
        for (i, x) in xs.windows(2).enumerate() {
            let c = Vec2::new((x[0] + x[1]) / 2.0, (y[0] + y[1]) / 2.0);
            let solid = !open.iter().any(|r| r.contains(c));
            if solid && run.is_none() {
                run = Some(x[0]);
            }
            let last = i + 2 == xs.len();
            if let Some(x0) = run {
                if !solid || last {
                    let x1 = if solid { x[1] } else { x[0] };
                    out.push(Piece::Rect {
                        c: [(x0 + x1) / 2.0, (y[0] + y[1]) / 2.0],
                        size: [x1 - x0, y[1] - y[0]],
                        angle: 0.0,
                    });
                    run = None;
                }
            }
        }
    }
    out
}

/// An L (two rectangles) or a U (three) centred near `c`, 1–2.5 m arms
/// and base, 0.15–0.3 m thick; half the Us open towards `facing` (an
/// angle, radians: the start), the other shapes turned at random.
fn l_or_u(rng: &mut Rng8, c: Vec2, facing: f64) -> Vec<Piece> {
    let u = rng.gen_bool(0.5);
    let arm = rng.gen_range(1.0..2.5);
    let base = rng.gen_range(1.0..2.5);
    let t = rng.gen_range(0.15..0.3);
    let phi = if u && rng.gen_bool(0.5) {
        facing
    } else {
        rng.gen_range(-PI..PI)
    };
    let side = base / 2.0 - t / 2.0;
    // Local frame: the base along y at x = 0, the arms along +x (the U's
    // mouth faces +x); shifted so the shape's middle lies on `c`.
    let mut local = vec![([0.0, 0.0], [t, base]), ([arm / 2.0, side], [arm, t])];
    if u {
        local.push(([arm / 2.0, -side], [arm, t]));
    }
    local
        .into_iter()
        .map(|(lc, size)| {
            let p = c + Vec2::new(lc[0] - arm / 2.0, lc[1]).rotated(phi);
            Piece::Rect {
                c: arr(p),
                size,
                angle: phi.to_degrees(),
            }
        })
        .collect()
}

/// `shapes`: a room 8–11 × 6–9 m, start (any heading, 0.5 m from the
/// walls) and goal ([`GOAL_WALL`] from the walls) at least 5 m apart, 1–2 L- or U-shaped known obstacles on the way between them
/// (at least [`KNOWN_GAP`] from the walls and each other, 0.8 m from the
/// start and the goal).
pub(super) fn shapes(seed: u64, rng: &mut Rng8) -> Option<Scenario> {
    let size = [rng.gen_range(8.0..11.0), rng.gen_range(6.0..9.0)];
    let mut spec = Spec::new("shapes", seed, size);
    spec.start = free_point(rng, &spec, 0.5)?;
    spec.goal = (0..50)
        .filter_map(|_| free_point(rng, &spec, GOAL_WALL))
        .find(|&g| v(g).distance(v(spec.start)) >= 5.0)?;
    spec.heading_deg = rng.gen_range(-180.0..180.0);
    let (a, b) = (v(spec.start), v(spec.goal));
    let across = (b - a).normalized()?.perp();
    let facing = (a - b).angle();
    let n = rng.gen_range(1..=2);
    let ends = [spec.start, spec.goal];
    for k in 0..n {
        let t_range = match (n, k) {
            (1, _) => 0.35..0.65,
            (_, 0) => 0.25..0.45,
            _ => 0.55..0.75,
        };
        for _ in 0..30 {
            let c = a.lerp(b, rng.gen_range(t_range.clone())) + across * rng.gen_range(-0.5..0.5);
            let pieces = l_or_u(rng, c, facing);
            let ok = pieces.iter().all(|p| {
                let s = p.shape();
                wall_gap(&s, size[0], size[1]) >= KNOWN_GAP
                    && spec
                        .known
                        .iter()
                        .all(|k| shape_gap(&k.shape(), &s) >= KNOWN_GAP)
                    && ends.iter().all(|&q| s.distance_to_point(v(q)) >= 0.8)
            });
            if ok {
                spec.known.extend(pieces);
                break;
            }
        }
    }
    if spec.known.is_empty() {
        return None;
    }
    finish(&spec).map(|(s, _)| s)
}

/// `clutter`: a room 7–10 × 5–8 m, start on the west side heading within
/// 45° of the goal, goal on the east side ([`GOAL_WALL`] from the walls), and 10–60 small unmapped boxes
/// (0.1–0.4 m) and cylinders (r 0.05–0.2 m), at least [`CLUTTER_GAP`]
/// apart and from the walls and [`UNMAPPED_CLEAR`] from start and goal;
/// the map is empty.
pub(super) fn clutter(seed: u64, rng: &mut Rng8) -> Option<Scenario> {
    let size = [rng.gen_range(7.0..10.0), rng.gen_range(5.0..8.0)];
    let [w, h] = size;
    let mut spec = Spec::new("clutter", seed, size);
    spec.start = [rng.gen_range(0.6..1.5), rng.gen_range(0.6..h - 0.6)];
    spec.goal = [
        rng.gen_range(w - 1.8..w - GOAL_WALL),
        rng.gen_range(GOAL_WALL..h - GOAL_WALL),
    ];
    let toward = (v(spec.goal) - v(spec.start)).angle().to_degrees();
    spec.heading_deg = toward + rng.gen_range(-45.0..45.0);
    let n = rng.gen_range(10..=60usize);
    let ends = [spec.start, spec.goal];
    for _ in 0..n * 30 {
        if spec.unmapped.len() >= n {
            break;
        }
        let c = [rng.gen_range(0.2..w - 0.2), rng.gen_range(0.2..h - 0.2)];
        let p = if rng.gen_bool(0.5) {
            Piece::Circle {
                c,
                r: rng.gen_range(0.05..0.2),
            }
        } else {
            Piece::Rect {
                c,
                size: [rng.gen_range(0.1..0.4), rng.gen_range(0.1..0.4)],
                angle: rng.gen_range(0.0..90.0),
            }
        };
        if fits(&spec, &p, CLUTTER_GAP, CLUTTER_GAP, &ends, UNMAPPED_CLEAR) {
            spec.unmapped.push(p);
        }
    }
    if spec.unmapped.len() < 10 {
        return None;
    }
    finish(&spec).map(|(s, _)| s)
}

/// `moving`: a room 7–10 × 5–7.5 m as in `rooms` (start west heading
/// east, goal east), 0–3 known obstacles, and 1–3 moving discs (r 0.12–
/// 0.25 m) pacing back and forth on a straight beat across the planned
/// path, timed to cross it when the robot, at [`TYPICAL_SPEED`] along the
/// path, gets there (crossings at least 1.5 m apart along the path; beats
/// clear of known obstacles and walls, and of the start and the goal).
pub(super) fn moving(seed: u64, rng: &mut Rng8) -> Option<Scenario> {
    let size = [rng.gen_range(7.0..10.0), rng.gen_range(5.0..7.5)];
    let [w, h] = size;
    let mut spec = Spec::new("moving", seed, size);
    spec.start = [1.0, rng.gen_range(1.0..h - 1.0)];
    spec.goal = [w - 1.0, rng.gen_range(1.0..h - 1.0)];
    let ends = [spec.start, spec.goal];
    let n_known = rng.gen_range(0..=3);
    for _ in 0..40 {
        if spec.known.len() >= n_known {
            break;
        }
        let c = [rng.gen_range(1.0..w - 1.0), rng.gen_range(0.8..h - 0.8)];
        let p = random_piece(rng, c, false);
        if fits(&spec, &p, KNOWN_GAP, KNOWN_GAP, &ends, 0.9) {
            spec.known.push(p);
        }
    }
    let (_, path) = finish(&spec)?;
    let length = path_length(&path);
    if length < 4.0 {
        return None;
    }
    let n = rng.gen_range(1..=3);
    let mut used: Vec<f64> = Vec::new();
    let known: Vec<_> = spec.known.iter().map(Piece::shape).collect();
    for _ in 0..30 {
        if spec.moving.len() >= n {
            break;
        }
        let s = rng.gen_range(1.5..length - 1.5);
        if used.iter().any(|&u| (u - s).abs() < 1.5) {
            continue;
        }
        let cross = point_at(&path, s);
        let sign = if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
        let d = direction_at(&path, s)
            .perp()
            .rotated(rng.gen_range(-40f64..40.0).to_radians())
            * sign;
        let r = rng.gen_range(0.12..0.25);
        let a = rng.gen_range(0.8..2.5);
        // It passes the crossing at a/v, 3a/v, 5a/v, …: the pass nearest
        // the robot's time at a speed near the drawn one.
        let t_robot = s / TYPICAL_SPEED;
        let want = rng.gen_range(0.08..0.3);
        let k = ((want * t_robot / a - 1.0) / 2.0).round().max(0.0);
        let speed = (2.0 * k + 1.0) * a / t_robot;
        if !(0.05..=0.4).contains(&speed) {
            continue;
        }
        let (from, to) = (cross - d * a, cross + d * a);
        let inside = |p: Vec2| {
            let m = r + 0.05;
            p.x >= m && p.y >= m && p.x <= w - m && p.y <= h - m
        };
        let beat = Segment::new(from, to);
        let clear_of_known = (0..=20).all(|i| {
            let p = from.lerp(to, f64::from(i) / 20.0);
            known.iter().all(|k| k.distance_to_point(p) >= r + 0.05)
        });
        let clear_of_ends = ends
            .iter()
            .all(|&q| beat.distance_to_point(v(q)) >= r + CLEARANCE + 0.3);
        if inside(from) && inside(to) && clear_of_known && clear_of_ends {
            used.push(s);
            spec.moving.push(Mover {
                c: arr(from),
                r,
                to: arr(to),
                speed,
            });
        }
    }
    if spec.moving.is_empty() {
        return None;
    }
    finish(&spec).map(|(s, _)| s)
}

/// Columns and rows of a `barn` field.
const BARN_CELLS: usize = 30;

/// `barn`: a BARN-like course for the Tag robot. Cylinders of one radius
/// r (0.045–0.075 m: BARN's 0.075 m scaled by s = r / 0.075, between
/// 0.6 — the Tag robot's width in the Jackal's proportion to the gaps —
/// and 1) on a 30 × 30 grid of pitch 2r (neighbours touch), filled by a
/// cellular automaton as BARN's are: half the fields scattered (random
/// fill 8–25 %, no smoothing), half clumped (fill 40–55 %, 1–3 smoothing
/// passes: a cell fills with more than 4 of its 8 neighbours filled and
/// empties with fewer than 4); at least 40 cylinders. The arena is the field's width, its walls
/// the pen; start 2.2·s m south of the field heading north, goal 3.5·s m
/// north of it (BARN's proportions) with 1.5 m of floor beyond. The cylinders are unmapped (BARN's
/// robot has no map); a field with no way through for the robot is drawn
/// again.
pub(super) fn barn(seed: u64, rng: &mut Rng8) -> Option<Scenario> {
    let n = BARN_CELLS;
    let r = (rng.gen_range(0.045..0.075f64) * 1000.0).round() / 1000.0;
    let scale = r / 0.075;
    let pitch = 2.0 * r;
    // Scattered fields (no smoothing, sparse fill) and clumped ones (denser
    // fill, smoothed), half each.
    let (fill, passes) = if rng.gen_bool(0.5) {
        (rng.gen_range(0.08..0.25), 0)
    } else {
        (rng.gen_range(0.40..0.55), rng.gen_range(1..=3))
    };
    let mut grid: Vec<bool> = (0..n * n).map(|_| rng.gen_bool(fill)).collect();
    for _ in 0..passes {
        let next: Vec<bool> = (0..n * n)
            .map(|k| {
                let (i, j) = ((k % n) as isize, (k / n) as isize);
                let mut count = 0;
                for dj in -1..=1isize {
                    for di in -1..=1isize {
                        let (a, b) = (i + di, j + dj);
                        if (di, dj) != (0, 0)
                            && a >= 0
                            && b >= 0
                            && a < n as isize
                            && b < n as isize
                            && grid[b as usize * n + a as usize]
                        {
                            count += 1;
                        }
                    }
                }
                match count {
                    c if c > 4 => true,
                    c if c < 4 => false,
                    _ => grid[k],
                }
            })
            .collect();
        grid = next;
    }
    let width = n as f64 * pitch;
    let start_y = 0.6;
    let y0 = start_y + 2.2 * scale;
    let top = y0 + n as f64 * pitch;
    let goal_y = top + 3.5 * scale;
    // Open floor beyond the goal, as in BARN: a goal near the north wall
    // would have the pilot's front sonar turn it away from the goal.
    let mut spec = Spec::new("barn", seed, [width, goal_y + BARN_BEYOND]);
    spec.start = [width / 2.0, start_y];
    spec.heading_deg = 90.0;
    spec.goal = [width / 2.0, goal_y];
    for (k, _) in grid.iter().enumerate().filter(|(_, &f)| f) {
        let (i, j) = (k % n, k / n);
        spec.unmapped.push(Piece::Circle {
            c: [(i as f64 + 0.5) * pitch, y0 + (j as f64 + 0.5) * pitch],
            r,
        });
    }
    if spec.unmapped.len() < BARN_LEAST {
        return None;
    }
    finish(&spec).map(|(s, _)| s)
}

/// Floor beyond a `barn` goal, metres.
const BARN_BEYOND: f64 = 1.5;

/// Fewest cylinders of a `barn` field (a sparser draw is drawn again).
const BARN_LEAST: usize = 40;
