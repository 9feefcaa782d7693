//! Parsing is a pure function `&str -> (ast::Program, Vec<Diagnostic>)`: it never fails, it
//! returns the tree and every error it found. Formatting is its inverse up to layout.
//!
//! The stages inside, each in its own file:
//! 1. [`split`] cuts the text into statements at `;` and block braces (matching brackets and
//!    collecting comments), so a bad statement does not hide the next;
//! 2. [`lexer`] turns one statement into clause atoms ([`atom`]) by hand, fast; on any
//!    statement it does not accept, [`parser`] (the only module that names pest) parses it
//!    with `grammar.pest` and explains the error. The grammar is the specification; the lexer
//!    is a transcription of it, checked against it by a differential test
//!    (`crates/lfoc/tests/parse.rs`, through [`lexer_agreement`]);
//! 3. [`bind`] binds a task's atoms to the named parameters of its signature, which is data
//!    from the [`Library`] (`stdlib/tasks.toml`); [`scene`] does the same for scene items with
//!    the fixed scene patterns.
//!
//! Problems are [`error::SyntaxError`] values, turned into [`Diagnostic`]s at the end.
pub mod library;

pub mod ast;
mod atom;
mod bind;
pub mod error;
mod format;
mod lexer;
mod parser;
pub mod scene;
pub mod scene_json;
mod split;
mod suggest;

pub use format::format;
pub use suggest::suggest;

use crate::library::Library;
use ast::{Ident, Program, Scene, Task};
use atom::{Atom, Statement};
use error::{StatementKind, SyntaxError};
use lfoc_core::diag::Diagnostic;
use lfoc_core::span::Span;
use split::Piece;

/// How the fast statement lexer and the pest grammar compare on one source text (test support
/// for the differential test in `crates/lfoc/tests/parse.rs`; not part of the stable API).
#[doc(hidden)]
#[derive(Clone, Debug, Default)]
pub struct LexerAgreement {
    /// Statements compared (those the splitter hands to the statement parser).
    pub statements: usize,
    /// The lexer produced atoms, identical to pest's.
    pub identical: usize,
    /// The lexer deferred and pest reported an error.
    pub deferred_errors: usize,
    /// The lexer deferred although pest accepted the statement (allowed, but slow).
    pub deferred_accepted: usize,
    /// Statements where the lexer produced atoms that differ from pest's result, with both.
    pub disagreements: Vec<String>,
}

/// Run both statement parsers on every statement of `source`; see [`LexerAgreement`].
#[doc(hidden)]
pub fn lexer_agreement(source: &str, library: &Library) -> LexerAgreement {
    let starts = |word: &str| library.task(word).is_some();
    let mut out = LexerAgreement::default();
    for piece in split::split(source, &starts).pieces {
        let Piece::Statement {
            span,
            broken: false,
            ..
        } = piece
        else {
            continue;
        };
        out.statements += 1;
        let fast = lexer::lex_statement(source, span);
        let reference = parser::parse_statement(source, span);
        match (fast, reference) {
            (Some(f), Ok(r)) if format!("{f:?}") == format!("{r:?}") => out.identical += 1,
            (None, Ok(_)) => out.deferred_accepted += 1,
            (None, Err(_)) => out.deferred_errors += 1,
            (Some(f), r) => out.disagreements.push(format!(
                "statement {:?}\n  lexer: {f:?}\n  pest:  {r:?}",
                &source[span.start..span.end]
            )),
        }
    }
    out
}

/// Parse a whole program. The diagnostics are in source order of their primary span.
pub fn parse(source: &str, library: &Library) -> (Program, Vec<Diagnostic>) {
    let starts = |word: &str| library.task(word).is_some();
    let layout = split::split(source, &starts);
    let mut p = ProgramBuilder {
        source,
        library,
        program: Program {
            comments: layout.comments,
            blank_lines: layout.blank_lines,
            ..Program::default()
        },
        errors: layout.errors,
        open_scene: None,
    };
    // At most one task per piece: reserved once, the task list is not grown by doubling (which
    // held up to twice its size, and both copies while it moved).
    p.program.tasks.reserve_exact(layout.pieces.len());
    for piece in layout.pieces {
        match piece {
            Piece::Open { head, brace } => p.open_block(head, brace),
            Piece::Close { brace } => p.close_block(brace),
            Piece::Statement {
                span,
                semicolon,
                broken,
            } => {
                if !broken {
                    p.statement(span, semicolon.is_some());
                }
            }
        }
    }
    if let Some(scene) = p.open_scene.take() {
        p.errors.push(SyntaxError::UnclosedScene {
            open: scene.open,
            stopped_at: scene.last_item.unwrap_or(scene.open),
            at_end_of_file: true,
        });
        p.finish_scene(scene, None);
    }
    let mut diagnostics: Vec<Diagnostic> =
        p.errors.iter().map(SyntaxError::to_diagnostic).collect();
    diagnostics.sort_by_key(|d| d.primary_span().map(|s| (s.start, s.end)));
    (p.program, diagnostics)
}

struct OpenScene {
    /// `scene {`, for messages.
    open: Span,
    start: usize,
    last_end: usize,
    last_item: Option<Span>,
    items: Vec<ast::SceneItem>,
}

struct ProgramBuilder<'a> {
    source: &'a str,
    library: &'a Library,
    program: Program,
    errors: Vec<SyntaxError>,
    open_scene: Option<OpenScene>,
}

impl ProgramBuilder<'_> {
    fn open_block(&mut self, head: Span, brace: Span) {
        let head_text = &self.source[head.start..head.end];
        if head_text != "scene" {
            let span = if head.is_empty() { brace } else { head };
            self.errors.push(SyntaxError::UnknownBlock {
                span,
                found: head_text.to_owned(),
            });
        }
        if let Some(open) = &self.open_scene {
            let _ = open;
            self.errors.push(SyntaxError::NestedBlock {
                span: head.to(brace),
            });
            return;
        }
        if let (Some(first), "scene") = (&self.program.scene, head_text) {
            self.errors.push(SyntaxError::DuplicateScene {
                span: head.to(brace),
                first: Span::new(first.span.start, first.span.start + 5),
            });
        }
        let start = if head.is_empty() {
            brace.start
        } else {
            head.start
        };
        self.open_scene = Some(OpenScene {
            open: Span::new(start, brace.end),
            start,
            last_end: brace.end,
            last_item: None,
            items: Vec::new(),
        });
    }

    fn close_block(&mut self, brace: Span) {
        match self.open_scene.take() {
            Some(scene) => self.finish_scene(scene, Some(brace.end)),
            None => self
                .errors
                .push(SyntaxError::UnmatchedBrace { span: brace }),
        }
    }

    fn finish_scene(&mut self, scene: OpenScene, end: Option<usize>) {
        let end = end.unwrap_or(scene.last_end);
        // A second scene block is reported; its items join the first so nothing is lost.
        match &mut self.program.scene {
            Some(first) => first.items.extend(scene.items),
            None => {
                self.program.scene = Some(Scene {
                    items: scene.items,
                    span: Span::new(scene.start, end),
                })
            }
        }
    }

    fn statement(&mut self, span: Span, terminated: bool) {
        // The fast lexer first; pest for everything it does not accept (and for every error).
        let parsed = match lexer::lex_statement(self.source, span) {
            Some(stmt) => Ok(stmt),
            None => parser::parse_statement(self.source, span),
        };
        let stmt = match parsed {
            Ok(stmt) => stmt,
            Err(e) => {
                self.errors.push(e);
                return;
            }
        };
        let kind = self.classify(&stmt, span);
        if !terminated {
            let last = stmt.atoms.last().map_or(span, Atom::span);
            self.errors.push(SyntaxError::MissingSemicolon {
                after: kind,
                span: last,
            });
        }
        match kind {
            StatementKind::SceneItem => self.scene_item(stmt, span),
            StatementKind::Hand => self.hand(stmt, span),
            StatementKind::Task => self.task(stmt, span),
        }
    }

    /// What a statement is, closing an unclosed scene block when a task or hand declaration
    /// shows that the block must have ended.
    fn classify(&mut self, stmt: &Statement, span: Span) -> StatementKind {
        if stmt.binding.is_some() {
            return StatementKind::SceneItem;
        }
        if let Some(scene) = self.open_scene.take() {
            self.errors.push(SyntaxError::UnclosedScene {
                open: scene.open,
                stopped_at: Span::new(span.start, span.start),
                at_end_of_file: false,
            });
            self.finish_scene(scene, None);
        }
        match stmt.atoms.first().and_then(Atom::word) {
            Some("hand") if self.library.task("hand").is_none() => StatementKind::Hand,
            _ => StatementKind::Task,
        }
    }

    fn scene_item(&mut self, stmt: Statement, span: Span) {
        let name = stmt.binding.expect("classified as a scene item");
        let Some(scene) = self.open_scene.as_mut() else {
            self.errors.push(SyntaxError::ItemOutsideScene { span });
            return;
        };
        scene.last_end = span.end;
        scene.last_item = Some(span);
        if let Some(item) = scene::scene_item(name, &stmt.atoms, span, &mut self.errors) {
            if let Some(scene) = self.open_scene.as_mut() {
                scene.items.push(item);
            }
        }
    }

    fn hand(&mut self, stmt: Statement, span: Span) {
        let Some(Atom::Word(keyword)) = stmt.atoms.first() else {
            return;
        };
        if let Some(hand) = scene::hand_decl(keyword, &stmt.atoms[1..], span, &mut self.errors) {
            match &self.program.hand {
                Some(first) => self.errors.push(SyntaxError::DuplicateHand {
                    span,
                    first: first.span,
                }),
                None => self.program.hand = Some(hand),
            }
        }
    }

    fn task(&mut self, stmt: Statement, span: Span) {
        let keyword: Ident = match stmt.atoms.first() {
            Some(Atom::Word(w)) => w.ident(),
            Some(other) => {
                self.errors
                    .push(SyntaxError::ExpectedKeyword { span: other.span() });
                return;
            }
            None => return,
        };
        let Some(signature) = self.library.task(&keyword.name) else {
            let candidates = self.library.spellings().chain(["hand", "scene"]);
            self.errors.push(SyntaxError::UnknownTask {
                span: keyword.span,
                found: keyword.name.clone(),
                suggestion: suggest(&keyword.name, candidates).map(str::to_owned),
            });
            return;
        };
        let params = bind::bind(
            &signature.syntax,
            self.library.common(),
            &keyword,
            &stmt.atoms[1..],
            &mut self.errors,
        );
        self.program.tasks.push(Task {
            keyword,
            params,
            span,
        });
    }
}
