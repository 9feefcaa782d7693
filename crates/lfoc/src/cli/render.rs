//! Rendering diagnostics: the only place that names `miette`. [`human`] draws labelled source
//! snippets with a fixed theme (no colour, unicode box drawing, 100 columns), so its output is
//! the same on every terminal and in snapshots; [`json`] is lfoc's own machine-readable form
//! (miette's JSON has byte offsets but no line and column).

use std::fmt;
use std::path::Path;

use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, NamedSource, SourceCode};
use serde::Serialize;

use crate::diag::{Diagnostic, Severity};
use crate::span::{line_col, Span};

/// The JSON schema name and version of [`json`]'s documents.
pub const JSON_SCHEMA: &str = "lfoc.diagnostics/1";

const WIDTH: usize = 100;

/// Every diagnostic of one file, drawn for people.
pub fn human(path: &Path, source: &str, diagnostics: &[Diagnostic]) -> String {
    let handler = GraphicalReportHandler::new_themed(GraphicalTheme::unicode_nocolor())
        .with_width(WIDTH)
        .with_links(false)
        .with_context_lines(1);
    let named = NamedSource::new(path.display().to_string(), source.to_owned());
    let mut out = String::new();
    for d in diagnostics {
        let report = Report {
            diagnostic: d,
            source: &named,
            source_len: source.len(),
        };
        if handler.render_report(&mut out, &report).is_err() {
            // Rendering into a String cannot fail on I/O; fall back to the plain message.
            out.push_str(&format!("{}: {}\n", d.severity.as_str(), d.message));
        }
    }
    out
}

/// The diagnostics of one file as a JSON array (one object per diagnostic).
pub fn json(path: &Path, source: &str, diagnostics: &[Diagnostic]) -> String {
    serde_json::to_string_pretty(&json_value(path, source, diagnostics))
        .expect("diagnostic JSON serialises")
}

/// [`json`] as a value, for the CLI to combine several files into one document.
pub fn json_value(path: &Path, source: &str, diagnostics: &[Diagnostic]) -> serde_json::Value {
    let file = path.display().to_string();
    let items: Vec<JsonDiagnostic<'_>> = diagnostics
        .iter()
        .map(|d| JsonDiagnostic::new(&file, source, d))
        .collect();
    serde_json::to_value(items).expect("diagnostic JSON serialises")
}

// ---------------------------------------------------------------------------------------------
// miette adapter

struct Report<'a> {
    diagnostic: &'a Diagnostic,
    source: &'a NamedSource<String>,
    source_len: usize,
}

impl fmt::Debug for Report<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self.diagnostic, f)
    }
}

impl fmt::Display for Report<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.diagnostic.message)
    }
}

impl std::error::Error for Report<'_> {}

impl miette::Diagnostic for Report<'_> {
    fn code<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        Some(Box::new(self.diagnostic.code))
    }

    fn severity(&self) -> Option<miette::Severity> {
        Some(match self.diagnostic.severity {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
        })
    }

    fn help<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        let d = self.diagnostic;
        if d.help.is_none() && d.notes.is_empty() {
            return None;
        }
        let mut text = d.help.clone().unwrap_or_default();
        for note in &d.notes {
            if !text.is_empty() {
                text.push('\n');
            }
            text.push_str("note: ");
            text.push_str(note);
        }
        Some(Box::new(text))
    }

    fn source_code(&self) -> Option<&dyn SourceCode> {
        Some(self.source)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let len = self.source_len;
        let clamp = move |s: Span| {
            let start = s.start.min(len);
            let end = s.end.min(len).max(start);
            (start, end - start)
        };
        let labels = self
            .diagnostic
            .labels
            .iter()
            .enumerate()
            .map(move |(i, l)| {
                let text = Some(l.message.clone());
                if i == 0 {
                    LabeledSpan::new_primary_with_span(text, clamp(l.span))
                } else {
                    LabeledSpan::new_with_span(text, clamp(l.span))
                }
            });
        Some(Box::new(labels))
    }
}

// ---------------------------------------------------------------------------------------------
// JSON mirror

#[derive(Serialize)]
struct JsonDiagnostic<'a> {
    file: &'a str,
    /// 1-based line and column (in characters) of the primary label's start.
    line: Option<usize>,
    column: Option<usize>,
    /// Byte span of the primary label.
    span: Option<JsonSpan>,
    severity: &'static str,
    code: &'static str,
    message: &'a str,
    labels: Vec<JsonLabel<'a>>,
    notes: &'a [String],
    help: Option<&'a str>,
}

#[derive(Serialize)]
struct JsonSpan {
    start: usize,
    end: usize,
}

#[derive(Serialize)]
struct JsonLabel<'a> {
    message: &'a str,
    line: usize,
    column: usize,
    end_line: usize,
    end_column: usize,
    span: JsonSpan,
}

impl<'a> JsonDiagnostic<'a> {
    fn new(file: &'a str, source: &str, d: &'a Diagnostic) -> Self {
        let primary = d.primary_span();
        let position = primary.map(|s| line_col(source, s.start));
        JsonDiagnostic {
            file,
            line: position.map(|p| p.0),
            column: position.map(|p| p.1),
            span: primary.map(|s| JsonSpan {
                start: s.start,
                end: s.end,
            }),
            severity: d.severity.as_str(),
            code: d.code,
            message: &d.message,
            labels: d
                .labels
                .iter()
                .map(|l| {
                    let (line, column) = line_col(source, l.span.start);
                    let (end_line, end_column) = line_col(source, l.span.end);
                    JsonLabel {
                        message: &l.message,
                        line,
                        column,
                        end_line,
                        end_column,
                        span: JsonSpan {
                            start: l.span.start,
                            end: l.span.end,
                        },
                    }
                })
                .collect(),
            notes: &d.notes,
            help: d.help.as_deref(),
        }
    }
}
