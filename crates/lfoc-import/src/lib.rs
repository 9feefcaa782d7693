//! Importing is a pure function from a task plan that another LfO system wrote (text) and an
//! optional scene to an lfoc program: `import(Format, &str, Option<&Scene>, &Library) ->
//! Result<Imported, Vec<Diagnostic>>`. It never touches a file; the CLI reads and writes.
//!
//! The stages, one file each:
//! 1. [`json`] (the only module here that names serde_json) reads the text; a syntax error is
//!    one diagnostic at its line and column;
//! 2. [`chatgpt`], [`gpt4v`] or [`ites`] reads the format into a [`plan::Plan`]: lfoc task
//!    kinds with what the source gave, each tied to its [`plan::Step`] (index, JSON path,
//!    action, instruction), plus the object states the source declared;
//! 3. [`fill`] supplies what the source lacks from the scene ([`scene`] reads its geometry)
//!    and leaves the rest as named holes (`hole(via_step3)`);
//! 4. [`build`] makes the `ast::Program` with one comment per task naming its step, prints it
//!    with `syntax::format` and parses the text back.
//!
//! Afterwards [`check`] type-checks the program and [`trace_back`] notes on each checker
//! diagnostic the plan step its task came from; the CLI writes the program only when it checks
//! clean or is for the user to finish ([`Verdict::to_finish`]: only holes, or no scene).
//!
//! Accepted: ChatGPT's `["move_hand()", "grasp_object()", "detach_from_plane()",
//! "move_object()", "attach_to_plane()", "release_object()"]` with a scene that has the
//! object and its supports. Rejected: a step `fly_object()` (unknown action, listing the
//! known ones), a plan naming `<juice>` when the scene has no `juice`.

pub mod build;
pub mod chatgpt;
mod cohesion;
pub mod error;
pub mod fill;
pub mod gpt4v;
pub mod ites;
pub mod json;
pub mod plan;
pub mod scene;
pub mod symbolic;

use error::{offset_of, ImportError, STATE};
use lfoc_core::diag::Diagnostic;
use lfoc_syntax::library::Library;
use lfoc_syntax::{self as syntax, ast};
use plan::{Plan, State, Step};

/// The systems lfoc imports plans from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// ChatGPT task decompositions (microsoft/ChatGPT-Robot-Manipulation-Prompts).
    ChatGpt,
    /// GPT-4V high-level task plans (microsoft/GPT4Vision-Robot-Manipulation-Prompts).
    Gpt4v,
    /// ITES task models (microsoft/symbolic-robot-teaching-interface).
    Ites,
}

impl Format {
    pub fn as_str(self) -> &'static str {
        match self {
            Format::ChatGpt => "chatgpt",
            Format::Gpt4v => "gpt4v",
            Format::Ites => "ites",
        }
    }
}

/// An imported program.
#[derive(Clone, Debug)]
pub struct Imported {
    /// The program as `lfoc fmt` prints it.
    pub text: String,
    /// `text` parsed (its spans point into `text`).
    pub program: ast::Program,
    /// The plan step each task came from, by task index.
    pub origins: Vec<Step>,
    /// Holes left in the program and plan states that could not be represented.
    pub warnings: Vec<Diagnostic>,
    /// Without a scene: the errors of the checks that need no geometry
    /// ([`symbolic::check`]), each on its task. `None` when a scene was given (the checker
    /// judges the program).
    pub symbolic: Option<Vec<symbolic::Finding>>,
}

impl Imported {
    /// The names of the holes in the program, in order.
    pub fn holes(&self) -> Vec<String> {
        self.program
            .tasks
            .iter()
            .flat_map(|t| t.params.iter())
            .filter_map(|p| match &p.value {
                ast::Value::Hole(i) => Some(i.name.clone()),
                _ => None,
            })
            .collect()
    }
}

/// Lead diagnostics about the imported program back to the plan: each diagnostic whose
/// primary span lies in a task gets a note naming the plan file and the task's step (index,
/// JSON path, action, instruction). `diagnostics` are the checker's, on `imported.text`.
pub fn trace_back(
    diagnostics: Vec<Diagnostic>,
    imported: &Imported,
    file: &str,
) -> Vec<Diagnostic> {
    diagnostics
        .into_iter()
        .map(|d| {
            let task = d.primary_span().and_then(|s| {
                imported
                    .program
                    .tasks
                    .iter()
                    .position(|t| t.span.start <= s.start && s.start <= t.span.end)
            });
            match task.and_then(|i| imported.origins.get(i)) {
                Some(step) => d.with_note(format!("from the plan {file}, {}", step.describe())),
                None => d,
            }
        })
        .collect()
}

/// The checker's verdict on an imported program.
#[derive(Clone, Debug)]
pub struct Verdict {
    /// Every checker diagnostic, traced back to its plan step ([`trace_back`]); spans point
    /// into `Imported::text`.
    pub diagnostics: Vec<Diagnostic>,
    /// The program is for the user to finish, and is still written (docs/import.md,
    /// "Checking the program"): every error is a hole (`lfoc::check::hole`), or the program
    /// has no scene (no `--scene`), so that every name is unknown and the checker cannot tell
    /// a wrong plan from missing geometry.
    pub to_finish: bool,
    /// The program has a scene and the checker found no error: it can be compiled as it is.
    pub complete: bool,
}

impl Verdict {
    /// No error at all (without a scene: none of the checks that need no geometry).
    pub fn is_clean(&self) -> bool {
        !lfoc_core::diag::has_errors(&self.diagnostics)
    }
}

/// The note of a program checked without a scene.
pub const NO_GEOMETRY: &str = "lfoc::import::no-geometry";

/// Type-check an imported program (`check::check` on `imported.text`) and lead each
/// diagnostic back to the plan step its task came from. `file` names the plan in the notes.
pub fn check(imported: &Imported, file: &str, library: &Library) -> Verdict {
    if let Some(findings) = &imported.symbolic {
        return check_symbolic(imported, findings, file);
    }
    let checked = lfoc_check::check(
        &imported.text,
        &imported.program,
        library,
        lfoc_check::Options::default(),
    );
    let diagnostics = trace_back(checked.diagnostics, imported, file);
    let to_finish = imported.program.scene.is_none()
        || diagnostics
            .iter()
            .filter(|d| d.is_error())
            .all(|d| d.code == HOLE_IN_CHECK);
    let complete = imported.program.scene.is_some() && !lfoc_core::diag::has_errors(&diagnostics);
    Verdict {
        diagnostics,
        to_finish,
        complete,
    }
}

/// The verdict without a scene: the symbolic findings, each labelled on its task and traced
/// back to its step, then one note that the geometric checks did not run. No error comes from
/// the missing geometry itself: the holes are the importer's warnings, one each.
fn check_symbolic(imported: &Imported, findings: &[symbolic::Finding], file: &str) -> Verdict {
    let mut diagnostics: Vec<Diagnostic> = findings
        .iter()
        .map(|f| match imported.program.tasks.get(f.task) {
            Some(task) => f.diagnostic.clone().with_label(
                task.span,
                format!("the task of plan step {}", imported.origins[f.task].index),
            ),
            None => f.diagnostic.clone(),
        })
        .collect();
    diagnostics = trace_back(diagnostics, imported, file);
    let errors = lfoc_core::diag::has_errors(&diagnostics);
    diagnostics.push(
        Diagnostic::warning(
            NO_GEOMETRY,
            "no scene was given: only the checks that need no geometry ran (what each hand \
             holds, detach before move, attach before release, open and closed handles)",
        )
        .with_help(
            "pass `--scene` with the objects' shapes and positions for the full check and to \
             fill the holes",
        ),
    );
    Verdict {
        diagnostics,
        to_finish: !errors,
        complete: false,
    }
}

/// The checker's code for a `hole(NAME)` value.
pub const HOLE_IN_CHECK: &str = "lfoc::check::hole";

/// Import a plan. `file` names the plan in the program's header comment. Diagnostics in the
/// error are about the plan text (their spans are byte offsets into `text`).
pub fn import(
    format: Format,
    file: &str,
    text: &str,
    scene: Option<&ast::Scene>,
    library: &Library,
) -> Result<Imported, Vec<Diagnostic>> {
    let fail = |e: ImportError| vec![e.to_diagnostic()];
    let root = json::parse(text).map_err(|e| {
        fail(ImportError::NotJson {
            offset: offset_of(text, e.line, e.column),
            line: e.line,
            column: e.column,
            message: e.message,
        })
    })?;
    let plan = match format {
        Format::ChatGpt => chatgpt::read(text, &root),
        Format::Gpt4v => gpt4v::read(text, &root),
        Format::Ites => ites::read(text, &root),
    }
    .map_err(fail)?;
    let mut warnings = plan.warnings.clone();
    let scene = scene.map(|s| with_states(s, &plan, &mut warnings));
    let symbolic = match scene {
        Some(_) => None,
        None => {
            let sym = symbolic::SymbolicScene::of(&plan);
            // The hand-state checks need a plan (an environment, a sequence), not a single
            // task template (an ITES `PTG11.json`).
            let has_environment = !(plan.before.is_empty()
                && plan.after.is_empty()
                && plan.assets.is_empty()
                && plan.objects.is_empty());
            let findings = if has_environment {
                symbolic::check(&plan, &sym)
            } else {
                Vec::new()
            };
            let (errors, notes): (Vec<_>, Vec<_>) =
                findings.into_iter().partition(|f| f.diagnostic.is_error());
            warnings.extend(notes.into_iter().map(|f| f.diagnostic));
            Some((sym, errors))
        }
    };
    let items = scene.as_ref().map(scene::items);
    let (tasks, holes) = fill::fill(&plan, items.as_deref()).map_err(fail)?;
    warnings.extend(holes);
    let mut lines = vec![format!(
        "Imported by `lfoc import --from {}` from {file}.",
        format.as_str()
    )];
    if let Some(s) = &plan.summary {
        lines.push(format!("Summary: \"{s}\"."));
    }
    if scene.is_none() {
        lines.push("No scene was given: names refer to a scene that `--scene` supplies.".into());
    }
    if let Some((sym, _)) = &symbolic {
        lines.extend(sym.describe());
    }
    let hand = plan
        .hand
        .or_else(|| tasks.iter().find_map(|t| t.hand))
        .unwrap_or(ast::Laterality::Right);
    warnings.extend(symbolic::second_arm(&plan, hand));
    let program = build::program(
        build::Header {
            lines,
            hand,
            scene: scene.as_ref(),
            trailing: &plan.trailing,
        },
        &tasks,
    );
    let text = syntax::format(&program, library);
    let (program, diagnostics) = syntax::parse(&text, library);
    if diagnostics.iter().any(Diagnostic::is_error) {
        let mut d = Diagnostic::error(
            "lfoc::import::internal",
            "the imported program does not parse (an lfoc bug; please report it)",
        );
        for e in diagnostics {
            d = d.with_note(e.message);
        }
        return Err(vec![d.with_note(text)]);
    }
    Ok(Imported {
        text,
        program,
        origins: tasks.into_iter().map(|t| t.step).collect(),
        warnings,
        symbolic: symbolic.map(|(_, errors)| errors),
    })
}

/// The scene with the plan's initial states applied: `on_something(<x>)` and
/// `inside_something(<x>)` set an object's support, `closed()` / `open()` set a drawer's or a
/// door's opening to its closed or open end. A state the scene cannot take is a warning.
fn with_states(scene: &ast::Scene, plan: &Plan, warnings: &mut Vec<Diagnostic>) -> ast::Scene {
    let mut scene = scene.clone();
    let names: Vec<String> = scene.items.iter().map(|i| i.name.name.clone()).collect();
    for (object, state, text) in &plan.before {
        let Some(target) = scene::resolve(&scene::items(&scene), object).map(|i| i.name.clone())
        else {
            continue;
        };
        let item = scene
            .items
            .iter_mut()
            .find(|i| i.name.name == target)
            .expect("resolved in this scene");
        let warn = |why: &str| {
            Diagnostic::warning(
                STATE,
                format!("plan state `{object}: {text}` not applied: {why}"),
            )
        };
        match (state, &mut item.kind) {
            (
                State::On(s) | State::Inside(s),
                ast::SceneItemKind::Object(ast::Object { on, .. })
                | ast::SceneItemKind::Fixture(ast::Fixture { on, .. }),
            ) => {
                if !names.contains(s) {
                    warnings.push(warn(&format!("`{s}` is not in the scene")));
                    continue;
                }
                if let Some(old) = on.as_ref().filter(|old| old.name != *s) {
                    warnings.push(Diagnostic::warning(
                        STATE,
                        format!(
                            "the plan puts `{object}` on `{s}`, the scene on `{}`: the plan's \
                             state is used",
                            old.name
                        ),
                    ));
                }
                *on = Some(ast::Ident {
                    name: s.clone(),
                    span: item.name.span,
                });
            }
            (State::Closed | State::Open, ast::SceneItemKind::Drawer(d)) => {
                d.open = Some(if *state == State::Closed {
                    ast::Quantity {
                        value: 0.0,
                        unit: d.travel.unit,
                        span: d.travel.span,
                    }
                } else {
                    d.travel.clone()
                });
            }
            (State::Closed | State::Open, ast::SceneItemKind::Door(d)) => {
                d.open = Some(if *state == State::Closed {
                    d.range_min.clone()
                } else {
                    d.range_max.clone()
                });
            }
            (State::InHand, _) => warnings.push(warn(
                "a program starts with the hand empty; the plan's grasp must come first",
            )),
            _ => warnings.push(warn("the scene item is of another kind")),
        }
    }
    scene
}
