//! `fuzzynav gui`: serve the browser GUI (see `docs/gui.md`).

use fuzzynav_gui::Notice;
use std::io::Write;
use std::net::SocketAddr;
use std::path::PathBuf;

/// Arguments of this subcommand.
#[derive(clap::Args)]
pub struct GuiArgs {
    /// Scenario to open (default: the default scenario in `scenarios/`).
    pub scenario: Option<PathBuf>,
    /// Address to serve on. Anything but loopback needs --allow-remote.
    #[arg(long, default_value = "127.0.0.1:8080")]
    pub bind: SocketAddr,
    /// Drive a robot daemon over the link instead of the built-in simulator.
    #[arg(long, value_name = "tcp://HOST:PORT")]
    pub robot: Option<String>,
    /// Allow a non-loopback --bind; the page then needs an access token.
    #[arg(long)]
    pub allow_remote: bool,
    /// Folder with tracing.fcl, avoidance.fcl and weight.fcl to use instead
    /// of the built-in thesis controllers.
    #[arg(long, value_name = "DIR")]
    pub controller: Option<PathBuf>,
}

/// Run the subcommand.
pub fn run(args: GuiArgs) -> anyhow::Result<()> {
    let config = fuzzynav_gui::GuiConfig {
        scenario: args.scenario,
        bind: args.bind,
        robot: args.robot,
        allow_remote: args.allow_remote,
        controller: args.controller,
    };
    fuzzynav_gui::serve(config, &mut |notice| match notice {
        Notice::Info(line) => {
            println!("fuzzynav gui: {line}");
            std::io::stdout().flush().ok();
        }
        Notice::Warning(line) => eprintln!("warning: {line}"),
    })
}
