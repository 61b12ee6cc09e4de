//! Issue #15, inputs and outputs, through the real binary: scenario files
//! that used to validate and then panic, vanish or run away are refused
//! with their place by `check`, `plan`, `draw` and `run`; figures are valid
//! XML whatever a name holds; converters rename what the target cannot
//! read; absurd resolutions are refused at once.

/// The binary under test.
const BIN: &str = env!("CARGO_BIN_EXE_fuzzynav");

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

const BASE: &str = "goal = [4.0, 3.0]
[arena]
width = 5.0
height = 4.0
[robot]
start = { x = 1.0, y = 1.0, heading = 0 }
";

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fuzzynav-hardening-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn fuzzynav(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("run fuzzynav")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Failed cleanly: exit status 1 (not a panic's 101), no panic message,
/// and the message names the file, line and column.
fn refused_with_place(o: &Output, file: &Path, line: usize) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        err.contains(&format!("{}:{line}:", file.display())),
        "expected {}:{line}: in {err}",
        file.display()
    );
}

#[test]
fn absurd_obstacles_are_refused_by_check_plan_draw_and_run() {
    let dir = temp_dir("absurd");
    let shapes = [
        // Item 9: panicked (ZeroArea; i_overlay CoordinatesOutOfRange).
        "rectangle = { center = [2.5, 2.0], size = [1.0, 1e308] }",
        "rectangle = { center = [2.5, 2.0], size = [1.0, 1e300] }",
        "rectangle = { center = [2.5, 2.0], size = [1e308, 0.5] }",
        // Item 10: vanished from the map ("1 known → 0 grown obstacles").
        "rectangle = { center = [2.5, 2.0], size = [1.0, 1e10] }",
        "rectangle = { center = [2.5, 2.0], size = [1e308, 1e308], angle = 45 }",
        "rectangle = { center = [2.5, 2.0], size = [1e-300, 1e-300] }",
        "rectangle = { center = [1e308, 1.0], size = [1.0, 1.0] }",
    ];
    let mut k = 0;
    for table in ["known", "unmapped", "moving"] {
        for shape in shapes {
            let motion = if table == "moving" {
                "velocity = [0.1, 0.0]\n"
            } else {
                ""
            };
            let text = format!("{BASE}[[{table}]]\nid = \"wall\"\n{shape}\n{motion}");
            let file = dir.join(format!("s{k}.toml"));
            k += 1;
            std::fs::write(&file, &text).unwrap();
            let f = file.to_str().unwrap();
            let svg = dir.join("x.svg");
            let out = dir.join("run");
            for args in [
                vec!["check", f],
                vec!["plan", f],
                vec!["draw", f, "--out", svg.to_str().unwrap()],
                vec!["run", f, "--quiet", "--out", out.to_str().unwrap()],
            ] {
                refused_with_place(&fuzzynav(&args), &file, 9);
            }
            assert!(
                !svg.exists() && !out.exists(),
                "nothing written for {shape}"
            );
        }
    }
}

#[test]
fn a_huge_arena_and_a_huge_polygon_are_refused_at_once() {
    // Item 11: a 1e9 m arena ran with a 1.27e9 m path's time limit, growing
    // 45 MB/s; a 10⁶-vertex polygon kept `check` busy past 60 s.
    let dir = temp_dir("huge");
    let arena = dir.join("arena.toml");
    std::fs::write(&arena, BASE.replace("width = 5.0", "width = 1e9")).unwrap();
    let pts: Vec<String> = (0..1_000_000)
        .map(|i| {
            let a = i as f64 * 1e-6 * std::f64::consts::TAU;
            format!("[{:.7}, {:.7}]", 2.5 + a.cos(), 2.0 + a.sin())
        })
        .collect();
    let polygon = dir.join("polygon.toml");
    std::fs::write(
        &polygon,
        format!(
            "{BASE}[[known]]\nid = \"p\"\npolygon = [{}]\n",
            pts.join(",")
        ),
    )
    .unwrap();
    for (file, line) in [(&arena, 3), (&polygon, 9)] {
        let t0 = Instant::now();
        let o = fuzzynav(&["check", file.to_str().unwrap()]);
        refused_with_place(&o, file, line);
        assert!(t0.elapsed() < Duration::from_secs(30), "{:?}", t0.elapsed());
    }
}

fn parse_svg(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap();
    if let Err(e) = roxmltree::Document::parse(&text) {
        panic!("{} is not valid XML: {e}", path.display());
    }
}

#[test]
fn figures_are_valid_xml_whatever_the_name_holds() {
    // Item 13: a control character in the name made `draw` and `plan --svg`
    // write invalid XML and `run` lose its results. Names in files are now
    // refused; a file's own name (the default title) may still hold one.
    let dir = temp_dir("xml");
    let file = dir.join("ctl\u{1}<&>'\"name.toml");
    std::fs::write(
        &file,
        format!(
            "{BASE}[[known]]\nid = \"a&b<c>\"\ncircle = {{ center = [2.5, 2.0], radius = 0.3 }}\n"
        ),
    )
    .unwrap();
    let f = file.to_str().unwrap();
    let draw = dir.join("draw.svg");
    let plan = dir.join("plan.svg");
    let out = dir.join("run");
    for args in [
        vec!["draw", f, "--out", draw.to_str().unwrap()],
        vec!["plan", f, "--svg", plan.to_str().unwrap()],
        vec!["run", f, "--quiet", "--out", out.to_str().unwrap()],
    ] {
        let o = fuzzynav(&args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    }
    for svg in [draw, plan, out.join("figure.svg")] {
        parse_svg(&svg);
    }
    // The same name inside the file is refused, with its place.
    let named = dir.join("named.toml");
    std::fs::write(&named, format!("name = \"ctl\\u0001name\"\n{BASE}")).unwrap();
    let o = fuzzynav(&["check", named.to_str().unwrap()]);
    refused_with_place(&o, &named, 1);
    assert!(
        stderr(&o).contains("control character U+0001"),
        "{}",
        stderr(&o)
    );
}

const FIS: &str = "[System]
Name='t'
Type='mamdani'
NumInputs=1
NumOutputs=1
NumRules=2
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='in0'
Range=[0 10]
NumMFs=2
MF1='in0.0mf1':'trimf',[-5 0 10]
MF2='in0.0mf2':'trimf',[0 10 15]

[Output1]
Name='out0'
Range=[0 30]
NumMFs=2
MF1='out0.0mf1':'trimf',[0 5 15]
MF2='out0.0mf2':'trimf',[10 25 30]

[Rules]
1, 1 (1) : 1
2, 2 (1) : 1
";

#[test]
fn converting_fis_names_to_fcl_renames_with_a_warning() {
    // Item 14: "internal error: … does not read back: 36:11".
    let dir = temp_dir("convert");
    let fis = dir.join("t.fis");
    std::fs::write(&fis, FIS).unwrap();
    for target in ["t.fcl", "t.fll", "back.fis"] {
        let out = dir.join(target);
        let o = fuzzynav(&[
            "fuzzy",
            "convert",
            fis.to_str().unwrap(),
            out.to_str().unwrap(),
        ]);
        let err = stderr(&o);
        assert!(o.status.success(), "{target}: {err}");
        assert!(!err.contains("internal error"), "{err}");
        if target.ends_with(".fcl") {
            assert!(
                err.contains("warning: term of input `in0` `in0.0mf1` written as `in0_0mf1`"),
                "{err}"
            );
        }
        let o = fuzzynav(&["fuzzy", "check", out.to_str().unwrap()]);
        assert!(o.status.code() != Some(101), "{}", stderr(&o));
    }
    // And back from FCL to FIS and FLL.
    let fcl = dir.join("t.fcl");
    for target in ["again.fis", "again.fll"] {
        let out = dir.join(target);
        let o = fuzzynav(&[
            "fuzzy",
            "convert",
            fcl.to_str().unwrap(),
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{target}: {}", stderr(&o));
    }
}

#[test]
fn a_huge_defuzzifier_resolution_is_refused_at_once() {
    // Item 11: `Centroid 10000000` in an FLL was accepted and `fuzzy plot
    // --surface` ran past 30 s.
    let dir = temp_dir("resolution");
    let fll = |res: &str| {
        format!(
            "Engine: e
InputVariable: a
  range: 0 1
  term: lo Triangle -1 0 1
  term: hi Triangle 0 1 2
InputVariable: b
  range: 0 1
  term: lo Triangle -1 0 1
  term: hi Triangle 0 1 2
OutputVariable: y
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid {res}
  default: nan
  term: small Triangle -1 0 1
  term: large Triangle 0 1 2
RuleBlock: r
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  rule: if a is lo and b is lo then y is small
  rule: if a is hi or b is hi then y is large
"
        )
    };
    let huge = dir.join("huge.fll");
    std::fs::write(&huge, fll("10000000")).unwrap();
    let t0 = Instant::now();
    let o = fuzzynav(&[
        "fuzzy",
        "plot",
        huge.to_str().unwrap(),
        "--surface",
        "a",
        "b",
        "y",
        "--out",
        dir.join("p.svg").to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("huge.fll:") && err.contains("from 1 to 100000"),
        "{err}"
    );
    assert!(t0.elapsed() < Duration::from_secs(10));

    // The largest accepted resolution with many surface samples: refused
    // by the surface's own bound, before any evaluation.
    let big = dir.join("big.fll");
    std::fs::write(&big, fll("100000")).unwrap();
    let t0 = Instant::now();
    let o = fuzzynav(&[
        "fuzzy",
        "plot",
        big.to_str().unwrap(),
        "--surface",
        "a",
        "b",
        "y",
        "--samples",
        "1000",
        "--out",
        dir.join("q.svg").to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("lower --samples"), "{err}");
    assert!(t0.elapsed() < Duration::from_secs(10));
}

#[test]
fn a_time_limit_of_more_than_a_day_is_refused() {
    let o = fuzzynav(&[
        "run",
        "--quiet",
        "--max-time",
        "1e9",
        "--out",
        "/nonexistent/never",
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("more than a day"), "{err}");
}
