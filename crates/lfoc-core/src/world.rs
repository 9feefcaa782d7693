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
    /// A binary file (a mesh) over the size lfoc reads from such a file.
    #[error("{path}: {size} bytes, more than the {limit} bytes lfoc reads from such a file")]
    BinaryTooLarge {
        path: PathBuf,
        size: u64,
        limit: u64,
    },
}

pub trait World {
    /// The text of a file. Relative paths are relative to the process's working directory.
    fn read(&self, path: &Path) -> Result<String, FileError>;

    /// The bytes of a file (binary formats such as STL meshes), refused unread when it is
    /// larger than `limit` bytes. The default reads the text.
    fn read_bytes(&self, path: &Path, limit: u64) -> Result<Vec<u8>, FileError> {
        let bytes = self.read(path)?.into_bytes();
        if bytes.len() as u64 > limit {
            return Err(FileError::BinaryTooLarge {
                path: path.to_owned(),
                size: bytes.len() as u64,
                limit,
            });
        }
        Ok(bytes)
    }
}

fn io_error(path: &Path, e: std::io::Error) -> FileError {
    match e.kind() {
        std::io::ErrorKind::NotFound => FileError::NotFound {
            path: path.to_owned(),
        },
        _ => FileError::Io {
            path: path.to_owned(),
            reason: e.to_string(),
        },
    }
}

/// The real file system.
pub struct DiskWorld;

impl World for DiskWorld {
    #[allow(clippy::disallowed_methods)]
    fn read(&self, path: &Path) -> Result<String, FileError> {
        let bytes = std::fs::read(path).map_err(|e| io_error(path, e))?;
        String::from_utf8(bytes).map_err(|e| FileError::NotUtf8 {
            path: path.to_owned(),
            offset: e.utf8_error().valid_up_to(),
        })
    }

    #[allow(clippy::disallowed_methods)]
    fn read_bytes(&self, path: &Path, limit: u64) -> Result<Vec<u8>, FileError> {
        let size = std::fs::metadata(path)
            .map_err(|e| io_error(path, e))?
            .len();
        if size > limit {
            return Err(FileError::BinaryTooLarge {
                path: path.to_owned(),
                size,
                limit,
            });
        }
        std::fs::read(path).map_err(|e| io_error(path, e))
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
