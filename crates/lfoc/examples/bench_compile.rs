//! End-to-end benchmark of `lfoc compile`, in process:
//! `cargo run --release -p lfoc --example bench_compile [RUNS]`.
//!
//! For each demonstration (examples/place_on_plate.lfo, examples/shelf.lfo) on each bundled
//! robot, and for a generated 200-task program (40 cycles of grasp, ptg11, stg12, ptg13,
//! release shuttling a box between two spots) on Fetch and a 20-cycle (100-task) one on both
//! robots, it reports the median over `RUNS` (default 50) of every stage: parse, check,
//! expand, `search` (the whole choice, `lfoc_lower::pipeline::choose`: every candidate tried,
//! each retargeted with the refinements the deviation check asks for, timed, checked for
//! collisions, with its planned start, end and between-task transits) and emit (JSON) of the
//! chosen one; `total` is their sum, what one compile costs: from the target's `[home]` to the
//! first pre-grasp, through the program and back home. Loading a target and preparing its
//! retargeter happen
//! once per target, outside the runs, and are reported separately. `CPU` is the median of this
//! thread's CPU time per whole run (all stages, the collision check's timing included). Each demonstration also
//! runs without its `laban(...)` clauses, which is what the clause costs (`[RUNS] --demos`: only
//! those, not the generated programs).
//!

#[path = "common/cpu.rs"]
mod cpu;

use std::time::{Duration, Instant};

use lfoc::check;
use lfoc::library::Library;
use lfoc::lower::pipeline::{choose, emit_stage, expand_stage, Options};
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::syntax;
use lfoc::world::DiskWorld;

const STAGES: [&str; 5] = ["parse", "check", "expand", "search", "emit"];

/// CPU time of this thread so far ([`cpu::thread_cpu_ns`]), so that a figure taken on a loaded
/// machine is not only its wall time; zero where the clock is missing.
fn cpu() -> Duration {
    Duration::from_nanos(cpu::thread_cpu_ns().unwrap_or(0))
}

fn median(mut xs: Vec<Duration>) -> Duration {
    xs.sort();
    xs[xs.len() / 2]
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn generated(cycles: usize) -> String {
    let mut s = String::from(
        "scene {\n  table = surface plane +z 0 m;\n  box = object box(6 cm, 4 cm, 10 cm) at (0, -0.1, 0.05) on table upright +z;\n}\n\nhand right shadow_lite;\n\n",
    );
    for c in 0..cycles {
        let to = if c % 2 == 0 {
            "(0.05, 0.1, 0.13)"
        } else {
            "(0, -0.1, 0.13)"
        };
        s.push_str(&format!(
            "grasp box passive approach -z;\nptg11 up 10 cm;\nstg12 via [(0.02, -0.02, 0.16), {to}];\nptg13 onto table surface +z;\nrelease depart +z;\n"
        ));
    }
    s
}

/// `source` with every ` laban(...)` clause removed.
fn without_laban(source: &str) -> String {
    let mut out = String::with_capacity(source.len());
    let mut rest = source;
    while let Some(k) = rest.find(" laban(") {
        out.push_str(&rest[..k]);
        let close = rest[k..].find(')').map_or(rest.len(), |c| k + c + 1);
        rest = &rest[close..];
    }
    out.push_str(rest);
    out
}

/// One compile with per-stage times (parse, check, expand, search, emit); returns them and
/// the output length. The search is the pipeline's own (`choose`): every candidate it tries,
/// each retargeted, timed, checked for deviation and collision, with its planned start, end
/// and between-task transits; the chosen one is emitted from what the search kept.
fn run_once(
    source: &str,
    library: &Library,
    r: &mut Retargeter,
) -> Result<([Duration; STAGES.len()], usize), String> {
    let mut t = [Duration::ZERO; STAGES.len()];
    let clock = Instant::now();
    let (ast, diagnostics) = syntax::parse(source, library);
    t[0] = clock.elapsed();
    assert!(!lfoc::diag::has_errors(&diagnostics), "{diagnostics:?}");
    let clock = Instant::now();
    let checked = check::check(source, &ast, library, check::Options::default());
    t[1] = clock.elapsed();
    let program = checked.program.expect("the program checks");
    let clock = Instant::now();
    let hand_plan = expand_stage(&program, r.target()).expect("expands");
    t[2] = clock.elapsed();
    let clock = Instant::now();
    let chosen = choose(&program, r, &hand_plan).map_err(|d| d[0].message.clone())?;
    t[3] = clock.elapsed();
    let clock = Instant::now();
    let text = emit_stage(
        r.target(),
        &chosen.plan,
        &chosen.path,
        &chosen.trajectory,
        chosen.deviation,
        &chosen.clearance,
        &Options::default(),
    );
    t[4] = clock.elapsed();
    Ok((t, text.len()))
}

fn main() {
    let runs: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(50);
    // `--demos`: the demonstrations with and without their clauses only (what the clause
    // costs), not the generated programs.
    let demos_only = std::env::args().any(|a| a == "--demos");
    let library = Library::standard();
    let read = |name: &str| {
        #[allow(clippy::disallowed_methods)]
        std::fs::read_to_string(format!(
            "{}/../../examples/{name}",
            env!("CARGO_MANIFEST_DIR")
        ))
        .expect("example")
    };
    let plate = read("place_on_plate.lfo");
    let shelf = read("shelf.lfo");
    // The same programs without their Labanotation clauses: what the clause costs.
    let plate_plain = without_laban(&plate);
    let shelf_plain = without_laban(&shelf);
    let big = generated(40);
    // Issue 13's target: a 20-cycle program (100 tasks) on each robot.
    let twenty = generated(20);
    println!("{runs} runs per case, median ms per stage, one core\n");
    print!("{:<28}", "case");
    for s in STAGES {
        print!("{s:>10}");
    }
    println!("{:>10}{:>10}{:>10}", "total", "CPU", "bytes");
    for target_name in ["fetch", "nextage"] {
        let clock = Instant::now();
        let target = Target::load(&DiskWorld, target_name).expect("target");
        let load = clock.elapsed();
        let clock = Instant::now();
        let mut r = Retargeter::new(target).expect("chain");
        let prepare = clock.elapsed();
        println!(
            "{target_name}: load target {:.2} ms, prepare the retargeter {:.2} ms (once per target)",
            ms(load),
            ms(prepare)
        );
        let mut cases = vec![
            ("place_on_plate", plate.as_str()),
            ("place_on_plate, no laban", plate_plain.as_str()),
            ("shelf", shelf.as_str()),
            ("shelf, no laban", shelf_plain.as_str()),
        ];
        if !demos_only {
            cases.push(("generated 20 cycles", twenty.as_str()));
        }
        if target_name == "fetch" && !demos_only {
            cases.push(("generated 200 tasks", big.as_str()));
        }
        for (name, source) in cases {
            let mut per_stage: Vec<Vec<Duration>> = vec![Vec::new(); STAGES.len()];
            let mut totals = Vec::new();
            let mut cpus = Vec::new();
            let mut bytes = 0;
            let n = if name.starts_with("generated") {
                runs.div_ceil(5).max(3)
            } else {
                runs
            };
            let mut failed = None;
            for _ in 0..n {
                let before = cpu();
                let result = run_once(source, &library, &mut r);
                cpus.push(cpu().saturating_sub(before));
                match result {
                    Ok((t, b)) => {
                        bytes = b;
                        totals.push(t.iter().sum());
                        for (k, d) in t.iter().enumerate() {
                            per_stage[k].push(*d);
                        }
                    }
                    Err(message) => {
                        failed = Some(message);
                        break;
                    }
                }
            }
            if let Some(message) = failed {
                println!("  {name:<26} does not lower: {message}");
                continue;
            }
            print!("  {name:<26}");
            for s in per_stage {
                print!("{:>10.3}", ms(median(s)));
            }
            println!(
                "{:>10.3}{:>10.3}{:>10}",
                ms(median(totals)),
                ms(median(cpus)),
                bytes
            );
        }
    }
}
