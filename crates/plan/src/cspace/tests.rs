//! Tests of the configuration space, including property tests.

use super::*;
use fuzzynav_geom::{Circle, PointLocation, Shape, ShapeQuery};
use proptest::prelude::*;

fn arena(w: f64, h: f64, walls: bool) -> Arena {
    Arena {
        width: w,
        height: h,
        walls,
    }
}

fn settings(radius: f64, margin: f64, gap: f64) -> CSpaceSettings {
    CSpaceSettings {
        robot_radius: radius,
        margin,
        merge_gap: gap,
        chord_error: 0.002,
        circle_growth: CircleGrowth::Round,
        adaptive: true,
    }
}

fn uniform(radius: f64, margin: f64, gap: f64) -> CSpaceSettings {
    CSpaceSettings {
        adaptive: false,
        ..settings(radius, margin, gap)
    }
}

fn rect_obstacle(id: &str, x0: f64, y0: f64, x1: f64, y1: f64) -> Obstacle {
    Obstacle {
        id: id.into(),
        shape: Shape::Rect(Rect::new(Vec2::new(x0, y0), Vec2::new(x1, y1)).unwrap()),
    }
}

fn circle_obstacle(id: &str, x: f64, y: f64, r: f64) -> Obstacle {
    Obstacle {
        id: id.into(),
        shape: Shape::Circle(Circle::new(Vec2::new(x, y), r).unwrap()),
    }
}

#[test]
fn obstacles_farther_apart_than_the_gap_stay_separate() {
    // Grown by 0.25 each, 1.0 apart raw → 0.5 apart grown > gap 0.1.
    let known = [
        rect_obstacle("a", 1.0, 1.0, 2.0, 2.0),
        rect_obstacle("b", 3.0, 1.0, 4.0, 2.0),
    ];
    let cs = ConfigSpace::new(&known, &arena(6.0, 4.0, true), &settings(0.2, 0.05, 0.1)).unwrap();
    assert_eq!(cs.obstacles().len(), 2);
    assert!(cs.is_segment_free(Vec2::new(2.5, 0.5), Vec2::new(2.5, 3.5)));
    // 0.58 apart raw → 0.08 grown < gap 0.1: merged (thesis fig. 9), in
    // the thesis's construction (the adaptive one keeps it open: below).
    let known = [
        rect_obstacle("a", 1.0, 1.0, 2.0, 2.0),
        rect_obstacle("b", 2.58, 1.0, 3.58, 2.0),
    ];
    let cs = ConfigSpace::new(&known, &arena(6.0, 4.0, true), &uniform(0.2, 0.05, 0.1)).unwrap();
    assert_eq!(cs.obstacles().len(), 1);
    assert!(cs.obstacles()[0].is_merged());
    assert_eq!(cs.obstacles()[0].label(), "a+b");
    // The gap between them is now blocked.
    assert!(!cs.is_point_free(Vec2::new(2.29, 1.5)));
    assert!(!cs.is_segment_free(Vec2::new(2.29, 0.5), Vec2::new(2.29, 3.5)));
}

#[test]
fn the_margin_gives_way_where_the_robot_fits_and_only_there() {
    // 0.58 apart: the robot (0.4 wide) fits with 0.18 to spare; full
    // margins and the merge gap would need 0.2. The margins give way so a
    // band of at least half the spare room stays free between them.
    let known = [
        rect_obstacle("a", 1.0, 1.0, 2.0, 2.0),
        rect_obstacle("b", 2.58, 1.0, 3.58, 2.0),
        rect_obstacle("far", 1.0, 3.0, 2.0, 3.5),
    ];
    let cs = ConfigSpace::new(&known, &arena(6.0, 5.0, true), &settings(0.2, 0.05, 0.1)).unwrap();
    assert_eq!(cs.obstacles().len(), 3);
    assert!(cs.obstacles_apart());
    assert!(cs.is_segment_free(Vec2::new(2.29, 0.5), Vec2::new(2.29, 2.6)));
    let g: Vec<f64> = cs.obstacles().iter().map(|o| o.growth).collect();
    assert!(g[0] < 0.25 && g[0] >= 0.2 && g[0] == g[1], "{g:?}");
    // Full margin kept by the obstacle with room round it, and the walls.
    assert_eq!(g[2], 0.25);
    assert_eq!(cs.wall_growth(), [0.25; 4]);
    // 0.38 apart: the robot does not fit, so they are merged.
    let known = [
        rect_obstacle("a", 1.0, 1.0, 2.0, 2.0),
        rect_obstacle("b", 2.38, 1.0, 3.38, 2.0),
    ];
    let cs = ConfigSpace::new(&known, &arena(6.0, 4.0, true), &settings(0.2, 0.05, 0.1)).unwrap();
    assert_eq!(cs.obstacles().len(), 1);
    assert_eq!(cs.obstacles()[0].label(), "a+b");
    // Beside a wall: 0.45 from it, the wall and the box share the room.
    let known = [rect_obstacle("a", 0.45, 1.0, 1.5, 2.0)];
    let cs = ConfigSpace::new(&known, &arena(4.0, 4.0, true), &settings(0.2, 0.05, 0.1)).unwrap();
    assert!(cs.wall_growth()[3] < 0.25 && cs.wall_growth()[0] == 0.25);
    assert!(cs.is_segment_free(Vec2::new(0.225, 0.5), Vec2::new(0.225, 3.5)));
}

#[test]
fn a_point_with_the_robots_clearance_is_kept_free() {
    let known = [circle_obstacle("pillar", 2.0, 2.0, 0.3)];
    // 0.21 m from the pillar: inside radius + margin (0.25), outside the radius.
    let p = Vec2::new(2.0, 2.51);
    let cs = ConfigSpace::new(&known, &arena(4.0, 4.0, true), &settings(0.2, 0.05, 0.1)).unwrap();
    assert!(!cs.is_point_free(p));
    let cs = ConfigSpace::with_free_points(
        &known,
        &arena(4.0, 4.0, true),
        &settings(0.2, 0.05, 0.1),
        &[p, Vec2::new(0.21, 0.21), Vec2::new(2.0, 2.45)],
    )
    .unwrap();
    assert!(cs.is_point_free(p));
    assert!(cs.is_point_free(Vec2::new(0.21, 0.21)), "near two walls");
    assert!(cs.is_segment_free(p, Vec2::new(2.0, 3.5)));
    // A point closer than the radius is not helped: the robot overlaps.
    assert!(!cs.is_point_free(Vec2::new(2.0, 2.45)));
    // The thesis's construction ignores the points.
    let u = ConfigSpace::with_free_points(
        &known,
        &arena(4.0, 4.0, true),
        &uniform(0.2, 0.05, 0.1),
        &[p],
    )
    .unwrap();
    assert!(!u.is_point_free(p));
}

#[test]
fn labels_and_descriptions_stay_short() {
    let o = |ids: &[&str]| GrownObstacle {
        polygon: fuzzynav_geom::Polygon::regular(Vec2::ZERO, 1.0, 3, 0.0).unwrap(),
        sources: ids.iter().map(|s| s.to_string()).collect(),
        growth: 0.25,
        pockets: Vec::new(),
    };
    assert_eq!(o(&["crate"]).describe(), "obstacle `crate`");
    assert_eq!(o(&["a", "b"]).label(), "a+b");
    assert_eq!(o(&["a", "b"]).describe(), "merged obstacle of 2 (`a`, `b`)");
    let many: Vec<String> = (0..412).map(|i| format!("c{i}")).collect();
    let mut ids: Vec<&str> = many.iter().map(String::as_str).collect();
    ids.sort();
    let big = o(&ids);
    assert_eq!(big.label(), "c0+c1+c10+… (412 obstacles)");
    assert_eq!(
        big.describe(),
        "merged obstacle of 412 (`c0`, `c1`, `c10`, …)"
    );
}

#[test]
fn walls_bound_the_free_space() {
    let cs = ConfigSpace::new(&[], &arena(4.0, 3.0, true), &settings(0.2, 0.05, 0.1)).unwrap();
    assert_eq!(
        cs.free_bounds(),
        Rect::from_corners(Vec2::new(0.25, 0.25), Vec2::new(3.75, 2.75))
    );
    assert!(cs.is_point_free(Vec2::new(0.25, 1.0)));
    assert!(!cs.is_point_free(Vec2::new(0.2, 1.0)));
    assert!(!cs.is_segment_free(Vec2::new(1.0, 1.0), Vec2::new(3.9, 1.0)));
    let n = cs.nearest_obstacle(Vec2::new(1.0, 2.5)).unwrap();
    assert_eq!(n.what, Nearby::Wall(Wall::North));
    assert!((n.distance - 0.25).abs() < 1e-12);
    assert!((cs.clearance(Vec2::new(1.0, 1.0)) - 0.75).abs() < 1e-12);
    let open = ConfigSpace::new(&[], &arena(4.0, 3.0, false), &settings(0.2, 0.05, 0.1)).unwrap();
    assert!(open.is_point_free(Vec2::new(0.0, 1.0)));
    assert!(open.nearest_obstacle(Vec2::new(1.0, 1.0)).is_none());
}

#[test]
fn point_and_segment_queries_around_a_grown_circle() {
    let known = [circle_obstacle("pillar", 2.0, 2.0, 0.3)];
    let cs = ConfigSpace::new(&known, &arena(4.0, 4.0, false), &settings(0.2, 0.05, 0.1)).unwrap();
    // Grown radius 0.55.
    assert!(!cs.is_point_free(Vec2::new(2.0, 2.54)));
    assert!(cs.is_point_free(Vec2::new(2.0, 2.56)));
    assert!(!cs.is_segment_free(Vec2::new(0.5, 2.5), Vec2::new(3.5, 2.5)));
    assert!(cs.is_segment_free(Vec2::new(0.5, 2.6), Vec2::new(3.5, 2.6)));
    let n = cs.nearest_obstacle(Vec2::new(2.0, 3.5)).unwrap();
    assert_eq!(n.what, Nearby::Obstacle(0));
    assert!((n.distance - 0.95).abs() < 0.003);
    assert_eq!(cs.obstacle_at(Vec2::new(2.0, 2.0)), Some(0));
    assert_eq!(
        cs.obstacles_on_segment(Vec2::new(0.5, 2.5), Vec2::new(3.5, 2.5)),
        vec![0]
    );
    // The thesis's octagon is smaller than the true offset between its corners.
    let mut s8 = settings(0.2, 0.05, 0.1);
    s8.circle_growth = CircleGrowth::EightPoint;
    let cs8 = ConfigSpace::new(&known, &arena(4.0, 4.0, false), &s8).unwrap();
    assert_eq!(cs8.obstacles()[0].polygon.len(), 8);
    let mid = Vec2::new(2.0, 2.0) + Vec2::from_angle(std::f64::consts::PI / 8.0) * 0.53;
    assert!(cs8.is_point_free(mid) && !cs.is_point_free(mid));
}

#[test]
fn segments_may_slide_along_an_outline_but_not_cut_a_corner() {
    let known = [rect_obstacle("box", 1.0, 1.0, 2.0, 2.0)];
    let mut s = settings(0.0, 0.0, 0.0);
    s.chord_error = 0.001;
    let cs = ConfigSpace::new(&known, &arena(3.0, 3.0, false), &s).unwrap();
    // Zero growth: the obstacle is the box itself.
    assert!(cs.is_segment_free(Vec2::new(0.5, 1.0), Vec2::new(2.5, 1.0)));
    assert!(cs.is_segment_free(Vec2::new(0.5, 0.5), Vec2::new(1.0, 1.0)));
    assert!(!cs.is_segment_free(Vec2::new(0.5, 0.5), Vec2::new(2.5, 2.5)));
    // Through the corner (1, 1) only: touches, free.
    assert!(cs.is_segment_free(Vec2::new(0.0, 2.0), Vec2::new(2.0, 0.0)));
    // Cutting the corner: blocked.
    assert!(!cs.is_segment_free(Vec2::new(0.0, 2.5), Vec2::new(2.5, 0.0)));
    assert!(cs.is_segment_free(Vec2::new(0.0, 2.0), Vec2::new(1.0, 1.0)));
    assert!(cs.is_point_free(Vec2::new(1.0, 1.5)));
}

#[test]
fn a_concave_obstacle_grows_into_one_polygon() {
    let u = fuzzynav_geom::Polygon::new(vec![
        Vec2::new(1.0, 1.0),
        Vec2::new(3.0, 1.0),
        Vec2::new(3.0, 3.0),
        Vec2::new(2.6, 3.0),
        Vec2::new(2.6, 1.4),
        Vec2::new(1.4, 1.4),
        Vec2::new(1.4, 3.0),
        Vec2::new(1.0, 3.0),
    ])
    .unwrap();
    let known = [Obstacle {
        id: "u".into(),
        shape: Shape::Polygon(u),
    }];
    let cs = ConfigSpace::new(&known, &arena(4.0, 4.0, false), &settings(0.2, 0.05, 0.1)).unwrap();
    assert_eq!(cs.obstacles().len(), 1);
    // Inside the U, 0.35 m from each arm: free (the arms' growth is 0.25).
    assert!(cs.is_point_free(Vec2::new(2.0, 2.5)));
    assert!(!cs.is_segment_free(Vec2::new(2.0, 2.5), Vec2::new(2.0, 0.5)));
}

/// Random scenes of circles and rectangles.
fn scene() -> impl Strategy<Value = Vec<Obstacle>> {
    prop::collection::vec(
        (
            0.5..9.5f64,
            0.5..9.5f64,
            0.05..0.6f64,
            0.05..0.8f64,
            any::<bool>(),
        ),
        1..12,
    )
    .prop_map(|v| {
        v.into_iter()
            .enumerate()
            .map(|(i, (x, y, a, b, round))| {
                if round {
                    circle_obstacle(&format!("o{i}"), x, y, a)
                } else {
                    rect_obstacle(&format!("o{i}"), x - a, y - b, x + a, y + b)
                }
            })
            .collect()
    })
}

fn strictly_inside_any(cs: &ConfigSpace, p: Vec2) -> bool {
    cs.obstacles()
        .iter()
        .any(|o| o.polygon.locate(p) == PointLocation::Inside)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// A segment reported free never enters a grown obstacle, and the
    /// fast point query agrees with a brute-force one.
    #[test]
    fn free_segments_never_enter_grown_obstacles(
        known in scene(),
        gap in 0.0..0.3f64,
        segs in prop::collection::vec((0.0..10.0f64, 0.0..10.0f64, 0.0..10.0f64, 0.0..10.0f64), 60),
    ) {
        let cs = ConfigSpace::new(&known, &arena(10.0, 10.0, true), &settings(0.2, 0.05, gap)).unwrap();
        let mut free_count = 0;
        for (ax, ay, bx, by) in segs {
            let (a, b) = (Vec2::new(ax, ay), Vec2::new(bx, by));
            // Short segments too: they exercise single-cell walks.
            let b = if ax < 5.0 { a.lerp(b, 0.1) } else { b };
            let brute_point = cs.free_bounds().contains(a) && !strictly_inside_any(&cs, a);
            prop_assert_eq!(cs.is_point_free(a), brute_point, "point {:?}", a);
            if cs.is_segment_free(a, b) {
                free_count += 1;
                for i in 0..=400 {
                    let p = a.lerp(b, i as f64 / 400.0);
                    prop_assert!(!strictly_inside_any(&cs, p), "free segment {:?}→{:?} enters at {:?}", a, b, p);
                }
            } else {
                // Blocked segments must really be blocked somewhere (or leave the bounds).
                let leaves = !cs.free_bounds().contains(a) || !cs.free_bounds().contains(b);
                let hits = (0..=2000).any(|i| strictly_inside_any(&cs, a.lerp(b, i as f64 / 2000.0)));
                let grazes = cs.obstacles().iter().any(|o| o.polygon.intersects_segment(&Segment::new(a, b)));
                prop_assert!(leaves || hits || grazes, "blocked segment {:?}→{:?} touches nothing", a, b);
            }
        }
        let _ = free_count;
    }

    /// Every known obstacle's points within its growth are covered by the
    /// configuration space: within the robot radius always, within radius
    /// plus margin in the thesis's construction.
    #[test]
    fn grown_obstacles_cover_the_growth_band(known in scene(), adaptive: bool, samples in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64), 100)) {
        let s = CSpaceSettings { adaptive, ..settings(0.2, 0.05, 0.1) };
        let cs = ConfigSpace::new(&known, &arena(10.0, 10.0, false), &s).unwrap();
        for (u, v) in samples {
            let p = Vec2::new(u * 10.0, v * 10.0);
            for o in &known {
                let d = o.shape.distance_to_point(p);
                let grown = cs.obstacles().iter().find(|g| g.sources.contains(&o.id)).unwrap();
                prop_assert!(grown.growth >= 0.2 && grown.growth <= s.growth());
                if d < grown.growth || d < 0.2 {
                    prop_assert!(!cs.is_point_free(p), "{:?} is {} from {} but free", p, d, o.id);
                }
                if !adaptive {
                    prop_assert_eq!(grown.growth, s.growth());
                }
            }
            let d = known.iter().map(|o| o.shape.distance_to_point(p)).fold(f64::INFINITY, f64::min);
            if d > s.growth() + cs.chord_error() + 1e-9 && cs.is_point_free(p) {
                prop_assert!(cs.clearance(p) > 0.0);
            }
        }
    }

    /// The adaptive margin never closes a passage the robot fits through:
    /// whatever the bare robot (radius only, no margin) can drive between
    /// two points, it can drive with the margin too — and the points
    /// themselves stay free.
    #[test]
    fn the_adaptive_margin_keeps_every_passage_the_robot_fits(
        known in scene(),
        walls: bool,
        pts in prop::collection::vec((0.3..9.7f64, 0.3..9.7f64), 8),
    ) {
        use crate::planner::{build_planner, PlannerKind};
        let a = arena(10.0, 10.0, walls);
        let bare = ConfigSpace::new(&known, &a, &uniform(0.2, 0.0, 0.0)).unwrap();
        let pts: Vec<Vec2> = pts
            .into_iter()
            .map(|(x, y)| Vec2::new(x, y))
            .filter(|&p| bare.clearance(p) > 1e-6)
            .collect();
        let cs = ConfigSpace::with_free_points(&known, &a, &settings(0.2, 0.05, 0.1), &pts).unwrap();
        let vis = build_planner(PlannerKind::Visibility, &[]).unwrap();
        for w in pts.windows(2) {
            prop_assert!(cs.is_point_free(w[0]), "{:?} with clearance is not free", w[0]);
            if vis.plan(&bare, w[0], w[1]).is_ok() {
                let p = vis.plan(&cs, w[0], w[1]);
                prop_assert!(p.is_ok(), "{:?} → {:?}: {:?}", w[0], w[1], p.err());
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// The indexed nearest-obstacle search agrees with a scan of every
    /// outline.
    #[test]
    fn nearest_obstacle_agrees_with_a_scan(known in scene(), pts in prop::collection::vec((0.0..10.0f64, 0.0..10.0f64), 50)) {
        let cs = ConfigSpace::new(&known, &arena(10.0, 10.0, true), &settings(0.2, 0.05, 0.1)).unwrap();
        for (x, y) in pts {
            let p = Vec2::new(x, y);
            let Some(n) = cs.nearest_obstacle(p) else { continue };
            let f = cs.free_bounds();
            let wall = if f.contains(p) {
                (p.x - f.min.x).min(f.max.x - p.x).min(p.y - f.min.y).min(f.max.y - p.y)
            } else {
                0.0
            };
            let scan = cs
                .obstacles()
                .iter()
                .map(|o| if o.polygon.locate(p) == PointLocation::Inside { 0.0 } else { o.polygon.distance_to_boundary(p) })
                .fold(wall, f64::min);
            prop_assert!((n.distance - scan).abs() < 1e-9, "{:?}: {} vs {}", p, n.distance, scan);
            prop_assert!((n.point.distance(p) - n.distance).abs() < 1e-9 || n.distance == 0.0);
        }
    }
}
