//! Binding: a statement's clause atoms against a signature pattern, giving named parameters.
//!
//! The algorithm is a single left-to-right pass with one atom of look-ahead:
//! 1. the pattern's elements up to its last required element are matched in order: a keyword
//!    must be the next word; a slot takes the next atom(s) and converts them to a [`Value`] of
//!    its kind; an optional group is entered when its leading keyword is next;
//! 2. then, until the atoms run out, the next atom must start one of the remaining clauses:
//!    the pattern's trailing optional groups or the library's common clauses (`start`, `end`,
//!    `laban(...)`, `hand`), in any order, each at most once.
//!
//! Every mismatch is a [`SyntaxError`] and the pass continues (skipping one atom when nothing
//! matches), so one statement reports all its problems. Parameters come out in signature order,
//! whatever order they were written in, so the AST does not depend on clause order.

use super::ast::*;
use super::atom::{Arg, Atom, RawQuantity};
use super::error::SyntaxError;
use super::suggest::suggest;
use crate::library::{Element, Pattern, Slot, SlotKind};
use lfoc_core::span::Span;

mod laban;
mod range;
mod shape;
mod value;

use laban::laban;
use shape::shape;
use value::{direction, points, position};

const AXIS_WORDS: [&str; 3] = ["x", "y", "z"];

/// Bind `atoms` (everything after the statement's keyword) to `pattern` followed by `common`.
/// `owner` names the statement in messages and marks where a missing first value belongs.
pub(crate) fn bind(
    pattern: &Pattern,
    common: &Pattern,
    owner: &Ident,
    atoms: &[Atom],
    errors: &mut Vec<SyntaxError>,
) -> Vec<Param> {
    let mut b = Binder {
        atoms,
        cur: 0,
        last_span: owner.span,
        errors,
        params: Vec::new(),
        ran_out: false,
    };
    let free = pattern.free_order_start();
    let mut order = 0;
    for element in &pattern.elements[..free] {
        match element {
            Element::Optional(group) => {
                if b.starts(&group[0]) {
                    b.group(group, order);
                }
            }
            _ => b.group(std::slice::from_ref(element), order),
        }
        order += element_slots(element);
    }
    // The free-order tail: (group, index of its first slot, span where it was first given).
    let mut tail: Vec<(&[Element], usize, Option<Span>)> = Vec::new();
    for element in pattern.elements[free..].iter().chain(&common.elements) {
        if let Element::Optional(group) = element {
            tail.push((group, order, None));
        }
        order += element_slots(element);
    }
    while let Some(atom) = b.peek() {
        let span = atom.span();
        match tail.iter_mut().find(|(g, _, _)| b.starts(&g[0])) {
            Some((group, first, seen)) => {
                if let Some(first_span) = *seen {
                    b.errors.push(SyntaxError::DuplicateClause {
                        span,
                        first: first_span,
                        clause: lead_text(&group[0]),
                    });
                    let before = b.params.len();
                    b.group(group, *first);
                    b.params.truncate(before);
                } else {
                    *seen = Some(span);
                    b.group(group, *first);
                }
            }
            None => {
                let unused: Vec<&(&[Element], usize, Option<Span>)> =
                    tail.iter().filter(|(_, _, seen)| seen.is_none()).collect();
                let leads: Vec<String> = unused.iter().map(|(g, _, _)| lead_text(&g[0])).collect();
                let suggestion = atom
                    .word()
                    .and_then(|w| suggest(w, leads.iter().map(String::as_str)))
                    .map(str::to_owned);
                b.errors.push(SyntaxError::UnexpectedClause {
                    span,
                    found: describe_atom(atom),
                    expected: leads.iter().map(|l| format!("`{l}`")).collect(),
                    suggestion: suggestion.clone(),
                    task: owner.name.clone(),
                });
                b.advance();
                // A misspelt clause keyword (`surfce +z`): bind the rest of the clause it
                // resembles, so its value is not reported a second time.
                let resembled = suggestion.and_then(|s| {
                    tail.iter_mut()
                        .find(|(g, _, seen)| seen.is_none() && lead_text(&g[0]) == s)
                });
                if let Some((group, first, seen)) = resembled {
                    if matches!(group[0], Element::Keyword(_)) {
                        *seen = Some(span);
                        let before = b.params.len();
                        b.group(&group[1..], *first);
                        b.params.truncate(before);
                    }
                }
            }
        }
    }
    let mut params = b.params;
    params.sort_by_key(|(order, _)| *order);
    // A fresh, exact allocation: collecting in place would keep the working list's larger one
    // for the life of the program.
    let mut out = Vec::with_capacity(params.len());
    out.extend(params.into_iter().map(|(_, p)| p));
    out
}

fn element_slots(element: &Element) -> usize {
    match element {
        Element::Keyword(_) => 0,
        Element::Slot(_) => 1,
        Element::Optional(g) => g.iter().map(element_slots).sum(),
    }
}

/// The word that starts a clause, as the user writes it.
fn lead_text(element: &Element) -> String {
    match element {
        Element::Keyword(k) => k.clone(),
        Element::Slot(s) if s.kind == SlotKind::Laban => "laban(...)".into(),
        Element::Slot(s) => s.name.clone(),
        Element::Optional(g) => lead_text(&g[0]),
    }
}

struct Binder<'a, 's, 'e> {
    atoms: &'a [Atom<'s>],
    cur: usize,
    /// The span of the last atom consumed, where a missing value is reported.
    last_span: Span,
    errors: &'e mut Vec<SyntaxError>,
    params: Vec<(usize, Param)>,
    /// The atoms ran out before the pattern did: report that once, not once per element.
    ran_out: bool,
}

impl<'a, 's> Binder<'a, 's, '_> {
    fn peek(&self) -> Option<&'a Atom<'s>> {
        self.atoms.get(self.cur)
    }

    fn advance(&mut self) -> Option<&'a Atom<'s>> {
        let atom = self.atoms.get(self.cur)?;
        self.cur += 1;
        self.last_span = atom.span();
        Some(atom)
    }

    /// Whether the next atom begins `element` (a keyword, or the `laban` call).
    fn starts(&self, element: &Element) -> bool {
        match (element, self.peek()) {
            (Element::Keyword(k), Some(Atom::Word(w))) => w.name == *k,
            (Element::Slot(s), Some(Atom::Call { name, .. })) => {
                s.kind == SlotKind::Laban && name.name == "laban"
            }
            _ => false,
        }
    }

    /// Match a sequence of keywords and slots; slot `k` of the group gets order `first + k`.
    fn group(&mut self, elements: &[Element], first: usize) {
        let mut keyword_span: Option<Span> = None;
        let mut order = first;
        for element in elements {
            match element {
                Element::Keyword(k) => keyword_span = self.keyword(k),
                Element::Slot(slot) => {
                    if let Some(value) = self.slot(slot) {
                        let start = keyword_span.unwrap_or(value.span());
                        let span = start.to(value.span());
                        self.params.push((
                            order,
                            Param {
                                name: slot.name.clone(),
                                keyword_span,
                                value,
                                span,
                            },
                        ));
                    }
                    keyword_span = None;
                    order += 1;
                }
                Element::Optional(g) => {
                    if self.starts(&g[0]) {
                        self.group(g, order);
                    }
                    order += element_slots(element);
                }
            }
        }
    }

    fn keyword(&mut self, keyword: &str) -> Option<Span> {
        match self.peek() {
            Some(Atom::Word(w)) if w.name == keyword => {
                self.advance();
                Some(w.span)
            }
            other => {
                if self.ran_out {
                    return None;
                }
                self.ran_out = other.is_none();
                let span = other.map_or(end_of(self.last_span), Atom::span);
                self.errors.push(SyntaxError::MissingKeyword {
                    span,
                    keyword: keyword.to_owned(),
                    found: other.map(describe_atom),
                });
                // A misspelt keyword (`ontoo`) is taken as the keyword, so its value still binds.
                if let Some(Atom::Word(w)) = other {
                    if suggest(w.name, [keyword]).is_some() {
                        self.advance();
                    }
                }
                None
            }
        }
    }

    fn slot(&mut self, slot: &Slot) -> Option<Value> {
        let Some(atom) = self.peek() else {
            if self.ran_out {
                return None;
            }
            self.ran_out = true;
            self.errors.push(SyntaxError::MissingValue {
                span: self.last_span,
                slot: slot.name.replace('_', " "),
                expected: slot.kind.describe(),
                example: example(&slot.kind),
            });
            return None;
        };
        self.advance();
        let wrong = |errors: &mut Vec<SyntaxError>| {
            errors.push(SyntaxError::WrongValue {
                span: atom.span(),
                slot: slot.name.replace('_', " "),
                expected: slot.kind.describe(),
                found: kind_of(atom),
            });
            None
        };
        match (&slot.kind, atom) {
            // `hole(NAME)` stands for any value (an importer's missing geometry).
            (_, Atom::Call { name, args, .. }) if name.name == "hole" => match args.as_slice() {
                [Arg {
                    label: None, atoms, ..
                }] => match atoms.as_slice() {
                    [Atom::Word(w)] => Some(Value::Hole(w.ident())),
                    _ => wrong(self.errors),
                },
                _ => wrong(self.errors),
            },
            (SlotKind::Object | SlotKind::Surface, Atom::Word(w)) => Some(Value::Name(w.ident())),
            (SlotKind::Enum(options), Atom::Word(w)) => {
                if options.iter().any(|o| o == w.name) {
                    Some(Value::Word(w.ident()))
                } else {
                    self.errors.push(SyntaxError::BadWord {
                        span: w.span,
                        slot: slot.name.replace('_', " "),
                        found: w.name.to_owned(),
                        options: options.clone(),
                        suggestion: suggest(w.name, options.iter().map(String::as_str))
                            .map(str::to_owned),
                    });
                    None
                }
            }
            (SlotKind::Direction, _) => match direction(atom) {
                Ok(Some(d)) => Some(Value::Direction(d)),
                Ok(None) => wrong(self.errors),
                Err(e) => {
                    self.errors.push(e);
                    None
                }
            },
            (SlotKind::Length | SlotKind::Angle | SlotKind::Number, Atom::Quantity(q)) => {
                let q = self.quantity(q, &slot.kind)?;
                if slot.kind == SlotKind::Length {
                    self.ok(range::length(&q, "a distance"))?;
                }
                Some(Value::Quantity(q))
            }
            (SlotKind::Position, Atom::Vector(v)) => {
                let result = position(v);
                self.stray_unit(false);
                self.ok(result).map(|v| Value::Position(Box::new(v)))
            }
            (SlotKind::Points, Atom::List { items, span }) => {
                let result = points(items, *span, slot);
                self.ok(result).map(Value::Points)
            }
            (SlotKind::Laban, Atom::Call { name, args, span }) if name.name == "laban" => {
                let result = laban(args, *span);
                self.ok(result).map(|l| Value::Laban(Box::new(l)))
            }
            (SlotKind::Shape, Atom::Call { name, args, span }) => {
                let result = shape(name, args, *span);
                self.ok(result).map(|s| Value::Shape(Box::new(s)))
            }
            _ => wrong(self.errors),
        }
    }

    fn ok<T>(&mut self, result: Result<T, SyntaxError>) -> Option<T> {
        result.map_err(|e| self.errors.push(e)).ok()
    }

    fn quantity(&mut self, q: &RawQuantity, kind: &SlotKind) -> Option<Quantity> {
        let wants_angle = *kind == SlotKind::Angle;
        let result = match (kind, q.unit) {
            (SlotKind::Number, None) => Ok(()),
            (SlotKind::Number, Some(_)) => Err(SyntaxError::UnexpectedUnit {
                span: q.span,
                what: "this number",
            }),
            (_, None) => {
                if self.stray_unit(wants_angle) {
                    return None;
                }
                Err(SyntaxError::MissingUnit {
                    span: q.span,
                    value: q.value,
                    wants_angle,
                })
            }
            (_, Some(u)) if u.is_angle() == wants_angle => Ok(()),
            (_, Some(u)) => Err(SyntaxError::WrongUnit {
                span: q.span,
                found: u.as_str(),
                wants_angle,
            }),
        };
        self.ok(result).map(|()| quantity(q))
    }

    /// After a number or vector: when the next word looks like a unit lfoc does not know
    /// (`10 km`, `90 degrees`), report it and consume it. Returns whether it did.
    fn stray_unit(&mut self, wants_angle: bool) -> bool {
        let Some(Atom::Word(w)) = self.peek() else {
            return false;
        };
        let Some(suggestion) = unit_like(w.name) else {
            return false;
        };
        self.errors.push(SyntaxError::UnknownUnit {
            span: w.span,
            found: w.name.to_owned(),
            suggestion,
            wants_angle,
        });
        self.advance();
        true
    }
}

/// Whether a word is plausibly a unit: a known foreign unit, or one edit from ours. Returns the
/// suggestion (`None` inside means "a unit, but no close one of ours").
fn unit_like(word: &str) -> Option<Option<&'static str>> {
    let spelled: &[(&str, &'static str)] = &[
        ("meter", "m"),
        ("meters", "m"),
        ("metre", "m"),
        ("metres", "m"),
        ("centimeter", "cm"),
        ("centimeters", "cm"),
        ("centimetre", "cm"),
        ("centimetres", "cm"),
        ("millimeter", "mm"),
        ("millimeters", "mm"),
        ("millimetre", "mm"),
        ("millimetres", "mm"),
        ("degree", "deg"),
        ("degrees", "deg"),
        ("radian", "rad"),
        ("radians", "rad"),
    ];
    if let Some((_, ours)) = spelled.iter().find(|(w, _)| *w == word) {
        return Some(Some(ours));
    }
    let foreign = [
        "km", "um", "nm", "in", "inch", "inches", "ft", "feet", "yd", "grad",
    ];
    let is_foreign = foreign.contains(&word);
    // Only short words count as misspelt units, so a following name (`on table`) does not.
    // Tested before the edit distance: this runs after every number and vector.
    if !is_foreign && word.len() > 4 {
        return None;
    }
    let ours = Unit::ALL.map(Unit::as_str);
    let close = suggest(word, ours);
    if is_foreign {
        return Some(close);
    }
    close.is_some().then_some(close)
}

fn end_of(span: Span) -> Span {
    Span::new(span.end, span.end)
}

fn example(kind: &SlotKind) -> Option<String> {
    Some(
        match kind {
            SlotKind::Direction => "+z",
            SlotKind::Length => "10 cm",
            SlotKind::Angle => "90 deg",
            SlotKind::Position => "(0.00, 0.05, 0.20)",
            SlotKind::Points => "[(0.00, 0.05, 0.20), (0.05, 0.15, 0.18)]",
            SlotKind::Laban => "laban(upper: forward low, fore: forward middle)",
            _ => return None,
        }
        .to_owned(),
    )
}

/// "a vector", "a name", ... for messages.
pub(crate) fn kind_of(atom: &Atom) -> &'static str {
    match atom {
        Atom::Word(_) => "a name",
        Atom::SignedWord(_) => "a signed name",
        Atom::Axis { .. } => "an axis",
        Atom::Quantity(q) => match q.unit {
            None => "a number",
            Some(u) if u.is_angle() => "an angle",
            Some(_) => "a length",
        },
        Atom::Vector(_) => "a vector",
        Atom::List { .. } => "a list",
        Atom::Call { .. } => "a call",
    }
}

/// An atom for messages: its text when short (`` `approach` ``, `` `+z` ``), else its sort.
fn describe_atom(atom: &Atom) -> String {
    match atom {
        Atom::Word(w) | Atom::SignedWord(w) => format!("`{}`", w.name),
        Atom::Axis { axis, negative, .. } => {
            let sign = if *negative { '-' } else { '+' };
            format!("`{sign}{}`", format!("{axis:?}").to_lowercase())
        }
        Atom::Call { name, .. } => format!("`{}(...)`", name.name),
        other => kind_of(other).to_owned(),
    }
}

pub(crate) fn quantity(q: &RawQuantity) -> Quantity {
    Quantity {
        value: q.value,
        unit: q.unit,
        span: q.span,
    }
}
