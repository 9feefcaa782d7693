//! The whole document: `format`, `hand`, `items`; names unique, `on` resolved; and the check
//! that the scene block it becomes parses.

use lfoc_core::diag::Diagnostic;
use lfoc_core::span::Span;

use super::json::{self, Kind, Value};
use super::read::{is_identifier, list, Reader};
use super::{Item, ItemKind, SceneDoc, FIELD, FORMAT, FORMAT_CODE, JSON, NAME};
use crate::ast::Laterality;
use crate::library::Library;

impl SceneDoc {
    /// Read an `lfoc.scene/1` document (docs/scene.md). Every problem is returned, each with
    /// a span into `text`.
    pub fn from_json(text: &str) -> Result<SceneDoc, Vec<Diagnostic>> {
        let bom = if text.starts_with('\u{feff}') { 3 } else { 0 };
        let root = match json::parse(&text[bom..]) {
            Ok(v) => v,
            Err(e) => {
                let span = Span::new(e.span.start + bom, e.span.end + bom);
                return Err(vec![Diagnostic::error(
                    JSON,
                    format!("the scene file is not JSON: {}", e.message),
                )
                .with_label(span, e.message)
                .with_help("a JSON scene is `{\"format\": \"lfoc.scene/1\", \"items\": [...]}` (docs/scene.md)")]);
            }
        };
        let shift = |s: Span| Span::new(s.start + bom, s.end + bom);
        let mut r = Reader {
            text,
            problems: Vec::new(),
        };
        let doc = r.document(&root);
        for d in &mut r.problems {
            for l in &mut d.labels {
                l.span = shift(l.span);
            }
        }
        match doc {
            Some(doc) if r.problems.is_empty() => Ok(doc),
            _ => Err(r.problems),
        }
    }

    /// Read an `lfoc.scene/1` document and write it as a scene block that the parser accepts
    /// (checked here, so an error is reported at the JSON item it comes from).
    pub fn json_to_lfo(text: &str) -> Result<(SceneDoc, String), Vec<Diagnostic>> {
        let doc = SceneDoc::from_json(text)?;
        let lfo = doc.to_lfo();
        let (_, diagnostics) = crate::parse(&lfo, &Library::standard());
        let errors: Vec<Diagnostic> = diagnostics.into_iter().filter(|d| d.is_error()).collect();
        if errors.is_empty() {
            return Ok((doc, lfo));
        }
        // Item n is line n + 1 of the block: point each error at its item in the JSON.
        let item_spans = item_spans(text);
        Err(errors
            .into_iter()
            .map(|mut d| {
                let line = d.labels.first().map_or(0, |l| {
                    lfo[..l.span.start.min(lfo.len())].matches('\n').count()
                });
                let span = line
                    .checked_sub(1)
                    .and_then(|i| item_spans.get(i).copied())
                    .unwrap_or(Span::new(0, 1.min(text.len())));
                d.labels.clear();
                d.with_label(span, "the scene language rejects this item")
                    .with_note(format!(
                        "as a scene block it reads: {}",
                        lfo.lines().nth(line).unwrap_or("").trim()
                    ))
            })
            .collect())
    }
}

/// The span of each element of `items` in the JSON text (empty when the text does not parse).
fn item_spans(text: &str) -> Vec<Span> {
    let bom = if text.starts_with('\u{feff}') { 3 } else { 0 };
    let Ok(root) = json::parse(&text[bom..]) else {
        return Vec::new();
    };
    let Kind::Object(members) = root.kind else {
        return Vec::new();
    };
    members
        .into_iter()
        .find(|m| m.key == "items")
        .and_then(|m| match m.value.kind {
            Kind::Array(items) => Some(
                items
                    .iter()
                    .map(|i| Span::new(i.span.start + bom, i.span.end + bom))
                    .collect(),
            ),
            _ => None,
        })
        .unwrap_or_default()
}

impl Reader<'_> {
    fn document(&mut self, root: &Value) -> Option<SceneDoc> {
        let _ = self.text;
        let members = self.object("a scene file", root)?;
        let whole = root.span;
        match members.iter().find(|m| m.key == "format") {
            None => self.error(
                FORMAT_CODE,
                Span::new(whole.start, whole.start + 1),
                "the scene file has no `format`".to_owned(),
                &format!("add \"format\": \"{FORMAT}\""),
            ),
            Some(m) => match &m.value.kind {
                Kind::String(s) if s == FORMAT => {}
                _ => self.error(
                    FORMAT_CODE,
                    m.value.span,
                    format!("the format must be \"{FORMAT}\""),
                    "this reader knows only lfoc.scene/1",
                ),
            },
        }
        if let Some(m) = members.iter().find(|m| m.key == "objects") {
            self.error(
                FIELD,
                m.key_span,
                "`objects` is a scene estimate (poses of a program's objects), not a scene"
                    .to_owned(),
                "a scene lists its `items`; estimates are read by `lfoc compile --scene` on a program that has its scene (docs/output.md)",
            );
            return None;
        }
        self.keys("a scene file", members, &["format", "hand", "items"], "");
        let hand = match members.iter().find(|m| m.key == "hand") {
            None => None,
            Some(m) => self.hand(&m.value),
        };
        let items_v = self.required(
            "the scene file",
            Span::new(whole.start, whole.start + 1),
            members,
            "items",
        )?;
        let Kind::Array(values) = &items_v.kind else {
            self.expected("`items`", "an array", items_v);
            return None;
        };
        let mut items: Vec<(Item, Span)> = Vec::new();
        for (i, v) in values.iter().enumerate() {
            if let Some(item) = self.item(i, v) {
                items.push((item, v.span));
            }
        }
        // Names are unique, and each `on` names an item.
        for (n, (item, span)) in items.iter().enumerate() {
            if let Some((_, first)) = items[..n].iter().find(|(i, _)| i.name == item.name) {
                let at = self.line_of(first.start);
                self.error(
                    NAME,
                    *span,
                    format!("`{}` is named twice (first at line {at})", item.name),
                    "give every item its own name",
                );
            }
            let on = match &item.kind {
                ItemKind::Object { on, .. } | ItemKind::Fixture { on, .. } => on.as_deref(),
                _ => None,
            };
            if let Some(on) = on {
                if !items.iter().any(|(i, _)| i.name == on) {
                    let names: Vec<&str> = items.iter().map(|(i, _)| i.name.as_str()).collect();
                    let help = match crate::suggest(on, names.iter().copied()) {
                        Some(s) => format!("did you mean `{s}`?"),
                        None => format!("the items are {}", list(&names)),
                    };
                    self.error(
                        NAME,
                        *span,
                        format!(
                            "`{}` rests on `{on}`, which is not an item of the scene",
                            item.name
                        ),
                        &help,
                    );
                }
            }
        }
        Some(SceneDoc {
            hand,
            items: items.into_iter().map(|(i, _)| i).collect(),
        })
    }

    fn line_of(&self, at: usize) -> usize {
        self.text[..at.min(self.text.len())].matches('\n').count() + 1
    }

    fn hand(&mut self, v: &Value) -> Option<(Laterality, String)> {
        let members = self.object("`hand`", v)?;
        self.keys("`hand`", members, &["side", "model"], "");
        let s = self.required("`hand`", v.span, members, "side");
        let m = self.required("`hand`", v.span, members, "model");
        let side = match self.string("the side of `hand`", s?)? {
            "left" => Laterality::Left,
            "right" => Laterality::Right,
            other => {
                self.error(
                    FIELD,
                    s?.span,
                    format!("the side of `hand` is `left` or `right`, found `{other}`"),
                    "",
                );
                return None;
            }
        };
        let model = self.string("the model of `hand`", m?)?.to_owned();
        if !is_identifier(&model) {
            self.error(
                NAME,
                m?.span,
                format!("`{model}` is not a hand model name"),
                "a hand model is a name from stdlib/hands (`shadow_lite`)",
            );
            return None;
        }
        Some((side, model))
    }
}
