//! Every bundled example compiles on every bundled target (issue 5): the hand plan is
//! robot-agnostic, so each example must lower to a joint trajectory on Fetch and on Nextage.
//! Tests read the examples directly; the core reads through `World`.
#![allow(clippy::disallowed_methods)]

#[path = "common/examples.rs"]
mod examples;

use lfoc::lower::pipeline::{compile_with, Options};
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::world::DiskWorld;
use std::path::PathBuf;

/// (target, example) pairs known not to compile (out of reach, or colliding: `lfoc compile`
/// checks collisions). The test fails when a pair listed here starts compiling (remove it) and
/// when a pair not listed stops compiling (a regression).
///
/// These two compiled before only because the collision check exempted every robot body that
/// overlapped the table at the first pose for the whole trajectory (issue 20); a physics replay
/// found the hand 50–84 mm and Fetch's wrist and forearm 22 mm inside the table. The check is now
/// honest (and its fingers follow the posture), and lowering finds no collision-free way:
/// - drawer (both robots): the handle is a point 5 cm above the table, 1 cm in front of the
///   drawer, approached along +x; a handle's grasp puts the tool point (the grasp centre, 5 cm in
///   front of the palm and 7 cm up it) on the handle for every grasp type, and the program fixes
///   the approach. Around the approach axis the hand then reaches below the handle by: fingers
///   down (roll 0, what the grasp rule picks), the open fingers 12.5 cm (the hook posture still
///   8 cm); fingers up, the palm 8 cm and the forearm housing further; fingers across (±90°), the
///   forearm housing 4.9 cm (thumb side up) or 7.1 cm, and the thumb 10 cm (thumb side down).
///   Only thumb-side-up across clears the table, by 1 mm, and there the arm is the limit: Fetch's
///   forearm_roll_link is 1.1 mm in the table at the pre-pose (x = 0, z = 5 cm) and the depart
///   hits a joint limit; on Nextage the tool pose 5 cm above the table is out of reach by 3.2 mm
///   at ±90° and the hand 83.5 mm in the table at 0° (72 choices of roll, tilt and first
///   configuration tried on each robot, December 2026). What would make it compile without
///   moving the drawer: a hook grasp whose tool point is the hook's crook (about 7 cm further
///   along the fingers than the grasp centre, so the hand sits 7 cm higher), closing the hook
///   before the approach (the open fingers are what reach the table), and an IK seed that lifts
///   Fetch's elbow; none is built yet. The error says that `approach -z` (a hook from above)
///   compiles on both robots (tests/other_approach.rs); the example keeps its approach.
const KNOWN_UNREACHABLE: &[(&str, &str)] = &[("fetch", "drawer"), ("nextage", "drawer")];

/// One bundled target's share; each target has a test of its own below, so that the harness
/// runs them side by side.
fn every_example_compiles_on(name: &str) {
    let files = examples::paths();
    assert!(
        files.len() >= 5,
        "expected the five examples, found {files:?}"
    );
    let mut failures = Vec::new();
    let target = Target::load(&DiskWorld, name).expect("bundled target loads");
    let mut retargeter = Retargeter::new(target).expect("bundled chain");
    for file in &files {
        let source = std::fs::read_to_string(file).expect("example readable");
        match compile_with(&source, &mut retargeter, &Options::default()) {
            Ok(output) => assert!(
                output.trajectory.is_some() && !output.text().is_empty(),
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
        .filter(|p| p.0 == name && !failed.contains(p))
        .collect();
    assert!(
        fixed.is_empty(),
        "now compiling, remove from KNOWN_UNREACHABLE: {fixed:?}"
    );
}

#[test]
fn every_example_compiles_on_fetch() {
    every_example_compiles_on("fetch");
}

#[test]
fn every_example_compiles_on_nextage() {
    every_example_compiles_on("nextage");
}

#[test]
fn every_bundled_target_has_its_examples_test() {
    assert_eq!(
        Target::bundled_names(),
        ["fetch", "nextage"],
        "a new bundled target needs its own examples test here"
    );
}

fn stem(file: &std::path::Path) -> String {
    file.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// (target, example) pairs that do not compile with the parallel gripper (issue 14, item 5): the
/// test fails when a listed pair compiles or an unlisted one fails. The gripper's model, its
/// postures and the skills are not yet fitted to it:
/// - (wipe on Fetch compiles since the jaws ride their joints in the hand file and a grasp from
///   above is raised to keep the fingers above the table, issue 20 item 2);
/// - fetch shelf: forearm_roll_link 17 mm into the table;
/// - nextage at `[placement_with.parallel_gripper]` (0.185 m closer): the upper arm sinks into
///   the waist box (place_on_plate, wipe; up to 33 mm), and the departs of door, drawer and
///   shelf run into RARM_JOINT1's or RARM_JOINT4's limit.
const KNOWN_GRIPPER_FAILURES: &[(&str, &str)] = &[
    ("fetch", "shelf"),
    ("nextage", "door"),
    ("nextage", "drawer"),
    ("nextage", "place_on_plate"),
    ("nextage", "shelf"),
    ("nextage", "wipe"),
];

/// The hand is swapped by the target alone: with the manifest's `hand` line changed to the
/// parallel gripper, every example (each names `shadow_lite`) lowers with the target's hand, and
/// says so in one warning.
#[test]
fn the_targets_hand_runs_when_the_program_names_another() {
    use lfoc::robot::target::BUNDLED;
    use lfoc::world::MemoryWorld;
    let files = examples::paths();
    let mut failures = Vec::new();
    for (name, manifest, urdf) in BUNDLED {
        let switched =
            manifest.replacen("hand = \"shadow_lite\"", "hand = \"parallel_gripper\"", 1);
        assert_ne!(&switched, manifest, "{name}: the manifest has a hand line");
        let file = if *name == "fetch" {
            "fetch.urdf"
        } else {
            "nextage.urdf"
        };
        let world = MemoryWorld {
            files: vec![
                (PathBuf::from("mine/manifest.toml"), switched),
                (PathBuf::from(format!("mine/{file}")), urdf.to_string()),
            ],
        };
        let target = Target::load(&world, "mine").expect("switched target loads");
        assert_eq!(target.hand.name, "parallel_gripper");
        let mut retargeter = Retargeter::new(target).expect("bundled chain");
        for file in &files {
            let source = std::fs::read_to_string(file).expect("example readable");
            assert!(source.contains("hand right shadow_lite;"));
            match compile_with(&source, &mut retargeter, &Options::default()) {
                Ok(output) => {
                    assert_eq!(output.plan.hand_model, "parallel_gripper");
                    assert_eq!(output.notes.len(), 1, "{name} {}", file.display());
                    assert_eq!(output.notes[0].code, "lfoc::lower::hand-substituted");
                    assert!(output.notes[0].message.contains("`shadow_lite`"));
                }
                Err(diagnostics) => {
                    let why = diagnostics
                        .iter()
                        .map(|d| format!("{}: {}", d.code, d.message))
                        .collect::<Vec<_>>()
                        .join("; ");
                    assert!(
                        !why.contains("hand-mismatch"),
                        "{name} {}: {why}",
                        file.display()
                    );
                    eprintln!("{name} {} with the gripper: {why}", stem(file));
                    failures.push((*name, stem(file)));
                }
            }
        }
    }
    let failed: Vec<(&str, &str)> = failures.iter().map(|(t, e)| (*t, e.as_str())).collect();
    let regressions: Vec<_> = failed
        .iter()
        .filter(|p| !KNOWN_GRIPPER_FAILURES.contains(p))
        .collect();
    let fixed: Vec<_> = KNOWN_GRIPPER_FAILURES
        .iter()
        .filter(|p| !failed.contains(p))
        .collect();
    assert!(regressions.is_empty(), "newly failing: {regressions:?}");
    assert!(
        fixed.is_empty(),
        "now compiling, remove from KNOWN_GRIPPER_FAILURES: {fixed:?}"
    );
}
