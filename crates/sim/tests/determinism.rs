//! Same scenario and seed: same run, bit for bit; another seed: another run.

use std::time::Duration;

use fuzzynav_hal::{MotorCommand, RobotIo};
use fuzzynav_sim::Simulator;
use fuzzynav_world::Scenario;

fn example() -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/example.toml");
    let mut s = Scenario::load(path).expect("scenarios/example.toml loads");
    // Every random process on.
    s.sim.slip = 0.02;
    s.sim.slip_noise = 0.01;
    s.sim.speed_noise = 0.02;
    s.sim.crosstalk = true;
    s
}

/// A crude wall-bouncing driver that reacts to the sensors, so sensor noise
/// feeds back into the trajectory.
fn drive(seed: u64) -> (Vec<u8>, Vec<u8>) {
    let mut sim = Simulator::new(&example(), seed).unwrap();
    sim.enable_log();
    for cycle in 0..600 {
        let front = sim.read_pod(1).unwrap();
        let left = sim.read_pod(0).unwrap();
        let right = sim.read_pod(2).unwrap();
        let _ = sim.read_and_clear_encoders().unwrap();
        let cmd = if front.sonar > 200 || front.tactile {
            if left.sonar < right.sonar {
                MotorCommand::forward(0x20, 0x45)
            } else {
                MotorCommand::forward(0x45, 0x20)
            }
        } else {
            MotorCommand::forward(0x40 + (cycle % 7) as u8, 0x40)
        };
        sim.write_motors(cmd).unwrap();
        sim.wait(Duration::from_millis(200)).unwrap();
    }
    let log = sim.take_log().unwrap();
    let (mut csv, mut json) = (Vec::new(), Vec::new());
    log.write_csv(&mut csv).unwrap();
    log.write_json(&mut json).unwrap();
    (csv, json)
}

#[test]
fn same_seed_same_run_bit_for_bit() {
    let a = drive(42);
    let b = drive(42);
    assert_eq!(a.0, b.0, "CSV logs differ");
    assert_eq!(a.1, b.1, "JSON logs differ");
    let c = drive(43);
    assert_ne!(a.0, c.0, "another seed must give another run");
}

#[test]
fn log_has_a_row_per_cycle_and_parses() {
    let (csv, json) = drive(1);
    let text = String::from_utf8(csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("time,x,y,theta,"));
    assert!(header.ends_with("pod2_sonar,pod2_infrared,pod2_tactile"));
    let columns = header.split(',').count();
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 600);
    assert!(rows.iter().all(|r| r.split(',').count() == columns));
    let v: serde_json::Value = serde_json::from_slice(&json).unwrap();
    assert_eq!(v["pod_count"], 3);
    assert_eq!(v["records"].as_array().unwrap().len(), 600);
    assert!((v["records"][599]["time"].as_f64().unwrap() - 120.0).abs() < 1e-9);
    // Collisions appear in full, matching the records' counts.
    let total = v["records"][599]["total_collisions"].as_u64().unwrap();
    assert_eq!(v["collisions"].as_array().unwrap().len() as u64, total);
    if total > 0 {
        assert!(v["collisions"][0]["obstacle"]["kind"].is_string());
    }
}
