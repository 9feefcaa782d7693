//! Recognition: each segment's task from the first verb of its utterance, through the verb
//! table of the LfO daemons (lfo_theory.md §2.1, §6.3), and the scene names it mentions.
//!
//! The text is lower-cased and cut into words at every character that is not a letter or digit.
//! Discourse fillers and pronouns ("now", "okay", "I'll", "let's") are skipped; the first other
//! word is the verb. It is reduced to its lemma by trying its inflections in turn (`grabbing`
//! → `grab`, `placed` → `place`, `carries` → `carry`, `brought` → `bring`) and looked up in
//! [`VERBS`]. A word that is not a known verb is a diagnostic listing the known ones.
//!
//! A scene name is mentioned when its words (split at `_`) occur in order, the last one maybe
//! plural. Grasp types are recorded when said: power/passive, precision/active, hook/lazy.

use lfoc_check::checked::GraspType;
use lfoc_core::diag::Diagnostic;

use super::scene::SceneIndex;
use super::segment::Segment;
use super::transcript::Utterance;
use super::{TaskKind, TimeRange};

/// The verb table: lemma → task.
pub const VERBS: [(&str, TaskKind); 13] = [
    ("grab", TaskKind::Grasp),
    ("grasp", TaskKind::Grasp),
    ("pick", TaskKind::PickUp),
    ("approach", TaskKind::Bring),
    ("bring", TaskKind::Bring),
    ("set", TaskKind::Bring),
    ("carry", TaskKind::Bring),
    ("return", TaskKind::Bring),
    ("place", TaskKind::Place),
    ("put", TaskKind::Place),
    ("release", TaskKind::Release),
    ("open", TaskKind::Slide),
    ("rotate", TaskKind::Rotate),
];

/// Words skipped before the verb.
const FILLERS: [&str; 36] = [
    "now", "then", "next", "first", "finally", "and", "so", "ok", "okay", "please", "i", "ll",
    "will", "we", "let", "lets", "s", "us", "me", "you", "just", "um", "uh", "alright", "right",
    "im", "m", "am", "going", "to", "gonna", "want", "wanna", "shall", "can", "after",
];

const IRREGULAR: [(&str, &str); 4] = [
    ("brought", "bring"),
    ("carried", "carry"),
    ("puts", "put"),
    ("putting", "put"),
];

/// One segment with its recognised task.
#[derive(Clone, Debug, PartialEq)]
pub struct Recognised {
    pub segment: Segment,
    /// The segment's utterances, joined.
    pub text: String,
    pub kind: TaskKind,
    pub verb: String,
    /// Scene names mentioned, in order of first mention.
    pub mentioned: Vec<String>,
    pub grasp_type: Option<GraspType>,
}

pub fn known_verbs() -> Vec<&'static str> {
    let mut v: Vec<&str> = VERBS.iter().map(|(w, _)| *w).collect();
    v.sort_unstable();
    v
}

pub fn words(text: &str) -> Vec<String> {
    text.to_lowercase()
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(str::to_owned)
        .collect()
}

/// The task of a verb (any inflection), with its lemma.
pub fn verb_task(word: &str) -> Option<(&'static str, TaskKind)> {
    lemma_candidates(word)
        .iter()
        .find_map(|c| VERBS.iter().find(|(v, _)| v == c).copied())
}

fn lemma_candidates(word: &str) -> Vec<String> {
    let mut out = vec![word.to_owned()];
    if let Some((_, l)) = IRREGULAR.iter().find(|(w, _)| *w == word) {
        out.push((*l).to_owned());
    }
    let undouble = |stem: &str| -> Option<String> {
        let b = stem.as_bytes();
        (b.len() >= 2 && b[b.len() - 1] == b[b.len() - 2]).then(|| stem[..stem.len() - 1].into())
    };
    for suffix in ["ing", "ed", "es", "s"] {
        if let Some(stem) = word.strip_suffix(suffix) {
            if stem.is_empty() {
                continue;
            }
            out.push(stem.to_owned());
            out.push(format!("{stem}e"));
            out.extend(undouble(stem));
            if let Some(s) = stem.strip_suffix('i') {
                out.push(format!("{s}y"));
            }
        }
    }
    out
}

/// Scene names mentioned in `words`, in order of first mention.
pub fn mentioned(words: &[String], scene: &SceneIndex) -> Vec<String> {
    let mut found: Vec<(usize, String)> = Vec::new();
    for item in &scene.items {
        let parts: Vec<String> = item
            .name
            .to_lowercase()
            .split('_')
            .map(str::to_owned)
            .collect();
        let hit = (0..words.len()).find(|&i| {
            i + parts.len() <= words.len()
                && parts.iter().enumerate().all(|(k, p)| {
                    let w = &words[i + k];
                    w == p
                        || (k + 1 == parts.len()
                            && (*w == format!("{p}s") || *w == format!("{p}es")))
                })
        });
        if let Some(i) = hit {
            found.push((i, item.name.clone()));
        }
    }
    found.sort();
    found.into_iter().map(|(_, n)| n).collect()
}

fn grasp_type(words: &[String]) -> Option<GraspType> {
    words.iter().find_map(|w| match w.as_str() {
        "power" | "passive" => Some(GraspType::Passive),
        "precision" | "active" => Some(GraspType::Active),
        "hook" | "lazy" => Some(GraspType::Lazy),
        _ => None,
    })
}

pub fn recognise(
    assigned: &[(Segment, Vec<Utterance>)],
    scene: &SceneIndex,
) -> Result<Vec<Recognised>, Vec<Diagnostic>> {
    let mut out = Vec::new();
    let mut problems = Vec::new();
    for (segment, utterances) in assigned {
        let text = utterances
            .iter()
            .map(|u| u.text.trim())
            .collect::<Vec<_>>()
            .join(" ");
        let ws = words(&text);
        let verb_word = ws.iter().find(|w| !FILLERS.contains(&w.as_str()));
        let time = TimeRange {
            start: segment.motion.start,
            end: segment.motion.end,
        };
        let Some((verb, kind)) = verb_word.and_then(|w| verb_task(w)) else {
            let word = verb_word.map_or("(no word)", String::as_str);
            problems.push(super::error::unknown_verb(
                word,
                &text,
                time,
                &known_verbs(),
            ));
            continue;
        };
        out.push(Recognised {
            segment: *segment,
            kind,
            verb: verb.to_owned(),
            mentioned: mentioned(&ws, scene),
            grasp_type: if kind == TaskKind::Grasp {
                grasp_type(&ws)
            } else {
                None
            },
            text,
        });
    }
    if problems.is_empty() {
        Ok(out)
    } else {
        Err(problems)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inflections_reach_the_table() {
        for (word, lemma) in [
            ("grabbing", "grab"),
            ("grabbed", "grab"),
            ("placed", "place"),
            ("places", "place"),
            ("carries", "carry"),
            ("carried", "carry"),
            ("brought", "bring"),
            ("rotating", "rotate"),
            ("released", "release"),
            ("putting", "put"),
            ("opens", "open"),
            ("picking", "pick"),
        ] {
            assert_eq!(verb_task(word).map(|v| v.0), Some(lemma), "{word}");
        }
        assert_eq!(verb_task("wiggle"), None);
    }

    #[test]
    fn scene_names_are_found_in_order() {
        let scene = SceneIndex::parse(
            "scene { table = surface plane +z 0 m; drawer_handle = object box(1 cm, 1 cm, 1 cm) at (0, 0, 0); plate = object box(1 cm, 1 cm, 1 cm) at (0, 0, 0); }",
        )
        .unwrap();
        let ws = words("Put the Drawer handle on the plates, near the table.");
        assert_eq!(mentioned(&ws, &scene), ["drawer_handle", "plate", "table"]);
    }
}
