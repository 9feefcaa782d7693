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
/// checks collisions). The test fails when a pair listed here starts compiling (remove it) and
/// when a pair not listed stops compiling (a regression).
///
/// These two compiled before only because the collision check exempted every robot body that
/// overlapped the table at the first pose for the whole trajectory (issue 20); a physics replay
/// found the hand 50–84 mm and Fetch's wrist and forearm 22 mm inside the table. The check is now
/// honest, and lowering cannot yet find a collision-free way for them:
/// - drawer (both robots): the handle is 5 cm above the table and the program approaches it
///   along +x; the Shadow hand's open fingers or its forearm housing reach 7–12 cm from the tool
///   point in every roll, so some part is in the table (Fetch's best roll: forearm_roll_link
///   1.1 mm in), tilted by up to 20° too. Needs a hand model that follows the hook posture
///   (issue 20, item 2) or a wider search of the approach.
///   On Fetch the rolls that might clear fail earlier, at a joint limit or an IK branch flip
///   in the release's depart (issue 13, item 4).
const KNOWN_UNREACHABLE: &[(&str, &str)] = &[("fetch", "drawer"), ("nextage", "drawer")];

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
