//! Benchmark of the placement search (`lfoc place`), in process, one run per case:
//! `cargo run --release -p lfoc --example bench_place`.
//!
//! For each demonstration (examples/place_on_plate.lfo, examples/shelf.lfo) on each bundled
//! robot, and the far box of `tests/data/place/far_box_nextage.lfo` on Nextage, it reports the
//! wall time of `lfoc_lower::placement::place_with` (parse, check, expand once; the reach filter;
//! the full lowerings; the margins) and what the search looked at. One run each: the search is
//! deterministic, and the brief forbids release benches in a loop on the shared machine.

#[path = "common/cpu.rs"]
mod cpu;

use std::time::Instant;

use lfoc::lower::placement::{self, PlaceOptions};
use lfoc::robot::target::Target;
use lfoc::world::DiskWorld;

/// CPU time of this thread so far (ns, [`cpu::thread_cpu_ns`]), so that a figure taken on a
/// loaded machine is not only its wall time; `None` where the clock is missing.
fn cpu_ns() -> Option<u64> {
    cpu::thread_cpu_ns()
}

fn main() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let cases = [
        ("place_on_plate", "examples/place_on_plate.lfo", "fetch"),
        ("shelf", "examples/shelf.lfo", "fetch"),
        ("place_on_plate", "examples/place_on_plate.lfo", "nextage"),
        ("shelf", "examples/shelf.lfo", "nextage"),
        (
            "far box",
            "crates/lfoc/tests/data/place/far_box_nextage.lfo",
            "nextage",
        ),
    ];
    println!(
        "| case | target | time (ms) | grid | tried by IK | lowered in full | lowered | IK solves | best --base | clearance (m) | reach margin (m) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for (name, file, robot) in cases {
        #[allow(clippy::disallowed_methods)] // the benchmark reads its example programs
        let source = std::fs::read_to_string(format!("{root}/{file}")).expect("example");
        let target = Target::load(&DiskWorld, robot).expect("bundled target");
        let started = Instant::now();
        let cpu = cpu_ns();
        let result = placement::place_with(&source, &target, &PlaceOptions::default());
        let wall = started.elapsed().as_secs_f64() * 1e3;
        let ms = match (cpu, cpu_ns()) {
            (Some(a), Some(b)) => format!("{wall:.0} wall, {:.0} CPU", (b - a) as f64 / 1e6),
            _ => format!("{wall:.0} wall"),
        };
        match result {
            Ok(s) => {
                let best = &s.placements[0];
                let [x, y, z, yaw] = best.xyz_yaw;
                println!(
                    "| {name} | {robot} | {ms} | {} | {} | {} | {} | {} | {x:.3},{y:.3},{z:.3},{yaw:.3} | {} | {:.3} |",
                    s.candidates,
                    s.tested,
                    s.compiled,
                    s.lowered,
                    s.solves,
                    best.clearance.as_ref().map_or("-".to_string(), |c| format!("{:.4}", c.0)),
                    best.reach_margin
                );
            }
            Err(d) => println!(
                "| {name} | {robot} | {ms} | no placement: {} |",
                d.first().map_or("", |d| d.message.as_str())
            ),
        }
    }
}
