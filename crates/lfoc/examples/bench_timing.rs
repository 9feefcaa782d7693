//! Benchmark of time parameterisation on the shared 50-waypoint Fetch path.
//!
//! `cargo run --release --example bench_timing [-- PATH_TO_SHARED_BENCH_TIMING_DIR]`
//! (`LFOC_BENCH_GRID=N` sets the grid intervals per waypoint segment).
//!
//! Prints the median compute time over many runs, the trajectory duration, and the worst
//! sampled |velocity|/limit and |acceleration|/limit at 1 ms, next to the peers' figures from
//! `../shared/bench/timing/README.md`.

// A benchmark harness is a boundary program like the CLI: it reads its input files directly.
#![allow(clippy::disallowed_methods)]

use std::time::Instant;

use lfoc::timing::{parameterise_on_grid, JointLimits, Waypoint};

const TOPPRA_DURATION: f64 = 30.66;
const RUNS: usize = 501;

fn main() {
    let dir = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/bench/timing").to_string()
    });
    let csv = match std::fs::read_to_string(format!("{dir}/timing_path_fetch8.csv")) {
        Ok(text) => text,
        Err(err) => {
            eprintln!("cannot read the benchmark path in {dir}: {err}");
            std::process::exit(2);
        }
    };
    let json = std::fs::read_to_string(format!("{dir}/timing_path_fetch8.json"))
        .expect("the limits JSON next to the CSV");
    let meta: serde_json::Value = serde_json::from_str(&json).expect("valid limits JSON");
    let numbers = |key: &str| -> Vec<f64> {
        meta[key]
            .as_array()
            .unwrap_or_else(|| panic!("`{key}` in the limits JSON"))
            .iter()
            .map(|v| v.as_f64().expect("a number"))
            .collect()
    };
    let names: Vec<String> = meta["names"]
        .as_array()
        .expect("`names` in the limits JSON")
        .iter()
        .map(|v| v.as_str().expect("a string").to_string())
        .collect();
    let limits: Vec<JointLimits> = names
        .iter()
        .zip(numbers("vmax"))
        .zip(numbers("amax"))
        .map(|((name, velocity), acceleration)| JointLimits {
            name: name.clone(),
            velocity,
            acceleration,
        })
        .collect();
    let path: Vec<Waypoint> = csv
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|line| Waypoint {
            q: line
                .split(',')
                .map(|v| v.trim().parse().expect("a number in the CSV"))
                .collect(),
            stop: false,
        })
        .collect();

    let grid: usize = std::env::var("LFOC_BENCH_GRID")
        .ok()
        .and_then(|g| g.parse().ok())
        .unwrap_or(lfoc::timing::GRID_PER_SEGMENT);
    let mut times = Vec::with_capacity(RUNS);
    let mut trajectory = None;
    for _ in 0..RUNS {
        let start = Instant::now();
        let result =
            parameterise_on_grid(&path, &limits, grid).expect("the benchmark path is valid");
        times.push(start.elapsed().as_secs_f64());
        trajectory = Some(result);
    }
    let trajectory = trajectory.expect("at least one run");
    times.sort_by(f64::total_cmp);
    let median = times[RUNS / 2];

    let duration = trajectory.duration();
    let steps = (duration / 1e-3).ceil() as usize;
    let (mut worst_v, mut worst_a) = (0.0f64, 0.0f64);
    for k in 0..=steps {
        let (_, qd, qdd) = trajectory.sample((k as f64 * 1e-3).min(duration));
        for (j, lim) in limits.iter().enumerate() {
            worst_v = worst_v.max(qd[j].abs() / lim.velocity);
            worst_a = worst_a.max(qdd[j].abs() / lim.acceleration);
        }
    }
    let mut worst_pass: f64 = 0.0;
    for (wp, &t) in path.iter().zip(trajectory.waypoint_times()) {
        let (q, _, _) = trajectory.sample(t);
        for (a, b) in q.iter().zip(&wp.q) {
            worst_pass = worst_pass.max((a - b).abs());
        }
    }

    println!("waypoints: {}, joints: {}", path.len(), limits.len());
    println!(
        "grid: {grid} intervals per segment ({} pieces)",
        trajectory.pieces().len()
    );
    println!(
        "compute: median {:.3} ms over {RUNS} runs (min {:.3} ms, max {:.3} ms)",
        median * 1e3,
        times[0] * 1e3,
        times[RUNS - 1] * 1e3
    );
    println!(
        "duration: {duration:.3} s ({:+.2}% vs TOPP-RA 1000-gridpoint {TOPPRA_DURATION} s)",
        (duration / TOPPRA_DURATION - 1.0) * 100.0
    );
    println!("worst sampled |velocity|/limit at 1 ms: {worst_v:.6}");
    println!("worst sampled |acceleration|/limit at 1 ms: {worst_a:.6}");
    println!("largest waypoint miss: {worst_pass:.3e}");

    // For comparison with Ruckig's stop-and-go figure (45.93 s, jerk-limited): every waypoint a
    // stop, velocity and acceleration limits only.
    let stop_and_go: Vec<Waypoint> = path
        .iter()
        .map(|wp| Waypoint {
            q: wp.q.clone(),
            stop: true,
        })
        .collect();
    let stopped = parameterise_on_grid(&stop_and_go, &limits, grid).expect("valid");
    println!(
        "stop at every waypoint: {:.3} s (Ruckig, jerk-limited: 45.93 s)",
        stopped.duration()
    );
}
