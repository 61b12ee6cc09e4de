//! The browser GUI server: the thesis's PC program (map entry, planning,
//! path display with its length, the robot's trail) as a web page.
//!
//! Owns the HTTP server, the websocket hub and protocol, authentication and
//! the embedded page (`web/` in the repository). It drives robots through
//! `fuzzynav-mission` (simulated) or `fuzzynav-link` (a robot daemon) and
//! draws with `fuzzynav-figure`; it must never depend on the command line.
//!
//! **Design decision:** one server holds one robot and one scene, and every
//! open page is a view of it; pages send requests over a websocket and the
//! server broadcasts what happened. So two tabs always agree, and a slow
//! page can never hold up the robot (see [`hub`]). The page itself is
//! plain HTML, CSS and JavaScript embedded in the binary ([`assets`]).
//!
//! - [`protocol`]: every websocket message and its validation.
//! - [`auth`]: loopback rule, access token, origin check.
//! - [`hub`]: the shared robot, run thread and broadcast.
//! - [`scene`]: the page's scene to and from scenario TOML.
//! - [`backend`]: what the server needs from the rest of fuzzynav.
//! - [`engine`]: that, implemented with the world, plan, sim and nav crates.
//! - [`drive`]: the simulated robot behind "Run".
//! - [`link`]: a robot daemon over the link (`--robot tcp://HOST:PORT`).
//! - [`fuzzyview`]: membership functions and control surfaces for the page.
//! - [`server`]: HTTP routes and the per-page websocket loop.
//! - [`limits`]: connection cap, header, idle and send timeouts.
//! - [`run`]: binding and serving ([`serve`]).
//!
//! ```no_run
//! use fuzzynav_gui::{serve, GuiConfig, Notice};
//! let config = GuiConfig {
//!     scenario: None,
//!     bind: "127.0.0.1:8080".parse().unwrap(),
//!     robot: None,
//!     allow_remote: false,
//!     controller: None,
//! };
//! serve(config, &mut |n: Notice| println!("{n:?}"))?;
//! # Ok::<(), anyhow::Error>(())
//! ```

#![deny(missing_docs)]

pub mod assets;
pub mod auth;
pub mod backend;
pub mod drive;
pub mod engine;
pub mod fuzzyview;
pub mod hub;
pub mod limits;
pub mod link;
pub mod protocol;
pub mod run;
pub mod scene;
pub mod server;

#[cfg(test)]
mod hardening_tests;

pub use run::{serve, GuiConfig, Notice};
