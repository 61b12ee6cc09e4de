//! Circles.

use crate::error::GeomError;
use crate::polygon::Polygon;
use crate::vec2::Vec2;

/// A disc: centre and positive radius, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Circle {
    /// Centre.
    pub center: Vec2,
    /// Radius (> 0).
    pub radius: f64,
}

impl Circle {
    /// A validated circle: finite centre, finite positive radius.
    pub fn new(center: Vec2, radius: f64) -> Result<Circle, GeomError> {
        if !center.is_finite() {
            return Err(GeomError::NonFinite {
                what: "the circle centre",
            });
        }
        if !radius.is_finite() {
            return Err(GeomError::NonFinite {
                what: "the circle radius",
            });
        }
        if radius <= 0.0 {
            return Err(GeomError::NonPositiveRadius { radius });
        }
        Ok(Circle { center, radius })
    }

    /// Area πr².
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.radius * self.radius
    }

    /// Number of sides a polygon *circumscribing* a circle of radius `r`
    /// needs so that it sticks out of the circle by at most `max_error`
    /// (the gap at its corners, `r / cos(π/n) − r`). At least 8.
    pub fn sides_for_error(r: f64, max_error: f64) -> usize {
        if max_error.is_nan() || max_error <= 0.0 || r.is_nan() || r <= 0.0 {
            return 64;
        }
        // r/cos(π/n) − r ≤ e  ⇔  cos(π/n) ≥ r/(r+e).
        let n = std::f64::consts::PI / (r / (r + max_error)).acos();
        (n.ceil() as usize).clamp(8, 4096)
    }

    /// A regular polygon that contains this circle and lies within
    /// `max_error` of it (its edges touch the circle, its corners stick out
    /// by at most `max_error`). The first corner points along +x rotated by
    /// half a side.
    pub fn to_polygon(&self, max_error: f64) -> Polygon {
        let n = Circle::sides_for_error(self.radius, max_error);
        let rc = self.radius / (std::f64::consts::PI / n as f64).cos();
        Polygon::regular(self.center, rc, n, std::f64::consts::PI / n as f64)
            .expect("a regular polygon from a valid circle is valid")
    }

    /// The thesis's eight-point extent (appendix C, `calc_circle_extent`):
    /// the octagon whose corners lie on the circle of radius
    /// `self.radius + grow` at N, NE, E, … Its edges cut inside that circle
    /// by up to (r + grow)(1 − cos 22.5°) ≈ 7.6 % of the radius. Fails
    /// when `radius + grow` is not positive.
    pub fn eight_point_extent(&self, grow: f64) -> Result<Polygon, GeomError> {
        Polygon::regular(self.center, self.radius + grow, 8, 0.0)
    }
}
