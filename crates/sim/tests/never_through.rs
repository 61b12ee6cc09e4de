//! Property: whatever the world and the commands, the robot's footprint
//! never overlaps an obstacle or a wall — checked with the geometry crate's
//! own predicates, independently of the simulator's collision kernels.

use std::time::Duration;

use fuzzynav_geom::{Circle, Polygon, Pose, Rect, Segment, Shape, Vec2};
use fuzzynav_hal::{MotorCommand, RobotIo};
use fuzzynav_sim::{Mapping, RobotBody, SimConfig, Simulator, StaticObstacle};
use proptest::prelude::*;

fn edges(v: &[Vec2]) -> impl Iterator<Item = Segment> + '_ {
    (0..v.len()).map(move |i| Segment::new(v[i], v[(i + 1) % v.len()]))
}

/// Does the footprint overlap the shape (touching excluded)?
fn overlaps(footprint: &[Vec2], shape: &Shape) -> bool {
    let fp = Polygon::new(footprint.to_vec()).unwrap();
    match shape {
        Shape::Circle(c) => fp.contains(c.center) || fp.distance_to_boundary(c.center) < c.radius,
        other => {
            let poly = other.to_polygon(1e-3);
            let v = poly.vertices();
            edges(footprint).any(|e| edges(v).any(|o| e.distance_to_segment(&o) == 0.0))
                || footprint.iter().any(|&p| poly.contains(p))
                || v.iter().any(|&p| fp.contains(p))
        }
    }
}

fn command(code: u8) -> MotorCommand {
    // Forward, reverse and mixed drives, from one byte.
    let speed = 0x20 + (code % 0x36);
    match code % 5 {
        0 => MotorCommand::forward(speed, speed),
        1 => MotorCommand::forward(speed, 0x20 + (speed - 0x20) / 2),
        2 => MotorCommand {
            left_forward: 0,
            left_reverse: speed,
            right_forward: speed,
            right_reverse: 0,
        },
        3 => MotorCommand {
            left_forward: 0,
            left_reverse: speed,
            right_forward: 0,
            right_reverse: speed,
        },
        _ => MotorCommand::forward(0x55, speed),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn footprint_never_overlaps(
        obstacles in prop::collection::vec((0.3f64..5.7, 0.3f64..5.7, 0.02f64..0.5, any::<bool>()), 1..14),
        commands in prop::collection::vec(any::<u8>(), 40..80),
        step_ms in prop::sample::select(vec![5u64, 10, 50, 200]),
    ) {
        let mut cfg = SimConfig::new(SimConfig::rectangle(6.0, 6.0), RobotBody::tag(Pose::new(3.0, 3.0, 0.4)));
        cfg.drive.physics_step = step_ms as f64 / 1000.0;
        for &(x, y, size, round) in &obstacles {
            let c = Vec2::new(x, y);
            if c.distance(Vec2::new(3.0, 3.0)) < size + 0.25 {
                continue; // keep the start free
            }
            let shape = if round {
                Shape::Circle(Circle::new(c, size / 2.0).unwrap())
            } else {
                Shape::Rect(Rect::from_center_size(c, size, size * 0.6).unwrap())
            };
            cfg.obstacles.push(StaticObstacle { shape, mapping: Mapping::Unmapped });
        }
        let mut shapes: Vec<Shape> = cfg.obstacles.iter().map(|o| o.shape.clone()).collect();
        // The walls, as thin slabs just outside the arena.
        for (min, max) in [((-1.0, -1.0), (7.0, 0.0)), ((6.0, -1.0), (7.0, 7.0)), ((-1.0, 6.0), (7.0, 7.0)), ((-1.0, -1.0), (0.0, 7.0))] {
            shapes.push(Shape::Rect(Rect::new(Vec2::new(min.0, min.1), Vec2::new(max.0, max.1)).unwrap()));
        }
        let mut sim = Simulator::from_config(cfg, 1).unwrap();
        for code in commands {
            sim.write_motors(command(code)).unwrap();
            for _ in 0..5 {
                sim.wait(Duration::from_millis(200)).unwrap();
                let fp = sim.true_footprint();
                for s in &shapes {
                    prop_assert!(!overlaps(&fp, s), "overlap with {s:?} at {:?}", sim.true_pose());
                }
            }
        }
    }
}
