//! Property test (issue #15 items 9–11): scenarios built from extreme but
//! finite numbers — 1e308, 1e-300, values a hair inside and outside the
//! limits — for every shape kind in every table, every planner, and absurd
//! resolutions and margins, go through validation → growth → planning →
//! a short simulation without a panic. `FUZZYNAV_PROPTEST_CASES` sets the
//! number of cases (default 600); the counts per stage are printed
//! (`--nocapture`) for docs/benchmarks/reliability.md.

use fuzzynav_mission::pipeline::{run_pipeline, Reached};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::collections::BTreeMap;
use std::sync::Mutex;

/// A length from every regime: ordinary, at the limits, absurd.
fn length() -> impl Strategy<Value = f64> {
    prop_oneof![
        12 => 0.05..1.5f64,
        1 => prop::sample::select(vec![
            1e-3, 1.0001e-3, 9.99e-4, 0.5e-3, 20_000.0, 20_000.1, 9_999.9, 19_990.0, 1000.0,
            1000.1, 99.9, 100.1, 10.0, 1e10, 1e300, 1e308, 1e-300, 5e-324,
        ]),
    ]
}

/// A coordinate: inside a small arena mostly, else at or past the limits.
fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        12 => 0.0..12.0f64,
        1 => prop::sample::select(vec![
            10_000.0, -10_000.0, 9_999.999, 10_000.001, 1e308, -1e308, 1e-300, -5.0, 1e10,
            -9_990.0, -4_995.0,
        ]),
    ]
}

fn angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(45.0),
        Just(360.0),
        Just(-360.0),
        -360.0..360.0f64
    ]
}

/// One obstacle's shape as TOML (a `key = value` line).
fn shape() -> impl Strategy<Value = String> {
    let polygon = (
        coordinate(),
        coordinate(),
        length(),
        prop::sample::select(vec![3usize, 4, 7, 40, 1000, 1001]),
        0.0..1.0f64,
    )
        .prop_map(|(x, y, r, n, dent)| {
            // A star: every other vertex pulled in by `dent` (concave).
            let pts: Vec<String> = (0..n)
                .map(|i| {
                    let a = i as f64 / n as f64 * std::f64::consts::TAU;
                    let k = if i % 2 == 1 { 1.0 - 0.9 * dent } else { 1.0 };
                    format!("[{:?}, {:?}]", x + k * r * a.cos(), y + k * r * a.sin())
                })
                .collect();
            format!("polygon = [{}]", pts.join(", "))
        });
    let circle = (coordinate(), coordinate(), length())
        .prop_map(|(x, y, r)| format!("circle = {{ center = [{x:?}, {y:?}], radius = {r:?} }}"));
    let rectangle =
        (coordinate(), coordinate(), length(), length(), angle()).prop_map(|(x, y, w, h, a)| {
            format!(
                "rectangle = {{ center = [{x:?}, {y:?}], size = [{w:?}, {h:?}], angle = {a:?} }}"
            )
        });
    // Huge but within the limits, reaching into the arena from outside:
    // valid, and the hardest for the clipper and the planners.
    let huge = prop_oneof![
        (0.001..3.0f64, 0.0..4.0f64, angle()).prop_map(|(h, y, a)| format!(
            "rectangle = {{ center = [-4994.0, {y:?}], size = [9990.0, {h:?}], angle = {:?} }}",
            a / 1000.0
        )),
        (0.0..4.0f64, 0.0..0.3f64).prop_map(|(y, r)| format!(
            "circle = {{ center = [-4999.0, {y:?}], radius = {:?} }}",
            4999.0 + r
        )),
        (0.0..4.0f64).prop_map(|y| format!(
            "polygon = [[-9999.0, {y:?}], [0.3, {y:?}], [0.3, {:?}], [-9999.0, {:?}]]",
            y + 0.001,
            y + 0.001
        )),
    ];
    prop_oneof![3 => polygon, 3 => circle, 3 => rectangle, 1 => huge]
}

fn motion() -> impl Strategy<Value = String> {
    prop_oneof![
        (length(), -1.0..1.0f64).prop_map(|(v, d)| format!("velocity = [{:?}, {:?}]", v * d, v)),
        (coordinate(), coordinate(), length()).prop_map(|(x, y, s)| format!(
            "waypoints = [[{x:?}, {y:?}]]\nspeed = {s:?}\nrepeat = \"reverse\""
        )),
    ]
}

const PLANNERS: [&str; 6] = [
    "warren",
    "visibility",
    "grid",
    "theta",
    "potential",
    "quadtree",
];

/// A whole scenario: arena, start and goal near opposite corners, up to
/// two obstacles per table, a planner with extreme settings.
fn scenario() -> impl Strategy<Value = String> {
    (
        prop_oneof![3 => 2.0..12.0f64, 1 => length()],
        prop_oneof![3 => 2.0..12.0f64, 1 => length()],
        prop::collection::vec(shape(), 0..3),
        prop::collection::vec(shape(), 0..2),
        prop::collection::vec((shape(), motion()), 0..2),
        prop::sample::select(PLANNERS.to_vec()),
        prop_oneof![Just(None), length().prop_map(Some)],
        prop_oneof![Just(None), length().prop_map(Some)],
        prop_oneof![Just(None), length().prop_map(Some)],
    )
        .prop_map(|(w, h, known, unmapped, moving, planner, res, chord, margin)| {
            let mut t = format!(
                "goal = [{:?}, {:?}]\n[arena]\nwidth = {w:?}\nheight = {h:?}\n[robot]\nstart = {{ x = {:?}, y = {:?}, heading = 0 }}\n[planner]\nname = \"{planner}\"\n",
                w - 0.4,
                h - 0.4,
                0.4f64.min(w / 2.0),
                0.4f64.min(h / 2.0)
            );
            for (key, v) in [("resolution", res), ("chord_error", chord), ("margin", margin)] {
                if let Some(v) = v {
                    t += &format!("{key} = {v:?}\n");
                }
            }
            for (i, s) in known.iter().enumerate() {
                t += &format!("[[known]]\nid = \"k{i}\"\n{s}\n");
            }
            for (i, s) in unmapped.iter().enumerate() {
                t += &format!("[[unmapped]]\nid = \"u{i}\"\n{s}\n");
            }
            for (i, (s, m)) in moving.iter().enumerate() {
                t += &format!("[[moving]]\nid = \"m{i}\"\n{s}\n{m}\n");
            }
            t
        })
}

#[test]
fn extreme_but_finite_scenarios_never_panic_anywhere_in_the_pipeline() {
    let cases: u32 = std::env::var("FUZZYNAV_PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(600);
    let counts: Mutex<BTreeMap<Reached, usize>> = Mutex::new(BTreeMap::new());
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    let result = runner.run(&scenario(), |text| {
        // A panic anywhere fails the case (proptest catches it, shrinks,
        // and reports the smallest scenario that panics).
        let reached = run_pipeline(&text, 10);
        *counts.lock().unwrap().entry(reached).or_default() += 1;
        Ok(())
    });
    let counts = counts.into_inner().unwrap();
    eprintln!("extreme scenarios: {cases} cases, reached {counts:?}");
    if let Err(e) = result {
        panic!("{e}");
    }
    // The generator must reach every stage, or the test proves little.
    assert!(
        counts.get(&Reached::Refused).copied().unwrap_or(0) > 0,
        "{counts:?}"
    );
    assert!(
        counts.get(&Reached::Simulated).copied().unwrap_or(0) > 0,
        "{counts:?}"
    );
}
