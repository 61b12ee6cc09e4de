//! The `long` class: missions where dead-reckoning drift matters (issue
//! 18). A long corridor — 40–80 m of planned path — of many straight legs
//! joined by right-angle bends, several unmapped obstacles to detour round,
//! and the simulator's track slip and speed noise on.
//!
//! **Slip.** The thesis gives no figure, only that odometry "is prone to"
//! wheel slippage and the encoders' finite resolution, and that "very small
//! errors will still accumulate and eventually render the systems useless"
//! (ch. 3 §2). A skid-steered tracked vehicle turns by slipping, so we take
//! modest, commonly reported values for rubber tracks on a hard floor:
//! 2 % of track travel lost on average ([`LONG_SLIP`], the encoders ride on
//! the tracks and count it), with a standard deviation of 5 % per 10 ms
//! physics step and track ([`LONG_SLIP_NOISE`]: about 1.1 % per 200 ms
//! cycle, a heading random walk of about 0.5° per metre), and 5 %
//! speed noise ([`LONG_SPEED_NOISE`]). Over 60 m that is about 1.2 m of
//! distance overestimated and a few degrees of heading — the drift the
//! issue's blocked corridor showed after 24 m.

use fuzzynav_geom::{Rect, ShapeQuery, Vec2};
use fuzzynav_world::Scenario;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::build::Spec;
use super::gen::{compass, corridor_arena, finish, placed, snap, solid_fill};
use super::scene::random_piece;
use crate::path_length;

/// Mean fraction of track travel lost to slip in `long` scenes.
pub const LONG_SLIP: f64 = 0.02;
/// Standard deviation of the slip fraction per physics step and track.
pub const LONG_SLIP_NOISE: f64 = 0.05;
/// Relative standard deviation of the track speeds.
pub const LONG_SPEED_NOISE: f64 = 0.05;
/// The passage an unmapped obstacle leaves on its wider side in a `long`
/// scene, at least, metres (wider than `corridors`:
/// this class measures drift, not squeezing past).
pub const LONG_PASSAGE: f64 = 1.4;
/// Shortest and longest planned path of a `long` scene, metres.
pub const LONG_PATH: (f64, f64) = (40.0, 80.0);

/// `long`: a corridor 2–2.8 m wide of straight legs 3–9 m long joined by
/// right-angle bends until the path is 40–80 m, everything else of the
/// arena solid (known rectangles) but for one end, which runs into the
/// arena wall; start at one end heading along it, goal at the other; 2–4
/// unmapped obstacles on legs at least 4 m long, 2 m from their ends,
/// pushed towards one wall, each leaving at least [`LONG_PASSAGE`] on its
/// wider side; slip and speed noise on. The
/// planner's margin is 0.2 m (the corridors are wide, and a path that
/// cuts the bends close lets a few centimetres of drift put the robot's
/// estimate against a wall, where the footprint guard stops it).
pub(super) fn long(seed: u64, rng: &mut ChaCha8Rng) -> Option<Scenario> {
    let width = snap(rng.gen_range(2.0..2.8f64));
    let half = width / 2.0;
    let target = rng.gen_range(LONG_PATH.0 + 2.0..LONG_PATH.1 - 2.0);
    let first: u8 = rng.gen_range(0..4);
    let mut dirs = vec![first];
    let mut pts = vec![Vec2::ZERO];
    let mut total = 0.0;
    while total < target {
        if dirs.len() > 16 {
            return None;
        }
        let i = pts.len() - 1;
        if i > 0 {
            let turn = if rng.gen_bool(0.5) { 1 } else { 3 };
            dirs.push((dirs[i - 1] + turn) % 4);
        }
        let len = snap(rng.gen_range(3.0..9.0));
        let last = pts[i];
        pts.push(last + compass(dirs[i]) * len);
        total += len;
    }
    let legs = pts.len() - 1;
    let (rects, shift, size) = corridor_arena(&pts, &dirs, half)?;
    let mut spec = Spec::new("long", seed, size);
    spec.margin = 0.2;
    spec.slip = Some([LONG_SLIP, LONG_SLIP_NOISE, LONG_SPEED_NOISE]);
    let moved: Vec<Rect> = rects
        .iter()
        .map(|r| Rect::from_corners(r.min + shift, r.max + shift))
        .collect();
    spec.known = solid_fill(size, &moved);
    spec.start = [pts[0].x + shift.x, pts[0].y + shift.y];
    spec.heading_deg = f64::from(first) * 90.0;
    spec.goal = [pts[legs].x + shift.x, pts[legs].y + shift.y];
    // Unmapped obstacles: on legs long enough to hold one 1.3 m clear of
    // both ends, drawn until 2–4 are placed.
    let wanted = rng.gen_range(2..=4usize);
    let mut used = vec![false; legs];
    for _ in 0..4 * legs {
        if spec.unmapped.len() >= wanted {
            break;
        }
        let k = rng.gen_range(0..legs);
        let len = pts[k].distance(pts[k + 1]);
        if used[k] || len <= 4.0 {
            continue;
        }
        let along = compass(dirs[k]);
        let p = random_piece(rng, [0.0, 0.0], true);
        let pb = p.shape().bounding_box();
        let e = if along.x != 0.0 {
            pb.height() / 2.0
        } else {
            pb.width() / 2.0
        };
        let room = half - e - 0.05;
        if room <= 0.0 {
            continue;
        }
        let s = rng.gen_range(2.0..len - 2.0);
        // Towards one wall, leaving the robot a wide way round the other side.
        let off = rng.gen_range(0.4 * room..room) * if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
        if half - e + off.abs() >= LONG_PASSAGE {
            let c = pts[k] + shift + along * s + along.perp() * off;
            spec.unmapped.push(placed(p, [c.x, c.y]));
            used[k] = true;
        }
    }
    if spec.unmapped.len() < 2 {
        return None;
    }
    let (scenario, path) = finish(&spec)?;
    let length = path_length(&path);
    (LONG_PATH.0..=LONG_PATH.1)
        .contains(&length)
        .then_some(scenario)
}
