//! `lfoc check [--explain] FILE...`: parse and type-check each file and print every
//! diagnostic; `--explain` also prints the state trace (hand, class and contacts of every body
//! after each task) as a table, or under `explain` in `--format json`. Exit 0 when clean, 1 when
//! any file has an error, 2 when a file cannot be read at all.

use std::path::{Path, PathBuf};

use super::{render, Format, Outcome};
use crate::check::{self, explain::Trace};
use crate::diag::{has_errors, Diagnostic};
use crate::library::Library;
use crate::syntax;
use crate::world::{DiskWorld, FileError, World};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Task program files.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Print the contact-state trace: after each task, what the hand holds and each object's
    /// translation class, rotation index and contacts.
    #[arg(long)]
    pub explain: bool,
}

pub fn run(args: &Args, format: Format) -> Outcome {
    let library = Library::standard();
    let mut usage = false;
    let mut failed = 0usize;
    let mut json_items = Vec::new();
    let mut json_explain = Vec::new();
    for path in &args.files {
        let (source, diagnostics) = match read_source(path) {
            Ok(Source::Text(text)) => {
                let (diagnostics, trace) = check_text(&text, &library, args.explain);
                if let Some(trace) = trace {
                    match format {
                        Format::Human => {
                            println!("{}:", path.display());
                            print!("{}", trace.to_text());
                        }
                        Format::Json => json_explain.push(super::explain::json(path, &trace)),
                    }
                }
                (text, diagnostics)
            }
            Ok(Source::Unreadable { lossy, diagnostic }) => (lossy, vec![diagnostic]),
            Err(message) => {
                super::usage_error(message);
                usage = true;
                continue;
            }
        };
        if has_errors(&diagnostics) {
            failed += 1;
        }
        match format {
            Format::Human => eprint!("{}", render::human(path, &source, &diagnostics)),
            Format::Json => {
                if let serde_json::Value::Array(items) =
                    render::json_value(path, &source, &diagnostics)
                {
                    json_items.extend(items);
                }
            }
        }
    }
    if format == Format::Json {
        let mut doc =
            serde_json::json!({ "schema": render::JSON_SCHEMA, "diagnostics": json_items });
        if args.explain {
            doc["explain"] = serde_json::Value::Array(json_explain);
        }
        println!(
            "{}",
            serde_json::to_string_pretty(&doc).expect("JSON serialises")
        );
    } else if failed > 0 {
        let files = if failed == 1 { "file" } else { "files" };
        eprintln!("lfoc check: errors in {failed} {files}");
    }
    if usage {
        Outcome::Usage
    } else if failed > 0 {
        Outcome::Diagnostics
    } else {
        Outcome::Ok
    }
}

/// Every diagnostic of one program, and its state trace when asked for. The checker runs only
/// on a program that parsed without error: a half-bound task would give misleading typing
/// errors.
pub fn check_text(
    source: &str,
    library: &Library,
    explain: bool,
) -> (Vec<Diagnostic>, Option<Trace>) {
    let (program, mut diagnostics) = syntax::parse(source, library);
    if has_errors(&diagnostics) {
        return (diagnostics, None);
    }
    let checked = check::check(source, &program, library, check::Options { trace: explain });
    diagnostics.extend(checked.diagnostics);
    diagnostics.sort_by_key(|d| d.primary_span().map(|s| (s.start, s.end)));
    (diagnostics, checked.trace)
}

/// A file as the CLI got it.
pub(super) enum Source {
    Text(String),
    /// Not UTF-8: a lossy copy for showing the place, and the diagnostic that says where.
    Unreadable {
        lossy: String,
        diagnostic: Diagnostic,
    },
}

/// Read a program file. `Err` is a usage problem (missing file, a directory, no permission);
/// a file that is not UTF-8 is the input's fault and becomes a diagnostic with its position.
pub(super) fn read_source(path: &Path) -> Result<Source, String> {
    match DiskWorld.read(path) {
        Ok(text) => Ok(Source::Text(text)),
        Err(FileError::NotUtf8 { offset, .. }) => {
            #[allow(clippy::disallowed_methods)] // the CLI may touch the file system
            let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
            let lossy = String::from_utf8_lossy(&bytes).into_owned();
            // The valid prefix is copied unchanged, so `offset` is where U+FFFD (3 bytes) is.
            let span = crate::span::Span::new(offset, (offset + 3).min(lossy.len()));
            let diagnostic = Diagnostic::error("lfoc::io::not-utf8", "the file is not valid UTF-8")
                .with_label(
                    span,
                    format!("byte {offset} is not part of a UTF-8 character"),
                )
                .with_help("save the program as UTF-8 text");
            Ok(Source::Unreadable { lossy, diagnostic })
        }
        Err(e) => Err(e.to_string()),
    }
}
