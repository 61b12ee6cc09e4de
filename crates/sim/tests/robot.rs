//! Behaviour of the simulated robot as the robot side sees it.

use std::time::Duration;

use fuzzynav_geom::{Circle, Pose, Rect, Shape, Vec2};
use fuzzynav_hal::constants::{DAC_FULL, METRES_PER_PULSE};
use fuzzynav_hal::{MotorCommand, RobotIo};
use fuzzynav_sim::{
    Mapping, MovingObstacle, MovingPath, ObstacleKind, Repeat, RobotBody, SimConfig, Simulator,
    StaticObstacle,
};

const CYCLE: Duration = Duration::from_millis(200);

fn room(start: Pose) -> SimConfig {
    SimConfig::new(SimConfig::rectangle(10.0, 10.0), RobotBody::tag(start))
}

fn boxed(x0: f64, y0: f64, x1: f64, y1: f64, mapping: Mapping) -> StaticObstacle {
    StaticObstacle {
        shape: Shape::Rect(Rect::new(Vec2::new(x0, y0), Vec2::new(x1, y1)).unwrap()),
        mapping,
    }
}

fn run(sim: &mut Simulator, cmd: MotorCommand, seconds: f64) {
    sim.write_motors(cmd).unwrap();
    for _ in 0..(seconds / 0.2).round() as usize {
        sim.wait(CYCLE).unwrap();
    }
}

#[test]
fn full_speed_straight_line() {
    let mut sim = Simulator::from_config(room(Pose::new(1.0, 5.0, 0.0)), 1).unwrap();
    run(&mut sim, MotorCommand::forward(DAC_FULL, DAC_FULL), 10.0);
    let p = sim.true_pose();
    // 10 s at 0.2778 m/s less what the lag loses, τ·v.
    let tau = sim.config().drive.motor_time_constant;
    let expected = 1.0 + 0.2778 * (10.0 - tau);
    assert!((p.x - expected).abs() < 1e-6, "x = {}", p.x);
    assert!((p.y - 5.0).abs() < 1e-12 && p.theta.abs() < 1e-12);
    assert!(sim.collisions().is_empty());
}

#[test]
fn reverse_channels_drive_backwards() {
    let mut sim = Simulator::from_config(room(Pose::new(5.0, 5.0, 0.0)), 1).unwrap();
    let back = MotorCommand {
        left_forward: 0x00,
        left_reverse: 0x40,
        right_forward: 0x00,
        right_reverse: 0x40,
    };
    run(&mut sim, back, 4.0);
    assert!(sim.true_pose().x < 4.7);
}

#[test]
fn opposite_tracks_spin_in_place() {
    let mut sim = Simulator::from_config(room(Pose::new(5.0, 5.0, 0.0)), 1).unwrap();
    let spin = MotorCommand {
        left_forward: 0x00,
        left_reverse: 0x40,
        right_forward: 0x40,
        right_reverse: 0x00,
    };
    run(&mut sim, spin, 0.4);
    let p = sim.true_pose();
    assert!((p.x - 5.0).abs() < 1e-9 && (p.y - 5.0).abs() < 1e-9);
    // ω = 2 v / W with v(8.04 V) = 0.2187 m/s, less what the lag loses.
    let tau = sim.config().drive.motor_time_constant;
    let expected = 2.0 * 0.2187 / 0.205 * (0.4 - tau * (1.0 - (-0.4 / tau).exp()));
    assert!(
        (p.theta - expected).abs() < 0.01,
        "turned CCW: θ = {} vs {expected}",
        p.theta
    );
}

#[test]
fn right_track_faster_turns_counter_clockwise() {
    let mut sim = Simulator::from_config(room(Pose::new(3.0, 3.0, 0.0)), 1).unwrap();
    run(&mut sim, MotorCommand::forward(0x38, 0x48), 2.0);
    let p = sim.true_pose();
    assert!(p.theta > 0.1 && p.y > 3.0, "{p:?}");
}

#[test]
fn encoders_count_track_travel() {
    let mut sim = Simulator::from_config(room(Pose::new(1.0, 5.0, 0.0)), 1).unwrap();
    run(&mut sim, MotorCommand::forward(0x40, 0x40), 10.0);
    let counts = sim.read_and_clear_encoders().unwrap();
    let travelled = sim.true_pose().x - 1.0;
    let expected = (travelled / METRES_PER_PULSE).floor() as u32;
    assert_eq!(counts.left, expected);
    assert_eq!(counts.right, expected);
    assert_eq!(
        sim.read_and_clear_encoders().unwrap().left,
        0,
        "cleared on read"
    );
}

#[test]
fn slip_makes_the_robot_fall_short_of_its_encoders() {
    let mut cfg = room(Pose::new(1.0, 5.0, 0.0));
    cfg.drive.slip = 0.1;
    let mut sim = Simulator::from_config(cfg, 1).unwrap();
    run(&mut sim, MotorCommand::forward(0x40, 0x40), 10.0);
    let by_encoder = sim.read_and_clear_encoders().unwrap().left as f64 * METRES_PER_PULSE;
    let real = sim.true_pose().x - 1.0;
    assert!(
        (real / by_encoder - 0.9).abs() < 0.02,
        "{real} vs {by_encoder}"
    );
}

#[test]
fn wall_stops_the_robot_and_fires_the_front_tactile() {
    let mut sim = Simulator::from_config(room(Pose::new(8.0, 5.0, 0.0)), 1).unwrap();
    run(&mut sim, MotorCommand::forward(DAC_FULL, DAC_FULL), 20.0);
    let p = sim.true_pose();
    let front = p.x + 0.15;
    assert!(
        front <= 10.0 && front > 10.0 - 1e-3,
        "stopped at the wall: {front}"
    );
    assert_eq!(sim.collisions().len(), 1, "pushing on counts once");
    let c = sim.collisions()[0];
    assert_eq!(c.obstacle.kind, ObstacleKind::Wall);
    assert_eq!(c.pod, Some(1));
    let front_pod = sim.read_pod(1).unwrap();
    assert!(front_pod.tactile && front_pod.infrared);
    assert_eq!(front_pod.sonar, 255);
    assert!(!sim.read_pod(0).unwrap().tactile);
    // Backing off releases the switch.
    let back = MotorCommand {
        left_forward: 0,
        left_reverse: 0x40,
        right_forward: 0,
        right_reverse: 0x40,
    };
    run(&mut sim, back, 1.0);
    assert!(!sim.read_pod(1).unwrap().tactile);
    assert!(sim.in_contact().is_none());
    // Driving in again is a second collision.
    run(&mut sim, MotorCommand::forward(DAC_FULL, DAC_FULL), 5.0);
    assert_eq!(sim.collisions().len(), 2);
}

#[test]
fn side_contact_fires_the_side_pod() {
    // Turning on the spot next to a box on the left.
    let mut cfg = room(Pose::new(5.0, 5.0, 0.0));
    cfg.obstacles
        .push(boxed(4.9, 5.145, 5.1, 5.4, Mapping::Unmapped));
    let mut sim = Simulator::from_config(cfg, 1).unwrap();
    let spin = MotorCommand {
        left_forward: 0,
        left_reverse: 0x40,
        right_forward: 0x40,
        right_reverse: 0,
    };
    run(&mut sim, spin, 3.0);
    assert_eq!(sim.collisions().len(), 1);
    assert_eq!(sim.collisions()[0].obstacle.kind, ObstacleKind::Unmapped);
    assert!(sim.read_pod(0).unwrap().tactile, "left pod");
}

#[test]
fn thin_obstacle_is_never_passed_through() {
    // A 1 mm post straight ahead.
    let mut cfg = room(Pose::new(1.0, 5.0, 0.0));
    cfg.obstacles.push(StaticObstacle {
        shape: Shape::Circle(Circle::new(Vec2::new(3.0, 5.0), 0.0005).unwrap()),
        mapping: Mapping::Unmapped,
    });
    cfg.drive.physics_step = 0.2; // coarse steps make tunnelling easy
    let mut sim = Simulator::from_config(cfg, 1).unwrap();
    run(&mut sim, MotorCommand::forward(DAC_FULL, DAC_FULL), 20.0);
    assert_eq!(sim.collisions().len(), 1);
    assert!(sim.true_pose().x + 0.15 <= 3.0 - 0.0005 + 1e-9);
}

#[test]
fn moving_obstacle_moves_and_is_seen() {
    let mut cfg = room(Pose::new(2.0, 5.0, 0.0));
    cfg.moving.push(MovingObstacle {
        shape: Shape::Circle(Circle::new(Vec2::new(3.0, 1.0), 0.2).unwrap()),
        path: MovingPath::Velocity(Vec2::new(0.0, 0.5)),
    });
    let mut sim = Simulator::from_config(cfg, 1).unwrap();
    assert_eq!(sim.read_pod(1).unwrap().sonar, 6, "nothing ahead at first");
    for _ in 0..40 {
        sim.wait(CYCLE).unwrap();
    }
    // At t = 8 s the disc is at (3, 5): 0.65 m in front of the front pod.
    let s = sim.read_pod(1).unwrap().sonar;
    assert!(s >= 236, "reading {s}");
    let at = sim.moving_obstacles_at(8.0);
    match &at[0] {
        Shape::Circle(c) => assert!((c.center.y - 5.0).abs() < 1e-12),
        other => panic!("{other:?}"),
    }
}

#[test]
fn moving_obstacle_hitting_a_standing_robot_is_a_collision() {
    let mut cfg = room(Pose::new(5.0, 5.0, 0.0));
    cfg.moving.push(MovingObstacle {
        shape: Shape::Circle(Circle::new(Vec2::new(5.0, 2.0), 0.2).unwrap()),
        path: MovingPath::Waypoints {
            points: vec![Vec2::new(5.0, 2.0), Vec2::new(5.0, 8.0)],
            speed: 0.5,
            repeat: Repeat::Stop,
        },
    });
    let mut sim = Simulator::from_config(cfg, 1).unwrap();
    for _ in 0..50 {
        sim.wait(CYCLE).unwrap();
    }
    assert_eq!(sim.collisions().len(), 1);
    assert_eq!(sim.collisions()[0].obstacle.kind, ObstacleKind::Moving);
    assert_eq!(sim.collisions()[0].pod, Some(2), "hit from the right");
}

#[test]
fn bad_pod_index_is_an_error() {
    let mut sim = Simulator::from_config(room(Pose::new(5.0, 5.0, 0.0)), 1).unwrap();
    assert!(sim.read_pod(3).is_err());
}

#[test]
fn start_in_an_obstacle_is_rejected() {
    let mut cfg = room(Pose::new(5.0, 5.0, 0.0));
    cfg.obstacles
        .push(boxed(5.1, 4.0, 6.0, 6.0, Mapping::Known));
    assert!(Simulator::from_config(cfg, 1).is_err());
    let cfg = room(Pose::new(11.0, 5.0, 0.0));
    assert!(Simulator::from_config(cfg, 1).is_err());
}

#[test]
fn nonsense_settings_are_rejected() {
    let mut cfg = room(Pose::new(5.0, 5.0, 0.0));
    cfg.drive.physics_step = 0.0;
    assert!(Simulator::from_config(cfg.clone(), 1).is_err());
    cfg.drive.physics_step = 0.01;
    cfg.robot.track_width = 0.0;
    assert!(Simulator::from_config(cfg.clone(), 1).is_err());
    cfg.robot.track_width = 0.205;
    cfg.robot.pods[0].mount.beam_width = 7.0;
    assert!(Simulator::from_config(cfg, 1).is_err());
}

#[test]
fn touching_robot_scrapes_along_instead_of_wedging() {
    // Driving along a wall just touching it on the right, veering slightly
    // into it: the first touch stops the robot (one collision), after that
    // it scrapes along the wall instead of sticking.
    let mut sim = Simulator::from_config(room(Pose::new(2.0, 0.14, 0.0)), 1).unwrap();
    run(&mut sim, MotorCommand::forward(0x46, 0x45), 10.0);
    let p = sim.true_pose();
    assert!(p.x > 3.5, "moved on along the wall: {p:?}");
    assert!(
        p.y - 0.13 * p.theta.cos() >= -1e-9,
        "never inside the wall: {p:?}"
    );
    assert_eq!(sim.collisions().len(), 1);
    assert_eq!(sim.collisions()[0].obstacle.kind, ObstacleKind::Wall);
    assert_eq!(sim.collisions()[0].pod, Some(2), "the right pod felt it");
}
