//! `lfoc observe DEMO_DIR [-o OUT.lfo]`: a recorded demonstration to a task program.
//! The program goes to stdout, or to OUT atomically (a temporary file in the same folder, then
//! a rename), and only when observation succeeded: on any error nothing is written.

use super::out::{err, errln, out, outln};
use std::path::{Path, PathBuf};

use super::{Format, Outcome};
use crate::diag::{Diagnostic, Severity};
use crate::observe::{self, FileDiagnostic};
use crate::span::line_col;
use crate::world::World;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The demonstration folder: body.json, transcript.json, camera.json, scene.lfo
    /// (docs/observe.md).
    pub demo: PathBuf,
    /// Write the program here instead of stdout.
    #[arg(short, long, value_name = "OUT.lfo")]
    pub output: Option<PathBuf>,
}

pub fn run(args: &Args, format: Format) -> Outcome {
    if !args.demo.is_dir() {
        return super::usage_error(format!(
            "{}: not a demonstration folder",
            args.demo.display()
        ));
    }
    match observe::observe_dir(&super::input::LimitedDisk, &args.demo) {
        Ok(observation) => {
            report(&observation.warnings, format);
            let text = match observe::write::program_text(&observation) {
                Ok(text) => text,
                Err(diagnostics) => {
                    let generated = args.demo.join("<generated program>");
                    let problems: Vec<FileDiagnostic> = diagnostics
                        .into_iter()
                        .map(|diagnostic| FileDiagnostic {
                            path: generated.clone(),
                            diagnostic,
                        })
                        .collect();
                    report(&problems, format);
                    return Outcome::Diagnostics;
                }
            };
            match &args.output {
                Some(path) => {
                    let inputs = demo_files(&args.demo);
                    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
                    match super::out::write_file(path, &inputs, &text) {
                        Ok(()) => Outcome::Ok,
                        Err(message) => {
                            errln!("error: {message}");
                            Outcome::Diagnostics
                        }
                    }
                }
                None => {
                    out!("{text}");
                    Outcome::Ok
                }
            }
        }
        Err(problems) => {
            report(&problems, format);
            Outcome::Diagnostics
        }
    }
}

/// Print diagnostics: `file:line:col: severity[code]: message` plus notes and help, or one JSON
/// document on stdout.
fn report(problems: &[FileDiagnostic], format: Format) {
    if problems.is_empty() {
        return;
    }
    match format {
        Format::Human => {
            for p in problems {
                err!("{}", human(p));
            }
        }
        Format::Json => {
            let items: Vec<serde_json::Value> = problems.iter().map(json).collect();
            let doc =
                serde_json::json!({ "schema": super::render::JSON_SCHEMA, "diagnostics": items });
            outln!("{}", serde_json::to_string_pretty(&doc).unwrap_or_default());
        }
    }
}

fn place(p: &FileDiagnostic) -> Option<(usize, usize)> {
    let span = p.diagnostic.primary_span()?;
    let source = super::input::LimitedDisk.read(&p.path).ok()?;
    Some(line_col(&source, span.start))
}

fn human(p: &FileDiagnostic) -> String {
    let d: &Diagnostic = &p.diagnostic;
    let at = match place(p) {
        Some((line, col)) => format!("{}:{line}:{col}", p.path.display()),
        None => p.path.display().to_string(),
    };
    let mut s = format!(
        "{}[{}]: {}\n  --> {at}\n",
        d.severity.as_str(),
        d.code,
        d.message
    );
    for note in &d.notes {
        s.push_str(&format!("  = note: {note}\n"));
    }
    if let Some(help) = &d.help {
        s.push_str(&format!("  = help: {help}\n"));
    }
    s
}

fn json(p: &FileDiagnostic) -> serde_json::Value {
    let d = &p.diagnostic;
    let (line, column) = place(p).map_or((None, None), |(l, c)| (Some(l), Some(c)));
    serde_json::json!({
        "file": p.path.display().to_string(),
        "severity": match d.severity { Severity::Error => "error", Severity::Warning => "warning" },
        "code": d.code,
        "message": d.message,
        "line": line,
        "column": column,
        "notes": d.notes,
        "help": d.help,
    })
}

/// The files of a demonstration directory, the inputs `-o` must not overwrite.
#[allow(clippy::disallowed_methods)] // the CLI may touch the file system
fn demo_files(demo: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(demo)
        .map(|entries| entries.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default()
}
