//! `lfoc scene [--to lfo|json] FILE [-o OUT]`: a scene file from one form to the other
//! (docs/scene.md). FILE is a scene block (`scene { ... }` with an optional `hand` line) or an
//! `lfoc.scene/1` JSON document; the output is the other form unless `--to` says which, the
//! scene block in canonical form. Nothing is written when the input has an error.

use super::out::{err, errln, out};
use std::path::{Path, PathBuf};

use super::input::{read_source, Source};
use super::{render, Format, Outcome};
use crate::diag::{has_errors, Diagnostic};
use crate::library::Library;
use crate::syntax::{self, scene_json::SceneDoc};

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum To {
    /// The scene block of the task language.
    Lfo,
    /// `lfoc.scene/1` JSON.
    Json,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scene file (`scene { ... }` or lfoc.scene/1 JSON).
    pub file: PathBuf,
    /// The form to write; the other one than the input's by default.
    #[arg(long, value_enum)]
    pub to: Option<To>,
    /// Write here instead of stdout.
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
}

pub fn run(args: &Args, format: Format) -> Outcome {
    let source = match read_source(&args.file) {
        Ok(Source::Text(text)) => text,
        Ok(Source::Unreadable { lossy, diagnostic }) => {
            report(format, &args.file, &lossy, &[diagnostic]);
            return Outcome::Diagnostics;
        }
        Err(message) => return super::usage_error(message),
    };
    let is_json = syntax::scene_json::looks_like_json(&source);
    let doc = if is_json {
        SceneDoc::json_to_lfo(&source).map(|(doc, _)| doc)
    } else {
        from_lfo(&source)
    };
    let doc = match doc {
        Ok(doc) => doc,
        Err(diagnostics) => {
            report(format, &args.file, &source, &diagnostics);
            errln!("lfoc scene: nothing was written");
            return Outcome::Diagnostics;
        }
    };
    let to = args.to.unwrap_or(if is_json { To::Lfo } else { To::Json });
    let text = match to {
        To::Json => doc.to_json(),
        To::Lfo => {
            let library = Library::standard();
            let (program, _) = syntax::parse(&doc.to_lfo(), &library);
            syntax::format(&program, &library)
        }
    };
    match &args.output {
        Some(path) => match super::out::write_file(path, &[args.file.as_path()], &text) {
            Ok(()) => Outcome::Ok,
            Err(message) => {
                errln!("error: {message}");
                Outcome::Diagnostics
            }
        },
        None => {
            out!("{text}");
            Outcome::Ok
        }
    }
}

/// The scene of a scene block file: its `scene { ... }` and its `hand` line; tasks are not
/// part of a scene file.
fn from_lfo(source: &str) -> Result<SceneDoc, Vec<Diagnostic>> {
    let library = Library::standard();
    let (program, diagnostics) = syntax::parse(source, &library);
    if has_errors(&diagnostics) {
        return Err(diagnostics.into_iter().filter(|d| d.is_error()).collect());
    }
    let Some(scene) = &program.scene else {
        return Err(vec![Diagnostic::error(
            "lfoc::scene::no-scene",
            "the file has no `scene { ... }` block and is not JSON",
        )
        .with_help("a scene file is `scene { table = surface plane +z 0 m; ... }` or lfoc.scene/1 JSON (docs/scene.md)")]);
    };
    if let Some(task) = program.tasks.first() {
        return Err(vec![Diagnostic::error(
            "lfoc::scene::has-tasks",
            format!(
                "a scene file holds a scene and a hand line, but this one has {} task{}",
                program.tasks.len(),
                if program.tasks.len() == 1 { "" } else { "s" }
            ),
        )
        .with_label(task.span, "the first task")
        .with_help(
            "the tasks do not go into a JSON scene: keep the scene block and the hand line only",
        )]);
    }
    Ok(SceneDoc::from_ast(scene, program.hand.as_ref()))
}

fn report(format: Format, path: &Path, source: &str, diagnostics: &[Diagnostic]) {
    match format {
        Format::Human => err!("{}", render::human(path, source, diagnostics)),
        Format::Json => errln!("{}", render::document(path, source, diagnostics)),
    }
}
