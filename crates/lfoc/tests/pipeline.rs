//! The front of the compiler end to end: every `examples/*.lfo` goes parse → check → expand with
//! no diagnostic and gives a hand plan; the plans of the two seed-paper demonstrations
//! (place_on_plate, shelf) are snapshots of `HandPlan::to_text`. One helper, [`compile`], calls
//! the compiler.

use std::path::{Path, PathBuf};

use lfoc::check::{check, Options};
use lfoc::cli::render;
use lfoc::expand::{expand, HandSpec, SkillLibrary};
use lfoc::library::Library;
use lfoc::plan::HandPlan;
use lfoc::syntax;
use lfoc::world::{DiskWorld, World};

fn examples_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// Every example program, sorted by file name.
fn examples() -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(examples_dir())
        .expect("examples/ exists")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "lfo"))
        .collect();
    paths.sort();
    paths
}

/// Parse, check and expand one program with the standard library, skills and the program's
/// hand model under the standard posture names; on any diagnostic or expansion error, the
/// rendered text of it.
fn compile(path: &Path) -> Result<HandPlan, String> {
    let source = DiskWorld
        .read(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let library = Library::standard();
    let name = Path::new(path.file_name().expect("a file name"));
    let (ast, mut diagnostics) = syntax::parse(&source, &library);
    if diagnostics.is_empty() {
        let checked = check(&source, &ast, &library, Options::default());
        diagnostics.extend(checked.diagnostics);
        if diagnostics.is_empty() {
            let program = checked
                .program
                .ok_or_else(|| "the checker gave no program and no diagnostic".to_string())?;
            let skills = SkillLibrary::standard().expect("the standard skills load");
            let hand = HandSpec::with_standard_names(program.hand.model.clone());
            return expand(&program, &skills, &hand)
                .map_err(|e| render::human(name, &source, &[e.to_diagnostic()]));
        }
    }
    Err(render::human(name, &source, &diagnostics))
}

/// The skills read task parameters by signature slot name, so the two data files must agree:
/// every slot a standard skill names exists in its task's signature (or the common clauses).
#[test]
fn every_skill_reads_slots_of_its_task_signature() {
    let library = Library::standard();
    let skills = SkillLibrary::standard().expect("the standard skills load");
    let common: Vec<&str> = library.common().slots().map(|s| s.name.as_str()).collect();
    let mut checked = 0;
    for kind in skills.kinds() {
        let signature = library
            .task(kind)
            .unwrap_or_else(|| panic!("skill `{kind}` has no task signature"));
        let slots: Vec<&str> = signature.syntax.slots().map(|s| s.name.as_str()).collect();
        for step in &skills.get(kind).expect("listed").steps {
            for param in step.params() {
                assert!(
                    slots.contains(&param) || common.contains(&param),
                    "skill `{kind}`, step `{}`, reads `{param}`; the signature has {slots:?}",
                    step.name()
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 10, "only {checked} parameter references");
}

#[test]
fn every_example_compiles_to_a_hand_plan() {
    let paths = examples();
    assert!(
        paths.len() >= 5,
        "examples/ holds the five demonstrations: {paths:?}"
    );
    let mut failures = Vec::new();
    for path in &paths {
        match compile(path) {
            Ok(plan) => {
                assert!(
                    !plan.segments.is_empty(),
                    "{}: an empty plan",
                    path.display()
                );
                let first = plan.segments.first().expect("non-empty");
                let last = plan.segments.last().expect("non-empty");
                assert!(
                    first.rest_at_start && last.rest_at_end,
                    "{}",
                    path.display()
                );
            }
            Err(text) => failures.push(format!("{}:\n{text}", path.display())),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn hand_plans_of_the_seed_demonstrations() {
    for name in ["place_on_plate", "shelf"] {
        let path = examples_dir().join(format!("{name}.lfo"));
        let plan = compile(&path).unwrap_or_else(|e| panic!("{name}:\n{e}"));
        insta::assert_snapshot!(format!("hand_plan_{name}"), plan.to_text());
    }
}
