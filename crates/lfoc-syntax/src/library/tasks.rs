//! Task signatures: what each task keyword accepts, read from `[task.NAME]` tables of
//! `stdlib/tasks.toml` (or of any extra TOML text given to [`super::Library`]).
//!
//! A signature's `syntax` is a small pattern (documented at the top of `stdlib/tasks.toml` and in
//! docs/language.md): literal keywords, `name:kind` slots and `[ ... ]` optional groups. The
//! parser's binder walks it; `fmt` walks it again to print the canonical form.
//!
//! To add a field to a task table (the checker's preconditions and effects, for example), add it
//! to [`TaskEntry`] (the serde mirror of the TOML table) and to [`TaskSignature`], and convert it
//! in [`TaskSignature::from_entry`]. Unknown fields are rejected, so a misspelt field in a data file
//! is an error rather than silently ignored.

use std::fmt;

use serde::Deserialize;

/// The serde mirror of one `[task.NAME]` table. Only this module sees it.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TaskEntry {
    #[serde(default)]
    pub summary: String,
    #[serde(default)]
    pub aliases: Vec<String>,
    pub syntax: String,
    /// The checker's preconditions and effects (`library/typing.rs`).
    #[serde(default)]
    pub typing: Option<super::typing::TaskTyping>,
}

/// The serde mirror of the `[common]` table: the clauses every task accepts.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CommonEntry {
    pub syntax: String,
}

/// One task kind. Invariant: `name` and every alias are identifiers, and the slot names of
/// `syntax` are unique and distinct from those of the library's common clauses.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskSignature {
    /// The canonical keyword, the table's name (`ptg12`).
    pub name: String,
    /// Other spellings accepted for the keyword (`stg12`); the program keeps the spelling used.
    pub aliases: Vec<String>,
    /// One line for `--help`-style listings and docs.
    pub summary: String,
    /// The concrete syntax after the keyword.
    pub syntax: Pattern,
    /// What the checker requires and does for this task; `None` for a kind with no typing.
    pub typing: Option<super::typing::TaskTyping>,
}

impl TaskSignature {
    pub(super) fn from_entry(name: &str, entry: TaskEntry) -> Result<Self, String> {
        check_identifier(name).map_err(|e| format!("task name `{name}`: {e}"))?;
        for alias in &entry.aliases {
            check_identifier(alias).map_err(|e| format!("alias `{alias}`: {e}"))?;
        }
        let syntax = Pattern::parse(&entry.syntax)?;
        if let Some(typing) = &entry.typing {
            let mut known = syntax.slots().map(|s| s.name.as_str());
            if let Some(missing) = typing
                .slot_names()
                .into_iter()
                .find(|n| !syntax.slots().any(|s| s.name == *n))
            {
                let slots: Vec<&str> = known.by_ref().collect();
                return Err(format!(
                    "typing names slot `{missing}`, which the syntax does not have (slots: {})",
                    quote_list(&slots)
                ));
            }
        }
        Ok(TaskSignature {
            name: name.to_owned(),
            aliases: entry.aliases,
            summary: entry.summary,
            syntax,
            typing: entry.typing,
        })
    }
}

/// A syntax pattern: elements matched left to right.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Pattern {
    pub elements: Vec<Element>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Element {
    /// A literal word that must appear as written.
    Keyword(String),
    /// One value stored under the slot's name.
    Slot(Slot),
    /// An optional group. Invariant: non-empty, not nested, and it begins with a keyword or a
    /// slot whose kind has a leading word (`laban`), so the binder decides with one token.
    Optional(Vec<Element>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Slot {
    pub name: String,
    pub kind: SlotKind,
}

/// What a slot accepts. The binder turns each into one `ast::Value` variant.
#[derive(Clone, Debug, PartialEq)]
pub enum SlotKind {
    /// The name of a scene object.
    Object,
    /// The name of a scene surface (or of an object used as one, such as a plate).
    Surface,
    /// `+z`, `-x`, `z`, a named direction (`up`), or a unitless vector.
    Direction,
    /// A quantity with a length unit (`m`, `cm`, `mm`).
    Length,
    /// A quantity with an angle unit (`deg`, `rad`).
    Angle,
    /// A plain number without unit.
    Number,
    /// A vector `(x, y, z)`, metres unless a length unit follows it.
    Position,
    /// A list of positions `[(x, y, z), ...]`.
    Points,
    /// `laban(upper: DIR, fore: DIR)`, two of the 26 Labanotation directions.
    Laban,
    /// A scene shape: `box(..)`, `cylinder(..)` or `superquadric(..)`.
    Shape,
    /// One word out of a fixed list.
    Enum(Vec<String>),
}

impl SlotKind {
    fn parse(text: &str) -> Result<SlotKind, String> {
        Ok(match text {
            "object" => SlotKind::Object,
            "surface" => SlotKind::Surface,
            "direction" => SlotKind::Direction,
            "length" => SlotKind::Length,
            "angle" => SlotKind::Angle,
            "number" => SlotKind::Number,
            "position" => SlotKind::Position,
            "points" => SlotKind::Points,
            "laban" => SlotKind::Laban,
            "shape" => SlotKind::Shape,
            _ => {
                let options = text
                    .strip_prefix("enum(")
                    .and_then(|rest| rest.strip_suffix(')'))
                    .ok_or_else(|| {
                        format!(
                            "unknown slot kind `{text}` (known: object, surface, direction, length, \
                             angle, number, position, points, laban, shape, enum(a,b,...))"
                        )
                    })?;
                let words: Vec<String> = options.split(',').map(|w| w.trim().to_owned()).collect();
                for w in &words {
                    check_identifier(w).map_err(|e| format!("enum word `{w}`: {e}"))?;
                }
                SlotKind::Enum(words)
            }
        })
    }

    /// How a user would name what is expected here, for diagnostics.
    pub fn describe(&self) -> String {
        match self {
            SlotKind::Object => "an object name".into(),
            SlotKind::Surface => "a surface name".into(),
            SlotKind::Direction => "a direction such as `+z`, `up` or `(0, 0, 1)`".into(),
            SlotKind::Length => "a length such as `10 cm`".into(),
            SlotKind::Angle => "an angle such as `90 deg`".into(),
            SlotKind::Number => "a number".into(),
            SlotKind::Position => "a position `(x, y, z)`".into(),
            SlotKind::Points => "a list of points `[(x, y, z), ...]`".into(),
            SlotKind::Laban => "`laban(upper: ..., fore: ...)`".into(),
            SlotKind::Shape => "a shape: `box(..)`, `cylinder(..)` or `superquadric(..)`".into(),
            SlotKind::Enum(words) => format!("one of {}", quote_list(words)),
        }
    }
}

impl fmt::Display for SlotKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SlotKind::Object => f.write_str("object"),
            SlotKind::Surface => f.write_str("surface"),
            SlotKind::Direction => f.write_str("direction"),
            SlotKind::Length => f.write_str("length"),
            SlotKind::Angle => f.write_str("angle"),
            SlotKind::Number => f.write_str("number"),
            SlotKind::Position => f.write_str("position"),
            SlotKind::Points => f.write_str("points"),
            SlotKind::Laban => f.write_str("laban"),
            SlotKind::Shape => f.write_str("shape"),
            SlotKind::Enum(words) => write!(f, "enum({})", words.join(",")),
        }
    }
}

/// `` `a`, `b` or `c` `` for messages.
pub fn quote_list(words: &[impl AsRef<str>]) -> String {
    let quoted: Vec<String> = words.iter().map(|w| format!("`{}`", w.as_ref())).collect();
    match quoted.len() {
        0 => String::new(),
        1 => quoted[0].clone(),
        n => format!("{} or {}", quoted[..n - 1].join(", "), quoted[n - 1]),
    }
}

impl Pattern {
    /// Parse pattern text such as `onto surface:surface [surface axis:direction]`.
    pub fn parse(text: &str) -> Result<Pattern, String> {
        let mut top: Vec<Element> = Vec::new();
        let mut group: Option<Vec<Element>> = None;
        for token in tokens(text) {
            match token {
                "[" if group.is_some() => return Err("optional groups cannot nest".into()),
                "[" => group = Some(Vec::new()),
                "]" => {
                    let elements = group.take().ok_or("`]` without `[`")?;
                    match elements.first() {
                        None => return Err("empty optional group `[]`".into()),
                        Some(Element::Keyword(_)) => {}
                        Some(Element::Slot(Slot {
                            kind: SlotKind::Laban,
                            ..
                        })) => {}
                        Some(_) => {
                            return Err(
                                "an optional group must begin with a keyword (or a laban slot)"
                                    .into(),
                            )
                        }
                    }
                    top.push(Element::Optional(elements));
                }
                word => {
                    let element = match word.split_once(':') {
                        Some((name, kind)) => {
                            check_identifier(name).map_err(|e| format!("slot `{name}`: {e}"))?;
                            Element::Slot(Slot {
                                name: name.to_owned(),
                                kind: SlotKind::parse(kind)?,
                            })
                        }
                        None => {
                            check_identifier(word).map_err(|e| format!("keyword `{word}`: {e}"))?;
                            Element::Keyword(word.to_owned())
                        }
                    };
                    match group.as_mut() {
                        Some(g) => g.push(element),
                        None => top.push(element),
                    }
                }
            }
        }
        if group.is_some() {
            return Err("`[` is never closed".into());
        }
        let pattern = Pattern { elements: top };
        let mut names: Vec<&str> = pattern.slots().map(|s| s.name.as_str()).collect();
        names.sort_unstable();
        if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
            return Err(format!("slot `{}` appears twice", w[0]));
        }
        Ok(pattern)
    }

    /// Every slot, in pattern order, including those inside optional groups.
    pub fn slots(&self) -> impl Iterator<Item = &Slot> {
        self.elements.iter().flat_map(|e| match e {
            Element::Slot(s) => std::slice::from_ref(s).iter().collect::<Vec<_>>(),
            Element::Optional(g) => g
                .iter()
                .filter_map(|e| match e {
                    Element::Slot(s) => Some(s),
                    _ => None,
                })
                .collect(),
            Element::Keyword(_) => Vec::new(),
        })
    }

    /// The index after the last required element: optional groups from here on may appear in
    /// any order (together with the common clauses).
    pub fn free_order_start(&self) -> usize {
        self.elements
            .iter()
            .rposition(|e| !matches!(e, Element::Optional(_)))
            .map_or(0, |i| i + 1)
    }
}

impl fmt::Display for Pattern {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fn one(e: &Element, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            match e {
                Element::Keyword(k) => f.write_str(k),
                Element::Slot(s) => write!(f, "{}:{}", s.name, s.kind),
                Element::Optional(g) => {
                    f.write_str("[")?;
                    for (i, e) in g.iter().enumerate() {
                        if i > 0 {
                            f.write_str(" ")?;
                        }
                        one(e, f)?;
                    }
                    f.write_str("]")
                }
            }
        }
        for (i, e) in self.elements.iter().enumerate() {
            if i > 0 {
                f.write_str(" ")?;
            }
            one(e, f)?;
        }
        Ok(())
    }
}

/// Split pattern text into `[`, `]` and words; `enum(a, b)` stays one word.
fn tokens(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b' ' | b'\t' | b'\n' | b'\r' => i += 1,
            b'[' | b']' => {
                out.push(&text[i..i + 1]);
                i += 1;
            }
            _ => {
                let start = i;
                let mut depth = 0usize;
                while i < bytes.len() {
                    match bytes[i] {
                        b'(' => depth += 1,
                        b')' => depth = depth.saturating_sub(1),
                        b' ' | b'\t' | b'\n' | b'\r' | b'[' | b']' if depth == 0 => break,
                        _ => {}
                    }
                    i += 1;
                }
                out.push(&text[start..i]);
            }
        }
    }
    out
}

pub(super) fn check_identifier(word: &str) -> Result<(), String> {
    let mut chars = word.chars();
    let first_ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    if first_ok && chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        Ok(())
    } else {
        Err("not an identifier (letters, digits and `_`, not starting with a digit)".into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pattern_round_trips_through_display() {
        let text =
            "object:object grasp_type:enum(passive,active,lazy) [approach approach:direction]";
        let p = Pattern::parse(text).unwrap();
        assert_eq!(p.to_string(), text);
        assert_eq!(p.slots().count(), 3);
        assert_eq!(p.free_order_start(), 2);
    }

    #[test]
    fn bad_patterns_are_rejected_with_reasons() {
        for (text, why) in [
            ("[x:length]", "must begin with a keyword"),
            ("[a [b c:length]]", "cannot nest"),
            ("a x:meters", "unknown slot kind"),
            ("a x:length b x:angle", "appears twice"),
            ("[a x:length", "never closed"),
            ("9a", "not an identifier"),
        ] {
            let err = Pattern::parse(text).unwrap_err();
            assert!(err.contains(why), "{text}: {err}");
        }
    }
}
