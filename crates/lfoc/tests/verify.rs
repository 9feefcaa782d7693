//! `lfoc verify` (lfoc_verify): every compiled example passes, in the lfoc and the ROS JSON
//! forms; real outputs with one planted fault each are rejected with that fault's own code.
//! Tests read the examples directly; the core reads through `World`.
#![allow(clippy::disallowed_methods)]

use std::path::PathBuf;
use std::process::Command;

use lfoc::checked::Program;
use lfoc::emit::Format;
use lfoc::lower::pipeline::{compile_with, Options};
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::verify::{verify, Violation};
use lfoc::world::DiskWorld;
use serde_json::Value;

const ROBOTS: [&str; 2] = ["fetch", "nextage"];
/// The examples that compile on both robots (examples_compile.rs lists the drawer as
/// unreachable on both).
const EXAMPLES: [&str; 4] = ["door", "place_on_plate", "shelf", "wipe"];

fn repo() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn source(example: &str) -> String {
    std::fs::read_to_string(repo().join(format!("examples/{example}.lfo"))).expect("example")
}

fn checked(source: &str) -> Program {
    let library = lfoc::library::Library::standard();
    let (ast, _) = lfoc::syntax::parse(source, &library);
    let checked = lfoc::check::check(source, &ast, &library, Default::default());
    checked.program.expect("the example checks")
}

fn compiled(example: &str, robot: &str, format: Format) -> (Target, String) {
    let target = Target::load(&DiskWorld, robot).unwrap();
    let mut retargeter = Retargeter::new(target.clone()).unwrap();
    let options = Options {
        format,
        ..Options::default()
    };
    let output = compile_with(&source(example), &mut retargeter, &options)
        .unwrap_or_else(|d| panic!("{example} on {robot}: {d:?}"));
    (target, output.text())
}

fn codes(violations: &[Violation]) -> Vec<&'static str> {
    let mut codes: Vec<&str> = violations.iter().map(|v| v.code).collect();
    codes.dedup();
    codes
}

/// What verify finds in the compiled examples today, per (robot, example, form): the same in
/// the lfoc and the ROS JSON forms, and nothing else may appear; the test fails when a listed
/// finding disappears (shorten the list) or a new one appears. Empty since the time law is C²
/// (`timing/smooth.rs`: the controller's quintics through the points overshot the bang-bang
/// law's acceleration switches by up to 73 %, Nextage place_on_plate, RARM_JOINT4), and since
/// the surfaces cut at the robot's stand are quarter-spaces (`collision/parry.rs`: shelf's
/// planned start transit on Fetch had the hand 1.6 mm in the table, which the check's GJK
/// against a 100 m box measured as metres away).
const KNOWN: &[(&str, &str, &str, &[&str])] = &[];

fn sorted_codes(violations: &[Violation]) -> Vec<&'static str> {
    let mut codes: Vec<&str> = violations.iter().map(|v| v.code).collect();
    codes.sort();
    codes.dedup();
    codes
}

#[test]
fn every_compiled_example_passes_in_both_json_forms_but_the_known_findings() {
    let mut wrong = Vec::new();
    for robot in ROBOTS {
        for example in EXAMPLES {
            let program = checked(&source(example));
            let (target, text) = compiled(example, robot, Format::Json);
            let (_, ros) = compiled(example, robot, Format::Ros);
            for (form, result) in [
                ("json", verify(&text, &target, Some(&program))),
                ("ros", verify(&ros, &target, None)),
            ] {
                let mut known: Vec<&str> = KNOWN
                    .iter()
                    .find(|k| k.0 == robot && k.1 == example && k.2 == form)
                    .map_or(Vec::new(), |k| k.3.to_vec());
                known.sort();
                let found = match result {
                    Ok(v) => {
                        assert!(v.samples > 1000 && v.collision_samples > 200);
                        eprintln!("{example} on {robot} ({form}): {v:?}");
                        Vec::new()
                    }
                    Err(violations) => {
                        for v in &violations {
                            eprintln!(
                                "{example} on {robot} ({form}): {}",
                                v.to_diagnostic().message
                            );
                        }
                        sorted_codes(&violations)
                    }
                };
                if found != known {
                    wrong.push((robot, example, form, found, known.clone()));
                }
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "(robot, example, form, found, listed): {wrong:#?}"
    );
}

/// One fault planted into a real output: its name, what it does to the document, and the code
/// that must reject it.
type Fault = (&'static str, fn(&mut Value, &Target), &'static str);

fn arm_limit_ratio(doc: &Value, target: &Target) -> (usize, usize, f64) {
    let mut best = (0, 0, 0.0);
    for (i, p) in doc["points"].as_array().unwrap().iter().enumerate() {
        for (j, v) in p["velocities"].as_array().unwrap()[..target.dof()]
            .iter()
            .enumerate()
        {
            let ratio = v.as_f64().unwrap().abs() / target.velocity_limits()[j];
            if ratio > best.2 {
                best = (i, j, ratio);
            }
        }
    }
    best
}

const FAULTS: [Fault; 5] = [
    (
        "a point moved 1 cm (its first arm joint by 0.01)",
        |doc, _| {
            let points = doc["points"].as_array_mut().unwrap();
            let mid = points.len() / 2;
            let q = &mut points[mid]["positions"][0];
            *q = Value::from(q.as_f64().unwrap() + 0.01);
        },
        "lfoc::verify::acceleration-limit",
    ),
    (
        "two times swapped",
        |doc, _| {
            let points = doc["points"].as_array_mut().unwrap();
            let k = points.len() / 3;
            let (a, b) = (points[k]["time"].clone(), points[k + 1]["time"].clone());
            points[k]["time"] = b;
            points[k + 1]["time"] = a;
        },
        "lfoc::verify::time-order",
    ),
    (
        "the fastest arm velocity doubled",
        |doc, target| {
            let (i, j, ratio) = arm_limit_ratio(doc, target);
            assert!(
                ratio > 0.55,
                "no velocity near its limit to double ({ratio})"
            );
            let v = &mut doc["points"][i]["velocities"][j];
            *v = Value::from(v.as_f64().unwrap() * 2.0);
        },
        "lfoc::verify::velocity-limit",
    ),
    (
        "the last velocity non-zero",
        |doc, _| {
            let points = doc["points"].as_array_mut().unwrap();
            let last = points.len() - 1;
            points[last]["velocities"][1] = Value::from(0.01);
        },
        "lfoc::verify::not-at-rest",
    ),
    (
        "a joint renamed",
        |doc, _| {
            let name = doc["joint_names"][0].as_str().unwrap().to_string();
            doc["joint_names"][0] = Value::from(format!("{name}_renamed"));
        },
        "lfoc::verify::joint-unknown",
    ),
];

#[test]
fn planted_faults_are_each_rejected_with_their_own_code() {
    for robot in ROBOTS {
        let example = "place_on_plate";
        let program = checked(&source(example));
        let (target, text) = compiled(example, robot, Format::Json);
        let original: Value = serde_json::from_str(&text).unwrap();
        let baseline = verify(&text, &target, Some(&program))
            .err()
            .unwrap_or_default();
        for (name, plant, code) in FAULTS {
            let mut doc = original.clone();
            plant(&mut doc, &target);
            let text = serde_json::to_string(&doc).unwrap();
            let violations = verify(&text, &target, Some(&program))
                .err()
                .unwrap_or_else(|| panic!("{robot}, {name}: accepted"));
            // A violation with the fault's code that the unplanted file does not have (it has
            // the known findings above).
            let v = violations
                .iter()
                .find(|v| v.code == code && !baseline.contains(v))
                .unwrap_or_else(|| {
                    panic!(
                        "{robot}, {name}: rejected with {:?}, no new {code}: {violations:#?}",
                        codes(&violations)
                    )
                });
            // Located and quantified: a time where there is one, and the numbers.
            assert!(
                v.message.chars().any(|c| c.is_ascii_digit()),
                "{robot}, {name}: {v:?} has no numbers"
            );
            eprintln!("{robot}, {name}: {}", v.to_diagnostic().message);
        }
        // The object's end pose shifted: the program puts the box 1 cm further along x than the
        // trajectory carries it.
        let shifted = source(example).replace("(0.05, 0.1, 0.13)", "(0.06, 0.1, 0.13)");
        assert_ne!(shifted, source(example));
        let violations = verify(&text, &target, Some(&checked(&shifted)))
            .err()
            .unwrap_or_else(|| panic!("{robot}, shifted end pose: accepted"));
        let found = codes(&violations);
        assert!(
            found.contains(&"lfoc::verify::object-pose"),
            "{robot}, shifted end pose: {found:?}: {violations:#?}"
        );
        let v = violations
            .iter()
            .find(|v| v.code == "lfoc::verify::object-pose")
            .unwrap();
        assert!(v.message.contains("object \"box\""), "{v:?}");
        eprintln!("{robot}, shifted end pose: {}", v.message);
    }
}

/// A collision planted in the scene: the same trajectory against the program with a 4 cm
/// block hanging on the carry's path (the checker does not look at paths, so the program still
/// checks) hits the block, and only the block.
#[test]
fn a_block_on_the_carry_path_is_a_collision() {
    let example = "place_on_plate";
    let blocked = source(example).replace(
        "  plate = object",
        // Above the carried box's path (its top passes at z 0.195), where the hand that holds it
        // from above passes: the checker, which follows the object, accepts the program, and
        // only the robot's motion meets the block.
        "  block = fixture box(4 cm, 4 cm, 4 cm) at (0.025, 0.04, 0.25);\n  plate = object",
    );
    assert_ne!(blocked, source(example));
    for robot in ROBOTS {
        let (target, text) = compiled(example, robot, Format::Json);
        let baseline = verify(&text, &target, Some(&checked(&source(example))))
            .err()
            .unwrap_or_default();
        let violations = verify(&text, &target, Some(&checked(&blocked)))
            .err()
            .unwrap_or_else(|| panic!("{robot}: accepted"));
        let new: Vec<&Violation> = violations
            .iter()
            .filter(|v| !baseline.contains(v))
            .collect();
        assert!(!new.is_empty(), "{robot}: nothing new in {violations:#?}");
        for v in &new {
            assert!(
                v.code == "lfoc::verify::collision" && v.message.contains("fixture \"block\""),
                "{robot}: {v:?}"
            );
        }
        eprintln!("{robot}: {}", new[0].to_diagnostic().message);
    }
}

/// The command line: exit 0 on a file that holds (the first point of a compiled file, held for
/// a second), 1 with the code on a planted fault, and `lfoc compile --verify` verifies its own
/// output before writing it.
#[test]
fn the_command_line_verifies() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("verify-cli");
    std::fs::create_dir_all(&dir).unwrap();
    let lfoc = env!("CARGO_BIN_EXE_lfoc");
    let program = repo().join("examples/place_on_plate.lfo");
    let file = dir.join("place_on_plate.json");
    let _ = std::fs::remove_file(&file);
    let out = Command::new(lfoc)
        .args(["compile", "--target", "fetch", "--verify", "-o"])
        .arg(&file)
        .arg(&program)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("verified"), "{stderr}");
    assert!(file.exists(), "compile --verify wrote nothing");
    let (_, text) = compiled("place_on_plate", "fetch", Format::Json);
    let mut doc: Value = serde_json::from_str(&text).unwrap();
    let mut second = doc["points"][0].clone();
    second["time"] = Value::from(1.0);
    doc["points"] = Value::from(vec![doc["points"][0].clone(), second]);
    doc["guarded"] = Value::from(Vec::<Value>::new());
    let still = dir.join("still.json");
    std::fs::write(&still, serde_json::to_string(&doc).unwrap()).unwrap();
    let out = Command::new(lfoc)
        .args(["verify", "--target", "fetch"])
        .arg(&still)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("verified"), "{stderr}");
    doc["points"][1]["velocities"][0] = Value::from(0.05);
    let bad = dir.join("bad.json");
    std::fs::write(&bad, serde_json::to_string(&doc).unwrap()).unwrap();
    let out = Command::new(lfoc)
        .args(["verify", "--target", "fetch"])
        .arg(&bad)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("lfoc::verify::not-at-rest"), "{stderr}");
}
