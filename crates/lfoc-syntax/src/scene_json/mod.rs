//! `lfoc.scene/1`: the scene as JSON, for perception systems (docs/scene.md).
//!
//! A [`SceneDoc`] is the scene in SI units (metres, radians, world frame, z up), read from JSON
//! ([`SceneDoc::from_json`], every problem a diagnostic with a span into the JSON text) or from
//! the parsed scene block ([`SceneDoc::from_ast`]), and written as either
//! ([`SceneDoc::to_json`], [`SceneDoc::to_lfo`]). The lfo text goes through the parser like
//! any scene, so a JSON scene means exactly what its scene block means.
//!
//! The JSON format names what a perception system sees that the scene language cannot state
//! yet (a finite surface, a yawed drawer or door, a handle part with its own name and shape);
//! such a field is read, and rejected with a located [`NOT_IN_LANGUAGE`] error saying how to
//! write the scene today, rather than dropped.

mod document;
mod item;
mod json;
mod read;
mod write;

pub use json::{parse as parse_json, Kind as JsonKind, Member, Value as JsonValue};

use crate::ast::Laterality;

/// The `format` string of a JSON scene.
pub const FORMAT: &str = "lfoc.scene/1";

/// The text is not JSON.
pub const JSON: &str = "lfoc::scene::json";
/// A missing or different `format`.
pub const FORMAT_CODE: &str = "lfoc::scene::format";
/// A field missing, of the wrong type, out of range, or unknown.
pub const FIELD: &str = "lfoc::scene::field";
/// A name used twice, or an `on` that names no item.
pub const NAME: &str = "lfoc::scene::name";
/// A field the scene language cannot state yet.
pub const NOT_IN_LANGUAGE: &str = "lfoc::scene::not-in-language";

/// Whether a scene file's text is JSON (its first character other than whitespace or a
/// byte-order mark is `{`), rather than a scene block.
pub fn looks_like_json(text: &str) -> bool {
    text.trim_start_matches(['\u{feff}', ' ', '\t', '\r', '\n'])
        .starts_with('{')
}

/// A shape in its own frame, centred at the origin, z up (metres).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Box([f64; 3]),
    Cylinder {
        radius: f64,
        height: f64,
    },
    Superquadric {
        semi_axes: [f64; 3],
        e1: f64,
        e2: f64,
    },
}

/// One scene item, in SI units.
#[derive(Clone, Debug, PartialEq)]
pub enum ItemKind {
    /// The plane `{p : normal · p = offset}`.
    Surface { normal: [f64; 3], offset: f64 },
    Object {
        shape: Shape,
        at: [f64; 3],
        on: Option<String>,
        yaw: Option<f64>,
        upright: Option<[f64; 3]>,
    },
    Fixture {
        shape: Shape,
        at: [f64; 3],
        on: Option<String>,
        yaw: Option<f64>,
    },
    Drawer {
        shape: Shape,
        at: [f64; 3],
        rails: [f64; 3],
        travel: f64,
        open: Option<f64>,
        handle: [f64; 3],
    },
    Door {
        shape: Shape,
        at: [f64; 3],
        hinge_axis: [f64; 3],
        hinge_at: [f64; 3],
        range: [f64; 2],
        open: Option<f64>,
        handle: [f64; 3],
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    pub name: String,
    pub kind: ItemKind,
}

/// A whole scene file: the items and the optional hand line.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneDoc {
    pub hand: Option<(Laterality, String)>,
    pub items: Vec<Item>,
}
