//! Files of any supported format: the format is chosen from the extension
//! (`.fcl`, `.fis`, `.fll`), and every error names the file.

use crate::engine::Engine;
use crate::syntax::{FormatError, Pos, WriteError};
use std::fmt;
use std::path::{Path, PathBuf};

/// An engine file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// IEC 61131-7 Fuzzy Control Language (`.fcl`).
    Fcl,
    /// MATLAB Fuzzy Logic Toolbox (`.fis`).
    Fis,
    /// FuzzyLite Language (`.fll`).
    Fll,
}

impl Format {
    /// Every format.
    pub const ALL: [Format; 3] = [Format::Fcl, Format::Fis, Format::Fll];

    /// The format a file name's extension names (case-insensitive).
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "fcl" => Some(Format::Fcl),
            "fis" => Some(Format::Fis),
            "fll" => Some(Format::Fll),
            _ => None,
        }
    }

    /// The usual extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Fcl => "fcl",
            Format::Fis => "fis",
            Format::Fll => "fll",
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Fcl => "FCL",
            Format::Fis => "FIS",
            Format::Fll => "FLL",
        })
    }
}

/// Why an engine file could not be loaded. Displays as
/// `path:line:column: message` where there is a position.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The extension names no known format.
    #[error("{}: cannot tell the engine format from the extension (use .fcl, .fis or .fll)", .0.display())]
    UnknownFormat(PathBuf),
    /// The file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file is not valid text in its format.
    #[error("{}:{error}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// The format it was read as.
        format: Format,
        /// What is wrong, and where.
        error: Box<FormatError>,
    },
}

impl LoadError {
    /// Where in the file the problem is, if it is in the file.
    pub fn pos(&self) -> Option<Pos> {
        match self {
            LoadError::Format { error, .. } => Some(error.pos()),
            _ => None,
        }
    }
}

/// Why an engine could not be saved. Nothing is written in that case.
#[derive(Debug, thiserror::Error)]
pub enum SaveError {
    /// The extension names no known format.
    #[error("{}: cannot tell the engine format from the extension (use .fcl, .fis or .fll)", .0.display())]
    UnknownFormat(PathBuf),
    /// The engine holds something the format cannot express.
    #[error("{}: cannot write as {format}: {error}", path.display())]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// The format.
        format: Format,
        /// What cannot be expressed.
        error: WriteError,
    },
    /// The engine is not valid (it would not load back).
    #[error("{}: the engine is not valid: {message}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The validation error.
        message: String,
    },
    /// The file could not be written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

/// Read an engine from `text` in `format`.
pub fn load_str(text: &str, format: Format) -> Result<Engine, FormatError> {
    match format {
        Format::Fcl => crate::fcl::parse(text),
        Format::Fis => crate::fis::parse(text),
        Format::Fll => crate::fll::parse(text).map_err(fll_error),
    }
}

/// Write `engine` as text in `format` that the format's other readers
/// (fuzzylite, pyfuzzylite, MATLAB, jFuzzyLogic) read, with one note per
/// feature the file loses or changes on the way: none of this crate's
/// extensions is written (for FLL, an exact centroid becomes fuzzylite's
/// default resolution). [`save_str`] writes losslessly instead.
pub fn save_str_for_peers(
    engine: &Engine,
    format: Format,
) -> Result<(String, Vec<String>), WriteError> {
    match format {
        // FCL's COG is the exact centroid: nothing of ours to leave out.
        Format::Fcl => crate::fcl::write(engine).map(|t| (t, Vec::new())),
        Format::Fis => crate::fis::write_for_peers(engine),
        Format::Fll => Ok(crate::fll::write_for_fuzzylite(engine)),
    }
}

/// Write `engine` as text in `format`, losslessly: this crate reads it back
/// as the same engine, using its extensions where the format needs them
/// (`Centroid exact` in FLL, `Resolution` in FIS). See
/// [`save_str_for_peers`] for files other programs read.
pub fn save_str(engine: &Engine, format: Format) -> Result<String, WriteError> {
    match format {
        Format::Fcl => crate::fcl::write(engine),
        Format::Fis => crate::fis::write(engine),
        Format::Fll => Ok(crate::fll::write(engine)),
    }
}

/// Load an engine file, choosing the format from its extension.
pub fn load_file(path: impl AsRef<Path>) -> Result<Engine, LoadError> {
    let path = path.as_ref();
    let format =
        Format::from_path(path).ok_or_else(|| LoadError::UnknownFormat(path.to_path_buf()))?;
    let text = std::fs::read_to_string(path).map_err(|source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    load_str(&text, format).map_err(|error| LoadError::Format {
        path: path.to_path_buf(),
        format,
        error: Box::new(error),
    })
}

/// Save `engine` to `path` in the format its extension names. The engine is
/// validated and fully rendered before the file is touched.
pub fn save_file(engine: &Engine, path: impl AsRef<Path>) -> Result<(), SaveError> {
    let path = path.as_ref();
    let format =
        Format::from_path(path).ok_or_else(|| SaveError::UnknownFormat(path.to_path_buf()))?;
    engine.validate().map_err(|e| SaveError::Invalid {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let text = save_str(engine, format).map_err(|error| SaveError::Unsupported {
        path: path.to_path_buf(),
        format,
        error,
    })?;
    std::fs::write(path, text).map_err(|source| SaveError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// The FLL reader's error as a positioned [`FormatError`].
fn fll_error(e: crate::fll::FllError) -> FormatError {
    FormatError::Invalid {
        pos: Pos {
            line: u32::try_from(e.line).unwrap_or(u32::MAX),
            column: u32::try_from(e.column).unwrap_or(u32::MAX),
        },
        message: e.message,
    }
}
