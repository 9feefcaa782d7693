//! The checker against an independent contact classifier (`common/reference`, sampled contacts
//! and LPs with clarabel, no code shared with `lfoc::contact`) on the scene set
//! `tests/data/check/scenes/*.lfo`: correct programs whose states carry hand-derived
//! translation classes as `//= OBJECT CLASS` annotations (on an object's declaration line for
//! the initial scene, on a task's line for the state after it; several separated by `;`).
//!
//! For every annotated state the reference must give the annotated class (this checks the
//! reference and the hand derivation against each other), must find no interference, and the
//! checker must give the reference's translation class and rotation index. Every scene program
//! must be accepted.

#[path = "common/reference/mod.rs"]
mod reference;

use std::path::Path;

use lfoc::check::{check, scene, Options};
use lfoc::diag::Diagnostic;
use lfoc::library::Library;
use lfoc::syntax;

struct Annotation {
    line: usize,
    object: String,
    class: String,
}

fn annotations(source: &str) -> Vec<Annotation> {
    let mut out = Vec::new();
    for (i, line) in source.lines().enumerate() {
        if let Some((_, rest)) = line.split_once("//=") {
            for part in rest.split(';') {
                let mut words = part.split_whitespace();
                if let (Some(object), Some(class)) = (words.next(), words.next()) {
                    out.push(Annotation {
                        line: i + 1,
                        object: object.to_owned(),
                        class: class.to_owned(),
                    });
                }
            }
        }
    }
    out
}

#[derive(Default)]
struct Tally {
    states: usize,
    translation: usize,
    rotation: usize,
    misses: Vec<String>,
    reference_errors: Vec<String>,
    rejected: Vec<String>,
}

fn run_scene(path: &Path, library: &Library, tally: &mut Tally) {
    let file = path.file_name().unwrap().to_string_lossy().into_owned();
    let source = {
        use lfoc::world::World;
        lfoc::world::DiskWorld.read(path).unwrap()
    };
    let (program, diagnostics) = syntax::parse(&source, library);
    assert!(
        !diagnostics.iter().any(Diagnostic::is_error),
        "{file}: {diagnostics:#?}"
    );
    let checked = check(
        &source,
        &program,
        library,
        Options {
            trace: true,
            ..Options::default()
        },
    );
    if checked.program.is_none() {
        let codes: Vec<&str> = checked
            .diagnostics
            .iter()
            .filter(|d| d.is_error())
            .map(|d| d.code)
            .collect();
        tally.rejected.push(format!("{file}: {codes:?}"));
    }
    let trace = checked.trace.expect("asked for");
    let (resolved, _) = scene::resolve(program.scene.as_ref(), None, &mut Vec::new());
    let scene = &resolved.scene;
    let first_task_line = trace
        .steps
        .iter()
        .find_map(|s| s.task.as_ref().map(|t| t.1))
        .unwrap_or(usize::MAX);
    let notes = annotations(&source);
    assert!(!notes.is_empty(), "{file}: no annotation");
    for note in notes {
        let step = if note.line < first_task_line {
            trace.steps.first()
        } else {
            trace
                .steps
                .iter()
                .find(|s| s.task.as_ref().is_some_and(|t| t.1 == note.line))
        };
        let step = step.unwrap_or_else(|| panic!("{file}:{}: no task here", note.line));
        let k = scene
            .objects
            .iter()
            .position(|o| o.name == note.object)
            .unwrap_or_else(|| panic!("{file}:{}: no object {}", note.line, note.object));
        let o = &scene.objects[k];
        let pose = step.poses[k];
        let bodies = reference::geometry::environment(scene, &step.poses, k);
        let (rows, inside) = reference::geometry::contacts(&o.shape, &pose, &bodies);
        let held = step.hand.split_whitespace().next() == Some(o.name.as_str());
        let bringing = step
            .task
            .as_ref()
            .is_some_and(|t| t.2 == "ptg12" || t.2 == "stg12");
        let upright = (held && bringing).then(|| pose.rotation * o.upright.into_inner());
        let size = match o.shape {
            lfoc::checked::Shape::Box { size } => size.norm(),
            lfoc::checked::Shape::Cylinder { radius, height } => radius.hypot(height),
            lfoc::checked::Shape::Superquadric { semi_axes, .. } => semi_axes.norm(),
        };
        let rows: Vec<reference::Row> = rows.into_iter().map(|(_, r)| r).collect();
        let truth = reference::classify(&rows, upright, pose.translation.vector, size);
        let here = format!("{file}:{} {}", note.line, note.object);
        if truth.class != note.class {
            tally.reference_errors.push(format!(
                "{here}: annotated {}, reference {}",
                note.class, truth.class
            ));
        }
        if let Some((depth, with)) = inside {
            tally
                .reference_errors
                .push(format!("{here}: {:.4} m inside `{with}`", depth));
        }
        let body = step
            .bodies
            .iter()
            .find(|b| b.name == note.object)
            .expect("every object has a row");
        eprintln!(
            "reference {file} {} {} {} {:?} {:?}",
            note.line, note.object, truth.class, truth.translation, truth.rotation
        );
        tally.states += 1;
        let t_ok = body.translation == truth.translation;
        let r_ok = body.rotation == truth.rotation;
        tally.translation += usize::from(t_ok);
        tally.rotation += usize::from(r_ok);
        if !(t_ok && r_ok) {
            tally.misses.push(format!(
                "{here}: checker {} {:?} rot {:?}, reference {} {:?} rot {:?} ({})",
                body.class,
                body.translation,
                body.rotation,
                truth.class,
                truth.translation,
                truth.rotation,
                body.contacts.join(", ")
            ));
        }
    }
}

#[test]
fn the_checker_agrees_with_the_reference_classifier() {
    let library = Library::standard();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/check/scenes");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "lfo"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 40, "{} scenes", paths.len());
    let mut tally = Tally::default();
    for path in &paths {
        run_scene(path, &library, &mut tally);
    }
    eprintln!(
        "{} scenes, {} states: translation class agrees on {}, rotation index on {}; {} programs rejected",
        paths.len(),
        tally.states,
        tally.translation,
        tally.rotation,
        tally.rejected.len()
    );
    for m in &tally.misses {
        eprintln!("miss {m}");
    }
    for r in &tally.rejected {
        eprintln!("rejected {r}");
    }
    assert!(
        tally.reference_errors.is_empty(),
        "the reference disagrees with the hand-derived classes:\n{}",
        tally.reference_errors.join("\n")
    );
    assert!(tally.rejected.is_empty(), "correct programs rejected");
    // At least 99 % agreement on both (lfoc issue 17).
    assert!(
        tally.translation * 100 >= tally.states * 99 && tally.rotation * 100 >= tally.states * 99,
        "{} misses",
        tally.misses.len()
    );
}
