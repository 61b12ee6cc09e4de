//! The Tag robot's sonar calibration: thesis table 1 (ch. 5 §2.3.1), the
//! 8-bit reading against the range of a flat target.
//!
//! It lives in `hal` because both sides read it: the simulator turns ranges
//! into readings by it, and the robot side (the sonar local map) turns
//! readings back into ranges. Stated once, here.

/// Thesis table 1: range (m), lowest and highest reading seen there.
pub const TABLE_1: [(f64, u8, u8); 11] = [
    (0.20, 255, 255),
    (0.62, 255, 255),
    (0.77, 236, 252),
    (0.92, 187, 206),
    (1.07, 136, 156),
    (1.22, 89, 113),
    (1.37, 33, 57),
    (1.52, 7, 26),
    (1.67, 6, 19),
    (1.82, 6, 17),
    (1.97, 6, 6),
];
