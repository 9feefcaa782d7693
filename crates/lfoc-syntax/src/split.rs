//! Cutting a program into statements, so that one bad statement does not hide the next (pest
//! stops at its first error). One linear scan over the bytes:
//!
//! - `;` outside brackets ends a statement; `{` and `}` outside brackets open and close a
//!   block; `//` starts a comment to the end of the line (collected here, for `fmt`);
//! - brackets `(` `[` are matched here, so an unclosed or stray bracket is reported once and
//!   the statement is not handed to pest;
//! - a line whose first word is a task keyword, `scene`, or `NAME =` starts a new statement
//!   even when the previous one lacks its `;` (the missing `;` is then reported at the end of
//!   the previous statement). A `;` inside brackets is treated the same way.

use super::ast::Comment;
use super::error::SyntaxError;
use lfoc_core::span::Span;

/// The deepest bracket nesting a statement may have (`[(1, 2, 3)]` is 2).
pub const MAX_NESTING: usize = 16;

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Piece {
    /// Statement text (trimmed of surrounding whitespace and comments) and its `;`, if any.
    /// `broken` means a bracket error was already reported: do not parse it.
    Statement {
        span: Span,
        semicolon: Option<Span>,
        broken: bool,
    },
    /// `HEAD {`: `head` is the text before the brace (empty when there is none).
    Open {
        head: Span,
        brace: Span,
    },
    Close {
        brace: Span,
    },
}

#[derive(Debug, Default)]
pub(crate) struct Layout {
    pub pieces: Vec<Piece>,
    pub comments: Vec<Comment>,
    pub blank_lines: Vec<usize>,
    pub errors: Vec<SyntaxError>,
}

/// Split `source`; `starts_statement(word)` says whether a word at the start of a line begins
/// a new statement (the task keywords).
pub(crate) fn split(source: &str, starts_statement: &dyn Fn(&str) -> bool) -> Layout {
    let mut s = Splitter {
        source,
        out: Layout::default(),
        start: None,
        end: 0,
        brackets: Vec::new(),
        broken: false,
    };
    let bytes = source.as_bytes();
    let mut i = 0;
    let mut line_has_code = false;
    while i < bytes.len() {
        let b = bytes[i];
        match b {
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                let end = memchr_newline(bytes, i);
                s.out.comments.push(Comment {
                    text: source[i + 2..end].to_owned(),
                    span: Span::new(i, end),
                    own_line: !line_has_code,
                });
                i = end;
                continue;
            }
            b'\n' => {
                line_has_code = false;
                let next = i + 1;
                if is_blank_line(bytes, next) {
                    s.out.blank_lines.push(next);
                }
                if s.start.is_some() && line_starts_statement(source, next, starts_statement) {
                    s.unclosed_brackets();
                    s.finish(None);
                }
            }
            b' ' | b'\t' | b'\r' => {}
            b';' => {
                s.unclosed_brackets();
                s.finish(Some(Span::new(i, i + 1)));
                line_has_code = true;
            }
            b'{' if s.brackets.is_empty() => {
                let head = match s.start {
                    Some(start) => Span::new(start, s.end),
                    None => Span::new(i, i),
                };
                s.start = None;
                s.broken = false;
                s.out.pieces.push(Piece::Open {
                    head,
                    brace: Span::new(i, i + 1),
                });
                line_has_code = true;
            }
            b'}' => {
                s.unclosed_brackets();
                if s.start.is_some() {
                    s.finish(None);
                }
                s.out.pieces.push(Piece::Close {
                    brace: Span::new(i, i + 1),
                });
                line_has_code = true;
            }
            _ if is_plain(b) => {
                // A run of bytes that mean nothing to the splitter (words, numbers, `,`, `=`,
                // any non-ASCII character): one step. It ends on an ASCII byte or at the end,
                // so on a character boundary.
                let run = bytes[i..].iter().position(|&c| !is_plain(c));
                let end = run.map_or(bytes.len(), |r| i + r);
                s.plain(i, end);
                line_has_code = true;
                i = end;
                continue;
            }
            _ => {
                s.code(i, b);
                line_has_code = true;
            }
        }
        // Step over whole UTF-8 characters so spans stay on character boundaries.
        i += utf8_len(b);
    }
    s.unclosed_brackets();
    if s.start.is_some() {
        s.finish(None);
    }
    s.out
}

struct Splitter<'a> {
    source: &'a str,
    out: Layout,
    /// Start and end of the current statement's code, if it has any yet.
    start: Option<usize>,
    end: usize,
    brackets: Vec<(u8, usize)>,
    broken: bool,
}

/// Whether a byte is ordinary statement text to the splitter (not a separator, bracket,
/// whitespace or a possible comment start).
fn is_plain(b: u8) -> bool {
    !matches!(
        b,
        b'/' | b'\n' | b' ' | b'\t' | b'\r' | b';' | b'{' | b'}' | b'(' | b')' | b'[' | b']'
    )
}

impl Splitter<'_> {
    /// Ordinary statement text `start..end`.
    fn plain(&mut self, start: usize, end: usize) {
        if self.start.is_none() {
            self.start = Some(start);
        }
        self.end = end;
    }

    fn code(&mut self, i: usize, b: u8) {
        if self.start.is_none() {
            self.start = Some(i);
        }
        self.end = i + utf8_len(b).min(self.source.len() - i);
        match b {
            b'(' | b'[' => {
                // The statement parsers recurse once per level; past the limit the statement is
                // reported here and never parsed, so no input can overflow their stack.
                if self.brackets.len() == MAX_NESTING && !self.broken {
                    self.out.errors.push(SyntaxError::TooDeep {
                        open: Span::new(i, i + 1),
                        limit: MAX_NESTING,
                    });
                    self.broken = true;
                }
                self.brackets.push((b, i));
            }
            b')' | b']' => {
                let close_char = b as char;
                match self.brackets.pop() {
                    Some((open, _)) if matching(open) == b => {}
                    Some((open, at)) => {
                        self.out.errors.push(SyntaxError::MismatchedClose {
                            open: Span::new(at, at + 1),
                            close: Span::new(i, i + 1),
                            expected: matching(open) as char,
                            found: close_char,
                        });
                        self.broken = true;
                    }
                    None => {
                        self.out.errors.push(SyntaxError::UnmatchedClose {
                            span: Span::new(i, i + 1),
                            close_char,
                        });
                        self.broken = true;
                    }
                }
            }
            _ => {}
        }
    }

    fn unclosed_brackets(&mut self) {
        if let Some(&(open, at)) = self.brackets.first() {
            self.out.errors.push(SyntaxError::UnclosedBracket {
                open: Span::new(at, at + 1),
                open_char: open as char,
            });
            self.broken = true;
        }
        self.brackets.clear();
    }

    fn finish(&mut self, semicolon: Option<Span>) {
        // A lone `;` is an empty statement: harmless, and dropped.
        if let Some(start) = self.start.take() {
            self.out.pieces.push(Piece::Statement {
                span: Span::new(start, self.end),
                semicolon,
                broken: self.broken,
            });
        }
        self.broken = false;
    }
}

fn matching(open: u8) -> u8 {
    if open == b'(' {
        b')'
    } else {
        b']'
    }
}

fn utf8_len(first: u8) -> usize {
    match first {
        0xF0..=0xFF => 4,
        0xE0..=0xEF => 3,
        0xC0..=0xDF => 2,
        _ => 1,
    }
}

fn memchr_newline(bytes: &[u8], from: usize) -> usize {
    bytes[from..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |p| from + p)
}

fn is_blank_line(bytes: &[u8], from: usize) -> bool {
    // Blank: only spaces, tabs and `\r` up to a newline (a last line without one is not).
    let rest = &bytes[from..];
    rest.iter()
        .position(|b| !matches!(b, b' ' | b'\t' | b'\r'))
        .is_some_and(|p| rest[p] == b'\n')
}

/// Whether the line starting at `from` begins with a task keyword, `scene`, or `NAME =`.
fn line_starts_statement(source: &str, from: usize, starts: &dyn Fn(&str) -> bool) -> bool {
    let line = &source[from..];
    let trimmed = line.trim_start_matches([' ', '\t', '\r']);
    let word_len = trimmed
        .bytes()
        .position(|b| !(b.is_ascii_alphanumeric() || b == b'_'))
        .unwrap_or(trimmed.len());
    if word_len == 0 || trimmed.as_bytes()[0].is_ascii_digit() {
        return false;
    }
    let word = &trimmed[..word_len];
    let after = trimmed[word_len..].trim_start_matches([' ', '\t']);
    let next = after.as_bytes().first().copied();
    match next {
        // A call such as `laban(` continues a task.
        Some(b'(') => false,
        Some(b'=') => true,
        Some(b'{') => true,
        _ => word == "scene" || starts(word),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tasks(w: &str) -> bool {
        matches!(w, "grasp" | "ptg11" | "release")
    }

    #[test]
    fn statements_split_at_semicolons_braces_and_keyword_lines() {
        let src = "scene { t = surface plane z 0 m; }\ngrasp b passive // hi\nptg11 up 1 cm;";
        let layout = split(src, &tasks);
        let kinds: Vec<String> = layout
            .pieces
            .iter()
            .map(|p| match p {
                Piece::Statement {
                    span, semicolon, ..
                } => {
                    format!(
                        "S({}{})",
                        &src[span.start..span.end],
                        if semicolon.is_some() { ";" } else { "" }
                    )
                }
                Piece::Open { head, .. } => format!("O({})", &src[head.start..head.end]),
                Piece::Close { .. } => "C".into(),
            })
            .collect();
        assert_eq!(
            kinds,
            [
                "O(scene)",
                "S(t = surface plane z 0 m;)",
                "C",
                "S(grasp b passive)",
                "S(ptg11 up 1 cm;)"
            ]
        );
        assert_eq!(layout.comments.len(), 1);
        assert!(!layout.comments[0].own_line);
    }

    #[test]
    fn brackets_are_matched() {
        let layout = split("ptg12 via [(1, 2, 3);\nrelease;", &tasks);
        assert!(matches!(
            layout.errors[0],
            SyntaxError::UnclosedBracket { open_char: '[', .. }
        ));
        assert!(matches!(
            layout.pieces[0],
            Piece::Statement { broken: true, .. }
        ));
        assert!(matches!(
            layout.pieces[1],
            Piece::Statement { broken: false, .. }
        ));
    }
}
