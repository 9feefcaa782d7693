//! Benchmark of `lfoc verify` on the seed demonstrations (place_on_plate, shelf) on each bundled
//! robot: the compiled `lfoc.trajectory/1` text verified against the target and the program,
//! from the text (reading, limits every 1 ms, guarded descents, collisions every 5 ms, held
//! objects). Prints the median of RUNS runs per case, with what was sampled.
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
            let mut times = Vec::with_capacity(runs);
            let mut last = None;
            for _ in 0..runs {
                let start = Instant::now();
                let result = lfoc::verify::verify(&output.text, &target, Some(&program));
                times.push(start.elapsed().as_secs_f64() * 1e3);
                last = Some(result);
            }
            times.sort_by(f64::total_cmp);
            let (samples, collision_samples, violations) = match last.expect("one run") {
                Ok(v) => (v.samples, v.collision_samples, 0),
                Err(v) => (0, 0, v.len()),
            };
            println!(
                "{robot:8} {demo:15} {:>8.1} ms median of {runs} ({} KB; {samples} limit and \
                 {collision_samples} collision samples; {violations} violations)",
                times[runs / 2],
                output.text.len() / 1000
            );
        }
    }
}
