//! The `task_cohesion` envelope that the ChatGPT and GPT-4V planners share:
//! `{"task_cohesion": {"task_sequence": [..], "step_instructions": [..], ...}, ...}`.
//! This file reads the envelope into calls (`name(args)`) with their steps; the format
//! modules give the calls meaning.

use std::collections::BTreeMap;

use super::error::{line_col, locate, occurrences, ImportError};
use super::json::Json;
use super::plan::{bare_name, parse_state, State, Step};

/// One `task_sequence` entry split into its action name and arguments.
pub struct Call {
    pub name: String,
    pub args: Vec<String>,
    pub step: Step,
    /// Where the entry is written in the plan text.
    pub offset: usize,
}

/// Read `task_cohesion.task_sequence` (and the instructions beside it) into calls.
pub fn calls(text: &str, root: &Json, format: &'static str) -> Result<Vec<Call>, ImportError> {
    let not_format = |path: &str, key: &str, expected: &str, found: &str| {
        let offset = if key.is_empty() {
            0
        } else {
            locate(text, key, 0)
        };
        let (line, column) = line_col(text, offset);
        ImportError::NotFormat {
            format,
            offset,
            line,
            column,
            path: path.to_owned(),
            expected: expected.to_owned(),
            found: found.to_owned(),
        }
    };
    let Json::Object(_) = root else {
        return Err(not_format("", "", "an object", root.kind()));
    };
    let Some(cohesion) = root.get("task_cohesion") else {
        return Err(not_format(
            "task_cohesion",
            "",
            "an object with `task_sequence`",
            "no such key",
        ));
    };
    let Some(seq) = cohesion.get("task_sequence") else {
        return Err(not_format(
            "task_cohesion.task_sequence",
            "task_cohesion",
            "an array of action strings",
            "no such key",
        ));
    };
    let Some(items) = seq.as_array() else {
        return Err(not_format(
            "task_cohesion.task_sequence",
            "task_sequence",
            "an array of action strings",
            seq.kind(),
        ));
    };
    let instructions = cohesion.get("step_instructions").and_then(Json::as_array);
    let mut out = Vec::new();
    // The n-th occurrence of the same action text, so repeated steps point at their own line;
    // each distinct action's offsets are found once (a long plan repeats a few actions).
    let mut seen: BTreeMap<String, (usize, Vec<usize>)> = BTreeMap::new();
    for (i, item) in items.iter().enumerate() {
        let path = format!("task_cohesion.task_sequence[{i}]");
        let Some(action) = item.as_str() else {
            return Err(not_format(
                &path,
                "task_sequence",
                "an action string such as \"move_hand()\"",
                item.kind(),
            ));
        };
        let (nth, offsets) = seen
            .entry(action.to_owned())
            .or_insert_with(|| (0, occurrences(text, action)));
        let offset = offsets.get(*nth).or(offsets.first()).copied().unwrap_or(0);
        *nth += 1;
        let step = Step {
            index: i,
            path,
            action: action.to_owned(),
            instruction: instructions
                .and_then(|list| list.get(i))
                .and_then(Json::as_str)
                .map(str::to_owned),
        };
        let Some((name, args)) = split_call(action) else {
            return Err(ImportError::BadArguments {
                offset,
                step: Box::new(step),
                expected: "`name(arguments)`",
            });
        };
        out.push(Call {
            name,
            args,
            step,
            offset,
        });
    }
    Ok(out)
}

/// `move_hand(right)` → (`move_hand`, [`right`]); `Put(<can>, <tray>)` → (`Put`, [`can`,
/// `tray`]); `MoveHand("near the can")` → (`MoveHand`, [`near the can`]). Hyphens in the
/// name become underscores (`move-hand`, seen in a dual-arm example).
pub fn split_call(text: &str) -> Option<(String, Vec<String>)> {
    let t = text.trim();
    let (name, rest) = match t.find('(') {
        Some(i) => (&t[..i], &t[i + 1..]),
        None => (t, ")"),
    };
    let inner = rest.trim_end().strip_suffix(')')?;
    let mut args = Vec::new();
    let mut current = String::new();
    let mut quoted = false;
    for c in inner.chars() {
        match c {
            '"' | '\'' => quoted = !quoted,
            ',' if !quoted => args.push(std::mem::take(&mut current)),
            c => current.push(c),
        }
    }
    args.push(current);
    let args: Vec<String> = args
        .iter()
        .map(|a| bare_name(a))
        .filter(|a| !a.is_empty())
        .collect();
    let name = name.trim().replace('-', "_");
    if name.is_empty() {
        return None;
    }
    Some((name, args))
}

/// `{"<juice>": "on_something(<shelf_bottom>)"}` maps (both `object_states` and `asset_states`)
/// → (name, state, text). States lfoc has no use for (`next_to(<x>)`) are left out.
pub fn states(env: Option<&Json>) -> Vec<(String, State, String)> {
    let mut out = Vec::new();
    let Some(env) = env else { return out };
    for key in ["asset_states", "object_states"] {
        if let Some(Json::Object(map)) = env.get(key) {
            for (name, value) in map {
                let texts: Vec<&str> = match value {
                    Json::String(s) => vec![s.as_str()],
                    Json::Array(items) => items.iter().filter_map(Json::as_str).collect(),
                    _ => Vec::new(),
                };
                for t in texts {
                    if let Some(state) = parse_state(t) {
                        out.push((bare_name(name), state, t.to_owned()));
                    }
                }
            }
        }
    }
    out
}

/// The bare names of an environment's list `key` (`assets`, `objects`), in order.
pub fn names(env: Option<&Json>, key: &str) -> Vec<String> {
    env.and_then(|e| e.get(key))
        .and_then(Json::as_array)
        .map(|list| {
            list.iter()
                .filter_map(Json::as_str)
                .map(bare_name)
                .collect()
        })
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calls_split_into_names_and_bare_arguments() {
        assert_eq!(
            split_call("move_hand()"),
            Some(("move_hand".into(), vec![]))
        );
        assert_eq!(
            split_call("move-hand(right)"),
            Some(("move_hand".into(), vec!["right".into()]))
        );
        assert_eq!(
            split_call("Put(<can>, <tray>)"),
            Some(("Put".into(), vec!["can".into(), "tray".into()]))
        );
        assert_eq!(
            split_call("MoveHand(\"near, the can\")"),
            Some(("MoveHand".into(), vec!["near, the can".into()]))
        );
        assert_eq!(split_call("broken(").map(|c| c.0), None);
    }
}
