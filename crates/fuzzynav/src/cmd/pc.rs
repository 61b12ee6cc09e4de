//! `fuzzynav pc`: the PC side of the link, as the thesis's `start()`.
//!
//! Plan on the scenario's known map, download the path and the map to the
//! robot (`download()`: path first, then map), then poll the robot every
//! 200 ms for its position and print the trail (`send_pkt(RQST_SENSOR_INF)`,
//! `draw_robot()`, `delay(200)`), until it arrives, fails or is stopped.
//! Ctrl-C sends the stop command at once, even mid-download. At the end the
//! run figure (map, planned path, the robot's reported trail) is written.
//!
//! This module also holds the conversions between SI and the link's wire
//! units (decimetres, milliradians...), used by `fuzzynav robot` too: one
//! place for the boundary.

use crate::mission;
use anyhow::{bail, Context};
use fuzzynav_geom::{Shape, Vec2};
use fuzzynav_link::transport::{SerialTransport, TcpTransport};
use fuzzynav_link::{
    ArqConfig, Client, MapObject, Message, Mode, ObjectKind, Telemetry, Transport, Version,
    WirePoint,
};
use fuzzynav_world::Scenario;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// Arguments of this subcommand.
#[derive(clap::Args)]
pub struct PcArgs {
    /// Robot daemon to connect to, `tcp://HOST:PORT`.
    #[arg(
        long,
        value_name = "tcp://HOST:PORT",
        conflicts_with = "serial",
        required_unless_present = "serial"
    )]
    pub connect: Option<String>,
    /// Serial port the robot's radio modem is on (e.g. /dev/ttyUSB0).
    #[arg(long, value_name = "PATH")]
    pub serial: Option<String>,
    /// Serial line rate, bit/s (the thesis's radio: 1200).
    #[arg(long, default_value_t = 1200)]
    pub baud: u32,
    /// Scenario file (TOML): the known map and the goal. Without one, the
    /// built-in scenario of `fuzzynav run`.
    pub scenario: Option<PathBuf>,
    /// Protocol version: v2 (default) or the thesis's v1.
    #[arg(long, default_value = "v2")]
    pub protocol: Version,
    /// Poll period, milliseconds (the thesis: 200).
    #[arg(long, default_value_t = 200)]
    pub poll_ms: u64,
    /// Stop the robot and give up after this many seconds (default: from
    /// the path length, as `fuzzynav run`).
    #[arg(long, value_name = "SECONDS")]
    pub max_time: Option<f64>,
    /// Folder for the figure.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Print only the result, not the trail.
    #[arg(long)]
    pub quiet: bool,
}

/// Metres to wire decimetres (16-bit), or an error naming the value.
pub(crate) fn to_dm(v: f64, what: &str) -> anyhow::Result<i16> {
    let d = (v * 10.0).round();
    if !(d.is_finite() && d >= f64::from(i16::MIN) && d <= f64::from(i16::MAX)) {
        bail!(
            "{what} = {} m does not fit the link's 16-bit decimetres (±3276.7 m)",
            fuzzynav_world::number::num(v)
        );
    }
    Ok(d as i16)
}

/// A point in metres as a wire point.
pub(crate) fn wire_point(p: Vec2, what: &str) -> anyhow::Result<WirePoint> {
    Ok(WirePoint::new(to_dm(p.x, what)?, to_dm(p.y, what)?))
}

/// A wire point in metres.
pub(crate) fn from_wire(p: WirePoint) -> Vec2 {
    Vec2::new(f64::from(p.x) / 10.0, f64::from(p.y) / 10.0)
}

/// The planned path as DOWNLOAD_PATH points.
pub(crate) fn wire_path(path: &[Vec2]) -> anyhow::Result<Vec<WirePoint>> {
    let mut out: Vec<WirePoint> = Vec::with_capacity(path.len());
    for (i, p) in path.iter().enumerate() {
        let w = wire_point(*p, &format!("path point {i}"))?;
        // Rounding to decimetres can merge close way-points.
        if out.last() != Some(&w) {
            out.push(w);
        }
    }
    Ok(out)
}

/// The scenario's known obstacles as DOWNLOAD_MAP objects (circles as the
/// thesis's nine points, rectangles as their corners).
pub(crate) fn wire_map(scenario: &Scenario) -> anyhow::Result<Vec<MapObject>> {
    let mut out = Vec::new();
    for o in &scenario.known {
        let what = format!("obstacle `{}`", o.id);
        let object = match &o.shape {
            Shape::Circle(c) => {
                let r = to_dm(c.radius, &what)?.max(1);
                MapObject::circle(wire_point(c.center, &what)?, r)
            }
            Shape::Polygon(p) => MapObject {
                kind: ObjectKind::Polygon,
                points: p
                    .vertices()
                    .iter()
                    .map(|v| wire_point(*v, &what))
                    .collect::<anyhow::Result<_>>()?,
            },
            Shape::Rect(r) => MapObject {
                kind: ObjectKind::Polygon,
                points: r
                    .corners()
                    .iter()
                    .map(|v| wire_point(*v, &what))
                    .collect::<anyhow::Result<_>>()?,
            },
        };
        out.push(object);
    }
    Ok(out)
}

/// Where a link endpoint argument points.
pub(crate) enum Endpoint {
    Tcp(String),
    Serial(String),
}

/// Parse `--connect`/`--listen` (`tcp://HOST:PORT`) or `--serial`.
pub(crate) fn endpoint(
    tcp: Option<&str>,
    serial: Option<&str>,
    flag: &str,
) -> anyhow::Result<Endpoint> {
    match (tcp, serial) {
        (Some(url), None) => {
            let Some(addr) = url.strip_prefix("tcp://") else {
                bail!("{flag} {url}: expected tcp://HOST:PORT");
            };
            if !addr.contains(':') {
                bail!("{flag} {url}: the address needs a port, e.g. tcp://127.0.0.1:7010");
            }
            Ok(Endpoint::Tcp(addr.to_string()))
        }
        (None, Some(path)) => Ok(Endpoint::Serial(path.to_string())),
        (Some(_), Some(_)) => bail!("give either {flag} or --serial, not both"),
        (None, None) => bail!("give {flag} tcp://HOST:PORT or --serial PATH"),
    }
}

/// The poll result in SI: where the robot thinks it is.
#[derive(Debug, Clone, Copy)]
struct Fix {
    t: f64,
    pos: Vec2,
    heading: Option<f64>,
    mode: Option<Mode>,
    telemetry: Option<Telemetry>,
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

fn mode_name(m: Mode) -> &'static str {
    match m {
        Mode::Idle => "idle",
        Mode::Tracing => "tracing",
        Mode::Avoiding => "avoiding",
        Mode::Arrived => "arrived",
        Mode::Stopped => "stopped",
        Mode::Failed => "failed",
    }
}

/// Raise the returned flag on Ctrl-C (a small signal thread).
fn ctrl_c_flag() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let f = flag.clone();
    std::thread::spawn(move || {
        let Ok(rt) = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
        else {
            return;
        };
        rt.block_on(async {
            if tokio::signal::ctrl_c().await.is_ok() {
                f.store(true, Ordering::SeqCst);
            }
        });
    });
    flag
}

/// Run the subcommand.
pub fn run(args: PcArgs) -> anyhow::Result<()> {
    // Everything that can be wrong with the input fails before connecting.
    let ep = endpoint(args.connect.as_deref(), args.serial.as_deref(), "--connect")?;
    if args.poll_ms == 0 {
        bail!("--poll-ms must be at least 1");
    }
    crate::files::check_out_dir(&args.out, "--out")?;
    let (scenario, name) = mission::load_scenario(args.scenario.as_deref(), None)?;
    let space = mission::plan_space(&scenario)?;
    let (planner, path) = mission::plan_path(&scenario, &space)?;
    let length: f64 = path.windows(2).map(|w| w[0].distance(w[1])).sum();
    let wpath = wire_path(&path)?;
    let wmap = wire_map(&scenario)?;
    let max_time = args
        .max_time
        .unwrap_or_else(|| mission::default_time_limit(length));
    if !(max_time.is_finite() && max_time > 0.0) {
        bail!("--max-time must be a positive number of seconds, got {max_time}");
    }
    let stop = ctrl_c_flag();
    match ep {
        Endpoint::Tcp(addr) => {
            let t = TcpTransport::connect(&addr)
                .with_context(|| format!("cannot connect to the robot at tcp://{addr}"))?;
            session(
                t,
                ArqConfig::tcp(args.protocol),
                &args,
                &scenario,
                &name,
                &planner,
                &path,
                &wpath,
                &wmap,
                max_time,
                stop,
            )
        }
        Endpoint::Serial(p) => {
            let t = SerialTransport::open(&p, args.baud)
                .with_context(|| format!("cannot open the serial port {p}"))?;
            session(
                t,
                ArqConfig::radio(args.protocol, args.baud),
                &args,
                &scenario,
                &name,
                &planner,
                &path,
                &wpath,
                &wmap,
                max_time,
                stop,
            )
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn session<T: Transport>(
    transport: T,
    cfg: ArqConfig,
    args: &PcArgs,
    scenario: &Scenario,
    name: &str,
    planner: &str,
    path: &[Vec2],
    wpath: &[WirePoint],
    wmap: &[MapObject],
    max_time: f64,
    stop: Arc<AtomicBool>,
) -> anyhow::Result<()> {
    // A PC that restarts against a robot that kept running must not reuse
    // the sequence numbers the robot remembers.
    let first_seq = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos() as u8);
    let mut client = Client::new(transport, cfg).with_first_seq(first_seq);
    client.set_stop_signal(stop.clone());
    let length: f64 = path.windows(2).map(|w| w[0].distance(w[1])).sum();
    if !args.quiet {
        println!(
            "{name}: {planner} path, {} way-points, {length:.2} m; downloading ({:?})",
            wpath.len(),
            args.protocol
        );
    }
    client.download_path(wpath).context("path download")?;
    client.download_map(wmap).context("map download")?;
    if !args.quiet {
        println!("path and map accepted; polling every {} ms", args.poll_ms);
        println!("     t/s      x/m      y/m   θ/deg  mode       K      S      V");
    }
    let goal = scenario.goal();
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
        if !args.quiet {
            match f.telemetry {
                Some(tm) => println!(
                    "{:8.1} {:8.3} {:8.3} {:7.1}  {:<8} {:5.2} {:6.1} {:6.1}",
                    f.t,
                    f.pos.x,
                    f.pos.y,
                    f.heading.unwrap_or(0.0).to_degrees(),
                    mode_name(tm.mode),
                    f64::from(tm.k_milli) / 1000.0,
                    f64::from(tm.s_centi) / 100.0,
                    f64::from(tm.v_centi) / 100.0
                ),
                None => println!("{:8.1} {:8.1} {:8.1}", f.t, f.pos.x, f.pos.y),
            }
        }
        match f.mode {
            Some(Mode::Arrived) => break "arrived".to_string(),
            Some(Mode::Failed) => break "the robot failed".to_string(),
            Some(Mode::Stopped) => break "the robot was stopped".to_string(),
            // v1 has no mode: arrived when the reported position (whole
            // decimetres) is at the goal.
            None if f.pos.distance(goal) <= 0.25 => break "arrived".to_string(),
            _ => {}
        }
        client.wait(Duration::from_millis(args.poll_ms))?;
    };
    if stop.load(Ordering::SeqCst) {
        client.stop().context("stop")?;
    }
    let stats = client.stats();
    let decoder = client.decoder_stats();
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create the output folder {}", args.out.display()))?;
    let stem = args.out.join(format!("pc_{}", file_stem(name)));
    let written =
        crate::figure::save_svg_and_png(&figure(scenario, path, &trail, &outcome), &stem)?;
    let end = trail.last().map(|f| f.pos);
    println!(
        "{name}: {outcome} after {:.1} s{}; link: {} requests, {} frames, {} retransmissions, {} damaged replies",
        trail.last().map_or(0.0, |f| f.t),
        end.map(|p| format!(" at ({:.2}, {:.2}), {:.2} m from the goal", p.x, p.y, p.distance(goal)))
            .unwrap_or_default(),
        stats.requests,
        stats.frames_sent,
        stats.retransmissions,
        decoder.corrupt
    );
    if !args.quiet {
        for p in &written {
            println!("  wrote {}", p.display());
        }
    }
    if outcome == "arrived" {
        Ok(())
    } else {
        bail!("the robot did not reach the goal: {outcome}")
    }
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
    crate::run_figure::draw(&crate::run_figure::RunDrawing {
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
        end: trail.last().map(|f| f.pos),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimetres_round_and_range_check() {
        assert_eq!(to_dm(1.04, "x").unwrap(), 10);
        assert_eq!(to_dm(-0.26, "x").unwrap(), -3);
        assert!(to_dm(4000.0, "x").is_err());
        assert!(to_dm(f64::NAN, "x").is_err());
    }

    #[test]
    fn path_points_merged_by_rounding_are_sent_once() {
        let p = [
            Vec2::new(1.0, 1.0),
            Vec2::new(1.02, 1.01),
            Vec2::new(2.0, 1.0),
        ];
        assert_eq!(
            wire_path(&p).unwrap(),
            vec![WirePoint::new(10, 10), WirePoint::new(20, 10)]
        );
    }

    #[test]
    fn endpoints_parse_and_reject() {
        assert!(
            matches!(endpoint(Some("tcp://127.0.0.1:7010"), None, "--connect"), Ok(Endpoint::Tcp(a)) if a == "127.0.0.1:7010")
        );
        assert!(endpoint(Some("udp://x:1"), None, "--connect").is_err());
        assert!(endpoint(Some("tcp://localhost"), None, "--connect").is_err());
        assert!(endpoint(None, None, "--connect").is_err());
    }
}
