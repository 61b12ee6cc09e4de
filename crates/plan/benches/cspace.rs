//! Configuration-space queries against 100 grown obstacles.
//!
//! `cargo bench -p fuzzynav-plan --bench cspace -- --warm-up-time 1 --measurement-time 3`
//! Results and the machine they came from: docs/benchmarks/cspace.md.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use fuzzynav_geom::{Circle, Polygon, Rect, Shape, Vec2};
use fuzzynav_plan::cspace::{CSpaceSettings, ConfigSpace};
use fuzzynav_world::{Arena, CircleGrowth, Obstacle};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const QUERIES: usize = 4096;

/// 100 obstacles (circles, rectangles, concave star polygons) on a jittered
/// 10 × 10 lattice in a 20 m × 20 m walled arena, spaced so that none merge.
fn scene(rng: &mut ChaCha8Rng) -> Vec<Obstacle> {
    let mut out = Vec::new();
    for i in 0..10 {
        for j in 0..10 {
            let c = Vec2::new(1.0 + 2.0 * i as f64, 1.0 + 2.0 * j as f64)
                + Vec2::new(rng.gen_range(-0.2..0.2), rng.gen_range(-0.2..0.2));
            let shape = match rng.gen_range(0..3) {
                0 => Shape::Circle(Circle::new(c, rng.gen_range(0.15..0.45)).unwrap()),
                1 => Shape::Rect(
                    Rect::from_center_size(c, rng.gen_range(0.2..0.9), rng.gen_range(0.2..0.9))
                        .unwrap(),
                ),
                _ => {
                    let n = rng.gen_range(8..13);
                    let pts: Vec<Vec2> = (0..n)
                        .map(|k| {
                            c + Vec2::from_angle(std::f64::consts::TAU * k as f64 / n as f64)
                                * rng.gen_range(0.2..0.5)
                        })
                        .collect();
                    Shape::Polygon(Polygon::new(pts).unwrap())
                }
            };
            out.push(Obstacle {
                id: format!("o{i}_{j}"),
                shape,
            });
        }
    }
    out
}

fn bench(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(1998);
    let known = scene(&mut rng);
    let arena = Arena {
        width: 20.0,
        height: 20.0,
        walls: true,
    };
    let settings = CSpaceSettings {
        robot_radius: 0.2,
        margin: 0.05,
        merge_gap: 0.1,
        adaptive: true,
        chord_error: 0.005,
        circle_growth: CircleGrowth::Round,
    };
    let cs = ConfigSpace::new(&known, &arena, &settings).unwrap();
    assert_eq!(cs.obstacles().len(), 100, "the bench scene must not merge");
    let f = cs.free_bounds();
    let point = |rng: &mut ChaCha8Rng| {
        Vec2::new(
            rng.gen_range(f.min.x..f.max.x),
            rng.gen_range(f.min.y..f.max.y),
        )
    };
    let random: Vec<(Vec2, Vec2)> = (0..QUERIES)
        .map(|_| (point(&mut rng), point(&mut rng)))
        .collect();
    let local: Vec<(Vec2, Vec2)> = (0..QUERIES)
        .map(|_| {
            let a = point(&mut rng);
            let b = a + Vec2::from_angle(rng.gen_range(0.0..std::f64::consts::TAU))
                * rng.gen_range(0.1..1.5);
            (
                a,
                Vec2::new(b.x.clamp(f.min.x, f.max.x), b.y.clamp(f.min.y, f.max.y)),
            )
        })
        .collect();
    // Free segments only: the worst case (no early exit), from free points.
    let mut free = Vec::new();
    while free.len() < QUERIES {
        let a = point(&mut rng);
        let b = a + Vec2::from_angle(rng.gen_range(0.0..std::f64::consts::TAU))
            * rng.gen_range(0.5..4.0);
        if cs.is_segment_free(a, b) {
            free.push((a, b));
        }
    }
    let mut g = c.benchmark_group("cspace/segment_free");
    g.throughput(Throughput::Elements(QUERIES as u64));
    for (name, set) in [("random", &random), ("local", &local), ("free_only", &free)] {
        let blocked = set
            .iter()
            .filter(|(a, b)| !cs.is_segment_free(*a, *b))
            .count();
        eprintln!("{name}: {blocked} of {QUERIES} blocked");
        g.bench_with_input(BenchmarkId::from_parameter(name), set, |bch, set| {
            bch.iter(|| {
                set.iter()
                    .filter(|(a, b)| cs.is_segment_free(black_box(*a), black_box(*b)))
                    .count()
            })
        });
    }
    g.finish();
    let pts: Vec<Vec2> = random.iter().map(|s| s.0).collect();
    let mut g = c.benchmark_group("cspace/point");
    g.throughput(Throughput::Elements(QUERIES as u64));
    g.bench_function("is_point_free", |bch| {
        bch.iter(|| {
            pts.iter()
                .filter(|p| cs.is_point_free(black_box(**p)))
                .count()
        })
    });
    g.bench_function("clearance", |bch| {
        bch.iter(|| pts.iter().map(|p| cs.clearance(black_box(*p))).sum::<f64>())
    });
    g.finish();
    c.bench_function("cspace/build_100", |bch| {
        bch.iter(|| ConfigSpace::new(black_box(&known), &arena, &settings).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
