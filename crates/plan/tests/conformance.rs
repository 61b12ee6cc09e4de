//! Conformance against data nobody on this project wrote: the Moving AI grid
//! benchmark (grid A* must reproduce every optimal length to 1e-6) and the
//! any-angle reference lengths (the radius-0 visibility planner to 1e-4).
//! Data folder: `$FUZZYNAV_CONFORMANCE`, else `../shared/conformance`.

use fuzzynav_plan::anyangle::AnyAngleMap;
use fuzzynav_plan::budget::Budget;
use fuzzynav_plan::grid_search::GridSearch;
use fuzzynav_plan::movingai::{load_map, load_scen};
use std::path::PathBuf;

/// The conformance folder, or `None` (the test skips, with a note) when it
/// has no `movingai/` and `FUZZYNAV_CONFORMANCE` is unset; with the
/// variable set (as in CI) missing data fails the test.
fn conformance_dir() -> Option<PathBuf> {
    let set = std::env::var_os("FUZZYNAV_CONFORMANCE");
    let dir = set.clone().map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/conformance"
        ))
    });
    if dir.join("movingai").is_dir() {
        return Some(dir);
    }
    let msg = format!(
        "conformance data missing: {} has no movingai/ folder (set FUZZYNAV_CONFORMANCE)",
        dir.display()
    );
    assert!(set.is_none(), "{msg}");
    eprintln!("skipped: {msg}");
    None
}

#[test]
fn grid_astar_reproduces_every_moving_ai_optimal_length() {
    let Some(dir) = conformance_dir() else {
        return;
    };
    let dir = dir.join("movingai");
    let mut scens: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "scen"))
        .collect();
    scens.sort();
    assert!(!scens.is_empty(), "no .scen files in {}", dir.display());
    let mut total = 0;
    for scen in scens {
        let problems = load_scen(&scen).unwrap();
        let map = dir.join(&problems[0].map);
        let grid = load_map(&map).unwrap();
        let mut search = GridSearch::new(&grid);
        for p in &problems {
            let found = search
                .astar(p.start, p.goal)
                .unwrap_or_else(|| panic!("{}:{}: no path found", scen.display(), p.line));
            assert!(
                (found.length - p.optimal_length).abs() <= 1e-6,
                "{}:{}: length {} but optimal is {}",
                scen.display(),
                p.line,
                found.length,
                p.optimal_length
            );
            total += 1;
        }
    }
    assert!(total > 2000, "only {total} problems checked");
}

#[test]
fn visibility_radius_zero_reproduces_the_any_angle_lengths() {
    let Some(dir) = conformance_dir() else {
        return;
    };
    let tsv = dir.join("anyangle/arena_euclid_vs_octile.tsv");
    let text = std::fs::read_to_string(&tsv).unwrap();
    let grid = load_map(&dir.join("movingai/arena.map")).unwrap();
    let mut map = AnyAngleMap::new(&grid);
    let mut checked = 0;
    for (no, line) in text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('#'))
    {
        let f: Vec<f64> = line
            .split_whitespace()
            .map(|s| s.parse().unwrap())
            .collect();
        let (s, g) = (
            (2 * f[0] as i64, 2 * f[1] as i64),
            (2 * f[2] as i64, 2 * f[3] as i64),
        );
        let path = map
            .shortest(s, g, &Budget::unlimited())
            .unwrap()
            .unwrap_or_else(|| panic!("line {}: no path", no + 1));
        assert!(
            (path.length - f[4]).abs() <= 1e-4,
            "line {}: length {} but reference is {} (path {:?})",
            no + 1,
            path.length,
            f[4],
            path.points
        );
        checked += 1;
    }
    assert_eq!(checked, 160);
}
