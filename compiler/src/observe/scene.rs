//! The scene of a demonstration, as an lfoc scene block (`scene.lfo`). Observation copies the
//! block into the program it writes, verbatim, and reads from it only what recognition and
//! parameter extraction need: every item's name and kind, the position after `at`, and the
//! `handle` position of drawers and doors (the point a hand grasps), plus the hand model of an
//! optional `hand LATERALITY MODEL;` line.
//!
//! This index reads the items lexically (one `NAME = KIND …;` per item); the full meaning of a
//! scene is the checker's business, which checks the written program as a whole.

use crate::diag::Diagnostic;
use crate::geometry::Vec3;
use crate::span::Span;

/// The hand model written when `scene.lfo` has no `hand` line.
pub const DEFAULT_HAND_MODEL: &str = "shadow_lite";

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ItemKind {
    Surface,
    Object,
    Fixture,
    Drawer,
    Door,
    Other,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SceneItem {
    pub name: String,
    pub kind: ItemKind,
    /// The position after `at` (world, m), if the item has one.
    pub position: Option<Vec3>,
    /// The `handle` position of a drawer or door (world, m).
    pub handle: Option<Vec3>,
    /// The `travel` of a drawer (m).
    pub travel: Option<f64>,
}

impl SceneItem {
    /// Where a hand grasps the item: its handle if it has one, else its position.
    pub fn grasp_point(&self) -> Option<Vec3> {
        self.handle.or(self.position)
    }

    /// Objects, drawers and doors can be grasped; surfaces and fixtures cannot.
    pub fn graspable(&self) -> bool {
        matches!(
            self.kind,
            ItemKind::Object | ItemKind::Drawer | ItemKind::Door
        )
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct SceneIndex {
    /// `scene.lfo` from its start through the `}` that closes the scene block.
    pub block_text: String,
    pub hand_model: String,
    pub items: Vec<SceneItem>,
}

impl SceneIndex {
    pub fn parse(text: &str) -> Result<SceneIndex, Diagnostic> {
        let code = strip_comments(text);
        let Some((open, close)) = scene_block(&code) else {
            return Err(Diagnostic::error(
                "lfoc::observe::scene",
                "scene.lfo has no `scene { … }` block",
            )
            .with_label(Span::new(0, text.len().min(1)), "expected a scene block")
            .with_help("write the demonstration's scene as in examples/place_on_plate.lfo"));
        };
        let mut items = Vec::new();
        let mut at = open + 1;
        for piece in code[open + 1..close].split(';') {
            let start = at;
            at += piece.len() + 1;
            let Some((name, rest)) = piece.split_once('=') else {
                if piece.trim().is_empty() {
                    continue;
                }
                return Err(item_error(text, start, piece, "expected `NAME = KIND …;`"));
            };
            let name = name.trim().to_owned();
            let mut words = rest.split_whitespace();
            let kind = match words.next() {
                Some("surface") => ItemKind::Surface,
                Some("object") => ItemKind::Object,
                Some("fixture") => ItemKind::Fixture,
                Some("drawer") => ItemKind::Drawer,
                Some("door") => ItemKind::Door,
                _ => ItemKind::Other,
            };
            let position = vector_after(rest, "at")
                .transpose()
                .map_err(|m| item_error(text, start, piece, &m))?;
            let handle = vector_after(rest, "handle")
                .transpose()
                .map_err(|m| item_error(text, start, piece, &m))?;
            let travel = length_after(rest, "travel")
                .transpose()
                .map_err(|m| item_error(text, start, piece, &m))?;
            items.push(SceneItem {
                name,
                kind,
                position,
                handle,
                travel,
            });
        }
        let after = &code[close + 1..];
        let hand_model = after
            .split(';')
            .map(|s| s.split_whitespace().collect::<Vec<_>>())
            .find(|w| w.len() == 3 && w[0] == "hand")
            .map_or(DEFAULT_HAND_MODEL.to_owned(), |w| w[2].to_owned());
        Ok(SceneIndex {
            block_text: text[..=close].to_owned(),
            hand_model,
            items,
        })
    }

    pub fn item(&self, name: &str) -> Option<&SceneItem> {
        self.items.iter().find(|i| i.name == name)
    }

    pub fn names(&self) -> Vec<String> {
        self.items.iter().map(|i| i.name.clone()).collect()
    }
}

fn item_error(text: &str, start: usize, piece: &str, why: &str) -> Diagnostic {
    let lead = piece.len() - piece.trim_start().len();
    let span = Span::new(
        start + lead,
        (start + piece.trim_end().len()).min(text.len()),
    );
    Diagnostic::error(
        "lfoc::observe::scene",
        format!("cannot read this scene item: {why}"),
    )
    .with_label(span, why)
    .with_help("scene items are `NAME = KIND … at (x, y, z) …;`, as `lfoc fmt` prints them")
}

/// The text with every `//` comment blanked out (same length, so offsets still hold).
fn strip_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        match line.find("//") {
            Some(i) => {
                out.push_str(&line[..i]);
                out.extend(
                    line[i..]
                        .chars()
                        .map(|c| if c == '\n' { '\n' } else { ' ' }),
                );
            }
            None => out.push_str(line),
        }
    }
    out
}

/// Byte offsets of the scene block's `{` and its closing `}`.
fn scene_block(code: &str) -> Option<(usize, usize)> {
    let mut search = 0;
    while let Some(i) = code[search..].find("scene") {
        let kw = search + i;
        let after = code[kw + 5..].trim_start();
        let boundary = kw == 0 || !code[..kw].ends_with(|c: char| c.is_alphanumeric() || c == '_');
        if boundary && after.starts_with('{') {
            let open = code.len() - after.len();
            let close = open + code[open..].find('}')?;
            return Some((open, close));
        }
        search = kw + 5;
    }
    None
}

/// The vector `(x, y, z)` after the word `keyword`, converted to metres.
fn vector_after(rest: &str, keyword: &str) -> Option<Result<Vec3, String>> {
    let mut search = 0;
    while let Some(i) = rest[search..].find(keyword) {
        let at = search + i;
        let before_ok = at == 0 || !rest[..at].ends_with(|c: char| c.is_alphanumeric() || c == '_');
        let tail = &rest[at + keyword.len()..];
        let trimmed = tail.trim_start();
        if before_ok && trimmed.starts_with('(') && tail.len() > trimmed.len() {
            return Some(parse_vector(trimmed));
        }
        search = at + keyword.len();
    }
    None
}

/// The length `NUMBER UNIT` after the word `keyword`, converted to metres.
fn length_after(rest: &str, keyword: &str) -> Option<Result<f64, String>> {
    let mut words = rest.split_whitespace();
    words.find(|w| *w == keyword)?;
    let number = words.next()?;
    let Ok(value) = number.parse::<f64>() else {
        return Some(Err(format!("`{number}` after `{keyword}` is not a number")));
    };
    let scale = words.next().and_then(unit_scale).unwrap_or(1.0);
    Some(Ok(value * scale))
}

fn parse_vector(text: &str) -> Result<Vec3, String> {
    let close = text.find(')').ok_or("a vector is missing its `)`")?;
    let inside = &text[1..close];
    let outer_unit = text[close + 1..]
        .split_whitespace()
        .next()
        .and_then(unit_scale);
    let mut values = Vec::new();
    for component in inside.split(',') {
        let mut words = component.split_whitespace();
        let number = words.next().ok_or("an empty vector component")?;
        let value: f64 = number
            .parse()
            .map_err(|_| format!("`{number}` is not a number"))?;
        let scale = words
            .next()
            .and_then(unit_scale)
            .or(outer_unit)
            .unwrap_or(1.0);
        values.push(value * scale);
    }
    match values[..] {
        [x, y, z] => Ok(Vec3::new(x, y, z)),
        _ => Err(format!(
            "a position has 3 components, this one has {}",
            values.len()
        )),
    }
}

fn unit_scale(word: &str) -> Option<f64> {
    match word.trim_end_matches(|c: char| !c.is_alphanumeric()) {
        "m" => Some(1.0),
        "cm" => Some(0.01),
        "mm" => Some(0.001),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = "// demo\nscene {\n  table = surface plane +z 0 m;\n  // at (9, 9, 9)\n  box = object box(6 cm, 4 cm, 10 cm) at (0, -0.1, 0.05) on table;\n  drawer = drawer box(14 cm, 30 cm, 8 cm) at (8 cm, 0 cm, 4 cm) rails -x travel 10 cm handle (0, 0, 0.05);\n}\nhand left parallel_gripper;\n";

    #[test]
    fn indexes_items_and_hand_model() {
        let s = SceneIndex::parse(SCENE).unwrap();
        assert_eq!(s.names(), ["table", "box", "drawer"]);
        assert_eq!(s.items[0].kind, ItemKind::Surface);
        assert_eq!(s.items[1].position, Some(Vec3::new(0.0, -0.1, 0.05)));
        let d = &s.items[2];
        assert!((d.position.unwrap() - Vec3::new(0.08, 0.0, 0.04)).norm() < 1e-12);
        assert_eq!(d.grasp_point(), Some(Vec3::new(0.0, 0.0, 0.05)));
        assert!((d.travel.unwrap() - 0.1).abs() < 1e-12);
        assert_eq!(s.items[1].travel, None);
        assert_eq!(s.hand_model, "parallel_gripper");
        assert!(s.block_text.ends_with('}'));
    }

    #[test]
    fn missing_block_is_reported() {
        assert!(SceneIndex::parse("hand right x;").is_err());
    }
}
