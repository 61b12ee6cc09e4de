//! One evaluation of each fuzzylite conformance engine (loaded from
//! `$FUZZYNAV_CONFORMANCE/fuzzylite`, fuzzylite's own resolutions), cycling
//! through the rows of the engine's `.fld` grid so branches are realistic.
//! Also the same engines with exact integration instead of sampling.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use fuzzynav_fuzzy::{fld, fll, Defuzzifier, Engine, Resolution};
use std::path::PathBuf;

/// The engines' folder; `None` (nothing to measure, with a note) when the
/// data is absent and not required.
fn conformance_dir() -> Option<PathBuf> {
    fuzzynav_fuzzy::conformance::for_test("fuzzylite")
}

/// The engine with exact integration, if all its integral outputs are
/// piecewise linear (where exact integration is exact).
fn exact(mut e: Engine) -> Option<Engine> {
    let mut changed = false;
    let all_pl = e.outputs().iter().all(|o| {
        o.defuzzifier.is_none_or(|d| d.resolution().is_none())
            || o.terms.iter().all(|t| t.term.is_piecewise_linear())
    });
    if !all_pl {
        return None;
    }
    for o in e.outputs_mut() {
        if let Some(d) = o.defuzzifier {
            if d.resolution().is_some() {
                o.defuzzifier = Defuzzifier::integral(d.kind(), Resolution::Exact);
                changed = true;
            }
        }
    }
    changed.then_some(e)
}

fn bench(c: &mut Criterion) {
    let Some(dir) = conformance_dir() else {
        return;
    };
    let files = fuzzynav_fuzzy::conformance::files(&dir, "fll").unwrap();
    let filter = std::env::var("FUZZY_BENCH_FILTER").ok();
    for path in files {
        let name = path
            .strip_prefix(&dir)
            .unwrap()
            .with_extension("")
            .display()
            .to_string();
        if filter.as_ref().is_some_and(|f| !name.contains(f.as_str())) {
            continue;
        }
        let engine = fll::read_file(&path).unwrap();
        let data = fld::read_file(path.with_extension("fld")).unwrap();
        let n_in = engine.inputs().len();
        let rows: Vec<Vec<f64>> = data.rows.iter().map(|r| r[..n_in].to_vec()).collect();
        let mut variants = vec![("sampled", engine.clone())];
        if let Some(e) = exact(engine) {
            variants.push(("exact", e));
        }
        for (label, mut e) in variants {
            e.build().unwrap();
            let mut out = vec![0.0; e.outputs().len()];
            let mut i = 0usize;
            c.bench_function(&format!("{label}/{name}"), |b| {
                b.iter(|| {
                    i += 1;
                    if i == rows.len() {
                        i = 0;
                    }
                    e.evaluate(black_box(&rows[i]), &mut out).unwrap();
                    black_box(out[0])
                })
            });
        }
    }
}

/// A thesis-sized Mamdani controller: A (7 triangles) × D (5 triangles)
/// → 35 rules onto 7 output triangles, like the pilot's tracing rule base.
fn pilot_like(resolution: Resolution) -> Engine {
    let names7 = ["NB", "NM", "NS", "ZZ", "PS", "PM", "PB"];
    let names5 = ["NB", "NS", "ZZ", "PS", "PB"];
    let mut text = String::from("Engine: pilot_like\nInputVariable: A\n  range: -180 180\n");
    for (i, n) in names7.iter().enumerate() {
        let c = -180.0 + 60.0 * i as f64;
        text += &format!("  term: {n} Triangle {} {c} {}\n", c - 60.0, c + 60.0);
    }
    text += "InputVariable: D\n  range: -40 40\n";
    for (i, n) in names5.iter().enumerate() {
        let c = -40.0 + 20.0 * i as f64;
        text += &format!("  term: {n} Triangle {} {c} {}\n", c - 20.0, c + 20.0);
    }
    text += "OutputVariable: St\n  range: -85 85\n  aggregation: Maximum\n";
    text += &match resolution {
        Resolution::Exact => "  defuzzifier: Centroid exact\n".to_string(),
        Resolution::Samples(n) => format!("  defuzzifier: Centroid {n}\n"),
    };
    text += "  default: 0\n";
    for (i, n) in names7.iter().enumerate() {
        let c = -85.0 + 85.0 / 3.0 * i as f64;
        text += &format!(
            "  term: {n} Triangle {} {c} {}\n",
            c - 85.0 / 3.0,
            c + 85.0 / 3.0
        );
    }
    text += "RuleBlock: tracing\n  conjunction: Minimum\n  implication: Minimum\n";
    for (i, a) in names7.iter().enumerate() {
        for (j, d) in names5.iter().enumerate() {
            let k = (6 - i as i32 - j as i32 + 2).clamp(0, 6) as usize;
            text += &format!(
                "  rule: if A is {a} and D is {d} then St is {}\n",
                names7[k]
            );
        }
    }
    fll::parse(&text).unwrap()
}

fn bench_pilot_like(c: &mut Criterion) {
    for (label, r) in [
        ("exact", Resolution::Exact),
        ("sampled100", Resolution::Samples(100)),
    ] {
        let mut e = pilot_like(r);
        e.build().unwrap();
        let inputs: Vec<[f64; 2]> = (0..64)
            .map(|i| [-170.0 + 5.3 * i as f64, -38.0 + 1.2 * i as f64])
            .collect();
        let mut out = [0.0];
        let mut i = 0usize;
        c.bench_function(&format!("pilot_like_35_rules/{label}"), |b| {
            b.iter(|| {
                i = (i + 1) % inputs.len();
                e.evaluate(black_box(&inputs[i]), &mut out).unwrap();
                black_box(out[0])
            })
        });
    }
}

criterion_group!(benches, bench_pilot_like, bench);
criterion_main!(benches);
