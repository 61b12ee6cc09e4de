//! The scenario fuzz target's pipeline over a mutated corpus, where
//! cargo-fuzz is not installed (issue #15): every file in `scenarios/`,
//! mutated by a seeded generator — numbers replaced by extreme ones or
//! scaled by 1e300, lines dropped or repeated, control characters put into
//! strings, bytes changed — goes through validation → growth → planning →
//! a few simulated cycles, and nothing may panic. `FUZZYNAV_MUTANTS` sets
//! the number of mutants (default 2000); the count per stage is printed
//! (`--nocapture`) for docs/benchmarks/reliability.md.

use fuzzynav_mission::pipeline::{run_pipeline, Reached};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};

const EXTREMES: &[&str] = &[
    "1e308",
    "-1e308",
    "1e300",
    "1e-300",
    "5e-324",
    "1e10",
    "-1e10",
    "10000",
    "10000.001",
    "-10000",
    "1000.0001",
    "0.001",
    "0.0009999",
    "0",
    "-0.0",
    "1e9",
    "4294967297",
    "360.0001",
];

fn corpus() -> Vec<String> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect()
}

/// Byte ranges of the numbers in `text` (a digit run with sign, dot and
/// exponent).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() {
            let start = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            while i < b.len() && (b[i].is_ascii_digit() || b".eE+-".contains(&b[i])) {
                i += 1;
            }
            out.push((start, i));
        } else {
            i += 1;
        }
    }
    out
}

fn mutate(text: &str, rng: &mut ChaCha8Rng) -> String {
    let mut t = text.to_string();
    for _ in 0..rng.gen_range(1..=3) {
        match rng.gen_range(0..6) {
            0 | 1 => {
                let nums = numbers(&t);
                if let Some(&(a, b)) = nums.get(rng.gen_range(0..nums.len().max(1))) {
                    let with = EXTREMES[rng.gen_range(0..EXTREMES.len())];
                    t.replace_range(a..b, with);
                }
            }
            2 => {
                let nums = numbers(&t);
                if let Some(&(a, b)) = nums.get(rng.gen_range(0..nums.len().max(1))) {
                    let scaled = format!("{}e300", &t[a..b].trim_end_matches(['e', 'E', '.']));
                    t.replace_range(a..b, &scaled);
                }
            }
            3 => {
                let lines: Vec<&str> = t.lines().collect();
                let k = rng.gen_range(0..lines.len().max(1));
                let mut out: Vec<&str> = lines.clone();
                if rng.gen_bool(0.5) {
                    out.remove(k.min(out.len().saturating_sub(1)));
                } else if let Some(&l) = lines.get(k) {
                    out.insert(k, l);
                }
                t = out.join("\n");
            }
            4 => {
                if let Some(q) = t.find("id = \"").or_else(|| t.find("name = \"")) {
                    let at = t[q..].find('"').unwrap() + q + 1;
                    t.insert_str(
                        at,
                        ["\\u0001", "\\u001b", "\\u007f", "<&>"][rng.gen_range(0..4)],
                    );
                }
            }
            _ => {
                let mut bytes = t.into_bytes();
                if !bytes.is_empty() {
                    let k = rng.gen_range(0..bytes.len());
                    bytes[k] = b" [],.=-0123456789e\"#"[rng.gen_range(0..20)];
                }
                t = String::from_utf8_lossy(&bytes).into_owned();
            }
        }
    }
    t
}

#[test]
fn mutated_scenarios_never_panic_in_validate_grow_plan_simulate() {
    let n: usize = std::env::var("FUZZYNAV_MUTANTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2000);
    let corpus = corpus();
    assert!(corpus.len() >= 10);
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let mut counts: BTreeMap<Reached, usize> = BTreeMap::new();
    let started = std::time::Instant::now();
    for k in 0..n {
        let text = mutate(&corpus[k % corpus.len()], &mut rng);
        match catch_unwind(AssertUnwindSafe(|| run_pipeline(&text, 5))) {
            Ok(r) => *counts.entry(r).or_default() += 1,
            Err(_) => panic!("mutant {k} panicked:\n{text}"),
        }
    }
    eprintln!(
        "scenario mutants: {n} executions in {:.1} s, reached {counts:?}",
        started.elapsed().as_secs_f64()
    );
    assert!(counts.get(&Reached::Refused).copied().unwrap_or(0) > 0);
    assert!(counts.get(&Reached::Simulated).copied().unwrap_or(0) > 0);
}
