//! Once built, evaluating an engine performs no heap allocation: checked
//! with a counting global allocator over every conformance engine, with
//! fuzzylite sampling and with exact integration, and over an engine using
//! the activation methods that rank rules.

use fuzzynav_fuzzy::{fld, fll, Activation, Defuzzifier, Engine, Resolution};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Count this thread's allocations only: the test harness's own
    /// thread allocates now and then while a test runs, which made the
    /// test fail at random.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if COUNTING.try_with(Cell::get).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(engine: &mut Engine, rows: &[Vec<f64>]) -> usize {
    let n_in = engine.inputs().len();
    let mut out = vec![0.0; engine.outputs().len()];
    engine.build().unwrap();
    engine.evaluate(&rows[0][..n_in], &mut out).unwrap();
    COUNTING.set(true);
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for row in rows {
        engine.evaluate(&row[..n_in], &mut out).unwrap();
    }
    let n = ALLOCATIONS.load(Ordering::SeqCst) - before;
    COUNTING.set(false);
    n
}

#[test]
fn evaluation_does_not_allocate() {
    let Some(root) = fuzzynav_fuzzy::conformance::for_test("fuzzylite") else {
        return;
    };
    let files = fuzzynav_fuzzy::conformance::files(&root, "fll").unwrap();
    assert!(files.len() >= 20);
    for path in files {
        let engine = fll::read_file(&path).unwrap();
        let data = fld::read_file(path.with_extension("fld")).unwrap();
        let rows: Vec<Vec<f64>> = data.rows.iter().step_by(7).cloned().collect();
        let mut variants = vec![engine.clone()];
        let mut exact = engine.clone();
        for o in exact.outputs_mut() {
            if let Some(d) = o.defuzzifier {
                if d.resolution().is_some() {
                    o.defuzzifier = Defuzzifier::integral(d.kind(), Resolution::Exact);
                }
            }
        }
        variants.push(exact);
        for activation in [
            Activation::Highest { rules: 2 },
            Activation::Proportional,
            Activation::Last {
                rules: 1,
                threshold: 0.0,
            },
        ] {
            let mut e = engine.clone();
            for b in e.rule_blocks_mut() {
                b.activation = activation;
            }
            variants.push(e);
        }
        for mut e in variants {
            let n = allocations_during(&mut e, &rows);
            assert_eq!(
                n,
                0,
                "{}: {n} allocations in {} evaluations",
                path.display(),
                rows.len()
            );
        }
    }
    // The counter works: building does allocate.
    COUNTING.set(true);
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let _v: Vec<u8> = std::hint::black_box(Vec::with_capacity(10));
    assert!(ALLOCATIONS.load(Ordering::SeqCst) > before);
    COUNTING.set(false);
}
