//! What the lowering search tried, for the note of its final error: the candidates grouped by
//! what stopped them (one line per cause, not one per candidate), so that 24 candidates that
//! all miss the same pose by a few millimetres read as one finding.

use lfoc_core::diag::Diagnostic;

/// Causes listed, each a note of its own (a note is cut at 400 characters when printed).
const CAUSES_SHOWN: usize = 4;
/// Choices named per cause.
const CHOICES_SHOWN: usize = 3;

/// A failure's code, the start of its primary span, and its message without numbers.
pub(super) type CauseKey = (String, Option<usize>, String);

/// The cause of a failed candidate: its first diagnostic's code, where it points, and its
/// message with every number left out (the same pose missed by another distance, the same
/// two bodies at another instant). A collision's two bodies keep their names: a body's name
/// is quoted, and quoted text is kept whole.
pub(super) fn cause_key(d: &Diagnostic) -> CauseKey {
    let mut text = String::with_capacity(d.message.len());
    let mut quoted = false;
    let mut in_number = false;
    for ch in d.message.chars() {
        if ch == '"' || ch == '`' {
            quoted = !quoted;
        }
        let numeric = !quoted && (ch.is_ascii_digit() || (in_number && ch == '.'));
        if numeric {
            if !in_number {
                text.push('#');
            }
            in_number = true;
        } else {
            in_number = false;
            text.push(ch);
        }
    }
    (d.code.to_string(), d.primary_span().map(|s| s.start), text)
}

/// The notes on the candidates tried: `tried` holds, per failed candidate in the order tried,
/// the choice in words (`Choice::describe`) and its first diagnostic.
pub(super) fn notes(tried: &[(String, Option<Diagnostic>)]) -> Vec<String> {
    let mut causes: Vec<(CauseKey, Vec<usize>)> = Vec::new();
    for (i, (_, d)) in tried.iter().enumerate() {
        let key = d
            .as_ref()
            .map_or((String::new(), None, "failed".to_string()), cause_key);
        match causes.iter_mut().find(|(k, _)| *k == key) {
            Some((_, members)) => members.push(i),
            None => causes.push((key, vec![i])),
        }
    }
    let mut out = Vec::new();
    for (_, members) in causes.iter().take(CAUSES_SHOWN) {
        let (_, first) = &tried[members[0]];
        let message = first.as_ref().map_or("failed", |d| d.message.as_str());
        let mut choices: Vec<&str> = members
            .iter()
            .take(CHOICES_SHOWN)
            .map(|&i| tried[i].0.as_str())
            .collect();
        if members.len() > CHOICES_SHOWN {
            choices.push("…");
        }
        out.push(format!(
            "{} of {} candidates ({}): {message}",
            members.len(),
            tried.len(),
            choices.join("; ")
        ));
    }
    if causes.len() > CAUSES_SHOWN {
        let rest: usize = causes[CAUSES_SHOWN..].iter().map(|(_, m)| m.len()).sum();
        let other = causes.len() - CAUSES_SHOWN;
        out.push(format!(
            "and {rest} candidate{} that failed in {other} other way{}",
            if rest == 1 { "" } else { "s" },
            if other == 1 { "" } else { "s" },
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn candidates_failing_alike_are_one_line() {
        let d = |m: &str| Some(Diagnostic::error("lfoc::retarget::unreachable", m));
        let tried = vec![
            (
                "start 0, rolls [0°]".to_string(),
                d("the pose at (0.35, -0.30) misses it by 0.3075 m"),
            ),
            (
                "start 0, rolls [180°]".to_string(),
                d("the pose at (0.35, -0.30) misses it by 0.2064 m"),
            ),
            (
                "start 1, rolls [0°]".to_string(),
                d("link \"RARM_JOINT1_Link\" collides"),
            ),
            (
                "start 1, rolls [90°]".to_string(),
                d("link \"RARM_JOINT2_Link\" collides"),
            ),
        ];
        let notes = notes(&tried);
        assert_eq!(notes.len(), 3, "{notes:#?}");
        assert!(
            notes[0].starts_with("2 of 4 candidates (start 0, rolls [0°]; start 0, rolls [180°])")
        );
    }
}
