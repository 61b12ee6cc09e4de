//! `fuzzynav gui`: serve the browser GUI (see `docs/gui.md`).

use crate::gui::auth::Access;
use crate::gui::engine::Engine;
use crate::gui::hub::Hub;
use crate::gui::server::{router, App};
use anyhow::Context;
use std::io::Write;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;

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

/// Run the subcommand: check everything, bind, print the URL, serve.
pub fn run(args: GuiArgs) -> anyhow::Result<()> {
    let access = Access::for_bind(args.bind, args.allow_remote)?;
    let (mut engine, scene) = Engine::open(args.scenario.clone(), args.controller.as_deref())?;
    if let Some(robot) = &args.robot {
        engine = engine.with_robot(robot)?;
    }
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .context("cannot start the async runtime")?;
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::bind(args.bind)
            .await
            .with_context(|| format!("cannot listen on {}", args.bind))?;
        let addr = listener.local_addr()?;
        // 0.0.0.0 / [::] are not addresses a browser can open: show this
        // machine's loopback name, and say that any of its addresses works.
        let shown = if addr.ip().is_unspecified() {
            SocketAddr::new(std::net::Ipv4Addr::LOCALHOST.into(), addr.port())
        } else {
            addr
        };
        let url = match &access.token {
            Some(t) => format!("http://{shown}/?token={t}"),
            None => format!("http://{shown}/"),
        };
        if !access.loopback {
            eprintln!(
                "warning: serving on {addr}, reachable from other machines; \
                 anyone with the URL below (it holds the access token) can drive the robot"
            );
        }
        println!("fuzzynav gui: scenario \"{}\"", scene.name);
        println!("fuzzynav gui: open {url}");
        if addr.ip().is_unspecified() {
            println!(
                "fuzzynav gui: (listening on every interface: from another machine use this \
                 machine's address instead of {})",
                shown.ip()
            );
        }
        std::io::stdout().flush().ok();
        let hub = Hub::new(Arc::new(engine), scene);
        let app = App {
            hub: hub.clone(),
            access: Arc::new(access),
        };
        tokio::select! {
            served = axum::serve(listener, router(app)) => served.context("server failed"),
            _ = tokio::signal::ctrl_c() => {
                // Never leave a robot driving: stop it and let the run
                // thread send its motors-off before exiting.
                if hub.stop() {
                    let t0 = std::time::Instant::now();
                    while hub.running() && t0.elapsed() < std::time::Duration::from_secs(3) {
                        tokio::time::sleep(std::time::Duration::from_millis(20)).await;
                    }
                }
                println!("fuzzynav gui: stopped");
                Ok(())
            }
        }
    })
}
