//! The robot daemon at the socket level, against the failures of issue 15
//! ("The robot daemon", items 1–5): each test starts a daemon on a free
//! loopback port, drives it with real TCP connections, and checks what the
//! robot does through its telemetry.

use fuzzynav_link::message::kind;
use fuzzynav_link::transport::TcpTransport;
use fuzzynav_link::{
    v2, ArqConfig, Client, Decoder, Event, LinkError, Message, Mode, RefusalCode, Telemetry,
    Version, WirePoint,
};
use fuzzynav_station::robot::{serve_listener, DaemonConfig, Robot};
use fuzzynav_station::wire::Endpoint;
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// A daemon on a free port, stopped when dropped.
struct Daemon {
    addr: SocketAddr,
    stop: Arc<AtomicBool>,
    start: WirePoint,
    goal: WirePoint,
}

impl Drop for Daemon {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
    }
}

fn daemon(tune: impl FnOnce(&mut DaemonConfig)) -> Daemon {
    let (scenario, _) = fuzzynav_mission::load_scenario(None, None).unwrap();
    let dm = |v: f64| (v * 10.0).round() as i16;
    let (s, g) = (scenario.start().position(), scenario.goal());
    let start = WirePoint::new(dm(s.x), dm(s.y));
    let goal = WirePoint::new(dm(g.x), dm(g.y));
    let robot = Robot::new(scenario, None, None, false).unwrap();
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap();
    let mut cfg = DaemonConfig::new(Endpoint::Tcp(addr.to_string()));
    tune(&mut cfg);
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    std::thread::spawn(move || {
        serve_listener(robot, "test", &cfg, listener, flag, &mut |_| {}).unwrap();
    });
    Daemon {
        addr,
        stop,
        start,
        goal,
    }
}

/// A PC: the library's client, with a session open.
fn pc(addr: SocketAddr) -> Client<TcpTransport> {
    let mut c = Client::new(
        TcpTransport::connect(&addr.to_string()).unwrap(),
        ArqConfig::tcp(Version::V2),
    );
    c.open_session().unwrap();
    c
}

fn telemetry(c: &mut Client<TcpTransport>) -> Telemetry {
    match c.sensors().unwrap() {
        Message::Telemetry(t) => t,
        other => panic!("{other:?}"),
    }
}

/// Download a straight path from where the robot stands to the goal, and
/// an empty map: the robot drives.
fn start_mission(c: &mut Client<TcpTransport>, d: &Daemon) {
    c.download_path(&[d.start, d.goal]).unwrap();
    c.download_map(&[]).unwrap();
    let t = telemetry(c);
    assert!(matches!(t.mode, Mode::Tracing | Mode::Avoiding), "{t:?}");
}

/// A hand-driven v2 connection, for frames the client would never send.
struct Raw {
    stream: TcpStream,
    decoder: Decoder,
    seq: u8,
    session: Option<u32>,
}

impl Raw {
    fn connect(addr: SocketAddr) -> Raw {
        let stream = TcpStream::connect(addr).unwrap();
        stream
            .set_read_timeout(Some(Duration::from_secs(5)))
            .unwrap();
        Raw {
            stream,
            decoder: Decoder::new(Version::V2),
            seq: 0,
            session: None,
        }
    }

    fn frame(&mut self, kind: u8, flags: u8, payload: &[u8]) -> Vec<u8> {
        let mut body = Vec::new();
        let mut flags = flags;
        if let Some(id) = self.session {
            flags |= v2::flags::SESSION;
            body.extend_from_slice(&id.to_le_bytes());
        }
        body.extend_from_slice(payload);
        let mut f = Vec::new();
        v2::encode_frame(kind, flags, self.seq, &body, &mut f).unwrap();
        self.seq = self.seq.wrapping_add(1);
        f
    }

    fn send(&mut self, kind: u8, flags: u8, payload: &[u8]) {
        let f = self.frame(kind, flags, payload);
        self.stream.write_all(&f).unwrap();
    }

    fn reply(&mut self) -> Message {
        let mut events = Vec::new();
        let mut buf = [0u8; 4096];
        loop {
            if let Some(Event::Frame(f)) = events.first() {
                return Message::decode(Version::V2, f.kind, &f.payload).unwrap();
            }
            let n = self
                .stream
                .read(&mut buf)
                .expect("no reply from the daemon");
            assert!(n > 0, "the daemon closed the connection");
            self.decoder.push(&buf[..n], &mut events);
        }
    }

    fn open_session(&mut self) {
        self.session = None;
        self.send(kind::OPEN_SESSION, v2::flags::FIRST, &[]);
        let Message::Session(id) = self.reply() else {
            panic!("no SESSION reply")
        };
        self.session = Some(id);
    }

    /// Send `payload` as DOWNLOAD_* fragments of at most 1000 bytes and
    /// return the reply to the last.
    fn download(&mut self, kind: u8, payload: &[u8]) -> Message {
        let chunks: Vec<&[u8]> = payload.chunks(1000).collect();
        let mut reply = Message::Ack;
        for (i, c) in chunks.iter().enumerate() {
            let mut flags = if i == 0 { v2::flags::FIRST } else { 0 };
            if i + 1 < chunks.len() {
                flags |= v2::flags::MORE;
            }
            self.send(kind, flags, c);
            reply = self.reply();
            if i + 1 < chunks.len() {
                assert_eq!(reply, Message::Ack, "fragment {i}");
            }
        }
        reply
    }
}

/// Wait until the peer closes `s` (EOF or reset); returns how long it took.
fn closed_within(s: &mut TcpStream, limit: Duration) -> Duration {
    let t0 = Instant::now();
    s.set_read_timeout(Some(limit)).unwrap();
    let mut buf = [0u8; 256];
    loop {
        match s.read(&mut buf) {
            Ok(0) | Err(_) if t0.elapsed() < limit => return t0.elapsed(),
            Ok(0) | Err(_) => panic!("not closed within {limit:?}"),
            Ok(_) => {}
        }
    }
}

/// Item 1: a silent connection no longer locks out the real PC, and it is
/// closed after the idle timeout; a PC that polls is never idle.
#[test]
fn a_silent_connection_neither_locks_out_the_pc_nor_stays() {
    let d = daemon(|c| c.idle_timeout = Duration::from_millis(600));
    let mut silent = TcpStream::connect(d.addr).unwrap();
    let opened = Instant::now();
    std::thread::sleep(Duration::from_millis(100));
    let t0 = Instant::now();
    let mut c = pc(d.addr);
    start_mission(&mut c, &d);
    eprintln!(
        "silent connection: the PC started a mission beside it in {:?}",
        t0.elapsed()
    );
    assert!(
        t0.elapsed() < Duration::from_secs(2),
        "the PC took {:?} to start a mission beside a silent connection",
        t0.elapsed()
    );
    closed_within(&mut silent, Duration::from_secs(3));
    let closed = opened.elapsed();
    eprintln!("silent connection closed {closed:?} after it opened (idle timeout 600 ms)");
    assert!(
        closed >= Duration::from_millis(550),
        "closed after {closed:?}"
    );
    // Polling for longer than the idle timeout keeps the PC's connection.
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_millis(1000) {
        telemetry(&mut c);
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// Item 1, the connection cap: beyond it a connection is closed at once,
/// and the cap frees up when a connection goes.
#[test]
fn connections_beyond_the_cap_are_closed_at_once() {
    let d = daemon(|c| {
        c.max_connections = 2;
        c.idle_timeout = Duration::from_secs(30);
    });
    let mut a = pc(d.addr);
    let _b = TcpStream::connect(d.addr).unwrap();
    std::thread::sleep(Duration::from_millis(100));
    let mut third = TcpStream::connect(d.addr).unwrap();
    let t = closed_within(&mut third, Duration::from_secs(2));
    assert!(t < Duration::from_secs(1), "{t:?}");
    telemetry(&mut a);
    drop(a);
    std::thread::sleep(Duration::from_millis(200));
    telemetry(&mut pc(d.addr));
}

/// Item 2: a peer that sends polls and never reads the replies does not
/// slow the control loop, and it loses its connection.
#[test]
fn a_peer_that_never_reads_does_not_slow_the_control_loop() {
    let speed = 5.0;
    let d = daemon(|c| {
        c.speed = speed;
        c.send_timeout = Duration::from_millis(500);
        c.watchdog = Duration::from_secs(30);
    });
    let mut c = pc(d.addr);
    start_mission(&mut c, &d);
    let mut hog = Raw::connect(d.addr);
    hog.open_session();
    let poll = hog.frame(kind::RQST_SENSOR_INF, v2::flags::FIRST, &[]);
    let mut stream = hog.stream.try_clone().unwrap();
    let (done_tx, done_rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        // Polls, never a read: the daemon's replies pile up until the
        // socket buffers are full.
        let burst: Vec<u8> = poll.repeat(1000);
        for _ in 0..2000 {
            if stream.write_all(&burst).is_err() {
                break;
            }
        }
        let _ = done_tx.send(());
    });
    std::thread::sleep(Duration::from_millis(300));
    let (c0, t0) = (telemetry(&mut c).cycle, Instant::now());
    std::thread::sleep(Duration::from_millis(1500));
    let (c1, dt) = (telemetry(&mut c).cycle, t0.elapsed().as_secs_f64());
    let expected = dt * speed / fuzzynav_hal::constants::CONTROL_PERIOD;
    let ran = f64::from(c1 - c0);
    eprintln!(
        "non-reading peer: {ran} control cycles in {dt:.2} s at speed {speed} \
         (expected {expected:.1})"
    );
    assert!(
        ran >= 0.7 * expected,
        "{ran} control cycles in {dt:.2} s, expected about {expected:.0}"
    );
    // The daemon gave up on the peer: its writes fail once it is closed.
    done_rx
        .recv_timeout(Duration::from_secs(10))
        .expect("the non-reading peer is still connected");
}

/// Item 3: a path that a PC sent without the current session (frames left
/// in the line by a PC that gave up) is refused, and a path accepted from a
/// PC that then left is forgotten: a later map-only download from another
/// connection does not make the robot drive it.
#[test]
fn a_departed_pcs_path_is_never_executed() {
    let d = daemon(|_| {});
    let path: Vec<u8> = [d.start, d.goal]
        .iter()
        .flat_map(|p| [p.x.to_le_bytes(), p.y.to_le_bytes()].concat())
        .collect();
    // (a) Frames with no session, then a new session and frames of the old.
    let mut gone = Raw::connect(d.addr);
    let reply = gone.download(kind::DOWNLOAD_PATH, &path);
    let Message::Refused(r) = reply else {
        panic!("{reply:?}")
    };
    assert!(r.reason.contains("OPEN_SESSION"), "{}", r.reason);
    gone.open_session();
    let old = gone.session;
    gone.open_session();
    gone.session = old;
    let Message::Refused(r) = gone.download(kind::DOWNLOAD_PATH, &path) else {
        panic!()
    };
    assert!(r.reason.contains("current session"), "{}", r.reason);
    drop(gone);
    // (b) A PC whose path was accepted leaves before sending its map.
    let mut left = pc(d.addr);
    left.download_path(&[d.start, d.goal]).unwrap();
    drop(left);
    std::thread::sleep(Duration::from_millis(200));
    let mut other = pc(d.addr);
    other.download_map(&[]).unwrap();
    for _ in 0..5 {
        let t = telemetry(&mut other);
        assert_eq!((t.mode, t.cycle), (Mode::Idle, 0), "the stale path runs");
        std::thread::sleep(Duration::from_millis(100));
    }
    // While `other` controls the robot, a third connection may poll but
    // not command it.
    let mut third = pc(d.addr);
    telemetry(&mut third);
    match third.download_path(&[d.start, d.goal]) {
        Err(LinkError::Refused { reason, .. }) => assert!(reason.contains("controls"), "{reason}"),
        other => panic!("{other:?}"),
    }
    // Its own path completes `other`'s mission.
    other.download_path(&[d.start, d.goal]).unwrap();
    assert_ne!(telemetry(&mut other).mode, Mode::Idle);
}

/// Item 4: when the controlling PC falls silent (here: disconnects) the
/// watchdog stops the motors, and the robot stays stopped until a new
/// path arrives.
#[test]
fn the_watchdog_stops_the_robot_when_the_link_is_lost() {
    let d = daemon(|c| {
        c.speed = 2.0;
        c.watchdog = Duration::from_millis(400);
    });
    let mut c = pc(d.addr);
    start_mission(&mut c, &d);
    std::thread::sleep(Duration::from_millis(200));
    telemetry(&mut c);
    drop(c);
    std::thread::sleep(Duration::from_millis(900));
    let mut watcher = pc(d.addr);
    let stopped = telemetry(&mut watcher);
    assert_eq!(stopped.mode, Mode::Stopped, "{stopped:?}");
    // Stopped means stopped: no cycle runs, however long one waits (and
    // the watcher's polls do not count as a command).
    std::thread::sleep(Duration::from_millis(600));
    let later = telemetry(&mut watcher);
    assert_eq!((later.mode, later.cycle), (Mode::Stopped, stopped.cycle));
    assert!(stopped.cycle > 0);
    // A new path from where it stands (and a map) starts it again.
    let dm = |mm: i32| ((f64::from(mm) / 100.0).round()) as i16;
    let here = WirePoint::new(dm(later.x_mm), dm(later.y_mm));
    watcher.download_path(&[here, d.goal]).unwrap();
    watcher.download_map(&[]).unwrap();
    std::thread::sleep(Duration::from_millis(300));
    let moving = telemetry(&mut watcher);
    assert!(
        matches!(moving.mode, Mode::Tracing | Mode::Avoiding) && moving.cycle > 0,
        "{moving:?}"
    );
}

/// Item 5: over the socket, paths over the limit and absurd map counts
/// are refused saying why, and reserved flag bits are refused, not ACKed.
#[test]
fn oversized_downloads_and_reserved_flags_get_refusals_that_say_why() {
    let d = daemon(|_| {});
    let mut raw = Raw::connect(d.addr);
    raw.open_session();
    for n in [1025usize, 2048] {
        let path: Vec<u8> = (0..n)
            .flat_map(|i| {
                let p = WirePoint::new(d.start.x + (i % 2) as i16, d.start.y);
                [p.x.to_le_bytes(), p.y.to_le_bytes()].concat()
            })
            .collect();
        match raw.download(kind::DOWNLOAD_PATH, &path) {
            Message::Refused(r) => {
                assert_eq!(r.code, RefusalCode::TooLarge);
                assert!(r.reason.contains(&format!("{n} points")), "{}", r.reason);
            }
            other => panic!("{n} points: {other:?}"),
        }
    }
    match raw.download(kind::DOWNLOAD_MAP, &[0xFF, 0xFF]) {
        Message::Refused(r) => assert!(r.reason.contains("65535 objects"), "{}", r.reason),
        other => panic!("{other:?}"),
    }
    raw.send(kind::RQST_SENSOR_INF, v2::flags::FIRST | 0x40, &[]);
    match raw.reply() {
        Message::Refused(r) => {
            assert!(r.reason.contains("reserved flag bits 0x40"), "{}", r.reason)
        }
        other => panic!("{other:?}"),
    }
    // Nothing of it moved the robot.
    let mut c = pc(d.addr);
    assert_eq!(telemetry(&mut c).mode, Mode::Idle);
}
