//! One map-matching cycle (predict + weigh + resample when due) of the
//! default matcher (200 particles) on a walled 12 × 8 m arena with a known
//! block — the blocked-corridor scenario's map — as the navigator runs it
//! every 200 ms; and building the map's distance field (once per mission).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use fuzzynav_geom::{Pose, Rect, Shape, Vec2};
use fuzzynav_hal::{PodMount, PodReading};
use fuzzynav_nav::guard::KnownMap;
use fuzzynav_nav::localise::{LocaliseConfig, Localiser};

fn map() -> KnownMap {
    let walls = Rect::new(Vec2::new(0.0, 0.0), Vec2::new(12.0, 8.0)).unwrap();
    let block = Shape::Rect(Rect::from_center_size(Vec2::new(6.0, 4.0), 7.0, 3.6).unwrap());
    KnownMap::new([&block], Some(walls))
}

fn pods() -> Vec<PodMount> {
    let m = |y: f64, d: f64| PodMount {
        x: 0.15,
        y,
        direction: d.to_radians(),
        beam_width: 30f64.to_radians(),
        max_range: 2.0,
    };
    vec![m(0.13, 30.0), m(0.0, 0.0), m(-0.13, -30.0)]
}

fn cycle(c: &mut Criterion) {
    let map = map();
    let mounts = pods();
    // Readings that vary cycle to cycle: the block's face heard at
    // various ranges, silence, a saturated front pod.
    let readings: Vec<Vec<PodReading>> = (0..32u8)
        .map(|i| {
            let r = |s: u8| PodReading {
                sonar: s,
                infrared: false,
                tactile: false,
            };
            vec![
                r(6u8.wrapping_add(i.wrapping_mul(37))),
                r(if i % 5 == 0 { 255 } else { 6 }),
                r(6u8.wrapping_add(i.wrapping_mul(11))),
            ]
        })
        .collect();
    let start = Pose::new(1.0, 1.1, 0.0);
    let mut loc = Localiser::new(&map, start, LocaliseConfig::default()).unwrap();
    let mut i = 0;
    c.bench_function("map matching cycle (200 particles, 3 pods)", |b| {
        b.iter(|| {
            i = (i + 1) % readings.len();
            // Back and forth along the corridor, turning a little.
            let dt = if i % 2 == 0 { 0.02 } else { -0.02 };
            loc.predict(black_box(0.05), black_box(dt));
            black_box(loc.correct(&mounts, &readings[i], true))
        })
    });
    c.bench_function("distance field of the map (12 x 8 m, 3 cm cells)", |b| {
        b.iter(|| {
            black_box(Localiser::new(&map, start, LocaliseConfig::default()).unwrap());
        })
    });
}

criterion_group!(benches, cycle);
criterion_main!(benches);
