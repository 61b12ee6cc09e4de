//! Bad input to every subcommand: missing files, folders where files
//! belong, binary garbage, empty files, outputs under a file, absurd
//! numbers. Each must end in one clear line (`error: …` saying what and
//! where), exit code 1, no panic, and nothing written.

use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_fuzzynav");
const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn scenario() -> String {
    format!("{ROOT}/scenarios/fig24_unmapped_box.toml")
}

fn tracing() -> String {
    format!("{ROOT}/controllers/tracing.fcl")
}

/// A fresh folder holding `afile` (a plain file), `adir.toml` (a folder),
/// `garbage.*` (binary data) and `empty.*` (empty files).
fn workdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fuzzynav-bad-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("adir.toml")).unwrap();
    std::fs::create_dir_all(d.join("adir.fcl")).unwrap();
    std::fs::write(d.join("afile"), "hi\n").unwrap();
    let garbage: Vec<u8> = (0..2000u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    for ext in ["toml", "fcl", "fll", "fis", "fld"] {
        std::fs::write(d.join(format!("garbage.{ext}")), &garbage).unwrap();
        std::fs::write(d.join(format!("empty.{ext}")), "").unwrap();
    }
    d
}

/// Files under `dir`, recursively, relative to it.
fn listing(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let rel = p.strip_prefix(dir).unwrap().display().to_string();
        if p.is_dir() {
            out.extend(listing(&p).into_iter().map(|s| format!("{rel}/{s}")));
            out.push(rel + "/");
        } else {
            out.push(rel);
        }
    }
    out.sort();
    out
}

/// Run `fuzzynav ARGS` in `dir`; it must fail cleanly, writing nothing.
/// Returns the error line.
fn fails(dir: &Path, args: &[&str]) -> String {
    let before = listing(dir);
    let out = Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let what = format!("`fuzzynav {}`", args.join(" "));
    assert_eq!(out.status.code(), Some(1), "{what}: {stderr}");
    assert!(!stderr.contains("panicked"), "{what} panicked: {stderr}");
    assert!(stderr.starts_with("error: "), "{what}: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{what}: {stderr}");
    assert_eq!(listing(dir), before, "{what} wrote something");
    stderr.trim_end().to_string()
}

#[test]
fn binary_data_and_folders_as_scenarios_are_named_with_their_place() {
    let d = workdir("scenario");
    let s = scenario();
    for file in ["garbage.toml", "adir.toml"] {
        let runs: Vec<Vec<&str>> = vec![
            vec!["check", file],
            vec!["draw", file, "--out", "x.svg"],
            vec!["plan", file],
            vec!["run", file, "--quiet", "--out", "o"],
            vec!["pc", file, "--connect", "tcp://127.0.0.1:1", "--out", "o"],
            vec!["robot", "--scenario", file, "--listen", "tcp://127.0.0.1:0"],
            vec!["gui", file, "--bind", "127.0.0.1:0"],
        ];
        for args in runs {
            let e = fails(&d, &args);
            if file == "garbage.toml" {
                assert!(
                    e.contains("garbage.toml:1:") && e.contains("not a text file: byte 0x"),
                    "{e}"
                );
            } else {
                assert!(e.contains("adir.toml: it is a folder, not a file"), "{e}");
            }
        }
    }
    let e = fails(&d, &["draw", &s, "--out", "adir.toml"]);
    assert!(e.contains("figure format"), "{e}");
}

#[test]
fn an_output_under_a_file_is_refused_before_any_work() {
    let d = workdir("outputs");
    let s = scenario();
    let f = tracing();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["draw", &s, "--out", "afile/x.svg"],
            "--out afile/x.svg: afile is a file, not a folder",
        ),
        (
            vec!["plan", &s, "--out", "afile/x.png"],
            "--out afile/x.png: afile is a file, not a folder",
        ),
        (
            vec!["run", &s, "--quiet", "--out", "afile"],
            "--out afile: a file of that name exists",
        ),
        (
            vec!["run", &s, "--quiet", "--out", "afile/sub"],
            "--out afile/sub: afile is a file",
        ),
        (
            vec!["figures", "--out", "afile"],
            "--out afile: a file of that name exists",
        ),
        // Refused before connecting (nothing listens on port 1).
        (
            vec!["pc", &s, "--connect", "tcp://127.0.0.1:1", "--out", "afile"],
            "--out afile: a file of that name exists",
        ),
        (
            vec!["fuzzy", "convert", &f, "afile/x.fll"],
            "afile is a file, not a folder",
        ),
        (
            vec!["fuzzy", "plot", &f, "--out", "afile/p.svg"],
            "--out afile/p.svg: afile is a file",
        ),
        (
            vec!["run", &s, "--quiet", "--mcap", "afile/r.mcap"],
            "--mcap afile/r.mcap: afile is a file",
        ),
        (
            vec!["run", &s, "--quiet", "--mcap", "r.json"],
            "--mcap r.json: use a .mcap file name",
        ),
        (
            vec!["run", &s, "--quiet", "--gif", "afile/r.gif"],
            "--gif afile/r.gif: afile is a file",
        ),
        (
            vec!["bench", "planners", "--n", "1", "--plot", "afile/p.svg"],
            "--plot afile/p.svg: afile is a file",
        ),
    ];
    for (args, want) in cases {
        let e = fails(&d, &args);
        assert!(e.contains(want), "`{}`: {e}", args.join(" "));
    }
}

#[test]
fn engine_files_missing_binary_empty_or_folders_give_one_reason() {
    let d = workdir("engines");
    for sub in [&["eval"][..], &["plot"], &["convert"]] {
        let with = |file: &str| -> Vec<String> {
            let mut a: Vec<String> = ["fuzzy"].iter().chain(sub).map(|s| s.to_string()).collect();
            a.push(file.into());
            if sub[0] == "convert" {
                a.push("out.fll".into());
            }
            a
        };
        let run = |file: &str| {
            let a = with(file);
            fails(&d, &a.iter().map(String::as_str).collect::<Vec<_>>())
        };
        // The operating system's reason once (it was printed twice).
        let e = run("missing.fcl");
        assert_eq!(e.matches("No such file or directory").count(), 1, "{e}");
        assert!(e.contains("cannot read engine missing.fcl"), "{e}");
        assert!(run("adir.fcl").contains("adir.fcl: it is a folder, not a file"));
        for g in ["garbage.fcl", "garbage.fll", "garbage.fis"] {
            let e = run(g);
            assert!(
                e.contains(&format!("{g}:1:")) && e.contains("not a text file"),
                "{e}"
            );
        }
        // An empty .fll parses as an engine with nothing in it: refused,
        // not drawn or converted into an empty file.
        let e = run("empty.fll");
        assert!(
            e.contains("empty.fll: the engine defines no input variable"),
            "{e}"
        );
        assert!(run("empty.fcl").contains("empty.fcl:1:1:"));
    }
    let f = tracing();
    for bad in ["A=nan", "A=inf", "A=1e400"] {
        let e = fails(&d, &["fuzzy", "eval", &f, "--set", bad, "--set", "D=0"]);
        assert!(
            e.contains(&format!("--set {bad}: give a finite number")),
            "{e}"
        );
    }
    let e = fails(&d, &["fuzzy", "check", &f, "garbage.fld"]);
    assert!(
        e.contains("garbage.fld:1:") && e.contains("not a text file"),
        "{e}"
    );
    let e = fails(&d, &["fuzzy", "check", &f, "empty.fld"]);
    assert!(e.contains("empty.fld:1:1: expected a header line"), "{e}");
    std::fs::write(d.join("short.fld"), "A D St\n1 2\n").unwrap();
    let e = fails(&d, &["fuzzy", "check", &f, "short.fld"]);
    assert!(e.contains("short.fld:2:1: expected 3 values"), "{e}");
}

#[test]
fn absurd_numbers_are_refused_by_the_subcommand_not_a_panic() {
    let d = workdir("numbers");
    let s = scenario();
    // 1e300 s is no Duration: this panicked.
    let e = fails(&d, &["plan", &s, "--set", "time_limit=1e300"]);
    assert!(e.contains("`time_limit` = 1e300 is out of range"), "{e}");
    let e = fails(
        &d,
        &["bench", "planners", "--n", "1", "--time-limit", "1e300"],
    );
    assert!(e.contains("`time_limit` = 1e300"), "{e}");
    // Negative numbers reach the subcommand's own check (clap called them
    // unknown arguments and suggested `-- -5`, which does not work).
    let e = fails(&d, &["draw", &s, "--out", "x.svg", "--scale", "-5"]);
    assert!(e.contains("--scale must be a positive number"), "{e}");
    let e = fails(
        &d,
        &["fuzzy", "check", &tracing(), "x.fld", "--tolerance", "-1"],
    );
    assert!(e.contains("--tolerance must be a number ≥ 0"), "{e}");
    let e = fails(&d, &["bench", "planners", "--n", "1", "--growth", "-1"]);
    assert!(
        e.contains("--growth must be a length ≥ 0 in metres, got -1"),
        "{e}"
    );
    let e = fails(&d, &["robot", "--speed", "1e300"]);
    assert!(
        e.ends_with("--speed must be in (0, 1000], got 1e300"),
        "{e}"
    );
    let e = fails(&d, &["plan", &s, "--set", "=1"]);
    assert!(e.contains("the parameter name is missing"), "{e}");
    let e = fails(&d, &["plan", &s, "--planner", "astar"]);
    assert!(e.contains("unknown planner `astar`"), "{e}");
    // 100,000 threads never finished starting.
    let e = fails(&d, &["campaign", "--n", "1", "--jobs", "100000", "--quiet"]);
    assert!(
        e.contains("--jobs must be between 1 and 1024 (got 100000)"),
        "{e}"
    );
}

#[test]
fn huge_numbers_in_a_valid_scenario_are_written_compactly() {
    let d = workdir("huge");
    let base = std::fs::read_to_string(scenario()).unwrap();
    std::fs::write(
        d.join("huge.toml"),
        base.replace("width = 9.0", "width = 1e300"),
    )
    .unwrap();
    // A 1e300 m arena is beyond the limits (issue #15; docs/scenario.md,
    // "Limits"): refused, the number written as typed.
    for args in [
        &["check", "huge.toml"][..],
        &["draw", "huge.toml", "--out", "h.svg", "--scale", "1"],
    ] {
        let e = fails(&d, args);
        assert!(
            e.contains("arena.width: arena width 1e300 m is out of range"),
            "{e}"
        );
        assert!(e.len() < 250, "{e}");
    }
}

#[test]
fn check_refuses_planner_options_that_run_would_refuse() {
    let d = workdir("options");
    let base = std::fs::read_to_string(scenario()).unwrap();
    for (extra, want) in [
        ("bogus = 1", "`bogus`"),
        ("time_limit = 1e300", "`time_limit` = 1e300 is out of range"),
    ] {
        std::fs::write(
            d.join("s.toml"),
            format!("{base}\n[planner.options]\n{extra}\n"),
        )
        .unwrap();
        let e = fails(&d, &["check", "s.toml"]);
        assert!(e.contains("s.toml: [planner]:") && e.contains(want), "{e}");
        let e = fails(&d, &["run", "s.toml", "--quiet", "--out", "o"]);
        assert!(e.contains(want), "{e}");
    }
}

#[test]
fn a_closed_stdout_ends_a_printing_command_quietly() {
    // `fuzzynav … | head` once panicked with "failed printing to stdout".
    use std::process::Stdio;
    let mut child = Command::new(BIN)
        .args(["fuzzy", "eval", &tracing(), "--set", "A=10", "--set", "D=5"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away before anything is printed
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_ne!(out.status.code(), Some(101), "{err}");
}
