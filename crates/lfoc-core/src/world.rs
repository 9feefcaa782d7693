//! The one door between the compiler core and the file system (STYLE.md 4). The core asks a
//! `World` for source text (programs, stdlib overrides, URDFs, manifests); the CLI implements it
//! over the disk and tests implement it over memory. `clippy.toml` bans `std::fs`
//! outside `cli/` and this module.

use std::path::{Path, PathBuf};

/// Why a file could not be read, in words a user can act on.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum FileError {
    #[error("{path}: file not found")]
    NotFound { path: PathBuf },
    #[error("{path}: not valid UTF-8 (byte {offset} is not part of a UTF-8 character)")]
    NotUtf8 { path: PathBuf, offset: usize },
    #[error("{path}: {reason}")]
    Io { path: PathBuf, reason: String },
    /// Refused before it was read whole (the command line's input limit, `--max-input-size`).
    #[error(
        "{path}: larger than the input limit of {limit} bytes; raise it with --max-input-size"
    )]
    TooLarge { path: PathBuf, limit: u64 },
}

pub trait World {
    /// The text of a file. Relative paths are relative to the process's working directory.
    fn read(&self, path: &Path) -> Result<String, FileError>;
}

/// The real file system.
pub struct DiskWorld;

impl World for DiskWorld {
    #[allow(clippy::disallowed_methods)]
    fn read(&self, path: &Path) -> Result<String, FileError> {
        let bytes = std::fs::read(path).map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => FileError::NotFound {
                path: path.to_owned(),
            },
            _ => FileError::Io {
                path: path.to_owned(),
                reason: e.to_string(),
            },
        })?;
        String::from_utf8(bytes).map_err(|e| FileError::NotUtf8 {
            path: path.to_owned(),
            offset: e.utf8_error().valid_up_to(),
        })
    }
}

/// An in-memory world for tests: a list of (path, text) pairs.
#[derive(Default)]
pub struct MemoryWorld {
    pub files: Vec<(PathBuf, String)>,
}

impl World for MemoryWorld {
    fn read(&self, path: &Path) -> Result<String, FileError> {
        self.files
            .iter()
            .find(|(p, _)| p == path)
            .map(|(_, text)| text.clone())
            .ok_or_else(|| FileError::NotFound {
                path: path.to_owned(),
            })
    }
}
