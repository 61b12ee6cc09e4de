//! Simulated control cycles per second on one core.
//!
//! One cycle is what the navigator does every 200 ms: read every pod
//! (sonar, infrared, tactile), read and clear the encoders, write the
//! motors, and `wait(200 ms)` (20 physics steps of 10 ms). The robot wanders
//! with a simple reactive rule so it keeps moving among the obstacles.
//!
//! Worlds: a 10 m × 10 m walled room with 50 (or 100) obstacles — circles
//! of radius 0.15 m and 0.3 m squares alternating — at the points of the R2
//! low-discrepancy sequence, so `scripts/bench-irsim.py` builds exactly
//! the same world for ir-sim. Run:
//!
//! ```text
//! cargo bench -p fuzzynav-sim --bench sim -- --warm-up-time 1 --measurement-time 3
//! ```

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use fuzzynav_geom::{Circle, Pose, Rect, Shape, Vec2};
use fuzzynav_hal::{MotorCommand, RobotIo};
use fuzzynav_sim::{Mapping, RobotBody, SimConfig, Simulator, StaticObstacle};

/// The benchmark world (mirrored by scripts/bench-irsim.py).
fn world(obstacles: usize, ring: Option<usize>) -> SimConfig {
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

/// One control cycle with a wandering rule: ahead unless something is near
/// in front, then turn on the spot away from the nearer side; back off
/// after a bump.
fn cycle(sim: &mut Simulator, readings: &mut Vec<u8>) {
    readings.clear();
    let mut bumped = false;
    for i in 0..sim.pod_count() {
        let r = sim.read_pod(i).unwrap();
        readings.push(r.sonar);
        bumped |= r.tactile;
    }
    let _ = sim.read_and_clear_encoders().unwrap();
    let n = readings.len();
    let front = readings[if n == 3 { 1 } else { 0 }];
    let (left, right) = if n == 3 {
        (readings[0], readings[2])
    } else {
        (readings[n / 4], readings[3 * n / 4])
    };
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
    let cmd = if bumped {
        MotorCommand {
            left_forward: 0,
            left_reverse: 0x40,
            right_forward: 0,
            right_reverse: 0x40,
        }
    } else if front > 180 {
        spin(left < right)
    } else {
        MotorCommand::forward(0x48, 0x46)
    };
    sim.write_motors(cmd).unwrap();
    sim.wait(Duration::from_millis(200)).unwrap();
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("control_cycle");
    group.throughput(Throughput::Elements(1));
    for (name, obstacles, ring) in [
        ("tag_3_pods_50_obstacles", 50, None),
        ("ring_16_sonars_100_obstacles", 100, Some(16)),
    ] {
        let mut sim = Simulator::from_config(world(obstacles, ring), 1).unwrap();
        let mut readings = Vec::with_capacity(16);
        group.bench_function(name, |b| b.iter(|| cycle(&mut sim, &mut readings)));
        eprintln!(
            "{name}: simulated {:.0} s, {} collisions, pose {:?}",
            sim.time(),
            sim.collisions().len(),
            sim.true_pose()
        );
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
