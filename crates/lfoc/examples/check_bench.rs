//! Type-checking time of generated programs (BENCHMARKS.md, "Type checker"):
//! `cargo run --release --example check_bench [-- TASKS...]`, default 10000 and 100000 tasks.
//!
//! The program is a scene of 8 boxes and a plate on a table, a drawer and a door, and cycles
//! of grasp / ptg11 / stg12 / ptg13 / release over the boxes (every 5 tasks), with drawer and door
//! cycles mixed in, so every rule and every contact analysis runs. Parse and check are timed
//! separately; each figure is the median of 5 runs.

#[path = "common/cpu.rs"]
mod cpu;

use std::time::Instant;

use lfoc::check::{check, Options};
use lfoc::library::Library;
use lfoc::syntax;

fn program(tasks: usize) -> String {
    let mut s = String::from("scene {\n  table = surface plane +z 0 m;\n");
    for i in 0..8 {
        s.push_str(&format!(
            "  box{i} = object box(6 cm, 4 cm, 10 cm) at ({:.2}, -0.3, 0.05) on table;\n",
            0.1 * i as f64
        ));
    }
    s.push_str("  plate = object cylinder(r 8 cm, h 1.5 cm) at (0.3, 0.3, 0.0075) on table;\n");
    s.push_str("  drawer = drawer box(14 cm, 30 cm, 8 cm) at (1.2, 0, 0.04) rails -x travel 10 cm handle (1.1, 0, 0.05);\n");
    s.push_str("  door = door box(2 cm, 20 cm, 25 cm) at (1.5, 0, 0.125) hinge -z at (1.5, 0.1, 0.125) range 0 deg to 90 deg handle (1.485, -0.08, 0.15);\n}\nhand right shadow_lite;\n");
    let mut n = 0;
    let mut cycle = 0;
    while n < tasks {
        let text = match cycle % 10 {
            8 => "grasp drawer lazy approach +x;\nptg3 -x 5 cm;\nptg3 +x 5 cm;\nrelease depart -x;\n".to_owned(),
            9 => "grasp door active approach +x;\nptg5 about -z at (1.5, 0.1, 0.125) by 30 deg;\nptg5 about +z at (1.5, 0.1, 0.125) by 30 deg;\nrelease depart -x;\n".to_owned(),
            k => {
                let x = 0.1 * k as f64;
                format!(
                    "grasp box{k} passive approach -z;\nptg11 up 10 cm;\nstg12 via [({x:.2}, 0, 0.2), ({x:.2}, -0.3, 0.15)];\nptg13 onto table;\nrelease depart +z;\n"
                )
            }
        };
        n += text.lines().count();
        s.push_str(&text);
        cycle += 1;
    }
    s
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// This thread's CPU time (s, [`cpu::thread_cpu_ns`]), so that a figure measured on a shared,
/// loaded machine is still the work done; `None` where the clock is missing.
fn cpu_seconds() -> Option<f64> {
    cpu::thread_cpu_ns().map(|ns| ns as f64 * 1e-9)
}

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes = if sizes.is_empty() {
        vec![10_000, 100_000]
    } else {
        sizes
    };
    let library = Library::standard();
    println!(
        "| tasks | parse (median of 5) | check (median of 5) | check per task | check CPU per task | diagnostics |"
    );
    println!("|---|---|---|---|---|---|");
    for n in sizes {
        let source = program(n);
        let (mut parse_t, mut check_t, mut check_cpu) = (Vec::new(), Vec::new(), Vec::new());
        let mut tasks = 0;
        let mut diagnostics = 0;
        for _ in 0..5 {
            let t0 = Instant::now();
            let (ast, parse_diags) = syntax::parse(&source, &library);
            parse_t.push(t0.elapsed().as_secs_f64());
            let (t1, cpu1) = (Instant::now(), cpu_seconds());
            let checked = check(&source, &ast, &library, Options::default());
            check_t.push(t1.elapsed().as_secs_f64());
            if let (Some(a), Some(b)) = (cpu1, cpu_seconds()) {
                check_cpu.push(b - a);
            }
            tasks = ast.tasks.len();
            diagnostics = parse_diags.len() + checked.diagnostics.len();
            assert!(
                checked.program.is_some(),
                "the generated program type-checks"
            );
        }
        let (p, c) = (median(parse_t), median(check_t));
        let cpu = if check_cpu.is_empty() {
            "n/a".to_string()
        } else {
            format!("{:.2} µs", median(check_cpu) / tasks as f64 * 1e6)
        };
        println!(
            "| {tasks} | {:.1} ms | {:.1} ms | {:.2} µs | {cpu} | {diagnostics} |",
            p * 1e3,
            c * 1e3,
            c / tasks as f64 * 1e6
        );
    }
}
