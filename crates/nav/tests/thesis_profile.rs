//! The thesis profile's rule bases: one family of fuzzy sets per input,
//! shared by every rule base that reads it (thesis fig. 17), and the
//! improved profile's weight rule base, whose side sets differ on purpose
//! (controllers/weight.fcl says why).

use fuzzynav_nav::input::SonarInputs;
use fuzzynav_nav::{Pilot, PilotInputs, Profile};

/// The largest difference in membership between the two rule bases' sets
/// of `variable`, over every term the weight rule base has.
fn largest_difference(pilot: &Pilot, variable: &str) -> f64 {
    let [_, avoidance, weight] = pilot.engines();
    let find = |e: &fuzzynav_fuzzy::Engine| {
        e.inputs()
            .iter()
            .find(|v| v.name == variable)
            .cloned()
            .unwrap_or_else(|| panic!("no input {variable}"))
    };
    let (a, w) = (find(avoidance), find(weight));
    let mut worst: f64 = 0.0;
    for term in &w.terms {
        let twin = a
            .terms
            .iter()
            .find(|t| t.name == term.name)
            .unwrap_or_else(|| panic!("avoidance has no {variable} {}", term.name));
        for x in 0..=255 {
            let x = f64::from(x);
            worst = worst.max((term.membership(x) - twin.membership(x)).abs());
        }
    }
    worst
}

#[test]
fn the_thesis_profile_shares_one_family_of_sets_per_input() {
    let pilot = Pilot::of_profile(Profile::Thesis);
    assert!(pilot.is_built_in());
    for v in ["DF", "DL", "DR"] {
        assert_eq!(largest_difference(&pilot, v), 0.0, "{v}");
    }
}

#[test]
fn the_improved_profile_moves_the_weight_rule_bases_side_sets() {
    let pilot = Pilot::of_profile(Profile::Fuzzynav);
    assert_eq!(largest_difference(&pilot, "DF"), 0.0);
    // Near starts at 170 in weight.fcl, at 60 in avoidance.fcl.
    assert!(largest_difference(&pilot, "DL") > 0.5);
}

#[test]
fn an_obstacle_a_metre_to_the_side_weighs_k_only_in_the_thesis_profile() {
    // Reading 160 ≈ 1.05 m (table 1) on the right, nothing else: the
    // thesis profile's K rules see Near as the avoidance rules do; the
    // improved profile's do not (K = 0, tracing keeps the say).
    let inputs = PilotInputs {
        a_deg: 0.0,
        d_cm: 0.0,
        sonar: SonarInputs {
            df: 6.0,
            dl: 6.0,
            dr: 160.0,
            df2: 6.0,
        },
    };
    let thesis = Pilot::of_profile(Profile::Thesis).evaluate(&inputs);
    let improved = Pilot::of_profile(Profile::Fuzzynav).evaluate(&inputs);
    assert!(thesis.k > 0.6, "{thesis:?}");
    assert!(improved.k < 0.05, "{improved:?}");
}
