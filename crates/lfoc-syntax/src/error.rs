//! The syntax stage's problems as data, and the one place their words live (STYLE.md 7).
//! Every variant becomes one [`Diagnostic`] with a primary label, and a help line that says how
//! to fix it. No pest rule name ever appears here: `parser` maps them to user words first.

use lfoc_core::span::Span;

mod message;

/// What kind of statement a missing `;` follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StatementKind {
    Task,
    SceneItem,
    Hand,
}

impl StatementKind {
    fn noun(self) -> &'static str {
        match self {
            StatementKind::Task => "task",
            StatementKind::SceneItem => "scene item",
            StatementKind::Hand => "hand declaration",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum SyntaxError {
    MissingSemicolon {
        after: StatementKind,
        span: Span,
    },
    Unexpected {
        span: Span,
        found: Option<String>,
        expected: Vec<&'static str>,
    },
    UnclosedBracket {
        open: Span,
        open_char: char,
    },
    UnmatchedClose {
        span: Span,
        close_char: char,
    },
    /// A size, distance or coordinate outside the physical range (`bind::range`), in metres.
    OutOfRange {
        span: Span,
        what: &'static str,
        metres: f64,
        coordinate: bool,
    },
    /// Brackets nested deeper than `limit`: `open` is the first bracket past it.
    TooDeep {
        open: Span,
        limit: usize,
    },
    MismatchedClose {
        open: Span,
        close: Span,
        expected: char,
        found: char,
    },
    UnclosedScene {
        open: Span,
        /// Where the first statement that cannot be in a scene starts, or the end of file.
        stopped_at: Span,
        at_end_of_file: bool,
    },
    UnmatchedBrace {
        span: Span,
    },
    UnknownBlock {
        span: Span,
        found: String,
    },
    DuplicateScene {
        span: Span,
        first: Span,
    },
    NestedBlock {
        span: Span,
    },
    ItemOutsideScene {
        span: Span,
    },
    DuplicateHand {
        span: Span,
        first: Span,
    },
    ExpectedKeyword {
        span: Span,
    },
    UnknownTask {
        span: Span,
        found: String,
        suggestion: Option<String>,
    },
    UnknownSceneKind {
        span: Span,
        found: String,
        suggestion: Option<String>,
    },
    MissingValue {
        span: Span,
        slot: String,
        expected: String,
        example: Option<String>,
    },
    MissingKeyword {
        span: Span,
        keyword: String,
        found: Option<String>,
    },
    WrongValue {
        span: Span,
        slot: String,
        expected: String,
        found: &'static str,
    },
    BadWord {
        span: Span,
        slot: String,
        found: String,
        options: Vec<String>,
        suggestion: Option<String>,
    },
    BadDirection {
        span: Span,
        found: String,
        suggestion: Option<String>,
    },
    UnknownUnit {
        span: Span,
        found: String,
        suggestion: Option<&'static str>,
        wants_angle: bool,
    },
    MissingUnit {
        span: Span,
        value: f64,
        wants_angle: bool,
    },
    WrongUnit {
        span: Span,
        found: &'static str,
        wants_angle: bool,
    },
    UnexpectedUnit {
        span: Span,
        what: &'static str,
    },
    VectorArity {
        span: Span,
        found: usize,
    },
    ComponentUnit {
        span: Span,
    },
    EmptyPoints {
        span: Span,
    },
    UnexpectedClause {
        span: Span,
        found: String,
        expected: Vec<String>,
        suggestion: Option<String>,
        task: String,
    },
    DuplicateClause {
        span: Span,
        first: Span,
        clause: String,
    },
    NumberOutOfRange {
        span: Span,
    },
    LabanUnknownWord {
        span: Span,
        found: String,
        suggestion: Option<&'static str>,
    },
    LabanMalformed {
        span: Span,
        reason: &'static str,
        help: String,
    },
    LabanLimb {
        span: Span,
        found: Option<String>,
        suggestion: Option<&'static str>,
    },
    LabanMissingLimb {
        span: Span,
        limb: &'static str,
    },
    ShapeUnknown {
        span: Span,
        found: String,
        suggestion: Option<&'static str>,
    },
    ShapeArguments {
        span: Span,
        shape: &'static str,
        usage: &'static str,
    },
    BadLaterality {
        span: Span,
        found: String,
    },
}
