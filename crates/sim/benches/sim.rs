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

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use fuzzynav_sim::Simulator;

#[path = "support/world.rs"]
mod world;
use world::{cycle, world, Wanderer};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("control_cycle");
    group.throughput(Throughput::Elements(1));
    for (name, obstacles, ring) in [
        ("tag_3_pods_50_obstacles", 50, None),
        ("ring_16_sonars_50_obstacles", 50, Some(16)),
        ("ring_16_sonars_100_obstacles", 100, Some(16)),
    ] {
        let mut sim = Simulator::from_config(world(obstacles, ring), 1).unwrap();
        let mut wanderer = Wanderer::default();
        group.bench_function(name, |b| b.iter(|| cycle(&mut sim, &mut wanderer)));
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
