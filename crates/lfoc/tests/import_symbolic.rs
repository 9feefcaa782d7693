//! `lfoc import` without a scene (`import::symbolic`) and with two arms:
//! - every real plan in `../shared/reference/external/` imports and checks with no error
//!   without `--scene` (the checks that need no geometry), each hole reported once;
//! - every ChatGPT plan broken by order here (a grasp doubled, a detach and the move after it
//!   swapped, the last attach dropped) is rejected at the broken step, and the diagnostic notes
//!   that step;
//! - the dual-arm plan keeps each step's hand and names the step that needs the second arm.
//!
//! The plans are read from the shared folder (skipped, with a message, when it is absent);
//! the broken copies are made here at run time.

// A test harness reads its data files directly; the pure-core rule is for the library.
#![allow(clippy::disallowed_methods)]

use std::path::{Path, PathBuf};

use lfoc::import::{self, error, symbolic, Format, Imported};
use lfoc::library::Library;

const SHARED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared");
const DUAL: &str = "chatgpt_robot_manipulation_prompts/task_decomposition_dual_arm/fridge/0.json";

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn external() -> Option<PathBuf> {
    let dir = PathBuf::from(SHARED).join("reference/external");
    if dir.is_dir() {
        Some(dir)
    } else {
        println!("skipped: {} is absent", dir.display());
        None
    }
}

/// Every JSON plan under `dir`, relative to it, sorted.
fn plans(dir: &Path) -> Vec<String> {
    fn walk(dir: &Path, root: &Path, out: &mut Vec<String>) {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.expect("dir entry").path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, root, out);
            } else if p.extension().is_some_and(|x| x == "json") {
                let rel = p.strip_prefix(root).expect("under the root");
                out.push(rel.to_string_lossy().replace('\\', "/"));
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out
}

fn format_of(rel: &str) -> Format {
    match rel.split('/').next() {
        Some(d) if d.starts_with("chatgpt") => Format::ChatGpt,
        Some(d) if d.starts_with("gpt4v") => Format::Gpt4v,
        _ => Format::Ites,
    }
}

fn import_text(format: Format, name: &str, text: &str) -> Imported {
    import::import(format, name, text, None, &Library::standard())
        .unwrap_or_else(|d| panic!("{name}: {d:#?}"))
}

#[test]
fn every_real_plan_checks_without_a_scene_and_reports_each_hole_once() {
    let Some(dir) = external() else { return };
    let all = plans(&dir);
    assert!(all.len() >= 20, "only {} plans", all.len());
    let library = Library::standard();
    for rel in all {
        let imported = import_text(format_of(&rel), &rel, &read(&dir.join(&rel)));
        let verdict = import::check(&imported, &rel, &library);
        let errors: Vec<_> = verdict
            .diagnostics
            .iter()
            .filter(|d| d.is_error())
            .collect();
        assert!(errors.is_empty(), "{rel}: false errors {errors:#?}");
        assert!(verdict.to_finish && !verdict.complete, "{rel}");
        let notes = verdict
            .diagnostics
            .iter()
            .filter(|d| d.code == import::NO_GEOMETRY)
            .count();
        assert_eq!(notes, 1, "{rel}");
        // Each hole is reported once, by the importer, and by nothing else.
        let holes = imported.holes();
        let mut warned: Vec<&str> = imported
            .warnings
            .iter()
            .filter(|d| d.code == error::HOLE)
            .map(|d| d.message.as_str())
            .collect();
        assert_eq!(warned.len(), holes.len(), "{rel}");
        for h in &holes {
            let n = warned
                .iter()
                .filter(|w| w.contains(&format!("`{h}`")))
                .count();
            assert_eq!(n, 1, "{rel}: hole {h} reported {n} times");
        }
        warned.dedup();
        assert_eq!(warned.len(), holes.len(), "{rel}");
        // A ChatGPT plan's environment becomes the symbolic scene, listed in the header.
        if rel.starts_with("chatgpt") {
            assert!(
                imported
                    .text
                    .contains("// Symbolic scene from the plan's environment"),
                "{rel}:\n{}",
                imported.text
            );
        }
    }
}

/// The plan with its task sequence and instructions edited alike.
fn edited(text: &str, edit: &dyn Fn(&mut Vec<serde_json::Value>)) -> String {
    let mut plan: serde_json::Value = serde_json::from_str(text).expect("a plan is JSON");
    for key in ["task_sequence", "step_instructions"] {
        if let Some(list) = plan["task_cohesion"][key].as_array_mut() {
            edit(list);
        }
    }
    serde_json::to_string_pretty(&plan).expect("serialises")
}

fn action(sequence: &[String], i: usize) -> &str {
    sequence[i].split('(').next().unwrap_or("")
}

/// A plan broken on purpose: what was done, the edit, the step index that is broken, the code
/// it must get.
type Case = (
    String,
    Box<dyn Fn(&mut Vec<serde_json::Value>)>,
    usize,
    &'static str,
);

#[test]
fn every_plan_broken_by_order_is_rejected_at_the_broken_step() {
    let Some(dir) = external() else { return };
    let library = Library::standard();
    let mut broken = 0;
    for rel in plans(&dir).into_iter().filter(|r| r.starts_with("chatgpt")) {
        let text = read(&dir.join(&rel));
        let plan: serde_json::Value = serde_json::from_str(&text).expect("JSON");
        let sequence: Vec<String> = plan["task_cohesion"]["task_sequence"]
            .as_array()
            .expect("a sequence")
            .iter()
            .map(|s| s.as_str().expect("a string").to_owned())
            .collect();
        let find = |name: &str| -> Vec<usize> {
            (0..sequence.len())
                .filter(|&i| action(&sequence, i) == name)
                .collect()
        };
        let mut cases: Vec<Case> = Vec::new();
        if let Some(&g) = find("grasp_object").first() {
            cases.push((
                "grasp doubled".into(),
                Box::new(move |l| {
                    let copy = l[g].clone();
                    l.insert(g + 1, copy);
                }),
                g + 1,
                symbolic::HAND_FULL,
            ));
        }
        if let Some(d) = find("detach_from_plane")
            .into_iter()
            .find(|&d| d + 1 < sequence.len() && action(&sequence, d + 1) == "move_object")
        {
            cases.push((
                "move before detach".into(),
                Box::new(move |l| l.swap(d, d + 1)),
                d,
                symbolic::NOT_DETACHED,
            ));
        }
        if let Some(&a) = find("attach_to_plane").last() {
            let release =
                (a + 1..sequence.len()).find(|&i| action(&sequence, i) == "release_object");
            if let Some(r) = release {
                cases.push((
                    "release without attach".into(),
                    Box::new(move |l| {
                        l.remove(a);
                    }),
                    r - 1,
                    symbolic::NOT_PLACED,
                ));
            }
        }
        for (what, edit, step, code) in cases {
            let name = format!("{rel} ({what})");
            let imported = import_text(Format::ChatGpt, &name, &edited(&text, &*edit));
            let verdict = import::check(&imported, &name, &library);
            let errors: Vec<_> = verdict
                .diagnostics
                .iter()
                .filter(|d| d.is_error())
                .collect();
            let first = errors
                .first()
                .unwrap_or_else(|| panic!("{name}: not rejected:\n{}", imported.text));
            assert_eq!(first.code, code, "{name}: {errors:#?}");
            assert!(
                first
                    .notes
                    .iter()
                    .any(|n| n.starts_with(&format!("from the plan {name}, step {step} "))),
                "{name}: not at step {step}: {first:#?}"
            );
            assert!(
                first.primary_span().is_some(),
                "{name}: no place in the program"
            );
            assert!(!verdict.to_finish, "{name}: would be written");
            broken += 1;
        }
    }
    assert!(broken >= 20, "only {broken} broken plans");
}

#[test]
fn a_dual_arm_plan_keeps_each_hand_and_names_the_step_for_the_second_arm() {
    let Some(dir) = external() else { return };
    let imported = import_text(Format::ChatGpt, DUAL, &read(&dir.join(DUAL)));
    let verdict = import::check(&imported, DUAL, &Library::standard());
    assert!(verdict.is_clean(), "{:#?}", verdict.diagnostics);
    let second: Vec<_> = imported
        .warnings
        .iter()
        .filter(|d| d.code == error::SECOND_ARM)
        .collect();
    assert_eq!(second.len(), 1, "{:#?}", imported.warnings);
    assert!(
        second[0].message.starts_with(
            "step 4 `grasp_object(left)` needs the second arm: the left hand does steps 4, 5, 6, \
             7, 8, 9, 10, while the right hand holds `fridge_handle`"
        ),
        "{}",
        second[0].message
    );
    // Step 5 says `detach_from_plane(right)` but "pick up the juice with the left hand", and
    // the left hand holds the juice: the left hand is used, with a warning.
    let mismatch: Vec<_> = imported
        .warnings
        .iter()
        .filter(|d| d.code == error::HAND_MISMATCH)
        .collect();
    assert_eq!(mismatch.len(), 1, "{:#?}", imported.warnings);
    assert!(
        mismatch[0].message.starts_with("step 5 "),
        "{}",
        mismatch[0].message
    );
    let hands: Vec<&str> = imported
        .program
        .tasks
        .iter()
        .map(|t| match t.param("hand").map(|p| &p.value) {
            Some(lfoc::syntax::ast::Value::Word(w)) => w.name.as_str(),
            _ => "-",
        })
        .collect();
    assert_eq!(
        hands,
        [
            "right", "right", "right", "left", "left", "left", "left", "left", "left", "left",
            "right"
        ]
    );
    insta::assert_snapshot!("dual_arm_fridge", imported.text);
}
