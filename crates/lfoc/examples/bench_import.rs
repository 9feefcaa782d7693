//! Import throughput on generated ChatGPT plans of growing length: the pick-and-place cycle
//! (move_hand, grasp, detach, 3 × move_object, attach, release) repeated, with the shelf scene
//! of the import tests, so every step is filled from the scene.
//! Run: `cargo run --release --example bench_import`. Prints, for each length, the best of
//! several runs on one thread (ms) and steps per second; BENCHMARKS.md records the figures.

use std::fmt::Write as _;
use std::time::Instant;

use lfoc::import::{import, Format};
use lfoc::library::Library;
use lfoc::syntax;

const SCENE: &str = include_str!("../../../tests/data/import/shelf_scene.lfo");

const CYCLE: [(&str, &str); 8] = [
    ("move_hand()", "reach for the juice"),
    ("grasp_object()", "take hold of the juice"),
    ("detach_from_plane()", "lift the juice off its board"),
    ("move_object()", "pull the juice out"),
    ("move_object()", "raise the juice"),
    ("move_object()", "carry the juice over the upper board"),
    ("attach_to_plane()", "set the juice down"),
    ("release_object()", "let go of the juice"),
];

/// A plan of `cycles` pick-and-place cycles that alternate between the two boards.
fn plan(cycles: usize) -> String {
    let mut actions = Vec::new();
    let mut texts = Vec::new();
    for _ in 0..cycles {
        for (a, t) in CYCLE {
            actions.push(format!("\"{a}\""));
            texts.push(format!("\"{t}\""));
        }
    }
    let mut s = String::new();
    let _ = write!(
        s,
        "{{\"task_cohesion\": {{\"task_sequence\": [{}], \"step_instructions\": [{}], \
         \"object_name\": \"<juice>\"}}, \
         \"environment_before\": {{\"object_states\": {{\"<juice>\": \"on_something(<shelf_bottom>)\"}}}}, \
         \"environment_after\": {{\"object_states\": {{\"<juice>\": \"on_something(<shelf_top>)\"}}}}}}",
        actions.join(", "),
        texts.join(", ")
    );
    s
}

fn main() {
    let library = Library::standard();
    let (program, diagnostics) = syntax::parse(SCENE, &library);
    assert!(diagnostics.is_empty(), "the shelf scene parses");
    let scene = program.scene.expect("a scene");
    for cycles in [10, 100, 1000] {
        let text = plan(cycles);
        let steps = cycles * CYCLE.len();
        let runs = if cycles >= 1000 { 3 } else { 10 };
        let mut best = f64::INFINITY;
        let mut tasks = 0;
        let mut reparse = f64::INFINITY;
        for _ in 0..runs {
            let start = Instant::now();
            let imported = import(Format::ChatGpt, "bench.json", &text, Some(&scene), &library)
                .expect("the generated plan imports");
            best = best.min(start.elapsed().as_secs_f64());
            tasks = imported.program.tasks.len();
            // The share of the parse-back, which the importer does once at the end.
            let start = Instant::now();
            let _ = syntax::parse(&imported.text, &library);
            reparse = reparse.min(start.elapsed().as_secs_f64());
        }
        println!(
            "{steps:>6} steps ({tasks} tasks, {} KB): {:8.2} ms, {:>9.0} steps/s \
             (parse-back {:.2} ms)",
            text.len() / 1024,
            best * 1e3,
            steps as f64 / best,
            reparse * 1e3
        );
    }
}
