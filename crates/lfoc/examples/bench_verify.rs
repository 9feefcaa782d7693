//! Benchmark of `lfoc verify` on the seed demonstrations (place_on_plate, shelf) on each bundled
//! robot: the compiled `lfoc.trajectory/1` text verified against the target and the program,
//! from the text (reading, limits every 1 ms, guarded descents, collisions every 5 ms, held
//! objects). Prints the median wall time of RUNS runs per case and the process's CPU time per
//! run (user + system from `/proc/self/stat`, 10 ms ticks over all runs; on the shared machine
//! the wall time mostly measures the other processes), with what was sampled.
//!
//! `cargo run --release -p lfoc --example bench_verify [RUNS]` (default 21)
#![allow(clippy::disallowed_methods)]

use std::time::Instant;

use lfoc::lower::pipeline::{compile_with, Options};
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::world::DiskWorld;

fn main() {
    let runs: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(21);
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
    for robot in ["fetch", "nextage"] {
        let target = Target::load(&DiskWorld, robot).expect("bundled target");
        let mut retargeter = Retargeter::new(target.clone()).expect("bundled chain");
        for demo in ["place_on_plate", "shelf"] {
            let source = std::fs::read_to_string(format!("{root}/{demo}.lfo")).expect("example");
            let output = compile_with(&source, &mut retargeter, &Options::default())
                .expect("the demo compiles");
            let library = lfoc::library::Library::standard();
            let (ast, _) = lfoc::syntax::parse(&source, &library);
            let program = lfoc::check::check(&source, &ast, &library, Default::default())
                .program
                .expect("the demo checks");
            let text = output.text();
            let mut times = Vec::with_capacity(runs);
            let mut last = None;
            let cpu_before = cpu_seconds();
            for _ in 0..runs {
                let start = Instant::now();
                let result = lfoc::verify::verify(&text, &target, Some(&program));
                times.push(start.elapsed().as_secs_f64() * 1e3);
                last = Some(result);
            }
            let cpu = cpu_seconds()
                .zip(cpu_before)
                .map(|(b, a)| (b - a) * 1e3 / runs as f64);
            times.sort_by(f64::total_cmp);
            let (samples, collision_samples, violations) = match last.expect("one run") {
                Ok(v) => (v.samples, v.collision_samples, 0),
                Err(v) => (0, 0, v.len()),
            };
            println!(
                "{robot:8} {demo:15} {:>8.1} ms median of {runs}, {} ms CPU per run ({} KB; \
                 {samples} limit and {collision_samples} collision samples; {violations} \
                 violations)",
                times[runs / 2],
                cpu.map_or("n/a".to_string(), |c| format!("{c:.1}")),
                text.len() / 1000
            );
        }
    }
}

/// User + system CPU time (s) of this process so far, from `/proc/self/stat` (Linux; ticks of
/// 1/100 s), or `None` elsewhere.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses and may contain spaces).
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}
