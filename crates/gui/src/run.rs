//! Serving the GUI: check the arguments, bind, say where the page is, serve
//! until Ctrl-C.

use crate::auth::Access;
use crate::engine::Engine;
use crate::hub::Hub;
use crate::limits::{GuardedListener, Limits};
use crate::server::{router, App};
use anyhow::Context;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;

/// What the GUI serves and how.
#[derive(Debug, Clone)]
pub struct GuiConfig {
    /// Scenario to open (default: the built-in one of `fuzzynav run`).
    pub scenario: Option<PathBuf>,
    /// Address to serve on. Anything but loopback needs `allow_remote`.
    pub bind: SocketAddr,
    /// Drive a robot daemon over the link (`tcp://HOST:PORT`) instead of
    /// the built-in simulator.
    pub robot: Option<String>,
    /// Allow a non-loopback bind; the page then needs an access token.
    pub allow_remote: bool,
    /// Folder with tracing.fcl, avoidance.fcl and weight.fcl instead of the
    /// built-in thesis controllers.
    pub controller: Option<PathBuf>,
}

/// A line for the person who started the server.
#[derive(Debug, Clone, PartialEq)]
pub enum Notice {
    /// Where the page is, what is open, that it stopped.
    Info(String),
    /// Something the person must know (served beyond this machine).
    Warning(String),
}

/// Check everything, bind, tell `say` where the page is, and serve until
/// Ctrl-C (which stops a driving robot first).
pub fn serve(args: GuiConfig, say: &mut (dyn FnMut(Notice) + Send)) -> anyhow::Result<()> {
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
        let limits = Limits::default();
        let listener = crate::limits::bind(args.bind, &limits)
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
            say(Notice::Warning(format!(
                "serving on {addr}, reachable from other machines; \
                 anyone with the URL below (it holds the access token) can drive the robot"
            )));
        }
        say(Notice::Info(format!("scenario \"{}\"", scene.name)));
        say(Notice::Info(format!("open {url}")));
        if addr.ip().is_unspecified() {
            say(Notice::Info(format!(
                "(listening on every interface: from another machine use this \
                 machine's address instead of {})",
                shown.ip()
            )));
        }
        let hub = Hub::new(Arc::new(engine), scene);
        let app = App {
            hub: hub.clone(),
            access: Arc::new(access),
            limits,
        };
        tokio::select! {
            served = axum::serve(GuardedListener::new(listener, limits), router(app)) => {
                served.context("server failed")
            }
            _ = tokio::signal::ctrl_c() => {
                // Never leave a robot driving: stop it and let the run
                // thread send its motors-off before exiting.
                if hub.stop() {
                    let t0 = std::time::Instant::now();
                    while hub.running() && t0.elapsed() < std::time::Duration::from_secs(3) {
                        tokio::time::sleep(std::time::Duration::from_millis(20)).await;
                    }
                }
                say(Notice::Info("stopped".into()));
                Ok(())
            }
        }
    })
}
