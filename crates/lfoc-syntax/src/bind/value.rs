//! Values of several atoms' worth: directions, vectors, positions and point lists.

use super::super::ast::*;
use super::super::atom::{Atom, RawVector};
use super::super::error::SyntaxError;
use super::super::suggest::suggest;
use super::{kind_of, AXIS_WORDS};
use crate::library::Slot;
use lfoc_core::span::Span;

/// A direction from one atom: `Ok(None)` when the atom is of another sort entirely.
pub(super) fn direction(atom: &Atom) -> Result<Option<Direction>, SyntaxError> {
    let kind = match atom {
        Atom::Axis { axis, negative, .. } => DirectionKind::Axis {
            axis: *axis,
            negative: *negative,
        },
        Atom::Word(w) => match w.name {
            "x" => DirectionKind::Axis {
                axis: Axis::X,
                negative: false,
            },
            "y" => DirectionKind::Axis {
                axis: Axis::Y,
                negative: false,
            },
            "z" => DirectionKind::Axis {
                axis: Axis::Z,
                negative: false,
            },
            name => match NamedDirection::ALL.into_iter().find(|d| d.as_str() == name) {
                Some(d) => DirectionKind::Named(d),
                None => {
                    let candidates = AXIS_WORDS
                        .into_iter()
                        .chain(NamedDirection::ALL.map(NamedDirection::as_str));
                    return Err(SyntaxError::BadDirection {
                        span: w.span,
                        found: name.to_owned(),
                        suggestion: suggest(name, candidates).map(str::to_owned),
                    });
                }
            },
        },
        Atom::SignedWord(w) => {
            let candidates = ["+x", "-x", "+y", "-y", "+z", "-z"];
            return Err(SyntaxError::BadDirection {
                span: w.span,
                found: w.name.to_owned(),
                suggestion: suggest(w.name, candidates).map(str::to_owned),
            });
        }
        Atom::Vector(v) => {
            if let Some((_, span)) = v.unit {
                return Err(SyntaxError::UnexpectedUnit {
                    span,
                    what: "a direction vector",
                });
            }
            DirectionKind::Vector(Box::new(vector(v)?))
        }
        _ => return Ok(None),
    };
    Ok(Some(Direction {
        kind,
        span: atom.span(),
    }))
}

/// Three unitless components; the unit, if any, is the caller's business.
pub(super) fn vector(v: &RawVector) -> Result<Vector, SyntaxError> {
    if v.components.len() != 3 {
        return Err(SyntaxError::VectorArity {
            span: v.span,
            found: v.components.len(),
        });
    }
    if let Some(c) = v.components.iter().find(|c| c.unit.is_some()) {
        return Err(SyntaxError::ComponentUnit { span: c.span });
    }
    let n = |i: usize| Number {
        value: v.components[i].value,
        span: v.components[i].span,
    };
    Ok(Vector {
        components: [n(0), n(1), n(2)],
        unit: v.unit.map(|(u, _)| u),
        span: v.span,
    })
}

pub(super) fn position(v: &RawVector) -> Result<Vector, SyntaxError> {
    if let Some((u, span)) = v.unit {
        if u.is_angle() {
            return Err(SyntaxError::WrongUnit {
                span,
                found: u.as_str(),
                wants_angle: false,
            });
        }
    }
    let v = vector(v)?;
    super::range::position(&v)?;
    Ok(v)
}

pub(super) fn points(items: &[Atom], span: Span, slot: &Slot) -> Result<PointList, SyntaxError> {
    if items.is_empty() {
        return Err(SyntaxError::EmptyPoints { span });
    }
    let mut out = Vec::with_capacity(items.len());
    for item in items {
        match item {
            Atom::Vector(v) => out.push(position(v)?),
            other => {
                return Err(SyntaxError::WrongValue {
                    span: other.span(),
                    slot: format!("a point of {}", slot.name),
                    expected: "a position `(x, y, z)`".into(),
                    found: kind_of(other),
                })
            }
        }
    }
    Ok(PointList { points: out, span })
}
