//! `lfoc import --from chatgpt|gpt4v|ites FILE [--scene SCENE] [-o OUT.lfo]`: turn a task
//! plan another LfO system wrote into a formatted lfoc program (`import::import`). The
//! program is type-checked (`import::check`: the checker, its diagnostics traced back to the
//! plan steps) and goes to stdout, or with `-o` to a file written atomically. Nothing is
//! written when the plan or the scene has an error or the checker finds an error other than a
//! hole. A program whose only errors are holes, or that has no scene, is written (the user
//! fills it in) and the command exits 1 with the checker's diagnostics (docs/import.md, "Checking the program"). The
//! importer's warnings (why each hole is there, plan states the scene cannot take) go to
//! stderr.

use super::out::{err, errln, out};
use std::path::{Path, PathBuf};

use super::input::{read_source, Source};
use super::{render, Format, Outcome};
use crate::diag::{has_errors, Diagnostic};
use crate::import::{self, Imported};
use crate::library::Library;
use crate::syntax;

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum From {
    /// ChatGPT task decompositions (`task_cohesion.task_sequence` of `move_hand()`, ...).
    Chatgpt,
    /// GPT-4V plans (`Grab(<can>)`, `MoveHand("...")`, `Put(<a>, <b>)`, ...).
    Gpt4v,
    /// ITES task models (`task_models.json` or a single-task template).
    Ites,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Which system wrote the plan.
    #[arg(long, value_enum)]
    pub from: From,
    /// The plan file (JSON).
    pub file: PathBuf,
    /// A scene file (`scene { ... }`, or `lfoc.scene/1` JSON) with the geometry the plan lacks.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Write the program here instead of stdout.
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
}

pub fn run(args: &Args, format: Format) -> Outcome {
    let library = Library::standard();
    let plan = match read_text(&args.file, format) {
        Ok(text) => text,
        Err(outcome) => return outcome,
    };
    let scene_text = match &args.scene {
        Some(path) => match read_text(path, format) {
            Ok(text) => Some((path, text)),
            Err(outcome) => return outcome,
        },
        None => None,
    };
    let scene = match &scene_text {
        Some((path, text)) => match scene_of(text, &library) {
            Ok(scene) => Some(scene),
            Err(diagnostics) => {
                report(format, path, text, &diagnostics);
                return Outcome::Diagnostics;
            }
        },
        None => None,
    };
    let from = match args.from {
        From::Chatgpt => import::Format::ChatGpt,
        From::Gpt4v => import::Format::Gpt4v,
        From::Ites => import::Format::Ites,
    };
    let name = args.file.display().to_string();
    match import::import(from, &name, &plan, scene.as_ref(), &library) {
        Ok(imported) => finish(args, format, &plan, &name, &library, imported),
        Err(diagnostics) => {
            report(format, &args.file, &plan, &diagnostics);
            errln!("lfoc import: nothing was written");
            Outcome::Diagnostics
        }
    }
}

fn finish(
    args: &Args,
    format: Format,
    plan: &str,
    name: &str,
    library: &Library,
    imported: Imported,
) -> Outcome {
    if !imported.warnings.is_empty() {
        report(format, &args.file, plan, &imported.warnings);
    }
    let verdict = import::check(&imported, name, library);
    // The checker's spans point into the program: name it as it will be known.
    let program_path = match &args.output {
        Some(out) => out.clone(),
        None => PathBuf::from(format!("{name} (imported program)")),
    };
    if !verdict.diagnostics.is_empty() {
        report(format, &program_path, &imported.text, &verdict.diagnostics);
    }
    if !verdict.is_clean() && !verdict.to_finish {
        errln!("lfoc import: the imported program does not check; nothing was written");
        return Outcome::Diagnostics;
    }
    let written = match &args.output {
        Some(out) => {
            let mut inputs = vec![args.file.as_path()];
            inputs.extend(args.scene.as_deref());
            match super::out::write_file(out, &inputs, &imported.text) {
                Ok(()) => Outcome::Ok,
                Err(message) => {
                    errln!("error: {message}");
                    return Outcome::Diagnostics;
                }
            }
        }
        None => {
            out!("{}", imported.text);
            Outcome::Ok
        }
    };
    if verdict.complete {
        written
    } else {
        let holes = imported.holes().len();
        let scene = if imported.program.scene.is_none() {
            " and no scene (pass `--scene`)"
        } else {
            ""
        };
        errln!(
            "lfoc import: the program was written with {holes} hole{}{scene} to fill in before it compiles",
            if holes == 1 { "" } else { "s" }
        );
        Outcome::Diagnostics
    }
}

/// The scene of a scene file: a program whose only statement is `scene { ... }`, or an
/// `lfoc.scene/1` JSON document (docs/scene.md; its errors point into the JSON).
fn scene_of(text: &str, library: &Library) -> Result<syntax::ast::Scene, Vec<Diagnostic>> {
    if syntax::scene_json::looks_like_json(text) {
        let (_, lfo) = syntax::scene_json::SceneDoc::json_to_lfo(text)?;
        let (program, _) = syntax::parse(&lfo, library);
        return program.scene.ok_or_else(Vec::new);
    }
    let (program, diagnostics) = syntax::parse(text, library);
    if has_errors(&diagnostics) {
        return Err(diagnostics);
    }
    program.scene.ok_or_else(|| {
        vec![Diagnostic::error(
            "lfoc::import::no-scene",
            "the scene file has no `scene { ... }` block",
        )
        .with_help("a scene file is `scene { table = surface plane +z 0 m; ... }`")]
    })
}

fn read_text(path: &Path, format: Format) -> Result<String, Outcome> {
    match read_source(path) {
        Ok(Source::Text(text)) => Ok(text),
        Ok(Source::Unreadable { lossy, diagnostic }) => {
            report(format, path, &lossy, &[diagnostic]);
            Err(Outcome::Diagnostics)
        }
        Err(message) => Err(super::usage_error(message)),
    }
}

fn report(format: Format, path: &Path, source: &str, diagnostics: &[Diagnostic]) {
    match format {
        Format::Human => err!("{}", render::human(path, source, diagnostics)),
        Format::Json => errln!("{}", render::document(path, source, diagnostics)),
    }
}
