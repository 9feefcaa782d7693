//! The words of every syntax error: [`SyntaxError::to_diagnostic`].

use super::SyntaxError;
use crate::library::tasks::quote_list;
use lfoc_core::diag::Diagnostic;

const UNITS_HELP: &str = "lfoc knows the lengths `m`, `cm`, `mm` and the angles `deg`, `rad`";

fn measure(wants_angle: bool) -> &'static str {
    if wants_angle {
        "an angle"
    } else {
        "a length"
    }
}

fn did_you_mean(s: &Option<impl AsRef<str>>) -> String {
    match s {
        Some(s) => format!("did you mean `{}`? ", s.as_ref()),
        None => String::new(),
    }
}

impl SyntaxError {
    pub fn to_diagnostic(&self) -> Diagnostic {
        use SyntaxError as E;
        let code = |c: &'static str| c;
        match self {
            E::MissingSemicolon { after, span } => Diagnostic::error(
                code("lfoc::parse::missing-semicolon"),
                format!("expected `;` after this {}", after.noun()),
            )
            .with_label(*span, format!("the {} ends here", after.noun()))
            .with_help("end every statement with `;`"),
            E::Unexpected {
                span,
                found,
                expected,
            } => {
                let found = found.as_deref().map_or("the end of the statement".to_owned(), |f| {
                    format!("`{}`", f.escape_debug())
                });
                let label = if expected.is_empty() {
                    "not allowed here".to_owned()
                } else {
                    format!("expected {}", quote_alternatives(expected))
                };
                Diagnostic::error(code("lfoc::parse::unexpected"), format!("unexpected {found}"))
                    .with_label(*span, label)
                    .with_help(
                        "a clause is made of names, numbers with units (`10 cm`), axes (`+z`), \
                         vectors `(x, y, z)`, point lists `[...]` and `laban(...)`",
                    )
            }
            E::UnclosedBracket { open, open_char } => Diagnostic::error(
                code("lfoc::parse::unclosed-bracket"),
                format!("this `{open_char}` is never closed"),
            )
            .with_label(*open, "opened here")
            .with_help(format!(
                "close it with `{}` before the end of the statement",
                closer(*open_char)
            )),
            E::OutOfRange {
                span,
                what,
                metres,
                coordinate,
            } => {
                let range = if *coordinate {
                    "coordinates lie within 100 m of the world origin"
                } else {
                    "sizes and distances lie between 1 µm and 100 m"
                };
                let shown = if (1e-3..1e6).contains(&metres.abs()) {
                    format!("{}", (metres * 1e6).round() / 1e6)
                } else {
                    format!("{metres:.1e}")
                };
                Diagnostic::error(
                    code("lfoc::parse::out-of-range"),
                    format!("{what} of {shown} m is outside the physical range"),
                )
                .with_label(*span, format!("{shown} m"))
                .with_help(format!(
                    "lfoc plans table-top manipulation: {range}; check the number and its unit \
                     (`mm`, `cm`, `m`)"
                ))
            }
            E::TooDeep { open, limit } => Diagnostic::error(
                code("lfoc::parse::too-deep"),
                format!("brackets nested more than {limit} deep"),
            )
            .with_label(*open, format!("bracket number {} of the nesting opens here", limit + 1))
            .with_help(
                "a point list is one `[` holding vectors `(x, y, z)`: lfoc never needs more than \
                 a few levels; remove the extra brackets",
            ),
            E::UnmatchedClose { span, close_char } => Diagnostic::error(
                code("lfoc::parse::unmatched-bracket"),
                format!("`{close_char}` has no matching opening bracket"),
            )
            .with_label(*span, "nothing to close here")
            .with_help("remove it, or add the opening bracket it belongs to"),
            E::MismatchedClose {
                open,
                close,
                expected,
                found,
            } => Diagnostic::error(
                code("lfoc::parse::mismatched-bracket"),
                format!("expected `{expected}`, found `{found}`"),
            )
            .with_label(*close, format!("this should be `{expected}`"))
            .with_label(*open, "to close this")
            .with_help(format!("close the bracket with `{expected}`")),
            E::UnclosedScene {
                open,
                stopped_at,
                at_end_of_file,
            } => {
                let d = Diagnostic::error(
                    code("lfoc::parse::unclosed-scene"),
                    "the scene block is never closed",
                )
                .with_label(*open, "the block opens here");
                let d = if *at_end_of_file {
                    d.with_label(*stopped_at, "the file ends after this, before `}`")
                } else {
                    d.with_label(*stopped_at, "this cannot be inside a scene")
                };
                d.with_help("add `}` after the last scene item")
            }
            E::UnmatchedBrace { span } => Diagnostic::error(
                code("lfoc::parse::unmatched-brace"),
                "`}` without an open block",
            )
            .with_label(*span, "nothing to close here")
            .with_help("remove it; only `scene { ... }` is a block"),
            E::UnknownBlock { span, found } => {
                let what = if found.is_empty() {
                    "a block needs a name".to_owned()
                } else {
                    format!("unknown block `{found}`")
                };
                Diagnostic::error(code("lfoc::parse::unknown-block"), what)
                    .with_label(*span, "expected `scene`")
                    .with_help("the only block is `scene { ... }`")
            }
            E::DuplicateScene { span, first } => Diagnostic::error(
                code("lfoc::parse::duplicate-scene"),
                "a program has one scene block",
            )
            .with_label(*span, "second scene block")
            .with_label(*first, "the first one is here")
            .with_help("move these items into the first scene block"),
            E::NestedBlock { span } => Diagnostic::error(
                code("lfoc::parse::nested-block"),
                "blocks cannot be nested",
            )
            .with_label(*span, "inside the scene block")
            .with_help("close the scene block with `}` first"),
            E::ItemOutsideScene { span } => Diagnostic::error(
                code("lfoc::parse::item-outside-scene"),
                "scene items belong inside `scene { ... }`",
            )
            .with_label(*span, "outside the scene block")
            .with_help("move this item into the scene block"),
            E::DuplicateHand { span, first } => Diagnostic::error(
                code("lfoc::parse::duplicate-hand"),
                "a program declares its hand once",
            )
            .with_label(*span, "second hand declaration")
            .with_label(*first, "first declared here")
            .with_help("keep one `hand LEFT_OR_RIGHT MODEL;`; a task can name its own hand with `hand left`"),
            E::ExpectedKeyword { span } => Diagnostic::error(
                code("lfoc::parse::expected-task"),
                "a statement starts with a task keyword",
            )
            .with_label(*span, "expected a task keyword such as `grasp`")
            .with_help("tasks are `grasp`, `ptg11`, `ptg12`/`stg12`, `ptg13`, `release`, `ptg3`, `ptg5`, `wipe`"),
            E::UnknownTask {
                span,
                found,
                suggestion,
            } => Diagnostic::error(
                code("lfoc::parse::unknown-task"),
                format!("unknown task `{found}`"),
            )
            .with_label(*span, "not a task keyword")
            .with_help(format!(
                "{}tasks are `grasp`, `ptg11`, `ptg12`/`stg12`, `ptg13`, `release`, `ptg3`, `ptg5`, `wipe`",
                did_you_mean(suggestion)
            )),
            E::UnknownSceneKind {
                span,
                found,
                suggestion,
            } => Diagnostic::error(
                code("lfoc::parse::unknown-scene-item"),
                format!("unknown scene item kind `{found}`"),
            )
            .with_label(*span, "expected `surface`, `object`, `fixture`, `drawer` or `door`")
            .with_help(format!(
                "{}write `NAME = object box(6 cm, 4 cm, 10 cm) at (0, 0, 0.05);`",
                did_you_mean(suggestion)
            )),
            E::MissingValue {
                span,
                slot,
                expected,
                example,
            } => {
                let d = Diagnostic::error(
                    code("lfoc::parse::missing-value"),
                    format!("missing {slot}: expected {expected}"),
                )
                .with_label(*span, format!("{slot} expected after this"));
                match example {
                    Some(e) => d.with_help(format!("for example `{e}`")),
                    None => d.with_help(format!("add {expected}")),
                }
            }
            E::MissingKeyword {
                span,
                keyword,
                found,
            } => {
                let what = found.as_deref().unwrap_or("the end of the statement");
                Diagnostic::error(
                    code("lfoc::parse::missing-keyword"),
                    format!("expected `{keyword}`, found {what}"),
                )
                .with_label(*span, format!("expected `{keyword}` here"))
                .with_help(format!("write `{keyword}` before the value"))
            }
            E::WrongValue {
                span,
                slot,
                expected,
                found,
            } => Diagnostic::error(
                code("lfoc::parse::wrong-value"),
                format!("{slot}: expected {expected}, found {found}"),
            )
            .with_label(*span, format!("this is {found}"))
            .with_help(format!("write {expected} here")),
            E::BadWord {
                span,
                slot,
                found,
                options,
                suggestion,
            } => Diagnostic::error(
                code("lfoc::parse::unknown-word"),
                format!("`{found}` is not a valid {slot}"),
            )
            .with_label(*span, format!("expected {}", quote_list(options)))
            .with_help(format!(
                "{}the {slot} is one of {}",
                did_you_mean(suggestion),
                quote_list(options)
            )),
            E::BadDirection {
                span,
                found,
                suggestion,
            } => Diagnostic::error(
                code("lfoc::parse::unknown-direction"),
                format!("unknown direction `{found}`"),
            )
            .with_label(*span, "not a direction")
            .with_help(format!(
                "{}a direction is an axis (`+x`, `-z`, `z`), one of `up`, `down`, `forward`, \
                 `backward`, `left`, `right`, or a vector `(x, y, z)`",
                did_you_mean(suggestion)
            )),
            E::UnknownUnit {
                span,
                found,
                suggestion,
                wants_angle,
            } => Diagnostic::error(
                code("lfoc::parse::unknown-unit"),
                format!("unknown unit `{found}`"),
            )
            .with_label(
                *span,
                if *wants_angle {
                    "expected an angle unit"
                } else {
                    "expected a length unit"
                },
            )
            .with_help(format!("{}{UNITS_HELP}", did_you_mean(suggestion))),
            E::MissingUnit {
                span,
                value,
                wants_angle,
            } => {
                let example = if *wants_angle {
                    format!("{value} deg")
                } else {
                    format!("{value} cm")
                };
                Diagnostic::error(
                    code("lfoc::parse::missing-unit"),
                    format!("{} needs a unit", measure(*wants_angle)),
                )
                .with_label(*span, "a number without unit")
                .with_help(format!(
                    "write the unit after the number, for example `{example}`; {UNITS_HELP}"
                ))
            }
            E::WrongUnit {
                span,
                found,
                wants_angle,
            } => {
                let (want, have) = if *wants_angle {
                    ("an angle", "a length")
                } else {
                    ("a length", "an angle")
                };
                Diagnostic::error(
                    code("lfoc::parse::wrong-unit"),
                    format!("expected {want}, found {have} in `{found}`"),
                )
                .with_label(*span, format!("this is {have}"))
                .with_help(if *wants_angle {
                    "use `deg` or `rad` here"
                } else {
                    "use `m`, `cm` or `mm` here"
                })
            }
            E::UnexpectedUnit { span, what } => Diagnostic::error(
                code("lfoc::parse::unexpected-unit"),
                format!("{what} takes no unit"),
            )
            .with_label(*span, "remove this unit")
            .with_help(format!("write {what} as a plain number")),
            E::VectorArity { span, found } => Diagnostic::error(
                code("lfoc::parse::vector-arity"),
                format!("a vector has three components (x, y, z), this one has {found}"),
            )
            .with_label(*span, format!("{found} component{}", if *found == 1 { "" } else { "s" }))
            .with_help("write all three coordinates, for example `(0.05, 0.20, 0.00)`"),
            E::ComponentUnit { span } => Diagnostic::error(
                code("lfoc::parse::component-unit"),
                "a vector's unit goes after the closing parenthesis",
            )
            .with_label(*span, "unit on a component")
            .with_help("write `(0, 5, 20) cm` rather than `(0 cm, 5 cm, 20 cm)`; without a unit a vector is in metres"),
            E::EmptyPoints { span } => Diagnostic::error(
                code("lfoc::parse::empty-points"),
                "the point list is empty",
            )
            .with_label(*span, "no points")
            .with_help("list at least one via point, for example `[(0.00, 0.05, 0.20)]`"),
            E::UnexpectedClause {
                span,
                found,
                expected,
                suggestion,
                task,
            } => {
                let label = if expected.is_empty() {
                    "expected `;`".to_owned()
                } else {
                    format!("expected {} or `;`", expected.join(", "))
                };
                Diagnostic::error(
                    code("lfoc::parse::unexpected-clause"),
                    format!("`{task}` does not take {found} here"),
                )
                .with_label(*span, label)
                .with_help(format!(
                    "{}see the syntax of `{task}` in docs/language.md",
                    did_you_mean(suggestion)
                ))
            }
            E::DuplicateClause {
                span,
                first,
                clause,
            } => Diagnostic::error(
                code("lfoc::parse::duplicate-clause"),
                format!("`{clause}` is given twice"),
            )
            .with_label(*span, "second time")
            .with_label(*first, "first given here")
            .with_help("keep one of them"),
            E::NumberOutOfRange { span } => Diagnostic::error(
                code("lfoc::parse::number-range"),
                "this number is too large",
            )
            .with_label(*span, "not a finite number")
            .with_help("numbers must fit in a 64-bit float; scene coordinates are metres"),
            E::LabanUnknownWord {
                span,
                found,
                suggestion,
            } => Diagnostic::error(
                code("lfoc::parse::bad-laban"),
                format!("`{found}` is not part of a Labanotation direction"),
            )
            .with_label(*span, "unknown word")
            .with_help(format!(
                "{}a direction is `[left|right] [forward|backward] high|middle|low`, or `place high`, `place low`",
                did_you_mean(suggestion)
            )),
            E::LabanMalformed { span, reason, help } => Diagnostic::error(
                code("lfoc::parse::bad-laban"),
                format!("bad Labanotation direction: {reason}"),
            )
            .with_label(*span, *reason)
            .with_help(help.clone()),
            E::LabanLimb {
                span,
                found,
                suggestion,
            } => {
                let what = found
                    .as_deref()
                    .map_or("an unlabelled direction".to_owned(), |f| format!("`{f}`"));
                Diagnostic::error(
                    code("lfoc::parse::bad-laban"),
                    format!("laban(...) describes `upper` and `fore`, not {what}"),
                )
                .with_label(*span, "expected `upper:` or `fore:`")
                .with_help(format!(
                    "{}write `laban(upper: forward low, fore: forward middle)`",
                    did_you_mean(suggestion)
                ))
            }
            E::LabanMissingLimb { span, limb } => Diagnostic::error(
                code("lfoc::parse::bad-laban"),
                format!("laban(...) is missing the `{limb}` direction"),
            )
            .with_label(*span, format!("no `{limb}:` here"))
            .with_help("give both limbs: `laban(upper: forward low, fore: forward middle)`"),
            E::ShapeUnknown {
                span,
                found,
                suggestion,
            } => Diagnostic::error(
                code("lfoc::parse::unknown-shape"),
                format!("unknown shape `{found}`"),
            )
            .with_label(*span, "expected `box`, `cylinder` or `superquadric`")
            .with_help(format!(
                "{}shapes are `box(X, Y, Z)`, `cylinder(r R, h H)`, `superquadric(a A, b B, c C, e1 E1, e2 E2)`",
                did_you_mean(suggestion)
            )),
            E::ShapeArguments { span, shape, usage } => Diagnostic::error(
                code("lfoc::parse::shape-arguments"),
                format!("wrong arguments for `{shape}`"),
            )
            .with_label(*span, format!("expected `{usage}`"))
            .with_help(format!("write `{usage}`, every length with its unit")),
            E::BadLaterality { span, found } => Diagnostic::error(
                code("lfoc::parse::bad-hand"),
                format!("`{found}` is not a hand side"),
            )
            .with_label(*span, "expected `left` or `right`")
            .with_help("write `hand right shadow_lite;`: the side, then the hand model"),
        }
    }
}

fn closer(open: char) -> char {
    match open {
        '(' => ')',
        '[' => ']',
        _ => '}',
    }
}

/// "`a`, `b` or `c`" from already formatted phrases.
fn quote_alternatives(words: &[&str]) -> String {
    match words.len() {
        0 => String::new(),
        1 => words[0].to_owned(),
        n => format!("{} or {}", words[..n - 1].join(", "), words[n - 1]),
    }
}
