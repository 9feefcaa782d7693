//! Clause atoms: what one statement is made of before binding. Two producers build them and
//! must agree exactly: the fast hand-written lexer ([`super::lexer`], used first) and the pest
//! grammar ([`super::parser`], the language's specification, used to explain every statement the
//! lexer does not accept). `compiler/tests/parse.rs` checks the agreement.

use super::ast::{Axis, Ident, Unit};
use crate::span::Span;

/// A statement as the grammar sees it: an optional `NAME =` and a sequence of clause atoms.
#[derive(Clone, Debug)]
pub(crate) struct Statement {
    pub binding: Option<Ident>,
    pub atoms: Vec<Atom>,
}

/// One clause atom. Which atoms a construct accepts is decided by `bind`, not by the grammar.
#[derive(Clone, Debug)]
pub(crate) enum Atom {
    Word(Ident),
    /// `+q`: a sign before a word that is not an axis.
    SignedWord(Ident),
    Axis {
        axis: Axis,
        negative: bool,
        span: Span,
    },
    Quantity(RawQuantity),
    Vector(RawVector),
    List {
        items: Vec<Atom>,
        span: Span,
    },
    Call {
        name: Ident,
        args: Vec<Arg>,
        span: Span,
    },
}

impl Atom {
    pub fn span(&self) -> Span {
        match self {
            Atom::Word(i) | Atom::SignedWord(i) => i.span,
            Atom::Axis { span, .. } | Atom::List { span, .. } | Atom::Call { span, .. } => *span,
            Atom::Quantity(q) => q.span,
            Atom::Vector(v) => v.span,
        }
    }

    pub fn word(&self) -> Option<&str> {
        match self {
            Atom::Word(i) => Some(&i.name),
            _ => None,
        }
    }
}

/// A number with an optional unit. Invariant: `value` is finite.
#[derive(Clone, Debug)]
pub(crate) struct RawQuantity {
    pub value: f64,
    pub unit: Option<Unit>,
    pub span: Span,
}

/// A parenthesised list of numbers, any length (the binder insists on three).
#[derive(Clone, Debug)]
pub(crate) struct RawVector {
    pub components: Vec<RawQuantity>,
    pub unit: Option<(Unit, Span)>,
    pub span: Span,
}

/// One argument of a call: `upper: forward low`, `r 10 cm` or `6 cm`.
#[derive(Clone, Debug)]
pub(crate) struct Arg {
    pub label: Option<Ident>,
    pub atoms: Vec<Atom>,
    pub span: Span,
}
