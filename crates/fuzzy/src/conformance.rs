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

/// Whether missing data fails a test: when [`ENV`] names the folder
/// explicitly (`.ci/run` does), the data is required; without it (a clone
/// with nothing beside it) tests that need the data skip with a note.
pub fn required() -> bool {
    std::env::var_os(ENV).is_some()
}

/// `root()/sub` for a test: `Some` when it exists; `None` (after a note on
/// stderr) when it does not and the data is not [`required`]; a panic
/// naming the folder when it is required.
pub fn for_test(sub: &str) -> Option<PathBuf> {
    match folder(sub) {
        Ok(dir) => Some(dir),
        Err(e) if required() => panic!("{e}"),
        Err(e) => {
            eprintln!("skipped: {e}");
            None
        }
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
