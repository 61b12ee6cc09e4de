//! `fuzzynav check` and `fuzzynav draw` from the outside: good files give a
//! summary or a figure; bad files give one clear message with the place in
//! the file, a non-zero exit, and no output file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fuzzynav"))
}

fn example() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/example.toml")
}

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "fuzzynav-cli-scenario-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(cmd: &mut Command) -> (bool, String, String) {
    let Output {
        status,
        stdout,
        stderr,
    } = cmd.output().unwrap();
    (
        status.success(),
        String::from_utf8_lossy(&stdout).into_owned(),
        String::from_utf8_lossy(&stderr).into_owned(),
    )
}

#[test]
fn check_summarises_the_example() {
    let (ok, out, err) = run(bin().arg("check").arg(example()));
    assert!(ok, "{err}");
    assert!(out.contains("arena     8 × 6 m, walled"), "{out}");
    assert!(out.contains("3 known, 1 unmapped, 1 moving"), "{out}");
    assert!(
        out.contains("pods      3: left +30°, front +0°, right -30°"),
        "{out}"
    );
    // desk and cabinet are 0.55 m apart: grown by ~0.25 m each they merge.
    assert!(
        out.contains("3 known → 2 grown obstacles, merged: cabinet+desk"),
        "{out}"
    );
    assert!(out.contains("clearance start"), "{out}");
}

#[test]
fn draw_writes_svg_and_png() {
    let d = scratch("draw");
    for name in ["scene.svg", "scene.png"] {
        let out = d.join(name);
        let (ok, _, err) = run(bin().arg("draw").arg(example()).arg("--out").arg(&out));
        assert!(ok, "{err}");
        let bytes = std::fs::read(&out).unwrap();
        if name.ends_with(".svg") {
            let svg = String::from_utf8(bytes).unwrap();
            assert!(
                svg.contains("stroke-dasharray=\"6 4\""),
                "grown obstacles are dashed"
            );
            assert!(
                svg.contains("url(#hatch)"),
                "unmapped obstacles are hatched"
            );
            assert!(
                svg.contains(">mapped obstacle<") && svg.contains(">goal<"),
                "legend"
            );
        } else {
            assert_eq!(&bytes[1..4], b"PNG");
        }
    }
    let plain = d.join("plain.svg");
    let (ok, _, err) = run(bin()
        .args(["draw", "--no-grown", "--out"])
        .arg(&plain)
        .arg(example()));
    assert!(ok, "{err}");
    assert!(!std::fs::read_to_string(&plain).unwrap().contains("6 4"));
}

#[test]
fn a_bad_file_gives_one_located_message_and_no_output() {
    let d = scratch("bad");
    let text = std::fs::read_to_string(example()).unwrap();
    let bad = d.join("bad.toml");
    // A self-intersecting polygon (swap two vertices of the desk).
    let broken = text.replace(
        "polygon = [[2.5, 1.5], [4.0, 1.5], [4.0, 3.5]",
        "polygon = [[2.5, 1.5], [4.0, 3.5], [4.0, 1.5]",
    );
    assert_ne!(broken, text);
    std::fs::write(&bad, &broken).unwrap();
    let line = broken
        .lines()
        .position(|l| l.starts_with("polygon = [[2.5, 1.5], [4.0, 3.5]"))
        .unwrap()
        + 1;
    let out = d.join("bad.svg");
    for cmd in ["check", "draw"] {
        let mut c = bin();
        c.arg(cmd).arg(&bad);
        if cmd == "draw" {
            c.arg("--out").arg(&out);
        }
        let (ok, stdout, err) = run(&mut c);
        assert!(!ok, "{cmd} must fail");
        assert!(stdout.is_empty(), "{stdout}");
        assert_eq!(err.lines().count(), 1, "one message: {err}");
        assert!(
            err.contains(&format!("bad.toml:{line}:")),
            "location: {err}"
        );
        assert!(
            err.contains("known[0].polygon")
                && err.contains("crosses itself")
                && err.contains("hint:"),
            "{err}"
        );
    }
    assert!(!out.exists(), "nothing is drawn for an invalid file");
}

#[test]
fn unknown_key_and_goal_outside_are_located() {
    let d = scratch("keys");
    let text = std::fs::read_to_string(example()).unwrap();
    let f = d.join("typo.toml");
    std::fs::write(&f, text.replace("walls = true", "wals = true")).unwrap();
    let (ok, _, err) = run(bin().arg("check").arg(&f));
    assert!(!ok);
    assert!(
        err.contains("typo.toml:") && err.contains("unknown field `wals`"),
        "{err}"
    );
    std::fs::write(&f, text.replace("goal = [7.0, 5.0]", "goal = [9.0, 5.0]")).unwrap();
    let (ok, _, err) = run(bin().arg("check").arg(&f));
    assert!(!ok);
    assert!(
        err.contains("goal: goal (9, 5) is outside the 8 × 6 m arena"),
        "{err}"
    );
}

#[test]
fn a_bad_output_name_is_refused_before_anything() {
    let d = scratch("ext");
    let out = d.join("scene.jpg");
    let (ok, _, err) = run(bin().arg("draw").arg(example()).arg("--out").arg(&out));
    assert!(!ok);
    assert!(err.contains(".svg or .png"), "{err}");
    assert!(!out.exists());
    let (ok, _, err) = run(bin().arg("check").arg(d.join("missing.toml")));
    assert!(!ok);
    assert!(err.contains("cannot read scenario"), "{err}");
}

#[test]
fn an_unreadable_file_says_why_once() {
    let d = scratch("unreadable");
    for (path, why) in [
        (d.join("missing.toml"), "No such file or directory"),
        (d.clone(), "it is a folder, not a file"),
    ] {
        let (ok, _, err) = run(bin().arg("check").arg(&path));
        assert!(!ok);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains("cannot read scenario"), "{err}");
        assert_eq!(err.matches(why).count(), 1, "the reason once: {err}");
    }
}

#[test]
fn a_huge_arena_draws_a_bounded_figure_quickly() {
    let d = scratch("huge");
    let text = std::fs::read_to_string(example()).unwrap();
    // The largest arena that validates (docs/scenario.md, "Limits").
    let f = d.join("huge.toml");
    std::fs::write(&f, text.replace("width = 8.0", "width = 1000")).unwrap();
    let out = d.join("huge.svg");
    let (ok, _, err) = run(bin().arg("draw").arg(&f).arg("--out").arg(&out));
    assert!(ok, "{err}");
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.len() < 1_000_000, "{} bytes", svg.len());
    // Once these drew 10¹² grid lines (hours and gigabytes); now they are
    // beyond the arena limit and refused, with the place (issue #15).
    for width in ["1e12", "1e300"] {
        std::fs::write(&f, text.replace("width = 8.0", &format!("width = {width}"))).unwrap();
        let (ok, _, err) = run(bin().arg("draw").arg(&f).arg("--out").arg(&out));
        assert!(!ok);
        assert!(
            err.contains("arena.width: arena width") && err.contains("out of range"),
            "{err}"
        );
    }
    // An explicit scale that would make a gigapixel figure is refused first.
    let out = d.join("big.png");
    let (ok, _, err) = run(bin()
        .arg("draw")
        .arg(example())
        .arg("--out")
        .arg(&out)
        .arg("--scale")
        .arg("100000"));
    assert!(!ok);
    assert!(err.contains("--scale") && err.contains("px"), "{err}");
    assert!(!out.exists());
}

#[test]
fn run_json_prints_the_summary_and_the_files_written() {
    let d = scratch("run-json");
    let out = d.join("out");
    let (ok, so, se) = run(bin().arg("run").arg("--json").arg("--out").arg(&out));
    assert!(ok, "{se}");
    let v: serde_json::Value = serde_json::from_str(&so).expect("stdout is one JSON document");
    assert_eq!(v["reached"], true, "{so}");
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(v["time_s"], file["time_s"]);
    let written: Vec<&str> = v["written"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert!(
        written.iter().any(|w| w.ends_with("trajectory.csv")),
        "{written:?}"
    );
}
