//! A mission runs the profile it is asked for: the thesis profile's
//! planner settings, navigator, rule bases and cycle really are the
//! thesis's, and the default is the improved profile unchanged.

use fuzzynav_mission::{load_pilot, Mission, MissionOptions};
use fuzzynav_nav::pilot::{BUILT_IN, BUILT_IN_THESIS};
use fuzzynav_nav::{Profile, SegmentSwitching};
use fuzzynav_world::Scenario;

fn fig24() -> Scenario {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/fig24_unmapped_box.toml"
    );
    Scenario::load(path).unwrap()
}

fn mission(s: &Scenario, profile: Option<Profile>) -> Mission {
    let options = MissionOptions {
        profile,
        ..MissionOptions::default()
    };
    Mission::new(s, &s.name, load_pilot(None).unwrap(), options).unwrap()
}

#[test]
fn the_thesis_profile_runs_the_thesis_system() {
    let mut m = mission(&fig24(), Some(Profile::Thesis));
    assert_eq!(m.profile(), Profile::Thesis);
    let p = &m.scenario().planner;
    assert_eq!(p.epsilon, 0.2);
    assert!(!p.adaptive_margin);
    let c = *m.navigator().config();
    assert!(c.guard.is_none() && c.infrared_reflex.is_none() && c.map_echoes.is_none());
    assert!(!c.infrared_fusion);
    assert_eq!(c.echo_hold_fall, f64::INFINITY);
    assert_eq!(c.segment_switching, SegmentSwitching::Listing);
    assert_eq!(m.navigator().pilot().source(), BUILT_IN_THESIS);
    // One cycle: 200 ms plus the 20-byte reply at 1200 bit/s.
    m.step().unwrap();
    assert!(
        (m.time_s() - (0.2 + 200.0 / 1200.0)).abs() < 0.011,
        "{}",
        m.time_s()
    );
    assert_eq!(m.summary().profile, "thesis");
}

#[test]
fn the_default_is_the_improved_profile_and_a_scenario_may_name_the_thesis() {
    let mut m = mission(&fig24(), None);
    assert_eq!(m.profile(), Profile::Fuzzynav);
    assert_eq!(m.navigator().pilot().source(), BUILT_IN);
    assert!(m.navigator().config().guard.is_some());
    assert_eq!(m.scenario().planner.epsilon, 0.1);
    m.step().unwrap();
    assert!((m.time_s() - 0.2).abs() < 0.011);
    let mut s = fig24();
    s.navigator.profile = Profile::Thesis;
    assert_eq!(mission(&s, None).profile(), Profile::Thesis);
    // The command line's profile wins over the scenario's.
    assert_eq!(
        mission(&s, Some(Profile::Fuzzynav)).profile(),
        Profile::Fuzzynav
    );
}

#[test]
fn a_controller_folder_is_driven_as_given_by_either_profile() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../controllers/thesis");
    let pilot = load_pilot(Some(std::path::Path::new(dir))).unwrap();
    let s = fig24();
    let options = MissionOptions {
        profile: Some(Profile::Fuzzynav),
        ..MissionOptions::default()
    };
    let m = Mission::new(&s, &s.name, pilot, options).unwrap();
    assert!(m
        .navigator()
        .pilot()
        .source()
        .ends_with("controllers/thesis"));
    assert!(m.navigator().config().guard.is_some());
}
