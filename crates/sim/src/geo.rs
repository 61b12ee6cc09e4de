//! The few flat-geometry kernels the simulator's inner loops need.
//!
//! The scene is compiled from `fuzzynav_geom` shapes into flat segments and
//! circles (see `scene`); these functions work on that form, on plain
//! `f64` pairs, so the hot loops stay free of allocation and dispatch.

pub(crate) use fuzzynav_geom::Vec2 as P;

/// Axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Aabb {
    pub min: P,
    pub max: P,
}

impl Aabb {
    pub fn around(p: P, r: f64) -> Aabb {
        Aabb {
            min: P::new(p.x - r, p.y - r),
            max: P::new(p.x + r, p.y + r),
        }
    }
    pub fn of_segment(a: P, b: P) -> Aabb {
        Aabb {
            min: P::new(a.x.min(b.x), a.y.min(b.y)),
            max: P::new(a.x.max(b.x), a.y.max(b.y)),
        }
    }
    pub fn grow_to(&mut self, p: P) {
        self.min.x = self.min.x.min(p.x);
        self.min.y = self.min.y.min(p.y);
        self.max.x = self.max.x.max(p.x);
        self.max.y = self.max.y.max(p.y);
    }
    pub fn union(mut self, o: Aabb) -> Aabb {
        self.grow_to(o.min);
        self.grow_to(o.max);
        self
    }
    pub fn inflate(self, r: f64) -> Aabb {
        Aabb {
            min: P::new(self.min.x - r, self.min.y - r),
            max: P::new(self.max.x + r, self.max.y + r),
        }
    }
    pub fn translate(self, d: P) -> Aabb {
        Aabb {
            min: self.min + d,
            max: self.max + d,
        }
    }
    pub fn contains(&self, o: &Aabb) -> bool {
        self.min.x <= o.min.x
            && self.min.y <= o.min.y
            && o.max.x <= self.max.x
            && o.max.y <= self.max.y
    }
    pub fn overlaps(&self, o: &Aabb) -> bool {
        self.min.x <= o.max.x
            && o.min.x <= self.max.x
            && self.min.y <= o.max.y
            && o.min.y <= self.max.y
    }
}

/// Distance along the ray `o + t·d` (d unit) to segment `ab`, if it
/// meets it within `max`.
#[inline]
pub(crate) fn ray_segment_t(o: P, d: P, max: f64, a: P, b: P) -> Option<f64> {
    let e = b - a;
    let denom = d.cross(e);
    if denom == 0.0 {
        return None; // parallel: a grazing ray returns no echo
    }
    let ao = a - o;
    let t = ao.cross(e) / denom;
    if !(t >= 0.0 && t <= max) {
        return None;
    }
    let u = ao.cross(d) / denom;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    Some(t)
}

/// Unit normal of segment `ab` facing against direction `d`.
#[inline]
pub(crate) fn segment_normal(d: P, a: P, b: P) -> P {
    let e = b - a;
    let len = e.length();
    let n = P::new(-e.y / len, e.x / len);
    if n.dot(d) > 0.0 {
        -n
    } else {
        n
    }
}

/// [`ray_segment_t`] with the segment's unit normal facing the ray origin.
#[cfg(test)]
pub(crate) fn ray_segment(o: P, d: P, max: f64, a: P, b: P) -> Option<(f64, P)> {
    ray_segment_t(o, d, max, a, b).map(|t| (t, segment_normal(d, a, b)))
}

/// Distance along the ray `o + t·d` (d unit) to the circle (c, r) from
/// outside, if within `max`; `None` if it misses or the origin is inside.
#[inline]
pub(crate) fn ray_circle_t(o: P, d: P, max: f64, c: P, r: f64) -> Option<f64> {
    let oc = o - c;
    let b = oc.dot(d);
    let cc = oc.length_squared() - r * r;
    if cc < 0.0 || b > 0.0 {
        return None; // inside, or moving away
    }
    let disc = b * b - cc;
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    if t > max {
        return None;
    }
    Some(t.max(0.0))
}

/// [`ray_circle_t`] with the outward normal at the hit.
#[cfg(test)]
pub(crate) fn ray_circle(o: P, d: P, max: f64, c: P, r: f64) -> Option<(f64, P)> {
    ray_circle_t(o, d, max, c, r).map(|t| (t, (o + d * t - c) * (1.0 / r)))
}

/// Closest point to `p` on segment `ab`.
#[inline]
pub(crate) fn closest_on_segment(p: P, a: P, b: P) -> P {
    let e = b - a;
    let l2 = e.length_squared();
    if l2 == 0.0 {
        return a;
    }
    let t = ((p - a).dot(e) / l2).clamp(0.0, 1.0);
    a + e * t
}

/// Squared distance from `p` to segment `ab`.
#[inline]
pub(crate) fn point_segment_dist2(p: P, a: P, b: P) -> f64 {
    (p - closest_on_segment(p, a, b)).length_squared()
}

/// Do the closed segments `ab` and `cd` intersect?
#[inline]
pub(crate) fn segments_intersect(a: P, b: P, c: P, d: P) -> bool {
    let d1 = (b - a).cross(c - a);
    let d2 = (b - a).cross(d - a);
    let d3 = (d - c).cross(a - c);
    let d4 = (d - c).cross(b - c);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    // Touching or collinear cases.
    let on = |p: P, q: P, r: P| {
        (q - p).cross(r - p) == 0.0
            && r.x >= p.x.min(q.x)
            && r.x <= p.x.max(q.x)
            && r.y >= p.y.min(q.y)
            && r.y <= p.y.max(q.y)
    };
    on(a, b, c) || on(a, b, d) || on(c, d, a) || on(c, d, b)
}

/// Distance between closed segments `ab` and `cd` (0 if they intersect).
#[inline]
pub(crate) fn segment_segment_dist(a: P, b: P, c: P, d: P) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    point_segment_dist2(a, c, d)
        .min(point_segment_dist2(b, c, d))
        .min(point_segment_dist2(c, a, b))
        .min(point_segment_dist2(d, a, b))
        .sqrt()
}

/// Is `p` inside the simple polygon `poly` (even–odd rule)?
pub(crate) fn point_in_polygon(p: P, poly: &[P]) -> bool {
    let mut inside = false;
    let n = poly.len();
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (a, b) = (poly[i], poly[j]);
        if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
            inside = !inside;
        }
        j = i;
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_hits_segment_with_facing_normal() {
        let (t, n) = ray_segment(
            P::new(0.0, 0.0),
            P::new(1.0, 0.0),
            5.0,
            P::new(2.0, -1.0),
            P::new(2.0, 1.0),
        )
        .unwrap();
        assert!((t - 2.0).abs() < 1e-12);
        assert!((n.x + 1.0).abs() < 1e-12 && n.y.abs() < 1e-12);
        assert!(ray_segment(
            P::new(0.0, 0.0),
            P::new(1.0, 0.0),
            1.5,
            P::new(2.0, -1.0),
            P::new(2.0, 1.0)
        )
        .is_none());
        assert!(ray_segment(
            P::new(0.0, 0.0),
            P::new(-1.0, 0.0),
            5.0,
            P::new(2.0, -1.0),
            P::new(2.0, 1.0)
        )
        .is_none());
    }

    #[test]
    fn ray_hits_circle() {
        let (t, n) = ray_circle(
            P::new(0.0, 0.0),
            P::new(0.0, 1.0),
            5.0,
            P::new(0.0, 3.0),
            0.5,
        )
        .unwrap();
        assert!((t - 2.5).abs() < 1e-12);
        assert!((n.y + 1.0).abs() < 1e-12);
        assert!(ray_circle(
            P::new(0.0, 0.0),
            P::new(1.0, 0.0),
            5.0,
            P::new(0.0, 3.0),
            0.5
        )
        .is_none());
    }

    #[test]
    fn segment_distances() {
        let d = segment_segment_dist(
            P::new(0.0, 0.0),
            P::new(1.0, 0.0),
            P::new(0.5, 0.3),
            P::new(0.5, 2.0),
        );
        assert!((d - 0.3).abs() < 1e-12);
        assert_eq!(
            segment_segment_dist(
                P::new(0.0, 0.0),
                P::new(1.0, 1.0),
                P::new(0.0, 1.0),
                P::new(1.0, 0.0)
            ),
            0.0
        );
        assert_eq!(
            segment_segment_dist(
                P::new(0.0, 0.0),
                P::new(1.0, 0.0),
                P::new(1.0, 0.0),
                P::new(2.0, 0.0)
            ),
            0.0
        );
    }

    #[test]
    fn polygon_containment() {
        let sq = [
            P::new(0.0, 0.0),
            P::new(1.0, 0.0),
            P::new(1.0, 1.0),
            P::new(0.0, 1.0),
        ];
        assert!(point_in_polygon(P::new(0.5, 0.5), &sq));
        assert!(!point_in_polygon(P::new(1.5, 0.5), &sq));
    }
}
