//! Runs stay the same, bit for bit: the trajectory CSV of every scenario in
//! `scenarios/` and the per-scene results of a 300-scene campaign are
//! compared with digests committed in `tests/digests.txt`.
//!
//! A change that alters behaviour on purpose regenerates them with
//! `FUZZYNAV_BLESS=1 cargo test -p fuzzynav-mission --test bit_for_bit`,
//! and the commit says why the runs changed.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use fuzzynav_mission::campaign::Campaign;
use fuzzynav_mission::{load_pilot, write_trajectory, Mission, MissionOptions};
use fuzzynav_world::Scenario;
use sha2::{Digest, Sha256};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn digest_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/digests.txt")
}

fn hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The digest of each scenario's trajectory CSV, as `fuzzynav run FILE`
/// writes it.
fn scenario_digests(out: &mut BTreeMap<String, String>) {
    let dir = std::env::temp_dir().join(format!("fuzzynav-bit-for-bit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 10, "scenarios/ holds {} files", files.len());
    for f in files {
        let scenario = Scenario::load(&f).unwrap();
        let mut m = Mission::new(
            &scenario,
            &scenario.name,
            load_pilot(None).unwrap(),
            MissionOptions::default(),
        )
        .unwrap();
        m.run_to_end(|_| {}).unwrap();
        let csv = dir.join("trajectory.csv");
        write_trajectory(m.rows(), &csv).unwrap();
        let name = f.file_stem().unwrap().to_string_lossy().into_owned();
        out.insert(
            format!("scenario {name}"),
            hex(&std::fs::read(&csv).unwrap()),
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The digest of a 300-scene campaign's per-scene results (every field of
/// every scene, as JSON lines in scene order).
fn campaign_digest(out: &mut BTreeMap<String, String>) {
    let c = Campaign::new(1, 300);
    let report = c.run(|_| {}).unwrap();
    let results = c.run_range(0..300, |_| {});
    assert_eq!(results.len(), 300);
    assert_eq!(
        results.iter().filter(|r| r.reached).count() as u64,
        report.reached
    );
    let lines: String = results
        .iter()
        .map(|r| serde_json::to_string(r).unwrap() + "\n")
        .collect();
    out.insert("campaign seed 1, 300 scenes".into(), hex(lines.as_bytes()));
}

fn parse(text: &str) -> BTreeMap<String, String> {
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .filter_map(|l| l.rsplit_once(' '))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

#[test]
fn runs_are_the_same_bit_for_bit() {
    let mut now = BTreeMap::new();
    scenario_digests(&mut now);
    campaign_digest(&mut now);
    if std::env::var_os("FUZZYNAV_BLESS").is_some() {
        let mut text = String::from(
            "# SHA-256 of trajectory CSVs and campaign results (tests/bit_for_bit.rs).\n\
             # Regenerate only on purpose: FUZZYNAV_BLESS=1 cargo test -p fuzzynav-mission --test bit_for_bit\n",
        );
        for (k, v) in &now {
            text += &format!("{k} {v}\n");
        }
        std::fs::write(digest_file(), text).unwrap();
        return;
    }
    let committed = parse(&std::fs::read_to_string(digest_file()).expect("tests/digests.txt"));
    let mut changed = Vec::new();
    for (k, v) in &now {
        match committed.get(k) {
            Some(c) if c == v => {}
            Some(_) => changed.push(format!("{k}: changed")),
            None => changed.push(format!("{k}: no committed digest")),
        }
    }
    for k in committed.keys().filter(|k| !now.contains_key(*k)) {
        changed.push(format!("{k}: committed but no longer produced"));
    }
    assert!(
        changed.is_empty(),
        "runs differ from the committed digests (if on purpose, regenerate with FUZZYNAV_BLESS=1):\n  {}",
        changed.join("\n  ")
    );
}
