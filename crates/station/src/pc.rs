//! The PC side of the link, as the thesis's `start()`.
//!
//! Plan on the scenario's known map, download the path and the map to the
//! robot (`download()`: path first, then map), then poll the robot every
//! 200 ms for its position (`send_pkt(RQST_SENSOR_INF)`, `draw_robot()`,
//! `delay(200)`), until it arrives, fails or is stopped. A raised stop flag
//! (Ctrl-C in the command line) sends the stop command at once, even
//! mid-download. At the end the run figure (map, planned path, the robot's
//! reported trail) is written. What happens on the way is told to the
//! caller as [`PcEvent`]s; this module prints nothing.

use crate::wire::{from_wire, wire_map, wire_path, Endpoint};
use anyhow::{bail, Context};
use fuzzynav_geom::Vec2;
use fuzzynav_link::transport::{SerialTransport, TcpTransport};
use fuzzynav_link::{ArqConfig, Client, ClientStats, Message, Mode, Telemetry, Transport, Version};
use fuzzynav_world::Scenario;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// How the PC reaches the robot and polls it.
#[derive(Debug, Clone)]
pub struct PcConfig {
    /// Where the robot daemon is.
    pub endpoint: Endpoint,
    /// Serial line rate, bit/s (the thesis's radio: 1200).
    pub baud: u32,
    /// Protocol version.
    pub protocol: Version,
    /// Poll period, milliseconds (the thesis: 200).
    pub poll_ms: u64,
    /// Stop the robot and give up after this many seconds; `None`: from the
    /// path length, as a simulated mission.
    pub max_time: Option<f64>,
    /// Folder for the figure.
    pub out: PathBuf,
}

/// What the PC saw on the way, in order.
#[derive(Debug, Clone)]
pub enum PcEvent<'a> {
    /// Planned; the download starts.
    Downloading {
        /// The planner that made the path.
        planner: &'a str,
        /// Wire way-points sent.
        waypoints: usize,
        /// Path length, metres.
        length: f64,
    },
    /// The robot accepted path and map; polling starts.
    Accepted,
    /// One poll's answer.
    Fix(Fix),
}

/// The end of a PC session.
#[derive(Debug, Clone)]
pub struct PcResult {
    /// "arrived", "the robot failed", "stopped by Ctrl-C", …
    pub outcome: String,
    /// The reported trail.
    pub trail: Vec<Fix>,
    /// The goal, metres.
    pub goal: Vec2,
    /// The client's link statistics.
    pub stats: ClientStats,
    /// Damaged replies the client's decoder threw away.
    pub damaged: u64,
    /// The figure files written.
    pub written: Vec<PathBuf>,
}

impl PcResult {
    /// Whether the robot reported arriving.
    pub fn arrived(&self) -> bool {
        self.outcome == "arrived"
    }
}

/// The poll result in SI: where the robot thinks it is.
#[derive(Debug, Clone, Copy)]
pub struct Fix {
    /// Time on the robot's clock (v2) or the PC's, seconds.
    pub t: f64,
    /// Reported position, metres.
    pub pos: Vec2,
    /// Reported heading, radians (v2 only).
    pub heading: Option<f64>,
    /// Reported mode (v2 only).
    pub mode: Option<Mode>,
    /// The whole v2 telemetry.
    pub telemetry: Option<Telemetry>,
}

fn fix(reply: &Message, t: f64) -> Option<Fix> {
    match reply {
        Message::Telemetry(tm) => Some(Fix {
            t,
            pos: Vec2::new(f64::from(tm.x_mm) / 1000.0, f64::from(tm.y_mm) / 1000.0),
            heading: Some(f64::from(tm.heading_mrad) / 1000.0),
            mode: Some(tm.mode),
            telemetry: Some(*tm),
        }),
        Message::SensorReply(r) => Some(Fix {
            t,
            pos: from_wire(r.position),
            heading: None,
            mode: None,
            telemetry: None,
        }),
        _ => None,
    }
}

/// The mode as a word.
pub fn mode_name(m: Mode) -> &'static str {
    match m {
        Mode::Idle => "idle",
        Mode::Tracing => "tracing",
        Mode::Avoiding => "avoiding",
        Mode::Arrived => "arrived",
        Mode::Stopped => "stopped",
        Mode::Failed => "failed",
    }
}

/// Plan `scenario`, download path and map to the robot at `cfg.endpoint`,
/// poll it until it arrives, fails, is stopped (`stop` raised) or the time
/// runs out, and write the PC's run figure into `cfg.out`. Everything that
/// can be wrong with the input fails before connecting.
pub fn run(
    cfg: &PcConfig,
    scenario: &Scenario,
    name: &str,
    stop: Arc<AtomicBool>,
    on: &mut dyn FnMut(PcEvent<'_>),
) -> anyhow::Result<PcResult> {
    if cfg.poll_ms == 0 {
        bail!("--poll-ms must be at least 1");
    }
    fuzzynav_figure::files::check_out_dir(&cfg.out, "--out")?;
    // The profile's planner settings (the thesis's ε, fixed margin).
    let profiled = fuzzynav_mission::with_profile(scenario, None);
    let scenario = &profiled;
    let space = fuzzynav_mission::plan_space(scenario)?;
    let (planner, path) = fuzzynav_mission::plan_path(scenario, &space)?;
    let max_time = cfg.max_time.unwrap_or_else(|| {
        fuzzynav_mission::default_time_limit(fuzzynav_mission::path_length(&path))
    });
    if !(max_time.is_finite() && max_time > 0.0) {
        bail!("--max-time must be a positive number of seconds, got {max_time}");
    }
    let plan = Plan {
        scenario,
        name,
        planner: &planner,
        path: &path,
        wpath: wire_path(&path, crate::wire::rounding(scenario))?,
        wmap: wire_map(scenario)?,
        max_time,
    };
    match &cfg.endpoint {
        Endpoint::Tcp(addr) => {
            let t = TcpTransport::connect(addr)
                .with_context(|| format!("cannot connect to the robot at tcp://{addr}"))?;
            session(t, ArqConfig::tcp(cfg.protocol), cfg, &plan, stop, on)
        }
        Endpoint::Serial(p) => {
            let t = SerialTransport::open(p, cfg.baud)
                .with_context(|| format!("cannot open the serial port {p}"))?;
            session(
                t,
                ArqConfig::radio(cfg.protocol, cfg.baud),
                cfg,
                &plan,
                stop,
                on,
            )
        }
    }
}

/// What a session downloads and tracks.
struct Plan<'a> {
    scenario: &'a Scenario,
    name: &'a str,
    planner: &'a str,
    path: &'a [Vec2],
    wpath: Vec<fuzzynav_link::WirePoint>,
    wmap: Vec<fuzzynav_link::MapObject>,
    max_time: f64,
}

fn session<T: Transport>(
    transport: T,
    arq: ArqConfig,
    cfg: &PcConfig,
    plan: &Plan<'_>,
    stop: Arc<AtomicBool>,
    on: &mut dyn FnMut(PcEvent<'_>),
) -> anyhow::Result<PcResult> {
    let (wpath, wmap) = (&plan.wpath, &plan.wmap);
    // A PC that restarts against a robot that kept running must not reuse
    // the sequence numbers the robot remembers.
    let first_seq = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos() as u8);
    let mut client = Client::new(transport, arq).with_first_seq(first_seq);
    client.set_stop_signal(stop.clone());
    on(PcEvent::Downloading {
        planner: plan.planner,
        waypoints: wpath.len(),
        length: fuzzynav_mission::path_length(plan.path),
    });
    client.open_session().context("opening a session")?;
    client.download_path(wpath).context("path download")?;
    client.download_map(wmap).context("map download")?;
    on(PcEvent::Accepted);
    let goal = plan.scenario.goal();
    let max_time = plan.max_time;
    let start = client.now();
    let mut trail: Vec<Fix> = Vec::new();
    let outcome = loop {
        if client.stats().preempted > 0 {
            break "stopped by Ctrl-C".to_string();
        }
        // Time on the robot's clock when it reports its cycles (it may run
        // faster than real time), else on the PC's.
        let t = trail
            .last()
            .and_then(|f| f.telemetry)
            .map_or((client.now() - start).as_secs_f64(), |tm| {
                f64::from(tm.cycle) * fuzzynav_hal::constants::CONTROL_PERIOD
            });
        if t > max_time {
            client.stop().context("stop after the time limit")?;
            break format!("time limit of {max_time:.0} s reached; robot stopped");
        }
        let reply = client.sensors().context("position poll")?;
        let t = match &reply {
            Message::Telemetry(tm) => f64::from(tm.cycle) * fuzzynav_hal::constants::CONTROL_PERIOD,
            _ => (client.now() - start).as_secs_f64(),
        };
        let Some(f) = fix(&reply, t) else {
            bail!("the robot answered a poll with {}", reply.name());
        };
        trail.push(f);
        on(PcEvent::Fix(f));
        match f.mode {
            Some(Mode::Arrived) => break "arrived".to_string(),
            Some(Mode::Failed) => break "the robot failed".to_string(),
            Some(Mode::Stopped) => break "the robot was stopped".to_string(),
            // v1 has no mode: arrived when the reported position (whole
            // decimetres) is at the goal.
            None if f.pos.distance(goal) <= 0.25 => break "arrived".to_string(),
            _ => {}
        }
        client.wait(Duration::from_millis(cfg.poll_ms))?;
    };
    if stop.load(Ordering::SeqCst) {
        client.stop().context("stop")?;
    }
    std::fs::create_dir_all(&cfg.out)
        .with_context(|| format!("cannot create the output folder {}", cfg.out.display()))?;
    let stem = cfg.out.join(format!("pc_{}", file_stem(plan.name)));
    let svg = figure(plan.scenario, plan.path, &trail, &outcome);
    let written = fuzzynav_figure::save::save_svg_and_png(&svg, &stem)?;
    Ok(PcResult {
        outcome,
        trail,
        goal,
        stats: client.stats(),
        damaged: client.decoder_stats().corrupt,
        written: written.to_vec(),
    })
}

fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The run figure from the PC's point of view: the scenario, the planned
/// path, the trail of reported positions and — where the telemetry carries
/// a heading (v2) — the robot as a line of its width once a second, as
/// `fuzzynav run` draws it.
fn figure(scenario: &Scenario, path: &[Vec2], trail: &[Fix], outcome: &str) -> String {
    let mut robot = Vec::new();
    let mut next_t = 0.0;
    for f in trail {
        if let (Some(theta), true) = (f.heading, f.t >= next_t) {
            robot.push((
                fuzzynav_geom::Pose::new(f.pos.x, f.pos.y, theta),
                f.mode == Some(Mode::Avoiding),
            ));
            next_t = f.t + 1.0;
        }
    }
    fuzzynav_figure::run::draw(&fuzzynav_figure::run::RunDrawing {
        scenario,
        subtitle: format!(
            "PC view over the link · {outcome} after {:.1} s · reported trail{}",
            trail.last().map_or(0.0, |f| f.t),
            if robot.is_empty() {
                ""
            } else {
                ", robot drawn every 1 s"
            }
        ),
        path,
        robot,
        track: (trail.iter().map(|f| f.pos).collect(), "reported position"),
        second_track: (Vec::new(), ""),
        end: trail.last().map(|f| f.pos),
    })
}
