//! Parse and fmt throughput on a generated 10,000-task program (plus a 200-item scene).
//! Run: `cargo run --release --example bench_parse [TASKS]`. Prints the median and the best of
//! 15 runs on one thread, in ms and MB/s; BENCHMARKS.md records the figures. On a shared machine
//! the wall-clock figures vary; `valgrind --tool=callgrind` on this binary gives a
//! load-independent instruction count.

use std::fmt::Write as _;
use std::time::Instant;

use lfoc::library::Library;
use lfoc::syntax;

/// A program that uses every task kind and clause, cycling through them.
fn program(tasks: usize) -> String {
    let mut s =
        String::from("// generated benchmark program\nscene {\n  table = surface plane +z 0 m;\n");
    for i in 0..200 {
        let x = (i % 10) as f64 * 0.02 - 0.08;
        let _ = writeln!(
            s,
            "  box{i} = object box(6 cm, 4 cm, 10 cm) at ({x:.2}, -0.1, 0.05) on table upright +z;"
        );
    }
    s.push_str("}\nhand right shadow_lite;\n\n");
    let lines = [
        "grasp box1 passive approach -z laban(upper: right forward low, fore: forward middle);",
        "ptg11 up 10 cm; // lift",
        "stg12 via [(0, -0.02, 0.16), (0.05, 0.1, 0.13), (0.05, 0.12, 0.1)];",
        "ptg13 onto plate surface +z start (0.05, 0.1, 0.13);",
        "release depart +z hand right;",
        "ptg3 -x 10 cm end (-0.1, 0, 0.05);",
        "ptg5 about -z at (0.14, 0.1, 0.125) by 60 deg;",
        "wipe on table via [(0.08, -0.05, 0.015), (0.08, 0.1, 0.015), (0, 0.1, 0.015)];",
    ];
    for i in 0..tasks {
        s.push_str(lines[i % lines.len()]);
        s.push('\n');
    }
    s
}

/// The median and the best wall-clock time of `runs` runs of `f`, and the last result.
fn timed<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, f64, T) {
    let mut times = Vec::with_capacity(runs);
    let mut last = None;
    for _ in 0..runs {
        let start = Instant::now();
        let out = f();
        times.push(start.elapsed().as_secs_f64());
        last = Some(out);
    }
    times.sort_by(f64::total_cmp);
    (
        times[times.len() / 2],
        times[0],
        last.expect("at least one run"),
    )
}

fn main() {
    let library = Library::standard();
    // The task count can be changed for a scaling check: `bench_parse 100000`.
    let tasks = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10_000);
    let source = program(tasks);
    let mb = source.len() as f64 / 1e6;
    let (parse_s, parse_best, (program, diagnostics)) =
        timed(15, || syntax::parse(&source, &library));
    assert!(
        diagnostics.is_empty(),
        "the generated program must be clean"
    );
    assert_eq!(program.tasks.len(), tasks);
    let (fmt_s, fmt_best, text) = timed(15, || syntax::format(&program, &library));
    println!(
        "input: {} tasks, {} bytes ({mb:.2} MB)",
        program.tasks.len(),
        source.len()
    );
    println!(
        "parse: median {:.2} ms, {:.1} MB/s; best {:.2} ms, {:.1} MB/s",
        parse_s * 1e3,
        mb / parse_s,
        parse_best * 1e3,
        mb / parse_best
    );
    let out_mb = text.len() as f64 / 1e6;
    println!(
        "fmt:   median {:.2} ms, {:.1} MB/s; best {:.2} ms, {:.1} MB/s (output {} bytes)",
        fmt_s * 1e3,
        out_mb / fmt_s,
        fmt_best * 1e3,
        out_mb / fmt_best,
        text.len()
    );
}
