//! Tracked differential drive: exact arc integration of track travel.
//!
//! Over one physics step each track travels a known distance (from the
//! motor model). Assuming the ratio of the two is constant within the step,
//! the robot's centre moves on a circular arc, and the pose update is exact:
//! `ΔD = (d_r + d_l)/2`, `Δθ = (d_r − d_l)/W`, and the centre moves along the
//! chord `ΔD · sinc(Δθ/2)` at heading `θ + Δθ/2` — the same equations as the
//! thesis's dead reckoning (ch. 5 §4.2, I–III). Written with `sinc`, the
//! straight-line limit (Δθ → 0) needs no special branch: `sinc` is evaluated
//! by its Taylor series near zero.

/// `sin(x)/x`, accurate near zero.
pub fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        // Error of the truncated series is below x⁴/120 < 1e-18.
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// Change of pose (in the world frame) for one step of travel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcStep {
    /// Displacement east, metres.
    pub dx: f64,
    /// Displacement north, metres.
    pub dy: f64,
    /// Heading change, radians (CCW +).
    pub dtheta: f64,
}

/// Exact arc step for a robot at heading `theta` whose left and right
/// tracks travel `left` and `right` metres (signed), tracks `track_width`
/// apart.
pub fn arc_step(theta: f64, left: f64, right: f64, track_width: f64) -> ArcStep {
    let distance = 0.5 * (right + left);
    let dtheta = (right - left) / track_width;
    let half = 0.5 * dtheta;
    let chord = distance * sinc(half);
    let (s, c) = (theta + half).sin_cos();
    ArcStep {
        dx: chord * c,
        dy: chord * s,
        dtheta,
    }
}

/// Wrap an angle to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::PI;
    if a > -PI && a <= PI {
        return a;
    }
    let mut w = a.rem_euclid(2.0 * PI);
    if w > PI {
        w -= 2.0 * PI;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const W: f64 = 0.205;

    #[test]
    fn straight_line() {
        let s = arc_step(0.3, 0.1, 0.1, W);
        assert!((s.dx - 0.1 * 0.3f64.cos()).abs() < 1e-15);
        assert!((s.dy - 0.1 * 0.3f64.sin()).abs() < 1e-15);
        assert_eq!(s.dtheta, 0.0);
    }

    #[test]
    fn spin_in_place_does_not_translate() {
        let s = arc_step(1.0, -0.05, 0.05, W);
        assert!(s.dx.abs() < 1e-15 && s.dy.abs() < 1e-15);
        assert!((s.dtheta - 0.1 / W).abs() < 1e-15);
    }

    #[test]
    fn quarter_circle_lands_on_the_circle() {
        // Left track on a circle of radius R − W/2, right on R + W/2.
        let r = 0.5;
        let quarter = PI / 2.0;
        let s = arc_step(0.0, (r - W / 2.0) * quarter, (r + W / 2.0) * quarter, W);
        assert!((s.dx - r).abs() < 1e-12, "{}", s.dx);
        assert!((s.dy - r).abs() < 1e-12, "{}", s.dy);
        assert!((s.dtheta - quarter).abs() < 1e-12);
    }

    #[test]
    fn many_small_steps_equal_one_big_arc() {
        let (l, r) = (0.3, 0.5);
        let big = arc_step(0.2, l, r, W);
        let (mut x, mut y, mut th) = (0.0, 0.0, 0.2);
        for _ in 0..1000 {
            let s = arc_step(th, l / 1000.0, r / 1000.0, W);
            x += s.dx;
            y += s.dy;
            th += s.dtheta;
        }
        assert!((x - big.dx).abs() < 1e-12 && (y - big.dy).abs() < 1e-12);
        assert!((th - 0.2 - big.dtheta).abs() < 1e-12);
    }

    #[test]
    fn nearly_straight_is_continuous() {
        let a = arc_step(0.7, 0.1, 0.1 + 1e-12, W);
        let b = arc_step(0.7, 0.1, 0.1, W);
        assert!((a.dx - b.dx).abs() < 1e-12 && (a.dy - b.dy).abs() < 1e-12);
    }

    #[test]
    fn wrap() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert_eq!(wrap_angle(0.5), 0.5);
        assert!((wrap_angle(-2.5 * PI) + 0.5 * PI).abs() < 1e-12);
    }
}
