//! Relational identification learns a plant from data and predicts it
//! within stated error bounds; the forgetting factor tracks a changed plant.

use fuzzynav_fuzzy::relational::{Partition, RelationalModel};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn model(d: f64) -> RelationalModel {
    let p = || Partition::uniform(-1.0, 1.0, 13).unwrap();
    RelationalModel::new(vec![p(), p()], p(), d, 0.2).unwrap()
}

fn train(m: &mut RelationalModel, plant: impl Fn(f64, f64) -> f64, steps: usize, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut s = 0.0;
    for _ in 0..steps {
        let u: f64 = rng.gen_range(-1.0..1.0);
        let next = plant(s, u);
        m.learn(&[s, u], next).unwrap();
        s = next;
    }
}

fn errors(m: &RelationalModel, plant: impl Fn(f64, f64) -> f64) -> (f64, f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let (mut sum, mut worst) = (0.0f64, 0.0f64);
    for _ in 0..500 {
        let s: f64 = rng.gen_range(-0.9..0.9);
        let u: f64 = rng.gen_range(-0.9..0.9);
        let e = (m.predict(&[s, u]).unwrap() - plant(s, u)).abs();
        assert!(e.is_finite());
        sum += e;
        worst = worst.max(e);
    }
    (sum / 500.0, worst)
}

#[test]
fn learns_a_nonlinear_plant() {
    let plant = |s: f64, u: f64| 0.6 * s + 0.4 * (2.0 * u).sin();
    let mut m = model(0.995);
    train(&mut m, plant, 20_000, 7);
    let (mean, worst) = errors(&m, plant);
    assert!(mean < 0.05, "mean error {mean}");
    assert!(worst < 0.2, "worst error {worst}");
    // Far better than knowing nothing (predicting 0 has mean error ≈ 0.3).
    assert!(m.updates() > 10_000);
}

#[test]
fn forgetting_tracks_a_changed_plant() {
    let before = |s: f64, u: f64| 0.6 * s + 0.4 * (2.0 * u).sin();
    let after = |s: f64, u: f64| -(0.6 * s + 0.4 * (2.0 * u).sin());
    let mut forgetful = model(0.9);
    let mut stubborn = model(1.0);
    for m in [&mut forgetful, &mut stubborn] {
        train(m, before, 10_000, 1);
        train(m, after, 3_000, 2);
    }
    let (f, _) = errors(&forgetful, after);
    let (s, _) = errors(&stubborn, after);
    assert!(f < 0.1, "forgetful model error {f}");
    assert!(
        s > 2.0 * f,
        "without forgetting old rules linger: {s} vs {f}"
    );
}
