//! Everyday programs a new user writes, not placed where today's lowering happens to succeed
//! (issue 13): `tests/data/compile/*.lfo`, each compiled unedited on every bundled robot. The
//! outcome of every (program, robot) pair is one line of a snapshot (how the start and the
//! transits were lowered and the grasp choices, or the first diagnostic), so a change in what
//! compiles or how is read in review; `KNOWN_FAILING` lists the pairs that do not compile and
//! the test fails when the list stops being true in either direction.
#![allow(clippy::disallowed_methods)]

#[path = "common/examples.rs"]
mod examples;

use std::fmt::Write as _;
use std::path::PathBuf;

use lfoc::lower::pipeline::{compile_with, Options, Output};
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::world::DiskWorld;

/// `tests/data/compile/*.lfo`, sorted by name.
fn programs() -> Vec<PathBuf> {
    examples::lfo_files(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/compile"))
}

fn stem(file: &std::path::Path) -> String {
    file.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// (robot, program, why) of the pairs that do not compile yet (the snapshot has the diagnostic).
const KNOWN_FAILING: &[(&str, &str, &str)] = &[
    (
        "fetch",
        "0014_short_can_side",
        "a side grasp of a 7 cm can: the pre-grasp puts the hand into the table (item 3)",
    ),
    (
        "nextage",
        "0008_shelf_board_to_table",
        "the hand hits the shelf board (19 mm) in every reachable roll",
    ),
    (
        "nextage",
        "0010_twenty_cycles",
        "the carry (ptg12 through) sweeps the arm through the waist (20 mm): a task path",
    ),
    (
        "nextage",
        "0011_fifty_cycles",
        "the carry sweeps the arm through the waist (20 mm), as in 0010",
    ),
    (
        "nextage",
        "0014_short_can_side",
        "a side grasp of a 7 cm can: the pre-grasp puts the hand into the table (item 3)",
    ),
    (
        "nextage",
        "0017_shelf_then_table",
        "the depart from the shelf ends in self-collision (chest and RARM_JOINT1, 9 mm)",
    ),
    (
        "nextage",
        "0021_left_then_right",
        "the first depart ends in self-collision (waist and RARM_JOINT1, 5.5 mm)",
    ),
];

/// Whether (robot, program) is listed in `KNOWN_FAILING`.
fn known_failing(robot: &str, program: &str) -> bool {
    KNOWN_FAILING
        .iter()
        .any(|(r, p, _)| *r == robot && *p == program)
}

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
    let regressions: Vec<_> = failed.iter().filter(|p| !known_failing(p.0, p.1)).collect();
    assert!(regressions.is_empty(), "newly failing: {regressions:?}");
    let fixed: Vec<_> = KNOWN_FAILING
        .iter()
        .filter(|(r, p, _)| !failed.contains(&(*r, *p)))
        .collect();
    assert!(
        fixed.is_empty(),
        "now compiling, remove from KNOWN_FAILING: {fixed:?}"
    );
}

/// The arm configurations of the points of cycle `c` (tasks `5c..5c + 5`), in order, each
/// keyed by its segment's place in the cycle and its path parameter, without the start and end
/// transits (from and back to the home configuration), and without the transit into the
/// cycle's grasp unless `transit` (cycle 0 has none: it starts from home).
fn cycle_points(output: &Output, c: usize, transit: bool) -> Vec<((usize, u64), Vec<f64>)> {
    let path = output.path.as_ref().expect("a joint path");
    let tasks = 5 * c..5 * c + 5;
    let mut out = Vec::new();
    let mut k = 0;
    for (i, span) in path.segments.iter().enumerate() {
        let seg = &output.plan.segments[i];
        let skipped =
            seg.step == "start" || seg.step == "end" || (!transit && seg.step == "transit");
        if tasks.contains(&seg.origin.index) && !skipped {
            for p in &path.points[span.first + 1..=span.last] {
                out.push(((k, p.s.to_bits()), p.q[..path.arm_dof].to_vec()));
            }
            k += 1;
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
            Err(d) if known_failing(name, "0011_fifty_cycles") => {
                println!("{name}: known failing: {}", d[0].message);
                continue;
            }
            Err(d) => panic!("{name}: {}", d[0].message),
        };
        // Cycles 0 and 48 go from the first spot to the second, 1 and 49 back (with the
        // transit into their grasp, which cycle 0 has not).
        for (first, last, transit) in [(0, 48, false), (1, 49, true)] {
            let a = cycle_points(output, first, transit);
            let b = cycle_points(output, last, transit);
            // The same poses (segment, path parameter) must have the same configurations:
            // every segment's end (a pose the program fixes) is in both cycles, and so is every
            // point between where the two cycles cut the segment at the same parameter (the
            // first cycle's pieces follow the start transit from home, so their halving may
            // differ, and the timed path's refinement may add a midpoint to one of them).
            let ends = |c: &[((usize, u64), Vec<f64>)]| -> Vec<usize> {
                c.iter()
                    .filter(|((_, s), _)| f64::from_bits(*s) == 1.0)
                    .map(|((k, _), _)| *k)
                    .collect()
            };
            assert_eq!(ends(&a), ends(&b), "{name}: cycles {first} and {last}");
            assert!(!ends(&a).is_empty(), "{name}: no segment ends compared");
            let mut worst = 0.0_f64;
            for (key, q) in a.iter() {
                let Some((_, other)) = b.iter().find(|(k, _)| k == key) else {
                    continue;
                };
                for (u, v) in q.iter().zip(other) {
                    worst = worst.max((u - v).abs());
                }
            }
            assert!(
                worst <= 1e-6,
                "{name}: cycle {last} differs from cycle {first} by {worst} rad"
            );
        }
    }
}
