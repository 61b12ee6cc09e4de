//! Every planner on small hand-made configuration spaces: paths are found,
//! free, and as short as their method allows; failures are the named errors.

use fuzzynav_geom::{Polygon, Rect, Vec2};
use fuzzynav_plan::planner::{build_planner, PlannerKind};
use fuzzynav_plan::warren::{WarrenFailure, WarrenPlanner};
use fuzzynav_plan::{PlanError, PlanSpace, Planner};
use proptest::prelude::*;

fn v(x: f64, y: f64) -> Vec2 {
    Vec2::new(x, y)
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon {
    Polygon::new(vec![v(x0, y0), v(x1, y0), v(x1, y1), v(x0, y1)]).unwrap()
}

fn poly(pts: &[(f64, f64)]) -> Polygon {
    Polygon::new(pts.iter().map(|&(x, y)| v(x, y)).collect::<Vec<_>>()).unwrap()
}

fn space(obstacles: Vec<Polygon>) -> PlanSpace {
    PlanSpace::new(
        obstacles,
        vec![],
        Rect::new(v(0.0, 0.0), v(10.0, 10.0)).unwrap(),
    )
}

fn planner(kind: PlannerKind) -> Box<dyn Planner> {
    build_planner(kind, &[]).unwrap()
}

/// Independent collision check: dense samples strictly inside no obstacle.
fn assert_free(space: &PlanSpace, pts: &[Vec2], who: &str) {
    for w in pts.windows(2) {
        for k in 0..=200 {
            let p = w[0].lerp(w[1], k as f64 / 200.0);
            assert!(space.in_bounds(p), "{who}: {p:?} outside the arena");
            for (i, o) in space.obstacles().iter().enumerate() {
                assert!(
                    !o.contains(p) || o.distance_to_boundary(p) < 1e-6,
                    "{who}: {p:?} inside obstacle {i}"
                );
            }
        }
    }
}

#[test]
fn every_planner_goes_round_one_square() {
    let s = space(vec![rect(4.0, 4.0, 6.0, 6.0)]);
    // Slightly off the axis of symmetry (on it, the potential field's
    // forces cancel: a local minimum, as it should be).
    let (a, b) = (v(1.0, 5.4), v(9.0, 5.4));
    // Optimum: tangent to the corners (4,6) and (6,6).
    let best = 2.0 * (9.0f64 + 0.36).sqrt() + 2.0;
    for kind in PlannerKind::ALL {
        let p = planner(kind).plan_in(&s, a, b);
        if kind == PlannerKind::Potential {
            // Face-on to a wall, attraction and repulsion cancel: the
            // textbook local minimum, reported as such.
            assert!(matches!(p, Err(PlanError::LocalMinimum { .. })), "{p:?}");
            continue;
        }
        let p = p.unwrap_or_else(|e| panic!("{kind}: {e}"));
        assert_eq!(p.waypoints[0], a);
        assert_eq!(*p.waypoints.last().unwrap(), b);
        assert_free(&s, &p.waypoints, kind.name());
        assert!(
            p.length >= best - 1e-6,
            "{kind}: {} shorter than optimal",
            p.length
        );
        if kind == PlannerKind::Visibility {
            assert!(
                (p.length - best).abs() < 1e-5,
                "visibility {} vs {best}",
                p.length
            );
        }
        if kind != PlannerKind::Potential {
            assert!(p.length < best * 1.15, "{kind}: {} too long", p.length);
        }
    }
}

#[test]
fn potential_field_slides_round_a_corner_it_meets_off_centre() {
    let s = space(vec![rect(4.0, 4.0, 6.0, 6.0)]);
    let (a, b) = (v(1.0, 5.8), v(9.0, 5.8));
    let p = planner(PlannerKind::Potential).plan_in(&s, a, b).unwrap();
    assert_free(&s, &p.waypoints, "potential");
    assert!(p.length < 8.0 * 1.2, "{}", p.length);
}

#[test]
fn straight_line_when_clear() {
    let s = space(vec![rect(4.0, 4.0, 6.0, 6.0)]);
    for kind in PlannerKind::ALL {
        let p = planner(kind).plan_in(&s, v(1.0, 1.0), v(9.0, 2.0)).unwrap();
        assert!(
            (p.length - 65f64.sqrt()).abs() < 1e-9,
            "{kind}: {}",
            p.length
        );
    }
}

#[test]
fn start_or_goal_in_an_obstacle_is_named() {
    let s = PlanSpace::new(
        vec![rect(4.0, 4.0, 6.0, 6.0)],
        vec!["the crate".into()],
        Rect::new(v(0.0, 0.0), v(10.0, 10.0)).unwrap(),
    );
    for kind in PlannerKind::ALL {
        let e = planner(kind)
            .plan_in(&s, v(5.0, 5.0), v(9.0, 9.0))
            .unwrap_err();
        assert!(
            matches!(e, PlanError::StartInObstacle { .. }),
            "{kind}: {e}"
        );
        assert!(e.to_string().contains("the crate"), "{e}");
        let e = planner(kind)
            .plan_in(&s, v(1.0, 1.0), v(5.5, 4.5))
            .unwrap_err();
        assert!(matches!(e, PlanError::GoalInObstacle { .. }), "{kind}: {e}");
        let e = planner(kind)
            .plan_in(&s, v(1.0, 1.0), v(11.0, 4.5))
            .unwrap_err();
        assert!(
            matches!(e, PlanError::OutsideArena { what: "goal", .. }),
            "{kind}: {e}"
        );
    }
}

#[test]
fn complete_planners_prove_there_is_no_path() {
    // The goal is walled in.
    let walls = vec![
        rect(6.0, 6.0, 9.0, 6.5),
        rect(6.0, 8.5, 9.0, 9.0),
        rect(6.0, 6.5, 6.5, 8.5),
        rect(8.5, 6.5, 9.0, 8.5),
    ];
    let s = space(walls);
    for kind in PlannerKind::ALL.into_iter().filter(|k| k.is_complete()) {
        let e = planner(kind)
            .plan_in(&s, v(1.0, 1.0), v(7.5, 7.5))
            .unwrap_err();
        assert!(matches!(e, PlanError::NoPath { .. }), "{kind}: {e}");
    }
    // The incomplete ones fail too, with their own errors, and do not hang.
    for kind in [PlannerKind::Warren, PlannerKind::Potential] {
        assert!(planner(kind).plan_in(&s, v(1.0, 1.0), v(7.5, 7.5)).is_err());
    }
}

/// A U-shaped obstacle open to the east; its centroid lies in the notch.
fn u_shape() -> Polygon {
    poly(&[
        (3.0, 3.0),
        (7.0, 3.0),
        (7.0, 4.0),
        (4.0, 4.0),
        (4.0, 6.0),
        (7.0, 6.0),
        (7.0, 7.0),
        (3.0, 7.0),
    ])
}

#[test]
fn warren_rounds_a_concave_obstacle_by_forcing() {
    let s = space(vec![u_shape()]);
    // Start in the notch, goal above: pushing from the centroid (which lies
    // in the notch) converges (next test); forcing gets out.
    let p = WarrenPlanner::default()
        .plan_in(&s, v(4.25, 4.75), v(5.2, 9.5))
        .unwrap();
    assert_free(&s, &p.waypoints, "warren");
}

#[test]
fn warren_without_forcing_converges_on_a_concave_obstacle_thesis_fig_2() {
    let s = space(vec![u_shape()]);
    let w = WarrenPlanner {
        forcing: false,
        ..Default::default()
    };
    let e = w.plan_in(&s, v(4.25, 4.75), v(5.2, 9.5)).unwrap_err();
    assert!(e.to_string().contains("centroid lies outside"), "{e}");
    match e {
        PlanError::Warren(WarrenFailure::Converged {
            centroid_outside, ..
        }) => assert!(centroid_outside),
        other => panic!("expected convergence, got {other}"),
    }
}

/// A maze of nested walls (thesis fig. 8): a spiral the goal sits inside.
fn spiral() -> Vec<Polygon> {
    vec![poly(&[
        (1.0, 1.0),
        (9.0, 1.0),
        (9.0, 9.0),
        (3.0, 9.0),
        (3.0, 3.0),
        (7.0, 3.0),
        (7.0, 7.0),
        (5.0, 7.0),
        (5.0, 6.5),
        (6.5, 6.5),
        (6.5, 3.5),
        (3.5, 3.5),
        (3.5, 8.5),
        (8.5, 8.5),
        (8.5, 1.5),
        (1.5, 1.5),
        (1.5, 9.0),
        (1.0, 9.0),
    ])]
}

#[test]
fn warren_fails_on_a_spiral_with_a_named_error_and_visibility_solves_it() {
    let s = space(spiral());
    let (a, b) = (v(0.5, 9.5), v(5.5, 5.0));
    let e = WarrenPlanner::default().plan_in(&s, a, b).unwrap_err();
    assert!(matches!(e, PlanError::Warren(_)), "{e}");
    let p = planner(PlannerKind::Visibility).plan_in(&s, a, b).unwrap();
    assert_free(&s, &p.waypoints, "visibility");
    for kind in [PlannerKind::Grid, PlannerKind::Theta, PlannerKind::Quadtree] {
        let q = planner(kind).plan_in(&s, a, b).unwrap();
        assert_free(&s, &q.waypoints, kind.name());
        assert!(q.length >= p.length - 1e-6);
    }
}

#[test]
fn potential_field_reports_the_local_minimum_in_a_u() {
    // U open to the west, goal behind its closed east side.
    let u = poly(&[
        (3.0, 3.0),
        (7.0, 3.0),
        (7.0, 7.0),
        (3.0, 7.0),
        (3.0, 6.0),
        (6.0, 6.0),
        (6.0, 4.0),
        (3.0, 4.0),
    ]);
    let s = space(vec![u]);
    let e = planner(PlannerKind::Potential)
        .plan_in(&s, v(1.0, 5.0), v(9.0, 5.0))
        .unwrap_err();
    assert!(matches!(e, PlanError::LocalMinimum { .. }), "{e}");
}

#[test]
fn budgets_end_searches_with_a_clear_error() {
    let s = space(spiral());
    let p = build_planner(PlannerKind::Visibility, &[("max_iterations".into(), 2.0)]).unwrap();
    let e = p.plan_in(&s, v(0.5, 9.5), v(5.5, 5.0)).unwrap_err();
    assert!(e.to_string().contains("iteration budget of 2"), "{e}");
    assert!(build_planner(PlannerKind::Grid, &[("resolution".into(), -1.0)]).is_err());
    assert!(build_planner(PlannerKind::Grid, &[("resolutoin".into(), 1.0)]).is_err());
    assert!("nope".parse::<PlannerKind>().is_err());
}

#[test]
fn full_and_reduced_visibility_graphs_agree() {
    let s = space(spiral());
    let (a, b) = (v(0.5, 9.5), v(5.5, 5.0));
    let full = build_planner(PlannerKind::Visibility, &[("full_graph".into(), 1.0)]).unwrap();
    let l1 = full.plan_in(&s, a, b).unwrap().length;
    let l2 = planner(PlannerKind::Visibility)
        .plan_in(&s, a, b)
        .unwrap()
        .length;
    assert!((l1 - l2).abs() < 1e-9, "{l1} vs {l2}");
}

#[test]
fn smoothing_stays_free_and_rounds_corners() {
    // The raw grid path's staircase has corners with room to round.
    let s = space(vec![rect(4.0, 4.0, 6.0, 6.0)]);
    let raw = [
        ("shortcut".to_string(), 0.0),
        ("resolution".to_string(), 0.25),
    ];
    let sharp = build_planner(PlannerKind::Grid, &raw).unwrap();
    let mut smooth_params = raw.to_vec();
    smooth_params.push(("smoothing".into(), 0.1));
    let smooth = build_planner(PlannerKind::Grid, &smooth_params).unwrap();
    let (a, b) = (v(1.0, 5.4), v(9.0, 5.4));
    let p0 = sharp.plan_in(&s, a, b).unwrap();
    let p1 = smooth.plan_in(&s, a, b).unwrap();
    assert!(p1.waypoints.len() > p0.waypoints.len());
    assert!(p1.length < p0.length);
    assert_free(&s, &p1.waypoints, "smoothed");
}

fn scene(rects: &[(f64, f64, f64, f64)]) -> PlanSpace {
    space(
        rects
            .iter()
            .map(|&(x, y, w, h)| rect(x, y, x + w, y + h))
            .collect(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]
    #[test]
    fn every_returned_path_is_collision_free(
        rects in prop::collection::vec((0.5f64..8.5, 0.5f64..8.5, 0.2f64..2.0, 0.2f64..2.0), 1..8),
        a in (0.1f64..9.9, 0.1f64..9.9),
        b in (0.1f64..9.9, 0.1f64..9.9),
    ) {
        let s = scene(&rects);
        let (a, b) = (v(a.0, a.1), v(b.0, b.1));
        prop_assume!(s.is_point_free(a) && s.is_point_free(b));
        let optimum = planner(PlannerKind::Visibility).plan_in(&s, a, b).ok().map(|p| p.length);
        let full = build_planner(PlannerKind::Visibility, &[("full_graph".into(), 1.0)]).unwrap();
        let full = full.plan_in(&s, a, b).ok().map(|p| p.length);
        match (optimum, full) {
            (Some(x), Some(y)) => prop_assert!((x - y).abs() < 1e-9, "reduced {} vs full {}", x, y),
            (x, y) => prop_assert_eq!(x.is_some(), y.is_some()),
        }
        for kind in PlannerKind::ALL {
            if let Ok(p) = planner(kind).plan_in(&s, a, b) {
                assert_free(&s, &p.waypoints, kind.name());
                let opt = optimum.expect("a path exists, so visibility finds one");
                prop_assert!(p.length >= opt - 1e-6, "{} shorter than the optimum", kind);
            }
        }
    }
}

const SCENE: &str = r#"
goal = [7.0, 5.0]
[arena]
width = 8.0
height = 6.0
[robot]
start = { x = 1.0, y = 1.0 }
radius = 0.2
[planner]
margin = 0.05
merge_gap = 0.1
[[known]]
id = "desk"
polygon = [[2.5, 1.5], [4.0, 1.5], [4.0, 3.5], [3.4, 3.5], [3.4, 2.2], [2.5, 2.2]]
[[known]]
id = "cabinet"
rectangle = { center = [4.55, 3.0], size = [0.5, 1.2], angle = 0 }
[[known]]
id = "pillar"
circle = { center = [6.0, 2.0], radius = 0.25 }
"#;

#[test]
fn every_planner_plans_in_a_scenario_configuration_space() {
    use fuzzynav_plan::cspace::ConfigSpace;
    use fuzzynav_world::Scenario;
    let s = Scenario::from_toml_str(SCENE, "scene.toml").unwrap();
    let cs = ConfigSpace::from_scenario(&s).unwrap();
    let (a, b) = (s.start().position(), s.goal());
    let best = planner(PlannerKind::Visibility)
        .plan(&cs, a, b)
        .unwrap()
        .length;
    for kind in PlannerKind::ALL {
        let p = planner(kind)
            .plan(&cs, a, b)
            .unwrap_or_else(|e| panic!("{kind}: {e}"));
        for w in p.waypoints.windows(2) {
            assert!(cs.is_segment_free(w[0], w[1]), "{kind}: {w:?}");
        }
        assert!(p.length >= best - 1e-6, "{kind}");
    }
    // Start inside the merged desk+cabinet obstacle: the message names both.
    let e = planner(PlannerKind::Grid)
        .plan(&cs, v(4.2, 3.0), b)
        .unwrap_err();
    assert!(
        e.to_string()
            .contains("inside merged obstacle of 2 (`cabinet`, `desk`)"),
        "{e}"
    );
}

#[test]
fn a_large_merged_obstacle_is_named_by_its_size_and_first_members() {
    use fuzzynav_plan::cspace::ConfigSpace;
    use fuzzynav_world::Scenario;
    // A wall of 40 touching pillars, merged into one obstacle.
    let mut text = String::from(
        "goal = [9.0, 4.0]\n[arena]\nwidth = 10.0\nheight = 6.0\n[robot]\nstart = { x = 1.0, y = 1.0 }\n",
    );
    for k in 0..40 {
        text.push_str(&format!(
            "[[known]]\nid = \"c{k}\"\ncircle = {{ center = [{}, 3.0], radius = 0.1 }}\n",
            1.0 + 0.2 * k as f64
        ));
    }
    let s = Scenario::from_toml_str(&text, "wall.toml").unwrap();
    let cs = ConfigSpace::from_scenario(&s).unwrap();
    assert_eq!(cs.obstacles().len(), 1);
    let e = planner(PlannerKind::Visibility)
        .plan(&cs, v(3.0, 3.15), s.goal())
        .unwrap_err()
        .to_string();
    assert!(
        e.ends_with(
            "is not in free space: it lies inside merged obstacle of 40 (`c0`, `c1`, `c10`, …)"
        ),
        "{e}"
    );
    let e = planner(PlannerKind::Warren)
        .plan(&cs, s.start().position(), v(5.0, 2.95))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("merged obstacle of 40 (") && !e.contains("c11"),
        "{e}"
    );
}

#[test]
fn reduced_graph_finds_the_path_bending_round_two_corners_on_one_side() {
    // Found by the property test: the shortest path bends round the lower
    // left corners of both boxes, a line in the "opposite" tangent cone.
    let s = scene(&[
        (
            8.434659984444513,
            3.2346401837626684,
            0.2,
            0.6281464845531339,
        ),
        (4.368586743957865, 5.851163881846785, 0.2, 0.2),
    ]);
    let (a, b) = (
        v(9.548614661091102, 2.8945195033772477),
        v(0.1, 8.617896974043381),
    );
    let full = build_planner(PlannerKind::Visibility, &[("full_graph".into(), 1.0)]).unwrap();
    let l_full = full.plan_in(&s, a, b).unwrap().length;
    let l = planner(PlannerKind::Visibility)
        .plan_in(&s, a, b)
        .unwrap()
        .length;
    assert!((l - l_full).abs() < 1e-9, "{l} vs {l_full}");
}

#[test]
fn warren_fails_in_a_maze_with_a_named_error_thesis_fig_8() {
    use fuzzynav_plan::bridge::space_from_obstacles;
    use fuzzynav_plan::scenes::{arena, generate, SceneKind};
    let scene = generate(SceneKind::Maze, 2, 0);
    let (cs, _) = space_from_obstacles(&scene.obstacles, arena(&scene), 0.2, 0.1).unwrap();
    let t0 = std::time::Instant::now();
    let e = WarrenPlanner::default()
        .plan(&cs, scene.start, scene.goal)
        .unwrap_err();
    assert!(matches!(e, PlanError::Warren(_)), "{e}");
    assert!(t0.elapsed().as_secs() < 10, "bounded, not a hang");
    let p = planner(PlannerKind::Visibility)
        .plan(&cs, scene.start, scene.goal)
        .unwrap();
    assert!(p.length > scene.start.distance(scene.goal));
}

/// Random scenes like the benchmark's, smaller: convex polygons grown by
/// 0.2 m with round corners (many-vertex arcs) and merged when close.
fn grown_scene(n: usize, seed: u64) -> PlanSpace {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let arena = Rect::new(v(0.0, 0.0), v(10.0, 10.0)).unwrap();
    let obstacles: Vec<Polygon> = (0..n)
        .map(|_| {
            let c = v(rng.gen_range(1.5..8.5), rng.gen_range(1.5..8.5));
            Polygon::regular(
                c,
                rng.gen_range(0.3..0.9),
                rng.gen_range(3..9),
                rng.gen_range(0.0..std::f64::consts::TAU),
            )
            .unwrap()
        })
        .collect();
    fuzzynav_plan::bridge::space_from_obstacles(&obstacles, arena, 0.2, 0.1)
        .unwrap()
        .1
}

/// Reference shortest length: Dijkstra over the visibility graph of every
/// convex outline vertex, each edge tested with the plain segment query.
/// Shares nothing with the planner but `PlanSpace::is_segment_free`.
/// Vertices are moved 1e-7 m outward, as the planner's are, so that no edge
/// merely grazes an outline (where rounding may call it blocked).
fn brute_force_length(s: &PlanSpace, a: Vec2, b: Vec2) -> Option<f64> {
    let mut pts = vec![a, b];
    for p in s.obstacles() {
        let w = p.vertices();
        let n = w.len();
        for i in 0..n {
            let (p, c, q) = (w[(i + n - 1) % n], w[i], w[(i + 1) % n]);
            let (Some(d1), Some(d2)) = ((c - p).normalized(), (q - c).normalized()) else {
                continue;
            };
            let Some(out) = (-(d1.perp() + d2.perp())).normalized() else {
                continue;
            };
            let c = c + out * 1e-7;
            if (d1).cross(d2) > 0.0 && s.in_bounds(c) {
                pts.push(c);
            }
        }
    }
    let mut dist = vec![f64::INFINITY; pts.len()];
    let mut done = vec![false; pts.len()];
    dist[0] = 0.0;
    loop {
        let u = (0..pts.len())
            .filter(|&i| !done[i] && dist[i].is_finite())
            .min_by(|&i, &j| dist[i].total_cmp(&dist[j]))?;
        if u == 1 {
            return Some(dist[1]);
        }
        done[u] = true;
        for w in 0..pts.len() {
            let d = dist[u] + pts[u].distance(pts[w]);
            if !done[w] && d < dist[w] && s.is_segment_free(pts[u], pts[w]) {
                dist[w] = d;
            }
        }
    }
}

#[test]
fn visibility_is_the_shortest_path_round_grown_obstacles() {
    use rand::{Rng, SeedableRng};
    let reduced = planner(PlannerKind::Visibility);
    let full = build_planner(PlannerKind::Visibility, &[("full_graph".into(), 1.0)]).unwrap();
    let mut checked = 0;
    for seed in 0..10u64 {
        let s = grown_scene(8, seed);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(100 + seed);
        let mut pairs = vec![(v(0.3, 0.3), v(9.7, 9.7))];
        pairs.extend((0..5).map(|_| {
            let mut p = || v(rng.gen_range(0.3..9.7), rng.gen_range(0.3..9.7));
            (p(), p())
        }));
        let mut brute = 2;
        for (a, b) in pairs {
            if !(s.is_point_free(a) && s.is_point_free(b)) {
                continue;
            }
            let l = reduced.plan_in(&s, a, b).map(|p| p.length);
            let lf = full.plan_in(&s, a, b).map(|p| p.length);
            match (&l, &lf) {
                (Ok(x), Ok(y)) => assert!((x - y).abs() < 1e-9, "seed {seed}: {x} vs full {y}"),
                _ => assert_eq!(l.is_ok(), lf.is_ok(), "seed {seed}: {l:?} vs {lf:?}"),
            }
            // The independent reference on two per scene (it is slow).
            if brute > 0 {
                brute -= 1;
                let r = brute_force_length(&s, a, b);
                match (&l, r) {
                    (Ok(x), Some(y)) => assert!((x - y).abs() < 1e-9, "seed {seed}: {x} vs {y}"),
                    _ => assert_eq!(l.is_ok(), r.is_some(), "seed {seed}"),
                }
            }
            checked += 1;
        }
    }
    assert!(checked >= 30, "only {checked} free start/goal pairs");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    /// Boxes on an integer grid, merged where closer than 0.5 (as a
    /// configuration space does), start and goal on grid points too: exact
    /// ties between paths and collinear corners everywhere. The reduced
    /// graph's tangent, taut and run filters must lose nothing against the
    /// full graph.
    #[test]
    fn reduced_graph_is_exact_with_ties_and_collinear_corners(
        boxes in prop::collection::vec((1u8..9, 1u8..9, 1u8..4, 1u8..4), 1..10),
        a in (0u8..11, 0u8..11),
        b in (0u8..11, 0u8..11),
    ) {
        let rects: Vec<Polygon> = boxes
            .iter()
            .map(|&(x, y, w, h)| {
                let (x, y) = (x as f64, y as f64);
                rect(x, y, (x + w as f64).min(9.5), (y + h as f64).min(9.5))
            })
            .collect();
        let arena = Rect::new(v(0.0, 0.0), v(10.0, 10.0)).unwrap();
        let s = fuzzynav_plan::bridge::space_from_obstacles(&rects, arena, 0.0, 0.5).unwrap().1;
        prop_assert!(s.obstacles_separated());
        let (a, b) = (v(a.0.min(10) as f64, a.1.min(10) as f64), v(b.0.min(10) as f64, b.1.min(10) as f64));
        prop_assume!(s.is_point_free(a) && s.is_point_free(b));
        let reduced = planner(PlannerKind::Visibility).plan_in(&s, a, b).map(|p| p.length);
        let full = build_planner(PlannerKind::Visibility, &[("full_graph".into(), 1.0)])
            .unwrap()
            .plan_in(&s, a, b)
            .map(|p| p.length);
        match (&reduced, &full) {
            (Ok(x), Ok(y)) => prop_assert!((x - y).abs() < 1e-9, "reduced {} vs full {}", x, y),
            _ => prop_assert_eq!(reduced.is_ok(), full.is_ok(), "{:?} vs {:?}", reduced, full),
        }
    }
}

#[test]
fn only_merged_configuration_spaces_count_as_apart() {
    // Bare polygons may touch (these two boxes meet at (5,2)), so the
    // visibility planner does not demand taut paths among them.
    let touching = scene(&[(2.0, 1.0, 3.0, 1.0), (5.0, 2.0, 3.0, 1.0)]);
    assert!(!touching.obstacles_separated());
    let boxes = [rect(2.0, 1.0, 5.0, 2.0), rect(5.0, 2.0, 8.0, 3.0)];
    let arena = Rect::new(v(0.0, 0.0), v(10.0, 10.0)).unwrap();
    let merged = fuzzynav_plan::bridge::space_from_obstacles(&boxes, arena, 0.0, 0.5)
        .unwrap()
        .1;
    assert!(merged.obstacles_separated());
    assert_eq!(merged.obstacles().len(), 1);
}

#[test]
fn a_start_walled_in_by_merged_obstacles_is_free_but_has_no_way_out() {
    use fuzzynav_plan::cspace::ConfigSpace;
    use fuzzynav_plan::PlanError;
    use fuzzynav_world::Scenario;
    // A ring of 32 pillars, too close for the robot to pass, round the start.
    let mut text = String::from(
        "goal = [9.0, 3.0]\n[arena]\nwidth = 10.0\nheight = 6.0\n[robot]\nstart = { x = 5.0, y = 3.0 }\n",
    );
    for k in 0..32 {
        let a = k as f64 * std::f64::consts::TAU / 32.0;
        text.push_str(&format!(
            "[[known]]\nid = \"p{k}\"\ncircle = {{ center = [{}, {}], radius = 0.1 }}\n",
            5.0 + a.cos(),
            3.0 + a.sin()
        ));
    }
    let s = Scenario::from_toml_str(&text, "ring.toml").unwrap();
    let cs = ConfigSpace::from_scenario(&s).unwrap();
    assert_eq!(cs.obstacles().len(), 1);
    assert_eq!(cs.obstacles()[0].pockets.len(), 1);
    for kind in [PlannerKind::Visibility, PlannerKind::Warren] {
        let e = planner(kind)
            .plan(&cs, s.start().position(), s.goal())
            .unwrap_err();
        assert!(
            matches!(e, PlanError::WalledIn { what: "start", .. }),
            "{e}"
        );
        assert_eq!(
            e.to_string(),
            "start (5.000, 3.000) is walled in: it is free, but merged obstacle of 32 (`p0`, `p1`, `p10`, …) encloses it on every side"
        );
    }
    // Inside the ring's own outline it is an obstacle as ever.
    let e = planner(PlannerKind::Visibility)
        .plan(&cs, v(6.0, 3.0), s.goal())
        .unwrap_err();
    assert!(matches!(e, PlanError::StartInObstacle { .. }), "{e}");
}
