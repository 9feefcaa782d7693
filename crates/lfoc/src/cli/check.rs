//! `lfoc check [--explain] FILE...`: parse and type-check each file and print every
//! diagnostic; `--explain` also prints the state trace (hand, class and contacts of every body
//! after each task) as a table, or under `explain` in `--format json`. Exit 0 when clean, 1 when
//! any file has an error, 2 when a file cannot be read at all.

use super::out::{err, errln, out, outln};
use std::path::PathBuf;

use super::input::{read_source, Source};
use super::{render, Format, Outcome};
use crate::check::{self, explain::Trace};
use crate::diag::{has_errors, Diagnostic, Severity};
use crate::library::Library;
use crate::syntax;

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
                            outln!("{}:", path.display());
                            out!("{}", trace.to_text());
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
            Format::Human => err!("{}", render::human(path, &source, &diagnostics)),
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
        outln!(
            "{}",
            serde_json::to_string_pretty(&doc).expect("JSON serialises")
        );
    } else if failed > 0 {
        let files = if failed == 1 { "file" } else { "files" };
        errln!("lfoc check: errors in {failed} {files}");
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
    if program.tasks.is_empty() {
        diagnostics.push(no_tasks(Severity::Warning));
    }
    let checked = check::check(
        source,
        &program,
        library,
        check::Options {
            trace: explain,
            diagnostics_only: true,
        },
    );
    diagnostics.extend(checked.diagnostics);
    diagnostics.sort_by_key(|d| d.primary_span().map(|s| (s.start, s.end)));
    (diagnostics, checked.trace)
}

/// A program without tasks (an empty file, or a scene alone): a warning for `check`, which may
/// be looking at a scene in progress, an error for `compile`, which would emit a trajectory that
/// does nothing.
pub(super) fn no_tasks(severity: Severity) -> Diagnostic {
    let d = Diagnostic::error("lfoc::program::no-tasks", "the program has no tasks").with_help(
        "add the demonstrated tasks after the scene, for example `grasp box passive approach \
             -z;` (docs/language.md)",
    );
    Diagnostic { severity, ..d }
}
