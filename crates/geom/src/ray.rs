//! Ray casting: the one query the sonar model asks of the world.

use crate::error::GeomError;
use crate::segment::Segment;
use crate::vec2::Vec2;

/// A half-line from `origin` along the unit vector `direction`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: Vec2,
    /// Unit direction.
    direction: Vec2,
}

/// Where a ray first meets a surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayHit {
    /// Distance from the ray origin, metres.
    pub distance: f64,
    /// The hit point.
    pub point: Vec2,
    /// Unit surface normal at the hit, pointing back to the side the ray
    /// came from (so `normal · direction ≤ 0`). The incidence angle is
    /// `acos(−direction · normal)`.
    pub normal: Vec2,
}

impl RayHit {
    /// Angle between the incoming ray and the surface normal, radians in
    /// [0, π/2]: 0 is head-on, π/2 grazing.
    pub fn incidence_angle(&self, ray: &Ray) -> f64 {
        (-ray.direction.dot(self.normal)).clamp(-1.0, 1.0).acos()
    }
}

impl Ray {
    /// A ray along `direction` (any length but zero; it is normalised).
    pub fn new(origin: Vec2, direction: Vec2) -> Result<Ray, GeomError> {
        if !origin.is_finite() {
            return Err(GeomError::NonFinite {
                what: "the ray origin",
            });
        }
        let direction = direction.normalized().ok_or(GeomError::ZeroDirection)?;
        Ok(Ray { origin, direction })
    }

    /// A ray at angle `theta` (radians CCW from +x).
    pub fn from_angle(origin: Vec2, theta: f64) -> Ray {
        Ray {
            origin,
            direction: Vec2::from_angle(theta),
        }
    }

    /// The unit direction.
    #[inline]
    pub fn direction(&self) -> Vec2 {
        self.direction
    }

    /// The point at distance `t` along the ray.
    #[inline]
    pub fn at(&self, t: f64) -> Vec2 {
        self.origin + self.direction * t
    }
}

/// Shapes that a ray can hit. Implemented by every shape; the sonar model
/// asks only this question, knowing nothing of the shapes' insides.
pub trait RayCast {
    /// The nearest point at distance `0 ≤ t ≤ max_distance` where the ray
    /// meets the shape's boundary, or `None`. A ray starting inside a solid
    /// shape hits the boundary on its way out.
    fn cast_ray(&self, ray: &Ray, max_distance: f64) -> Option<RayHit>;
}

impl RayCast for Segment {
    fn cast_ray(&self, ray: &Ray, max_distance: f64) -> Option<RayHit> {
        let d = ray.direction;
        let e = self.vector();
        let denom = d.cross(e);
        let w = self.a - ray.origin;
        let normal_of = |e: Vec2| {
            let n = e.perp().normalized().unwrap_or(-d);
            if n.dot(d) > 0.0 {
                -n
            } else {
                n
            }
        };
        if denom == 0.0 {
            // Parallel. Only a collinear segment can be hit, at its nearer end.
            if w.cross(d) != 0.0 {
                return None;
            }
            let ta = w.dot(d);
            let tb = (self.b - ray.origin).dot(d);
            let (lo, hi) = if ta <= tb { (ta, tb) } else { (tb, ta) };
            if hi < 0.0 {
                return None;
            }
            let t = lo.max(0.0);
            if t > max_distance {
                return None;
            }
            return Some(RayHit {
                distance: t,
                point: ray.at(t),
                normal: normal_of(e),
            });
        }
        let t = w.cross(e) / denom;
        let s = w.cross(d) / denom;
        if t < 0.0 || t > max_distance || !(0.0..=1.0).contains(&s) {
            return None;
        }
        Some(RayHit {
            distance: t,
            point: ray.at(t),
            normal: normal_of(e),
        })
    }
}

/// The nearest of several hits.
pub(crate) fn nearer(best: Option<RayHit>, hit: Option<RayHit>) -> Option<RayHit> {
    match (best, hit) {
        (Some(b), Some(h)) if h.distance < b.distance => Some(h),
        (None, h) => h,
        (b, _) => b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_hits_a_segment_head_on_and_obliquely() {
        let wall = Segment::new(Vec2::new(2.0, -1.0), Vec2::new(2.0, 1.0));
        let ray = Ray::from_angle(Vec2::ZERO, 0.0);
        let hit = wall.cast_ray(&ray, 10.0).unwrap();
        assert!((hit.distance - 2.0).abs() < 1e-12);
        assert!((hit.normal - Vec2::new(-1.0, 0.0)).length() < 1e-12);
        assert!(hit.incidence_angle(&ray) < 1e-9);
        let oblique = Ray::from_angle(Vec2::ZERO, 0.4);
        let hit = wall.cast_ray(&oblique, 10.0).unwrap();
        assert!((hit.incidence_angle(&oblique) - 0.4).abs() < 1e-12);
        assert!(wall.cast_ray(&ray, 1.5).is_none());
        assert!(wall
            .cast_ray(&Ray::from_angle(Vec2::ZERO, 3.0), 10.0)
            .is_none());
    }

    #[test]
    fn zero_direction_is_rejected() {
        assert_eq!(
            Ray::new(Vec2::ZERO, Vec2::ZERO),
            Err(GeomError::ZeroDirection)
        );
    }
}
