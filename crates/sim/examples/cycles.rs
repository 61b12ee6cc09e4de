//! Run the benchmark world for N control cycles and print the rate:
//!
//! ```text
//! cargo run --release -p fuzzynav-sim --example cycles -- 50 0 100000   # obstacles, ring size (0: Tag pods), cycles
//! perf stat -e task-clock target/release/examples/cycles 50 0 100000    # CPU time on a loaded machine
//! ```

use std::time::Instant;

use fuzzynav_sim::Simulator;

#[path = "../benches/support/world.rs"]
mod world;

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("usage: cycles OBSTACLES RING CYCLES"))
        .collect();
    let [obstacles, ring, n] = args[..] else {
        eprintln!("usage: cycles OBSTACLES RING CYCLES  (RING 0: the Tag robot's 3 pods)");
        std::process::exit(2);
    };
    let ring = (ring > 0).then_some(ring);
    let mut sim = Simulator::from_config(world::world(obstacles, ring), 1).expect("valid world");
    let mut wanderer = world::Wanderer::default();
    let t = Instant::now();
    for _ in 0..n {
        world::cycle(&mut sim, &mut wanderer);
    }
    let s = t.elapsed().as_secs_f64();
    println!(
        "{obstacles} obstacles, {} pods: {n} cycles in {s:.3} s = {:.0} cycles/s (wall); {} collisions, {:.0} s simulated, {:.0} m of track",
        ring.unwrap_or(3),
        n as f64 / s,
        sim.collisions().len(),
        sim.time(),
        sim.total_pulses().0 as f64 * fuzzynav_hal::constants::METRES_PER_PULSE
    );
}
