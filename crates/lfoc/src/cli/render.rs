//! Rendering diagnostics: the only place that names `miette`. [`human`] draws labelled source
//! snippets with a fixed theme (no colour, unicode box drawing, 100 columns), so its output is
//! the same on every terminal and in snapshots; [`json`] is lfoc's own machine-readable form
//! (miette's JSON has byte offsets but no line and column).
//!
//! Both are bounded (issue 15): at most [`MAX_DIAGNOSTICS`] of a file's diagnostics are shown,
//! the rest counted in one last line; a diagnostic whose source lines are longer than
//! [`MAX_LINE`] characters, hold control characters or whose label spans many lines is drawn
//! by [`plain`] instead, which echoes one window of the primary line, so a 100 MB one-line
//! program cannot turn into gigabytes of snippets.

use std::fmt;
use std::path::Path;

use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, NamedSource, SourceCode};
use serde::Serialize;

use crate::diag::{Diagnostic, Severity};
use crate::span::{line_col, Span};

/// The JSON schema name and version of [`json`]'s documents.
pub const JSON_SCHEMA: &str = "lfoc.diagnostics/1";

const WIDTH: usize = 100;

/// The most diagnostics of one file that are shown; the rest are counted in one line.
pub const MAX_DIAGNOSTICS: usize = 50;

/// The longest source line (in characters) echoed whole.
pub const MAX_LINE: usize = 160;

/// The longest message, label, note or help text (in characters) printed whole.
const MAX_TEXT: usize = 400;

/// The most lines a label may span and still be drawn by miette.
const MAX_LABEL_LINES: usize = 12;

/// Every diagnostic of one file, drawn for people.
pub fn human(path: &Path, source: &str, diagnostics: &[Diagnostic]) -> String {
    let (shown, omitted) = diagnostics.split_at(diagnostics.len().min(MAX_DIAGNOSTICS));
    let handler = GraphicalReportHandler::new_themed(GraphicalTheme::unicode_nocolor())
        .with_width(WIDTH)
        .with_links(false)
        .with_context_lines(1);
    let named = NamedSource::new(path.display().to_string(), source.to_owned());
    let mut out = String::new();
    for d in shown {
        let d = &bounded(d);
        if !echo_is_bounded(source, d) {
            out.push_str(&plain(path, source, d));
            continue;
        }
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
    if let Some(line) = omitted_summary(omitted) {
        out.push_str(&format!("{line}; fix the ones above and check again\n"));
    }
    out
}

/// `d` with its message, label texts, notes and help each cut to [`MAX_TEXT`] characters: a
/// message may quote a word of the input, and a word may be megabytes long.
fn bounded(d: &Diagnostic) -> Diagnostic {
    let cut = |text: &str| -> String {
        if text.chars().count() <= MAX_TEXT {
            text.to_string()
        } else {
            text.chars().take(MAX_TEXT).chain(['…']).collect()
        }
    };
    let mut d = d.clone();
    d.message = cut(&d.message);
    for label in &mut d.labels {
        label.message = cut(&label.message);
    }
    for note in &mut d.notes {
        *note = cut(note);
    }
    d.help = d.help.as_deref().map(cut);
    d
}

/// "and K more diagnostics not shown (E errors, W warnings)", or `None` when none were left out.
fn omitted_summary(omitted: &[Diagnostic]) -> Option<String> {
    if omitted.is_empty() {
        return None;
    }
    let errors = omitted
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .count();
    Some(format!(
        "and {} more diagnostics not shown ({errors} errors, {} warnings)",
        omitted.len(),
        omitted.len() - errors
    ))
}

/// Whether miette's snippet of `d` stays small: every line it shows (each label's lines and one
/// line of context either side) is at most [`MAX_LINE`] characters without control characters,
/// and no label spans more than [`MAX_LABEL_LINES`] lines.
fn echo_is_bounded(source: &str, d: &Diagnostic) -> bool {
    d.labels.iter().all(|l| {
        let start = floor_boundary(source, l.span.start);
        let end = floor_boundary(source, l.span.end.max(l.span.start));
        if source[start..end].bytes().filter(|&b| b == b'\n').count() > MAX_LABEL_LINES {
            return false;
        }
        let before = source[..start].rfind('\n').map_or(0, |i| i + 1);
        let before = source[..before.saturating_sub(1)]
            .rfind('\n')
            .map_or(0, |i| i + 1);
        let after = |from: usize| source[from..].find('\n').map_or(source.len(), |i| from + i);
        let last = after(end);
        let last = if last < source.len() {
            after(last + 1)
        } else {
            last
        };
        source[before..last]
            .split('\n')
            .all(|line| line.chars().count() <= MAX_LINE && !line.chars().any(is_unprintable))
    })
}

/// A control character other than a tab or the `\r` of a CRLF line end.
fn is_unprintable(c: char) -> bool {
    c.is_control() && c != '\t' && c != '\r'
}

/// `offset` clamped to the source and moved back to a character boundary.
fn floor_boundary(source: &str, offset: usize) -> usize {
    let mut i = offset.min(source.len());
    while !source.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// A diagnostic whose lines are too long (or unprintable) to echo: the message, the place, a
/// window of at most [`MAX_LINE`] characters of the primary line around the label with a caret,
/// the other labels by position, and the help.
pub fn plain(path: &Path, source: &str, d: &Diagnostic) -> String {
    let mut out = format!("{}[{}]: {}\n", d.severity.as_str(), d.code, d.message);
    let Some(primary) = d.labels.first() else {
        return out + &help_lines(d);
    };
    let start = floor_boundary(source, primary.span.start);
    let (line, column) = line_col(source, start);
    out.push_str(&format!("  --> {}:{line}:{column}\n", path.display()));
    let line_start = source[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = source[start..]
        .find('\n')
        .map_or(source.len(), |i| start + i);
    let before: Vec<char> = source[line_start..start].chars().collect();
    let first = before.len().saturating_sub(MAX_LINE / 2);
    let after: String = source[start..line_end].chars().take(MAX_LINE / 2).collect();
    let shown = |text: &str| -> String {
        text.chars()
            .map(|c| {
                if is_unprintable(c) || c == '\r' {
                    '\u{fffd}'
                } else {
                    c
                }
            })
            .collect()
    };
    let head: String = before[first..].iter().collect();
    let lead = if first > 0 { "…" } else { "" };
    let cut = source[start..line_end].chars().count() > MAX_LINE / 2;
    let tail = if cut { "…" } else { "" };
    out.push_str(&format!(
        "   │ {lead}{}{}{tail}\n",
        shown(&head),
        shown(&after)
    ));
    let width = source[start..floor_boundary(source, primary.span.end.max(start))]
        .chars()
        .take_while(|&c| c != '\n')
        .count()
        .clamp(1, MAX_LINE / 2);
    let indent = lead.chars().count() + head.chars().count();
    out.push_str(&format!(
        "   │ {}{} {}\n",
        " ".repeat(indent),
        "^".repeat(width),
        primary.message
    ));
    for label in &d.labels[1..] {
        let (l, c) = line_col(source, label.span.start);
        out.push_str(&format!("   = {l}:{c}: {}\n", label.message));
    }
    out + &help_lines(d)
}

fn help_lines(d: &Diagnostic) -> String {
    let mut out = String::new();
    if let Some(help) = &d.help {
        out.push_str(&format!("  help: {help}\n"));
    }
    for note in &d.notes {
        out.push_str(&format!("  note: {note}\n"));
    }
    out
}

/// The diagnostics of one file as the `lfoc.diagnostics/1` document every command prints:
/// `{"schema": "lfoc.diagnostics/1", "diagnostics": [...]}`.
pub fn document(path: &Path, source: &str, diagnostics: &[Diagnostic]) -> String {
    let doc = serde_json::json!({
        "schema": JSON_SCHEMA,
        "diagnostics": json_value(path, source, diagnostics),
    });
    serde_json::to_string_pretty(&doc).expect("diagnostic JSON serialises")
}

/// The diagnostics of one file as a JSON array (one object per diagnostic).
pub fn json(path: &Path, source: &str, diagnostics: &[Diagnostic]) -> String {
    serde_json::to_string_pretty(&json_value(path, source, diagnostics))
        .expect("diagnostic JSON serialises")
}

/// [`json`] as a value, for the CLI to combine several files into one document.
pub fn json_value(path: &Path, source: &str, diagnostics: &[Diagnostic]) -> serde_json::Value {
    let file = path.display().to_string();
    let (shown, omitted) = diagnostics.split_at(diagnostics.len().min(MAX_DIAGNOSTICS));
    let summary = omitted_summary(omitted);
    let shown: Vec<Diagnostic> = shown.iter().map(bounded).collect();
    let mut items: Vec<JsonDiagnostic<'_>> = shown
        .iter()
        .map(|d| JsonDiagnostic::new(&file, source, d))
        .collect();
    if let Some(message) = &summary {
        items.push(JsonDiagnostic {
            file: &file,
            line: None,
            column: None,
            span: None,
            severity: Severity::Warning.as_str(),
            code: "lfoc::limit::more-diagnostics",
            message,
            labels: Vec::new(),
            notes: &[],
            help: Some("fix the ones above and check again"),
        });
    }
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
