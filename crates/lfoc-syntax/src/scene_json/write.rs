//! A [`SceneDoc`] from the parsed scene block, and a [`SceneDoc`] as JSON or as a scene block.

use std::fmt::Write as _;

use super::{Item, ItemKind, SceneDoc, Shape, FORMAT};
use crate::ast::{self, DirectionKind};

fn v3(v: &ast::Vector) -> [f64; 3] {
    let p = v.si();
    [p.x, p.y, p.z]
}

/// A direction as written: a vector's own components (not normalised), an axis or a named
/// direction as its unit vector.
fn dir(d: &ast::Direction) -> [f64; 3] {
    match &d.kind {
        DirectionKind::Vector(v) => v.components.each_ref().map(|c| c.value),
        _ => {
            let w = d.world();
            [w.x, w.y, w.z]
        }
    }
}

fn shape(s: &ast::Shape) -> Shape {
    match &s.kind {
        ast::ShapeKind::Box { size } => Shape::Box(size.each_ref().map(ast::Quantity::si)),
        ast::ShapeKind::Cylinder { radius, height } => Shape::Cylinder {
            radius: radius.si(),
            height: height.si(),
        },
        ast::ShapeKind::Superquadric { semi_axes, e1, e2 } => Shape::Superquadric {
            semi_axes: semi_axes.each_ref().map(ast::Quantity::si),
            e1: e1.si(),
            e2: e2.si(),
        },
    }
}

impl SceneDoc {
    /// The scene of a parsed program (its block and its hand line).
    pub fn from_ast(scene: &ast::Scene, hand: Option<&ast::HandDecl>) -> SceneDoc {
        let items = scene
            .items
            .iter()
            .map(|i| Item {
                name: i.name.name.clone(),
                kind: match &i.kind {
                    ast::SceneItemKind::Surface(s) => ItemKind::Surface {
                        normal: dir(&s.normal),
                        offset: s.offset.si(),
                    },
                    ast::SceneItemKind::Object(o) => ItemKind::Object {
                        shape: shape(&o.shape),
                        at: v3(&o.at),
                        on: o.on.as_ref().map(|n| n.name.clone()),
                        yaw: o.yaw.as_ref().map(ast::Quantity::si),
                        upright: o.upright.as_ref().map(dir),
                    },
                    ast::SceneItemKind::Fixture(f) => ItemKind::Fixture {
                        shape: shape(&f.shape),
                        at: v3(&f.at),
                        on: f.on.as_ref().map(|n| n.name.clone()),
                        yaw: f.yaw.as_ref().map(ast::Quantity::si),
                    },
                    ast::SceneItemKind::Drawer(d) => ItemKind::Drawer {
                        shape: shape(&d.shape),
                        at: v3(&d.at),
                        rails: dir(&d.rails),
                        travel: d.travel.si(),
                        open: d.open.as_ref().map(ast::Quantity::si),
                        handle: v3(&d.handle),
                    },
                    ast::SceneItemKind::Door(d) => ItemKind::Door {
                        shape: shape(&d.shape),
                        at: v3(&d.at),
                        hinge_axis: dir(&d.hinge_axis),
                        hinge_at: v3(&d.hinge_at),
                        range: [d.range_min.si(), d.range_max.si()],
                        open: d.open.as_ref().map(ast::Quantity::si),
                        handle: v3(&d.handle),
                    },
                },
            })
            .collect();
        SceneDoc {
            hand: hand.map(|h| (h.laterality, h.model.name.clone())),
            items,
        }
    }

    /// The scene as `lfoc.scene/1` JSON: one item a line, keys in a fixed order, numbers in
    /// the shortest form that reads back to the same `f64`.
    pub fn to_json(&self) -> String {
        let mut out = format!("{{\n  \"format\": \"{FORMAT}\",\n");
        if let Some((side, model)) = &self.hand {
            let _ = writeln!(
                out,
                "  \"hand\": {{\"side\": \"{}\", \"model\": {}}},",
                side.as_str(),
                string(model)
            );
        }
        out.push_str("  \"items\": [");
        for (n, item) in self.items.iter().enumerate() {
            out.push_str(if n == 0 { "\n    " } else { ",\n    " });
            out.push_str(&item_json(item));
        }
        out.push_str(if self.items.is_empty() {
            "]\n}\n"
        } else {
            "\n  ]\n}\n"
        });
        out
    }

    /// The scene as a scene block (and its hand line), for the parser; not yet canonical
    /// (`lfoc fmt` layout comes from `syntax::format`).
    pub fn to_lfo(&self) -> String {
        let mut out = String::from("scene {\n");
        for item in &self.items {
            let _ = writeln!(out, "  {} = {};", item.name, item_lfo(&item.kind));
        }
        out.push_str("}\n");
        if let Some((side, model)) = &self.hand {
            let _ = writeln!(out, "hand {} {model};", side.as_str());
        }
        out
    }
}

fn string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A number as JSON and as the language read it back: Rust's shortest round-trip form, which
/// never uses an exponent; `-0` is written `0`.
fn num(x: f64) -> String {
    if x == 0.0 {
        "0".to_owned()
    } else {
        format!("{x}")
    }
}

fn arr(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| num(*x)).collect();
    format!("[{}]", parts.join(", "))
}

fn shape_json(s: &Shape) -> String {
    match s {
        Shape::Box(size) => format!("{{\"box\": {}}}", arr(size)),
        Shape::Cylinder { radius, height } => format!(
            "{{\"cylinder\": {{\"radius\": {}, \"height\": {}}}}}",
            num(*radius),
            num(*height)
        ),
        Shape::Superquadric { semi_axes, e1, e2 } => format!(
            "{{\"superquadric\": {{\"semi_axes\": {}, \"e1\": {}, \"e2\": {}}}}}",
            arr(semi_axes),
            num(*e1),
            num(*e2)
        ),
    }
}

fn item_json(item: &Item) -> String {
    let mut f: Vec<String> = vec![format!("\"name\": {}", string(&item.name))];
    let mut put = |k: &str, v: String| f.push(format!("\"{k}\": {v}"));
    match &item.kind {
        ItemKind::Surface { normal, offset } => {
            put("kind", "\"surface\"".into());
            put("normal", arr(normal));
            put("offset", num(*offset));
        }
        ItemKind::Object {
            shape,
            at,
            on,
            yaw,
            upright,
        } => {
            put("kind", "\"object\"".into());
            put("shape", shape_json(shape));
            put("at", arr(at));
            if let Some(on) = on {
                put("on", string(on));
            }
            if let Some(y) = yaw {
                put("yaw", num(*y));
            }
            if let Some(u) = upright {
                put("upright", arr(u));
            }
        }
        ItemKind::Fixture { shape, at, on, yaw } => {
            put("kind", "\"fixture\"".into());
            put("shape", shape_json(shape));
            put("at", arr(at));
            if let Some(on) = on {
                put("on", string(on));
            }
            if let Some(y) = yaw {
                put("yaw", num(*y));
            }
        }
        ItemKind::Drawer {
            shape,
            at,
            rails,
            travel,
            open,
            handle,
        } => {
            put("kind", "\"drawer\"".into());
            put("shape", shape_json(shape));
            put("at", arr(at));
            put("rails", arr(rails));
            put("travel", num(*travel));
            if let Some(o) = open {
                put("open", num(*o));
            }
            put("handle", format!("{{\"at\": {}}}", arr(handle)));
        }
        ItemKind::Door {
            shape,
            at,
            hinge_axis,
            hinge_at,
            range,
            open,
            handle,
        } => {
            put("kind", "\"door\"".into());
            put("shape", shape_json(shape));
            put("at", arr(at));
            put(
                "hinge",
                format!(
                    "{{\"axis\": {}, \"at\": {}}}",
                    arr(hinge_axis),
                    arr(hinge_at)
                ),
            );
            put("range", arr(range));
            if let Some(o) = open {
                put("open", num(*o));
            }
            put("handle", format!("{{\"at\": {}}}", arr(handle)));
        }
    }
    format!("{{{}}}", f.join(", "))
}

/// A unit vector along an axis is written as the axis (`+z`), any other direction as its
/// components.
fn dir_lfo(d: &[f64; 3]) -> String {
    let axes = [("x", 0), ("y", 1), ("z", 2)];
    for (name, i) in axes {
        let others_zero = (0..3).all(|j| j == i || d[j] == 0.0);
        if others_zero && d[i].abs() == 1.0 {
            return format!("{}{name}", if d[i] > 0.0 { "+" } else { "-" });
        }
    }
    format!("({}, {}, {})", num(d[0]), num(d[1]), num(d[2]))
}

fn pos(p: &[f64; 3]) -> String {
    format!("({}, {}, {})", num(p[0]), num(p[1]), num(p[2]))
}

fn shape_lfo(s: &Shape) -> String {
    match s {
        Shape::Box([x, y, z]) => format!("box({} m, {} m, {} m)", num(*x), num(*y), num(*z)),
        Shape::Cylinder { radius, height } => {
            format!("cylinder(r {} m, h {} m)", num(*radius), num(*height))
        }
        Shape::Superquadric {
            semi_axes: [a, b, c],
            e1,
            e2,
        } => format!(
            "superquadric(a {} m, b {} m, c {} m, e1 {}, e2 {})",
            num(*a),
            num(*b),
            num(*c),
            num(*e1),
            num(*e2)
        ),
    }
}

fn item_lfo(kind: &ItemKind) -> String {
    let on_yaw = |on: &Option<String>, yaw: &Option<f64>| {
        let mut s = String::new();
        if let Some(on) = on {
            let _ = write!(s, " on {on}");
        }
        if let Some(y) = yaw {
            let _ = write!(s, " yaw {} rad", num(*y));
        }
        s
    };
    match kind {
        ItemKind::Surface { normal, offset } => {
            format!("surface plane {} {} m", dir_lfo(normal), num(*offset))
        }
        ItemKind::Object {
            shape,
            at,
            on,
            yaw,
            upright,
        } => {
            let mut s = format!(
                "object {} at {}{}",
                shape_lfo(shape),
                pos(at),
                on_yaw(on, yaw)
            );
            if let Some(u) = upright {
                let _ = write!(s, " upright {}", dir_lfo(u));
            }
            s
        }
        ItemKind::Fixture { shape, at, on, yaw } => format!(
            "fixture {} at {}{}",
            shape_lfo(shape),
            pos(at),
            on_yaw(on, yaw)
        ),
        ItemKind::Drawer {
            shape,
            at,
            rails,
            travel,
            open,
            handle,
        } => {
            let open = open.map_or(String::new(), |o| format!(" open {} m", num(o)));
            format!(
                "drawer {} at {} rails {} travel {} m{open} handle {}",
                shape_lfo(shape),
                pos(at),
                dir_lfo(rails),
                num(*travel),
                pos(handle)
            )
        }
        ItemKind::Door {
            shape,
            at,
            hinge_axis,
            hinge_at,
            range,
            open,
            handle,
        } => {
            let open = open.map_or(String::new(), |o| format!(" open {} rad", num(o)));
            format!(
                "door {} at {} hinge {} at {} range {} rad to {} rad{open} handle {}",
                shape_lfo(shape),
                pos(at),
                dir_lfo(hinge_axis),
                pos(hinge_at),
                num(range[0]),
                num(range[1]),
                pos(handle)
            )
        }
    }
}
