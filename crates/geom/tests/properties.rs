//! Property tests: random simple polygons (star-shaped, often concave).

use fuzzynav_geom::{thesis_area, PointLocation, Polygon, Vec2};
use proptest::prelude::*;

/// A random star-shaped polygon around `c`: distinct sorted angles, random
/// radii. Star-shaped rings are always simple; most are concave.
fn star_polygon() -> impl Strategy<Value = Vec<Vec2>> {
    (
        -50.0..50.0f64,
        -50.0..50.0f64,
        prop::collection::vec((0.0..1.0f64, 0.2..5.0f64), 3..24),
        any::<bool>(),
    )
        .prop_map(|(cx, cy, mut spokes, clockwise)| {
            // Spread angles over the circle, one sector per vertex, so
            // they are distinct and the ring winds once.
            let n = spokes.len();
            spokes.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut pts: Vec<Vec2> = spokes
                .iter()
                .enumerate()
                .map(|(i, &(jitter, r))| {
                    let theta = std::f64::consts::TAU * (i as f64 + 0.1 + 0.8 * jitter) / n as f64;
                    Vec2::new(cx, cy) + Vec2::from_angle(theta) * r
                })
                .collect();
            if clockwise {
                pts.reverse();
            }
            pts
        })
}

/// Area and centroid by fan triangulation from an arbitrary apex `o`
/// (signed triangle areas and area-weighted triangle centroids).
fn by_triangles(v: &[Vec2], o: Vec2) -> (f64, Vec2) {
    let mut area = 0.0;
    let mut moment = Vec2::ZERO;
    for i in 0..v.len() {
        let (a, b) = (v[i], v[(i + 1) % v.len()]);
        let t = 0.5 * (a - o).cross(b - o);
        area += t;
        moment += (o + a + b) / 3.0 * t;
    }
    (area.abs(), moment / area)
}

/// Winding number by summing the angles the edges subtend at `p`.
fn angle_winding(v: &[Vec2], p: Vec2) -> i32 {
    let mut total = 0.0;
    for i in 0..v.len() {
        let (a, b) = (v[i] - p, v[(i + 1) % v.len()] - p);
        total += a.cross(b).atan2(a.dot(b));
    }
    (total / std::f64::consts::TAU).round() as i32
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn area_and_centroid_agree_with_triangulation(v in star_polygon(), ox in -80.0..80.0f64, oy in -80.0..80.0f64) {
        let p = Polygon::new(v.clone()).unwrap();
        let (area, centroid) = by_triangles(&v, Vec2::new(ox, oy));
        let scale = 1.0 + area;
        prop_assert!((p.area() - area).abs() <= 1e-9 * scale, "{} vs {}", p.area(), area);
        prop_assert!((p.centroid() - centroid).length() <= 1e-7, "{:?} vs {:?}", p.centroid(), centroid);
        // The thesis's fig. 13 method agrees too, in either direction of travel.
        prop_assert!((thesis_area(&v) - p.area()).abs() <= 1e-9 * scale);
    }

    #[test]
    fn point_in_polygon_agrees_with_winding_number(v in star_polygon(), pts in prop::collection::vec((-60.0..60.0f64, -60.0..60.0f64), 40)) {
        let p = Polygon::new(v.clone()).unwrap();
        let bb = p.bounding_box();
        for (x, y) in pts {
            // Map half of the samples into the bounding box, where it matters.
            let q = if x > 0.0 {
                Vec2::new(bb.min.x + (x / 60.0) * bb.width(), bb.min.y + ((y + 60.0) / 120.0) * bb.height())
            } else {
                Vec2::new(x, y)
            };
            if p.distance_to_boundary(q) < 1e-9 {
                continue; // the angle sum is ill-conditioned on the boundary
            }
            let inside = angle_winding(p.vertices(), q) != 0;
            let located = p.locate(q);
            prop_assert_eq!(located == PointLocation::Inside, inside, "point {:?}", q);
            prop_assert!(located != PointLocation::Boundary);
        }
    }

    #[test]
    fn vertices_and_edge_midpoints_are_on_the_boundary(v in star_polygon()) {
        let p = Polygon::new(v).unwrap();
        for (i, &q) in p.vertices().iter().enumerate() {
            prop_assert_eq!(p.locate(q), PointLocation::Boundary);
            let e = p.edge(i);
            // Axis-parallel midpoints are exact; others may round off the
            // line, but must then be within rounding of it.
            let m = e.midpoint();
            prop_assert!(p.locate(m) == PointLocation::Boundary || p.distance_to_boundary(m) < 1e-12);
        }
    }

    #[test]
    fn orientation_is_normalised_ccw(v in star_polygon()) {
        let p = Polygon::new(v).unwrap();
        prop_assert!(fuzzynav_geom::signed_area(p.vertices()) > 0.0);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A grown obstacle holds every point within the growth distance and
    /// none beyond growth + chord error.
    #[test]
    fn grown_polygon_is_within_its_chord_error(
        v in star_polygon(),
        d in 0.05..0.6f64,
        e in 0.001..0.02f64,
        samples in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64), 200),
    ) {
        use fuzzynav_geom::{grow, ShapeQuery};
        let p = Polygon::new(v).unwrap();
        let grown = grow::offset(&p, d, e).unwrap();
        let e = grow::effective_chord_error(d, e);
        let bb = p.bounding_box().expanded(d + 3.0 * e);
        for (i, &(a, b, c)) in samples.iter().enumerate() {
            // Half uniform in the box, half near the boundary band.
            let q = if i % 2 == 0 {
                Vec2::new(bb.min.x + a * bb.width(), bb.min.y + b * bb.height())
            } else {
                let k = (a * p.len() as f64) as usize % p.len();
                let edge = p.edge(k);
                let base = edge.at(b);
                let dir = Vec2::from_angle(c * std::f64::consts::TAU);
                base + dir * (d + (c - 0.5) * 4.0 * e)
            };
            let dist = p.distance_to_point(q);
            let inside = grown.iter().any(|g| g.contains_point(q));
            if dist <= d {
                prop_assert!(inside, "{:?} at distance {} ≤ {} is outside the grown polygon", q, dist, d);
            } else if dist > d + e {
                prop_assert!(!inside, "{:?} at distance {} > {} + {} is inside", q, dist, d, e);
            }
        }
    }
}
