//! One evaluation of each fuzzylite conformance engine (loaded from
//! `$FUZZYNAV_CONFORMANCE/fuzzylite`, fuzzylite's own resolutions), cycling
//! through the rows of the engine's `.fld` grid so branches are realistic.
//! Also the same engines with exact integration instead of sampling.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use fuzzynav_fuzzy::{fld, fll, Defuzzifier, Engine, Resolution};
use std::path::{Path, PathBuf};

fn conformance_dir() -> PathBuf {
    let root = std::env::var_os("FUZZYNAV_CONFORMANCE")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../../shared/conformance"
            ))
        });
    let dir = root.join("fuzzylite");
    assert!(dir.is_dir(), "conformance data missing: {}", dir.display());
    dir
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            walk(&p, out);
        } else if p.extension().is_some_and(|e| e == "fll") {
            out.push(p);
        }
    }
}

fn exact(mut e: Engine) -> Option<Engine> {
    let mut changed = false;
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
    let dir = conformance_dir();
    let mut files = Vec::new();
    walk(&dir, &mut files);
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

criterion_group!(benches, bench);
criterion_main!(benches);
