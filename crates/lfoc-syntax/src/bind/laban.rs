//! Labanotation arguments: `laban(upper: right forward low, fore: forward middle)` to a
//! [`Laban`] of two direction symbols.

use super::super::ast::*;
use super::super::atom::{Arg, Atom};
use super::super::error::SyntaxError;
use super::super::suggest::suggest;
use lfoc_core::laban::{Azimuth, LabanDirection as Symbol, Level};
use lfoc_core::span::Span;

const LABAN_WORDS: [&str; 8] = [
    "left", "right", "forward", "backward", "place", "high", "middle", "low",
];

pub(super) fn laban(args: &[Arg], span: Span) -> Result<Laban, SyntaxError> {
    let mut upper = None;
    let mut fore = None;
    for arg in args {
        let slot = match arg.label.as_ref().map(|l| l.name) {
            Some("upper") => &mut upper,
            Some("fore") => &mut fore,
            other => {
                let span = arg.label.as_ref().map_or(arg.span, |l| l.span);
                return Err(SyntaxError::LabanLimb {
                    span,
                    found: other.map(str::to_owned),
                    suggestion: other.and_then(|o| suggest(o, ["upper", "fore"])),
                });
            }
        };
        *slot = Some(laban_direction(arg)?);
    }
    match (upper, fore) {
        (Some(upper), Some(fore)) => Ok(Laban { upper, fore, span }),
        (None, _) => Err(SyntaxError::LabanMissingLimb {
            span,
            limb: "upper",
        }),
        (_, None) => Err(SyntaxError::LabanMissingLimb { span, limb: "fore" }),
    }
}

fn laban_direction(arg: &Arg) -> Result<LabanDirection, SyntaxError> {
    let value_span = match (arg.atoms.first(), arg.atoms.last()) {
        (Some(a), Some(b)) => a.span().to(b.span()),
        _ => arg.span,
    };
    let mut words: Vec<&str> = Vec::new();
    for atom in &arg.atoms {
        match atom {
            Atom::Word(w) if LABAN_WORDS.contains(&w.name) => words.push(w.name),
            Atom::Word(w) => {
                return Err(SyntaxError::LabanUnknownWord {
                    span: w.span,
                    found: w.name.to_owned(),
                    suggestion: suggest(w.name, LABAN_WORDS),
                })
            }
            other => {
                return Err(SyntaxError::LabanMalformed {
                    span: other.span(),
                    reason: "a Labanotation direction is made of words",
                    help: "write for example `forward low` or `right forward middle`".into(),
                })
            }
        }
    }
    let malformed = |reason: &'static str, help: String| SyntaxError::LabanMalformed {
        span: value_span,
        reason,
        help,
    };
    let level_of = |w: &str| match w {
        "high" => Some(Level::High),
        "middle" => Some(Level::Normal),
        "low" => Some(Level::Low),
        _ => None,
    };
    let symbol = match words.as_slice() {
        [] => {
            return Err(malformed(
                "no direction given",
                "write for example `forward low`".into(),
            ))
        }
        ["place", "high"] => Symbol::PlaceHigh,
        ["place", "low"] => Symbol::PlaceLow,
        ["place", "middle"] => {
            return Err(malformed(
                "`place` has only the levels `high` and `low`",
                "write `place high` (straight up) or `place low` (straight down)".into(),
            ))
        }
        [.., last] if level_of(last).is_none() => {
            return Err(malformed(
                "the level is missing",
                format!(
                    "end with a level: `{} low`, `middle` or `high`",
                    words.join(" ")
                ),
            ))
        }
        [front @ .., last] => {
            let level = level_of(last).expect("checked above");
            let azimuth = match front {
                ["forward"] => Azimuth::Forward,
                ["backward"] => Azimuth::Backward,
                ["left"] => Azimuth::Left,
                ["right"] => Azimuth::Right,
                ["left", "forward"] => Azimuth::LeftForward,
                ["left", "backward"] => Azimuth::LeftBackward,
                ["right", "forward"] => Azimuth::RightForward,
                ["right", "backward"] => Azimuth::RightBackward,
                [a @ ("forward" | "backward"), b @ ("left" | "right")] => {
                    return Err(malformed(
                        "the side comes first",
                        format!("write `{b} {a} {last}`"),
                    ))
                }
                _ => {
                    return Err(malformed(
                        "not one of the 26 directions",
                        "a direction is `[left|right] [forward|backward] high|middle|low`, or \
                         `place high`, `place low`"
                            .into(),
                    ))
                }
            };
            Symbol::Cell(azimuth, level)
        }
    };
    Ok(LabanDirection {
        symbol,
        span: value_span,
    })
}
