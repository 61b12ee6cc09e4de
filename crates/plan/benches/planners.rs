//! Planner speed (see docs/benchmarks/plan.md for figures and commands):
//!
//! * `grid_astar/*`: our grid A* against the `pathfinding` crate's A* on
//!   the same 512×512 Moving AI map and problems, in the same run. Both
//!   must match every optimal length; that is checked before timing.
//! * `visibility/50_obstacles`: the visibility planner on random scenes of
//!   50 obstacles (target: median ≤ 1 ms). Timed: one whole `plan_in` —
//!   endpoint checks, the search from scratch (vertex list, lazy A*,
//!   segment tests) and the final path check — on a `PlanSpace` built
//!   beforehand (grown, merged outlines and their segment index, built once
//!   per map). Each iteration plans the next of 16 scenes in turn, so no
//!   scene's data is kept warm in the caches.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use fuzzynav_geom::{Polygon, Rect, Vec2};
use fuzzynav_plan::bridge;
use fuzzynav_plan::grid::OccupancyGrid;
use fuzzynav_plan::grid_search::GridSearch;
use fuzzynav_plan::movingai::{load_map, load_scen, Problem};
use fuzzynav_plan::planner::{build_planner, PlannerKind};
use fuzzynav_plan::PlanSpace;
use pathfinding::num_traits::Zero;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::ops::Add;
use std::path::PathBuf;

fn conformance() -> PathBuf {
    std::env::var_os("FUZZYNAV_CONFORMANCE")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../../shared/conformance"
            ))
        })
}

/// An octile cost `straight + diagonal·√2` with exact integer counts, so
/// `pathfinding` compares true lengths (no rounding, no float `Ord`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Octile(u32, u32);
impl Octile {
    fn value(self) -> f64 {
        self.0 as f64 + self.1 as f64 * std::f64::consts::SQRT_2
    }
}
impl Ord for Octile {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.value().total_cmp(&o.value())
    }
}
impl PartialOrd for Octile {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Add for Octile {
    type Output = Octile;
    fn add(self, o: Octile) -> Octile {
        Octile(self.0 + o.0, self.1 + o.1)
    }
}
impl Zero for Octile {
    fn zero() -> Self {
        Octile(0, 0)
    }
    fn is_zero(&self) -> bool {
        self.0 == 0 && self.1 == 0
    }
}

/// Admissible octile heuristic in the same exact representation.
fn octile_h(a: (u32, u32), b: (u32, u32)) -> Octile {
    let dx = a.0.abs_diff(b.0);
    let dy = a.1.abs_diff(b.1);
    Octile(dx.max(dy) - dx.min(dy), dx.min(dy))
}

fn pathfinding_astar(grid: &OccupancyGrid, p: &Problem) -> Option<f64> {
    let free = |x: i64, y: i64| !grid.is_blocked(x, y);
    pathfinding::prelude::astar(
        &p.start,
        |&(x, y)| {
            let (x, y) = (x as i64, y as i64);
            let mut out = Vec::with_capacity(8);
            for (dx, dy) in [
                (1, 0),
                (-1, 0),
                (0, 1),
                (0, -1),
                (1, 1),
                (1, -1),
                (-1, 1),
                (-1, -1),
            ] {
                let (nx, ny) = (x + dx, y + dy);
                if !free(nx, ny) {
                    continue;
                }
                if dx != 0 && dy != 0 {
                    if !free(x + dx, y) || !free(x, y + dy) {
                        continue;
                    }
                    out.push(((nx as u32, ny as u32), Octile(0, 1)));
                } else {
                    out.push(((nx as u32, ny as u32), Octile(1, 0)));
                }
            }
            out
        },
        |&c| octile_h(c, p.goal),
        |&c| c == p.goal,
    )
    .map(|(_, c)| c.value())
}

fn grid_astar(c: &mut Criterion) {
    let dir = conformance().join("movingai");
    if !dir.is_dir() && std::env::var_os("FUZZYNAV_CONFORMANCE").is_none() {
        eprintln!("skipped: no Moving AI data at {}", dir.display());
        return;
    }
    let grid = load_map(&dir.join("random512-10-0.map"))
        .expect("conformance map (set FUZZYNAV_CONFORMANCE)");
    let all = load_scen(&dir.join("random512-10-0.map.scen")).expect("conformance scen");
    // A deterministic spread over all difficulty buckets: every 20th problem.
    let problems: Vec<Problem> = all.iter().step_by(20).cloned().collect();
    let mut ours = GridSearch::new(&grid);
    for p in &problems {
        let a = ours.astar(p.start, p.goal).map(|r| r.length);
        let b = pathfinding_astar(&grid, p);
        for (who, l) in [("ours", a), ("pathfinding", b)] {
            let l = l.unwrap_or(f64::NAN);
            assert!(
                (l - p.optimal_length).abs() <= 1e-6,
                "{who} line {}: {l} vs {}",
                p.line,
                p.optimal_length
            );
        }
    }
    let mut g = c.benchmark_group("grid_astar");
    g.bench_function("fuzzynav_512", |b| {
        b.iter(|| {
            for p in &problems {
                black_box(ours.astar(p.start, p.goal));
            }
        })
    });
    g.bench_function("pathfinding_512", |b| {
        b.iter(|| {
            for p in &problems {
                black_box(pathfinding_astar(&grid, p));
            }
        })
    });
    g.finish();
}

/// A random scene of `n` convex obstacles (0.3–0.9 m, 3–8 sides) in a
/// 20 × 20 m walled arena, grown by 0.2 m (round corners, 5 mm chord error)
/// and merged by the configuration space; start and goal in opposite
/// corners.
pub fn random_space(n: usize, seed: u64) -> (PlanSpace, Vec2, Vec2) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let arena = Rect::new(Vec2::new(0.0, 0.0), Vec2::new(20.0, 20.0)).unwrap();
    let mut obstacles = Vec::new();
    while obstacles.len() < n {
        let c = Vec2::new(rng.gen_range(1.5..18.5), rng.gen_range(1.5..18.5));
        let r = rng.gen_range(0.3..0.9);
        let sides = rng.gen_range(3..9);
        let p = Polygon::regular(c, r, sides, rng.gen_range(0.0..std::f64::consts::TAU)).unwrap();
        obstacles.push(p);
    }
    let (_, space) = bridge::space_from_obstacles(&obstacles, arena, 0.2, 0.1).unwrap();
    (space, Vec2::new(0.5, 0.5), Vec2::new(19.5, 19.5))
}

fn visibility(c: &mut Criterion) {
    let scenes: Vec<_> = (0..16).map(|s| random_space(50, s)).collect();
    let vertices: usize = scenes
        .iter()
        .map(|(s, _, _)| s.obstacles().iter().map(|p| p.len()).sum::<usize>())
        .sum();
    eprintln!(
        "visibility scenes: {} grown vertices on average",
        vertices / scenes.len()
    );
    let planner = build_planner(PlannerKind::Visibility, &[]).unwrap();
    for (s, a, b) in &scenes {
        planner.plan_in(s, *a, *b).expect("random scene solvable");
    }
    let mut k = 0;
    c.bench_function("visibility/50_obstacles", |bch| {
        bch.iter(|| {
            let (s, a, b) = &scenes[k % scenes.len()];
            k += 1;
            black_box(planner.plan_in(s, *a, *b).unwrap())
        })
    });
}

criterion_group!(benches, grid_astar, visibility);
criterion_main!(benches);
