//! Sonar, infrared and pod-layout behaviour against hand-computed geometry.

use std::f64::consts::FRAC_PI_4;

use fuzzynav_geom::{Circle, Polygon, Pose, Rect, Shape, Vec2};
use fuzzynav_hal::{PodMount, RobotIo};
use fuzzynav_sim::sonar::reading_band;
use fuzzynav_sim::{Mapping, RobotBody, SimConfig, SimPod, Simulator, Specular, StaticObstacle};
use fuzzynav_world::Scenario;

fn obstacle(shape: Shape) -> StaticObstacle {
    StaticObstacle {
        shape,
        mapping: Mapping::Known,
    }
}

/// One pod at the robot centre looking ahead (+x), noise-free readings.
fn one_pod(rays: usize, beam_deg: f64) -> SimConfig {
    let mut body = RobotBody::tag(Pose::new(2.0, 5.0, 0.0));
    body.pods = vec![SimPod {
        mount: PodMount {
            x: 0.0,
            y: 0.0,
            direction: 0.0,
            beam_width: beam_deg.to_radians(),
            max_range: 2.0,
        },
        infrared_range: 0.35,
    }];
    let mut cfg = SimConfig::new(SimConfig::rectangle(20.0, 10.0), body);
    cfg.sonar.rays = rays;
    cfg.sonar.spread = 0.0;
    cfg
}

fn mid_reading(range: f64) -> u8 {
    let (lo, hi) = reading_band(range);
    (0.5 * (lo + hi)).round() as u8
}

/// A long thin wall through `(x, 5)` turned `angle` from facing the pod.
fn oblique_wall(x: f64, angle: f64) -> StaticObstacle {
    let along = Vec2::from_angle(angle + std::f64::consts::FRAC_PI_2);
    let normal = Vec2::from_angle(angle);
    let c = Vec2::new(x, 5.0);
    let v = vec![
        c - along * 1.5,
        c + along * 1.5,
        c + along * 1.5 + normal * 0.1,
        c - along * 1.5 + normal * 0.1,
    ];
    obstacle(Shape::Polygon(Polygon::new(v).unwrap()))
}

#[test]
fn head_on_wall_reads_its_range() {
    let mut cfg = one_pod(5, 30.0);
    cfg.obstacles.push(oblique_wall(3.0, 0.0));
    let mut sim = Simulator::from_config(cfg, 1).unwrap();
    assert_eq!(sim.read_pod(0).unwrap().sonar, mid_reading(1.0));
}

#[test]
fn oblique_wall_beyond_the_specular_angle_is_lost() {
    // Wall turned 50°: every ray of the 30° beam meets it at 35°–65°,
    // beyond a 30° specular angle.
    let mut cfg = one_pod(5, 30.0);
    cfg.obstacles.push(oblique_wall(3.0, 50f64.to_radians()));
    cfg.sonar.specular = Specular::Lost;
    let mut lost = Simulator::from_config(cfg.clone(), 1).unwrap();
    assert_eq!(lost.read_pod(0).unwrap().sonar, 6, "echo reflected away");
    // Specular reflection off: the same wall is seen.
    cfg.sonar.specular_angle = 90f64.to_radians();
    let mut seen = Simulator::from_config(cfg, 1).unwrap();
    assert!(seen.read_pod(0).unwrap().sonar > 150);
}

#[test]
fn multipath_sees_the_mirror_image_further_away() {
    // One ray along +x hits a 45° mirror 1 m ahead and turns to +y; a wall
    // square to the reflected ray 0.5 m above returns it: path 1.5 m.
    let mut cfg = one_pod(1, 1.0);
    let mirror = Polygon::new(vec![
        Vec2::new(2.7, 4.7),
        Vec2::new(3.3, 5.3),
        Vec2::new(3.4, 5.2),
        Vec2::new(2.8, 4.6),
    ])
    .unwrap();
    cfg.obstacles.push(obstacle(Shape::Polygon(mirror)));
    cfg.obstacles.push(obstacle(Shape::Rect(
        Rect::new(Vec2::new(2.0, 5.5), Vec2::new(4.0, 5.6)).unwrap(),
    )));
    cfg.sonar.specular_angle = FRAC_PI_4 - 0.05;
    let mut sim = Simulator::from_config(cfg.clone(), 1).unwrap();
    assert_eq!(
        sim.read_pod(0).unwrap().sonar,
        mid_reading(1.5),
        "ghost at 1.5 m, not 1 m"
    );
    cfg.sonar.specular = Specular::Lost;
    let mut lost = Simulator::from_config(cfg, 1).unwrap();
    assert_eq!(lost.read_pod(0).unwrap().sonar, 6);
}

#[test]
fn nearest_ray_of_the_cone_wins() {
    // A post 1.2 m ahead, 0.25 m off the axis: only an edge ray (15°)
    // sees it, at its own range, not the axis distance.
    let mut cfg = one_pod(7, 30.0);
    let post = Vec2::new(2.0 + 1.2, 5.0 + 1.2 * 15f64.to_radians().tan());
    cfg.obstacles
        .push(obstacle(Shape::Circle(Circle::new(post, 0.03).unwrap())));
    let mut sim = Simulator::from_config(cfg.clone(), 1).unwrap();
    let expected = (post - Vec2::new(2.0, 5.0)).length() - 0.03;
    assert_eq!(sim.read_pod(0).unwrap().sonar, mid_reading(expected));
    // A single axial ray misses it.
    cfg.sonar.rays = 1;
    let mut narrow = Simulator::from_config(cfg, 1).unwrap();
    assert_eq!(narrow.read_pod(0).unwrap().sonar, 6);
}

#[test]
fn minimum_range_blinds_the_sonar_close_up() {
    let mut cfg = one_pod(5, 30.0);
    cfg.obstacles.push(oblique_wall(2.3, 0.0));
    cfg.sonar.min_range = 0.4;
    let mut sim = Simulator::from_config(cfg, 1).unwrap();
    let r = sim.read_pod(0).unwrap();
    assert_eq!(r.sonar, 6, "0.3 m is inside the ring-down");
    assert!(r.infrared, "the infrared covers the sonar's blind zone");
}

#[test]
fn infrared_sees_only_close_and_narrow() {
    let mut cfg = one_pod(5, 30.0);
    cfg.obstacles.push(oblique_wall(2.3, 0.0));
    let mut near = Simulator::from_config(cfg, 1).unwrap();
    assert!(near.read_pod(0).unwrap().infrared);
    let mut cfg = one_pod(5, 30.0);
    cfg.obstacles.push(oblique_wall(2.5, 0.0));
    let mut far = Simulator::from_config(cfg, 1).unwrap();
    assert!(!far.read_pod(0).unwrap().infrared, "0.5 m is beyond 0.35 m");
    // A post 0.25 m ahead but 10° off the axis: outside the 5° beam.
    let mut cfg = one_pod(7, 30.0);
    let post = Vec2::new(
        2.0 + 0.25 * 10f64.to_radians().cos(),
        5.0 + 0.25 * 10f64.to_radians().sin(),
    );
    cfg.obstacles
        .push(obstacle(Shape::Circle(Circle::new(post, 0.01).unwrap())));
    let mut side = Simulator::from_config(cfg, 1).unwrap();
    let r = side.read_pod(0).unwrap();
    assert!(
        !r.infrared && r.sonar == 255,
        "sonar sees it, infrared does not"
    );
}

#[test]
fn crosstalk_hears_the_neighbours_echo() {
    // Two pods at the centre, looking 0° and 12°, one ray each; a post on
    // the 0° axis 1 m out is in pod 1's 30° beam but not on its ray.
    let mut cfg = one_pod(1, 30.0);
    let mut second = cfg.robot.pods[0];
    second.mount.direction = 12f64.to_radians();
    cfg.robot.pods.push(second);
    cfg.obstacles.push(obstacle(Shape::Circle(
        Circle::new(Vec2::new(3.05, 5.0), 0.05).unwrap(),
    )));
    let mut quiet = Simulator::from_config(cfg.clone(), 1).unwrap();
    assert_eq!(quiet.read_pod(1).unwrap().sonar, 6);
    cfg.sonar.crosstalk = 1.0;
    let mut noisy = Simulator::from_config(cfg, 1).unwrap();
    assert_eq!(noisy.read_pod(1).unwrap().sonar, mid_reading(1.0));
}

#[test]
fn readings_are_high_near_and_low_far_for_the_tag_pods() {
    // The default robot facing a wall 0.8 m ahead of its front pod: the
    // side pods (30° off, on the corners) see it further away, the same on
    // both sides.
    let mut cfg = SimConfig::new(
        SimConfig::rectangle(10.0, 10.0),
        RobotBody::tag(Pose::new(9.05, 5.0, 0.0)),
    );
    cfg.sonar.spread = 0.0;
    let mut sim = Simulator::from_config(cfg, 1).unwrap();
    let [l, f, r] = [0, 1, 2].map(|i| sim.read_pod(i).unwrap().sonar);
    assert_eq!(f, mid_reading(0.8));
    assert!(l < f && l > 6 && l == r, "left {l}, front {f}, right {r}");
}

#[test]
fn ring_of_sixteen_from_a_scenario() {
    let text = r#"
        goal = [2.0, 2.5]
        [arena]
        width = 3.0
        height = 3.0
        [robot]
        start = { x = 1.5, y = 1.5, heading = 0 }
        pods = { ring = 16 }
    "#;
    let scenario = Scenario::from_toml_str(text, "ring.toml").unwrap();
    let mut sim = Simulator::new(&scenario, 3).unwrap();
    assert_eq!(sim.pod_count(), 16);
    // In a 3 m room every pod hears a wall within 2 m (some by a bounce).
    for i in 0..16 {
        let s = sim.read_pod(i).unwrap().sonar;
        assert!(s > 6, "pod {i} reads {s}");
    }
}

#[test]
fn sensor_reads_do_not_change_the_trajectory() {
    use fuzzynav_hal::MotorCommand;
    use std::time::Duration;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/example.toml");
    let mut scenario = Scenario::load(path).unwrap();
    scenario.sim.speed_noise = 0.05;
    let run = |reads: usize| {
        let mut sim = Simulator::new(&scenario, 5).unwrap();
        sim.write_motors(MotorCommand::forward(0x40, 0x42)).unwrap();
        for _ in 0..100 {
            for k in 0..reads {
                sim.read_pod(k % 3).unwrap();
            }
            sim.wait(Duration::from_millis(200)).unwrap();
        }
        sim.true_pose()
    };
    assert_eq!(run(0), run(7));
}

#[test]
fn a_gap_narrower_than_the_beam_looks_closed() {
    // Thesis ch. 4 §3.1.2, fig. 2: a 0.3 m opening 1 m ahead is narrower
    // than the 30° beam there (0.54 m), so the sonar reports the edges.
    let mut cfg = one_pod(5, 30.0);
    for (y0, y1) in [(3.0, 4.85), (5.15, 7.0)] {
        cfg.obstacles.push(obstacle(Shape::Rect(
            Rect::new(Vec2::new(3.0, y0), Vec2::new(3.2, y1)).unwrap(),
        )));
    }
    let mut sim = Simulator::from_config(cfg.clone(), 1).unwrap();
    let edge = 1.0 / 15f64.to_radians().cos();
    assert_eq!(sim.read_pod(0).unwrap().sonar, mid_reading(edge));
    // A single narrow ray sees straight through the opening.
    cfg.robot.pods[0].mount.beam_width = 1f64.to_radians();
    let mut narrow = Simulator::from_config(cfg, 1).unwrap();
    assert_eq!(narrow.read_pod(0).unwrap().sonar, 6);
}
