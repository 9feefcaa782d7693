//! IK benchmark on the shared target sets (`../shared/bench/ik/`), one thread:
//!
//! ```sh
//! cargo run --release --example bench_ik -- [fetch8|fetch7|nextage6 ...]
//! ```
//!
//! For each set: cold solves from the README's mid-range seed and, where a warm-seed file
//! exists, warm solves. A solve succeeds when its answer is within the joint limits and its
//! tip, by the chain's own forward kinematics (`Chain::base_from_tip`, not the solver's
//! kernel), is within 1e-5 m and 1e-4 rad of the target. The `unrch` rows time the error on
//! 200 poses moved out of reach. Times are per solve, wall clock,
//! over every target (failures included).

use std::path::PathBuf;
use std::time::Instant;

use lfoc::robot::chain::Chain;
use lfoc::robot::ik::{poses_csv, IkRequest, IkSolver};
use lfoc::world::{DiskWorld, World};

#[path = "../tests/common/ik_chains.rs"]
mod ik_chains;

const POSITION_TOLERANCE: f64 = 1e-5;
const ORIENTATION_TOLERANCE: f64 = 1e-4;

fn bench_dir() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/bench/ik"
    ))
}

struct Run {
    times_us: Vec<f64>,
    successes: usize,
    iterations: usize,
    restarts: usize,
}

fn run(chain: &Chain, rows: &[poses_csv::PoseRow], seeds: &dyn Fn(usize) -> Vec<f64>) -> Run {
    let mut solver = IkSolver::new(chain).expect("chain has joints");
    let mut result = Run {
        times_us: Vec::with_capacity(rows.len()),
        successes: 0,
        iterations: 0,
        restarts: 0,
    };
    for (k, row) in rows.iter().enumerate() {
        let seed = seeds(k);
        let request = IkRequest::new(row.base_from_tip, &seed);
        let t0 = Instant::now();
        let outcome = solver.solve(&request);
        result.times_us.push(t0.elapsed().as_secs_f64() * 1e6);
        if let Ok(solution) = outcome {
            result.iterations += solution.iterations;
            result.restarts += solution.restarts;
            let reached = chain.base_from_tip(&solution.q);
            let dp = (reached.translation.vector - row.base_from_tip.translation.vector).norm();
            let dr = reached.rotation.angle_to(&row.base_from_tip.rotation);
            if chain.within_limits(&solution.q, 0.0)
                && dp <= POSITION_TOLERANCE
                && dr <= ORIENTATION_TOLERANCE
            {
                result.successes += 1;
            }
        }
    }
    result
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let k = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[k]
}

fn report(set: &str, mode: &str, run: Run) {
    let mut t = run.times_us;
    let n = t.len();
    t.sort_by(f64::total_cmp);
    println!(
        "{set:<9} {mode:<5} {:>5} {:>8.2}% {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>10.1} {:>8.1} {:>8.2}",
        n,
        100.0 * run.successes as f64 / n as f64,
        percentile(&t, 0.5),
        percentile(&t, 0.95),
        percentile(&t, 0.99),
        t.iter().sum::<f64>() / n as f64,
        t[n - 1],
        run.iterations as f64 / run.successes.max(1) as f64,
        run.restarts as f64 / run.successes.max(1) as f64,
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let sets: Vec<&str> = if args.is_empty() {
        vec!["fetch8", "fetch7", "nextage6"]
    } else {
        args.iter().map(String::as_str).collect()
    };
    println!(
        "set       mode      n  success  med(µs)   p95(µs)   p99(µs)  mean(µs)    max(µs) iter/ok restarts/ok"
    );
    for set in sets {
        let Some(chain) = ik_chains::by_set(set) else {
            eprintln!("unknown set `{set}`: use fetch8, fetch7 or nextage6");
            std::process::exit(2);
        };
        let names = chain.joint_names();
        let path = bench_dir().join(format!("ik_targets_{set}.csv"));
        let text = match DiskWorld.read(&path) {
            Ok(text) => text,
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(2);
            }
        };
        let rows = poses_csv::parse_poses(&text, &names).expect("bench file parses");
        // The stand-in chain must reproduce the set's poses from its configurations.
        let fk_error = rows
            .iter()
            .filter_map(|r| r.q.as_ref().map(|q| (r, q)))
            .map(|(r, q)| {
                let p = chain.base_from_tip(q);
                (p.translation.vector - r.base_from_tip.translation.vector)
                    .norm()
                    .max(p.rotation.angle_to(&r.base_from_tip.rotation))
            })
            .fold(0.0, f64::max);
        assert!(
            fk_error < 1e-9,
            "{set}: chain FK disagrees with the set by {fk_error:e}"
        );

        let cold = chain.mid_range();
        report(set, "cold", run(&chain, &rows, &|_| cold.clone()));
        let warm_path = bench_dir().join(format!("ik_seeds_warm_{set}.csv"));
        if let Ok(warm_text) = DiskWorld.read(&warm_path) {
            let seeds =
                poses_csv::parse_configurations(&warm_text, &names).expect("warm seeds parse");
            report(set, "warm", run(&chain, &rows, &|k| seeds[k].clone()));
        }
        // Unreachable: the first 200 targets moved 2 m up, out of reach; every solve must end
        // in an error (success 0%) within the default budget.
        let far: Vec<poses_csv::PoseRow> = rows
            .iter()
            .take(200)
            .map(|r| {
                let mut r = r.clone();
                r.base_from_tip.translation.vector.z += 2.0;
                r
            })
            .collect();
        report(set, "unrch", run(&chain, &far, &|_| cold.clone()));
    }
}
