//! The robot daemon's service around a [`Robot`]: the control loop on its
//! own thread, one thread per connection, who controls the robot, and the
//! link-loss watchdog.
//!
//! **Design decision:** the control loop never waits on the network. It
//! steps the robot every control cycle on its own thread and takes the
//! robot's lock only for the step; each connection is served by its own
//! thread, which takes the lock only to hand one request to the robot and
//! sends the reply with the lock released, under a send timeout. A peer that
//! never reads therefore stalls (and then loses) only its own connection:
//! replies are computed per request from the latest state, so nothing
//! queues behind it.
//!
//! Policy (docs/protocol.md, *Connections, sessions and the watchdog*):
//! - at most [`DaemonConfig::max_connections`] connections; more are closed
//!   at once;
//! - a connection that sends no well-formed frame for
//!   [`DaemonConfig::idle_timeout`] is closed;
//! - one connection *controls* the robot: the first whose path or map the
//!   robot accepts, until it ends. Others may poll and stop the robot, and
//!   their paths and maps are refused with the reason;
//! - when the controlling connection ends, the path and map it downloaded
//!   but had not started are forgotten, so nobody else's download can
//!   complete them;
//! - v2 requests are acted on only within a session the PC opened on its
//!   connection ([`SessionPolicy::Required`]);
//! - the watchdog stops the motors when the controlling PC has been silent
//!   for [`DaemonConfig::watchdog`] while the robot drives; it moves again
//!   only for a new path.

use crate::robot::Robot;
use crate::wire::Endpoint;
use anyhow::{bail, Context};
use fuzzynav_link::transport::{SerialTransport, TcpTransport};
use fuzzynav_link::{Message, Refusal, RefusalCode, Server, SessionPolicy, Version};
use std::net::{IpAddr, SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// Largest reassembled message the daemon accepts, bytes.
const MAX_MESSAGE: usize = 8192;
/// How long one receive slice of a connection lasts (the granularity of
/// the idle timeout and of noticing a shutdown).
const SLICE: Duration = Duration::from_millis(50);

/// Default [`DaemonConfig::idle_timeout`]: 10 s, fifty of the thesis's
/// 200 ms polls.
pub const DEFAULT_IDLE_TIMEOUT: Duration = Duration::from_secs(10);
/// Default [`DaemonConfig::watchdog`]: 3 s, fifteen missed polls.
pub const DEFAULT_WATCHDOG: Duration = Duration::from_secs(3);
/// Default [`DaemonConfig::send_timeout`].
pub const DEFAULT_SEND_TIMEOUT: Duration = Duration::from_secs(2);
/// Default [`DaemonConfig::max_connections`].
pub const DEFAULT_MAX_CONNECTIONS: usize = 4;

/// How the daemon listens and runs.
#[derive(Debug, Clone)]
pub struct DaemonConfig {
    /// Where to listen (TCP address or serial port).
    pub endpoint: Endpoint,
    /// Serial line rate, bit/s (the thesis's radio: 1200).
    pub baud: u32,
    /// Accept connections on an address other than loopback.
    pub allow_remote: bool,
    /// Run the robot's clock this many times faster than real time.
    pub speed: f64,
    /// Protocol version.
    pub protocol: Version,
    /// Exit when the first PC that sent a request disconnects (TCP) or, on
    /// a serial port, once a mission has ended and the line has been quiet
    /// for 5 s.
    pub once: bool,
    /// Close a TCP connection that sends no well-formed frame for this long.
    pub idle_timeout: Duration,
    /// Stop the motors when the controlling PC has sent nothing for this
    /// long while the robot drives (wall-clock time, whatever `speed`).
    pub watchdog: Duration,
    /// Give up on a connection whose peer does not take a reply within this
    /// long (it does not read).
    pub send_timeout: Duration,
    /// Most TCP connections served at once.
    pub max_connections: usize,
}

impl DaemonConfig {
    /// Listen on `endpoint` with every other setting at its default.
    pub fn new(endpoint: Endpoint) -> Self {
        DaemonConfig {
            endpoint,
            baud: 1200,
            allow_remote: false,
            speed: 1.0,
            protocol: Version::V2,
            once: false,
            idle_timeout: DEFAULT_IDLE_TIMEOUT,
            watchdog: DEFAULT_WATCHDOG,
            send_timeout: DEFAULT_SEND_TIMEOUT,
            max_connections: DEFAULT_MAX_CONNECTIONS,
        }
    }

    /// Check the settings before anything is loaded or bound.
    pub fn check(&self) -> anyhow::Result<()> {
        check_speed(self.speed)?;
        for (d, flag) in [
            (self.idle_timeout, "--idle-timeout"),
            (self.watchdog, "--watchdog"),
            (self.send_timeout, "the send timeout"),
        ] {
            if d.is_zero() {
                bail!("{flag} must be longer than 0 s");
            }
        }
        if self.max_connections == 0 {
            bail!("the daemon must accept at least one connection");
        }
        Ok(())
    }
}

/// Check a clock speed-up (`--speed`) before anything is loaded or bound.
pub fn check_speed(speed: f64) -> anyhow::Result<()> {
    if !(speed.is_finite() && speed > 0.0 && speed <= 1000.0) {
        bail!(
            "--speed must be in (0, 1000], got {}",
            fuzzynav_world::number::num(speed)
        );
    }
    Ok(())
}

/// Check a duration flag given in seconds (`--idle-timeout`, `--watchdog`).
pub fn seconds(v: f64, flag: &str) -> anyhow::Result<Duration> {
    if !(v.is_finite() && v > 0.0 && v <= 86_400.0) {
        bail!(
            "{flag} must be in (0, 86400] seconds, got {}",
            fuzzynav_world::number::num(v)
        );
    }
    Ok(Duration::from_secs_f64(v))
}

/// The connection that controls the robot.
#[derive(Debug, Clone)]
struct Controller {
    conn: u64,
    peer: String,
}

/// What the control loop and the connections share, behind one lock.
struct Shared {
    robot: Robot,
    controller: Option<Controller>,
    /// When the controlling PC last sent a request (the watchdog's clock).
    heard: Instant,
}

/// The daemon: the shared robot, the settings, and the shutdown flag.
struct Daemon {
    shared: Mutex<Shared>,
    cfg: DaemonConfig,
    stop: Arc<AtomicBool>,
    live: AtomicUsize,
    failure: Mutex<Option<anyhow::Error>>,
}

impl Daemon {
    fn lock(&self) -> MutexGuard<'_, Shared> {
        // A panic while holding the lock leaves plain data; keep serving.
        self.shared.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn stopping(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }

    fn say(&self, what: std::fmt::Arguments<'_>) {
        self.lock().robot.say(what);
    }

    /// One request from connection `conn`: polls and stops from anyone,
    /// paths and maps from the controlling connection (or the first whose
    /// download the robot accepts).
    fn request(&self, conn: u64, peer: &str, msg: Message) -> Message {
        let mut s = self.lock();
        let controls = s.controller.as_ref().is_some_and(|c| c.conn == conn);
        if controls {
            s.heard = Instant::now();
        }
        match msg {
            Message::DownloadPath(_) | Message::DownloadMap(_) => {
                if let Some(c) = s.controller.as_ref().filter(|_| !controls) {
                    return Message::Refused(Refusal::new(
                        RefusalCode::NotNow,
                        format!(
                            "another PC ({}) controls the robot; this connection may only \
                             poll it and stop it",
                            c.peer
                        ),
                    ));
                }
                let reply = s.robot.handle(msg);
                if reply == Message::Ack && !controls {
                    s.controller = Some(Controller {
                        conn,
                        peer: peer.to_owned(),
                    });
                    s.heard = Instant::now();
                    s.robot
                        .say(format_args!("the PC at {peer} controls the robot"));
                }
                reply
            }
            other => s.robot.handle(other),
        }
    }

    /// Connection `conn` has ended: if it controlled the robot, nobody
    /// does now, and what it downloaded without starting is forgotten.
    fn release(&self, conn: u64) -> bool {
        let mut s = self.lock();
        if s.controller.as_ref().is_none_or(|c| c.conn != conn) {
            return false;
        }
        let c = s.controller.take();
        if s.robot.forget_pending() {
            s.robot.say(format_args!(
                "forgot the path or map the departed PC had not started"
            ));
        }
        if let Some(c) = c {
            s.robot.say(format_args!(
                "the PC at {} no longer controls the robot",
                c.peer
            ));
        }
        true
    }

    /// What the control loop left: its error, if it failed.
    fn outcome(&self) -> anyhow::Result<()> {
        let failure = self
            .failure
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .take();
        match failure {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    fn fail(&self, e: anyhow::Error) {
        let mut f = self.failure.lock().unwrap_or_else(|p| p.into_inner());
        f.get_or_insert(e);
        self.stop.store(true, Ordering::SeqCst);
    }

    /// The control loop: one robot step per control cycle (scaled by the
    /// speed), the watchdog checked before each; never touches a socket.
    fn control_loop(&self) {
        // The profile's cycle: 200 ms, or the thesis's 200 ms + link reply.
        let period = self.lock().robot.cycle();
        let cycle = Duration::from_secs_f64(period.as_secs_f64() / self.cfg.speed);
        let mut next = Instant::now() + cycle;
        while !self.stopping() {
            let now = Instant::now();
            if next > now {
                std::thread::sleep(next - now);
            }
            // Late by more than a cycle (a loaded machine): start afresh
            // rather than run a burst of cycles to catch up.
            next = (next + cycle).max(Instant::now());
            let mut s = self.lock();
            let silent = s.heard.elapsed();
            if s.robot.driving() && silent >= self.cfg.watchdog {
                s.robot.link_lost(silent);
            }
            if let Err(e) = s.robot.step() {
                drop(s);
                self.fail(e);
                return;
            }
        }
    }
}

/// Serve `robot` over `cfg.endpoint` until stopped (or, with
/// [`DaemonConfig::once`], until the first PC is done); `announce` is told
/// the line that says where the daemon listens, once it does.
pub fn serve(
    robot: Robot,
    name: &str,
    cfg: &DaemonConfig,
    announce: &mut dyn FnMut(&str),
) -> anyhow::Result<()> {
    cfg.check()?;
    match &cfg.endpoint {
        Endpoint::Tcp(addr) => {
            let listener = TcpListener::bind(addr)
                .with_context(|| format!("cannot listen on tcp://{addr}"))?;
            let local = listener.local_addr()?;
            if !local.ip().is_loopback() && !cfg.allow_remote {
                bail!(
                    "refusing to listen on {} (not loopback): pass --allow-remote to accept connections from other machines",
                    local.ip()
                );
            }
            if let IpAddr::V4(ip) = local.ip() {
                if ip.is_unspecified() && !cfg.allow_remote {
                    bail!("refusing to listen on all interfaces without --allow-remote");
                }
            }
            serve_listener(
                robot,
                name,
                cfg,
                listener,
                Arc::new(AtomicBool::new(false)),
                announce,
            )
        }
        Endpoint::Serial(path) => serve_serial(robot, name, cfg, path, announce),
    }
}

fn daemon(robot: Robot, cfg: &DaemonConfig, stop: Arc<AtomicBool>) -> Arc<Daemon> {
    Arc::new(Daemon {
        shared: Mutex::new(Shared {
            robot,
            controller: None,
            heard: Instant::now(),
        }),
        cfg: cfg.clone(),
        stop,
        live: AtomicUsize::new(0),
        failure: Mutex::new(None),
    })
}

/// Serve `robot` on a bound TCP `listener` (the caller checked where it
/// listens) until `stop` is raised or, with [`DaemonConfig::once`], the
/// first PC is done.
pub fn serve_listener(
    robot: Robot,
    name: &str,
    cfg: &DaemonConfig,
    listener: TcpListener,
    stop: Arc<AtomicBool>,
    announce: &mut dyn FnMut(&str),
) -> anyhow::Result<()> {
    cfg.check()?;
    let local = listener.local_addr()?;
    listener.set_nonblocking(true)?;
    announce(&format!(
        "robot `{name}` listening on tcp://{local} ({:?}, speed ×{})",
        cfg.protocol, cfg.speed
    ));
    let d = daemon(robot, cfg, stop);
    let control = {
        let d = d.clone();
        std::thread::Builder::new()
            .name("robot-control".into())
            .spawn(move || d.control_loop())
            .context("cannot start the control thread")?
    };
    let mut next_conn = 0u64;
    let accepted = loop {
        if d.stopping() {
            break Ok(());
        }
        match listener.accept() {
            Ok((stream, peer)) => {
                next_conn += 1;
                if let Err(e) = admit(&d, stream, peer, next_conn) {
                    d.say(format_args!("connection from {peer} not served: {e:#}"));
                }
            }
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                std::thread::sleep(Duration::from_millis(20))
            }
            Err(e) => break Err(anyhow::Error::from(e).context("accepting a connection")),
        }
    };
    d.stop.store(true, Ordering::SeqCst);
    let _ = control.join();
    accepted?;
    d.outcome()
}

/// Start serving a new connection on its own thread, or close it at once
/// when the daemon already serves as many as it may.
fn admit(d: &Arc<Daemon>, stream: TcpStream, peer: SocketAddr, conn: u64) -> anyhow::Result<()> {
    let live = d.live.load(Ordering::SeqCst);
    if live >= d.cfg.max_connections {
        d.say(format_args!(
            "closed the connection from {peer}: already serving {live} (the most there may be)"
        ));
        return Ok(());
    }
    stream.set_nonblocking(false)?;
    stream.set_write_timeout(Some(d.cfg.send_timeout))?;
    let transport = TcpTransport::new(stream)?;
    d.live.fetch_add(1, Ordering::SeqCst);
    let d2 = d.clone();
    let spawned = std::thread::Builder::new()
        .name(format!("robot-conn-{conn}"))
        .spawn(move || {
            connection(&d2, transport, &peer.to_string(), conn);
            d2.live.fetch_sub(1, Ordering::SeqCst);
        });
    if let Err(e) = spawned {
        d.live.fetch_sub(1, Ordering::SeqCst);
        return Err(e.into());
    }
    Ok(())
}

/// Serve one TCP connection until it closes, idles out, stops reading or
/// the daemon stops.
fn connection(d: &Daemon, transport: TcpTransport, peer: &str, conn: u64) {
    d.say(format_args!("PC connected from {peer}"));
    let mut server =
        Server::new(transport, d.cfg.protocol, MAX_MESSAGE).with_sessions(SessionPolicy::Required);
    let mut frames = 0;
    let mut heard = Instant::now();
    let why = loop {
        if d.stopping() {
            break "the daemon is stopping".to_string();
        }
        if let Err(e) = server.serve_for(SLICE, &mut |m| d.request(conn, peer, m)) {
            break match e.kind() {
                std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut => format!(
                    "it took no reply for {:.1} s (not reading)",
                    d.cfg.send_timeout.as_secs_f64()
                ),
                _ => e.to_string(),
            };
        }
        let f = server.responder().decoder_stats().frames;
        if f != frames {
            frames = f;
            heard = Instant::now();
        } else if heard.elapsed() >= d.cfg.idle_timeout {
            break format!(
                "idle: no frame for {:.1} s",
                d.cfg.idle_timeout.as_secs_f64()
            );
        }
    };
    d.release(conn);
    let st = server.responder().stats();
    let dec = server.responder().decoder_stats();
    d.say(format_args!(
        "PC at {peer} disconnected ({why}); executed {}, refused {}, duplicates {}, damaged {}, oversized {}",
        st.executed, st.refused, st.duplicates, dec.corrupt, dec.oversized
    ));
    if d.cfg.once && frames > 0 {
        d.stop.store(true, Ordering::SeqCst);
    }
}

/// Serve `robot` on a serial line: one PC at a time, the session it opened
/// marking its frames; a PC that opens a new session replaces the last.
fn serve_serial(
    robot: Robot,
    name: &str,
    cfg: &DaemonConfig,
    path: &str,
    announce: &mut dyn FnMut(&str),
) -> anyhow::Result<()> {
    let port = SerialTransport::open(path, cfg.baud)
        .with_context(|| format!("cannot open the serial port {path}"))?;
    announce(&format!(
        "robot `{name}` on serial port {path} at {} bit/s ({:?})",
        cfg.baud, cfg.protocol
    ));
    let d = daemon(robot, cfg, Arc::new(AtomicBool::new(false)));
    let control = {
        let d = d.clone();
        std::thread::Builder::new()
            .name("robot-control".into())
            .spawn(move || d.control_loop())
            .context("cannot start the control thread")?
    };
    let mut server =
        Server::new(port, cfg.protocol, MAX_MESSAGE).with_sessions(SessionPolicy::Required);
    let line = format!("serial port {path}");
    let mut session = None;
    let mut quiet_since: Option<Instant> = None;
    let served = loop {
        if d.stopping() {
            break Ok(());
        }
        let before = server.responder().stats();
        if let Err(e) = server.serve_for(SLICE, &mut |m| d.request(0, &line, m)) {
            break Err(anyhow::Error::from(e).context("serial port"));
        }
        // A new session is a new PC: the last one's unstarted downloads go.
        if server.responder().session() != session {
            d.release(0);
            session = server.responder().session();
        }
        if cfg.once && d.lock().robot.mission_over() {
            if server.responder().stats() != before {
                quiet_since = Some(Instant::now());
            }
            if quiet_since.get_or_insert_with(Instant::now).elapsed() > Duration::from_secs(5) {
                break Ok(());
            }
        }
    };
    d.stop.store(true, Ordering::SeqCst);
    let _ = control.join();
    served?;
    d.outcome()
}
