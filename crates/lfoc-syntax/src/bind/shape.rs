//! Shapes: `box(X, Y, Z)`, `cylinder(r R, h H)` and `superquadric(a A, b B, c C, e1 E1, e2 E2)`
//! to a [`Shape`] with its lengths.

use super::super::ast::*;
use super::super::atom::{Arg, Atom, RawQuantity, Word};
use super::super::error::SyntaxError;
use super::super::suggest::suggest;
use super::quantity;
use lfoc_core::span::Span;

const SHAPES: [&str; 3] = ["box", "cylinder", "superquadric"];
const BOX_USAGE: &str = "box(X, Y, Z)";
const CYLINDER_USAGE: &str = "cylinder(r R, h H)";
const SUPERQUADRIC_USAGE: &str = "superquadric(a A, b B, c C, e1 E1, e2 E2)";

pub(super) fn shape(name: &Word<'_>, args: &[Arg<'_>], span: Span) -> Result<Shape, SyntaxError> {
    let kind = match name.name {
        "box" => {
            let bad = || SyntaxError::ShapeArguments {
                span,
                shape: "box",
                usage: BOX_USAGE,
            };
            if args.len() != 3 {
                return Err(bad());
            }
            let mut size = Vec::with_capacity(3);
            for arg in args {
                match (arg.label.as_ref(), arg.atoms.as_slice()) {
                    (None, [Atom::Quantity(q)]) => size.push(length_arg(q)?),
                    _ => return Err(bad()),
                }
            }
            let [x, y, z]: [Quantity; 3] = size.try_into().map_err(|_| bad())?;
            ShapeKind::Box { size: [x, y, z] }
        }
        "cylinder" => {
            let [r, h] = named_args(args, ["r", "h"], span, "cylinder", CYLINDER_USAGE)?;
            ShapeKind::Cylinder {
                radius: length_arg(r)?,
                height: length_arg(h)?,
            }
        }
        "superquadric" => {
            let [a, b, c, e1, e2] = named_args(
                args,
                ["a", "b", "c", "e1", "e2"],
                span,
                "superquadric",
                SUPERQUADRIC_USAGE,
            )?;
            for e in [e1, e2] {
                if e.unit.is_some() {
                    return Err(SyntaxError::UnexpectedUnit {
                        span: e.span,
                        what: "a superquadric exponent",
                    });
                }
            }
            ShapeKind::Superquadric {
                semi_axes: [length_arg(a)?, length_arg(b)?, length_arg(c)?],
                e1: quantity(e1),
                e2: quantity(e2),
            }
        }
        other => {
            return Err(SyntaxError::ShapeUnknown {
                span: name.span,
                found: other.to_owned(),
                suggestion: suggest(other, SHAPES),
            })
        }
    };
    Ok(Shape { kind, span })
}

/// Arguments written `NAME VALUE` (or `NAME: VALUE`), each exactly once, in the given order.
fn named_args<'a, const N: usize>(
    args: &'a [Arg],
    names: [&str; N],
    span: Span,
    shape: &'static str,
    usage: &'static str,
) -> Result<[&'a RawQuantity; N], SyntaxError> {
    let bad = || SyntaxError::ShapeArguments { span, shape, usage };
    if args.len() != N {
        return Err(bad());
    }
    let mut out = Vec::with_capacity(N);
    for (arg, name) in args.iter().zip(names) {
        let q = match (arg.label.as_ref(), arg.atoms.as_slice()) {
            (Some(l), [Atom::Quantity(q)]) if l.name == name => q,
            (None, [Atom::Word(w), Atom::Quantity(q)]) if w.name == name => q,
            _ => return Err(bad()),
        };
        out.push(q);
    }
    out.try_into().map_err(|_| bad())
}

fn length_arg(q: &RawQuantity) -> Result<Quantity, SyntaxError> {
    match q.unit {
        Some(u) if u.is_length() => {
            let q = quantity(q);
            super::range::length(&q, "a size")?;
            Ok(q)
        }
        Some(u) => Err(SyntaxError::WrongUnit {
            span: q.span,
            found: u.as_str(),
            wants_angle: false,
        }),
        None => Err(SyntaxError::MissingUnit {
            span: q.span,
            value: q.value,
            wants_angle: false,
        }),
    }
}
