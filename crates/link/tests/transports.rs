//! The same client and server over TCP, over a real serial port (a
//! pseudo-terminal pair made by socat), and over the simulated radio with
//! burst errors; and the stop signal preempting a download.

use fuzzynav_link::transport::sim::Burst;
use fuzzynav_link::transport::{RadioConfig, SerialTransport, SimRadio, TcpTransport};
use fuzzynav_link::{
    ArqConfig, Client, MapObject, Message, Mode, Sensors, Server, Telemetry, Transport, Version,
    WirePoint,
};
use std::io::{BufRead, BufReader};
use std::net::TcpListener;
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread;
use std::time::Duration;

fn telemetry(cycle: u32) -> Telemetry {
    Telemetry {
        cycle,
        x_mm: 1500,
        y_mm: -250,
        heading_mrad: 1571,
        k_milli: 100,
        s_centi: 0,
        v_centi: 2500,
        mode: Mode::Tracing,
        segment: 0,
        sensors: Sensors::default(),
    }
}

/// A robot that ACKs everything, answers polls, and stops serving after
/// it has seen a stop (or when the PC goes away).
fn robot<T: Transport>(t: T, version: Version) -> Vec<Message> {
    robot_with(t, version, true)
}

fn robot_with<T: Transport>(t: T, version: Version, stop_ends: bool) -> Vec<Message> {
    let mut server = Server::new(t, version, 8192);
    let mut seen = Vec::new();
    let mut stopped = false;
    let mut cycle = 0;
    while !stopped {
        let r = server.serve_for(Duration::from_millis(50), &mut |m| {
            seen.push(m.clone());
            match m {
                Message::RequestSensors => {
                    cycle += 1;
                    Message::Telemetry(telemetry(cycle))
                }
                Message::DownloadMotors(v) if v.is_stop() => {
                    stopped = stop_ends;
                    Message::Ack
                }
                _ => Message::Ack,
            }
        });
        if r.is_err() {
            break;
        }
    }
    // Linger so a retransmitted stop still gets its (cached) ACK.
    let _ = server.serve_for(Duration::from_millis(300), &mut |m| {
        seen.push(m);
        Message::Ack
    });
    seen
}

fn session<T: Transport>(client: &mut Client<T>) {
    let path = [
        WirePoint::new(5, 5),
        WirePoint::new(40, 5),
        WirePoint::new(40, 30),
    ];
    client.download_path(&path).unwrap();
    client
        .download_map(&[MapObject::circle(WirePoint::new(20, 20), 4)])
        .unwrap();
    for _ in 0..3 {
        match client.sensors().unwrap() {
            Message::Telemetry(t) => assert_eq!(t.x_mm, 1500),
            Message::SensorReply(r) => assert_eq!(r.position, WirePoint::new(15, -3)),
            other => panic!("{other:?}"),
        }
    }
    client.stop().unwrap();
}

#[test]
fn tcp_loopback_both_versions() {
    for version in [Version::V2, Version::V1] {
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        let addr = listener.local_addr().unwrap();
        let h = thread::spawn(move || {
            let (s, _) = listener.accept().unwrap();
            robot(TcpTransport::new(s).unwrap(), version)
        });
        let mut c = Client::new(
            TcpTransport::connect(&addr.to_string()).unwrap(),
            ArqConfig::tcp(version),
        );
        session(&mut c);
        drop(c);
        let seen = h.join().unwrap();
        assert_eq!(seen.len(), 6, "{version:?}: {seen:?}");
    }
}

struct Socat(Child);

impl Drop for Socat {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Start `socat -d -d pty,raw,echo=0 pty,raw,echo=0` and read the two
/// pty names it reports.
fn pty_pair() -> (Socat, String, String) {
    let mut child = Command::new("socat")
        .args(["-d", "-d", "pty,raw,echo=0", "pty,raw,echo=0"])
        .stderr(Stdio::piped())
        .spawn()
        .expect("socat is needed for the serial-port test: run scripts/install-test-deps");
    let stderr = child.stderr.take().unwrap();
    let mut names = Vec::new();
    for line in BufReader::new(stderr).lines() {
        let line = line.unwrap();
        if let Some(i) = line.find("PTY is ") {
            names.push(line[i + 7..].trim().to_owned());
            if names.len() == 2 {
                break;
            }
        }
    }
    assert_eq!(names.len(), 2, "socat did not report two ptys");
    (Socat(child), names[0].clone(), names[1].clone())
}

#[test]
fn serial_port_over_a_pty_pair() {
    let (_socat, a, b) = pty_pair();
    let robot_port = SerialTransport::open(&b, 1200).unwrap();
    let h = thread::spawn(move || robot(robot_port, Version::V2));
    let mut c = Client::new(
        SerialTransport::open(&a, 1200).unwrap(),
        ArqConfig::radio(Version::V2, 1200),
    );
    session(&mut c);
    drop(c);
    let seen = h.join().unwrap();
    assert_eq!(seen.len(), 6, "{seen:?}");
}

#[test]
fn sim_radio_with_burst_errors() {
    let cfg = RadioConfig {
        bit_error_rate: 1e-4,
        burst: Some(Burst {
            enter: 1e-3,
            leave: 0.05,
            bit_error_rate: 0.2,
        }),
        frame_loss: 0.05,
        ..RadioConfig::default()
    };
    let (pc, rb) = SimRadio::pair(cfg, 3);
    let h = thread::spawn(move || robot(rb, Version::V2));
    let mut c = Client::new(pc, ArqConfig::default());
    for _ in 0..20 {
        let path: Vec<WirePoint> = (0..30).map(|i| WirePoint::new(i, 2 * i)).collect();
        c.download_path(&path).unwrap();
    }
    c.stop().unwrap();
    let radio = c.transport().stats();
    drop(c);
    let seen = h.join().unwrap();
    assert_eq!(seen.len(), 21);
    assert!(radio[0].corrupted > 0, "bursts happened: {radio:?}");
}

#[test]
fn stop_signal_preempts_a_long_download() {
    let (pc, rb) = SimRadio::pair(RadioConfig::default(), 1);
    let h = thread::spawn(move || robot_with(rb, Version::V2, false));
    let mut c = Client::new(pc, ArqConfig::default());
    let flag = Arc::new(AtomicBool::new(false));
    c.set_stop_signal(flag.clone());
    // Raise the flag before a 4 kB map starts: the stop goes out during
    // the first fragment's wait, not after the 40 s download.
    flag.store(true, Ordering::SeqCst);
    let big: Vec<MapObject> = (0..100)
        .map(|i| MapObject::circle(WirePoint::new(i * 3, 7), 2))
        .collect();
    c.download_map(&big).unwrap();
    assert!(!flag.load(Ordering::SeqCst));
    assert_eq!(c.stats().preempted, 1);
    drop(c);
    let seen = h.join().unwrap();
    assert_eq!(seen.first(), Some(&Message::stop()), "{:?}", &seen[..1]);
}
