//! Everything the CLI reads from a path named on its command line (docs/cli.md, "Input"): `-`
//! is standard input, a file larger than the input limit (`--max-input-size`, default
//! [`DEFAULT_LIMIT`]) is refused before it is read whole, a UTF-8 byte-order mark is dropped,
//! and a file that is not UTF-8 becomes a diagnostic at the first bad byte, shown lossily.

use std::io::Read as _;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::diag::Diagnostic;

/// The default input limit, 8 MiB: task programs are a few kilobytes, a generated one a few
/// hundred; the limit keeps `/dev/zero` or a mistaken multi-gigabyte file from exhausting memory.
pub const DEFAULT_LIMIT: u64 = 8 << 20;

static LIMIT: AtomicU64 = AtomicU64::new(DEFAULT_LIMIT);

/// Set the input limit for the rest of the process (`main`, from `--max-input-size`).
pub fn set_limit(bytes: u64) {
    LIMIT.store(bytes, Ordering::Relaxed);
}

/// `--max-input-size`: a byte count with an optional `k`, `M` or `G` suffix (powers of 1024).
pub fn parse_size(text: &str) -> Result<u64, String> {
    let t = text.trim();
    let (digits, scale) = match t.char_indices().last() {
        Some((i, 'k' | 'K')) => (&t[..i], 1u64 << 10),
        Some((i, 'm' | 'M')) => (&t[..i], 1 << 20),
        Some((i, 'g' | 'G')) => (&t[..i], 1 << 30),
        _ => (t, 1),
    };
    digits
        .parse::<u64>()
        .ok()
        .and_then(|n| n.checked_mul(scale))
        .filter(|&n| n > 0)
        .ok_or_else(|| {
            format!("`{text}`: expected a positive byte count such as 20000000, 64M or 1G")
        })
}

/// A file as the CLI got it.
pub enum Source {
    Text(String),
    /// Not UTF-8: a lossy copy for showing the place, and the diagnostic that says where.
    Unreadable {
        lossy: String,
        diagnostic: Diagnostic,
    },
}

/// Read a file named on the command line (`-`: standard input). `Err` is a usage problem: the
/// file is missing, a directory or unreadable. A file that is not UTF-8 or larger than the input
/// limit is the input's fault: `Source::Unreadable` with the diagnostic.
pub fn read_source(path: &Path) -> Result<Source, String> {
    Ok(match read_bytes(path)? {
        Read::Bytes(bytes) => decode(bytes),
        Read::TooLarge { limit } => Source::Unreadable {
            lossy: String::new(),
            diagnostic: Diagnostic::error(
                "lfoc::io::too-large",
                format!(
                    "{} is larger than the input limit of {limit} bytes",
                    shown_name(path)
                ),
            )
            .with_help(
                "if the file is meant, raise the limit with --max-input-size (for example \
                 --max-input-size 64M)",
            ),
        },
    })
}

/// What reading a file gave: its bytes, or that it is larger than the limit.
enum Read {
    Bytes(Vec<u8>),
    TooLarge { limit: u64 },
}

/// `path` as messages name it: `<stdin>` for `-`.
fn shown_name(path: &Path) -> String {
    if path == Path::new("-") {
        "<stdin>".to_string()
    } else {
        path.display().to_string()
    }
}

/// The bytes of `path` or standard input, at most the input limit.
#[allow(clippy::disallowed_methods)] // the CLI may touch the file system
fn read_bytes(path: &Path) -> Result<Read, String> {
    let limit = LIMIT.load(Ordering::Relaxed);
    let shown = shown_name(path);
    let reader: Box<dyn std::io::Read> = if path == Path::new("-") {
        Box::new(std::io::stdin().lock())
    } else {
        let file = std::fs::File::open(path).map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => format!("{shown}: file not found"),
            _ => format!("{shown}: {e}"),
        })?;
        if file.metadata().is_ok_and(|m| m.is_dir()) {
            return Err(format!("{shown}: is a directory; give a program file"));
        }
        Box::new(file)
    };
    let mut bytes = Vec::new();
    reader
        .take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| format!("{shown}: {e}"))?;
    if bytes.len() as u64 > limit {
        return Ok(Read::TooLarge { limit });
    }
    Ok(Read::Bytes(bytes))
}

/// The disk as the CLI lets the core read it (observe's demonstration folder): every file under
/// the same input limit as a file named on the command line, a byte-order mark dropped; a file
/// over the limit is `FileError::TooLarge`, never read whole.
pub struct LimitedDisk;

impl crate::world::World for LimitedDisk {
    #[allow(clippy::disallowed_methods)] // the CLI may touch the file system
    fn read(&self, path: &Path) -> Result<String, crate::world::FileError> {
        use crate::world::FileError;
        let io = |e: std::io::Error| match e.kind() {
            std::io::ErrorKind::NotFound => FileError::NotFound {
                path: path.to_owned(),
            },
            _ => FileError::Io {
                path: path.to_owned(),
                reason: e.to_string(),
            },
        };
        let file = std::fs::File::open(path).map_err(io)?;
        if file.metadata().is_ok_and(|m| m.is_dir()) {
            return Err(FileError::Io {
                path: path.to_owned(),
                reason: "is a directory".into(),
            });
        }
        let limit = LIMIT.load(Ordering::Relaxed);
        let mut bytes = Vec::new();
        file.take(limit.saturating_add(1))
            .read_to_end(&mut bytes)
            .map_err(io)?;
        if bytes.len() as u64 > limit {
            return Err(FileError::TooLarge {
                path: path.to_owned(),
                limit,
            });
        }
        if bytes.starts_with(b"\xEF\xBB\xBF") {
            bytes.drain(..3);
        }
        String::from_utf8(bytes).map_err(|e| FileError::NotUtf8 {
            path: path.to_owned(),
            offset: e.utf8_error().valid_up_to(),
        })
    }
}

/// UTF-8 text without a leading byte-order mark, or the lossy copy and where the first bad
/// byte is.
fn decode(mut bytes: Vec<u8>) -> Source {
    if bytes.starts_with(b"\xEF\xBB\xBF") {
        bytes.drain(..3);
    }
    match String::from_utf8(bytes) {
        Ok(text) => Source::Text(text),
        Err(e) => {
            let offset = e.utf8_error().valid_up_to();
            let lossy = String::from_utf8_lossy(e.as_bytes()).into_owned();
            // The valid prefix is copied unchanged, so `offset` is where U+FFFD (3 bytes) is.
            let span = crate::span::Span::new(offset, (offset + 3).min(lossy.len()));
            let diagnostic = Diagnostic::error("lfoc::io::not-utf8", "the file is not valid UTF-8")
                .with_label(
                    span,
                    format!("byte {offset} is not part of a UTF-8 character"),
                )
                .with_help("save the program as UTF-8 text");
            Source::Unreadable { lossy, diagnostic }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_take_binary_suffixes() {
        assert_eq!(parse_size("20000000"), Ok(20_000_000));
        assert_eq!(parse_size("64M"), Ok(64 << 20));
        assert_eq!(parse_size("2k"), Ok(2048));
        assert!(parse_size("0").is_err());
        assert!(parse_size("lots").is_err());
        assert!(parse_size("99999999999G").is_err());
    }

    #[test]
    fn a_byte_order_mark_is_dropped_and_bad_bytes_are_located() {
        assert!(
            matches!(decode(b"\xEF\xBB\xBFscene {}".to_vec()), Source::Text(t) if t == "scene {}")
        );
        match decode(b"ab\xFFcd".to_vec()) {
            Source::Unreadable { lossy, diagnostic } => {
                assert_eq!(lossy, "ab\u{FFFD}cd");
                assert_eq!(diagnostic.labels[0].span.start, 2);
            }
            Source::Text(_) => panic!("not UTF-8, yet decoded"),
        }
    }
}
