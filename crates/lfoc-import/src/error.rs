//! `ImportError`: the importers' data-only error kind, and the one place its message text
//! lives (STYLE.md 7). Offsets are byte offsets into the plan text; the CLI renders them with
//! the plan file as the source.

use super::plan::Step;
use lfoc_core::diag::Diagnostic;
use lfoc_core::span::Span;

#[derive(Clone, Debug, PartialEq)]
pub enum ImportError {
    /// The text is not JSON.
    NotJson {
        offset: usize,
        line: usize,
        column: usize,
        message: String,
    },
    /// The text is JSON but not the named format: `path` is where the expected value is missing
    /// or has the wrong kind.
    NotFormat {
        format: &'static str,
        offset: usize,
        line: usize,
        column: usize,
        path: String,
        expected: String,
        found: String,
    },
    /// A step names an action the format does not know.
    UnknownAction {
        format: &'static str,
        offset: usize,
        step: Box<Step>,
        known: &'static [&'static str],
    },
    /// A step's arguments are not what its action takes.
    BadArguments {
        offset: usize,
        step: Box<Step>,
        expected: &'static str,
    },
    /// A name the program uses is not an item of the scene.
    AbsentFromScene {
        name: String,
        step: Box<Step>,
        scene_names: Vec<String>,
    },
}

pub const NOT_JSON: &str = "lfoc::import::not-json";
pub const NOT_FORMAT: &str = "lfoc::import::not-format";
pub const UNKNOWN_ACTION: &str = "lfoc::import::unknown-action";
pub const BAD_ARGUMENTS: &str = "lfoc::import::bad-arguments";
pub const ABSENT: &str = "lfoc::import::absent-from-scene";
pub const HOLE: &str = "lfoc::import::hole";
pub const STATE: &str = "lfoc::import::state";
pub const HAND_MISMATCH: &str = "lfoc::import::hand-mismatch";
pub const SECOND_ARM: &str = "lfoc::import::second-arm";

impl ImportError {
    pub fn to_diagnostic(&self) -> Diagnostic {
        match self {
            ImportError::NotJson {
                offset,
                line,
                column,
                message,
            } => Diagnostic::error(
                NOT_JSON,
                format!("the plan is not JSON: {message} (line {line}, column {column})"),
            )
            .with_label(Span::new(*offset, *offset), "the JSON breaks here")
            .with_help(
                "a language model's reply must be the JSON document alone: no code fences, \
                 no trailing commas, keys and strings in double quotes",
            ),
            ImportError::NotFormat {
                format,
                offset,
                line,
                column,
                path,
                expected,
                found,
            } => Diagnostic::error(
                NOT_FORMAT,
                format!(
                    "not a {format} plan: `{path}` should be {expected}, found {found} \
                     (line {line}, column {column})"
                ),
            )
            .with_label(Span::new(*offset, *offset), format!("expected {expected}"))
            .with_help(format!(
                "check that `--from {format}` names the system that wrote this file \
                 (docs/import.md lists the schemas)"
            )),
            ImportError::UnknownAction {
                format,
                offset,
                step,
                known,
            } => Diagnostic::error(
                UNKNOWN_ACTION,
                format!(
                    "unknown {format} action `{}` in step {}",
                    step.action, step.index
                ),
            )
            .with_label(Span::new(*offset, *offset + 1), "this action")
            .with_note(step.describe())
            .with_help(format!("the {format} actions are: {}", known.join(", "))),
            ImportError::BadArguments {
                offset,
                step,
                expected,
            } => Diagnostic::error(
                BAD_ARGUMENTS,
                format!(
                    "step {} `{}` has the wrong arguments: expected {expected}",
                    step.index, step.action
                ),
            )
            .with_label(Span::new(*offset, *offset + 1), "these arguments")
            .with_note(step.describe()),
            ImportError::AbsentFromScene {
                name,
                step,
                scene_names,
            } => Diagnostic::error(
                ABSENT,
                format!("`{name}` is named by the plan but is not in the scene"),
            )
            .with_note(step.describe())
            .with_note(format!("the scene has: {}", scene_names.join(", ")))
            .with_help(format!(
                "add `{name} = object …;` (or a surface or fixture) to the scene file, or \
                 rename the scene item to `{name}`"
            )),
        }
    }
}

/// The byte offset of a 1-based line and column (serde_json's column counts bytes).
pub fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let mut start = 0;
    for _ in 1..line {
        match text[start..].find('\n') {
            Some(i) => start += i + 1,
            None => return text.len(),
        }
    }
    let mut offset = (start + column.saturating_sub(1)).min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    offset
}

/// 1-based line and column (bytes) of an offset.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

/// Where a JSON key or string value is written: the offset of the `n`-th (0-based) occurrence
/// of `"needle"` in the text, or of the first one, or 0. serde_json keeps no positions; this is
/// for pointing a diagnostic, not for reading.
pub fn locate(text: &str, needle: &str, n: usize) -> usize {
    let all = occurrences(text, needle);
    all.get(n).or(all.first()).copied().unwrap_or(0)
}

/// The offsets of every occurrence of the JSON string `"needle"` in the text.
pub fn occurrences(text: &str, needle: &str) -> Vec<usize> {
    let quoted = serde_quote(needle);
    text.match_indices(&quoted).map(|(i, _)| i).collect()
}

/// The JSON spelling of a string (quotes and backslashes escaped).
fn serde_quote(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
