//! Fuzzy relational identification (thesis ch. 2 §4) of a nonlinear plant.
//!
//! The plant `s(t+T) = 0.6·s + 0.4·sin(2u)` is driven by random inputs
//! (seeded, reproducible); every sample updates the relation R; then the
//! model predicts one-step-ahead outputs on fresh data and reports the
//! error. Run: `cargo run -p fuzzynav-fuzzy --example relational_plant`.

use fuzzynav_fuzzy::relational::{Partition, RelationalModel};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn plant(s: f64, u: f64) -> f64 {
    0.6 * s + 0.4 * (2.0 * u).sin()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = || Partition::uniform(-1.0, 1.0, 13);
    // D = 0.995 forgets slowly; θ = 0.2 updates only confidently matching cells.
    let mut model = RelationalModel::new(vec![p()?, p()?], p()?, 0.995, 0.2)?;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut s = 0.0;
    for _ in 0..20_000 {
        let u: f64 = rng.gen_range(-1.0..1.0);
        let next = plant(s, u);
        model.learn(&[s, u], next)?;
        s = next;
    }
    let (mut sum, mut worst, n) = (0.0f64, 0.0f64, 1000);
    for _ in 0..n {
        let s: f64 = rng.gen_range(-0.9..0.9);
        let u: f64 = rng.gen_range(-0.9..0.9);
        let e = (model.predict(&[s, u])? - plant(s, u)).abs();
        sum += e;
        worst = worst.max(e);
    }
    println!(
        "one-step prediction on {n} fresh points: mean |error| {:.4}, worst {:.4} (output range [-1, 1])",
        sum / n as f64,
        worst
    );
    Ok(())
}
