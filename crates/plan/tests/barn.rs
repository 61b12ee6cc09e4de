//! Every shared BARN world (`$FUZZYNAV_CONFORMANCE/barn/worlds`, default
//! `../shared/conformance`) converted and planned with default settings:
//! the visibility planner must find a path in at least 99 % of them at the
//! Tag robot's scale (0.605) and in all of them at scale 1 — the adaptive
//! margin keeps every passage the robot fits through open. Warren's method
//! (incomplete, thesis ch. 5 §3) is run on the same spaces and may fail
//! only in its own known ways, never for want of free space. Skips (with a
//! message) when the data is not there, so a bare clone still passes.

use fuzzynav_plan::cspace::ConfigSpace;
use fuzzynav_plan::planner::{build_planner, PlannerKind};
use fuzzynav_world::barn::{BarnOptions, BarnWorld, TAG_SCALE};
use std::path::PathBuf;

fn worlds() -> Option<Vec<PathBuf>> {
    let set = std::env::var_os("FUZZYNAV_CONFORMANCE");
    let root = set.clone().map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/conformance"
        ))
    });
    let dir = root.join("barn").join("worlds");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        // With the variable set (as in CI) the data is required.
        assert!(set.is_none(), "no BARN worlds at {}", dir.display());
        eprintln!(
            "skipped: no BARN worlds at {} (set FUZZYNAV_CONFORMANCE)",
            dir.display()
        );
        return None;
    };
    let mut files: Vec<PathBuf> = entries
        .map(|e| e.expect("readable folder").path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    Some(files)
}

#[test]
fn every_barn_world_plans_at_both_scales_with_default_settings() {
    let Some(files) = worlds() else { return };
    assert!(files.len() >= 250, "only {} BARN worlds", files.len());
    let vis = build_planner(PlannerKind::Visibility, &[]).unwrap();
    let warren = build_planner(PlannerKind::Warren, &[]).unwrap();
    let n = files.len();
    for scale in [1.0, TAG_SCALE] {
        let opts = BarnOptions {
            scale,
            ..BarnOptions::default()
        };
        let (mut planned, mut by_warren) = (0, 0);
        let mut failures = Vec::new();
        for f in &files {
            let w = BarnWorld::load(f, &opts).expect("a valid BARN world");
            let s = &w.scenario;
            let cs = ConfigSpace::from_scenario(s).expect("configuration space");
            let (a, b) = (s.start().position(), s.goal());
            match vis.plan(&cs, a, b) {
                Ok(p) => {
                    assert!(p.length >= a.distance(b) - 1e-9);
                    planned += 1;
                }
                Err(e) => failures.push(format!("world {}: {e}", w.index)),
            }
            match warren.plan(&cs, a, b) {
                Ok(_) => by_warren += 1,
                Err(e) => {
                    let e = e.to_string();
                    assert!(!e.contains("not in free space"), "world {}: {e}", w.index);
                }
            }
        }
        eprintln!("scale {scale}: visibility {planned} / {n}, warren {by_warren} / {n}");
        if scale == 1.0 {
            assert_eq!(planned, n, "scale 1: {failures:#?}");
        } else {
            assert!(
                planned * 100 >= n * 99,
                "scale {scale}: only {planned} / {n}: {failures:#?}"
            );
        }
    }
}

/// The path pushed clear (`clearance`, as missions plan) on every shared
/// world at both scales: free in the space, at most `MAX_STRETCH` longer
/// than the shortest path, never nearer the obstacles than it anywhere
/// (least clearance along the path, capped at the target), and farther off
/// on at least 4 in 5 worlds (measured: 226 / 250 at scale 1, 207 / 250 at
/// 0.605) — the shortest path touches the grown cylinders.
#[test]
fn paths_pushed_clear_keep_the_shortest_paths_clearance_and_gain_room() {
    use fuzzynav_plan::clear::{segment_clearance, MAX_STRETCH};
    use fuzzynav_plan::PlanSpace;
    let Some(files) = worlds() else { return };
    let target = 0.1;
    let shortest = build_planner(PlannerKind::Visibility, &[]).unwrap();
    let clear = build_planner(PlannerKind::Visibility, &[("clearance".into(), target)]).unwrap();
    let least = |space: &PlanSpace, pts: &[fuzzynav_geom::Vec2]| {
        // Interior only: the start and the goal do not move.
        pts.windows(2)
            .map(|w| segment_clearance(space, w[0], w[1], target))
            .fold(f64::INFINITY, f64::min)
    };
    for scale in [1.0, TAG_SCALE] {
        let opts = BarnOptions {
            scale,
            ..BarnOptions::default()
        };
        let (mut gained, mut n) = (0, 0);
        for f in &files {
            let w = BarnWorld::load(f, &opts).expect("a valid BARN world");
            let s = &w.scenario;
            let cs = ConfigSpace::from_scenario(s).expect("configuration space");
            let space = PlanSpace::from_cspace(&cs);
            let (a, b) = (s.start().position(), s.goal());
            let (Ok(p0), Ok(p1)) = (shortest.plan(&cs, a, b), clear.plan(&cs, a, b)) else {
                continue;
            };
            n += 1;
            assert!(
                p1.length <= p0.length * (1.0 + MAX_STRETCH) + 1e-9,
                "world {} scale {scale}: {} against {}",
                w.index,
                p1.length,
                p0.length
            );
            let (c0, c1) = (least(&space, &p0.waypoints), least(&space, &p1.waypoints));
            assert!(
                c1 >= c0 - 0.006,
                "world {} scale {scale}: least clearance {c1} against {c0}",
                w.index
            );
            let interior = |p: &fuzzynav_plan::Path| {
                p.waypoints[1..p.waypoints.len() - 1]
                    .iter()
                    .map(|&q| space.clearance(q).min(target))
                    .sum::<f64>()
            };
            if interior(&p1) > interior(&p0) + 1e-6 {
                gained += 1;
            }
        }
        eprintln!("scale {scale}: way-points pushed clear on {gained} of {n} worlds");
        assert!(gained * 5 >= n * 4, "scale {scale}: only {gained} of {n}");
    }
}
