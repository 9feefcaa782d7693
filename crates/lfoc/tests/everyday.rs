//! Everyday programs a new user writes, not placed where today's lowering happens to succeed
//! (issue 13): `tests/data/compile/*.lfo`, each compiled unedited on every bundled robot. The
//! outcome of every (program, robot) pair is one line of a snapshot (how the start and the
//! transits were lowered and the grasp choices, or the first diagnostic), so a change in what
//! compiles or how is read in review; `KNOWN_FAILING` lists the pairs that do not compile and
//! the test fails when the list stops being true in either direction.
#![allow(clippy::disallowed_methods)]

use std::fmt::Write as _;
use std::path::PathBuf;

use lfoc::lower::pipeline::{compile_with, Options, Output};
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::world::DiskWorld;

/// `tests/data/compile/*.lfo`, sorted by name.
fn programs() -> Vec<PathBuf> {
    let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/compile"));
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "lfo"))
        .collect();
    files.sort();
    files
}

fn stem(file: &std::path::Path) -> String {
    file.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// (robot, program) pairs that do not compile yet, with why (the snapshot has the diagnostic).
const KNOWN_FAILING: &[(&str, &str)] = &[];

/// One line: how the program was lowered.
fn describe(output: &Output) -> String {
    let path = output.path.as_ref().expect("a joint path");
    let transits: Vec<String> = path
        .transits
        .iter()
        .map(|t| {
            let seg = &output.plan.segments[t.segment];
            match t.via {
                0 => format!("{}:{} {}", seg.origin.index, seg.step, t.how.as_str()),
                n => format!(
                    "{}:{} {} ({n} via)",
                    seg.origin.index,
                    seg.step,
                    t.how.as_str()
                ),
            }
        })
        .collect();
    let grasps: Vec<String> = output
        .plan
        .grasps
        .iter()
        .enumerate()
        .map(|(g, _)| {
            let roll = output.plan.applied_rolls.get(g).copied().unwrap_or(0.0);
            let lift = output.plan.applied_lifts.get(g).copied().unwrap_or(0.0);
            let tilt = output.plan.applied_tilts.get(g).copied().unwrap_or(0.0);
            let mut s = format!("{:.0}°", roll.to_degrees());
            if lift != 0.0 {
                s += &format!(" up {:.1} cm", lift * 100.0);
            }
            if tilt != 0.0 {
                s += &format!(" tilt {:.0}°", tilt.to_degrees());
            }
            s
        })
        .collect();
    format!(
        "ok: start variant {}, grasps [{}], transits [{}]",
        output.choice.start,
        grasps.join(", "),
        transits.join(", ")
    )
}

/// One program compiled on one robot.
struct Case {
    robot: &'static str,
    program: String,
    result: Result<Output, Vec<lfoc::diag::Diagnostic>>,
}

/// Every program on every bundled robot, compiled once for both tests (one thread per robot),
/// in robot then file order.
fn cases() -> &'static [Case] {
    static CASES: std::sync::OnceLock<Vec<Case>> = std::sync::OnceLock::new();
    CASES.get_or_init(|| {
        let files = programs();
        let per_robot: Vec<Vec<Case>> = std::thread::scope(|scope| {
            let handles: Vec<_> = Target::bundled_names()
                .iter()
                .map(|&robot| {
                    let files = &files;
                    scope.spawn(move || {
                        let target = Target::load(&DiskWorld, robot).expect("bundled target loads");
                        let mut retargeter = Retargeter::new(target).expect("bundled chain");
                        files
                            .iter()
                            .map(|file| {
                                let source =
                                    std::fs::read_to_string(file).expect("program readable");
                                let clock = std::time::Instant::now();
                                let result =
                                    compile_with(&source, &mut retargeter, &Options::default());
                                eprintln!(
                                    "{robot} {}: {:.1} s",
                                    stem(file),
                                    clock.elapsed().as_secs_f64()
                                );
                                Case {
                                    robot,
                                    program: stem(file),
                                    result,
                                }
                            })
                            .collect()
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("compiles without a panic"))
                .collect()
        });
        per_robot.into_iter().flatten().collect()
    })
}

#[test]
fn everyday_programs_compile_on_both_robots() {
    let files = programs();
    assert!(
        files.len() >= 20,
        "expected the everyday programs: {files:?}"
    );
    let mut report = String::new();
    let mut failed = Vec::new();
    for name in Target::bundled_names() {
        let mut compiled = 0;
        for case in cases().iter().filter(|c| c.robot == name) {
            let line = match &case.result {
                Ok(output) => {
                    compiled += 1;
                    describe(output)
                }
                Err(diagnostics) => {
                    failed.push((name.to_string(), case.program.clone()));
                    let d = diagnostics.first().expect("a diagnostic");
                    format!("error {}: {}", d.code, d.message)
                }
            };
            writeln!(report, "{name} {}: {line}", case.program).unwrap();
        }
        writeln!(report, "{name}: {compiled} of {} compile", files.len()).unwrap();
    }
    println!("{report}");
    insta::assert_snapshot!(report);
    let failed: Vec<(&str, &str)> = failed
        .iter()
        .map(|(t, p)| (t.as_str(), p.as_str()))
        .collect();
    let regressions: Vec<_> = failed
        .iter()
        .filter(|p| !KNOWN_FAILING.contains(p))
        .collect();
    assert!(regressions.is_empty(), "newly failing: {regressions:?}");
    let fixed: Vec<_> = KNOWN_FAILING
        .iter()
        .filter(|p| !failed.contains(p))
        .collect();
    assert!(
        fixed.is_empty(),
        "now compiling, remove from KNOWN_FAILING: {fixed:?}"
    );
}

/// The arm configurations of the points of cycle `c` (tasks `5c..5c + 5`), in order, without
/// the start and end transits (from and back to the home configuration).
fn cycle_points(output: &Output, c: usize) -> Vec<Vec<f64>> {
    let path = output.path.as_ref().expect("a joint path");
    let tasks = 5 * c..5 * c + 5;
    let mut out = Vec::new();
    for (i, span) in path.segments.iter().enumerate() {
        let seg = &output.plan.segments[i];
        if tasks.contains(&seg.origin.index) && seg.step != "start" && seg.step != "end" {
            for p in &path.points[span.first + 1..=span.last] {
                out.push(p.q[..path.arm_dof].to_vec());
            }
        }
    }
    out
}

#[test]
fn fifty_cycles_repeat_the_first_cycles_configurations() {
    for name in Target::bundled_names() {
        let case = cases()
            .iter()
            .find(|c| c.robot == name && c.program == "0011_fifty_cycles")
            .expect("the fifty-cycle program");
        let output = match &case.result {
            Ok(output) => output,
            Err(d) if KNOWN_FAILING.contains(&(name, "0011_fifty_cycles")) => {
                println!("{name}: known failing: {}", d[0].message);
                continue;
            }
            Err(d) => panic!("{name}: {}", d[0].message),
        };
        // Cycles 0 and 48 go from the first spot to the second, 1 and 49 back.
        for (first, last) in [(0, 48), (1, 49)] {
            let a = cycle_points(output, first);
            let b = cycle_points(output, last);
            assert_eq!(a.len(), b.len(), "{name}: cycles {first} and {last}");
            let worst = a
                .iter()
                .zip(&b)
                .flat_map(|(x, y)| x.iter().zip(y).map(|(u, v)| (u - v).abs()))
                .fold(0.0_f64, f64::max);
            assert!(
                worst <= 1e-6,
                "{name}: cycle {last} differs from cycle {first} by {worst} rad"
            );
        }
    }
}
