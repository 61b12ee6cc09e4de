//! The benchmark world and driving rule, shared by `benches/sim.rs` and
//! `examples/cycles.rs` (and mirrored by `scripts/bench-irsim.py`).
//!
//! A 10 m × 10 m walled room with 50 (or 100) obstacles — circles of radius
//! 0.15 m and 0.3 m squares alternating — at the points of the R2
//! low-discrepancy sequence; the robot starts at (5, 5) heading 0.3 rad.

use std::time::Duration;

use fuzzynav_geom::{Circle, Pose, Rect, Shape, Vec2};
use fuzzynav_hal::{MotorCommand, RobotIo};
use fuzzynav_sim::{Mapping, RobotBody, SimConfig, Simulator, StaticObstacle};

/// The benchmark world (mirrored by scripts/bench-irsim.py).
pub fn world(obstacles: usize, ring: Option<usize>) -> SimConfig {
    let start = Vec2::new(5.0, 5.0);
    let mut body = RobotBody::tag(Pose::new(start.x, start.y, 0.3));
    if let Some(n) = ring {
        body = body.with_ring(n);
    }
    let mut cfg = SimConfig::new(SimConfig::rectangle(10.0, 10.0), body);
    // R2 sequence (Roberts 2018): plastic-number fractions.
    let (a1, a2) = (0.754_877_666_246_692_7, 0.569_840_290_998_053_3);
    let mut placed = 0;
    let mut i = 0u32;
    while placed < obstacles {
        i += 1;
        let c = Vec2::new(
            0.5 + 9.0 * (0.5 + a1 * f64::from(i)).fract(),
            0.5 + 9.0 * (0.5 + a2 * f64::from(i)).fract(),
        );
        if c.distance(start) < 0.8 {
            continue;
        }
        let shape = if placed % 2 == 0 {
            Shape::Circle(Circle::new(c, 0.15).unwrap())
        } else {
            Shape::Rect(Rect::from_center_size(c, 0.3, 0.3).unwrap())
        };
        cfg.obstacles.push(StaticObstacle {
            shape,
            mapping: if placed % 3 == 0 {
                Mapping::Unmapped
            } else {
                Mapping::Known
            },
        });
        placed += 1;
    }
    cfg
}

/// The wandering rule's memory.
#[derive(Debug, Default)]
pub struct Wanderer {
    /// Turning on the spot: the direction (CCW?) and for how many cycles.
    spin: Option<(bool, u32)>,
    /// Cycles left of forced straight driving (to leave a pocket).
    escape: u32,
    /// Cycles left of backing off after a bump, and the way to turn after.
    backoff: (u32, bool),
}

/// One control cycle with a wandering rule: ahead unless a pod looking
/// ahead sees something within about 0.85 m, then turn on the spot towards
/// the clearer side (keeping that direction until the way is clear, at most
/// 20 cycles, then pushing on ahead for 5); after a bump in front, back
/// off for 3 cycles and turn away from the side that touched; after a bump
/// behind, drive ahead.
pub fn cycle(sim: &mut Simulator, w: &mut Wanderer) {
    let (mut front, mut left, mut right) = (0u8, 0u8, 0u8);
    let mut bump: Option<f64> = None; // direction of the pod that touched
    for i in 0..sim.pod_count() {
        let r = sim.read_pod(i).unwrap();
        let dir = sim.pod_mounts()[i].direction;
        if dir.abs() <= 50f64.to_radians() {
            front = front.max(r.sonar);
        }
        if (30f64.to_radians()..=120f64.to_radians()).contains(&dir) {
            left = left.max(r.sonar);
        }
        if (-120f64.to_radians()..=-30f64.to_radians()).contains(&dir) {
            right = right.max(r.sonar);
        }
        if r.tactile {
            bump = Some(dir);
        }
    }
    let _ = sim.read_and_clear_encoders().unwrap();
    let spin = |ccw: bool| {
        let (f, r) = (0x40, 0x00);
        if ccw {
            MotorCommand {
                left_forward: r,
                left_reverse: f,
                right_forward: f,
                right_reverse: r,
            }
        } else {
            MotorCommand {
                left_forward: f,
                left_reverse: r,
                right_forward: r,
                right_reverse: f,
            }
        }
    };
    let ahead = MotorCommand::forward(0x48, 0x46);
    let back = MotorCommand {
        left_forward: 0,
        left_reverse: 0x40,
        right_forward: 0,
        right_reverse: 0x40,
    };
    let cmd = if let Some(dir) = bump {
        w.spin = None;
        w.escape = 0;
        if dir.abs() < std::f64::consts::FRAC_PI_2 {
            // Touched in front: back off, then turn away (left if the
            // touch was on the right).
            w.backoff = (3, dir <= 0.0);
            back
        } else {
            ahead
        }
    } else if w.backoff.0 > 0 {
        w.backoff.0 -= 1;
        if w.backoff.0 == 0 {
            w.spin = Some((w.backoff.1, 15));
        }
        back
    } else if let Some((ccw, cycles @ 15..=19)) = w.spin {
        // Keep turning after a bump for a few cycles, whatever the sonars say.
        w.spin = Some((ccw, cycles + 1));
        spin(ccw)
    } else if w.escape > 0 {
        w.escape -= 1;
        ahead
    } else if front > 180 {
        let (ccw, cycles) = w.spin.unwrap_or((left < right, 0));
        if cycles >= 20 {
            w.spin = None;
            w.escape = 5;
            ahead
        } else {
            w.spin = Some((ccw, cycles + 1));
            spin(ccw)
        }
    } else {
        w.spin = None;
        ahead
    };
    sim.write_motors(cmd).unwrap();
    sim.wait(Duration::from_millis(200)).unwrap();
}
