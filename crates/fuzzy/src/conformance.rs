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
    std::env::var_os(ENV)
        .map(PathBuf::from)
        .unwrap_or_else(default_root)
}

/// Where the data is looked for when [`ENV`] is unset.
pub fn default_root() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/conformance"
    ))
}

/// What a test does about the data in `sub`.
#[derive(Debug, PartialEq)]
pub enum Lookup {
    /// The folder exists: run.
    Found(PathBuf),
    /// Absent and not required (the variable unset): skip, with this note.
    Skip(String),
    /// Absent although the variable names where it should be: fail.
    Fail(String),
}

/// The decision [`for_test`] makes, from the variable's value (`None`:
/// unset) and the default folder: the policy in one pure function, so a
/// test can hold it on a fresh clone's situation without changing the
/// process's environment.
pub fn lookup(variable: Option<PathBuf>, default: PathBuf, sub: &str) -> Lookup {
    let required = variable.is_some();
    let dir = variable.unwrap_or(default).join(sub);
    if dir.is_dir() {
        Lookup::Found(dir)
    } else if required {
        Lookup::Fail(format!(
            "conformance data missing: {} does not exist ({ENV} names the folder that must hold {sub}/)",
            dir.display()
        ))
    } else {
        Lookup::Skip(format!(
            "skipped: set {ENV} to the folder holding {sub}/ (looked in {})",
            dir.display()
        ))
    }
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
    match lookup(
        std::env::var_os(ENV).map(PathBuf::from),
        default_root(),
        sub,
    ) {
        Lookup::Found(dir) => Some(dir),
        Lookup::Fail(e) => panic!("{e}"),
        Lookup::Skip(note) => {
            eprintln!("{note}");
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh clone: the variable unset and no folder beside the
    /// workspace — tests skip with one line naming the variable; with the
    /// variable set to a folder without the data they fail; with the data
    /// they run.
    #[test]
    fn skip_when_unset_and_absent_fail_when_set_and_absent() {
        let nowhere = std::env::temp_dir().join("fuzzynav-no-such-conformance-folder");
        match lookup(None, nowhere.clone(), "fuzzylite") {
            Lookup::Skip(note) => {
                assert!(
                    note.starts_with("skipped: set FUZZYNAV_CONFORMANCE"),
                    "{note}"
                );
                assert_eq!(note.lines().count(), 1);
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            lookup(Some(nowhere.clone()), PathBuf::from("/"), "fuzzylite"),
            Lookup::Fail(_)
        ));
        let here =
            std::env::temp_dir().join(format!("fuzzynav-conformance-{}", std::process::id()));
        std::fs::create_dir_all(here.join("fuzzylite")).unwrap();
        assert_eq!(
            lookup(None, here.clone(), "fuzzylite"),
            Lookup::Found(here.join("fuzzylite"))
        );
        assert_eq!(
            lookup(Some(here.clone()), nowhere, "fuzzylite"),
            Lookup::Found(here.join("fuzzylite"))
        );
        std::fs::remove_dir_all(here).unwrap();
    }
}
