//! `fuzzynav fuzzy ...` end to end: the binary run as a user runs it, on
//! engines this project wrote (`tests/fixtures/`); the two tests that need
//! fuzzylite's own engines and dataset read the conformance data
//! (`$FUZZYNAV_CONFORMANCE`, default `<workspace>/../shared/conformance`;
//! missing → they skip, or fail when `FUZZYNAV_CONFORMANCE` is set).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The conformance folder (`$FUZZYNAV_CONFORMANCE`, else `shared/` beside
/// the workspace); tests that need it call [`no_data`] first.
fn conformance() -> PathBuf {
    fuzzynav_fuzzy::conformance::root()
}

/// True (after a note) when the fuzzylite engines are absent and not
/// required: the test then skips. Required (`FUZZYNAV_CONFORMANCE` set, as
/// in CI) and absent: the test fails naming the folder.
fn no_data() -> bool {
    fuzzynav_fuzzy::conformance::for_test("fuzzylite").is_none()
}

/// The tipping problem, written by this project for these tests
/// (`tests/fixtures/tipper.{fll,fis,fcl}`; the .fis and .fcl converted from
/// the .fll with `fuzzy convert --extensions`).
fn tipper(ext: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/fixtures/tipper.{ext}"))
}

/// fuzzylite's own tipper, with its reference dataset (conformance data).
fn conformance_tipper(ext: &str) -> PathBuf {
    conformance().join(format!("fuzzylite/mamdani/matlab/tipper.{ext}"))
}

/// A fresh scratch folder for one test.
fn scratch(test: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("fuzzynav-cli-fuzzy-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn fuzzynav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fuzzynav"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `tip = 18.0...` → 18.0...
fn printed(stdout: &str, name: &str) -> f64 {
    let line = stdout
        .lines()
        .find(|l| l.starts_with(&format!("{name} = ")))
        .unwrap_or_else(|| panic!("no `{name} = ` in {stdout}"));
    line[name.len() + 3..].trim().parse().unwrap()
}

fn library_tip(file: &Path, service: f64, food: f64) -> f64 {
    let mut engine = fuzzynav_fuzzy::load_file(file).unwrap();
    let mut out = [0.0];
    engine.evaluate(&[service, food], &mut out).unwrap();
    out[0]
}

#[test]
fn eval_prints_the_outputs_in_every_format() {
    for ext in ["fll", "fis", "fcl"] {
        let file = tipper(ext);
        let out = fuzzynav(&[
            "fuzzy",
            "eval",
            path(&file),
            "--set",
            "service=3",
            "--set",
            "food=8",
        ]);
        assert!(out.status.success(), "{ext}: {}", text(&out.stderr));
        let tip = printed(&text(&out.stdout), "tip");
        assert!(
            (tip - library_tip(&file, 3.0, 8.0)).abs() < 1e-8,
            "{ext}: {tip}"
        );
        assert!(
            tip > 10.0 && tip < 25.0,
            "{ext}: good food, fair service: {tip}"
        );
    }
}

#[test]
fn eval_names_a_missing_or_unknown_input() {
    let file = tipper("fll");
    let out = fuzzynav(&["fuzzy", "eval", path(&file), "--set", "service=3"]);
    assert!(!out.status.success());
    assert!(text(&out.stderr).contains("food"), "{}", text(&out.stderr));

    let out = fuzzynav(&[
        "fuzzy",
        "eval",
        path(&file),
        "--set",
        "service=3",
        "--set",
        "fod=1",
    ]);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("fod") && err.contains("service, food"),
        "{err}"
    );
}

#[test]
fn check_passes_and_fails_by_tolerance() {
    if no_data() {
        return;
    }
    let fld = conformance_tipper("fld");
    let out = fuzzynav(&[
        "fuzzy",
        "check",
        path(&conformance_tipper("fll")),
        path(&fld),
    ]);
    assert!(
        out.status.success(),
        "{}{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("1024 rows") && stdout.contains("tip") && stdout.contains("worst row"),
        "{stdout}"
    );

    // The .fcl fuzzylite exported has no resolution, so it integrates
    // exactly and differs from the sampled dataset by ~2e-4.
    let out = fuzzynav(&[
        "fuzzy",
        "check",
        path(&conformance_tipper("fcl")),
        path(&fld),
        "--tolerance",
        "1e-9",
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stdout));
    assert!(
        text(&out.stderr).contains("above the tolerance"),
        "{}",
        text(&out.stderr)
    );
    let out = fuzzynav(&[
        "fuzzy",
        "check",
        path(&conformance_tipper("fcl")),
        path(&fld),
        "--tolerance",
        "1e-3",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
}

#[test]
fn check_works_on_an_engine_outside_the_conformance_folder() {
    let dir = scratch("check");
    // An engine of our own, with a dataset computed elsewhere (by hand:
    // singletons give exact weighted averages).
    let engine = dir.join("dimmer.fcl");
    std::fs::write(
        &engine,
        "FUNCTION_BLOCK dimmer\nVAR_INPUT light : REAL; END_VAR\nVAR_OUTPUT power : REAL; END_VAR\n\
         FUZZIFY light\n RANGE := (0 .. 1);\n TERM dark := TRIAN 0 0 1;\n TERM bright := TRIAN 0 1 1;\nEND_FUZZIFY\n\
         DEFUZZIFY power\n RANGE := (0 .. 1);\n TERM low := 0.2;\n TERM high := 0.8;\n METHOD : COGS;\nEND_DEFUZZIFY\n\
         RULEBLOCK r\n RULE 1 : IF light IS dark THEN power IS high;\n RULE 2 : IF light IS bright THEN power IS low;\nEND_RULEBLOCK\nEND_FUNCTION_BLOCK\n",
    )
    .unwrap();
    let data = dir.join("dimmer.fld");
    // power = 0.8 (1 - x) + 0.2 x
    std::fs::write(&data, "light power\n0 0.8\n0.25 0.65\n0.5 0.5\n1 0.2\n").unwrap();
    let out = fuzzynav(&["fuzzy", "check", path(&engine), path(&data)]);
    assert!(
        out.status.success(),
        "{}{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    std::fs::write(&data, "light power\n0 0.8\n0.5 0.55\n").unwrap();
    let out = fuzzynav(&["fuzzy", "check", path(&engine), path(&data)]);
    assert!(!out.status.success());
    assert!(
        text(&out.stdout).contains("worst row 2"),
        "{}",
        text(&out.stdout)
    );
    // --json: the same result as one object, and the same exit status.
    let out = fuzzynav(&["fuzzy", "check", path(&engine), path(&data), "--json"]);
    assert!(!out.status.success());
    let v: serde_json::Value = serde_json::from_str(&text(&out.stdout)).unwrap();
    assert_eq!(v["rows"], 2);
    assert_eq!(v["within_tolerance"], false);
    assert_eq!(v["worst_row"]["row"], 2);
    assert_eq!(v["worst_row"]["values"]["light"], 0.5);
    let computed = v["worst_row"]["computed"]["power"].as_f64().unwrap();
    assert!((computed - 0.5).abs() < 1e-9, "{v}");
    let error = v["outputs"][0]["max_error"].as_f64().unwrap();
    assert!((error - 0.05).abs() < 1e-9, "{v}");
    assert!(text(&out.stderr).contains("above the tolerance"));
}

#[test]
fn convert_round_trip_keeps_the_outputs() {
    let dir = scratch("convert");
    let fcl = dir.join("tipper.fcl");
    let fis = dir.join("tipper.fis");
    let fll = dir.join("tipper.fll");
    for (from, to) in [
        (tipper("fll"), &fcl),
        (fcl.clone(), &fis),
        (fis.clone(), &fll),
    ] {
        // Lossless through fuzzynav's own extensions (the FIS `Resolution`
        // key keeps the sampled centroid).
        let out = fuzzynav(&["fuzzy", "convert", "--extensions", path(&from), path(to)]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        assert!(to.is_file());
    }
    for (service, food) in [(0.0, 0.0), (3.0, 8.0), (7.5, 2.0), (10.0, 10.0)] {
        let expected = library_tip(&tipper("fll"), service, food);
        let got = library_tip(&fll, service, food);
        assert!(
            (expected - got).abs() < 1e-12,
            "({service}, {food}): {expected} vs {got}"
        );
    }
    // The jFuzzyLogic dialect reads back too.
    let jfl = dir.join("jfl.fcl");
    let out = fuzzynav(&[
        "fuzzy",
        "convert",
        path(&tipper("fll")),
        path(&jfl),
        "--dialect",
        "jfuzzylogic",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(std::fs::read_to_string(&jfl).unwrap().contains("TRAPE"));
}

#[test]
fn convert_refuses_what_the_format_cannot_hold_and_writes_nothing() {
    if no_data() {
        return;
    }
    let dir = scratch("refuse");
    let chained = conformance().join("fuzzylite/mamdani/SimpleDimmerChained.fll");
    let target = dir.join("chained.fis");
    let out = fuzzynav(&["fuzzy", "convert", path(&chained), path(&target)]);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("Power") && err.contains("not an input"),
        "{err}"
    );
    assert!(!target.exists(), "nothing may be written");

    let out = fuzzynav(&[
        "fuzzy",
        "convert",
        path(&tipper("fll")),
        path(&dir.join("x.txt")),
    ]);
    assert!(!out.status.success());
    assert!(text(&out.stderr).contains(".fcl, .fis or .fll"));
}

#[test]
fn plot_writes_valid_svg_and_png() {
    let dir = scratch("plot");
    // One figure per call, its format from --out's extension: the
    // membership functions, or with --surface the control surface.
    let engine = tipper("fis");
    let plot = |surface: bool, file: &str| {
        let out = dir.join(file);
        let mut args = vec!["fuzzy", "plot", path(&engine)];
        if surface {
            args.extend(["--surface", "service", "food", "tip", "--samples", "21"]);
        }
        args.extend(["--out", path(&out)]);
        let o = fuzzynav(&args);
        assert!(o.status.success(), "{}", text(&o.stderr));
        assert_eq!(text(&o.stdout).trim(), format!("wrote {}", out.display()));
    };
    plot(false, "tipper.svg");
    plot(false, "tipper.png");
    plot(true, "tipper-surface.svg");
    plot(true, "tipper-surface.png");
    for name in ["tipper", "tipper-surface"] {
        let svg = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
        resvg::usvg::Tree::from_str(&svg, &resvg::usvg::Options::default()).expect("valid SVG");
        let png = std::fs::read(dir.join(format!("{name}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}.png is a PNG");
        let width = u32::from_be_bytes(png[16..20].try_into().unwrap());
        assert!(width > 300, "{name}.png is {width} px wide");
    }
    let svg = std::fs::read_to_string(dir.join("tipper.svg")).unwrap();
    for label in ["service", "food", "tip", "poor", "rancid", "generous"] {
        assert!(
            svg.contains(&format!(">{label}")),
            "membership figure labels `{label}`"
        );
    }
    let surface = std::fs::read_to_string(dir.join("tipper-surface.svg")).unwrap();
    assert!(
        surface.matches("<rect").count() > 21 * 21,
        "one cell per sample"
    );
    // A name without a figure's extension is refused, nothing written.
    let o = fuzzynav(&[
        "fuzzy",
        "plot",
        path(&tipper("fis")),
        "--out",
        path(&dir.join("stem")),
    ]);
    assert!(!o.status.success());
    assert!(
        text(&o.stderr).contains("use a .svg or .png file name"),
        "{}",
        text(&o.stderr)
    );
    assert!(std::fs::read_dir(&dir).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .starts_with("stem")));

    let out = fuzzynav(&[
        "fuzzy",
        "plot",
        path(&tipper("fis")),
        "--surface",
        "service",
        "nope",
        "tip",
        "--out",
        path(&dir.join("bad.svg")),
    ]);
    assert!(!out.status.success());
    assert!(text(&out.stderr).contains("nope"));
    assert!(
        !dir.join("bad.svg").exists(),
        "nothing written on bad input"
    );
}

#[test]
fn a_bad_file_gives_one_error_with_line_and_column() {
    let dir = scratch("bad");
    let file = dir.join("bad.fcl");
    std::fs::write(
        &file,
        "FUNCTION_BLOCK b\nVAR_INPUT x : REAL; END_VAR\nFUZZIFY x\n  TERM low = TRIAN 0 1 2;\nEND_FUZZIFY\nEND_FUNCTION_BLOCK\n",
    )
    .unwrap();
    let out = fuzzynav(&["fuzzy", "eval", path(&file), "--set", "x=1"]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    assert!(err.contains("bad.fcl:4:12:"), "{err}");
    assert!(
        err.contains("expected `:=`") && err.contains("found `=`"),
        "{err}"
    );

    // An unknown term in a rule is named, where it is written.
    let fcl_file = dir.join("unknown.fcl");
    let fcl = std::fs::read_to_string(tipper("fcl"))
        .unwrap()
        .replace("service is excellent", "service is superb");
    std::fs::write(&fcl_file, &fcl).unwrap();
    let out = fuzzynav(&[
        "fuzzy",
        "eval",
        path(&fcl_file),
        "--set",
        "service=1",
        "--set",
        "food=1",
    ]);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("unknown term `superb` of `service`") && err.contains("unknown.fcl:"),
        "{err}"
    );
}

#[test]
fn convert_writes_files_peers_read_and_names_what_they_lose() {
    let dir = scratch("peers");
    let tracing = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../controllers/tracing.fcl");
    // FLL for fuzzylite: no `Centroid exact` (fuzzylite cannot read it), and
    // a warning that says what became of it.
    let fll = dir.join("tracing.fll");
    let out = fuzzynav(&["fuzzy", "convert", path(&tracing), path(&fll)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let written = std::fs::read_to_string(&fll).unwrap();
    assert!(!written.contains("exact"), "{written}");
    assert!(written.contains("defuzzifier: Centroid 1000"), "{written}");
    let warnings = text(&out.stderr);
    assert_eq!(warnings.matches("warning: ").count(), 2, "{warnings}");
    assert!(
        warnings.contains("output `St`: exact integration"),
        "{warnings}"
    );
    // `--extensions` keeps the exact centroid, silently.
    let out = fuzzynav(&[
        "fuzzy",
        "convert",
        "--extensions",
        path(&tracing),
        path(&fll),
    ]);
    assert!(out.status.success());
    assert!(text(&out.stderr).is_empty(), "{}", text(&out.stderr));
    assert!(std::fs::read_to_string(&fll)
        .unwrap()
        .contains("Centroid exact"));
    // FIS: `if A is NB or A is NM` cannot be one FIS line; it is split
    // (same outputs), and the terms MATLAB cannot read are named.
    let fis = dir.join("tracing.fis");
    let out = fuzzynav(&["fuzzy", "convert", path(&tracing), path(&fis)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let warnings = text(&out.stderr);
    assert!(warnings.contains("is written as 2 FIS rules"), "{warnings}");
    assert!(
        warnings.contains("`discretemf` is a fuzzylite extension that MATLAB cannot read"),
        "{warnings}"
    );
    // The split engine computes what the original does.
    let mut original = fuzzynav_fuzzy::load_file(&tracing).unwrap();
    let mut split = fuzzynav_fuzzy::load_file(&fis).unwrap();
    for a in [-170.0, -60.0, -10.0, 0.0, 25.0, 100.0] {
        for d in [-40.0, -5.0, 0.0, 12.0, 40.0] {
            let x = [("A", a), ("D", d)];
            let o = original.evaluate_named(&x).unwrap();
            let s = split.evaluate_named(&x).unwrap();
            for (p, q) in o.iter().zip(&s) {
                assert!((p - q).abs() < 1e-9, "A={a} D={d}: {o:?} vs {s:?}");
            }
        }
    }
}

#[test]
fn rules_eval_json_and_tables() {
    let dir = scratch("rules");
    let tracing = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../controllers/tracing.fcl");
    let t = path(&tracing);
    // The rule viewer: every rule's strength, and a figure that parses.
    let svg = dir.join("rules.svg");
    let out = fuzzynav(&[
        "fuzzy",
        "rules",
        t,
        "--set",
        "A=20",
        "--set",
        "D=-8",
        "--json",
        "--out",
        path(&svg),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rules = v["rules"].as_array().unwrap();
    assert!(rules.len() > 40);
    let fired: Vec<&serde_json::Value> = rules
        .iter()
        .filter(|r| r["strength"].as_f64().unwrap() > 0.0)
        .collect();
    assert!(!fired.is_empty() && fired.len() < rules.len());
    assert!(rules
        .iter()
        .all(|r| (0.0..=1.0).contains(&r["strength"].as_f64().unwrap())));
    let drawn = std::fs::read_to_string(&svg).unwrap();
    assert!(
        drawn.starts_with("<svg") && drawn.contains("A = 20.000"),
        "{drawn}"
    );
    // eval --json gives what the text form prints.
    let out = fuzzynav(&[
        "fuzzy", "eval", t, "--set", "A=20", "--set", "D=-8", "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let st = v["outputs"]["St"].as_f64().unwrap();
    let out = fuzzynav(&["fuzzy", "eval", t, "--set", "A=20", "--set", "D=-8"]);
    assert!((printed(&text(&out.stdout), "St") - st).abs() < 1e-8);
    // A table in, a table out: one row per row, the outputs appended.
    let csv = dir.join("grid.csv");
    std::fs::write(&csv, "# a grid\nA,D\n0,0\n20,-8\n-90,30\n").unwrap();
    let fld = dir.join("out.fld");
    let out = fuzzynav(&[
        "fuzzy",
        "eval",
        t,
        "--input",
        path(&csv),
        "--out",
        path(&fld),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let table = std::fs::read_to_string(&fld).unwrap();
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines[0], "A D Vt St");
    assert_eq!(lines.len(), 4);
    let row: Vec<f64> = lines[2].split(' ').map(|c| c.parse().unwrap()).collect();
    assert!((row[3] - st).abs() < 1e-12);
    // A bad cell is named by line and column, and nothing is written.
    std::fs::write(&csv, "A,D\n0, x\n").unwrap();
    let never = dir.join("never.csv");
    let out = fuzzynav(&[
        "fuzzy",
        "eval",
        t,
        "--input",
        path(&csv),
        "--out",
        path(&never),
    ]);
    assert!(!out.status.success());
    assert!(
        text(&out.stderr).contains("grid.csv:2:4: `x` is not a number"),
        "{}",
        text(&out.stderr)
    );
    assert!(!never.exists());
}

#[test]
fn plot_draws_a_curve_for_a_one_input_engine() {
    let dir = scratch("curve");
    let fll = dir.join("dimmer.fll");
    std::fs::write(
        &fll,
        "Engine: dimmer\nInputVariable: ambient\n  range: 0 1\n  term: dark Ramp 0.5 0\n  term: bright Ramp 0.5 1\n\
         OutputVariable: power\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 200\n\
         term: low Triangle 0 0.25 0.5\n  term: high Triangle 0.5 0.75 1\n\
         RuleBlock: b\n  conjunction: Minimum\n  implication: Minimum\n\
         rule: if ambient is dark then power is high\n  rule: if ambient is bright then power is low\n",
    )
    .unwrap();
    let stem = dir.join("dimmer-surface.svg");
    let out = fuzzynav(&[
        "fuzzy",
        "plot",
        path(&fll),
        "--surface",
        "ambient",
        "power",
        "--out",
        path(&stem),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let svg = std::fs::read_to_string(dir.join("dimmer-surface.svg")).unwrap();
    assert!(svg.contains("power over ambient"), "{svg}");
    assert!(svg.contains("<polyline"));
    // A name that is not there is one clear error.
    let out = fuzzynav(&[
        "fuzzy",
        "plot",
        path(&fll),
        "--surface",
        "light",
        "power",
        "--out",
        path(&stem),
    ]);
    assert!(!out.status.success());
    assert!(
        text(&out.stderr).contains("no input `light`"),
        "{}",
        text(&out.stderr)
    );
}
