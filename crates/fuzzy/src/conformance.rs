//! Where the external conformance data lives, for this crate's tests and
//! benchmarks (one definition instead of a copy in every test file).
//!
//! Not part of the engine's API: hidden from the docs, and it may change.

use std::path::{Path, PathBuf};

/// The environment variable `.ci/run` and `scripts/test` set.
pub const ENV: &str = "FUZZYNAV_CONFORMANCE";

/// The conformance folder: `$FUZZYNAV_CONFORMANCE`, else `shared/conformance`
/// beside the workspace.
pub fn root() -> PathBuf {
    std::env::var_os(ENV).map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/conformance"
        ))
    })
}

/// `root()/sub`, or a message saying it is missing and how to point at it.
/// Tests fail on the message, never skip.
pub fn folder(sub: &str) -> Result<PathBuf, String> {
    let dir = root().join(sub);
    if dir.is_dir() {
        Ok(dir)
    } else {
        Err(format!(
            "conformance data missing: {} does not exist (set {ENV} to the folder holding {sub}/)",
            dir.display()
        ))
    }
}

/// Every file under `dir` (recursively) whose extension is `ext`, sorted.
pub fn files(dir: &Path, ext: &str) -> std::io::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()?;
    entries.sort();
    for p in entries {
        if p.is_dir() {
            out.extend(files(&p, ext)?);
        } else if p.extension().is_some_and(|e| e == ext) {
            out.push(p);
        }
    }
    Ok(out)
}
