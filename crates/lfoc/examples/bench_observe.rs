//! Benchmark of `lfoc observe` (issue 8: ≤ 50 ms on one core for a 2-minute, 30 fps recording).
//!
//! `cargo run --release --example bench_observe`
//!
//! Renders a synthetic demonstration of about two minutes (the place-on-plate sequence done
//! back and forth: grasp, pick up, bring, place, release, fourteen times), then times, over several
//! runs: reading the body-tracking JSON (serde_json), and the whole pipeline (all four files,
//! tracking, segmentation, recognition, parameters, writing the program). Prints medians.

#[path = "common/cpu.rs"]
mod cpu;

use std::time::Instant;

use lfoc::checked::{Laban, Laterality};
use lfoc::geometry::{Unit, Vec3};
use lfoc::laban::{Azimuth, LabanDirection, Level};
use lfoc::observe::{self, synth, Observation, ObservedTask, TaskKind, TimeRange};

const SCENE: &str = include_str!("../../../tests/data/observe/place_on_plate.scene.lfo");

/// A cell by azimuth index (45° steps counter-clockwise from forward) and level (1 high, 0
/// middle, −1 low).
fn cell(azimuth: usize, level: i8) -> LabanDirection {
    let level = match level {
        1 => Level::High,
        0 => Level::Normal,
        _ => Level::Low,
    };
    LabanDirection::Cell(Azimuth::ALL[azimuth], level)
}

fn task(
    kind: TaskKind,
    say: &str,
    start: Vec3,
    end: Vec3,
    via: Vec<Vec3>,
    arm: Laban,
) -> ObservedTask {
    ObservedTask {
        kind,
        time: TimeRange {
            start: 0.0,
            end: 0.0,
        },
        utterance: say.into(),
        verb: String::new(),
        object: Some("box".into()),
        start,
        end,
        direction: Unit::new_normalize(end - start),
        distance: (end - start).norm(),
        via,
        held_offset: Some(Vec3::new(0.0, 0.0, -0.07)),
        grasp_type: None,
        surface: Some("plate".into()),
        rotation: None,
        start_laban: arm,
        end_laban: arm,
        hand: Laterality::Right,
    }
}

fn two_minutes() -> Observation {
    let arm = Laban {
        upper_arm: cell(0, -1),
        forearm: cell(0, 0),
    };
    let (a, b) = (Vec3::new(0.0, -0.1, 0.12), Vec3::new(0.05, 0.1, 0.1));
    let up = Vec3::new(0.0, 0.0, 0.1);
    let mut tasks = Vec::new();
    let mut hand = a + Vec3::new(0.0, 0.0, 0.14);
    for round in 0..14 {
        let (from, to) = if round % 2 == 0 { (a, b) } else { (b, a) };
        let mid = (from + to) / 2.0 + Vec3::new(0.0, 0.0, 0.16);
        let steps = [
            (TaskKind::Grasp, "grab the box", from, vec![]),
            (TaskKind::PickUp, "pick it up", from + up, vec![]),
            (
                TaskKind::Bring,
                "bring it over",
                to + up,
                vec![mid, to + up],
            ),
            (TaskKind::Place, "place it", to, vec![]),
            (TaskKind::Release, "release it", to + up * 1.4, vec![]),
        ];
        for (kind, say, end, via) in steps {
            tasks.push(task(kind, say, hand, end, via, arm));
            hand = end;
        }
    }
    Observation {
        scene_text: SCENE.trim_end().into(),
        hand_model: "shadow_lite".into(),
        laterality: Laterality::Right,
        tasks,
        world_from_camera: synth::default_camera(),
        warnings: Vec::new(),
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// This thread's CPU time (ms, [`cpu::thread_cpu_ns`]): on a shared, loaded machine the wall
/// time measures the other processes, this the work done; `None` where the clock is missing.
fn cpu_ms() -> Option<f64> {
    cpu::thread_cpu_ns().map(|ns| ns as f64 * 1e-6)
}

fn main() {
    let runs = 15;
    for bystander in [None, Some(2)] {
        let demo = synth::render(
            &two_minutes(),
            &synth::SynthOptions {
                bystander_id: bystander,
                ..Default::default()
            },
        );
        let texts = demo.texts;
        let seconds = demo.motions.last().map_or(0.0, |m| m.end) + 1.35;
        let (mut parse, mut total) = (Vec::new(), Vec::new());
        let (mut parse_cpu, mut total_cpu) = (Vec::new(), Vec::new());
        let mut tasks = 0;
        for _ in 0..runs {
            let cpu = cpu_ms();
            let t = Instant::now();
            let recording = observe::recording::parse(&texts.body).expect("synthetic JSON parses");
            parse.push(t.elapsed().as_secs_f64() * 1e3);
            parse_cpu.extend(cpu.zip(cpu_ms()).map(|(a, b)| b - a));
            std::hint::black_box(recording);
            let cpu = cpu_ms();
            let t = Instant::now();
            let observation = observe::observe(&texts).expect("synthetic demonstration observes");
            let text = observe::write::program_text(&observation).expect("observed program parses");
            total.push(t.elapsed().as_secs_f64() * 1e3);
            total_cpu.extend(cpu.zip(cpu_ms()).map(|(a, b)| b - a));
            tasks = observation.tasks.len();
            std::hint::black_box(text);
        }
        let (p, all) = (median(parse), median(total));
        println!(
            "bodies {}: {:.1} s recording, {:.1} MB JSON, {tasks} tasks: parse {p:.1} ms, rest {:.1} ms, total {all:.1} ms (median of {runs})",
            if bystander.is_some() { 2 } else { 1 },
            seconds,
            texts.body.len() as f64 / 1e6,
            all - p,
        );
        if !parse_cpu.is_empty() && !total_cpu.is_empty() {
            let (p, all) = (median(parse_cpu), median(total_cpu));
            println!(
                "  CPU time of this thread: parse {p:.1} ms, rest {:.1} ms, total {all:.1} ms \
                 (median of {runs})",
                all - p
            );
        }
    }
}
