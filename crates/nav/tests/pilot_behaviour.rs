//! The behaviours the thesis states for its pilot (ch. 5 §4.4), checked on
//! the shipped rule bases in `controllers/`.

use fuzzynav_nav::input::SonarInputs;
use fuzzynav_nav::pilot::{Pilot, PilotInputs, PilotOutputs};

/// Sonar readings (thesis table 1): 6 = nothing within 1.7 m, 255 = within
/// 0.62 m.
const NOTHING: f64 = 6.0;
const SATURATED: f64 = 255.0;

fn sonar(df: f64, dl: f64, dr: f64) -> SonarInputs {
    SonarInputs {
        df,
        dl,
        dr,
        df2: df,
    }
}

fn eval(a_deg: f64, d_cm: f64, s: SonarInputs) -> PilotOutputs {
    Pilot::thesis().evaluate(&PilotInputs {
        a_deg,
        d_cm,
        sonar: s,
    })
}

fn clear() -> SonarInputs {
    sonar(NOTHING, NOTHING, NOTHING)
}

#[test]
fn on_the_path_and_aligned_gives_full_speed_and_no_steering() {
    // IF (A is ZZ) AND (D is ZZ) THEN (Vt is PB) / (St is ZZ)
    let out = eval(0.0, 0.0, clear());
    assert!(out.k.abs() < 1e-9, "K = {}", out.k);
    assert!((out.vt - 30.0).abs() < 1e-6, "Vt = {}", out.vt);
    assert!(out.st.abs() < 1e-6, "St = {}", out.st);
    assert!((out.v - 30.0).abs() < 1e-6 && out.s.abs() < 1e-6);
}

#[test]
fn far_off_the_path_and_veering_away_steers_hard_back_and_slows() {
    // Left of the path (D PB) and rotated further left (A PM):
    // IF (A is PM) AND (D is PB) THEN (St is NB); IF (A is PM) THEN (Vt is PS)
    let out = eval(45.0, 40.0, clear());
    assert!(out.st < -80.0, "St = {}", out.st);
    assert!(out.vt < 12.0, "Vt = {}", out.vt);
    // The mirror image steers the other way just as hard.
    let mirror = eval(-45.0, -40.0, clear());
    assert!((mirror.st + out.st).abs() < 1e-9);
    assert!((mirror.vt - out.vt).abs() < 1e-9);
}

#[test]
fn tracing_steers_toward_the_path_from_either_side() {
    // Aligned but left of the path: turn right (St < 0); right: turn left.
    assert!(eval(0.0, 15.0, clear()).st < -10.0);
    assert!(eval(0.0, -15.0, clear()).st > 10.0);
    // Rotated clockwise on the path: turn counter-clockwise.
    assert!(eval(-20.0, 0.0, clear()).st > 10.0);
    // Heading back toward the path at a moderate angle: ease off.
    let converging = eval(-15.0, 8.0, clear()).st;
    assert!(converging.abs() < 5.0, "St = {converging}");
}

#[test]
fn obstacle_very_close_ahead_with_one_on_the_right_turns_hard_left_and_slows() {
    // IF (DF is VeryClose) AND (DR is Near) THEN (Sa is StrongTurnLeft)
    // IF (DF2 is Close) THEN (Va is PS)  — and VeryClose stops.
    let out = eval(0.0, 0.0, sonar(SATURATED, NOTHING, 200.0));
    assert!(out.sa > 75.0, "Sa = {}", out.sa);
    assert!(out.va < 5.0, "Va = {}", out.va);
    assert!(out.k > 0.9, "K = {}", out.k);
    assert!(out.s > 65.0, "S = {}", out.s);
    assert!(out.v < 5.0, "V = {}", out.v);
    // Mirror: obstacle on the left turns hard right.
    let m = eval(0.0, 0.0, sonar(SATURATED, 200.0, NOTHING));
    assert!(m.sa < -75.0, "Sa = {}", m.sa);
}

#[test]
fn front_close_slows_to_ps() {
    let out = eval(0.0, 0.0, sonar(170.0, NOTHING, NOTHING));
    assert!((out.va - 10.0).abs() < 1.0, "Va = {}", out.va);
    assert!(out.v < 20.0, "V = {}", out.v);
}

#[test]
fn nothing_near_gives_k_about_zero() {
    // IF (DF is FarAway) AND (DL is FarAway) AND (DR is FarAway) THEN (K is ZZ)
    for r in [0.0, NOTHING, 20.0, 40.0] {
        let out = eval(10.0, -5.0, sonar(r, r, r));
        assert!(out.k < 0.01, "K = {} at reading {r}", out.k);
    }
}

#[test]
fn obstacle_very_close_ahead_gives_k_close_to_one() {
    // IF (DF is VeryClose) THEN (K is PB)
    for side in [NOTHING, 150.0, SATURATED] {
        let out = eval(0.0, 0.0, sonar(SATURATED, side, NOTHING));
        assert!(out.k > 0.95, "K = {} with DL = {side}", out.k);
    }
}

#[test]
fn k_rises_as_the_obstacle_ahead_gets_nearer() {
    let mut last = -1.0;
    for r in (0..=255).step_by(5) {
        let k = eval(0.0, 0.0, sonar(f64::from(r), NOTHING, NOTHING)).k;
        assert!(k >= last - 1e-9, "K fell from {last} to {k} at reading {r}");
        last = k;
    }
    // Close ahead hands control to avoidance (above the 0.6 entry threshold).
    assert!(eval(0.0, 0.0, sonar(140.0, NOTHING, NOTHING)).k > 0.6);
}

#[test]
fn an_obstacle_beside_the_robot_hands_control_to_avoidance_but_a_corridor_does_not() {
    // IF (DF is FarAway) AND (DR is Near) THEN (K is Near) / (Sa is WeakTurnLeft)
    // (reading 240, about 0.8 m; weight.fcl's side Near starts at ~1 m).
    let out = eval(0.0, 0.0, sonar(NOTHING, NOTHING, 240.0));
    assert!(out.k > 0.6 && out.k < 0.95, "K = {}", out.k);
    assert!(out.sa > 10.0, "Sa = {}", out.sa);
    assert!(out.s > 0.0, "S = {}", out.s);
    // Going round it, the obstacle's pull on tracing does not win: left of
    // the path and turned away from it, the robot still keeps turning away
    // from an obstacle on its right.
    let rounding = eval(26.0, 25.0, sonar(NOTHING, NOTHING, SATURATED));
    assert!(rounding.s > -10.0, "S = {}", rounding.s);
    // In a corridor (both sides near, IF ... AND (DL is Near) AND (DR is
    // Near) THEN (K is ZZ)) the robot keeps tracing.
    let corridor = eval(0.0, 0.0, sonar(NOTHING, 240.0, 240.0));
    assert!(
        corridor.k < 0.6 && corridor.k < out.k - 0.2,
        "K = {}",
        corridor.k
    );
    assert!(corridor.sa.abs() < 1e-6, "Sa = {}", corridor.sa);
}

#[test]
fn blocked_ahead_with_both_sides_free_picks_a_side() {
    // No printed steering rule covers this; the documented default turns left.
    let out = eval(0.0, 0.0, sonar(SATURATED, NOTHING, NOTHING));
    assert!(out.sa > 40.0, "Sa = {}", out.sa);
}

#[test]
fn outputs_stay_in_the_thesis_ranges() {
    let pilot = &mut Pilot::thesis();
    for a in (-180..=180).step_by(15) {
        for d in (-40..=40).step_by(8) {
            for r in [0.0, 100.0, 200.0, 255.0] {
                let o = pilot.evaluate(&PilotInputs {
                    a_deg: f64::from(a),
                    d_cm: f64::from(d),
                    sonar: sonar(r, 255.0 - r, r / 2.0),
                });
                assert!((0.0..=1.0).contains(&o.k));
                assert!((-85.0..=85.0).contains(&o.s));
                assert!((0.0..=30.0).contains(&o.v));
                let expect_s = (o.sa * o.k + o.st * (1.0 - o.k)).clamp(-85.0, 85.0);
                assert!((o.s - expect_s).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn a_controller_folder_replaces_the_rule_bases() {
    let dir = std::env::temp_dir().join(format!("fuzzynav-pilot-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../controllers");
    for name in ["tracing.fcl", "avoidance.fcl", "weight.fcl"] {
        std::fs::copy(format!("{root}/{name}"), dir.join(name)).unwrap();
    }
    // Make the tracing rule base crawl: PB speed peak at 10 instead of 30.
    let tracing = std::fs::read_to_string(dir.join("tracing.fcl"))
        .unwrap()
        .replace(
            "TERM PB := (20.0, 0.0) (30.0, 1.0) (40.0, 0.0);",
            "TERM PB := (0.0, 0.0) (10.0, 1.0) (20.0, 0.0);",
        );
    std::fs::write(dir.join("tracing.fcl"), tracing).unwrap();
    let mut pilot = Pilot::load_dir(&dir).unwrap();
    let out = pilot.evaluate(&PilotInputs {
        a_deg: 0.0,
        d_cm: 0.0,
        sonar: clear(),
    });
    assert!((out.vt - 10.0).abs() < 1e-6, "Vt = {}", out.vt);

    // A folder without the files is a clear error naming the file.
    std::fs::remove_file(dir.join("weight.fcl")).unwrap();
    let err = Pilot::load_dir(&dir).unwrap_err().to_string();
    assert!(err.contains("weight.fcl"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
