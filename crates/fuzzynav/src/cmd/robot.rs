//! `fuzzynav robot`: the robot side of the link, as the thesis's robot
//! `main()` (the daemon itself is `fuzzynav_station::robot`).
//!
//! The robot is the simulated Tag robot in the world of `--scenario` (its
//! unmapped obstacles included: the robot meets them with its sonars). Its
//! clock runs in real time, or `--speed` times faster. It listens on the
//! loopback interface unless `--allow-remote` is given.

use fuzzynav_link::Version;
use fuzzynav_station::daemon::seconds;
use fuzzynav_station::robot::{check_speed, serve, DaemonConfig, Robot};
use fuzzynav_station::wire::endpoint;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of this subcommand.
#[derive(clap::Args)]
pub struct RobotArgs {
    /// Address to listen on, `tcp://HOST:PORT` (default
    /// tcp://127.0.0.1:7010; port 0 picks a free port, printed at start).
    #[arg(long, value_name = "tcp://HOST:PORT", conflicts_with = "serial")]
    pub listen: Option<String>,
    /// Serial port of the robot's radio modem instead of TCP.
    #[arg(long, value_name = "PATH")]
    pub serial: Option<String>,
    /// Serial line rate, bit/s (the thesis's radio: 1200).
    #[arg(long, default_value_t = 1200)]
    pub baud: u32,
    /// Accept connections on an address other than loopback.
    #[arg(long)]
    pub allow_remote: bool,
    /// The world the simulated robot lives in (default: the built-in
    /// scenario of `fuzzynav run`).
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// Run the robot's clock this many times faster than real time.
    #[arg(long, default_value_t = 1.0)]
    pub speed: f64,
    /// Protocol version: v2 (default) or the thesis's v1.
    #[arg(long, default_value = "v2")]
    pub protocol: Version,
    /// Folder with tracing.fcl, avoidance.fcl and weight.fcl instead of the
    /// built-in thesis controllers.
    #[arg(long, value_name = "DIR")]
    pub controller: Option<PathBuf>,
    /// Simulator seed (default: the scenario's own).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Exit when the first PC that sent a request disconnects (TCP) or, on
    /// a serial port, once a mission has ended and the line has been quiet
    /// for 5 s.
    #[arg(long)]
    pub once: bool,
    /// Close a TCP connection that sends nothing for this many seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = 10.0)]
    pub idle_timeout: f64,
    /// Stop the motors when the controlling PC has been silent this many
    /// seconds while the robot drives (link-loss watchdog).
    #[arg(long, value_name = "SECONDS", default_value_t = 3.0)]
    pub watchdog: f64,
    /// Which system drives the robot: `thesis` or `fuzzynav`; default:
    /// the scenario's `[navigator] profile`, else fuzzynav.
    #[arg(long, value_name = "thesis|fuzzynav")]
    pub profile: Option<fuzzynav_nav::Profile>,
}

/// Run the subcommand.
pub fn run(args: RobotArgs) -> anyhow::Result<()> {
    check_speed(args.speed)?;
    let listen = match (&args.listen, &args.serial) {
        (None, None) => Some("tcp://127.0.0.1:7010".to_string()),
        (l, _) => l.clone(),
    };
    let config = DaemonConfig {
        baud: args.baud,
        allow_remote: args.allow_remote,
        speed: args.speed,
        protocol: args.protocol,
        once: args.once,
        idle_timeout: seconds(args.idle_timeout, "--idle-timeout")?,
        watchdog: seconds(args.watchdog, "--watchdog")?,
        ..DaemonConfig::new(endpoint(
            listen.as_deref(),
            args.serial.as_deref(),
            "--listen",
        )?)
    };
    let (mut scenario, name) = fuzzynav_mission::load_scenario(args.scenario.as_deref(), None)?;
    if let Some(p) = args.profile {
        scenario.navigator.profile = p;
    }
    let robot = Robot::new(scenario, args.controller.clone(), args.seed, true)?;
    serve(robot, &name, &config, &mut |line| {
        println!("{line}");
        std::io::stdout().flush().ok();
    })
}
