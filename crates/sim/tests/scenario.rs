//! The simulator built from scenario files: moving obstacles as the world
//! crate defines them, and the `[sim]` checks the simulator added.

use fuzzynav_geom::Shape;
use fuzzynav_sim::Simulator;
use fuzzynav_world::Scenario;

fn scenario(extra: &str) -> Result<Scenario, fuzzynav_world::ScenarioError> {
    let text = format!(
        r#"
        goal = [8.0, 8.0]
        [arena]
        width = 10.0
        height = 10.0
        [robot]
        start = {{ x = 1.0, y = 1.0, heading = 0 }}
        {extra}
        "#
    );
    Scenario::from_toml_str(&text, "test.toml")
}

#[test]
fn moving_obstacles_follow_the_world_crates_motion() {
    let s = scenario(
        r#"
        [[moving]]
        id = "stopper"
        circle = { center = [5.0, 5.0], radius = 0.2 }
        waypoints = [[7.0, 5.0], [7.0, 8.0]]
        speed = 0.3
        repeat = "stop"
        [[moving]]
        id = "looper"
        rectangle = { center = [3.0, 7.0], size = [0.4, 0.4], angle = 0 }
        waypoints = [[3.0, 9.0], [1.5, 8.0]]
        speed = 0.5
        repeat = "loop"
        [[moving]]
        id = "pacer"
        circle = { center = [8.0, 2.0], radius = 0.25 }
        waypoints = [[8.0, 4.0]]
        speed = 0.2
        repeat = "reverse"
        [[moving]]
        id = "drifter"
        circle = { center = [2.0, 4.0], radius = 0.1 }
        velocity = [0.05, 0.02]
        "#,
    )
    .unwrap();
    let sim = Simulator::new(&s, 0).unwrap();
    for k in 0..400 {
        let t = k as f64 * 0.37;
        let ours = sim.moving_obstacles_at(t);
        for (m, shape) in s.moving.iter().zip(&ours) {
            let expected = m.shape_at(t).centroid();
            let got = shape.centroid();
            assert!(
                expected.distance(got) < 1e-9,
                "{} at t = {t}: {got:?} vs {expected:?}",
                m.id
            );
        }
    }
    assert!(matches!(sim.moving_obstacles_at(0.0)[0], Shape::Circle(_)));
}

#[test]
fn nonsense_sim_settings_are_rejected_with_their_key() {
    for (setting, key) in [
        ("sonar_rays = 0", "sim.sonar_rays"),
        ("sonar_min_range = -0.1", "sim.sonar_min_range"),
        ("sonar_bounces = 9", "sim.sonar_bounces"),
        ("crosstalk_probability = 1.5", "sim.crosstalk_probability"),
        ("infrared_beam_width = 360", "sim.infrared_beam_width"),
        ("infrared_rays = 0", "sim.infrared_rays"),
        ("slip_noise = -0.1", "sim.slip_noise"),
        ("speed_noise = 0.9", "sim.speed_noise"),
        ("dac_volts_at_full = 1.0", "sim.dac_volts_at_full"),
        ("grid_cell = 0", "sim.grid_cell"),
    ] {
        let err = scenario(&format!("[sim]\n{setting}"))
            .unwrap_err()
            .to_string();
        assert!(err.contains(key), "{setting}: {err}");
    }
    let err = scenario("[sim]\nspecular = \"mirror\"")
        .unwrap_err()
        .to_string();
    assert!(err.contains("mirror") && err.contains("multipath"), "{err}");
}

#[test]
fn sim_settings_reach_the_models() {
    let s = scenario(
        r#"
        [sim]
        physics_step = 0.005
        sonar_rays = 9
        specular = "lost"
        specular_angle = 40
        crosstalk = true
        crosstalk_probability = 0.25
        dac_volts_at_stop = 1.5
        dac_volts_at_full = 11.0
        sonar_noise = 0
        "#,
    )
    .unwrap();
    let sim = Simulator::new(&s, 0).unwrap();
    let c = sim.config();
    assert_eq!(c.drive.physics_step, 0.005);
    assert_eq!(c.sonar.rays, 9);
    assert_eq!(c.sonar.specular, fuzzynav_sim::Specular::Lost);
    assert!((c.sonar.specular_angle - 40f64.to_radians()).abs() < 1e-12);
    assert_eq!(c.sonar.crosstalk, 0.25);
    assert_eq!(c.sonar.spread, 0.0);
    assert_eq!(c.drive.dac.volts(0x20), 1.5);
    assert_eq!(c.drive.dac.volts(0x55), 11.0);
    // Cross-talk off: no chance, whatever the probability says.
    let quiet = scenario("[sim]\ncrosstalk_probability = 0.9").unwrap();
    assert_eq!(
        Simulator::new(&quiet, 0).unwrap().config().sonar.crosstalk,
        0.0
    );
}

#[test]
fn a_start_on_a_moving_obstacle_is_an_error() {
    let s = scenario(
        r#"
        [[moving]]
        id = "walker"
        circle = { center = [1.2, 1.0], radius = 0.2 }
        velocity = [0.1, 0.0]
        "#,
    );
    // Either the scenario or the simulator refuses it, with a reason.
    match s {
        Err(e) => assert!(!e.to_string().is_empty()),
        Ok(s) => {
            let err = Simulator::new(&s, 0).unwrap_err().to_string();
            assert!(err.contains("moving"), "{err}");
        }
    }
}

#[test]
fn collisions_name_the_scenarios_obstacles() {
    use fuzzynav_hal::{MotorCommand, RobotIo};
    use std::time::Duration;
    let s = scenario(
        r#"
        [[unmapped]]
        id = "crate"
        rectangle = { center = [2.5, 1.0], size = [0.4, 1.0], angle = 0 }
        "#,
    )
    .unwrap();
    let mut sim = Simulator::new(&s, 0).unwrap();
    sim.write_motors(MotorCommand::forward(0x50, 0x50)).unwrap();
    for _ in 0..50 {
        sim.wait(Duration::from_millis(200)).unwrap();
    }
    let hit = sim.collisions()[0].obstacle;
    assert_eq!(sim.obstacle_name(hit), "crate");
    // The footprint ends at the crate's face, x = 2.3.
    let front = sim
        .true_footprint()
        .iter()
        .map(|p| p.x)
        .fold(f64::MIN, f64::max);
    assert!(front <= 2.3 && front > 2.299, "{front}");
    let wall = fuzzynav_sim::ObstacleId {
        kind: fuzzynav_sim::ObstacleKind::Wall,
        index: 1,
    };
    assert_eq!(sim.obstacle_name(wall), "wall east");
}

#[test]
fn the_simulator_and_the_scenario_agree_on_the_physics_step() {
    // A step either check accepts, the other accepts too; one set of bounds.
    let base = scenario("").unwrap();
    for step in [
        0.0,
        1e-300,
        5e-5,
        fuzzynav_world::MIN_PHYSICS_STEP,
        0.01,
        fuzzynav_world::MAX_PHYSICS_STEP,
        0.2000001,
        -0.01,
        f64::INFINITY,
    ] {
        let in_file = scenario(&format!("[sim]\nphysics_step = {step:?}\n")).is_ok();
        let mut cfg = fuzzynav_sim::SimConfig::from_scenario(&base);
        cfg.drive.physics_step = step;
        let in_code = cfg.validate();
        assert_eq!(in_file, in_code.is_ok(), "step {step}: {in_code:?}");
        if let Err(e) = in_code {
            assert!(e.to_string().contains("[0.0001, 0.2] s"), "{e}");
        }
    }
    let mut cfg = fuzzynav_sim::SimConfig::from_scenario(&base);
    cfg.drive.physics_step = f64::NAN;
    assert!(cfg.validate().is_err());
}
