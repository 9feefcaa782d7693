//! Scene items and the hand declaration: their clauses are bound with the same pattern
//! language as tasks (the patterns below), then gathered into the typed scene AST.

use std::sync::OnceLock;

use super::ast::*;
use super::atom::{Atom, Word};
use super::bind::bind;
use super::error::SyntaxError;
use super::suggest::suggest;
use crate::library::Pattern;

/// The concrete syntax of each scene item kind, after `NAME = KIND`.
pub const SCENE_SYNTAX: [(&str, &str); 5] = [
    ("surface", "plane normal:direction offset:length"),
    (
        "object",
        "shape:shape at at:position [on on:surface] [yaw yaw:angle] [upright upright:direction]",
    ),
    (
        "fixture",
        "shape:shape at at:position [on on:surface] [yaw yaw:angle]",
    ),
    (
        "drawer",
        "shape:shape at at:position rails rails:direction travel travel:length [open open:length] \
         handle handle:position",
    ),
    (
        "door",
        "shape:shape at at:position hinge hinge_axis:direction at hinge_at:position \
         range range_min:angle to range_max:angle [open open:angle] handle handle:position",
    ),
];

/// The patterns of [`SCENE_SYNTAX`], parsed once.
pub(crate) fn scene_patterns() -> &'static [(&'static str, Pattern); 5] {
    static PATTERNS: OnceLock<[(&str, Pattern); 5]> = OnceLock::new();
    PATTERNS.get_or_init(|| {
        SCENE_SYNTAX.map(|(kind, text)| {
            (
                kind,
                Pattern::parse(text).expect("the scene patterns are valid"),
            )
        })
    })
}

/// Build `NAME = KIND clauses`. `None` when the kind is unknown or a required clause failed
/// (the errors say why).
pub(crate) fn scene_item(
    name: Ident,
    atoms: &[Atom],
    span: lfoc_core::span::Span,
    errors: &mut Vec<SyntaxError>,
) -> Option<SceneItem> {
    let Some((first, rest)) = atoms.split_first() else {
        errors.push(SyntaxError::UnknownSceneKind {
            span: name.span,
            found: String::new(),
            suggestion: None,
        });
        return None;
    };
    let Some(kind_word) = first.word() else {
        errors.push(SyntaxError::UnknownSceneKind {
            span: first.span(),
            found: super::bind::kind_of(first).to_owned(),
            suggestion: None,
        });
        return None;
    };
    let patterns = scene_patterns();
    let Some((kind, pattern)) = patterns.iter().find(|(k, _)| *k == kind_word) else {
        errors.push(SyntaxError::UnknownSceneKind {
            span: first.span(),
            found: kind_word.to_owned(),
            suggestion: suggest(kind_word, patterns.iter().map(|(k, _)| *k)).map(str::to_owned),
        });
        return None;
    };
    let owner = Ident {
        name: kind.to_string(),
        span: first.span(),
    };
    let before = errors.len();
    let params = bind(pattern, &Pattern::default(), &owner, rest, errors);
    if errors.len() > before {
        return None;
    }
    let mut p = Params(params);
    let kind = match *kind {
        "surface" => SceneItemKind::Surface(Surface {
            normal: p.direction("normal")?,
            offset: p.quantity("offset")?,
        }),
        "object" => SceneItemKind::Object(Object {
            shape: p.shape("shape")?,
            at: p.position("at")?,
            on: p.name("on"),
            yaw: p.quantity("yaw"),
            upright: p.direction("upright"),
        }),
        "fixture" => SceneItemKind::Fixture(Fixture {
            shape: p.shape("shape")?,
            at: p.position("at")?,
            on: p.name("on"),
            yaw: p.quantity("yaw"),
        }),
        "drawer" => SceneItemKind::Drawer(Drawer {
            shape: p.shape("shape")?,
            at: p.position("at")?,
            rails: p.direction("rails")?,
            travel: p.quantity("travel")?,
            open: p.quantity("open"),
            handle: p.position("handle")?,
        }),
        _ => SceneItemKind::Door(Door {
            shape: p.shape("shape")?,
            at: p.position("at")?,
            hinge_axis: p.direction("hinge_axis")?,
            hinge_at: p.position("hinge_at")?,
            range_min: p.quantity("range_min")?,
            range_max: p.quantity("range_max")?,
            open: p.quantity("open"),
            handle: p.position("handle")?,
        }),
    };
    Some(SceneItem { name, kind, span })
}

/// Bound parameters, taken out by slot name.
struct Params(Vec<Param>);

impl Params {
    fn take(&mut self, name: &str) -> Option<Value> {
        let i = self.0.iter().position(|p| p.name == name)?;
        Some(self.0.remove(i).value)
    }
    fn direction(&mut self, name: &str) -> Option<Direction> {
        match self.take(name)? {
            Value::Direction(d) => Some(d),
            _ => None,
        }
    }
    fn quantity(&mut self, name: &str) -> Option<Quantity> {
        match self.take(name)? {
            Value::Quantity(q) => Some(q),
            _ => None,
        }
    }
    fn position(&mut self, name: &str) -> Option<Vector> {
        match self.take(name)? {
            Value::Position(v) => Some(*v),
            _ => None,
        }
    }
    fn shape(&mut self, name: &str) -> Option<Shape> {
        match self.take(name)? {
            Value::Shape(s) => Some(*s),
            _ => None,
        }
    }
    fn name(&mut self, name: &str) -> Option<Ident> {
        match self.take(name)? {
            Value::Name(i) => Some(i),
            _ => None,
        }
    }
}

/// `hand LEFT_OR_RIGHT MODEL`: `atoms` starts after the word `hand`.
pub(crate) fn hand_decl(
    keyword: &Word<'_>,
    atoms: &[Atom],
    span: lfoc_core::span::Span,
    errors: &mut Vec<SyntaxError>,
) -> Option<HandDecl> {
    let (side, model) = match atoms {
        [Atom::Word(side), Atom::Word(model)] => (side, model),
        [Atom::Word(side), Atom::Word(model), extra, ..] => {
            errors.push(SyntaxError::UnexpectedClause {
                span: extra.span(),
                found: format!("`{}`", extra.word().unwrap_or("this")),
                expected: Vec::new(),
                suggestion: None,
                task: "hand".into(),
            });
            (side, model)
        }
        [Atom::Word(side)] => {
            errors.push(SyntaxError::MissingValue {
                span: side.span,
                slot: "hand model".into(),
                expected: "the name of a hand model".into(),
                example: Some("hand right shadow_lite".into()),
            });
            return None;
        }
        [] => {
            errors.push(SyntaxError::MissingValue {
                span: keyword.span,
                slot: "hand side".into(),
                expected: "`left` or `right`".into(),
                example: Some("hand right shadow_lite".into()),
            });
            return None;
        }
        [Atom::Word(_), other, ..] | [other, ..] => {
            errors.push(SyntaxError::WrongValue {
                span: other.span(),
                slot: "hand".into(),
                expected: "`left` or `right`, then a hand model name".into(),
                found: super::bind::kind_of(other),
            });
            return None;
        }
    };
    let laterality = match side.name {
        "left" => Laterality::Left,
        "right" => Laterality::Right,
        _ => {
            errors.push(SyntaxError::BadLaterality {
                span: side.span,
                found: side.name.to_owned(),
            });
            return None;
        }
    };
    Some(HandDecl {
        laterality,
        laterality_span: side.span,
        model: model.ident(),
        span,
    })
}
