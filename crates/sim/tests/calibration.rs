//! The thesis's own calibration experiments (ch. 5 §2.3), repeated on the
//! simulator.
//!
//! * Table 2: the robot was timed over a 5 m stretch at each motor voltage;
//!   here too, and every average speed must be within 1 % of the table.
//! * Table 1: a box was placed in front of the robot at 15 cm steps and the
//!   sonar readings noted; here too, and every reading must fall in the
//!   table's band at that range.

use std::time::Duration;

use fuzzynav_geom::{Pose, Rect, Shape, Vec2};
use fuzzynav_hal::{MotorCommand, RobotIo};
use fuzzynav_sim::motor::{track_speed_at_voltage, DacCalibration, TABLE_2};
use fuzzynav_sim::sonar::TABLE_1;
use fuzzynav_sim::{Mapping, RobotBody, SimConfig, Simulator, StaticObstacle};

/// Straight lab floor: 9 m long, 3 m wide; the robot starts 1 m before the
/// first mark (a run-up, as when timing a stretch by hand).
fn lab() -> SimConfig {
    SimConfig::new(
        SimConfig::rectangle(9.0, 3.0),
        RobotBody::tag(Pose::new(0.5, 1.5, 0.0)),
    )
}

const MARK_START: f64 = 1.5;
const MARK_END: f64 = MARK_START + 5.0;

/// Drive with `set` applied and return the time between crossing the two
/// marks (crossings interpolated within 10 ms steps), or `None` if the
/// robot never reached the end mark within `limit` seconds.
fn time_stretch(sim: &mut Simulator, limit: f64) -> Option<f64> {
    let dt = Duration::from_millis(10);
    let mut crossed_start = None;
    let (mut t0, mut x0) = (sim.time(), sim.true_pose().x);
    while sim.time() < limit {
        sim.wait(dt).unwrap();
        let (t1, x1) = (sim.time(), sim.true_pose().x);
        let cross = |mark: f64| t0 + (mark - x0) / (x1 - x0) * (t1 - t0);
        if crossed_start.is_none() && x0 < MARK_START && x1 >= MARK_START {
            crossed_start = Some(cross(MARK_START));
        }
        if x0 < MARK_END && x1 >= MARK_END {
            return Some(cross(MARK_END) - crossed_start?);
        }
        (t0, x0) = (t1, x1);
    }
    None
}

#[test]
fn table_2_speeds_within_one_percent_at_each_voltage() {
    for &(volts, speed) in TABLE_2.iter() {
        let mut sim = Simulator::from_config(lab(), 1).unwrap();
        // The thesis's experiment set motor voltages; `drive_voltages` is
        // that bench supply.
        sim.drive_voltages(volts, volts);
        if speed == 0.0 {
            for _ in 0..50 {
                sim.wait(Duration::from_millis(200)).unwrap();
            }
            assert_eq!(sim.true_pose().x, 0.5, "{volts} V must not move the robot");
            continue;
        }
        let t = time_stretch(&mut sim, 200.0).expect("reaches the 5 m mark");
        let measured = 5.0 / t;
        let error = (measured - speed).abs() / speed;
        assert!(
            error < 0.01,
            "{volts} V: {measured:.5} m/s vs table {speed} m/s ({:.2} %)",
            error * 100.0
        );
        assert!(
            sim.true_pose().y.to_bits() == 1.5f64.to_bits(),
            "straight: no drift"
        );
    }
}

#[test]
fn table_2_through_the_dac_at_each_voltage() {
    // The same experiment with the robot code's DAC counts: the count
    // nearest each voltage, against table 2 read at that count's voltage.
    let dac = DacCalibration::TAG;
    for &(volts, _) in TABLE_2.iter().filter(|(v, _)| *v >= 3.0) {
        let count = dac.count_for_volts(volts).round() as u8;
        let expected = track_speed_at_voltage(dac.volts(count));
        let mut sim = Simulator::from_config(lab(), 1).unwrap();
        sim.write_motors(MotorCommand::forward(count, count))
            .unwrap();
        let t = time_stretch(&mut sim, 200.0).expect("reaches the 5 m mark");
        let error = (5.0 / t - expected).abs() / expected;
        assert!(
            error < 0.01,
            "count {count:#x} ({volts} V): {:.5} vs {expected:.5}",
            5.0 / t
        );
    }
}

#[test]
fn table_2_holds_on_average_with_speed_noise() {
    // Noise on each track's speed averages out over a 5 m run.
    let (volts, speed) = TABLE_2[6];
    let mut cfg = lab();
    cfg.drive.speed_noise = 0.03;
    let mut sim = Simulator::from_config(cfg, 9).unwrap();
    sim.drive_voltages(volts, volts);
    let t = time_stretch(&mut sim, 200.0).expect("reaches the mark");
    assert!(((5.0 / t) - speed).abs() / speed < 0.01);
}

/// A 0.6 m wide box whose near face is `range` metres in front of the front
/// sonar, in a room large enough that nothing else is within 2 m.
fn box_at(range: f64) -> Simulator {
    let mut cfg = SimConfig::new(
        SimConfig::rectangle(10.0, 10.0),
        RobotBody::tag(Pose::new(3.0, 5.0, 0.0)),
    );
    let pod = cfg.robot.pods[1].mount;
    assert_eq!(pod.direction, 0.0, "pod 1 is the front pod");
    let face = 3.0 + pod.x + range;
    cfg.obstacles.push(StaticObstacle {
        shape: Shape::Rect(Rect::new(Vec2::new(face, 4.7), Vec2::new(face + 0.4, 5.3)).unwrap()),
        mapping: Mapping::Unmapped,
    });
    Simulator::from_config(cfg, range.to_bits()).unwrap()
}

#[test]
fn table_1_readings_fall_in_the_band_at_each_range() {
    for &(range, lo, hi) in TABLE_1.iter() {
        let mut sim = box_at(range);
        let (mut min, mut max) = (u8::MAX, u8::MIN);
        for _ in 0..300 {
            let r = sim.read_pod(1).unwrap().sonar;
            assert!(
                (lo..=hi).contains(&r),
                "{range} m: reading {r} outside {lo}–{hi}"
            );
            min = min.min(r);
            max = max.max(r);
        }
        // The spread is the table's: readings cover most of the band.
        assert!(
            f64::from(max - min) >= 0.8 * f64::from(hi - lo),
            "{range} m: readings {min}–{max} do not spread over {lo}–{hi}"
        );
    }
}

#[test]
fn table_1_nothing_within_range_reads_the_far_floor() {
    // The box 2.3 m away, beyond the sonar's 2 m: no echo.
    let mut sim = box_at(2.3);
    assert!((0..50).all(|_| sim.read_pod(1).unwrap().sonar == 6));
}

#[test]
fn table_1_mean_falls_linearly_from_077_to_140_m() {
    // The thesis: "the plot is linear between the range 0.77–1.40 metres".
    let mean = |range: f64| {
        let mut sim = box_at(range);
        (0..400)
            .map(|_| f64::from(sim.read_pod(1).unwrap().sonar))
            .sum::<f64>()
            / 400.0
    };
    let ranges = [0.80, 0.95, 1.10, 1.25];
    let means: Vec<f64> = ranges.iter().map(|&r| mean(r)).collect();
    let slopes: Vec<f64> = means.windows(2).map(|w| (w[1] - w[0]) / 0.15).collect();
    for s in &slopes {
        assert!(
            (-370.0..=-290.0).contains(s),
            "slope {s} counts/m; means {means:?}"
        );
    }
}
