//! The pest boundary (STYLE.md 13): the only module that names `pest`. It parses one statement
//! (already cut out of the program by `split`) into our own clause atoms and turns a pest error
//! into a [`SyntaxError`] in user words. Spans here are absolute byte offsets into the file.
//!
//! This is the reference path: `super::lexer` handles statements first and defers here for
//! every statement it does not accept, so all syntax errors are pest's.

use pest::error::{ErrorVariant, InputLocation};
use pest::iterators::Pair;
use pest::Parser as _;

use super::ast::{Axis, Ident, Unit};
use super::atom::{Arg, Atom, RawQuantity, RawVector, Statement, Word};
use super::error::SyntaxError;
use lfoc_core::span::Span;

#[derive(pest_derive::Parser)]
#[grammar = "grammar.pest"]
struct Grammar;

/// Parse the statement text `source[span]`.
pub(crate) fn parse_statement(source: &str, span: Span) -> Result<Statement<'_>, SyntaxError> {
    let text = &source[span.start..span.end];
    let mut pairs =
        Grammar::parse(Rule::statement, text).map_err(|e| syntax_error(text, span.start, e))?;
    let top = pairs.next().expect("the statement rule matched");
    let b = Builder { offset: span.start };
    let mut binding = None;
    let mut atoms = Vec::new();
    for pair in top.into_inner() {
        match pair.as_rule() {
            Rule::binding => {
                let ident = pair.into_inner().next().expect("binding has a name");
                binding = Some(b.ident(&ident));
            }
            Rule::EOI => {}
            _ => atoms.push(b.atom(pair)?),
        }
    }
    Ok(Statement { binding, atoms })
}

struct Builder {
    offset: usize,
}

impl Builder {
    fn span(&self, pair: &Pair<'_, Rule>) -> Span {
        let s = pair.as_span();
        Span::new(self.offset + s.start(), self.offset + s.end())
    }

    fn ident(&self, pair: &Pair<'_, Rule>) -> Ident {
        self.word(pair).ident()
    }

    fn word<'i>(&self, pair: &Pair<'i, Rule>) -> Word<'i> {
        Word {
            name: pair.as_str(),
            span: self.span(pair),
        }
    }

    fn atom<'i>(&self, pair: Pair<'i, Rule>) -> Result<Atom<'i>, SyntaxError> {
        let span = self.span(&pair);
        Ok(match pair.as_rule() {
            Rule::word | Rule::label => Atom::Word(self.word(&pair)),
            Rule::axis => {
                let text = pair.as_str();
                let axis = match &text[1..] {
                    "x" => Axis::X,
                    "y" => Axis::Y,
                    "z" => Axis::Z,
                    _ => return Ok(Atom::SignedWord(self.word(&pair))),
                };
                Atom::Axis {
                    axis,
                    negative: text.starts_with('-'),
                    span,
                }
            }
            Rule::quantity => Atom::Quantity(self.quantity(pair)?),
            Rule::vector => {
                let mut components = Vec::new();
                let mut unit = None;
                for inner in pair.into_inner() {
                    match inner.as_rule() {
                        Rule::component => components.push(self.quantity(inner)?),
                        Rule::unit => unit = Some((unit_of(inner.as_str()), self.span(&inner))),
                        _ => {}
                    }
                }
                Atom::Vector(RawVector {
                    components,
                    unit,
                    span,
                })
            }
            Rule::list => {
                let mut items = Vec::new();
                for inner in pair.into_inner() {
                    if !matches!(inner.as_rule(), Rule::comma | Rule::close_bracket) {
                        items.push(self.atom(inner)?);
                    }
                }
                Atom::List { items, span }
            }
            Rule::call => {
                let mut inner = pair.into_inner();
                let name = self.word(&inner.next().expect("call has a name"));
                let mut args = Vec::new();
                for arg in inner {
                    if arg.as_rule() == Rule::arg {
                        args.push(self.arg(arg)?);
                    }
                }
                Atom::Call { name, args, span }
            }
            other => unreachable!("rule {other:?} is not an atom"),
        })
    }

    fn arg<'i>(&self, pair: Pair<'i, Rule>) -> Result<Arg<'i>, SyntaxError> {
        let span = self.span(&pair);
        let mut label = None;
        let mut atoms = Vec::new();
        let mut inner = pair.into_inner().peekable();
        // `label ~ colon` is only a label when the colon follows; otherwise the grammar
        // backtracked and the first word is an ordinary `word` atom.
        while let Some(p) = inner.next() {
            match p.as_rule() {
                Rule::label if inner.peek().map(|n| n.as_rule()) == Some(Rule::colon) => {
                    label = Some(self.word(&p));
                }
                Rule::colon => {}
                _ => atoms.push(self.atom(p)?),
            }
        }
        Ok(Arg { label, atoms, span })
    }

    fn quantity(&self, pair: Pair<'_, Rule>) -> Result<RawQuantity, SyntaxError> {
        let span = self.span(&pair);
        let mut value = 0.0;
        let mut unit = None;
        for inner in pair.into_inner() {
            match inner.as_rule() {
                Rule::number => {
                    value = inner.as_str().parse::<f64>().unwrap_or(f64::INFINITY);
                    if !value.is_finite() {
                        return Err(SyntaxError::NumberOutOfRange {
                            span: self.span(&inner),
                        });
                    }
                }
                Rule::unit => unit = Some(unit_of(inner.as_str())),
                _ => {}
            }
        }
        Ok(RawQuantity { value, unit, span })
    }
}

fn unit_of(text: &str) -> Unit {
    Unit::parse(text).expect("the grammar admits only known units")
}

/// A pest error in user words: what was found, and what could have come instead.
fn syntax_error(text: &str, offset: usize, e: pest::error::Error<Rule>) -> SyntaxError {
    let pos = match e.location {
        InputLocation::Pos(p) => p,
        InputLocation::Span((s, _)) => s,
    };
    let mut expected: Vec<&'static str> = Vec::new();
    if let ErrorVariant::ParsingError { positives, .. } = &e.variant {
        for rule in positives {
            let word = user_words(*rule);
            if !expected.contains(&word) {
                expected.push(word);
            }
        }
    }
    let found = text[pos..].chars().next();
    let len = found.map_or(0, char::len_utf8);
    SyntaxError::Unexpected {
        span: Span::new(offset + pos, offset + pos + len),
        found: found.map(|c| c.to_string()),
        expected,
    }
}

fn user_words(rule: Rule) -> &'static str {
    match rule {
        Rule::word | Rule::ident | Rule::label | Rule::binding | Rule::call_name => "a name",
        Rule::number | Rule::quantity | Rule::component => "a number",
        Rule::unit => "a unit (`m`, `cm`, `mm`, `deg`, `rad`)",
        Rule::vector => "a vector `(x, y, z)`",
        Rule::list => "a list `[...]`",
        Rule::call => "a call such as `box(...)`",
        Rule::axis => "an axis such as `+z`",
        Rule::arg => "an argument",
        Rule::comma => "`,`",
        Rule::colon => "`:`",
        Rule::equals => "`=`",
        Rule::close_paren => "`)`",
        Rule::close_bracket => "`]`",
        Rule::EOI => "`;`",
        Rule::statement | Rule::atom | Rule::arg_atom => "a value",
        Rule::WHITESPACE | Rule::COMMENT | Rule::ident_char => "a space",
    }
}
