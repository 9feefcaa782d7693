//! Every grasp type with every task kind (issue 15): each bundled example, whose grasp names one
//! type, is compiled once per grasp type (`passive`, `active`, `lazy`) on every bundled target.
//! Together the examples use every task kind of `stdlib/tasks.toml` after their grasp, so a
//! held-object pose that is right for one grasp type and wrong for another (the tool-from-object
//! rotation differs between them) fails here instead of hiding behind the type an example
//! happens to use. Only the grasp type changes; every object stays where the example puts it.
//! Tests read the examples directly; the core reads through `World`.
#![allow(clippy::disallowed_methods)]

#[path = "common/examples.rs"]
mod examples;

use lfoc::collision::CONTACT_TOLERANCE;
use lfoc::lower::pipeline::{compile_with, Options};
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::world::DiskWorld;
use std::collections::BTreeSet;

const GRASP_TYPES: [&str; 3] = ["passive", "active", "lazy"];

/// `source` with the grasp type of every `grasp OBJECT TYPE` task replaced by `to`; `None` when
/// the program has no grasp task.
fn with_grasp_type(source: &str, to: &str) -> Option<String> {
    let mut changed = false;
    let lines: Vec<String> = source
        .lines()
        .map(|line| {
            let words: Vec<&str> = line.split(' ').collect();
            if words.len() >= 3 && words[0] == "grasp" && GRASP_TYPES.contains(&words[2]) {
                changed = true;
                let mut out = words.clone();
                out[2] = to;
                out.join(" ")
            } else {
                line.to_string()
            }
        })
        .collect();
    changed.then(|| lines.join("\n") + "\n")
}

/// The task kinds a program uses: the first word of each statement line after the scene.
fn task_kinds(source: &str) -> BTreeSet<String> {
    let body = source.split_once("\n}\n").map_or("", |(_, rest)| rest);
    body.lines()
        .filter_map(|l| l.split([' ', ';']).next())
        .filter(|w| !w.is_empty() && !w.starts_with("//") && *w != "hand")
        .map(str::to_string)
        .collect()
}

/// (target, example, grasp type) triples that fail in the collision check, not in expansion:
/// `drawer` with every grasp type on both targets, where the hand (and on Fetch the wrist and
/// forearm) sinks 5 to 8 cm into the table from the first pose on, the same failure for each
/// grasp type. It is the example's known failure (`examples_compile.rs`, KNOWN_UNREACHABLE):
/// the lowering search finds no collision-free approach to the low drawer handle yet (issue
/// 20), not a held-object pose. Each must fail with `lfoc::collision::contact` and nothing
/// else, and the test fails when one starts compiling (remove it here).
const KNOWN_COLLIDING: &[(&str, &str, &str)] = &[
    ("fetch", "drawer", "passive"),
    ("fetch", "drawer", "active"),
    ("fetch", "drawer", "lazy"),
    ("nextage", "drawer", "passive"),
    ("nextage", "drawer", "active"),
    ("nextage", "drawer", "lazy"),
];

/// One bundled target's share of the test; each target has a test of its own below, so that
/// the harness runs them side by side (`every_bundled_target_is_tested` keeps the list whole).
fn every_grasp_type_compiles_with_every_task_kind_on(name: &str) {
    let examples = examples::texts();
    let used: BTreeSet<String> = examples.iter().flat_map(|(_, s)| task_kinds(s)).collect();
    for kind in [
        "grasp", "ptg11", "stg12", "ptg13", "release", "ptg3", "ptg5", "wipe",
    ] {
        assert!(
            used.contains(kind),
            "no example uses `{kind}`: {used:?}; add one so every task kind meets every grasp type"
        );
    }
    let mut failures = Vec::new();
    let mut compiled = 0;
    let mut deepest = 0.0_f64;
    let target = Target::load(&DiskWorld, name).expect("bundled target loads");
    let mut retargeter = Retargeter::new(target).expect("bundled chain");
    for (stem, source) in &examples {
        for grasp_type in GRASP_TYPES {
            let Some(program) = with_grasp_type(source, grasp_type) else {
                continue;
            };
            let known = KNOWN_COLLIDING.contains(&(name, stem.as_str(), grasp_type));
            match compile_with(&program, &mut retargeter, &Options::default()) {
                Ok(output) => {
                    assert!(output.trajectory.is_some(), "{name} {stem} {grasp_type}");
                    // The hand on what it grasps, not in it (issue 20, item 2): every
                    // contact of the hand with what it grasps or holds within the contact
                    // tolerance, its approach, closing, carry, opening and departure.
                    let clearance = output.clearance.as_ref().expect("a clearance report");
                    for c in clearance.allowed.iter().filter(|c| c.why == "grasp") {
                        if c.depth > CONTACT_TOLERANCE {
                            failures.push(format!(
                                "{name} {stem} {grasp_type}: {} {} mm into {} in segment {} \
                                 ({}) at t = {:.3} s",
                                c.a,
                                c.depth * 1e3,
                                c.b,
                                c.segment,
                                c.label,
                                c.time
                            ));
                        }
                        deepest = deepest.max(c.depth);
                    }
                    if known {
                        failures.push(format!(
                            "{name} {stem} {grasp_type}: compiles now; remove it from \
                             KNOWN_COLLIDING"
                        ));
                    }
                    compiled += 1;
                }
                Err(diagnostics)
                    if known
                        && diagnostics
                            .iter()
                            .all(|d| d.code == "lfoc::collision::contact") => {}
                Err(diagnostics) => failures.push(format!(
                    "{name} {stem} {grasp_type}: {}",
                    diagnostics
                        .iter()
                        .map(|d| format!("{}: {}", d.code, d.message))
                        .collect::<Vec<_>>()
                        .join("; ")
                )),
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    let known = KNOWN_COLLIDING.iter().filter(|k| k.0 == name).count();
    assert_eq!(compiled, 5 * 3 - known, "{name}");
    eprintln!(
        "{name}: the hand at most {:.2} mm into what it grasps",
        deepest * 1e3
    );
}

#[test]
fn every_grasp_type_compiles_with_every_task_kind_on_fetch() {
    every_grasp_type_compiles_with_every_task_kind_on("fetch");
}

#[test]
fn every_grasp_type_compiles_with_every_task_kind_on_nextage() {
    every_grasp_type_compiles_with_every_task_kind_on("nextage");
}

#[test]
fn every_bundled_target_is_tested() {
    assert_eq!(
        Target::bundled_names(),
        ["fetch", "nextage"],
        "a new bundled target needs its own grasp-type test here"
    );
}
