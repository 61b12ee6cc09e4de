//! Stand-in for `fuzzynav_geom`'s `Vec2` and `Pose` until that crate lands.
#![allow(dead_code)]

/// A point or vector, metres.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Vec2 {
    /// East.
    pub x: f64,
    /// North.
    pub y: f64,
}

impl Vec2 {
    /// A vector.
    pub fn new(x: f64, y: f64) -> Vec2 {
        Vec2 { x, y }
    }
}

/// A pose: position and heading (radians, CCW from +x).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    /// East.
    pub x: f64,
    /// North.
    pub y: f64,
    /// Heading.
    pub theta: f64,
}

impl Pose {
    /// A pose.
    pub fn new(x: f64, y: f64, theta: f64) -> Pose {
        Pose { x, y, theta }
    }
}
