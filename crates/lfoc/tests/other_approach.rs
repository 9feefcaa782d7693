//! A program that does not lower says whether another approach of the grasp at fault would
//! (issue 13, item 3), and the claim holds: the program with that approach compiles.
#![allow(clippy::disallowed_methods)]

#[path = "common/examples.rs"]
mod examples;

use lfoc::diag::Diagnostic;
use lfoc::lower::pipeline::{compile_with, Options};
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::world::DiskWorld;

fn retargeter(name: &str) -> Retargeter {
    Retargeter::new(Target::load(&DiskWorld, name).expect("bundled target")).expect("chain")
}

/// The error of a program that must not lower, first diagnostic first.
fn failure(retargeter: &mut Retargeter, source: &str) -> Vec<Diagnostic> {
    match compile_with(source, retargeter, &Options::default()) {
        Ok(_) => panic!("{}: the program lowers", retargeter.target().name),
        Err(d) => d,
    }
}

/// The note on the first diagnostic that speaks of other approaches.
fn approach_note(diagnostics: &[Diagnostic]) -> String {
    let first = diagnostics.first().expect("a diagnostic");
    first
        .notes
        .iter()
        .find(|n| n.starts_with("`approach ") || n.starts_with("no other approach"))
        .cloned()
        .unwrap_or_else(|| panic!("no note on other approaches: {:#?}", first.notes))
}

/// `program` fails on `robot` with a note naming `approach` for the grasp at `line`, and the
/// program with that approach written in place of `written` compiles.
fn suggests(robot: &str, program: &str, written: &str, approach: &str, line: usize) {
    let mut r = retargeter(robot);
    let note = approach_note(&failure(&mut r, program));
    assert_eq!(
        note,
        format!(
            "`approach {approach}` compiles: with it the grasp at line {line} lowers on {robot}"
        )
    );
    let edited = program.replacen(written, &format!("approach {approach}"), 1);
    assert_ne!(edited, program);
    if let Err(d) = compile_with(&edited, &mut r, &Options::default()) {
        panic!("{robot}: the suggested program fails: {:?}", d[0].message);
    }
}

#[test]
fn the_drawer_on_nextage_names_the_approach_from_above() {
    suggests(
        "nextage",
        &examples::text("drawer.lfo"),
        "approach +x",
        "-z",
        16,
    );
}

#[test]
fn a_short_can_from_the_side_on_fetch_names_the_approach_from_above() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/compile/0014_short_can_side.lfo"
    );
    let program = std::fs::read_to_string(path).expect("test program");
    suggests("fetch", &program, "approach +x", "-z", 7);
}

#[test]
fn a_grasp_out_of_every_reach_says_no_approach_helps() {
    // A box 1.5 m in front of the robot: no arm reaches it, from any side.
    let program = "scene {\n  table = surface plane +z 0 m;\n  box = object box(4 cm, 4 cm, \
                   4 cm) at (1.5, 0.0, 0.02) on table;\n}\nhand right shadow_lite;\ngrasp box \
                   passive approach -z;\nptg11 up 5 cm;\nptg13 onto table;\nrelease depart +z;\n";
    let mut r = retargeter("nextage");
    let note = approach_note(&failure(&mut r, program));
    assert_eq!(
        note,
        "no other approach of the grasp at line 6 lowers on nextage either (tried +x, -x, +y, -y)"
    );
}
