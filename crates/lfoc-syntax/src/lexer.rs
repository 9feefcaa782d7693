//! The fast path: a hand-written lexer from one statement to clause atoms, used before pest.
//!
//! `grammar.pest` stays the specification of the statement syntax; this module is a direct
//! transcription of it into byte-level recursive descent, one function per rule, with the same
//! ordered choices and the same implicit whitespace (`skip` = whitespace and `//` comments between
//! the elements of a non-atomic rule). It either produces exactly the atoms the pest path would
//! produce (same kinds, names, values and byte spans) or gives up (`None`), in which case the
//! caller re-runs the pest path, which accepts the statement or explains what is wrong with it.
//! Giving up is always allowed, so this module never reports an error itself: every diagnostic
//! of the stage still comes from pest and `parser.rs`, byte for byte.
//!
//! Two consequences of pest's semantics are reproduced on purpose, because they show in spans:
//! a rule ending in an optional element (`quantity = number ~ unit?`, `component`, and `vector`
//! with its trailing `unit?`) consumes the whitespace before the optional element even when the
//! element is absent, so such an atom's span includes trailing whitespace and comments inside
//! the statement; and `unit` matches only a whole word (`!ident_char` after it).
//!
//! Why it exists: pest's generic matching and per-call set-up were ~2/3 of the parse time
//! (BENCHMARKS.md, front end). `crates/lfoc/tests/parse.rs` (`fast_lexer_agrees_with_the_grammar`)
//! runs both paths on every statement of the test data, the examples, the language reference
//! and seeded random mutations of them, and requires identical atoms or a deferral.

use super::ast::{Axis, Ident, Unit};
use super::atom::{Arg, Atom, RawQuantity, RawVector, Statement, Word};
use lfoc_core::span::Span;

/// Lex the statement text `source[span]`, or `None` to defer to the pest path.
pub(crate) fn lex_statement(source: &str, span: Span) -> Option<Statement<'_>> {
    let text = &source[span.start..span.end];
    let mut c = Cursor {
        text,
        bytes: text.as_bytes(),
        pos: 0,
        offset: span.start,
        defer: false,
    };
    // statement = { SOI ~ binding? ~ atom* ~ EOI }
    c.skip();
    let binding = c.binding();
    let mut atoms = Vec::new();
    loop {
        c.skip();
        if c.pos == c.bytes.len() {
            break;
        }
        // An atom that does not match here means EOI cannot match either.
        atoms.push(c.atom()?);
    }
    if c.defer {
        return None;
    }
    Some(Statement { binding, atoms })
}

struct Cursor<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
    /// Absolute offset of `text` in the file.
    offset: usize,
    /// Set when the grammar matches but the pest path would report an error (a number out of
    /// range) or when this lexer is unsure: the statement goes to pest.
    defer: bool,
}

fn is_ident_start(b: u8) -> bool {
    b.is_ascii_alphabetic() || b == b'_'
}

fn is_ident_char(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

impl<'a> Cursor<'a> {
    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }

    fn peek_at(&self, ahead: usize) -> Option<u8> {
        self.bytes.get(self.pos + ahead).copied()
    }

    fn span(&self, start: usize, end: usize) -> Span {
        Span::new(self.offset + start, self.offset + end)
    }

    /// `WHITESPACE = (' ' | '\t'..'\r')+` and `COMMENT = "//" (!"\n" ANY)*`, any number of each.
    fn skip(&mut self) {
        while let Some(b) = self.peek() {
            match b {
                b' ' | b'\t'..=b'\r' => self.pos += 1,
                b'/' if self.peek_at(1) == Some(b'/') => {
                    self.pos = self.bytes[self.pos..]
                        .iter()
                        .position(|&b| b == b'\n')
                        .map_or(self.bytes.len(), |p| self.pos + p);
                }
                _ => break,
            }
        }
    }

    /// `ident = @{ (ASCII_ALPHA | "_") ~ ident_char* }`: the end of an identifier at `pos`.
    fn ident_end(&self) -> Option<usize> {
        if !self.peek().is_some_and(is_ident_start) {
            return None;
        }
        let run = self.bytes[self.pos + 1..]
            .iter()
            .position(|&b| !is_ident_char(b))
            .unwrap_or(self.bytes.len() - self.pos - 1);
        Some(self.pos + 1 + run)
    }

    fn word(&mut self) -> Option<Word<'a>> {
        let start = self.pos;
        let end = self.ident_end()?;
        self.pos = end;
        Some(Word {
            name: &self.text[start..end],
            span: self.span(start, end),
        })
    }

    /// `binding = { ident ~ equals }`, optional: restores the position when absent.
    fn binding(&mut self) -> Option<Ident> {
        let save = self.pos;
        let end = self.ident_end()?;
        self.pos = end;
        self.skip();
        if self.peek() == Some(b'=') {
            let name = Ident {
                name: self.text[save..end].to_owned(),
                span: self.span(save, end),
            };
            self.pos += 1;
            return Some(name);
        }
        self.pos = save;
        None
    }

    /// `atom = _{ vector | list | quantity | axis | call | word }`. `None` leaves the position
    /// unspecified; every caller then fails or restores.
    fn atom(&mut self) -> Option<Atom<'a>> {
        match self.peek()? {
            b'[' => self.list(),
            b'a'..=b'z' | b'A'..=b'Z' | b'_' => {
                let end = self.ident_end()?;
                if self.bytes.get(end) == Some(&b'(') {
                    // `call` is tried before `word`. When the call fails the statement fails in
                    // the grammar too (only a vector could follow the word, and a vector body
                    // is also a call body), but pest shall say so: defer.
                    let name = self.word()?;
                    let call = self.call(name);
                    if call.is_none() {
                        self.defer = true;
                    }
                    call
                } else {
                    self.word().map(Atom::Word)
                }
            }
            _ => self.arg_atom(),
        }
    }

    /// `arg_atom = _{ vector | quantity | axis | word }`.
    fn arg_atom(&mut self) -> Option<Atom<'a>> {
        match self.peek()? {
            b'(' => self.vector().map(Atom::Vector),
            b'0'..=b'9' | b'.' => self.quantity().map(Atom::Quantity),
            b'+' | b'-' => match self.peek_at(1)? {
                b'0'..=b'9' | b'.' => self.quantity().map(Atom::Quantity),
                _ => self.axis(),
            },
            b'a'..=b'z' | b'A'..=b'Z' | b'_' => self.word().map(Atom::Word),
            _ => None,
        }
    }

    /// `axis = @{ ("+" | "-") ~ ident }`.
    fn axis(&mut self) -> Option<Atom<'a>> {
        let start = self.pos;
        self.pos += 1;
        let end = self.ident_end()?;
        self.pos = end;
        let span = self.span(start, end);
        let axis = match &self.text[start + 1..end] {
            "x" => Axis::X,
            "y" => Axis::Y,
            "z" => Axis::Z,
            _ => {
                return Some(Atom::SignedWord(Word {
                    name: &self.text[start..end],
                    span,
                }))
            }
        };
        Some(Atom::Axis {
            axis,
            negative: self.bytes[start] == b'-',
            span,
        })
    }

    /// `number = @{ ("+"|"-")? ~ (DIGIT+ ~ ("." ~ DIGIT*)? | "." ~ DIGIT+) ~ (("e"|"E") ~
    /// ("+"|"-")? ~ DIGIT+)? }`, and its value.
    fn number(&mut self) -> Option<f64> {
        let start = self.pos;
        if matches!(self.peek(), Some(b'+' | b'-')) {
            self.pos += 1;
        }
        let digits = |c: &mut Self| {
            let from = c.pos;
            while c.peek().is_some_and(|b| b.is_ascii_digit()) {
                c.pos += 1;
            }
            c.pos - from
        };
        if digits(self) > 0 {
            if self.peek() == Some(b'.') {
                self.pos += 1;
                digits(self);
            }
        } else if self.peek() == Some(b'.') && self.peek_at(1).is_some_and(|b| b.is_ascii_digit()) {
            self.pos += 1;
            digits(self);
        } else {
            self.pos = start;
            return None;
        }
        if matches!(self.peek(), Some(b'e' | b'E')) {
            let save = self.pos;
            self.pos += 1;
            if matches!(self.peek(), Some(b'+' | b'-')) {
                self.pos += 1;
            }
            if digits(self) == 0 {
                self.pos = save;
            }
        }
        let value = self.text[start..self.pos]
            .parse::<f64>()
            .unwrap_or(f64::INFINITY);
        if !value.is_finite() {
            // The pest path reports `NumberOutOfRange`.
            self.defer = true;
        }
        Some(value)
    }

    /// `unit = @{ ("mm" | "cm" | "m" | "deg" | "rad") ~ !ident_char }`: the whole word at `pos`.
    fn unit(&mut self) -> Option<(Unit, Span)> {
        let run = self.bytes[self.pos..]
            .iter()
            .position(|&b| !is_ident_char(b))
            .unwrap_or(self.bytes.len() - self.pos);
        let unit = match &self.bytes[self.pos..self.pos + run] {
            b"mm" => Unit::Mm,
            b"cm" => Unit::Cm,
            b"m" => Unit::M,
            b"deg" => Unit::Deg,
            b"rad" => Unit::Rad,
            _ => return None,
        };
        let span = self.span(self.pos, self.pos + run);
        self.pos += run;
        Some((unit, span))
    }

    /// `quantity = { number ~ unit? }` (also `component`): the whitespace before an absent
    /// unit belongs to the span, as in pest.
    fn quantity(&mut self) -> Option<RawQuantity> {
        let start = self.pos;
        let value = self.number()?;
        self.skip();
        let unit = self.unit().map(|(u, _)| u);
        Some(RawQuantity {
            value,
            unit,
            span: self.span(start, self.pos),
        })
    }

    /// `vector = { "(" ~ (component ~ (comma ~ component)*)? ~ comma? ~ close_paren ~ unit? }`.
    fn vector(&mut self) -> Option<RawVector> {
        let start = self.pos;
        self.pos += 1;
        self.skip();
        let mut components = Vec::new();
        if let Some(first) = self.quantity() {
            components.push(first);
            loop {
                let save = self.pos;
                self.skip();
                if self.peek() == Some(b',') {
                    self.pos += 1;
                    self.skip();
                    if let Some(q) = self.quantity() {
                        components.push(q);
                        continue;
                    }
                }
                self.pos = save;
                break;
            }
        }
        self.close(b')')?;
        self.skip();
        let unit = self.unit();
        Some(RawVector {
            components,
            unit,
            span: self.span(start, self.pos),
        })
    }

    /// `comma? ~ close`: the end of a bracketed sequence.
    fn close(&mut self, close: u8) -> Option<()> {
        self.skip();
        if self.peek() == Some(b',') {
            self.pos += 1;
            self.skip();
        }
        if self.peek() != Some(close) {
            return None;
        }
        self.pos += 1;
        Some(())
    }

    /// `(item ~ (comma ~ item)*)?`: the items read from `pos`, which is left after the last one
    /// (before a trailing comma, which the caller's closing rule allows).
    fn separated<T>(&mut self, mut item: impl FnMut(&mut Self) -> Option<T>) -> Vec<T> {
        let mut items = Vec::new();
        let save = self.pos;
        let Some(first) = item(self) else {
            self.pos = save;
            return items;
        };
        items.push(first);
        loop {
            let save = self.pos;
            self.skip();
            if self.peek() == Some(b',') {
                self.pos += 1;
                self.skip();
                if let Some(next) = item(self) {
                    items.push(next);
                    continue;
                }
            }
            self.pos = save;
            return items;
        }
    }

    /// `list = { "[" ~ (atom ~ (comma ~ atom)*)? ~ comma? ~ close_bracket }`.
    fn list(&mut self) -> Option<Atom<'a>> {
        let start = self.pos;
        self.pos += 1;
        self.skip();
        let items = self.separated(Self::atom);
        self.close(b']')?;
        Some(Atom::List {
            items,
            span: self.span(start, self.pos),
        })
    }

    /// `call = { call_name ~ "(" ~ (arg ~ (comma ~ arg)*)? ~ comma? ~ close_paren }`, with the
    /// name already read and `pos` on the `(`.
    fn call(&mut self, name: Word<'a>) -> Option<Atom<'a>> {
        self.pos += 1;
        self.skip();
        let args = self.separated(Self::arg);
        self.close(b')')?;
        let span = Span::new(name.span.start, self.offset + self.pos);
        Some(Atom::Call { name, args, span })
    }

    /// `arg = { (label ~ colon)? ~ arg_atom+ }`.
    fn arg(&mut self) -> Option<Arg<'a>> {
        let start = self.pos;
        let mut label = None;
        if let Some(end) = self.ident_end() {
            self.pos = end;
            self.skip();
            if self.peek() == Some(b':') {
                label = Some(Word {
                    name: &self.text[start..end],
                    span: self.span(start, end),
                });
                self.pos += 1;
                self.skip();
            } else {
                self.pos = start;
            }
        }
        // pest reads `arg_atom+` as `arg_atom ~ arg_atom*`: the whitespace after the first atom
        // is consumed even when no second atom follows, and then belongs to the span.
        let mut atoms = vec![self.arg_atom()?];
        self.skip();
        let mut save = self.pos;
        while let Some(atom) = self.arg_atom() {
            atoms.push(atom);
            save = self.pos;
            self.skip();
        }
        self.pos = save;
        Some(Arg {
            label,
            atoms,
            span: self.span(start, self.pos),
        })
    }
}
