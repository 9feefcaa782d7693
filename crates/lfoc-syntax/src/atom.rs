//! Clause atoms: what one statement is made of before binding. Two producers build them and
//! must agree exactly: the fast hand-written lexer ([`super::lexer`], used first) and the pest
//! grammar ([`super::parser`], the language's specification, used to explain every statement the
//! lexer does not accept). `crates/lfoc/tests/parse.rs` checks the agreement.

use super::ast::{Axis, Ident, Unit};
use lfoc_core::span::Span;

/// A statement as the grammar sees it: an optional `NAME =` and a sequence of clause atoms.
#[derive(Clone, Debug)]
pub(crate) struct Statement<'a> {
    pub binding: Option<Ident>,
    pub atoms: Vec<Atom<'a>>,
}

/// A word as written, borrowed from the source: the words that only select a clause
/// (`approach`, `via`, the `laban` directions) cost no allocation; [`Word::ident`] makes the
/// AST's owned [`Ident`] for the words that stay in the tree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Word<'a> {
    pub name: &'a str,
    pub span: Span,
}

impl Word<'_> {
    pub fn ident(&self) -> Ident {
        Ident {
            name: self.name.to_owned(),
            span: self.span,
        }
    }
}

/// One clause atom. Which atoms a construct accepts is decided by `bind`, not by the grammar.
#[derive(Clone, Debug)]
pub(crate) enum Atom<'a> {
    Word(Word<'a>),
    /// `+q`: a sign before a word that is not an axis.
    SignedWord(Word<'a>),
    Axis {
        axis: Axis,
        negative: bool,
        span: Span,
    },
    Quantity(RawQuantity),
    Vector(RawVector),
    List {
        items: Vec<Atom<'a>>,
        span: Span,
    },
    Call {
        name: Word<'a>,
        args: Vec<Arg<'a>>,
        span: Span,
    },
}

impl<'a> Atom<'a> {
    pub fn span(&self) -> Span {
        match self {
            Atom::Word(i) | Atom::SignedWord(i) => i.span,
            Atom::Axis { span, .. } | Atom::List { span, .. } | Atom::Call { span, .. } => *span,
            Atom::Quantity(q) => q.span,
            Atom::Vector(v) => v.span,
        }
    }

    pub fn word(&self) -> Option<&'a str> {
        match self {
            Atom::Word(w) => Some(w.name),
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
pub(crate) struct Arg<'a> {
    pub label: Option<Word<'a>>,
    pub atoms: Vec<Atom<'a>>,
    pub span: Span,
}
