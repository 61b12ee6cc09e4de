//! End to end over the link: the robot daemon and the PC client as two
//! processes, on TCP loopback and on a pseudo-terminal pair (socat); the
//! robot reaches the goal of the thesis's fig. 24 scenario (an unmapped box
//! on the planned path), the one `fuzzynav run` drives by default. Plus the
//! daemon's refusals: a path that does not start at the robot, a
//! non-loopback address without --allow-remote.

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{Proc, BIN, SCENARIO};

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fuzzynav-link-e2e-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Start `fuzzynav robot` with `args` and return it with its first stdout line.
fn robot(args: &[&str]) -> (Proc, String) {
    let mut child = Command::new(BIN)
        .arg("robot")
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .unwrap();
    let stdout = child.stdout.take().unwrap();
    let mut line = String::new();
    BufReader::new(stdout).read_line(&mut line).unwrap();
    (Proc(child), line)
}

fn pc(args: &[&str]) -> Output {
    Command::new(BIN).arg("pc").args(args).output().unwrap()
}

fn port_of(banner: &str) -> String {
    let i = banner
        .find("tcp://")
        .unwrap_or_else(|| panic!("no address in {banner:?}"));
    banner[i..].split_whitespace().next().unwrap().to_string()
}

fn assert_arrived(out: &Output, dir: &std::path::Path) {
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "pc failed:\n{stdout}\n{stderr}");
    assert!(stdout.contains("arrived"), "{stdout}");
    // The run figure's look (`fuzzynav run`): grid, legend, the robot
    // drawn as lines of its width from the reported poses.
    let svg = std::fs::read_to_string(dir.join("pc_fig24_unmapped_box.svg")).unwrap();
    for label in [
        "1 m grid",
        "planned path",
        "reported position",
        "robot (tracing)",
    ] {
        assert!(
            svg.contains(&format!(">{label}<")),
            "no `{label}` in the PC figure"
        );
    }
    assert!(dir.join("pc_fig24_unmapped_box.png").is_file());
}

#[test]
fn robot_and_pc_over_tcp_loopback() {
    let (mut robot, banner) = robot(&[
        "--listen",
        "tcp://127.0.0.1:0",
        "--speed",
        "50",
        "--once",
        "--scenario",
        SCENARIO,
    ]);
    let url = port_of(&banner);
    let dir = temp_dir("tcp");
    let out = pc(&[
        "--connect",
        &url,
        "--poll-ms",
        "50",
        "--json",
        "--out",
        dir.to_str().unwrap(),
        SCENARIO,
    ]);
    assert_arrived(&out, &dir);
    // --json: stdout is one JSON object, the result and the trail.
    let v: serde_json::Value =
        serde_json::from_slice(&out.stdout).expect("pc --json prints one JSON object");
    assert_eq!(v["arrived"], true, "{v}");
    assert_eq!(v["outcome"], "arrived");
    assert!(v["goal_error_m"].as_f64().unwrap() < 0.5, "{v}");
    let trail = v["trail"].as_array().unwrap();
    assert!(trail.len() > 10, "{} fixes", trail.len());
    assert!(trail
        .iter()
        .all(|f| f["k"].is_number() && f["mode"].is_string()));
    assert!(v["link"]["requests"].as_u64().unwrap() >= trail.len() as u64);
    assert!(v["written"]
        .as_array()
        .unwrap()
        .iter()
        .any(|w| w.as_str().unwrap().ends_with("pc_fig24_unmapped_box.svg")));
    // --once: the daemon exits cleanly once the PC has gone.
    let t0 = Instant::now();
    loop {
        if let Some(status) = robot.0.try_wait().unwrap() {
            assert!(status.success());
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(10), "robot did not exit");
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn robot_and_pc_over_a_serial_pty_pair() {
    let mut socat = Command::new("socat")
        .args(["-d", "-d", "pty,raw,echo=0", "pty,raw,echo=0"])
        .stderr(Stdio::piped())
        .spawn()
        .expect("socat is needed for the serial-port test: run scripts/install-test-deps");
    let stderr = socat.stderr.take().unwrap();
    let _socat = Proc(socat);
    let mut ptys = Vec::new();
    for line in BufReader::new(stderr).lines() {
        let line = line.unwrap();
        if let Some(i) = line.find("PTY is ") {
            ptys.push(line[i + 7..].trim().to_string());
            if ptys.len() == 2 {
                break;
            }
        }
    }
    assert_eq!(ptys.len(), 2, "socat did not report two ptys");
    let (_robot, banner) = robot(&[
        "--serial",
        &ptys[0],
        "--speed",
        "50",
        "--scenario",
        SCENARIO,
    ]);
    assert!(banner.contains("serial port"), "{banner}");
    let dir = temp_dir("pty");
    let out = pc(&[
        "--serial",
        &ptys[1],
        "--poll-ms",
        "50",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
        SCENARIO,
    ]);
    assert_arrived(&out, &dir);
}

#[test]
fn a_path_that_does_not_start_at_the_robot_is_refused() {
    // The PC's scenario puts the robot elsewhere than the daemon's robot
    // stands: the daemon refuses the path, the PC reports it and fails.
    let (_robot, banner) = robot(&[
        "--listen",
        "tcp://127.0.0.1:0",
        "--speed",
        "50",
        "--scenario",
        SCENARIO,
    ]);
    let url = port_of(&banner);
    let dir = temp_dir("refuse");
    let original = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/fig24_unmapped_box.toml"
    ))
    .unwrap();
    let moved = original.replace("start = { x = 1.0, y = 3.0", "start = { x = 1.0, y = 1.0");
    assert_ne!(moved, original, "the scenario's start line changed");
    let file = dir.join("moved.toml");
    std::fs::write(&file, moved).unwrap();
    let out = pc(&[
        "--connect",
        &url,
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
        file.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("refused") && stderr.contains("from the robot"),
        "{stderr}"
    );
    // Nothing was written for a mission that never ran.
    assert!(!dir.join("pc_fig24_unmapped_box.svg").exists());
}

#[test]
fn the_daemon_will_not_listen_beyond_loopback_unless_told() {
    let out = Command::new(BIN)
        .args(["robot", "--listen", "tcp://0.0.0.0:0"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--allow-remote"));
}

#[test]
fn ctrl_c_on_the_pc_stops_the_robot() {
    let mut child = Command::new(BIN)
        .args([
            "robot",
            "--listen",
            "tcp://127.0.0.1:0",
            "--speed",
            "1",
            "--scenario",
            SCENARIO,
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut banner = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut banner)
        .unwrap();
    let robot_err = child.stderr.take().unwrap();
    let robot = Proc(child);
    let url = port_of(&banner);
    let dir = temp_dir("ctrlc");
    let pc = Command::new(BIN)
        .args([
            "pc",
            "--connect",
            &url,
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
            SCENARIO,
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pid = pc.id().to_string();
    std::thread::sleep(Duration::from_millis(1500));
    let killed = Command::new("kill").args(["-INT", &pid]).status().unwrap();
    assert!(killed.success());
    let out = pc.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(stderr.contains("stopped by Ctrl-C"), "{stderr}");
    drop(robot); // kill the daemon, then read what it said
    let mut said = String::new();
    std::io::Read::read_to_string(&mut BufReader::new(robot_err), &mut said).unwrap();
    assert!(said.contains("stopped by the PC"), "{said}");
    assert!(!said.contains("arrived"), "{said}");
}
