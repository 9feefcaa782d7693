//! Recognition: each segment's task from the first verb of its utterance, through the verb
//! table of the LfO daemons (lfo_theory.md §2.1, §6.3), and the scene names it mentions.
//!
//! The text is lower-cased and cut into words at every character that is not a letter or digit.
//! Discourse fillers and pronouns ("now", "okay", "I'll", "let's") are skipped; the first other
//! word is the verb. It is reduced to its lemma by trying its inflections in turn (`grabbing`
//! → `grab`, `placed` → `place`, `carries` → `carry`, `brought` → `bring`) and looked up in
//! [`VERBS`]. A word that is not a known verb is a diagnostic listing the known ones.
//!
//! A scene name is mentioned when its head word (the last of its `_`-separated words) is said,
//! by itself, in the plural or by a synonym ([`SYNONYMS`]); partial names count ("the upper
//! board"), and names the words leave tied are all kept for the geometry to decide
//! (`params`). Grasp types are recorded when said: power/passive, precision/active, hook/lazy.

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

/// Words that name the same thing in a demonstrator's mouth and in a scene (each group is
/// one meaning): "the mug" is the scene's `cup`, "the top board" its `shelf_upper_board`.
pub const SYNONYMS: &[&[&str]] = &[
    &["cup", "mug", "glass"],
    &["board", "shelf", "plank", "rack"],
    &["upper", "top", "higher", "high", "upstairs"],
    &["lower", "bottom", "low"],
    &["middle", "center", "centre"],
    &["plate", "dish", "saucer"],
    &["tray", "platter"],
    &["box", "carton", "package", "block", "cube"],
    &["bottle", "flask"],
    &["can", "tin"],
    &["table", "desk", "counter", "worktop"],
    &["handle", "knob"],
    &["bin", "trash", "basket", "wastebasket"],
    &["sponge", "cloth", "rag"],
];

/// Whether a spoken word says a name's word: the same word, its plural, or a synonym (or a
/// synonym's plural).
pub fn says(spoken: &str, name_word: &str) -> bool {
    let plain = |w: &str| {
        spoken == w || spoken.strip_suffix('s') == Some(w) || spoken.strip_suffix("es") == Some(w)
    };
    plain(name_word)
        || SYNONYMS
            .iter()
            .find(|group| group.contains(&name_word))
            .is_some_and(|group| group.iter().any(|w| plain(w)))
}

/// Scene names mentioned in `words`, in order of mention. A name is mentioned when its head
/// (its last `_`-separated word: `board` of `shelf_upper_board`) is said, by itself or by a
/// synonym; its score is the number of its words said. Partial names are names: "the upper
/// board" mentions `shelf_upper_board` (score 2). Of the names whose head is the same spoken
/// word, only those with the highest score are kept: "the upper board" does not mention
/// `shelf_lower_board` (score 1), but "the board" mentions both, and the caller breaks the tie
/// by geometry.
pub fn mentioned(words: &[String], scene: &SceneIndex) -> Vec<String> {
    // (position of the head word, score, name)
    let mut found: Vec<(usize, usize, String)> = Vec::new();
    for item in &scene.items {
        let lower = item.name.to_lowercase();
        let parts: Vec<&str> = lower.split('_').filter(|p| !p.is_empty()).collect();
        let Some((head, modifiers)) = parts.split_last() else {
            continue;
        };
        let Some(at) = words.iter().position(|w| says(w, head)) else {
            continue;
        };
        let score = 1 + modifiers
            .iter()
            .filter(|m| words.iter().any(|w| says(w, m)))
            .count();
        found.push((at, score, item.name.clone()));
    }
    let best = |at: usize| {
        found
            .iter()
            .filter(|f| f.0 == at)
            .map(|f| f.1)
            .max()
            .unwrap_or(0)
    };
    let mut kept: Vec<(usize, String)> = found
        .iter()
        .filter(|f| f.1 == best(f.0))
        .map(|f| (f.0, f.2.clone()))
        .collect();
    kept.sort();
    kept.into_iter().map(|(_, n)| n).collect()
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

    #[test]
    fn partial_names_and_synonyms_are_mentions_and_ties_are_kept() {
        let scene = SceneIndex::parse(
            "scene { shelf_lower_board = fixture box(1 cm, 1 cm, 1 cm) at (0, 0, 0); shelf_upper_board = fixture box(1 cm, 1 cm, 1 cm) at (0, 0, 0.2); cup = object box(1 cm, 1 cm, 1 cm) at (0, 0, 0); serving_tray = fixture box(1 cm, 1 cm, 1 cm) at (0, 0, 0); }",
        )
        .unwrap();
        let said = |text: &str| mentioned(&words(text), &scene);
        assert_eq!(
            said("put the cup on the upper board"),
            ["cup", "shelf_upper_board"]
        );
        assert_eq!(
            said("put the mug on the top shelf"),
            ["cup", "shelf_upper_board"]
        );
        assert_eq!(said("set it on the bottom board"), ["shelf_lower_board"]);
        assert_eq!(
            said("place it on the board"),
            ["shelf_lower_board", "shelf_upper_board"]
        );
        assert_eq!(said("bring it over the tray"), ["serving_tray"]);
        assert!(said("release it").is_empty());
    }
}
