//! Repeat the thesis's calibration experiments on the simulator and print
//! them next to the thesis's tables (ch. 5 §2.3):
//!
//! ```text
//! cargo run --release -p fuzzynav-sim --example calibrate
//! ```

use std::time::Duration;

use fuzzynav_geom::{Pose, Rect, Shape, Vec2};
use fuzzynav_hal::RobotIo;
use fuzzynav_sim::motor::TABLE_2;
use fuzzynav_sim::sonar::TABLE_1;
use fuzzynav_sim::{Mapping, RobotBody, SimConfig, Simulator, StaticObstacle};

/// Time a 5 m stretch after a 1 m run-up at `volts` on both tracks.
fn timed_speed(volts: f64) -> Option<f64> {
    let cfg = SimConfig::new(
        SimConfig::rectangle(9.0, 3.0),
        RobotBody::tag(Pose::new(0.5, 1.5, 0.0)),
    );
    let mut sim = Simulator::from_config(cfg, 1).expect("valid lab");
    sim.drive_voltages(volts, volts);
    let (start, end) = (1.5, 6.5);
    let (mut t0, mut x0, mut t_start) = (0.0, sim.true_pose().x, None);
    while sim.time() < 300.0 {
        sim.wait(Duration::from_millis(10)).unwrap();
        let (t1, x1) = (sim.time(), sim.true_pose().x);
        let at = |mark: f64| t0 + (mark - x0) / (x1 - x0) * (t1 - t0);
        if t_start.is_none() && x0 < start && x1 >= start {
            t_start = Some(at(start));
        }
        if x0 < end && x1 >= end {
            return Some(5.0 / (at(end) - t_start?));
        }
        (t0, x0) = (t1, x1);
    }
    None
}

/// 500 front-sonar readings of a box whose face is `range` m away.
fn readings(range: f64) -> Vec<u8> {
    let mut cfg = SimConfig::new(
        SimConfig::rectangle(10.0, 10.0),
        RobotBody::tag(Pose::new(3.0, 5.0, 0.0)),
    );
    let face = 3.0 + cfg.robot.pods[1].mount.x + range;
    cfg.obstacles.push(StaticObstacle {
        shape: Shape::Rect(Rect::new(Vec2::new(face, 4.7), Vec2::new(face + 0.4, 5.3)).unwrap()),
        mapping: Mapping::Unmapped,
    });
    let mut sim = Simulator::from_config(cfg, 7).expect("valid room");
    (0..500).map(|_| sim.read_pod(1).unwrap().sonar).collect()
}

fn main() {
    println!("Table 2 — motor voltage vs speed (5 m stretch, timed)");
    println!(
        "{:>6} {:>12} {:>12} {:>8}",
        "volts", "thesis m/s", "sim m/s", "error"
    );
    for &(v, speed) in TABLE_2.iter().skip(1) {
        match timed_speed(v) {
            Some(s) => println!(
                "{v:>6.1} {speed:>12.4} {s:>12.4} {:>7.2}%",
                (s - speed) / speed * 100.0
            ),
            None => println!("{v:>6.1} {speed:>12.4} {:>12} {:>8}", "no motion", "-"),
        }
    }
    println!();
    println!("Table 1 — range vs sonar reading (box in front, 500 readings)");
    println!(
        "{:>7} {:>10} {:>10} {:>8}",
        "range", "thesis", "sim", "mean"
    );
    for &(r, lo, hi) in TABLE_1.iter() {
        let rs = readings(r);
        let (min, max) = (rs.iter().min().unwrap(), rs.iter().max().unwrap());
        let mean = rs.iter().map(|&x| f64::from(x)).sum::<f64>() / rs.len() as f64;
        println!(
            "{r:>7.2} {:>10} {:>10} {mean:>8.1}",
            format!("{lo}-{hi}"),
            format!("{min}-{max}")
        );
    }
}
