//! Line segments: closest points, distances, intersection.

use crate::rect::Rect;
use crate::vec2::{orient, Vec2};

/// The straight segment from `a` to `b`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Segment {
    /// Start point.
    pub a: Vec2,
    /// End point.
    pub b: Vec2,
}

/// How two segments meet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SegmentIntersection {
    /// They do not touch.
    None,
    /// They meet in a single point.
    Point(Vec2),
    /// They are collinear and share this sub-segment (of positive length).
    Overlap(Segment),
}

impl Segment {
    /// The segment from `a` to `b`.
    pub const fn new(a: Vec2, b: Vec2) -> Segment {
        Segment { a, b }
    }

    /// `b - a`.
    #[inline]
    pub fn vector(&self) -> Vec2 {
        self.b - self.a
    }

    /// Length, metres.
    #[inline]
    pub fn length(&self) -> f64 {
        self.vector().length()
    }

    /// Midpoint.
    #[inline]
    pub fn midpoint(&self) -> Vec2 {
        self.a.lerp(self.b, 0.5)
    }

    /// The point at parameter `t` (`a` at 0, `b` at 1).
    #[inline]
    pub fn at(&self, t: f64) -> Vec2 {
        self.a.lerp(self.b, t)
    }

    /// Axis-aligned bounding box.
    #[inline]
    pub fn bounding_box(&self) -> Rect {
        Rect::from_corners(self.a, self.b)
    }

    /// Parameter in [0, 1] of the point of the segment nearest `p`.
    #[inline]
    pub fn closest_parameter(&self, p: Vec2) -> f64 {
        let v = self.vector();
        let l2 = v.length_squared();
        if l2 == 0.0 {
            0.0
        } else {
            ((p - self.a).dot(v) / l2).clamp(0.0, 1.0)
        }
    }

    /// The point of the segment nearest `p`.
    #[inline]
    pub fn closest_point(&self, p: Vec2) -> Vec2 {
        self.at(self.closest_parameter(p))
    }

    /// Squared distance from `p` to the segment.
    #[inline]
    pub fn distance_squared_to_point(&self, p: Vec2) -> f64 {
        self.closest_point(p).distance_squared(p)
    }

    /// Distance from `p` to the segment.
    #[inline]
    pub fn distance_to_point(&self, p: Vec2) -> f64 {
        self.distance_squared_to_point(p).sqrt()
    }

    /// Whether the segments share at least one point (endpoints included).
    /// Decided with exact orientation predicates, so touching and collinear
    /// cases are never misjudged by rounding.
    pub fn intersects(&self, o: &Segment) -> bool {
        let d1 = orient(o.a, o.b, self.a);
        let d2 = orient(o.a, o.b, self.b);
        let d3 = orient(self.a, self.b, o.a);
        let d4 = orient(self.a, self.b, o.b);
        if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
            && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
        {
            return true;
        }
        (d1 == 0.0 && on_collinear(o.a, o.b, self.a))
            || (d2 == 0.0 && on_collinear(o.a, o.b, self.b))
            || (d3 == 0.0 && on_collinear(self.a, self.b, o.a))
            || (d4 == 0.0 && on_collinear(self.a, self.b, o.b))
    }

    /// Whether the segments cross at a point interior to both (a proper
    /// crossing: no touching at endpoints, no collinear overlap).
    pub fn crosses_properly(&self, o: &Segment) -> bool {
        let d1 = orient(o.a, o.b, self.a);
        let d2 = orient(o.a, o.b, self.b);
        let d3 = orient(self.a, self.b, o.a);
        let d4 = orient(self.a, self.b, o.b);
        ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
            && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    }

    /// Where the segments meet: nothing, one point, or a shared piece.
    pub fn intersection(&self, o: &Segment) -> SegmentIntersection {
        if !self.intersects(o) {
            return SegmentIntersection::None;
        }
        let r = self.vector();
        let s = o.vector();
        let denom = r.cross(s);
        let collinear = orient(self.a, self.b, o.a) == 0.0 && orient(self.a, self.b, o.b) == 0.0;
        if !collinear && denom != 0.0 {
            let t = ((o.a - self.a).cross(s) / denom).clamp(0.0, 1.0);
            return SegmentIntersection::Point(self.at(t));
        }
        // Collinear (or degenerate): project onto the longer direction.
        let dir = if r.length_squared() >= s.length_squared() {
            r
        } else {
            s
        };
        let key = |p: Vec2| p.dot(dir);
        let (mut p0, mut p1) = (self.a, self.b);
        if key(p0) > key(p1) {
            std::mem::swap(&mut p0, &mut p1);
        }
        let (mut q0, mut q1) = (o.a, o.b);
        if key(q0) > key(q1) {
            std::mem::swap(&mut q0, &mut q1);
        }
        let lo = if key(p0) >= key(q0) { p0 } else { q0 };
        let hi = if key(p1) <= key(q1) { p1 } else { q1 };
        if lo == hi || key(hi) <= key(lo) {
            SegmentIntersection::Point(lo)
        } else {
            SegmentIntersection::Overlap(Segment::new(lo, hi))
        }
    }

    /// Smallest distance between any two points of the segments.
    pub fn distance_to_segment(&self, o: &Segment) -> f64 {
        if self.intersects(o) {
            return 0.0;
        }
        self.distance_squared_to_point(o.a)
            .min(self.distance_squared_to_point(o.b))
            .min(o.distance_squared_to_point(self.a))
            .min(o.distance_squared_to_point(self.b))
            .sqrt()
    }
}

/// `p` is known collinear with a–b: is it within the segment's box?
#[inline]
fn on_collinear(a: Vec2, b: Vec2, p: Vec2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(ax: f64, ay: f64, bx: f64, by: f64) -> Segment {
        Segment::new(Vec2::new(ax, ay), Vec2::new(bx, by))
    }

    #[test]
    fn crossing_segments_meet_at_the_crossing() {
        let r = s(0.0, 0.0, 2.0, 2.0).intersection(&s(0.0, 2.0, 2.0, 0.0));
        assert_eq!(r, SegmentIntersection::Point(Vec2::new(1.0, 1.0)));
        assert!(s(0.0, 0.0, 2.0, 2.0).crosses_properly(&s(0.0, 2.0, 2.0, 0.0)));
    }

    #[test]
    fn touching_parallel_and_collinear_cases() {
        // Touching at an endpoint: intersects, but not properly.
        let a = s(0.0, 0.0, 1.0, 0.0);
        let b = s(1.0, 0.0, 1.0, 1.0);
        assert!(a.intersects(&b));
        assert!(!a.crosses_properly(&b));
        assert_eq!(
            a.intersection(&b),
            SegmentIntersection::Point(Vec2::new(1.0, 0.0))
        );
        // Parallel, apart.
        assert!(!a.intersects(&s(0.0, 1.0, 1.0, 1.0)));
        assert_eq!(a.distance_to_segment(&s(0.0, 1.0, 1.0, 1.0)), 1.0);
        // Collinear overlap.
        assert_eq!(
            a.intersection(&s(0.5, 0.0, 3.0, 0.0)),
            SegmentIntersection::Overlap(s(0.5, 0.0, 1.0, 0.0))
        );
        // Collinear, disjoint.
        assert!(!a.intersects(&s(2.0, 0.0, 3.0, 0.0)));
    }

    #[test]
    fn closest_point_clamps_to_the_ends() {
        let a = s(0.0, 0.0, 1.0, 0.0);
        assert_eq!(a.closest_point(Vec2::new(-1.0, 1.0)), Vec2::ZERO);
        assert_eq!(a.closest_point(Vec2::new(0.5, 1.0)), Vec2::new(0.5, 0.0));
        assert_eq!(a.distance_to_point(Vec2::new(2.0, 0.0)), 1.0);
    }
}
