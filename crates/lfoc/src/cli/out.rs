//! Everything the CLI writes (docs/cli.md, "Output"). Standard output goes through [`print`],
//! which remembers the first write error instead of panicking the way `print!` does; `main`
//! calls [`finish`] last, which flushes and turns that error into the exit code: a closed pipe
//! (`lfoc targets | head -1`) ends the command quietly with its own outcome, any other error
//! (a full disk) is exit 1 with a message. Files named by `-o` (and `fmt --write`) go through
//! [`write_file`]: never onto an input of the command, never onto anything but a regular file,
//! always through a temporary file beside the target renamed over it, so the target is either
//! the old file or the complete new one.

use std::fmt;
use std::io::{self, Write as _};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::Outcome;

/// The first error of a write to standard output, if any; later writes are skipped.
static STDOUT_ERROR: Mutex<Option<io::Error>> = Mutex::new(None);

/// Write to standard output; an error is kept for [`finish`] and later writes are dropped.
pub fn print(args: fmt::Arguments) {
    let mut error = STDOUT_ERROR.lock().unwrap_or_else(|e| e.into_inner());
    if error.is_some() {
        return;
    }
    if let Err(e) = io::stdout().lock().write_fmt(args) {
        *error = Some(e);
    }
}

/// Write to standard output through `write` (a streaming writer, such as a compile's
/// trajectory); its error is kept for [`finish`] like [`print`]'s.
pub fn print_with(write: impl FnOnce(&mut dyn io::Write) -> io::Result<()>) {
    let mut error = STDOUT_ERROR.lock().unwrap_or_else(|e| e.into_inner());
    if error.is_some() {
        return;
    }
    if let Err(e) = write(&mut io::stdout().lock()) {
        *error = Some(e);
    }
}

/// Write to standard error; an error there has nowhere to be reported and is ignored.
pub fn eprint(args: fmt::Arguments) {
    let _ = io::stderr().lock().write_fmt(args);
}

/// `print!` to standard output through [`print`].
macro_rules! out {
    ($($arg:tt)*) => { $crate::cli::out::print(format_args!($($arg)*)) };
}

/// `println!` to standard output through [`print`].
macro_rules! outln {
    () => { $crate::cli::out::print(format_args!("\n")) };
    ($($arg:tt)*) => {{
        $crate::cli::out::print(format_args!($($arg)*));
        $crate::cli::out::print(format_args!("\n"));
    }};
}
/// `eprint!` to standard error through [`eprint`].
macro_rules! err {
    ($($arg:tt)*) => { $crate::cli::out::eprint(format_args!($($arg)*)) };
}

/// `eprintln!` to standard error through [`eprint`].
macro_rules! errln {
    ($($arg:tt)*) => {{
        $crate::cli::out::eprint(format_args!($($arg)*));
        $crate::cli::out::eprint(format_args!("\n"));
    }};
}
pub(crate) use {err, errln, out, outln};

/// Flush standard output and fold a write error into the command's outcome: a closed pipe is
/// the reader's choice and keeps `outcome`, silently; any other error is reported, exit 1.
pub fn finish(outcome: Outcome) -> Outcome {
    let mut error = STDOUT_ERROR.lock().unwrap_or_else(|e| e.into_inner());
    if error.is_none() {
        if let Err(e) = io::stdout().lock().flush() {
            *error = Some(e);
        }
    }
    match error.take() {
        None => outcome,
        Some(e) if e.kind() == io::ErrorKind::BrokenPipe => outcome,
        Some(e) => {
            eprint(format_args!(
                "error: cannot write to standard output: {e}\n"
            ));
            Outcome::Diagnostics
        }
    }
}

/// Write `text` to `path` (`-o FILE`) unless it is one of the command's `inputs` or not a
/// regular file; through a temporary file beside it and a rename. The message names the path
/// and says what to do.
pub fn write_file(path: &Path, inputs: &[&Path], text: &str) -> Result<(), String> {
    write_file_with(path, inputs, |w| w.write_all(text.as_bytes()))
}

/// [`write_file`] with the contents written by `write` (a streaming writer) into the
/// temporary file: the target is replaced only once all of it is written and synced.
pub fn write_file_with(
    path: &Path,
    inputs: &[&Path],
    write: impl FnOnce(&mut dyn io::Write) -> io::Result<()>,
) -> Result<(), String> {
    refuse_unsafe_target(path, inputs)?;
    replace(path, write).map_err(|e| format!("{}: cannot write: {e}", path.display()))
}

/// Rewrite `path` in place (`fmt --write`): the file a link points at is rewritten, the link
/// kept; anything but a regular file is refused.
pub fn rewrite_file(path: &Path, text: &str) -> Result<(), String> {
    #[allow(clippy::disallowed_methods)] // the CLI may touch the file system
    let resolved = std::fs::canonicalize(path).map_err(|e| format!("{}: {e}", path.display()))?;
    refuse_unsafe_target(&resolved, &[])?;
    replace(&resolved, |w| w.write_all(text.as_bytes()))
        .map_err(|e| format!("{}: cannot write: {e}", path.display()))
}

/// Why `path` must not be written: it is an input (the same file, however it is named, through
/// symbolic or hard links), a link itself, or not a regular file.
#[allow(clippy::disallowed_methods)] // the CLI may touch the file system
fn refuse_unsafe_target(path: &Path, inputs: &[&Path]) -> Result<(), String> {
    let shown = path.display();
    for input in inputs {
        if same_file(path, input) {
            return Err(format!(
                "-o {shown}: is the input {}; writing it would replace the input with the output. \
                 Give another output file",
                input.display()
            ));
        }
    }
    let meta = match std::fs::symlink_metadata(path) {
        Ok(meta) => meta,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(format!("-o {shown}: {e}")),
    };
    let kind = meta.file_type();
    if kind.is_symlink() {
        return Err(format!(
            "-o {shown}: is a symbolic link; lfoc writes only regular files and would replace the \
             link with one. Give the path of the file itself"
        ));
    }
    if !kind.is_file() {
        let what = if kind.is_dir() {
            "a directory"
        } else {
            "not a regular file (a FIFO, a socket or a device)"
        };
        return Err(format!(
            "-o {shown}: is {what}; lfoc writes only regular files. Give a file path"
        ));
    }
    Ok(())
}

/// Whether `a` and `b` name the same existing file: the same device and inode on Unix, the same
/// canonical path elsewhere.
#[allow(clippy::disallowed_methods)] // the CLI may touch the file system
fn same_file(a: &Path, b: &Path) -> bool {
    if b == Path::new("-") {
        return false;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt as _;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return x.dev() == y.dev() && x.ino() == y.ino();
        }
    }
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Write a temporary file beside `path` through `write`, keep the old file's permissions, rename it over `path`;
/// the temporary is removed on any failure.
#[allow(clippy::disallowed_methods)] // the CLI may touch the file system
fn replace(
    path: &Path,
    write: impl FnOnce(&mut dyn io::Write) -> io::Result<()>,
) -> io::Result<()> {
    let temp = temporary_beside(path)?;
    let result = (|| {
        let mut file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temp)?;
        write(&mut file)?;
        file.sync_all()?;
        if let Ok(meta) = std::fs::metadata(path) {
            std::fs::set_permissions(&temp, meta.permissions())?;
        }
        std::fs::rename(&temp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result
}

/// `.NAME.lfoc-PID.tmp` in the directory of `path`.
fn temporary_beside(path: &Path) -> io::Result<PathBuf> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a file name (ends in `..` or `/`)",
        )
    })?;
    Ok(dir.join(format!(
        ".{}.lfoc-{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    )))
}
