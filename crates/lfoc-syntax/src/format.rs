//! `fmt`: the canonical text of a program. One statement per line, single spaces, scene items
//! indented by two spaces with their `=` aligned, task clauses in signature order, numbers in
//! shortest round-trip form, axes with an explicit sign (`+z`). Comments stay where they were
//! relative to the statements (a comment inside a statement moves before it); runs of blank
//! lines between statements become one.
//!
//! Invariant (tested over every example and every `ok` test file): `format` is idempotent,
//! and its output parses to the same AST up to spans.

use std::fmt::Write as _;

use super::ast::*;
use crate::library::{Element, Library, Pattern};
use lfoc_core::span::Span;

/// The canonical text of `program`, a parse result without errors.
pub fn format(program: &Program, library: &Library) -> String {
    let entries = entries(program);
    let placed = place_comments(program, &entries);
    let mut out = Printer {
        out: String::new(),
        blank_lines: &program.blank_lines,
        prev_end: None,
    };
    let name_width = program.scene.as_ref().map_or(0, |s| {
        s.items.iter().map(|i| i.name.name.len()).max().unwrap_or(0)
    });
    for (entry, comments) in entries.iter().zip(&placed.per_entry) {
        let indent = match entry.kind {
            EntryKind::SceneItem(_) => "  ",
            EntryKind::SceneClose => "  ",
            _ => "",
        };
        for c in &comments.leading {
            out.gap(c.span.start, entry.kind != EntryKind::SceneClose);
            let _ = writeln!(out.out, "{indent}//{}", c.text);
            out.prev_end = Some(c.span.end);
        }
        let allow_gap = !matches!(entry.kind, EntryKind::SceneClose);
        out.gap(entry.span.start, allow_gap);
        let text = match entry.kind {
            EntryKind::SceneOpen => "scene {".to_owned(),
            EntryKind::SceneClose => "}".to_owned(),
            EntryKind::SceneItem(i) => {
                let item = &program.scene.as_ref().expect("scene entry").items[i];
                format!(
                    "  {:<name_width$} = {};",
                    item.name.name,
                    scene_item(&item.kind)
                )
            }
            EntryKind::Hand => {
                let hand = program.hand.as_ref().expect("hand entry");
                format!("hand {} {};", hand.laterality.as_str(), hand.model.name)
            }
            EntryKind::Task(i) => format!("{};", task(&program.tasks[i], library)),
        };
        out.out.push_str(&text);
        for (k, c) in comments.trailing.iter().enumerate() {
            if k == 0 {
                let _ = write!(out.out, " //{}", c.text);
            } else {
                let _ = write!(out.out, "\n{indent}//{}", c.text);
            }
        }
        out.out.push('\n');
        let trailing_end = comments.trailing.last().map_or(0, |c| c.span.end);
        out.prev_end = Some(entry.span.end.max(trailing_end));
        if entry.kind == EntryKind::SceneOpen {
            // No blank line directly after `scene {`.
            out.prev_end = Some(usize::MAX);
        }
    }
    for c in &placed.at_end {
        out.gap(c.span.start, true);
        let _ = writeln!(out.out, "//{}", c.text);
        out.prev_end = Some(c.span.end);
    }
    out.out
}

struct Printer<'a> {
    out: String,
    blank_lines: &'a [usize],
    /// Where the previous printed thing ended in the source; `usize::MAX` forbids a gap.
    prev_end: Option<usize>,
}

impl Printer<'_> {
    /// Print one blank line when the source had at least one between the previous thing and
    /// `start`.
    fn gap(&mut self, start: usize, allowed: bool) {
        let Some(prev) = self.prev_end else { return };
        if prev == usize::MAX || !allowed {
            self.prev_end = Some(start);
            return;
        }
        let i = self.blank_lines.partition_point(|&b| b <= prev);
        if self.blank_lines.get(i).is_some_and(|&b| b < start) {
            self.out.push('\n');
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum EntryKind {
    SceneOpen,
    SceneItem(usize),
    SceneClose,
    Hand,
    Task(usize),
}

/// One printed line and the source span it stands for.
struct Entry {
    kind: EntryKind,
    span: Span,
}

fn entries(program: &Program) -> Vec<Entry> {
    let mut out = Vec::new();
    if let Some(scene) = &program.scene {
        out.push(Entry {
            kind: EntryKind::SceneOpen,
            span: Span::new(scene.span.start, scene.span.start),
        });
        for (i, item) in scene.items.iter().enumerate() {
            out.push(Entry {
                kind: EntryKind::SceneItem(i),
                span: item.span,
            });
        }
        let close = scene.span.end.saturating_sub(1).max(scene.span.start);
        out.push(Entry {
            kind: EntryKind::SceneClose,
            span: Span::new(close, scene.span.end),
        });
    }
    if let Some(hand) = &program.hand {
        out.push(Entry {
            kind: EntryKind::Hand,
            span: hand.span,
        });
    }
    for (i, t) in program.tasks.iter().enumerate() {
        out.push(Entry {
            kind: EntryKind::Task(i),
            span: t.span,
        });
    }
    out.sort_by_key(|e| (e.span.start, e.kind == EntryKind::SceneClose));
    out
}

#[derive(Default)]
struct EntryComments<'a> {
    leading: Vec<&'a Comment>,
    trailing: Vec<&'a Comment>,
}

struct Placed<'a> {
    per_entry: Vec<EntryComments<'a>>,
    at_end: Vec<&'a Comment>,
}

/// Attach every comment to an entry: inside a statement or alone on its line → before the
/// statement it is in or precedes; after code on its line → after the last statement that
/// starts before it.
fn place_comments<'a>(program: &'a Program, entries: &[Entry]) -> Placed<'a> {
    let mut placed = Placed {
        per_entry: entries.iter().map(|_| EntryComments::default()).collect(),
        at_end: Vec::new(),
    };
    for c in &program.comments {
        // Entries are sorted by start: the last one starting before the comment is the only
        // one that can contain it, and the one after it is the next statement.
        let next = entries.partition_point(|e| e.span.start <= c.span.start);
        let before = next.checked_sub(1);
        let inside = before.filter(|&i| {
            let e = &entries[i];
            matches!(
                e.kind,
                EntryKind::SceneItem(_) | EntryKind::Hand | EntryKind::Task(_)
            ) && e.span.start < c.span.start
                && c.span.start < e.span.end
        });
        if let Some(i) = inside {
            placed.per_entry[i].leading.push(c);
            continue;
        }
        match (c.own_line, before) {
            (false, Some(i)) => placed.per_entry[i].trailing.push(c),
            _ if next < entries.len() => placed.per_entry[next].leading.push(c),
            _ => placed.at_end.push(c),
        }
    }
    placed
}

// ---------------------------------------------------------------------------------------------
// Statements

fn scene_item(kind: &SceneItemKind) -> String {
    let mut s = String::new();
    match kind {
        SceneItemKind::Surface(x) => {
            let _ = write!(
                s,
                "surface plane {} {}",
                direction(&x.normal),
                quantity(&x.offset)
            );
        }
        SceneItemKind::Object(x) => {
            let _ = write!(s, "object {} at {}", shape(&x.shape), vector(&x.at));
            opt(&mut s, "on", x.on.as_ref().map(|i| i.name.clone()));
            opt(&mut s, "yaw", x.yaw.as_ref().map(quantity));
            opt(&mut s, "upright", x.upright.as_ref().map(direction));
        }
        SceneItemKind::Fixture(x) => {
            let _ = write!(s, "fixture {} at {}", shape(&x.shape), vector(&x.at));
            opt(&mut s, "on", x.on.as_ref().map(|i| i.name.clone()));
            opt(&mut s, "yaw", x.yaw.as_ref().map(quantity));
        }
        SceneItemKind::Drawer(x) => {
            let _ = write!(
                s,
                "drawer {} at {} rails {} travel {}",
                shape(&x.shape),
                vector(&x.at),
                direction(&x.rails),
                quantity(&x.travel)
            );
            opt(&mut s, "open", x.open.as_ref().map(quantity));
            let _ = write!(s, " handle {}", vector(&x.handle));
        }
        SceneItemKind::Door(x) => {
            let _ = write!(
                s,
                "door {} at {} hinge {} at {} range {} to {}",
                shape(&x.shape),
                vector(&x.at),
                direction(&x.hinge_axis),
                vector(&x.hinge_at),
                quantity(&x.range_min),
                quantity(&x.range_max)
            );
            opt(&mut s, "open", x.open.as_ref().map(quantity));
            let _ = write!(s, " handle {}", vector(&x.handle));
        }
    }
    s
}

fn opt(s: &mut String, keyword: &str, value: Option<String>) {
    if let Some(v) = value {
        let _ = write!(s, " {keyword} {v}");
    }
}

fn task(task: &Task, library: &Library) -> String {
    let mut words = vec![task.keyword.name.clone()];
    match library.task(&task.keyword.name) {
        Some(signature) => {
            walk(&signature.syntax, task, &mut words);
            walk(library.common(), task, &mut words);
        }
        // A program built by hand with a keyword this library lacks: print the values.
        None => words.extend(task.params.iter().map(|p| value(&p.value))),
    }
    words.join(" ")
}

fn walk(pattern: &Pattern, task: &Task, words: &mut Vec<String>) {
    for element in &pattern.elements {
        match element {
            Element::Keyword(k) => words.push(k.clone()),
            Element::Slot(s) => {
                if let Some(p) = task.param(&s.name) {
                    words.push(value(&p.value));
                }
            }
            Element::Optional(group) => {
                let present = group.iter().any(|e| match e {
                    Element::Slot(s) => task.param(&s.name).is_some(),
                    _ => false,
                });
                if present {
                    walk(
                        &Pattern {
                            elements: group.clone(),
                        },
                        task,
                        words,
                    );
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Values

fn value(v: &Value) -> String {
    match v {
        Value::Name(i) | Value::Word(i) => i.name.clone(),
        Value::Direction(d) => direction(d),
        Value::Quantity(q) => quantity(q),
        Value::Position(p) => vector(p),
        Value::Points(list) => {
            let points: Vec<String> = list.points.iter().map(vector).collect();
            format!("[{}]", points.join(", "))
        }
        Value::Laban(l) => format!(
            "laban(upper: {}, fore: {})",
            l.upper.symbol.text(),
            l.fore.symbol.text()
        ),
        Value::Shape(s) => shape(s),
        Value::Hole(i) => format!("hole({})", i.name),
    }
}

fn number(x: f64) -> String {
    format!("{x}")
}

fn quantity(q: &Quantity) -> String {
    match q.unit {
        Some(u) => format!("{} {}", number(q.value), u.as_str()),
        None => number(q.value),
    }
}

fn vector(v: &Vector) -> String {
    let [x, y, z] = &v.components;
    let base = format!(
        "({}, {}, {})",
        number(x.value),
        number(y.value),
        number(z.value)
    );
    match v.unit {
        Some(u) => format!("{base} {}", u.as_str()),
        None => base,
    }
}

fn direction(d: &Direction) -> String {
    match &d.kind {
        DirectionKind::Axis { axis, negative } => {
            let sign = if *negative { '-' } else { '+' };
            let axis = match axis {
                Axis::X => 'x',
                Axis::Y => 'y',
                Axis::Z => 'z',
            };
            format!("{sign}{axis}")
        }
        DirectionKind::Named(n) => n.as_str().to_owned(),
        DirectionKind::Vector(v) => vector(v),
    }
}

fn shape(s: &Shape) -> String {
    match &s.kind {
        ShapeKind::Box { size: [x, y, z] } => {
            format!("box({}, {}, {})", quantity(x), quantity(y), quantity(z))
        }
        ShapeKind::Cylinder { radius, height } => {
            format!("cylinder(r {}, h {})", quantity(radius), quantity(height))
        }
        ShapeKind::Superquadric {
            semi_axes: [a, b, c],
            e1,
            e2,
        } => format!(
            "superquadric(a {}, b {}, c {}, e1 {}, e2 {})",
            quantity(a),
            quantity(b),
            quantity(c),
            quantity(e1),
            quantity(e2)
        ),
    }
}
