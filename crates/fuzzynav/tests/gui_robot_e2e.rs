//! The GUI driving the real robot daemon: `fuzzynav robot` (TCP) and
//! `fuzzynav gui --robot tcp://…` as two processes, and a page played by
//! this test over the server's HTTP and websocket API (no browser): the
//! page asks for a run, the GUI plans, downloads map and path over the
//! link, polls the daemon, and every page sees the trail until the robot
//! reaches the goal of the thesis's fig. 24 scenario (an unmapped box on
//! the planned path).

use futures_util::{SinkExt, StreamExt};
use std::io::{BufRead, BufReader, Read, Write};
use std::process::{ChildStdout, Command, Stdio};
use std::time::Duration;
use tokio_tungstenite::tungstenite::Message;

mod common;
use common::{Proc, BIN, SCENARIO};

/// Start `fuzzynav ARGS` and read its stdout up to a line containing
/// `marker`; return the process, that line and the rest of stdout.
fn start(args: &[&str], marker: &str) -> (Proc, String, BufReader<ChildStdout>) {
    let mut child = Command::new(BIN)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .unwrap();
    let mut out = BufReader::new(child.stdout.take().unwrap());
    let proc = Proc(child);
    let mut seen = String::new();
    loop {
        let mut line = String::new();
        let n = out.read_line(&mut line).unwrap();
        assert!(
            n > 0,
            "`fuzzynav {}` ended before `{marker}`: {seen}",
            args.join(" ")
        );
        if line.contains(marker) {
            return (proc, line, out);
        }
        seen.push_str(&line);
    }
}

/// The first `scheme://…` address in `line`.
fn address(line: &str, scheme: &str) -> String {
    let i = line
        .find(scheme)
        .unwrap_or_else(|| panic!("no {scheme} address in {line:?}"));
    line[i..].split_whitespace().next().unwrap().to_string()
}

/// One plain HTTP GET; the whole response.
fn http_get(host: &str, path: &str) -> String {
    let mut s = std::net::TcpStream::connect(host).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut out = Vec::new();
    s.read_to_end(&mut out).unwrap();
    String::from_utf8_lossy(&out).into_owned()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_gui_drives_the_robot_daemon_to_the_goal() {
    // The daemon at 10× real time: the GUI polls it every 200 ms of real
    // time, so a 36 s run gives some 18 trail points.
    let (_robot, banner, _) = start(
        &[
            "robot",
            "--listen",
            "tcp://127.0.0.1:0",
            "--speed",
            "10",
            "--scenario",
            SCENARIO,
        ],
        "listening on",
    );
    let robot_url = address(&banner, "tcp://");
    let (_gui, open, _gui_out) = start(
        &[
            "gui",
            SCENARIO,
            "--bind",
            "127.0.0.1:0",
            "--robot",
            &robot_url,
        ],
        "open http://",
    );
    let page = address(&open, "http://");
    let host = page
        .trim_start_matches("http://")
        .trim_end_matches('/')
        .to_string();

    // The page itself is served.
    let index = http_get(&host, "/");
    assert!(index.starts_with("HTTP/1.1 200"), "{index}");
    assert!(index.contains("<html") || index.contains("<!doctype") || index.contains("<!DOCTYPE"));

    let (mut ws, _) = tokio_tungstenite::connect_async(format!("ws://{host}/ws"))
        .await
        .unwrap();
    let next = |v: Option<Result<Message, _>>| -> serde_json::Value {
        match v {
            Some(Ok(Message::Text(t))) => serde_json::from_str(t.as_str()).unwrap(),
            other => panic!("expected a text message, got {other:?}"),
        }
    };
    let snapshot = next(ws.next().await);
    assert_eq!(snapshot["type"], "snapshot");
    assert_eq!(snapshot["robot"], robot_url.as_str(), "{snapshot}");
    assert_eq!(snapshot["scene"]["name"], "fig24_unmapped_box");
    let scene = snapshot["scene"].clone();

    let run = serde_json::json!({"type": "run", "scene": scene, "speed": 1.0});
    ws.send(Message::Text(run.to_string().into()))
        .await
        .unwrap();

    let mut types = Vec::new();
    let mut trail: Vec<(f64, f64)> = Vec::new();
    let summary = tokio::time::timeout(Duration::from_secs(60), async {
        loop {
            let v = next(ws.next().await);
            let ty = v["type"].as_str().unwrap().to_owned();
            match ty.as_str() {
                "telemetry" => {
                    let pose = &v["frame"]["pose"];
                    trail.push((pose["x"].as_f64().unwrap(), pose["y"].as_f64().unwrap()));
                    // Over the link there is no ground truth.
                    assert!(v["frame"]["true_pose"].is_null(), "{v}");
                }
                "run_finished" => return v["summary"].clone(),
                "error" => panic!("the GUI reported an error: {v}"),
                _ => {}
            }
            types.push(ty);
        }
    })
    .await
    .expect("the run finished within 60 s");

    assert!(types.contains(&"plan".to_string()), "{types:?}");
    assert!(types.contains(&"run_started".to_string()), "{types:?}");
    assert_eq!(summary["outcome"], "reached", "{summary}");
    let goal_error = summary["goal_error"].as_f64().unwrap();
    assert!(goal_error < 0.3, "{goal_error} m from the goal");

    // The trail: reported poses, from the start (1, 3) to the goal (8, 3),
    // moving east, and round the unmapped box at (4.5, 3) rather than
    // through it.
    assert!(trail.len() >= 8, "only {} trail points", trail.len());
    let (x0, y0) = trail[0];
    assert!(
        (x0 - 1.0).abs() < 0.5 && (y0 - 3.0).abs() < 0.3,
        "{trail:?}"
    );
    let (xn, _) = *trail.last().unwrap();
    assert!(xn > 7.5, "{trail:?}");
    for (x, y) in &trail {
        let inside_box = (x - 4.5).abs() < 0.2 && (y - 3.0).abs() < 0.3;
        assert!(
            !inside_box,
            "trail point ({x}, {y}) inside the box: {trail:?}"
        );
    }
    let widest = trail
        .iter()
        .map(|(_, y)| (y - 3.0).abs())
        .fold(0.0, f64::max);
    assert!(
        widest > 0.3,
        "the robot never went round the box: {trail:?}"
    );
}
