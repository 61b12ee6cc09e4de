//! Keeping a planned path clear of the obstacles where there is room.
//!
//! A shortest path (the visibility planner's, a grid path after
//! shortcutting) touches the grown obstacles at every corner it turns, and
//! where the adaptive margin gave way in a narrow passage it runs along one
//! side of the passage with all the spare room on the other. The pilot does
//! not follow a path exactly: it switches segments 0.2 m before a way-point
//! and these forward-only tracks turn about one track, so the robot cuts
//! each corner and swings its outer corners wide. On the BARN courses
//! that took a cylinder with a corner just past a narrow exit, where the
//! margin was nearly zero.
//!
//! [`keep_clear`] moves each interior way-point away from the obstacles,
//! up to `target` of clearance from the grown outlines (and to the middle
//! of a passage narrower than that), as the external force of an elastic
//! band does — but with hard rules, so it never makes the path worse:
//!
//! * a move is kept only if it raises the way-point's own clearance;
//! * both segments it touches stay free in the space, and the least
//!   clearance along each (capped at `target`) does not drop;
//! * the path may grow by at most [`MAX_STRETCH`] of its length;
//! * the path's turning at the way-point and its neighbours may grow by at
//!   most [`TURN_PER_METRE`] radians per metre moved: pushed sideways out
//!   of the mouth of a narrow gap, a way-point would otherwise leave a
//!   zig-zag into the gap that the pilot cannot follow (seen on BARN).
//!
//! The turning rule is what most often ends the push: round the corners of
//! a box, whose moves tilt the leg between them, a way-point stops a few
//! centimetres off the corner rather than at `target`; round the many
//! vertices of a grown cylinder it goes further.
//!
//! The start and the goal never move. The stretch of a segment within
//! `target` of a way-point still nearer than `target` to the obstacles is
//! left to that way-point's own rule, so the least clearance of the whole
//! path does not fall to within the sampling (checked on every shared BARN
//! world, `tests/barn.rs`); where the planner's margin was already
//! generous nothing changes at all.

use crate::space::PlanSpace;
use fuzzynav_geom::Vec2;

/// The most a path may lengthen while it is pushed clear, as a fraction of
/// its length: the pilot should gain room, not a detour.
pub const MAX_STRETCH: f64 = 0.05;

/// How much a move may add to the turning of the path at the way-point
/// moved and its two neighbours, radians per metre moved.
pub const TURN_PER_METRE: f64 = 2.0;

/// The smallest step a way-point is moved by, metres; finer moves are not
/// worth a segment check.
const FINEST_STEP: f64 = 0.004;

/// Passes over the way-points at one step size.
const PASSES: usize = 3;

/// Step along a segment when its least clearance is measured, at least
/// (clearance is 1-Lipschitz, so the walk jumps where the clearance is
/// large), metres.
const SAMPLE: f64 = 0.005;

/// Directions tried for a move, relative to the way the clearance grows
/// (radians): straight up the slope first, then off it on either side.
const TURNS: [f64; 5] = [0.0, 0.5, -0.5, 1.1, -1.1];

/// The least clearance along `a`–`b`, capped at `cap` (exact to within
/// [`SAMPLE`]: points nearer a sample than its clearance above the running
/// minimum cannot lower it).
pub fn segment_clearance(space: &PlanSpace, a: Vec2, b: Vec2, cap: f64) -> f64 {
    stretch_clearance(space, a, b, cap, 0.0, 0.0)
}

/// The least clearance along `a`–`b` less `skip_a` metres at `a`'s end and
/// `skip_b` at `b`'s, capped at `cap` (`cap` when nothing is left).
fn stretch_clearance(
    space: &PlanSpace,
    a: Vec2,
    b: Vec2,
    cap: f64,
    skip_a: f64,
    skip_b: f64,
) -> f64 {
    let len = a.distance(b);
    let end = len - skip_b;
    if end < skip_a || len == 0.0 {
        return if skip_a + skip_b > 0.0 {
            cap
        } else {
            cap.min(space.clearance(a))
        };
    }
    let at = |t: f64| space.clearance(a.lerp(b, t / len));
    let mut least = cap.min(at(end));
    let mut t = skip_a;
    while t < end {
        let c = at(t);
        least = least.min(c);
        t += (c - least).max(SAMPLE);
    }
    least
}

/// How much of a segment's end at way-point `p` its own clearance governs:
/// a way-point nearer the obstacles than `target` lifts the segment's
/// clearance near it only by moving, so that stretch is left to the
/// way-point's own rule.
fn end_skip(space: &PlanSpace, p: Vec2, target: f64, fixed: bool) -> f64 {
    if fixed || space.clearance(p) >= target {
        0.0
    } else {
        target
    }
}

/// The direction in which the clearance at `p` grows fastest (a unit
/// vector), or `None` where it is flat.
fn uphill(space: &PlanSpace, p: Vec2) -> Option<Vec2> {
    const H: f64 = 1e-4;
    let dx = space.clearance(p + Vec2::new(H, 0.0)) - space.clearance(p - Vec2::new(H, 0.0));
    let dy = space.clearance(p + Vec2::new(0.0, H)) - space.clearance(p - Vec2::new(0.0, H));
    let g = Vec2::new(dx, dy);
    let n = g.length();
    (n > 1e-9).then(|| g * (1.0 / n))
}

/// The turn the path makes at `b` (radians, 0 … π), 0 where a leg has no
/// length.
fn turn_at(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    let (u, w) = (b - a, c - b);
    if u.length() == 0.0 || w.length() == 0.0 {
        return 0.0;
    }
    (u.x * w.y - u.y * w.x).atan2(u.dot(w)).abs()
}

/// The path's turning at way-points `k - 1`, `k` and `k + 1` with
/// way-point `k` at `q` (ends, which do not turn, count nothing).
fn turning_near(pts: &[Vec2], k: usize, q: Vec2) -> f64 {
    let at = |i: usize| if i == k { q } else { pts[i] };
    (k.saturating_sub(1).max(1)..=(k + 1).min(pts.len() - 2))
        .map(|i| turn_at(at(i - 1), at(i), at(i + 1)))
        .sum()
}

fn rotate(v: Vec2, angle: f64) -> Vec2 {
    let (s, c) = angle.sin_cos();
    Vec2::new(v.x * c - v.y * s, v.x * s + v.y * c)
}

/// Push the interior way-points of `points` away from the obstacles of
/// `space`, up to `target` metres of clearance from the grown outlines
/// (see the module docs for the rules that make this safe). Returns the
/// path unchanged when `target` is not positive or there is no interior
/// way-point; every segment of the result is free wherever every segment
/// of `points` was.
pub fn keep_clear(space: &PlanSpace, points: &[Vec2], target: f64) -> Vec<Vec2> {
    let mut pts = points.to_vec();
    if !(target > 0.0 && target.is_finite()) || pts.len() <= 2 {
        return pts;
    }
    let original: f64 = crate::path::polyline_length(&pts);
    let budget = original * (1.0 + MAX_STRETCH);
    let mut length = original;
    let n = pts.len();
    let mut step = target / 2.0;
    while step >= FINEST_STEP {
        for _ in 0..PASSES {
            let mut moved = false;
            for k in 1..n - 1 {
                let (a, p, c) = (pts[k - 1], pts[k], pts[k + 1]);
                let here = space.clearance(p).min(target);
                if here >= target {
                    continue;
                }
                let Some(up) = uphill(space, p) else {
                    continue;
                };
                let skip_a = end_skip(space, a, target, k == 1);
                let skip_c = end_skip(space, c, target, k + 2 == n);
                let floor = |from: Vec2, q: Vec2, to: Vec2| {
                    (
                        stretch_clearance(space, from, q, target, skip_a, target),
                        stretch_clearance(space, q, to, target, target, skip_c),
                    )
                };
                let (floor_in, floor_out) = floor(a, p, c);
                let old_legs = a.distance(p) + p.distance(c);
                let turning = turning_near(&pts, k, p) + TURN_PER_METRE * step;
                for turn in TURNS {
                    let q = p + rotate(up, turn) * step;
                    if space.clearance(q).min(target) <= here + 1e-9 {
                        continue;
                    }
                    let new_length = length - old_legs + a.distance(q) + q.distance(c);
                    if new_length > budget || turning_near(&pts, k, q) > turning {
                        continue;
                    }
                    if !(space.is_point_free(q)
                        && space.is_segment_free(a, q)
                        && space.is_segment_free(q, c))
                    {
                        continue;
                    }
                    let (new_in, new_out) = floor(a, q, c);
                    if new_in < floor_in - 1e-9 || new_out < floor_out - 1e-9 {
                        continue;
                    }
                    pts[k] = q;
                    length = new_length;
                    moved = true;
                    break;
                }
            }
            if !moved {
                break;
            }
        }
        step /= 2.0;
    }
    pts
}

#[cfg(test)]
mod tests {
    use super::*;
    use fuzzynav_geom::{Polygon, Rect};

    fn square(x: f64, y: f64, s: f64) -> Polygon {
        Polygon::new(vec![
            Vec2::new(x, y),
            Vec2::new(x + s, y),
            Vec2::new(x + s, y + s),
            Vec2::new(x, y + s),
        ])
        .unwrap()
    }

    fn least_clearance(space: &PlanSpace, pts: &[Vec2]) -> f64 {
        pts.windows(2)
            .map(|w| segment_clearance(space, w[0], w[1], f64::INFINITY))
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn segment_clearance_finds_the_narrowest_point() {
        let bounds = Rect::new(Vec2::new(0.0, 0.0), Vec2::new(10.0, 10.0)).unwrap();
        let s = PlanSpace::new(vec![square(4.0, 4.0, 2.0)], vec![], bounds);
        // Passing 0.3 m above the square's top edge (y = 6).
        let c = segment_clearance(&s, Vec2::new(1.0, 6.3), Vec2::new(9.0, 6.3), 10.0);
        assert!((c - 0.3).abs() < SAMPLE, "{c}");
        // The cap holds, and a segment touching the square has none.
        assert_eq!(
            segment_clearance(&s, Vec2::new(1.0, 6.3), Vec2::new(9.0, 6.3), 0.1),
            0.1
        );
        assert_eq!(
            segment_clearance(&s, Vec2::new(1.0, 6.0), Vec2::new(9.0, 6.0), 1.0),
            0.0
        );
    }

    #[test]
    fn a_corner_hugging_way_point_moves_off_the_corner() {
        let bounds = Rect::new(Vec2::new(0.0, 0.0), Vec2::new(10.0, 10.0)).unwrap();
        let s = PlanSpace::new(vec![square(4.0, 2.0, 2.0)], vec![], bounds);
        // Round the square's top-left corner: the path touches it there.
        let pts = [
            Vec2::new(1.0, 3.0),
            Vec2::new(4.0, 4.0),
            Vec2::new(9.0, 4.5),
        ];
        let out = keep_clear(&s, &pts, 0.15);
        assert_eq!(out[0], pts[0]);
        assert_eq!(out[2], pts[2]);
        let c = s.clearance(out[1]);
        assert!(c > 0.1 && c <= 0.15 + 1e-9, "clearance {c}");
        for w in out.windows(2) {
            assert!(s.is_segment_free(w[0], w[1]));
        }
        assert!(least_clearance(&s, &out) >= least_clearance(&s, &pts));
        let stretch = crate::path::polyline_length(&out) / crate::path::polyline_length(&pts);
        assert!(stretch <= 1.0 + MAX_STRETCH + 1e-12);
    }

    #[test]
    fn a_way_point_in_a_narrow_gap_moves_to_its_middle() {
        let bounds = Rect::new(Vec2::new(0.0, 0.0), Vec2::new(10.0, 10.0)).unwrap();
        // Two squares 0.1 m apart (x 4..5 and 5.1..6.1), passed bottom to
        // top through the gap, the way-point on the left square's edge.
        let s = PlanSpace::new(
            vec![square(4.0, 4.0, 1.0), square(5.1, 4.0, 1.0)],
            vec![],
            bounds,
        );
        let pts = [
            Vec2::new(5.0, 1.0),
            Vec2::new(5.0, 4.5),
            Vec2::new(5.0, 8.0),
        ];
        let out = keep_clear(&s, &pts, 0.2);
        assert!((out[1].x - 5.05).abs() < 0.01, "{:?}", out[1]);
        assert!(least_clearance(&s, &out) >= least_clearance(&s, &pts));
        for w in out.windows(2) {
            assert!(s.is_segment_free(w[0], w[1]));
        }
    }

    #[test]
    fn nothing_moves_where_there_is_room_or_nothing_is_asked() {
        let bounds = Rect::new(Vec2::new(0.0, 0.0), Vec2::new(10.0, 10.0)).unwrap();
        let s = PlanSpace::new(vec![square(4.0, 2.0, 2.0)], vec![], bounds);
        let pts = [
            Vec2::new(1.0, 5.0),
            Vec2::new(5.0, 6.0),
            Vec2::new(9.0, 5.0),
        ];
        assert_eq!(keep_clear(&s, &pts, 0.5), pts);
        let tight = [
            Vec2::new(1.0, 3.0),
            Vec2::new(4.0, 4.0),
            Vec2::new(9.0, 4.5),
        ];
        assert_eq!(keep_clear(&s, &tight, 0.0), tight);
        assert_eq!(keep_clear(&s, &tight, f64::NAN), tight);
        assert_eq!(keep_clear(&s, &tight[..2], 0.2), tight[..2]);
    }
}
