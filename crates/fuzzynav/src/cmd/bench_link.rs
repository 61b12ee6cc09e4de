//! `fuzzynav bench link`: throughput of protocols v1 and v2 over the
//! simulated 1200 bit/s radio, against the channel's theoretical limit.
//!
//! Each cell downloads `--messages` paths of a given size from a PC client
//! to a robot responder over a [`SimRadio`] (virtual clock, seeded noise),
//! and reports the goodput: payload bits of the requests the PC saw
//! acknowledged, per second of simulated time. The limit is what an 8N1
//! line can carry at all: 8 data bits in every 10 line bits, 960 bit/s at
//! 1200 bit/s. The robot also counts what it executed: payloads that differ
//! from anything sent (corrupt frames accepted) and repeats (duplicates
//! executed).

use anyhow::Context;
use fuzzynav_link::transport::{RadioConfig, SimRadio};
use fuzzynav_link::{ArqConfig, Client, Message, Responder, Transport, Version, WirePoint};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashSet;
use std::thread;
use std::time::Duration;

/// Arguments of `bench link`.
#[derive(clap::Args)]
pub struct LinkArgs {
    /// Messages per cell.
    #[arg(long, default_value_t = 30)]
    pub messages: usize,
    /// Seed of the radio noise and of the paths.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Line rate, bit/s.
    #[arg(long, default_value_t = 1200)]
    pub bit_rate: u32,
    /// Print one JSON object (the settings and one entry per cell)
    /// instead of the Markdown table.
    #[arg(long)]
    pub json: bool,
}

struct Cell {
    goodput: f64,
    completed: usize,
    failed: usize,
    corrupt_accepted: usize,
    duplicates: usize,
}

/// A random path both protocols can carry: non-negative coordinates (the
/// thesis's robot stores them unsigned).
fn path_of(points: usize, rng: &mut ChaCha8Rng) -> Vec<WirePoint> {
    (0..points)
        .map(|i| WirePoint::new(i as i16, rng.gen_range(0..1000)))
        .collect()
}

fn measure(
    version: Version,
    fragment: usize,
    radio: RadioConfig,
    points: usize,
    messages: usize,
    seed: u64,
) -> anyhow::Result<Cell> {
    let (mut pc_end, mut robot_end) = SimRadio::pair(radio, seed);
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ points as u64);
    let plan: Vec<Message> = (0..messages)
        .map(|_| Message::DownloadPath(path_of(points, &mut rng)))
        .collect();
    let sent: HashSet<Message> = plan.iter().cloned().collect();
    let payload_bits = (points * 4 * 8) as f64;

    let robot = thread::spawn(move || {
        let mut r = Responder::new(version, 8192);
        let mut executed = Vec::new();
        let mut buf = vec![0u8; 4096];
        let mut out = Vec::new();
        while let Ok(n) = robot_end.recv(&mut buf, Duration::from_secs(3600)) {
            r.handle(&buf[..n], &mut out, &mut |m| {
                executed.push(m);
                Message::Ack
            });
            if !out.is_empty() && robot_end.send(&out).is_err() {
                break;
            }
            out.clear();
        }
        executed
    });
    let mut cfg = ArqConfig::radio(version, radio.bit_rate);
    cfg.fragment = fragment;
    let mut client = Client::new(&mut pc_end, cfg);
    let (mut completed, mut failed) = (0, 0);
    for m in &plan {
        match client.request(m) {
            Ok(Message::Ack) => completed += 1,
            _ => failed += 1,
        }
    }
    let elapsed = client.now().as_secs_f64();
    drop(client);
    drop(pc_end);
    let executed = robot
        .join()
        .map_err(|_| anyhow::anyhow!("robot thread panicked"))?;
    let corrupt_accepted = executed.iter().filter(|m| !sent.contains(*m)).count();
    let unique: HashSet<&Message> = executed.iter().filter(|m| sent.contains(*m)).collect();
    let duplicates = executed.len() - corrupt_accepted - unique.len();
    Ok(Cell {
        goodput: completed as f64 * payload_bits / elapsed.max(1e-9),
        completed,
        failed,
        corrupt_accepted,
        duplicates,
    })
}

/// Run `bench link` and print a Markdown table (or JSON).
pub fn run_link(a: LinkArgs) -> anyhow::Result<()> {
    anyhow::ensure!(a.messages > 0, "--messages must be at least 1");
    anyhow::ensure!(a.bit_rate > 0, "--bit-rate must be positive");
    let limit = f64::from(a.bit_rate) * 0.8;
    let channels = [
        ("clean", 0.0, 0.0),
        ("BER 1e-4", 1e-4, 0.0),
        ("BER 1e-3, 10 % loss", 1e-3, 0.10),
    ];
    let protocols = [
        ("v1", Version::V1, 1024),
        ("v2, 32 B fragments", Version::V2, 32),
        ("v2, 64 B fragments", Version::V2, 64),
        ("v2, 256 B fragments", Version::V2, 256),
    ];
    if !a.json {
        println!(
            "Goodput over a simulated {} bit/s 8N1 radio (limit {limit:.0} bit/s of payload), \
             {} path downloads per cell, seed {}.",
            a.bit_rate, a.messages, a.seed
        );
        println!();
        println!("| channel | payload | protocol | goodput bit/s | % of limit | done/failed | corrupt accepted | duplicates executed |");
        println!("|---|---|---|---|---|---|---|---|");
    }
    let mut cells = Vec::new();
    for (cname, ber, loss) in channels {
        // Up to the thesis's MAXPATHLEN, the longest path v1 carries.
        for points in [16usize, 64, fuzzynav_link::v1::MAX_PATH_POINTS] {
            for (pname, version, fragment) in protocols {
                let radio = RadioConfig {
                    bit_rate: a.bit_rate,
                    bit_error_rate: ber,
                    frame_loss: loss,
                    ..RadioConfig::default()
                };
                let c = measure(version, fragment, radio, points, a.messages, a.seed)
                    .with_context(|| format!("{cname}, {pname}"))?;
                if a.json {
                    cells.push(serde_json::json!({
                        "channel": cname,
                        "bit_error_rate": ber,
                        "frame_loss": loss,
                        "payload_bytes": points * 4,
                        "protocol": pname,
                        "goodput_bit_s": c.goodput,
                        "fraction_of_limit": c.goodput / limit,
                        "completed": c.completed,
                        "failed": c.failed,
                        "corrupt_accepted": c.corrupt_accepted,
                        "duplicates_executed": c.duplicates
                    }));
                    continue;
                }
                println!(
                    "| {cname} | {} B | {pname} | {:.0} | {:.1} | {}/{} | {} | {} |",
                    points * 4,
                    c.goodput,
                    100.0 * c.goodput / limit,
                    c.completed,
                    c.failed,
                    c.corrupt_accepted,
                    c.duplicates
                );
            }
        }
    }
    if a.json {
        let v = serde_json::json!({
            "bit_rate": a.bit_rate,
            "limit_bit_s": limit,
            "messages_per_cell": a.messages,
            "seed": a.seed,
            "cells": cells
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    }
    Ok(())
}
