//! `fuzzynav pc`: the PC side of the link, as the thesis's `start()` (the
//! client itself is `fuzzynav_station::pc`): plan, download path and map,
//! poll the robot every 200 ms and print its trail. Ctrl-C sends the stop
//! command at once, even mid-download.

use anyhow::bail;
use fuzzynav_link::Version;
use fuzzynav_station::pc::{mode_name, PcConfig, PcEvent, PcResult};
use fuzzynav_station::wire::endpoint;
use serde_json::json;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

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
    /// Print the result as one JSON object (outcome, time, end position,
    /// the trail as reported, link statistics, files written) and nothing
    /// else.
    #[arg(long, conflicts_with = "quiet")]
    pub json: bool,
    /// Which system: `thesis` (Warren's ε = 0.2 m, fixed margin, the
    /// thesis's truncating decimetres) or `fuzzynav`; default: the
    /// scenario's `[navigator] profile`, else fuzzynav. Give the robot
    /// daemon the same.
    #[arg(long, value_name = "thesis|fuzzynav")]
    pub profile: Option<fuzzynav_nav::Profile>,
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
    let config = PcConfig {
        endpoint: endpoint(args.connect.as_deref(), args.serial.as_deref(), "--connect")?,
        baud: args.baud,
        protocol: args.protocol,
        poll_ms: args.poll_ms,
        max_time: args.max_time,
        out: args.out.clone(),
    };
    if args.poll_ms == 0 {
        bail!("--poll-ms must be at least 1");
    }
    fuzzynav_figure::files::check_out_dir(&args.out, "--out")?;
    let (mut scenario, name) = fuzzynav_mission::load_scenario(args.scenario.as_deref(), None)?;
    if let Some(p) = args.profile {
        scenario.navigator.profile = p;
    }
    let quiet = args.quiet || args.json;
    let mut print = |e: PcEvent<'_>| {
        if quiet {
            return;
        }
        match e {
            PcEvent::Downloading {
                planner,
                waypoints,
                length,
            } => println!(
                "{name}: {planner} path, {waypoints} way-points, {length:.2} m; downloading ({:?})",
                args.protocol
            ),
            PcEvent::Accepted => {
                println!("path and map accepted; polling every {} ms", args.poll_ms);
                println!("     t/s      x/m      y/m   θ/deg  mode       K      S      V");
            }
            PcEvent::Fix(f) => match f.telemetry {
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
            },
        }
    };
    let r = fuzzynav_station::pc::run(&config, &scenario, &name, ctrl_c_flag(), &mut print)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&result_json(&name, &r))?);
    } else {
        print_result(&name, &r, args.quiet);
    }
    if r.arrived() {
        Ok(())
    } else {
        bail!("the robot did not reach the goal: {}", r.outcome)
    }
}

/// The result as JSON: what the text prints, and the trail.
fn result_json(name: &str, r: &PcResult) -> serde_json::Value {
    let end = r.trail.last();
    let trail: Vec<serde_json::Value> = r
        .trail
        .iter()
        .map(|f| {
            let mut v = json!({ "t_s": f.t, "x_m": f.pos.x, "y_m": f.pos.y });
            if let Some(h) = f.heading {
                v["heading_rad"] = json!(h);
            }
            if let Some(tm) = &f.telemetry {
                v["mode"] = json!(mode_name(tm.mode));
                v["k"] = json!(f64::from(tm.k_milli) / 1000.0);
                v["s"] = json!(f64::from(tm.s_centi) / 100.0);
                v["v"] = json!(f64::from(tm.v_centi) / 100.0);
            }
            v
        })
        .collect();
    json!({
        "scenario": name,
        "outcome": r.outcome,
        "arrived": r.arrived(),
        "time_s": end.map_or(0.0, |f| f.t),
        "end": end.map(|f| [f.pos.x, f.pos.y]),
        "goal": [r.goal.x, r.goal.y],
        "goal_error_m": end.map(|f| f.pos.distance(r.goal)),
        "link": {
            "requests": r.stats.requests,
            "frames_sent": r.stats.frames_sent,
            "retransmissions": r.stats.retransmissions,
            "timeouts": r.stats.timeouts,
            "damaged_replies": r.damaged
        },
        "trail": trail,
        "written": r.written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>()
    })
}

/// The result as the one line (and the files written unless `quiet`).
fn print_result(name: &str, r: &PcResult, quiet: bool) {
    let end = r.trail.last().map(|f| f.pos);
    println!(
        "{name}: {} after {:.1} s{}; link: {} requests, {} frames, {} retransmissions, {} damaged replies",
        r.outcome,
        r.trail.last().map_or(0.0, |f| f.t),
        end.map(|p| format!(" at ({:.2}, {:.2}), {:.2} m from the goal", p.x, p.y, p.distance(r.goal)))
            .unwrap_or_default(),
        r.stats.requests,
        r.stats.frames_sent,
        r.stats.retransmissions,
        r.damaged
    );
    if !quiet {
        for p in &r.written {
            println!("  wrote {}", p.display());
        }
    }
}
