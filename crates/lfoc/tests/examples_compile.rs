//! Every bundled example compiles on every bundled target (issue 5): the hand plan is
//! robot-agnostic, so each example must lower to a joint trajectory on Fetch and on Nextage.
//! Tests read the examples directly; the core reads through `World`.
#![allow(clippy::disallowed_methods)]

use lfoc::lower::pipeline::{compile_with, Options};
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::world::DiskWorld;
use std::path::PathBuf;

/// `examples/*.lfo`, sorted by name.
fn examples() -> Vec<PathBuf> {
    let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples"));
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "lfo"))
        .collect();
    files.sort();
    files
}

/// (target, example) pairs known not to compile (out of reach, or colliding: `lfoc compile`
/// checks collisions); empty since every example compiles on every bundled target. The test
/// fails when a pair listed here starts compiling (remove it) and when a pair not listed stops
/// compiling (a regression).
const KNOWN_UNREACHABLE: &[(&str, &str)] = &[];

#[test]
fn every_example_compiles_on_every_bundled_target() {
    let files = examples();
    assert!(
        files.len() >= 5,
        "expected the five examples, found {files:?}"
    );
    let mut failures = Vec::new();
    for name in Target::bundled_names() {
        let target = Target::load(&DiskWorld, name).expect("bundled target loads");
        let mut retargeter = Retargeter::new(target).expect("bundled chain");
        for file in &files {
            let source = std::fs::read_to_string(file).expect("example readable");
            match compile_with(&source, &mut retargeter, &Options::default()) {
                Ok(output) => assert!(
                    output.trajectory.is_some() && !output.text.is_empty(),
                    "{name} {}: no trajectory emitted",
                    file.display()
                ),
                Err(diagnostics) => failures.push((
                    name.to_string(),
                    stem(file),
                    diagnostics
                        .iter()
                        .map(|d| format!("{}: {}", d.code, d.message))
                        .collect::<Vec<_>>()
                        .join("; "),
                )),
            }
        }
    }
    let failed: Vec<(&str, &str)> = failures
        .iter()
        .map(|(t, e, _)| (t.as_str(), e.as_str()))
        .collect();
    for (t, e, why) in &failures {
        eprintln!("{t} {e}: {why}");
    }
    let regressions: Vec<_> = failed
        .iter()
        .filter(|p| !KNOWN_UNREACHABLE.contains(p))
        .collect();
    assert!(regressions.is_empty(), "newly failing: {regressions:?}");
    let fixed: Vec<_> = KNOWN_UNREACHABLE
        .iter()
        .filter(|p| !failed.contains(p))
        .collect();
    assert!(
        fixed.is_empty(),
        "now compiling, remove from KNOWN_UNREACHABLE: {fixed:?}"
    );
}

fn stem(file: &std::path::Path) -> String {
    file.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}
