//! The FCL, FIS and FLL readers never panic: on arbitrary text, and on real
//! engine files (from `$FUZZYNAV_CONFORMANCE`) mutated at random. Whatever
//! a reader accepts must also evaluate and be written without panicking.
//!
//! Cases per property: 256, or `FUZZYNAV_FUZZ_CASES` (for long runs; see
//! docs/benchmarks/fuzzy-io.md). `FUZZYNAV_FUZZ_SLOW=1` prints any case
//! that takes over 0.2 s (inputs that are valid but costly to evaluate).

use fuzzynav_fuzzy::{load_str, save_str, Engine, Format};
use proptest::prelude::*;
use std::sync::OnceLock;

fn cases() -> u32 {
    std::env::var("FUZZYNAV_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

/// Every real engine file, with its format.
fn corpus() -> &'static [(Format, String)] {
    static CORPUS: OnceLock<Vec<(Format, String)>> = OnceLock::new();
    CORPUS.get_or_init(|| {
        // No data and not required: an empty corpus, the test skips.
        if fuzzynav_fuzzy::conformance::for_test("fuzzylite").is_none() {
            return Vec::new();
        }
        let root = fuzzynav_fuzzy::conformance::root();
        let mut out = Vec::new();
        let mut stack = vec![root];
        while let Some(dir) = stack.pop() {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    stack.push(path);
                } else if let Some(format) = Format::from_path(&path) {
                    out.push((format, std::fs::read_to_string(&path).unwrap()));
                }
            }
        }
        out.sort_by(|a, b| a.1.cmp(&b.1));
        assert!(
            out.len() > 80,
            "expected the fuzzylite and jFuzzyLogic files, found {}",
            out.len()
        );
        out
    })
}

/// An accepted engine must evaluate and write without panicking.
fn exercise(mut engine: Engine) {
    let n_in = engine.inputs().len();
    let mut outputs = vec![0.0; engine.outputs().len()];
    for probe in [0.0, 0.5, 1.0, f64::NAN, -1e300] {
        let inputs: Vec<f64> = engine
            .inputs()
            .iter()
            .map(|v| v.minimum + (v.maximum - v.minimum) * probe)
            .collect();
        assert_eq!(inputs.len(), n_in);
        let _ = engine.evaluate(&inputs, &mut outputs);
    }
    for format in Format::ALL {
        let _ = save_str(&engine, format);
    }
}

fn read_all(text: &str) {
    for format in Format::ALL {
        if let Ok(engine) = load_str(text, format) {
            exercise(engine);
        }
    }
}

/// A random edit of a text: delete, insert, duplicate or replace a piece.
#[derive(Debug, Clone)]
enum Edit {
    Delete { at: usize, len: usize },
    Insert { at: usize, text: String },
    DuplicateLine { line: usize },
    SwapLines { a: usize, b: usize },
    ReplaceNumber { nth: usize, with: String },
    Truncate { at: usize },
}

fn edit() -> impl Strategy<Value = Edit> {
    let snippet = prop_oneof![
        Just(";".to_string()),
        Just(":=".to_string()),
        Just("(".to_string()),
        Just(")".to_string()),
        Just("..".to_string()),
        Just("\n".to_string()),
        Just(" and ".to_string()),
        Just(" NOT ".to_string()),
        Just("(*".to_string()),
        Just("'".to_string()),
        Just("[".to_string()),
        Just(",".to_string()),
        Just("TERM".to_string()),
        Just("RULE 9 : IF".to_string()),
        Just("END_FUZZIFY".to_string()),
        Just("[Rules]".to_string()),
        "[ -~]{0,12}",
        "\\PC{0,4}",
    ];
    let number = prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("1e308".to_string()),
        Just("-0".to_string()),
        Just("0".to_string()),
        Just("99999999999999999999".to_string()),
        Just("1.5.5".to_string()),
        (-1e6f64..1e6).prop_map(|v| v.to_string()),
    ];
    prop_oneof![
        (any::<usize>(), 1usize..40).prop_map(|(at, len)| Edit::Delete { at, len }),
        (any::<usize>(), snippet).prop_map(|(at, text)| Edit::Insert { at, text }),
        any::<usize>().prop_map(|line| Edit::DuplicateLine { line }),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapLines { a, b }),
        (any::<usize>(), number).prop_map(|(nth, with)| Edit::ReplaceNumber { nth, with }),
        any::<usize>().prop_map(|at| Edit::Truncate { at }),
    ]
}

fn boundary(text: &str, at: usize) -> usize {
    let mut at = at % (text.len() + 1);
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn apply(text: &str, edit: &Edit) -> String {
    match edit {
        Edit::Delete { at, len } => {
            let a = boundary(text, *at);
            let b = boundary(text, (a + len).min(text.len()));
            let b = b.max(a);
            format!("{}{}", &text[..a], &text[b..])
        }
        Edit::Insert { at, text: piece } => {
            let a = boundary(text, *at);
            format!("{}{piece}{}", &text[..a], &text[a..])
        }
        Edit::DuplicateLine { line } => {
            let mut lines: Vec<&str> = text.lines().collect();
            if !lines.is_empty() {
                let i = line % lines.len();
                lines.insert(i, lines[i]);
            }
            lines.join("\n")
        }
        Edit::SwapLines { a, b } => {
            let mut lines: Vec<&str> = text.lines().collect();
            if !lines.is_empty() {
                let n = lines.len();
                lines.swap(a % n, b % n);
            }
            lines.join("\n")
        }
        Edit::ReplaceNumber { nth, with } => {
            let starts: Vec<usize> = text
                .char_indices()
                .filter(|(i, c)| {
                    c.is_ascii_digit() && (*i == 0 || !text.as_bytes()[i - 1].is_ascii_digit())
                })
                .map(|(i, _)| i)
                .collect();
            if starts.is_empty() {
                return text.to_string();
            }
            let a = starts[nth % starts.len()];
            let b = a + text[a..]
                .find(|c: char| !(c.is_ascii_digit() || c == '.'))
                .unwrap_or(text.len() - a);
            format!("{}{with}{}", &text[..a], &text[b..])
        }
        Edit::Truncate { at } => text[..boundary(text, *at)].to_string(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_text_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        read_all(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn mutated_real_files_never_panic(file in any::<prop::sample::Index>(), edits in proptest::collection::vec(edit(), 1..6)) {
        let corpus = corpus();
        if corpus.is_empty() {
            return Ok(());
        }
        let (format, original) = &corpus[file.index(corpus.len())];
        let mut text = original.clone();
        for e in &edits {
            text = apply(&text, e);
        }
        // Its own format first (the interesting case), then the others.
        let started = std::time::Instant::now();
        if let Ok(engine) = load_str(&text, *format) {
            exercise(engine);
        }
        read_all(&text);
        if std::env::var_os("FUZZYNAV_FUZZ_SLOW").is_some() && started.elapsed().as_secs_f64() > 0.2 {
            eprintln!("slow case ({:.2} s, {format}): {edits:?}", started.elapsed().as_secs_f64());
        }
    }
}
