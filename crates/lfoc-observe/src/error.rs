//! Every message observation can report, in one place (STYLE.md 7). Each function builds one
//! [`Diagnostic`] from the numbers its stage found; the stages never format messages themselves.

use std::path::{Path, PathBuf};

use lfoc_core::diag::Diagnostic;
use lfoc_core::span::{line_col, Span};
use lfoc_core::world::FileError;

use super::TimeRange;

/// A diagnostic together with the demonstration file it is about (its labels are byte spans
/// into that file's text).
#[derive(Clone, Debug, PartialEq)]
pub struct FileDiagnostic {
    pub path: PathBuf,
    pub diagnostic: Diagnostic,
}

pub(crate) fn missing_file(dir: &Path, name: &str, error: &FileError) -> FileDiagnostic {
    // The code says which: a file that is absent, one that is not UTF-8 text, one that cannot
    // be read (a directory, no permission); only the first is "missing".
    let (code, fix) = match error {
        FileError::NotFound { .. } => (
            "lfoc::observe::missing-file",
            format!("`{name}` is missing in {}", dir.display()),
        ),
        FileError::NotUtf8 { .. } => (
            "lfoc::observe::not-utf8",
            format!("`{name}` exists but is not UTF-8 text; save it as UTF-8"),
        ),
        FileError::Io { .. } => (
            "lfoc::observe::unreadable-file",
            format!("`{name}` exists but cannot be read; check that it is a file you may read"),
        ),
        FileError::TooLarge { .. } | FileError::BinaryTooLarge { .. } => (
            "lfoc::io::too-large",
            format!("`{name}` is larger than the input limit; if it is meant, raise the limit with --max-input-size"),
        ),
    };
    FileDiagnostic {
        path: dir.join(name),
        diagnostic: Diagnostic::error(
            code,
            format!("cannot read the demonstration file `{name}`: {error}"),
        )
        .with_help(format!(
            "a demonstration folder holds body.json, transcript.json, camera.json and scene.lfo \
             (docs/observe.md); {fix}"
        )),
    }
}

/// A serde_json error (syntax or shape) as a diagnostic with its line and column.
pub(crate) fn json(what: &str, source: &str, error: &serde_json::Error) -> Diagnostic {
    let (line, column) = (error.line(), error.column());
    let offset = offset_of(source, line, column);
    let kind = match error.classify() {
        serde_json::error::Category::Syntax => "malformed JSON",
        serde_json::error::Category::Eof => "JSON ends early",
        serde_json::error::Category::Data => "unexpected JSON content",
        serde_json::error::Category::Io => "unreadable JSON",
    };
    // serde_json appends " at line L column C" to its message; we state the place ourselves.
    let text = error.to_string();
    let reason = text
        .rsplit_once(" at line ")
        .map_or(text.as_str(), |(head, _)| head);
    Diagnostic::error(
        "lfoc::observe::json",
        format!("{kind} in the {what} at line {line}, column {column}: {reason}"),
    )
    .with_label(char_at(source, offset), reason)
    .with_help(format!(
        "the {what} must be the JSON documented in docs/observe.md"
    ))
}

/// The span of the whole character at byte `offset` (moved back to its first byte), so a label
/// never ends inside a multi-byte character; empty at the end of the text.
fn char_at(source: &str, offset: usize) -> Span {
    let mut start = offset.min(source.len());
    while !source.is_char_boundary(start) {
        start -= 1;
    }
    let len = source[start..].chars().next().map_or(0, char::len_utf8);
    Span::new(start, start + len)
}

/// The byte offset of a 1-based line and column (serde_json counts columns in bytes).
fn offset_of(source: &str, line: usize, column: usize) -> usize {
    let mut start = 0;
    for _ in 1..line.max(1) {
        match source[start..].find('\n') {
            Some(i) => start += i + 1,
            None => return source.len(),
        }
    }
    (start + column.saturating_sub(1)).min(source.len())
}

/// A problem in a value that parsed as JSON but is out of range (a joint count, a quaternion).
pub(crate) fn bad_value(code: &'static str, message: String, help: String) -> Diagnostic {
    Diagnostic::error(code, message).with_help(help)
}

pub(crate) fn camera_not_unit([x, y, z, w]: [f64; 4], norm: f64) -> Diagnostic {
    Diagnostic::error(
        "lfoc::observe::camera",
        format!(
            "the camera rotation [{x}, {y}, {z}, {w}] (x, y, z, w) is not a unit quaternion \
             (norm {norm:.6})"
        ),
    )
    .with_help("write `rotation_xyzw` as a unit quaternion, w last".to_string())
}

/// `rotation_wxyz`, the key before lfoc's one quaternion order: refused, with the rewrite.
pub(crate) fn camera_wxyz([w, x, y, z]: [f64; 4]) -> Diagnostic {
    Diagnostic::error(
        "lfoc::observe::camera",
        "`rotation_wxyz` (w first) is no longer read: lfoc writes every quaternion w last",
    )
    .with_help(format!(
        "write the same rotation as `\"rotation_xyzw\": [{x}, {y}, {z}, {w}]` \
         (docs/cli.md, \"Quaternions\")"
    ))
}

pub(crate) fn camera_no_rotation() -> Diagnostic {
    Diagnostic::error(
        "lfoc::observe::camera",
        "the camera transform has no rotation: `world_from_camera` needs `rotation_xyzw`",
    )
    .with_help(
        "add `\"rotation_xyzw\": [x, y, z, w]`, the camera's orientation in the world as a unit \
         quaternion, w last"
            .to_string(),
    )
}

pub(crate) fn no_frames() -> Diagnostic {
    Diagnostic::error(
        "lfoc::observe::no-frames",
        "the body recording has no frames",
    )
    .with_help("record the demonstration again; the offline processor wrote an empty `frames` list")
}

pub(crate) fn no_body(frames: usize) -> Diagnostic {
    Diagnostic::error(
        "lfoc::observe::no-body",
        format!("no body was tracked in any of the {frames} frames of the recording"),
    )
    .with_note("observation needs the demonstrator's shoulders, arms and hands in view")
    .with_help("record again with the demonstrator facing the camera, within 0.5–4 m of it")
}

pub(crate) fn gap(from: f64, to: f64, max: f64, body_id: u32) -> Diagnostic {
    Diagnostic::error(
        "lfoc::observe::gap",
        format!(
            "the demonstrator (body {body_id}) is missing from the recording for {:.2} s, from \
             t = {from:.2} s to t = {to:.2} s",
            to - from
        ),
    )
    .with_note(format!(
        "gaps of up to {max:.2} s (a few dropped frames) are bridged by interpolation; a longer \
         gap hides the hand's motion, so its stops cannot be found"
    ))
    .with_help("record this part of the demonstration again, keeping the demonstrator in view")
}

pub(crate) const TOO_SHORT: &str = "lfoc::observe::too-short";

pub(crate) fn too_short(frames: usize, seconds: f64) -> Diagnostic {
    Diagnostic::error(
        TOO_SHORT,
        format!("the recording is too short to segment: {frames} frames, {seconds:.2} s"),
    )
    .with_help("a demonstration needs at least one motion between two stops of 0.3 s or more")
}

/// `hands`: (side, speed peak, noise floor, threshold), m/s, for each hand examined.
pub(crate) fn no_motion(seconds: f64, hands: &[(&str, f64, f64, f64)]) -> Diagnostic {
    let examined: Vec<String> = hands
        .iter()
        .map(|(side, peak, floor, threshold)| {
            format!(
                "the {side} hand's speed peaks at {peak:.3} m/s (noise floor {floor:.3} m/s, a \
                 motion must peak above {threshold:.3} m/s)"
            )
        })
        .collect();
    Diagnostic::error(
        "lfoc::observe::no-motion",
        format!(
            "neither of the demonstrator's hands moves in the {seconds:.2} s of the recording: {}",
            examined.join("; ")
        ),
    )
    .with_help("each task is one motion of a hand between two stops; none was found")
}

pub(crate) fn segment_without_utterance(index: usize, time: TimeRange) -> Diagnostic {
    Diagnostic::error(
        "lfoc::observe::transcript-mismatch",
        format!(
            "the transcript does not line up with the motion: motion {} (t = {:.2}–{:.2} s) has \
             no utterance",
            index + 1,
            time.start,
            time.end
        ),
    )
    .with_note(
        "each motion between two stops is one task, named by the utterance spoken from the \
         previous motion's speed peak to its own",
    )
    .with_help("check that the transcript's times are seconds from the recording's first frame")
}

pub(crate) fn utterance_without_segment(text: &str, time: TimeRange, last: f64) -> Diagnostic {
    Diagnostic::error(
        "lfoc::observe::transcript-mismatch",
        format!(
            "the transcript does not line up with the motion: the utterance \"{text}\" \
             (t = {:.2}–{:.2} s) comes after the last motion (its speed peak is at t = {last:.2} s)",
            time.start, time.end
        ),
    )
    .with_help("check that the transcript's times are seconds from the recording's first frame")
}

pub(crate) fn unknown_verb(word: &str, text: &str, time: TimeRange, known: &[&str]) -> Diagnostic {
    Diagnostic::error(
        "lfoc::observe::unknown-verb",
        format!(
            "unknown verb `{word}` in \"{text}\" for the motion at t = {:.2}–{:.2} s",
            time.start, time.end
        ),
    )
    .with_note(format!("the verbs observation knows: {}", known.join(", ")))
    .with_help("say the task with one of these verbs, or correct the transcript")
}

pub(crate) fn no_object(kind: &str, text: &str, time: TimeRange, names: &[String]) -> Diagnostic {
    Diagnostic::error(
        "lfoc::observe::no-object",
        format!(
            "the {kind} at t = {:.2}–{:.2} s (\"{text}\") names no object of the scene, and no \
             object is within reach of either hand",
            time.start, time.end
        ),
    )
    .with_note(format!("scene objects: {}", names.join(", ")))
    .with_help("name the object in the utterance, or add it to scene.lfo")
}

pub(crate) fn other_hand_holds(
    task: &str,
    text: &str,
    time: TimeRange,
    side: &str,
    held: &str,
) -> Diagnostic {
    Diagnostic::error(
        "lfoc::observe::nothing-held",
        format!(
            "the `{task}` (\"{text}\") at t = {:.2}–{:.2} s is made by the {side} hand, which \
             holds nothing: the other hand holds `{held}`",
            time.start, time.end
        ),
    )
    .with_help(
        "a program acts with one hand at a time: release the object before the other hand \
         works, or check that the motion is not the other hand's",
    )
}

pub(crate) fn nothing_held(kind: &str, text: &str, time: TimeRange) -> Diagnostic {
    Diagnostic::error(
        "lfoc::observe::nothing-held",
        format!(
            "the {kind} at t = {:.2}–{:.2} s (\"{text}\") comes before any grasp",
            time.start, time.end
        ),
    )
    .with_help("a demonstration starts with a grasp (\"grab the box\")")
}

pub(crate) fn warning_defaulted_grasp(object: &str, time: TimeRange) -> Diagnostic {
    Diagnostic::warning(
        "lfoc::observe::grasp-type-defaulted",
        format!(
            "the grasp of `{object}` at t = {:.2}–{:.2} s does not say its grasp type; wrote \
             `passive` (an enveloping power grasp)",
            time.start, time.end
        ),
    )
    .with_help("say \"with a power / precision / hook grasp\" to record it")
}

pub(crate) fn warning_nearest_object(object: &str, distance: f64, time: TimeRange) -> Diagnostic {
    Diagnostic::warning(
        "lfoc::observe::object-guessed",
        format!(
            "the grasp at t = {:.2}–{:.2} s names no scene object; took `{object}`, the nearest \
             to the hand ({:.1} cm)",
            time.start,
            time.end,
            distance * 100.0
        ),
    )
}

pub(crate) const WORDS_AND_GEOMETRY: &str = "lfoc::observe::words-and-geometry";

/// The words named `said`, the geometry shows `seen`: geometry wins.
pub(crate) fn warning_words_and_geometry(
    task: &str,
    said: &str,
    seen: &str,
    why: &str,
    time: TimeRange,
) -> Diagnostic {
    Diagnostic::warning(
        WORDS_AND_GEOMETRY,
        format!(
            "the {task} at t = {:.2}–{:.2} s is said to be of `{said}`, but the recording shows \
             `{seen}`: `{seen}` is written",
            time.start, time.end
        ),
    )
    .with_note(why.to_owned())
    .with_help(format!(
        "if `{said}` is right, check the scene's positions (scene.lfo) and the camera pose"
    ))
}

/// Byte span of a 1-based line/column, for tests and callers that know a place.
pub fn line_col_of(source: &str, span: Span) -> (usize, usize) {
    line_col(source, span.start)
}
