//! Reading input files and checking output places, with one kind of
//! message for every subcommand: what is wrong and where, found before any
//! work is done or anything is written.

use anyhow::bail;
use std::path::{Component, Path};

/// The text of `path` (a `what`: "engine", "dataset", …). A folder, a
/// missing file or a file that is not UTF-8 text is one clear error; for
/// binary data it says where the first byte that is not text lies.
pub fn read_text(path: &Path, what: &str) -> anyhow::Result<String> {
    if path.is_dir() {
        bail!(
            "cannot read {what} {}: it is a folder, not a file",
            path.display()
        );
    }
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) => bail!("cannot read {what} {}: {e}", path.display()),
    };
    String::from_utf8(bytes).or_else(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let before = String::from_utf8_lossy(&bytes[..at]);
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        bail!(
            "{}:{line}:{column}: not a text file: byte {} at offset {at} is not UTF-8",
            path.display(),
            bytes.get(at).map_or("?".into(), |b| format!("0x{b:02x}"))
        )
    })
}

/// The nearest part of `path` (itself included) that exists.
fn existing_ancestor(path: &Path) -> Option<&Path> {
    path.ancestors()
        .find(|a| !a.as_os_str().is_empty() && a.exists())
}

/// Check, before any work, that `dir` is a folder outputs can go into: it
/// is one, or it can be made (no part of it is a file).
pub fn check_out_dir(dir: &Path, flag: &str) -> anyhow::Result<()> {
    if dir.as_os_str().is_empty() {
        bail!("{flag}: empty folder name");
    }
    if dir.exists() && !dir.is_dir() {
        bail!(
            "{flag} {}: a file of that name exists; give a folder",
            dir.display()
        );
    }
    check_parents(dir, dir, flag)
}

/// Check, before any work, that a file can be written at `path`: it is
/// not a folder and the folder it goes in is, or can be made.
pub fn check_out_file(path: &Path, flag: &str) -> anyhow::Result<()> {
    if path.is_dir() {
        bail!(
            "{flag} {}: that is a folder; give a file name",
            path.display()
        );
    }
    if matches!(
        path.components().next_back(),
        Some(Component::ParentDir) | None
    ) {
        bail!("{flag} {}: not a file name", path.display());
    }
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => check_parents(path, p, flag),
        _ => Ok(()),
    }
}

fn check_parents(target: &Path, dir: &Path, flag: &str) -> anyhow::Result<()> {
    if let Some(a) = existing_ancestor(dir) {
        if !a.is_dir() {
            bail!(
                "{flag} {}: {} is a file, not a folder",
                target.display(),
                a.display()
            );
        }
    }
    Ok(())
}

/// Write `bytes` to `path` so that `path` is never seen half-written:
/// into a temporary file beside it (same folder, so the same file
/// system), flushed to disk, then renamed over `path` in one step. A
/// process killed part-way leaves the old file (or none) and at most a
/// stray `.NAME.tmp-PID` file, never a truncated `path`.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::other("no file name"))?;
    let tmp = path.with_file_name(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_data_is_named_with_its_place() {
        let d = std::env::temp_dir().join(format!("fuzzynav-files-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let f = d.join("bin.fcl");
        std::fs::write(&f, b"ab\ncd\xffe").unwrap();
        let e = read_text(&f, "engine").unwrap_err().to_string();
        assert!(
            e.ends_with("bin.fcl:2:3: not a text file: byte 0xff at offset 5 is not UTF-8"),
            "{e}"
        );
        let e = read_text(&d, "engine").unwrap_err().to_string();
        assert!(e.contains("is a folder, not a file"), "{e}");
        let e = check_out_file(&f.join("x.svg"), "--out")
            .unwrap_err()
            .to_string();
        assert!(e.contains("bin.fcl is a file, not a folder"), "{e}");
        assert!(check_out_dir(&f, "--out").is_err());
        assert!(check_out_dir(&d.join("new/deeper"), "--out").is_ok());
        assert!(check_out_file(&d, "--out").is_err());
        std::fs::remove_dir_all(&d).unwrap();
    }
}
