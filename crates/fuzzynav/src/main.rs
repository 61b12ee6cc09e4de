//! `fuzzynav`: the command-line front end.
//!
//! A thin layer: it parses arguments, calls the library crates and prints.
//! Each subcommand lives in its own module under `cmd/`; what a subcommand
//! does lives in a library (`fuzzynav-mission`, `fuzzynav-station`,
//! `fuzzynav-gui`, `fuzzynav-figure`, …), so other front ends can do it too.

mod cmd;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

/// Fuzzy-logic mobile-robot navigation (Hunt 1998, and beyond).
#[derive(Parser)]
#[command(name = "fuzzynav", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Fuzzy engines: evaluate, check against datasets, convert, plot.
    #[command(subcommand)]
    Fuzzy(cmd::fuzzy::FuzzyCommand),
    /// Validate a scenario file and print a summary.
    Check(cmd::scenario::CheckArgs),
    /// Draw a scenario (SVG, or PNG from the extension).
    Draw(cmd::scenario::DrawArgs),
    /// Plan a path on a scenario's known map.
    Plan(cmd::plan::PlanArgs),
    /// Benchmarks and conformance runs.
    #[command(subcommand)]
    Bench(cmd::bench::BenchCommand),
    /// Plan, then drive the simulated robot to the goal (the main job).
    Run(cmd::run::RunArgs),
    /// Many random scenes, run in parallel, with statistics.
    Campaign(cmd::campaign::CampaignArgs),
    /// Run the thesis experiments (figs. 23–32) and write their figures.
    Figures(cmd::figures::FiguresArgs),
    /// The thesis experiments with both profiles over many seeds: the
    /// reproduction table of docs/pilot.md.
    Reproduce(cmd::figures::ReproduceArgs),
    /// The robot side: a daemon that takes paths over the link.
    Robot(cmd::robot::RobotArgs),
    /// The PC side: plan, download to a robot, track it.
    Pc(cmd::pc::PcArgs),
    /// The browser GUI: map editing, planning, live tracking.
    Gui(cmd::gui::GuiArgs),
}

/// Let every number option take a negative value (`--scale -5`), so the
/// subcommand says why it is wrong instead of clap calling it an unknown
/// argument.
fn negative_numbers(cmd: clap::Command) -> clap::Command {
    cmd.allow_negative_numbers(true)
        .mut_subcommands(negative_numbers)
}

/// The error and its causes on one line, each cause once: a library error
/// that already prints its cause in its message (thiserror's `{source}`)
/// would otherwise show it twice.
pub(crate) fn one_line(err: &anyhow::Error) -> String {
    let mut msg = err.to_string();
    for cause in err.chain().skip(1) {
        let c = cause.to_string();
        if !msg.contains(&c) {
            msg.push_str(": ");
            msg.push_str(&c);
        }
    }
    msg
}

/// `fuzzynav bench … | head` should end quietly when `head` has read
/// enough, as Unix tools do, instead of panicking in `println!`: restore
/// the default SIGPIPE action, which Rust's runtime sets to "ignore". Only
/// for the commands that print and end; the robot, PC and GUI programs keep
/// ignoring it, so a peer that goes away is an error they report, not a
/// silent death.
fn quiet_broken_pipe() {
    #[cfg(unix)]
    // SAFETY: called once at start-up, before any thread exists; SIG_DFL is
    // a valid disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() {
    let matches = negative_numbers(Cli::command()).get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    if !matches!(
        cli.command,
        Command::Robot(_) | Command::Pc(_) | Command::Gui(_)
    ) {
        quiet_broken_pipe();
    }
    let result = match cli.command {
        Command::Fuzzy(c) => cmd::fuzzy::run(c),
        Command::Check(a) => cmd::scenario::check(a),
        Command::Draw(a) => cmd::scenario::draw(a),
        Command::Plan(a) => cmd::plan::run(a),
        Command::Bench(c) => cmd::bench::run(c),
        Command::Run(a) => cmd::run::run(a),
        Command::Campaign(a) => cmd::campaign::run(a),
        Command::Figures(a) => cmd::figures::run(a),
        Command::Reproduce(a) => cmd::figures::reproduce(a),
        Command::Robot(a) => cmd::robot::run(a),
        Command::Pc(a) => cmd::pc::run(a),
        Command::Gui(a) => cmd::gui::run(a),
    };
    if let Err(err) = result {
        eprintln!("error: {}", one_line(&err));
        std::process::exit(1);
    }
}
