//! `import::build`: filled plan tasks and the scene become an `ast::Program`, which is printed
//! with the canonical formatter and parsed back, so the importer's output is exactly what
//! `lfoc fmt` prints and every span in the returned program points into that text.
//!
//! The tree is built with synthetic, increasing spans: the formatter only uses spans to order
//! statements and to place comments, and each task's origin comment gets a span just before
//! its task. Numbers are rounded at fixed precision (0.1 mm, 0.01°, 1e-4 for direction
//! components) so the output does not depend on floating-point noise.

use super::fill::{Filled, FilledTask};
use super::plan::{Given, Kind, Step};
use lfoc_core::geometry::Vec3;
use lfoc_core::span::Span;
use lfoc_syntax::ast::*;

/// Spans handed out in order.
#[derive(Default)]
pub struct Spans {
    next: usize,
}

impl Spans {
    pub fn take(&mut self) -> Span {
        let s = Span::new(self.next, self.next + 1);
        self.next += 2;
        s
    }
}

pub struct Header<'a> {
    pub lines: Vec<String>,
    pub hand: Laterality,
    pub scene: Option<&'a Scene>,
    /// Steps that gave no task, printed at the end.
    pub trailing: &'a [Step],
}

/// Build the program (comments included).
pub fn program(header: Header, tasks: &[FilledTask]) -> Program {
    let mut spans = Spans::default();
    let mut comments = Vec::new();
    let mut blank_lines = Vec::new();
    let mut comment = |spans: &mut Spans, text: String| {
        comments.push(Comment {
            text: format!(" {text}"),
            span: spans.take(),
            own_line: true,
        });
    };
    for line in &header.lines {
        comment(&mut spans, line.clone());
    }
    blank_lines.push(spans.take().start);
    let scene = header.scene.map(|s| respan_scene(s, &mut spans));
    blank_lines.push(spans.take().start);
    let hand_span = spans.take();
    let hand = HandDecl {
        laterality: header.hand,
        laterality_span: hand_span,
        model: ident("shadow_lite", hand_span),
        span: hand_span,
    };
    let dual = tasks
        .iter()
        .any(|t| t.hand.is_some_and(|h| h != header.hand));
    let mut out = Vec::new();
    for (k, t) in tasks.iter().enumerate() {
        let gap = spans.take();
        if k == 0 {
            blank_lines.push(gap.start);
        }
        for f in &t.folded {
            comment(
                &mut spans,
                format!("{} (approach of the grasp)", f.describe()),
            );
        }
        comment(&mut spans, t.step.describe());
        out.push(task(t, dual, &mut spans));
    }
    for s in header.trailing {
        comment(
            &mut spans,
            format!("{} (no task: nothing follows it)", s.describe()),
        );
    }
    Program {
        scene,
        hand: Some(hand),
        tasks: out,
        comments,
        blank_lines,
    }
}

fn ident(name: &str, span: Span) -> Ident {
    Ident {
        name: name.to_owned(),
        span,
    }
}

fn respan_scene(scene: &Scene, spans: &mut Spans) -> Scene {
    let start = spans.take();
    let items = scene
        .items
        .iter()
        .map(|it| {
            let span = spans.take();
            SceneItem {
                name: ident(&it.name.name, span),
                kind: it.kind.clone(),
                span,
            }
        })
        .collect();
    let end = spans.take();
    Scene {
        items,
        span: Span::new(start.start, end.end),
    }
}

fn task(t: &FilledTask, dual: bool, spans: &mut Spans) -> Task {
    let span = spans.take();
    let mut slots: Vec<(String, Filled)> = t.slots.clone();
    // A turn by a negative angle is the same turn about the reversed axis.
    if t.kind == Kind::Rotate {
        let angle = slots.iter().position(|(s, _)| s == "angle");
        let axis = slots.iter().position(|(s, _)| s == "axis");
        if let (Some(a), Some(x)) = (angle, axis) {
            if let (Filled::Given(Given::Angle(v)), Filled::Given(Given::Direction(d))) =
                (slots[a].1.clone(), slots[x].1.clone())
            {
                if v < 0.0 {
                    slots[a].1 = Filled::Given(Given::Angle(-v));
                    slots[x].1 = Filled::Given(Given::Direction(-d));
                }
            }
        }
    }
    let mut params: Vec<Param> = slots
        .iter()
        .map(|(name, f)| Param {
            name: name.clone(),
            keyword_span: None,
            value: value(f, span),
            span,
        })
        .collect();
    if dual {
        if let Some(h) = t.hand {
            params.push(Param {
                name: "hand".into(),
                keyword_span: None,
                value: Value::Word(ident(h.as_str(), span)),
                span,
            });
        }
    }
    Task {
        keyword: ident(t.kind.keyword(), span),
        params,
        span,
    }
}

fn value(f: &Filled, span: Span) -> Value {
    match f {
        Filled::Hole { name, .. } => Value::Hole(ident(name, span)),
        Filled::Given(g) => match g {
            Given::Name(n) => Value::Name(ident(n, span)),
            Given::Word(w) => Value::Word(ident(w, span)),
            Given::Direction(d) => Value::Direction(direction(*d, span)),
            Given::Length(m) => Value::Quantity(Quantity {
                value: round(m * 100.0, 2),
                unit: Some(Unit::Cm),
                span,
            }),
            Given::Angle(r) => Value::Quantity(Quantity {
                value: round(r.to_degrees(), 2),
                unit: Some(Unit::Deg),
                span,
            }),
            Given::Position(p) => Value::Position(Box::new(vector(*p, 4, span))),
            Given::Points(ps) => Value::Points(PointList {
                points: ps.iter().map(|p| vector(*p, 4, span)).collect(),
                span,
            }),
            Given::Laban { upper, fore } => Value::Laban(Box::new(Laban {
                upper: LabanDirection {
                    symbol: *upper,
                    span,
                },
                fore: LabanDirection {
                    symbol: *fore,
                    span,
                },
                span,
            })),
            Given::Unusable(_) => Value::Hole(ident("unusable", span)),
        },
    }
}

/// `x` rounded to `digits` decimals, without a negative zero.
pub fn round(x: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    (x * k).round() / k + 0.0
}

fn vector(v: Vec3, digits: i32, span: Span) -> Vector {
    let n = |x: f64| Number {
        value: round(x, digits),
        span,
    };
    Vector {
        components: [n(v.x), n(v.y), n(v.z)],
        unit: None,
        span,
    }
}

/// An axis (`+x`, `-z`) when the direction is one, else a unitless vector.
fn direction(d: Vec3, span: Span) -> Direction {
    let n = d.norm();
    let u = if n > 0.0 { d / n } else { d };
    let axes = [
        (Axis::X, Vec3::x()),
        (Axis::Y, Vec3::y()),
        (Axis::Z, Vec3::z()),
    ];
    for (axis, e) in axes {
        for negative in [false, true] {
            let e = if negative { -e } else { e };
            if (u - e).norm() < 1e-6 {
                return Direction {
                    kind: DirectionKind::Axis { axis, negative },
                    span,
                };
            }
        }
    }
    Direction {
        kind: DirectionKind::Vector(Box::new(vector(d, 4, span))),
        span,
    }
}
