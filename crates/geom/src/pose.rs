//! Robot poses: position plus heading.

use crate::vec2::{normalize_angle, Vec2};

/// A position and heading in the world frame: metres, and radians CCW
/// from +x (east).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Pose {
    /// East coordinate, metres.
    pub x: f64,
    /// North coordinate, metres.
    pub y: f64,
    /// Heading, radians CCW from +x.
    pub theta: f64,
}

impl Pose {
    /// A pose from its parts.
    pub const fn new(x: f64, y: f64, theta: f64) -> Pose {
        Pose { x, y, theta }
    }

    /// A pose at `position` with heading `theta`.
    pub fn at(position: Vec2, theta: f64) -> Pose {
        Pose::new(position.x, position.y, theta)
    }

    /// The position part.
    pub fn position(&self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }

    /// Unit vector along the heading.
    pub fn heading(&self) -> Vec2 {
        Vec2::from_angle(self.theta)
    }

    /// A point given in this pose's frame (x forward, y left) expressed in
    /// the world frame.
    pub fn transform_point(&self, local: Vec2) -> Vec2 {
        self.position() + local.rotated(self.theta)
    }

    /// A direction given in this pose's frame, in the world frame.
    pub fn transform_vector(&self, local: Vec2) -> Vec2 {
        local.rotated(self.theta)
    }

    /// A world point expressed in this pose's frame.
    pub fn inverse_transform_point(&self, world: Vec2) -> Vec2 {
        (world - self.position()).rotated(-self.theta)
    }

    /// The pose `local` (given in this pose's frame) in the world frame.
    pub fn compose(&self, local: &Pose) -> Pose {
        Pose::at(
            self.transform_point(local.position()),
            normalize_angle(self.theta + local.theta),
        )
    }

    /// The same pose with its heading wrapped to (−π, π].
    pub fn normalized(&self) -> Pose {
        Pose::new(self.x, self.y, normalize_angle(self.theta))
    }

    /// All three numbers are finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn frames_round_trip() {
        let p = Pose::new(1.0, 2.0, FRAC_PI_2);
        let w = p.transform_point(Vec2::new(1.0, 0.0));
        assert!((w - Vec2::new(1.0, 3.0)).length() < 1e-12);
        let back = p.inverse_transform_point(w);
        assert!((back - Vec2::new(1.0, 0.0)).length() < 1e-12);
        let c = p.compose(&Pose::new(0.0, 1.0, FRAC_PI_2));
        assert!((c.position() - Vec2::new(0.0, 2.0)).length() < 1e-12);
        assert!((c.theta.abs() - std::f64::consts::PI).abs() < 1e-12);
    }
}
