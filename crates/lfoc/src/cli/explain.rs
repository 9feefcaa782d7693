//! The JSON mirror of the checker's state trace (`lfoc check --explain --format json`). The
//! trace itself does not derive `Serialize` (STYLE.md 5); this is the versioned boundary.

use std::path::Path;

use serde::Serialize;

use crate::check::explain::Trace;

/// The schema name of one file's trace.
pub const SCHEMA: &str = "lfoc.explain/1";

#[derive(Serialize)]
struct JsonTrace<'a> {
    schema: &'static str,
    file: String,
    steps: Vec<JsonStep<'a>>,
}

#[derive(Serialize)]
struct JsonStep<'a> {
    /// 1-based task number; 0 for the initial scene.
    task: usize,
    line: Option<usize>,
    keyword: &'a str,
    hand: &'a str,
    bodies: Vec<JsonBody<'a>>,
}

#[derive(Serialize)]
struct JsonBody<'a> {
    name: &'a str,
    class: &'a str,
    translation: [usize; 3],
    rotation: [usize; 3],
    contacts: &'a [String],
}

pub fn json(path: &Path, trace: &Trace) -> serde_json::Value {
    let steps = trace
        .steps
        .iter()
        .map(|s| JsonStep {
            task: s.task.as_ref().map_or(0, |(i, _, _)| i + 1),
            line: s.task.as_ref().map(|(_, l, _)| *l),
            keyword: s.task.as_ref().map_or("scene", |(_, _, k)| k.as_str()),
            hand: &s.hand,
            bodies: s
                .bodies
                .iter()
                .map(|b| JsonBody {
                    name: &b.name,
                    class: &b.class,
                    translation: [b.translation.0, b.translation.1, b.translation.2],
                    rotation: [b.rotation.0, b.rotation.1, b.rotation.2],
                    contacts: &b.contacts,
                })
                .collect(),
        })
        .collect();
    serde_json::to_value(JsonTrace {
        schema: SCHEMA,
        file: path.display().to_string(),
        steps,
    })
    .expect("trace JSON serialises")
}
