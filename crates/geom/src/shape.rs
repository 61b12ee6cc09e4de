//! The obstacle [`Shape`] and the queries every shape answers.

use crate::circle::Circle;
use crate::polygon::Polygon;
use crate::ray::{nearer, Ray, RayCast, RayHit};
use crate::rect::Rect;
use crate::segment::Segment;
use crate::vec2::Vec2;

/// Questions about a solid (closed) shape that planners, collision checks
/// and drawing ask. Implemented by every shape, together with [`RayCast`].
pub trait ShapeQuery {
    /// Whether `p` lies inside or on the boundary.
    fn contains_point(&self, p: Vec2) -> bool;
    /// Distance from `p` to the shape, metres; 0 when `p` is inside.
    fn distance_to_point(&self, p: Vec2) -> f64;
    /// Axis-aligned bounding box.
    fn bounding_box(&self) -> Rect;
    /// Whether the segment touches the closed shape.
    fn intersects_segment(&self, s: &Segment) -> bool;
}

impl ShapeQuery for Polygon {
    fn contains_point(&self, p: Vec2) -> bool {
        self.contains(p)
    }
    fn distance_to_point(&self, p: Vec2) -> f64 {
        if self.contains(p) {
            0.0
        } else {
            self.distance_to_boundary(p)
        }
    }
    fn bounding_box(&self) -> Rect {
        Polygon::bounding_box(self)
    }
    fn intersects_segment(&self, s: &Segment) -> bool {
        Polygon::intersects_segment(self, s)
    }
}

impl RayCast for Polygon {
    fn cast_ray(&self, ray: &Ray, max_distance: f64) -> Option<RayHit> {
        let reach = Segment::new(ray.origin, ray.at(max_distance.min(1e12)));
        if !self.bounding_box().intersects(&reach.bounding_box()) {
            return None;
        }
        self.edges()
            .fold(None, |best, e| nearer(best, e.cast_ray(ray, max_distance)))
    }
}

impl ShapeQuery for Circle {
    fn contains_point(&self, p: Vec2) -> bool {
        p.distance_squared(self.center) <= self.radius * self.radius
    }
    fn distance_to_point(&self, p: Vec2) -> f64 {
        (p.distance(self.center) - self.radius).max(0.0)
    }
    fn bounding_box(&self) -> Rect {
        let r = Vec2::new(self.radius, self.radius);
        Rect {
            min: self.center - r,
            max: self.center + r,
        }
    }
    fn intersects_segment(&self, s: &Segment) -> bool {
        s.distance_squared_to_point(self.center) <= self.radius * self.radius
    }
}

impl RayCast for Circle {
    fn cast_ray(&self, ray: &Ray, max_distance: f64) -> Option<RayHit> {
        let d = ray.direction();
        let o = ray.origin - self.center;
        let b = o.dot(d);
        let c = o.length_squared() - self.radius * self.radius;
        let disc = b * b - c;
        if disc < 0.0 {
            return None;
        }
        let sq = disc.sqrt();
        let (t1, t2) = (-b - sq, -b + sq);
        if t2 < 0.0 {
            return None;
        }
        let t = if t1 >= 0.0 { t1 } else { t2 };
        if t > max_distance {
            return None;
        }
        let point = ray.at(t);
        let mut normal = (point - self.center).normalized().unwrap_or(-d);
        if normal.dot(d) > 0.0 {
            normal = -normal;
        }
        Some(RayHit {
            distance: t,
            point,
            normal,
        })
    }
}

impl ShapeQuery for Rect {
    fn contains_point(&self, p: Vec2) -> bool {
        self.contains(p)
    }
    fn distance_to_point(&self, p: Vec2) -> f64 {
        Rect::distance_to_point(self, p)
    }
    fn bounding_box(&self) -> Rect {
        *self
    }
    fn intersects_segment(&self, s: &Segment) -> bool {
        // Liang–Barsky clipping of the segment against the slabs.
        let d = s.vector();
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [
            (-d.x, s.a.x - self.min.x),
            (d.x, self.max.x - s.a.x),
            (-d.y, s.a.y - self.min.y),
            (d.y, self.max.y - s.a.y),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }
}

impl RayCast for Rect {
    fn cast_ray(&self, ray: &Ray, max_distance: f64) -> Option<RayHit> {
        let c = self.corners();
        (0..4).fold(None, |best, i| {
            nearer(
                best,
                Segment::new(c[i], c[(i + 1) % 4]).cast_ray(ray, max_distance),
            )
        })
    }
}

/// An obstacle's outline: the shapes scenario files can hold.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A simple polygon (concave allowed).
    Polygon(Polygon),
    /// A disc.
    Circle(Circle),
    /// An axis-aligned rectangle.
    Rect(Rect),
}

impl Shape {
    /// Enclosed area, m².
    pub fn area(&self) -> f64 {
        match self {
            Shape::Polygon(p) => p.area(),
            Shape::Circle(c) => c.area(),
            Shape::Rect(r) => r.area(),
        }
    }

    /// Centre of area.
    pub fn centroid(&self) -> Vec2 {
        match self {
            Shape::Polygon(p) => p.centroid(),
            Shape::Circle(c) => c.center,
            Shape::Rect(r) => r.center(),
        }
    }

    /// The shape moved by `d`.
    pub fn translated(&self, d: Vec2) -> Shape {
        match self {
            Shape::Polygon(p) => Shape::Polygon(p.translated(d)),
            Shape::Circle(c) => Shape::Circle(Circle {
                center: c.center + d,
                radius: c.radius,
            }),
            Shape::Rect(r) => Shape::Rect(Rect {
                min: r.min + d,
                max: r.max + d,
            }),
        }
    }

    /// The shape as a polygon that contains it and lies within
    /// `max_error` of it (exact for polygons and rectangles; circles get a
    /// circumscribed regular polygon).
    pub fn to_polygon(&self, max_error: f64) -> Polygon {
        match self {
            Shape::Polygon(p) => p.clone(),
            Shape::Circle(c) => c.to_polygon(max_error),
            Shape::Rect(r) => Polygon::new(r.corners().to_vec())
                .expect("a validated rectangle is a valid polygon"),
        }
    }

    /// A short name of the shape's kind: `polygon`, `circle`, `rectangle`.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Polygon(_) => "polygon",
            Shape::Circle(_) => "circle",
            Shape::Rect(_) => "rectangle",
        }
    }
}

impl ShapeQuery for Shape {
    fn contains_point(&self, p: Vec2) -> bool {
        match self {
            Shape::Polygon(s) => s.contains_point(p),
            Shape::Circle(s) => s.contains_point(p),
            Shape::Rect(s) => s.contains_point(p),
        }
    }
    fn distance_to_point(&self, p: Vec2) -> f64 {
        match self {
            Shape::Polygon(s) => s.distance_to_point(p),
            Shape::Circle(s) => s.distance_to_point(p),
            Shape::Rect(s) => ShapeQuery::distance_to_point(s, p),
        }
    }
    fn bounding_box(&self) -> Rect {
        match self {
            Shape::Polygon(s) => s.bounding_box(),
            Shape::Circle(s) => s.bounding_box(),
            Shape::Rect(s) => *s,
        }
    }
    fn intersects_segment(&self, seg: &Segment) -> bool {
        match self {
            Shape::Polygon(s) => s.intersects_segment(seg),
            Shape::Circle(s) => s.intersects_segment(seg),
            Shape::Rect(s) => s.intersects_segment(seg),
        }
    }
}

impl RayCast for Shape {
    fn cast_ray(&self, ray: &Ray, max_distance: f64) -> Option<RayHit> {
        match self {
            Shape::Polygon(s) => s.cast_ray(ray, max_distance),
            Shape::Circle(s) => s.cast_ray(ray, max_distance),
            Shape::Rect(s) => s.cast_ray(ray, max_distance),
        }
    }
}

impl From<Polygon> for Shape {
    fn from(p: Polygon) -> Shape {
        Shape::Polygon(p)
    }
}

impl From<Circle> for Shape {
    fn from(c: Circle) -> Shape {
        Shape::Circle(c)
    }
}

impl From<Rect> for Shape {
    fn from(r: Rect) -> Shape {
        Shape::Rect(r)
    }
}

/// The nearest hit of a ray among many shapes, with the index of the shape
/// hit. A linear scan: callers with many shapes put an index in front.
pub fn cast_ray_all<'a, S, I>(shapes: I, ray: &Ray, max_distance: f64) -> Option<(usize, RayHit)>
where
    S: RayCast + 'a,
    I: IntoIterator<Item = &'a S>,
{
    let mut best: Option<(usize, RayHit)> = None;
    let mut reach = max_distance;
    for (i, s) in shapes.into_iter().enumerate() {
        if let Some(h) = s.cast_ray(ray, reach) {
            if best.is_none_or(|(_, b)| h.distance < b.distance) {
                reach = h.distance;
                best = Some((i, h));
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_4;

    #[test]
    fn ray_hits_circle_from_outside_and_inside() {
        let c = Circle::new(Vec2::new(3.0, 0.0), 1.0).unwrap();
        let ray = Ray::from_angle(Vec2::ZERO, 0.0);
        let h = c.cast_ray(&ray, 10.0).unwrap();
        assert!((h.distance - 2.0).abs() < 1e-12);
        assert!((h.normal - Vec2::new(-1.0, 0.0)).length() < 1e-12);
        let inside = Ray::from_angle(Vec2::new(3.0, 0.0), 0.0);
        let h = c.cast_ray(&inside, 10.0).unwrap();
        assert!((h.distance - 1.0).abs() < 1e-12);
        assert!(h.normal.dot(inside.direction()) <= 0.0);
        assert!(c
            .cast_ray(&Ray::from_angle(Vec2::ZERO, 1.0), 10.0)
            .is_none());
    }

    #[test]
    fn ray_hits_nearest_polygon_edge_with_its_normal() {
        let p = Polygon::from_rect(&Rect::new(Vec2::new(1.0, -1.0), Vec2::new(2.0, 1.0)).unwrap())
            .unwrap();
        let ray = Ray::from_angle(Vec2::new(0.0, 0.0), 0.0);
        let h = p.cast_ray(&ray, 10.0).unwrap();
        assert!((h.distance - 1.0).abs() < 1e-12);
        assert_eq!(h.normal, Vec2::new(-1.0, 0.0));
        // Oblique: 45° to the wall.
        let ray = Ray::from_angle(Vec2::new(0.0, 0.0), FRAC_PI_4);
        let h = p.cast_ray(&ray, 10.0).unwrap();
        assert!((h.incidence_angle(&ray) - FRAC_PI_4).abs() < 1e-12);
        let r = Shape::Rect(Rect::new(Vec2::new(1.0, -1.0), Vec2::new(2.0, 1.0)).unwrap());
        assert_eq!(
            r.cast_ray(&ray, 10.0),
            Shape::Polygon(p).cast_ray(&ray, 10.0)
        );
    }

    #[test]
    fn nearest_of_many_shapes() {
        let shapes = [
            Shape::Circle(Circle::new(Vec2::new(5.0, 0.0), 1.0).unwrap()),
            Shape::Circle(Circle::new(Vec2::new(3.0, 0.0), 1.0).unwrap()),
        ];
        let (i, h) = cast_ray_all(&shapes, &Ray::from_angle(Vec2::ZERO, 0.0), 10.0).unwrap();
        assert_eq!(i, 1);
        assert!((h.distance - 2.0).abs() < 1e-12);
    }

    #[test]
    fn segment_queries_per_shape() {
        let r = Rect::new(Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0)).unwrap();
        let through = Segment::new(Vec2::new(-1.0, 0.5), Vec2::new(2.0, 0.5));
        let inside = Segment::new(Vec2::new(0.2, 0.2), Vec2::new(0.8, 0.8));
        let past = Segment::new(Vec2::new(-1.0, 2.0), Vec2::new(2.0, 1.5));
        for s in [
            Shape::Rect(r),
            Shape::Polygon(Polygon::from_rect(&r).unwrap()),
        ] {
            assert!(s.intersects_segment(&through));
            assert!(s.intersects_segment(&inside));
            assert!(!s.intersects_segment(&past));
        }
        let c = Circle::new(Vec2::new(0.0, 0.0), 1.0).unwrap();
        assert!(c.intersects_segment(&through));
        assert!(!c.intersects_segment(&past));
        assert_eq!(c.distance_to_point(Vec2::new(3.0, 0.0)), 2.0);
    }
}
