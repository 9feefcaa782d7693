//! One element of `items`: its name, its kind and the fields of that kind.

use super::json::Value;
use super::read::{is_identifier, list, Reader};
use super::{Item, ItemKind, FIELD, NAME};

/// The fields each item kind takes, beside `name` and `kind`.
fn fields(kind: &str) -> &'static [&'static str] {
    match kind {
        "surface" => &["normal", "offset"],
        "object" => &["shape", "at", "on", "yaw", "upright"],
        "fixture" => &["shape", "at", "on", "yaw"],
        "drawer" => &["shape", "at", "rails", "travel", "open", "handle"],
        "door" => &["shape", "at", "hinge", "range", "open", "handle"],
        _ => &[],
    }
}

const KINDS: [&str; 5] = ["surface", "object", "fixture", "drawer", "door"];

impl Reader<'_> {
    pub(super) fn item(&mut self, index: usize, v: &Value) -> Option<Item> {
        let here = format!("items[{index}]");
        let members = self.object(&here, v)?;
        let name_v = self.required(&here, v.span, members, "name");
        let kind_v = self.required(&here, v.span, members, "kind");
        let name = self
            .string(&format!("the name of {here}"), name_v?)?
            .to_owned();
        let name_span = name_v?.span;
        if !is_identifier(&name) {
            self.error(
                NAME,
                name_span,
                format!("`{name}` is not a name the scene language can write"),
                "a name is a letter or `_` followed by letters, digits and `_` (`upper_board`)",
            );
        }
        let what = format!("`{name}`");
        let kind = self.string(&format!("the kind of {what}"), kind_v?)?;
        if !KINDS.contains(&kind) {
            let help = match crate::suggest(kind, KINDS) {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!("an item is {}", list(&KINDS)),
            };
            self.error(
                FIELD,
                kind_v?.span,
                format!("`{kind}` is not a kind of scene item"),
                &help,
            );
            return None;
        }
        let mut known = vec!["name", "kind"];
        known.extend_from_slice(fields(kind));
        self.keys(&what, members, &known, kind);
        let get = |key: &str| members.iter().find(|m| m.key == key).map(|m| &m.value);
        let span = v.span;
        let kind = match kind {
            "surface" => {
                let n = self.required(&what, span, members, "normal");
                let o = self.required(&what, span, members, "offset");
                ItemKind::Surface {
                    normal: self.direction(&format!("the normal of {what}"), n?)?,
                    offset: self.number(&format!("the offset of {what}"), o?)?,
                }
            }
            "object" | "fixture" => {
                let s = self.required(&what, span, members, "shape");
                let a = self.required(&what, span, members, "at");
                let shape = self.shape(&what, s?)?;
                let at = self.numbers::<3>(&format!("the `at` of {what}"), a?)?;
                let on = match get("on") {
                    Some(o) => Some(self.string(&format!("the `on` of {what}"), o)?.to_owned()),
                    None => None,
                };
                let yaw = match get("yaw") {
                    Some(y) => Some(self.number(&format!("the yaw of {what}"), y)?),
                    None => None,
                };
                if kind == "object" {
                    let upright = match get("upright") {
                        Some(u) => Some(self.direction(&format!("the upright of {what}"), u)?),
                        None => None,
                    };
                    ItemKind::Object {
                        shape,
                        at,
                        on,
                        yaw,
                        upright,
                    }
                } else {
                    ItemKind::Fixture { shape, at, on, yaw }
                }
            }
            "drawer" => {
                let s = self.required(&what, span, members, "shape");
                let a = self.required(&what, span, members, "at");
                let r = self.required(&what, span, members, "rails");
                let t = self.required(&what, span, members, "travel");
                let h = self.required(&what, span, members, "handle");
                let shape = self.shape(&what, s?)?;
                let at = self.numbers::<3>(&format!("the `at` of {what}"), a?)?;
                let rails = self.direction(&format!("the rails of {what}"), r?)?;
                let travel = self.positive(&format!("the travel of {what}"), t?)?;
                let open = match get("open") {
                    Some(o) => Some(self.number(&format!("the opening of {what}"), o)?),
                    None => None,
                };
                let handle = self.handle(&what, h?)?;
                ItemKind::Drawer {
                    shape,
                    at,
                    rails,
                    travel,
                    open,
                    handle,
                }
            }
            _ => {
                let s = self.required(&what, span, members, "shape");
                let a = self.required(&what, span, members, "at");
                let g = self.required(&what, span, members, "hinge");
                let r = self.required(&what, span, members, "range");
                let h = self.required(&what, span, members, "handle");
                let shape = self.shape(&what, s?)?;
                let at = self.numbers::<3>(&format!("the `at` of {what}"), a?)?;
                let hw = format!("the hinge of {what}");
                let hinge = self.object(&hw, g?)?;
                self.keys(&hw, hinge, &["axis", "at"], "");
                let ax = self.required(&hw, g?.span, hinge, "axis");
                let hat = self.required(&hw, g?.span, hinge, "at");
                let hinge_axis = self.direction(&format!("the axis of {hw}"), ax?)?;
                let hinge_at = self.numbers::<3>(&format!("the `at` of {hw}"), hat?)?;
                let range = self.numbers::<2>(&format!("the range of {what}"), r?)?;
                if range[0] >= range[1] {
                    self.error(
                        FIELD,
                        r?.span,
                        format!(
                            "the range of {what} must go from a smaller angle to a larger one, \
                             found [{}, {}] rad",
                            range[0], range[1]
                        ),
                        "write the range as [min, max] in radians",
                    );
                    return None;
                }
                let open = match get("open") {
                    Some(o) => Some(self.number(&format!("the opening of {what}"), o)?),
                    None => None,
                };
                let handle = self.handle(&what, h?)?;
                ItemKind::Door {
                    shape,
                    at,
                    hinge_axis,
                    hinge_at,
                    range,
                    open,
                    handle,
                }
            }
        };
        Some(Item { name, kind })
    }
}
