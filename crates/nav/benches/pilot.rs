//! One whole pilot control cycle: the weight, tracing and avoidance rule
//! bases evaluated and blended (thesis ch. 5 §4), as the navigator runs it
//! every 200 ms.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use fuzzynav_nav::input::SonarInputs;
use fuzzynav_nav::{Pilot, PilotInputs};

fn pilot_cycle(c: &mut Criterion) {
    let mut pilot = Pilot::thesis();
    // A sweep of situations, so no branch or cache is always warm on one
    // input: off the path, turned, obstacles at various ranges.
    let inputs: Vec<PilotInputs> = (0..64)
        .map(|i| {
            let f = f64::from(i);
            PilotInputs {
                a_deg: (f * 37.0) % 360.0 - 180.0,
                d_cm: (f * 7.0) % 80.0 - 40.0,
                sonar: SonarInputs {
                    df: (f * 41.0) % 256.0,
                    dl: (f * 23.0) % 256.0,
                    dr: (f * 59.0) % 256.0,
                    df2: (f * 41.0) % 256.0,
                },
            }
        })
        .collect();
    let mut i = 0;
    c.bench_function("pilot cycle (weight + tracing + avoidance, blend)", |b| {
        b.iter(|| {
            i = (i + 1) % inputs.len();
            black_box(pilot.evaluate(black_box(&inputs[i])))
        })
    });
    let on_path = PilotInputs {
        a_deg: 0.0,
        d_cm: 0.0,
        sonar: SonarInputs {
            df: 6.0,
            dl: 6.0,
            dr: 6.0,
            df2: 6.0,
        },
    };
    c.bench_function("pilot cycle, on the path with nothing near", |b| {
        b.iter(|| black_box(pilot.evaluate(black_box(&on_path))))
    });
}

criterion_group!(benches, pilot_cycle);
criterion_main!(benches);
