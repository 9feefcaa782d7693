//! The reader's field helpers: each reads one JSON value as what the format wants there, or
//! puts a diagnostic at it (`item.rs` reads an item with them, `document.rs` the document).

use lfoc_core::diag::Diagnostic;
use lfoc_core::span::Span;

use super::json::{Kind, Member, Value};
use super::{Shape, FIELD, NOT_IN_LANGUAGE};

/// Fields of the format the scene language cannot state yet: (kinds, field, how to write the
/// scene today).
const NOT_YET: [(&[&str], &str, &str); 4] = [
    (
        &["surface"],
        "size",
        "a surface is an infinite plane in the scene language: drop `size`, or write the finite \
         board as a `fixture` with a box shape",
    ),
    (
        &["surface"],
        "thickness",
        "a surface is an infinite plane in the scene language: drop `thickness`, or write the \
         board as a `fixture` with a box shape",
    ),
    (
        &["surface"],
        "at",
        "a surface is the plane `normal · p = offset`: give `offset` instead of a point",
    ),
    (
        &["drawer", "door"],
        "yaw",
        "drawers and doors are axis-aligned in the scene language: give the box its extents in \
         the world frame and drop `yaw`",
    ),
];

pub(super) struct Reader<'a> {
    pub(super) text: &'a str,
    pub(super) problems: Vec<Diagnostic>,
}

impl Reader<'_> {
    pub(super) fn error(&mut self, code: &'static str, span: Span, message: String, help: &str) {
        let mut d = Diagnostic::error(code, message).with_label(span, "here");
        if !help.is_empty() {
            d = d.with_help(help.to_owned());
        }
        self.problems.push(d);
    }

    pub(super) fn expected(&mut self, what: &str, wanted: &str, v: &Value) {
        let found = v.describe();
        self.error(
            FIELD,
            v.span,
            format!("{what} must be {wanted}, found {found}"),
            "",
        );
    }

    pub(super) fn object<'v>(&mut self, what: &str, v: &'v Value) -> Option<&'v [Member]> {
        match &v.kind {
            Kind::Object(m) => Some(m),
            _ => {
                self.expected(what, "an object", v);
                None
            }
        }
    }

    pub(super) fn number(&mut self, what: &str, v: &Value) -> Option<f64> {
        match v.kind {
            Kind::Number(x) => Some(x),
            _ => {
                self.expected(what, "a number", v);
                None
            }
        }
    }

    pub(super) fn positive(&mut self, what: &str, v: &Value) -> Option<f64> {
        let x = self.number(what, v)?;
        if x > 0.0 {
            Some(x)
        } else {
            self.error(
                FIELD,
                v.span,
                format!("{what} must be greater than 0, found {x}"),
                "",
            );
            None
        }
    }

    pub(super) fn numbers<const N: usize>(&mut self, what: &str, v: &Value) -> Option<[f64; N]> {
        let wanted = format!("an array of {N} numbers");
        let Kind::Array(items) = &v.kind else {
            self.expected(what, &wanted, v);
            return None;
        };
        if items.len() != N {
            self.error(
                FIELD,
                v.span,
                format!("{what} must be {wanted}, found {} elements", items.len()),
                "",
            );
            return None;
        }
        let mut out = [0.0; N];
        for (o, item) in out.iter_mut().zip(items) {
            *o = self.number(&format!("each element of {what}"), item)?;
        }
        Some(out)
    }

    pub(super) fn direction(&mut self, what: &str, v: &Value) -> Option<[f64; 3]> {
        let d = self.numbers::<3>(what, v)?;
        if d.iter().all(|c| *c == 0.0) {
            self.error(
                FIELD,
                v.span,
                format!("{what} is the zero vector, which has no direction"),
                "give a direction such as [0, 0, 1]",
            );
            return None;
        }
        Some(d)
    }

    pub(super) fn string<'v>(&mut self, what: &str, v: &'v Value) -> Option<&'v str> {
        match &v.kind {
            Kind::String(s) => Some(s),
            _ => {
                self.expected(what, "a string", v);
                None
            }
        }
    }

    /// The members of an object, after reporting each key not in `known`.
    pub(super) fn keys(&mut self, what: &str, members: &[Member], known: &[&str], kind: &str) {
        for m in members {
            if known.contains(&m.key.as_str()) {
                continue;
            }
            if let Some((_, _, how)) = NOT_YET
                .iter()
                .find(|(kinds, f, _)| *f == m.key && kinds.contains(&kind))
            {
                self.error(
                    NOT_IN_LANGUAGE,
                    m.key_span,
                    format!(
                        "`{}` of {what} is not in the scene language yet (issue 19)",
                        m.key
                    ),
                    how,
                );
                continue;
            }
            let help = match crate::suggest(&m.key, known.iter().copied()) {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!("{what} takes {}", list(known)),
            };
            self.error(
                FIELD,
                m.key_span,
                format!("{what} has no field `{}`", m.key),
                &help,
            );
        }
    }

    pub(super) fn required<'v>(
        &mut self,
        what: &str,
        at: Span,
        members: &'v [Member],
        key: &str,
    ) -> Option<&'v Value> {
        let found = members.iter().find(|m| m.key == key).map(|m| &m.value);
        if found.is_none() {
            self.error(FIELD, at, format!("{what} has no `{key}`"), "");
        }
        found
    }

    pub(super) fn shape(&mut self, what: &str, v: &Value) -> Option<Shape> {
        let members = self.object(&format!("the shape of {what}"), v)?;
        let [m] = members else {
            self.error(
                FIELD,
                v.span,
                format!(
                    "the shape of {what} must have exactly one of `box`, `cylinder`, \
                     `superquadric`, found {} fields",
                    members.len()
                ),
                "",
            );
            return None;
        };
        let w = format!("the {} of {what}", m.key);
        match m.key.as_str() {
            "box" => {
                let size = self.numbers::<3>(&w, &m.value)?;
                if let Some(bad) = size.iter().find(|s| **s <= 0.0) {
                    self.error(
                        FIELD,
                        m.value.span,
                        format!("each extent of {w} must be greater than 0, found {bad}"),
                        "",
                    );
                    return None;
                }
                Some(Shape::Box(size))
            }
            "cylinder" => {
                let c = self.object(&w, &m.value)?;
                self.keys(&w, c, &["radius", "height"], "");
                let r = self.required(&w, m.value.span, c, "radius");
                let h = self.required(&w, m.value.span, c, "height");
                let radius = self.positive(&format!("the radius of {w}"), r?)?;
                let height = self.positive(&format!("the height of {w}"), h?)?;
                Some(Shape::Cylinder { radius, height })
            }
            "superquadric" => {
                let c = self.object(&w, &m.value)?;
                self.keys(&w, c, &["semi_axes", "e1", "e2"], "");
                let a = self.required(&w, m.value.span, c, "semi_axes");
                let e1 = self.required(&w, m.value.span, c, "e1");
                let e2 = self.required(&w, m.value.span, c, "e2");
                let semi_axes = self.numbers::<3>(&format!("the semi_axes of {w}"), a?)?;
                let e1 = self.positive(&format!("e1 of {w}"), e1?)?;
                let e2 = self.positive(&format!("e2 of {w}"), e2?)?;
                Some(Shape::Superquadric { semi_axes, e1, e2 })
            }
            other => {
                let help = match crate::suggest(other, ["box", "cylinder", "superquadric"]) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => "a shape is `box`, `cylinder` or `superquadric`".to_owned(),
                };
                self.error(
                    FIELD,
                    m.key_span,
                    format!("`{other}` is not a shape"),
                    &help,
                );
                None
            }
        }
    }

    /// A handle: `{"at": [x, y, z]}`; a `name` or a `shape` of its own is not in the
    /// language yet.
    pub(super) fn handle(&mut self, what: &str, v: &Value) -> Option<[f64; 3]> {
        let w = format!("the handle of {what}");
        let members = self.object(&w, v)?;
        for m in members {
            if m.key == "name" || m.key == "shape" {
                self.error(
                    NOT_IN_LANGUAGE,
                    m.key_span,
                    format!("a handle part with its own `{}` is not in the scene language yet (issue 19)", m.key),
                    "the scene language knows a handle as the point a hand grasps: keep only `at`",
                );
            }
        }
        let known = ["at", "name", "shape"];
        let unknown: Vec<Member> = members
            .iter()
            .filter(|m| !known.contains(&m.key.as_str()))
            .cloned()
            .collect();
        self.keys(&w, &unknown, &["at"], "");
        let at = self.required(&w, v.span, members, "at")?;
        self.numbers::<3>(&format!("the `at` of {w}"), at)
    }
}

pub(super) fn list(words: &[&str]) -> String {
    let quoted: Vec<String> = words.iter().map(|w| format!("`{w}`")).collect();
    quoted.join(", ")
}

pub(super) fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}
